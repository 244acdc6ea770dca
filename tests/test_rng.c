/* test_rng.c: known answers and properties of drumca's random streams. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "drumca/rng.h"

/* splitmix64 from state 1234567: the test vector of the reference
 * splitmix64.c (prng.di.unimi.it), also reproduced by an independent Python
 * transcription. */
static void test_splitmix64_known_answer(void **state) {
  (void)state;
  uint64_t s = 1234567;
  assert_int_equal(drumca_splitmix64(&s), 6457827717110365317ULL);
  assert_int_equal(drumca_splitmix64(&s), 3203168211198807973ULL);
  assert_int_equal(drumca_splitmix64(&s), 9817491932198370423ULL);
}

/* xoshiro256** from the state {1, 2, 3, 4}: the first output is
 * rotl(2 * 5, 7) * 9 = 1280 * 9 = 11520 by hand; the next three come from
 * the reference xoshiro256starstar.c (and the Python transcription). */
static void test_xoshiro_known_answer(void **state) {
  (void)state;
  drumca_rng rng = {{1, 2, 3, 4}};
  assert_int_equal(drumca_rng_next(&rng), 11520ULL);
  assert_int_equal(drumca_rng_next(&rng), 0ULL);
  assert_int_equal(drumca_rng_next(&rng), 1509978240ULL);
  assert_int_equal(drumca_rng_next(&rng), 1215971899390074240ULL);
}

static void test_seed_is_splitmix_of_seed(void **state) {
  (void)state;
  drumca_rng rng;
  drumca_rng_seed(&rng, 1234567, 0);
  assert_int_equal(rng.s[0], 6457827717110365317ULL);
  assert_int_equal(rng.s[1], 3203168211198807973ULL);
  assert_int_equal(rng.s[2], 9817491932198370423ULL);
}

static void test_streams_are_jumps(void **state) {
  (void)state;
  drumca_rng a, b, c;
  drumca_rng_seed(&a, 42, 0);
  drumca_rng_seed(&b, 42, 2);
  drumca_rng_jump(&a);
  drumca_rng_jump(&a);
  for (int i = 0; i < 4; i++)
    assert_int_equal(a.s[i], b.s[i]);
  drumca_rng_seed(&c, 42, 1);
  assert_int_not_equal(drumca_rng_next(&c), drumca_rng_next(&b));
}

static void test_below_range_and_uniformity(void **state) {
  (void)state;
  drumca_rng rng;
  drumca_rng_seed(&rng, 7, 0);
  enum { N = 6, DRAWS = 600000 };
  long counts[N] = {0};
  for (int i = 0; i < DRAWS; i++) {
    const uint64_t v = drumca_rng_below(&rng, N);
    assert_true(v < N);
    counts[v]++;
  }
  /* Chi-square with 5 degrees of freedom; P(chi2 > 20.5) = 0.001. */
  double chi2 = 0;
  for (int k = 0; k < N; k++) {
    const double d = (double)counts[k] - DRAWS / (double)N;
    chi2 += d * d / (DRAWS / (double)N);
  }
  assert_true(chi2 < 20.5);
  assert_int_equal(drumca_rng_below(&rng, 1), 0);
}

/* n = 2^63 + 1 rejects almost half of all draws (2^64 mod n = 2^63 - 1),
 * exercising the rejection loop: values stay below n and the two halves of
 * the range stay balanced. */
static void test_below_rejection_path(void **state) {
  (void)state;
  drumca_rng rng;
  drumca_rng_seed(&rng, 9, 0);
  const uint64_t n = (UINT64_C(1) << 63) + 1;
  int upper = 0;
  for (int i = 0; i < 20000; i++) {
    const uint64_t v = drumca_rng_below(&rng, n);
    assert_true(v < n);
    upper += v >= n / 2;
  }
  assert_in_range(upper, 9500, 10500);
}

static void test_uniform_in_unit_interval(void **state) {
  (void)state;
  drumca_rng rng;
  drumca_rng_seed(&rng, 3, 0);
  double sum = 0;
  for (int i = 0; i < 100000; i++) {
    const double u = drumca_rng_uniform(&rng);
    assert_true(u >= 0.0 && u < 1.0);
    sum += u;
  }
  /* mean 0.5, standard error 1/sqrt(12 * 1e5) = 0.0009 */
  assert_true(sum / 100000 > 0.495 && sum / 100000 < 0.505);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_splitmix64_known_answer),
      cmocka_unit_test(test_xoshiro_known_answer),
      cmocka_unit_test(test_seed_is_splitmix_of_seed),
      cmocka_unit_test(test_streams_are_jumps),
      cmocka_unit_test(test_below_range_and_uniformity),
      cmocka_unit_test(test_below_rejection_path),
      cmocka_unit_test(test_uniform_in_unit_interval),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
