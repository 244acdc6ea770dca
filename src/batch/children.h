/*
 * children.h: the batch room's child processes (src/batch/: the jobs that
 * `drumca sweep` and `drumca reproduce` run, below the CLI, which prints
 * and exits; nothing here does either). A child is a `run`, `resume` or
 * `plot` of this same program; this is its environment, its start, and the
 * loop that runs a queue of them J at a time and passes the stop signals
 * on.
 *
 * Invariant: a child is one process of its own, never a rank of the MPI
 * job its parent may be in (batch_child_environment), in a process group of
 * its own, so that a stop signal reaches it once, passed on by the parent
 * (a job given two would exit without its checkpoint); it ends with its
 * parent, even a killed one (parent_death.h). While batch_run_children runs,
 * SIGINT, SIGTERM and SIGUSR1 stop the queue: no child starts after one,
 * and each running child is sent each signal once.
 */
#ifndef DRUMCA_BATCH_CHILDREN_H
#define DRUMCA_BATCH_CHILDREN_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/types.h>

/* The environment variable through which a parent gives its child its own
 * pid (decimal), so that the child ends with it (cli/parent_death.h). */
#define BATCH_PARENT_PID_ENV "DRUMCA_PARENT_PID"

/* This process's environment for a child (malloc'd array of pointers into
 * environ and a static string; the caller frees the array alone): without
 * the variables through which an MPI launcher tells a process its rank,
 * with OMP_WAIT_POLICY=passive unless the user set it, and with this
 * process's pid in BATCH_PARENT_PID_ENV. NULL when out of memory. */
char **batch_child_environment(void);

/* Appends "$ ARGV..." to log_path, then starts this program (argv[0] is
 * only a label) with env, stdout and stderr appended to log_path, stdin
 * from /dev/null, in a process group of its own, the stop signals at their
 * default actions and none blocked. The log is never opened through a
 * link (out_file.h). 0 with *pid set, else an errno value (ELOOP for a
 * link at log_path, EINVAL for a file there that is not regular). */
int batch_child_spawn(const char *log_path, char *const argv[],
                      char *const env[], pid_t *pid);

/* What a job's ended callback asks of the queue. */
typedef enum batch_child_next {
  BATCH_CHILD_DONE,  /* the job is over */
  BATCH_CHILD_AGAIN, /* queue the job again, behind the others */
  BATCH_CHILD_NEXT   /* start the job's next child now, before the others */
} batch_child_next;

typedef struct batch_child_ops {
  void *ctx;
  /* Starts a child for job i: true with *pid set; false when it could not
   * (the callback has recorded and said why; the job is then over). */
  bool (*start)(void *ctx, size_t i, pid_t *pid);
  /* Job i's child ended with wait status `status`. */
  batch_child_next (*ended)(void *ctx, size_t i, int status);
} batch_child_ops;

/* Runs the jobs queue[0..n-1] (indices below njobs, each once), at most
 * `jobs` children at a time, until every job is over or a stop signal
 * came and every running child has ended. The stop signals' handlers are
 * this loop's while it runs, then the previous ones again. Returns false
 * when out of memory (no job was started). */
bool batch_run_children(size_t njobs, const size_t *queue, size_t n, int jobs,
                        const batch_child_ops *ops);

/* The stop signals seen by batch_run_children so far, and the last one. */
int batch_stop_count(void);
int batch_stop_last(void);
/* "SIGINT", "SIGTERM", "SIGUSR1", or "a signal". */
const char *batch_signal_name(int sig);

/* The exit code of a child's wait status: its code, 128 + the signal that
 * ended it, or -1. */
int batch_child_exit_code(int status);

#endif
