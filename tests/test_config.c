/* test_config.c: settings by name, INI files, and run-level validation. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "drumca/config.h"

static void expect_error(drumca_config *cfg, const char *name,
                         const char *value, const char *needle) {
  drumca_error err;
  assert_int_equal(drumca_config_set(cfg, name, value, &err), DRUMCA_EINVAL);
  if (strstr(err.msg, needle) == NULL)
    fail_msg("message '%s' lacks '%s'", err.msg, needle);
}

static void test_set_by_name(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  assert_int_equal(drumca_config_set(&cfg, "nx", "12", NULL), DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "fbb", "0.7", NULL), DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "end-wall", "periodic", NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "self-term", "off", NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "seed", "18446744073709551615",
                                     NULL),
                   DRUMCA_OK);
  assert_int_equal(cfg.model.nx, 12);
  assert_true(cfg.model.fbb == 0.7);
  assert_int_equal(cfg.model.end_wall, DRUMCA_WALL_PERIODIC);
  assert_false(cfg.model.self_term);
  assert_true(cfg.model.seed == UINT64_MAX);
  drumca_config_free(&cfg);
}

static void test_bad_values(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  expect_error(&cfg, "nx", "ten", "not an integer");
  expect_error(&cfg, "nx", "-4", "out of range");
  expect_error(&cfg, "nx", "99999999999999999999", "out of range");
  expect_error(&cfg, "lambda", "1.5", "lambda");
  expect_error(&cfg, "faa", "nan", "not a finite number");
  expect_error(&cfg, "fab", "0.4x", "not a finite number");
  expect_error(&cfg, "seed", "-1", "seed");
  expect_error(&cfg, "end-wall", "wood", "end-wall");
  expect_error(&cfg, "x-wall", "periodic", "x-wall");
  expect_error(&cfg, "slide-unit", "rotation", "slide-unit");
  expect_error(&cfg, "snapshot-at", "10,x", "snapshot-at");
  expect_error(&cfg, "colour", "red", "unknown setting 'colour'");
  expect_error(&cfg, "sample-every", "0", "sample-every");
  drumca_config_free(&cfg);
}

static void test_h0_and_fill_exclusive(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  assert_int_equal(drumca_config_set(&cfg, "h0", "9", NULL), DRUMCA_OK);
  assert_int_equal(drumca_params_h0(&cfg.model), 9);
  assert_int_equal(drumca_config_set(&cfg, "fill", "0.25", NULL), DRUMCA_OK);
  assert_int_equal(drumca_params_h0(&cfg.model), 10); /* round(0.25 * 40) */
  drumca_config_free(&cfg);
}

static void test_snapshots_sorted_unique(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  assert_int_equal(drumca_config_set(&cfg, "snapshot-at", "100,0,50,100", NULL),
                   DRUMCA_OK);
  assert_int_equal(cfg.n_snapshots, 3);
  assert_int_equal(cfg.snapshot_at[0], 0);
  assert_int_equal(cfg.snapshot_at[1], 50);
  assert_int_equal(cfg.snapshot_at[2], 100);
  assert_int_equal(drumca_config_validate(&cfg, NULL), DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "snapshot-at", "2000", NULL),
                   DRUMCA_OK);
  drumca_error err;
  assert_int_equal(drumca_config_validate(&cfg, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, "after the last step"));
  assert_int_equal(drumca_config_set(&cfg, "snapshot-at", "none", NULL),
                   DRUMCA_OK);
  assert_int_equal(cfg.n_snapshots, 0);
  drumca_config_free(&cfg);
}

static char *write_temp(const char *text) {
  char *path = strdup("/tmp/drumca_test_config_XXXXXX");
  const int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  return path;
}

static void test_ini(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  char *path = write_temp("# a drumca run\n[run]\nny = 64\nfbb = 1.2 ; Fig. 4\n"
                          "end-wall = periodic\n\nsteps=25\n");
  assert_int_equal(drumca_config_load_ini(&cfg, path, NULL), DRUMCA_OK);
  assert_int_equal(cfg.model.ny, 64);
  assert_true(cfg.model.fbb == 1.2);
  assert_int_equal(cfg.steps, 25);
  assert_int_equal(cfg.model.end_wall, DRUMCA_WALL_PERIODIC);
  remove(path);
  free(path);

  drumca_error err;
  path = write_temp("ny = 64\nnx = 7x\n");
  assert_int_equal(drumca_config_load_ini(&cfg, path, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, ":2: nx"));
  remove(path);
  free(path);

  path = write_temp("ny = 64\nthis is not ini\nnx = 8\n");
  assert_int_equal(drumca_config_load_ini(&cfg, path, &err), DRUMCA_EINVAL);
  assert_non_null(strstr(err.msg, ":2:"));
  remove(path);
  free(path);

  path = write_temp("config = other.ini\n");
  assert_int_equal(drumca_config_load_ini(&cfg, path, &err), DRUMCA_EINVAL);
  remove(path);
  free(path);

  assert_int_equal(drumca_config_load_ini(&cfg, "/nonexistent/x.ini", &err),
                   DRUMCA_EIO);
  assert_non_null(strstr(err.msg, "/nonexistent/x.ini"));
  drumca_config_free(&cfg);
}

/* A preset sets the reading's open choices and leaves the rest. */
static void test_presets(void **state) {
  (void)state;
  drumca_config cfg;
  drumca_config_init(&cfg);
  assert_int_equal(drumca_config_set(&cfg, "fbb", "0.7", NULL), DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "friction-side", "downhill", NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_config_set(&cfg, "preset", "literal", NULL),
                   DRUMCA_OK);
  assert_int_equal(cfg.model.friction_side, DRUMCA_FRICTION_UPHILL);
  assert_true(cfg.model.self_term);
  assert_true(cfg.model.fill == DRUMCA_LITERAL_FILL && cfg.model.h0 < 0);
  assert_true(cfg.model.fbb == 0.7);
  assert_int_equal(drumca_config_set(&cfg, "preset", "default", NULL),
                   DRUMCA_OK);
  assert_int_equal(cfg.model.friction_side, DRUMCA_DEFAULT_FRICTION_SIDE);
  drumca_error err;
  assert_int_equal(drumca_config_set(&cfg, "preset", "paper", &err),
                   DRUMCA_EINVAL);
  drumca_config_free(&cfg);
}

static void test_settings_table(void **state) {
  (void)state;
  size_t n = 0;
  while (drumca_config_setting(n) != NULL)
    n++;
  /* The core contract's flags (issue: nx ny nz h0 fill faa fab fbb r lambda
   * steps seed end-wall x-wall floor slide-unit friction-side self-term
   * sample-every snapshot-at out) plus preset, engine, sectors, threads,
   * average-from, force, progress, checkpoint-every. */
  assert_int_equal(n, 29);
  assert_true(drumca_config_is_switch("force"));
  assert_false(drumca_config_is_switch("nx"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_set_by_name),
      cmocka_unit_test(test_bad_values),
      cmocka_unit_test(test_h0_and_fill_exclusive),
      cmocka_unit_test(test_snapshots_sorted_unique),
      cmocka_unit_test(test_ini),
      cmocka_unit_test(test_presets),
      cmocka_unit_test(test_settings_table),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
