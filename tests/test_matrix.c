/*
 * test_matrix.c: criteria version 2's terms and rules (src/reproduce/
 * judge_v2.h, docs/criteria.md V2.0 to V2.9) on known answers, each
 * worked out in its comment from the rule's text.
 */
/* clang-format off: cmocka needs these first, in this order */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
/* clang-format on */

#include <math.h>

#include "reproduce/judge_v2.h"

/* |a - b| <= eps, for doubles (cmocka's float check rounds to float). */
#define assert_near(a, b, eps) assert_true(fabs((a) - (b)) <= (eps))

/* 1, 2, 3 (and a NaN, a seed that did not measure it): mean 2, sample sd
 * sqrt(((1-2)^2 + 0 + (3-2)^2) / 2) = 1, se = 1 / sqrt(3). One value: no
 * sd; none: no mean. */
static void test_seed_statistics(void **state) {
  (void)state;
  const double v[] = {1, NAN, 2, 3};
  const v2_stat s = v2_stat_of(v, 4);
  assert_int_equal(s.n, 3);
  assert_near(s.mean, 2.0, 1e-12);
  assert_near(s.sd, 1.0, 1e-12);
  assert_near(s.se, 1.0 / sqrt(3.0), 1e-12);
  const v2_stat one = v2_stat_of(v, 1);
  assert_int_equal(one.n, 1);
  assert_near(one.mean, 1.0, 0);
  assert_true(isnan(one.sd) && isnan(one.se));
  assert_true(isnan(v2_stat_of(v + 1, 1).mean));
}

/* NB over two controls: {1, 2, 3} gives 2 + 3 x 1 = 5, {4, 4} gives
 * 4 + 0 = 4: the maximum, 5. A control with only NaN does not enter (the
 * bound stays 5); no control at all: -inf. */
static void test_null_bound(void **state) {
  (void)state;
  const double a[] = {1, 2, 3}, b[] = {4, 4}, c[] = {NAN, NAN};
  double nb = -INFINITY;
  nb = v2_nb_add(nb, a, 3);
  assert_near(nb, 5.0, 1e-12);
  nb = v2_nb_add(nb, b, 2);
  assert_near(nb, 5.0, 1e-12);
  nb = v2_nb_add(nb, c, 2);
  assert_near(nb, 5.0, 1e-12);
  assert_true(isinf(v2_nb_add(-INFINITY, c, 2)));
  assert_true(v2_nb_add(-INFINITY, c, 2) < 0);
  /* b alone: 4. */
  assert_near(v2_nb_add(-INFINITY, b, 2), 4.0, 0);
}

/* The floor test keeps version 1's threshold where the control is lower
 * (T1 0.2, NB 0.1: 0.15 fails, 0.2 passes) and raises it where the
 * control is higher (NB 0.3: 0.25 fails); the null test passes at the
 * bound and fails above; NaN fails both; NB -inf fails every null test. */
static void test_floor_and_null(void **state) {
  (void)state;
  assert_false(v2_floor(0.15, 0.2, 0.1));
  assert_true(v2_floor(0.2, 0.2, 0.1));
  assert_false(v2_floor(0.25, 0.2, 0.3));
  assert_true(v2_floor(0.3, 0.2, 0.3));
  assert_near(v2_threshold(0.2, -INFINITY), 0.2, 0);
  assert_true(v2_null(0.3, 0.3));
  assert_false(v2_null(0.31, 0.3));
  assert_false(v2_floor(NAN, 0.2, 0.1));
  assert_false(v2_null(NAN, 0.3));
  assert_false(v2_null(0.0, -INFINITY));
}

/* A step of 1 between two means with se 0.3 and 0.4: the combined se is
 * 0.5, so 2 x 0.5 = 1 is not exceeded (not resolved); a step of 1.01 is,
 * in the claimed direction only; a NaN se counts as 0 (one seed). */
static void test_resolved_step(void **state) {
  (void)state;
  assert_false(v2_resolved(1.0, 0.3, 2.0, 0.4, true));
  assert_true(v2_resolved(1.0, 0.3, 2.01, 0.4, true));
  assert_false(v2_resolved(1.0, 0.3, 2.01, 0.4, false));
  assert_true(v2_resolved(2.01, 0.3, 1.0, 0.4, false));
  assert_true(v2_resolved(1.0, NAN, 1.1, NAN, true));
  assert_false(v2_resolved(NAN, 0, 1.0, 0, true));
}

/* U = max(0.02, NB): 0.02 below it, the bound above it, 0.02 with no
 * control. The straightening threshold: bends 2, 4 (mean 3, sd sqrt(2),
 * cv sqrt(2)/3) give 3 sqrt(2) cv = 2; bends 3, 3 (cv 0) and one seed
 * give the floor 0.1. */
static void test_undulation_and_straighten(void **state) {
  (void)state;
  assert_near(v2_undulation_threshold(0.01), 0.02, 0);
  assert_near(v2_undulation_threshold(0.035), 0.035, 0);
  assert_near(v2_undulation_threshold(-INFINITY), 0.02, 0);
  const double b[] = {2, 4}, c[] = {3, 3};
  assert_near(v2_straighten_threshold(b, 2), 2.0, 1e-12);
  assert_near(v2_straighten_threshold(c, 2), 0.1, 0);
  assert_near(v2_straighten_threshold(b, 1), 0.1, 0);
}

/* Claim 3's rule (reproduced when all three hold, partly when two do):
 * 3 of 3, 2 of 3, 1 of 3; an unmeasured part: not measured. Claim 1's
 * (partly when one of two holds). Three quarters: 6 of 8 yes, 5 of 8 no,
 * 3 of 3 and 2 of 2 yes, 2 of 3 no. */
static void test_parts_and_votes(void **state) {
  (void)state;
  const bool all[] = {true, true, true}, two[] = {true, false, true},
             one[] = {false, false, true}, m[] = {true, true, true},
             m2[] = {true, false, true};
  assert_int_equal(v2_parts(all, m, 3, 2), DRUMCA_VERDICT_REPRODUCED);
  assert_int_equal(v2_parts(two, m, 3, 2), DRUMCA_VERDICT_PARTLY);
  assert_int_equal(v2_parts(one, m, 3, 2), DRUMCA_VERDICT_NOT_REPRODUCED);
  assert_int_equal(v2_parts(all, m2, 3, 2), DRUMCA_VERDICT_NOT_MEASURED);
  assert_int_equal(v2_parts(one + 1, m, 2, 1), DRUMCA_VERDICT_PARTLY);
  assert_true(v2_three_quarters(6, 8));
  assert_false(v2_three_quarters(5, 8));
  assert_true(v2_three_quarters(3, 3));
  assert_true(v2_three_quarters(2, 2));
  assert_false(v2_three_quarters(2, 3));
  assert_false(v2_three_quarters(0, 0));
}

/* Claim 7 (c) over fbb 0.7, 0.5, 0.6 (given out of order): axial 0.05,
 * 0.03, 0.04 with se 0.001 rise with fbb by 0.01 > 2 sqrt(2) 0.001 at each
 * step; wavelengths 10, 20, 15 fall by 5 each, se 1: 5 > 2 sqrt(2): both
 * resolved, reproduced. With se 3 for the wavelength (2 sqrt(18) = 8.5 >
 * 5) only the axial steps are resolved: the ends are in order, partly. A
 * point below U = 0.035 (0.03): nothing read, not reproduced. */
static void test_fbb_trend(void **state) {
  (void)state;
  const double fbb[] = {0.7, 0.5, 0.6}, ax[] = {0.05, 0.03, 0.04},
               ax_se[] = {0.001, 0.001, 0.001}, wl[] = {10, 20, 15},
               wl_se[] = {1, 1, 1}, wl_se3[] = {3, 3, 3};
  v2_trend g = v2_fbb_trend(fbb, ax, ax_se, wl, wl_se, 3, 0.02);
  assert_true(g.banded && g.slower_resolved && g.longer_resolved);
  assert_int_equal(g.verdict, DRUMCA_VERDICT_REPRODUCED);
  g = v2_fbb_trend(fbb, ax, ax_se, wl, wl_se3, 3, 0.02);
  assert_true(g.slower_resolved);
  assert_false(g.longer_resolved);
  assert_true(g.longer_ends);
  assert_int_equal(g.verdict, DRUMCA_VERDICT_PARTLY);
  g = v2_fbb_trend(fbb, ax, ax_se, wl, wl_se, 3, 0.035);
  assert_false(g.banded);
  assert_int_equal(g.verdict, DRUMCA_VERDICT_NOT_REPRODUCED);
  g = v2_fbb_trend(fbb, ax, ax_se, wl, wl_se, 1, 0.02);
  assert_int_equal(g.verdict, DRUMCA_VERDICT_NOT_MEASURED);
}

/* The window edge: the smallest fab above 0.44 that does not segregate
 * (0.44 itself not segregating does not count): 0.8 of {0.1, 0.44, 1.2,
 * 0.8, 0.6} with 0.8 and 1.2 flat; every point segregating: above 1.2. */
static void test_window_edge(void **state) {
  (void)state;
  const double fab[] = {0.1, 0.44, 1.2, 0.8, 0.6};
  const bool seg[] = {true, false, false, false, true};
  assert_near(v2_window_edge(fab, seg, 5), 0.8, 0);
  const bool all[] = {true, true, true, true, true};
  assert_true(isinf(v2_window_edge(fab, all, 5)));
}

/* V2.9's D: t_on 1000 (d_t 0), c 0.5 (d_c 0), e 1.0 (j 0): 0. t_on 3162
 * (log10 3.162 = 0.5), c 0.25 (0.5), e 0.8 (j 1: 0.5): 1.5. t_on 10^5
 * (d_t capped at 1), c 0 (1), e 0.6 (j 2: 1): 3. e above 1.2: j 1, 0.5;
 * e 1.2: 0. */
static void test_distance(void **state) {
  (void)state;
  double d[3];
  assert_near(v2_distance(1000, 1000, 0.5, 1.0, d), 0.0, 1e-12);
  assert_near(v2_distance(1000 * sqrt(10.0), 1000, 0.25, 0.8, d), 1.5, 1e-9);
  assert_near(d[0], 0.5, 1e-9);
  assert_near(d[1], 0.5, 1e-12);
  assert_near(d[2], 0.5, 0);
  assert_near(v2_distance(1e5, 1000, 0.0, 0.6, d), 3.0, 1e-12);
  v2_distance(1000, 1000, 0.7, INFINITY, d);
  assert_near(d[2], 0.5, 0);
  assert_near(d[1], 0.0, 0);
  v2_distance(1000, 1000, 0.7, 1.2, d);
  assert_near(d[2], 0.0, 0);
  assert_true(isnan(v2_distance(NAN, 1000, 0.5, 1.0, NULL)));
}

/* The ranking of P, T, W, TW (tie order P 0, T 2, W 1, TW 3): R first (TW
 * with R 3 wins), then Q (T over W, both R 1), then D rounded to 0.01 (P's
 * 0.504 and W's 0.496 both 0.50: the tie order puts P before W). */
static void test_rank(void **state) {
  (void)state;
  const int R[] = {1, 1, 1, 3}, Q[] = {4, 5, 4, 3}, tie[] = {0, 2, 1, 3};
  const double D[] = {0.504, 2.0, 0.496, 1.0};
  int order[4];
  v2_rank(R, Q, D, tie, 4, order);
  assert_int_equal(order[0], 3);
  assert_int_equal(order[1], 1);
  assert_int_equal(order[2], 0);
  assert_int_equal(order[3], 2);
  /* D decides: 0.50 before 0.51; a NaN D is last. */
  const int R2[] = {1, 1, 1, 1}, Q2[] = {2, 2, 2, 2};
  const double D2[] = {NAN, 0.51, 0.50, 0.9};
  v2_rank(R2, Q2, D2, tie, 4, order);
  assert_int_equal(order[0], 2);
  assert_int_equal(order[1], 1);
  assert_int_equal(order[2], 3);
  assert_int_equal(order[3], 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_seed_statistics),
      cmocka_unit_test(test_null_bound),
      cmocka_unit_test(test_floor_and_null),
      cmocka_unit_test(test_resolved_step),
      cmocka_unit_test(test_undulation_and_straighten),
      cmocka_unit_test(test_parts_and_votes),
      cmocka_unit_test(test_fbb_trend),
      cmocka_unit_test(test_window_edge),
      cmocka_unit_test(test_distance),
      cmocka_unit_test(test_rank),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
