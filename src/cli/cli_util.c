/*
 * cli_util.c: the helpers every subcommand of the drumca program shares:
 * the one-line error, making output directories, refusing a repeated flag.
 * It calls no subcommand, so the subcommands and main.c depend on it and
 * never on each other.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/status.h"

/* Under MPI every rank reaches the same errors; rank 0 speaks for all. The
 * line goes through the library's drumca_escape, as every library message
 * does, so an argument or file quoted in it prints as text. */
void cli_error(const char *fmt, ...) {
  if (cli_mpi_rank() != 0)
    return;
  char raw[2048], line[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(raw, sizeof raw, fmt, ap);
  va_end(ap);
  fprintf(stderr, "drumca: error: %s\n", drumca_escape(line, sizeof line, raw));
}

int cli_make_dirs(const char *path) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return -1;
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return -1;
  struct stat st;
  if (stat(buf, &st) != 0)
    return -1;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    return -1;
  }
  return 0;
}

bool cli_once(cli_seen *seen, const char *flag) {
  for (int i = 0; i < seen->n; i++)
    if (strcmp(seen->flags[i], flag) == 0) {
      cli_error("%s is given twice; give each option once", flag);
      return false;
    }
  if (seen->n < (int)(sizeof seen->flags / sizeof seen->flags[0]))
    seen->flags[seen->n++] = flag;
  return true;
}
