/*
 * rundir_read.c: the one reader of a run directory (rundir_read.h).
 *
 * Invariant: every file this reader opens itself (the data of the .npy
 * arrays) is opened by open_for_read; run.json and the CSV tables are read
 * by text_file.h's reader and the .npy headers by npy.h's. No size read
 * from a file is used before it is checked against the caller's.
 */
#define _POSIX_C_SOURCE 200809L
#include "io/rundir_read.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/text_file.h"

drumca_status drumca_rundir_path(char *buf, size_t size, const char *dir,
                                 const char *name, drumca_error *err) {
  const int n = snprintf(buf, size, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= size)
    return drumca_fail(err, DRUMCA_EINVAL, "path too long: %.60s.../%s", dir,
                       name);
  return DRUMCA_OK;
}

/* The one place this reader opens a file. */
static drumca_status open_for_read(const char *path, FILE **out,
                                   drumca_error *err) {
  return drumca_open_regular(path, NULL, out, err);
}

static bool file_absent(const char *path) {
  struct stat st;
  return stat(path, &st) != 0 && errno == ENOENT;
}

/* Joins dir/name into path and settles a missing file: *gone is true when
 * the caller is to return at once (with the status returned): the file is
 * missing and either absent is set, or the missing file is the error that
 * `required` (a file that makes dir a run directory) gives. */
static drumca_status locate(char path[DRUMCA_RUNDIR_PATH_MAX], const char *dir,
                            const char *name, bool required, bool *absent,
                            bool *gone, drumca_error *err) {
  *gone = false;
  if (absent != NULL)
    *absent = false;
  drumca_status st =
      drumca_rundir_path(path, DRUMCA_RUNDIR_PATH_MAX, dir, name, err);
  if (st != DRUMCA_OK) {
    *gone = true;
    return st;
  }
  if ((absent == NULL && !required) || !file_absent(path))
    return DRUMCA_OK;
  *gone = true;
  if (absent != NULL) {
    *absent = true;
    return DRUMCA_OK;
  }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "'%s' is not a drumca run directory (no %s)", dir, name);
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

static long json_long(const cJSON *o, const char *name) {
  const double d = json_num(o, name);
  return isfinite(d) ? (long)d : -1;
}

drumca_status drumca_rundir_read_info(const char *dir, drumca_rundir_info *info,
                                      drumca_error *err) {
  memset(info, 0, sizeof *info);
  char path[DRUMCA_RUNDIR_PATH_MAX];
  bool gone = false;
  drumca_status st = locate(path, dir, "run.json", true, NULL, &gone, err);
  if (gone)
    return st;
  cJSON *root = NULL;
  st = drumca_read_json_file(path, &root, err);
  if (st != DRUMCA_OK)
    return st;
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  long nx = 0, ny = 0, nz = 0, steps = 0;
  if (!cJSON_IsObject(p))
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: no \"parameters\" object", path);
  if (st == DRUMCA_OK)
    st = json_int(p, "nx", 2, DRUMCA_RUNDIR_MAX_SIDE, &nx, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "ny", 1, DRUMCA_RUNDIR_MAX_SIDE, &ny, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "nz", 1, DRUMCA_RUNDIR_MAX_SIDE, &nz, path, err);
  if (st == DRUMCA_OK)
    st = json_int(p, "steps", 0, 1L << 52, &steps, path, err);
  if (st == DRUMCA_OK &&
      (double)nx * (double)ny * (double)nz > (double)DRUMCA_RUNDIR_MAX_CELLS)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: %ld x %ld x %ld is too large",
                     path, nx, ny, nz);
  if (st == DRUMCA_OK && nx % 2 != 0)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: nx = %ld is odd", path, nx);
  if (st == DRUMCA_OK) {
    info->nx = (int)nx;
    info->ny = (int)ny;
    info->nz = (int)nz;
    info->steps = steps;
    info->steps_done = json_long(root, "steps_done");
    info->r = json_long(p, "r");
    info->h0 = json_long(p, "h0");
    info->average_from = json_long(p, "average-from");
    info->faa = json_num(p, "faa");
    info->fab = json_num(p, "fab");
    info->fbb = json_num(p, "fbb");
    info->lambda = json_num(p, "lambda");
    info->fill = json_num(p, "fill");
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(root, "status");
    snprintf(info->status, sizeof info->status, "%s",
             cJSON_IsString(s) ? s->valuestring : "unknown");
  }
  cJSON_Delete(root);
  return st;
}

drumca_status drumca_rundir_read_json(const char *dir, char **text, size_t *len,
                                      bool *absent, drumca_error *err) {
  *text = NULL;
  *len = 0;
  char path[DRUMCA_RUNDIR_PATH_MAX];
  bool gone = false;
  drumca_status st = locate(path, dir, "run.json", true, absent, &gone, err);
  if (gone)
    return st;
  char *buf = NULL;
  size_t n = 0;
  st = drumca_read_text_file(path, &buf, &n, err);
  if (st != DRUMCA_OK)
    return st;
  cJSON *root = cJSON_ParseWithLength(buf, n);
  if (root == NULL)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: not valid JSON", path);
  else if (!cJSON_IsObject(root))
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: not a JSON object", path);
  cJSON_Delete(root);
  if (st != DRUMCA_OK) {
    free(buf);
    return st;
  }
  *text = buf;
  *len = n;
  return DRUMCA_OK;
}

/* --------------------------------------------------------------- tables -- */

static drumca_status read_table(const char *dir, const char *name,
                                bool required, drumca_table *t, bool *absent,
                                char path[DRUMCA_RUNDIR_PATH_MAX],
                                drumca_error *err) {
  memset(t, 0, sizeof *t);
  bool gone = false;
  drumca_status st = locate(path, dir, name, required, absent, &gone, err);
  if (gone)
    return st;
  return drumca_table_read_csv(path, t, err);
}

drumca_status drumca_rundir_read_table(const char *dir, const char *name,
                                       drumca_table *t, bool *absent,
                                       drumca_error *err) {
  char path[DRUMCA_RUNDIR_PATH_MAX];
  return read_table(dir, name, false, t, absent, path, err);
}

drumca_status drumca_rundir_read_timeseries(const char *dir, drumca_table *t,
                                            bool *absent, drumca_error *err) {
  char path[DRUMCA_RUNDIR_PATH_MAX];
  drumca_status st =
      read_table(dir, "timeseries.csv", true, t, absent, path, err);
  if (st != DRUMCA_OK || t->names == NULL)
    return st;
  const double *tt = drumca_table_column(t, "t");
  if (tt == NULL)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: no column 't'", path);
  for (size_t i = 0; st == DRUMCA_OK && i < t->nrows; i++)
    if (!(tt[i] >= 0 && tt[i] <= 4.5e15) || tt[i] != floor(tt[i]) ||
        (i > 0 && tt[i] < tt[i - 1]))
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: row %zu: t = %g (expected whole steps in "
                       "increasing order)",
                       path, i + 1, tt[i]);
  if (st != DRUMCA_OK)
    drumca_table_free(t);
  return st;
}

drumca_status drumca_rundir_read_profile(const char *dir, int nx, int nz,
                                         double **h, bool *absent,
                                         drumca_error *err) {
  *h = NULL;
  char path[DRUMCA_RUNDIR_PATH_MAX];
  drumca_table t;
  drumca_status st =
      read_table(dir, "profile_h.csv", false, &t, absent, path, err);
  if (st != DRUMCA_OK || t.names == NULL) {
    drumca_table_free(&t);
    return st;
  }
  const double *x = drumca_table_column(&t, "x");
  const double *hm = drumca_table_column(&t, "h_mean");
  if (x == NULL || hm == NULL)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: needs columns x and h_mean",
                     path);
  else if (t.nrows != 0 && t.nrows != (size_t)nx)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: %zu rows, run.json has nx = %d",
                     path, t.nrows, nx);
  for (size_t i = 0; st == DRUMCA_OK && i < t.nrows; i++)
    if (x[i] != (double)i || !(isnan(hm[i]) || (hm[i] >= 0 && hm[i] <= nz)))
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: row %zu: x = %g, h_mean = %g (expected x = %zu, "
                       "0 <= h_mean <= nz)",
                       path, i + 1, x[i], hm[i], i);
  if (st == DRUMCA_OK && t.nrows > 0) {
    *h = malloc((size_t)nx * sizeof **h);
    if (*h == NULL)
      st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
    else
      memcpy(*h, hm, (size_t)nx * sizeof **h);
  }
  drumca_table_free(&t);
  return st;
}

/* ------------------------------------------------------------------ npy -- */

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
  drumca_status st = open_for_read(path, &f, err);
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

/* Reads the header of path and checks, when ndim > 0, its dimensions and,
 * where want[i] != 0, each size; the header's shape into a. */
static drumca_status check_header(const char *path, int ndim,
                                  const size_t *want, drumca_rundir_array *a,
                                  size_t *offset, drumca_error *err) {
  drumca_status st =
      drumca_npy_read_header(path, &a->dtype, a->shape, &a->ndim, offset, err);
  if (st != DRUMCA_OK)
    return st;
  bool ok = ndim <= 0 || a->ndim == ndim;
  for (int i = 0; ok && ndim > 0 && i < ndim; i++)
    ok = want == NULL || want[i] == 0 || want[i] == a->shape[i];
  if (!ok) {
    char need[96], have[96];
    shape_text(need, sizeof need, want, want != NULL ? ndim : 0);
    shape_text(have, sizeof have, a->shape, a->ndim);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: shape (%s), run.json implies (%s)", path, have,
                       need);
  }
  if (*offset > (size_t)1 << 30)
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: bad header", path);
  a->count = 1;
  for (int i = 0; i < a->ndim; i++) {
    if (a->shape[i] != 0 &&
        a->count > (size_t)DRUMCA_RUNDIR_MAX_CELLS / a->shape[i])
      return drumca_fail(err, DRUMCA_EFORMAT, "%s: array too large", path);
    a->count *= a->shape[i];
  }
  return DRUMCA_OK;
}

/* Decodes count little-endian elements of raw into host order, in place. */
static void decode(drumca_rundir_array *a) {
  unsigned char *p = a->data;
  if (a->dtype == DRUMCA_NPY_F32) {
    float *v = a->data;
    for (size_t i = 0; i < a->count; i++, p += 4) {
      const uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 |
                         (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
      memcpy(&v[i], &u, sizeof v[i]);
    }
  } else if (a->dtype == DRUMCA_NPY_F64) {
    double *v = a->data;
    for (size_t i = 0; i < a->count; i++, p += 8) {
      uint64_t u = 0;
      for (int b = 7; b >= 0; b--)
        u = u << 8 | p[b];
      memcpy(&v[i], &u, sizeof v[i]);
    }
  }
}

drumca_status drumca_rundir_read_array(const char *dir, const char *name,
                                       int ndim, const size_t *want,
                                       drumca_rundir_array *out, bool *absent,
                                       drumca_error *err) {
  memset(out, 0, sizeof *out);
  char path[DRUMCA_RUNDIR_PATH_MAX];
  bool gone = false;
  drumca_status st = locate(path, dir, name, false, absent, &gone, err);
  if (gone)
    return st;
  drumca_rundir_array a;
  memset(&a, 0, sizeof a);
  size_t offset = 0;
  st = check_header(path, ndim, want, &a, &offset, err);
  unsigned char *raw = NULL;
  if (st == DRUMCA_OK)
    st = read_raw(path, offset, a.count * drumca_npy_itemsize(a.dtype), &raw,
                  err);
  if (st != DRUMCA_OK)
    return st;
  a.data = raw;
  decode(&a);
  *out = a;
  return DRUMCA_OK;
}

void drumca_rundir_array_free(drumca_rundir_array *a) {
  if (a == NULL)
    return;
  free(a->data);
  memset(a, 0, sizeof *a);
}

/* The elements of a as a new array of doubles (*out, the caller frees). */
static drumca_status to_doubles(const drumca_rundir_array *a, double **out,
                                const char *name, drumca_error *err) {
  double *v = malloc((a->count > 0 ? a->count : 1) * sizeof *v);
  if (v == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", name);
  for (size_t i = 0; i < a->count; i++)
    v[i] = a->dtype == DRUMCA_NPY_U8    ? (double)((const uint8_t *)a->data)[i]
           : a->dtype == DRUMCA_NPY_F32 ? (double)((const float *)a->data)[i]
                                        : ((const double *)a->data)[i];
  *out = v;
  return DRUMCA_OK;
}

/* Reads dir/name of exactly ndim dimensions of the sizes want (0: any) into
 * new doubles, and its shape into shape (may be NULL). */
static drumca_status read_doubles(const char *dir, const char *name, int ndim,
                                  const size_t *want, double **out,
                                  size_t *shape, bool *absent,
                                  drumca_error *err) {
  *out = NULL;
  drumca_rundir_array a;
  drumca_status st =
      drumca_rundir_read_array(dir, name, ndim, want, &a, absent, err);
  if (st == DRUMCA_OK && a.data != NULL) {
    st = to_doubles(&a, out, name, err);
    if (shape != NULL)
      memcpy(shape, a.shape, (size_t)ndim * sizeof *shape);
  }
  drumca_rundir_array_free(&a);
  return st;
}

drumca_status drumca_rundir_read_rho(const char *dir, int ny, double **rho,
                                     size_t *rows, bool *absent,
                                     drumca_error *err) {
  *rows = 0;
  const size_t want[2] = {0, (size_t)ny}, n = (size_t)ny;
  size_t shape[2] = {0, 0};
  drumca_status st =
      read_doubles(dir, "rho_y.npy", 2, want, rho, shape, absent, err);
  if (st != DRUMCA_OK || *rho == NULL)
    return st;
  for (size_t i = 0; i < shape[0] * n; i++)
    if (!((*rho)[i] >= 0.0 && (*rho)[i] <= 1.0)) {
      char path[DRUMCA_RUNDIR_PATH_MAX];
      drumca_rundir_path(path, sizeof path, dir, "rho_y.npy", err);
      st = drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: rho = %g at row %zu, y = %zu (not in [0, 1])", path,
                       (*rho)[i], i / n, i % n);
      free(*rho);
      *rho = NULL;
      return st;
    }
  *rows = shape[0];
  return DRUMCA_OK;
}

const char *drumca_rundir_map_file(drumca_rundir_map map) {
  static const char *const files[DRUMCA_MAP_COUNT] = {
      "rho_xy.npy", "h_xy.npy", "grad_h.npy", "flux_a.npy", "flux_b.npy"};
  return (unsigned)map < (unsigned)DRUMCA_MAP_COUNT ? files[map] : NULL;
}

drumca_status drumca_rundir_read_map(const char *dir, drumca_rundir_map map,
                                     int nx, int ny, double **out, bool *absent,
                                     drumca_error *err) {
  *out = NULL;
  const char *name = drumca_rundir_map_file(map);
  if (name == NULL)
    return drumca_fail(err, DRUMCA_EINVAL, "no such map: %d", (int)map);
  const size_t field[3] = {2, (size_t)nx, (size_t)ny};
  const bool vector = map >= DRUMCA_MAP_GRAD_H;
  return read_doubles(dir, name, vector ? 3 : 2, vector ? field : field + 1,
                      out, NULL, absent, err);
}

/* ------------------------------------------------------------ snapshots -- */

static int cmp_long(const void *a, const void *b) {
  const long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

long drumca_snapshot_name_step(const char *name) {
  if (strncmp(name, "sigma_", 6) != 0)
    return -1;
  const char *p = name + 6;
  if (*p < '0' || *p > '9' || (p[0] == '0' && p[1] != '.'))
    return -1;
  long t = 0;
  for (; *p >= '0' && *p <= '9'; p++) {
    const int d = *p - '0';
    if (t > (LONG_MAX - d) / 10)
      return -1;
    t = t * 10 + d;
  }
  return strcmp(p, ".npy") == 0 ? t : -1;
}

drumca_status drumca_rundir_snapshots(const char *dir, long **steps, size_t *n,
                                      drumca_error *err) {
  *steps = NULL;
  *n = 0;
  DIR *d = opendir(dir);
  if (d == NULL)
    return drumca_fail(err, DRUMCA_EIO, "cannot list %s: %s", dir,
                       strerror(errno));
  long *v = NULL;
  size_t count = 0, cap = 0;
  drumca_status st = DRUMCA_OK;
  errno = 0;
  for (struct dirent *e; st == DRUMCA_OK && (e = readdir(d)) != NULL;
       errno = 0) {
    const long t = drumca_snapshot_name_step(e->d_name);
    if (t < 0)
      continue;
    if (count == cap) {
      cap = cap ? 2 * cap : 8;
      long *g = realloc(v, cap * sizeof *g);
      if (g == NULL) {
        st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
        break;
      }
      v = g;
    }
    v[count++] = t;
  }
  if (st == DRUMCA_OK && errno != 0)
    st = drumca_fail(err, DRUMCA_EIO, "cannot list %s: %s", dir,
                     strerror(errno));
  closedir(d);
  if (st != DRUMCA_OK) {
    free(v);
    return st;
  }
  if (count > 1)
    qsort(v, count, sizeof *v, cmp_long);
  *steps = v;
  *n = count;
  return DRUMCA_OK;
}

drumca_status drumca_rundir_read_snapshot(const char *dir, long t,
                                          const size_t *want, uint8_t **out,
                                          size_t shape[3], bool *absent,
                                          drumca_error *err) {
  *out = NULL;
  memset(shape, 0, 3 * sizeof *shape);
  char name[64], path[DRUMCA_RUNDIR_PATH_MAX];
  snprintf(name, sizeof name, "sigma_%ld.npy", t);
  drumca_status st = drumca_rundir_path(path, sizeof path, dir, name, err);
  drumca_rundir_array a;
  memset(&a, 0, sizeof a);
  if (st == DRUMCA_OK)
    st = drumca_rundir_read_array(dir, name, 3, want, &a, absent, err);
  if (st != DRUMCA_OK || a.data == NULL)
    return st;
  if (a.dtype != DRUMCA_NPY_U8)
    st = drumca_fail(err, DRUMCA_EFORMAT, "%s: dtype is not uint8", path);
  const unsigned char *raw = a.data;
  const size_t nz = a.shape[2];
  for (size_t col = 0; st == DRUMCA_OK && col < a.shape[0] * a.shape[1];
       col++) {
    const unsigned char *c = raw + col * nz;
    bool ended = false;
    for (size_t z = 0; st == DRUMCA_OK && z < nz; z++) {
      if (c[z] > 2)
        st = drumca_fail(err, DRUMCA_EFORMAT,
                         "%s: value %u at cell %zu (expected 0, 1 or 2)", path,
                         (unsigned)c[z], col * nz + z);
      else if (c[z] == 0)
        ended = true;
      else if (ended)
        st = drumca_fail(err, DRUMCA_EFORMAT,
                         "%s: column (x=%zu, y=%zu) is not packed", path,
                         col / a.shape[1], col % a.shape[1]);
    }
  }
  if (st != DRUMCA_OK) {
    drumca_rundir_array_free(&a);
    return st;
  }
  memcpy(shape, a.shape, 3 * sizeof *shape);
  *out = a.data;
  return DRUMCA_OK;
}
