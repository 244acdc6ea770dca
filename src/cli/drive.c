/*
 * drive.c: drive.h: the CLI around a library run.
 *
 * Invariant: the one mutable global is the stop flag, which the signal
 * handler sets and the run's stop hook reads between steps.
 */
#define _POSIX_C_SOURCE 200809L
#include "drive.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* The signal that asked the run to stop, 0 while none did. */
static volatile sig_atomic_t stop_requested = 0;

/* The first signal asks the run to stop after the current step; a second
 * one exits at once. That cannot corrupt what is on disk: every whole file
 * is replaced by rename, a checkpoint included, so an exit in the middle
 * of writing one leaves only its .tmp behind; the streams hold complete
 * rows up to the last checkpoint, which is what resume reads. */
static void on_stop_signal(int sig) {
  if (stop_requested != 0)
    _exit(128 + sig);
  stop_requested = sig;
}

void cli_install_stop_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* writes in progress finish, not fail EINTR */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  /* A closed terminal stops the run as SIGTERM does, with a checkpoint. */
  sigaction(SIGHUP, &sa, NULL);
  /* mpirun forwards SIGUSR1 to every rank as it is; SIGINT and SIGTERM it
   * turns into a kill of the job, SIGKILL following within about a second
   * (docs/mpi.md). */
  sigaction(SIGUSR1, &sa, NULL);
  /* A closed pipe on stdout or stderr, or a file-size limit, must not kill
   * the run between two files: ignored, they make the write fail (EPIPE,
   * EFBIG), and a failed write is handled like any other I/O error. */
  sa.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &sa, NULL);
  sigaction(SIGXFSZ, &sa, NULL);
}

static int poll_stop(void *ctx) {
  (void)ctx;
  return (int)stop_requested;
}

static void show_progress(void *ctx, long t, long steps) {
  (void)steps;
  cli_progress_update(ctx, t);
}

/* The one line that says how the run ended. */
static void report(const drumca_run *run, drumca_status st,
                   const drumca_error *err, bool quiet) {
  if (st != DRUMCA_OK) {
    cli_error("%s", err->msg);
    return;
  }
  if (drumca_run_outcome_of(run) == DRUMCA_RUN_STOPPED) {
    fprintf(stderr, "drumca: %s\n", drumca_run_stop_message(run));
    return;
  }
  if (quiet)
    return;
  const drumca_config *cfg = drumca_run_config(run);
  /* The rate run.json records: this process's work only, so that after a
   * resume the steps before it are not counted in its seconds. */
  printf("drumca: %ld steps of %d x %d x %d in %.2f s (%.3g attempts/s); "
         "output in %s/\n",
         drumca_run_t(run), cfg->model.nx, cfg->model.ny, cfg->model.nz,
         drumca_run_seconds(run), drumca_run_rate(run), cfg->out_dir);
}

int cli_drive(drumca_run *run, bool progress, bool quiet, unsigned thermo) {
  cli_install_stop_signals();
  cli_progress line;
  const bool rank0 = drumca_run_rank(run) == 0;
  cli_progress_start(&line, progress && !quiet && rank0, drumca_run_t(run),
                     drumca_run_steps(run));
  line.thermo = thermo;
  line.run = thermo != 0 ? run : NULL;
  const drumca_run_hooks hooks = {poll_stop, show_progress, &line};
  drumca_error err = {{0}};
  drumca_status st = drumca_run_step(run, drumca_run_steps(run), &hooks, &err);
  cli_progress_finish(&line, drumca_run_t(run));
  /* Close and write what the run produced, even after a failure, so an
   * overflow leaves every sample taken before it. */
  drumca_error fin_err = {{0}};
  st = drumca_run_finish(run, st, &err, &fin_err);
  if (rank0)
    report(run, st, &fin_err, quiet);
  const int code = st != DRUMCA_OK ? cli_exit_code(st)
                   : drumca_run_outcome_of(run) == DRUMCA_RUN_STOPPED
                       ? CLI_EXIT_STOPPED
                       : CLI_EXIT_OK;
  drumca_run_free(run);
  return code;
}
