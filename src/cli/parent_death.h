/*
 * parent_death.h: a drumca process started by another process that
 * manages it (a `drumca sweep`'s job, an MPI rank under mpirun) ends when
 * that parent dies, even by SIGKILL, instead of running on as an orphan
 * that writes into the directory a rerun of the parent works in.
 *
 * Invariant: the death signal is asked for only when the environment says
 * who the managing parent is (BATCH_PARENT_PID_ENV set by the sweep in its
 * child's environment alone, or an Open MPI launcher's variables); a
 * `drumca run` a user typed, nohup'd or not, keeps running when its shell
 * goes away.
 */
#ifndef DRUMCA_CLI_PARENT_DEATH_H
#define DRUMCA_CLI_PARENT_DEATH_H

/* BATCH_PARENT_PID_ENV: the child's side of batch/children.h's contract. */
#include "batch/children.h"

/* Called first thing in main, before any handler is installed or any file
 * is touched. A sweep's job (BATCH_PARENT_PID_ENV) gets one SIGTERM when the
 * sweep dies, even by SIGKILL: the runner's stop, which finishes the step,
 * writes a checkpoint and exits 4, so the sweep run again resumes it (the
 * kernel's death signal is a real-time one, whose handler passes the
 * first on as SIGTERM); when the sweep is already gone, this exits 4 at
 * once. The variable is removed from the environment (it names this
 * process's parent, no one else's). An MPI rank (OMPI_COMM_WORLD_SIZE)
 * gets SIGKILL when mpirun dies (parent_death.c says why not SIGTERM). On
 * Linux only (prctl); elsewhere nothing happens. */
void cli_parent_death_arm(void);

#endif
