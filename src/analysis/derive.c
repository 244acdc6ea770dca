/*
 * derive.c: the quantities the figures derive from a run's outputs that no
 * output file holds: the B-core height of a column and the plateaus of the
 * mean surface profile (definitions in derive.h and docs/figures.md).
 *
 * Invariant: pure functions of their arguments; no allocation, no I/O.
 */
#include "analysis/derive.h"

#include <math.h>
#include <stddef.h>

int drumca_core_height(const uint8_t *column, int h) {
  /* The surplus of B over A cells below k, maximised over k (the smallest
   * k on ties; k = 0 has surplus 0). */
  int best = 0, best_surplus = 0, surplus = 0;
  for (int k = 1; k <= h; k++) {
    surplus += column[k - 1] == 2 ? 1 : -1;
    if (surplus > best_surplus) {
      best_surplus = surplus;
      best = k;
    }
  }
  return best;
}

double drumca_plateau_threshold(const double *h, int nx) {
  if (h == NULL || nx < 2)
    return 0.0;
  double lo = h[0], hi = h[0];
  for (int x = 0; x < nx; x++) {
    if (isnan(h[x]))
      return 0.0;
    lo = h[x] < lo ? h[x] : lo;
    hi = h[x] > hi ? h[x] : hi;
  }
  return (hi - lo) / (4.0 * (double)(nx - 1));
}

int drumca_find_plateaus(const double *h, int nx, double tau,
                         drumca_plateau *upper, drumca_plateau *lower) {
  const drumca_plateau none = {-1, -1, NAN};
  *upper = none;
  *lower = none;
  int found = 0;
  int x = 0;
  while (x < nx - 1) {
    /* Grow a run x..end while the steps stay below tau. */
    int end = x;
    while (end < nx - 1 && !isnan(h[end]) && !isnan(h[end + 1]) &&
           fabs(h[end + 1] - h[end]) < tau)
      end++;
    if (end > x) {
      double sum = 0.0;
      for (int k = x; k <= end; k++)
        sum += h[k];
      const drumca_plateau p = {x, end, sum / (double)(end - x + 1)};
      if (found == 0 || p.h_mean > upper->h_mean)
        *upper = p;
      if (found == 0 || p.h_mean < lower->h_mean)
        *lower = p;
      found++;
      x = end;
    } else {
      x++;
    }
  }
  return found;
}
