/*
 * text_file.c: the one whole-file reader (text_file.h).
 *
 * Invariant: on success the buffer holds every byte of the file and one
 * NUL after them, and no NUL before; on failure nothing is left allocated.
 */
#define _POSIX_C_SOURCE 200809L
#include "text_file.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What a file that is not regular is, for the message. */
static const char *file_kind(mode_t mode) {
  return S_ISDIR(mode)    ? "a directory"
         : S_ISFIFO(mode) ? "a FIFO"
         : S_ISSOCK(mode) ? "a socket"
         : S_ISCHR(mode)  ? "a character device"
         : S_ISBLK(mode)  ? "a block device"
                          : "not a file";
}

drumca_status drumca_open_regular(const char *path, const char *what,
                                  FILE **out, drumca_error *err) {
  *out = NULL;
  /* O_NONBLOCK: the open of a FIFO with no writer returns at once instead
   * of waiting; the type is then checked on what was opened, not on a
   * name that could change in between. */
  const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  struct stat sb;
  int failed = 0;
  if (fd < 0 || fstat(fd, &sb) != 0)
    failed = errno;
  else if (!S_ISREG(sb.st_mode)) {
    close(fd);
    return what != NULL ? drumca_fail(err, DRUMCA_EFORMAT,
                                      "%s '%s' is not a regular file (%s)",
                                      what, path, file_kind(sb.st_mode))
                        : drumca_fail(err, DRUMCA_EFORMAT,
                                      "%s is not a regular file (%s)", path,
                                      file_kind(sb.st_mode));
  } else {
    const int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0 ||
        (*out = fdopen(fd, "rb")) == NULL)
      failed = errno;
  }
  if (failed == 0)
    return DRUMCA_OK;
  if (fd >= 0)
    close(fd);
  const drumca_status st =
      what != NULL ? drumca_fail(err, DRUMCA_EIO, "cannot read %s '%s': %s",
                                 what, path, strerror(failed))
                   : drumca_fail(err, DRUMCA_EIO, "cannot open %s: %s", path,
                                 strerror(failed));
  errno = failed;
  return st;
}

drumca_status drumca_read_text_file(const char *path, char **out, size_t *len,
                                    drumca_error *err) {
  *out = NULL;
  FILE *f = NULL;
  const drumca_status opened = drumca_open_regular(path, NULL, &f, err);
  if (opened != DRUMCA_OK)
    return opened;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  drumca_status st = DRUMCA_OK;
  while (buf != NULL) {
    if (cap - n < 2) {
      char *grown = cap > SIZE_MAX / 2 ? NULL : realloc(buf, cap * 2);
      if (grown == NULL) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = grown;
      cap *= 2;
    }
    const size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0)
      break;
  }
  if (buf == NULL)
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory reading %s", path);
  else if (ferror(f))
    st = drumca_fail(err, DRUMCA_EIO, "cannot read %s: %s", path,
                     strerror(errno));
  fclose(f);
  if (st != DRUMCA_OK) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  if (memchr(buf, '\0', n) != NULL) {
    free(buf);
    return drumca_fail(err, DRUMCA_EFORMAT, "%s: not a text file", path);
  }
  *out = buf;
  if (len != NULL)
    *len = n;
  return DRUMCA_OK;
}

drumca_status drumca_read_json_file(const char *path, cJSON **out,
                                    drumca_error *err) {
  *out = NULL;
  char *text = NULL;
  size_t len = 0;
  drumca_status st = drumca_read_text_file(path, &text, &len, err);
  if (st != DRUMCA_OK)
    return st;
  *out = cJSON_ParseWithLength(text, len);
  free(text);
  return *out != NULL
             ? DRUMCA_OK
             : drumca_fail(err, DRUMCA_EFORMAT, "%s: not valid JSON", path);
}
