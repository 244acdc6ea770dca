/*
 * write_fixtures.c: `write_fixtures OUTDIR` writes small known arrays with
 * the library's .npy and .vti writers, for check_writers.py to read back
 * with numpy and VTK. Every value is a simple function of its index, so the
 * checker recomputes it rather than trusting anything written here.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "drumca/lattice.h"
#include "drumca/npy.h"
#include "drumca/params.h"
#include "drumca/vti.h"

static int fail(const char *what, const drumca_error *err) {
  fprintf(stderr, "write_fixtures: %s: %s\n", what, err->msg);
  return 0;
}

static int join(char *out, size_t cap, const char *dir, const char *name) {
  const int n = snprintf(out, cap, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= cap) {
    fprintf(stderr, "write_fixtures: path too long: %s/%s\n", dir, name);
    return 0;
  }
  return 1;
}

static int write_npy_fixtures(const char *dir) {
  char path[4096];
  drumca_error err = {{0}};

  uint8_t u8[24];
  for (int i = 0; i < 24; i++)
    u8[i] = (uint8_t)(i % 3);
  const size_t s_u8[3] = {2, 3, 4};
  if (!join(path, sizeof path, dir, "u8.npy") ||
      (drumca_npy_write(path, DRUMCA_NPY_U8, u8, s_u8, 3, &err) != DRUMCA_OK &&
       !fail("u8.npy", &err)))
    return 0;

  float f32[5];
  for (int i = 0; i < 5; i++)
    f32[i] = (float)i * 0.5f;
  const size_t s_f32[1] = {5};
  if (!join(path, sizeof path, dir, "f32.npy") ||
      (drumca_npy_write(path, DRUMCA_NPY_F32, f32, s_f32, 1, &err) !=
           DRUMCA_OK &&
       !fail("f32.npy", &err)))
    return 0;

  if (!join(path, sizeof path, dir, "stream.npy"))
    return 0;
  drumca_npy_stream *s;
  if (drumca_npy_stream_open(path, 4, &s, &err) != DRUMCA_OK)
    return fail("stream.npy", &err);
  for (int r = 0; r < 3; r++) {
    float row[4];
    for (int c = 0; c < 4; c++)
      row[c] = (float)(r * 10 + c);
    if (drumca_npy_stream_append(s, row, &err) != DRUMCA_OK) {
      drumca_npy_stream_close(s, NULL);
      return fail("stream.npy", &err);
    }
  }
  if (drumca_npy_stream_close(s, &err) != DRUMCA_OK)
    return fail("stream.npy", &err);

  if (!join(path, sizeof path, dir, "stream0.npy"))
    return 0;
  if (drumca_npy_stream_open(path, 7, &s, &err) != DRUMCA_OK)
    return fail("stream0.npy", &err);
  if (drumca_npy_stream_close(s, &err) != DRUMCA_OK)
    return fail("stream0.npy", &err);
  return 1;
}

/* Writes lat as NAME.vti (with meta's FieldData) and its sigma as NAME.npy
 * (x, y, z). */
static int write_lattice_pair(const char *dir, const char *name,
                              const drumca_lattice *lat,
                              const drumca_vti_meta *meta) {
  char file[256], path[4096];
  drumca_error err = {{0}};
  snprintf(file, sizeof file, "%s.vti", name);
  if (!join(path, sizeof path, dir, file) ||
      (drumca_vti_write(path, lat, meta, &err) != DRUMCA_OK &&
       !fail(file, &err)))
    return 0;
  snprintf(file, sizeof file, "%s.npy", name);
  const size_t shape[3] = {(size_t)lat->nx, (size_t)lat->ny, (size_t)lat->nz};
  if (!join(path, sizeof path, dir, file) ||
      (drumca_npy_write(path, DRUMCA_NPY_U8, lat->sigma, shape, 3, &err) !=
           DRUMCA_OK &&
       !fail(file, &err)))
    return 0;
  return 1;
}

/* The packed 4 x 3 x 5 lattice: h(x, y) = min((x + y) % 6, 5), species
 * ((x + 2y + z) % 2) + 1 below h. */
static int write_lattice_fixture(const char *dir) {
  drumca_error err = {{0}};
  drumca_lattice *lat;
  if (drumca_lattice_alloc(4, 3, 5, &lat, &err) != DRUMCA_OK)
    return fail("lattice", &err);
  for (int x = 0; x < lat->nx; x++)
    for (int y = 0; y < lat->ny; y++) {
      int h = (x + y) % 6;
      if (h > 5)
        h = 5;
      lat->h[drumca_col(lat, x, y)] = h;
      uint8_t *col = drumca_column(lat, x, y);
      for (int z = 0; z < h; z++)
        col[z] = (uint8_t)(((x + 2 * y + z) % 2) + 1);
    }
  int ok = drumca_lattice_check(lat, &err) == DRUMCA_OK ||
           fail("lattice check", &err);
  /* The FieldData values check_writers.py expects, every one set here (not
   * the defaults, which may change): a seed above 2^63, a friction with no
   * short decimal form. */
  drumca_params p = drumca_params_default();
  p.nx = 4;
  p.ny = 3;
  p.nz = 5;
  p.h0 = -1;
  p.fill = 0.4;
  p.faa = 0.1;
  p.fab = 0.6;
  p.fbb = 0.3;
  p.r = 10;
  p.lambda = 0.35;
  p.seed = UINT64_MAX;
  p.end_wall = DRUMCA_WALL_PERIODIC;
  p.x_wall = DRUMCA_WALL_B;
  p.floor = DRUMCA_WALL_B;
  p.slide_unit = DRUMCA_SLIDE_UNIT_SWEEP;
  p.friction_side = DRUMCA_FRICTION_DOWNHILL;
  p.self_term = false;
  p.relax_cap = 1000;
  const drumca_vti_meta meta = {123, &p, 2};
  ok = ok && write_lattice_pair(dir, "lattice", lat, &meta);
  drumca_lattice_free(lat);
  return ok;
}

/* NAME_pieces.pvti: lat cut into 3 pieces along y as MPI ranks write them
 * (dist_io.c), each NAME_piece_<i>.vti. */
static int write_pieces(const char *dir, const char *name,
                        const drumca_lattice *lat) {
  enum { N = 3 };
  int first[N], count[N];
  char files[N][256], path[4096];
  const char *sources[N];
  drumca_error err = {{0}};
  drumca_vti_meta meta = DRUMCA_VTI_META_INIT;
  meta.step = 7;
  for (int i = 0; i < N; i++) {
    first[i] = i * lat->ny / N;
    count[i] = (i + 1) * lat->ny / N - first[i];
    snprintf(files[i], sizeof files[i], "%s_piece_%d.vti", name, i);
    sources[i] = files[i];
    if (!join(path, sizeof path, dir, files[i]))
      return 0;
    if (drumca_vti_write_slices(path, lat, first[i], first[i] + count[i],
                                first[i], &meta, &err) != DRUMCA_OK)
      return fail(files[i], &err);
  }
  char file[256];
  snprintf(file, sizeof file, "%s_pieces.pvti", name);
  if (!join(path, sizeof path, dir, file))
    return 0;
  if (drumca_pvti_write(path, lat->nx, lat->ny, lat->nz, N, first, count,
                        sources, &err) != DRUMCA_OK)
    return fail(file, &err);
  return 1;
}

/* Lattices whose snapshot spans several 32 KiB compressed blocks, one with a
 * partial last block and one that fills its blocks exactly; labelled per
 * cell (not a physical state: the writer must not care). */
static int write_block_fixtures(const char *dir) {
  static const struct {
    const char *name;
    int nx, ny, nz;
  } sizes[2] = {{"lattice_big", 41, 37, 45}, {"lattice_exact", 64, 32, 32}};
  for (int i = 0; i < 2; i++) {
    drumca_error err = {{0}};
    drumca_lattice *lat;
    if (drumca_lattice_alloc(sizes[i].nx, sizes[i].ny, sizes[i].nz, &lat,
                             &err) != DRUMCA_OK)
      return fail(sizes[i].name, &err);
    for (int x = 0; x < lat->nx; x++)
      for (int y = 0; y < lat->ny; y++)
        for (int z = 0; z < lat->nz; z++)
          drumca_column(lat, x, y)[z] =
              (uint8_t)((x * 7 + y * 31 + z * 101) & 0xff);
    int ok = write_lattice_pair(dir, sizes[i].name, lat, NULL);
    if (ok && i == 0)
      ok = write_pieces(dir, sizes[i].name, lat);
    drumca_lattice_free(lat);
    if (!ok)
      return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: write_fixtures OUTDIR\n");
    return 2;
  }
  const char *dir = argv[1];
  if (!write_npy_fixtures(dir) || !write_lattice_fixture(dir) ||
      !write_block_fixtures(dir))
    return 1;
  return 0;
}
