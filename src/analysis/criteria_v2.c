/*
 * criteria_v2.c: criteria version 2's single-run measurements
 * (criteria_v2.h, docs/criteria.md "Version 2"): the series V2 picks its
 * times from, claim 5's three alignments and claim 3's obstruction.
 *
 * Invariant: every reading reuses version 1's computation where V2 names
 * one (C6's <k> and windows, C2's clean fraction, C5's Pearson, C3's face
 * fraction, C1's sandwich), so that the two versions cannot drift apart on
 * the same files; drumca_v2_load frees everything it allocated on every
 * path, and on failure leaves *out with nothing to free.
 */
#define _POSIX_C_SOURCE 200809L
#include "analysis/criteria_v2.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/criteria.h"
#include "analysis/growth_fit.h"
#include "io/rundir_read.h"
#include "io/table.h"

/* ----------------------------------------------------------- the series -- */

long drumca_v2_nearest(const drumca_v2 *v, double T) {
  if (v->n == 0)
    return -1;
  size_t lo, hi;
  drumca_crit_window(v->t, v->n, T, 1, &lo, &hi);
  return (long)lo;
}

double drumca_v2_onset(const drumca_v2 *v, double U) {
  for (size_t i = 0; i < v->n; i++)
    if (v->axial[i] >= U)
      return v->t[i];
  return NAN;
}

/* The mean of the finite x[lo..hi]; NaN when none is. */
static double mean_finite(const double *x, size_t lo, size_t hi) {
  double s = 0.0;
  size_t m = 0;
  for (size_t i = lo; i <= hi; i++)
    if (isfinite(x[i])) {
      s += x[i];
      m++;
    }
  return m > 0 ? s / (double)m : NAN;
}

double drumca_v2_window_mean(const drumca_v2 *v, const double *x, double T) {
  if (v->n == 0)
    return NAN;
  size_t lo, hi;
  drumca_crit_window(v->t, v->n, T, DRUMCA_V2_WINDOW, &lo, &hi);
  return mean_finite(x, lo, hi);
}

double drumca_v2_window_noise(const drumca_v2 *v, const double *x) {
  const size_t w = DRUMCA_V2_WINDOW;
  if (v->n < 2 * w)
    return NAN;
  const double late = mean_finite(x, v->n - w, v->n - 1);
  const double before = mean_finite(x, v->n - 2 * w, v->n - w - 1);
  /* A zero mean (no wavenumber at all) has no relative change. */
  return before != 0.0 ? 1.0 - late / before : NAN;
}

/* ------------------------------------------------------- claim 5 maps -- */

/* The least-squares slope of y on x over the columns O1's Pearson uses
 * (use[i], both finite); NaN when fewer than 3 or x is constant. */
static double slope_of(const double *y, const double *x,
                       const unsigned char *use, size_t n) {
  double sx = 0.0, sy = 0.0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (use[i] && isfinite(x[i]) && isfinite(y[i])) {
      sx += x[i];
      sy += y[i];
      m++;
    }
  if (m < 3)
    return NAN;
  const double mx = sx / (double)m, my = sy / (double)m;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; i++)
    if (use[i] && isfinite(x[i]) && isfinite(y[i])) {
      sxx += (x[i] - mx) * (x[i] - mx);
      sxy += (x[i] - mx) * (y[i] - my);
    }
  return sxx > 0.0 ? sxy / sxx : NAN;
}

drumca_v2_align drumca_v2_align_of(const double *grad, const double *flux,
                                   const double *h_xy, int nx, int ny) {
  drumca_v2_align a = {NAN, NAN, 0, NAN, NAN};
  const size_t cols = (size_t)nx * (size_t)ny;
  /* calloc, not malloc: GCC's -Wmaybe-uninitialized cannot see that the
   * loops below set every element that is read. */
  unsigned char *use = calloc(cols, 1);
  double *g = calloc(2 * cols, sizeof *g);
  if (use == NULL || g == NULL) {
    free(use);
    free(g);
    return a;
  }
  for (size_t i = 0; i < cols; i++)
    use[i] = h_xy[i] >= 1.0;
  for (size_t i = 0; i < 2 * cols; i++)
    g[i] = -grad[i];
  const double *j1 = flux + cols, *g1 = g + cols;

  /* O1 and the slope: version 1's columns, version 1's Pearson. */
  a.pooled = drumca_crit_pearson(j1, g1, use, cols);
  a.slope = slope_of(j1, g1, use, cols);

  /* O2: a row with fewer than half its columns occupied correlates a few
   * columns at the drum's ends, not a cross-drum row. A row whose
   * correlation is undefined (constant flux or gradient) is not averaged. */
  double sum = 0.0;
  for (int x = 0; x < nx; x++) {
    const size_t r = (size_t)x * (size_t)ny;
    int occupied = 0;
    for (int y = 0; y < ny; y++)
      occupied += use[r + (size_t)y];
    if (2 * occupied < ny)
      continue;
    const double c = drumca_crit_pearson(j1 + r, g1 + r, use + r, (size_t)ny);
    if (isnan(c))
      continue;
    sum += c;
    a.rows++;
  }
  a.per_row = a.rows > 0 ? sum / a.rows : NAN;

  /* O3: the axial components weighted so that they, not only the
   * cross-drum ones, decide the cosine (V2.6). */
  const double w = DRUMCA_V2_AXIAL_WEIGHT;
  double jg = 0.0, jj = 0.0, gg = 0.0;
  for (size_t i = 0; i < cols; i++) {
    const double j0 = flux[i], jy = w * j1[i], g0 = g[i], gy = w * g1[i];
    if (!use[i] || !isfinite(j0) || !isfinite(jy) || !isfinite(g0) ||
        !isfinite(gy))
      continue;
    jg += j0 * g0 + jy * gy;
    jj += j0 * j0 + jy * jy;
    gg += g0 * g0 + gy * gy;
  }
  a.cosine = jj > 0.0 && gg > 0.0 ? jg / sqrt(jj * gg) : NAN;
  free(use);
  free(g);
  return a;
}

/* ------------------------------------------------------ claim 3 faces -- */

/* Grains and B grains of column (x, y), packed from z = 0. */
static void column_counts(const unsigned char *sigma, int ny, int nz, int x,
                          int y, int *n, int *b) {
  const unsigned char *c =
      sigma + ((size_t)x * (size_t)ny + (size_t)y) * (size_t)nz;
  *n = *b = 0;
  for (int z = 0; z < nz; z++) {
    *n += c[z] != 0;
    *b += c[z] == 2;
  }
}

drumca_v2_face drumca_v2_face_of(const unsigned char *sigma, int nx, int ny,
                                 int nz, const double *rho, double lo,
                                 double hi) {
  drumca_v2_face f = {0, NAN, NAN, NAN, NAN, NAN, NAN};
  long face_n = 0, face_b = 0, foot_n = 0, foot_b = 0, bottoms = 0,
       bottom_b = 0, empty = 0;
  for (int y = 0; y < ny; y++) {
    if (!(rho[y] >= lo && rho[y] <= hi))
      continue;
    f.slices++;
    int n, b;
    column_counts(sigma, ny, nz, 0, y, &n, &b);
    face_n += n;
    face_b += b;
    column_counts(sigma, ny, nz, nx - 1, y, &n, &b);
    foot_n += n;
    foot_b += b;
    empty += n == 0;
    if (n > 0) {
      bottoms++;
      bottom_b +=
          sigma[((size_t)(nx - 1) * (size_t)ny + (size_t)y) * (size_t)nz] == 2;
    }
  }
  if (f.slices == 0)
    return f;
  /* Columns are packed: a column's grains are its height. */
  f.face_h = (double)face_n / f.slices;
  f.face_b = face_n > 0 ? (double)face_b / (double)face_n : NAN;
  f.foot_h = (double)foot_n / f.slices;
  f.foot_empty = (double)empty / f.slices;
  f.foot_b = foot_n > 0 ? (double)foot_b / (double)foot_n : NAN;
  f.foot_bottom_b = bottoms > 0 ? (double)bottom_b / (double)bottoms : NAN;
  return f;
}

/* ------------------------------------------------------------ one run -- */

static const drumca_v2_face no_face = {0, NAN, NAN, NAN, NAN, NAN, NAN};

static void snapshot_none(drumca_v2_snapshot *s) {
  s->t = -1;
  s->band_fraction = NAN;
  s->b_rich = s->a_rich = no_face;
  s->sandwich_margin = NAN;
}

/* The readings of sigma_<t>.npy; rho(y) is the snapshot's own (B over the
 * grains of slice y), NaN for an empty slice so that it is in no class. */
static drumca_status load_snapshot(const char *dir, int nx, int ny, int nz,
                                   long t, drumca_v2_snapshot *s,
                                   drumca_error *err) {
  const size_t want[3] = {(size_t)nx, (size_t)ny, (size_t)nz};
  size_t shape[3];
  uint8_t *sigma = NULL;
  drumca_status st =
      drumca_rundir_read_snapshot(dir, t, want, &sigma, shape, NULL, err);
  if (st != DRUMCA_OK)
    return st;
  double *rho = malloc((size_t)ny * sizeof *rho);
  double *phi = malloc((size_t)nx * sizeof *phi);
  long *count = malloc((size_t)nx * sizeof *count);
  if (rho == NULL || phi == NULL || count == NULL) {
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  } else {
    for (int y = 0; y < ny; y++) {
      long n = 0, b = 0;
      for (int x = 0; x < nx; x++) {
        int cn, cb;
        column_counts(sigma, ny, nz, x, y, &cn, &cb);
        n += cn;
        b += cb;
      }
      rho[y] = n > 0 ? (double)b / (double)n : NAN;
    }
    s->t = t;
    s->band_fraction = drumca_crit_face_band_fraction(sigma, nx, ny, nz, 0);
    s->b_rich =
        drumca_v2_face_of(sigma, nx, ny, nz, rho, DRUMCA_V2_B_RICH, INFINITY);
    s->a_rich =
        drumca_v2_face_of(sigma, nx, ny, nz, rho, -INFINITY, DRUMCA_V2_A_RICH);
    drumca_crit_slab_phi(sigma, nx, ny, nz, phi, count);
    s->sandwich_margin = drumca_crit_sandwich(phi, count, nx, ny).margin;
  }
  free(rho);
  free(phi);
  free(count);
  free(sigma);
  return st;
}

static drumca_status load_snapshots(const char *dir, drumca_v2 *v, int nz,
                                    drumca_error *err) {
  long *steps = NULL;
  size_t n = 0;
  drumca_status st = drumca_rundir_snapshots(dir, &steps, &n, err);
  if (st != DRUMCA_OK)
    return st;
  bool has100 = false;
  for (size_t i = 0; i < n; i++)
    has100 |= steps[i] == DRUMCA_CRIT_RADIAL_T;
  const long last = n > 0 ? steps[n - 1] : -1;
  free(steps);
  if (has100)
    st = load_snapshot(dir, v->nx, v->ny, nz, DRUMCA_CRIT_RADIAL_T, &v->at100,
                       err);
  if (st == DRUMCA_OK && last >= 0) {
    if (has100 && last == DRUMCA_CRIT_RADIAL_T)
      v->last = v->at100;
    else
      st = load_snapshot(dir, v->nx, v->ny, nz, last, &v->last, err);
  }
  return st;
}

static bool any_nan(const double *x, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (isnan(x[i]))
      return true;
  return false;
}

/* Claim 5 from grad_h, flux_a, flux_b and h_xy, when all four are there
 * and hold no NaN (a map of a run without averages), as version 1. */
static drumca_status load_maps(const char *dir, drumca_v2 *v,
                               drumca_error *err) {
  static const drumca_rundir_map maps[4] = {
      DRUMCA_MAP_GRAD_H, DRUMCA_MAP_FLUX_A, DRUMCA_MAP_FLUX_B, DRUMCA_MAP_H_XY};
  double *arr[4] = {NULL, NULL, NULL, NULL};
  const size_t cols = (size_t)v->nx * (size_t)v->ny;
  drumca_status st = DRUMCA_OK;
  bool all = true;
  for (int i = 0; i < 4 && st == DRUMCA_OK && all; i++) {
    bool absent = false;
    st = drumca_rundir_read_map(dir, maps[i], v->nx, v->ny, &arr[i], &absent,
                                err);
    if (absent || (st == DRUMCA_OK && any_nan(arr[i], i < 3 ? 2 * cols : cols)))
      all = false;
  }
  if (st == DRUMCA_OK && all) {
    v->align_a = drumca_v2_align_of(arr[0], arr[1], arr[3], v->nx, v->ny);
    v->align_b = drumca_v2_align_of(arr[0], arr[2], arr[3], v->nx, v->ny);
    v->maps_measured = true;
  }
  for (int i = 0; i < 4; i++)
    free(arr[i]);
  return st;
}

/* The series of timeseries.csv and, with rho_y.npy, the clean fraction and
 * <k> of each sample. */
static drumca_status load_series(const char *dir, drumca_v2 *v,
                                 drumca_error *err) {
  drumca_table ts;
  drumca_status st = drumca_rundir_read_timeseries(dir, &ts, NULL, err);
  if (st != DRUMCA_OK)
    return st;
  const double *col[4] = {drumca_table_column(&ts, "t"),
                          drumca_table_column(&ts, "radial_index"),
                          drumca_table_column(&ts, "axial_index"),
                          drumca_table_column(&ts, "k_star")};
  char path[DRUMCA_RUNDIR_PATH_MAX];
  if (col[1] == NULL || col[2] == NULL || col[3] == NULL || ts.nrows == 0) {
    drumca_table_free(&ts);
    drumca_rundir_path(path, sizeof path, dir, "timeseries.csv", err);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: no samples, or a column of t, radial_index, "
                       "axial_index, k_star is missing",
                       path);
  }
  const size_t n = ts.nrows;
  double *rho = NULL;
  size_t rows = 0;
  bool absent = false;
  st = drumca_rundir_read_rho(dir, v->ny, &rho, &rows, &absent, err);
  if (st == DRUMCA_OK && !absent && rows != n) {
    drumca_rundir_path(path, sizeof path, dir, "rho_y.npy", err);
    st = drumca_fail(err, DRUMCA_EFORMAT,
                     "%s: %zu rows, timeseries.csv has %zu", path, rows, n);
  }
  double **arr[6] = {&v->t,     &v->radial, &v->axial,
                     &v->kstar, &v->clean,  &v->kmean};
  for (int a = 0; a < 6 && st == DRUMCA_OK; a++) {
    *arr[a] = malloc(n * sizeof **arr[a]);
    if (*arr[a] == NULL)
      st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  }
  if (st == DRUMCA_OK) {
    v->n = n;
    for (int a = 0; a < 4; a++)
      memcpy(*arr[a], col[a], n * sizeof *col[a]);
    if (rho != NULL) {
      for (size_t i = 0; i < n; i++)
        v->clean[i] =
            drumca_crit_clean_fraction(rho + i * (size_t)v->ny, v->ny);
      st = drumca_mean_wavenumbers(rho, n, v->ny, v->kmean, err);
    } else {
      for (size_t i = 0; i < n; i++)
        v->clean[i] = v->kmean[i] = NAN;
    }
  }
  free(rho);
  drumca_table_free(&ts);
  return st;
}

void drumca_v2_free(drumca_v2 *v) {
  if (v == NULL)
    return;
  free(v->t);
  free(v->radial);
  free(v->axial);
  free(v->kstar);
  free(v->clean);
  free(v->kmean);
  v->t = v->radial = v->axial = v->kstar = v->clean = v->kmean = NULL;
  v->n = 0;
}

drumca_status drumca_v2_load(const char *dir, drumca_v2 *out,
                             drumca_error *err) {
  drumca_v2 *v = out;
  memset(v, 0, sizeof *v);
  const drumca_v2_align none = {NAN, NAN, 0, NAN, NAN};
  v->align_a = v->align_b = none;
  snapshot_none(&v->at100);
  snapshot_none(&v->last);
  drumca_rundir_info info;
  drumca_status st = drumca_rundir_read_info(dir, &info, err);
  if (st != DRUMCA_OK)
    return st;
  v->nx = info.nx;
  v->ny = info.ny;
  st = load_series(dir, v, err);
  if (st == DRUMCA_OK)
    st = load_maps(dir, v, err);
  if (st == DRUMCA_OK)
    st = load_snapshots(dir, v, info.nz, err);
  if (st != DRUMCA_OK)
    drumca_v2_free(v);
  return st;
}
