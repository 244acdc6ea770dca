/*
 * cli.h: the drumca program's subcommands and their shared helpers. The CLI
 * is a thin shell over the library: it parses, prints and picks exit codes.
 */
#ifndef DRUMCA_CLI_H
#define DRUMCA_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* The exit codes, CLI_EXIT_*. */
#include "batch/exit_code.h"

/* Prints "drumca: error: <msg>" as one line on stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Creates the directory path and its missing parents (mkdir -p). Returns 0
 * when path is then a directory, -1 with errno set otherwise (ENOTDIR when
 * it exists as something else, ENAMETOOLONG for 4096 bytes or more). */
int cli_make_dirs(const char *path);

/* A folder drumca makes inside its output (a sweep's job folder, a
 * reproduce's run folders, their logs/): -1 when path is absent or a
 * directory; otherwise, a symbolic link (which drumca would follow, wiping
 * and rerunning or writing what it points at) or something else in the
 * way, one error line naming it and CLI_EXIT_USAGE. Looks only (lstat). */
int cli_check_own_dir(const char *path);

/* Whether the directory path holds nothing but . and .. (true, too, when
 * it cannot be opened, as when it does not exist). */
bool cli_dir_empty(const char *path);

/* The flags a subcommand's parser has seen, to refuse one given twice (a
 * second value would silently win). Zero-initialise; a parser has fewer
 * than 16 flags. */
typedef struct cli_seen {
  const char *flags[16];
  int n;
} cli_seen;

/* Notes `flag` (such as "--out"; kept, not copied); false, after one error
 * line, when it was noted before. */
bool cli_once(cli_seen *seen, const char *flag);

int cli_run(int argc, char **argv);
int cli_resume(int argc, char **argv);
int cli_plot(int argc, char **argv);
int cli_bench(int argc, char **argv);
int cli_criteria(int argc, char **argv);
int cli_reproduce(int argc, char **argv);
int cli_sweep(int argc, char **argv);
int cli_init(int argc, char **argv);
/* drumca completion bash|zsh: prints the shell's completion script, made
 * from the settings table and the n commands given (main.c's table: each
 * name and its help). Returns the exit code. */
int cli_completion(int argc, char **argv, const char *const *commands,
                   const char *const *helps, size_t n);

/* ------------------------------------------------------- run arguments -- */

struct drumca_config;

/* drumca run --help. */
void cli_run_usage(FILE *out);

/* Splits argv[i], "--name=value" or "--name value", into name (size bytes)
 * and *value (NULL for --help, "on" for a switch). The name must be help,
 * config or a setting of config.h: anything else is an unknown option,
 * wherever it stands. Returns the index of the next argument, or -1 after
 * printing an error; `cmd` (run, resume) names the help to see. */
int cli_next_flag(int argc, char **argv, int i, const char *cmd, char *name,
                  size_t size, const char **value);

/* One error line for the unknown option arg ("--name" or "--name=value")
 * of `drumca cmd`, given the names of cmd's options (without "--"):
 * "unknown option '--name' (did you mean '--other'?)" when one is near
 * (io/suggest.h), else "(see 'drumca cmd --help')". */
void cli_unknown_option(const char *cmd, const char *arg,
                        const char *const *names, size_t n);

/* Fills cfg from the flags of `drumca run` (argv[0] is "run"). Returns -1
 * to go on, or the exit code to stop with (0 after --help). Touches no file
 * but --config's. */
int cli_parse_run_args(int argc, char **argv, struct drumca_config *cfg);

/* ------------------------------------------------------------- progress -- */

typedef struct cli_progress {
  bool enabled;
  long first,
      total; /* the step counted from (a resumed run's start), the last */
  double start, last_print;
  /* The observables shown after the ETA (DRUMCA_THERMO_* bits), read from
   * the run's last sample; run is NULL when thermo is 0. */
  unsigned thermo;
  const struct drumca_run *run;
} cli_progress;

double cli_now(void);
/* Starts the line (thermo 0, run NULL: none); nothing is shown while
 * enabled is false. */
void cli_progress_start(cli_progress *p, bool enabled, long first, long total);
void cli_progress_update(cli_progress *p, long done);
void cli_progress_finish(cli_progress *p, long done);

#endif
