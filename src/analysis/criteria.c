/*
 * criteria.c: the paper's claims as measured criteria (criteria.h,
 * docs/criteria.md): pure functions on arrays, and the glue that applies
 * them to a finished run directory read through io/rundir_read.h.
 *
 * Invariant: the pure functions allocate nothing and read only their
 * arguments; drumca_criteria_load takes every array from the reader, which
 * checked its shape against run.json, frees everything it allocated on every
 * path, and marks what it could not measure (NaN, -1, NOT_MEASURED) instead
 * of guessing.
 */
#define _POSIX_C_SOURCE 200809L
#include "analysis/criteria.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/observe.h"
#include "io/rundir_read.h"

#define CRIT_TWO_PI 6.283185307179586476925286766559

const char *drumca_verdict_name(drumca_verdict v) {
  switch (v) {
  case DRUMCA_VERDICT_REPRODUCED:
    return "reproduced";
  case DRUMCA_VERDICT_PARTLY:
    return "partly";
  case DRUMCA_VERDICT_NOT_REPRODUCED:
    return "not reproduced";
  case DRUMCA_VERDICT_NOT_MEASURABLE:
    return "not measurable";
  case DRUMCA_VERDICT_NOT_MEASURED:
  default:
    return "not measured";
  }
}

/* ------------------------------------------------------------------ C1 -- */

void drumca_crit_slab_phi(const uint8_t *sigma, int nx, int ny, int nz,
                          double *phi, long *count) {
  const size_t per_slab = (size_t)ny * (size_t)nz;
  for (int x = 0; x < nx; x++) {
    const uint8_t *s = sigma + (size_t)x * per_slab;
    long b = 0, n = 0;
    for (size_t i = 0; i < per_slab; i++) {
      n += s[i] != 0;
      b += s[i] == 2;
    }
    phi[x] = n > 0 ? (double)b / (double)n : 0.0;
    if (count != NULL)
      count[x] = n;
  }
}

/* Middle column test of docs/observables.md, in integers. */
static bool is_middle(int x, int nx) {
  const int d = 4 * x + 2 - 2 * nx;
  return (d < 0 ? -d : d) < nx;
}

drumca_sandwich drumca_crit_sandwich(const double *phi, const long *count,
                                     int nx, int ny) {
  drumca_sandwich s = {-1, NAN, NAN, NAN, NAN, false};
  double sum_high = 0.0, sum_low = 0.0;
  int n_high = 0, n_low = 0;
  for (int x = 0; x < nx; x++) {
    if (count[x] < (long)ny || count[x] == 0)
      continue;
    if (is_middle(x, nx)) {
      if (s.x_mid < 0 || phi[x] > s.phi_mid) {
        s.x_mid = x;
        s.phi_mid = phi[x];
      }
    } else if (2 * x < nx) {
      sum_high += phi[x];
      n_high++;
    } else {
      sum_low += phi[x];
      n_low++;
    }
  }
  if (n_high > 0)
    s.phi_high = sum_high / n_high;
  if (n_low > 0)
    s.phi_low = sum_low / n_low;
  if (s.x_mid >= 0 && n_high > 0 && n_low > 0) {
    const double a = s.phi_mid - s.phi_high, b = s.phi_mid - s.phi_low;
    s.margin = a < b ? a : b;
    s.holds = s.margin >= DRUMCA_CRIT_SANDWICH_MIN;
  }
  return s;
}

/* ------------------------------------------------------------------ C2 -- */

double drumca_crit_clean_fraction(const double *rho, int ny) {
  if (ny < 1)
    return 0.0;
  int clean = 0;
  for (int y = 0; y < ny; y++)
    clean += rho[y] < DRUMCA_CRIT_CLEAN_LO || rho[y] > DRUMCA_CRIT_CLEAN_HI;
  return (double)clean / ny;
}

static void banding_flags(drumca_banding *b) {
  b->complete = b->clean_fraction >= DRUMCA_CRIT_COMPLETE_MIN;
  b->undulations = b->axial_index >= DRUMCA_CRIT_UNDULATION_MIN;
}

drumca_banding drumca_crit_banding(const double *rho, int ny, double phi,
                                   long t) {
  drumca_banding b;
  b.t = t;
  b.axial_index = drumca_axial_index(rho, ny, phi);
  b.clean_fraction = drumca_crit_clean_fraction(rho, ny);
  b.n_bands = drumca_count_bands(rho, ny, phi, DRUMCA_BAND_DELTA);
  banding_flags(&b);
  return b;
}

/* ------------------------------------------------------------------ C3 -- */

double drumca_crit_face_band_fraction(const uint8_t *sigma, int nx, int ny,
                                      int nz, int x) {
  if (ny < 1 || x < 0 || x >= nx)
    return 0.0;
  int banded = 0;
  for (int y = 0; y < ny; y++) {
    const uint8_t *c =
        sigma + ((size_t)x * (size_t)ny + (size_t)y) * (size_t)nz;
    int b = 0, n = 0;
    for (int z = 0; z < nz; z++) {
      n += c[z] != 0;
      b += c[z] == 2;
    }
    banded += n > 0 && (double)b > DRUMCA_CRIT_FRONT_B * n;
  }
  return (double)banded / ny;
}

drumca_verdict drumca_crit_front_verdict(double front_rough,
                                         double front_smooth,
                                         double axial_smooth) {
  if (isnan(front_rough) || isnan(front_smooth) || isnan(axial_smooth))
    return DRUMCA_VERDICT_NOT_MEASURED;
  const int held = (front_rough >= DRUMCA_CRIT_FRONT_REACH) +
                   (front_smooth < DRUMCA_CRIT_FRONT_NOREACH) +
                   (axial_smooth >= DRUMCA_CRIT_UNDULATION_MIN);
  return held == 3   ? DRUMCA_VERDICT_REPRODUCED
         : held == 2 ? DRUMCA_VERDICT_PARTLY
                     : DRUMCA_VERDICT_NOT_REPRODUCED;
}

/* ------------------------------------------------------------------ C4 -- */

drumca_profile_shape drumca_crit_profile_shape(const double *h, int nx) {
  drumca_profile_shape s;
  memset(&s, 0, sizeof s);
  s.straightness = NAN;
  s.bend = NAN;
  s.slope_offset = NAN;
  s.steepest = -1;
  const double tau = drumca_plateau_threshold(h, nx);
  s.n_plateaus = drumca_find_plateaus(h, nx, tau, &s.upper, &s.lower);
  if (s.n_plateaus >= 1) {
    s.upper_width = s.upper.x1 - s.upper.x0 + 1;
    s.lower_width = s.lower.x1 - s.lower.x0 + 1;
  }
  bool finite = nx >= 3;
  for (int x = 0; finite && x < nx; x++)
    finite = !isnan(h[x]);
  if (!finite || h[0] <= h[nx - 1])
    return s;
  /* The steps down the slope, s_i = h(i) - h(i+1) between columns i and
   * i+1, at x = i + 1/2. */
  double total = 0, moment = 0, steepest = -INFINITY;
  for (int i = 0; i + 1 < nx; i++) {
    const double step = h[i] - h[i + 1];
    total += step;
    moment += (i + 0.5) * step;
    if (step > steepest) {
      steepest = step;
      s.steepest = i;
    }
  }
  const double ends = 0.5 * ((h[0] - h[1]) + (h[nx - 2] - h[nx - 1]));
  s.bend = ends > 0 ? steepest / ends : INFINITY;
  s.slope_offset = moment / total - 0.5 * (nx - 1);
  s.s_shape =
      s.steepest > 0 && s.steepest < nx - 2 && s.bend >= DRUMCA_CRIT_BEND_MIN;
  s.upper_wider = s.slope_offset >= DRUMCA_CRIT_OFFSET_MIN;
  double worst = 0.0;
  for (int x = 0; x < nx; x++) {
    const double chord =
        h[0] + (h[nx - 1] - h[0]) * (double)x / (double)(nx - 1);
    const double d = fabs(h[x] - chord);
    worst = d > worst ? d : worst;
  }
  s.straightness = worst / (h[0] - h[nx - 1]);
  return s;
}

drumca_verdict drumca_crit_shape_verdict(const drumca_profile_shape *fast,
                                         const drumca_profile_shape *slow) {
  if (fast == NULL || slow == NULL || isnan(fast->bend) || isnan(slow->bend))
    return DRUMCA_VERDICT_NOT_MEASURED;
  const int held = fast->s_shape + fast->upper_wider +
                   (slow->bend < (1 - DRUMCA_CRIT_STRAIGHTEN_MIN) * fast->bend);
  return held == 3   ? DRUMCA_VERDICT_REPRODUCED
         : held >= 1 ? DRUMCA_VERDICT_PARTLY
                     : DRUMCA_VERDICT_NOT_REPRODUCED;
}

/* ------------------------------------------------------------------ C5 -- */

double drumca_crit_pearson(const double *a, const double *b,
                           const unsigned char *use, size_t n) {
  double sa = 0.0, sb = 0.0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++) {
    if ((use != NULL && !use[i]) || !isfinite(a[i]) || !isfinite(b[i]))
      continue;
    sa += a[i];
    sb += b[i];
    m++;
  }
  if (m < 3)
    return NAN;
  const double ma = sa / (double)m, mb = sb / (double)m;
  double saa = 0.0, sbb = 0.0, sab = 0.0;
  for (size_t i = 0; i < n; i++) {
    if ((use != NULL && !use[i]) || !isfinite(a[i]) || !isfinite(b[i]))
      continue;
    const double da = a[i] - ma, db = b[i] - mb;
    saa += da * da;
    sbb += db * db;
    sab += da * db;
  }
  if (saa <= 0.0 || sbb <= 0.0)
    return NAN;
  return sab / sqrt(saa * sbb);
}

drumca_fig4 drumca_crit_fig4(const double *grad, const double *flux_a,
                             const double *flux_b, const double *h_xy, int nx,
                             int ny) {
  drumca_fig4 f;
  memset(&f, 0, sizeof f);
  const size_t cols = (size_t)nx * (size_t)ny;
  double sh = 0.0, sl = 0.0;
  long nh = 0, nl = 0;
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      const double g = -grad[(size_t)x * (size_t)ny + (size_t)y];
      if (2 * x < nx) {
        sh += g;
        nh++;
      } else {
        sl += g;
        nl++;
      }
    }
  f.grad_high = nh > 0 ? sh / (double)nh : NAN;
  f.grad_low = nl > 0 ? sl / (double)nl : NAN;
  f.asymmetry = f.grad_low != 0.0 ? f.grad_high / f.grad_low : NAN;
  f.asymmetric = fabs(f.asymmetry - 1.0) >= DRUMCA_CRIT_ASYMMETRY_MIN;

  /* -dh/dy against the axial flux components, over occupied columns. */
  unsigned char *use = malloc(cols);
  double *downhill = malloc(cols * sizeof *downhill);
  if (use == NULL || downhill == NULL) {
    free(use);
    free(downhill);
    f.corr_a = f.corr_b = NAN;
    return f;
  }
  for (size_t i = 0; i < cols; i++) {
    use[i] = h_xy[i] >= 1.0;
    f.n_columns += use[i];
    downhill[i] = -grad[cols + i];
  }
  f.corr_b = drumca_crit_pearson(flux_b + cols, downhill, use, cols);
  f.corr_a = drumca_crit_pearson(flux_a + cols, downhill, use, cols);
  free(use);
  free(downhill);
  f.b_follows = f.corr_b >= DRUMCA_CRIT_CORR_B_MIN &&
                f.corr_b - f.corr_a >= DRUMCA_CRIT_CORR_GAP_MIN;
  return f;
}

/* ------------------------------------------------------------------ C6 -- */

void drumca_crit_window(const double *t, size_t n, double T, size_t m,
                        size_t *lo, size_t *hi) {
  if (m > n)
    m = n;
  /* The m samples nearest T form a contiguous window of the sorted times:
   * grow it from the nearest sample towards the nearer neighbour (the
   * earlier one on a tie). */
  size_t near = 0;
  for (size_t i = 1; i < n; i++)
    if (fabs(t[i] - T) < fabs(t[near] - T))
      near = i;
  size_t a = near, b = near;
  while (b - a + 1 < m) {
    if (a == 0)
      b++;
    else if (b == n - 1)
      a--;
    else if (fabs(t[a - 1] - T) <= fabs(t[b + 1] - T))
      a--;
    else
      b++;
  }
  *lo = a;
  *hi = b;
}

drumca_coarsening drumca_crit_coarsening(const double *t, const double *k,
                                         size_t n, long t1) {
  drumca_coarsening c = {t1,  -1,  -1,  -1,  -1,    NAN,
                         NAN, NAN, NAN, NAN, false, false};
  if (n == 0)
    return c;
  const size_t m =
      n < DRUMCA_CRIT_KSTAR_SAMPLES ? n : DRUMCA_CRIT_KSTAR_SAMPLES;
  size_t lo, hi;
  drumca_crit_window(t, n, (double)t1, DRUMCA_CRIT_KSTAR_SAMPLES, &lo, &hi);
  double se = 0.0, sl = 0.0;
  for (size_t i = lo; i <= hi; i++)
    se += k[i];
  for (size_t i = n - m; i < n; i++)
    sl += k[i];
  c.t_early_lo = (long)t[lo];
  c.t_early_hi = (long)t[hi];
  c.t_late_lo = (long)t[n - m];
  c.t_late_hi = (long)t[n - 1];
  c.k_early = se / (double)m;
  c.k_late = sl / (double)m;
  c.wl_early = c.k_early > 0.0 ? CRIT_TWO_PI / c.k_early : NAN;
  c.wl_late = c.k_late > 0.0 ? CRIT_TWO_PI / c.k_late : NAN;
  c.fall = c.k_early > 0.0 ? 1.0 - c.k_late / c.k_early : NAN;
  c.coarsens = c.fall >= DRUMCA_CRIT_COARSEN_MIN;
  c.measurable = hi < n - m;
  return c;
}

/* ------------------------------------------------------------------ C7 -- */

static drumca_verdict count_verdict(int n, int ok) {
  if (n == 0)
    return DRUMCA_VERDICT_NOT_MEASURED;
  return ok == n  ? DRUMCA_VERDICT_REPRODUCED
         : ok > 0 ? DRUMCA_VERDICT_PARTLY
                  : DRUMCA_VERDICT_NOT_REPRODUCED;
}

/* Whether every step from a to b (b - a > 0 when rising) exceeds the
 * combined standard error; a NaN error (one seed) counts as 0. */
static bool step_resolved(double a, double se_a, double b, double se_b,
                          bool rising) {
  const double ea = isnan(se_a) ? 0.0 : se_a, eb = isnan(se_b) ? 0.0 : se_b;
  const double d = rising ? b - a : a - b;
  return d > sqrt(ea * ea + eb * eb);
}

drumca_regimes drumca_crit_regimes(const drumca_regime_point *fab_pts,
                                   size_t n_fab,
                                   const drumca_regime_point *fbb_pts,
                                   size_t n_fbb) {
  return drumca_crit_regimes_se(fab_pts, n_fab, fbb_pts, NULL, n_fbb);
}

drumca_regimes drumca_crit_regimes_se(const drumca_regime_point *fab_pts,
                                      size_t n_fab,
                                      const drumca_regime_point *fbb_pts,
                                      const drumca_regime_point *fbb_se,
                                      size_t n_fbb) {
  drumca_regimes g;
  memset(&g, 0, sizeof g);
  for (size_t i = 0; i < n_fab; i++) {
    const drumca_regime_point *p = &fab_pts[i];
    if (p->fab > p->fbb) {
      g.n_none++;
      g.n_none_ok += p->radial_end < DRUMCA_CRIT_NONE_RADIAL_MAX &&
                     p->axial_end < DRUMCA_CRIT_NONE_AXIAL_MAX;
    }
    if (p->fab > 0.2 && p->fab < 0.8) {
      g.n_complete++;
      g.n_complete_ok += p->clean_end >= DRUMCA_CRIT_COMPLETE_MIN;
    }
  }
  g.none = count_verdict(g.n_none, g.n_none_ok);
  g.complete = count_verdict(g.n_complete, g.n_complete_ok);

  /* The fbb trend: the points with 0.5 <= fbb <= 0.7 (a little slack for
   * decimal input), sorted by fbb. */
  drumca_regime_point pts[16], se[16];
  const drumca_regime_point zero = {0, 0, 0, 0, 0, 0};
  size_t m = 0;
  for (size_t i = 0; i < n_fbb && m < 16; i++)
    if (fbb_pts[i].fbb >= 0.5 - 1e-9 && fbb_pts[i].fbb <= 0.7 + 1e-9) {
      se[m] = fbb_se != NULL ? fbb_se[i] : zero;
      pts[m++] = fbb_pts[i];
    }
  for (size_t i = 1; i < m; i++)
    for (size_t j = i; j > 0 && pts[j].fbb < pts[j - 1].fbb; j--) {
      const drumca_regime_point tmp = pts[j], tse = se[j];
      pts[j] = pts[j - 1];
      pts[j - 1] = tmp;
      se[j] = se[j - 1];
      se[j - 1] = tse;
    }
  g.n_fbb = (int)m;
  g.fbb_banded = m >= 2;
  for (size_t i = 0; i < m; i++)
    g.fbb_banded &= pts[i].axial_end >= DRUMCA_CRIT_UNDULATION_MIN;
  /* A point without undulations has no wavelength, and its axial index is
   * the random mixture's floor: comparing such points compares noise. */
  if (m >= 2 && !g.fbb_banded) {
    g.fbb_trend = DRUMCA_VERDICT_NOT_REPRODUCED;
  } else if (m >= 2) {
    g.slower_monotone = g.longer_monotone = true;
    g.slower_resolved = g.longer_resolved = true;
    for (size_t i = 1; i < m; i++) {
      g.slower_monotone &= pts[i].axial_end > pts[i - 1].axial_end;
      /* NaN (no k*) compares false: not longer. */
      g.longer_monotone &= pts[i].wavelength < pts[i - 1].wavelength;
      g.slower_resolved &=
          step_resolved(pts[i - 1].axial_end, se[i - 1].axial_end,
                        pts[i].axial_end, se[i].axial_end, true);
      g.longer_resolved &=
          step_resolved(pts[i - 1].wavelength, se[i - 1].wavelength,
                        pts[i].wavelength, se[i].wavelength, false);
    }
    g.slower_ends = pts[0].axial_end < pts[m - 1].axial_end;
    g.longer_ends = pts[0].wavelength > pts[m - 1].wavelength;
    /* A difference within the error bars is an ordering the next ensemble
     * may reverse: monotone alone is only partly. */
    g.fbb_trend =
        g.slower_resolved && g.longer_resolved ? DRUMCA_VERDICT_REPRODUCED
        : g.slower_ends || g.longer_ends       ? DRUMCA_VERDICT_PARTLY
                                               : DRUMCA_VERDICT_NOT_REPRODUCED;
  }
  const drumca_verdict parts[3] = {g.none, g.complete, g.fbb_trend};
  int measured = 0, full = 0, some = 0;
  for (int i = 0; i < 3; i++) {
    measured += parts[i] != DRUMCA_VERDICT_NOT_MEASURED;
    full += parts[i] == DRUMCA_VERDICT_REPRODUCED;
    some += parts[i] == DRUMCA_VERDICT_PARTLY;
  }
  g.overall = measured == 0      ? DRUMCA_VERDICT_NOT_MEASURED
              : full == measured ? DRUMCA_VERDICT_REPRODUCED
              : full + some > 0  ? DRUMCA_VERDICT_PARTLY
                                 : DRUMCA_VERDICT_NOT_REPRODUCED;
  return g;
}

/* ----------------------------------------------------------- one run -- */

/* run.json through the reader; the widths this module's arrays hold
 * (DRUMCA_CRIT_MAX_NX slabs) are its own limit. */
static drumca_status load_runjson(const char *dir, drumca_criteria *c,
                                  drumca_error *err) {
  drumca_rundir_info info;
  drumca_status st = drumca_rundir_read_info(dir, &info, err);
  if (st != DRUMCA_OK)
    return st;
  if (info.nx > DRUMCA_CRIT_MAX_NX || info.nz > 1 << 16) {
    char path[DRUMCA_RUNDIR_PATH_MAX];
    drumca_rundir_path(path, sizeof path, dir, "run.json", err);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: nx, ny, nz missing or out of range (nx <= %d)",
                       path, DRUMCA_CRIT_MAX_NX);
  }
  c->nx = info.nx;
  c->ny = info.ny;
  c->nz = info.nz;
  c->faa = info.faa;
  c->fab = info.fab;
  c->fbb = info.fbb;
  c->lambda = info.lambda;
  c->fill = info.fill;
  c->r = info.r;
  c->h0 = info.h0;
  c->steps_done = info.steps_done;
  snprintf(c->status, sizeof c->status, "%s", info.status);
  return DRUMCA_OK;
}

/* The index of the sample nearest `want` (the earlier one on a tie). */
static size_t nearest(const double *t, size_t n, long want) {
  size_t best = 0;
  for (size_t i = 1; i < n; i++)
    if (fabs(t[i] - (double)want) < fabs(t[best] - (double)want))
      best = i;
  return best;
}

static drumca_banding banding_at(const drumca_criteria *c, const double *t,
                                 const double *axial, const double *bands,
                                 const double *rho, size_t i) {
  drumca_banding b;
  b.t = (long)t[i];
  b.axial_index = axial[i];
  b.n_bands = (int)bands[i];
  b.clean_fraction =
      rho != NULL ? drumca_crit_clean_fraction(rho + i * (size_t)c->ny, c->ny)
                  : NAN;
  banding_flags(&b);
  return b;
}

static drumca_verdict verdict_c1(const drumca_criteria *c) {
  if (isnan(c->c1_radial_index) || c->c1_snapshot < 0)
    return DRUMCA_VERDICT_NOT_MEASURED;
  const int held =
      (c->c1_radial_index >= DRUMCA_CRIT_RADIAL_MIN) + c->sandwich.holds;
  return held == 2   ? DRUMCA_VERDICT_REPRODUCED
         : held == 1 ? DRUMCA_VERDICT_PARTLY
                     : DRUMCA_VERDICT_NOT_REPRODUCED;
}

static drumca_verdict verdict_c2(const drumca_criteria *c) {
  const drumca_banding *e = &c->early, *l = &c->late;
  if (e->t < 0 || isnan(l->clean_fraction))
    return DRUMCA_VERDICT_NOT_MEASURED;
  if (e->undulations && l->complete && l->n_bands < e->n_bands)
    return DRUMCA_VERDICT_REPRODUCED;
  if (e->undulations || l->undulations)
    return DRUMCA_VERDICT_PARTLY;
  return DRUMCA_VERDICT_NOT_REPRODUCED;
}

/* C6's wavelength fit: L(t) of every sample, the samples from t1 on that
 * the fit uses, and the fit. */
static drumca_status load_growth(drumca_criteria *c, const double *t,
                                 const double *rho, size_t n, long t1,
                                 drumca_error *err) {
  double *L = malloc(n * sizeof *L);
  if (L == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory");
  drumca_status st = drumca_wavelengths(rho, n, c->ny, L, err);
  if (st == DRUMCA_OK) {
    size_t idx[DRUMCA_FIT_MAX_POINTS];
    c->growth_n = drumca_fit_select(t, L, n, (double)t1, INFINITY, idx,
                                    DRUMCA_FIT_MAX_POINTS);
    for (size_t i = 0; i < c->growth_n; i++) {
      c->growth_t[i] = t[idx[i]];
      c->growth_L[i] = L[idx[i]];
    }
    c->growth = drumca_fit_growth(c->growth_t, c->growth_L, c->growth_n);
  }
  free(L);
  return st;
}

static drumca_status load_series(const char *dir, drumca_criteria *c,
                                 const drumca_criteria_opts *o,
                                 drumca_error *err) {
  drumca_table ts;
  drumca_status st = drumca_rundir_read_timeseries(dir, &ts, NULL, err);
  if (st != DRUMCA_OK)
    return st;
  const double *t = drumca_table_column(&ts, "t");
  const double *radial = drumca_table_column(&ts, "radial_index");
  const double *axial = drumca_table_column(&ts, "axial_index");
  const double *kstar = drumca_table_column(&ts, "k_star");
  const double *bands = drumca_table_column(&ts, "n_bands");
  char path[DRUMCA_RUNDIR_PATH_MAX];
  if (radial == NULL || axial == NULL || kstar == NULL || bands == NULL ||
      ts.nrows == 0) {
    drumca_table_free(&ts);
    drumca_rundir_path(path, sizeof path, dir, "timeseries.csv", err);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "%s: no samples, or a column of t, radial_index, "
                       "axial_index, k_star, n_bands is missing",
                       path);
  }
  const size_t n = ts.nrows;
  c->n_samples = n;
  c->t_end = (long)t[n - 1];

  /* rho_y.npy: optional (a killed run may lack it), but when it is there
   * it holds one row per sample. */
  double *rho = NULL;
  size_t rows = 0;
  bool absent = false;
  st = drumca_rundir_read_rho(dir, c->ny, &rho, &rows, &absent, err);
  if (st == DRUMCA_OK && !absent && rows != n) {
    drumca_rundir_path(path, sizeof path, dir, "rho_y.npy", err);
    st = drumca_fail(err, DRUMCA_EFORMAT,
                     "%s: %zu rows, timeseries.csv has %zu", path, rows, n);
  }
  if (st != DRUMCA_OK) {
    free(rho);
    drumca_table_free(&ts);
    return st;
  }

  /* C1: the first sample with t >= 100. */
  c->c1_t = -1;
  c->c1_radial_index = NAN;
  for (size_t i = 0; i < n; i++)
    if (t[i] >= DRUMCA_CRIT_RADIAL_T) {
      c->c1_t = (long)t[i];
      c->c1_radial_index = radial[i];
      break;
    }

  /* C2 */
  c->early = banding_at(c, t, axial, bands, rho, nearest(t, n, o->t_early));
  c->late = banding_at(c, t, axial, bands, rho, nearest(t, n, o->t_late));

  /* C6 */
  c->coarsening = drumca_crit_coarsening(t, kstar, n, o->t1);
  c->c6 = isnan(c->coarsening.fall)   ? DRUMCA_VERDICT_NOT_MEASURED
          : !c->coarsening.measurable ? DRUMCA_VERDICT_NOT_MEASURABLE
          : c->coarsening.coarsens    ? DRUMCA_VERDICT_REPRODUCED
          : c->coarsening.fall > 0    ? DRUMCA_VERDICT_PARTLY
                                      : DRUMCA_VERDICT_NOT_REPRODUCED;
  if (rho != NULL)
    st = load_growth(c, t, rho, n, o->t1, err);

  /* The end state */
  c->radial_end = radial[n - 1];
  c->axial_end = axial[n - 1];
  c->n_bands_end = (int)bands[n - 1];
  c->clean_end =
      rho != NULL
          ? drumca_crit_clean_fraction(rho + (n - 1) * (size_t)c->ny, c->ny)
          : NAN;
  free(rho);
  drumca_table_free(&ts);
  return st;
}

static drumca_status read_sigma(const char *dir, const drumca_criteria *c,
                                long t, uint8_t **sigma, drumca_error *err) {
  const size_t want[3] = {(size_t)c->nx, (size_t)c->ny, (size_t)c->nz};
  size_t shape[3];
  return drumca_rundir_read_snapshot(dir, t, want, sigma, shape, NULL, err);
}

static drumca_status load_snapshots(const char *dir, drumca_criteria *c,
                                    drumca_error *err) {
  long *steps = NULL;
  size_t nsnaps = 0;
  drumca_status st = drumca_rundir_snapshots(dir, &steps, &nsnaps, err);
  if (st != DRUMCA_OK)
    return st;
  bool has100 = false;
  for (size_t i = 0; i < nsnaps; i++)
    has100 |= steps[i] == DRUMCA_CRIT_RADIAL_T;
  c->last_snapshot = nsnaps > 0 ? steps[nsnaps - 1] : -1;
  free(steps);
  c->c1_snapshot = has100 ? DRUMCA_CRIT_RADIAL_T : c->last_snapshot;
  if (c->last_snapshot < 0)
    return DRUMCA_OK;
  long count[DRUMCA_CRIT_MAX_NX];
  double phi[DRUMCA_CRIT_MAX_NX];
  uint8_t *sigma = NULL;
  st = read_sigma(dir, c, c->c1_snapshot, &sigma, err);
  if (st != DRUMCA_OK)
    return st;
  drumca_crit_slab_phi(sigma, c->nx, c->ny, c->nz, c->slab_phi, count);
  c->sandwich = drumca_crit_sandwich(c->slab_phi, count, c->nx, c->ny);
  if (c->c1_snapshot != c->last_snapshot) {
    free(sigma);
    st = read_sigma(dir, c, c->last_snapshot, &sigma, err);
    if (st != DRUMCA_OK)
      return st;
    drumca_crit_slab_phi(sigma, c->nx, c->ny, c->nz, phi, count);
    c->sandwich_last = drumca_crit_sandwich(phi, count, c->nx, c->ny);
  } else {
    c->sandwich_last = c->sandwich;
  }
  c->front_band_fraction =
      drumca_crit_face_band_fraction(sigma, c->nx, c->ny, c->nz, 0);
  c->low_face_band_fraction =
      drumca_crit_face_band_fraction(sigma, c->nx, c->ny, c->nz, c->nx - 1);
  free(sigma);
  return DRUMCA_OK;
}

/* C4 on the mean profile; a file with only its header (a run that ended
 * before its first profile sample) leaves it unmeasured, as an absent one. */
static drumca_status load_profile(const char *dir, drumca_criteria *c,
                                  drumca_error *err) {
  double *h = NULL;
  bool absent = false;
  const drumca_status st =
      drumca_rundir_read_profile(dir, c->nx, c->nz, &h, &absent, err);
  if (st != DRUMCA_OK || h == NULL)
    return st;
  bool nan = false;
  for (int x = 0; x < c->nx; x++)
    nan |= isnan(h[x]);
  c->c4_measured = !nan;
  if (!nan)
    c->shape = drumca_crit_profile_shape(h, c->nx);
  free(h);
  return DRUMCA_OK;
}

static bool any_nan(const double *v, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (isnan(v[i]))
      return true;
  return false;
}

/* C5 from grad_h, flux_a, flux_b and h_xy, when all four are there. */
static drumca_status load_fig4(const char *dir, drumca_criteria *c,
                               drumca_error *err) {
  static const drumca_rundir_map maps[4] = {
      DRUMCA_MAP_GRAD_H, DRUMCA_MAP_FLUX_A, DRUMCA_MAP_FLUX_B, DRUMCA_MAP_H_XY};
  double *arr[4] = {NULL, NULL, NULL, NULL};
  const size_t cols = (size_t)c->nx * (size_t)c->ny;
  drumca_status st = DRUMCA_OK;
  bool all = true;
  for (int i = 0; i < 4 && st == DRUMCA_OK; i++) {
    bool absent = false;
    st = drumca_rundir_read_map(dir, maps[i], c->nx, c->ny, &arr[i], &absent,
                                err);
    if (absent) {
      all = false;
      break;
    }
    if (st == DRUMCA_OK && any_nan(arr[i], i < 3 ? 2 * cols : cols))
      all = false;
  }
  if (st == DRUMCA_OK && all) {
    c->fig4 = drumca_crit_fig4(arr[0], arr[1], arr[2], arr[3], c->nx, c->ny);
    c->c5_measured = true;
  }
  for (int i = 0; i < 4; i++)
    free(arr[i]);
  return st;
}

drumca_status drumca_criteria_load(const char *dir,
                                   const drumca_criteria_opts *opts,
                                   drumca_criteria *out, drumca_error *err) {
  drumca_criteria_opts o = {1000, 10000, 2500};
  if (opts != NULL) {
    if (opts->t_early >= 0)
      o.t_early = opts->t_early;
    if (opts->t_late >= 0)
      o.t_late = opts->t_late;
    if (opts->t1 >= 0)
      o.t1 = opts->t1;
  }
  /* C2 asks whether the bands coarsen from the first time to the second:
   * the other way round it would read a merging as a splitting. */
  if (o.t_late <= o.t_early)
    return drumca_fail(
        err, DRUMCA_EINVAL,
        "t-late %ld%s is not after t-early %ld%s: C2 compares "
        "the bands at t-early with those at t-late",
        o.t_late, opts != NULL && opts->t_late >= 0 ? "" : " (the default)",
        o.t_early, opts != NULL && opts->t_early >= 0 ? "" : " (the default)");
  drumca_criteria *c = out;
  memset(c, 0, sizeof *c);
  const drumca_sandwich none = {-1, NAN, NAN, NAN, NAN, false};
  c->sandwich = c->sandwich_last = none;
  c->front_band_fraction = NAN;
  c->low_face_band_fraction = NAN;
  c->c1_snapshot = c->last_snapshot = -1;
  c->early.t = c->late.t = -1;
  c->growth = drumca_fit_growth(NULL, NULL, 0);
  drumca_status st = load_runjson(dir, c, err);
  if (st == DRUMCA_OK)
    st = load_series(dir, c, &o, err);
  if (st == DRUMCA_OK)
    st = load_snapshots(dir, c, err);
  if (st == DRUMCA_OK)
    st = load_profile(dir, c, err);
  if (st == DRUMCA_OK)
    st = load_fig4(dir, c, err);
  if (st != DRUMCA_OK)
    return st;
  c->c1 = verdict_c1(c);
  c->c2 = verdict_c2(c);
  if (!c->c5_measured)
    c->c5 = DRUMCA_VERDICT_NOT_MEASURED;
  else
    c->c5 = c->fig4.asymmetric && c->fig4.b_follows ? DRUMCA_VERDICT_REPRODUCED
            : c->fig4.asymmetric || c->fig4.b_follows
                ? DRUMCA_VERDICT_PARTLY
                : DRUMCA_VERDICT_NOT_REPRODUCED;
  return DRUMCA_OK;
}

drumca_regime_point drumca_criteria_regime_point(const drumca_criteria *c) {
  drumca_regime_point p;
  p.fab = c->fab;
  p.fbb = c->fbb;
  p.radial_end = c->radial_end;
  p.axial_end = c->axial_end;
  p.clean_end = c->clean_end;
  p.wavelength = c->coarsening.wl_late;
  return p;
}
