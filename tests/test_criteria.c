/*
 * test_criteria.c: the criteria of the paper's claims (criteria.h,
 * docs/criteria.md) on hand-made states whose expected values are worked
 * out by hand in the comments: banded and mixed axial profiles, a sandwich
 * lattice and mixed ones, the front face, an S-shaped and a straight
 * profile, correlated and uncorrelated fluxes, falling and flat k* series
 * and a run too short for C6, the regime sweeps (with and without error
 * bars), and the loader on a directory that is not a run.
 */
/* clang-format off: cmocka needs these first, in this order */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
/* clang-format on */

#include <math.h>
#include <string.h>

#include "analysis/criteria.h"

/* ------------------------------------------------------------------ C2 -- */

/* Four pure bands of 25 slices each, A B A B, phi = 0.5: every slice is
 * clean (fraction 1); the variance of values 0/1 with mean 0.5 is 0.25, so
 * the axial index is 0.25 / (0.5 * 0.5) = 1 (docs/observables.md); the
 * hysteresis count sees 4 runs. */
static void test_banded_profile_is_complete(void **state) {
  (void)state;
  double rho[100];
  for (int y = 0; y < 100; y++)
    rho[y] = (y / 25) % 2 == 1 ? 1.0 : 0.0;
  const drumca_banding b = drumca_crit_banding(rho, 100, 0.5, 1000);
  assert_int_equal(b.t, 1000);
  assert_true(fabs(b.clean_fraction - 1.0) < 1e-12);
  assert_true(fabs(b.axial_index - 1.0) < 1e-12);
  assert_int_equal(b.n_bands, 4);
  assert_true(b.complete);
  assert_true(b.undulations);
}

/* rho(y) = 0.5 +- 0.05 alternating: no slice below 0.2 or above 0.8 (clean
 * 0); the variance is 0.05^2 = 0.0025, index 0.0025 / 0.25 = 0.01 < 0.02;
 * no slice leaves 0.5 +- 0.1, so 0 bands. */
static void test_mixed_profile_is_not_banded(void **state) {
  (void)state;
  double rho[100];
  for (int y = 0; y < 100; y++)
    rho[y] = 0.5 + (y % 2 ? 0.05 : -0.05);
  const drumca_banding b = drumca_crit_banding(rho, 100, 0.5, 10);
  assert_true(b.clean_fraction == 0.0);
  assert_true(fabs(b.axial_index - 0.01) < 1e-12);
  assert_int_equal(b.n_bands, 0);
  assert_false(b.complete);
  assert_false(b.undulations);
}

/* The limits are strict: 0.2 and 0.8 themselves are not clean; 0.19 and
 * 0.81 are. 2 of 4 slices: 0.5. */
static void test_clean_fraction_limits(void **state) {
  (void)state;
  const double rho[4] = {0.2, 0.8, 0.19, 0.81};
  assert_true(fabs(drumca_crit_clean_fraction(rho, 4) - 0.5) < 1e-12);
  assert_true(drumca_crit_clean_fraction(rho, 0) == 0.0);
}

/* ------------------------------------------------------------------ C1 -- */

enum { NX = 10, NY = 4, NZ = 8 };

/* sigma[x][y][z], C order. Fills column (x, y) with h cells of species s
 * (s = 3: alternating A, B from the floor). */
static void fill_column(uint8_t *sigma, int x, int y, int h, int s) {
  uint8_t *c = sigma + ((size_t)x * NY + (size_t)y) * NZ;
  memset(c, 0, NZ);
  for (int z = 0; z < h; z++)
    c[z] = (uint8_t)(s == 3 ? 1 + z % 2 : s);
}

/* Outer slabs (x = 0, 1, 2 and 7, 8, 9 for nx = 10, docs/observables.md)
 * all A, middle slabs 3..6 all B, every column 4 high: phi(x) = 0 outside,
 * 1 inside; the margin is 1 - 0 = 1 >= 0.2 on both sides. */
static void test_sandwich_detected(void **state) {
  (void)state;
  uint8_t sigma[NX * NY * NZ];
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++)
      fill_column(sigma, x, y, 4, x >= 3 && x <= 6 ? 2 : 1);
  double phi[NX];
  long count[NX];
  drumca_crit_slab_phi(sigma, NX, NY, NZ, phi, count);
  assert_int_equal(count[0], NY * 4);
  assert_true(phi[0] == 0.0 && phi[3] == 1.0 && phi[9] == 0.0);
  const drumca_sandwich s = drumca_crit_sandwich(phi, count, NX, NY);
  assert_int_equal(s.x_mid, 3); /* the first of the equal maxima */
  assert_true(s.phi_high == 0.0 && s.phi_low == 0.0);
  assert_true(fabs(s.margin - 1.0) < 1e-12);
  assert_true(s.holds);
}

/* Every column alternates A, B (4 high: 2 of each): phi = 0.5 in every slab,
 * margin 0 < 0.2. */
static void test_mixed_lattice_is_no_sandwich(void **state) {
  (void)state;
  uint8_t sigma[NX * NY * NZ];
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++)
      fill_column(sigma, x, y, 4, 3);
  double phi[NX];
  long count[NX];
  drumca_crit_slab_phi(sigma, NX, NY, NZ, phi, count);
  const drumca_sandwich s = drumca_crit_sandwich(phi, count, NX, NY);
  assert_true(fabs(s.margin) < 1e-12);
  assert_false(s.holds);
}

/* The B core with an empty low side (x >= 7 empty; x = 6 holds 2 grains, less
 * than ny = 4, so it is not occupied): no occupied outer slab on the low
 * side, so the low mean and the margin are NaN and the sandwich fails. */
static void test_sandwich_needs_both_sides(void **state) {
  (void)state;
  uint8_t sigma[NX * NY * NZ];
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++)
      fill_column(sigma, x, y,
                  x >= 7   ? 0
                  : x == 6 ? (y < 2)
                           : 4,
                  x >= 3 ? 2 : 1);
  double phi[NX];
  long count[NX];
  drumca_crit_slab_phi(sigma, NX, NY, NZ, phi, count);
  assert_int_equal(count[6], 2);
  const drumca_sandwich s = drumca_crit_sandwich(phi, count, NX, NY);
  assert_true(s.phi_high == 0.0);
  assert_true(isnan(s.phi_low));
  assert_true(isnan(s.margin));
  assert_false(s.holds);
}

/* ------------------------------------------------------------------ C3 -- */

/* Face x = 0: y = 0 all B (fraction 1 > 0.5), y = 1 alternating (0.5, not
 * above 0.5), y = 2 all A, y = 3 empty (not banded): 1 of 4 = 0.25. A face
 * outside 0..nx-1 counts nothing. */
static void test_front_band_fraction(void **state) {
  (void)state;
  uint8_t sigma[NX * NY * NZ];
  memset(sigma, 0, sizeof sigma);
  fill_column(sigma, 0, 0, 6, 2);
  fill_column(sigma, 0, 1, 6, 3);
  fill_column(sigma, 0, 2, 6, 1);
  fill_column(sigma, 0, 3, 0, 1);
  fill_column(sigma, 1, 3, 6, 2); /* x = 1 is not the face x = 0 */
  assert_true(fabs(drumca_crit_face_band_fraction(sigma, NX, NY, NZ, 0) -
                   0.25) < 1e-12);
  /* The other face, x = NX - 1: only y = 2 all B, 1 of 4. */
  fill_column(sigma, NX - 1, 2, 6, 2);
  fill_column(sigma, NX - 1, 0, 6, 1);
  assert_true(fabs(drumca_crit_face_band_fraction(sigma, NX, NY, NZ, NX - 1) -
                   0.25) < 1e-12);
  assert_true(drumca_crit_face_band_fraction(sigma, NX, NY, NZ, NX) == 0.0);
  /* The two-run verdict: 0.25 >= 0.1, 0.01 < 0.05, 0.03 >= 0.02: all three
   * hold; with undulations missing (0.01) two do. */
  assert_int_equal(drumca_crit_front_verdict(0.25, 0.01, 0.03),
                   DRUMCA_VERDICT_REPRODUCED);
  assert_int_equal(drumca_crit_front_verdict(0.25, 0.01, 0.01),
                   DRUMCA_VERDICT_PARTLY);
  assert_int_equal(drumca_crit_front_verdict(0.05, 0.3, 0.01),
                   DRUMCA_VERDICT_NOT_REPRODUCED);
  assert_int_equal(drumca_crit_front_verdict(NAN, 0.3, 0.01),
                   DRUMCA_VERDICT_NOT_MEASURED);
}

/* ------------------------------------------------------------------ C4 -- */

/* h = 20 20 20 20 15 10 5 2 2 2: tau = (20 - 2) / (4 * 9) = 0.5, so the
 * flat runs x = 0..3 (upper, width 4) and 7..9 (lower, width 3) are the
 * plateaus. The steps are 0 0 0 5 5 5 3 0 0: the steepest is i = 3
 * (interior), the end steps are flat, so bend = +inf: S-shaped. The
 * centroid is (3.5 * 5 + 4.5 * 5 + 5.5 * 5 + 6.5 * 3) / 18 = 87 / 18, 1/3
 * of a cell past the middle 4.5: the upper plateau is wider. The chord
 * from 20 to 2 is 20 - 2x; the largest gap is at x = 3: 20 - 14 = 6,
 * straightness 6 / 18 = 1/3. */
static void test_s_profile_upper_wider(void **state) {
  (void)state;
  const double h[10] = {20, 20, 20, 20, 15, 10, 5, 2, 2, 2};
  const drumca_profile_shape s = drumca_crit_profile_shape(h, 10);
  assert_int_equal(s.n_plateaus, 2);
  assert_int_equal(s.upper.x0, 0);
  assert_int_equal(s.upper.x1, 3);
  assert_int_equal(s.upper_width, 4);
  assert_int_equal(s.lower.x0, 7);
  assert_int_equal(s.lower_width, 3);
  assert_int_equal(s.steepest, 3);
  assert_true(isinf(s.bend));
  assert_true(fabs(s.slope_offset - (87.0 / 18.0 - 4.5)) < 1e-12);
  assert_true(s.s_shape);
  assert_true(s.upper_wider);
  assert_true(fabs(s.straightness - 1.0 / 3.0) < 1e-12);

  /* A straight line h = 20 - 2x, the null of the S: every step is 2, so
   * bend = 1, the steepest is the first (an end), the centroid the middle
   * (offset 0): neither S-shaped nor upper wider; straightness 0. So "the
   * slower run straightens" holds against the S above. */
  double line[10];
  for (int x = 0; x < 10; x++)
    line[x] = 20 - 2 * x;
  const drumca_profile_shape l = drumca_crit_profile_shape(line, 10);
  assert_int_equal(l.n_plateaus, 0);
  assert_true(fabs(l.bend - 1.0) < 1e-12);
  assert_int_equal(l.steepest, 0);
  assert_true(fabs(l.slope_offset) < 1e-12);
  assert_false(l.s_shape);
  assert_false(l.upper_wider);
  assert_true(fabs(l.straightness) < 1e-12);
  assert_int_equal(drumca_crit_shape_verdict(&s, &l),
                   DRUMCA_VERDICT_REPRODUCED);
  assert_int_equal(drumca_crit_shape_verdict(&l, &s),
                   DRUMCA_VERDICT_NOT_REPRODUCED);
}

/* The mirror image (20 20 20 15 10 5 2 2 2 2, the lower plateau wider):
 * still S-shaped (steps 0 0 5 5 5 3 0 0 0, steepest i = 2), but the
 * centroid 69 / 18 lies 2/3 of a cell before the middle: not upper wider. */
static void test_lower_wider_is_no_s(void **state) {
  (void)state;
  const double h[10] = {20, 20, 20, 15, 10, 5, 2, 2, 2, 2};
  const drumca_profile_shape s = drumca_crit_profile_shape(h, 10);
  assert_int_equal(s.upper_width, 3);
  assert_int_equal(s.lower_width, 4);
  assert_true(s.s_shape);
  assert_true(fabs(s.slope_offset - (69.0 / 18.0 - 4.5)) < 1e-12);
  assert_false(s.upper_wider);
}

/* The default run's profile as the review measured it (steps
 * 1.6 1.9 3.2 4.5 7.0 4.0 3.1 2.0 1.2 from h(0) = 30): a clear sigmoid,
 * bend 7.0 / ((1.6 + 1.2) / 2) = 5, steepest i = 4; centroid
 * 126.25 / 28.5 = 4.4298, 0.07 of a cell before the middle: S-shaped but
 * the upper plateau not wider. Against a slower run whose bend is smaller
 * the verdict is "partly" (two of three). */
static void test_review_profile(void **state) {
  (void)state;
  const double steps[9] = {1.6, 1.9, 3.2, 4.5, 7.0, 4.0, 3.1, 2.0, 1.2};
  double h[10] = {30};
  for (int i = 0; i < 9; i++)
    h[i + 1] = h[i] - steps[i];
  const drumca_profile_shape s = drumca_crit_profile_shape(h, 10);
  assert_int_equal(s.steepest, 4);
  assert_true(fabs(s.bend - 5.0) < 1e-9);
  assert_true(fabs(s.slope_offset - (126.25 / 28.5 - 4.5)) < 1e-9);
  assert_true(s.s_shape);
  assert_false(s.upper_wider);
  double flatter[10] = {30};
  for (int i = 0; i < 9; i++)
    flatter[i + 1] = flatter[i] - (0.5 * steps[i] + 0.5 * 3.17);
  const drumca_profile_shape f = drumca_crit_profile_shape(flatter, 10);
  assert_true(f.bend < s.bend);
  assert_int_equal(drumca_crit_shape_verdict(&s, &f), DRUMCA_VERDICT_PARTLY);
  /* Too short or rising: not measurable. */
  const drumca_profile_shape t = drumca_crit_profile_shape(h, 2);
  assert_true(isnan(t.bend));
  const double up[4] = {1, 2, 3, 4};
  assert_true(isnan(drumca_crit_profile_shape(up, 4).bend));
  assert_int_equal(drumca_crit_shape_verdict(&s, &t),
                   DRUMCA_VERDICT_NOT_MEASURED);
}

/* ------------------------------------------------------------------ C5 -- */

/* Pearson of a line with itself is 1, with its negative -1, with a constant
 * NaN (zero variance), and over fewer than 3 points NaN. */
static void test_pearson(void **state) {
  (void)state;
  const double a[4] = {1, 2, 3, 4}, b[4] = {-1, -2, -3, -4},
               c[4] = {5, 5, 5, 5};
  assert_true(fabs(drumca_crit_pearson(a, a, NULL, 4) - 1.0) < 1e-12);
  assert_true(fabs(drumca_crit_pearson(a, b, NULL, 4) + 1.0) < 1e-12);
  assert_true(isnan(drumca_crit_pearson(a, c, NULL, 4)));
  const unsigned char use[4] = {1, 1, 0, 0};
  assert_true(isnan(drumca_crit_pearson(a, b, use, 4)));
}

/* nx = 2, ny = 8. -dh/dy = d(y) = 1..8 in both rows; flux_B axial = 0.1 d
 * (corr 1); flux_A axial = +-1 in the pattern + - - + + - - +, whose
 * products with d - 4.5 (-3.5 .. 3.5) sum to 0 and whose mean is 0: corr 0.
 * dh/dx = -2 on the high row x = 0, -1 on the low row x = 1: asymmetry
 * 2 / 1 = 2. */
static void test_fig4_b_follows_a_does_not(void **state) {
  (void)state;
  enum { FX = 2, FY = 8, C = FX * FY };
  double grad[2 * C], fa[2 * C], fb[2 * C], h[C];
  static const double pattern[FY] = {1, -1, -1, 1, 1, -1, -1, 1};
  for (int x = 0; x < FX; x++)
    for (int y = 0; y < FY; y++) {
      const int i = x * FY + y;
      const double d = y + 1;
      grad[i] = x == 0 ? -2.0 : -1.0;
      grad[C + i] = -d;
      fb[i] = fa[i] = 0.5;
      fb[C + i] = 0.1 * d;
      fa[C + i] = pattern[y];
      h[i] = 5.0;
    }
  const drumca_fig4 f = drumca_crit_fig4(grad, fa, fb, h, FX, FY);
  assert_true(fabs(f.grad_high - 2.0) < 1e-12);
  assert_true(fabs(f.grad_low - 1.0) < 1e-12);
  assert_true(fabs(f.asymmetry - 2.0) < 1e-12);
  assert_true(f.asymmetric);
  assert_true(fabs(f.corr_b - 1.0) < 1e-12);
  assert_true(fabs(f.corr_a) < 1e-12);
  assert_int_equal(f.n_columns, C);
  assert_true(f.b_follows);

  /* Both fluxes following the gradient: corr_B - corr_A = 0 < 0.2. */
  memcpy(fa, fb, sizeof fa);
  const drumca_fig4 g = drumca_crit_fig4(grad, fa, fb, h, FX, FY);
  assert_false(g.b_follows);
}

/* ------------------------------------------------------------------ C6 -- */

/* t = 0, 100, .., 2000; k* = 1 up to t = 1000, 0.5 after. The 5 samples
 * nearest t1 = 500 are 300..700 (all 1); the last 5 are 1600..2000 (all
 * 0.5): fall 1 - 0.5 = 0.5 >= 0.2; wavelengths 2 pi and 4 pi. */
static void test_falling_kstar_coarsens(void **state) {
  (void)state;
  double t[21], k[21];
  for (int i = 0; i < 21; i++) {
    t[i] = 100.0 * i;
    k[i] = t[i] <= 1000 ? 1.0 : 0.5;
  }
  const drumca_coarsening c = drumca_crit_coarsening(t, k, 21, 500);
  assert_int_equal(c.t_early_lo, 300);
  assert_int_equal(c.t_early_hi, 700);
  assert_int_equal(c.t_late_lo, 1600);
  assert_int_equal(c.t_late_hi, 2000);
  assert_true(fabs(c.fall - 0.5) < 1e-12);
  assert_true(fabs(c.wl_early - 2 * 3.14159265358979323846) < 1e-9);
  assert_true(fabs(c.wl_late - 4 * 3.14159265358979323846) < 1e-9);
  assert_true(c.coarsens);
  assert_true(c.measurable);

  /* t1 = 2500 past the end: the 5 samples nearest it are the last 5, the
   * late window itself, and the claim is not measurable on this run. */
  const drumca_coarsening late = drumca_crit_coarsening(t, k, 21, 2500);
  assert_int_equal(late.t_early_lo, 1600);
  assert_false(late.measurable);

  /* Flat k*: no fall, no coarsening. */
  for (int i = 0; i < 21; i++)
    k[i] = 0.7;
  const drumca_coarsening f = drumca_crit_coarsening(t, k, 21, 500);
  assert_true(fabs(f.fall) < 1e-12);
  assert_false(f.coarsens);
}

/* t = 0, 10, .., 100 and t1 = 25: nearest is 20 (tie with 30, the earlier);
 * then 30 (5 away) beats 10 (15); 10 and 40 tie at 15: the earlier, 10; then
 * 40 (15) beats 0 (25); the fifth: 0 and 50 tie at 25, the earlier, 0.
 * Window 0..40. */
static void test_nearest_window_ties(void **state) {
  (void)state;
  double t[11], k[11];
  for (int i = 0; i < 11; i++) {
    t[i] = 10.0 * i;
    k[i] = 1.0;
  }
  const drumca_coarsening c = drumca_crit_coarsening(t, k, 11, 25);
  assert_int_equal(c.t_early_lo, 0);
  assert_int_equal(c.t_early_hi, 40);
}

/* ------------------------------------------------------------------ C7 -- */

/* fab sweep: 1.2 > fbb = 1 unsegregated (radial 0.01 < 0.05, axial 0.01 <
 * 0.02); 0.44 and 0.6 in (0.2, 0.8), clean 0.7 and 0.6 >= 0.5; 0.1 is in
 * neither set. fbb sweep 0.7, 0.5, 0.6 (unordered) with axial 0.3, 0.1, 0.2
 * and wavelength 20, 40, 30: axial rises and wavelength falls with fbb, and
 * the 1.0 point is outside 0.5..0.7. Everything reproduced. */
static void test_regimes(void **state) {
  (void)state;
  const drumca_regime_point fab[4] = {{1.2, 1.0, 0.01, 0.01, 0.0, 5.0},
                                      {0.44, 1.0, 0.3, 0.4, 0.7, 50.0},
                                      {0.6, 1.0, 0.2, 0.3, 0.6, 50.0},
                                      {0.1, 1.0, 0.5, 0.001, 0.0, 5.0}};
  const drumca_regime_point fbb[4] = {{0.44, 0.7, 0.3, 0.3, 0.5, 20.0},
                                      {0.44, 0.5, 0.1, 0.1, 0.1, 40.0},
                                      {0.44, 0.6, 0.2, 0.2, 0.3, 30.0},
                                      {0.44, 1.0, 0.3, 0.01, 0.0, 90.0}};
  const drumca_regimes g = drumca_crit_regimes(fab, 4, fbb, 4);
  assert_int_equal(g.n_none, 1);
  assert_int_equal(g.n_none_ok, 1);
  assert_int_equal(g.n_complete, 2);
  assert_int_equal(g.n_complete_ok, 2);
  assert_int_equal(g.n_fbb, 3);
  assert_true(g.slower_monotone && g.longer_monotone);
  assert_int_equal(g.overall, DRUMCA_VERDICT_REPRODUCED);

  /* The fab = 1.2 run segregated (axial 0.05): that part fails, and the
   * whole is partly. */
  drumca_regime_point bad[4];
  memcpy(bad, fab, sizeof bad);
  bad[0].axial_end = 0.05;
  const drumca_regimes h = drumca_crit_regimes(bad, 4, fbb, 4);
  assert_int_equal(h.none, DRUMCA_VERDICT_NOT_REPRODUCED);
  assert_int_equal(h.overall, DRUMCA_VERDICT_PARTLY);
  assert_true(g.fbb_banded);

  /* The review: axial 0.00634, 0.00637, 0.00638 at fbb = 0.5, 0.6,
   * 0.7, all at a random mixture's floor 1 / (nx h0) (below the 0.02 of
   * undulations): "slower as fbb falls" would pass on noise, so no trend
   * is read and that part is not reproduced. */
  drumca_regime_point floor_pts[3] = {{0.44, 0.5, 0.1, 0.00634, 0.0, 9.0},
                                      {0.44, 0.6, 0.1, 0.00637, 0.0, 8.0},
                                      {0.44, 0.7, 0.1, 0.00638, 0.0, 7.0}};
  const drumca_regimes f = drumca_crit_regimes(fab, 4, floor_pts, 3);
  assert_false(f.fbb_banded);
  assert_false(f.slower_monotone || f.slower_ends || f.longer_monotone ||
               f.longer_ends);
  assert_int_equal(f.fbb_trend, DRUMCA_VERDICT_NOT_REPRODUCED);
  assert_int_equal(f.overall, DRUMCA_VERDICT_PARTLY);
  /* One point at the floor is enough to stop the comparison. */
  floor_pts[1].axial_end = 0.01;
  floor_pts[0].axial_end = floor_pts[2].axial_end = 0.2;
  assert_false(drumca_crit_regimes(fab, 4, floor_pts, 3).fbb_banded);

  /* Seed means with error bars: the steps of axial_end are 0.1 (0.1, 0.2,
   * 0.3) and of the wavelength 10. With standard errors 0.08 and 5 the
   * combined errors are 0.113 and 7.07: the axial steps are within them, so
   * the trend is only partly; with 0.05 (0.071) it is resolved. */
  drumca_regime_point se[4] = {{0, 0, 0, 0.08, 0, 5.0},
                               {0, 0, 0, 0.08, 0, 5.0},
                               {0, 0, 0, 0.08, 0, 5.0},
                               {0, 0, 0, 0.08, 0, 5.0}};
  const drumca_regimes u = drumca_crit_regimes_se(fab, 4, fbb, se, 4);
  assert_true(u.slower_monotone && !u.slower_resolved && u.longer_resolved);
  assert_int_equal(u.fbb_trend, DRUMCA_VERDICT_PARTLY);
  for (int i = 0; i < 4; i++)
    se[i].axial_end = 0.05;
  const drumca_regimes r = drumca_crit_regimes_se(fab, 4, fbb, se, 4);
  assert_true(r.slower_resolved && r.longer_resolved);
  assert_int_equal(r.fbb_trend, DRUMCA_VERDICT_REPRODUCED);
  /* Without error bars every strict step is resolved (a single run). */
  assert_true(g.slower_resolved && g.longer_resolved);
}

/* ------------------------------------------------------------- loading -- */

static void test_load_rejects_non_run(void **state) {
  (void)state;
  drumca_criteria c;
  drumca_error err = {{0}};
  assert_int_equal(drumca_criteria_load("/nonexistent/drumca", NULL, &c, &err),
                   DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "not a drumca run directory"));
  assert_string_equal(drumca_verdict_name(DRUMCA_VERDICT_PARTLY), "partly");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_banded_profile_is_complete),
      cmocka_unit_test(test_mixed_profile_is_not_banded),
      cmocka_unit_test(test_clean_fraction_limits),
      cmocka_unit_test(test_sandwich_detected),
      cmocka_unit_test(test_mixed_lattice_is_no_sandwich),
      cmocka_unit_test(test_sandwich_needs_both_sides),
      cmocka_unit_test(test_front_band_fraction),
      cmocka_unit_test(test_s_profile_upper_wider),
      cmocka_unit_test(test_lower_wider_is_no_s),
      cmocka_unit_test(test_review_profile),
      cmocka_unit_test(test_pearson),
      cmocka_unit_test(test_fig4_b_follows_a_does_not),
      cmocka_unit_test(test_falling_kstar_coarsens),
      cmocka_unit_test(test_nearest_window_ties),
      cmocka_unit_test(test_regimes),
      cmocka_unit_test(test_load_rejects_non_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
