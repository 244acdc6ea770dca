/*
 * test_observe.c: known-answer tests of the observables (observe.h) on
 * hand-built lattices. Every expected value is worked out by hand in the
 * comment beside it; none is read back from the code under test.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "drumca/lattice.h"
#include "drumca/observe.h"
#include "drumca/rng.h"
#include "drumca/status.h"
#include "observe/fft.h"
#include "testutil.h"

#define TWO_PI 6.28318530717958647692528676655900577
#define EPS 1e-12

/* cmocka 1.1 compares floats only; doubles need their own check. */
#define assert_near(got, want, eps)                                            \
  check_near((got), (want), (eps), #got, __FILE__, __LINE__)

static void check_near(double got, double want, double eps, const char *expr,
                       const char *file, int line) {
  if (!(fabs(got - want) <= eps)) { /* NaN fails too */
    print_error("%s = %.17g, want %.17g (+- %g)\n", expr, got, want, eps);
    _fail(file, line);
  }
}

static drumca_lattice *make(int nx, int ny, int nz) {
  drumca_error err = {{0}};
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(nx, ny, nz, &lat, &err), DRUMCA_OK);
  assert_non_null(lat);
  return lat;
}

/* Fills column (x, y) from the floor up with "A"/"B" letters, emptying the
 * cells above, so the column stays packed with h = strlen(stack). */
static void set_column(drumca_lattice *lat, int x, int y, const char *stack) {
  const size_t n = strlen(stack);
  assert_true(n <= (size_t)lat->nz);
  uint8_t *c = drumca_column(lat, x, y);
  for (size_t z = 0; z < (size_t)lat->nz; z++)
    c[z] = z < n ? (stack[z] == 'B' ? DRUMCA_B : DRUMCA_A) : DRUMCA_EMPTY;
  lat->h[drumca_col(lat, x, y)] = (int32_t)n;
}

static void set_all(drumca_lattice *lat, const char *stack) {
  for (int x = 0; x < lat->nx; x++)
    for (int y = 0; y < lat->ny; y++)
      set_column(lat, x, y, stack);
}

static void assert_packed(const drumca_lattice *lat) {
  drumca_error err = {{0}};
  assert_int_equal(drumca_lattice_check(lat, &err), DRUMCA_OK);
}

/* The small lattice of the first tests, nx = 2, ny = 3, nz = 5:
 *   (0,0) "AB"     1 B of 2, top B
 *   (0,1) ""       empty
 *   (0,2) "BBB"    3 B of 3, top B
 *   (1,0) "A"      0 B of 1, top A
 *   (1,1) ""       empty, so the whole slice y = 1 is empty
 *   (1,2) "ABBAB"  3 B of 5, top B                                        */
static drumca_lattice *small_lattice(void) {
  drumca_lattice *lat = make(2, 3, 5);
  set_column(lat, 0, 0, "AB");
  set_column(lat, 0, 1, "");
  set_column(lat, 0, 2, "BBB");
  set_column(lat, 1, 0, "A");
  set_column(lat, 1, 1, "");
  set_column(lat, 1, 2, "ABBAB");
  assert_packed(lat);
  return lat;
}

/* ------------------------------------------------------- pure observables */

static void test_b_fraction(void **state) {
  (void)state;
  drumca_lattice *lat = small_lattice();
  /* B: 1 + 0 + 3 + 0 + 0 + 3 = 7; particles: 2 + 0 + 3 + 1 + 0 + 5 = 11. */
  assert_near(drumca_b_fraction(lat), 7.0 / 11.0, EPS);
  drumca_lattice_free(lat);

  /* An empty lattice has no particles: 0 by definition. */
  lat = make(2, 3, 5);
  assert_near(drumca_b_fraction(lat), 0.0, 0.0);
  drumca_lattice_free(lat);
}

static void test_rho_y(void **state) {
  (void)state;
  drumca_lattice *lat = small_lattice();
  double rho[3] = {-1, -1, -1};
  drumca_rho_y(lat, rho);
  /* y = 0: (1 + 0) B / (2 + 1) particles = 1/3.
   * y = 1: no particle in the slice, so 0.
   * y = 2: (3 + 3) / (3 + 5) = 6/8 = 0.75. */
  assert_near(rho[0], 1.0 / 3.0, EPS);
  assert_near(rho[1], 0.0, 0.0);
  assert_near(rho[2], 0.75, EPS);
  drumca_lattice_free(lat);
}

static void test_rho_xy(void **state) {
  (void)state;
  drumca_lattice *lat = small_lattice();
  double rho[6];
  for (int i = 0; i < 6; i++)
    rho[i] = -1;
  drumca_rho_xy(lat, rho);
  /* Index x * ny + y: 1/2, empty, 3/3, 0/1, empty, 3/5. */
  const double want[6] = {0.5, 0.0, 1.0, 0.0, 0.0, 0.6};
  for (int i = 0; i < 6; i++)
    assert_near(rho[i], want[i], EPS);
  drumca_lattice_free(lat);
}

static void test_surface_b_fraction(void **state) {
  (void)state;
  drumca_lattice *lat = small_lattice();
  /* Four non-empty columns; tops B, B, A, B: 3/4 (the two empty columns do
   * not count). */
  assert_near(drumca_surface_b_fraction(lat), 0.75, EPS);
  drumca_lattice_free(lat);

  /* A B buried under an A does not count: one column, "BA", top A. */
  lat = make(2, 1, 3);
  set_column(lat, 0, 0, "BA");
  assert_near(drumca_surface_b_fraction(lat), 0.0, 0.0);
  /* No non-empty column at all: 0. */
  set_column(lat, 0, 0, "");
  assert_near(drumca_surface_b_fraction(lat), 0.0, 0.0);
  drumca_lattice_free(lat);
}

static void test_radial_core(void **state) {
  (void)state;
  /* nx = 10: middle columns are 3..6 (|x + 1/2 - 5| < 2.5). */
  drumca_lattice *lat = make(10, 2, 4);
  set_all(lat, "AA");
  for (int x = 3; x <= 6; x++)
    for (int y = 0; y < 2; y++)
      set_column(lat, x, y, "BB");
  assert_packed(lat);
  /* A pure B core in pure A: 1 - 0 = 1. */
  assert_near(drumca_radial_index(lat), 1.0, EPS);

  /* Middle columns "AB", outer "AA" except column 0 "AB":
   * middle 8 B / 16 = 1/2; outer 2 B / (6 * 2 * 2 = 24) = 1/12;
   * index 1/2 - 1/12 = 5/12. */
  set_all(lat, "AA");
  for (int y = 0; y < 2; y++) {
    set_column(lat, 0, y, "AB");
    for (int x = 3; x <= 6; x++)
      set_column(lat, x, y, "AB");
  }
  assert_packed(lat);
  assert_near(drumca_radial_index(lat), 5.0 / 12.0, EPS);

  /* Mixed: every column "AB", 1/2 - 1/2 = 0 exactly. */
  set_all(lat, "AB");
  assert_near(drumca_radial_index(lat), 0.0, 0.0);
  drumca_lattice_free(lat);
}

/* Index with B ("BB") in column c only, every other column "AA". */
static double radial_one_b_column(int nx, int c) {
  drumca_lattice *lat = make(nx, 2, 4);
  set_all(lat, "AA");
  for (int y = 0; y < 2; y++)
    set_column(lat, c, y, "BB");
  const double r = drumca_radial_index(lat);
  drumca_lattice_free(lat);
  return r;
}

static void test_radial_split_nx10(void **state) {
  (void)state;
  /* nx = 10, |x + 1/2 - 5| < 2.5: x = 2 gives 2.5 and x = 7 gives 2.5, both
   * outer; x = 3 and 6 give 1.5, middle. Middle has 4 columns * 2 y * 2
   * particles = 16, outer 6 * 2 * 2 = 24. A B column holds 4 B:
   * in the middle: 4/16 - 0 = 1/4; outer: 0 - 4/24 = -1/6. */
  assert_near(radial_one_b_column(10, 2), -1.0 / 6.0, EPS);
  assert_near(radial_one_b_column(10, 3), 0.25, EPS);
  assert_near(radial_one_b_column(10, 6), 0.25, EPS);
  assert_near(radial_one_b_column(10, 7), -1.0 / 6.0, EPS);
  assert_near(radial_one_b_column(10, 0), -1.0 / 6.0, EPS);
  assert_near(radial_one_b_column(10, 9), -1.0 / 6.0, EPS);
}

static void test_radial_split_nx4(void **state) {
  (void)state;
  /* nx = 4, |x + 1/2 - 2| < 1: x = 1, 2 (0.5) middle; x = 0, 3 (1.5) outer.
   * Each set has 2 * 2 * 2 = 8 particles; a B column holds 4 B:
   * middle 4/8 = 1/2, outer -4/8 = -1/2. */
  assert_near(radial_one_b_column(4, 0), -0.5, EPS);
  assert_near(radial_one_b_column(4, 1), 0.5, EPS);
  assert_near(radial_one_b_column(4, 2), 0.5, EPS);
  assert_near(radial_one_b_column(4, 3), -0.5, EPS);
}

static void test_radial_empty_set(void **state) {
  (void)state;
  /* nx = 2: |x + 1/2 - 1| = 1/2 = nx/4 for both columns, so the middle set
   * is empty and the index is 0 whatever the lattice holds. */
  assert_near(radial_one_b_column(2, 0), 0.0, 0.0);
  assert_near(radial_one_b_column(2, 1), 0.0, 0.0);

  /* nx = 4 with the middle columns 1, 2 empty: no middle particle, 0. */
  drumca_lattice *lat = make(4, 1, 3);
  set_column(lat, 0, 0, "BB");
  set_column(lat, 1, 0, "");
  set_column(lat, 2, 0, "");
  set_column(lat, 3, 0, "AA");
  assert_packed(lat);
  assert_near(drumca_radial_index(lat), 0.0, 0.0);
  drumca_lattice_free(lat);
}

static void test_axial_index(void **state) {
  (void)state;
  /* Pure slices, half of them B, phi = 1/2: mean 1/2, variance 1/4,
   * phi (1 - phi) = 1/4, index 1. */
  const double banded[8] = {1, 1, 0, 0, 1, 1, 0, 0};
  assert_near(drumca_axial_index(banded, 8, 0.5), 1.0, EPS);

  /* Constant rho = 0.3 = phi: variance 0. */
  const double flat[5] = {0.3, 0.3, 0.3, 0.3, 0.3};
  assert_near(drumca_axial_index(flat, 5, 0.3), 0.0, EPS);

  /* {3/4, 1/4}, phi = 1/2: mean 1/2, variance (1/16 + 1/16)/2 = 1/16,
   * divided by 1/4: 1/4. */
  const double half[2] = {0.75, 0.25};
  assert_near(drumca_axial_index(half, 2, 0.5), 0.25, EPS);

  /* phi = 0 or 1: no mixture to segregate, 0 (not a division by 0). */
  assert_near(drumca_axial_index(banded, 8, 0.0), 0.0, 0.0);
  assert_near(drumca_axial_index(banded, 8, 1.0), 0.0, 0.0);
}

static void test_count_bands(void **state) {
  (void)state;
  const double phi = 0.5, d = DRUMCA_BAND_DELTA;
  /* Square wave 1111 0000 1111 0000: B, A, B, A runs, 4 bands. */
  double sq[16];
  for (int y = 0; y < 16; y++)
    sq[y] = (y / 4) % 2 == 0 ? 1.0 : 0.0;
  assert_int_equal(drumca_count_bands(sq, 16, phi, d), 4);

  /* Noise of +-0.05 around phi, inside +-delta: no crossing, 0 bands. */
  const double noise[6] = {0.55, 0.45, 0.52, 0.48, 0.5, 0.55};
  assert_int_equal(drumca_count_bands(noise, 6, phi, d), 0);

  /* One crossing, A then B: 2 bands. */
  const double step[5] = {0.2, 0.2, 0.2, 0.8, 0.8};
  assert_int_equal(drumca_count_bands(step, 5, phi, d), 2);

  /* Hysteresis: wiggles 0.55 / 0.45 inside +-delta in the middle of the A
   * band do not end it; the B band starts only at 0.9. 2 bands. */
  const double wig[9] = {0.1, 0.1, 0.55, 0.45, 0.55, 0.45, 0.1, 0.9, 0.9};
  assert_int_equal(drumca_count_bands(wig, 9, phi, d), 2);

  /* The same inside a B band: 0.45 does not reach phi - delta = 0.4. */
  const double wig_b[5] = {0.9, 0.45, 0.9, 0.55, 0.1};
  assert_int_equal(drumca_count_bands(wig_b, 5, phi, d), 2);

  /* Slices before the first crossing join the first band: still 2. */
  const double lead[4] = {0.5, 0.5, 0.9, 0.1};
  assert_int_equal(drumca_count_bands(lead, 4, phi, d), 2);
}

static void test_mean_heights(void **state) {
  (void)state;
  drumca_lattice *lat = small_lattice();
  double high = -1, low = -1;
  drumca_mean_heights(lat, &high, &low);
  /* nx = 2: high side x = 0, heights 2, 0, 3: 5/3; low side x = 1, heights
   * 1, 0, 5: 6/3 = 2. */
  assert_near(high, 5.0 / 3.0, EPS);
  assert_near(low, 2.0, EPS);
  drumca_lattice_free(lat);

  /* nx = 4, ny = 1: high x = 0, 1 with heights 3, 1: 2; low x = 2, 3 with
   * heights 0, 1: 1/2. */
  lat = make(4, 1, 3);
  set_column(lat, 0, 0, "AAB");
  set_column(lat, 1, 0, "B");
  set_column(lat, 2, 0, "");
  set_column(lat, 3, 0, "A");
  drumca_mean_heights(lat, &high, &low);
  assert_near(high, 2.0, EPS);
  assert_near(low, 0.5, EPS);
  /* The tallest of heights 3, 1, 0, 1. */
  assert_int_equal(drumca_max_height(lat), 3);
  drumca_lattice_free(lat);
}

/* ------------------------------------------------------------- spectrum -- */

/* How near a power of the spectrum must come to a peak `peak`: 1e-10 under
 * FFTW's doubles; kissfft computes in float (src/observe/fft.h), whose
 * rounding carries through the transform as 100 FLT_EPSILON of the peak. */
static double power_eps(double peak) {
  return fmax(1e-10, 100.0 * drumca_fft_epsilon() * peak);
}

static void test_spectrum_cosine(void **state) {
  (void)state;
  enum { NY = 64 };
  drumca_error err = {{0}};
  drumca_spectrum *spec;
  assert_int_equal(drumca_spectrum_alloc(NY, &spec, &err), DRUMCA_OK);
  assert_non_null(spec);
  /* rho(y) = 0.5 + A cos(2 pi 5 y / 64), A = 0.3: 5 cycles over the axis. */
  const double amp = 0.3;
  double rho[NY];
  for (int y = 0; y < NY; y++)
    rho[y] = 0.5 + amp * cos(TWO_PI * 5.0 * (double)y / (double)NY);
  const double k = drumca_spectrum_compute(spec, rho);
  /* m* = 5, k* = 2 pi 5 / 64 radians per cell. */
  assert_near(k, TWO_PI * 5.0 / 64.0, EPS);
  size_t n = 0;
  const double *p = drumca_spectrum_power(spec, &n);
  assert_int_equal(n, NY / 2 + 1);
  /* The DFT of A cos(2 pi m y / ny) at m is A ny / 2 = 0.3 * 32 = 9.6, so
   * P(5) = 9.6^2 / 64 = 92.16 / 64 = 1.44. Every other m, 0 included (the
   * mean is removed), holds no power. */
  assert_near(p[5], (amp * NY / 2) * (amp * NY / 2) / NY, power_eps(1.44));
  assert_near(p[5], 1.44, power_eps(1.44));
  /* Nothing but rounding: below 1e-20 in doubles. */
  const double off = drumca_fft_epsilon() < 1e-10 ? 1e-20 : power_eps(1.44);
  for (size_t m = 0; m < n; m++)
    if (m != 5)
      assert_true(p[m] < off);
  drumca_spectrum_free(spec);
}

static void test_spectrum_nyquist(void **state) {
  (void)state;
  drumca_error err = {{0}};
  drumca_spectrum *spec;
  assert_int_equal(drumca_spectrum_alloc(2, &spec, &err), DRUMCA_OK);
  assert_non_null(spec);
  /* {0, 1}: mean 1/2, deviations {-1/2, 1/2}; X(1) = -1/2 - 1/2 = -1, so
   * P(1) = 1/2; m* = 1 = ny/2, k* = 2 pi / 2 = pi. */
  const double rho[2] = {0.0, 1.0};
  assert_near(drumca_spectrum_compute(spec, rho), TWO_PI / 2.0, EPS);
  size_t n = 0;
  const double *p = drumca_spectrum_power(spec, &n);
  assert_int_equal(n, 2);
  assert_near(p[0], 0.0, EPS);
  assert_near(p[1], 0.5, EPS);
  drumca_spectrum_free(spec);
}

static void test_spectrum_constant(void **state) {
  (void)state;
  enum { NY = 48 };
  drumca_error err = {{0}};
  drumca_spectrum *spec;
  assert_int_equal(drumca_spectrum_alloc(NY, &spec, &err), DRUMCA_OK);
  assert_non_null(spec);
  /* 0.1 is not a binary fraction, so its mean over 48 slices may be off by
   * an ulp; a constant still has no spectrum: k* = 0, power 0 everywhere. */
  double rho[NY];
  for (int y = 0; y < NY; y++)
    rho[y] = 0.1;
  assert_near(drumca_spectrum_compute(spec, rho), 0.0, 0.0);
  size_t n = 0;
  const double *p = drumca_spectrum_power(spec, &n);
  for (size_t m = 0; m < n; m++)
    assert_near(p[m], 0.0, 0.0);
  drumca_spectrum_free(spec);
}

static void test_spectrum_ny1(void **state) {
  (void)state;
  drumca_error err = {{0}};
  drumca_spectrum *spec;
  assert_int_equal(drumca_spectrum_alloc(1, &spec, &err), DRUMCA_OK);
  assert_non_null(spec);
  /* One slice: no m >= 1, so k* = 0, and the power has ny/2 + 1 = 1 entry. */
  const double rho[1] = {0.7};
  assert_near(drumca_spectrum_compute(spec, rho), 0.0, 0.0);
  size_t n = 0;
  const double *p = drumca_spectrum_power(spec, &n);
  assert_int_equal(n, 1);
  assert_near(p[0], 0.0, 0.0);
  drumca_spectrum_free(spec);
}

static void test_spectrum_bad_ny(void **state) {
  (void)state;
  drumca_error err = {{0}};
  drumca_spectrum *spec = (drumca_spectrum *)&err; /* not left as it was */
  assert_int_equal(drumca_spectrum_alloc(0, &spec, &err), DRUMCA_EINVAL);
  assert_null(spec);
  assert_true(strlen(err.msg) > 0);
  assert_int_equal(drumca_spectrum_alloc(-3, &spec, NULL), DRUMCA_EINVAL);
}

/* --------------------------------------------------------------- sample -- */

static void test_profile(void **state) {
  (void)state;
  drumca_error err = {{0}};
  drumca_observer *obs = observer_or_null(2, 3, &err);
  assert_non_null(obs);
  long n = -1;
  const double *prof = drumca_observer_profile(obs, &n);
  /* Nothing added yet: NaN per x and 0 samples. */
  assert_int_equal(n, 0);
  assert_true(isnan(prof[0]) && isnan(prof[1]));

  drumca_lattice *lat = make(2, 3, 5);
  /* Sample 1: x = 0 heights 1, 2, 3 (mean 2); x = 1 heights 0, 0, 3 (1). */
  set_column(lat, 0, 0, "A");
  set_column(lat, 0, 1, "AB");
  set_column(lat, 0, 2, "BBA");
  set_column(lat, 1, 0, "");
  set_column(lat, 1, 1, "");
  set_column(lat, 1, 2, "AAA");
  assert_packed(lat);
  drumca_observer_add_profile(obs, lat);
  prof = drumca_observer_profile(obs, &n);
  assert_int_equal(n, 1);
  assert_near(prof[0], 2.0, EPS);
  assert_near(prof[1], 1.0, EPS);

  /* Sample 2: x = 0 heights 4, 4, 4 (mean 4); x = 1 heights 1, 1, 1 (1).
   * Mean over the two samples: x = 0 (2 + 4)/2 = 3, x = 1 (1 + 1)/2 = 1. */
  for (int y = 0; y < 3; y++) {
    set_column(lat, 0, y, "ABAB");
    set_column(lat, 1, y, "B");
  }
  assert_packed(lat);
  drumca_observer_add_profile(obs, lat);
  prof = drumca_observer_profile(obs, &n);
  assert_int_equal(n, 2);
  assert_near(prof[0], 3.0, EPS);
  assert_near(prof[1], 1.0, EPS);
  /* NULL for the count is allowed. */
  assert_ptr_equal(drumca_observer_profile(obs, NULL), prof);

  drumca_lattice_free(lat);
  drumca_observer_free(obs);
}

/* Checks that drumca_observe agrees with the pure functions on lat, leaves
 * t and accepted alone, and keeps rho(y) as float32. */
static drumca_sample observe_consistently(const drumca_lattice *lat) {
  drumca_error err = {{0}};
  drumca_observer *obs = observer_or_null(lat->nx, lat->ny, &err);
  assert_non_null(obs);
  drumca_spectrum *spec;
  assert_int_equal(drumca_spectrum_alloc(lat->ny, &spec, &err), DRUMCA_OK);
  assert_non_null(spec);
  double rho[64];
  assert_true(lat->ny <= 64);

  drumca_sample s;
  memset(&s, 0, sizeof s);
  s.t = 12345;
  s.accepted = 678;
  drumca_observe(obs, lat, &s);

  drumca_rho_y(lat, rho);
  const double phi = drumca_b_fraction(lat);
  double high, low;
  drumca_mean_heights(lat, &high, &low);
  assert_int_equal(s.t, 12345);
  assert_int_equal(s.accepted, 678);
  assert_near(s.surface_b_fraction, drumca_surface_b_fraction(lat), 0.0);
  assert_near(s.radial_index, drumca_radial_index(lat), 0.0);
  assert_near(s.axial_index, drumca_axial_index(rho, lat->ny, phi), 0.0);
  assert_near(s.k_star, drumca_spectrum_compute(spec, rho), 0.0);
  assert_int_equal(s.n_bands,
                   drumca_count_bands(rho, lat->ny, phi, DRUMCA_BAND_DELTA));
  assert_near(s.mean_h_high, high, 0.0);
  assert_near(s.mean_h_low, low, 0.0);
  assert_int_equal(s.h_max, drumca_max_height(lat));
  const float *rf = drumca_observer_rho_y(obs);
  for (int y = 0; y < lat->ny; y++)
    assert_true(rf[y] == (float)rho[y]);

  drumca_spectrum_free(spec);
  drumca_observer_free(obs);
  return s;
}

static void test_observe_banded(void **state) {
  (void)state;
  /* nx = 4, ny = 16, every column 3 high; slices in y / 4 even are "BBB",
   * the rest "AAA": four pure bands of 4 slices. */
  drumca_lattice *lat = make(4, 16, 6);
  for (int x = 0; x < 4; x++)
    for (int y = 0; y < 16; y++)
      set_column(lat, x, y, (y / 4) % 2 == 0 ? "BBB" : "AAA");
  assert_packed(lat);
  const drumca_sample s = observe_consistently(lat);
  /* Half the columns topped by B: 1/2. Every x alike: radial 0. Pure
   * slices, phi = 1/2: axial 1. Four runs: 4 bands. A square wave of period
   * 8 over 16 has its fundamental at m = 2: k* = 2 pi 2 / 16 = pi / 4.
   * All heights 3. */
  assert_near(s.surface_b_fraction, 0.5, EPS);
  assert_near(s.radial_index, 0.0, EPS);
  assert_near(s.axial_index, 1.0, EPS);
  assert_int_equal(s.n_bands, 4);
  assert_near(s.k_star, TWO_PI * 2.0 / 16.0, EPS);
  assert_near(s.mean_h_high, 3.0, EPS);
  assert_near(s.mean_h_low, 3.0, EPS);
  assert_int_equal(s.h_max, 3);
  drumca_lattice_free(lat);
}

static void test_observe_mixed(void **state) {
  (void)state;
  /* A shuffled lattice: no hand values, but every field must equal its
   * pure function. Columns are then cut to uneven heights (still packed) so
   * that the heights and an empty column enter too. */
  drumca_lattice *lat = make(10, 40, 12);
  drumca_rng rng;
  drumca_rng_seed(&rng, 42, 0);
  drumca_lattice_init_mixed(lat, 6, 0.5, &rng);
  for (int x = 0; x < 10; x++) {
    for (int y = 0; y < 40; y++) {
      /* 0 .. 6, never above h0 = 6, so cells z < hc stay full. */
      const int32_t hc = (int32_t)((x * 5 + y * 3) % 7);
      uint8_t *c = drumca_column(lat, x, y);
      for (int32_t z = hc; z < lat->nz; z++)
        c[z] = DRUMCA_EMPTY;
      lat->h[drumca_col(lat, x, y)] = hc;
    }
  }
  assert_packed(lat);
  (void)observe_consistently(lat);
  drumca_lattice_free(lat);
}

static void test_observe_empty(void **state) {
  (void)state;
  /* An empty lattice: every fraction and index 0, no band, k* 0, heights 0. */
  drumca_lattice *lat = make(4, 8, 3);
  const drumca_sample s = observe_consistently(lat);
  assert_near(s.surface_b_fraction, 0.0, 0.0);
  assert_near(s.radial_index, 0.0, 0.0);
  assert_near(s.axial_index, 0.0, 0.0);
  assert_near(s.k_star, 0.0, 0.0);
  assert_int_equal(s.n_bands, 0);
  assert_near(s.mean_h_high, 0.0, 0.0);
  assert_near(s.mean_h_low, 0.0, 0.0);
  assert_int_equal(s.h_max, 0);
  drumca_lattice_free(lat);
}

static void test_observe_shape_mismatch(void **state) {
  (void)state;
  /* A lattice the observer was not made for poisons the sample rather than
   * overrunning its buffers. */
  drumca_error err = {{0}};
  drumca_observer *obs = observer_or_null(4, 8, &err);
  assert_non_null(obs);
  drumca_lattice *lat = make(4, 16, 3);
  drumca_sample s;
  memset(&s, 0, sizeof s);
  drumca_observe(obs, lat, &s);
  assert_true(isnan(s.k_star) && isnan(s.radial_index));
  assert_int_equal(s.n_bands, -1);
  drumca_observer_add_profile(obs, lat);
  long n = 0;
  const double *prof = drumca_observer_profile(obs, &n);
  assert_int_equal(n, 1);
  assert_true(isnan(prof[0]));
  drumca_lattice_free(lat);
  drumca_observer_free(obs);
}

static void test_observer_bad_shape(void **state) {
  (void)state;
  drumca_error err = {{0}};
  assert_null(observer_or_null(0, 8, &err));
  assert_true(strlen(err.msg) > 0);
  assert_null(observer_or_null(4, 0, NULL));
  drumca_observer_free(NULL);
  drumca_spectrum_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_b_fraction),
      cmocka_unit_test(test_rho_y),
      cmocka_unit_test(test_rho_xy),
      cmocka_unit_test(test_surface_b_fraction),
      cmocka_unit_test(test_radial_core),
      cmocka_unit_test(test_radial_split_nx10),
      cmocka_unit_test(test_radial_split_nx4),
      cmocka_unit_test(test_radial_empty_set),
      cmocka_unit_test(test_axial_index),
      cmocka_unit_test(test_count_bands),
      cmocka_unit_test(test_mean_heights),
      cmocka_unit_test(test_spectrum_cosine),
      cmocka_unit_test(test_spectrum_nyquist),
      cmocka_unit_test(test_spectrum_constant),
      cmocka_unit_test(test_spectrum_ny1),
      cmocka_unit_test(test_spectrum_bad_ny),
      cmocka_unit_test(test_profile),
      cmocka_unit_test(test_observe_banded),
      cmocka_unit_test(test_observe_mixed),
      cmocka_unit_test(test_observe_empty),
      cmocka_unit_test(test_observe_shape_mismatch),
      cmocka_unit_test(test_observer_bad_shape),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
