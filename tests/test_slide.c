/*
 * test_slide.c: Rule 1 on hand-built configurations: the 12-cell friction
 * sum, dh, strict acceptance, the target cell, and what walls, floor and
 * x-wall contribute under every option. Every expected F is counted by hand
 * from the drawn configuration, in units of 1e-9 (slide.h).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "drumca/slide.h"
#include "testutil.h"

#define NANO(f) ((int64_t)((f)*1e9 + 0.5))

typedef struct fixture {
  drumca_lattice *lat;
  drumca_params p;
  drumca_rules rules;
} fixture;

/* A 6 x 5 x 8 box (x, y, z), the paper's frictions in the literal reading
 * (uphill stencil, self term, B end walls, empty x-wall and floor), all
 * columns empty; each test changes what it tests. */
static int setup(void **state) {
  fixture *fx = test_malloc(sizeof *fx);
  assert_int_equal(drumca_lattice_alloc(6, 5, 8, &fx->lat, NULL), DRUMCA_OK);
  fx->p = drumca_params_default();
  assert_int_equal(drumca_params_preset(&fx->p, "literal", NULL), DRUMCA_OK);
  fx->p.nx = 6;
  fx->p.ny = 5;
  fx->p.nz = 8;
  drumca_rules_init(&fx->rules, &fx->p);
  *state = fx;
  return 0;
}

static int teardown(void **state) {
  fixture *fx = *state;
  drumca_lattice_free(fx->lat);
  test_free(fx);
  return 0;
}

static void reinit(fixture *fx) { drumca_rules_init(&fx->rules, &fx->p); }

/* Interior A particle at (2, 2, z = 1) in a box of "AA" columns: all 12
 * stencil cells (x in {2,1}, y in {1,2,3}, z in {1,0}) hold A, so
 * F = 12 fAA = 4.8. */
static void test_friction_all_a(void **state) {
  fixture *fx = *state;
  fill_all(fx->lat, "AA");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 1, DRUMCA_A),
                   12 * NANO(0.4));
  /* A B particle there sees its own cell (fBB) and 11 A (fAB). */
  set_col(fx->lat, 2, 2, "AB");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 1, DRUMCA_B),
                   NANO(1.0) + 11 * NANO(0.44));
  /* Without the self term: 11 fAB. */
  fx->p.self_term = false;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 1, DRUMCA_B),
                   11 * NANO(0.44));
}

/* A top particle at z = 3 of a column of height 4, neighbours of height 2
 * and 3: only cells below each neighbour's height count. Neighbours:
 * (1, 1..3) "AAA" contribute z = 3? no (h = 3, z = 3 empty), z = 2 yes: 3
 * cells; (2, 1) and (2, 3) "AB" contribute nothing at z = 3 or z = 2; own
 * column "BBBA" contributes z = 3 (self, A*A) and z = 2 (A*B). */
static void test_friction_counts_only_filled_cells(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 1, 1, "AAA");
  set_col(fx->lat, 1, 2, "AAA");
  set_col(fx->lat, 1, 3, "AAA");
  set_col(fx->lat, 2, 1, "AB");
  set_col(fx->lat, 2, 3, "AB");
  set_col(fx->lat, 2, 2, "BBBA");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 3, DRUMCA_A),
                   3 * NANO(0.4) + NANO(0.4) + NANO(0.44));
}

/* Downhill stencil reads x + 1 instead of x - 1. Column x = 3 holds "BB"
 * next to (2, 2) "AA"; x = 1 holds "AA". Uphill: x in {2, 1}: only (2, 2)
 * is filled: F = 2 fAA. Downhill: x in {2, 3}: (2,2) gives 2 fAA, (3,1..3)
 * is empty except (3, 2) "BB": 2 fAB. */
static void test_friction_side(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 2, 2, "AA");
  set_col(fx->lat, 1, 2, "AA");
  set_col(fx->lat, 3, 2, "BB");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 1, DRUMCA_A),
                   4 * NANO(0.4));
  fx->p.friction_side = DRUMCA_FRICTION_DOWNHILL;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 1, DRUMCA_A),
                   2 * NANO(0.4) + 2 * NANO(0.44));
}

/* At x = 0 the uphill cells x = -1 are the x-wall: 6 cells (3 y, 2 z). */
static void test_x_wall(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 0, 2, "AA");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 0, 2, 1, DRUMCA_A),
                   2 * NANO(0.4));
  fx->p.x_wall = DRUMCA_WALL_B;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 0, 2, 1, DRUMCA_A),
                   2 * NANO(0.4) + 6 * NANO(0.44));
  fx->p.x_wall = DRUMCA_WALL_A;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 0, 2, 1, DRUMCA_A),
                   8 * NANO(0.4));
  /* Downhill at x = nx - 1: the cells x = nx are the x-wall too, here A:
   * 6 cells (3 y, 2 z) of fAB, plus the own cell fBB. */
  fx->p.friction_side = DRUMCA_FRICTION_DOWNHILL;
  reinit(fx);
  set_col(fx->lat, 5, 2, "B");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 5, 2, 0, DRUMCA_B),
                   NANO(1.0) + 6 * NANO(0.44));
}

/* At y = 0 the cells y = -1 are the end wall: 4 cells (2 x, 2 z); default
 * B. A lone A particle "AA" at (2, 0): F = 2 fAA (own column) + 4 fAB. */
static void test_end_walls(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 2, 0, "AA");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 0, 1, DRUMCA_A),
                   2 * NANO(0.4) + 4 * NANO(0.44));
  fx->p.end_wall = DRUMCA_WALL_A;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 0, 1, DRUMCA_A),
                   6 * NANO(0.4));
  fx->p.end_wall = DRUMCA_WALL_EMPTY;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 0, 1, DRUMCA_A),
                   2 * NANO(0.4));
  /* Periodic: y = -1 is y = 4, where (1, 4) holds "BB": 2 fAB. */
  fx->p.end_wall = DRUMCA_WALL_PERIODIC;
  reinit(fx);
  set_col(fx->lat, 1, 4, "BB");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 0, 1, DRUMCA_A),
                   2 * NANO(0.4) + 2 * NANO(0.44));
  /* And y = ny - 1 sees y = 0 across the seam: (2, 4) "A" at z = 0 sees
   * own A, (2, 0) "AA" z = 0 A, (1, 4) "BB" z = 0 B; z = -1 is floor. */
  set_col(fx->lat, 2, 4, "A");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 4, 0, DRUMCA_A),
                   2 * NANO(0.4) + NANO(0.44));
}

/* The floor: a particle at z = 0 has 6 cells at z = -1. */
static void test_floor(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 2, 2, "B");
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 0, DRUMCA_B),
                   NANO(1.0));
  fx->p.floor = DRUMCA_WALL_B;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 0, DRUMCA_B),
                   7 * NANO(1.0));
  fx->p.floor = DRUMCA_WALL_A;
  reinit(fx);
  assert_int_equal(drumca_friction(fx->lat, &fx->rules, 2, 2, 0, DRUMCA_B),
                   NANO(1.0) + 6 * NANO(0.44));
}

/* Strict acceptance: with fAA = 0.5 and the A particle on a column "AAAA"
 * at (2, 2) with nothing around, F = 2 fAA = 1.0 (own cell, cell below).
 * A target of height 3 gives dh = 1 = F: rejected; height 2 gives dh = 2:
 * accepted, and the particle lands at z = 2 of the target. */
static void test_strict_acceptance_and_landing(void **state) {
  fixture *fx = *state;
  fx->p.faa = 0.5;
  reinit(fx);
  set_col(fx->lat, 2, 2, "AAAA");
  set_col(fx->lat, 3, 3, "BBB");
  drumca_slide_result res;
  assert_false(drumca_slide(fx->lat, &fx->rules, 2, 2, 1, 1, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_REJECTED);
  assert_int_equal(res.dh, 1);
  assert_int_equal(res.friction, NANO(1.0));
  set_col(fx->lat, 3, 3, "BB");
  assert_true(drumca_slide(fx->lat, &fx->rules, 2, 2, 1, 1, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_ACCEPTED);
  assert_int_equal(res.species, DRUMCA_A);
  assert_int_equal(res.tx, 3);
  assert_int_equal(res.ty, 3);
  char buf[16];
  assert_string_equal(col_str(fx->lat, 2, 2, buf), "AAA");
  assert_string_equal(col_str(fx->lat, 3, 3, buf), "BBA");
  assert_int_equal(drumca_lattice_check(fx->lat, NULL), DRUMCA_OK);
}

/* A B particle at the top of "BBBBB" alone: F = 2 fBB = 2.0; an empty
 * target beside gives dh = 5 > 2: it moves, along y (dx = 0, dy = -1). */
static void test_b_slides_along_axis(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 4, 2, "BBBBB");
  drumca_slide_result res;
  assert_true(drumca_slide(fx->lat, &fx->rules, 4, 2, 0, -1, &res));
  assert_int_equal(res.friction, 2 * NANO(1.0));
  assert_int_equal(res.dh, 5);
  char buf[16];
  assert_string_equal(col_str(fx->lat, 4, 1, buf), "B");
  assert_string_equal(col_str(fx->lat, 4, 2, buf), "BBBB");
}

static void test_targets_outside(void **state) {
  fixture *fx = *state;
  set_col(fx->lat, 5, 0, "AAAAAA");
  drumca_slide_result res;
  /* x + dx = nx: outside. */
  assert_false(drumca_slide(fx->lat, &fx->rules, 5, 0, 1, 0, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_OUTSIDE);
  /* y + dy = -1 with walls: outside. */
  assert_false(drumca_slide(fx->lat, &fx->rules, 5, 0, 0, -1, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_OUTSIDE);
  /* Periodic: y = -1 wraps to y = 4, empty, dh = 6 > F = 2 fAA. */
  fx->p.end_wall = DRUMCA_WALL_PERIODIC;
  reinit(fx);
  assert_true(drumca_slide(fx->lat, &fx->rules, 5, 0, 0, -1, &res));
  assert_int_equal(res.ty, 4);
  assert_int_equal(fx->lat->h[drumca_col(fx->lat, 5, 4)], 1);
  /* An empty column: no-op. */
  assert_false(drumca_slide(fx->lat, &fx->rules, 0, 0, 1, 0, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_EMPTY);
  /* dx = dy = 0: dh = 0 is never > F >= 0. */
  assert_false(drumca_slide(fx->lat, &fx->rules, 5, 0, 0, 0, &res));
  assert_int_equal(res.outcome, DRUMCA_SLIDE_REJECTED);
}

/* All frictions zero: any dh >= 1 moves; dh = 0 does not (strict). */
static void test_zero_friction(void **state) {
  fixture *fx = *state;
  fx->p.faa = fx->p.fab = fx->p.fbb = 0.0;
  reinit(fx);
  set_col(fx->lat, 1, 1, "AB");
  set_col(fx->lat, 2, 1, "A");
  assert_true(drumca_slide(fx->lat, &fx->rules, 1, 1, 1, 0, NULL));
  assert_false(drumca_slide(fx->lat, &fx->rules, 1, 1, 1, 0, NULL));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_friction_all_a, setup, teardown),
      cmocka_unit_test_setup_teardown(test_friction_counts_only_filled_cells,
                                      setup, teardown),
      cmocka_unit_test_setup_teardown(test_friction_side, setup, teardown),
      cmocka_unit_test_setup_teardown(test_x_wall, setup, teardown),
      cmocka_unit_test_setup_teardown(test_end_walls, setup, teardown),
      cmocka_unit_test_setup_teardown(test_floor, setup, teardown),
      cmocka_unit_test_setup_teardown(test_strict_acceptance_and_landing, setup,
                                      teardown),
      cmocka_unit_test_setup_teardown(test_b_slides_along_axis, setup,
                                      teardown),
      cmocka_unit_test_setup_teardown(test_targets_outside, setup, teardown),
      cmocka_unit_test_setup_teardown(test_zero_friction, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
