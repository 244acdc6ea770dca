/*
 * test_atomic.c: io/atomic_file.h, the whole-file replacement: through the
 * handle (commit, abort) and drumca_atomic_install of a file another writer
 * made: success, a missing temp file, a rename into a missing directory.
 * Each failure must be reported naming the file, keep the old PATH and
 * leave no temp file. No link is followed (io/out_file.h): a link at
 * PATH.tmp is refused, a stale temp replaced, and drumca_out_open writes
 * through no link and opens no FIFO, nor do the streams that use it. (Failed
 * fsyncs are injected in tests/safety_test.sh.)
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
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/npy.h"
#include "drumca/timeseries.h"
#include "io/atomic_file.h"
#include "io/out_file.h"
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

/* ------------------------------------------------- no link followed -- */

/* A link at PATH.tmp (to a file, or dangling) is never written through: the
 * open is refused naming it, and neither its target nor PATH changes. */
static void test_open_refuses_linked_tmp(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136], victim[128], gone[128];
  path_in(fx, "run.json", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  path_in(fx, "victim.txt", victim, sizeof victim);
  path_in(fx, "created.txt", gone, sizeof gone);
  put_file(path, "old");
  put_file(victim, "my thesis");
  drumca_error err;
  drumca_atomic_file af;
  const char *const targets[] = {victim, gone};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(symlink(targets[k], tmp), 0);
    assert_int_equal(drumca_atomic_open(&af, path, "wb", &err), DRUMCA_EIO);
    assert_null(af.f);
    assert_non_null(strstr(err.msg, tmp));
    assert_non_null(strstr(err.msg, "symbolic link"));
    assert_int_equal(unlink(tmp), 0); /* it was left in place */
  }
  assert_content(victim, "my thesis");
  assert_false(exists(gone));
  assert_content(path, "old");
}

/* A stale PATH.tmp of ours (a killed writer's) is replaced, not written
 * into: a hard link to another file there leaves that file alone. */
static void test_open_replaces_stale_tmp(void **state) {
  const fixture *fx = *state;
  char path[128], tmp[136], other[128];
  path_in(fx, "stale.csv", path, sizeof path);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  path_in(fx, "other.txt", other, sizeof other);
  put_file(other, "keep me");
  assert_int_equal(link(other, tmp), 0);
  drumca_error err;
  drumca_atomic_file af;
  assert_int_equal(drumca_atomic_open(&af, path, "w", &err), DRUMCA_OK);
  fputs("new", af.f);
  assert_int_equal(drumca_atomic_commit(&af, &err), DRUMCA_OK);
  assert_content(path, "new");
  assert_content(other, "keep me");
  assert_false(exists(tmp));
}

/* drumca_out_open never truncates, appends to or updates a link's target,
 * nor creates a dangling link's target, nor blocks on a FIFO. */
static void test_out_open_refuses_links(void **state) {
  const fixture *fx = *state;
  char link_path[128], victim[128], gone[128], fifo[128];
  path_in(fx, "timeseries.csv", link_path, sizeof link_path);
  path_in(fx, "victim2.txt", victim, sizeof victim);
  path_in(fx, "nowhere.txt", gone, sizeof gone);
  path_in(fx, "fifo", fifo, sizeof fifo);
  put_file(victim, "my thesis");
  const drumca_out_how hows[] = {DRUMCA_OUT_TRUNC, DRUMCA_OUT_APPEND,
                                 DRUMCA_OUT_UPDATE};
  drumca_error err;
  FILE *f;
  for (int k = 0; k < 3; k++) {
    const char *target = k == 1 ? gone : victim;
    assert_int_equal(symlink(target, link_path), 0);
    assert_int_equal(drumca_out_open(link_path, hows[k], &f, &err),
                     hows[k] == DRUMCA_OUT_UPDATE ? DRUMCA_EFORMAT
                                                  : DRUMCA_EIO);
    assert_null(f);
    assert_non_null(strstr(err.msg, "symbolic link"));
    assert_int_equal(unlink(link_path), 0);
  }
  assert_content(victim, "my thesis");
  assert_false(exists(gone));
  assert_int_equal(mkfifo(fifo, 0666), 0);
  for (int k = 0; k < 3; k++) {
    assert_int_equal(drumca_out_open(fifo, hows[k], &f, &err),
                     hows[k] == DRUMCA_OUT_UPDATE ? DRUMCA_EFORMAT
                                                  : DRUMCA_EIO);
    assert_non_null(strstr(err.msg, "not a regular file"));
  }
  /* A plain file: created, appended to, updated. */
  path_in(fx, "plain.txt", link_path, sizeof link_path);
  for (int k = 0; k < 3; k++) {
    assert_int_equal(drumca_out_open(link_path, hows[k], &f, &err), DRUMCA_OK);
    fputs("ab", f);
    assert_int_equal(fclose(f), 0);
  }
  assert_content(link_path, "abab");
}

/* The streams a run writes in place (timeseries.csv, rho_y.npy) neither
 * truncate nor reopen a link's target. */
static void test_streams_refuse_links(void **state) {
  const fixture *fx = *state;
  char ts_path[128], npy_path[128], victim[128];
  path_in(fx, "ts.csv", ts_path, sizeof ts_path);
  path_in(fx, "rho.npy", npy_path, sizeof npy_path);
  path_in(fx, "victim3.txt", victim, sizeof victim);
  put_file(victim, "my thesis");
  assert_int_equal(symlink(victim, ts_path), 0);
  assert_int_equal(symlink(victim, npy_path), 0);
  drumca_error err;
  drumca_timeseries ts;
  assert_int_equal(drumca_timeseries_open(&ts, ts_path, &err), DRUMCA_EIO);
  assert_non_null(strstr(err.msg, "symbolic link"));
  drumca_npy_stream *s = NULL;
  assert_int_equal(drumca_npy_stream_open(npy_path, 3, &s, &err), DRUMCA_EIO);
  assert_null(s);
  assert_int_equal(drumca_npy_stream_open_append(npy_path, 3, 0, &s, &err),
                   DRUMCA_EFORMAT);
  assert_null(s);
  assert_content(victim, "my thesis");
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
      cmocka_unit_test(test_open_refuses_linked_tmp),
      cmocka_unit_test(test_open_replaces_stale_tmp),
      cmocka_unit_test(test_out_open_refuses_links),
      cmocka_unit_test(test_streams_refuse_links),
      cmocka_unit_test(test_install_replaces),
      cmocka_unit_test(test_install_in_cwd),
      cmocka_unit_test(test_install_missing_tmp),
      cmocka_unit_test(test_install_into_missing_dir),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
