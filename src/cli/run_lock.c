/*
 * run_lock.c: the run directory's lock (run_lock.h).
 *
 * Invariant: the descriptor returned by cli_lock_run_dir holds an exclusive
 * flock on DIR/.drumca.lock for as long as it is open; the file then holds
 * the holder's pid, for the refusal message of the next process.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* flock */
#include "run_lock.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "cli.h"

static int lock_path(const char *dir, char *buf, size_t size) {
  const int n = snprintf(buf, size, "%s/%s", dir, CLI_RUN_LOCK_FILE);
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

int cli_lock_run_dir(const char *dir, int *code) {
  char path[4096 + 64];
  int fd = -1;
  if (lock_path(dir, path, sizeof path) == 0)
    fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd < 0) {
    cli_error("cannot create the lock file %s/%s: %s", dir, CLI_RUN_LOCK_FILE,
              strerror(errno));
    *code = CLI_EXIT_FAILURE;
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    if (e == EWOULDBLOCK) {
      const long pid = holder_pid(fd);
      if (pid > 0)
        cli_error("'%s' is in use by another drumca process (pid %ld); wait "
                  "for it to finish or stop it first",
                  dir, pid);
      else
        cli_error("'%s' is in use by another drumca process; wait for it to "
                  "finish or stop it first",
                  dir);
      *code = CLI_EXIT_USAGE;
    } else {
      cli_error("cannot lock %s: %s", path, strerror(e));
      *code = CLI_EXIT_FAILURE;
    }
    close(fd);
    return -1;
  }
  /* The pid is only a courtesy for the message above: a failure to record
   * it changes nothing about the lock. */
  char text[32];
  const int n = snprintf(text, sizeof text, "%ld\n", (long)getpid());
  if (ftruncate(fd, 0) == 0 && n > 0 && pwrite(fd, text, (size_t)n, 0) < 0)
    errno = 0;
  return fd;
}

bool cli_run_dir_busy(const char *dir) {
  char path[4096 + 64];
  if (lock_path(dir, path, sizeof path) != 0)
    return false;
  const int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    return false;
  const bool busy = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd); /* releases the shared lock if it was taken */
  return busy;
}
