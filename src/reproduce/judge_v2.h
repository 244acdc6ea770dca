/*
 * judge_v2.h: the terms and rules of criteria version 2 (docs/criteria.md,
 * "Version 2", V2.0 to V2.9) as pure functions of seed values, for the
 * readings matrix (matrix.c) and their known-answer tests
 * (tests/test_matrix.c): the seed statistics, the null bound and its two
 * tests, the resolved step, the undulation threshold U, the parts of a
 * verdict, claim 7's fbb trend and window edge, and the score that ranks
 * the readings.
 *
 * Invariant: nothing here reads a run or writes anything; a NaN value is a
 * seed that did not measure the quantity, and fails every test it enters.
 */
#ifndef DRUMCA_REPRODUCE_JUDGE_V2_H
#define DRUMCA_REPRODUCE_JUDGE_V2_H

#include <stdbool.h>

#include "analysis/criteria.h"

/* V2.0's multiple of a control's seed sd in a null bound, and of the
 * combined s.e. in a resolved step. */
#define V2_NB_SD 3.0
#define V2_STEP_SE 2.0

/* The seed statistics of V2.0 over the finite values of v[0..n-1]: their
 * count, mean, sample sd and se = sd / sqrt(count); mean NaN when count is
 * 0, sd and se NaN when it is below 2. */
typedef struct v2_stat {
  int n;
  double mean, sd, se;
} v2_stat;
v2_stat v2_stat_of(const double *v, int n);

/* The null bound NB of V2.0 grown by one control's seed values v[0..n-1]:
 * max(nb, mean + 3 sd), or nb unchanged when the control measured none (a
 * control of a single seed, whose sd is undefined, enters with its mean).
 * Start from -INFINITY, the bound of no control. */
double v2_nb_add(double nb, const double *v, int n);
/* The floor test max(t1, nb) <= q, and the null test q <= nb (false for a
 * NaN q). */
bool v2_floor(double q, double t1, double nb);
bool v2_null(double q, double nb);
/* The threshold of a floor test, max(t1, nb). */
double v2_threshold(double t1, double nb);
/* A resolved step from mean m1 (s.e. se1) to m2 (se2) in the direction
 * `rising` (m2 above m1) or falling: |m2 - m1| > 2 sqrt(se1^2 + se2^2), in
 * that direction; a NaN s.e. (one seed) counts as 0, a NaN mean fails. */
bool v2_resolved(double m1, double se1, double m2, double se2, bool rising);
/* U of a reading from its controls' null bound of the axial index at the
 * sample nearest 10^4: max(0.02, nb). */
double v2_undulation_threshold(double nb_axial);
/* Claim 4's threshold of the relative fall of the bend: max(0.1, 3 sqrt(2)
 * cv), cv = sd / mean of the bends at the reading's own r over the seeds
 * (NaN when fewer than 2 seeds measured it: the floor 0.1 alone). */
double v2_straighten_threshold(const double *bend_r, int n);

/* A verdict from parts: not measured when any of the `parts` tests is
 * unmeasured (measured[i] false), reproduced when all `parts` hold,
 * partly when at least `partly_min` do, else not reproduced. */
drumca_verdict v2_parts(const bool *held, const bool *measured, int parts,
                        int partly_min);
/* Whether the seed count k of n passes version 1's vote threshold for a
 * drum with bands (V2.6: "at least 6 of its 8 seeds"): 4 k >= 3 n. */
bool v2_three_quarters(int k, int n);

/* Claim 7's (c) on the seed means of the fbb points in 0.5..0.7 (any
 * order; n of them): every point's mean axial index >= U, and the axial
 * index rising and the wavelength falling with fbb, each step resolved
 * (v2_resolved); se arrays may hold NaN (one seed). */
typedef struct v2_trend {
  int n;
  bool banded;            /* every point >= U (else nothing is read) */
  bool slower_resolved;   /* the axial index rises, every step resolved */
  bool longer_resolved;   /* the wavelength falls, every step resolved */
  bool slower_ends;       /* the ends in order */
  bool longer_ends;       /* the same for the wavelength */
  drumca_verdict verdict; /* reproduced: both resolved; partly: the ends
                             of either in order; not measured: n < 2 */
} v2_trend;
v2_trend v2_fbb_trend(const double *fbb, const double *axial,
                      const double *axial_se, const double *wl,
                      const double *wl_se, int n, double U);

/* Claim 7's window edge e from the fab points (any order) and whether each
 * segregates axially: the smallest fab above 0.44 that does not, or
 * INFINITY when every one does ("e above 1.2"). */
double v2_window_edge(const double *fab, const bool *segregates, int n);

/* V2.9's distance to the printed numbers: d_t from the seed-mean onset
 * t_on against the paper's t_ref (1000 in full mode), d_c from the
 * seed-mean clean fraction c, d_w from the edge e (v2_window_edge); the
 * terms are written into d[3] when d is not NULL. NaN inputs give a NaN
 * term and a NaN D. */
double v2_distance(double t_on, double t_ref, double c, double e, double *d);

/* V2.9's ranking of n readings (in V2.9's tie order, P, W, T, TW, given in
 * tie[i]: lower first) by larger R, then larger Q, then smaller D rounded
 * to 0.01 (a NaN D last): order[0..n-1] receives the indices, the winner
 * first. */
void v2_rank(const int *R, const int *Q, const double *D, const int *tie, int n,
             int *order);

#endif
