/*
 * exit_code.h: the drumca program's exit codes (documented in README.md and
 * each command's --help).
 *
 * Why here, below the CLI: the batch and reproduce rooms read these codes
 * back from their child drumca processes and return them to the CLI, which
 * exits with them; one definition serves the program and its children.
 */
#ifndef DRUMCA_BATCH_EXIT_CODE_H
#define DRUMCA_BATCH_EXIT_CODE_H

#include "drumca/status.h"

/* The names keep the CLI_ prefix: they are the program's codes. */
enum {
  CLI_EXIT_OK = 0,
  CLI_EXIT_FAILURE = 1,  /* I/O error, out of memory */
  CLI_EXIT_USAGE = 2,    /* a bad flag, value or file given by the user */
  CLI_EXIT_OVERFLOW = 3, /* the box overflowed (docs/model.md, Rule 2) */
  CLI_EXIT_STOPPED = 4   /* stopped by SIGINT/SIGTERM, checkpoint written */
};
/* A second SIGINT/SIGTERM exits at once with 128 + the signal's number. */

/* The exit code of a library failure: 2 for what the user can change
 * (DRUMCA_EINVAL, DRUMCA_EFORMAT), 3 for an overflow, 1 otherwise (0 for
 * DRUMCA_OK). */
static inline int cli_exit_code(drumca_status st) {
  return st == DRUMCA_OK                               ? CLI_EXIT_OK
         : st == DRUMCA_EINVAL || st == DRUMCA_EFORMAT ? CLI_EXIT_USAGE
         : st == DRUMCA_EOVERFLOW                      ? CLI_EXIT_OVERFLOW
                                                       : CLI_EXIT_FAILURE;
}

#endif
