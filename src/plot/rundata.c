/*
 * rundata.c: reads a run directory for plotting: run.json (cJSON) for the
 * parameters, timeseries.csv, rho_y.npy, profile_h.csv, the list of
 * sigma_<t>.npy snapshots, and the .npy arrays the figures read on demand.
 *
 * Invariant: nothing read from a file is used before its shape has been
 * checked against run.json's nx, ny, nz (and rho_y's rows against the time
 * series), so a corrupt or foreign file gives an error, never an
 * out-of-bounds read.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "drumca/npy.h"
#include "drumca/run.h"
#include "io/text_file.h"
#include "plot_internal.h"

drumca_status plot_path(char *buf, size_t size, const char *dir,
                        const char *name, drumca_error *err) {
  const int n = snprintf(buf, size, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= size)
    return drumca_fail(err, DRUMCA_EINVAL, "path too long: %.60s.../%s", dir,
                       name);
  return DRUMCA_OK;
}

static bool file_absent(const char *path) {
  struct stat st;
  return stat(path, &st) != 0 && errno == ENOENT;
}

/* ------------------------------------------------------------------ npy -- */

static size_t dtype_size(drumca_npy_dtype dt) {
  switch (dt) {
  case DRUMCA_NPY_U8:
    return 1;
  case DRUMCA_NPY_F32:
    return 4;
  case DRUMCA_NPY_F64:
    return 8;
  }
  return 0;
}

/* Decodes one little-endian element. */
static double decode(drumca_npy_dtype dt, const unsigned char *p) {
  if (dt == DRUMCA_NPY_U8)
    return (double)p[0];
  if (dt == DRUMCA_NPY_F32) {
    uint32_t u = 0;
    for (int i = 3; i >= 0; i--)
      u = (u << 8) | p[i];
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
  }
  uint64_t u = 0;
  for (int i = 7; i >= 0; i--)
    u = (u << 8) | p[i];
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

static void shape_text(char *buf, size_t size, const size_t *shape, int ndim) {
  size_t n = 0;
  buf[0] = '\0';
  for (int i = 0; i < ndim && n < size; i++) {
    const int w = snprintf(buf + n, size - n, "%s%zu", i ? ", " : "", shape[i]);
    if (w < 0)
      break;
    n += (size_t)w;
  }
}

/* Reads nbytes of raw data from offset of path into a new buffer. */
static drumca_status read_raw(const char *path, size_t offset, size_t nbytes,
                              unsigned char **out, drumca_error *err) {
  *out = NULL;
  FILE *f = NULL;
  drumca_status st = drumca_open_regular(path, NULL, &f, err);
  if (st != DRUMCA_OK)
    return st;
  unsigned char *buf = malloc(nbytes > 0 ? nbytes : 1);
  if (buf == NULL)
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
  else if (fseek(f, (long)offset, SEEK_SET) != 0)
    st = drumca_fail(err, DRUMCA_EIO, "cannot seek in %s: %s", path,
                     strerror(errno));
  else if (fread(buf, 1, nbytes, f) != nbytes)
    st = ferror(f) ? drumca_fail(err, DRUMCA_EIO, "cannot read %s: %s", path,
                                 strerror(errno))
                   : drumca_fail(err, DRUMCA_EFORMAT, "%s: truncated", path);
  fclose(f);
  if (st != DRUMCA_OK) {
    free(buf);
    return st;
  }
  *out = buf;
  return DRUMCA_OK;
}

/* Reads the header of path and checks ndim and, where shape[i] != 0, each
 * dimension; the header's shape is returned in got. */
static drumca_status check_header(const char *path, int ndim,
                                  const size_t *shape, drumca_npy_dtype *dt,
                                  size_t got[4], size_t *offset,
                                  drumca_error *err) {
  int nd = 0;
  drumca_status st = drumca_npy_read_header(path, dt, got, &nd, offset, err);
  if (st != DRUMCA_OK)
    return st;
  bool ok = nd == ndim;
  for (int i = 0; ok && i < ndim; i++)
    ok = shape[i] == 0 || shape[i] == got[i];
  if (!ok) {
    char want[96], have[96];
    shape_text(want, sizeof want, shape, ndim);
    shape_text(have, sizeof have, got, nd);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: shape (%s), run.json implies (%s)", path, have,
                       want);
  }
  if (*offset > (size_t)1 << 30)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: bad header", path);
  return DRUMCA_OK;
}

drumca_status plot_read_npy(const char *path, int ndim, const size_t *shape,
                            double **out, bool *absent, drumca_error *err) {
  *out = NULL;
  if (absent != NULL) {
    *absent = file_absent(path);
    if (*absent)
      return DRUMCA_OK;
  }
  drumca_npy_dtype dt;
  size_t got[4] = {0, 0, 0, 0}, offset = 0;
  drumca_status st = check_header(path, ndim, shape, &dt, got, &offset, err);
  if (st != DRUMCA_OK)
    return st;
  size_t count = 1;
  for (int i = 0; i < ndim; i++) {
    if (got[i] != 0 && count > (size_t)PLOT_MAX_CELLS / got[i])
      return drumca_fail(err, DRUMCA_EFORMAT, "%s: array too large", path);
    count *= got[i];
  }
  const size_t esize = dtype_size(dt);
  unsigned char *raw = NULL;
  st = read_raw(path, offset, count * esize, &raw, err);
  if (st != DRUMCA_OK)
    return st;
  double *v = malloc((count > 0 ? count : 1) * sizeof *v);
  if (v == NULL) {
    free(raw);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
  }
  for (size_t i = 0; i < count; i++)
    v[i] = decode(dt, raw + i * esize);
  free(raw);
  *out = v;
  return DRUMCA_OK;
}

drumca_status plot_read_sigma(const drumca_plot_run *run, long t, uint8_t **out,
                              drumca_error *err) {
  *out = NULL;
  char name[64], path[PLOT_PATH_MAX];
  snprintf(name, sizeof name, "sigma_%ld.npy", t);
  drumca_status st = plot_path(path, sizeof path, run->dir, name, err);
  if (st != DRUMCA_OK)
    return st;
  const size_t shape[3] = {(size_t)run->nx, (size_t)run->ny, (size_t)run->nz};
  drumca_npy_dtype dt;
  size_t got[4] = {0, 0, 0, 0}, offset = 0;
  st = check_header(path, 3, shape, &dt, got, &offset, err);
  if (st != DRUMCA_OK)
    return st;
  if (dt != DRUMCA_NPY_U8)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: dtype is not uint8", path);
  const size_t cells = shape[0] * shape[1] * shape[2];
  unsigned char *raw = NULL;
  st = read_raw(path, offset, cells, &raw, err);
  if (st != DRUMCA_OK)
    return st;
  const size_t nz = shape[2];
  for (size_t col = 0; col < shape[0] * shape[1]; col++) {
    const unsigned char *c = raw + col * nz;
    bool ended = false;
    for (size_t z = 0; z < nz; z++) {
      if (c[z] > 2) {
        free(raw);
        return drumca_fail(err, DRUMCA_EFORMAT,
                           "%s: value %u at cell %zu (expected 0, 1 or 2)",
                           path, (unsigned)c[z], col * nz + z);
      }
      if (c[z] == 0)
        ended = true;
      else if (ended) {
        free(raw);
        return drumca_fail(err, DRUMCA_EFORMAT,
                           "%s: column (x=%zu, y=%zu) is not packed", path,
                           col / shape[1], col % shape[1]);
      }
    }
  }
  *out = raw;
  return DRUMCA_OK;
}

/* ------------------------------------------------------------- run.json -- */

static drumca_status json_int(const cJSON *o, const char *name, long lo,
                              long hi, long *out, const char *path,
                              drumca_error *err) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, name);
  if (!cJSON_IsNumber(v))
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: parameters.%s is missing or not a number", path,
                       name);
  const double d = v->valuedouble;
  if (!(d >= (double)lo && d <= (double)hi) || d != floor(d))
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: parameters.%s = %g is not an integer in %ld..%ld",
                       path, name, d, lo, hi);
  *out = (long)d;
  return DRUMCA_OK;
}

static double json_num(const cJSON *o, const char *name) {
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, name);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static drumca_status load_runjson(drumca_plot_run *run, drumca_error *err) {
  char path[PLOT_PATH_MAX];
  drumca_status st = plot_path(path, sizeof path, run->dir, "run.json", err);
  if (st != DRUMCA_OK)
    return st;
  if (file_absent(path))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "'%s' is not a drumca run directory (no run.json)",
                       run->dir);
  cJSON *root = NULL;
  st = drumca_read_json_file(path, &root, err);
  if (st != DRUMCA_OK)
    return st;
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  long nx = 0, ny = 0, nz = 0, steps = 0;
  if (!cJSON_IsObject(p))
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: no \"parameters\" object", path);
  if (st == DRUMCA_OK)
    st = json_int(p, "nx", 2, PLOT_MAX_SIDE, &nx, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "ny", 1, PLOT_MAX_SIDE, &ny, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "nz", 1, PLOT_MAX_SIDE, &nz, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "steps", 0, 1L << 52, &steps, path, err);
  if (st == DRUMCA_OK &&
      (double)nx * (double)ny * (double)nz > (double)PLOT_MAX_CELLS)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: %ld x %ld x %ld is too large",
                     path, nx, ny, nz);
  if (st == DRUMCA_OK && nx % 2 != 0)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: nx = %ld is odd", path, nx);
  if (st == DRUMCA_OK) {
    run->nx = (int)nx;
    run->ny = (int)ny;
    run->nz = (int)nz;
    run->steps = steps;
    run->faa = json_num(p, "faa");
    run->fab = json_num(p, "fab");
    run->fbb = json_num(p, "fbb");
    run->lambda = json_num(p, "lambda");
    const double r = json_num(p, "r");
    run->r = isfinite(r) ? (long)r : -1;
    const double af = json_num(p, "average-from");
    run->average_from = isfinite(af) ? (long)af : -1;
    const double done = json_num(root, "steps_done");
    run->steps_done = isfinite(done) ? (long)done : steps;
    snprintf(run->params, sizeof run->params,
             "%d×%d×%d   f#dAA#u = %g   f#dAB#u = %g   f#dBB#u = %g   "
             "r = %ld   λ = %g",
             run->nx, run->ny, run->nz, run->faa, run->fab, run->fbb, run->r,
             run->lambda);
  }
  cJSON_Delete(root);
  return st;
}

/* ------------------------------------------------------------- the rest -- */

static drumca_status load_timeseries(drumca_plot_run *run, drumca_error *err) {
  char path[PLOT_PATH_MAX];
  drumca_status st =
      plot_path(path, sizeof path, run->dir, "timeseries.csv", err);
  if (st != DRUMCA_OK)
    return st;
  if (file_absent(path))
    return drumca_fail(err, DRUMCA_EINVAL,
                       "'%s' has run.json but no timeseries.csv", run->dir);
  st = drumca_table_read_csv(path, &run->ts, err);
  if (st != DRUMCA_OK)
    return st;
  run->t = drumca_table_column(&run->ts, "t");
  if (run->t == NULL)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: no column 't'", path);
  run->ns = run->ts.nrows;
  for (size_t i = 0; i < run->ns; i++) {
    const double t = run->t[i];
    if (!(t >= 0 && t <= 4.5e15) || t != floor(t) ||
        (i > 0 && t < run->t[i - 1]))
      return drumca_fail(err, DRUMCA_EFORMAT,
                         "%s: row %zu: t = %g (expected whole steps in "
                         "increasing order)",
                         path, i + 1, t);
  }
  return DRUMCA_OK;
}

static drumca_status load_rho(drumca_plot_run *run, drumca_error *err) {
  char path[PLOT_PATH_MAX];
  drumca_status st = plot_path(path, sizeof path, run->dir, "rho_y.npy", err);
  if (st != DRUMCA_OK)
    return st;
  const size_t shape[2] = {0, (size_t)run->ny};
  bool absent = false;
  double *rho = NULL;
  st = plot_read_npy(path, 2, shape, &rho, &absent, err);
  if (st != DRUMCA_OK)
    return st;
  if (absent) {
    snprintf(run->rho_note, sizeof run->rho_note, "rho_y.npy not found");
    return DRUMCA_OK;
  }
  /* The rows: read the header again for the row count (plot_read_npy
   * checked it is consistent with the data). */
  drumca_npy_dtype dt;
  size_t got[4] = {0, 0, 0, 0}, offset = 0;
  int nd = 0;
  st = drumca_npy_read_header(path, &dt, got, &nd, &offset, err);
  if (st != DRUMCA_OK) {
    free(rho);
    return st;
  }
  /* Row i is sample i; a run stopped early may hold fewer rows than the
   * time series or the reverse, so only the common prefix is kept. */
  if (got[0] < run->ns)
    run->ns = got[0];
  run->rho_y = rho;
  if (run->ns == 0) {
    free(run->rho_y);
    run->rho_y = NULL;
    snprintf(run->rho_note, sizeof run->rho_note, "rho_y.npy has no rows");
  }
  for (size_t i = 0; run->rho_y != NULL && i < run->ns * (size_t)run->ny; i++)
    if (!(run->rho_y[i] >= 0.0 && run->rho_y[i] <= 1.0))
      return drumca_fail(err, DRUMCA_EFORMAT,
                         "%s: rho = %g at row %zu, y = %zu (not in [0, 1])",
                         path, run->rho_y[i], i / (size_t)run->ny,
                         i % (size_t)run->ny);
  return DRUMCA_OK;
}

static drumca_status load_profile(drumca_plot_run *run, drumca_error *err) {
  char path[PLOT_PATH_MAX];
  drumca_status st =
      plot_path(path, sizeof path, run->dir, "profile_h.csv", err);
  if (st != DRUMCA_OK)
    return st;
  if (file_absent(path)) {
    snprintf(run->profile_note, sizeof run->profile_note,
             "profile_h.csv not found");
    return DRUMCA_OK;
  }
  drumca_table t;
  st = drumca_table_read_csv(path, &t, err);
  if (st != DRUMCA_OK) {
    drumca_table_free(&t);
    return st;
  }
  const double *x = drumca_table_column(&t, "x");
  const double *h = drumca_table_column(&t, "h_mean");
  if (x == NULL || h == NULL)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: needs columns x and h_mean",
                     path);
  else if (t.nrows != (size_t)run->nx)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: %zu rows, run.json has nx = %d",
                     path, t.nrows, run->nx);
  for (size_t i = 0; st == DRUMCA_OK && i < t.nrows; i++)
    if (x[i] != (double)i || !(isnan(h[i]) || (h[i] >= 0 && h[i] <= run->nz)))
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: row %zu: x = %g, h_mean = %g (expected x = %zu, "
                       "0 <= h_mean <= nz)",
                       path, i + 1, x[i], h[i], i);
  if (st == DRUMCA_OK) {
    run->profile = malloc((size_t)run->nx * sizeof *run->profile);
    if (run->profile == NULL)
      st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
    else
      memcpy(run->profile, h, (size_t)run->nx * sizeof *run->profile);
  }
  drumca_table_free(&t);
  return st;
}

static int cmp_long(const void *a, const void *b) {
  const long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* sigma_<t>.npy as drumca names it -> t; -1 for any other name. */
static long snapshot_step(const char *name) {
  long t;
  return drumca_rundir_snapshot_step(name, &t) ? t : -1;
}

static drumca_status list_snapshots(drumca_plot_run *run, drumca_error *err) {
  DIR *d = opendir(run->dir);
  if (d == NULL)
    return drumca_fail(err, DRUMCA_EIO, "cannot list %s: %s", run->dir,
                       strerror(errno));
  size_t cap = 0;
  drumca_status st = DRUMCA_OK;
  for (struct dirent *e; st == DRUMCA_OK && (e = readdir(d)) != NULL;) {
    const long t = snapshot_step(e->d_name);
    if (t < 0)
      continue;
    if (run->nsnaps == cap) {
      cap = cap ? 2 * cap : 8;
      long *g = realloc(run->snaps, cap * sizeof *g);
      if (g == NULL) {
        st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
        break;
      }
      run->snaps = g;
    }
    run->snaps[run->nsnaps++] = t;
  }
  closedir(d);
  if (st == DRUMCA_OK && run->nsnaps > 1)
    qsort(run->snaps, run->nsnaps, sizeof *run->snaps, cmp_long);
  return st;
}

/* Reads every snapshot and every optional array present once, so that a
 * malformed file is reported before any figure is drawn. */
static drumca_status check_inputs(const drumca_plot_run *run,
                                  drumca_error *err) {
  for (size_t i = 0; i < run->nsnaps; i++) {
    uint8_t *sigma = NULL;
    const drumca_status st = plot_read_sigma(run, run->snaps[i], &sigma, err);
    free(sigma);
    if (st != DRUMCA_OK)
      return st;
  }
  static const char *const maps[] = {"rho_xy.npy", "h_xy.npy"};
  static const char *const fields[] = {"grad_h.npy", "flux_a.npy",
                                       "flux_b.npy"};
  const size_t map_shape[2] = {(size_t)run->nx, (size_t)run->ny};
  const size_t field_shape[3] = {2, (size_t)run->nx, (size_t)run->ny};
  for (size_t i = 0; i < 5; i++) {
    const bool is_map = i < 2;
    char path[PLOT_PATH_MAX];
    drumca_status st = plot_path(path, sizeof path, run->dir,
                                 is_map ? maps[i] : fields[i - 2], err);
    double *v = NULL;
    bool absent = false;
    if (st == DRUMCA_OK)
      st = plot_read_npy(path, is_map ? 2 : 3, is_map ? map_shape : field_shape,
                         &v, &absent, err);
    free(v);
    if (st != DRUMCA_OK)
      return st;
  }
  return DRUMCA_OK;
}

drumca_status drumca_plot_run_load(const char *dir, drumca_plot_run **out,
                                   drumca_error *err) {
  *out = NULL;
  struct stat sb;
  if (dir == NULL || stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
    return drumca_fail(err, DRUMCA_EINVAL, "run directory '%s' not found",
                       dir ? dir : "(null)");
  drumca_plot_run *run = calloc(1, sizeof *run);
  if (run == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  const int n = snprintf(run->dir, sizeof run->dir, "%s", dir);
  drumca_status st = DRUMCA_OK;
  if (n < 0 || (size_t)n >= sizeof run->dir - 64)
    st = drumca_fail(err, DRUMCA_EINVAL, "run directory path too long");
  if (st == DRUMCA_OK)
    st = load_runjson(run, err);
  if (st == DRUMCA_OK)
    st = load_timeseries(run, err);
  if (st == DRUMCA_OK)
    st = load_rho(run, err);
  if (st == DRUMCA_OK)
    st = load_profile(run, err);
  if (st == DRUMCA_OK)
    st = list_snapshots(run, err);
  if (st == DRUMCA_OK)
    st = check_inputs(run, err);
  if (st != DRUMCA_OK) {
    drumca_plot_run_free(run);
    return st;
  }
  *out = run;
  return DRUMCA_OK;
}

void drumca_plot_run_free(drumca_plot_run *run) {
  if (run == NULL)
    return;
  drumca_table_free(&run->ts);
  free(run->rho_y);
  free(run->profile);
  free(run->snaps);
  free(run);
}

const long *drumca_plot_run_snapshots(const drumca_plot_run *run, size_t *n) {
  *n = run->nsnaps;
  return run->snaps;
}

size_t drumca_plot_run_samples(const drumca_plot_run *run) { return run->ns; }

long drumca_plot_run_sample_t(const drumca_plot_run *run, size_t i) {
  return i < run->ns ? (long)run->t[i] : -1;
}
