/*
 * cmd_sweep.c: `drumca sweep SPEC_FILE [--jobs N] [--out DIR]`: the jobs of
 * a spec file (sweep_spec.c), each run into OUT/<job name>/ by a child
 * `drumca run` (or `drumca resume`), --jobs of them at a time, the jobs
 * shared among MPI ranks (job i on rank i % size); then rank 0 writes the
 * summary and the phase diagram (sweep_summary.c). docs/sweep.md.
 *
 * Invariant: a job's directory is only ever written by this program's own
 * `run` or `resume` subcommand, with exactly the job's settings on its
 * command line, so it holds what `drumca run` with those flags writes; a
 * job whose run.json says it finished with the same parameters is never
 * run again, so a sweep run twice does no work the second time. The sweep
 * itself removes from a job directory only the files drumca writes there
 * (drumca_rundir_clear), and only while it holds the directory's lock; a
 * directory another drumca process holds is never read or started in. A job
 * ends with the sweep, even a killed one (parent_death.h). Every mistake in the
 * spec ends in one "drumca: error:" line and exit 2 before any job starts.
 *
 * Why child processes rather than threads: the CLI drives one run per
 * process (one signal flag, its own handlers, its outcome printed on
 * stdout and stderr) and FFTW's planner, used by every run's observer, is
 * not thread-safe; a child per job gives each run its own
 * signals, its own log and its own failure, and is by construction the
 * `drumca run` the user would type. posix_spawn (vfork-like in glibc)
 * rather than fork, because an MPI rank may hold pinned memory that a full
 * fork would have to copy or would break.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "batch/children.h"
#include "batch/plan.h"
#include "cli_mpi.h"
#include "drumca/checkpoint.h"
#include "drumca/runinfo.h"
#include "io/atomic_file.h"
#include "io/text_file.h"
#include "parent_death.h"
#include "drive.h"
#include "drumca/run.h"
#include "sweep.h"

/* The copy of the spec a sweep keeps in its directory; it also marks the
 * directory as a sweep's, which may be written into again. */
#define SWEEP_MARK "sweep.ini"

static void sweep_usage(FILE *out) {
  fputs(
      "usage: drumca sweep SPEC_FILE [--jobs N] [--out DIR]\n"
      "\n"
      "Runs every parameter set of SPEC_FILE as its own 'drumca run' into\n"
      "OUT/<job name>/, N at a time, skipping the jobs already finished and\n"
      "resuming the interrupted ones, then writes OUT/summary.csv (one row "
      "per\n"
      "job), OUT/summary_mean.csv (the mean over seeds) and, where fab and "
      "fbb\n"
      "are both [grid] keys, the phase diagram OUT/phase.png (radial and\n"
      "axial index over fab x fbb). Under mpirun, job i runs on rank\n"
      "i % ranks and rank 0 writes the summary.\n"
      "\n"
      "SPEC_FILE (docs/sweep.md):\n"
      "  [sweep]          out = DIR, jobs = N, and any 'drumca run' setting\n"
      "                   every job shares (steps = 2000, ny = 100, ...)\n"
      "  [grid]           a setting per line with a comma-separated list of\n"
      "                   values (fab = 0.2, 0.6, 1.0); the lists are crossed\n"
      "  [run NAME]       an explicit parameter set (preset = literal); the\n"
      "                   [run] sections are crossed with the grid\n"
      "  A later section's value replaces [sweep]'s; comments start with ';'\n"
      "  or '#' at the start of a line, or ' ;' after a value. A job is named\n"
      "  after its run and grid values: NAME_fab=0.2_seed=1.\n"
      "\n"
      "options:\n"
      "  --jobs N      jobs at once on this machine (default: the spec's "
      "jobs,\n"
      "                else one per processor)\n"
      "  --out DIR     the sweep's directory (default: the spec's out, else\n"
      "                drumca-sweep)\n"
      "  --help        show this help\n"
      "\n"
      "SIGINT, SIGTERM or SIGUSR1 (the one mpirun passes on to the ranks)\n"
      "stops the running jobs after their current step, each with a\n"
      "checkpoint; the same command later resumes them.\n"
      "\n"
      "exit codes: 0 every job finished (an overflow is a result, listed in\n"
      "the summary), 1 a job failed or a file could not be written, 2 bad\n"
      "usage or spec, 4 stopped by a signal (run the same command again)\n",
      out);
}

/* ---------------------------------------------------------- arguments -- */

typedef struct sweep_args {
  const char *spec;
  const char *out; /* NULL: the spec's */
  int jobs;        /* 0: the spec's, else one per processor */
} sweep_args;

static int parse_sweep_args(int argc, char **argv, sweep_args *a) {
  memset(a, 0, sizeof *a);
  cli_seen seen = {0};
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      sweep_usage(stdout);
      return CLI_EXIT_OK;
    }
    const bool is_jobs =
        strncmp(arg, "--jobs", 6) == 0 && (arg[6] == '\0' || arg[6] == '=');
    const bool is_out =
        strncmp(arg, "--out", 5) == 0 && (arg[5] == '\0' || arg[5] == '=');
    if (is_jobs || is_out) {
      const char *eq = strchr(arg, '=');
      const char *value = eq != NULL ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
      if (value == NULL) {
        cli_error("option '%s' needs a value", arg);
        return CLI_EXIT_USAGE;
      }
      if (!cli_once(&seen, is_out ? "--out" : "--jobs"))
        return CLI_EXIT_USAGE;
      if (is_out) {
        a->out = value;
        continue;
      }
      long v = 0;
      drumca_error err;
      if (drumca_parse_integer("--jobs", value, 1, SWEEP_MAX_CONCURRENT, &v,
                               &err) != DRUMCA_OK) {
        cli_error("%s", err.msg);
        return CLI_EXIT_USAGE;
      }
      a->jobs = (int)v;
      continue;
    }
    if (strncmp(arg, "--", 2) == 0) {
      static const char *const options[] = {"jobs", "out", "help"};
      cli_unknown_option("sweep", arg, options,
                         sizeof options / sizeof options[0]);
      return CLI_EXIT_USAGE;
    }
    if (a->spec != NULL) {
      cli_error("sweep takes one SPEC_FILE (got '%s' and '%s')", a->spec, arg);
      return CLI_EXIT_USAGE;
    }
    a->spec = arg;
  }
  if (a->spec == NULL) {
    cli_error("sweep needs a SPEC_FILE (see 'drumca sweep --help')");
    return CLI_EXIT_USAGE;
  }
  return -1;
}

/* ---------------------------------------------------------- directory -- */

/* Copies the spec into OUT/sweep.ini through a temporary file
 * (atomic_file.h), so that the directory says which spec made it. */
static int copy_spec(const char *spec, const char *out) {
  char path[DRUMCA_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/%s", out, SWEEP_MARK);
  drumca_error err;
  FILE *in = NULL;
  drumca_status st = drumca_open_regular(spec, "sweep spec", &in, &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return cli_exit_code(st);
  }
  drumca_atomic_file af;
  st = drumca_atomic_open(&af, path, "wb", &err);
  char buf[8192];
  size_t n;
  while (st == DRUMCA_OK && (n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, af.f) != n)
      st = drumca_fail(&err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                       strerror(errno));
  if (st == DRUMCA_OK && ferror(in))
    st = drumca_fail(&err, DRUMCA_EIO, "cannot read %s", spec);
  fclose(in);
  if (st == DRUMCA_OK)
    st = drumca_atomic_commit(&af, &err);
  else
    drumca_atomic_abort(&af); /* does nothing if the open failed */
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* Takes OUT/sweep.lock (an fcntl lock, released when the process ends), so
 * that a second sweep started on the same directory stops at once rather
 * than running the same jobs into the same directories. *fd is the lock's. */
static int lock_sweep_dir(const char *out, int *fd) {
  char path[DRUMCA_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/sweep.lock", out);
  *fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (*fd < 0) {
    cli_error("cannot create %s: %s", path, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(*fd, F_SETLK, &fl) != 0) {
    const int e = errno;
    if (e == EACCES || e == EAGAIN) {
      cli_error("another drumca sweep is running in '%s'; wait for it or "
                "stop it first",
                out);
      return CLI_EXIT_USAGE;
    }
    cli_error("cannot lock %s: %s", path, strerror(e));
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* Creates OUT and OUT/logs and takes the lock; a non-empty OUT must be a
 * sweep's. */
static int prepare_sweep_dir(const char *spec, const char *out, int *lock) {
  char path[DRUMCA_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/%s", out, SWEEP_MARK);
  struct stat st;
  if (stat(out, &st) == 0 && !S_ISDIR(st.st_mode)) {
    cli_error("the sweep's out '%s' exists and is not a directory", out);
    return CLI_EXIT_USAGE;
  }
  if (!cli_dir_empty(out) && access(path, F_OK) != 0) {
    cli_error("'%s' is not empty and holds no %s, so it is not a sweep's "
              "directory; choose another out",
              out, SWEEP_MARK);
    return CLI_EXIT_USAGE;
  }
  snprintf(path, sizeof path, "%s/logs", out);
  if (cli_make_dirs(path) != 0) {
    cli_error("cannot create '%s': %s", path, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  const int code = lock_sweep_dir(out, lock);
  return code >= 0 ? code : copy_spec(spec, out);
}

/* ------------------------------------------------------------ children -- */

typedef struct job_state {
  batch_plan act;
  double started;
  int exit_code;
  bool done;   /* finished: completed or overflow */
  bool failed; /* ended in an error, or busy */
  bool busy;   /* not run: another drumca process holds its directory */
} job_state;

typedef struct sweep_run_ctx {
  const sweep_spec *s;
  job_state *js;
  char **env;
  int rank, size;
  size_t total, finished; /* jobs to do on this rank, and done so far */
} sweep_run_ctx;

static void add_arg(char ***argv, size_t *n, char *arg) {
  (*argv)[(*n)++] = arg;
  (*argv)[*n] = NULL;
}

/* A copy of text, or "--key=value" when value is non-NULL; malloc'd, NULL
 * when out of memory. */
static char *arg_text(const char *text, const char *value) {
  const size_t len = strlen(text) + (value != NULL ? strlen(value) + 4 : 1);
  char *s = malloc(len);
  if (s != NULL && value != NULL)
    snprintf(s, len, "--%s=%s", text, value);
  else if (s != NULL)
    snprintf(s, len, "%s", text);
  return s;
}

/* The command line of job i's child; NULL when out of memory. */
static char **job_argv(const sweep_spec *s, size_t i, batch_plan act,
                       const char *dir) {
  const sweep_job *j = &s->job[i];
  const size_t most = sweep_max_settings(s);
  const char **keys = malloc((most + 1) * sizeof *keys);
  const char **values = malloc((most + 1) * sizeof *values);
  char **argv = calloc(most + 8, sizeof *argv);
  if (keys == NULL || values == NULL || argv == NULL) {
    free(keys);
    free(values);
    free(argv);
    return NULL;
  }
  size_t n = 0;
  add_arg(&argv, &n, arg_text("drumca", NULL));
  const size_t ns = sweep_job_settings(s, j, keys, values);
  if (act == BATCH_PLAN_START) {
    add_arg(&argv, &n, arg_text("run", NULL));
    for (size_t k = 0; k < ns; k++)
      add_arg(&argv, &n, arg_text(keys[k], values[k]));
    add_arg(&argv, &n, arg_text("out", dir));
    add_arg(&argv, &n, arg_text("--force", NULL));
  } else {
    add_arg(&argv, &n, arg_text("resume", NULL));
    add_arg(&argv, &n, arg_text(dir, NULL));
    /* Only what resume may be given anew: the threads. */
    for (size_t k = 0; k < ns; k++)
      if (strcmp(keys[k], "threads") == 0)
        add_arg(&argv, &n, arg_text(keys[k], values[k]));
  }
  free(keys);
  free(values);
  for (size_t k = 0; k < n; k++)
    if (argv[k] == NULL) {
      for (size_t m = 0; m < n; m++)
        free(argv[m]);
      free(argv);
      return NULL;
    }
  return argv;
}

static void free_argv(char **argv) {
  for (size_t k = 0; argv != NULL && argv[k] != NULL; k++)
    free(argv[k]);
  free(argv);
}

static void job_dir(const sweep_spec *s, size_t i, char *buf, size_t size) {
  snprintf(buf, size, "%s/%s", s->out, s->job[i].name);
}

static void report_busy(sweep_run_ctx *R, size_t i);

/* Clears job i's directory for a fresh start under the directory's lock
 * (drumca_rundir_lock), so that nothing is removed while another drumca process
 * (a job of an earlier sweep still stopping, a run the user started)
 * writes there; such a job is reported busy. -1 when done. */
static int clear_for_start(sweep_run_ctx *R, size_t i, const char *dir) {
  struct stat sb;
  if (stat(dir, &sb) != 0 && errno == ENOENT)
    return -1;
  if (drumca_rundir_busy(dir)) {
    report_busy(R, i);
    return CLI_EXIT_FAILURE;
  }
  drumca_error err;
  int lock = -1;
  drumca_status st = drumca_rundir_lock(dir, &lock, &err);
  /* Nothing of an older run stays beside the new one's outputs; the user's
   * files (notes, figures/ of drumca plot) stay. */
  if (st == DRUMCA_OK) {
    st = drumca_rundir_clear(dir, &err);
    close(lock); /* the job's own process takes it next */
  }
  if (st == DRUMCA_OK)
    return -1;
  cli_error("%s", err.msg);
  return cli_exit_code(st);
}

/* Starts job i (a batch_child_ops start): its command appended to
 * OUT/logs/<name>.log, its output into the same file (children.h). */
static bool start_job(void *ctx, size_t i, pid_t *pid) {
  sweep_run_ctx *R = ctx;
  const sweep_spec *s = R->s;
  job_state *js = &R->js[i];
  char dir[SWEEP_DIR_LEN];
  char log[SWEEP_FILE_LEN];
  job_dir(s, i, dir, sizeof dir);
  snprintf(log, sizeof log, "%s/logs/%s.log", s->out, s->job[i].name);
  js->failed = true; /* until it has started */
  if (js->act == BATCH_PLAN_START && clear_for_start(R, i, dir) >= 0)
    return false;
  char **argv = job_argv(s, i, js->act, dir);
  if (argv == NULL) {
    cli_error("out of memory starting %s", s->job[i].name);
    return false;
  }
  const int rc = batch_child_spawn(log, argv, R->env, pid);
  free_argv(argv);
  if (rc != 0) {
    cli_error("cannot start job %s (log %s): %s", s->job[i].name, log,
              strerror(rc));
    return false;
  }
  js->failed = false;
  js->started = cli_now();
  return true;
}

static void print_prefix(const sweep_run_ctx *R) {
  if (R->size > 1)
    printf("sweep[rank %d]: ", R->rank);
  else
    fputs("sweep: ", stdout);
}

/* Job i is not run: another drumca process holds its directory's lock. */
static void report_busy(sweep_run_ctx *R, size_t i) {
  R->js[i].busy = R->js[i].failed = true;
  print_prefix(R);
  printf("%s: busy: %s/%s is in use by another drumca process; not run\n",
         R->s->job[i].name, R->s->out, R->s->job[i].name);
  fflush(stdout);
}

/* Records how job i's child ended (a batch_child_ops ended); a resume whose
 * checkpoint was refused (exit 2) is queued again, to start from the
 * beginning. */
static batch_child_next job_ended(void *ctx, size_t i, int status) {
  sweep_run_ctx *R = ctx;
  job_state *js = &R->js[i];
  const int code = batch_child_exit_code(status);
  js->exit_code = code;
  const double secs = cli_now() - js->started;
  const char *name = R->s->job[i].name;
  char dir[SWEEP_DIR_LEN];
  job_dir(R->s, i, dir, sizeof dir);
  /* Refused because another process took the directory after the sweep
   * looked (its log says by whom): busy, not a bad checkpoint. */
  if (code == CLI_EXIT_USAGE && drumca_rundir_busy(dir)) {
    report_busy(R, i);
    return BATCH_CHILD_DONE;
  }
  if (batch_resume_refused(js->act, code, dir)) {
    print_prefix(R);
    printf("%s: its checkpoint cannot be resumed (see %s/logs/%s.log); "
           "starting it again\n",
           name, R->s->out, name);
    js->act = BATCH_PLAN_START;
    return BATCH_CHILD_AGAIN;
  }
  const bool stopped = batch_stopped(code);
  js->done = code == CLI_EXIT_OK || code == CLI_EXIT_OVERFLOW;
  js->failed = !js->done && !stopped;
  if (js->done)
    R->finished++;
  print_prefix(R);
  if (js->done)
    printf("[%zu/%zu] %s: %s (%.1f s)\n", R->finished, R->total, name,
           code == CLI_EXIT_OK ? "completed" : "overflow", secs);
  else if (stopped)
    printf("%s: stopped at a checkpoint (%.1f s)\n", name, secs);
  else
    printf("%s: failed with exit code %d (%.1f s); see %s/logs/%s.log\n", name,
           code, secs, R->s->out, name);
  fflush(stdout);
  return BATCH_CHILD_DONE;
}

/* ------------------------------------------------------------ the jobs -- */

/* How long the sweep waits, in all, for job directories that another
 * drumca process holds (drumca_rundir_lock) before it gives those jobs up as
 * busy: the jobs of a sweep killed a moment ago are still finishing their step
 * and writing their checkpoint (parent_death.h), and the sweep run again
 * must neither read their files half-written nor start beside them.
 * DRUMCA_SWEEP_LOCK_WAIT (seconds, 0 to 3600) changes it. */
static double lock_wait_seconds(void) {
  const char *v = getenv("DRUMCA_SWEEP_LOCK_WAIT");
  char *end = NULL;
  const double w = v != NULL ? strtod(v, &end) : 30.0;
  return v == NULL || end == v || *end != '\0' || !(w >= 0 && w <= 3600) ? 30.0
                                                                         : w;
}

/* Job i's directory is busy (a batch_wait_free callback): says so. */
typedef struct busy_note {
  const sweep_run_ctx *R;
  size_t i;
  const char *dir;
} busy_note;

static void say_waiting(void *ctx, double left) {
  const busy_note *b = ctx;
  print_prefix(b->R);
  printf("%s: %s is in use by another drumca process; waiting for it (up "
         "to %.0f s)\n",
         b->R->s->job[b->i].name, b->dir, left);
  fflush(stdout);
}

/* Plans this rank's jobs (job i is rank i % size's), runs those left to do
 * and says how it went. Returns 0 when all finished, CLI_EXIT_FAILURE when
 * one failed, CLI_EXIT_STOPPED (128 + the signal after a second one) when a
 * signal stopped them. */
static int run_jobs(const sweep_spec *s, int jobs, int rank, int size,
                    const char *spec) {
  job_state *js = calloc(s->njobs, sizeof *js);
  size_t *queue = calloc(s->njobs, sizeof *queue);
  size_t *mine = calloc(s->njobs + 1, sizeof *mine);
  sweep_run_ctx R = {s, js, batch_child_environment(), rank, size, 0, 0};
  if (js == NULL || queue == NULL || mine == NULL || R.env == NULL) {
    cli_error("out of memory");
    free(js);
    free(queue);
    free(mine);
    free(R.env);
    return CLI_EXIT_FAILURE;
  }
  const size_t nmine = batch_share(s->njobs, rank, size, mine);
  size_t nqueue = 0, ndone = 0, nresume = 0, nbusy = 0;
  const double deadline = batch_now() + lock_wait_seconds();
  for (size_t k = 0; k < nmine; k++) {
    const size_t i = mine[k];
    char dir[SWEEP_DIR_LEN];
    job_dir(s, i, dir, sizeof dir);
    /* A directory in use is looked at only once it is free: its run.json
     * and checkpoint are those of a process still writing them. */
    busy_note note = {&R, i, dir};
    if (!batch_wait_free(dir, deadline, say_waiting, &note)) {
      report_busy(&R, i);
      nbusy++;
      continue;
    }
    const char *why = NULL;
    drumca_config cfg;
    drumca_error err;
    sweep_job_config(s, &s->job[i], &cfg, &err); /* the spec validated it */
    js[i].act = batch_plan_run(dir, &cfg, NULL, &why);
    drumca_config_free(&cfg);
    if (js[i].act == BATCH_PLAN_KEEP) {
      js[i].done = true;
      ndone++;
      continue;
    }
    nresume += js[i].act == BATCH_PLAN_RESUME;
    queue[nqueue++] = i;
    if (why != NULL) {
      print_prefix(&R);
      printf("%s: starting it again: %s\n", s->job[i].name, why);
    }
  }
  R.total = nqueue;
  char busy[64] = "";
  if (nbusy > 0)
    snprintf(busy, sizeof busy, ", %zu busy", nbusy);
  print_prefix(&R);
  printf("%zu jobs in %s: %zu done before, %zu to resume, %zu to start%s "
         "(%d at a time)\n",
         ndone + nqueue + nbusy, s->out, ndone, nresume, nqueue - nresume, busy,
         jobs);
  fflush(stdout);

  const batch_child_ops ops = {&R, start_job, job_ended};
  if (!batch_run_children(s->njobs, queue, nqueue, jobs, &ops)) {
    cli_error("out of memory");
    for (size_t k = 0; k < nqueue; k++)
      js[queue[k]].failed = true;
  }

  size_t left = 0, failed = 0;
  nbusy = 0;
  for (size_t k = 0; k < nmine; k++) {
    const size_t i = mine[k];
    left += !js[i].done && !js[i].failed;
    failed += js[i].failed && !js[i].busy;
    nbusy += js[i].busy;
  }
  int code = CLI_EXIT_OK;
  if (left > 0) {
    print_prefix(&R);
    printf("stopped by %s with %zu job(s) not finished; run 'drumca sweep "
           "%s' again to resume\n",
           batch_signal_name(batch_stop_last()), left, spec);
    code = batch_stop_code();
  } else if (failed > 0 || nbusy > 0) {
    if (failed > 0) {
      print_prefix(&R);
      printf("%zu job(s) failed; their logs are in %s/logs/\n", failed, s->out);
    }
    if (nbusy > 0) {
      print_prefix(&R);
      printf("%zu job(s) busy, not run: another drumca process holds their "
             "directories; run 'drumca sweep %s' again once it has ended\n",
             nbusy, spec);
    }
    code = CLI_EXIT_FAILURE;
  }
  fflush(stdout);
  free(R.env);
  free(js);
  free(queue);
  free(mine);
  return code;
}

/* --------------------------------------------------------- the command -- */

int cli_sweep(int argc, char **argv) {
  sweep_args a;
  int code = parse_sweep_args(argc, argv, &a);
  if (code >= 0)
    return code;
  sweep_spec s;
  drumca_error err = {{0}};
  drumca_status st = sweep_spec_load(a.spec, &s, &err);
  if (st == DRUMCA_OK && a.out != NULL)
    st = sweep_spec_set_out(&s, a.out, &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    sweep_spec_free(&s);
    return st == DRUMCA_ENOMEM ? CLI_EXIT_FAILURE : CLI_EXIT_USAGE;
  }
  const int jobs = a.jobs > 0   ? a.jobs
                   : s.jobs > 0 ? s.jobs
                                : omp_get_num_procs();
  const int rank = drumca_world_rank(), size = drumca_world_size();
  /* Before anything is written: every job fits this machine's memory, and
   * no job folder (nor logs/) is a link, which the job's run would follow:
   * a link to another run would have that run wiped and run again. */
  char dir[SWEEP_DIR_LEN];
  snprintf(dir, sizeof dir, "%s/logs", s.out);
  code = cli_check_own_dir(dir);
  for (size_t i = 0; code < 0 && i < s.njobs; i++) {
    drumca_config cfg;
    sweep_job_config(&s, &s.job[i], &cfg, &err); /* the spec validated it */
    if (drumca_run_check_memory(&cfg, 0, &err) != DRUMCA_OK) {
      cli_error("%s", err.msg);
      code = CLI_EXIT_USAGE;
    }
    drumca_config_free(&cfg);
    job_dir(&s, i, dir, sizeof dir);
    if (code < 0)
      code = cli_check_own_dir(dir);
  }
  int lock = -1;
  if (code < 0 && rank == 0)
    code = prepare_sweep_dir(a.spec, s.out, &lock);
  /* Every rank learns whether one refused, and waits for rank 0's
   * directory. */
  code = drumca_world_max_int(code < 0 ? CLI_EXIT_OK : code);
  if (code == CLI_EXIT_OK) {
    code = run_jobs(&s, jobs, rank, size, a.spec);
    /* Waits for every rank's jobs: the summary reads them all. */
    code = drumca_world_max_int(code);
    if (rank == 0 && (code == CLI_EXIT_OK || code == CLI_EXIT_FAILURE)) {
      const int sc = sweep_write_summary(&s);
      if (sc >= 0)
        code = sc;
    }
  }
  if (lock >= 0)
    close(lock);
  sweep_spec_free(&s);
  return code;
}
