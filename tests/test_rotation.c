/*
 * test_rotation.c: Rule 2 on a small labelled lattice: the mirrored
 * transfer of bottom particles, conservation, overflow reported with the
 * state untouched, and empty low columns feeding nothing.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/rotation.h"
#include "testutil.h"

/* nx = 4: high side x = 0, 1; low side x = 2, 3. Column xl = 3 feeds
 * xh = 0 and xl = 2 feeds xh = 1 (xh = nx - 1 - xl). */
static void test_mirror_mapping(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(4, 2, 6, &lat, NULL), DRUMCA_OK);
  set_col(lat, 0, 0, "AA");
  set_col(lat, 1, 0, "B");
  set_col(lat, 2, 0, "BAA");
  set_col(lat, 3, 0, "ABB");
  set_col(lat, 0, 1, "");
  set_col(lat, 1, 1, "BBBB");
  set_col(lat, 2, 1, "A");
  set_col(lat, 3, 1, "BA");
  assert_int_equal(drumca_rotate(lat, NULL), DRUMCA_OK);
  char b[8];
  /* (3,0) "ABB" loses its bottom A to the bottom of (0,0): "AAA"; */
  assert_string_equal(col_str(lat, 0, 0, b), "AAA");
  assert_string_equal(col_str(lat, 3, 0, b), "BB");
  /* (2,0) "BAA" loses B to the bottom of (1,0) "B": "BB". */
  assert_string_equal(col_str(lat, 1, 0, b), "BB");
  assert_string_equal(col_str(lat, 2, 0, b), "AA");
  /* y = 1: (3,1) "BA" -> (0,1) gets "B"; (2,1) "A" -> (1,1) "ABBBB". */
  assert_string_equal(col_str(lat, 0, 1, b), "B");
  assert_string_equal(col_str(lat, 3, 1, b), "A");
  assert_string_equal(col_str(lat, 1, 1, b), "ABBBB");
  assert_string_equal(col_str(lat, 2, 1, b), "");
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_OK);
  drumca_lattice_free(lat);
}

/* Wider box, nx = 10: every low column xl feeds 9 - xl; a marked B at the
 * bottom of each low column of an all-A box lands at the bottom of exactly
 * that column. */
static void test_mirror_mapping_wide(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(10, 1, 8, &lat, NULL), DRUMCA_OK);
  fill_all(lat, "AAA");
  set_col(lat, 7, 0, "BAA");
  assert_int_equal(drumca_rotate(lat, NULL), DRUMCA_OK);
  char b[16];
  for (int x = 0; x < 5; x++)
    assert_string_equal(col_str(lat, x, 0, b), x == 2 ? "BAAA" : "AAAA");
  for (int x = 5; x < 10; x++)
    assert_string_equal(col_str(lat, x, 0, b), "AA");
  drumca_lattice_free(lat);
}

static void test_conservation(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(6, 3, 10, &lat, NULL), DRUMCA_OK);
  const char *cols[] = {"AB", "BBA", "", "ABABA", "B", "AAAA"};
  for (int x = 0; x < 6; x++)
    for (int y = 0; y < 3; y++)
      set_col(lat, x, y, cols[(x + y) % 6]);
  uint64_t before[3], after[3];
  drumca_lattice_count(lat, before);
  for (int i = 0; i < 5; i++)
    assert_int_equal(drumca_rotate(lat, NULL), DRUMCA_OK);
  drumca_lattice_count(lat, after);
  assert_int_equal(before[1], after[1]);
  assert_int_equal(before[2], after[2]);
  assert_int_equal(drumca_lattice_check(lat, NULL), DRUMCA_OK);
  drumca_lattice_free(lat);
}

/* (0, 1) full and (3, 1) non-empty: overflow, named, nothing moved. An
 * empty low column beside a full high one feeds nothing: no overflow. */
static void test_overflow_and_empty_low(void **state) {
  (void)state;
  drumca_lattice *lat;
  assert_int_equal(drumca_lattice_alloc(4, 2, 3, &lat, NULL), DRUMCA_OK);
  set_col(lat, 0, 0, "AAA");
  set_col(lat, 3, 0, "");
  set_col(lat, 1, 0, "B");
  set_col(lat, 2, 0, "A");
  assert_int_equal(drumca_rotate(lat, NULL), DRUMCA_OK);
  char b[8];
  assert_string_equal(col_str(lat, 0, 0, b), "AAA");
  assert_string_equal(col_str(lat, 1, 0, b), "AB");

  set_col(lat, 0, 1, "BBB");
  set_col(lat, 3, 1, "A");
  const size_t cells = 4 * 2 * 3;
  uint8_t *copy = malloc(cells);
  memcpy(copy, lat->sigma, cells);
  drumca_error err;
  assert_int_equal(drumca_rotate(lat, &err), DRUMCA_EOVERFLOW);
  assert_non_null(strstr(err.msg, "x = 0, y = 1"));
  assert_non_null(strstr(err.msg, "--nz"));
  assert_memory_equal(copy, lat->sigma, cells);
  assert_int_equal(lat->h[drumca_col(lat, 3, 1)], 1);
  free(copy);
  drumca_lattice_free(lat);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mirror_mapping),
      cmocka_unit_test(test_mirror_mapping_wide),
      cmocka_unit_test(test_conservation),
      cmocka_unit_test(test_overflow_and_empty_low),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
