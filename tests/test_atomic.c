/*
 * test_atomic.c: io/atomic_file.h, the whole-file replacement: through the
 * handle (commit, abort) and drumca_atomic_install of a file another writer
 * made: success, a missing temp file, a rename into a missing directory.
 * Each failure must be reported naming the file, keep the old PATH and
 * leave no temp file. (Failed fsyncs are injected in tests/safety_test.sh.)
 */
#define _XOPEN_SOURCE 700

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/atomic_file.h"
#include "tempdir.h"

typedef tempdir_fixture fixture;

static int setup(void **state) { return tempdir_setup(state, "atomic"); }
static int teardown(void **state) { return tempdir_teardown(state); }

static void path_in(const fixture *fx, const char *name, char *out,
                    size_t cap) {
  const int n = snprintf(out, cap, "%s/%s", fx->dir, name);
  assert_true(n > 0 && (size_t)n < cap);
}

static void put_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
  assert_int_equal(fclose(f), 0);
}

/* Asserts that path holds exactly text. */
static void assert_content(const char *path, const char *text) {
  char buf[64] = {0};
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  const size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  assert_int_equal(n, strlen(text));
  assert_string_equal(buf, text);
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

/* ------------------------------------------------------------ handle -- */

static void test_commit_replaces(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136];
  path_in(fx, "commit.txt", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  put_file(path, "old");
  drumca_error err;
  drumca_atomic_file af;
  assert_int_equal(drumca_atomic_open(&af, path, "wb", &err), DRUMCA_OK);
  assert_string_equal(af.tmp, tmp);
  fputs("new content", af.f);
  assert_content(path, "old"); /* untouched until the commit */
  assert_int_equal(drumca_atomic_commit(&af, &err), DRUMCA_OK);
  assert_content(path, "new content");
  assert_false(exists(tmp));
  drumca_atomic_abort(&af); /* inert after a commit */
  assert_content(path, "new content");
}

static void test_abort_keeps_old(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136];
  path_in(fx, "abort.txt", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  put_file(path, "old");
  drumca_error err;
  drumca_atomic_file af;
  assert_int_equal(drumca_atomic_open(&af, path, "wb", &err), DRUMCA_OK);
  fputs("half", af.f);
  drumca_atomic_abort(&af);
  drumca_atomic_abort(&af); /* a second abort does nothing */
  assert_content(path, "old");
  assert_false(exists(tmp));
}

/* ----------------------------------------------------------- install -- */

static void test_install_replaces(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136];
  path_in(fx, "fig.png", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  put_file(path, "old");
  put_file(tmp, "new");
  drumca_error err;
  assert_int_equal(drumca_atomic_install(tmp, path, &err), DRUMCA_OK);
  assert_content(path, "new");
  assert_false(exists(tmp));
  /* A first file (no old PATH) comes in the same way. */
  path_in(fx, "first.npy", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  put_file(tmp, "first");
  assert_int_equal(drumca_atomic_install(tmp, path, &err), DRUMCA_OK);
  assert_content(path, "first");
  assert_false(exists(tmp));
}

/* A PATH with no directory part: the directory synced is ".". */
static void test_install_in_cwd(void **state) {
  const fixture *fx = *state;
  char here[4096];
  assert_non_null(getcwd(here, sizeof here));
  assert_int_equal(chdir(fx->dir), 0);
  put_file("cwd.txt.tmp", "cwd");
  drumca_error err;
  const drumca_status st =
      drumca_atomic_install("cwd.txt.tmp", "cwd.txt", &err);
  const int moved = exists("cwd.txt") && !exists("cwd.txt.tmp");
  assert_int_equal(chdir(here), 0);
  assert_int_equal(st, DRUMCA_OK);
  assert_true(moved);
}

static void test_install_missing_tmp(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136];
  path_in(fx, "missing.csv", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  put_file(path, "old");
  drumca_error err;
  assert_int_equal(drumca_atomic_install(tmp, path, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, "cannot open"));
  assert_non_null(strstr(err.msg, tmp));
  assert_non_null(strstr(err.msg, "No such file"));
  assert_content(path, "old");
  assert_false(exists(tmp));
}

static void test_install_into_missing_dir(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136];
  path_in(fx, "gone/out.npy", path, sizeof path);
  path_in(fx, "out.npy.tmp", tmp, sizeof tmp);
  put_file(tmp, "new");
  drumca_error err;
  assert_int_equal(drumca_atomic_install(tmp, path, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, "cannot rename"));
  assert_non_null(strstr(err.msg, tmp));
  assert_non_null(strstr(err.msg, path));
  assert_false(exists(path));
  assert_false(exists(tmp)); /* the failed install removed it */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_commit_replaces),
      cmocka_unit_test(test_abort_keeps_old),
      cmocka_unit_test(test_install_replaces),
      cmocka_unit_test(test_install_in_cwd),
      cmocka_unit_test(test_install_missing_tmp),
      cmocka_unit_test(test_install_into_missing_dir),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
