/*
 * cli.h: the drumca program's subcommands and their shared helpers. The CLI
 * is a thin shell over the library: it parses, prints and picks exit codes.
 */
#ifndef DRUMCA_CLI_H
#define DRUMCA_CLI_H

#include <stdbool.h>

/* Exit codes of the program, documented in README.md. */
enum {
  CLI_EXIT_OK = 0,
  CLI_EXIT_FAILURE = 1,  /* I/O error, out of memory */
  CLI_EXIT_USAGE = 2,    /* a bad flag, value or file given by the user */
  CLI_EXIT_OVERFLOW = 3  /* the model overflowed the box (SPEC.md Rule 2) */
};

/* Prints "drumca: error: <msg>" as one line on stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

int cli_run(int argc, char **argv);
int cli_plot(int argc, char **argv);
int cli_bench(int argc, char **argv);

/* ------------------------------------------------------------- progress -- */

typedef struct cli_progress {
  bool enabled;
  long total;
  double start, last_print;
} cli_progress;

double cli_now(void);
void cli_progress_start(cli_progress *p, bool enabled, long total);
void cli_progress_update(cli_progress *p, long done);
void cli_progress_finish(cli_progress *p, long done);

#endif
