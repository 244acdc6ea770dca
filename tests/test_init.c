/*
 * test_init.c: a given initial state (init.h): the checks of a sigma
 * array and their one-line messages, the reader against every kind of
 * bad file, drumca_sim_new_from, the generated states' properties, and a
 * checkpoint of a run from a state with uneven columns.
 */
#define _XOPEN_SOURCE 700

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/averages.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/init.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/sim.h"
#include "tempdir.h"

enum { NX = 4, NY = 6, NZ = 5 };
#define CELLS ((size_t)NX * NY * NZ)

static int setup(void **state) { return tempdir_setup(state, "init"); }
static int teardown(void **state) { return tempdir_teardown(state); }

static size_t at(int x, int y, int z) {
  return ((size_t)x * NY + (size_t)y) * NZ + (size_t)z;
}

/* Columns of uneven heights (x + y) % NZ, species alternating. */
static void uneven(uint8_t *s) {
  memset(s, 0, CELLS);
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++)
      for (int z = 0; z < (x + y) % NZ; z++)
        s[at(x, y, z)] = (uint8_t)(1 + (x + y + z) % 2);
}

static void path_in(void **state, const char *name, char *out, size_t cap) {
  const tempdir_fixture *fx = *state;
  assert_true((size_t)snprintf(out, cap, "%s/%s", fx->dir, name) < cap);
}

static void write_sigma(const char *path, const uint8_t *s) {
  const size_t shape[3] = {NX, NY, NZ};
  assert_int_equal(drumca_npy_write(path, DRUMCA_NPY_U8, s, shape, 3, NULL),
                   DRUMCA_OK);
}

static unsigned char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  unsigned char *buf = malloc(1 << 16);
  assert_non_null(buf);
  *len = fread(buf, 1, 1 << 16, f);
  fclose(f);
  return buf;
}

static void spit(const char *path, const unsigned char *buf, size_t len) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(buf, 1, len, f), len);
  fclose(f);
}

/* The reader refuses path with DRUMCA_EINVAL and one line holding want. */
static void refused(const char *path, const char *want) {
  uint8_t *sigma = (uint8_t *)1;
  uint64_t sum = 0, counts[3];
  drumca_error err = {{0}};
  assert_int_equal(
      drumca_init_read(path, NX, NY, NZ, &sigma, &sum, counts, &err),
      DRUMCA_EINVAL);
  assert_null(sigma);
  if (strstr(err.msg, want) == NULL || strchr(err.msg, '\n') != NULL ||
      strstr(err.msg, path) == NULL)
    fail_msg("'%s' does not say '%s' and the path in one line", err.msg, want);
}

static void test_sigma_check(void **state) {
  (void)state;
  uint8_t s[CELLS];
  uneven(s);
  uint64_t c[3];
  drumca_error err;
  assert_int_equal(drumca_sigma_check(s, NX, NY, NZ, "s", c, &err), DRUMCA_OK);
  assert_int_equal(c[0] + c[1] + c[2], CELLS);
  s[at(3, 1, 4)] = 3;
  assert_int_equal(drumca_sigma_check(s, NX, NY, NZ, "s", c, &err),
                   DRUMCA_EINVAL);
  assert_string_equal(err.msg, "s: cell (x=3, y=1, z=4) holds 3, not 0 "
                               "(empty), 1 (A) or 2 (B)");
  uneven(s);
  s[at(2, 3, 1)] = 0; /* column (2, 3) is 0 high: (2 + 3) % 5 */
  assert_int_equal(drumca_sigma_check(s, NX, NY, NZ, "s", c, &err), DRUMCA_OK);
  s[at(2, 2, 1)] = 0; /* 4 high: a hole under grains at z = 2, 3 */
  assert_int_equal(drumca_sigma_check(s, NX, NY, NZ, "s", c, &err),
                   DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "s: column (x=2, y=2) has an empty cell at "
                                  "z=1 under a grain"));
}

static void test_read(void **state) {
  char path[128], other[128];
  uint8_t s[CELLS];
  uneven(s);
  path_in(state, "good.npy", path, sizeof path);
  write_sigma(path, s);
  uint8_t *sigma = NULL;
  uint64_t sum = 0, counts[3];
  drumca_error err;
  assert_int_equal(
      drumca_init_read(path, NX, NY, NZ, &sigma, &sum, counts, &err),
      DRUMCA_OK);
  assert_memory_equal(sigma, s, CELLS);
  free(sigma);
  size_t len;
  unsigned char *bytes = slurp(path, &len);
  assert_true(sum == drumca_fnv1a64(bytes, len, DRUMCA_FNV1A64_INIT));
  /* FNV-1a's published value for "a". */
  assert_true(drumca_fnv1a64("a", 1, DRUMCA_FNV1A64_INIT) ==
              UINT64_C(0xaf63dc4c8601ec8c));
  /* A link to the file is read; a link to a device is not. */
  path_in(state, "link.npy", other, sizeof other);
  assert_int_equal(symlink(path, other), 0);
  assert_int_equal(
      drumca_init_read(other, NX, NY, NZ, &sigma, &sum, counts, &err),
      DRUMCA_OK);
  free(sigma);
  path_in(state, "dev.npy", other, sizeof other);
  assert_int_equal(symlink("/dev/zero", other), 0);
  refused(other, "is not a regular file");
  path_in(state, "fifo.npy", other, sizeof other);
  assert_int_equal(mkfifo(other, 0600), 0);
  refused(other, "is not a regular file (a FIFO)");
  path_in(state, "missing.npy", other, sizeof other);
  refused(other, "No such file");

  /* The file's bytes, spoilt one way at a time. */
  path_in(state, "bad.npy", other, sizeof other);
  spit(other, bytes, len - 1);
  refused(other, "truncated: 119 bytes of data, the header's shape needs 120");
  unsigned char *longer = malloc(len + 1);
  memcpy(longer, bytes, len);
  longer[len] = 0;
  spit(other, longer, len + 1);
  free(longer);
  refused(other, "too long: 121 bytes of data");
  spit(other, bytes, 9);
  refused(other, "not a .npy file (truncated)");
  char *order = strstr((char *)bytes + 10, "False"); /* past the magic */
  assert_non_null(order);
  memcpy(order, "True ", 5);
  spit(other, bytes, len);
  refused(other, "Fortran order");
  memcpy(order, "False", 5);
  bytes[len - 1] = 3;
  spit(other, bytes, len);
  refused(other, "cell (x=3, y=5, z=4) holds 3");
  free(bytes);
  const size_t wrong[3] = {NX, NY + 1, NZ};
  uint8_t big[CELLS + NX * NZ];
  memset(big, 0, sizeof big);
  assert_int_equal(drumca_npy_write(other, DRUMCA_NPY_U8, big, wrong, 3, NULL),
                   DRUMCA_OK);
  refused(other, "shape (4, 7, 5), the drum's is (nx, ny, nz) = (4, 6, 5)");
  const size_t flat[1] = {CELLS};
  assert_int_equal(drumca_npy_write(other, DRUMCA_NPY_U8, s, flat, 1, NULL),
                   DRUMCA_OK);
  refused(other, "shape (120,)");
  float f[CELLS];
  memset(f, 0, sizeof f);
  const size_t shape[3] = {NX, NY, NZ};
  assert_int_equal(drumca_npy_write(other, DRUMCA_NPY_F32, f, shape, 3, NULL),
                   DRUMCA_OK);
  refused(other, "dtype float32, not uint8");
  uneven(s);
  s[at(1, 1, 0)] = 0; /* 2 high */
  write_sigma(other, s);
  refused(other, "column (x=1, y=1) has an empty cell at z=0 under a grain");
}

static void test_sim_new_from(void **state) {
  (void)state;
  uint8_t s[CELLS];
  uneven(s);
  drumca_params p = drumca_params_default();
  p.nx = NX;
  p.ny = NY;
  p.nz = NZ;
  p.lambda = 0.9; /* not used: the state's own */
  drumca_sim *sim = NULL;
  drumca_error err;
  assert_int_equal(drumca_sim_new_from(&p, s, &sim, &err), DRUMCA_OK);
  const drumca_lattice *lat = drumca_sim_lattice(sim);
  assert_memory_equal(lat->sigma, s, CELLS);
  uint64_t grains = 0, a = 0;
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++) {
      assert_int_equal(lat->h[drumca_col(lat, x, y)], (x + y) % NZ);
      for (int z = 0; z < NZ; z++) {
        grains += s[at(x, y, z)] != 0;
        a += s[at(x, y, z)] == 1;
      }
    }
  assert_int_equal(drumca_lattice_check(lat, &err), DRUMCA_OK);
  const drumca_params *q = drumca_sim_params(sim);
  assert_true(q->lambda == (double)a / (double)grains);
  assert_int_equal(q->h0, (int)llround((double)grains / (NX * NY)));
  assert_int_equal(drumca_sim_t(sim), 0);
  assert_int_equal(drumca_sim_step(sim, &err), DRUMCA_OK);
  drumca_sim_free(sim);
  s[at(0, 1, 0)] = 7;
  assert_int_equal(drumca_sim_new_from(&p, s, &sim, &err), DRUMCA_EINVAL);
  assert_null(sim);
  assert_non_null(strstr(err.msg, "the initial state: cell (x=0, y=1, z=0)"));
}

/* The B grains of slice y, and whether every column is h0 high. */
static size_t slice_b(const uint8_t *s, int nx, int ny, int nz, int y) {
  size_t b = 0;
  for (int x = 0; x < nx; x++)
    for (int z = 0; z < nz; z++)
      b +=
          s[((size_t)x * (size_t)ny + (size_t)y) * (size_t)nz + (size_t)z] == 2;
  return b;
}

static void test_generated(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.nx = 10;
  p.ny = 64;
  p.nz = 30;
  p.h0 = 12;
  p.lambda = 0.5;
  const size_t cells = 10 * 64 * 30, n = 10 * 12;
  uint8_t *s = malloc(cells), *t = malloc(cells);
  drumca_error err;
  uint64_t c[3];
  const double pi = 3.14159265358979323846;

  drumca_init_spec sine = {DRUMCA_INIT_SINE, 3, 0.3, 0};
  assert_int_equal(drumca_init_make(&p, &sine, s, &err), DRUMCA_OK);
  assert_int_equal(drumca_sigma_check(s, 10, 64, 30, "s", c, &err), DRUMCA_OK);
  assert_int_equal(c[1] + c[2], 64 * n); /* every column 12 high */
  for (int y = 0; y < 64; y++)
    assert_int_equal(
        slice_b(s, 10, 64, 30, y),
        (size_t)round(120.0 * (0.5 + 0.3 * cos(2 * pi * 3 * y / 64))));
  assert_int_equal(drumca_init_make(&p, &sine, t, &err), DRUMCA_OK);
  assert_memory_equal(s, t, cells); /* the same seed, the same bytes */
  p.seed = 2;
  assert_int_equal(drumca_init_make(&p, &sine, t, &err), DRUMCA_OK);
  assert_memory_not_equal(s, t, cells);

  /* The core: the middle of the bed B, its corners A, every slice alike. */
  drumca_init_spec core = {DRUMCA_INIT_CORE, 0, 0.0, 0};
  p.lambda = 0.75;
  assert_int_equal(drumca_init_make(&p, &core, s, &err), DRUMCA_OK);
  assert_int_equal(drumca_sigma_check(s, 10, 64, 30, "s", c, &err), DRUMCA_OK);
  assert_int_equal(c[2], 64 * 30);
  for (int y = 0; y < 64; y++) {
    assert_int_equal(slice_b(s, 10, 64, 30, y), 30);
    assert_int_equal(s[((size_t)4 * 64 + (size_t)y) * 30 + 5], 2);
    assert_int_equal(s[((size_t)5 * 64 + (size_t)y) * 30 + 6], 2);
    assert_int_equal(s[((size_t)0 * 64 + (size_t)y) * 30 + 0], 1);
    assert_int_equal(s[((size_t)9 * 64 + (size_t)y) * 30 + 11], 1);
    assert_int_equal(s[((size_t)0 * 64 + (size_t)y) * 30 + 12], 0);
    assert_memory_equal(s + (size_t)y * 30, s, 12); /* x = 0 as in slice 0 */
  }
  /* Every B cell is nearer the middle (scaled) than every A cell. */
  double far_b = 0, near_a = 1e9;
  for (int x = 0; x < 10; x++)
    for (int z = 0; z < 12; z++) {
      const double d = pow((x - 4.5) / 10, 2) + pow((z - 5.5) / 12, 2);
      const uint8_t v = s[(size_t)x * 64 * 30 + (size_t)z];
      far_b = v == 2 && d > far_b ? d : far_b;
      near_a = v == 1 && d < near_a ? d : near_a;
    }
  assert_true(far_b <= near_a);
  core.m = 2;
  core.a = 0.2;
  assert_int_equal(drumca_init_make(&p, &core, s, &err), DRUMCA_OK);
  for (int y = 0; y < 64; y++)
    assert_int_equal(
        slice_b(s, 10, 64, 30, y),
        (size_t)round(120.0 * (0.25 + 0.2 * cos(2 * pi * 2 * y / 64))));

  /* Bands of 8: at lambda 0.75 each period of 16 has 4 B slices. */
  drumca_init_spec bands = {DRUMCA_INIT_BANDS, 0, 0.0, 8};
  assert_int_equal(drumca_init_make(&p, &bands, s, &err), DRUMCA_OK);
  for (int y = 0; y < 64; y++)
    assert_int_equal(slice_b(s, 10, 64, 30, y), y % 16 < 4 ? n : 0);

  /* Out of range: nothing written. */
  memset(t, 9, cells);
  sine.a = 0.3; /* > min(0.75, 0.25) */
  assert_int_equal(drumca_init_make(&p, &sine, t, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "amplitude = 0.3 is out of range"));
  sine.a = 0.1;
  sine.m = 33;
  assert_int_equal(drumca_init_make(&p, &sine, t, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "m = 33 is out of range [0, ny/2 = 32]"));
  bands.band_width = 0;
  assert_int_equal(drumca_init_make(&p, &bands, t, &err), DRUMCA_EINVAL);
  assert_int_equal(t[0], 9);
  drumca_init_kind k;
  assert_int_equal(drumca_init_kind_parse("core", &k, &err), DRUMCA_OK);
  assert_int_equal(k, DRUMCA_INIT_CORE);
  assert_int_equal(drumca_init_kind_parse("cores", &k, &err), DRUMCA_EINVAL);
  free(s);
  free(t);
}

/* A checkpoint of a state with uneven columns keeps the --init record and
 * passes its count check (the grains are not nx ny h0). */
static void test_checkpoint(void **state) {
  const tempdir_fixture *fx = *state;
  uint8_t s[CELLS];
  uneven(s);
  drumca_config cfg;
  drumca_config_init(&cfg);
  cfg.model.nx = NX;
  cfg.model.ny = NY;
  cfg.model.nz = NZ;
  snprintf(cfg.init, sizeof cfg.init, "%s", "states/uneven.npy");
  cfg.init_checksum = UINT64_C(0x0123456789abcdef);
  drumca_sim *sim = NULL;
  drumca_error err;
  assert_int_equal(drumca_sim_new_from(&cfg.model, s, &sim, &err), DRUMCA_OK);
  cfg.model = *drumca_sim_params(sim);
  uint64_t c[3];
  assert_int_equal(drumca_sigma_check(s, NX, NY, NZ, "s", c, &err), DRUMCA_OK);
  cfg.init_grains = c[1] + c[2];
  cfg.init_a = c[1];
  drumca_observer *obs = NULL;
  drumca_averages *avg = NULL;
  assert_int_equal(drumca_observer_new(NX, NY, &obs, &err), DRUMCA_OK);
  assert_int_equal(drumca_averages_new(NX, NY, false, &avg, &err), DRUMCA_OK);
  assert_int_equal(drumca_sim_step(sim, &err), DRUMCA_OK);
  const drumca_checkpoint_marks marks = {drumca_sim_accepted(sim), 0, 0, 0, 0};
  assert_int_equal(
      drumca_checkpoint_write(fx->dir, &cfg, sim, obs, avg, &marks, &err),
      DRUMCA_OK);
  char path[128];
  snprintf(path, sizeof path, "%s/%s", fx->dir, DRUMCA_CHECKPOINT_FILE);
  drumca_checkpoint ck;
  assert_int_equal(drumca_checkpoint_read(path, 1, &ck, &err), DRUMCA_OK);
  assert_string_equal(ck.cfg.init, "states/uneven.npy");
  assert_true(ck.cfg.init_checksum == cfg.init_checksum);
  assert_true(ck.cfg.init_grains == cfg.init_grains);
  assert_true(ck.cfg.init_a == cfg.init_a);
  assert_true(ck.cfg.model.lambda == cfg.model.lambda);
  assert_memory_equal(drumca_sim_lattice(ck.sim)->sigma,
                      drumca_sim_lattice(sim)->sigma, CELLS);
  drumca_checkpoint_free(&ck);
  size_t len;
  unsigned char *bytes = slurp(path, &len);
  uint32_t version;
  memcpy(&version, bytes + 8, 4);
  assert_int_equal(version, 4);
  free(bytes);
  /* Without --init the same lattice is not the mixture its h0 says. */
  cfg.init[0] = '\0';
  cfg.init_checksum = cfg.init_grains = cfg.init_a = 0;
  assert_int_equal(
      drumca_checkpoint_write(fx->dir, &cfg, sim, obs, avg, &marks, &err),
      DRUMCA_OK);
  assert_int_equal(drumca_checkpoint_read(path, 1, &ck, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "wrong parameters?"));
  drumca_averages_free(avg);
  drumca_observer_free(obs);
  drumca_sim_free(sim);
  drumca_config_free(&cfg);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sigma_check),  cmocka_unit_test(test_read),
      cmocka_unit_test(test_sim_new_from), cmocka_unit_test(test_generated),
      cmocka_unit_test(test_checkpoint),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
