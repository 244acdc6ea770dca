/* test_lattice.c: allocation, the mixed initial state, invariant checks. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <limits.h>
#include <string.h>

#include "drumca/lattice.h"
#include "testutil.h"

/* 10 x 20 columns of height 7 = 1400 particles; lambda = 0.3 gives exactly
 * round(420) = 420 A and 980 B (docs/model.md, "The initial state"). */
static void test_init_exact_counts(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(10, 20, 12, &lat, NULL), DRUMCA_OK);
  drumca_rng rng;
  drumca_rng_seed(&rng, 5, 0);
  drumca_lattice_init_mixed(lat, 7, 0.3, &rng);
  uint64_t c[3];
  drumca_lattice_count(lat, c);
  assert_int_equal(c[1], 420);
  assert_int_equal(c[2], 980);
  for (int i = 0; i < 200; i++)
    assert_int_equal(lat->h[i], 7);
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_OK);
  drumca_lattice_free(lat);
}

/* The shuffle leaves no trace of the layout: the A fraction in the first
 * and last 100 columns (700 particles each, lambda = 0.5) differ by far less
 * than the layout before shuffling (all A first: 1 vs 0). The standard error
 * of each fraction is sqrt(0.25 / 700) = 0.019. */
static void test_init_is_shuffled(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(10, 20, 12, &lat, NULL), DRUMCA_OK);
  drumca_rng rng;
  drumca_rng_seed(&rng, 11, 0);
  drumca_lattice_init_mixed(lat, 7, 0.5, &rng);
  int first = 0, last = 0;
  for (size_t c = 0; c < 100; c++)
    for (size_t z = 0; z < 7; z++) {
      first += lat->sigma[c * 12 + z] == DRUMCA_A;
      last += lat->sigma[(c + 100) * 12 + z] == DRUMCA_A;
    }
  assert_in_range(first, 350 - 70, 350 + 70);
  assert_in_range(last, 350 - 70, 350 + 70);
  drumca_lattice_free(lat);
}

static void test_init_edge_cases(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(2, 3, 4, &lat, NULL), DRUMCA_OK);
  drumca_rng rng;
  drumca_rng_seed(&rng, 1, 0);
  uint64_t c[3];
  drumca_lattice_init_mixed(lat, 0, 0.5, &rng);
  drumca_lattice_count(lat, c);
  assert_int_equal(c[1] + c[2], 0);
  drumca_lattice_init_mixed(lat, 4, 1.0, &rng);
  drumca_lattice_count(lat, c);
  assert_int_equal(c[1], 24);
  drumca_lattice_init_mixed(lat, 4, 0.0, &rng);
  drumca_lattice_count(lat, c);
  assert_int_equal(c[2], 24);
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_OK);
  drumca_lattice_free(lat);
}

static void test_check_detects_broken_states(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(2, 2, 4, &lat, NULL), DRUMCA_OK);
  set_col(lat, 1, 1, "AB");
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_OK);
  drumca_error err;
  lat->sigma[drumca_col(lat, 1, 1) * 4 + 3] = DRUMCA_A; /* a floating grain */
  assert_int_equal(drumca_lattice_check(lat, &err), DRUMCA_EFORMAT);
  assert_non_null(strstr(err.msg, "(1, 1)"));
  set_col(lat, 1, 1, "AB");
  lat->h[drumca_col(lat, 1, 1)] = 3; /* height above the particles */
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_EFORMAT);
  set_col(lat, 1, 1, "AB");
  lat->sigma[drumca_col(lat, 1, 1) * 4] = 7; /* not a species */
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_EFORMAT);
  drumca_lattice_free(lat);
}

static void test_sizes(void **state) {
  (void)state;
  assert_int_equal(drumca_lattice_bytes(10, 20, 40),
                   10 * 20 * 40 + 10 * 20 * 4);
  assert_int_equal(drumca_lattice_bytes(0, 20, 40), 0);
  /* 2^30 cubed overflows size_t: refused, not wrapped. */
  assert_int_equal(drumca_lattice_bytes(1 << 30, 1 << 30, 1 << 30), 0);
  drumca_error err;
  drumca_lattice *lat = (drumca_lattice *)&err; /* not left as it was */
  assert_int_equal(drumca_lattice_alloc(1 << 30, 1 << 30, 1 << 30, &lat, &err),
                   DRUMCA_EINVAL);
  assert_null(lat);
  assert_non_null(strstr(err.msg, "too large"));
}

/* The slices a rank of an MPI run draws (dist.c) are those of the whole
 * lattice's shuffle, wrapping at the seam, and the stream ends where the
 * whole's does. */
static void test_init_slices_match_whole(void **state) {
  (void)state;
  const int nx = 6, ny = 20, nz = 9, h0 = 5;
  drumca_error err;
  drumca_lattice *whole;
  assert_int_equal(drumca_lattice_alloc(nx, ny, nz, &whole, &err), DRUMCA_OK);
  drumca_rng r_whole;
  drumca_rng_seed(&r_whole, 77, 0);
  drumca_lattice_init_mixed(whole, h0, 0.37, &r_whole);
  const int firsts[] = {0, 7, -2, 18};
  const int widths[] = {20, 6, 9, 5};
  for (int k = 0; k < 4; k++) {
    drumca_lattice *part;
    assert_int_equal(drumca_lattice_alloc(nx, widths[k], nz, &part, &err),
                     DRUMCA_OK);
    drumca_rng r_part;
    drumca_rng_seed(&r_part, 77, 0);
    assert_int_equal(drumca_lattice_init_mixed_slices(part, ny, firsts[k], h0,
                                                      0.37, &r_part, &err),
                     DRUMCA_OK);
    assert_memory_equal(r_part.s, r_whole.s, sizeof r_part.s);
    for (int x = 0; x < nx; x++)
      for (int y = 0; y < widths[k]; y++) {
        const int gy = (firsts[k] + y + ny) % ny;
        assert_int_equal(part->h[drumca_col(part, x, y)],
                         whole->h[drumca_col(whole, x, gy)]);
        assert_memory_equal(drumca_column(part, x, y),
                            drumca_column(whole, x, gy), (size_t)nz);
      }
    drumca_lattice_free(part);
  }
  drumca_lattice_free(whole);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_init_exact_counts),
      cmocka_unit_test(test_init_is_shuffled),
      cmocka_unit_test(test_init_edge_cases),
      cmocka_unit_test(test_check_detects_broken_states),
      cmocka_unit_test(test_sizes),
      cmocka_unit_test(test_init_slices_match_whole),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
