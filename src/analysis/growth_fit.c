/*
 * growth_fit.c: the band wavelength L(t) = 2 pi / <k> and its logarithmic
 * and power-law fits (growth_fit.h), matching
 * studies/2026-12-16-coarsening/coarsening_fit.py sample for sample.
 *
 * Invariant: no function keeps state; drumca_wavelengths frees its
 * spectrum workspace on every path; a fit of fewer than
 * DRUMCA_FIT_MIN_POINTS points is n = 0 and all NaN.
 */
#include "analysis/growth_fit.h"

#include <math.h>
#include <stdbool.h>

#include "drumca/observe.h"

#define FIT_TWO_PI 6.283185307179586476925286766559

double drumca_mean_wavenumber(const double *power, size_t n, int ny) {
  double total = 0.0, moment = 0.0;
  for (size_t m = 1; m < n; m++) {
    total += power[m];
    moment += power[m] * (FIT_TWO_PI * (double)m / ny);
  }
  return total > 0.0 ? moment / total : NAN;
}

drumca_status drumca_mean_wavenumbers(const double *rho, size_t n_samples,
                                      int ny, double *k, drumca_error *err) {
  if (ny < 2)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "a wavelength needs ny >= 2 slices (got %d)", ny);
  drumca_spectrum *spec;
  const drumca_status st = drumca_spectrum_alloc(ny, &spec, err);
  if (st != DRUMCA_OK)
    return st;
  for (size_t i = 0; i < n_samples; i++) {
    drumca_spectrum_compute(spec, rho + i * (size_t)ny);
    size_t nm = 0;
    const double *p = drumca_spectrum_power(spec, &nm);
    k[i] = drumca_mean_wavenumber(p, nm, ny);
  }
  drumca_spectrum_free(spec);
  return DRUMCA_OK;
}

drumca_status drumca_wavelengths(const double *rho, size_t n_samples, int ny,
                                 double *L, drumca_error *err) {
  const drumca_status st = drumca_mean_wavenumbers(rho, n_samples, ny, L, err);
  if (st != DRUMCA_OK)
    return st;
  for (size_t i = 0; i < n_samples; i++)
    L[i] = FIT_TWO_PI / L[i];
  return DRUMCA_OK;
}

size_t drumca_fit_select(const double *t, const double *L, size_t n,
                         double t_from, double t_to, size_t *idx, size_t cap) {
  size_t first = n, last = n, count = 0;
  for (size_t i = 0; i < n; i++)
    if (t[i] >= t_from && t[i] <= t_to && t[i] > 0 && isfinite(L[i])) {
      if (first == n)
        first = i;
      last = i;
      count++;
    }
  if (count < DRUMCA_FIT_MIN_POINTS) {
    /* Too few to fit: all of them, for the caller to see why. */
    size_t k = 0;
    for (size_t i = first; i < n && i <= last && k < cap; i++)
      if (t[i] >= t_from && t[i] <= t_to && t[i] > 0 && isfinite(L[i]))
        idx[k++] = i;
    return k;
  }
  /* numpy.geomspace(t_first, t_last, num) with its exact end points. */
  const double lo = log(t[first]), hi = log(t[last]);
  size_t num = (size_t)floor(10.0 * log10(t[last] / t[first])) + 1;
  if (num > cap)
    num = cap;
  size_t k = 0;
  for (size_t j = 0; j < num; j++) {
    const double want =
        j == 0         ? t[first]
        : j + 1 == num ? t[last]
                       : exp(lo + (hi - lo) * (double)j / (double)(num - 1));
    size_t best = n;
    for (size_t i = first; i <= last; i++) {
      if (!(t[i] >= t_from && t[i] <= t_to && isfinite(L[i])))
        continue;
      if (best == n || fabs(t[i] - want) < fabs(t[best] - want))
        best = i;
    }
    /* The wanted times increase, so their nearest samples do too: a repeat
     * is always the previous one (numpy.unique of a sorted list). */
    if (k == 0 || idx[k - 1] != best)
      idx[k++] = best;
  }
  return k;
}

/* Ordinary least squares y = p0 + p1 x over n points, in centred sums. */
static void line_fit(const double *x, const double *y, size_t n, double *p0,
                     double *p1) {
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < n; i++) {
    mx += x[i];
    my += y[i];
  }
  mx /= (double)n;
  my /= (double)n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; i++) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  *p1 = sxx > 0.0 ? sxy / sxx : NAN;
  *p0 = my - *p1 * mx;
}

static double aic(double rss, size_t n) {
  return (double)n * log(rss / (double)n) + 2.0 * 2.0;
}

drumca_growth_fit drumca_fit_growth(const double *t, const double *L,
                                    size_t n) {
  drumca_growth_fit f = {0,   NAN, NAN, NAN, NAN, NAN, NAN,
                         NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  if (n < DRUMCA_FIT_MIN_POINTS || n > DRUMCA_FIT_MAX_POINTS)
    return f;
  double lt[DRUMCA_FIT_MAX_POINTS], lL[DRUMCA_FIT_MAX_POINTS];
  double mean = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!(t[i] > 0) || !(L[i] > 0) || !isfinite(t[i]) || !isfinite(L[i]))
      return f;
    lt[i] = log(t[i]);
    lL[i] = log(L[i]);
    mean += L[i];
  }
  mean /= (double)n;
  double lnc = 0.0;
  line_fit(lt, L, n, &f.log_a, &f.log_b);
  line_fit(lt, lL, n, &lnc, &f.pow_alpha);
  f.pow_c = exp(lnc);
  double tss = 0.0, rl = 0.0, rp = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double el = L[i] - (f.log_a + f.log_b * lt[i]);
    const double ep = L[i] - f.pow_c * exp(f.pow_alpha * lt[i]);
    rl += el * el;
    rp += ep * ep;
    tss += (L[i] - mean) * (L[i] - mean);
  }
  f.n = n;
  f.t_lo = t[0];
  f.t_hi = t[n - 1];
  f.log_rss = rl;
  f.pow_rss = rp;
  f.log_r2 = tss > 0.0 ? 1.0 - rl / tss : NAN;
  f.pow_r2 = tss > 0.0 ? 1.0 - rp / tss : NAN;
  f.log_aic = aic(rl, n);
  f.pow_aic = aic(rp, n);
  f.daic = rl > 0.0 && rp > 0.0 ? (double)n * log(rl / rp) : NAN;
  return f;
}

const char *drumca_fit_better(const drumca_growth_fit *f) {
  if (f->n == 0)
    return "no fit";
  if (isnan(f->daic)) {
    const bool log0 = f->log_rss == 0.0, pow0 = f->pow_rss == 0.0;
    return log0 && !pow0 ? "log" : pow0 && !log0 ? "power" : "neither";
  }
  if (fabs(f->daic) < DRUMCA_FIT_AIC_SAME)
    return "neither";
  return f->daic > 0 ? "power" : "log";
}
