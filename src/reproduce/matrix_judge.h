/*
 * matrix_judge.h: the claims of criteria version 2 judged under one
 * reading of the matrix (src/reproduce/matrix_judge.c; docs/criteria.md
 * V2.2 to V2.9), for the report's matrix (matrix.c): each claim's verdict
 * from its seeds (claim 7's from the seed means), its key value against
 * its threshold, and the rows of its controls' table.
 *
 * Invariant: every value is read from the runs of R (version 1's criteria
 * and version 2's measurements of each seed, repro_run.v2); a seed that
 * was not measured is NaN everywhere and can only weaken a verdict. The
 * rules' times are the mode's (V2.1): 100, the second and third snapshot
 * times of m_fig1 for 1000 and 10^4.
 */
#ifndef DRUMCA_REPRODUCE_MATRIX_JUDGE_H
#define DRUMCA_REPRODUCE_MATRIX_JUDGE_H

#include <stdbool.h>

#include "analysis/ensemble.h"
#include "claims.h"
#include "judge_v2.h"
#include "report.h"
#include "reproduce.h"

enum { MX_CLAIMS = 7, MX_SAMES = 3, MX_WINDOW = 7 };

/* A quantity of one seed's run at a time T (or, for the onset and what
 * hangs on it, at the threshold U given as T); NaN when not measured. */
typedef double (*mx_q)(const repro_run *u, double T);

/* One reading's scenarios and times. */
typedef struct mx_ctx {
  const repro *R;
  int rd, N;
  bool full;     /* full mode: every scenario of V2.1 */
  long T2, T3;   /* 1000 and 10^4 in the mode's own times */
  double tm_max; /* claim 2's largest t_m (5000, else half the run) */
  const repro_scenario *fig1, *fig1d, *fig4, *fig5, *paper5;
  const repro_scenario *same[MX_SAMES]; /* I0.4, I0.7, I1.0 (NULL: cut) */
  double U;
} mx_ctx;

void mx_ctx_init(mx_ctx *c, const repro *R, int rd);

/* Seed i's value of q at T in scenario s (NaN when s is NULL or the seed
 * was not measured), and the seed statistics of s. */
double mx_at(const repro_scenario *s, int i, mx_q q, double T);
v2_stat mx_stat(const mx_ctx *c, const repro_scenario *s, mx_q q, double T);
/* "mean ± se" (or "mean (1 seed)", "n/a") of s's seeds. */
repro_cell mx_cell(const mx_ctx *c, const repro_scenario *s, mx_q q, double T,
                   int prec);

/* The quantities the claims read (criteria_v2.h, criteria.h). */
double mx_q_radial(const repro_run *u, double T);
double mx_q_axial(const repro_run *u, double T);
double mx_q_clean(const repro_run *u, double T);
double mx_q_bend(const repro_run *u, double T);
double mx_q_straight(const repro_run *u, double T);
double mx_q_onset(const repro_run *u, double U);
double mx_q_tm(const repro_run *u, double U);
double mx_q_nbands_t2(const repro_run *u, double T);
double mx_q_nbands_t3(const repro_run *u, double T);
double mx_q_bf_last(const repro_run *u, double T);
double mx_q_asym(const repro_run *u, double T);
double mx_q_slope_a(const repro_run *u, double T);
double mx_q_slope_b(const repro_run *u, double T);
double mx_q_fall6(const repro_run *u, double U);
/* 2 pi over the mean k* of the last 5 samples (version 1's C7). */
double mx_q_wl(const repro_run *u, double T);
/* Claim 5's value_B, value_A and their gap under O1, O2, O3 (T = 0, 1, 2). */
double mx_q_val_b(const repro_run *u, double T);
double mx_q_val_a(const repro_run *u, double T);
double mx_q_gap(const repro_run *u, double T);

/* A claim under one reading. */
typedef struct mx_claim {
  drumca_verdict v;
  drumca_ensemble_verdict e; /* the seeds' own verdicts */
  const char *cut;           /* not NULL: why the mode does not measure it */
  char key[200];             /* its key value against its threshold */
  char note[400];            /* what the verdict rests on, in words */
} mx_claim;

/* Judges claim `id` (1..7) under c's reading into *out; with r not NULL,
 * writes the rows of that claim's controls table (repro_mx_controls_head's
 * columns) as it goes. */
void mx_judge(mx_ctx *c, int id, mx_claim *out, report *r);
/* The columns of a controls table. */
extern const char *const mx_controls_head[];
extern const int mx_controls_cols;

/* Claim 6 on one long drum (m_fig5, or the paper's Fig. 5 drum). */
void mx_judge6_on(mx_ctx *c, const repro_scenario *s, mx_claim *out, report *r);

/* Claim 5's drum in c's reading: m_fig4, m_fig1, or NULL (none with bands
 * in three quarters of its seeds). */
const repro_scenario *mx_claim5_drum(const mx_ctx *c);

/* Claim 7's window: the fab points of V2.8 that the mode has, each with
 * its scenario, whether it segregates axially and radially (seed means),
 * and the edge e (v2_window_edge). */
typedef struct mx_window {
  int n;
  double fab[MX_WINDOW];
  const repro_scenario *s[MX_WINDOW];
  bool axial[MX_WINDOW], radial[MX_WINDOW];
  double nb_radial; /* NB_I of the radial index at 10^4 */
  double e;         /* NaN when no point was measured */
} mx_window;
void mx_window_of(const mx_ctx *c, mx_window *w);
/* The edge in words: "0.8", "above 1.2" (INFINITY), "not measured" (NaN). */
void mx_edge_name(double e, char *buf, size_t size);

/* V2.9's score of a reading from its claims. */
typedef struct mx_score {
  int R, Q;
  double D, d[3];
  double t_on, clean; /* d_t's and d_c's inputs */
  double e;           /* d_w's */
} mx_score;
mx_score mx_score_of(const mx_ctx *c, const mx_claim *claims);

#endif
