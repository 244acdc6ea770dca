/*
 * drive.h: what `drumca run` and `drumca resume` do around the library's
 * run (drumca/run.h): the signals that ask it to stop, the progress line,
 * the messages and the exit code.
 *
 * Invariant: whatever ends the run (the last step, an overflow, an I/O
 * error, a signal), cli_drive finishes it once, prints one line on rank 0
 * and returns the exit code that says which it was.
 */
#ifndef DRUMCA_CLI_DRIVE_H
#define DRUMCA_CLI_DRIVE_H

#include <stdbool.h>

#include "drumca/run.h"
#include "drumca/status.h"

/* cli_exit_code: batch/exit_code.h. */
#include "batch/exit_code.h"

/* Installs the handlers of SIGINT, SIGTERM, SIGHUP and SIGUSR1 (the first
 * asks the run to stop after its step, a second exits at once) and ignores
 * SIGPIPE and SIGXFSZ, so that a failed write is an error like another. */
void cli_install_stop_signals(void);

/* Runs `run` to its last step (or a stop signal), with the progress line
 * when `progress` is true (showing the observables of `thermo`'s
 * DRUMCA_THERMO_* bits), finishes it, prints the outcome (with `quiet`,
 * only an error or the stop), frees the run and returns the exit code. */
int cli_drive(drumca_run *run, bool progress, bool quiet, unsigned thermo);

#endif
