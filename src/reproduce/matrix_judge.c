/*
 * matrix_judge.c: criteria version 2's claims under one reading of the
 * matrix (matrix_judge.h; docs/criteria.md V2.2 to V2.9), on the rules of
 * judge_v2.h.
 */
#include "matrix_judge.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "analysis/criteria_v2.h"
#include "claims.h"

/* ------------------------------------------------------------ context -- */

void mx_ctx_init(mx_ctx *c, const repro *R, int rd) {
  memset(c, 0, sizeof *c);
  c->R = R;
  c->rd = rd;
  c->N = R->seeds;
  c->full = R->mode == &REPRO_MODE_FULL;
  c->fig1 = repro_find_mx(R, rd, MX_FIG1, 0);
  c->fig1d = repro_find_mx(R, rd, MX_FIG1D, 0);
  c->fig4 = repro_find_mx(R, rd, MX_FIG4, 0);
  c->fig5 = repro_find_mx(R, rd, MX_FIG5, 0);
  c->paper5 = repro_find_mx(R, rd, MX_PAPER5, 0);
  static const double f[MX_SAMES] = {0.4, 0.7, 1.0};
  for (int k = 0; k < MX_SAMES; k++)
    c->same[k] = repro_find_mx(R, rd, MX_SAME, f[k]);
  /* m_fig1 snapshots at 100, 1000 and 10^4 in the mode's own times. */
  c->T2 = c->fig1 != NULL ? c->fig1->mx.snaps[1] : 1000;
  c->T3 = c->fig1 != NULL ? c->fig1->mx.snaps[2] : 10000;
  c->tm_max = c->full ? 5000.0 : (double)c->T3 / 2.0;
  double nb = -INFINITY;
  for (int k = 0; k < MX_SAMES; k++) {
    double v[REPRO_MAX_SEEDS];
    for (int i = 0; i < c->N; i++)
      v[i] = mx_at(c->same[k], i, mx_q_axial, (double)c->T3);
    nb = v2_nb_add(nb, v, c->N);
  }
  c->U = v2_undulation_threshold(nb);
}

double mx_at(const repro_scenario *s, int i, mx_q q, double T) {
  if (s == NULL || !s->run[i].measured || s->run[i].v2 == NULL)
    return NAN;
  return q(&s->run[i], T);
}

static void values(const mx_ctx *c, const repro_scenario *s, mx_q q, double T,
                   double *v) {
  for (int i = 0; i < c->N; i++)
    v[i] = mx_at(s, i, q, T);
}

v2_stat mx_stat(const mx_ctx *c, const repro_scenario *s, mx_q q, double T) {
  double v[REPRO_MAX_SEEDS];
  values(c, s, q, T, v);
  return v2_stat_of(v, c->N);
}

repro_cell mx_cell(const mx_ctx *c, const repro_scenario *s, mx_q q, double T,
                   int prec) {
  double v[REPRO_MAX_SEEDS];
  values(c, s, q, T, v);
  return repro_ms(v, c->N, prec);
}

/* NB of q at T over the identical-grain controls of the reading. */
static double nb_I(const mx_ctx *c, mx_q q, double T) {
  double nb = -INFINITY;
  for (int k = 0; k < MX_SAMES; k++) {
    double v[REPRO_MAX_SEEDS];
    values(c, c->same[k], q, T, v);
    nb = v2_nb_add(nb, v, c->N);
  }
  return nb;
}

/* ---------------------------------------------------------- quantities -- */

static double series_at(const repro_run *u, const double *x, double T) {
  const long k = drumca_v2_nearest(u->v2, T);
  return k < 0 ? NAN : x[k];
}

double mx_q_radial(const repro_run *u, double T) {
  return series_at(u, u->v2->radial, T);
}
double mx_q_axial(const repro_run *u, double T) {
  return series_at(u, u->v2->axial, T);
}
double mx_q_clean(const repro_run *u, double T) {
  return series_at(u, u->v2->clean, T);
}
static double q_margin100(const repro_run *u, double T) {
  (void)T;
  return u->v2->at100.t >= 0 ? u->v2->at100.sandwich_margin : NAN;
}
static double q_bf100(const repro_run *u, double T) {
  (void)T;
  return u->v2->at100.t >= 0 ? u->v2->at100.band_fraction : NAN;
}
double mx_q_bf_last(const repro_run *u, double T) {
  (void)T;
  return u->v2->last.t >= 0 ? u->v2->last.band_fraction : NAN;
}
static double q_bf_low(const repro_run *u, double T) {
  (void)T;
  return u->crit.low_face_band_fraction;
}
double mx_q_bend(const repro_run *u, double T) {
  (void)T;
  return u->crit.c4_measured ? u->crit.shape.bend : NAN;
}
static double q_offset(const repro_run *u, double T) {
  (void)T;
  return u->crit.c4_measured ? u->crit.shape.slope_offset : NAN;
}
double mx_q_straight(const repro_run *u, double T) {
  (void)T;
  return u->crit.c4_measured ? u->crit.shape.straightness : NAN;
}
/* The steepest step inside the profile (C4's S-shape without its bend). */
static double q_inside(const repro_run *u, double T) {
  (void)T;
  const drumca_profile_shape *p = &u->crit.shape;
  return u->crit.c4_measured ? p->steepest > 0 && p->steepest < u->crit.nx - 2
                             : NAN;
}
double mx_q_asym(const repro_run *u, double T) {
  (void)T;
  return u->crit.c5_measured ? u->crit.fig4.asymmetry : NAN;
}
static double q_asym1(const repro_run *u, double T) {
  return fabs(mx_q_asym(u, T) - 1.0);
}
double mx_q_onset(const repro_run *u, double U) {
  return drumca_v2_onset(u->v2, U);
}
double mx_q_tm(const repro_run *u, double U) {
  const double on = mx_q_onset(u, U);
  const long k = isnan(on) ? -1 : drumca_v2_nearest(u->v2, 2.0 * on);
  return k < 0 ? NAN : u->v2->t[k];
}
/* Claim 2 (c): 1 - <k>(10^4) / <k>(t_m), 10^4 the run's end. */
static double q_coarse(const repro_run *u, double U) {
  const double tm = mx_q_tm(u, U);
  if (isnan(tm) || u->v2->n == 0)
    return NAN;
  const double *k = u->v2->kmean;
  return 1.0 - drumca_v2_window_mean(u->v2, k, u->v2->t[u->v2->n - 1]) /
                   drumca_v2_window_mean(u->v2, k, tm);
}
static double q_noise_kmean(const repro_run *u, double T) {
  (void)T;
  return drumca_v2_window_noise(u->v2, u->v2->kmean);
}
static double q_noise_kstar(const repro_run *u, double T) {
  (void)T;
  return drumca_v2_window_noise(u->v2, u->v2->kstar);
}
double mx_q_nbands_t2(const repro_run *u, double T) {
  (void)T;
  return u->crit.early.n_bands;
}
double mx_q_nbands_t3(const repro_run *u, double T) {
  (void)T;
  return u->crit.late.n_bands;
}
double mx_q_wl(const repro_run *u, double T) {
  (void)T;
  return u->crit.coarsening.wl_late;
}
/* Claim 6's early time: max(2500, the sample nearest twice the onset). */
static double q_t1_6(const repro_run *u, double U) {
  const double tm = mx_q_tm(u, U);
  return isnan(tm) ? NAN : fmax(2500.0, tm);
}
double mx_q_fall6(const repro_run *u, double U) {
  const double t1 = q_t1_6(u, U);
  if (isnan(t1) || u->v2->n == 0)
    return NAN;
  const double *k = u->v2->kstar;
  return 1.0 - drumca_v2_window_mean(u->v2, k, u->v2->t[u->v2->n - 1]) /
                   drumca_v2_window_mean(u->v2, k, t1);
}
double mx_q_slope_a(const repro_run *u, double T) {
  (void)T;
  return u->v2->maps_measured ? u->v2->align_a.slope : NAN;
}
double mx_q_slope_b(const repro_run *u, double T) {
  (void)T;
  return u->v2->maps_measured ? u->v2->align_b.slope : NAN;
}

/* Claim 5's three readings of "B follows, A does not": value_B, value_A
 * and their gap under O1, O2, O3. */
static double align_of(const drumca_v2_align *a, int o) {
  return o == 0 ? a->pooled : o == 1 ? a->per_row : a->cosine;
}
#define ALIGN_Q(name, expr)                                                    \
  double name(const repro_run *u, double T) {                                  \
    const int o = (int)T;                                                      \
    const drumca_v2 *v = u->v2;                                                \
    return v->maps_measured ? (expr) : NAN;                                    \
  }
ALIGN_Q(mx_q_val_b, align_of(&v->align_b, o))
ALIGN_Q(mx_q_val_a, align_of(&v->align_a, o))
ALIGN_Q(mx_q_gap, align_of(&v->align_b, o) - align_of(&v->align_a, o))

/* ---------------------------------------------------- controls' rows -- */

const char *const mx_controls_head[] = {
    "reading",    "test",      "version 1's",       "controls (mean ± se)",
    "null bound", "threshold", "value (mean ± se)", "seeds meeting it"};
const int mx_controls_cols = 8;

static void num(char *buf, size_t size, double x, int prec) {
  if (isnan(x))
    snprintf(buf, size, "n/a");
  else if (isinf(x))
    snprintf(buf, size, "%s", x < 0 ? "none (-inf)" : "inf");
  else
    snprintf(buf, size, "%.*f", prec, x);
}

/* The threshold of a test of q_run at T_run on `run`'s seeds against the
 * controls ctrl[0..n-1]'s null bound of q at T: max(T1, NB) (T1 -INFINITY:
 * a null test, NB itself); with r, its row: the controls' values, NB, the
 * threshold and how many seeds meet it (q_run >= the threshold, or <= it
 * for a ceiling). */
static double threshold(const mx_ctx *c, report *r, const char *test, double T1,
                        const repro_scenario *const *ctrl, int n, mx_q q,
                        double T, const repro_scenario *run, mx_q q_run,
                        double T_run, bool ceiling, int prec) {
  double nb = -INFINITY;
  char cv[512] = "";
  size_t used = 0;
  for (int k = 0; k < n; k++) {
    if (ctrl[k] == NULL)
      continue;
    double v[REPRO_MAX_SEEDS];
    values(c, ctrl[k], q, T, v);
    nb = v2_nb_add(nb, v, c->N);
    if (used < sizeof cv)
      used += (size_t)snprintf(cv + used, sizeof cv - used, "%s%s: %s",
                               used ? "; " : "", ctrl[k]->name,
                               repro_ms(v, c->N, prec).s);
  }
  const double thr = v2_threshold(T1, nb);
  if (r != NULL) {
    double v[REPRO_MAX_SEEDS];
    values(c, run, q_run, T_run, v);
    size_t k = 0;
    for (int i = 0; i < c->N; i++)
      k += ceiling ? v[i] <= thr : v[i] >= thr;
    char t1[32], b[32], t[32];
    num(t1, sizeof t1, T1, prec);
    num(b, sizeof b, nb, prec);
    num(t, sizeof t, thr, prec);
    rep_row(r, "%s|%s|%s|%s|%s|%s %s|%s: %s|%zu of %d",
            repro_reading_name(c->rd), test, isinf(T1) ? "-" : t1,
            used ? cv : "n/a", b, ceiling ? "<=" : ">=", t,
            run != NULL ? run->name : "-", repro_ms(v, c->N, prec).s, k, c->N);
  }
  return thr;
}

/* The identical-grain controls' threshold of q at T, tested on run's q. */
static double thr_I(const mx_ctx *c, report *r, const char *test, double T1,
                    mx_q q, double T, const repro_scenario *run, double T_run,
                    bool ceiling, int prec) {
  return threshold(c, r, test, T1, c->same, MX_SAMES, q, T, run, q, T_run,
                   ceiling, prec);
}

/* ------------------------------------------------------------ claims -- */

static drumca_verdict vote(mx_ctx *c, const drumca_verdict *per,
                           mx_claim *out) {
  out->e = drumca_ensemble_verdict_of(per, (size_t)c->N);
  return out->e.verdict;
}

static void key(mx_claim *out, const char *what, v2_stat s, const char *op,
                double thr, int prec) {
  char t[32];
  num(t, sizeof t, thr, prec);
  if (s.n == 0)
    snprintf(out->key, sizeof out->key, "%s n/a %s %s", what, op, t);
  else
    snprintf(out->key, sizeof out->key, "%s %.*f ± %.*f %s %s", what, prec,
             s.mean, prec, isnan(s.se) ? 0.0 : s.se, op, t);
}

/* V2.2. */
static void judge1(mx_ctx *c, mx_claim *out, report *r) {
  const double tr = thr_I(c, r, "1: radial index at t = 100", 0.2, mx_q_radial,
                          100, c->fig1, 100, false, 3);
  const double tm = thr_I(c, r, "1: sandwich margin at t = 100", 0.2,
                          q_margin100, 100, c->fig1, 100, false, 3);
  drumca_verdict per[REPRO_MAX_SEEDS];
  for (int i = 0; i < c->N; i++) {
    const double a = mx_at(c->fig1, i, mx_q_radial, 100),
                 m = mx_at(c->fig1, i, q_margin100, 100);
    const bool held[2] = {a >= tr, m >= tm}, meas[2] = {!isnan(a), !isnan(m)};
    per[i] = v2_parts(held, meas, 2, 1);
  }
  out->v = vote(c, per, out);
  key(out, "radial", mx_stat(c, c->fig1, mx_q_radial, 100), ">=", tr, 3);
  snprintf(out->note, sizeof out->note,
           "radial index >= %.3f and sandwich margin >= %.3f at t = 100 "
           "(reproduced: both; partly: one)",
           tr, tm);
}

/* V2.3. */
static void judge2(mx_ctx *c, mx_claim *out, report *r) {
  const double T2 = (double)c->T2, T3 = (double)c->T3;
  threshold(c, r, "2a: U (controls' axial index at 10^4); m_fig1's at 1000",
            DRUMCA_CRIT_UNDULATION_MIN, c->same, MX_SAMES, mx_q_axial, T3,
            c->fig1, mx_q_axial, T2, false, 4);
  const double tc = thr_I(c, r, "2b: clean fraction at 10^4", 0.5, mx_q_clean,
                          T3, c->fig1, T3, false, 3);
  const double tw = threshold(
      c, r, "2c: 1 - <k>(10^4)/<k>(t_m); control: window noise", 0.2, &c->fig1,
      1, q_noise_kmean, 0, c->fig1, q_coarse, c->U, false, 3);
  drumca_verdict per[REPRO_MAX_SEEDS];
  int n_meas_c = 0;
  for (int i = 0; i < c->N; i++) {
    const double a = mx_at(c->fig1, i, mx_q_axial, T2),
                 b = mx_at(c->fig1, i, mx_q_clean, T3),
                 z = mx_at(c->fig1, i, mx_q_axial, T3),
                 tm = mx_at(c->fig1, i, mx_q_tm, c->U),
                 k = mx_at(c->fig1, i, q_coarse, c->U);
    if (isnan(a) || isnan(b) || isnan(z)) {
      per[i] = DRUMCA_VERDICT_NOT_MEASURED;
      continue;
    }
    const bool measurable = !isnan(tm) && tm <= c->tm_max && !isnan(k);
    n_meas_c += measurable;
    const bool pa = a >= c->U, pb = b >= tc, pc = measurable && k >= tw;
    per[i] = pa && pb && pc          ? DRUMCA_VERDICT_REPRODUCED
             : pa || pc || z >= c->U ? DRUMCA_VERDICT_PARTLY
                                     : DRUMCA_VERDICT_NOT_REPRODUCED;
  }
  out->v = vote(c, per, out);
  key(out, "axial(1000)", mx_stat(c, c->fig1, mx_q_axial, T2), ">= U =", c->U,
      4);
  snprintf(out->note, sizeof out->note,
           "(a) axial index at %ld >= U = %.4f; (b) clean fraction at %ld >= "
           "%.3f; (c) 1 - <k>(%ld)/<k>(t_m) >= %.3f, measurable in %d of %d "
           "seeds (t_m <= %.0f)",
           c->T2, c->U, c->T3, tc, c->T3, tw, n_meas_c, c->N, c->tm_max);
}

/* V2.4: the verdict of one face, given its band fractions' quantity. */
static void judge3_face(mx_ctx *c, mx_q face, double reach, double noreach,
                        drumca_verdict *per) {
  for (int i = 0; i < c->N; i++) {
    const double a = mx_at(c->fig1, i, face, 0),
                 b = mx_at(c->fig1d, i, face, 0),
                 z = mx_at(c->fig1d, i, mx_q_axial, (double)c->T3);
    const bool held[3] = {a >= reach, b <= noreach, z >= c->U},
               meas[3] = {!isnan(a), !isnan(b), !isnan(z)};
    per[i] = v2_parts(held, meas, 3, 2);
  }
}

static void judge3(mx_ctx *c, mx_claim *out, report *r) {
  const double reach =
      threshold(c, r,
                "3: bands reach x = 0 (m_fig1 at 10^4); control: "
                "m_fig1's face at t = 100",
                DRUMCA_CRIT_FRONT_REACH, &c->fig1, 1, q_bf100, 0, c->fig1,
                mx_q_bf_last, 0, false, 3);
  const double noreach =
      threshold(c, r, "3: do not reach (m_fig1d at 10^4); control as above",
                DRUMCA_CRIT_FRONT_NOREACH, &c->fig1, 1, q_bf100, 0, c->fig1d,
                mx_q_bf_last, 0, true, 3);
  drumca_verdict per[REPRO_MAX_SEEDS], low[REPRO_MAX_SEEDS];
  judge3_face(c, mx_q_bf_last, reach, noreach, per);
  out->v = vote(c, per, out);
  /* The face x = nx - 1 against the same bound: version 2 measures the
   * t = 100 face at x = 0 only (criteria_v2.h). */
  judge3_face(c, q_bf_low, reach, noreach, low);
  const drumca_ensemble_verdict el =
      drumca_ensemble_verdict_of(low, (size_t)c->N);
  key(out, "bf(m_fig1)", mx_stat(c, c->fig1, mx_q_bf_last, 0), ">=", reach, 3);
  snprintf(out->note, sizeof out->note,
           "band fraction of x = 0: m_fig1 >= %.3f, m_fig1d <= %.3f, "
           "m_fig1d's axial index >= U = %.4f (reproduced: three; partly: "
           "two); the face x = nx-1 by the same rule (and the x = 0 face's t = "
           "100 bound): %s, %zu of %d",
           reach, noreach, c->U, drumca_verdict_name(el.verdict), el.support,
           c->N);
}

/* V2.5: the r-series scenario of the reading's walls at r (0: relax). */
static const repro_scenario *rseries(const mx_ctx *c, long r) {
  const int walls = repro_reading_b_walls(c->rd) ? RD_W : RD_P;
  return repro_find_mx(c->R, walls, MX_RSERIES, (double)r);
}

static void judge4(mx_ctx *c, mx_claim *out, report *r) {
  const double tb = thr_I(c, r, "4: bend (t >= 9000)", DRUMCA_CRIT_BEND_MIN,
                          mx_q_bend, 0, c->fig1, 0, false, 2);
  const double to = thr_I(c, r, "4: slope offset", DRUMCA_CRIT_OFFSET_MIN,
                          q_offset, 0, c->fig1, 0, false, 3);
  const long own = repro_reading_r(c->rd);
  const repro_scenario *s_own = rseries(c, own), *s_300 = rseries(c, 300);
  double bo[REPRO_MAX_SEEDS], fall[REPRO_MAX_SEEDS];
  values(c, s_own, mx_q_bend, 0, bo);
  const double ts = v2_straighten_threshold(bo, c->N);
  for (int i = 0; i < c->N; i++)
    fall[i] = 1.0 - mx_at(s_300, i, mx_q_bend, 0) / bo[i];
  if (r != NULL) {
    const v2_stat sb = v2_stat_of(bo, c->N);
    char cv[32];
    num(cv, sizeof cv, sb.sd / sb.mean, 3);
    size_t k = 0;
    for (int i = 0; i < c->N; i++)
      k += fall[i] >= ts;
    rep_row(r,
            "%s|4: straightening 1 - bend(300)/bend(%ld); control: cv of "
            "bend(%ld)|%.2f|%s: %s, cv %s||>= %.3f|%s|%zu of %d",
            repro_reading_name(c->rd), own, own, DRUMCA_CRIT_STRAIGHTEN_MIN,
            s_own != NULL ? s_own->name : "(not run in this mode)",
            repro_ms(bo, c->N, 2).s, cv, ts, repro_ms(fall, c->N, 3).s, k,
            c->N);
  }
  drumca_verdict per[REPRO_MAX_SEEDS];
  for (int i = 0; i < c->N; i++) {
    const double b = mx_at(c->fig1, i, mx_q_bend, 0),
                 o = mx_at(c->fig1, i, q_offset, 0),
                 in = mx_at(c->fig1, i, q_inside, 0);
    /* Without the reading's own r in the r-series (quick), the
     * straightening part cannot hold: the seed is at most partly. */
    const bool held[3] = {in > 0.5 && b >= tb, o >= to, fall[i] >= ts},
               meas[3] = {!isnan(b), !isnan(o), true};
    per[i] = v2_parts(held, meas, 3, 1);
  }
  out->v = vote(c, per, out);
  key(out, "bend", mx_stat(c, c->fig1, mx_q_bend, 0), ">=", tb, 2);
  snprintf(out->note, sizeof out->note,
           "S-shape: steepest step inside and bend >= %.2f; offset >= %.3f; "
           "straightening from r = %ld to 300 >= %.3f%s (reproduced: three; "
           "partly: one or two)",
           tb, to, own, ts,
           s_own == NULL || s_300 == NULL ? " (not measured: no such r in "
                                            "this mode's r-series)"
                                          : "");
}

/* V2.6. */
const repro_scenario *mx_claim5_drum(const mx_ctx *c) {
  const repro_scenario *cand[2] = {c->fig4, c->fig1};
  for (int k = 0; k < 2; k++) {
    if (cand[k] == NULL)
      continue;
    int banded = 0;
    for (int i = 0; i < c->N; i++)
      banded += mx_at(cand[k], i, mx_q_axial, (double)c->T3) >= c->U;
    if (v2_three_quarters(banded, c->N))
      return cand[k];
  }
  return NULL;
}

static const char *const O_NAME[3] = {"O1 pooled", "O2 per row",
                                      "O3 vector cosine"};

static void judge5(mx_ctx *c, mx_claim *out, report *r) {
  const repro_scenario *d = mx_claim5_drum(c);
  const double ta =
      thr_I(c, r, "5: abs(asymmetry - 1) (t = 9000..10^4)",
            DRUMCA_CRIT_ASYMMETRY_MIN, q_asym1, 0, d, 0, false, 3);
  double tg[3];
  for (int o = 0; o < 3; o++) {
    char test[96];
    snprintf(test, sizeof test, "5: gap B - A, %s (value_B >= 0.3 too)",
             O_NAME[o]);
    tg[o] = thr_I(c, r, test, DRUMCA_CRIT_CORR_GAP_MIN, mx_q_gap, o, d, o,
                  false, 3);
  }
  /* Not measured, rather than without bands, when neither drum was. */
  const bool none = mx_stat(c, c->fig1, mx_q_axial, (double)c->T3).n == 0 &&
                    mx_stat(c, c->fig4, mx_q_axial, (double)c->T3).n == 0;
  drumca_verdict per[REPRO_MAX_SEEDS];
  for (int i = 0; i < c->N; i++) {
    if (none) {
      per[i] = DRUMCA_VERDICT_NOT_MEASURED;
      continue;
    }
    if (d == NULL || !(mx_at(d, i, mx_q_axial, (double)c->T3) >= c->U)) {
      per[i] = d != NULL && isnan(mx_at(d, i, mx_q_axial, (double)c->T3))
                   ? DRUMCA_VERDICT_NOT_MEASURED
                   : DRUMCA_VERDICT_NOT_MEASURABLE;
      continue;
    }
    const double a = mx_at(d, i, q_asym1, 0);
    if (isnan(a) || isnan(mx_at(d, i, mx_q_gap, 0))) {
      per[i] = DRUMCA_VERDICT_NOT_MEASURED;
      continue;
    }
    int follows = 0;
    for (int o = 0; o < 3; o++)
      follows += mx_at(d, i, mx_q_val_b, o) >= DRUMCA_CRIT_CORR_B_MIN &&
                 mx_at(d, i, mx_q_gap, o) >= tg[o];
    const bool asym = a >= ta;
    per[i] = asym && follows == 3  ? DRUMCA_VERDICT_REPRODUCED
             : asym || follows > 0 ? DRUMCA_VERDICT_PARTLY
                                   : DRUMCA_VERDICT_NOT_REPRODUCED;
  }
  out->v = vote(c, per, out);
  if (d == NULL) {
    snprintf(out->key, sizeof out->key, "no drum with bands");
    snprintf(out->note, sizeof out->note,
             "not measurable: no drum with bands (neither m_fig4 nor m_fig1 "
             "has axial index >= U = %.4f at 10^4 in three quarters of its "
             "seeds)",
             c->U);
    return;
  }
  key(out, "abs(asym - 1)", mx_stat(c, d, q_asym1, 0), ">=", ta, 3);
  snprintf(out->note, sizeof out->note,
           "on %s: abs(asymmetry - 1) >= %.3f; B follows under O1, O2, O3 when "
           "value_B >= 0.3 and the gap >= %.3f, %.3f, %.3f (reproduced: "
           "asymmetric and all three; partly: either)",
           d->name, ta, tg[0], tg[1], tg[2]);
}

/* V2.7. */
void mx_judge6_on(mx_ctx *c, const repro_scenario *s, mx_claim *out,
                  report *r) {
  const double tw =
      threshold(c, r, "6: fall of k*; control: window noise of k*", 0.2, &s, 1,
                q_noise_kstar, 0, s, mx_q_fall6, c->U, false, 3);
  drumca_verdict per[REPRO_MAX_SEEDS];
  int n_meas = 0;
  for (int i = 0; i < c->N; i++) {
    const repro_run *u = &s->run[i];
    if (!u->measured || u->v2 == NULL || u->v2->n == 0) {
      per[i] = DRUMCA_VERDICT_NOT_MEASURED;
      continue;
    }
    const double t1 = q_t1_6(u, c->U), f = mx_q_fall6(u, c->U);
    const double t_end = u->v2->t[u->v2->n - 1];
    if (isnan(t1) || t1 > t_end / 2 || !(mx_q_axial(u, t1) >= c->U) ||
        isnan(f)) {
      per[i] = DRUMCA_VERDICT_NOT_MEASURABLE;
      continue;
    }
    n_meas++;
    per[i] = f >= tw ? DRUMCA_VERDICT_REPRODUCED
             : f > 0 ? DRUMCA_VERDICT_PARTLY
                     : DRUMCA_VERDICT_NOT_REPRODUCED;
  }
  out->v = vote(c, per, out);
  key(out, "fall", mx_stat(c, s, mx_q_fall6, c->U), ">=", tw, 3);
  snprintf(out->note, sizeof out->note,
           "on %s: 1 - k*(last 5)/k*(5 nearest t1) >= %.3f, t1 = max(2500, "
           "twice the onset); measurable (an onset, t1 <= half the run, "
           "axial index >= U at t1) in %d of %d seeds",
           s->name, tw, n_meas, c->N);
}

/* V2.8: the parts of claim 7 on the seed means (seed < 0) or on one seed's
 * own values (the "k of N" beside the verdict). */
typedef struct c7_parts {
  drumca_verdict a, b, c, overall;
  v2_trend trend;
  double nb_radial, nb_axial, clean_thr;
} c7_parts;

/* A point's value: the seed mean and its se, or one seed's (se NaN). */
static double point(const mx_ctx *c, const repro_scenario *s, mx_q q, double T,
                    int seed, double *se) {
  if (seed >= 0) {
    *se = NAN;
    return mx_at(s, seed, q, T);
  }
  const v2_stat st = mx_stat(c, s, q, T);
  *se = st.se;
  return st.mean;
}

static drumca_verdict count_verdict(int n, int ok) {
  return n == 0    ? DRUMCA_VERDICT_NOT_MEASURED
         : ok == n ? DRUMCA_VERDICT_REPRODUCED
         : ok > 0  ? DRUMCA_VERDICT_PARTLY
                   : DRUMCA_VERDICT_NOT_REPRODUCED;
}

static c7_parts judge7_parts(const mx_ctx *c, int seed, report *r) {
  const double T3 = (double)c->T3;
  const repro_scenario *fab12 = repro_find_mx(c->R, c->rd, MX_FAB, 1.2);
  c7_parts p;
  p.nb_radial = thr_I(c, r, "7a: radial index at 10^4 (null test, fab 1.2)",
                      -INFINITY, mx_q_radial, T3, fab12, T3, true, 3);
  p.nb_axial = thr_I(c, r, "7a: axial index at 10^4 (null test, fab 1.2)",
                     -INFINITY, mx_q_axial, T3, fab12, T3, true, 4);
  double se;
  const double ra = point(c, fab12, mx_q_radial, T3, seed, &se),
               ax = point(c, fab12, mx_q_axial, T3, seed, &se);
  p.a = isnan(ra) || isnan(ax) ? DRUMCA_VERDICT_NOT_MEASURED
                               : count_verdict(2, v2_null(ra, p.nb_radial) +
                                                      v2_null(ax, p.nb_axial));
  p.b = p.c = DRUMCA_VERDICT_NOT_MEASURED;
  p.clean_thr = NAN;
  memset(&p.trend, 0, sizeof p.trend);
  if (c->full) {
    const repro_scenario *pts[2] = {c->fig1,
                                    repro_find_mx(c->R, c->rd, MX_FAB, 0.6)};
    p.clean_thr = thr_I(c, r, "7b: clean fraction at 10^4, m_fab_0.6", 0.5,
                        mx_q_clean, T3, pts[1], T3, false, 3);
    int n = 0, ok = 0;
    for (int k = 0; k < 2; k++) {
      const double v = point(c, pts[k], mx_q_clean, T3, seed, &se);
      n += !isnan(v);
      ok += v >= p.clean_thr;
    }
    p.b = count_verdict(n, ok);
    const repro_scenario *f[3] = {repro_find_mx(c->R, c->rd, MX_FBB, 0.5),
                                  repro_find_mx(c->R, c->rd, MX_FBB, 0.6),
                                  c->fig1d};
    double fbb[3], ax3[3], ax_se[3], wl[3], wl_se[3];
    int m = 0;
    for (int k = 0; k < 3; k++) {
      if (f[k] == NULL)
        continue;
      fbb[m] = f[k]->fbb;
      ax3[m] = point(c, f[k], mx_q_axial, T3, seed, &ax_se[m]);
      wl[m] = point(c, f[k], mx_q_wl, 0, seed, &wl_se[m]);
      m += !isnan(ax3[m]);
    }
    p.trend = v2_fbb_trend(fbb, ax3, ax_se, wl, wl_se, m, c->U);
    p.c = p.trend.verdict;
  }
  const drumca_verdict parts[3] = {p.a, p.b, p.c};
  int full = 0, some = 0, meas = 0;
  for (int k = 0; k < 3; k++) {
    meas += parts[k] != DRUMCA_VERDICT_NOT_MEASURED;
    full += parts[k] == DRUMCA_VERDICT_REPRODUCED;
    some += parts[k] == DRUMCA_VERDICT_PARTLY;
  }
  /* A part the mode does not measure keeps the claim from reproduced. */
  p.overall = meas == 0     ? DRUMCA_VERDICT_NOT_MEASURED
              : full == 3   ? DRUMCA_VERDICT_REPRODUCED
              : full + some ? DRUMCA_VERDICT_PARTLY
                            : DRUMCA_VERDICT_NOT_REPRODUCED;
  return p;
}

void mx_window_of(const mx_ctx *c, mx_window *w) {
  static const double fabs_[MX_WINDOW] = {0.1, 0.2, 0.44, 0.6, 0.8, 1.0, 1.2};
  const double T3 = (double)c->T3;
  memset(w, 0, sizeof *w);
  w->nb_radial = nb_I(c, mx_q_radial, T3);
  for (int k = 0; k < MX_WINDOW; k++) {
    const repro_scenario *s =
        fabs_[k] == 0.44 ? c->fig1
                         : repro_find_mx(c->R, c->rd, MX_FAB, fabs_[k]);
    if (s == NULL)
      continue;
    const int j = w->n++;
    w->fab[j] = fabs_[k];
    w->s[j] = s;
    w->axial[j] = mx_stat(c, s, mx_q_axial, T3).mean >= c->U;
    w->radial[j] = mx_stat(c, s, mx_q_radial, T3).mean > w->nb_radial;
  }
  /* The edge from the points some seed measured; none: no edge. */
  double fab[MX_WINDOW];
  bool seg[MX_WINDOW];
  int m = 0;
  for (int j = 0; j < w->n; j++)
    if (mx_stat(c, w->s[j], mx_q_axial, T3).n > 0) {
      fab[m] = w->fab[j];
      seg[m++] = w->axial[j];
    }
  w->e = m > 0 ? v2_window_edge(fab, seg, m) : NAN;
}

void mx_edge_name(double e, char *buf, size_t size) {
  if (isnan(e))
    snprintf(buf, size, "not measured");
  else if (isinf(e))
    snprintf(buf, size, "above 1.2");
  else
    snprintf(buf, size, "%g", e);
}

static void judge7(mx_ctx *c, mx_claim *out, report *r) {
  const c7_parts m = judge7_parts(c, -1, r);
  drumca_verdict per[REPRO_MAX_SEEDS];
  for (int i = 0; i < c->N; i++)
    per[i] = judge7_parts(c, i, NULL).overall;
  out->e = drumca_ensemble_verdict_of(per, (size_t)c->N);
  out->v = m.overall;
  mx_window w;
  mx_window_of(c, &w);
  const repro_scenario *fab12 = repro_find_mx(c->R, c->rd, MX_FAB, 1.2);
  char e[32];
  mx_edge_name(w.e, e, sizeof e);
  const v2_stat ra = mx_stat(c, fab12, mx_q_radial, (double)c->T3);
  char head[64];
  snprintf(head, sizeof head, "e %s; radial(fab 1.2)", e);
  key(out, head, ra, "<=", m.nb_radial, 3);
  snprintf(out->note, sizeof out->note,
           "on the seed means: (a) no segregation at fab 1.2: %s; (b) "
           "complete banding at fab 0.44 and 0.6: %s; (c) slower and longer "
           "as fbb falls: %s; the window's upper edge e = %s",
           drumca_verdict_name(m.a),
           c->full ? drumca_verdict_name(m.b) : "not measured (quick)",
           c->full ? drumca_verdict_name(m.c) : "not measured (quick)", e);
}

void mx_judge(mx_ctx *c, int id, mx_claim *out, report *r) {
  memset(out, 0, sizeof *out);
  switch (id) {
  case 1:
    judge1(c, out, r);
    break;
  case 2:
    judge2(c, out, r);
    break;
  case 3:
    judge3(c, out, r);
    break;
  case 4:
    judge4(c, out, r);
    break;
  case 5:
    judge5(c, out, r);
    break;
  case 6:
    if (c->fig5 == NULL) {
      out->cut = "not measured (quick)";
      out->v = DRUMCA_VERDICT_NOT_MEASURED;
      snprintf(out->key, sizeof out->key, "-");
      snprintf(out->note, sizeof out->note,
               "not measured (quick): this mode has no m_fig5");
      {
        const drumca_verdict none[REPRO_MAX_SEEDS] = {
            DRUMCA_VERDICT_NOT_MEASURED};
        out->e = drumca_ensemble_verdict_of(none, (size_t)c->N);
      }
      break;
    }
    mx_judge6_on(c, c->fig5, out, r);
    break;
  default:
    judge7(c, out, r);
    break;
  }
}

mx_score mx_score_of(const mx_ctx *c, const mx_claim *claims) {
  mx_score s;
  memset(&s, 0, sizeof s);
  for (int k = 0; k < MX_CLAIMS; k++) {
    s.R += claims[k].v == DRUMCA_VERDICT_REPRODUCED;
    s.Q += claims[k].v == DRUMCA_VERDICT_REPRODUCED ||
           claims[k].v == DRUMCA_VERDICT_PARTLY;
  }
  /* d_t: a seed with no onset counts 10^4 (the mode's). */
  double on[REPRO_MAX_SEEDS];
  for (int i = 0; i < c->N; i++) {
    on[i] = mx_at(c->fig1, i, mx_q_onset, c->U);
    if (isnan(on[i]) && c->fig1 != NULL && c->fig1->run[i].measured)
      on[i] = (double)c->T3;
  }
  s.t_on = v2_stat_of(on, c->N).mean;
  s.clean = mx_stat(c, c->fig1, mx_q_clean, (double)c->T3).mean;
  mx_window w;
  mx_window_of(c, &w);
  s.e = w.e;
  s.D = v2_distance(s.t_on, (double)c->T2, s.clean, s.e, s.d);
  return s;
}
