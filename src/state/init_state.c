/*
 * init_state.c: a given initial state (init.h, docs/init.md): its checks,
 * its reader and the generated states of `drumca init`.
 *
 * Invariant: the reader holds the file's bytes once, hashes exactly the
 * bytes it parses (no second open that could see another file), and
 * hands out a state only after every check passed.
 */
#define _POSIX_C_SOURCE 200809L

#include "drumca/init.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "drumca/lattice.h"
#include "drumca/npy.h"
#include "drumca/rng.h"
#include "io/text_file.h"

uint64_t drumca_fnv1a64(const void *data, size_t n, uint64_t h) {
  const uint8_t *b = data;
  for (size_t i = 0; i < n; i++)
    h = (h ^ b[i]) * UINT64_C(1099511628211);
  return h;
}

/* A header's shape as "(a, b, ...)". */
static void shape_text(char *buf, size_t size, const size_t *shape, int nd) {
  size_t used = (size_t)snprintf(buf, size, "(");
  for (int i = 0; i < nd && used < size; i++)
    used += (size_t)snprintf(buf + used, size - used, "%s%zu", i ? ", " : "",
                             shape[i]);
  if (used < size)
    snprintf(buf + used, size - used, nd == 1 ? ",)" : ")");
}

/* The header, dtype, shape and length of the file's bytes. */
static drumca_status check_array(const char *path, const uint8_t *buf,
                                 size_t len, int nx, int ny, int nz,
                                 size_t *offset, drumca_error *err) {
  drumca_npy_dtype dt;
  size_t shape[4];
  int nd = 0;
  drumca_status st =
      drumca_npy_parse_header(buf, len, path, &dt, shape, &nd, offset, err);
  if (st != DRUMCA_OK)
    return drumca_fail(err, st == DRUMCA_ENOMEM ? st : DRUMCA_EINVAL, "%s",
                       err->msg);
  if (dt != DRUMCA_NPY_U8)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: dtype %s, not uint8: an initial state holds the "
                       "codes 0, 1, 2 as sigma_<t>.npy does "
                       "(np.asarray(a, np.uint8))",
                       path, dt == DRUMCA_NPY_F32 ? "float32" : "float64");
  if (nd != 3 || shape[0] != (size_t)nx || shape[1] != (size_t)ny ||
      shape[2] != (size_t)nz) {
    char have[96];
    shape_text(have, sizeof have, shape, nd);
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: shape %s, the drum's is (nx, ny, nz) = (%d, %d, "
                       "%d)",
                       path, have, nx, ny, nz);
  }
  const size_t cells = (size_t)nx * (size_t)ny * (size_t)nz;
  if (len - *offset != cells)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: %s: %zu bytes of data, the header's shape needs "
                       "%zu",
                       path, len - *offset < cells ? "truncated" : "too long",
                       len - *offset, cells);
  return DRUMCA_OK;
}

drumca_status drumca_init_read(const char *path, int nx, int ny, int nz,
                               uint8_t **sigma, uint64_t *checksum,
                               uint64_t counts[3], drumca_error *err) {
  *sigma = NULL;
  FILE *f = NULL;
  drumca_status st = drumca_open_regular(path, "init file", &f, err);
  if (st != DRUMCA_OK) /* a path the user gave: theirs to change */
    return drumca_fail(err, DRUMCA_EINVAL, "%s", err->msg);
  const size_t cells = (size_t)nx * (size_t)ny * (size_t)nz;
  struct stat sb;
  /* The header of an .npy is at most 65535 + 10 bytes: a longer file is
   * not the drum's array, and is not read into memory whole. */
  const size_t most = cells + 65545;
  uint8_t *buf = NULL;
  size_t len = 0;
  if (fstat(fileno(f), &sb) != 0) {
    st = drumca_fail(err, DRUMCA_EIO, "cannot read init file '%s': %s", path,
                     strerror(errno));
  } else if ((uintmax_t)sb.st_size > most) {
    st = drumca_fail(err, DRUMCA_EINVAL,
                     "%s: %jd bytes, too long for the drum's (%d, %d, %d) "
                     "uint8 array",
                     path, (intmax_t)sb.st_size, nx, ny, nz);
  } else if ((buf = malloc((size_t)sb.st_size + 1)) == NULL) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
  } else {
    len = fread(buf, 1, (size_t)sb.st_size + 1, f);
    if (ferror(f))
      st = drumca_fail(err, DRUMCA_EIO, "cannot read init file '%s': %s", path,
                       strerror(errno));
    else if (len != (size_t)sb.st_size)
      st = drumca_fail(err, DRUMCA_EINVAL,
                       "%s changed while it was read (%zu bytes, %jd "
                       "before)",
                       path, len, (intmax_t)sb.st_size);
  }
  fclose(f);
  size_t offset = 0;
  if (st == DRUMCA_OK)
    st = check_array(path, buf, len, nx, ny, nz, &offset, err);
  if (st == DRUMCA_OK)
    st = drumca_sigma_check(buf + offset, nx, ny, nz, path, counts, err);
  if (st != DRUMCA_OK) {
    free(buf);
    return st;
  }
  *checksum = drumca_fnv1a64(buf, len, DRUMCA_FNV1A64_INIT);
  memmove(buf, buf + offset, cells);
  *sigma = buf;
  return DRUMCA_OK;
}

drumca_status drumca_config_load_init(drumca_config *cfg, uint8_t **sigma,
                                      drumca_error *err) {
  if (sigma != NULL)
    *sigma = NULL;
  if (cfg->init[0] == '\0')
    return DRUMCA_OK;
  const drumca_params *p = &cfg->model;
  uint8_t *state = NULL;
  uint64_t sum = 0, counts[3];
  const drumca_status st = drumca_init_read(cfg->init, p->nx, p->ny, p->nz,
                                            &state, &sum, counts, err);
  if (st != DRUMCA_OK)
    return st;
  if (cfg->init_checksum != 0 && cfg->init_checksum != sum) {
    free(state);
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s: its checksum is %016" PRIx64 ", init-checksum "
                       "says %016" PRIx64 ": not the file the run was made "
                       "from",
                       cfg->init, sum, cfg->init_checksum);
  }
  cfg->init_checksum = sum;
  cfg->init_grains = counts[DRUMCA_A] + counts[DRUMCA_B];
  cfg->init_a = counts[DRUMCA_A];
  /* As drumca_sim_new_from sets the sim's own parameters. */
  const double cols = (double)p->nx * (double)p->ny;
  cfg->model.h0 = (int)llround((double)cfg->init_grains / cols);
  cfg->model.fill = NAN;
  if (cfg->init_grains > 0)
    cfg->model.lambda = (double)cfg->init_a / (double)cfg->init_grains;
  if (sigma != NULL)
    *sigma = state;
  else
    free(state);
  return DRUMCA_OK;
}

/* ------------------------------------------------------ generated states -- */

static const char *const kind_names[] = {"sine", "bands", "core"};

const char *drumca_init_kind_name(drumca_init_kind kind) {
  return (unsigned)kind < 3 ? kind_names[kind] : "?";
}

drumca_status drumca_init_kind_parse(const char *name, drumca_init_kind *out,
                                     drumca_error *err) {
  for (int i = 0; i < 3; i++)
    if (strcmp(name, kind_names[i]) == 0) {
      *out = (drumca_init_kind)i;
      return DRUMCA_OK;
    }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "kind: '%s' is not one of: sine, bands, core", name);
}

/* The B grains of slice y among its n: the sinusoid's fraction, rounded. */
static size_t slice_b(const drumca_params *p, const drumca_init_spec *spec,
                      int y, size_t n) {
  const double pi = 3.14159265358979323846;
  const double frac =
      (1.0 - p->lambda) +
      spec->a * cos(2.0 * pi * (double)spec->m * (double)y / p->ny);
  const double b = round(frac * (double)n);
  return b <= 0 ? 0 : b >= (double)n ? n : (size_t)b;
}

/* A cell of a slice's bed, in the core's order. */
typedef struct core_cell {
  double d;     /* scaled squared distance from the bed's middle */
  uint64_t key; /* the seed's tie-break */
  size_t at;    /* x * h0 + z */
} core_cell;

static int core_order(const void *a, const void *b) {
  const core_cell *u = a, *v = b;
  if (u->d != v->d)
    return u->d < v->d ? -1 : 1;
  if (u->key != v->key)
    return u->key < v->key ? -1 : 1;
  return (u->at > v->at) - (u->at < v->at);
}

static drumca_status check_spec(const drumca_params *p,
                                const drumca_init_spec *spec,
                                drumca_error *err) {
  drumca_status st = drumca_params_validate(p, err);
  if (st != DRUMCA_OK)
    return st;
  if (spec->kind == DRUMCA_INIT_BANDS) {
    if (spec->band_width < 1 || spec->band_width > p->ny)
      return drumca_fail(err, DRUMCA_EINVAL,
                         "band-width = %d is out of range [1, ny = %d]",
                         spec->band_width, p->ny);
    return DRUMCA_OK;
  }
  if (spec->kind != DRUMCA_INIT_SINE && spec->kind != DRUMCA_INIT_CORE)
    return drumca_fail(err, DRUMCA_EINVAL, "unknown kind %d", (int)spec->kind);
  if (spec->m < 0 || spec->m > p->ny / 2)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "m = %d is out of range [0, ny/2 = %d] (a larger index "
                       "aliases a smaller one)",
                       spec->m, p->ny / 2);
  const double most = fmin(p->lambda, 1.0 - p->lambda);
  if (!isfinite(spec->a) || spec->a < 0 || spec->a > most + 1e-12)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "amplitude = %g is out of range [0, min(lambda, 1 - "
                       "lambda) = %g]: a slice's B fraction would leave "
                       "[0, 1]",
                       spec->a, most);
  return DRUMCA_OK;
}

drumca_status drumca_init_make(const drumca_params *p,
                               const drumca_init_spec *spec, uint8_t *sigma,
                               drumca_error *err) {
  drumca_status st = check_spec(p, spec, err);
  if (st != DRUMCA_OK)
    return st;
  const int nx = p->nx, ny = p->ny, nz = p->nz, h0 = drumca_params_h0(p);
  const size_t n = (size_t)nx * (size_t)h0; /* grains in a slice */
  uint8_t *slice = malloc(n + 1);
  core_cell *order =
      spec->kind == DRUMCA_INIT_CORE ? malloc((n + 1) * sizeof *order) : NULL;
  if (slice == NULL || (spec->kind == DRUMCA_INIT_CORE && order == NULL)) {
    free(slice);
    free(order);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory for a slice of %zu grains", n);
  }
  drumca_rng rng;
  drumca_rng_seed(&rng, p->seed, 0);
  if (order != NULL) {
    for (size_t k = 0; k < n; k++) {
      const double dx = ((double)(k / (size_t)h0) - (nx - 1) / 2.0) / nx;
      const double dz = ((double)(k % (size_t)h0) - (h0 - 1) / 2.0) / h0;
      order[k] = (core_cell){dx * dx + dz * dz, drumca_rng_next(&rng), k};
    }
    qsort(order, n, sizeof *order, core_order);
  }
  memset(sigma, DRUMCA_EMPTY, (size_t)nx * (size_t)ny * (size_t)nz);
  const size_t period = 2 * (size_t)spec->band_width;
  const size_t band_b =
      spec->kind == DRUMCA_INIT_BANDS
          ? (size_t)llround((double)period * (1.0 - p->lambda))
          : 0;
  for (int y = 0; y < ny; y++) {
    if (spec->kind == DRUMCA_INIT_BANDS) {
      memset(slice, (size_t)y % period < band_b ? DRUMCA_B : DRUMCA_A, n);
    } else if (spec->kind == DRUMCA_INIT_CORE) {
      const size_t nb = slice_b(p, spec, y, n);
      for (size_t i = 0; i < n; i++)
        slice[order[i].at] = i < nb ? DRUMCA_B : DRUMCA_A;
    } else {
      /* The slice's B grains first, then a Fisher-Yates shuffle from the
       * last place down, as drumca_lattice_init_mixed draws. */
      const size_t nb = slice_b(p, spec, y, n);
      for (size_t i = 0; i < n; i++)
        slice[i] = i < nb ? DRUMCA_B : DRUMCA_A;
      for (size_t i = n; i > 1; i--) {
        const size_t j = (size_t)drumca_rng_below(&rng, (uint64_t)i);
        const uint8_t t = slice[i - 1];
        slice[i - 1] = slice[j];
        slice[j] = t;
      }
    }
    for (size_t k = 0; k < n; k++)
      sigma[((k / (size_t)h0) * (size_t)ny + (size_t)y) * (size_t)nz +
            k % (size_t)h0] = slice[k];
  }
  free(slice);
  free(order);
  return DRUMCA_OK;
}
