/*
 * plan.h: the batch room's job planning (src/batch/), shared by `drumca
 * sweep` and `drumca reproduce`: what a run directory needs for its job,
 * waiting for a directory another drumca process holds, and the share of
 * the jobs that falls to one MPI rank.
 *
 * Invariant: planning only reads; it neither writes nor prints (a wait is
 * announced through the caller's callback), so every check comes before the
 * first write, and the same files and flags give the same plan on every
 * rank and on any number of ranks.
 */
#ifndef DRUMCA_BATCH_PLAN_H
#define DRUMCA_BATCH_PLAN_H

#include <stdbool.h>
#include <stddef.h>

#include "drumca/status.h"

/* What a run directory needs for a run of cfg, in a sweep or a reproduce
 * that continues: KEEP when its run.json says the run ended with a result
 * (completed, or overflowed: *overflowed says which, if not NULL) with
 * these parameters (the thread count and the path aside), RESUME when it
 * stopped with a checkpoint, else START; *why (static text, or NULL for a
 * directory that holds no run) says why a run there is started again. */
typedef enum batch_plan {
  BATCH_PLAN_START,
  BATCH_PLAN_RESUME,
  BATCH_PLAN_KEEP
} batch_plan;
struct drumca_config;
batch_plan batch_plan_run(const char *dir, const struct drumca_config *cfg,
                          bool *overflowed, const char **why);

/* Waits, polling every 0.1 s, until no other process holds dir's lock
 * (drumca_rundir_busy) or batch_now() reaches deadline; true when it is
 * free. When dir is busy at first, waiting(ctx, seconds left) is called
 * once before the wait (to say so). */
bool batch_wait_free(const char *dir, double deadline,
                     void (*waiting)(void *ctx, double left), void *ctx);

/* This rank's share of `total` jobs: job k is rank k % size's. Fills
 * mine[0..] (room for total) with this rank's job numbers in order and
 * returns their count. */
size_t batch_share(size_t total, int rank, int size, size_t *mine);

/* Whether a child's exit code says a stop signal stopped it: exit 4 (its
 * checkpoint written), or killed by a signal after a stop signal came. */
bool batch_stopped(int code);

/* Whether a job's child that resumed a checkpoint (act) and exited with
 * `code` was refused the checkpoint (exit 2: one that does not check out),
 * so that the job is to start again from the beginning: not after a stop
 * signal, nor when another process took dir after the plan looked (that
 * refusal is a busy directory, not a bad checkpoint). */
bool batch_resume_refused(batch_plan act, int code, const char *dir);

/* The exit code of a batch that a stop signal ended (batch_stop_count() >
 * 0): CLI_EXIT_STOPPED, or 128 + the last signal after a second one. */
int batch_stop_code(void);

/* A folder drumca makes inside its output (a sweep's job folder, a
 * reproduce's run folders, their logs/): DRUMCA_OK when path is absent or
 * a directory; otherwise DRUMCA_EINVAL and a line naming it: a symbolic
 * link (which drumca would follow, wiping and rerunning or writing what it
 * points at) or something else in the way. Looks only (lstat). */
drumca_status batch_check_own_dir(const char *path, drumca_error *err);

/* A monotonic clock, in seconds. */
double batch_now(void);

#endif
