/*
 * test_averages.c: time averages of h, rho and grad h against hand
 * calculations (the gradient convention is numpy.gradient's, worked by hand
 * below).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "drumca/averages.h"
#include "testutil.h"

/* nx = 3, ny = 4, heights h(x, y) = x + 2y (column (x, y) "A...A" with a B
 * on top when x = 1). dh/dx = 1 everywhere (central (h(x+1) - h(x-1)) / 2 =
 * 1 inside, one-sided 1 at the edges); dh/dy = 2 everywhere likewise. */
static void test_linear_ramp(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(3, 4, 16, &lat, NULL), DRUMCA_OK);
  char col[16];
  for (int x = 0; x < 3; x++)
    for (int y = 0; y < 4; y++) {
      const int h = x + 2 * y;
      for (int z = 0; z < h; z++)
        col[z] = (x == 1 && z == h - 1) ? 'B' : 'A';
      col[h] = '\0';
      set_col(lat, x, y, col);
    }
  drumca_averages *avg = averages_or_null(3, 4, false, NULL);
  double h[12], rho[12], grad[24];
  drumca_averages_h(avg, h);
  assert_true(isnan(h[0]));
  assert_int_equal(drumca_averages_add(avg, lat, NULL), DRUMCA_OK);
  assert_int_equal(drumca_averages_add(avg, lat, NULL), DRUMCA_OK);
  assert_int_equal(drumca_averages_samples(avg), 2);
  drumca_averages_h(avg, h);
  drumca_averages_rho(avg, rho);
  drumca_averages_grad(avg, grad);
  for (int x = 0; x < 3; x++)
    for (int y = 0; y < 4; y++) {
      const int c = x * 4 + y, hh = x + 2 * y;
      assert_true(h[c] == hh);
      /* one B of hh particles when x = 1 (none in the empty column) */
      assert_true(rho[c] == (x == 1 && hh > 0 ? 1.0 / hh : 0.0));
      assert_true(grad[c] == 1.0);
      assert_true(grad[12 + c] == 2.0);
    }
  drumca_averages_free(avg);
  drumca_lattice_free(lat);
}

/* ny = 4, heights along y 0, 4, 1, 1 at every x (nx = 2). numpy.gradient:
 * y = 0: 4 - 0 = 4; y = 1: (1 - 0) / 2 = 0.5; y = 2: (1 - 4) / 2 = -1.5;
 * y = 3: 1 - 1 = 0. Periodic: y = 0: (4 - 1) / 2 = 1.5; y = 3: (0 - 1) / 2
 * = -0.5; inside unchanged. */
static void test_edges_and_periodic(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(2, 4, 8, &lat, NULL), DRUMCA_OK);
  const char *cols[4] = {"", "AAAA", "B", "A"};
  for (int x = 0; x < 2; x++)
    for (int y = 0; y < 4; y++)
      set_col(lat, x, y, cols[y]);
  double grad[16];
  drumca_averages *avg = averages_or_null(2, 4, false, NULL);
  drumca_averages_add(avg, lat, NULL);
  drumca_averages_grad(avg, grad);
  const double walls[4] = {4, 0.5, -1.5, 0};
  for (int y = 0; y < 4; y++) {
    assert_true(grad[8 + y] == walls[y]);
    assert_true(grad[y] == 0.0); /* equal heights across x */
  }
  drumca_averages_free(avg);
  avg = averages_or_null(2, 4, true, NULL);
  drumca_averages_add(avg, lat, NULL);
  drumca_averages_grad(avg, grad);
  const double ring[4] = {1.5, 0.5, -1.5, -0.5};
  for (int y = 0; y < 4; y++)
    assert_true(grad[8 + y] == ring[y]);
  drumca_averages_free(avg);
  drumca_lattice_free(lat);
}

static void test_shape_checked(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(2, 4, 8, &lat, NULL), DRUMCA_OK);
  drumca_averages *avg = averages_or_null(2, 5, false, NULL);
  drumca_error err;
  assert_int_equal(drumca_averages_add(avg, lat, &err), DRUMCA_EINVAL);
  assert_int_equal(drumca_averages_samples(avg), 0);
  assert_null(averages_or_null(0, 5, false, &err));
  drumca_averages_free(avg);
  drumca_lattice_free(lat);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linear_ramp),
      cmocka_unit_test(test_edges_and_periodic),
      cmocka_unit_test(test_shape_checked),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
