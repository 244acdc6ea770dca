/*
 * runner.c: the time loop of `drumca run` and `drumca resume`, every output
 * file of a run (README.md "Outputs"), checkpoints and the signal stop.
 *
 * Invariant: a checkpoint is written only at the end of a step whose
 * samples and snapshots are all written, after timeseries.csv and rho_y.npy
 * are fsynced, so every row it counts is on disk and the rows after it are
 * exactly those a resumed run rewrites. The one mutable global is the
 * signal flag, which the handler sets and the loop reads between steps.
 */
#define _POSIX_C_SOURCE 200809L
#include "runner.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/checkpoint.h"
#include "drumca/vti.h"

/* ------------------------------------------------------------- signals -- */

/* The signal that asked the run to stop, 0 while none did. */
static volatile sig_atomic_t stop_requested = 0;

/* The first SIGINT/SIGTERM asks the loop to stop after the current step;
 * a second one exits at once. That cannot corrupt what is on disk: every
 * whole file is replaced by rename, a checkpoint included, so an exit in
 * the middle of writing one leaves only its .tmp behind; the streams hold
 * complete rows up to the last checkpoint, which is what resume reads. */
static void on_stop_signal(int sig) {
  if (stop_requested != 0)
    _exit(128 + sig);
  stop_requested = sig;
}

static void install_signals(void) {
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

/* ------------------------------------------------------------- memory -- */

/* Bytes of the state a run holds for its whole length: the lattice and
 * heights, the fast engine's padded cells, the flux and averages sums, the
 * observer's buffers. UINT64_MAX when that overflows. */
static uint64_t run_bytes(const drumca_config *cfg) {
  const drumca_params *p = &cfg->model;
  const uint64_t nx = (uint64_t)p->nx, ny = (uint64_t)p->ny;
  const uint64_t nz = (uint64_t)p->nz;
  if (nx > UINT32_MAX || ny > UINT32_MAX || nz > UINT32_MAX)
    return UINT64_MAX;
  const uint64_t cols = nx * ny;
  if (cols > UINT64_MAX / (nz + 200))
    return UINT64_MAX;
  uint64_t n = cols * nz;   /* sigma */
  n += cols * 4;            /* h */
  n += cols * 32;           /* flux sums */
  n += cols * 32;           /* averages sums */
  n += cols * 32;           /* the averaged maps, when written */
  if (cfg->engine == DRUMCA_ENGINE_FAST)
    n += (nx + 2) * (ny + 2) * 4;
  n += ny * 64 + nx * 16;   /* the observer and its spectrum */
  return n;
}

static double gib(uint64_t bytes) { return (double)bytes / (1024.0 * 1024.0 * 1024.0); }

int cli_check_mpi_layout(const drumca_config *cfg) {
  const int ranks = cli_mpi_size();
  if (!cli_mpi_active() || (ranks == 1 && cfg->sectors == 0))
    return -1;
  if (cfg->sectors >= ranks)
    return -1;
  if (cli_mpi_rank() == 0) {
    if (cfg->sectors == 0)
      cli_error("a run on %d MPI ranks needs --sectors K with K >= %d: the "
                "ranks share out the sectors",
                ranks, ranks);
    else
      cli_error("--sectors %d is fewer than the %d MPI ranks: each rank needs "
                "at least one sector",
                cfg->sectors, ranks);
  }
  return CLI_EXIT_USAGE;
}

/* Under MPI each rank holds about ny / ranks slices (and two ghost slices
 * at each inner edge), so the check is for one rank's share. */
int cli_check_memory(const drumca_config *cfg_whole, uint64_t extra) {
  drumca_config part = *cfg_whole;
  const int ranks = cli_mpi_size();
  if (ranks > 1 && part.sectors > 0)
    part.model.ny = part.model.ny / ranks + 1 + 4;
  const drumca_config *cfg = &part;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0)
    return -1; /* unknown: let the allocations decide */
  const uint64_t have = (uint64_t)pages * (uint64_t)page;
  uint64_t need = run_bytes(cfg);
  need = need > UINT64_MAX - extra ? UINT64_MAX : need + extra;
  if (need <= have)
    return -1;
  const drumca_params *p = &cfg->model;
  if (need == UINT64_MAX)
    cli_error("a %d x %d x %d lattice needs more bytes than can be counted; "
              "this machine has %.1f GB",
              p->nx, p->ny, p->nz, gib(have));
  else
    cli_error("a %d x %d x %d lattice needs %.1f GB, this machine has %.1f GB",
              p->nx, p->ny, p->nz, gib(need), gib(have));
  return CLI_EXIT_USAGE;
}

/* ------------------------------------------------------------ outputs -- */

const char *cli_out_path(run_state *rs, const char *name) {
  snprintf(rs->path, sizeof rs->path, "%s/%s", rs->cfg->out_dir, name);
  return rs->path;
}

/* The streams live on rank 0; the averages in every part. */
static drumca_status take_sample(run_state *rs, drumca_error *err) {
  drumca_sample s;
  run_part_observe(rs, &s);
  uint64_t attempts, accepted;
  run_part_counters(rs, &attempts, &accepted);
  s.t = rs->sim->t;
  s.accepted = accepted - rs->accepted_at_last_sample;
  rs->accepted_at_last_sample = accepted;
  drumca_status st = DRUMCA_OK;
  if (rs->sim->t >= drumca_config_average_from(rs->cfg)) {
    run_part_add_profile(rs);
    st = drumca_averages_add(rs->avg, rs->sim->lat, err);
  }
  if (st == DRUMCA_OK && rs->rank == 0)
    st = drumca_timeseries_append(&rs->ts, &s, err);
  if (st == DRUMCA_OK)
    rs->ts_rows++;
  if (st == DRUMCA_OK && rs->rank == 0)
    st = drumca_npy_stream_append(rs->rho, drumca_observer_rho_y(rs->obs), err);
  return run_part_agree(rs, st, err);
}

/* Samples and snapshots due at the current step. */
static drumca_status observe_step(run_state *rs, bool last, drumca_error *err) {
  const long t = rs->sim->t;
  drumca_status st = DRUMCA_OK;
  if (t % rs->cfg->sample_every == 0 || last)
    st = take_sample(rs, err);
  while (st == DRUMCA_OK && rs->next_snapshot < rs->cfg->n_snapshots &&
         rs->cfg->snapshot_at[rs->next_snapshot] <= t) {
    if (rs->cfg->snapshot_at[rs->next_snapshot] == t)
      st = run_part_snapshot(rs, err);
    rs->next_snapshot++;
  }
  return st;
}

drumca_status cli_write_runinfo(run_state *rs, drumca_error *err) {
  rs->info.steps_done = rs->sim->t;
  run_part_counters(rs, &rs->info.attempts, &rs->info.accepted);
  rs->info.wall_seconds = cli_now() - rs->started;
  drumca_observer_profile(rs->obs, &rs->info.profile_samples);
  drumca_status st = DRUMCA_OK;
  if (rs->rank == 0)
    st = drumca_runinfo_write(cli_out_path(rs, "run.json"), rs->cfg,
                              &rs->info, err);
  return run_part_agree(rs, st, err);
}

/* Writes the time-averaged maps (rho_xy, h_xy, grad_h) and the mean slide
 * fluxes per step (flux_a, flux_b) as float64 .npy; NaN where nothing was
 * averaged. */
static drumca_status write_averages(run_state *rs, drumca_error *err) {
  const size_t nx = (size_t)rs->cfg->model.nx, ny = (size_t)rs->cfg->model.ny;
  /* This process's columns: the whole drum's, or an MPI part's with its
   * ghosts (which run_part_write_npy leaves out). */
  const size_t cols = nx * (size_t)rs->sim->lat->ny;
  double *buf = malloc(4 * cols * sizeof *buf);
  drumca_status st = DRUMCA_OK;
  if (buf == NULL)
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory writing averages");
  st = run_part_agree(rs, st, err);
  if (st != DRUMCA_OK) {
    free(buf);
    return st;
  }
  const size_t map[2] = {nx, ny}, field[3] = {2, nx, ny};
  drumca_averages_rho(rs->avg, buf);
  st = run_part_write_npy(rs, "rho_xy.npy", DRUMCA_NPY_F64, buf, map, 2, err);
  if (st == DRUMCA_OK) {
    drumca_averages_h(rs->avg, buf);
    st = run_part_write_npy(rs, "h_xy.npy", DRUMCA_NPY_F64, buf, map, 2, err);
  }
  if (st == DRUMCA_OK) {
    drumca_averages_grad(rs->avg, buf);
    st = run_part_write_npy(rs, "grad_h.npy", DRUMCA_NPY_F64, buf, field, 3,
                            err);
  }
  const drumca_sim *sim = rs->sim;
  for (size_t i = 0; i < 4 * cols; i++)
    buf[i] = sim->flux != NULL && sim->flux_steps > 0
                 ? (double)sim->flux[i] / (double)sim->flux_steps
                 : NAN;
  if (st == DRUMCA_OK)
    st = run_part_write_npy(rs, "flux_a.npy", DRUMCA_NPY_F64, buf, field, 3,
                            err);
  if (st == DRUMCA_OK)
    st = run_part_write_npy(rs, "flux_b.npy", DRUMCA_NPY_F64, buf + 2 * cols,
                            field, 3, err);
  free(buf);
  return st;
}

/* --------------------------------------------------------- checkpoints -- */

/* Makes the streams' rows durable, then saves the state with the marks
 * that say how many of them belong to it. */
/* The streams are rank 0's; so are the marks the checkpoint keeps. */
static drumca_status sync_streams(run_state *rs, drumca_checkpoint_marks *m,
                                  drumca_error *err) {
  FILE *ts = rs->ts.f;
  if (fflush(ts) != 0 || fsync(fileno(ts)) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", rs->ts.path,
                       strerror(errno));
  const long bytes = ftell(ts);
  if (bytes < 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot tell %s: %s", rs->ts.path,
                       strerror(errno));
  m->timeseries_bytes = (uint64_t)bytes;
  m->rho_rows = drumca_npy_stream_rows(rs->rho);
  return drumca_npy_stream_sync(rs->rho, err);
}

static drumca_status write_checkpoint(run_state *rs, drumca_error *err) {
  drumca_checkpoint_marks marks = {rs->accepted_at_last_sample,
                                   rs->next_snapshot, rs->ts_rows, 0, 0};
  drumca_status st = DRUMCA_OK;
  if (rs->rank == 0)
    st = sync_streams(rs, &marks, err);
  st = run_part_agree(rs, st, err);
  if (st == DRUMCA_OK)
    st = run_part_checkpoint(rs, &marks, err);
  if (st == DRUMCA_OK)
    rs->last_checkpoint = rs->sim->t;
  return st;
}

/* ------------------------------------------------------------ the loop -- */

drumca_status cli_runner_loop(run_state *rs, drumca_error *err) {
  const drumca_config *cfg = rs->cfg;
  install_signals();
  cli_progress progress;
  const bool show = rs->rank == 0 &&
                    (cfg->progress == DRUMCA_PROGRESS_ON ||
                     (cfg->progress == DRUMCA_PROGRESS_AUTO && isatty(2)));
  cli_progress_start(&progress, show, rs->sim->t, cfg->steps);
  drumca_status st = DRUMCA_OK;
  if (!rs->resumed)
    st = observe_step(rs, cfg->steps == 0, err);
  while (st == DRUMCA_OK && rs->sim->t < cfg->steps) {
    if (run_part_stop(rs, (int)stop_requested) != 0)
      break;
    /* The fluxes average the steps after average-from, as the maps average
     * the samples from it on. */
    if (rs->sim->t >= drumca_config_average_from(cfg))
      st = run_part_agree(rs, drumca_sim_enable_flux(rs->sim, err), err);
    if (st == DRUMCA_OK)
      st = run_part_step(rs, err);
    if (st == DRUMCA_OK)
      st = observe_step(rs, rs->sim->t == cfg->steps, err);
    if (st == DRUMCA_OK && cfg->checkpoint_every > 0 &&
        rs->sim->t % cfg->checkpoint_every == 0)
      st = write_checkpoint(rs, err);
    cli_progress_update(&progress, rs->sim->t);
  }
  cli_progress_finish(&progress, rs->sim->t);
  rs->stop_signal = run_part_stop(rs, (int)stop_requested);
  /* A stopped run always leaves a checkpoint to resume from, and a finished
   * one does when checkpoints were asked for, so that `resume --steps`
   * can extend it. */
  const bool stopped = st == DRUMCA_OK && rs->stop_signal != 0 &&
                       rs->sim->t < cfg->steps;
  if (!stopped)
    rs->stop_signal = 0;
  if (st == DRUMCA_OK && rs->last_checkpoint != rs->sim->t &&
      (stopped || cfg->checkpoint_every > 0))
    st = write_checkpoint(rs, err);
  return st;
}

static const char *signal_name(int sig) {
  return sig == SIGINT    ? "SIGINT"
         : sig == SIGTERM ? "SIGTERM"
         : sig == SIGHUP  ? "SIGHUP"
         : sig == SIGUSR1 ? "SIGUSR1"
                          : "a signal";
}

int cli_runner_finish(run_state *rs, drumca_status run_status,
                      const drumca_error *err) {
  const drumca_config *cfg = rs->cfg;
  drumca_error close_err = {{0}};
  drumca_status cs = drumca_timeseries_close(&rs->ts, &close_err);
  const drumca_status ns = drumca_npy_stream_close(rs->rho, &close_err);
  rs->rho = NULL;
  if (cs == DRUMCA_OK)
    cs = ns;
  char stop_msg[DRUMCA_ERROR_LEN];
  snprintf(stop_msg, sizeof stop_msg,
           "stopped by %s at step %ld; continue with: drumca resume %.300s",
           signal_name(rs->stop_signal), rs->sim != NULL ? rs->sim->t : 0L,
           cfg->out_dir);
  if (rs->sim != NULL && rs->obs != NULL && rs->avg != NULL) {
    long n = 0;
    const double *profile = drumca_observer_profile(rs->obs, &n);
    if (cs == DRUMCA_OK && rs->rank == 0)
      /* No sample averaged (a run that failed before average-from): the
       * header alone, and run.json's profile_samples says 0, rather than
       * a table of NaN. */
      cs = drumca_profile_write(cli_out_path(rs, "profile_h.csv"), profile,
                                n > 0 ? cfg->model.nx : 0, &close_err);
    cs = run_part_agree(rs, cs, &close_err);
    if (cs == DRUMCA_OK)
      cs = write_averages(rs, &close_err);
    drumca_utc_now(rs->info.end_time, sizeof rs->info.end_time);
    /* Decided after every other output is written: "completed" only when
     * all of them are in place, so a run whose last files failed is
     * "failed" (and resume rebuilds them from its final checkpoint). */
    rs->info.status = run_status == DRUMCA_EOVERFLOW ? "overflow"
                      : run_status != DRUMCA_OK || cs != DRUMCA_OK
                          ? "failed"
                      : rs->stop_signal != 0 ? "interrupted"
                                             : "completed";
    rs->info.message = run_status != DRUMCA_OK ? err->msg
                       : cs != DRUMCA_OK       ? close_err.msg
                       : rs->stop_signal != 0  ? stop_msg
                                               : NULL;
    const drumca_status ws = cli_write_runinfo(rs, &close_err);
    if (cs == DRUMCA_OK)
      cs = ws;
  }
  int code;
  const bool speak = rs->rank == 0;
  if (run_status != DRUMCA_OK) {
    if (speak)
      cli_error("%s", err->msg);
    code = run_status == DRUMCA_EOVERFLOW ? CLI_EXIT_OVERFLOW
           : run_status == DRUMCA_EFORMAT ? CLI_EXIT_USAGE
                                          : CLI_EXIT_FAILURE;
  } else if (cs != DRUMCA_OK) {
    if (speak)
      cli_error("%s", close_err.msg);
    code = CLI_EXIT_FAILURE;
  } else if (rs->stop_signal != 0) {
    if (speak)
      fprintf(stderr, "drumca: %s\n", stop_msg);
    code = CLI_EXIT_STOPPED;
  } else {
    const double secs = rs->info.wall_seconds;
    if (speak)
      printf("drumca: %ld steps of %d x %d x %d in %.2f s (%.3g attempts/s); "
             "output in %s/\n",
             rs->sim->t, cfg->model.nx, cfg->model.ny, cfg->model.nz, secs,
             secs > 0 ? (double)rs->info.attempts / secs : 0.0, cfg->out_dir);
    code = CLI_EXIT_OK;
  }
  drumca_averages_free(rs->avg);
  drumca_observer_free(rs->obs);
  run_part_free(rs);
  rs->avg = NULL;
  rs->obs = NULL;
  return code;
}
