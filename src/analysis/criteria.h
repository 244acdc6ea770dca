/*
 * criteria.h: the paper's seven claims (docs/model.md, "The paper's
 * claims") as measurable criteria with thresholds, computed from the
 * files of a finished run directory (`drumca criteria`, `drumca reproduce`)
 * or, for the unit tests, from arrays in memory. docs/criteria.md defines
 * every quantity and threshold and says why each was chosen.
 *
 * Invariant: like the rest of the library this module never prints and never
 * exits; every failure is a drumca_status with one line in drumca_error. The
 * pure functions only read their arguments and write their outputs. A value
 * that could not be measured (its input file absent, no sample, a NaN) is
 * reported as NaN or with `measured = false`, never made up.
 *
 * Part of the program's analysis library (drumca_analysis, not installed);
 * it reads a run directory through libdrumca's reader (io/rundir_read.h)
 * and finds plateaus with derive.h.
 */
#ifndef DRUMCA_CRITERIA_H
#define DRUMCA_CRITERIA_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/derive.h"
#include "analysis/growth_fit.h"
#include "drumca/status.h"

/* ----------------------------------------------------------- thresholds -- */

#define DRUMCA_CRIT_RADIAL_T 100        /* C1: the paper's "in 100 steps" */
#define DRUMCA_CRIT_RADIAL_MIN 0.2      /* C1: radial_index at t = 100 */
#define DRUMCA_CRIT_SANDWICH_MIN 0.2    /* C1: middle minus each outer side */
#define DRUMCA_CRIT_CLEAN_LO 0.2        /* C2: rho(y) < 0.2 is an A slice */
#define DRUMCA_CRIT_CLEAN_HI 0.8        /* C2: rho(y) > 0.8 is a B slice */
#define DRUMCA_CRIT_COMPLETE_MIN 0.5    /* C2: clean fraction, complete */
#define DRUMCA_CRIT_UNDULATION_MIN 0.02 /* C2: axial_index, undulations */
#define DRUMCA_CRIT_FRONT_B 0.5         /* C3: B fraction of a face column */
#define DRUMCA_CRIT_FRONT_REACH 0.1     /* C3: band fraction, bands reach */
#define DRUMCA_CRIT_FRONT_NOREACH 0.05  /* C3: band fraction, do not reach */
#define DRUMCA_CRIT_BEND_MIN 2.0        /* C4: steepest step / end steps */
#define DRUMCA_CRIT_OFFSET_MIN 0.25     /* C4: slope centroid past the middle */
#define DRUMCA_CRIT_STRAIGHTEN_MIN 0.1  /* C4: relative fall of the bend */
#define DRUMCA_CRIT_ASYMMETRY_MIN 0.2   /* C5: |asymmetry - 1| */
#define DRUMCA_CRIT_CORR_B_MIN 0.3      /* C5: corr(flux_B, -dh/dy) */
#define DRUMCA_CRIT_CORR_GAP_MIN 0.2    /* C5: corr_B - corr_A */
#define DRUMCA_CRIT_COARSEN_MIN 0.2     /* C6: relative fall of k* */
#define DRUMCA_CRIT_KSTAR_SAMPLES 5     /* C6: samples averaged */
#define DRUMCA_CRIT_NONE_RADIAL_MAX 0.05 /* C7: no radial segregation */
#define DRUMCA_CRIT_NONE_AXIAL_MAX 0.02  /* C7: no axial segregation */

/* The verdict on one claim. */
typedef enum drumca_verdict {
  DRUMCA_VERDICT_NOT_MEASURED = 0, /* an input was missing */
  DRUMCA_VERDICT_NOT_REPRODUCED,
  DRUMCA_VERDICT_PARTLY,
  DRUMCA_VERDICT_REPRODUCED,
  /* the inputs are there, but the run is too short for the criterion (C6:
   * its early and late windows overlap) */
  DRUMCA_VERDICT_NOT_MEASURABLE
} drumca_verdict;

/* "reproduced", "partly", "not reproduced", "not measured", "not
 * measurable". */
const char *drumca_verdict_name(drumca_verdict v);

/* ------------------------------------------------- C1: radial sandwich -- */

/* The B fraction of each x slab (all y, z) of a lattice sigma (nx, ny, nz,
 * C order, 0 empty, 1 A, 2 B): phi[x] = B / particles of the slab, 0 when
 * empty; count[x] (may be NULL) = particles of the slab. */
void drumca_crit_slab_phi(const uint8_t *sigma, int nx, int ny, int nz,
                          double *phi, long *count);

/* The sandwich test on the slab fractions. */
typedef struct drumca_sandwich {
  int x_mid;       /* the B-richest middle slab, |x + 1/2 - nx/2| < nx/4 */
  double phi_mid;  /* its B fraction (NaN when no middle slab is occupied) */
  double phi_high; /* mean over the occupied outer slabs x < nx/2 (NaN: none) */
  double phi_low;  /* the same over x >= nx/2 */
  double margin; /* min(phi_mid - phi_high, phi_mid - phi_low); NaN if any is */
  bool holds;    /* margin >= DRUMCA_CRIT_SANDWICH_MIN */
} drumca_sandwich;

/* Evaluates the sandwich on phi[x], count[x] of nx slabs of ny columns each.
 * A slab is occupied when it holds at least ny particles (a mean column
 * height of at least one cell); a nearly empty slab's fraction is noise. */
drumca_sandwich drumca_crit_sandwich(const double *phi, const long *count,
                                     int nx, int ny);

/* --------------------------------------------------- C2: axial banding -- */

typedef struct drumca_banding {
  long t;                /* the sample's step (-1: none) */
  double axial_index;    /* as in timeseries.csv (observe.h) */
  double clean_fraction; /* fraction of y with rho < 0.2 or rho > 0.8 */
  int n_bands;           /* as in timeseries.csv */
  bool complete;         /* clean_fraction >= DRUMCA_CRIT_COMPLETE_MIN */
  bool undulations;      /* axial_index >= DRUMCA_CRIT_UNDULATION_MIN */
} drumca_banding;

/* The fraction of the ny values rho[y] below DRUMCA_CRIT_CLEAN_LO or above
 * DRUMCA_CRIT_CLEAN_HI (0 when ny < 1). */
double drumca_crit_clean_fraction(const double *rho, int ny);

/* Scores one axial profile rho[0..ny-1] of a lattice of B fraction phi:
 * axial index and band count as observe.h defines them, the clean fraction,
 * and the two flags. t is copied into the result. */
drumca_banding drumca_crit_banding(const double *rho, int ny, double phi,
                                   long t);

/* --------------------------------------------------- C3: the front wall -- */

/* The fraction of y whose face column sigma(x, y, z < h(x, y)) holds more
 * than DRUMCA_CRIT_FRONT_B B particles per particle, for the face x = 0 or
 * x = nx - 1 (any 0 <= x < nx); a y whose face column is empty does not
 * count as banded. 0 when ny < 1. */
double drumca_crit_face_band_fraction(const uint8_t *sigma, int nx, int ny,
                                      int nz, int x);

/* ----------------------------------------------------- C4: the S-shape -- */

/* The shape of the mean profile h(x), read from its steps down the slope,
 * s_i = h(i) - h(i+1) at x = i + 1/2 (docs/criteria.md, C4). */
typedef struct drumca_profile_shape {
  int n_plateaus; /* drumca_find_plateaus' count (for the figures) */
  drumca_plateau upper, lower;
  int upper_width, lower_width; /* x1 - x0 + 1, 0 when absent */
  double straightness; /* max |h - chord| / (h(0) - h(nx-1)); NaN if flat */
  int steepest;        /* i of the largest step (the first of equals); -1 */
  double bend;         /* the largest step over the mean of the two end
                          steps: 1 for a straight slope, +inf when the ends
                          are flat; NaN when not measurable */
  double slope_offset; /* the steps' centroid sum (i + 1/2) s_i / sum s_i
                          less the middle (nx - 1) / 2, in cells: > 0 when
                          the steep part lies towards the low side, i.e.
                          the upper plateau is wider; NaN if not measurable */
  bool s_shape;        /* an interior steepest step and bend >= BEND_MIN */
  bool upper_wider;    /* slope_offset >= DRUMCA_CRIT_OFFSET_MIN */
} drumca_profile_shape;

/* The shape of the mean profile h[0..nx-1] (nx >= 3, falling from x = 0 to
 * nx - 1; else bend and slope_offset are NaN), its plateaus
 * (drumca_find_plateaus with drumca_plateau_threshold) and straightness. */
drumca_profile_shape drumca_crit_profile_shape(const double *h, int nx);

/* ------------------------------------------- C5: gradient and the fluxes -- */

/* The Pearson correlation of a[i] and b[i] over the i < n with use[i] (all
 * when use is NULL) and both values finite; NaN when fewer than 3 such i or
 * either has zero variance. */
double drumca_crit_pearson(const double *a, const double *b,
                           const unsigned char *use, size_t n);

typedef struct drumca_fig4 {
  double grad_high; /* mean of -dh/dx over x < nx/2, all y */
  double grad_low;  /* mean of -dh/dx over x >= nx/2 */
  double asymmetry; /* grad_high / grad_low (NaN when grad_low = 0) */
  double corr_b;    /* Pearson(flux_b[1], -dh/dy) over occupied columns */
  double corr_a;    /* the same for flux_a */
  long n_columns;   /* the occupied columns used */
  bool asymmetric;  /* |asymmetry - 1| >= DRUMCA_CRIT_ASYMMETRY_MIN */
  bool b_follows;   /* corr_b >= 0.3 and corr_b - corr_a >= 0.2 */
} drumca_fig4;

/* From grad[2][nx][ny] (grad_h.npy), flux_a, flux_b (same layout) and the
 * mean heights h_xy[nx][ny]; a column is occupied when h_xy >= 1. */
drumca_fig4 drumca_crit_fig4(const double *grad, const double *flux_a,
                             const double *flux_b, const double *h_xy, int nx,
                             int ny);

/* --------------------------------------------------- C6: coarsening -- */

typedef struct drumca_coarsening {
  long t1;                     /* the requested early time */
  long t_early_lo, t_early_hi; /* the span of the early samples used */
  long t_late_lo, t_late_hi;   /* the span of the last samples */
  double k_early, k_late;      /* mean k* over each set */
  double wl_early, wl_late;    /* 2 pi / mean k* (cells); NaN when k* = 0 */
  double fall;                 /* 1 - k_late / k_early */
  bool coarsens;               /* fall >= DRUMCA_CRIT_COARSEN_MIN */
  bool measurable; /* the early window ends before the late one begins:
                      else the run is too short for the claim (a run of
                      2000 steps with t1 = 2500 compares its last samples
                      with themselves) */
} drumca_coarsening;

/* The window of the m samples nearest T among n >= 1 increasing times
 * t[0..n-1] (all n when n < m): grown from the nearest sample (the earlier
 * on a tie) towards the nearer neighbour, the earlier on a tie; its first
 * and last index into *lo and *hi. C6's windows and version 2's. */
void drumca_crit_window(const double *t, size_t n, double T, size_t m,
                        size_t *lo, size_t *hi);

/* Mean k* over the DRUMCA_CRIT_KSTAR_SAMPLES samples nearest t1 (the earlier
 * one on a tie) and over the last ones, from n samples t[i], k[i] in
 * increasing t. With fewer than 2 * DRUMCA_CRIT_KSTAR_SAMPLES samples, or
 * t1 near the end, the two sets may overlap: they are still reported, and
 * measurable is false. */
drumca_coarsening drumca_crit_coarsening(const double *t, const double *k,
                                         size_t n, long t1);

/* ----------------------------------------------------- C7: regimes -- */

/* One run of a sweep, reduced to what the regime claim compares. */
typedef struct drumca_regime_point {
  double fab, fbb;
  double radial_end, axial_end; /* at the last sample */
  double clean_end;             /* clean fraction at the last sample */
  double wavelength;            /* 2 pi / mean k* of the last samples */
} drumca_regime_point;

typedef struct drumca_regimes {
  int n_none, n_none_ok; /* points with fab > fbb; of them unsegregated */
  int n_complete, n_complete_ok; /* points with 0.2 < fab < 0.8 (fbb = 1.0) */
  int n_fbb;                     /* fbb-sweep points in [0.5, 0.7] */
  bool slower_monotone; /* axial_end strictly rises with fbb over them */
  bool slower_ends;     /* axial_end(min fbb) < axial_end(max fbb) */
  bool longer_monotone; /* wavelength strictly falls as fbb rises */
  bool longer_ends;     /* wavelength(min fbb) > wavelength(max fbb) */
  bool fbb_banded;      /* every point has undulations (axial_end >=
                           DRUMCA_CRIT_UNDULATION_MIN): only then is there
                           a wavelength or a speed to compare; the six
                           trend flags are false otherwise */
  bool slower_resolved; /* slower_monotone, and every step of axial_end
                           exceeds the two points' combined standard error
                           sqrt(se_1^2 + se_2^2) */
  bool longer_resolved; /* the same for the wavelength */
  drumca_verdict none, complete, fbb_trend, overall;
} drumca_regimes;

/* Scores the fab sweep (points at faa = 0.4, fbb = 1.0: fab_pts) and the fbb
 * sweep (fbb_pts, any order; only 0.5 <= fbb <= 0.7 enter the trend). The
 * trend is reproduced when both orderings are strictly monotone and
 * resolved, partly when the ends of either are ordered. */
drumca_regimes drumca_crit_regimes(const drumca_regime_point *fab_pts,
                                   size_t n_fab,
                                   const drumca_regime_point *fbb_pts,
                                   size_t n_fbb);

/* The same on the seed means of a sweep: fbb_se[i] holds the standard
 * errors of fbb_pts[i]'s axial_end and wavelength (NaN, one seed: 0).
 * drumca_crit_regimes is this with no standard errors, where every
 * strictly monotone step is resolved. */
drumca_regimes drumca_crit_regimes_se(const drumca_regime_point *fab_pts,
                                      size_t n_fab,
                                      const drumca_regime_point *fbb_pts,
                                      const drumca_regime_point *fbb_se,
                                      size_t n_fbb);

/* --------------------------------------------------------- one run dir -- */

/* Options of drumca_criteria_load. Negative times ask for the defaults. */
typedef struct drumca_criteria_opts {
  long t_early; /* C2's first time (default 1000) */
  long t_late;  /* C2's second time (default 10^4, or the run's end) */
  long t1;      /* C6's early time, and where its wavelength fit starts
                   (default 2500) */
} drumca_criteria_opts;

/* The widest drum whose slab fractions drumca_criteria keeps (wider drums
 * are refused by drumca_criteria_load). */
#define DRUMCA_CRIT_MAX_NX 256

/* Every single-run criterion of a run directory. */
typedef struct drumca_criteria {
  /* the run */
  int nx, ny, nz;
  double faa, fab, fbb, lambda, fill;
  long r, steps_done, h0;
  char status[32]; /* run.json's status */
  size_t n_samples;
  long t_end; /* the last sample's step */

  /* C1 */
  long c1_t; /* the first sample with t >= 100 (-1: none) */
  double c1_radial_index;
  long c1_snapshot; /* the snapshot at t = 100 if any, else the last
                       (-1: none) */
  double slab_phi[DRUMCA_CRIT_MAX_NX]; /* phi(x) of that snapshot */
  drumca_sandwich sandwich;
  long last_snapshot;            /* the last snapshot (-1: none) */
  drumca_sandwich sandwich_last; /* the sandwich test on it */
  drumca_verdict c1;

  /* C2 */
  drumca_banding early, late;
  drumca_verdict c2;

  /* C3 (single run: the measurement; the claim compares two runs) */
  double front_band_fraction;    /* face x = 0, of the last snapshot; NaN if
                                    none */
  double low_face_band_fraction; /* the same on the face x = nx - 1 */

  /* C4 */
  bool c4_measured;
  drumca_profile_shape shape;

  /* C5 */
  bool c5_measured;
  drumca_fig4 fig4;
  drumca_verdict c5;

  /* C6 */
  drumca_coarsening coarsening;
  drumca_verdict c6;
  /* The wavelength 2 pi / <k> against t from t1 to the end (growth_fit.h):
   * the thinned samples fitted, and the fits (growth.n = 0: no fit, or no
   * rho_y.npy). */
  size_t growth_n;
  double growth_t[DRUMCA_FIT_MAX_POINTS], growth_L[DRUMCA_FIT_MAX_POINTS];
  drumca_growth_fit growth;

  /* the end state, for C7 */
  double radial_end, axial_end, clean_end;
  int n_bands_end;
} drumca_criteria;

/* Reads run.json, timeseries.csv, rho_y.npy, profile_h.csv, grad_h.npy,
 * flux_a.npy, flux_b.npy, h_xy.npy and the last sigma_<t>.npy of dir and
 * fills *out. Optional files that are absent leave their criteria
 * unmeasured. DRUMCA_EINVAL when dir is not a run directory (no run.json
 * or timeseries.csv), DRUMCA_EFORMAT for a malformed file or a shape that
 * disagrees with run.json, DRUMCA_EIO when a file cannot be read,
 * DRUMCA_ENOMEM. DRUMCA_EINVAL too, before anything is read, when t_late
 * (given or the default) is not after t_early. opts may be NULL (all
 * defaults). */
drumca_status drumca_criteria_load(const char *dir,
                                   const drumca_criteria_opts *opts,
                                   drumca_criteria *out, drumca_error *err);

/* The regime point of a loaded run. */
drumca_regime_point drumca_criteria_regime_point(const drumca_criteria *c);

/* ------------------------------------------------ claims over two runs -- */

/* C3: bands reach the front wall with fbb = 1.0 (front_band_fraction of
 * that run >= DRUMCA_CRIT_FRONT_REACH) and not with fbb = 0.7 (< _NOREACH)
 * although that run has undulations (axial_index >= _UNDULATION_MIN).
 * Reproduced when all three hold, partly when two do. NaN: not measured. */
drumca_verdict drumca_crit_front_verdict(double front_rough,
                                         double front_smooth,
                                         double axial_smooth);

/* C4: the r = 30 profile is S-shaped, its upper plateau is wider, and the
 * slower run's profile is straighter (its bend at least
 * DRUMCA_CRIT_STRAIGHTEN_MIN smaller, relatively). Reproduced when all
 * three hold, partly when one or two do; not measured when either bend is
 * NaN. */
drumca_verdict drumca_crit_shape_verdict(const drumca_profile_shape *fast,
                                         const drumca_profile_shape *slow);

#endif
