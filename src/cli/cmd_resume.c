/*
 * cmd_resume.c: `drumca resume DIR`: continues a run from DIR/checkpoint.bin
 * (checkpoint.h), with the parameters the checkpoint holds.
 *
 * Invariant: the resumed run's outputs are byte for byte those of the run
 * had it never stopped: timeseries.csv and rho_y.npy are cut back to the
 * rows the checkpoint counts and continued; snapshots and the whole-run
 * files are rewritten as the run reaches them. Only what does not change
 * the trajectory may be given anew (--threads, --progress), and --steps
 * only to extend the run. A checkpoint or stream that does not check out
 * is refused (exit 2) before any file is changed.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "cli_mpi.h"
#include "drumca/runinfo.h"
#include "run_lock.h"
#include "runner.h"
#include "thread_check.h"

static void resume_usage(FILE *out) {
  fputs("usage: drumca resume DIR [--steps N] [--threads N] [--progress] "
        "[--prev]\n"
        "\n"
        "Continues the run in DIR from DIR/checkpoint.bin (written by 'drumca\n"
        "run --checkpoint-every N', at the end of such a run, or when a run is\n"
        "stopped by SIGINT/SIGTERM). The outputs are those the run would have\n"
        "written had it never stopped. The parameters come from the\n"
        "checkpoint and cannot be changed.\n"
        "\n"
        "options:\n"
        "  --steps N            run to step N instead (only to extend the run)\n"
        "  --threads N          threads for the sector mode (0: one per "
        "processor)\n"
        "  --progress           show the progress line even when not a "
        "terminal\n"
        "  --prev               resume from DIR/checkpoint.prev.bin, the one "
        "before\n"
        "  --help               show this help\n"
        "\n"
        "exit codes as for 'drumca run' (see 'drumca run --help').\n",
        out);
}

static bool is_setting(const char *name) {
  const drumca_setting_info *s;
  for (size_t i = 0; (s = drumca_config_setting(i)) != NULL; i++)
    if (strcmp(s->name, name) == 0)
      return true;
  return false;
}

typedef struct resume_args {
  const char *dir;
  long steps; /* -1: as saved */
  int threads;
  bool progress;
  bool prev;
} resume_args;

/* Returns -1 to go on, or the exit code. */
static int parse_resume_args(int argc, char **argv, resume_args *a) {
  a->dir = NULL;
  a->steps = -1;
  a->threads = 0;
  a->progress = false;
  a->prev = false;
  char name[64];
  const char *value;
  /* Each flag once, as for `drumca run`: a second would silently win. */
  bool steps_given = false, threads_given = false, progress_given = false;
  for (int i = 1; i < argc;) {
    if (strncmp(argv[i], "--", 2) != 0) {
      if (a->dir != NULL) {
        cli_error("resume takes one directory, not '%s' too", argv[i]);
        return CLI_EXIT_USAGE;
      }
      a->dir = argv[i++];
      continue;
    }
    if (strcmp(argv[i], "--prev") == 0) {
      if (a->prev) {
        cli_error("--prev is given twice; give each option once");
        return CLI_EXIT_USAGE;
      }
      a->prev = true;
      i++;
      continue;
    }
    const int next = cli_next_flag(argc, argv, i, "resume", name, sizeof name,
                                   &value);
    if (next < 0)
      return CLI_EXIT_USAGE;
    i = next;
    if (strcmp(name, "help") == 0) {
      resume_usage(stdout);
      return CLI_EXIT_OK;
    }
    bool *given = strcmp(name, "steps") == 0     ? &steps_given
                  : strcmp(name, "threads") == 0 ? &threads_given
                  : strcmp(name, "progress") == 0 ? &progress_given
                                                  : NULL;
    if (given != NULL && *given) {
      cli_error("--%s is given twice; give each option once", name);
      return CLI_EXIT_USAGE;
    }
    if (given != NULL)
      *given = true;
    /* The three settings resume takes go through the config's own parsers,
     * so their ranges and messages are those of `drumca run`. */
    drumca_config scratch;
    drumca_config_init(&scratch);
    drumca_error err;
    drumca_status st = DRUMCA_OK;
    if (strcmp(name, "steps") == 0 || strcmp(name, "threads") == 0 ||
        strcmp(name, "progress") == 0) {
      st = drumca_config_set(&scratch, name, value, &err);
    } else if (is_setting(name) || strcmp(name, "config") == 0) {
      st = DRUMCA_EFORMAT; /* a real setting, but not one resume may change */
    } else {
      cli_error("unknown option '--%s' (see 'drumca resume --help')", name);
      drumca_config_free(&scratch);
      return CLI_EXIT_USAGE;
    }
    if (st == DRUMCA_EFORMAT) {
      cli_error("--%s cannot be given to resume: the run's parameters come "
                "from its checkpoint (only --steps, --threads, --progress)",
                name);
    } else if (st != DRUMCA_OK) {
      cli_error("--%s", err.msg);
    } else if (strcmp(name, "steps") == 0) {
      a->steps = scratch.steps;
    } else if (strcmp(name, "threads") == 0) {
      a->threads = scratch.threads;
    } else {
      a->progress = scratch.progress == DRUMCA_PROGRESS_ON;
    }
    drumca_config_free(&scratch);
    if (st != DRUMCA_OK)
      return CLI_EXIT_USAGE;
  }
  if (a->dir == NULL) {
    cli_error("resume needs the run's directory (drumca resume DIR)");
    return CLI_EXIT_USAGE;
  }
  if (strlen(a->dir) >= DRUMCA_PATH_MAX - 64) {
    cli_error("resume: the directory name is too long");
    return CLI_EXIT_USAGE;
  }
  return -1;
}

/* Opens timeseries.csv for the resumed run into rs->ts after checking
 * that its first `bytes` bytes are the header line and exactly `rows`
 * complete rows; changes nothing in the file (cut_timeseries does, once
 * every other check has passed). */
static drumca_status open_timeseries(run_state *rs,
                                     const drumca_checkpoint_marks *m,
                                     drumca_error *err) {
  const char *path = cli_out_path(rs, "timeseries.csv");
  FILE *f = fopen(path, "r+");
  if (f == NULL)
    return drumca_fail(err, errno == ENOENT ? DRUMCA_EFORMAT : DRUMCA_EIO,
                       "cannot open %s: %s", path, strerror(errno));
  struct stat sb;
  const char *why = NULL;
  const size_t hlen = strlen(drumca_timeseries_header);
  uint64_t lines = 0, i = 0;
  int c = EOF, last = EOF;
  if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode))
    why = "it is not a regular file";
  else if ((uint64_t)sb.st_size < m->timeseries_bytes)
    why = "it is shorter than the checkpoint recorded";
  for (; why == NULL && i < m->timeseries_bytes; i++) {
    if ((c = fgetc(f)) == EOF) {
      why = "it cannot be read to the checkpoint's length";
      break;
    }
    if (i < hlen && c != drumca_timeseries_header[i])
      why = "its header line is not drumca's";
    lines += c == '\n';
    last = c;
  }
  if (why == NULL && (last != '\n' || lines != m->timeseries_rows + 1))
    why = "its rows do not match the checkpoint's count";
  if (why != NULL) {
    fclose(f);
    return drumca_fail(err, DRUMCA_EFORMAT,
                       "cannot resume from %s: %s", path, why);
  }
  rs->ts.f = f;
  snprintf(rs->ts.path, sizeof rs->ts.path, "%s", path);
  return DRUMCA_OK;
}

/* Cuts timeseries.csv back to the checkpoint's rows and leaves it open
 * for appending. */
static drumca_status cut_timeseries(run_state *rs,
                                    const drumca_checkpoint_marks *m,
                                    drumca_error *err) {
  FILE *f = rs->ts.f;
  if (fflush(f) != 0 || fseek(f, 0, SEEK_SET) != 0 ||
      ftruncate(fileno(f), (off_t)m->timeseries_bytes) != 0 ||
      fseek(f, 0, SEEK_END) != 0)
    return drumca_fail(err, DRUMCA_EIO, "cannot write %s: %s", rs->ts.path,
                       strerror(errno));
  return DRUMCA_OK;
}

/* Refuses (exit 2) a file in the run directory that is not a regular file
 * before anything opens it: a FIFO would block the first read forever.
 * A missing file is left to the reader that needs it. */
static int check_regular(const char *dir, const char *name) {
  char path[DRUMCA_PATH_MAX + 64];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  struct stat sb;
  if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    cli_error("cannot resume from %s: it is not a regular file", path);
    return CLI_EXIT_USAGE;
  }
  return -1;
}

/* Whether the run's run.json says "completed" (rank 0 reads it; every
 * rank learns the answer). An unreadable run.json says no. */
static bool run_completed(const char *dir) {
  int done = 0;
  if (cli_mpi_rank() == 0) {
    char path[DRUMCA_PATH_MAX + 64], status[32];
    snprintf(path, sizeof path, "%s/run.json", dir);
    drumca_error ignored;
    done = drumca_runinfo_read_status(path, status, sizeof status,
                                      &ignored) == DRUMCA_OK &&
           strcmp(status, "completed") == 0;
  }
  return cli_mpi_max_int(done) != 0;
}

static int resume_locked(const resume_args *a, const char *path,
                         const struct stat *sb);

int cli_resume(int argc, char **argv) {
  resume_args a;
  int code = parse_resume_args(argc, argv, &a);
  if (code >= 0)
    return code;
  char path[DRUMCA_PATH_MAX + 64];
  snprintf(path, sizeof path, "%s/%s", a.dir,
           a.prev ? DRUMCA_CHECKPOINT_PREV_FILE : DRUMCA_CHECKPOINT_FILE);
  struct stat sb;
  if (stat(path, &sb) != 0) {
    cli_error("no checkpoint to resume from: %s: %s (a run leaves one with "
              "--checkpoint-every N, or when stopped by SIGINT/SIGTERM)",
              path, strerror(errno));
    return CLI_EXIT_USAGE;
  }
  code = check_regular(a.dir, a.prev ? DRUMCA_CHECKPOINT_PREV_FILE
                                     : DRUMCA_CHECKPOINT_FILE);
  if (code < 0)
    code = check_regular(a.dir, "timeseries.csv");
  if (code < 0)
    code = check_regular(a.dir, "rho_y.npy");
  if (code >= 0)
    return code;
  /* The lock comes before the checkpoint is read: another process may be
   * writing it. Rank 0 holds it for all ranks. */
  int lock_fd = -1;
  if (cli_mpi_rank() == 0)
    lock_fd = cli_lock_run_dir(a.dir, &code);
  code = cli_mpi_max_int(code);
  if (code < 0)
    code = resume_locked(&a, path, &sb);
  if (lock_fd >= 0)
    close(lock_fd);
  return code;
}

/* The resume proper, with the directory's lock held. */
static int resume_locked(const resume_args *ap, const char *path,
                         const struct stat *cksb) {
  const resume_args a = *ap;
  const struct stat sb = *cksb;
  int code = -1;
  /* Reading holds the file and the state it decodes to at once (one MPI
   * rank, only its share). */
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (!cli_mpi_active() && pages > 0 && page > 0 && sb.st_size > 0 &&
      (uint64_t)sb.st_size > (uint64_t)pages * (uint64_t)page / 2) {
    cli_error("resuming from %s needs %.1f GB, this machine has %.1f GB", path,
              2.0 * (double)sb.st_size / 1073741824.0,
              (double)pages * (double)page / 1073741824.0);
    return CLI_EXIT_USAGE;
  }
  const int threads = a.threads > 0 ? a.threads : omp_get_num_procs();
  run_state rs;
  memset(&rs, 0, sizeof rs);
  drumca_config saved;
  drumca_checkpoint_marks marks;
  drumca_error err = {{0}};
  drumca_status st = run_part_restore(&rs, path, threads, &saved, &marks,
                                      &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return st == DRUMCA_EFORMAT || st == DRUMCA_EINVAL ? CLI_EXIT_USAGE
                                                       : CLI_EXIT_FAILURE;
  }
  drumca_config *cfg = &saved;
  snprintf(cfg->out_dir, sizeof cfg->out_dir, "%s", a.dir);
  cfg->progress = a.progress ? DRUMCA_PROGRESS_ON : DRUMCA_PROGRESS_AUTO;
  const long t = rs.sim->t;
  if (a.steps >= 0 && a.steps < cfg->steps) {
    cli_error("--steps %ld is below the run's %ld steps: resume can only "
              "extend a run",
              a.steps, cfg->steps);
    code = CLI_EXIT_USAGE;
  } else if (a.steps < 0 && t >= cfg->steps && run_completed(a.dir)) {
    cli_error("the run in %s is complete (step %ld of %ld); give --steps N "
              "to extend it",
              a.dir, t, cfg->steps);
    code = CLI_EXIT_USAGE;
  }
  /* A checkpoint at the last step of a run whose run.json does not say
   * "completed" is a run that stopped while writing its final outputs
   * (killed, or a write failed): the loop below does no step, and the
   * finish rebuilds them from the checkpoint's state, byte for byte. */
  if (a.steps >= 0)
    cfg->steps = a.steps;
  if (code < 0)
    code = cli_check_memory(cfg, 0);
  if (code < 0)
    code = cli_check_threads(cfg->sectors, threads);
  if (code >= 0) {
    drumca_averages_free(rs.avg);
    drumca_observer_free(rs.obs);
    run_part_free(&rs);
    drumca_config_free(cfg);
    return code;
  }

  /* rs owns the restored state now; cli_runner_finish frees it. */
  rs.cfg = cfg;
  rs.accepted_at_last_sample = marks.accepted_at_last_sample;
  rs.next_snapshot = (size_t)marks.next_snapshot;
  rs.ts_rows = marks.timeseries_rows;
  rs.last_checkpoint = t;
  rs.resumed = true;
  rs.info.resumed_from = t;
  rs.started = cli_now();
  drumca_utc_now(rs.info.start_time, sizeof rs.info.start_time);
  rs.info.status = "running";
  /* A stream that does not match the checkpoint is refused before any
   * file is changed: nothing is written then, not even run.json. */
  if (rs.rank == 0)
    st = open_timeseries(&rs, &marks, &err);
  if (st == DRUMCA_OK && rs.rank == 0)
    st = drumca_npy_stream_open_append(cli_out_path(&rs, "rho_y.npy"),
                                       (size_t)cfg->model.ny,
                                       (size_t)marks.rho_rows, &rs.rho, &err);
  /* The first change to a file: both streams have checked out. */
  if (st == DRUMCA_OK && rs.rank == 0)
    st = cut_timeseries(&rs, &marks, &err);
  st = run_part_agree(&rs, st, &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    drumca_error ignored;
    drumca_timeseries_close(&rs.ts, &ignored);
    drumca_npy_stream_close(rs.rho, &ignored);
    drumca_averages_free(rs.avg);
    drumca_observer_free(rs.obs);
    run_part_free(&rs);
    drumca_config_free(cfg);
    return st == DRUMCA_EFORMAT ? CLI_EXIT_USAGE : CLI_EXIT_FAILURE;
  }
  st = cli_write_runinfo(&rs, &err);
  if (st == DRUMCA_OK)
    st = cli_runner_loop(&rs, &err);
  code = cli_runner_finish(&rs, st, &err);
  drumca_config_free(cfg);
  return code;
}
