/*
 * test_timeseries.c: the exact bytes of timeseries.csv and profile_h.csv for
 * known inputs, so identical runs are seen to give identical files.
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
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/timeseries.h"
#include "tempdir.h"

typedef tempdir_fixture fixture;

static int setup(void **state) { return tempdir_setup(state, "timeseries"); }
static int teardown(void **state) { return tempdir_teardown(state); }

/* The file as a NUL-terminated string. Caller frees. */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  char *buf = malloc(65536);
  assert_non_null(buf);
  const size_t n = fread(buf, 1, 65535, f);
  fclose(f);
  buf[n] = '\0';
  return buf;
}

static void test_header_constant(void **state) {
  (void)state;
  assert_string_equal(drumca_timeseries_header,
                      "t,accepted,surface_b_fraction,radial_index,axial_index,"
                      "k_star,n_bands,mean_h_high,mean_h_low,h_max");
}

static void test_rows_exact_bytes(void **state) {
  const fixture *fx = *state;
  char path[256];
  snprintf(path, sizeof path, "%s/timeseries.csv", fx->dir);
  drumca_timeseries ts;
  drumca_error err = {{0}};
  assert_int_equal(drumca_timeseries_open(&ts, path, &err), DRUMCA_OK);

  /* Right after open the header is already on disk. */
  char *text = slurp(path);
  assert_string_equal(text, "t,accepted,surface_b_fraction,radial_index,"
                            "axial_index,k_star,n_bands,mean_h_high,"
                            "mean_h_low,h_max\n");
  free(text);

  const drumca_sample a = {.t = 1000,
                           .accepted = UINT64_C(18446744073709551615),
                           .surface_b_fraction = 0.1,
                           .radial_index = -0.25,
                           .axial_index = 1.0 / 3.0,
                           .k_star = 0.0,
                           .n_bands = 7,
                           .mean_h_high = 12.5,
                           .mean_h_low = 1e-300,
                           .h_max = 38};
  assert_int_equal(drumca_timeseries_append(&ts, &a, &err), DRUMCA_OK);
  /* Flushed per row: readable before close. */
  text = slurp(path);
  assert_non_null(strstr(text, "\n1000,"));
  free(text);

  const drumca_sample b = {.t = -3,
                           .accepted = 0,
                           .surface_b_fraction = NAN,
                           .radial_index = -NAN,
                           .axial_index = INFINITY,
                           .k_star = 2.0943951023931953,
                           .n_bands = 0,
                           .mean_h_high = -0.0,
                           .mean_h_low = 123456789012345680.0,
                           .h_max = 0};
  assert_int_equal(drumca_timeseries_append(&ts, &b, &err), DRUMCA_OK);
  assert_int_equal(drumca_timeseries_close(&ts, &err), DRUMCA_OK);
  assert_null(ts.f);
  assert_int_equal(drumca_timeseries_close(&ts, &err), DRUMCA_OK);

  text = slurp(path);
  assert_string_equal(
      text,
      "t,accepted,surface_b_fraction,radial_index,axial_index,k_star,n_bands,"
      "mean_h_high,mean_h_low,h_max\n"
      "1000,18446744073709551615,0.10000000000000001,-0.25,"
      "0.33333333333333331,0,7,12.5,1e-300,38\n"
      "-3,0,nan,nan,inf,2.0943951023931953,0,-0,1.2345678901234568e+17,0\n");
  free(text);
}

static void test_round_trip_doubles(void **state) {
  const fixture *fx = *state;
  char path[256];
  snprintf(path, sizeof path, "%s/rt.csv", fx->dir);
  drumca_timeseries ts;
  drumca_error err = {{0}};
  assert_int_equal(drumca_timeseries_open(&ts, path, &err), DRUMCA_OK);
  drumca_sample s = {0};
  s.radial_index = 0.1 + 0.2;
  s.mean_h_low = nextafter(1.0, 2.0);
  assert_int_equal(drumca_timeseries_append(&ts, &s, &err), DRUMCA_OK);
  assert_int_equal(drumca_timeseries_close(&ts, &err), DRUMCA_OK);
  char *text = slurp(path);
  const char *row = strchr(text, '\n');
  assert_non_null(row);
  double f[9];
  assert_int_equal(sscanf(row + 1, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &f[0],
                          &f[1], &f[2], &f[3], &f[4], &f[5], &f[6], &f[7],
                          &f[8]),
                   9);
  assert_true(f[3] == 0.1 + 0.2);
  assert_true(f[8] == nextafter(1.0, 2.0));
  free(text);
}

static void test_open_errors(void **state) {
  const fixture *fx = *state;
  char path[256];
  snprintf(path, sizeof path, "%s/missing/timeseries.csv", fx->dir);
  drumca_timeseries ts;
  drumca_error err = {{0}};
  assert_int_equal(drumca_timeseries_open(&ts, path, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));
  assert_null(ts.f);
  assert_int_equal(drumca_timeseries_close(&ts, &err), DRUMCA_OK);
  const drumca_sample s = {0};
  assert_int_equal(drumca_timeseries_append(&ts, &s, &err), DRUMCA_EINVAL);
}

static void test_profile_bytes(void **state) {
  const fixture *fx = *state;
  char path[256];
  snprintf(path, sizeof path, "%s/profile_h.csv", fx->dir);
  const double h[4] = {3.5, NAN, -NAN, 0.1};
  drumca_error err = {{0}};
  assert_int_equal(drumca_profile_write(path, h, 4, &err), DRUMCA_OK);
  char *text = slurp(path);
  assert_string_equal(text, "x,h_mean\n0,3.5\n1,nan\n2,nan\n"
                            "3,0.10000000000000001\n");
  free(text);
  char tmp[300];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  assert_int_equal(access(tmp, F_OK), -1);

  assert_int_equal(drumca_profile_write(path, NULL, 0, &err), DRUMCA_OK);
  text = slurp(path);
  assert_string_equal(text, "x,h_mean\n");
  free(text);
}

static void test_profile_errors(void **state) {
  const fixture *fx = *state;
  char path[256], tmp[300];
  const double h[1] = {1};
  drumca_error err = {{0}};

  snprintf(path, sizeof path, "%s/missing/profile_h.csv", fx->dir);
  assert_int_equal(drumca_profile_write(path, h, 1, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));

  snprintf(path, sizeof path, "%s/keep.csv", fx->dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("old\n", f);
  fclose(f);
  assert_int_equal(mkdir(tmp, 0700), 0);
  assert_int_equal(drumca_profile_write(path, h, 1, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, path));
  char *text = slurp(path);
  assert_string_equal(text, "old\n");
  free(text);
  assert_int_equal(rmdir(tmp), 0);

  assert_int_equal(drumca_profile_write(path, NULL, 3, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_profile_write(path, h, -1, &err), DRUMCA_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_header_constant),
      cmocka_unit_test(test_rows_exact_bytes),
      cmocka_unit_test(test_round_trip_doubles),
      cmocka_unit_test(test_open_errors),
      cmocka_unit_test(test_profile_bytes),
      cmocka_unit_test(test_profile_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
