/*
 * matrix.c: the readings matrix in the report (matrix.h; docs/criteria.md
 * V2.9, V2.10): the matrix of claim x reading verdicts with their key
 * values, the score and the winner, the controls beside every threshold,
 * the r-series, claim 7's window, claim 3's obstruction, then the default
 * reading's per-claim sections and the measured quantities of every
 * scenario.
 *
 * Invariant: every verdict and value comes from matrix_judge.h's calls on
 * R's runs, the same calls for the matrix cell and the section, so the two
 * never disagree; the order is the readings' (P, T, W, TW) and V2.1's.
 */
#define _POSIX_C_SOURCE 200809L
#include "matrix.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "analysis/criteria_v2.h"
#include "claims.h"
#include "matrix_judge.h"

/* ------------------------------------------------------------ figures -- */

/* A figure of seed 1 of a matrix scenario: its file, with the snapshot
 * time `when` (0: none, 1: t = 100, 2: the second snapshot time, 3: the
 * run's end) before ".png". */
typedef struct mx_figure {
  int claim;
  repro_role role;
  const char *file;
  int when;
} mx_figure;

static const mx_figure FIGURES[] = {
    {1, MX_FIG1, "fig1_core_", 1},    {2, MX_FIG1, "fig1_core_", 2},
    {2, MX_FIG1, "fig1_core_", 3},    {2, MX_FIG1, "spacetime", 0},
    {2, MX_FIG1, "bands", 0},         {3, MX_FIG1, "fig1_front_", 3},
    {3, MX_FIG1D, "fig1_front_", 3},  {3, MX_FIG1D, "fig1_core_", 3},
    {4, MX_FIG1, "fig3_profile", 0},  {5, MX_FIG4, "fig4_grad", 0},
    {5, MX_FIG4, "fig4_flux_a", 0},   {5, MX_FIG4, "fig4_flux_b", 0},
    {5, MX_FIG4, "fig3_profile", 0},  {6, MX_FIG5, "fig5_rho", 0},
    {6, MX_FIG5, "fig5_spectrum", 0}, {6, MX_FIG5, "fig5_kstar", 0},
    {6, MX_PAPER5, "fig5_rho", 0},    {6, MX_PAPER5, "fig5_spectrum", 0},
    {6, MX_PAPER5, "fig5_kstar", 0},  {6, MX_PAPER5, "spacetime", 0}};
enum { NFIGURES = sizeof FIGURES / sizeof FIGURES[0] };

/* Figure f of scenario s, relative to DIR. */
static void figure_path(const repro_scenario *s, const mx_figure *f, char *buf,
                        size_t size) {
  const long t = f->when == 1   ? DRUMCA_CRIT_RADIAL_T
                 : f->when == 2 ? s->mx.snaps[1]
                                : s->mx.steps;
  if (f->when == 0)
    snprintf(buf, size, "%s/s1/figures/%s.png", s->name, f->file);
  else
    snprintf(buf, size, "%s/s1/figures/%s%ld.png", s->name, f->file, t);
}

bool repro_mx_have_figures(const repro *R, const repro_scenario *s) {
  for (int k = 0; k < NFIGURES; k++) {
    if (FIGURES[k].role != s->role)
      continue;
    char rel[256], path[REPRO_PATH + 256];
    figure_path(s, &FIGURES[k], rel, sizeof rel);
    snprintf(path, sizeof path, "%s/%s", R->out, rel);
    if (access(path, R_OK) != 0)
      return false;
  }
  return true;
}

/* Claim `id`'s figures of the reading c (those of scenarios the mode has). */
static void claim_figures(report *r, const mx_ctx *c, int id) {
  char path[NFIGURES][256];
  const char *img[NFIGURES];
  int n = 0;
  for (int k = 0; k < NFIGURES; k++) {
    if (FIGURES[k].claim != id)
      continue;
    const repro_scenario *s = repro_find_mx(c->R, c->rd, FIGURES[k].role, 0);
    if (s == NULL)
      continue;
    figure_path(s, &FIGURES[k], path[n], sizeof path[n]);
    img[n] = path[n];
    n++;
  }
  if (n > 0)
    rep_images(r, img, n);
}

/* ---------------------------------------------------------- the matrix -- */

typedef struct mx_all {
  mx_ctx c[RD_COUNT];
  mx_claim claim[RD_COUNT][MX_CLAIMS];
  mx_score score[RD_COUNT];
  int order[RD_COUNT];
} mx_all;

static const char *const CLAIM_NAME[MX_CLAIMS] = {
    "1 radial core by t = 100",
    "2 bands by 1000, coarser by 10^4",
    "3 front wall at fbb = 0.7",
    "4 S-shape, upper plateau, straightening",
    "5 gradient and fluxes, where there are bands",
    "6 k* falls",
    "7 regimes (seed means)"};

static void judge_all(const repro *R, mx_all *a) {
  int R_[RD_COUNT], Q[RD_COUNT];
  double D[RD_COUNT];
  /* V2.9's tie order: P, W, T, TW. */
  int tie[RD_COUNT];
  tie[RD_P] = 0;
  tie[RD_W] = 1;
  tie[RD_T] = 2;
  tie[RD_TW] = 3;
  for (int k = 0; k < RD_COUNT; k++) {
    mx_ctx_init(&a->c[k], R, k);
    for (int id = 1; id <= MX_CLAIMS; id++)
      mx_judge(&a->c[k], id, &a->claim[k][id - 1], NULL);
    a->score[k] = mx_score_of(&a->c[k], a->claim[k]);
    R_[k] = a->score[k].R;
    Q[k] = a->score[k].Q;
    D[k] = a->score[k].D;
  }
  v2_rank(R_, Q, D, tie, RD_COUNT, a->order);
}

static void matrix_table(report *r, const repro *R, const mx_all *a) {
  char heads[RD_COUNT][64];
  const char *head[RD_COUNT + 1] = {"claim"};
  for (int k = 0; k < RD_COUNT; k++) {
    snprintf(heads[k], sizeof heads[k], "%s (r = %ld, %s)",
             repro_reading_name(k), repro_reading_r(k),
             repro_reading_b_walls(k) ? "B at every wall" : "B end walls");
    head[k + 1] = heads[k];
  }
  rep_table_start(r, head, RD_COUNT + 1);
  for (int id = 0; id < MX_CLAIMS; id++) {
    char cell[RD_COUNT][320];
    for (int k = 0; k < RD_COUNT; k++) {
      const mx_claim *m = &a->claim[k][id];
      if (m->cut != NULL)
        snprintf(cell[k], sizeof cell[k], "%s", m->cut);
      else
        snprintf(cell[k], sizeof cell[k], "%s, %zu of %d; %s",
                 drumca_verdict_name(m->v),
                 drumca_ensemble_support(&m->e, m->v), R->seeds, m->key);
    }
    rep_row(r, "%s|%s|%s|%s|%s", CLAIM_NAME[id], cell[0], cell[1], cell[2],
            cell[3]);
  }
  char sc[RD_COUNT][160];
  for (int k = 0; k < RD_COUNT; k++) {
    const mx_score *s = &a->score[k];
    int rank = 0;
    while (a->order[rank] != k)
      rank++;
    snprintf(sc[k], sizeof sc[k],
             "R %d, Q %d, D %.2f (d_t %.2f, d_c %.2f, d_w %.2f); rank %d%s",
             s->R, s->Q, s->D, s->d[0], s->d[1], s->d[2], rank + 1,
             rank == 0 ? ": the winner" : "");
  }
  rep_row(r, "score (V2.9)|%s|%s|%s|%s", sc[0], sc[1], sc[2], sc[3]);
  rep_table_end(r);
  const int w = a->order[0], d = repro_default_reading();
  rep_para(r,
           "The winner by V2.9's score (larger R, the claims reproduced; "
           "then larger Q, reproduced or partly; then smaller D, the "
           "distance to the printed numbers, rounded to 0.01; then the order "
           "P, W, T, TW): %s (r = %ld, %s). drumca's default reading "
           "today is %s%s",
           repro_reading_name(w), repro_reading_r(w),
           repro_reading_b_walls(w) ? "B at every wall" : "B end walls",
           repro_reading_name(d),
           w == d ? ", the winner." : "; V2.9 makes the winner the default.");
  rep_para(r,
           "Each cell: the verdict, the seeds that support it (of %d), and "
           "the claim's key value (mean ± s.e. over the seeds) against its "
           "threshold. D's inputs: the seed-mean onset of m_fig1 against the "
           "paper's 1000 (d_t), its clean fraction at 10^4 against 0.5 "
           "(d_c), the window's upper edge e in fab (d_w; the claim 7 table "
           "below).%s",
           R->seeds,
           R->mode == &REPRO_MODE_FULL
               ? ""
               : " In this mode 1000 and 10^4 are the second and third "
                 "snapshot times of m_fig1 and the rules' other times "
                 "follow (docs/criteria.md, V2.1).");
}

static void controls_tables(report *r, mx_all *a) {
  rep_heading(r, 2, "The controls beside the thresholds");
  rep_para(r,
           "Each test's threshold is max(version 1's value, NB), NB the null "
           "bound max over the controls of (mean + 3 sd) of the same "
           "quantity at the same time, over their seeds (docs/criteria.md, "
           "V2.0); a null test's threshold is NB itself. The controls are "
           "the identical grains m_same_F of the same reading unless the "
           "test names another. The value column is the run the test "
           "judges; its seeds are counted against the threshold.");
  for (int id = 1; id <= MX_CLAIMS; id++) {
    char title[96];
    snprintf(title, sizeof title, "Claim %s", CLAIM_NAME[id - 1]);
    rep_heading(r, 3, title);
    if (a->claim[0][id - 1].cut != NULL) {
      rep_para(r, "%s: this mode does not run its scenario.",
               a->claim[0][id - 1].cut);
      continue;
    }
    rep_table_start(r, mx_controls_head, mx_controls_cols);
    for (int k = 0; k < RD_COUNT; k++) {
      mx_claim tmp;
      mx_judge(&a->c[k], id, &tmp, r);
    }
    rep_table_end(r);
  }
}

/* Claim 4's r-series of one wall reading: the seed-mean bend and
 * straightness at each r, each step from the previous r marked. */
static void rseries_table(report *r, const repro *R, int walls) {
  mx_ctx c;
  mx_ctx_init(&c, R, walls);
  const char *head[] = {"r", "scenario", "bend (mean ± se)",
                        "step from the previous", "straightness"};
  char title[96];
  snprintf(title, sizeof title, "r-series, %s",
           walls == RD_W ? "B at every wall" : "B end walls");
  rep_heading(r, 3, title);
  rep_table_start(r, head, 5);
  static const long rs[] = {30, 60, 100, 200, 300, 0};
  v2_stat prev = {0, NAN, NAN, NAN};
  for (size_t k = 0; k < sizeof rs / sizeof rs[0]; k++) {
    const repro_scenario *s =
        repro_find_mx(R, walls, MX_RSERIES, (double)rs[k]);
    if (s == NULL)
      continue;
    const v2_stat b = mx_stat(&c, s, mx_q_bend, 0);
    const char *step = prev.n == 0 ? "-"
                       : v2_resolved(prev.mean, prev.se, b.mean, b.se, false)
                           ? "falls, resolved"
                       : v2_resolved(prev.mean, prev.se, b.mean, b.se, true)
                           ? "rises, resolved"
                           : "not resolved";
    char rr[24];
    if (rs[k] > 0)
      snprintf(rr, sizeof rr, "%ld", rs[k]);
    else
      snprintf(rr, sizeof rr, "relax");
    rep_row(r, "%s|%s|%s|%s|%s", rr, s->name, mx_cell(&c, s, mx_q_bend, 0, 2).s,
            step, mx_cell(&c, s, mx_q_straight, 0, 3).s);
    prev = b;
  }
  rep_table_end(r);
  /* V2.5: said in words when no slower rotation straightens the profile,
   * for each reading of these walls (its own r). */
  for (int rd = 0; rd < RD_COUNT; rd++) {
    if ((repro_reading_b_walls(rd) ? RD_W : RD_P) != walls)
      continue;
    const long own = repro_reading_r(rd);
    const repro_scenario *so = repro_find_mx(R, walls, MX_RSERIES, (double)own);
    const double b_own = mx_stat(&c, so, mx_q_bend, 0).mean;
    if (isnan(b_own)) {
      rep_para(r, "Reading %s: the r-series has no r = %ld in this mode.",
               repro_reading_name(rd), own);
      continue;
    }
    bool any = false;
    for (size_t k = 0; k < sizeof rs / sizeof rs[0]; k++) {
      if (rs[k] != 0 && rs[k] <= own)
        continue;
      const repro_scenario *s =
          repro_find_mx(R, walls, MX_RSERIES, (double)rs[k]);
      any |= mx_stat(&c, s, mx_q_bend, 0).mean < 0.9 * b_own;
    }
    rep_para(r, "Reading %s (own r = %ld, bend %.2f): %s",
             repro_reading_name(rd), own, b_own,
             any ? "a slower rotation of the series has a seed-mean bend "
                   "below 0.9 times the reading's own."
                 : "no slower rotation straightens the profile: no r of the "
                   "series above the reading's own, and not relax, has a "
                   "seed-mean bend below 0.9 times its own.");
  }
}

/* Claim 7 (c)'s points: the seed-mean axial index at 10^4 and the
 * wavelength (2 pi over the mean k* of the last 5 samples) at fbb 0.5, 0.6
 * and 0.7 (m_fig1d), faa 0.4, fab 0.44. */
static void fbb_table(report *r, mx_all *a) {
  if (!a->c[0].full) {
    rep_para(r, "Part (c), slower and longer as fbb falls: not measured "
                "(quick).");
    return;
  }
  const char *head[RD_COUNT + 1] = {"fbb", "P", "T", "W", "TW"};
  rep_table_start(r, head, RD_COUNT + 1);
  static const double f[] = {0.5, 0.6, 0.7};
  for (int j = 0; j < 3; j++) {
    char cell[RD_COUNT][200];
    for (int k = 0; k < RD_COUNT; k++) {
      const mx_ctx *c = &a->c[k];
      const repro_scenario *s =
          j == 2 ? c->fig1d : repro_find_mx(c->R, k, MX_FBB, f[j]);
      snprintf(cell[k], sizeof cell[k], "axial %s, wavelength %s",
               mx_cell(c, s, mx_q_axial, (double)c->T3, 4).s,
               mx_cell(c, s, mx_q_wl, 0, 1).s);
    }
    rep_row(r, "%g|%s|%s|%s|%s", f[j], cell[0], cell[1], cell[2], cell[3]);
  }
  rep_table_end(r);
}

static void window_table(report *r, mx_all *a) {
  rep_heading(r, 2, "Claim 7: the window in fab");
  rep_para(r, "For each fab (faa 0.4, fbb 1.0; 0.44 is m_fig1) and reading: "
              "the seed-mean axial index at 10^4 against U (\"segregates "
              "axially\") and the seed-mean radial index against NB_I of the "
              "radial index at 10^4. The upper edge e is the smallest fab "
              "above 0.44 that does not segregate axially.");
  const char *head[RD_COUNT + 1] = {"fab", "P", "T", "W", "TW"};
  rep_table_start(r, head, RD_COUNT + 1);
  mx_window w[RD_COUNT];
  for (int k = 0; k < RD_COUNT; k++)
    mx_window_of(&a->c[k], &w[k]);
  for (int j = 0; j < w[0].n; j++) {
    char cell[RD_COUNT][200];
    for (int k = 0; k < RD_COUNT; k++) {
      const double T3 = (double)a->c[k].T3;
      snprintf(cell[k], sizeof cell[k], "axial %s (%s), radial %s (%s)",
               mx_cell(&a->c[k], w[k].s[j], mx_q_axial, T3, 4).s,
               w[k].axial[j] ? "segregates" : "no",
               mx_cell(&a->c[k], w[k].s[j], mx_q_radial, T3, 3).s,
               w[k].radial[j] ? "> NB" : "<= NB");
    }
    rep_row(r, "%g|%s|%s|%s|%s", w[0].fab[j], cell[0], cell[1], cell[2],
            cell[3]);
  }
  char cell[RD_COUNT][120];
  for (int k = 0; k < RD_COUNT; k++) {
    char e[32];
    mx_edge_name(w[k].e, e, sizeof e);
    snprintf(cell[k], sizeof cell[k], "U = %.4f, NB(radial) = %.3f; e %s",
             a->c[k].U, w[k].nb_radial, e);
  }
  rep_row(r, "thresholds, edge|%s|%s|%s|%s", cell[0], cell[1], cell[2],
          cell[3]);
  rep_table_end(r);
  fbb_table(r, a);
  rep_para(r, "Part (a), no segregation when fab > fbb, is expected to fail in "
              "every reading: for any friction that sums pair terms over a "
              "stencil, the expected difference F_A - F_B over a random 50/50 "
              "neighbourhood depends on fAA - fBB alone, not on fAB, so no "
              "stencil of this family switches segregation off at fAB > fBB "
              "(docs/interpretation.md, §5; tests/test_consistency.c).");
}

/* Claim 3's obstruction: the faces and foot columns of the 10^4
 * snapshots, over the B-rich and the A-rich slices. */
static void obstruction_table(report *r, mx_all *a) {
  rep_heading(r, 2, "Claim 3: the front-wall obstruction");
  rep_para(r, "On the 10^4 snapshots of m_fig1 and m_fig1d, seed means over "
              "the B-rich slices (rho(y) >= 0.6) and the A-rich ones (rho(y) "
              "<= 0.4): the face x = 0's mean height and the B fraction of "
              "its occupied cells; the foot column x = nx - 1, which alone "
              "feeds x = 0 (Rule 2 moves its bottom grain to the bottom of x "
              "= 0): its mean height, the fraction of slices where it is "
              "empty, the B fraction of its grains and of its bottom cell.");
  const char *head[] = {"reading",      "run",         "class",
                        "slices",       "face height", "face B fraction",
                        "foot height",  "foot empty",  "foot B fraction",
                        "foot bottom B"};
  rep_table_start(r, head, 10);
  for (int k = 0; k < RD_COUNT; k++) {
    const mx_ctx *c = &a->c[k];
    const repro_scenario *runs[2] = {c->fig1, c->fig1d};
    for (int j = 0; j < 2; j++)
      for (int cls = 0; cls < 2; cls++) {
        double v[6][REPRO_MAX_SEEDS];
        for (int i = 0; i < c->N; i++) {
          const repro_run *u = runs[j] != NULL ? &runs[j]->run[i] : NULL;
          const bool ok =
              u != NULL && u->measured && u->v2 != NULL && u->v2->last.t >= 0;
          const drumca_v2_face *f =
              ok ? (cls ? &u->v2->last.a_rich : &u->v2->last.b_rich) : NULL;
          const double x[6] = {
              f ? (double)f->slices : NAN, f ? f->face_h : NAN,
              f ? f->face_b : NAN,         f ? f->foot_h : NAN,
              f ? f->foot_empty : NAN,     f ? f->foot_b : NAN};
          for (int q = 0; q < 6; q++)
            v[q][i] = x[q];
        }
        double bb[REPRO_MAX_SEEDS];
        for (int i = 0; i < c->N; i++) {
          const repro_run *u = runs[j] != NULL ? &runs[j]->run[i] : NULL;
          bb[i] =
              u != NULL && u->measured && u->v2 != NULL && u->v2->last.t >= 0
                  ? (cls ? u->v2->last.a_rich : u->v2->last.b_rich)
                        .foot_bottom_b
                  : NAN;
        }
        rep_row(r, "%s|%s|%s|%s|%s|%s|%s|%s|%s|%s", repro_reading_name(k),
                runs[j] != NULL ? runs[j]->name : "-",
                cls ? "A-rich" : "B-rich", repro_ms(v[0], c->N, 1).s,
                repro_ms(v[1], c->N, 2).s, repro_ms(v[2], c->N, 3).s,
                repro_ms(v[3], c->N, 2).s, repro_ms(v[4], c->N, 3).s,
                repro_ms(v[5], c->N, 3).s, repro_ms(bb, c->N, 3).s);
      }
  }
  rep_table_end(r);
}

/* The band fraction of x = 0 at the last snapshot of each identical-grain
 * control. */
static void same_faces(const mx_ctx *c, char *buf, size_t size) {
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < MX_SAMES && used < size; k++)
    if (c->same[k] != NULL)
      used += (size_t)snprintf(buf + used, size - used, "%s%s %s",
                               used ? "; " : "", c->same[k]->name,
                               mx_cell(c, c->same[k], mx_q_bf_last, 0, 3).s);
}

/* V2.4's statement of what keeps the face A, from the B-rich slices of
 * run s (m_fig1 or m_fig1d) of the default reading. */
static void obstruction_words(report *r, const mx_ctx *c,
                              const repro_scenario *s) {
  /* Zeroed: gcc -O3 cannot see that v2_stat_of reads only the c->N
   * values the loop sets. */
  double fh[REPRO_MAX_SEEDS] = {0}, fb[REPRO_MAX_SEEDS] = {0},
         ft[REPRO_MAX_SEEDS] = {0}, fe[REPRO_MAX_SEEDS] = {0},
         fbb[REPRO_MAX_SEEDS] = {0};
  for (int i = 0; i < c->N; i++) {
    const repro_run *u = s != NULL ? &s->run[i] : NULL;
    const bool ok =
        u != NULL && u->measured && u->v2 != NULL && u->v2->last.t >= 0;
    const drumca_v2_face *f = ok ? &u->v2->last.b_rich : NULL;
    fh[i] = f ? f->face_h : NAN;
    fb[i] = f ? f->face_b : NAN;
    ft[i] = f ? f->foot_h : NAN;
    fe[i] = f ? f->foot_empty : NAN;
    fbb[i] = f ? f->foot_b : NAN;
  }
  const double face_b = v2_stat_of(fb, c->N).mean,
               foot_h = v2_stat_of(ft, c->N).mean,
               foot_e = v2_stat_of(fe, c->N).mean,
               foot_b = v2_stat_of(fbb, c->N).mean,
               face_h = v2_stat_of(fh, c->N).mean;
  if (isnan(face_b)) {
    rep_para(r,
             "%s: the obstruction was not measured (no B-rich slice at its "
             "last snapshot).",
             s != NULL ? s->name : "-");
    return;
  }
  const char *cause =
      face_b >= DRUMCA_CRIT_FRONT_B ? "the face is B there: nothing keeps it A."
      : foot_h < 1.0 || foot_e >= 0.5
          ? "the foot column that alone feeds x = 0 is nearly bare there, so "
            "little B reaches the face: the supply keeps it A."
      : foot_b < DRUMCA_CRIT_FRONT_B
          ? "the foot column is occupied but mostly A, so what it feeds to "
            "x = 0 is A: its composition keeps the face A."
          : "the foot column is occupied and mostly B, yet the face stays "
            "A: neither supply nor composition explains it alone.";
  rep_para(r,
           "%s at 10^4, in the B-rich slices: the face x "
           "= 0 has mean height %.2f and B fraction %.3f; the foot column x = "
           "nx-1 has mean height %.2f, is empty in %.0f%% of them and holds "
           "a B fraction %.3f: %s",
           s->name, face_h, face_b, foot_h, 100 * foot_e, foot_b, cause);
}

/* ------------------------------------------- the default's sections -- */

/* Claim 2's values beside its verdict (V2.3). */
static void beside2(report *r, const mx_ctx *c) {
  const double T2 = (double)c->T2, T3 = (double)c->T3;
  const char *head[] = {"run", "axial index at 1000", "axial index at 10^4",
                        "clean fraction at 1000", "clean fraction at 10^4"};
  rep_table_start(r, head, 5);
  const repro_scenario *runs[1 + MX_SAMES] = {c->fig1, c->same[0], c->same[1],
                                              c->same[2]};
  for (int k = 0; k < 1 + MX_SAMES; k++)
    if (runs[k] != NULL)
      rep_row(r, "%s|%s|%s|%s|%s", runs[k]->name,
              mx_cell(c, runs[k], mx_q_axial, T2, 4).s,
              mx_cell(c, runs[k], mx_q_axial, T3, 4).s,
              mx_cell(c, runs[k], mx_q_clean, T2, 3).s,
              mx_cell(c, runs[k], mx_q_clean, T3, 3).s);
  rep_table_end(r);
  rep_para(r,
           "U = %.4f. Onset t_on (first sample with axial index >= U): %s "
           "(the paper: bands at 1000; in this mode's times %ld), seeds with "
           "an onset: %d of %d; t_m, the sample nearest 2 t_on: %s. n_bands "
           "(reported, not judged): %s at %ld, %s at %ld (version 2 has no "
           "band-count series, so n_bands at t_m is not measured).",
           c->U, mx_cell(c, c->fig1, mx_q_onset, c->U, 0).s, c->T2,
           mx_stat(c, c->fig1, mx_q_onset, c->U).n, c->N,
           mx_cell(c, c->fig1, mx_q_tm, c->U, 0).s,
           mx_cell(c, c->fig1, mx_q_nbands_t2, 0, 1).s, c->T2,
           mx_cell(c, c->fig1, mx_q_nbands_t3, 0, 1).s, c->T3);
}

/* Claim 5's values beside its verdict (V2.6). */
static void beside5(report *r, const mx_ctx *c) {
  const repro_scenario *d = mx_claim5_drum(c);
  rep_para(r, "The drum: %s.",
           d != NULL ? d->name : "none (no drum with bands)");
  if (d == NULL)
    return;
  const char *head[] = {"run", "asymmetry", "flux/gradient slope A",
                        "flux/gradient slope B"};
  rep_table_start(r, head, 4);
  const repro_scenario *runs[1 + MX_SAMES] = {d, c->same[0], c->same[1],
                                              c->same[2]};
  for (int k = 0; k < 1 + MX_SAMES; k++)
    if (runs[k] != NULL)
      rep_row(r, "%s|%s|%s|%s", runs[k]->name,
              mx_cell(c, runs[k], mx_q_asym, 0, 3).s,
              mx_cell(c, runs[k], mx_q_slope_a, 0, 4).s,
              mx_cell(c, runs[k], mx_q_slope_b, 0, 4).s);
  rep_table_end(r);
  static const char *const O[3] = {"O1 pooled", "O2 per row",
                                   "O3 vector cosine (axial x 20)"};
  const char *h2[] = {"run", "reading of \"follows\"", "value_B", "value_A",
                      "gap B - A"};
  rep_table_start(r, h2, 5);
  for (int k = 0; k < 1 + MX_SAMES; k++)
    for (int o = 0; o < 3 && runs[k] != NULL; o++)
      rep_row(r, "%s|%s|%s|%s|%s", runs[k]->name, O[o],
              mx_cell(c, runs[k], mx_q_val_b, o, 3).s,
              mx_cell(c, runs[k], mx_q_val_a, o, 3).s,
              mx_cell(c, runs[k], mx_q_gap, o, 3).s);
  rep_table_end(r);
}

/* The per-claim sections of one reading: the default's, or with --preset
 * printed P's, whatever the default is. */
static void claim_sections(report *r, const repro *R, mx_all *a) {
  const int d = R->printed_sections ? RD_P : repro_default_reading();
  mx_ctx *c = &a->c[d];
  char title[128];
  if (R->printed_sections) {
    snprintf(title, sizeof title, "The printed reading %s: the claims",
             repro_reading_name(d));
    rep_heading(r, 2, title);
    rep_para(r,
             "The printed reading (r = %ld, %s; `--preset printed`) is judged "
             "here claim by claim, with seed 1's figures; drumca's default "
             "reading is %s.",
             repro_reading_r(d),
             repro_reading_b_walls(d) ? "B at every wall" : "B end walls",
             repro_reading_name(repro_default_reading()));
  } else {
    snprintf(title, sizeof title, "The default reading %s: the claims",
             repro_reading_name(d));
    rep_heading(r, 2, title);
    rep_para(r,
             "drumca's default reading (r = %ld, %s) is judged here claim "
             "by claim, with seed 1's figures.",
             repro_reading_r(d),
             repro_reading_b_walls(d) ? "B at every wall" : "B end walls");
  }
  for (int id = 1; id <= MX_CLAIMS; id++) {
    const repro_claim *v1 = &repro_claims[id - 1];
    rep_heading(r, 3, v1->heading);
    rep_quote(r, v1->quote);
    claim_figures(r, c, id);
    const mx_claim *m = &a->claim[d][id - 1];
    if (id == 2)
      beside2(r, c);
    if (id == 3) {
      char same[256];
      same_faces(c, same, sizeof same);
      rep_para(r,
               "The identical grains' face x = 0 at 10^4 (a mixed face; "
               "reported, not used): %s.",
               same);
      obstruction_words(r, c, c->fig1);
      obstruction_words(r, c, c->fig1d);
    }
    if (id == 5)
      beside5(r, c);
    char why[sizeof m->note + sizeof m->key + 16];
    snprintf(why, sizeof why, "%s; key value %s.", m->note, m->key);
    rep_verdict(r, id, m->v, &m->e, m->cut != NULL ? m->note : why);
    if (id == 6 && c->fig5 != NULL)
      repro_growth_fits(r, c->R, c->fig5);
    if (id == 6 && c->paper5 == NULL &&
        repro_find_mx(R, repro_default_reading(), MX_PAPER5, 0) != NULL)
      rep_para(r,
               "The paper's Fig. 5 drum is run in the default reading only "
               "(%s); its claim 6 is in the report without --preset.",
               repro_reading_name(repro_default_reading()));
    if (id == 6 && c->paper5 != NULL) {
      mx_claim p;
      memset(&p, 0, sizeof p);
      mx_judge6_on(c, c->paper5, &p, NULL);
      rep_para(r,
               "On the paper's Fig. 5 drum (%s): %s, %zu of %d seeds; %s; "
               "key value %s.",
               c->paper5->name, drumca_verdict_name(p.v),
               drumca_ensemble_support(&p.e, p.v), c->N, p.note, p.key);
      repro_growth_fits(r, c->R, c->paper5);
    }
  }
}

/* ------------------------------------------------- per-scenario tables -- */

typedef struct mx_column {
  const char *head;
  mx_q q;
  int when; /* 1: t = 100, 2: the second snapshot time, 3: the end */
  int prec;
} mx_column;

/* One table per reading: each scenario's seed means of the quantities the
 * claims read. */
static void reading_table(report *r, const repro *R, int reading) {
  static const mx_column cols[] = {
      {"radial index, t = 100", mx_q_radial, 1, 3},
      {"axial index, 2nd snapshot time", mx_q_axial, 2, 4},
      {"axial index, end", mx_q_axial, 3, 4},
      {"clean fraction, end", mx_q_clean, 3, 3},
      {"bend", mx_q_bend, 0, 2}};
  enum { NCOLS = sizeof cols / sizeof cols[0] };
  mx_ctx c;
  mx_ctx_init(&c, R, reading);
  const char *head[NCOLS + 1] = {"scenario"};
  for (int k = 0; k < NCOLS; k++)
    head[k + 1] = cols[k].head;
  char title[96];
  snprintf(title, sizeof title, "Reading %s: r = %ld, %s",
           repro_reading_name(reading), repro_reading_r(reading),
           repro_reading_b_walls(reading) ? "B at every wall" : "B end walls");
  rep_heading(r, 3, title);
  rep_table_start(r, head, NCOLS + 1);
  for (int i = 0; i < R->n; i++) {
    const repro_scenario *s = &R->sc[i];
    if (s->reading != reading || s->role == MX_RSERIES || s->role == MX_PAPER5)
      continue;
    repro_cell cell[NCOLS];
    for (int k = 0; k < NCOLS; k++) {
      const double T = cols[k].when == 1   ? 100.0
                       : cols[k].when == 2 ? (double)c.T2
                                           : (double)s->mx.steps;
      cell[k] = mx_cell(&c, s, cols[k].q, T, cols[k].prec);
    }
    rep_row(r, "%s (%s)|%s|%s|%s|%s|%s", s->name, s->what, cell[0].s, cell[1].s,
            cell[2].s, cell[3].s, cell[4].s);
  }
  rep_table_end(r);
}

void repro_matrix_sections(report *r, const repro *R) {
  mx_all a;
  judge_all(R, &a);
  rep_heading(r, 2, "The readings matrix (criteria version 2)");
  matrix_table(r, R, &a);
  controls_tables(r, &a);
  rep_heading(r, 2, "Claim 4: the r-series");
  rep_para(r, "The paper's mixture at 2000 steps, profiles averaged from t = "
              "1000 (in this mode's own lengths), per wall reading; a step "
              "is resolved when it exceeds twice the combined s.e.");
  rseries_table(r, R, RD_P);
  rseries_table(r, R, RD_W);
  window_table(r, &a);
  obstruction_table(r, &a);
  claim_sections(r, R, &a);
  rep_heading(r, 2, "The scenarios' measured quantities");
  rep_para(r, "Each reading's scenarios (V2.1): mean ± s.e. over the seeds "
              "that measured the quantity.");
  for (int k = 0; k < RD_COUNT; k++)
    reading_table(r, R, k);
}
