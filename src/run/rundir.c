/*
 * rundir.c: run directories (run.h, "run directories"): their lock, the
 * names of the files drumca writes into them, and making them.
 *
 * Invariants: while a process holds DIR/.drumca.lock (flock), every other
 * run, resume or sweep job on DIR is refused before it writes anything;
 * the lock file itself is never removed (unlinking it would let a process
 * that opened the old file and one that creates a new one both "hold" it).
 * drumca_rundir_is_run_file is true exactly for the names drumca writes,
 * so a clear that removes only those never removes a file drumca did not
 * write; and a run or resume starts only when each of those names in its
 * directory is a regular file (drumca_rundir_check_outputs), so that no
 * output of it goes through a link or stops at a directory after the
 * steps.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/run.h"
#include "io/out_file.h"
#include "io/rundir_read.h"

/* ---------------------------------------------------------------- lock -- */

static int lock_path(const char *dir, char *buf, size_t size) {
  const int n = snprintf(buf, size, "%s/%s", dir, DRUMCA_RUN_LOCK_FILE);
  if (n < 0 || (size_t)n >= size) {
    errno = ENAMETOOLONG;
    return -1;
  }
  return 0;
}

/* The pid the holder wrote, or 0 when it cannot be read. */
static long holder_pid(int fd) {
  char text[32] = {0};
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0)
    return 0;
  const long pid = strtol(text, NULL, 10);
  return pid > 0 ? pid : 0;
}

drumca_status drumca_rundir_lock(const char *dir, int *fd_out,
                                 drumca_error *err) {
  char path[DRUMCA_PATH_MAX + 64];
  int fd = -1;
  *fd_out = -1;
  if (lock_path(dir, path, sizeof path) == 0)
    fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot create the lock file %s/%s: %s",
                       dir, DRUMCA_RUN_LOCK_FILE, strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    drumca_status st;
    if (e == EWOULDBLOCK) {
      const long pid = holder_pid(fd);
      st = pid > 0 ? drumca_fail(err, DRUMCA_EINVAL,
                                 "'%s' is in use by another drumca process "
                                 "(pid %ld); wait for it to finish or stop "
                                 "it first",
                                 dir, pid)
                   : drumca_fail(err, DRUMCA_EINVAL,
                                 "'%s' is in use by another drumca process; "
                                 "wait for it to finish or stop it first",
                                 dir);
    } else {
      st =
          drumca_fail(err, DRUMCA_EIO, "cannot lock %s: %s", path, strerror(e));
    }
    close(fd);
    return st;
  }
  /* The pid is only a courtesy for the message above: a failure to record
   * it changes nothing about the lock. */
  char text[32];
  const int n = snprintf(text, sizeof text, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) == 0 && n > 0 && pwrite(fd, text, (size_t)n, 0) < 0)
    errno = 0;
  *fd_out = fd;
  return DRUMCA_OK;
}

bool drumca_rundir_busy(const char *dir) {
  char path[DRUMCA_PATH_MAX + 64];
  if (lock_path(dir, path, sizeof path) != 0)
    return false;
  /* O_NONBLOCK: a FIFO put there must not stop the caller (an open of it
   * for reading waits for a writer). */
  const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    return false;
  const bool busy = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd); /* releases the shared lock if it was taken */
  return busy;
}

/* ----------------------------------------------------------- run files -- */

/* The fixed names: the whole-run files, the streams, the checkpoints. */
static const char *const fixed[] = {"run.json",
                                    "timeseries.csv",
                                    "rho_y.npy",
                                    "profile_h.csv",
                                    "rho_xy.npy",
                                    "h_xy.npy",
                                    "grad_h.npy",
                                    "flux_a.npy",
                                    "flux_b.npy",
                                    "config.ini",
                                    "sigma.pvd",
                                    DRUMCA_CHECKPOINT_FILE,
                                    DRUMCA_CHECKPOINT_PREV_FILE};

/* The length of the number at the start of the len bytes of s as drumca
 * prints a step or a rank (decimal, no sign, no leading zero, at most
 * LONG_MAX), its value in *value; 0 when there is none: "sigma_007.npy" is
 * not a name drumca writes. */
static size_t digits(const char *s, size_t len, long *value) {
  size_t n = 0;
  long v = 0;
  for (; n < len && s[n] >= '0' && s[n] <= '9'; n++) {
    const int d = s[n] - '0';
    if (v > (LONG_MAX - d) / 10)
      return 0;
    v = v * 10 + d;
  }
  if (n > 1 && s[0] == '0')
    return 0;
  *value = v;
  return n;
}

/* Whether the len bytes of s are "<digits>", then ".npy", ".vti", ".pvti",
 * or "_<digits>.vti": a snapshot after its "sigma_". */
static bool snapshot_tail(const char *s, size_t len) {
  long v;
  size_t n = digits(s, len, &v);
  if (n == 0)
    return false;
  s += n;
  len -= n;
  if ((len == 4 && (memcmp(s, ".npy", 4) == 0 || memcmp(s, ".vti", 4) == 0)) ||
      (len == 5 && memcmp(s, ".pvti", 5) == 0))
    return true;
  if (len < 2 || s[0] != '_')
    return false;
  n = digits(s + 1, len - 1, &v);
  return n > 0 && len - 1 - n == 4 && memcmp(s + 1 + n, ".vti", 4) == 0;
}

bool drumca_rundir_snapshot_step(const char *name, long *t) {
  const long v = drumca_snapshot_name_step(name);
  if (v < 0)
    return false;
  *t = v;
  return true;
}

/* Whether the first len bytes of name are one of the names above. */
static bool is_output(const char *name, size_t len) {
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
    if (strlen(fixed[i]) == len && memcmp(fixed[i], name, len) == 0)
      return true;
  return len > 6 && memcmp(name, "sigma_", 6) == 0 &&
         snapshot_tail(name + 6, len - 6);
}

bool drumca_rundir_is_run_file(const char *name) {
  size_t len = strlen(name);
  /* A whole file is written as NAME.tmp and renamed (atomic_file.h); a run
   * killed in between leaves the .tmp. */
  if (len > 4 && strcmp(name + len - 4, ".tmp") == 0)
    len -= 4;
  return is_output(name, len);
}

/* Calls each(path, err) for every file of dir that
 * drumca_rundir_is_run_file accepts, until one fails; a missing dir has
 * none. */
static drumca_status each_run_file(const char *dir,
                                   drumca_status (*each)(const char *path,
                                                         drumca_error *err),
                                   drumca_error *err) {
  DIR *d = opendir(dir);
  if (d == NULL)
    return errno == ENOENT ? DRUMCA_OK
                           : drumca_fail(err, DRUMCA_EIO, "cannot open %s: %s",
                                         dir, strerror(errno));
  drumca_status st = DRUMCA_OK;
  char path[DRUMCA_PATH_MAX + 512];
  for (struct dirent *e; st == DRUMCA_OK && (e = readdir(d)) != NULL;) {
    if (!drumca_rundir_is_run_file(e->d_name))
      continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    st = each(path, err);
  }
  closedir(d);
  return st;
}

/* Removes path when it is a regular file (a link or a directory of
 * drumca's naming is refused before, by drumca_rundir_check_outputs). */
static drumca_status remove_regular(const char *path, drumca_error *err) {
  struct stat sb;
  if (lstat(path, &sb) == 0 && S_ISREG(sb.st_mode) && unlink(path) != 0 &&
      errno != ENOENT)
    return drumca_fail(err, DRUMCA_EIO, "cannot remove %s: %s", path,
                       strerror(errno));
  return DRUMCA_OK;
}

drumca_status drumca_rundir_clear(const char *dir, drumca_error *err) {
  return each_run_file(dir, remove_regular, err);
}

drumca_status drumca_rundir_check_outputs(const char *dir, drumca_error *err) {
  return each_run_file(dir, drumca_out_check, err);
}

/* ---------------------------------------------------------------- make -- */

/* Fails naming dir and the reason e, leaving errno = e for callers that
 * report it their own way. */
static drumca_status make_failed(const char *dir, int e, drumca_error *err) {
  const drumca_status st =
      drumca_fail(err, DRUMCA_EIO, "cannot create '%s': %s", dir, strerror(e));
  errno = e;
  return st;
}

drumca_status drumca_make_dirs(const char *dir, drumca_error *err) {
  char buf[DRUMCA_PATH_MAX];
  if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
    return make_failed(dir, ENAMETOOLONG, err);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return make_failed(dir, errno, err);
    *p = '/';
  }
  struct stat sb;
  if ((mkdir(buf, 0777) != 0 && errno != EEXIST) || stat(buf, &sb) != 0)
    return make_failed(dir, errno, err);
  if (!S_ISDIR(sb.st_mode))
    return make_failed(dir, ENOTDIR, err);
  return DRUMCA_OK;
}
