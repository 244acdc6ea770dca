/*
 * test_engines.c: the fast engine against the reference: over random
 * parameter sets (every option, tiny and odd sizes included) and seeds, the
 * two make the same moves from the same draws, so lattice, heights, random
 * state, counters and flux sums agree bit for bit after every step; the
 * fast engine's caches are checked against a recomputation as well. The
 * same holds for the relax step (slide-unit = relax), stop test included.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include <omp.h>

#include "engine/barrier.h"
#include "engine/fast.h"
#include "engine/sectors.h"
#include "engine/sim_internal.h"
#include "drumca/rotation.h"
#include "drumca/sim.h"
#include "random_params.h"
#include "testutil.h"

static void assert_same(const drumca_sim *a, const drumca_sim *b) {
  const drumca_lattice *la = a->lat, *lb = b->lat;
  const size_t cols = (size_t)la->nx * (size_t)la->ny;
  assert_memory_equal(la->sigma, lb->sigma, cols * (size_t)la->nz);
  assert_memory_equal(la->h, lb->h, cols * sizeof *la->h);
  assert_memory_equal(a->rng.s, b->rng.s, sizeof a->rng.s);
  assert_int_equal(a->t, b->t);
  assert_int_equal(a->attempts, b->attempts);
  assert_int_equal(a->accepted, b->accepted);
  assert_int_equal(a->step_attempts, b->step_attempts);
  assert_int_equal(a->flux_steps, b->flux_steps);
  assert_true((a->flux == NULL) == (b->flux == NULL));
  if (a->flux != NULL)
    assert_memory_equal(a->flux, b->flux, 4 * cols * sizeof *a->flux);
}

static void test_random_parameters_bit_for_bit(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 99, 0);
  for (int run = 0; run < 600; run++) {
    const drumca_params p = random_params(&pick);
    drumca_sim *ref = sim_or_null(&p, NULL);
    drumca_sim *fast = sim_or_null(&p, NULL);
    assert_non_null(ref);
    assert_non_null(fast);
    assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                     DRUMCA_OK);
    assert_int_equal(drumca_sim_enable_flux(ref, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_enable_flux(fast, NULL), DRUMCA_OK);
    for (int t = 0; t < 40; t++) {
      const drumca_status a = drumca_sim_step(ref, NULL);
      const drumca_status b = drumca_sim_step(fast, NULL);
      assert_int_equal(a, b);
      assert_same(ref, fast);
      drumca_error err;
      if (drumca_fast_check(fast->fast, fast, &err) != DRUMCA_OK)
        fail_msg("run %d step %d: %s", run, t, err.msg);
      if (a != DRUMCA_OK)
        break;
    }
    drumca_sim_free(ref);
    drumca_sim_free(fast);
  }
}

/* The checks inside a step: the caches stay exact between slides too. */
static void test_caches_exact_between_attempts(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 16;
  p.end_wall = DRUMCA_WALL_PERIODIC;
  drumca_sim *sim = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  for (int t = 0; t < 30; t++) {
    for (int k = 0; k < 30; k++) {
      drumca_sim_slides(sim, 160);
      assert_int_equal(drumca_fast_check(sim->fast, sim, NULL), DRUMCA_OK);
    }
    assert_int_equal(drumca_sim_step(sim, NULL), DRUMCA_OK);
  }
  drumca_sim_free(sim);
}

/* The paper's drum, longer: 10 x 64 x 40 for 200 steps both ways. */
static void test_paper_drum(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 64;
  drumca_sim *ref = sim_or_null(&p, NULL);
  drumca_sim *fast = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  for (int t = 0; t < 200; t++) {
    assert_int_equal(drumca_sim_step(ref, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_step(fast, NULL), DRUMCA_OK);
  }
  assert_same(ref, fast);
  /* Switching engines mid-run changes nothing either. */
  assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_REFERENCE, NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_sim_step(ref, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_step(fast, NULL), DRUMCA_OK);
  assert_same(ref, fast);
  drumca_sim_free(ref);
  drumca_sim_free(fast);
}

/* Relax steps over random parameters (every option, caps small enough
 * that some steps reach them): the two engines stop after the same sweep
 * of every step, so everything agrees bit for bit after every step. */
static void test_relax_bit_for_bit(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 1999, 0);
  int capped = 0, rested = 0;
  for (int run = 0; run < 200; run++) {
    drumca_params p = random_params(&pick);
    p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
    p.relax_cap = 1 + (int)drumca_rng_below(&pick, 30);
    drumca_sim *ref = sim_or_null(&p, NULL);
    drumca_sim *fast = sim_or_null(&p, NULL);
    assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                     DRUMCA_OK);
    assert_int_equal(drumca_sim_enable_flux(ref, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_enable_flux(fast, NULL), DRUMCA_OK);
    const uint64_t cap =
        (uint64_t)p.relax_cap * (uint64_t)p.nx * (uint64_t)p.ny;
    for (int t = 0; t < 30; t++) {
      const drumca_status a = drumca_sim_step(ref, NULL);
      const drumca_status b = drumca_sim_step(fast, NULL);
      assert_int_equal(a, b);
      assert_same(ref, fast);
      capped += ref->step_attempts == cap;
      rested += ref->step_attempts < cap;
      drumca_error err;
      if (drumca_fast_check(fast->fast, fast, &err) != DRUMCA_OK)
        fail_msg("run %d step %d: %s", run, t, err.msg);
      if (a != DRUMCA_OK)
        break;
    }
    drumca_sim_free(ref);
    drumca_sim_free(fast);
  }
  /* Both ways of ending a step were exercised. */
  assert_true(capped > 100 && rested > 100);
}

/* The paper's drum, 10 x 64 x 40, for 60 relax steps both ways, and the
 * stop test itself on both engines at the end of each step's slides. */
static void test_relax_paper_drum(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 64;
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  drumca_sim *ref = sim_or_null(&p, NULL);
  drumca_sim *fast = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  for (int t = 0; t < 60; t++) {
    const int a = drumca_sim_relax(ref), b = drumca_sim_relax(fast);
    assert_int_equal(a, b);
    assert_true(drumca_sim_can_slide(ref) == drumca_sim_can_slide(fast));
    assert_same(ref, fast);
    assert_int_equal(drumca_rotate(ref->lat, NULL), DRUMCA_OK);
    assert_int_equal(drumca_rotate(fast->lat, NULL), DRUMCA_OK);
    drumca_fast_reload(fast->fast, fast);
  }
  assert_true(ref->accepted > 0);
  drumca_sim_free(ref);
  drumca_sim_free(fast);
}

/* A long axis (ny = 2^20 + 7, not a power of two) exercises the fast
 * engine's division of column indices by ny over the whole index range. */
static void test_long_axis(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.nx = 2;
  p.ny = (1 << 20) + 7;
  p.nz = 4;
  p.h0 = 2;
  p.r = 1;
  p.faa = p.fab = p.fbb = 0.1; /* so that the ramp of one rotation slides */
  drumca_sim *ref = sim_or_null(&p, NULL);
  drumca_sim *fast = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_engine(fast, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  for (int t = 0; t < 2; t++) {
    assert_int_equal(drumca_sim_step(ref, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_step(fast, NULL), DRUMCA_OK);
  }
  assert_true(ref->accepted > 0);
  assert_same(ref, fast);
  drumca_sim_free(ref);
  drumca_sim_free(fast);
}

/* The sector mode, both engines: bit for bit alike over random parameters
 * and sector counts, and the same bytes on 1 and on 2 threads. */
static void test_sectors_bit_for_bit_and_thread_independent(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 2718, 0);
  int runs = 0;
  while (runs < 150) {
    drumca_params p = random_params(&pick);
    p.slide_unit = DRUMCA_SLIDE_UNIT_SWEEP;
    p.ny = 4 + (int)drumca_rng_below(&pick, 40);
    const int kmax = p.ny / DRUMCA_SECTOR_MIN_WIDTH;
    int k = 1 + (int)drumca_rng_below(&pick, (uint64_t)kmax);
    if (p.end_wall == DRUMCA_WALL_PERIODIC && k > 1 && k % 2 != 0)
      k--;
    drumca_sim *sims[3];
    for (int i = 0; i < 3; i++) {
      sims[i] = sim_or_null(&p, NULL);
      assert_non_null(sims[i]);
      assert_int_equal(drumca_sim_enable_flux(sims[i], NULL), DRUMCA_OK);
    }
    assert_int_equal(drumca_sim_set_engine(sims[1], DRUMCA_ENGINE_FAST, NULL),
                     DRUMCA_OK);
    assert_int_equal(drumca_sim_set_engine(sims[2], DRUMCA_ENGINE_FAST, NULL),
                     DRUMCA_OK);
    assert_int_equal(drumca_sim_set_sectors(sims[0], k, 1, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_set_sectors(sims[1], k, 1, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_set_sectors(sims[2], k, 2, NULL), DRUMCA_OK);
    for (int t = 0; t < 25; t++) {
      const drumca_status a = drumca_sim_step(sims[0], NULL);
      assert_int_equal(drumca_sim_step(sims[1], NULL), a);
      assert_int_equal(drumca_sim_step(sims[2], NULL), a);
      assert_same(sims[0], sims[1]);
      assert_same(sims[1], sims[2]);
      for (int i = 0; i < k; i++)
        assert_memory_equal(sims[0]->sectors[i].rng.s,
                            sims[2]->sectors[i].rng.s,
                            sizeof sims[0]->sectors[i].rng.s);
      assert_int_equal(drumca_fast_check(sims[2]->fast, sims[2], NULL),
                       DRUMCA_OK);
      if (a != DRUMCA_OK)
        break;
    }
    for (int i = 0; i < 3; i++)
      drumca_sim_free(sims[i]);
    runs++;
  }
}

static uint64_t cols_of(const drumca_params *p) {
  return (uint64_t)p->nx * (uint64_t)p->ny;
}

/* The sector mode's rotation, slab by slab on 1 and on 2 threads, is
 * drumca_rotate of the whole lattice, for both engines (the fast engine's
 * cache checked against a recomputation after it), and an overflow names
 * drumca_rotate's column with nothing moved. States are random (slides and
 * rotations of random drums, serially), so columns are full now and then. */
static void test_sector_rotation_is_rule_2(void **state) {
  (void)state;
  drumca_rng pick;
  drumca_rng_seed(&pick, 1618, 0);
  int overflows = 0;
  for (int run = 0; run < 300; run++) {
    drumca_params p = random_params(&pick);
    p.slide_unit = DRUMCA_SLIDE_UNIT_SWEEP;
    p.ny = 4 + (int)drumca_rng_below(&pick, 40);
    p.h0 = (int)drumca_rng_below(&pick, (uint64_t)p.nz + 1);
    int k = 1 + (int)drumca_rng_below(&pick,
                                      (uint64_t)p.ny / DRUMCA_SECTOR_MIN_WIDTH);
    if (p.end_wall == DRUMCA_WALL_PERIODIC && k > 1 && k % 2 != 0)
      k--;
    const int threads = 1 + run % 2;
    const drumca_engine engine = (drumca_engine)(run / 2 % 2);
    drumca_sim *sim = sim_or_null(&p, NULL);
    assert_non_null(sim);
    assert_int_equal(drumca_sim_set_engine(sim, engine, NULL), DRUMCA_OK);
    const int warm = (int)drumca_rng_below(&pick, 4);
    for (int t = 0; t < warm; t++)
      if (drumca_sim_step(sim, NULL) != DRUMCA_OK)
        break;
    /* slides after the last rotation: the fast engine learns thresholds */
    drumca_sim_slides(sim, 20 * cols_of(&p));
    drumca_lattice *whole;
    assert_int_equal(drumca_lattice_alloc(p.nx, p.ny, p.nz, &whole, NULL),
                     DRUMCA_OK);
    const size_t cols = (size_t)p.nx * (size_t)p.ny;
    const size_t cells = cols * (size_t)p.nz;
    memcpy(whole->sigma, sim->lat->sigma, cells);
    memcpy(whole->h, sim->lat->h, cols * sizeof *whole->h);
    drumca_error want, got;
    const drumca_status st = drumca_rotate(whole, &want);
    assert_int_equal(drumca_sim_set_sectors(sim, k, threads, NULL), DRUMCA_OK);
    int first = -1;
    drumca_barrier team;
#pragma omp parallel num_threads(threads)
    {
#pragma omp single
      drumca_barrier_init(&team, omp_get_num_threads());
      const int f = drumca_sector_rotate(sim, &team);
#pragma omp master
      first = f;
    }
    assert_int_equal(first >= 0, st == DRUMCA_EOVERFLOW);
    if (first >= 0) {
      drumca_rotation_overflow_error(&got, sim->sectors[first].overflow_x,
                                     sim->sectors[first].overflow_y, p.nz);
      assert_string_equal(got.msg, want.msg);
      overflows++;
    }
    assert_memory_equal(sim->lat->sigma, whole->sigma, cells);
    assert_memory_equal(sim->lat->h, whole->h, cols * sizeof *whole->h);
    if (engine == DRUMCA_ENGINE_FAST)
      assert_int_equal(drumca_fast_check(sim->fast, sim, NULL), DRUMCA_OK);
    drumca_lattice_free(whole);
    drumca_sim_free(sim);
  }
  assert_true(overflows > 10);
}

/* The paper's drum in 8 sectors on 2 threads: same as on 1; different from
 * 4 sectors and from serial updating (other streams, other dynamics). */
static void test_sectors_depend_on_k_not_threads(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 64;
  drumca_sim *a = sim_or_null(&p, NULL), *b = sim_or_null(&p, NULL);
  drumca_sim *c = sim_or_null(&p, NULL), *serial = sim_or_null(&p, NULL);
  drumca_sim *all[4] = {a, b, c, serial};
  for (int i = 0; i < 4; i++)
    assert_int_equal(drumca_sim_set_engine(all[i], DRUMCA_ENGINE_FAST, NULL),
                     DRUMCA_OK);
  assert_int_equal(drumca_sim_set_sectors(a, 8, 1, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_set_sectors(b, 8, 2, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_set_sectors(c, 4, 2, NULL), DRUMCA_OK);
  for (int t = 0; t < 100; t++)
    for (int i = 0; i < 4; i++)
      assert_int_equal(drumca_sim_step(all[i], NULL), DRUMCA_OK);
  const size_t cells = 10 * 64 * 40;
  assert_memory_equal(a->lat->sigma, b->lat->sigma, cells);
  assert_true(memcmp(a->lat->sigma, c->lat->sigma, cells) != 0);
  assert_true(memcmp(a->lat->sigma, serial->lat->sigma, cells) != 0);
  assert_int_equal(a->attempts, serial->attempts);
  for (int i = 0; i < 4; i++)
    drumca_sim_free(all[i]);
}

static void test_sector_validation(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 20;
  drumca_sim *sim = sim_or_null(&p, NULL);
  drumca_error err;
  assert_int_equal(drumca_sim_set_sectors(sim, 6, 1, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "at most 5 sectors"));
  assert_int_equal(drumca_sim_set_sectors(sim, 2, 0, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_sim_set_sectors(sim, -1, 1, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_sim_set_sectors(sim, 5, 2, NULL), DRUMCA_OK);
  assert_int_equal(sim->sectors[4].y0 + sim->sectors[4].width, 20);
  assert_int_equal(drumca_sim_set_sectors(sim, 0, 1, NULL), DRUMCA_OK);
  assert_int_equal(sim->n_sectors, 0);
  drumca_sim_free(sim);
  p.end_wall = DRUMCA_WALL_PERIODIC;
  sim = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_sectors(sim, 3, 1, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "odd"));
  assert_int_equal(drumca_sim_set_sectors(sim, 4, 1, NULL), DRUMCA_OK);
  drumca_sim_free(sim);
  p.end_wall = DRUMCA_WALL_B;
  p.slide_unit = DRUMCA_SLIDE_UNIT_ATTEMPT;
  sim = sim_or_null(&p, NULL);
  assert_int_equal(drumca_sim_set_sectors(sim, 2, 1, &err), DRUMCA_EINVAL);
  drumca_sim_free(sim);
}

static void test_engine_names(void **state) {
  (void)state;
  drumca_engine e;
  assert_int_equal(drumca_engine_parse("fast", &e, NULL), DRUMCA_OK);
  assert_int_equal(e, DRUMCA_ENGINE_FAST);
  assert_int_equal(drumca_engine_parse("quick", &e, NULL), DRUMCA_EINVAL);
  assert_string_equal(drumca_engine_name(DRUMCA_ENGINE_REFERENCE), "reference");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_random_parameters_bit_for_bit),
      cmocka_unit_test(test_caches_exact_between_attempts),
      cmocka_unit_test(test_paper_drum),
      cmocka_unit_test(test_long_axis),
      cmocka_unit_test(test_relax_bit_for_bit),
      cmocka_unit_test(test_relax_paper_drum),
      cmocka_unit_test(test_sectors_bit_for_bit_and_thread_independent),
      cmocka_unit_test(test_sectors_depend_on_k_not_threads),
      cmocka_unit_test(test_sector_rotation_is_rule_2),
      cmocka_unit_test(test_sector_validation),
      cmocka_unit_test(test_engine_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
