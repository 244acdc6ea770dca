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
#include "drumca/checkpoint.h"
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
  struct drumca_dist *dist; /* this MPI rank's part of the drum (sim is its
                               local drum), or NULL: one process */
  int rank;                 /* the MPI rank (0 without MPI); rank 0 alone
                               writes the streams, run.json and messages */
} run_state;

/* -------------------------------------------- one process or a part -- */
/* What the run does differently as one process and as one MPI rank's part
 * of the drum (run_dist.c). Each is collective over the ranks when rs->dist
 * is set; every status they return is agreed (the same on every rank). */

/* Allocates rs->sim (and rs->dist under MPI with cfg->sectors > 0: then
 * sim is the part), rs->obs and rs->avg for a new run. */
drumca_status run_part_start(run_state *rs, drumca_error *err);
/* Reads the checkpoint at path into rs->sim (or rs->dist under MPI, any
 * number of ranks up to its sectors), rs->obs and rs->avg, its settings
 * into *cfg (the caller frees them with drumca_config_free) and its marks
 * into *marks. As drumca_checkpoint_read on failure, nothing then held. */
drumca_status run_part_restore(run_state *rs, const char *path, int threads,
                               drumca_config *cfg,
                               drumca_checkpoint_marks *marks,
                               drumca_error *err);
/* One time step. */
drumca_status run_part_step(run_state *rs, drumca_error *err);
/* The sample of the whole drum into *s (on rank 0; left alone elsewhere). */
void run_part_observe(run_state *rs, drumca_sample *s);
/* Adds the whole drum's profile to rank 0's observer. */
void run_part_add_profile(run_state *rs);
/* The whole drum's attempts and accepted slides. */
void run_part_counters(run_state *rs, uint64_t *attempts, uint64_t *accepted);
/* st agreed over the ranks (drumca_dist_agree); st itself for one process. */
drumca_status run_part_agree(run_state *rs, drumca_status st,
                             drumca_error *err);
/* The stop signal: the largest of every rank's `sig` (0 for none). */
int run_part_stop(run_state *rs, int sig);
/* The snapshot of step t: sigma_<t>.npy and its VTK view. */
drumca_status run_part_snapshot(run_state *rs, drumca_error *err);
/* OUT/name, an .npy of a whole-drum array whose last axis is y: `data` is
 * this process's array of that shape, with the part's ny along y. */
drumca_status run_part_write_npy(run_state *rs, const char *name,
                                 drumca_npy_dtype dtype, const void *data,
                                 const size_t *shape, int ndim,
                                 drumca_error *err);
/* The checkpoint with rank 0's marks. */
drumca_status run_part_checkpoint(run_state *rs,
                                  const drumca_checkpoint_marks *marks,
                                  drumca_error *err);
/* Frees rs->sim (or rs->dist, which holds it). */
void run_part_free(run_state *rs);

/* rs->cfg->out_dir/name, in rs->path (overwritten by the next call). */
const char *cli_out_path(run_state *rs, const char *name);

/* Under MPI, refuses (one error line from rank 0, CLI_EXIT_USAGE on every
 * rank) a run whose sectors cannot be shared out over the ranks: none, or
 * fewer than the ranks. -1 when the layout works (or without MPI). */
int cli_check_mpi_layout(const drumca_config *cfg);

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
