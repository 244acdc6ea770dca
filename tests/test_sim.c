/*
 * test_sim.c: the reference engine as a whole: invariants after many random
 * steps on random parameters, determinism, the step's attempt count, and
 * the physics the paper reports at small sizes (a radial B core that forms
 * within a few hundred steps, and does not with fAB > fBB), and the relax
 * step (slide-unit = relax) by known answers on lattices built by hand;
 * drumca_sim_new's default engine (fast).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "engine/sim_internal.h"
#include "drumca/observe.h"
#include "drumca/rotation.h"
#include "drumca/sim.h"
#include "testutil.h"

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
    drumca_sim *sim = sim_or_null(&p, &err);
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
  drumca_sim *sim = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_attempts_per_step(sim), 3 * 6 * 8);
  assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
  assert_int_equal(sim->attempts, 3 * 6 * 8);
  drumca_sim_free(sim);
  p.slide_unit = DRUMCA_SLIDE_UNIT_ATTEMPT;
  sim = sim_or_null(&p, NULL);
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
  drumca_sim *a = sim_or_null(&p, NULL);
  drumca_sim *b = sim_or_null(&p, NULL);
  p.seed = 78;
  drumca_sim *c = sim_or_null(&p, NULL);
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
  assert_null(sim_or_null(&p, &err));
  assert_non_null(strstr(err.msg, "odd"));
  drumca_sim *sim = (drumca_sim *)&err; /* not left as it was */
  assert_int_equal(drumca_sim_new(&p, &sim, &err), DRUMCA_EINVAL);
  assert_null(sim);
}

/* The constructor's own status reaches the caller: a lattice too large to
 * address (valid parameters, r * nx * ny within range) is EINVAL, the
 * CLI's exit 2, where the callers used to guess ENOMEM (exit 1) from a
 * NULL. Nothing is allocated before the size is refused. */
static void test_constructor_status(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.nx = p.ny = 1 << 20;
  p.nz = 1 << 30;
  p.h0 = 1;
  p.r = 1;
  drumca_error err = {{0}};
  drumca_sim *sim = (drumca_sim *)&err;
  assert_int_equal(drumca_sim_new(&p, &sim, &err), DRUMCA_EINVAL);
  assert_null(sim);
  assert_non_null(strstr(err.msg, "too large to address"));
  sim = (drumca_sim *)&err;
  assert_int_equal(drumca_sim_new_blank(&p, &sim, &err), DRUMCA_EINVAL);
  assert_null(sim);
}

/* drumca_sim_new starts on the fast engine, the default of the program
 * and the Python module, and so gives the reference's trajectory bit for
 * bit; a drum too tall for the fast engine gets the reference rather than
 * a refusal, and the blank constructor (whose lattice the fast engine
 * could not yet cache) the reference. */
static void test_default_engine(void **state) {
  (void)state;
  drumca_params p = small_params();
  drumca_sim *sim, *ref = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_new(&p, &sim, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_engine(sim), DRUMCA_ENGINE_FAST);
  assert_int_equal(drumca_sim_engine(ref), DRUMCA_ENGINE_REFERENCE);
  assert_null(ref->fast); /* freed when the reference took over */
  run_steps(sim, 40);
  run_steps(ref, 40);
  assert_memory_equal(sim->lat->sigma, ref->lat->sigma, 6 * 8 * 16);
  assert_memory_equal(sim->lat->h, ref->lat->h, 6 * 8 * sizeof(int32_t));
  assert_int_equal(sim->accepted, ref->accepted);
  drumca_sim_free(sim);
  drumca_sim_free(ref);

  assert_int_equal(drumca_sim_new_blank(&p, &sim, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_engine(sim), DRUMCA_ENGINE_REFERENCE);
  drumca_sim_free(sim);

  p.nx = 2;
  p.ny = 2;
  p.nz = DRUMCA_FAST_NZ_MAX + 1;
  drumca_error err;
  assert_int_equal(drumca_sim_new(&p, &sim, &err), DRUMCA_OK);
  assert_int_equal(drumca_sim_engine(sim), DRUMCA_ENGINE_REFERENCE);
  assert_int_equal(drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, &err),
                   DRUMCA_EINVAL);
  drumca_sim_free(sim);
  p.nz = DRUMCA_FAST_NZ_MAX;
  assert_int_equal(drumca_sim_new(&p, &sim, &err), DRUMCA_OK);
  assert_int_equal(drumca_sim_engine(sim), DRUMCA_ENGINE_FAST);
  drumca_sim_free(sim);
}

/* Overflow from a full start: h0 = nz leaves no room for the first
 * rotation, and the step reports it without advancing t. */
static void test_overflow_reported(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.h0 = p.nz;
  drumca_sim *sim = sim_or_null(&p, NULL);
  drumca_error err;
  assert_int_equal(drumca_sim_step(sim, &err), DRUMCA_EOVERFLOW);
  assert_int_equal(sim->t, 0);
  assert_non_null(strstr(err.msg, "overflow"));
  drumca_sim_free(sim);
}

/* Mean radial index over the last `window` of `steps` steps. */
static double mean_radial_index(drumca_params p, int steps, int window) {
  drumca_sim *sim = sim_or_null(&p, NULL);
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
  drumca_sim *sim = sim_or_null(&p, NULL);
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

/* A sim of nx x ny x nz with slide-unit = relax, empty (h0 = 0) for the
 * test to fill by hand, on the given engine (set after the filling by
 * finish_relax_sim, since the fast engine reads the heights). */
static drumca_sim *relax_sim(int nx, int ny, int nz, double f, int cap) {
  drumca_params p = drumca_params_default();
  p.nx = nx;
  p.ny = ny;
  p.nz = nz;
  p.h0 = 0;
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  p.relax_cap = cap;
  if (f >= 0)
    p.faa = p.fab = p.fbb = f;
  drumca_sim *sim = sim_or_null(&p, NULL);
  assert_non_null(sim);
  return sim;
}

static void finish_relax_sim(drumca_sim *sim, drumca_engine engine) {
  assert_int_equal(drumca_sim_set_engine(sim, engine, NULL), DRUMCA_OK);
}

/* Known answer without friction: on a 2 x 1 drum a column of 6 next to an
 * empty one can only slide towards +x, and does while dh >= 1, so the
 * relax ends at heights 3 | 3 with the top three grains moved over in
 * order (the top one lands first), and the rotation then moves the low
 * column's bottom grain under the high one: 4 | 2. */
static void check_relax_frictionless(drumca_engine engine) {
  drumca_sim *sim = relax_sim(2, 1, 8, 0.0, 1000);
  set_col(sim->lat, 0, 0, "AABBAB");
  finish_relax_sim(sim, engine);
  assert_true(drumca_sim_can_slide(sim));
  const int sweeps = drumca_sim_relax(sim);
  assert_true(sweeps >= 1 && sweeps < 1000);
  assert_false(drumca_sim_can_slide(sim));
  assert_int_equal(sim->attempts, 2 * (uint64_t)sweeps);
  assert_int_equal(sim->accepted, 3);
  char buf[16];
  assert_string_equal(col_str(sim->lat, 0, 0, buf), "AAB");
  assert_string_equal(col_str(sim->lat, 1, 0, buf), "BAB");
  /* A relax at rest draws nothing. */
  const drumca_rng before = sim->rng;
  assert_int_equal(drumca_sim_relax(sim), 0);
  assert_memory_equal(&before, &sim->rng, sizeof before);
  assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
  assert_int_equal(sim->step_attempts, 0);
  assert_string_equal(col_str(sim->lat, 0, 0, buf), "BAAB");
  assert_string_equal(col_str(sim->lat, 1, 0, buf), "AB");
  drumca_sim_free(sim);
}

static void test_relax_frictionless_known_answer(void **state) {
  (void)state;
  check_relax_frictionless(DRUMCA_ENGINE_REFERENCE);
  check_relax_frictionless(DRUMCA_ENGINE_FAST);
}

/* Known answer with the paper's frictions: a column of 6 A grains beside
 * an empty one on a 2 x 1 drum between B end walls. Its top feels
 * F = 2 fAA (own cell and the one below) + 8 fAB (the walls beside both
 * stencil columns, at two heights) = 4.32, so it slides at dh = 6 and the
 * next one, at dh = 4, does not: one slide, 5 | 1; the rotation then
 * returns the grain, 6 | 0, and every step repeats it. */
static void check_relax_one_slide_a_step(drumca_engine engine) {
  drumca_sim *sim = relax_sim(2, 1, 8, -1.0, 1000);
  set_col(sim->lat, 0, 0, "AAAAAA");
  finish_relax_sim(sim, engine);
  for (int t = 1; t <= 20; t++) {
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
    assert_int_equal(sim->accepted, (uint64_t)t);
    assert_int_equal(sim->lat->h[0], 6);
    assert_int_equal(sim->lat->h[1], 0);
    /* Whole sweeps of 2, at least one (the slide was possible). */
    assert_true(sim->step_attempts >= 2 && sim->step_attempts % 2 == 0);
  }
  /* The relax alone stops before the rotation, at 5 | 1 and at rest. */
  assert_true(drumca_sim_relax(sim) >= 1);
  assert_int_equal(sim->lat->h[0], 5);
  assert_int_equal(sim->lat->h[1], 1);
  assert_false(drumca_sim_can_slide(sim));
  drumca_sim_free(sim);
}

static void test_relax_one_slide_a_step(void **state) {
  (void)state;
  check_relax_one_slide_a_step(DRUMCA_ENGINE_REFERENCE);
  check_relax_one_slide_a_step(DRUMCA_ENGINE_FAST);
}

/* The cap: without friction a lone grain on a 2 x 3 floor slides along y
 * back and forth for ever (dh = 1 > F = 0), so every relax makes exactly
 * relax-cap sweeps, in drumca_sim_relax and in a step, and the grain can
 * still move when it stops. */
static void check_relax_cap(drumca_engine engine) {
  drumca_sim *sim = relax_sim(2, 3, 4, 0.0, 7);
  set_col(sim->lat, 1, 1, "A");
  finish_relax_sim(sim, engine);
  assert_int_equal(drumca_sim_relax(sim), 7);
  assert_int_equal(sim->attempts, 7 * 6);
  assert_true(drumca_sim_can_slide(sim));
  for (int t = 0; t < 5; t++) {
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
    assert_int_equal(sim->step_attempts, 7 * 6);
  }
  assert_int_equal(sim->attempts, 6 * 7 * 6);
  assert_int_equal(drumca_sim_attempts_per_step(sim), 7 * 6);
  drumca_sim_free(sim);
}

static void test_relax_cap_honoured(void **state) {
  (void)state;
  check_relax_cap(DRUMCA_ENGINE_REFERENCE);
  check_relax_cap(DRUMCA_ENGINE_FAST);
}

/* On random parameters (every option) relax steps end at rest unless
 * they made relax-cap sweeps, keep the invariants, and give the same
 * trajectory for the same seed. */
static void test_relax_rest_on_random_parameters(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 4711, 0);
  for (int run = 0; run < 40; run++) {
    drumca_params p = drumca_params_default();
    p.nx = 2 * (1 + (int)drumca_rng_below(&pick, 4));
    p.ny = 1 + (int)drumca_rng_below(&pick, 9);
    p.nz = 8 + (int)drumca_rng_below(&pick, 20);
    p.h0 = (int)drumca_rng_below(&pick, (uint64_t)p.nz / 3 + 1);
    p.faa = 0.1 * (double)drumca_rng_below(&pick, 15);
    p.fab = 0.1 * (double)drumca_rng_below(&pick, 15);
    p.fbb = 0.1 * (double)drumca_rng_below(&pick, 15);
    p.seed = drumca_rng_next(&pick);
    p.end_wall = (drumca_wall)drumca_rng_below(&pick, 4);
    p.friction_side = (drumca_friction_side)drumca_rng_below(&pick, 2);
    p.self_term = drumca_rng_below(&pick, 2) == 1;
    p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
    p.relax_cap = 1 + (int)drumca_rng_below(&pick, 40);
    drumca_sim *sim = sim_or_null(&p, NULL);
    drumca_sim *twin = sim_or_null(&p, NULL);
    assert_non_null(sim);
    uint64_t start[3], now[3];
    drumca_lattice_count(sim->lat, start);
    for (int t = 0; t < 30; t++) {
      const int sweeps = drumca_sim_relax(sim);
      assert_true(sweeps >= 0 && sweeps <= p.relax_cap);
      if (sweeps < p.relax_cap)
        assert_false(drumca_sim_can_slide(sim));
      const drumca_status st = drumca_rotate(sim->lat, NULL);
      const drumca_status st2 = drumca_sim_step(twin, NULL);
      assert_int_equal(st2, st);
      assert_int_equal(twin->step_attempts,
                       (uint64_t)sweeps * (uint64_t)p.nx * (uint64_t)p.ny);
      assert_memory_equal(sim->lat->sigma, twin->lat->sigma,
                          (size_t)p.nx * (size_t)p.ny * (size_t)p.nz);
      assert_int_equal(drumca_lattice_check(sim->lat, NULL), DRUMCA_OK);
      drumca_lattice_count(sim->lat, now);
      assert_memory_equal(start, now, sizeof start);
      if (st != DRUMCA_OK)
        break;
    }
    drumca_sim_free(sim);
    drumca_sim_free(twin);
  }
}

/* A relax step that overflows does as the other units do: its slides are
 * made, the rotation is not, t stays. */
static void test_relax_overflow(void **state) {
  (void)state;
  drumca_params p = small_params();
  p.h0 = p.nz;
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  drumca_sim *sim = sim_or_null(&p, NULL);
  drumca_error err;
  assert_int_equal(drumca_sim_step(sim, &err), DRUMCA_EOVERFLOW);
  assert_int_equal(sim->t, 0);
  assert_non_null(strstr(err.msg, "overflow"));
  drumca_sim_free(sim);
}

/* Sectors (and so MPI runs) refuse relax, naming it. */
static void test_relax_refuses_sectors(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  drumca_error err;
  assert_int_equal(drumca_sectors_validate(&p, 2, 1, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "relax"));
  assert_int_equal(drumca_sectors_validate(&p, 0, 1, &err), DRUMCA_OK);
  drumca_sim *sim = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_sectors(sim, 2, 1, &err), DRUMCA_EINVAL);
  assert_int_equal(sim->n_sectors, 0);
  drumca_sim_free(sim);
}

/* drumca_sim_set_params between steps: the fast and event engines, whose
 * caches hold friction thresholds, make after the change the moves the
 * reference makes (the same draws, the new rule); a parameter that made
 * the state or fixes a step's attempts is refused, nothing changed. */
static void step_n(drumca_sim *sim, int n) {
  for (int i = 0; i < n; i++)
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
}

static void test_set_params_between_steps(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 16;
  p.seed = 3;
  drumca_sim *ref = sim_or_null(&p, NULL), *fast = sim_or_null(&p, NULL),
             *same = sim_or_null(&p, NULL);
  assert_non_null(ref);
  assert_non_null(fast);
  assert_non_null(same);
  /* sim_or_null's engine is the reference. */
  assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_sim_set_engine(same, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  step_n(ref, 10);
  step_n(fast, 10);
  step_n(same, 10);
  drumca_params q = p;
  q.fbb = 0.3;
  q.fab = 0.8;
  q.friction_side = DRUMCA_FRICTION_UPHILL;
  assert_int_equal(drumca_sim_set_params(ref, &q, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_set_params(fast, &q, NULL), DRUMCA_OK);
  assert_true(drumca_sim_params(fast)->fbb == 0.3);
  step_n(ref, 10);
  step_n(fast, 10);
  step_n(same, 10);
  const size_t cells = (size_t)p.nx * (size_t)p.ny * (size_t)p.nz;
  assert_memory_equal(ref->lat->sigma, fast->lat->sigma, cells);
  assert_int_equal(ref->accepted, fast->accepted);
  assert_true(memcmp(fast->lat->sigma, same->lat->sigma, cells) != 0);

  const drumca_rng rng = fast->rng;
  drumca_params bad = q;
  bad.nx = 8;
  drumca_error err;
  assert_int_equal(drumca_sim_set_params(fast, &bad, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "the sizes cannot change"));
  bad = q;
  bad.r = 4;
  assert_int_equal(drumca_sim_set_params(fast, &bad, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "r cannot change"));
  bad = q;
  bad.fbb = -1;
  assert_int_equal(drumca_sim_set_params(fast, &bad, &err), DRUMCA_EINVAL);
  assert_true(drumca_sim_params(fast)->fbb == 0.3);
  assert_memory_equal(&fast->rng, &rng, sizeof rng);
  drumca_sim_free(ref);
  drumca_sim_free(fast);
  drumca_sim_free(same);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_invariants_on_random_parameters),
      cmocka_unit_test(test_attempts_per_step),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_invalid_parameters_refused),
      cmocka_unit_test(test_constructor_status),
      cmocka_unit_test(test_default_engine),
      cmocka_unit_test(test_overflow_reported),
      cmocka_unit_test(test_radial_core_forms),
      cmocka_unit_test(test_flux_sums_are_displacements),
      cmocka_unit_test(test_relax_frictionless_known_answer),
      cmocka_unit_test(test_relax_one_slide_a_step),
      cmocka_unit_test(test_relax_cap_honoured),
      cmocka_unit_test(test_relax_rest_on_random_parameters),
      cmocka_unit_test(test_relax_overflow),
      cmocka_unit_test(test_relax_refuses_sectors),
      cmocka_unit_test(test_set_params_between_steps),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
