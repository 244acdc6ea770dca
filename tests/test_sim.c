/*
 * test_sim.c: the reference engine as a whole: invariants after many random
 * steps on random parameters, determinism, the step's attempt count, and
 * the physics the paper reports at small sizes (a radial B core that forms
 * within a few hundred steps, and does not with fAB > fBB).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "drumca/observe.h"
#include "drumca/rotation.h"
#include "drumca/sim.h"

static drumca_params small_params(void) {
  drumca_params p = drumca_params_default();
  p.nx = 6;
  p.ny = 8;
  p.nz = 16;
  p.h0 = 5;
  p.r = 3;
  return p;
}

/* Random sizes, frictions, fills and every option; after each step the
 * columns stay packed, sigma and h agree, and each species is conserved. An
 * overflow is a legal end (reported, state intact), so it ends that run. */
static void test_invariants_on_random_parameters(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 2024, 0);
  for (int run = 0; run < 40; run++) {
    drumca_params p = drumca_params_default();
    p.nx = 2 * (1 + (int)drumca_rng_below(&pick, 5));
    p.ny = 1 + (int)drumca_rng_below(&pick, 9);
    p.nz = 4 + (int)drumca_rng_below(&pick, 20);
    p.h0 = (int)drumca_rng_below(&pick, (uint64_t)p.nz / 2 + 1);
    p.faa = 2.0 * drumca_rng_uniform(&pick);
    p.fab = 2.0 * drumca_rng_uniform(&pick);
    p.fbb = 2.0 * drumca_rng_uniform(&pick);
    p.lambda = drumca_rng_uniform(&pick);
    p.r = 1 + (long)drumca_rng_below(&pick, 4);
    p.seed = drumca_rng_next(&pick);
    p.end_wall = (drumca_wall)drumca_rng_below(&pick, 4);
    p.x_wall = (drumca_wall)drumca_rng_below(&pick, 3);
    p.floor = (drumca_wall)drumca_rng_below(&pick, 3);
    p.slide_unit = (drumca_slide_unit)drumca_rng_below(&pick, 2);
    p.friction_side = (drumca_friction_side)drumca_rng_below(&pick, 2);
    p.self_term = drumca_rng_below(&pick, 2) == 1;
    drumca_error err;
    drumca_sim *sim = drumca_sim_alloc(&p, &err);
    assert_non_null(sim);
    uint64_t start[3], now[3];
    drumca_lattice_count(sim->lat, start);
    for (int t = 0; t < 60; t++) {
      const drumca_status st = drumca_sim_step(sim, &err);
      assert_int_equal(drumca_lattice_check(sim->lat, &err), DRUMCA_OK);
      drumca_lattice_count(sim->lat, now);
      assert_int_equal(now[1], start[1]);
      assert_int_equal(now[2], start[2]);
      if (st == DRUMCA_EOVERFLOW)
        break;
      assert_int_equal(st, DRUMCA_OK);
      assert_int_equal(sim->t, t + 1);
    }
    drumca_sim_free(sim);
  }
}

static void test_attempts_per_step(void **state) {
  (void)state;
  drumca_params p = small_params();
  drumca_sim *sim = drumca_sim_alloc(&p, NULL);
  assert_int_equal(drumca_sim_attempts_per_step(sim), 3 * 6 * 8);
  assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
  assert_int_equal(sim->attempts, 3 * 6 * 8);
  drumca_sim_free(sim);
  p.slide_unit = DRUMCA_SLIDE_UNIT_ATTEMPT;
  sim = drumca_sim_alloc(&p, NULL);
  assert_int_equal(drumca_sim_attempts_per_step(sim), 3);
  drumca_sim_free(sim);
}

static void run_steps(drumca_sim *sim, int n) {
  for (int i = 0; i < n; i++)
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
}

static void test_determinism(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.seed = 77;
  drumca_sim *a = drumca_sim_alloc(&p, NULL);
  drumca_sim *b = drumca_sim_alloc(&p, NULL);
  p.seed = 78;
  drumca_sim *c = drumca_sim_alloc(&p, NULL);
  run_steps(a, 50);
  run_steps(b, 50);
  run_steps(c, 50);
  const size_t cells = 6 * 8 * 16;
  assert_memory_equal(a->lat->sigma, b->lat->sigma, cells);
  assert_memory_equal(a->lat->h, b->lat->h, 6 * 8 * sizeof(int32_t));
  assert_int_equal(a->accepted, b->accepted);
  assert_memory_equal(a->rng.s, b->rng.s, sizeof a->rng.s);
  assert_true(memcmp(a->lat->sigma, c->lat->sigma, cells) != 0);
  drumca_sim_free(a);
  drumca_sim_free(b);
  drumca_sim_free(c);
}

static void test_invalid_parameters_refused(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.nx = 7;
  drumca_error err;
  assert_null(drumca_sim_alloc(&p, &err));
  assert_non_null(strstr(err.msg, "odd"));
}

/* Overflow from a full start: h0 = nz leaves no room for the first
 * rotation, and the step reports it without advancing t. */
static void test_overflow_reported(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.h0 = p.nz;
  drumca_sim *sim = drumca_sim_alloc(&p, NULL);
  drumca_error err;
  assert_int_equal(drumca_sim_step(sim, &err), DRUMCA_EOVERFLOW);
  assert_int_equal(sim->t, 0);
  assert_non_null(strstr(err.msg, "overflow"));
  drumca_sim_free(sim);
}

/* Mean radial index over the last `window` of `steps` steps. */
static double mean_radial_index(drumca_params p, int steps, int window) {
  drumca_sim *sim = drumca_sim_alloc(&p, NULL);
  assert_non_null(sim);
  double sum = 0;
  for (int t = 1; t <= steps; t++) {
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
    if (t > steps - window)
      sum += drumca_radial_index(sim->lat);
  }
  drumca_sim_free(sim);
  return sum / window;
}

/* The paper's Fig. 1a claim at small size: 10 x 20 x 40, the paper's
 * frictions, the mean radial index over steps 251..300 (a mixed state gives
 * 0 within 0.03). Measured with seeds 1..5: the literal reading (fill 0.3)
 * gives 0.24..0.25, a B core in the middle columns, and with fAB = 1.2 > fBB
 * none: -0.01..0.04, as the paper says. The default reading (downhill
 * stencil, fill 0.4) gives a stronger core, 0.7..0.8, and, unlike the
 * paper, one with fAB = 1.2 too: 0.40..0.44 with seeds 1..3
 * (docs/interpretation.md).
 * The thresholds leave wide margins. */
static void test_radial_core_forms(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  assert_int_equal(drumca_params_preset(&p, "literal", NULL), DRUMCA_OK);
  p.ny = 20;
  p.seed = 3;
  assert_true(mean_radial_index(p, 300, 50) > 0.15);
  p.fab = 1.2;
  const double none = mean_radial_index(p, 300, 50);
  assert_true(none < 0.08 && none > -0.08);

  drumca_params d = drumca_params_default();
  d.ny = 20;
  d.seed = 3;
  assert_true(mean_radial_index(d, 300, 50) > 0.5);
  d.fab = 1.2;
  assert_true(mean_radial_index(d, 300, 50) > 0.2);
}

/* Sum of the x and y coordinates of every particle of species s. */
static void coordinate_sums(const drumca_lattice *lat, uint8_t s, int64_t *sx,
                            int64_t *sy) {
  *sx = *sy = 0;
  for (int x = 0; x < lat->nx; x++)
    for (int y = 0; y < lat->ny; y++)
      for (int z = 0; z < lat->h[drumca_col(lat, x, y)]; z++)
        if (drumca_cell(lat, x, y, z) == s) {
          *sx += x;
          *sy += y;
        }
}

/* Each accepted slide moves one particle by exactly (dx, dy), and slides
 * are the only moves inside drumca_sim_slides (walls, no wrap), so the flux
 * sums of a species equal the change of the sum of its coordinates. */
static void test_flux_sums_are_displacements(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.faa = p.fab = p.fbb = 0.05;
  p.h0 = 9;
  drumca_sim *sim = drumca_sim_alloc(&p, NULL);
  assert_int_equal(drumca_sim_enable_flux(sim, NULL), DRUMCA_OK);
  int64_t ax0, ay0, bx0, by0, ax1, ay1, bx1, by1;
  /* Three rotations pile up the high side, so that slides happen. */
  for (int i = 0; i < 3; i++)
    assert_int_equal(drumca_rotate(sim->lat, NULL), DRUMCA_OK);
  coordinate_sums(sim->lat, DRUMCA_A, &ax0, &ay0);
  coordinate_sums(sim->lat, DRUMCA_B, &bx0, &by0);
  const uint64_t accepted0 = sim->accepted;
  drumca_sim_slides(sim, 2000);
  coordinate_sums(sim->lat, DRUMCA_A, &ax1, &ay1);
  coordinate_sums(sim->lat, DRUMCA_B, &bx1, &by1);
  const size_t cols = 6 * 8;
  int64_t sum[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < 4; k++)
    for (size_t c = 0; c < cols; c++)
      sum[k] += sim->flux[k * cols + c];
  assert_true(sim->accepted - accepted0 > 50);
  assert_int_equal(sum[0], ax1 - ax0);
  assert_int_equal(sum[1], ay1 - ay0);
  assert_int_equal(sum[2], bx1 - bx0);
  assert_int_equal(sum[3], by1 - by0);
  /* dx is never negative. */
  for (size_t c = 0; c < cols; c++)
    assert_true(sim->flux[c] >= 0 && sim->flux[2 * cols + c] >= 0);
  assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
  assert_int_equal(sim->flux_steps, 1);
  drumca_sim_free(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_invariants_on_random_parameters),
      cmocka_unit_test(test_attempts_per_step),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_invalid_parameters_refused),
      cmocka_unit_test(test_overflow_reported),
      cmocka_unit_test(test_radial_core_forms),
      cmocka_unit_test(test_flux_sums_are_displacements),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
