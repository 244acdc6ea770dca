/* test_params.c: defaults (the paper's values, docs/model.md), validation,
 * names. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "drumca/params.h"

/* The paper: fAA = 0.4, fAB = 0.44, fBB = 1.0, r = 30, lambda = 0.5,
 * Nx = 10, Ny = 200, Nz = 40 (Fig. 1); the open choices are the literal
 * ones of docs/model.md but for the friction side and the fill, which the
 * study of docs/interpretation.md chose, and r and the walls, which
 * criteria version 2's score chose (docs/criteria.md, V2.9). */
static void test_defaults_are_the_papers(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  assert_int_equal(p.nx, 10);
  assert_int_equal(p.ny, 200);
  assert_int_equal(p.nz, 40);
  assert_true(p.faa == 0.4 && p.fab == 0.44 && p.fbb == 1.0);
  assert_true(p.lambda == 0.5);
  /* The reading TW of criteria version 2: r = 100, B at every wall. */
  assert_int_equal(p.r, 100);
  assert_int_equal(p.end_wall, DRUMCA_WALL_B);
  assert_int_equal(p.x_wall, DRUMCA_WALL_B);
  assert_int_equal(p.floor, DRUMCA_WALL_B);
  assert_int_equal(p.slide_unit, DRUMCA_SLIDE_UNIT_SWEEP);
  assert_int_equal(p.relax_cap, 1000);
  assert_int_equal(p.friction_side, DRUMCA_FRICTION_DOWNHILL);
  assert_true(p.self_term);
  assert_int_equal(drumca_params_validate(&p, NULL), DRUMCA_OK);
  assert_int_equal(drumca_params_h0(&p), 16); /* fill 0.4 of nz = 40 */
  /* The printed preset: the paper's r and walls. */
  assert_int_equal(drumca_params_preset(&p, "printed", NULL), DRUMCA_OK);
  assert_int_equal(p.r, 30);
  assert_int_equal(p.end_wall, DRUMCA_WALL_B);
  assert_int_equal(p.x_wall, DRUMCA_WALL_EMPTY);
  assert_int_equal(p.floor, DRUMCA_WALL_EMPTY);
  /* The literal preset: every open choice as the paper prints it
   * (docs/model.md, "The open choices"). */
  assert_int_equal(drumca_params_preset(&p, "literal", NULL), DRUMCA_OK);
  assert_int_equal(p.friction_side, DRUMCA_FRICTION_UPHILL);
  assert_int_equal(drumca_params_h0(&p), 12); /* fill 0.3 */
  assert_true(p.faa == 0.4 && p.fbb == 1.0 && p.nx == 10);
}

/* A reading changed every way a preset may set it. */
static drumca_params changed_reading(void) {
  drumca_params p = drumca_params_default();
  p.r = 77;
  p.fill = 0.25;
  p.end_wall = DRUMCA_WALL_PERIODIC;
  p.x_wall = DRUMCA_WALL_A;
  p.floor = DRUMCA_WALL_A;
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  p.friction_side = DRUMCA_FRICTION_UPHILL;
  p.self_term = false;
  p.ny = 64;
  p.fbb = 0.7;
  p.relax_cap = 9;
  return p;
}

/* Every preset sets r and the open choices, and leaves sizes, frictions,
 * relax-cap, lambda and seed alone (docs/model.md, "Parameters"):
 * "default" gives the default reading, "printed" the default at the
 * paper's r = 30 with B end walls only, "literal" the printed text at
 * r = 30. */
static void test_presets(void **state) {
  (void)state;
  const drumca_params d = drumca_params_default();
  drumca_params p = changed_reading();
  assert_int_equal(drumca_params_preset(&p, "default", NULL), DRUMCA_OK);
  assert_int_equal(p.r, d.r);
  assert_int_equal(p.r, DRUMCA_DEFAULT_R);
  assert_true(p.fill == d.fill && p.h0 == d.h0);
  assert_int_equal(p.end_wall, d.end_wall);
  assert_int_equal(p.x_wall, DRUMCA_DEFAULT_X_WALL);
  assert_int_equal(p.floor, DRUMCA_DEFAULT_FLOOR);
  assert_int_equal(p.x_wall, d.x_wall);
  assert_int_equal(p.floor, d.floor);
  assert_int_equal(p.slide_unit, d.slide_unit);
  assert_int_equal(p.friction_side, d.friction_side);
  assert_true(p.self_term == d.self_term);
  assert_true(p.ny == 64 && p.fbb == 0.7 && p.relax_cap == 9);

  p = changed_reading();
  assert_int_equal(drumca_params_preset(&p, "printed", NULL), DRUMCA_OK);
  assert_int_equal(p.r, 30);
  assert_int_equal(p.end_wall, DRUMCA_WALL_B);
  assert_int_equal(p.x_wall, DRUMCA_WALL_EMPTY);
  assert_int_equal(p.floor, DRUMCA_WALL_EMPTY);
  assert_true(p.fill == DRUMCA_DEFAULT_FILL && p.h0 < 0);
  assert_int_equal(p.friction_side, DRUMCA_DEFAULT_FRICTION_SIDE);
  assert_int_equal(p.slide_unit, DRUMCA_SLIDE_UNIT_SWEEP);
  assert_true(p.self_term);
  assert_true(p.ny == 64 && p.fbb == 0.7 && p.relax_cap == 9);

  p = changed_reading();
  assert_int_equal(drumca_params_preset(&p, "literal", NULL), DRUMCA_OK);
  assert_int_equal(p.r, 30);
  assert_int_equal(p.x_wall, DRUMCA_WALL_EMPTY);
  assert_int_equal(p.floor, DRUMCA_WALL_EMPTY);
  assert_int_equal(p.friction_side, DRUMCA_FRICTION_UPHILL);
  assert_true(p.fill == DRUMCA_LITERAL_FILL);

  assert_string_equal(drumca_params_preset_name(0), "default");
  assert_string_equal(drumca_params_preset_name(1), "printed");
  assert_string_equal(drumca_params_preset_name(2), "literal");
  assert_null(drumca_params_preset_name(3));
  drumca_error err;
  assert_int_equal(drumca_params_preset(&p, "paper", &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "default, printed, literal"));
}

static void expect_invalid(drumca_params p, const char *needle) {
  drumca_error err;
  assert_int_equal(drumca_params_validate(&p, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, needle));
}

static void test_validation(void **state) {
  (void)state;
  const drumca_params d = drumca_params_default();
  drumca_params p = d;
  p.nx = 9;
  expect_invalid(p, "odd");
  p = d;
  p.nx = 0;
  expect_invalid(p, "nx");
  p = d;
  p.ny = -3;
  expect_invalid(p, "ny");
  p = d;
  p.nz = 0;
  expect_invalid(p, "nz");
  p = d;
  p.h0 = 41;
  expect_invalid(p, "h0");
  p = d;
  p.fill = 1.5;
  expect_invalid(p, "fill");
  p = d;
  p.faa = -0.1;
  expect_invalid(p, "faa");
  p = d;
  p.fbb = NAN;
  expect_invalid(p, "fbb");
  p = d;
  p.lambda = 1.01;
  expect_invalid(p, "lambda");
  p = d;
  p.r = 0;
  expect_invalid(p, "r = 0");
  p = d;
  p.r = 1L << 50; /* 2^50 * 10 * 200 attempts a step would wrap a count */
  expect_invalid(p, "too large");
  p = d;
  p.x_wall = DRUMCA_WALL_PERIODIC;
  expect_invalid(p, "x-wall");
  p = d;
  p.h0 = 40; /* full is allowed: the first rotation will report overflow */
  assert_int_equal(drumca_params_validate(&p, NULL), DRUMCA_OK);
}

static void test_names(void **state) {
  (void)state;
  drumca_wall w;
  assert_int_equal(drumca_wall_parse("periodic", true, &w, NULL), DRUMCA_OK);
  assert_int_equal(w, DRUMCA_WALL_PERIODIC);
  assert_int_equal(drumca_wall_parse("b", false, &w, NULL), DRUMCA_OK);
  assert_int_equal(w, DRUMCA_WALL_B);
  assert_int_equal(drumca_wall_parse("periodic", false, &w, NULL),
                   DRUMCA_EINVAL);
  assert_int_equal(drumca_wall_parse("wood", true, &w, NULL), DRUMCA_EINVAL);
  drumca_slide_unit u;
  assert_int_equal(drumca_slide_unit_parse("attempt", &u, NULL), DRUMCA_OK);
  assert_int_equal(u, DRUMCA_SLIDE_UNIT_ATTEMPT);
  assert_int_equal(drumca_slide_unit_parse("relax", &u, NULL), DRUMCA_OK);
  assert_int_equal(u, DRUMCA_SLIDE_UNIT_RELAX);
  assert_string_equal(drumca_slide_unit_name(DRUMCA_SLIDE_UNIT_RELAX), "relax");
  drumca_error err;
  assert_int_equal(drumca_slide_unit_parse("rest", &u, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "sweep, attempt, relax"));
  drumca_friction_side s;
  assert_int_equal(drumca_friction_side_parse("downhill", &s, NULL), DRUMCA_OK);
  assert_int_equal(s, DRUMCA_FRICTION_DOWNHILL);
  assert_string_equal(drumca_wall_name(DRUMCA_WALL_EMPTY), "empty");
  assert_string_equal(drumca_slide_unit_name(DRUMCA_SLIDE_UNIT_SWEEP), "sweep");
  assert_string_equal(drumca_friction_side_name(DRUMCA_FRICTION_UPHILL),
                      "uphill");
}

/* relax-cap: at least 1, and with slide-unit = relax at most 2^52
 * attempts a step; r stays checked (and unused) under relax. */
static void test_relax_cap_validation(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  drumca_error err;
  p.relax_cap = 0;
  assert_int_equal(drumca_params_validate(&p, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "relax-cap = 0"));
  p.relax_cap = 1;
  p.slide_unit = DRUMCA_SLIDE_UNIT_RELAX;
  assert_int_equal(drumca_params_validate(&p, NULL), DRUMCA_OK);
  p.relax_cap = 2147483647;
  p.ny = 1 << 30;
  assert_int_equal(drumca_params_validate(&p, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "relax-cap"));
  p.slide_unit = DRUMCA_SLIDE_UNIT_SWEEP; /* the cap is then not used */
  p.r = 1;
  assert_int_equal(drumca_params_validate(&p, NULL), DRUMCA_OK);
  p.slide_unit = (drumca_slide_unit)3;
  assert_int_equal(drumca_params_validate(&p, NULL), DRUMCA_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults_are_the_papers),
      cmocka_unit_test(test_presets),
      cmocka_unit_test(test_validation),
      cmocka_unit_test(test_names),
      cmocka_unit_test(test_relax_cap_validation),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
