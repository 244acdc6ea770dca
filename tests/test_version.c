/*
 * test_version.c: drumca_version(), the library's own version, is the
 * version the headers give (DRUMCA_VERSION and its parts): the test links
 * the library it was built with, so the two must agree.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>

#include "drumca/version.h"

static void test_runtime_is_compile_time(void **state) {
  (void)state;
  assert_non_null(drumca_version());
  assert_string_equal(drumca_version(), DRUMCA_VERSION);
  char parts[64];
  snprintf(parts, sizeof parts, "%d.%d.%d", DRUMCA_VERSION_MAJOR,
           DRUMCA_VERSION_MINOR, DRUMCA_VERSION_PATCH);
  assert_string_equal(drumca_version(), parts);
  assert_int_equal(DRUMCA_VERSION_NUMBER, DRUMCA_VERSION_MAJOR * 1000000 +
                                              DRUMCA_VERSION_MINOR * 1000 +
                                              DRUMCA_VERSION_PATCH);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_runtime_is_compile_time),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
