/*
 * observe.c: the observables of observe.h, read off a lattice at the end of
 * a step; docs/observables.md defines each one.
 *
 * Invariant: nothing here writes to a lattice, and nothing allocates after
 * drumca_spectrum_alloc / drumca_observer_alloc: the transform (fft.h) and
 * every buffer are made once, so sampling inside the run loop cannot fail,
 * and the same lattice always gives the same bytes.
 *
 * Every count relies on the lattice invariant (lattice.h): a column holds
 * exactly h particles, in cells z < h, so only those cells are read.
 */
#include "drumca/observe.h"

#include "observe/fft.h"

#include <math.h>
#include <stddef.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

struct drumca_spectrum {
  int ny;
  double *in;      /* ny: rho - mean, the transform's input */
  double *power;   /* ny/2 + 1 */
  drumca_fft *fft; /* NULL only while alloc is unwinding */
};

struct drumca_observer {
  int nx, ny;
  double *rho;  /* ny */
  float *rho_f; /* ny, what snapshots store */
  drumca_spectrum *spec;
  double *h_sum;  /* nx: sum over samples of the mean of h over y */
  double *h_mean; /* nx: h_sum / n_profile, kept current so the const
                     accessor need not compute; NaN while n_profile == 0 */
  long n_profile;
  uint64_t *h_x; /* nx: the heights of one sample summed over y */
};

static int32_t column_b(const drumca_lattice *lat, size_t col) {
  const uint8_t *c = lat->sigma + col * (size_t)lat->nz;
  const int32_t hc = lat->h[col];
  int32_t nb = 0;
  for (int32_t z = 0; z < hc; z++)
    nb += c[z] == DRUMCA_B;
  return nb;
}

/* |x + 1/2 - nx/2| < nx/4, scaled by 4 so that it is decided in integers and
 * the boundary columns (x = 2 and 7 for nx = 10, which sit exactly at the
 * limit) are outer without depending on rounding. 64 bits because an axis
 * may be 2^30 long. */
static bool is_middle(int x, int nx) {
  int64_t d = 4 * (int64_t)x + 2 - 2 * (int64_t)nx;
  if (d < 0)
    d = -d;
  return d < (int64_t)nx;
}

/* ------------------------------------------------------- pure observables */

/* ---------------------------------------------------------------- tally -- */

void drumca_tally_columns(const drumca_lattice *lat, int y_lo, int y_hi,
                          drumca_tally *t, uint64_t *h_x) {
  memset(t, 0, sizeof *t);
  const size_t nz = (size_t)lat->nz;
  const int half = lat->nx / 2;
  for (int x = 0; x < lat->nx; x++) {
    const int middle = is_middle(x, lat->nx), low = x >= half;
    uint64_t hx = 0;
    for (int y = y_lo; y < y_hi; y++) {
      const size_t c = drumca_col(lat, x, y);
      const int32_t hc = lat->h[c];
      const uint64_t nb = (uint64_t)column_b(lat, c);
      t->b += nb;
      t->n += (uint64_t)hc;
      t->side_b[middle] += nb;
      t->side_n[middle] += (uint64_t)hc;
      t->h_side[low] += (uint64_t)hc;
      hx += (uint64_t)hc;
      if (hc > 0) {
        t->full++;
        t->top_b += lat->sigma[c * nz + (size_t)(hc - 1)] == DRUMCA_B;
      }
      if ((uint64_t)hc > t->h_max)
        t->h_max = (uint64_t)hc;
    }
    if (h_x != NULL)
      h_x[x] = hx;
  }
}

void drumca_slice_counts(const drumca_lattice *lat, int y_lo, int y_hi,
                         double *rho) {
  for (int y = y_lo; y < y_hi; y++) {
    uint64_t nb = 0, n = 0;
    for (int x = 0; x < lat->nx; x++) {
      const size_t c = drumca_col(lat, x, y);
      nb += (uint64_t)column_b(lat, c);
      n += (uint64_t)lat->h[c];
    }
    rho[y - y_lo] = n > 0 ? (double)nb / (double)n : 0.0;
  }
}

double drumca_tally_b_fraction(const drumca_tally *t) {
  return t->n > 0 ? (double)t->b / (double)t->n : 0.0;
}

double drumca_tally_surface_b_fraction(const drumca_tally *t) {
  return t->full > 0 ? (double)t->top_b / (double)t->full : 0.0;
}

double drumca_tally_radial_index(const drumca_tally *t) {
  if (t->side_n[0] == 0 || t->side_n[1] == 0)
    return 0.0;
  return (double)t->side_b[1] / (double)t->side_n[1] -
         (double)t->side_b[0] / (double)t->side_n[0];
}

void drumca_tally_mean_heights(const drumca_tally *t, int nx, int ny,
                               double *high, double *low) {
  const int half = nx / 2;
  const double cols_high = (double)half * (double)ny;
  const double cols_low = (double)(nx - half) * (double)ny;
  *high = cols_high > 0 ? (double)t->h_side[0] / cols_high : 0.0;
  *low = cols_low > 0 ? (double)t->h_side[1] / cols_low : 0.0;
}

/* ------------------------------------------------------- pure observables */

static drumca_tally whole(const drumca_lattice *lat) {
  drumca_tally t;
  drumca_tally_columns(lat, 0, lat->ny, &t, NULL);
  return t;
}

double drumca_b_fraction(const drumca_lattice *lat) {
  const drumca_tally t = whole(lat);
  return drumca_tally_b_fraction(&t);
}

void drumca_rho_y(const drumca_lattice *lat, double *rho) {
  drumca_slice_counts(lat, 0, lat->ny, rho);
}

void drumca_rho_xy(const drumca_lattice *lat, double *rho) {
  const size_t cols = (size_t)lat->nx * (size_t)lat->ny;
  for (size_t c = 0; c < cols; c++) {
    const int32_t hc = lat->h[c];
    rho[c] = hc > 0 ? (double)column_b(lat, c) / (double)hc : 0.0;
  }
}

double drumca_surface_b_fraction(const drumca_lattice *lat) {
  const drumca_tally t = whole(lat);
  return drumca_tally_surface_b_fraction(&t);
}

double drumca_radial_index(const drumca_lattice *lat) {
  const drumca_tally t = whole(lat);
  return drumca_tally_radial_index(&t);
}

double drumca_axial_index(const double *rho, int ny, double phi) {
  /* Written so that a NaN phi also lands here. */
  if (ny < 1 || !(phi > 0.0 && phi < 1.0))
    return 0.0;
  double mean = 0.0;
  for (int y = 0; y < ny; y++)
    mean += rho[y];
  mean /= (double)ny;
  double var = 0.0;
  for (int y = 0; y < ny; y++) {
    const double d = rho[y] - mean;
    var += d * d;
  }
  var /= (double)ny;
  return var / (phi * (1.0 - phi));
}

int drumca_count_bands(const double *rho, int ny, double phi, double delta) {
  int bands = 0;
  int kind = 0; /* 0 before the first crossing, +1 in a B band, -1 in A */
  for (int y = 0; y < ny; y++) {
    int k = kind;
    if (rho[y] > phi + delta)
      k = +1;
    else if (rho[y] < phi - delta)
      k = -1;
    if (k != kind) {
      bands++;
      kind = k;
    }
  }
  return bands;
}

void drumca_mean_heights(const drumca_lattice *lat, double *high, double *low) {
  const drumca_tally t = whole(lat);
  drumca_tally_mean_heights(&t, lat->nx, lat->ny, high, low);
}

int drumca_max_height(const drumca_lattice *lat) {
  return (int)whole(lat).h_max;
}

/* ------------------------------------------------------------- spectrum -- */

void drumca_spectrum_free(drumca_spectrum *spec) {
  if (spec == NULL)
    return;
  drumca_fft_free(spec->fft);
  free(spec->in);
  free(spec->power);
  free(spec);
}

drumca_status drumca_spectrum_alloc(int ny, drumca_spectrum **out,
                                    drumca_error *err) {
  *out = NULL;
  if (ny < 1) {
    return drumca_fail(err, DRUMCA_EINVAL, "a spectrum needs ny >= 1, not %d",
                       ny);
  }
  drumca_spectrum *spec = calloc(1, sizeof *spec);
  if (spec == NULL) {
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating a spectrum");
  }
  spec->ny = ny;
  const size_t nm = (size_t)ny / 2 + 1;
  spec->in = malloc(sizeof(double) * (size_t)ny);
  /* calloc so that the power reads as zeros before the first compute. */
  spec->power = calloc(nm, sizeof *spec->power);
  if (spec->in == NULL || spec->power == NULL) {
    drumca_spectrum_free(spec);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating a spectrum of length %d", ny);
  }
  const drumca_status st = drumca_fft_new(ny, &spec->fft, err);
  if (st != DRUMCA_OK) {
    drumca_spectrum_free(spec);
    return st;
  }
  *out = spec;
  return DRUMCA_OK;
}

double drumca_spectrum_compute(drumca_spectrum *spec, const double *rho) {
  const int ny = spec->ny;
  const size_t nm = (size_t)ny / 2 + 1;
  /* A constant rho has no spectrum, but its mean can be off by an ulp, and
   * the transform of that residue would pick an m* out of rounding noise.
   * Testing for it exactly keeps k* = 0 there (and covers ny = 1). */
  bool constant = true;
  for (int y = 1; y < ny && constant; y++)
    constant = rho[y] == rho[0];
  if (constant) {
    for (size_t m = 0; m < nm; m++)
      spec->power[m] = 0.0;
    return 0.0;
  }
  double mean = 0.0;
  for (int y = 0; y < ny; y++)
    mean += rho[y];
  mean /= (double)ny;
  for (int y = 0; y < ny; y++)
    spec->in[y] = rho[y] - mean;
  drumca_fft_power(spec->fft, spec->in, spec->power);
  size_t best = 0;
  double best_power = 0.0;
  for (size_t m = 0; m < nm; m++) {
    const double p = spec->power[m] / (double)ny;
    spec->power[m] = p;
    /* Strictly greater, so ties go to the smallest m. */
    if (m >= 1 && p > best_power) {
      best = m;
      best_power = p;
    }
  }
  if (best == 0)
    return 0.0;
  const double two_pi = 6.28318530717958647692528676655900577;
  return two_pi * (double)best / (double)ny;
}

const double *drumca_spectrum_power(const drumca_spectrum *spec, size_t *n) {
  if (n != NULL)
    *n = (size_t)spec->ny / 2 + 1;
  return spec->power;
}

/* --------------------------------------------------------------- sample -- */

void drumca_observer_free(drumca_observer *obs) {
  if (obs == NULL)
    return;
  drumca_spectrum_free(obs->spec);
  free(obs->rho);
  free(obs->rho_f);
  free(obs->h_sum);
  free(obs->h_mean);
  free(obs->h_x);
  free(obs);
}

drumca_status drumca_observer_new(int nx, int ny, drumca_observer **out,
                                  drumca_error *err) {
  *out = NULL;
  if (nx < 1 || ny < 1) {
    return drumca_fail(err, DRUMCA_EINVAL,
                       "an observer needs nx, ny >= 1, not %d x %d", nx, ny);
  }
  drumca_observer *obs = calloc(1, sizeof *obs);
  if (obs == NULL) {
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating an observer");
  }
  obs->nx = nx;
  obs->ny = ny;
  obs->rho = calloc((size_t)ny, sizeof *obs->rho);
  obs->rho_f = calloc((size_t)ny, sizeof *obs->rho_f);
  obs->h_sum = calloc((size_t)nx, sizeof *obs->h_sum);
  obs->h_mean = calloc((size_t)nx, sizeof *obs->h_mean);
  obs->h_x = calloc((size_t)nx, sizeof *obs->h_x);
  if (obs->rho == NULL || obs->rho_f == NULL || obs->h_sum == NULL ||
      obs->h_mean == NULL || obs->h_x == NULL) {
    drumca_observer_free(obs);
    return drumca_fail(
        err, DRUMCA_ENOMEM,
        "out of memory allocating an observer for %d x %d columns", nx, ny);
  }
  const drumca_status st = drumca_spectrum_alloc(ny, &obs->spec, err);
  if (st != DRUMCA_OK) {
    drumca_observer_free(obs);
    return st;
  }
  for (int x = 0; x < nx; x++)
    obs->h_mean[x] = NAN;
  *out = obs;
  return DRUMCA_OK;
}

/* A lattice of another shape than the observer's would overrun its buffers;
 * the API has no error path here, so the result is poisoned with NaN (and
 * n_bands = -1) where a caller will see it, instead. */
void drumca_observe(drumca_observer *obs, const drumca_lattice *lat,
                    drumca_sample *out) {
  if (lat->nx != obs->nx || lat->ny != obs->ny) {
    out->surface_b_fraction = out->radial_index = out->axial_index = NAN;
    out->k_star = out->mean_h_high = out->mean_h_low = NAN;
    out->n_bands = -1;
    out->h_max = -1;
    return;
  }
  drumca_tally t;
  drumca_tally_columns(lat, 0, lat->ny, &t, NULL);
  drumca_rho_y(lat, obs->rho);
  drumca_observe_tally(obs, &t, out);
}

double *drumca_observer_rho_buffer(drumca_observer *obs) { return obs->rho; }

void drumca_observe_tally(drumca_observer *obs, const drumca_tally *t,
                          drumca_sample *out) {
  const int ny = obs->ny;
  for (int y = 0; y < ny; y++)
    obs->rho_f[y] = (float)obs->rho[y];
  const double phi = drumca_tally_b_fraction(t);
  out->surface_b_fraction = drumca_tally_surface_b_fraction(t);
  out->radial_index = drumca_tally_radial_index(t);
  out->axial_index = drumca_axial_index(obs->rho, ny, phi);
  out->k_star = drumca_spectrum_compute(obs->spec, obs->rho);
  out->n_bands = drumca_count_bands(obs->rho, ny, phi, DRUMCA_BAND_DELTA);
  drumca_tally_mean_heights(t, obs->nx, ny, &out->mean_h_high,
                            &out->mean_h_low);
  out->h_max = (int)t->h_max;
}

const float *drumca_observer_rho_y(const drumca_observer *obs) {
  return obs->rho_f;
}

/* A mismatched lattice still counts as a sample but turns the profile NaN
 * for good, for the reason given at drumca_observe. */
void drumca_observer_add_profile(drumca_observer *obs,
                                 const drumca_lattice *lat) {
  if (lat->nx != obs->nx || lat->ny != obs->ny) {
    drumca_observer_add_profile_sums(obs, NULL);
    return;
  }
  drumca_tally t;
  drumca_tally_columns(lat, 0, lat->ny, &t, obs->h_x);
  drumca_observer_add_profile_sums(obs, obs->h_x);
}

void drumca_observer_add_profile_sums(drumca_observer *obs,
                                      const uint64_t *h_x) {
  obs->n_profile++;
  const double n = (double)obs->n_profile;
  for (int x = 0; x < obs->nx; x++) {
    if (h_x != NULL)
      obs->h_sum[x] += (double)h_x[x] / (double)obs->ny;
    else
      obs->h_sum[x] = NAN;
    obs->h_mean[x] = obs->h_sum[x] / n;
  }
}

const double *drumca_observer_profile(const drumca_observer *obs,
                                      long *n_samples) {
  if (n_samples != NULL)
    *n_samples = obs->n_profile;
  return obs->h_mean;
}

const double *drumca_observer_profile_sums(const drumca_observer *obs,
                                           long *n_samples) {
  if (n_samples != NULL)
    *n_samples = obs->n_profile;
  return obs->h_sum;
}

/* h_mean is recomputed by drumca_observer_add_profile's own expression, so
 * it is the same double the saving run held. */
drumca_status drumca_observer_import_profile(drumca_observer *obs,
                                             const double *h_sum,
                                             long n_samples,
                                             drumca_error *err) {
  if (n_samples < 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "observer: %ld profile samples is negative", n_samples);
  obs->n_profile = n_samples;
  const double n = (double)n_samples;
  for (int x = 0; x < obs->nx; x++) {
    obs->h_sum[x] = h_sum[x];
    obs->h_mean[x] = n_samples > 0 ? obs->h_sum[x] / n : NAN;
  }
  return DRUMCA_OK;
}

/* dist.c reduces a tally as an array: the sums first, h_max last. */
_Static_assert(sizeof(drumca_tally) == (DRUMCA_TALLY_SUMS + 1) * 8 &&
                   offsetof(drumca_tally, h_max) == DRUMCA_TALLY_SUMS * 8,
               "drumca_tally is DRUMCA_TALLY_SUMS sums then h_max");
