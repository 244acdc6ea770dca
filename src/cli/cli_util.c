/*
 * cli_util.c: the helpers every subcommand of the drumca program shares:
 * the one-line error, making output directories, refusing a link in place
 * of one, whether one is empty, refusing a repeated flag.
 * It calls no subcommand, so the subcommands and main.c depend on it and
 * never on each other.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "batch/plan.h"
#include "cli.h"
#include "cli_mpi.h"
#include "drumca/run.h"
#include "drumca/status.h"

/* Under MPI every rank reaches the same errors; rank 0 speaks for all. The
 * line goes through the library's drumca_escape, as every library message
 * does, so an argument or file quoted in it prints as text. */
void cli_error(const char *fmt, ...) {
  if (drumca_world_rank() != 0)
    return;
  char raw[2048], line[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(raw, sizeof raw, fmt, ap);
  va_end(ap);
  fprintf(stderr, "drumca: error: %s\n", drumca_escape(line, sizeof line, raw));
}

int cli_make_dirs(const char *path) {
  drumca_error ignored;
  return drumca_make_dirs(path, &ignored) == DRUMCA_OK ? 0 : -1;
}

int cli_check_own_dir(const char *path) {
  drumca_error err;
  if (batch_check_own_dir(path, &err) == DRUMCA_OK)
    return -1;
  cli_error("%s", err.msg);
  return CLI_EXIT_USAGE;
}

bool cli_dir_empty(const char *path) {
  DIR *d = opendir(path);
  if (d == NULL)
    return true;
  bool empty = true;
  for (struct dirent *e; empty && (e = readdir(d)) != NULL;)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
      empty = false;
  closedir(d);
  return empty;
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
