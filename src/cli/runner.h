/*
 * runner.h: the part of `drumca run` that `drumca resume` shares: the time
 * loop, checkpoints, the signal stop, and closing every output.
 *
 * Invariant: whatever ends the loop (the last step, an overflow, an I/O
 * error, a signal), cli_runner_finish closes the streams and writes the
 * whole-run outputs and run.json once, and the exit code says which it was.
 */
#ifndef DRUMCA_CLI_RUNNER_H
#define DRUMCA_CLI_RUNNER_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/averages.h"
#include "drumca/config.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/runinfo.h"
#include "drumca/sim.h"
#include "drumca/status.h"
#include "drumca/timeseries.h"

typedef struct run_state {
  drumca_config *cfg;
  drumca_sim *sim;
  drumca_observer *obs;
  drumca_averages *avg;
  drumca_timeseries ts;
  drumca_npy_stream *rho;
  uint64_t accepted_at_last_sample;
  size_t next_snapshot;
  uint64_t ts_rows;     /* data rows in timeseries.csv */
  long last_checkpoint; /* t of the last checkpoint written; -1: none */
  bool resumed;         /* step t's samples were taken before the restart */
  int stop_signal;      /* the signal that stopped the loop, or 0 */
  double started;
  drumca_runinfo info;
  char path[DRUMCA_PATH_MAX + 64];
} run_state;

/* rs->cfg->out_dir/name, in rs->path (overwritten by the next call). */
const char *cli_out_path(run_state *rs, const char *name);

/* Refuses (one error line, CLI_EXIT_USAGE) a run whose state would not fit
 * in this machine's memory, naming both sizes; `extra` bytes are needed on
 * top (a checkpoint being read). -1 when it fits. */
int cli_check_memory(const drumca_config *cfg, uint64_t extra);

/* Writes run.json as the run stands. */
drumca_status cli_write_runinfo(run_state *rs, drumca_error *err);

/* Installs the SIGINT/SIGTERM handlers, runs the loop to cfg->steps (taking
 * step t's samples first unless rs->resumed), writing checkpoints every
 * cfg->checkpoint_every steps and on a signal. Returns the library status
 * that ended it. */
drumca_status cli_runner_loop(run_state *rs, drumca_error *err);

/* Closes and writes everything after the loop (or after a failed setup,
 * with st and err its failure), prints the outcome, frees the run's state
 * and returns the exit code. */
int cli_runner_finish(run_state *rs, drumca_status st, const drumca_error *err);

#endif
