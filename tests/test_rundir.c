/*
 * test_rundir.c: the reader of a run directory (src/io/rundir_read.h) on
 * hand-made files: run.json's parameters, missing files with and without
 * `absent`, the tables, the arrays in their own dtype, rho_y's and the
 * snapshots' checks, and which names are snapshots.
 */
#define _XOPEN_SOURCE 700

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/npy.h"
#include "io/rundir_read.h"
#include "tempdir.h"

static int setup(void **state) { return tempdir_setup(state, "rundir"); }

static const char *dir_of(void **state) {
  return ((tempdir_fixture *)*state)->dir;
}

static void write_file(const char *dir, const char *name, const char *text) {
  char p[160];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
  assert_int_equal(fclose(f), 0);
}

static void write_npy(const char *dir, const char *name, drumca_npy_dtype dt,
                      const void *data, const size_t *shape, int ndim) {
  char p[160];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  drumca_error err;
  assert_int_equal(drumca_npy_write(p, dt, data, shape, ndim, &err), DRUMCA_OK);
}

static void expect_msg(const drumca_error *err, const char *needle) {
  if (strstr(err->msg, needle) == NULL)
    fail_msg("message '%s' lacks '%s'", err->msg, needle);
}

static void test_info(void **state) {
  const char *dir = dir_of(state);
  drumca_rundir_info info;
  drumca_error err = {{0}};
  assert_int_equal(drumca_rundir_read_info(dir, &info, &err), DRUMCA_EINVAL);
  expect_msg(&err, "is not a drumca run directory (no run.json)");
  char *text = (char *)1;
  size_t len = 9;
  bool absent = false;
  assert_int_equal(drumca_rundir_read_json(dir, &text, &len, &absent, &err),
                   DRUMCA_OK);
  assert_true(absent);
  assert_null(text);
  write_file(dir, "run.json", "[1, 2]");
  assert_int_equal(drumca_rundir_read_json(dir, &text, &len, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "not a JSON object");
  assert_int_equal(drumca_rundir_read_info(dir, &info, &err), DRUMCA_EFORMAT);
  expect_msg(&err, "no \"parameters\" object");
  write_file(dir, "run.json",
             "{\"status\": \"completed\", \"steps_done\": 30, \"parameters\": "
             "{\"nx\": 4, \"ny\": 6, \"nz\": 5, \"steps\": 30, \"fab\": 0.5, "
             "\"r\": 2}}");
  assert_int_equal(drumca_rundir_read_info(dir, &info, &err), DRUMCA_OK);
  assert_int_equal(info.nx, 4);
  assert_int_equal(info.ny, 6);
  assert_int_equal(info.nz, 5);
  assert_int_equal(info.steps, 30);
  assert_int_equal(info.steps_done, 30);
  assert_int_equal(info.r, 2);
  assert_int_equal(info.h0, -1);
  assert_true(info.fab == 0.5 && isnan(info.faa));
  assert_string_equal(info.status, "completed");
  assert_int_equal(drumca_rundir_read_json(dir, &text, &len, NULL, &err),
                   DRUMCA_OK);
  assert_int_equal(len, strlen(text));
  assert_non_null(strstr(text, "\"completed\""));
  free(text);
  write_file(dir, "run.json",
             "{\"parameters\": {\"nx\": 4.5, \"ny\": 6, "
             "\"nz\": 5, \"steps\": 30}}");
  assert_int_equal(drumca_rundir_read_info(dir, &info, &err), DRUMCA_EFORMAT);
  expect_msg(&err, "parameters.nx = 4.5 is not an integer");
}

static void test_tables(void **state) {
  const char *dir = dir_of(state);
  drumca_table t;
  drumca_error err = {{0}};
  bool absent = false;
  assert_int_equal(drumca_rundir_read_timeseries(dir, &t, NULL, &err),
                   DRUMCA_EINVAL);
  expect_msg(&err, "(no timeseries.csv)");
  assert_int_equal(drumca_rundir_read_timeseries(dir, &t, &absent, &err),
                   DRUMCA_OK);
  assert_true(absent);
  write_file(dir, "timeseries.csv", "k_star\n1\n");
  assert_int_equal(drumca_rundir_read_timeseries(dir, &t, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "no column 't'");
  write_file(dir, "timeseries.csv", "t,k_star\n0,1\n5,2\n");
  assert_int_equal(drumca_rundir_read_timeseries(dir, &t, &absent, &err),
                   DRUMCA_OK);
  assert_false(absent);
  assert_int_equal(t.nrows, 2);
  drumca_table_free(&t);

  /* The profile: absent, only a header (no profile), wrong, right. */
  double *h = (double *)1;
  assert_int_equal(drumca_rundir_read_profile(dir, 3, 5, &h, &absent, &err),
                   DRUMCA_OK);
  assert_true(absent);
  assert_null(h);
  write_file(dir, "profile_h.csv", "x,h_mean\n");
  assert_int_equal(drumca_rundir_read_profile(dir, 3, 5, &h, &absent, &err),
                   DRUMCA_OK);
  assert_false(absent);
  assert_null(h);
  write_file(dir, "profile_h.csv", "x,h_mean\n0,1\n1,2\n");
  assert_int_equal(drumca_rundir_read_profile(dir, 3, 5, &h, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "2 rows, run.json has nx = 3");
  write_file(dir, "profile_h.csv", "h_mean\n1\n2\n3\n");
  assert_int_equal(drumca_rundir_read_profile(dir, 3, 5, &h, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "needs columns x and h_mean");
  write_file(dir, "profile_h.csv", "x,h_mean\n0,4\n1,nan\n2,1.5\n");
  assert_int_equal(drumca_rundir_read_profile(dir, 3, 5, &h, NULL, &err),
                   DRUMCA_OK);
  assert_true(h[0] == 4.0 && isnan(h[1]) && h[2] == 1.5);
  free(h);
}

static void test_arrays(void **state) {
  const char *dir = dir_of(state);
  drumca_error err = {{0}};
  const float f[6] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f, 0.125f};
  const size_t shape[2] = {2, 3};
  write_npy(dir, "rho_y.npy", DRUMCA_NPY_F32, f, shape, 2);
  /* Any shape, in its own dtype. */
  drumca_rundir_array a;
  assert_int_equal(
      drumca_rundir_read_array(dir, "rho_y.npy", 0, NULL, &a, NULL, &err),
      DRUMCA_OK);
  assert_int_equal(a.dtype, DRUMCA_NPY_F32);
  assert_int_equal(a.ndim, 2);
  assert_int_equal(a.shape[0], 2);
  assert_int_equal(a.shape[1], 3);
  assert_int_equal(a.count, 6);
  assert_memory_equal(a.data, f, sizeof f);
  drumca_rundir_array_free(&a);
  drumca_rundir_array_free(NULL);
  /* As rho_y: doubles, any row count, ny fixed. */
  double *rho = NULL;
  size_t rows = 0;
  assert_int_equal(drumca_rundir_read_rho(dir, 3, &rho, &rows, NULL, &err),
                   DRUMCA_OK);
  assert_int_equal(rows, 2);
  assert_true(rho[5] == 0.125);
  free(rho);
  assert_int_equal(drumca_rundir_read_rho(dir, 4, &rho, &rows, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "rho_y.npy: shape (2, 3), run.json implies (0, 4)");
  assert_null(rho);
  const float out_of_range[3] = {0.5f, 1.5f, 0.0f};
  const size_t row[2] = {1, 3};
  write_npy(dir, "rho_y.npy", DRUMCA_NPY_F32, out_of_range, row, 2);
  assert_int_equal(drumca_rundir_read_rho(dir, 3, &rho, &rows, NULL, &err),
                   DRUMCA_EFORMAT);
  expect_msg(&err, "not in [0, 1]");
  /* A map of the right shape, absent maps, a truncated one. */
  const double g[2 * 2 * 3] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const size_t field[3] = {2, 2, 3};
  write_npy(dir, "grad_h.npy", DRUMCA_NPY_F64, g, field, 3);
  double *v = NULL;
  bool absent = true;
  assert_int_equal(
      drumca_rundir_read_map(dir, DRUMCA_MAP_GRAD_H, 2, 3, &v, &absent, &err),
      DRUMCA_OK);
  assert_false(absent);
  assert_memory_equal(v, g, sizeof g);
  free(v);
  assert_int_equal(
      drumca_rundir_read_map(dir, DRUMCA_MAP_H_XY, 2, 3, &v, &absent, &err),
      DRUMCA_OK);
  assert_true(absent);
  assert_null(v);
  assert_int_equal(
      drumca_rundir_read_map(dir, DRUMCA_MAP_H_XY, 2, 3, &v, NULL, &err),
      DRUMCA_EIO);
  expect_msg(&err, "h_xy.npy");
  char p[160], q[160];
  snprintf(p, sizeof p, "%s/grad_h.npy", dir);
  snprintf(q, sizeof q, "%s/flux_a.npy", dir);
  FILE *in = fopen(p, "rb"), *cut = fopen(q, "wb");
  assert_true(in != NULL && cut != NULL);
  char buf[512];
  const size_t n = fread(buf, 1, sizeof buf, in);
  assert_int_equal(fwrite(buf, 1, n - 8, cut), n - 8);
  fclose(in);
  assert_int_equal(fclose(cut), 0);
  assert_int_equal(
      drumca_rundir_read_map(dir, DRUMCA_MAP_FLUX_A, 2, 3, &v, NULL, &err),
      DRUMCA_EFORMAT);
  expect_msg(&err, "flux_a.npy: truncated");
  assert_string_equal(drumca_rundir_map_file(DRUMCA_MAP_FLUX_B), "flux_b.npy");
  assert_null(drumca_rundir_map_file(DRUMCA_MAP_COUNT));
}

static void test_snapshots(void **state) {
  const char *dir = dir_of(state);
  drumca_error err = {{0}};
  long *steps = (long *)1;
  size_t n = 9;
  assert_int_equal(drumca_rundir_snapshots(dir, &steps, &n, &err), DRUMCA_OK);
  assert_int_equal(n, 0);
  assert_null(steps);
  /* Only sigma_<t>.npy with t in canonical decimal is a snapshot. */
  const uint8_t good[2 * 1 * 3] = {2, 1, 0, 1, 0, 0};
  const size_t shape[3] = {2, 1, 3};
  write_npy(dir, "sigma_20.npy", DRUMCA_NPY_U8, good, shape, 3);
  write_npy(dir, "sigma_0.npy", DRUMCA_NPY_U8, good, shape, 3);
  write_npy(dir, "sigma_3.npy", DRUMCA_NPY_U8, good, shape, 3);
  static const char *const others[] = {
      "sigma_05.npy",    "sigma_00.npy",
      "sigma_.npy",      "sigma_-1.npy",
      "sigma_1x.npy",    "sigma_4.vti",
      "sigma_4.npy.tmp", "sigma_9223372036854775808.npy"};
  for (size_t i = 0; i < sizeof others / sizeof others[0]; i++)
    write_file(dir, others[i], "junk");
  assert_int_equal(drumca_rundir_snapshots(dir, &steps, &n, &err), DRUMCA_OK);
  assert_int_equal(n, 3);
  assert_true(steps[0] == 0 && steps[1] == 3 && steps[2] == 20);
  free(steps);

  uint8_t *sigma = NULL;
  size_t got[3];
  bool absent = false;
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 20, NULL, &sigma, got, &absent, &err),
      DRUMCA_OK);
  assert_false(absent);
  assert_true(got[0] == 2 && got[1] == 1 && got[2] == 3);
  assert_memory_equal(sigma, good, sizeof good);
  free(sigma);
  const size_t want[3] = {2, 2, 3};
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 20, want, &sigma, got, NULL, &err),
      DRUMCA_EFORMAT);
  expect_msg(&err, "shape (2, 1, 3), run.json implies (2, 2, 3)");
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 7, NULL, &sigma, got, &absent, &err),
      DRUMCA_OK);
  assert_true(absent);
  assert_null(sigma);
  const uint8_t three[6] = {2, 3, 0, 0, 0, 0};
  write_npy(dir, "sigma_3.npy", DRUMCA_NPY_U8, three, shape, 3);
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 3, NULL, &sigma, got, NULL, &err),
      DRUMCA_EFORMAT);
  expect_msg(&err, "value 3 at cell 1");
  const uint8_t hole[6] = {1, 0, 2, 0, 0, 0};
  write_npy(dir, "sigma_3.npy", DRUMCA_NPY_U8, hole, shape, 3);
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 3, NULL, &sigma, got, NULL, &err),
      DRUMCA_EFORMAT);
  expect_msg(&err, "column (x=0, y=0) is not packed");
  const float fl[6] = {0};
  write_npy(dir, "sigma_3.npy", DRUMCA_NPY_F32, fl, shape, 3);
  assert_int_equal(
      drumca_rundir_read_snapshot(dir, 3, NULL, &sigma, got, NULL, &err),
      DRUMCA_EFORMAT);
  expect_msg(&err, "dtype is not uint8");
  assert_null(sigma);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_info, setup, tempdir_teardown),
      cmocka_unit_test_setup_teardown(test_tables, setup, tempdir_teardown),
      cmocka_unit_test_setup_teardown(test_arrays, setup, tempdir_teardown),
      cmocka_unit_test_setup_teardown(test_snapshots, setup, tempdir_teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
