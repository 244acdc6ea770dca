/*
 * test_analysis.c: the wavelength fit of C6 (growth_fit.h) and the seed
 * ensembles (ensemble.h) on known answers worked out in the comments:
 * exact logarithmic and power-law growth, the thinning to ten samples a
 * decade, the mean wavenumber of hand-made spectra and of a cosine, the
 * mean and standard error of a few values, and the ensemble verdict rule
 * at its boundaries.
 */
/* clang-format off: cmocka needs these first, in this order */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
/* clang-format on */

#include <math.h>

#include "analysis/ensemble.h"
#include "analysis/growth_fit.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------------------ the fit -- */

/* t = 250, 500, .., 10^5 (the full Fig. 5 run's samples), L = 5 + 3 ln t:
 * from t = 2500 the window spans 2500..10^5, a ratio of 40, so
 * floor(10 log10 40) + 1 = 17 times; the log fit is exact (a = 5, b = 3,
 * R^2 = 1) and the power law is not, so the log fits better. */
static void test_log_growth_fits_log(void **state) {
  (void)state;
  double t[400], L[400];
  for (int i = 0; i < 400; i++) {
    t[i] = 250.0 * (i + 1);
    L[i] = 5.0 + 3.0 * log(t[i]);
  }
  size_t idx[DRUMCA_FIT_MAX_POINTS];
  const size_t n =
      drumca_fit_select(t, L, 400, 2500, INFINITY, idx, DRUMCA_FIT_MAX_POINTS);
  assert_true(n >= DRUMCA_FIT_MIN_POINTS && n <= 17);
  assert_true(t[idx[0]] == 2500 && t[idx[n - 1]] == 1e5);
  double ft[DRUMCA_FIT_MAX_POINTS], fl[DRUMCA_FIT_MAX_POINTS];
  for (size_t i = 0; i < n; i++) {
    ft[i] = t[idx[i]];
    fl[i] = L[idx[i]];
    if (i > 0)
      assert_true(idx[i] > idx[i - 1]);
  }
  const drumca_growth_fit f = drumca_fit_growth(ft, fl, n);
  assert_int_equal(f.n, n);
  assert_true(fabs(f.log_b - 3.0) < 1e-9);
  assert_true(fabs(f.log_a - 5.0) < 1e-8);
  assert_true(fabs(f.log_r2 - 1.0) < 1e-12);
  assert_true(f.pow_r2 < 1.0);
  assert_string_equal(drumca_fit_better(&f), "log");
}

/* L = 2 t^0.3 on t = 10, 20, .., 10^4: the power law is exact (c = 2,
 * alpha = 0.3, R^2 = 1) and fits better. */
static void test_power_growth_fits_power(void **state) {
  (void)state;
  double t[1000], L[1000];
  for (int i = 0; i < 1000; i++) {
    t[i] = 10.0 * (i + 1);
    L[i] = 2.0 * pow(t[i], 0.3);
  }
  size_t idx[DRUMCA_FIT_MAX_POINTS];
  const size_t n =
      drumca_fit_select(t, L, 1000, 0, INFINITY, idx, DRUMCA_FIT_MAX_POINTS);
  double ft[DRUMCA_FIT_MAX_POINTS], fl[DRUMCA_FIT_MAX_POINTS];
  for (size_t i = 0; i < n; i++) {
    ft[i] = t[idx[i]];
    fl[i] = L[idx[i]];
  }
  const drumca_growth_fit f = drumca_fit_growth(ft, fl, n);
  assert_true(fabs(f.pow_alpha - 0.3) < 1e-12);
  assert_true(fabs(f.pow_c - 2.0) < 1e-10);
  assert_true(fabs(f.pow_r2 - 1.0) < 1e-12);
  assert_string_equal(drumca_fit_better(&f), "power");
}

/* t = 1, 2, .., 100 from t = 1: 10 log10 100 = 20, so 21 times 10^(j/10);
 * their nearest integers 1 1 2 2 3 3 4 5 6 8 10 13 16 20 25 32 40 50 63 79
 * 100 (2.512 is nearer 3 than 2), 18 distinct. */
static void test_thinning_to_ten_a_decade(void **state) {
  (void)state;
  double t[100], L[100];
  for (int i = 0; i < 100; i++) {
    t[i] = i + 1;
    L[i] = 1.0;
  }
  static const double want[18] = {1,  2,  3,  4,  5,  6,  8,  10, 13,
                                  16, 20, 25, 32, 40, 50, 63, 79, 100};
  size_t idx[DRUMCA_FIT_MAX_POINTS];
  const size_t n =
      drumca_fit_select(t, L, 100, 1, INFINITY, idx, DRUMCA_FIT_MAX_POINTS);
  assert_int_equal(n, 18);
  for (size_t i = 0; i < n; i++)
    assert_true(t[idx[i]] == want[i]);
  /* A NaN wavelength is skipped, t = 0 too (no ln t); fewer than 4 usable
   * samples are returned as they are, and no fit is made of them. */
  L[2] = NAN;
  assert_int_equal(
      drumca_fit_select(t, L, 100, 1, INFINITY, idx, DRUMCA_FIT_MAX_POINTS),
      17);
  const double t0[3] = {0, 10, 20}, L0[3] = {1, 2, 3};
  assert_int_equal(drumca_fit_select(t0, L0, 3, 0, INFINITY, idx, 8), 2);
  const drumca_growth_fit none = drumca_fit_growth(t0 + 1, L0 + 1, 2);
  assert_int_equal(none.n, 0);
  assert_true(isnan(none.log_b));
  assert_string_equal(drumca_fit_better(&none), "no fit");
}

/* Power 1 at m = 1 and m = 3 of ny = 6 (k = pi/3, pi): mean k = 2 pi / 3,
 * so L = 3. No power above m = 0: NaN. */
static void test_mean_wavenumber(void **state) {
  (void)state;
  const double p[4] = {7.0, 1.0, 0.0, 1.0};
  assert_true(fabs(drumca_mean_wavenumber(p, 4, 6) - 2 * PI / 3) < 1e-12);
  const double flat[4] = {3.0, 0.0, 0.0, 0.0};
  assert_true(isnan(drumca_mean_wavenumber(flat, 4, 6)));
}

/* rho(y) = 0.5 + 0.3 cos(2 pi 4 y / 64): all power at m = 4, L = 16; a
 * constant profile has no wavelength. */
static void test_wavelength_of_a_cosine(void **state) {
  (void)state;
  double rho[128];
  for (int y = 0; y < 64; y++) {
    rho[y] = 0.5 + 0.3 * cos(2 * PI * 4 * y / 64.0);
    rho[64 + y] = 0.5;
  }
  double L[2];
  drumca_error err = {{0}};
  assert_int_equal(drumca_wavelengths(rho, 2, 64, L, &err), DRUMCA_OK);
  assert_true(fabs(L[0] - 16.0) < 1e-9);
  assert_true(isnan(L[1]));
  assert_int_equal(drumca_wavelengths(rho, 1, 1, L, &err), DRUMCA_EINVAL);
}

/* ---------------------------------------------------------- ensembles -- */

/* 1, 2, 3 (and a NaN, left out): mean 2, s = 1, se = 1 / sqrt 3; one value
 * has no standard error; none has no mean. */
static void test_seed_stat(void **state) {
  (void)state;
  const double v[4] = {1.0, NAN, 2.0, 3.0};
  const drumca_seed_stat s = drumca_seed_stat_of(v, 4);
  assert_int_equal(s.n, 3);
  assert_true(fabs(s.mean - 2.0) < 1e-15);
  assert_true(fabs(s.se - 1.0 / sqrt(3.0)) < 1e-15);
  const drumca_seed_stat one = drumca_seed_stat_of(v, 1);
  assert_true(one.mean == 1.0 && isnan(one.se));
  assert_true(isnan(drumca_seed_stat_of(v + 1, 1).mean));
  assert_int_equal(drumca_count_at_least(v, 4, 2.0), 2);
  assert_int_equal(drumca_count_below(v, 4, 2.0), 1);
}

static drumca_ensemble_verdict vote(int r, int p, int no, int nm, int nma) {
  drumca_verdict v[64];
  size_t n = 0;
  for (int i = 0; i < r; i++)
    v[n++] = DRUMCA_VERDICT_REPRODUCED;
  for (int i = 0; i < p; i++)
    v[n++] = DRUMCA_VERDICT_PARTLY;
  for (int i = 0; i < no; i++)
    v[n++] = DRUMCA_VERDICT_NOT_REPRODUCED;
  for (int i = 0; i < nm; i++)
    v[n++] = DRUMCA_VERDICT_NOT_MEASURED;
  for (int i = 0; i < nma; i++)
    v[n++] = DRUMCA_VERDICT_NOT_MEASURABLE;
  return drumca_ensemble_verdict_of(v, n);
}

/* Of 8 seeds: 6 reproduced is three quarters (reproduced, 6 support it);
 * 5 is not (partly, 5 + 0 support); 1 partly is under a quarter (not
 * reproduced, by 7); 2 partly is a quarter (partly). A failed seed counts
 * among the 8: 5 reproduced and 3 not measured is partly. Of 3 seeds, 2
 * reproduced is under three quarters; 1 of 1 is all. No measured seed: not
 * measurable when one was, else not measured. */
static void test_ensemble_verdict_rule(void **state) {
  (void)state;
  drumca_ensemble_verdict e = vote(6, 1, 1, 0, 0);
  assert_int_equal(e.verdict, DRUMCA_VERDICT_REPRODUCED);
  assert_int_equal(e.support, 6);
  assert_int_equal(e.seeds, 8);
  e = vote(5, 0, 3, 0, 0);
  assert_int_equal(e.verdict, DRUMCA_VERDICT_PARTLY);
  assert_int_equal(e.support, 5);
  e = vote(0, 1, 7, 0, 0);
  assert_int_equal(e.verdict, DRUMCA_VERDICT_NOT_REPRODUCED);
  assert_int_equal(e.support, 7);
  assert_int_equal(vote(0, 2, 6, 0, 0).verdict, DRUMCA_VERDICT_PARTLY);
  assert_int_equal(vote(5, 0, 0, 3, 0).verdict, DRUMCA_VERDICT_PARTLY);
  assert_int_equal(vote(2, 0, 1, 0, 0).verdict, DRUMCA_VERDICT_PARTLY);
  assert_int_equal(vote(1, 0, 0, 0, 0).verdict, DRUMCA_VERDICT_REPRODUCED);
  e = vote(0, 0, 0, 1, 2);
  assert_int_equal(e.verdict, DRUMCA_VERDICT_NOT_MEASURABLE);
  assert_int_equal(e.support, 2);
  assert_int_equal(vote(0, 0, 0, 3, 0).verdict, DRUMCA_VERDICT_NOT_MEASURED);
  assert_int_equal(drumca_ensemble_support(&e, DRUMCA_VERDICT_NOT_MEASURED), 1);
  assert_string_equal(drumca_verdict_name(DRUMCA_VERDICT_NOT_MEASURABLE),
                      "not measurable");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_log_growth_fits_log),
      cmocka_unit_test(test_power_growth_fits_power),
      cmocka_unit_test(test_thinning_to_ten_a_decade),
      cmocka_unit_test(test_mean_wavenumber),
      cmocka_unit_test(test_wavelength_of_a_cosine),
      cmocka_unit_test(test_seed_stat),
      cmocka_unit_test(test_ensemble_verdict_rule),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
