/*
 * ensemble.c: seed statistics and the ensemble verdict (ensemble.h).
 *
 * Invariant: only finite values enter a statistic; the verdict rule is
 * the one docs/criteria.md states, decided in integers so that "three
 * quarters of the seeds" has no rounding.
 */
#include "analysis/ensemble.h"

#include <math.h>

drumca_seed_stat drumca_seed_stat_of(const double *v, size_t n) {
  drumca_seed_stat s = {0, NAN, NAN};
  double sum = 0.0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(v[i])) {
      sum += v[i];
      s.n++;
    }
  if (s.n == 0)
    return s;
  s.mean = sum / (double)s.n;
  if (s.n < 2)
    return s;
  double ss = 0.0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(v[i]))
      ss += (v[i] - s.mean) * (v[i] - s.mean);
  s.se = sqrt(ss / (double)(s.n - 1) / (double)s.n);
  return s;
}

size_t drumca_count_at_least(const double *v, size_t n, double min) {
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    k += isfinite(v[i]) && v[i] >= min;
  return k;
}

size_t drumca_count_below(const double *v, size_t n, double max) {
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    k += isfinite(v[i]) && v[i] < max;
  return k;
}

size_t drumca_ensemble_support(const drumca_ensemble_verdict *e,
                               drumca_verdict v) {
  switch (v) {
  case DRUMCA_VERDICT_REPRODUCED:
    return e->reproduced;
  case DRUMCA_VERDICT_PARTLY:
    return e->reproduced + e->partly;
  case DRUMCA_VERDICT_NOT_REPRODUCED:
    return e->not_reproduced;
  case DRUMCA_VERDICT_NOT_MEASURABLE:
    return e->not_measurable;
  case DRUMCA_VERDICT_NOT_MEASURED:
  default:
    return e->not_measured;
  }
}

drumca_ensemble_verdict drumca_ensemble_verdict_of(const drumca_verdict *v,
                                                   size_t n) {
  drumca_ensemble_verdict e = {
      DRUMCA_VERDICT_NOT_MEASURED, n, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < n; i++)
    switch (v[i]) {
    case DRUMCA_VERDICT_REPRODUCED:
      e.reproduced++;
      break;
    case DRUMCA_VERDICT_PARTLY:
      e.partly++;
      break;
    case DRUMCA_VERDICT_NOT_REPRODUCED:
      e.not_reproduced++;
      break;
    case DRUMCA_VERDICT_NOT_MEASURABLE:
      e.not_measurable++;
      break;
    case DRUMCA_VERDICT_NOT_MEASURED:
    default:
      e.not_measured++;
      break;
    }
  const size_t measured = e.reproduced + e.partly + e.not_reproduced;
  if (measured == 0)
    e.verdict = e.not_measurable > 0 ? DRUMCA_VERDICT_NOT_MEASURABLE
                                     : DRUMCA_VERDICT_NOT_MEASURED;
  else if (4 * e.reproduced >= 3 * n)
    e.verdict = DRUMCA_VERDICT_REPRODUCED;
  else if (4 * (e.reproduced + e.partly) >= n)
    e.verdict = DRUMCA_VERDICT_PARTLY;
  else
    e.verdict = DRUMCA_VERDICT_NOT_REPRODUCED;
  e.support = drumca_ensemble_support(&e, e.verdict);
  return e;
}
