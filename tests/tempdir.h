/*
 * tempdir.h: a scratch directory for a test group, made fresh by setup and
 * removed with everything in it by teardown. Include after defining
 * _XOPEN_SOURCE 700 (mkdtemp, nftw).
 */
#ifndef DRUMCA_TEST_TEMPDIR_H
#define DRUMCA_TEST_TEMPDIR_H

#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static inline int tempdir_remove_entry(const char *p, const struct stat *sb,
                                       int flag, struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

/* Makes /tmp/drumca_test_<name>_XXXXXX into dir (>= 64 bytes); 0 on
 * success, -1 on failure. */
static inline int tempdir_make(char *dir, size_t size, const char *name) {
  if (snprintf(dir, size, "/tmp/drumca_test_%s_XXXXXX", name) >= (int)size)
    return -1;
  return mkdtemp(dir) == NULL ? -1 : 0;
}

/* Removes dir and everything below it. */
static inline void tempdir_remove(const char *dir) {
  nftw(dir, tempdir_remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* A cmocka group state that is just the directory, for tests that need no
 * more: tempdir_setup makes it (named after the test), tempdir_teardown
 * removes it. */
typedef struct tempdir_fixture {
  char dir[64];
} tempdir_fixture;

static inline int tempdir_setup(void **state, const char *name) {
  tempdir_fixture *fx = calloc(1, sizeof *fx);
  if (fx == NULL || tempdir_make(fx->dir, sizeof fx->dir, name) != 0) {
    free(fx);
    return -1;
  }
  *state = fx;
  return 0;
}

static inline int tempdir_teardown(void **state) {
  tempdir_fixture *fx = *state;
  tempdir_remove(fx->dir);
  free(fx);
  return 0;
}

#endif
