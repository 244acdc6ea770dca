/*
 * observe.h: the observables the paper measures, computed from a lattice.
 * docs/observables.md defines each one precisely; the definitions here are
 * the code of record.
 *
 * Pure functions take the lattice (or an array derived from it) and write
 * into caller-owned buffers. drumca_observer bundles the workspaces (the FFT
 * and buffers) allocated once per run, never in the sampling loop.
 */
#ifndef DRUMCA_OBSERVE_H
#define DRUMCA_OBSERVE_H

#include <stddef.h>
#include <stdint.h>

#include "drumca/lattice.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Hysteresis half-width for counting bands: a slice joins a B band when
 * rho(y) > phi + delta and an A band when rho(y) < phi - delta. */
#define DRUMCA_BAND_DELTA 0.1

/* ---------------------------------------------------------------- tally -- */

/* The integer counts every scalar observable is a ratio of, over a range of
 * slices: summed over disjoint ranges (in any order) they are the counts of
 * the union, so the observables of a lattice split along y across MPI ranks
 * are bit for bit those of the whole (dist.h). */
typedef struct drumca_tally {
  uint64_t b, n;                 /* B particles, particles */
  uint64_t top_b, full;          /* columns topped by B, non-empty columns */
  uint64_t side_b[2], side_n[2]; /* B, particles: [0] outer, [1] middle x */
  uint64_t h_side[2];            /* summed heights: [0] high side, [1] low */
  uint64_t h_max;                /* the tallest column (combine by max) */
} drumca_tally;

/* The number of uint64 fields of a tally that combine by summing (all but
 * h_max, the last). */
#define DRUMCA_TALLY_SUMS 10

/* Counts the slices y_lo <= y < y_hi of lat into *t; when h_x is not NULL
 * it also gets, per x (nx values), the heights summed over those slices. */
void drumca_tally_columns(const drumca_lattice *lat, int y_lo, int y_hi,
                          drumca_tally *t, uint64_t *h_x);

/* rho(y) of the slices y_lo <= y < y_hi into rho[0 .. y_hi - y_lo). */
void drumca_slice_counts(const drumca_lattice *lat, int y_lo, int y_hi,
                         double *rho);

/* The observables below, from counts. */
double drumca_tally_b_fraction(const drumca_tally *t);
double drumca_tally_surface_b_fraction(const drumca_tally *t);
double drumca_tally_radial_index(const drumca_tally *t);
void drumca_tally_mean_heights(const drumca_tally *t, int nx, int ny,
                               double *high, double *low);

/* ------------------------------------------------------- pure observables */

/* Overall B fraction: B particles / all particles (0 when empty). */
double drumca_b_fraction(const drumca_lattice *lat);

/* rho(y) for every y: B particles / particles over all x, z of slice y; 0
 * where the slice is empty. rho has ny entries. */
void drumca_rho_y(const drumca_lattice *lat, double *rho);

/* rho(x, y) per column, index x * ny + y: B / particles of the column, 0
 * where empty. rho has nx * ny entries. */
void drumca_rho_xy(const drumca_lattice *lat, double *rho);

/* Fraction of non-empty columns whose top particle is B (0 if all empty). */
double drumca_surface_b_fraction(const drumca_lattice *lat);

/* Radial segregation index: B fraction over the middle columns minus B
 * fraction over the outer columns, where column x is "middle" when
 * |x + 1/2 - nx/2| < nx/4. Positive for a B core; 0 if either set holds no
 * particle. */
double drumca_radial_index(const drumca_lattice *lat);

/* Axial segregation index: the variance over y of rho(y) (population form,
 * about its mean over y) divided by phi (1 - phi), phi = overall B fraction.
 * 0 for a perfect mixture, 1 when every slice is pure. 0 if phi is 0 or 1. */
double drumca_axial_index(const double *rho, int ny, double phi);

/* Number of bands along y: maximal runs of slices of one kind under the
 * hysteresis rule above (slices before the first threshold crossing belong
 * to the first band). 0 when no slice crosses either threshold. */
int drumca_count_bands(const double *rho, int ny, double phi, double delta);

/* Mean column height over the high side (x < nx/2) and the low side. */
void drumca_mean_heights(const drumca_lattice *lat, double *high, double *low);

/* The tallest column's height: how close the run is to overflowing nz. */
int drumca_max_height(const drumca_lattice *lat);

/* ------------------------------------------------------------- spectrum -- */

typedef struct drumca_spectrum drumca_spectrum;

/* Workspace for power spectra of length-ny signals (the FFT made once: FFTW,
 * or kissfft in single precision, as configured), into *out. DRUMCA_OK, or with
 * *out NULL and err set: DRUMCA_EINVAL (ny < 1), DRUMCA_ENOMEM. */
drumca_status drumca_spectrum_alloc(int ny, drumca_spectrum **out,
                                    drumca_error *err);
void drumca_spectrum_free(drumca_spectrum *spec);

/* Power spectrum of rho - mean(rho): P(m) = |sum_y (rho(y) - mean)
 * exp(-2 pi i m y / ny)|^2 / ny for m = 0 .. ny/2, written into the
 * workspace (see drumca_spectrum_power). Returns k* = 2 pi m* / ny in radians
 * per cell, m* the m >= 1 of largest power (the smallest such m on ties), or
 * 0 when ny < 2 or all power is zero. */
double drumca_spectrum_compute(drumca_spectrum *spec, const double *rho);

/* The last computed spectrum, *n = ny/2 + 1 entries; owned by spec. */
const double *drumca_spectrum_power(const drumca_spectrum *spec, size_t *n);

/* --------------------------------------------------------------- sample -- */

/* One row of timeseries.csv. `t` and `accepted` are the caller's to fill. */
typedef struct drumca_sample {
  long t;
  uint64_t accepted; /* accepted slides since the previous sample */
  double surface_b_fraction;
  double radial_index;
  double axial_index;
  double k_star;
  int n_bands;
  double mean_h_high, mean_h_low;
  int h_max;
} drumca_sample;

typedef struct drumca_observer drumca_observer;

/* Workspace for sampling an nx x ny x nz lattice: rho(y), rho as float32,
 * the spectrum, the running mean of h per x, into *out. DRUMCA_OK, or with
 * *out NULL and err set: DRUMCA_EINVAL (nx or ny < 1), DRUMCA_ENOMEM. */
drumca_status drumca_observer_new(int nx, int ny, drumca_observer **out,
                                  drumca_error *err);

void drumca_observer_free(drumca_observer *obs);

/* Computes every field of *out but t and accepted, and keeps rho(y) (as
 * float32, see drumca_observer_rho_y). */
void drumca_observe(drumca_observer *obs, const drumca_lattice *lat,
                    drumca_sample *out);

/* drumca_observe from counts made elsewhere: *t for the whole lattice, and
 * rho(y) already in drumca_observer_rho_buffer (ny values). */
void drumca_observe_tally(drumca_observer *obs, const drumca_tally *t,
                          drumca_sample *out);

/* The ny doubles drumca_observe_tally reads rho(y) from; owned by obs. */
double *drumca_observer_rho_buffer(drumca_observer *obs);

/* rho(y) of the last drumca_observe, ny float32 values; owned by obs. */
const float *drumca_observer_rho_y(const drumca_observer *obs);

/* Adds the lattice's mean height per x (over y) to the profile average. */
void drumca_observer_add_profile(drumca_observer *obs,
                                 const drumca_lattice *lat);

/* drumca_observer_add_profile from the heights of one sample summed over y
 * per x (nx values, drumca_tally_columns); NULL poisons the profile with
 * NaN (a lattice of the wrong shape). */
void drumca_observer_add_profile_sums(drumca_observer *obs,
                                      const uint64_t *h_x);

/* The profile average so far: nx values (mean h per x over y and over the
 * samples added), and the number of samples added. Owned by obs. NaN per x
 * when no sample was added. */
const double *drumca_observer_profile(const drumca_observer *obs,
                                      long *n_samples);

/* The profile sums behind drumca_observer_profile (what a checkpoint
 * saves): the nx per-x sums of the mean height over y, one term a sample,
 * and the number of samples. The array is owned by obs. */
const double *drumca_observer_profile_sums(const drumca_observer *obs,
                                           long *n_samples);

/* Replaces the profile sums with a copy of h_sum (nx values) and n_samples,
 * so the profile is bit for bit that of the run that saved them. EINVAL
 * (nothing changed) when n_samples < 0. */
drumca_status drumca_observer_import_profile(drumca_observer *obs,
                                             const double *h_sum,
                                             long n_samples, drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
