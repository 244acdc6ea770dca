/*
 * out_file.c: opening a file for writing without following a link
 * (out_file.h).
 *
 * Invariant: no open here follows a symbolic link in the last component
 * (O_NOFOLLOW), blocks (O_NONBLOCK until the file is known to be regular),
 * or hands back anything but a regular file; a temporary file is always
 * one this call created (O_EXCL).
 */
#define _POSIX_C_SOURCE 200809L

#include "out_file.h"

#include <errno.h>
#include <stdbool.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What is at path in place of a regular file, or NULL when nothing is or a
 * regular file is (lstat: a link is not followed). */
static const char *in_the_way(const char *path) {
  struct stat sb;
  if (lstat(path, &sb) != 0 || S_ISREG(sb.st_mode))
    return NULL;
  return S_ISLNK(sb.st_mode)
             ? "it is a symbolic link (drumca writes through no link)"
         : S_ISDIR(sb.st_mode) ? "it is a directory"
                               : "it is not a regular file";
}

/* The failure of an open of path with errno e: what is in the way, with
 * `way`, when something is; else e's text, with `code`. errno is e again
 * on return. */
static drumca_status open_failed(const char *path, const char *verb, int e,
                                 drumca_status way, drumca_status code,
                                 drumca_error *err) {
  const char *why = in_the_way(path);
  const drumca_status st =
      why != NULL
          ? drumca_fail(err, way, "cannot %s %s: %s", verb, path, why)
          : drumca_fail(err, code, "cannot %s %s: %s", verb, path, strerror(e));
  errno = e;
  return st;
}

/* fd, checked to be a regular file, made blocking again; -1 (fd closed,
 * errno EINVAL) when it is not regular. */
static int regular_fd(int fd) {
  struct stat sb;
  int fl;
  if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode) ||
      (fl = fcntl(fd, F_GETFL)) < 0 ||
      fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0) {
    close(fd);
    errno = EINVAL;
    return -1;
  }
  return fd;
}

drumca_status drumca_out_open(const char *path, drumca_out_how how, FILE **f,
                              drumca_error *err) {
  *f = NULL;
  static const int flags[] = {O_WRONLY | O_CREAT | O_TRUNC,
                              O_WRONLY | O_CREAT | O_APPEND, O_RDWR};
  static const char *const modes[] = {"wb", "ab", "r+b"};
  const bool update = how == DRUMCA_OUT_UPDATE;
  const char *verb = update ? "open" : "create";
  /* An existing file is expected when updating: anything else there is a
   * run directory that is not as drumca left it. */
  const drumca_status way = update ? DRUMCA_EFORMAT : DRUMCA_EIO;
  const int fd =
      open(path, flags[how] | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int e = errno;
    return open_failed(path, verb, e, way,
                       update && e == ENOENT ? DRUMCA_EFORMAT : DRUMCA_EIO,
                       err);
  }
  if (regular_fd(fd) < 0) {
    const drumca_status st = drumca_fail(
        err, way, "cannot %s %s: it is not a regular file", verb, path);
    errno = EINVAL;
    return st;
  }
  FILE *s = fdopen(fd, modes[how]);
  if (s == NULL) {
    const int e = errno;
    close(fd);
    const drumca_status st = drumca_fail(err, DRUMCA_EIO, "cannot %s %s: %s",
                                         verb, path, strerror(e));
    errno = e;
    return st;
  }
  *f = s;
  return DRUMCA_OK;
}

drumca_status drumca_out_temp(const char *path, int *fd, drumca_error *err) {
  *fd = -1;
  struct stat sb;
  if (lstat(path, &sb) == 0 && S_ISREG(sb.st_mode) && unlink(path) != 0 &&
      errno != ENOENT) {
    const int e = errno;
    return open_failed(path, "create", e, DRUMCA_EIO, DRUMCA_EIO, err);
  }
  /* O_EXCL opens only a file it creates: never a FIFO, nothing to block. */
  const int d =
      open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (d < 0) {
    const int e = errno;
    return open_failed(path, "create", e, DRUMCA_EIO, DRUMCA_EIO, err);
  }
  *fd = d;
  return DRUMCA_OK;
}

drumca_status drumca_out_check(const char *path, drumca_error *err) {
  struct stat sb;
  if (lstat(path, &sb) != 0 || S_ISREG(sb.st_mode))
    return DRUMCA_OK;
  return drumca_fail(
      err, DRUMCA_EINVAL, "%s %s; remove it first", path,
      S_ISLNK(sb.st_mode) ? "is a symbolic link: drumca writes through no link"
      : S_ISDIR(sb.st_mode) ? "is a directory where drumca writes a file"
                            : "is not a regular file where drumca writes one");
}
