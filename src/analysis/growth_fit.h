/*
 * growth_fit.h: how the band wavelength of a run grows with time. Each
 * sample's wavelength is L = 2 pi / <k>, <k> the power-weighted mean
 * wavenumber of rho(y) - mean (k > 0); unlike k* (the spectrum's maximum,
 * which only takes the values 2 pi m / ny) it changes smoothly as bands
 * merge. L(t) is fitted to a logarithm, L = a + b ln t (least squares in
 * L), and to a power law, L = c t^alpha (least squares in ln L), over the
 * samples of a window thinned to about ten a decade. This is the
 * computation of studies/2026-12-16-coarsening/coarsening_fit.py, ported so
 * that `drumca criteria` and `drumca reproduce` need no Python;
 * docs/criteria.md, C6.
 *
 * Invariant: the functions only read their arguments and write their
 * outputs; they never print or exit. A fit that cannot be made (fewer than
 * DRUMCA_FIT_MIN_POINTS usable samples) has n = 0 and NaN everywhere, never
 * made-up numbers.
 *
 * Part of the program's analysis library (with criteria.h, which uses it);
 * not installed.
 */
#ifndef DRUMCA_GROWTH_FIT_H
#define DRUMCA_GROWTH_FIT_H

#include <stddef.h>

#include "drumca/status.h"

#define DRUMCA_FIT_PER_DECADE 10  /* thinning: samples kept a decade */
#define DRUMCA_FIT_MIN_POINTS 4   /* fewer: no fit */
#define DRUMCA_FIT_MAX_POINTS 128 /* the most a thinned window keeps */
#define DRUMCA_FIT_AIC_SAME 2.0   /* |AIC difference| below: no preference */

/* The power-weighted mean wavenumber of a power spectrum power[m], m = 0 ..
 * n - 1, at k = 2 pi m / ny: sum_{m >= 1} k P / sum_{m >= 1} P. NaN when
 * that power is zero (a constant profile) or n < 2. */
double drumca_mean_wavenumber(const double *power, size_t n, int ny);

/* k[i] = <k> of each of the n_samples profiles rho[i * ny .. + ny]
 * (rho_y.npy's rows), NaN for a constant profile: the one computation of
 * <k> behind drumca_wavelengths and criteria version 2's <k>(T).
 * DRUMCA_EINVAL when ny < 2, DRUMCA_ENOMEM (err set). */
drumca_status drumca_mean_wavenumbers(const double *rho, size_t n_samples,
                                      int ny, double *k, drumca_error *err);

/* L[i] = 2 pi / <k> of each of the n_samples profiles rho[i * ny .. + ny]
 * (rho_y.npy's rows), NaN where <k> is. DRUMCA_EINVAL when ny < 2,
 * DRUMCA_ENOMEM (err set). */
drumca_status drumca_wavelengths(const double *rho, size_t n_samples, int ny,
                                 double *L, drumca_error *err);

/* The samples a fit uses, as indices into t[0..n-1] (increasing): those
 * with t_from <= t <= t_to, t > 0 and L finite; when there are at least
 * DRUMCA_FIT_MIN_POINTS, thinned to the sample nearest (the first on a tie)
 * each of floor(10 log10(t_last / t_first)) + 1 times spaced evenly in
 * ln t from the first to the last, each index once (samples are evenly
 * spaced in t, so an unthinned fit is ruled by the last decade). At most
 * cap indices are written (the count of times is cut to cap). Returns the
 * count written. */
size_t drumca_fit_select(const double *t, const double *L, size_t n,
                         double t_from, double t_to, size_t *idx, size_t cap);

/* The two fits of L(t). Both are judged in the same currency, the residual
 * sum of squares of L itself: R^2 = 1 - RSS / TSS and the Akaike
 * information criterion AIC = n ln(RSS / n) + 2 * 2 (two parameters each;
 * -inf for an exact fit). */
typedef struct drumca_growth_fit {
  size_t n;            /* samples fitted; 0: no fit (everything NaN) */
  double t_lo, t_hi;   /* the first and the last */
  double log_a, log_b; /* L = a + b ln t */
  double log_rss, log_r2, log_aic;
  double pow_c, pow_alpha; /* L = c t^alpha */
  double pow_rss, pow_r2, pow_aic;
  double daic; /* AIC(log) - AIC(power) = n ln(RSS_log / RSS_power): > 0
                  when the power law fits better; NaN when a RSS is 0 */
} drumca_growth_fit;

/* Fits n points t[i] > 0, L[i] > 0 (DRUMCA_FIT_MIN_POINTS or more, else
 * n = 0 in the result). */
drumca_growth_fit drumca_fit_growth(const double *t, const double *L, size_t n);

/* Which fits better: "log" or "power" (the lower RSS) when |daic| >=
 * DRUMCA_FIT_AIC_SAME, "neither" when the data do not tell them apart, "no
 * fit" when n = 0. An exact fit (RSS 0, daic NaN) wins outright. */
const char *drumca_fit_better(const drumca_growth_fit *f);

#endif
