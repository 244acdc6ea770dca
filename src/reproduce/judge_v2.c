/*
 * judge_v2.c: criteria version 2's terms and rules on seed values
 * (judge_v2.h; docs/criteria.md, V2.0 to V2.9).
 */
#include "judge_v2.h"

#include <math.h>

v2_stat v2_stat_of(const double *v, int n) {
  v2_stat s = {0, NAN, NAN, NAN};
  double sum = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) {
      sum += v[i];
      s.n++;
    }
  if (s.n == 0)
    return s;
  s.mean = sum / s.n;
  if (s.n < 2)
    return s;
  double ss = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i]))
      ss += (v[i] - s.mean) * (v[i] - s.mean);
  s.sd = sqrt(ss / (s.n - 1));
  s.se = s.sd / sqrt((double)s.n);
  return s;
}

double v2_nb_add(double nb, const double *v, int n) {
  const v2_stat s = v2_stat_of(v, n);
  if (s.n == 0)
    return nb;
  const double b = s.mean + V2_NB_SD * (s.n < 2 ? 0.0 : s.sd);
  return b > nb ? b : nb;
}

double v2_threshold(double t1, double nb) { return nb > t1 ? nb : t1; }

bool v2_floor(double q, double t1, double nb) {
  return q >= v2_threshold(t1, nb);
}

bool v2_null(double q, double nb) { return q <= nb; }

bool v2_resolved(double m1, double se1, double m2, double se2, bool rising) {
  const double a = isnan(se1) ? 0.0 : se1, b = isnan(se2) ? 0.0 : se2;
  const double d = rising ? m2 - m1 : m1 - m2;
  return d > V2_STEP_SE * sqrt(a * a + b * b);
}

double v2_undulation_threshold(double nb_axial) {
  return v2_threshold(DRUMCA_CRIT_UNDULATION_MIN, nb_axial);
}

double v2_straighten_threshold(const double *bend_r, int n) {
  const v2_stat s = v2_stat_of(bend_r, n);
  const double cv = s.sd / s.mean;
  /* NaN (one seed, or a zero mean) leaves the floor, as fmax does. */
  return fmax(DRUMCA_CRIT_STRAIGHTEN_MIN, 3.0 * sqrt(2.0) * fabs(cv));
}

drumca_verdict v2_parts(const bool *held, const bool *measured, int parts,
                        int partly_min) {
  int k = 0;
  for (int i = 0; i < parts; i++) {
    if (!measured[i])
      return DRUMCA_VERDICT_NOT_MEASURED;
    k += held[i];
  }
  return k == parts        ? DRUMCA_VERDICT_REPRODUCED
         : k >= partly_min ? DRUMCA_VERDICT_PARTLY
                           : DRUMCA_VERDICT_NOT_REPRODUCED;
}

bool v2_three_quarters(int k, int n) { return n > 0 && 4 * k >= 3 * n; }

v2_trend v2_fbb_trend(const double *fbb, const double *axial,
                      const double *axial_se, const double *wl,
                      const double *wl_se, int n, double U) {
  v2_trend g = {
      n, false, false, false, false, false, DRUMCA_VERDICT_NOT_MEASURED};
  enum { MAX = 16 };
  int idx[MAX];
  const int m = n < MAX ? n : MAX;
  for (int i = 0; i < m; i++)
    idx[i] = i;
  for (int i = 1; i < m; i++)
    for (int j = i; j > 0 && fbb[idx[j]] < fbb[idx[j - 1]]; j--) {
      const int t = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = t;
    }
  g.n = m;
  if (m < 2)
    return g;
  g.banded = true;
  for (int i = 0; i < m; i++)
    g.banded &= axial[idx[i]] >= U;
  /* Below U there is no wavelength and the axial index is a mixture's:
   * comparing such points compares noise (version 1's rule). */
  if (!g.banded) {
    g.verdict = DRUMCA_VERDICT_NOT_REPRODUCED;
    return g;
  }
  g.slower_resolved = g.longer_resolved = true;
  for (int i = 1; i < m; i++) {
    const int a = idx[i - 1], b = idx[i];
    g.slower_resolved &=
        v2_resolved(axial[a], axial_se[a], axial[b], axial_se[b], true);
    g.longer_resolved &= v2_resolved(wl[a], wl_se[a], wl[b], wl_se[b], false);
  }
  g.slower_ends = axial[idx[0]] < axial[idx[m - 1]];
  g.longer_ends = wl[idx[0]] > wl[idx[m - 1]];
  g.verdict = g.slower_resolved && g.longer_resolved ? DRUMCA_VERDICT_REPRODUCED
              : g.slower_ends || g.longer_ends       ? DRUMCA_VERDICT_PARTLY
                                               : DRUMCA_VERDICT_NOT_REPRODUCED;
  return g;
}

double v2_window_edge(const double *fab, const bool *segregates, int n) {
  double e = INFINITY;
  for (int i = 0; i < n; i++)
    if (fab[i] > 0.44 + 1e-9 && !segregates[i] && fab[i] < e)
      e = fab[i];
  return e;
}

double v2_distance(double t_on, double t_ref, double c, double e, double *d) {
  /* fmin and fmax would drop a NaN: an unmeasured term stays NaN. */
  const double lt = fabs(log10(t_on / t_ref));
  const double dt = isnan(lt) ? NAN : fmin(1.0, lt);
  const double dc = isnan(c) ? NAN : fmax(0.0, 0.5 - c) / 0.5;
  /* j: the sweep points of V2.1 from e up to (not including) 1.0; none
   * when the segregation ends at 1.0 or 1.2 (the paper's weakened at
   * fab = fbb, none above), one when it does not end by 1.2. */
  static const double points[] = {0.6, 0.8};
  int j = 0;
  if (isnan(e))
    j = -1;
  else if (isinf(e))
    j = 1;
  else
    for (int i = 0; i < 2; i++)
      j += points[i] >= e - 1e-9;
  const double dw = j < 0 ? NAN : fmin(1.0, j / 2.0);
  if (d != NULL) {
    d[0] = dt;
    d[1] = dc;
    d[2] = dw;
  }
  return dt + dc + dw;
}

/* Whether reading a ranks before reading b. */
static bool ranks_before(int a, int b, const int *R, const int *Q,
                         const double *D, const int *tie) {
  if (R[a] != R[b])
    return R[a] > R[b];
  if (Q[a] != Q[b])
    return Q[a] > Q[b];
  const double da = isnan(D[a]) ? INFINITY : round(100.0 * D[a]),
               db = isnan(D[b]) ? INFINITY : round(100.0 * D[b]);
  if (da != db)
    return da < db;
  return tie[a] < tie[b];
}

void v2_rank(const int *R, const int *Q, const double *D, const int *tie, int n,
             int *order) {
  for (int i = 0; i < n; i++)
    order[i] = i;
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && ranks_before(order[j], order[j - 1], R, Q, D, tie);
         j--) {
      const int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
}
