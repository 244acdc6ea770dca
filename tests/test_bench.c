/*
 * test_bench.c: bench/straightforward.c, the yardstick of `drumca bench`'s
 * whole-run rows, makes the reference engine's trajectory: over random
 * parameter sets (every option but the relax step, tiny and odd sizes, a
 * friction grid that hits dh == F) lattice, heights, random state and
 * counters agree after every step, and so does an overflow. A yardstick
 * that did less work than the rules ask would be caught here. The same
 * for bench/compact.c, the compact yardstick.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/sim.h"
#include "engine/sim_internal.h"
#include "random_params.h"
#include "compact.h"
#include "straightforward.h"
#include "testutil.h"

static void assert_same(const drumca_sim *ref, const sf_sim *s) {
  const drumca_lattice *lat = ref->lat;
  const size_t cols = (size_t)lat->nx * (size_t)lat->ny;
  assert_memory_equal(lat->sigma, sf_sigma(s), cols * (size_t)lat->nz);
  assert_memory_equal(lat->h, sf_heights(s), cols * sizeof *lat->h);
  assert_int_equal(ref->attempts, sf_attempts(s));
  assert_int_equal(ref->accepted, sf_accepted(s));
}

static void test_random_parameters_follow_the_reference(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 7, 0);
  int overflowed = 0;
  for (int run = 0; run < 400; run++) {
    const drumca_params p = random_params(&pick);
    drumca_sim *ref = sim_or_null(&p, NULL);
    assert_non_null(ref);
    sf_sim *s = sf_alloc(ref);
    assert_non_null(s);
    for (int t = 0; t < 30; t++) {
      const bool rotated = drumca_sim_step(ref, NULL) == DRUMCA_OK;
      assert_int_equal(rotated, sf_step(s));
      assert_same(ref, s);
      if (!rotated) {
        overflowed++;
        break;
      }
    }
    sf_free(s);
    drumca_sim_free(ref);
  }
  /* The random sizes must reach the overflow branch too. */
  assert_true(overflowed > 0);
}

/* The drum the whole-run rows time, in both readings, over its first 12
 * steps (the slope first flows at about the 5th). */
static void test_bench_drum_follows_the_reference(void **state) {
  (void)state;
  for (int literal = 0; literal <= 1; literal++) {
    drumca_params p = drumca_params_default();
    if (literal)
      assert_int_equal(drumca_params_preset(&p, "literal", NULL), DRUMCA_OK);
    p.ny = 256;
    p.h0 = 14;
    drumca_sim *ref = sim_or_null(&p, NULL);
    assert_non_null(ref);
    sf_sim *s = sf_alloc(ref);
    assert_non_null(s);
    for (int t = 0; t < 12; t++) {
      assert_int_equal(drumca_sim_step(ref, NULL), DRUMCA_OK);
      assert_true(sf_step(s));
      assert_same(ref, s);
    }
    assert_true(sf_accepted(s) > 0);
    sf_free(s);
    drumca_sim_free(ref);
  }
}

/* The compact yardstick, as the straightforward one above. */
static void test_compact_follows_the_reference(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 8, 0);
  int overflowed = 0;
  for (int run = 0; run < 400; run++) {
    const drumca_params p = random_params(&pick);
    drumca_sim *ref = sim_or_null(&p, NULL);
    assert_non_null(ref);
    cp_sim *s = cp_alloc(ref);
    assert_non_null(s);
    const size_t cols = (size_t)p.nx * (size_t)p.ny;
    uint8_t *sigma = malloc(cols * (size_t)p.nz);
    int32_t *h = malloc(cols * sizeof *h);
    assert_non_null(sigma);
    assert_non_null(h);
    for (int t = 0; t < 30; t++) {
      const bool rotated = drumca_sim_step(ref, NULL) == DRUMCA_OK;
      assert_int_equal(rotated, cp_step(s));
      cp_lattice(s, sigma, h);
      assert_memory_equal(ref->lat->sigma, sigma, cols * (size_t)p.nz);
      assert_memory_equal(ref->lat->h, h, cols * sizeof *h);
      assert_int_equal(ref->attempts, cp_attempts(s));
      assert_int_equal(ref->accepted, cp_accepted(s));
      if (!rotated) {
        overflowed++;
        break;
      }
    }
    free(sigma);
    free(h);
    cp_free(s);
    drumca_sim_free(ref);
  }
  assert_true(overflowed > 0);
}

static void test_relax_is_refused(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  drumca_sim *ref = sim_or_null(&p, NULL);
  assert_non_null(ref);
  assert_null(sf_alloc(ref));
  assert_null(cp_alloc(ref));
  drumca_sim_free(ref);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_random_parameters_follow_the_reference),
      cmocka_unit_test(test_bench_drum_follows_the_reference),
      cmocka_unit_test(test_compact_follows_the_reference),
      cmocka_unit_test(test_relax_is_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
