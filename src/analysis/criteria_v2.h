/*
 * criteria_v2.h: the single-run measurements that criteria version 2 adds
 * to version 1's (docs/criteria.md, "Version 2"; src/analysis/
 * criteria_v2.c): a run's whole series of the quantities whose times V2
 * picks from other runs (the onset, twice the onset, the controls' null
 * bounds), the three flux-alignment readings of claim 5 for each species,
 * and claim 3's front-wall obstruction.
 *
 * Invariant: every value is measured on the run's own files, read by the
 * run-folder reader (io/rundir_read.h) as drumca_criteria_load reads them;
 * what a run lacks (no rho_y.npy, no averaged maps, no snapshot at a time)
 * is NaN, never guessed. The series are the samples of timeseries.csv, in
 * their order; owned by the drumca_v2 and freed by drumca_v2_free.
 */
#ifndef DRUMCA_ANALYSIS_CRITERIA_V2_H
#define DRUMCA_ANALYSIS_CRITERIA_V2_H

#include <stdbool.h>
#include <stddef.h>

#include "drumca/status.h"

/* The samples averaged by a windowed reading (<k>(T), k*(T)): version 1's
 * C6 count. */
#define DRUMCA_V2_WINDOW 5
/* B-rich and A-rich slices of a snapshot (V2.0). */
#define DRUMCA_V2_B_RICH 0.6
#define DRUMCA_V2_A_RICH 0.4
/* O3's weight of the axial components (V2.6). */
#define DRUMCA_V2_AXIAL_WEIGHT 20.0

/* One species' flux against the downhill gradient g = -grad_h over the
 * occupied columns (h_xy >= 1), V2.6. */
typedef struct drumca_v2_align {
  double pooled;  /* O1: Pearson of J[1] with g[1] over every column */
  double per_row; /* O2: mean over the x with at least ny/2 occupied columns
                     of the Pearson over y of J[1](x, .) with g[1](x, .)
                     (a row whose Pearson is undefined is left out; NaN
                     when no row is left) */
  int rows;       /* the rows O2 averaged */
  double cosine;  /* O3: sum(J.g) / sqrt(sum|J|^2 sum|g|^2), the axial
                     components of both times DRUMCA_V2_AXIAL_WEIGHT */
  double slope;   /* least-squares slope of J[1] on g[1] (O1's columns) */
} drumca_v2_align;

/* Claim 3's obstruction over one class of slices of a snapshot (V2.4). */
typedef struct drumca_v2_face {
  int slices;           /* slices in the class */
  double face_h;        /* mean height h(0, y) */
  double face_b;        /* B fraction of the occupied cells of x = 0 (all
                           its slices pooled) */
  double foot_h;        /* mean height of the foot column x = nx - 1 */
  double foot_empty;    /* fraction of the slices whose foot column is
                           empty */
  double foot_b;        /* B fraction of the foot columns' grains */
  double foot_bottom_b; /* B fraction of their bottom cells (z = 0), over
                           the slices whose foot is not empty */
} drumca_v2_face;

/* One snapshot's face readings. */
typedef struct drumca_v2_snapshot {
  long t;                 /* its step; -1: no snapshot at the time asked */
  double band_fraction;   /* version 1's front_band_fraction of x = 0 */
  drumca_v2_face b_rich;  /* slices with rho(y) >= DRUMCA_V2_B_RICH */
  drumca_v2_face a_rich;  /* slices with rho(y) <= DRUMCA_V2_A_RICH */
  double sandwich_margin; /* version 1's C1 margin on this snapshot */
} drumca_v2_snapshot;

typedef struct drumca_v2 {
  int nx, ny;
  /* The samples of timeseries.csv: t, radial and axial index, k*, and from
   * rho_y.npy (NaN without it) the clean fraction and <k>, the
   * power-weighted mean wavenumber of C6's wavelength fit. */
  size_t n;
  double *t, *radial, *axial, *kstar, *clean, *kmean;
  /* Claim 5 on the averaged maps (measured false without them). */
  bool maps_measured;
  drumca_v2_align align_a, align_b;
  /* Claim 3: the snapshots at t = 100 and the last one. */
  drumca_v2_snapshot at100, last;
} drumca_v2;

/* Reads dir's timeseries.csv, rho_y.npy, averaged maps and its snapshot at
 * t = 100 and its last into *out (which the caller frees with drumca_v2_free
 * on success; on failure nothing is left to free). DRUMCA_EINVAL when dir
 * is not a run directory, DRUMCA_EFORMAT for a malformed file or a shape
 * that disagrees with run.json, DRUMCA_EIO when a file cannot be read,
 * DRUMCA_ENOMEM. */
drumca_status drumca_v2_load(const char *dir, drumca_v2 *out,
                             drumca_error *err);
void drumca_v2_free(drumca_v2 *v);

/* The index of the sample nearest T (the earlier on a tie), or -1 when
 * there are none. */
long drumca_v2_nearest(const drumca_v2 *v, double T);
/* The first sampled t with axial >= U, or NAN when none (V2.0's onset). */
double drumca_v2_onset(const drumca_v2 *v, double U);
/* The mean of series x (one of v's arrays) over the DRUMCA_V2_WINDOW
 * samples nearest T (the earlier on a tie, as C6), NaN values skipped;
 * NaN when none. */
double drumca_v2_window_mean(const drumca_v2 *v, const double *x, double T);
/* The window noise of series x (V2.0): 1 - mean(last 5) / mean(the 5
 * before those), NaN values skipped; NaN when there are fewer than 10
 * samples, or a window has no value, or the earlier mean is 0. */
double drumca_v2_window_noise(const drumca_v2 *v, const double *x);

/* Pure parts, for known-answer tests. The alignment of one species from
 * grad[2][nx][ny], flux[2][nx][ny] and h_xy[nx][ny]. */
drumca_v2_align drumca_v2_align_of(const double *grad, const double *flux,
                                   const double *h_xy, int nx, int ny);
/* The face readings of sigma (nx, ny, nz, C order; 0 empty, 1 A, 2 B) over
 * the slices y whose B fraction rho[y] is in [lo, hi] (a NaN rho[y] is in
 * none); with no such slice, slices = 0 and every mean NaN, and a B
 * fraction of no grains is NaN. drumca_v2_load's rho[y] is the snapshot's
 * own, NaN for an empty slice. */
drumca_v2_face drumca_v2_face_of(const unsigned char *sigma, int nx, int ny,
                                 int nz, const double *rho, double lo,
                                 double hi);

#endif
