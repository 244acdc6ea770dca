/*
 * cmd_run.c: `drumca run`: settings (run_args.c), the output directory,
 * the run's state and streams, then the loop (runner.c).
 *
 * Invariant: every user mistake, a lattice too large for this machine
 * included, ends in one "drumca: error:" line and exit code 2 before any
 * file is written; the directory's lock (run_lock.h) is taken before the
 * first write and held to the end, so no other process writes beside it.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "drumca/averages.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/runinfo.h"
#include "drumca/sim.h"
#include "drumca/timeseries.h"
#include "cli_mpi.h"
#include "run_files.h"
#include "run_lock.h"
#include "runner.h"
#include "thread_check.h"

/* ------------------------------------------------------------ directory -- */

/* Whether dir holds anything but its lock file; -1 (errno set) when it
 * cannot be listed. */
static int dir_has_files(const char *dir) {
  DIR *d = opendir(dir);
  if (d == NULL)
    return -1;
  int found = 0;
  for (struct dirent *e; (e = readdir(d)) != NULL;)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0 &&
        strcmp(e->d_name, CLI_RUN_LOCK_FILE) != 0)
      found = 1;
  closedir(d);
  return found;
}

static int refuse_not_empty(const char *dir) {
  cli_error("--out '%s' is not empty; choose another directory or add "
            "--force to write into it",
            dir);
  return CLI_EXIT_USAGE;
}

/* Creates cfg->out_dir, refusing a non-empty one without --force, then
 * takes its lock (*lock_fd, held until the process exits). The emptiness
 * is checked again under the lock: a run that started in between and has
 * written since would otherwise be overwritten. */
static int prepare_out_dir(const drumca_config *cfg, int *lock_fd) {
  const char *dir = cfg->out_dir;
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      cli_error("--out '%s' exists and is not a directory", dir);
      return CLI_EXIT_USAGE;
    }
    const int full = dir_has_files(dir);
    if (full < 0) {
      cli_error("cannot open --out '%s': %s", dir, strerror(errno));
      return CLI_EXIT_USAGE;
    }
    if (full && !cfg->force)
      return refuse_not_empty(dir);
  } else if (cli_make_dirs(dir) != 0) {
    cli_error("cannot create --out '%s': %s", dir, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  if (access(dir, W_OK) != 0) {
    cli_error("cannot write into --out '%s': %s", dir, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  int code = -1;
  *lock_fd = cli_lock_run_dir(dir, &code);
  if (*lock_fd < 0)
    return code;
  if (!cfg->force && dir_has_files(dir) != 0)
    return refuse_not_empty(dir);
  return -1;
}

/* ------------------------------------------------------------ the run -- */

int cli_run(int argc, char **argv) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  int code = cli_parse_run_args(argc, argv, &cfg);
  if (code < 0)
    code = cli_check_mpi_layout(&cfg);
  if (code < 0)
    code = cli_check_memory(&cfg, 0);
  if (code < 0)
    code = cli_check_threads(cfg.sectors, cfg.threads);
  /* Rank 0 alone prepares the directory (others would see its files); the
   * others learn its verdict and say nothing. */
  int lock_fd = -1;
  if (code < 0 && cli_mpi_rank() == 0)
    code = prepare_out_dir(&cfg, &lock_fd);
  /* With --force, the files of an earlier run go first: a checkpoint of
   * another run must never be paired with this run's outputs, nor its
   * snapshots left beside them. */
  if (code < 0 && cli_mpi_rank() == 0 && cfg.force)
    code = cli_remove_run_files(cfg.out_dir);
  code = cli_mpi_max_int(code);
  if (code >= 0) {
    if (lock_fd >= 0)
      close(lock_fd);
    drumca_config_free(&cfg);
    return code;
  }

  run_state rs;
  memset(&rs, 0, sizeof rs);
  rs.cfg = &cfg;
  rs.last_checkpoint = -1;
  drumca_error err = {{0}};
  rs.started = cli_now();
  drumca_utc_now(rs.info.start_time, sizeof rs.info.start_time);
  rs.info.status = "running";
  rs.info.resumed_from = -1;
  drumca_status st = run_part_start(&rs, &err);
  drumca_status streams = DRUMCA_OK;
  if (st == DRUMCA_OK && rs.rank == 0)
    streams = drumca_timeseries_open(
        &rs.ts, cli_out_path(&rs, "timeseries.csv"), &err);
  if (st == DRUMCA_OK && streams == DRUMCA_OK && rs.rank == 0 &&
      (rs.rho = drumca_npy_stream_open(cli_out_path(&rs, "rho_y.npy"),
                                       (size_t)cfg.model.ny, &err)) == NULL)
    streams = DRUMCA_EIO;
  if (st == DRUMCA_OK)
    st = run_part_agree(&rs, streams, &err);
  if (st == DRUMCA_OK)
    st = cli_write_runinfo(&rs, &err);
  if (st == DRUMCA_OK)
    st = cli_runner_loop(&rs, &err);
  /* Close and write what the run produced, even after a failure, so an
   * overflow leaves every sample taken before it. */
  code = cli_runner_finish(&rs, st, &err);
  drumca_config_free(&cfg);
  if (lock_fd >= 0)
    close(lock_fd);
  return code;
}
