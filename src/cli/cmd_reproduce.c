/*
 * cmd_reproduce.c: `drumca reproduce [--quick] [--seeds N] [--jobs J]
 * [--threads T] [--out DIR]`: runs the scenarios of the paper's Figs. 1a-d,
 * 3, 4, 5 and its regime sweeps, each for the seeds 1..N, as child `drumca
 * run` processes into DIR/<scenario>/s<seed>/ (J at a time; under mpirun
 * the runs are shared out over the ranks, J at a time on each), draws the
 * figures of seed 1 with a child `drumca plot`, measures the criteria of
 * docs/criteria.md on every run, and writes DIR/report.md and
 * DIR/report.html: claim by claim the paper's sentence, the figures, every
 * measured value as mean ± standard error over the seeds with the count of
 * seeds that meet its threshold, and a verdict from the seeds' verdicts
 * (ensemble.h).
 *
 * Invariant: every run is made by this same program's `run` subcommand
 * (through /proc/self/exe), with only the scenario's own parameters and its
 * seed on its command line, so each run directory is exactly what `drumca
 * run` writes with drumca's current defaults; the criteria are computed by
 * the same library calls `drumca criteria` uses. At most J children run at
 * once (on each rank) and each sector-mode run has T threads, with J x T at
 * most the processors whenever T > 1. The report always has one verdict
 * line per claim, with the count of seeds behind it; a failed run is a
 * seed "not measured", which can only weaken a verdict. On any number of
 * ranks the report is the one-process report byte for byte but for the
 * wall times: every run's command line is the same, and rank 0 writes the
 * report alone from every run's exit codes and criteria, measured by the
 * same calls on the same files. A stop signal stops every running child
 * (each with its checkpoint) and writes no report. DIR is written by one
 * reproduce at a time (rank 0 holds its lock, drumca_rundir_lock, for the
 * whole command); DIR/reproduce.json, written before the first run, names
 * the settings that change the runs (mode, seeds), and its status
 * ("completed" or "failed") is written last, after the report. The same
 * command run again continues (plan_jobs): a run is kept only when its
 * run.json says it finished with exactly the parameters this reproduce
 * gives it, so a continued reproduce's report is the uninterrupted one but
 * for the wall times.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "children.h"
#include "cli.h"
#include "cli_mpi.h"
#include "drive.h"
#include "io/atomic_file.h"
#include "io/text_file.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/criteria.h"
#include "drumca/ensemble.h"
#include "drumca/run.h"
#include "drumca/runinfo.h"

/* The output directory's path is kept shorter than the paths built from it,
 * so that every "DIR/<scenario>/s<seed>/<file>" fits. */
enum {
  REPRO_OUT = 3072,
  REPRO_PATH = 4096,
  REPRO_ARGS = 48,
  REPRO_ARGBUF = 2048,
  REPRO_MAX_SEEDS = 64
};

static void reproduce_usage(FILE *out) {
  fputs(
      "usage: drumca reproduce [--quick] [--seeds N] [--jobs J] "
      "[--threads T]\n"
      "                        [--engine E] [--out DIR] [--force]\n"
      "                        [--report-only]\n"
      "\n"
      "Runs the scenarios of the paper's figures (Fig. 1a-d, 3, 4, 5) and\n"
      "its regime sweeps with drumca's current defaults, each for the seeds\n"
      "1..N, into DIR/<scenario>/s<seed>/; draws the figures of seed 1,\n"
      "measures the criteria of docs/criteria.md on every run and writes\n"
      "DIR/report.md and DIR/report.html: each value as mean +- standard\n"
      "error over the seeds and the count of seeds meeting its threshold,\n"
      "one verdict per claim from the seeds' verdicts (reproduced when at\n"
      "least 3/4 of the seeds reproduce it, partly when at least 1/4 do at\n"
      "least partly; docs/criteria.md, \"Seed ensembles\").\n"
      "\n"
      "options:\n"
      "  --quick       reduced sizes and times (ny = 200 for 3000 steps,\n"
      "                Fig. 5 at ny = 512 for 10^4 steps) instead of the\n"
      "                paper's (ny = 200 for 10^4 steps, Fig. 5 at\n"
      "                ny = 1024 for 10^5 steps)\n"
      "  --seeds N     seeds per scenario, 1..64 (default 8; 3 with --quick)\n"
      "  --jobs J      runs at once (default: one per processor)\n"
      "  --threads T   threads of each sector-mode run (the long Fig. 5\n"
      "                drum; every other run is serial). Default: the\n"
      "                processors / J, at least 1. The Fig. 5 seeds start\n"
      "                first and may all run together, so J x T may not\n"
      "                exceed the processors when T > 1\n"
      "  --engine E    the engine of every run: fast (default) or event\n"
      "                (the same law without the rejected attempts;\n"
      "                serial, so the Fig. 5 drum runs without sectors)\n"
      "  --out DIR     where to write (default drumca-reproduce; created)\n"
      "  --force       start over: run every run again, even in a DIR that\n"
      "                is not empty (drumca's own files are replaced, the\n"
      "                others left)\n"
      "  --report-only run nothing: measure the runs already in DIR (made\n"
      "                by the same mode, with at least N seeds) and write\n"
      "                the report again\n"
      "  --help        show this help\n"
      "\n"
      "Each run's log is DIR/logs/<scenario>_s<seed>.log, its criteria\n"
      "DIR/criteria/<scenario>_s<seed>.json. Under mpirun the runs are\n"
      "shared out over the ranks (the k-th costliest on rank k % ranks,\n"
      "J at a time on each) and rank 0 writes the report, the same as one\n"
      "process writes but for the wall times.\n"
      "\n"
      "SIGINT, SIGTERM or SIGUSR1 (the one mpirun passes on to the ranks)\n"
      "stops the running runs after their current step, each with a\n"
      "checkpoint, and writes no report.\n"
      "\n"
      "The same command run again into the same DIR (the same mode and\n"
      "--seeds and --engine; --jobs and --threads may differ; no --force)\n"
      "continues a\n"
      "stopped, killed or finished reproduce: the runs whose run.json says\n"
      "completed are kept, those stopped with a checkpoint resumed, the\n"
      "others started; then the report. DIR/reproduce.json holds the\n"
      "settings; a DIR of other settings, or with files reproduce does not\n"
      "write, is refused, and so is a DIR another drumca process is using.\n"
      "\n"
      "exit codes: 0 done (every run ran; the verdicts are in the report),\n"
      "1 a run, a plot or the report failed, 2 bad usage, 4 stopped by a\n"
      "signal\n",
      out);
}

/* ---------------------------------------------------------------- modes -- */

/* The sizes and times of one mode. */
typedef struct repro_mode {
  const char *name;
  int ny;       /* Figs. 1, 3, 4 and the sweeps */
  long steps;   /* their length */
  long sample;  /* their sampling interval (a divisor of 100) */
  long t_early; /* Fig. 1b */
  long r_slow;  /* the slower rotation of the S-shape claim */
  long steps_slow;
  int ny5; /* Fig. 5 */
  long steps5, t1_5, sample5;
  int seeds; /* the default ensemble */
} repro_mode;

/* The sampling intervals keep each space-time diagram near 100 to 400 rows:
 * the PNG of a noisy rho(y, t) grows with its rows, and the report's
 * pictures should stay a few MB in all. Eight seeds in full mode resolve a
 * verdict to an eighth; three in quick mode are the fewest that give a
 * standard error with a meaning at a few minutes' cost. */
static const repro_mode MODE_FULL = {"full", 200,  10000,  100,  1000, 300,
                                     2000,   1024, 100000, 2500, 250,  8};
static const repro_mode MODE_QUICK = {"quick", 200, 3000,  20,   1000, 150,
                                      1000,    512, 10000, 1000, 50,   3};
/* For the test suite only (tests/reproduce_test.sh): seconds, not minutes. */
static const repro_mode MODE_TINY = {"tiny", 64,  300, 10,  200, 60,
                                     200,    512, 400, 100, 10,  2};

/* ------------------------------------------------------------ scenarios -- */

typedef enum repro_kind {
  SC_FIG1,  /* the paper's drum: Fig. 1a-c, Fig. 3 at r = 30 */
  SC_FIG1D, /* fbb = 0.7: Fig. 1d */
  SC_SLOW,  /* a slower rotation: Fig. 3's straightening */
  SC_FIG4,  /* fbb = 1.2: Fig. 4 */
  SC_FIG5,  /* the long drum: Fig. 5 */
  SC_SWEEP  /* one point of a regime sweep */
} repro_kind;

/* One seed of one scenario. */
typedef struct repro_run {
  int run_code, plot_code; /* exit codes; -1: not run */
  double seconds;          /* the run's and its plot's, as seen from here */
  bool measured;
  bool here; /* run (or measured) by this MPI rank */
  drumca_criteria crit;
} repro_run;

typedef struct repro_scenario {
  char name[32];
  char what[96];
  repro_kind kind;
  double fab, fbb;
  bool in_fab_sweep, in_fbb_sweep;
  repro_run run[REPRO_MAX_SEEDS]; /* run[s] is seed s + 1 */
} repro_scenario;

#define MAX_SCENARIOS 20

/* What a seed's job does: its run started (again), its stopped run resumed
 * from the checkpoint, or its finished run kept (then plotted only when
 * seed 1's figures are missing). */
typedef cli_plan repro_act;

/* One seed of one scenario on its way: its run, then (seed 1 only) its
 * plot. */
typedef struct repro_job {
  int sc, seed;
  repro_act act;
  bool plotting; /* its run has ended; its child is (to be) the plot */
  double t0;
} repro_job;

typedef struct repro {
  const repro_mode *mode;
  char out[REPRO_OUT];
  int seeds, jobs, threads;
  drumca_engine engine; /* of every run: fast, or event (serial only) */
  bool report_only;     /* measure the runs already in out, run nothing */
  bool force;           /* start every run again */
  bool continuing;      /* out holds this same reproduce, stopped or done */
  int lock;             /* rank 0: out's lock (drumca_rundir_lock), or -1 */
  repro_scenario sc[MAX_SCENARIOS];
  int n;
  /* Every job, the costliest first, and this rank's share of them. */
  repro_job *list;
  size_t *mine;
  size_t nmine;
} repro;

static repro_scenario *add_scenario(repro *R, const char *name, repro_kind kind,
                                    double fab, double fbb, const char *what) {
  repro_scenario *s = &R->sc[R->n++];
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", name);
  snprintf(s->what, sizeof s->what, "%s", what);
  s->kind = kind;
  s->fab = fab;
  s->fbb = fbb;
  for (int i = 0; i < REPRO_MAX_SEEDS; i++)
    s->run[i].run_code = s->run[i].plot_code = -1;
  return s;
}

static void build_scenarios(repro *R) {
  repro_scenario *s;
  s = add_scenario(R, "fig1", SC_FIG1, 0.44, 1.0,
                   "Fig. 1a-c, Fig. 3: the paper's drum");
  s->in_fab_sweep = s->in_fbb_sweep = true;
  s = add_scenario(R, "fig1d", SC_FIG1D, 0.44, 0.7, "Fig. 1d: fbb = 0.7");
  s->in_fbb_sweep = true;
  add_scenario(R, "fig3_slow", SC_SLOW, 0.44, 1.0, "Fig. 3: a slower rotation");
  add_scenario(R, "fig4", SC_FIG4, 0.44, 1.2, "Fig. 4: fbb = 1.2");
  add_scenario(R, "fig5", SC_FIG5, 0.44, 1.0, "Fig. 5: the long drum");
  static const double fabs_[] = {0.1, 0.2, 0.6, 0.8, 1.0, 1.2};
  for (size_t i = 0; i < sizeof fabs_ / sizeof fabs_[0]; i++) {
    char name[32], what[96];
    snprintf(name, sizeof name, "sweep_fab_%.1f", fabs_[i]);
    snprintf(what, sizeof what, "regimes: fab = %g", fabs_[i]);
    s = add_scenario(R, name, SC_SWEEP, fabs_[i], 1.0, what);
    s->in_fab_sweep = true;
  }
  static const double fbbs[] = {0.5, 0.6};
  for (size_t i = 0; i < sizeof fbbs / sizeof fbbs[0]; i++) {
    char name[32], what[96];
    snprintf(name, sizeof name, "sweep_fbb_%.1f", fbbs[i]);
    snprintf(what, sizeof what, "regimes: fbb = %g", fbbs[i]);
    s = add_scenario(R, name, SC_SWEEP, 0.44, fbbs[i], what);
    s->in_fbb_sweep = true;
  }
}

static repro_scenario *find(repro *R, repro_kind kind) {
  for (int i = 0; i < R->n; i++)
    if (R->sc[i].kind == kind)
      return &R->sc[i];
  return NULL;
}

/* --------------------------------------------------------- child argv -- */

typedef struct argv_buf {
  char buf[REPRO_ARGBUF];
  size_t used;
  char *argv[REPRO_ARGS + 1];
  int argc;
} argv_buf;

static void arg(argv_buf *a, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void arg(argv_buf *a, const char *fmt, ...) {
  if (a->argc >= REPRO_ARGS || a->used >= sizeof a->buf)
    return;
  va_list ap;
  va_start(ap, fmt);
  const int n = vsnprintf(a->buf + a->used, sizeof a->buf - a->used, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= sizeof a->buf - a->used)
    return;
  a->argv[a->argc++] = a->buf + a->used;
  a->argv[a->argc] = NULL;
  a->used += (size_t)n + 1;
}

/* The sector count of a drum of ny slices: ny / 128 slabs when that gives at
 * least 4 (two slabs of each colour to share out), else serial updating. */
static int sectors_for(int ny) { return ny / 128 >= 4 ? ny / 128 : 0; }

/* The sectors of a scenario's drum: none with the event engine, which runs
 * serially (drumca_engine_validate). */
static int run_sectors(const repro *R, int ny) {
  return R->engine == DRUMCA_ENGINE_EVENT ? 0 : sectors_for(ny);
}

static int ny_of(const repro *R, const repro_scenario *s) {
  return s->kind == SC_FIG5 ? R->mode->ny5 : R->mode->ny;
}

/* A run's directory, log and criteria file. */
static void run_dir(const repro *R, const repro_scenario *s, int seed,
                    char *buf, size_t size) {
  snprintf(buf, size, "%s/%s/s%d", R->out, s->name, seed);
}

static void run_log(const repro *R, const repro_scenario *s, int seed,
                    char *buf, size_t size) {
  snprintf(buf, size, "%s/logs/%s_s%d.log", R->out, s->name, seed);
}

/* The `drumca run` arguments of a scenario's seed: only what the scenario
 * sets, and the seed. */
static void run_args(const repro *R, const repro_scenario *s, int seed,
                     argv_buf *a) {
  const repro_mode *m = R->mode;
  arg(a, "drumca");
  arg(a, "run");
  const int ny = ny_of(R, s);
  /* The paper's drum and frictions (Fig. 1 caption), then the scenario's
   * own changes. */
  arg(a, "--nx=10");
  arg(a, "--ny=%d", ny);
  arg(a, "--nz=40");
  arg(a, "--faa=0.4");
  arg(a, "--fab=%g", s->fab);
  arg(a, "--fbb=%g", s->fbb);
  arg(a, "--lambda=0.5");
  switch (s->kind) {
  case SC_FIG1:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--snapshot-at=%d,%ld,%ld", DRUMCA_CRIT_RADIAL_T, m->t_early,
        m->steps);
    break;
  case SC_FIG1D:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--snapshot-at=%ld", m->steps);
    break;
  case SC_SLOW:
    arg(a, "--r=%ld", m->r_slow);
    arg(a, "--steps=%ld", m->steps_slow);
    break;
  case SC_FIG4:
    /* The paper averages Fig. 4 over t = 9000..10000: the last tenth. */
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    arg(a, "--average-from=%ld", m->steps - m->steps / 10);
    break;
  case SC_FIG5:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps5);
    arg(a, "--sample-every=%ld", m->sample5);
    break;
  case SC_SWEEP:
    arg(a, "--r=30");
    arg(a, "--steps=%ld", m->steps);
    arg(a, "--sample-every=%ld", m->sample);
    break;
  }
  const int k = run_sectors(R, ny);
  if (k > 0) {
    arg(a, "--sectors=%d", k);
    arg(a, "--threads=%d", R->threads);
  }
  /* The default engine is not named: the runs' logs stay as they were. */
  if (R->engine != DRUMCA_ENGINE_FAST)
    arg(a, "--engine=%s", drumca_engine_name(R->engine));
  arg(a, "--seed=%d", seed);
  char dir[REPRO_PATH];
  run_dir(R, s, seed, dir, sizeof dir);
  arg(a, "--out=%s", dir);
  arg(a, "--force");
}

/* The figures each scenario draws: those the report shows, to keep the PNG
 * total small. */
static const char *plot_only(const repro_scenario *s) {
  switch (s->kind) {
  case SC_FIG1:
    return "fig1_core,fig1_front,fig3_profile,spacetime,bands";
  case SC_FIG1D:
    return "fig1_core,fig1_front";
  case SC_SLOW:
    return "fig3_profile";
  case SC_FIG4:
    return "fig4,fig3_profile";
  case SC_FIG5:
    return "fig5,spacetime";
  case SC_SWEEP:
  default:
    /* The sweeps are judged by their table; pictures of ten near-mixtures
     * would cost a few MB and show little. */
    return NULL;
  }
}

static drumca_criteria_opts crit_opts(const repro *R, const repro_scenario *s) {
  drumca_criteria_opts o = {R->mode->t_early, R->mode->steps, 2500};
  if (s->kind == SC_FIG5) {
    o.t1 = R->mode->t1_5;
    o.t_late = R->mode->steps5;
  }
  return o;
}

/* ----------------------------------------------------------------- jobs -- */

/* This rank's share of the jobs while they run (the cli_child_ops
 * context). */
typedef struct repro_queue {
  repro *R;
  repro_job *jobs;
  char **env;
  int done, total; /* this rank's jobs over, and all of them */
} repro_queue;

/* "reproduce: ", or "reproduce[rank R]: " on one of several ranks. */
static void print_prefix(void) {
  if (drumca_world_size() > 1)
    printf("reproduce[rank %d]: ", drumca_world_rank());
  else
    fputs("reproduce: ", stdout);
}

/* Measures a finished run (or, with --report-only, one found in DIR) and
 * writes its criteria file when `write`; false when it could not be
 * measured (the reason appended to its log when `write`). */
static bool load_criteria(const repro *R, const repro_scenario *s, int seed,
                          drumca_criteria *crit, bool write) {
  char dir[REPRO_PATH], log[REPRO_PATH];
  run_dir(R, s, seed, dir, sizeof dir);
  run_log(R, s, seed, log, sizeof log);
  drumca_error err = {{0}};
  const drumca_criteria_opts o = crit_opts(R, s);
  const bool ok = drumca_criteria_load(dir, &o, crit, &err) == DRUMCA_OK;
  if (!write)
    return ok;
  if (!ok) {
    FILE *f = fopen(log, "a");
    if (f != NULL) {
      fprintf(f, "criteria: %s\n", err.msg);
      fclose(f);
    }
    return false;
  }
  char name[REPRO_PATH];
  snprintf(name, sizeof name, "%s/criteria/%s_s%d.json", R->out, s->name, seed);
  /* The run named as the report names it, not by this machine's path. */
  char label[64];
  snprintf(label, sizeof label, "%s/s%d", s->name, seed);
  char *text = cli_criteria_json(label, crit);
  FILE *f = text != NULL ? fopen(name, "w") : NULL;
  if (f != NULL) {
    fputs(text, f);
    fputc('\n', f);
    fclose(f);
  }
  free(text);
  return true;
}

/* Measures a finished run and prints its progress line. */
static void measure(repro *R, const repro_job *j, int done, int total) {
  repro_scenario *s = &R->sc[j->sc];
  repro_run *u = &s->run[j->seed - 1];
  if (u->run_code == CLI_EXIT_OK || u->run_code == CLI_EXIT_OVERFLOW)
    u->measured = load_criteria(R, s, j->seed, &u->crit, true);
  u->seconds = cli_now() - j->t0;
  print_prefix();
  printf("[%3d/%d] %-14s seed %-2d %s", done, total, s->name, j->seed, s->what);
  if ((u->run_code == CLI_EXIT_OK || u->run_code == CLI_EXIT_OVERFLOW) &&
      u->plot_code == CLI_EXIT_OK && u->measured && j->act == CLI_PLAN_KEEP)
    printf(": %s before, kept and measured\n",
           u->run_code == CLI_EXIT_OVERFLOW ? "overflowed" : "done");
  else if ((u->run_code == CLI_EXIT_OK || u->run_code == CLI_EXIT_OVERFLOW) &&
           u->plot_code == CLI_EXIT_OK && u->measured)
    printf(": %s in %.1f s\n",
           R->report_only                     ? "measured"
           : u->run_code == CLI_EXIT_OVERFLOW ? "overflowed (kept, measured)"
                                              : "done",
           u->seconds);
  else
    printf(": FAILED (run exit %d, plot exit %d%s; see logs/%s_s%d.log) after "
           "%.1f s\n",
           u->run_code, u->plot_code, u->measured ? "" : ", not measured",
           s->name, j->seed, u->seconds);
  fflush(stdout);
}

static void crit_file(const repro *R, const repro_scenario *s, int seed,
                      char *buf, size_t size) {
  snprintf(buf, size, "%s/criteria/%s_s%d.json", R->out, s->name, seed);
}

/* Starts job i's run (or its resume), or its plot once the run has ended (a
 * cli_child_ops start); when it cannot, the job is over and measured as
 * failed. */
static bool start_job(void *ctx, size_t i, pid_t *pid) {
  repro_queue *Q = ctx;
  repro *R = Q->R;
  repro_job *j = &Q->jobs[i];
  const repro_scenario *s = &R->sc[j->sc];
  repro_run *u = &R->sc[j->sc].run[j->seed - 1];
  char log[REPRO_PATH], dir[REPRO_PATH], crit[REPRO_PATH];
  run_log(R, s, j->seed, log, sizeof log);
  run_dir(R, s, j->seed, dir, sizeof dir);
  argv_buf a = {.used = 0, .argc = 0};
  if (j->plotting) {
    arg(&a, "drumca");
    arg(&a, "plot");
    arg(&a, "%s", dir);
    arg(&a, "--only=%s", plot_only(s));
    if (s->kind == SC_FIG5)
      arg(&a, "--t1=%ld", R->mode->t1_5);
  } else {
    j->t0 = cli_now();
    /* The run changes: an older measurement of it would lie beside it. */
    crit_file(R, s, j->seed, crit, sizeof crit);
    remove(crit);
    if (j->act == CLI_PLAN_RESUME) {
      /* The log keeps the stopped part's lines; only the threads may be
       * given anew (the rest is the checkpoint's). */
      arg(&a, "drumca");
      arg(&a, "resume");
      arg(&a, "%s", dir);
      if (run_sectors(R, ny_of(R, s)) > 0)
        arg(&a, "--threads=%d", R->threads);
    } else {
      remove(log);
      run_args(R, s, j->seed, &a);
    }
  }
  const int rc = cli_child_spawn(log, a.argv, Q->env, pid);
  if (rc == 0)
    return true;
  print_prefix();
  printf("cannot start the %s of %s seed %d: %s\n",
         j->plotting ? "plot" : "run", s->name, j->seed, strerror(rc));
  if (j->plotting)
    u->plot_code = -1;
  else
    u->run_code = -1;
  measure(R, j, ++Q->done, Q->total);
  return false;
}

/* Ends job i's child that exited with `status` (a cli_child_ops ended):
 * asks for its plot when its run succeeded and it is seed 1 of a scenario
 * with figures, else measures it. A child stopped by a signal is left
 * unmeasured: the whole reproduce stops. */
static cli_child_next job_ended(void *ctx, size_t i, int status) {
  repro_queue *Q = ctx;
  repro *R = Q->R;
  repro_job *j = &Q->jobs[i];
  const repro_scenario *s = &R->sc[j->sc];
  repro_run *u = &R->sc[j->sc].run[j->seed - 1];
  const int code = cli_child_exit_code(status);
  if (code == CLI_EXIT_STOPPED || (cli_stop_count() > 0 && code > 128)) {
    print_prefix();
    printf("%s seed %d: stopped (%.1f s)\n", s->name, j->seed,
           cli_now() - j->t0);
    fflush(stdout);
    return CLI_CHILD_DONE;
  }
  /* A checkpoint that resume refuses (exit 2: one that does not check out)
   * is started again from the beginning, as drumca sweep does; not when
   * another process took the directory after the plan looked. */
  char dir[REPRO_PATH];
  run_dir(R, s, j->seed, dir, sizeof dir);
  if (!j->plotting && j->act == CLI_PLAN_RESUME && code == CLI_EXIT_USAGE &&
      cli_stop_count() == 0 && !drumca_rundir_busy(dir)) {
    print_prefix();
    printf("%s seed %d: its checkpoint cannot be resumed (see "
           "logs/%s_s%d.log); starting it again\n",
           s->name, j->seed, s->name, j->seed);
    fflush(stdout);
    j->act = CLI_PLAN_START;
    return CLI_CHILD_AGAIN;
  }
  if (j->plotting) {
    u->plot_code = code;
  } else {
    u->run_code = code;
    /* 3 is an overflow: the run stopped but kept its outputs. */
    const bool ran = code == CLI_EXIT_OK || code == CLI_EXIT_OVERFLOW;
    if (ran && j->seed == 1 && plot_only(s) != NULL) {
      j->plotting = true;
      return CLI_CHILD_NEXT;
    }
    u->plot_code = ran ? CLI_EXIT_OK : -1;
  }
  measure(R, j, ++Q->done, Q->total);
  return CLI_CHILD_DONE;
}

/* The work of a run, to start the longest first: slices x steps. */
static double job_cost(const repro *R, const repro_job *j) {
  const repro_scenario *s = &R->sc[j->sc];
  const repro_mode *m = R->mode;
  const long steps = s->kind == SC_FIG5   ? m->steps5
                     : s->kind == SC_SLOW ? m->steps_slow
                                          : m->steps;
  return (double)ny_of(R, s) * (double)steps;
}

/* Lists every seed's job, the costliest first (the Fig. 5 seeds would
 * otherwise end the ensemble alone on one core), and this rank's share of
 * them: job k in that order is rank k % ranks's, so that the costliest
 * spread over the ranks. The same on every rank, from the flags alone.
 * False when out of memory. */
static bool make_jobs(repro *R) {
  const int total = R->n * R->seeds;
  const int rank = drumca_world_rank(), size = drumca_world_size();
  R->list = calloc((size_t)total, sizeof *R->list);
  R->mine = calloc((size_t)total, sizeof *R->mine);
  if (R->list == NULL || R->mine == NULL)
    return false;
  repro_job *jobs = R->list;
  for (int i = 0; i < total; i++) {
    jobs[i].sc = i / R->seeds;
    jobs[i].seed = i % R->seeds + 1;
    jobs[i].act = CLI_PLAN_START;
  }
  /* Insertion sort, stable: equal costs keep scenario and seed order. */
  for (int i = 1; i < total; i++)
    for (int k = i; k > 0 && job_cost(R, &jobs[k]) > job_cost(R, &jobs[k - 1]);
         k--) {
      const repro_job t = jobs[k];
      jobs[k] = jobs[k - 1];
      jobs[k - 1] = t;
    }
  R->nmine = 0;
  for (int k = rank; k < total; k += size) {
    R->mine[R->nmine++] = (size_t)k;
    R->sc[jobs[k].sc].run[jobs[k].seed - 1].here = true;
  }
  return true;
}

/* ------------------------------------------------------------ planning -- */

/* Whether the figures of seed 1 that the report shows are all in its
 * figures/ (drumca plot writes each whole, through a .tmp, so one that is
 * there is complete). Kept in step with the claim sections below. */
static bool have_figures(const repro *R, const repro_scenario *s) {
  const repro_mode *m = R->mode;
  char f[8][64];
  int n = 0;
  switch (s->kind) {
  case SC_FIG1:
    snprintf(f[n++], sizeof f[0], "fig1_core_%d.png", DRUMCA_CRIT_RADIAL_T);
    snprintf(f[n++], sizeof f[0], "fig1_core_%ld.png", m->t_early);
    snprintf(f[n++], sizeof f[0], "fig1_core_%ld.png", m->steps);
    snprintf(f[n++], sizeof f[0], "fig1_front_%ld.png", m->steps);
    snprintf(f[n++], sizeof f[0], "fig3_profile.png");
    snprintf(f[n++], sizeof f[0], "spacetime.png");
    snprintf(f[n++], sizeof f[0], "bands.png");
    break;
  case SC_FIG1D:
    snprintf(f[n++], sizeof f[0], "fig1_core_%ld.png", m->steps);
    snprintf(f[n++], sizeof f[0], "fig1_front_%ld.png", m->steps);
    break;
  case SC_SLOW:
    snprintf(f[n++], sizeof f[0], "fig3_profile.png");
    break;
  case SC_FIG4:
    snprintf(f[n++], sizeof f[0], "fig4_grad.png");
    snprintf(f[n++], sizeof f[0], "fig4_flux_a.png");
    snprintf(f[n++], sizeof f[0], "fig4_flux_b.png");
    snprintf(f[n++], sizeof f[0], "fig3_profile.png");
    break;
  case SC_FIG5:
    snprintf(f[n++], sizeof f[0], "fig5_rho.png");
    snprintf(f[n++], sizeof f[0], "fig5_spectrum.png");
    snprintf(f[n++], sizeof f[0], "fig5_kstar.png");
    snprintf(f[n++], sizeof f[0], "spacetime.png");
    break;
  case SC_SWEEP:
    break;
  }
  char dir[REPRO_PATH], path[REPRO_PATH + 600];
  run_dir(R, s, 1, dir, sizeof dir);
  for (int i = 0; i < n; i++) {
    snprintf(path, sizeof path, "%s/figures/%s", dir, f[i]);
    if (access(path, R_OK) != 0)
      return false;
  }
  return true;
}

/* What job j needs in a reproduce that continues (cli_plan_run, children.h,
 * for reproduce's runs): nothing when its run.json says it finished
 * (completed, or overflowed: a result) with the parameters this reproduce
 * gives it (*run_code then says which), a resume when it stopped with a
 * checkpoint ("interrupted", or "running" left by a killed process: its
 * directory is free by now), else a (re)start; *why says why a directory
 * that holds a run is started again. Reads only. */
static repro_act plan_run(const repro *R, const repro_job *j, int *run_code,
                          const char **why) {
  *why = NULL;
  const repro_scenario *s = &R->sc[j->sc];
  char dir[REPRO_PATH];
  run_dir(R, s, j->seed, dir, sizeof dir);
  /* The parameters this reproduce's command line gives the run, read by
   * the same parser `drumca run` uses. */
  argv_buf a = {.used = 0, .argc = 0};
  run_args(R, s, j->seed, &a);
  drumca_config cfg;
  drumca_config_init(&cfg);
  repro_act act = CLI_PLAN_START;
  bool overflowed = false;
  if (cli_parse_run_args(a.argc - 1, a.argv + 1, &cfg) < 0)
    act = cli_plan_run(dir, &cfg, &overflowed, why);
  else
    *why = "its parameters cannot be read";
  drumca_config_free(&cfg);
  if (act == CLI_PLAN_KEEP)
    *run_code = overflowed ? CLI_EXIT_OVERFLOW : CLI_EXIT_OK;
  return act;
}

/* How long the plan waits, in all, for run directories that another
 * drumca process holds (drumca_rundir_lock): the runs of a reproduce
 * killed a moment ago are still finishing their step and writing their
 * checkpoint (parent_death.h), and must be neither read half-written nor
 * started beside. drumca sweep's default wait. */
#define REPRO_LOCK_WAIT 30.0

/* Waits, polling, until no other process holds dir's lock or the deadline
 * passes; true when it is free. */
static bool wait_for_dir(const char *dir, double deadline) {
  if (!drumca_rundir_busy(dir))
    return true;
  print_prefix();
  printf("%s is in use by another drumca process; waiting for it (up to "
         "%.0f s)\n",
         dir, deadline > cli_now() ? deadline - cli_now() : 0.0);
  fflush(stdout);
  const struct timespec poll = {0, 100000000}; /* 0.1 s */
  while (drumca_rundir_busy(dir)) {
    if (cli_now() >= deadline)
      return false;
    nanosleep(&poll, NULL);
  }
  return true;
}

/* Plans this rank's jobs before anything is written: each run directory
 * free (waiting a while for one still held), then in a reproduce that
 * continues what each run needs (plan_run); a kept seed 1 is plotted again
 * only when a figure of it is missing. -1 to go on, or CLI_EXIT_USAGE
 * after one error line when a run directory stays in use. */
static int plan_jobs(repro *R) {
  const double deadline = cli_now() + REPRO_LOCK_WAIT;
  size_t nkeep = 0, nresume = 0, nplot = 0;
  for (size_t k = 0; k < R->nmine; k++) {
    repro_job *j = &R->list[R->mine[k]];
    const repro_scenario *s = &R->sc[j->sc];
    repro_run *u = &R->sc[j->sc].run[j->seed - 1];
    char dir[REPRO_PATH];
    run_dir(R, s, j->seed, dir, sizeof dir);
    if (!wait_for_dir(dir, deadline)) {
      cli_error("'%s' is in use by another drumca process; wait for it to "
                "finish or stop it, then run the same command again",
                dir);
      return CLI_EXIT_USAGE;
    }
    if (!R->continuing)
      continue;
    const char *why = NULL;
    j->act = plan_run(R, j, &u->run_code, &why);
    if (j->act == CLI_PLAN_KEEP) {
      nkeep++;
      u->plot_code = CLI_EXIT_OK;
      j->plotting = j->seed == 1 && plot_only(s) != NULL && !have_figures(R, s);
      nplot += j->plotting;
    }
    nresume += j->act == CLI_PLAN_RESUME;
    if (why != NULL) {
      print_prefix();
      printf("%s seed %d: starting it again: %s\n", s->name, j->seed, why);
    }
  }
  if (R->continuing) {
    print_prefix();
    printf("continuing in %s/: %zu run(s) finished before and kept (%zu of "
           "them to plot), %zu to resume, %zu to start\n",
           R->out, nkeep, nplot, nresume, R->nmine - nkeep - nresume);
    fflush(stdout);
  }
  return -1;
}

/* ------------------------------------------------------------- running -- */

/* Runs (or, with --report-only, finds) this rank's seeds of the scenarios,
 * at most R->jobs children at once, in make_jobs's order, measuring each as
 * it ends; a run kept from before is measured at once (or after its plot).
 * Returns 0, or when a stop signal came before this rank's jobs were over,
 * CLI_EXIT_STOPPED (128 + the signal after a second one); CLI_EXIT_FAILURE
 * when out of memory. */
static int run_all(repro *R) {
  const int total = R->n * R->seeds;
  size_t *queue = calloc(R->nmine + 1, sizeof *queue);
  repro_queue Q = {R, R->list, NULL, 0, (int)R->nmine};
  if (queue == NULL ||
      (!R->report_only && (Q.env = cli_child_environment()) == NULL)) {
    print_prefix();
    printf("out of memory\n");
    free(queue);
    return CLI_EXIT_FAILURE;
  }
  size_t nq = 0;
  for (size_t k = 0; k < R->nmine; k++) {
    repro_job *j = &R->list[R->mine[k]];
    repro_run *u = &R->sc[j->sc].run[j->seed - 1];
    j->t0 = cli_now();
    if (R->report_only) {
      char path[REPRO_PATH + 16], dir[REPRO_PATH];
      run_dir(R, &R->sc[j->sc], j->seed, dir, sizeof dir);
      snprintf(path, sizeof path, "%s/run.json", dir);
      u->run_code = access(path, R_OK) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
      u->plot_code = u->run_code == CLI_EXIT_OK ? CLI_EXIT_OK : -1;
      measure(R, j, ++Q.done, Q.total);
    } else if (j->act == CLI_PLAN_KEEP && !j->plotting) {
      measure(R, j, ++Q.done, Q.total);
    } else {
      queue[nq++] = R->mine[k];
    }
  }
  int code = CLI_EXIT_OK;
  if (nq > 0) {
    const cli_child_ops ops = {&Q, start_job, job_ended};
    if (!cli_run_children((size_t)total, queue, nq, R->jobs, &ops)) {
      print_prefix();
      printf("out of memory\n");
      code = CLI_EXIT_FAILURE;
    } else if (Q.done < Q.total && cli_stop_count() > 0) {
      print_prefix();
      printf("stopped by %s with %d run(s) not finished\n",
             cli_signal_name(cli_stop_last()), Q.total - Q.done);
      code = cli_stop_count() > 1 ? 128 + cli_stop_last() : CLI_EXIT_STOPPED;
    }
  }
  fflush(stdout);
  free(Q.env);
  free(queue);
  return code;
}

/* Gives rank 0 every rank's outcome of its runs (their exit codes, and
 * their criteria, which rank 0 measures again from the files the owner
 * measured: the same library calls on the same bytes), and every rank the
 * worst of their codes (run_all's). An MPI collective; nothing happens in
 * one process. */
static int gather_runs(repro *R, int code) {
  if (drumca_world_size() == 1)
    return code;
  const int total = R->n * R->seeds;
  /* Run c's exit codes and whether it was measured, INT_MIN but on the
   * rank that ran it; the last, the code. */
  static int v[3 * MAX_SCENARIOS * REPRO_MAX_SEEDS + 1];
  for (int c = 0; c < total; c++) {
    const repro_run *u = &R->sc[c / R->seeds].run[c % R->seeds];
    v[3 * c] = u->here ? u->run_code : INT_MIN;
    v[3 * c + 1] = u->here ? u->plot_code : INT_MIN;
    v[3 * c + 2] = u->here ? (int)u->measured : INT_MIN;
  }
  v[3 * total] = code;
  cli_mpi_max_ints(v, 3 * total + 1);
  for (int c = 0; drumca_world_rank() == 0 && c < total; c++) {
    repro_scenario *s = &R->sc[c / R->seeds];
    repro_run *u = &s->run[c % R->seeds];
    if (u->here)
      continue;
    u->run_code = v[3 * c];
    u->plot_code = v[3 * c + 1];
    u->measured = v[3 * c + 2] == 1 &&
                  load_criteria(R, s, c % R->seeds + 1, &u->crit, false);
  }
  return v[3 * total];
}

/* --------------------------------------------------------------- report -- */

/* The report goes to two files at once: Markdown and HTML. */
typedef struct report {
  FILE *md, *html;
  const char *out;
} report;

static void html_text(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '<')
      fputs("&lt;", f);
    else if (*s == '>')
      fputs("&gt;", f);
    else if (*s == '&')
      fputs("&amp;", f);
    else
      fputc(*s, f);
  }
}

static void rep_heading(report *r, int level, const char *text) {
  fprintf(r->md, "\n%.*s %s\n\n", level, "######", text);
  fprintf(r->html, "<h%d>", level);
  html_text(r->html, text);
  fprintf(r->html, "</h%d>\n", level);
}

static void rep_para(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void rep_para(report *r, const char *fmt, ...) {
  char buf[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fprintf(r->md, "%s\n\n", buf);
  fputs("<p>", r->html);
  html_text(r->html, buf);
  fputs("</p>\n", r->html);
}

static void rep_quote(report *r, const char *text) {
  fprintf(r->md, "> %s\n\n", text);
  fputs("<blockquote>", r->html);
  html_text(r->html, text);
  fputs("</blockquote>\n", r->html);
}

/* Images in one row; a missing file is named, not linked. */
static void rep_images(report *r, const char *const *paths, int n) {
  fputs("<div class=\"figs\">\n", r->html);
  for (int i = 0; i < n; i++) {
    char full[REPRO_PATH];
    snprintf(full, sizeof full, "%s/%s", r->out, paths[i]);
    if (access(full, R_OK) == 0) {
      fprintf(r->md, "![%s](%s)\n", paths[i], paths[i]);
      fprintf(r->html, "<a href=\"%s\"><img src=\"%s\" alt=\"%s\"></a>\n",
              paths[i], paths[i], paths[i]);
    } else {
      fprintf(r->md, "(figure missing: %s)\n", paths[i]);
      fprintf(r->html, "<p>(figure missing: %s)</p>\n", paths[i]);
    }
  }
  fputs("\n", r->md);
  fputs("</div>\n", r->html);
}

static void rep_table_start(report *r, const char *const *head, int n) {
  fputs("<table>\n<tr>", r->html);
  fputs("|", r->md);
  for (int i = 0; i < n; i++) {
    fprintf(r->md, " %s |", head[i]);
    fputs("<th>", r->html);
    html_text(r->html, head[i]);
    fputs("</th>", r->html);
  }
  fputs("\n|", r->md);
  for (int i = 0; i < n; i++)
    fputs("---|", r->md);
  fputs("\n", r->md);
  fputs("</tr>\n", r->html);
}

/* One row of n cells, given as a '|'-separated format. */
static void rep_row(report *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void rep_row(report *r, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fprintf(r->md, "| %s |\n", buf);
  fputs("<tr><td>", r->html);
  for (const char *p = buf; *p; p++) {
    if (*p == '|') {
      fputs("</td><td>", r->html);
      continue;
    }
    char c[2] = {*p, '\0'};
    html_text(r->html, c);
  }
  fputs("</td></tr>\n", r->html);
}

static void rep_table_end(report *r) {
  fputs("\n", r->md);
  fputs("</table>\n", r->html);
}

static const char *yn(bool b) { return b ? "yes" : "no"; }

/* ------------------------------------------------------ seed ensembles -- */

/* Seed i + 1's criteria of a scenario, or NULL when that run failed or was
 * not measured. */
static const drumca_criteria *crit_at(const repro_scenario *s, int i) {
  return s != NULL && s->run[i].measured ? &s->run[i].crit : NULL;
}

/* The first measured seed's criteria (for what every seed shares: the
 * sample times, the run's size), or NULL. */
static const drumca_criteria *any_crit(const repro *R,
                                       const repro_scenario *s) {
  for (int i = 0; s != NULL && i < R->seeds; i++)
    if (crit_at(s, i) != NULL)
      return crit_at(s, i);
  return NULL;
}

/* V[i] = EXPR over seed i's criteria `cr`, NaN where that seed was not
 * measured: one line per quantity instead of a getter function each. */
#define GATHER(R, S, V, EXPR)                                                  \
  for (int i_ = 0; i_ < (R)->seeds; i_++) {                                    \
    const drumca_criteria *cr = crit_at((S), i_);                              \
    (V)[i_] = cr != NULL ? (double)(EXPR) : NAN;                               \
  }

/* A table cell, returned by value so that several fit one printf. */
typedef struct cell {
  char s[80];
} cell;

/* "mean ± s.e." of the finite v[0..n-1] with `prec` decimals; "mean (1
 * seed)" for one value, "n/a" for none. */
static cell ms(const double *v, int n, int prec) {
  const drumca_seed_stat st = drumca_seed_stat_of(v, (size_t)n);
  cell c;
  if (st.n == 0)
    snprintf(c.s, sizeof c.s, "n/a");
  else if (st.n == 1)
    snprintf(c.s, sizeof c.s, "%.*f (1 seed)", prec, st.mean);
  else
    snprintf(c.s, sizeof c.s, "%.*f ± %.*f", prec, st.mean, prec, st.se);
  return c;
}

/* "k of N" seeds. */
static cell of(size_t k, int n) {
  cell c;
  snprintf(c.s, sizeof c.s, "%zu of %d", k, n);
  return c;
}

/* The count of seeds whose gathered flag (1 or 0; NaN where not measured)
 * holds. */
static size_t count_true(const double *v, int n) {
  return drumca_count_at_least(v, (size_t)n, 0.5);
}

/* The verdict line: the verdict, the seeds that support it, how the seeds
 * voted, and why. v is the claim's verdict (the vote's own but for C7,
 * judged on the seed means). */
static void rep_verdict(report *r, int claim, drumca_verdict v,
                        const drumca_ensemble_verdict *e, const char *why) {
  char head[160], votes[256];
  snprintf(head, sizeof head, "Verdict (claim %d): %s: %zu of %zu seeds.",
           claim, drumca_verdict_name(v), drumca_ensemble_support(e, v),
           e->seeds);
  int u = snprintf(votes, sizeof votes,
                   "Per seed: %zu reproduced, %zu partly, %zu not reproduced",
                   e->reproduced, e->partly, e->not_reproduced);
  if (e->not_measured > 0 && u > 0 && (size_t)u < sizeof votes)
    u += snprintf(votes + u, sizeof votes - (size_t)u, ", %zu not measured",
                  e->not_measured);
  if (e->not_measurable > 0 && u > 0 && (size_t)u < sizeof votes)
    snprintf(votes + u, sizeof votes - (size_t)u, ", %zu not measurable",
             e->not_measurable);
  fprintf(r->md, "**%s** %s. %s\n\n", head, votes, why);
  fprintf(r->html, "<p class=\"verdict %s\"><b>",
          v == DRUMCA_VERDICT_REPRODUCED ? "ok"
          : v == DRUMCA_VERDICT_PARTLY   ? "partly"
                                         : "no");
  html_text(r->html, head);
  fputs("</b> ", r->html);
  html_text(r->html, votes);
  fputs(". ", r->html);
  html_text(r->html, why);
  fputs("</p>\n", r->html);
}

/* --------------------------------------------------- the claims' votes -- */

/* The regime points of one seed's sweeps (fab and fbb), from the runs that
 * were measured. */
typedef struct sweep_pts {
  drumca_regime_point fab[MAX_SCENARIOS], fbb[MAX_SCENARIOS];
  drumca_regime_point fab_se[MAX_SCENARIOS], fbb_se[MAX_SCENARIOS];
  size_t nfab, nfbb;
} sweep_pts;

static void seed_points(const repro *R, int i, sweep_pts *p) {
  memset(p, 0, sizeof *p);
  for (int k = 0; k < R->n; k++) {
    const drumca_criteria *c = crit_at(&R->sc[k], i);
    if (c == NULL)
      continue;
    if (R->sc[k].in_fab_sweep)
      p->fab[p->nfab++] = drumca_criteria_regime_point(c);
    if (R->sc[k].in_fbb_sweep)
      p->fbb[p->nfbb++] = drumca_criteria_regime_point(c);
  }
}

/* The seed means of each sweep point and their standard errors (a point no
 * seed measured is left out). */
static void mean_points(const repro *R, sweep_pts *p) {
  memset(p, 0, sizeof *p);
  for (int k = 0; k < R->n; k++) {
    const repro_scenario *s = &R->sc[k];
    if ((!s->in_fab_sweep && !s->in_fbb_sweep) || any_crit(R, s) == NULL)
      continue;
    double rad[REPRO_MAX_SEEDS], ax[REPRO_MAX_SEEDS], cl[REPRO_MAX_SEEDS],
        wl[REPRO_MAX_SEEDS];
    GATHER(R, s, rad, cr->radial_end);
    GATHER(R, s, ax, cr->axial_end);
    GATHER(R, s, cl, cr->clean_end);
    GATHER(R, s, wl, cr->coarsening.wl_late);
    const size_t n = (size_t)R->seeds;
    const drumca_seed_stat a = drumca_seed_stat_of(rad, n),
                           b = drumca_seed_stat_of(ax, n),
                           c = drumca_seed_stat_of(cl, n),
                           d = drumca_seed_stat_of(wl, n);
    const drumca_regime_point m = {s->fab, s->fbb, a.mean,
                                   b.mean, c.mean, d.mean};
    const drumca_regime_point e = {s->fab, s->fbb, a.se, b.se, c.se, d.se};
    if (s->in_fab_sweep) {
      p->fab_se[p->nfab] = e;
      p->fab[p->nfab++] = m;
    }
    if (s->in_fbb_sweep) {
      p->fbb_se[p->nfbb] = e;
      p->fbb[p->nfbb++] = m;
    }
  }
}

static drumca_regimes mean_regimes(const repro *R) {
  sweep_pts p;
  mean_points(R, &p);
  return drumca_crit_regimes_se(p.fab, p.nfab, p.fbb, p.fbb_se, p.nfbb);
}

/* Claim `claim`'s verdict on each seed (the seed's runs alone, by the
 * single-run rules of docs/criteria.md). */
static void seed_verdicts(repro *R, int claim, drumca_verdict *v) {
  const repro_scenario *f1 = find(R, SC_FIG1), *fd = find(R, SC_FIG1D),
                       *fs = find(R, SC_SLOW), *f4 = find(R, SC_FIG4),
                       *f5 = find(R, SC_FIG5);
  for (int i = 0; i < R->seeds; i++) {
    const drumca_criteria *c1 = crit_at(f1, i), *cd = crit_at(fd, i),
                          *cs = crit_at(fs, i), *c4 = crit_at(f4, i),
                          *c5 = crit_at(f5, i);
    v[i] = DRUMCA_VERDICT_NOT_MEASURED;
    switch (claim) {
    case 1:
      v[i] = c1 ? c1->c1 : v[i];
      break;
    case 2:
      v[i] = c1 ? c1->c2 : v[i];
      break;
    case 3:
      if (c1 && cd)
        v[i] = drumca_crit_front_verdict(
            c1->front_band_fraction, cd->front_band_fraction, cd->axial_end);
      break;
    case 4:
      if (c1 && cs && c1->c4_measured && cs->c4_measured)
        v[i] = drumca_crit_shape_verdict(&c1->shape, &cs->shape);
      break;
    case 5:
      v[i] = c4 ? c4->c5 : v[i];
      break;
    case 6:
      v[i] = c5 ? c5->c6 : v[i];
      break;
    default: {
      sweep_pts p;
      seed_points(R, i, &p);
      if (p.nfab + p.nfbb > 0)
        v[i] = drumca_crit_regimes(p.fab, p.nfab, p.fbb, p.nfbb).overall;
    }
    }
  }
}

/* The seeds' vote on a claim, and the claim's verdict (C7: on the seed
 * means). */
static drumca_ensemble_verdict vote(repro *R, int claim, drumca_verdict *v) {
  drumca_verdict per[REPRO_MAX_SEEDS];
  seed_verdicts(R, claim, per);
  const drumca_ensemble_verdict e =
      drumca_ensemble_verdict_of(per, (size_t)R->seeds);
  *v = claim == 7 ? mean_regimes(R).overall : e.verdict;
  return e;
}

/* ------------------------------------------------------------ run.json -- */

/* run.json of a scenario's seed, parsed (NULL when absent or not JSON; the
 * caller deletes it). */
static cJSON *read_runjson(const repro *R, const repro_scenario *s, int seed) {
  char dir[REPRO_PATH], path[REPRO_PATH + 16];
  run_dir(R, s, seed, dir, sizeof dir);
  snprintf(path, sizeof path, "%s/run.json", dir);
  cJSON *root = NULL;
  drumca_error ignored;
  return drumca_read_json_file(path, &root, &ignored) == DRUMCA_OK ? root
                                                                   : NULL;
}

/* The run's own wall time from its run.json (NaN when unknown). */
static double run_seconds(const repro *R, const repro_scenario *s, int seed) {
  cJSON *root = read_runjson(R, s, seed);
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(root, "wall_seconds");
  const double t = cJSON_IsNumber(v) ? v->valuedouble : NAN;
  cJSON_Delete(root);
  return t;
}

/* The reading the runs used, from run.json of the first scenario's seed 1
 * (every seed differs only in its seed). */
static void rep_reading(report *r, const repro *R) {
  cJSON *root = read_runjson(R, &R->sc[0], 1);
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  if (!cJSON_IsObject(p)) {
    rep_para(r, "The reading used could not be read from %s/s1/run.json.",
             R->sc[0].name);
    cJSON_Delete(root);
    return;
  }
  char buf[1024] = "";
  size_t used = 0;
  static const char *const keys[] = {
      "h0",         "fill",          "end-wall",  "x-wall", "floor",
      "slide-unit", "friction-side", "self-term", "engine"};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(p, keys[i]);
    char val[64];
    if (cJSON_IsNumber(v))
      snprintf(val, sizeof val, "%g", v->valuedouble);
    else if (cJSON_IsString(v))
      snprintf(val, sizeof val, "%s", v->valuestring);
    else
      continue;
    used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s = %s",
                             used ? ", " : "", keys[i], val);
    if (used >= sizeof buf)
      break;
  }
  rep_para(r,
           "Every run uses drumca's defaults for what its scenario does not "
           "set; for these runs (from %s/s1/run.json): %s; seed = 1..%d.",
           R->sc[0].name, buf, R->seeds);
  cJSON_Delete(root);
}

/* -------------------------------------------------------------- claims -- */

static void claim1(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG1);
  const drumca_criteria *c = any_crit(R, s);
  const int N = R->seeds;
  rep_heading(r, 2,
              "Claim 1: radial segregation within about 100 steps "
              "(Fig. 1a)");
  rep_quote(r, "Starting with a homogeneous mixture, we first observe a "
               "sandwichlike structure as shown in Fig. 1(a). [...] This "
               "radial segregation is achieved in 100 time steps in the "
               "simulation.");
  const char *img[] = {"fig1/s1/figures/fig1_core_100.png"};
  rep_images(r, img, 1);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 1, &v);
  if (c == NULL) {
    rep_verdict(r, 1, v, &e, "No fig1 run was measured.");
    return;
  }
  const char *head[] = {"quantity", "mean ± s.e. over seeds",
                        "seeds meeting it", "criterion"};
  rep_table_start(r, head, 4);
  double a[REPRO_MAX_SEEDS], b[REPRO_MAX_SEEDS];
  GATHER(R, s, a, cr->c1_radial_index);
  rep_row(r, "radial_index at t = %ld|%s|%s|>= %.2f", c->c1_t, ms(a, N, 3).s,
          of(drumca_count_at_least(a, (size_t)N, DRUMCA_CRIT_RADIAL_MIN), N).s,
          DRUMCA_CRIT_RADIAL_MIN);
  char phi[512] = "";
  size_t u = 0;
  for (int x = 0; x < c->nx && u < sizeof phi; x++) {
    GATHER(R, s, a, cr->c1_snapshot >= 0 ? cr->slab_phi[x] : NAN);
    u += (size_t)snprintf(phi + u, sizeof phi - u, "%s%.2f", x ? " " : "",
                          drumca_seed_stat_of(a, (size_t)N).mean);
  }
  rep_row(r, "B fraction phi(x) per x slab, t = %ld (seed means)|%s||",
          c->c1_snapshot, phi);
  GATHER(R, s, a, cr->sandwich.phi_mid);
  rep_row(r, "B fraction of the B-richest middle slab|%s||", ms(a, N, 3).s);
  GATHER(R, s, a, cr->sandwich.phi_high);
  GATHER(R, s, b, cr->sandwich.phi_low);
  rep_row(r,
          "mean of occupied outer slabs, high side / low side|%s / %s||(n/a: "
          "no occupied slab)",
          ms(a, N, 3).s, ms(b, N, 3).s);
  GATHER(R, s, a, cr->sandwich.margin);
  rep_row(
      r,
      "sandwich margin (middle minus each side)|%s|%s|>= %.2f on both "
      "sides",
      ms(a, N, 3).s,
      of(drumca_count_at_least(a, (size_t)N, DRUMCA_CRIT_SANDWICH_MIN), N).s,
      DRUMCA_CRIT_SANDWICH_MIN);
  GATHER(R, s, a, cr->sandwich_last.margin);
  GATHER(R, s, b, cr->sandwich_last.holds);
  rep_row(r, "sandwich margin at the last snapshot t = %ld|%s|%s hold it|",
          c->last_snapshot, ms(a, N, 3).s, of(count_true(b, N), N).s);
  rep_table_end(r);
  rep_verdict(r, 1, v, &e,
              "A seed reproduces the claim when its radial index and its "
              "sandwich both meet their thresholds, partly when one does.");
}

static void claim2(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG1);
  const drumca_criteria *c = any_crit(R, s);
  const int N = R->seeds;
  rep_heading(r, 2,
              "Claim 2: axial bands by about 1000 steps, coarser by "
              "10^4 (Fig. 1b, c)");
  rep_quote(r, "(b) t = 1000, the A and B particles are axially segregated. "
               "(c) t = 10000, after long time evolution, the above narrow "
               "band merged and coarsened bands appeared.");
  char a[96], b[96];
  snprintf(a, sizeof a, "fig1/s1/figures/fig1_core_%ld.png", R->mode->t_early);
  snprintf(b, sizeof b, "fig1/s1/figures/fig1_core_%ld.png", R->mode->steps);
  const char *img[] = {a, b, "fig1/s1/figures/spacetime.png",
                       "fig1/s1/figures/bands.png"};
  rep_images(r, img, 4);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 2, &v);
  if (c == NULL) {
    rep_verdict(r, 2, v, &e, "No fig1 run was measured.");
    return;
  }
  const char *head[] = {"t",
                        "axial_index",
                        "undulations (>= 0.02)",
                        "clean fraction",
                        "complete (clean >= 0.5)",
                        "n_bands"};
  rep_table_start(r, head, 6);
  double x[REPRO_MAX_SEEDS], f[REPRO_MAX_SEEDS], y[REPRO_MAX_SEEDS],
      g[REPRO_MAX_SEEDS], nb[REPRO_MAX_SEEDS];
  for (int k = 0; k < 2; k++) {
    GATHER(R, s, x, (k ? &cr->late : &cr->early)->axial_index);
    GATHER(R, s, f, (k ? &cr->late : &cr->early)->undulations);
    GATHER(R, s, y, (k ? &cr->late : &cr->early)->clean_fraction);
    GATHER(R, s, g, (k ? &cr->late : &cr->early)->complete);
    GATHER(R, s, nb, (k ? &cr->late : &cr->early)->n_bands);
    rep_row(r, "%ld|%s|%s|%s|%s|%s", (k ? &c->late : &c->early)->t,
            ms(x, N, 4).s, of(count_true(f, N), N).s, ms(y, N, 3).s,
            of(count_true(g, N), N).s, ms(nb, N, 1).s);
  }
  rep_table_end(r);
  GATHER(R, s, x, cr->late.n_bands < cr->early.n_bands);
  rep_para(r, "Fewer bands at t = %ld than at t = %ld: %s seeds.", c->late.t,
           c->early.t, of(count_true(x, N), N).s);
  rep_verdict(r, 2, v, &e,
              "A seed reproduces the claim with undulations at the first "
              "time, complete banding at the second and fewer bands; partly "
              "with undulations at either time.");
}

static void claim3(report *r, repro *R) {
  const repro_scenario *s1 = find(R, SC_FIG1), *sd = find(R, SC_FIG1D);
  const drumca_criteria *c1 = any_crit(R, s1), *cd = any_crit(R, sd);
  const int N = R->seeds;
  rep_heading(r, 2,
              "Claim 3: with fbb = 0.7 the undulations do not reach "
              "the front wall (Fig. 1d)");
  rep_quote(r, "We have observed undulations of the radial core. If the "
               "f_BB is smaller, these undulations do not reach the front "
               "wall x = 0. [...] These undulations in the core develop "
               "into bands that reach the front x = 0 wall [Fig. 1(c)].");
  char a[96], b[96], d[96];
  snprintf(a, sizeof a, "fig1/s1/figures/fig1_front_%ld.png", R->mode->steps);
  snprintf(b, sizeof b, "fig1d/s1/figures/fig1_front_%ld.png", R->mode->steps);
  snprintf(d, sizeof d, "fig1d/s1/figures/fig1_core_%ld.png", R->mode->steps);
  const char *img[] = {a, b, d};
  rep_images(r, img, 3);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 3, &v);
  if (c1 == NULL || cd == NULL) {
    rep_verdict(r, 3, v, &e, "No fig1 or no fig1d run was measured.");
    return;
  }
  const char *head[] = {"quantity", "mean ± s.e. over seeds",
                        "seeds meeting it", "criterion"};
  rep_table_start(r, head, 4);
  double x[REPRO_MAX_SEEDS], y[REPRO_MAX_SEEDS];
  GATHER(R, s1, x, cr->front_band_fraction);
  rep_row(r,
          "fbb = 1.0 (fig1), t = %ld: band fraction, face x = 0|%s|%s|>= "
          "%.2f",
          c1->last_snapshot, ms(x, N, 3).s,
          of(drumca_count_at_least(x, (size_t)N, DRUMCA_CRIT_FRONT_REACH), N).s,
          DRUMCA_CRIT_FRONT_REACH);
  GATHER(R, sd, x, cr->front_band_fraction);
  rep_row(r,
          "fbb = 0.7 (fig1d), t = %ld: band fraction, face x = 0|%s|%s|< "
          "%.2f",
          cd->last_snapshot, ms(x, N, 3).s,
          of(drumca_count_below(x, (size_t)N, DRUMCA_CRIT_FRONT_NOREACH), N).s,
          DRUMCA_CRIT_FRONT_NOREACH);
  GATHER(R, sd, x, cr->axial_end);
  rep_row(
      r, "fbb = 0.7 (fig1d): axial_index at the end|%s|%s|>= %.2f",
      ms(x, N, 4).s,
      of(drumca_count_at_least(x, (size_t)N, DRUMCA_CRIT_UNDULATION_MIN), N).s,
      DRUMCA_CRIT_UNDULATION_MIN);
  GATHER(R, s1, x, cr->low_face_band_fraction);
  GATHER(R, sd, y, cr->low_face_band_fraction);
  rep_row(r, "band fraction, face x = nx-1: fig1 / fig1d|%s / %s||",
          ms(x, N, 3).s, ms(y, N, 3).s);
  rep_table_end(r);
  /* Which face is the paper's "front wall x = 0" is open (docs/model.md):
   * the same criterion on the other face, beside the verdict. */
  drumca_verdict low[REPRO_MAX_SEEDS];
  for (int i = 0; i < N; i++) {
    const drumca_criteria *a1 = crit_at(s1, i), *ad = crit_at(sd, i);
    low[i] = a1 && ad ? drumca_crit_front_verdict(a1->low_face_band_fraction,
                                                  ad->low_face_band_fraction,
                                                  ad->axial_end)
                      : DRUMCA_VERDICT_NOT_MEASURED;
  }
  const drumca_ensemble_verdict el = drumca_ensemble_verdict_of(low, (size_t)N);
  rep_para(r,
           "On the face x = nx-1 (the paper's x = 0 if its downhill is -x) "
           "the same criterion gives: %s: %zu of %d seeds.",
           drumca_verdict_name(el.verdict), el.support, N);
  rep_verdict(r, 3, v, &e,
              "A seed reproduces the claim when all three conditions hold, "
              "partly when two do. A face that is still a mixture exceeds a B "
              "fraction of 0.5 in roughly 40% of the slices by chance, so the "
              "front counts mean what the claim says only once the core has "
              "formed (claim 1).");
}

static void claim4(report *r, repro *R) {
  const repro_scenario *s1 = find(R, SC_FIG1), *ss = find(R, SC_SLOW);
  const drumca_criteria *c1 = any_crit(R, s1), *cs = any_crit(R, ss);
  const int N = R->seeds;
  rep_heading(r, 2,
              "Claim 4: the S-shaped profile, upper plateau wider; "
              "slower rotation straightens it (Fig. 3)");
  rep_quote(r, "The S-shaped profile is clearly shown, but the plateau of "
               "the higher part (y ~ 1) is wider than that of the lower part "
               "(y ~ 10). [...] For smaller rotational speeds, the profile "
               "of the slope is a straight line.");
  const char *img[] = {"fig1/s1/figures/fig3_profile.png",
                       "fig3_slow/s1/figures/fig3_profile.png"};
  rep_images(r, img, 2);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 4, &v);
  if (c1 == NULL || cs == NULL) {
    rep_verdict(r, 4, v, &e, "No fig1 or no fig3_slow profile was measured.");
    return;
  }
  const char *head[] = {"run",
                        "bend (steepest / ends)",
                        "S-shape",
                        "slope centroid - middle (cells)",
                        "upper plateau wider",
                        "straightness"};
  rep_table_start(r, head, 6);
  const repro_scenario *sc[2] = {s1, ss};
  const long rr[2] = {c1->r, cs->r};
  double b[REPRO_MAX_SEEDS], f[REPRO_MAX_SEEDS], o[REPRO_MAX_SEEDS],
      w[REPRO_MAX_SEEDS], st[REPRO_MAX_SEEDS];
  for (int k = 0; k < 2; k++) {
    GATHER(R, sc[k], b, cr->c4_measured ? cr->shape.bend : NAN);
    GATHER(R, sc[k], f, cr->c4_measured && cr->shape.s_shape);
    GATHER(R, sc[k], o, cr->c4_measured ? cr->shape.slope_offset : NAN);
    GATHER(R, sc[k], w, cr->c4_measured && cr->shape.upper_wider);
    GATHER(R, sc[k], st, cr->c4_measured ? cr->shape.straightness : NAN);
    rep_row(r, "r = %ld|%s|%s|%s|%s|%s", rr[k], ms(b, N, 2).s,
            of(count_true(f, N), N).s, ms(o, N, 3).s, of(count_true(w, N), N).s,
            ms(st, N, 3).s);
  }
  rep_table_end(r);
  /* The straightening compares the two runs of one seed. */
  for (int i = 0; i < N; i++) {
    const drumca_criteria *a = crit_at(s1, i), *z = crit_at(ss, i);
    b[i] = a && z && a->c4_measured && z->c4_measured
               ? z->shape.bend / a->shape.bend - 1
               : NAN;
  }
  char why[640];
  snprintf(
      why, sizeof why,
      "A seed reproduces the claim when its r = 30 profile is S-shaped "
      "(its steepest step inside, at least %.0fx the mean of the end "
      "steps), its upper plateau wider (the steps' centroid at least "
      "%.2f cells past the middle) and its slower run's bend at least "
      "%.0f%% smaller; partly when one or two hold. The slower run's "
      "bend relative to r = 30's, seed by seed: %s; at least %.0f%% "
      "smaller in %s seeds.",
      DRUMCA_CRIT_BEND_MIN, DRUMCA_CRIT_OFFSET_MIN,
      100 * DRUMCA_CRIT_STRAIGHTEN_MIN, ms(b, N, 3).s,
      100 * DRUMCA_CRIT_STRAIGHTEN_MIN,
      of(drumca_count_below(b, (size_t)N, -DRUMCA_CRIT_STRAIGHTEN_MIN), N).s);
  rep_verdict(r, 4, v, &e, why);
}

static void claim5(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG4);
  const drumca_criteria *c = any_crit(R, s);
  const int N = R->seeds;
  rep_heading(r, 2,
              "Claim 5: asymmetric gradient; the B flux follows it, "
              "the A flux does not (Fig. 4)");
  rep_quote(r, "Figure 4(a) clearly shows that the y component of the "
               "gradient of the higher part (y < N_y/2) is not symmetric with "
               "that of the lower part (y > N_y/2). [...] The flux of the B "
               "particle is almost proportional to the gradient of the "
               "surface profile; however, the flux of the A particle does "
               "not follow the gradient [Fig. 4(b)].");
  rep_para(r, "The paper's y is drumca's x (across the drum); its higher "
              "part y < N_y/2 is drumca's high side x < nx/2.");
  const char *img[] = {
      "fig4/s1/figures/fig4_grad.png", "fig4/s1/figures/fig4_flux_a.png",
      "fig4/s1/figures/fig4_flux_b.png", "fig4/s1/figures/fig3_profile.png"};
  rep_images(r, img, 4);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 5, &v);
  if (c == NULL) {
    rep_verdict(r, 5, v, &e, "No fig4 run was measured.");
    return;
  }
  const char *head[] = {"quantity", "mean ± s.e. over seeds",
                        "seeds meeting it", "criterion"};
  rep_table_start(r, head, 4);
  double x[REPRO_MAX_SEEDS], y[REPRO_MAX_SEEDS];
  GATHER(R, s, x, cr->c5_measured ? cr->fig4.grad_high : NAN);
  GATHER(R, s, y, cr->c5_measured ? cr->fig4.grad_low : NAN);
  rep_row(r, "mean -dh/dx, high side / low side|%s / %s||", ms(x, N, 3).s,
          ms(y, N, 3).s);
  GATHER(R, s, x, cr->c5_measured ? cr->fig4.asymmetry : NAN);
  GATHER(R, s, y, cr->c5_measured && cr->fig4.asymmetric);
  rep_row(r, "asymmetry (high / low)|%s|%s|differs from 1 by >= %.0f%%",
          ms(x, N, 3).s, of(count_true(y, N), N).s,
          100 * DRUMCA_CRIT_ASYMMETRY_MIN);
  GATHER(R, s, x, cr->c5_measured ? cr->fig4.corr_b : NAN);
  rep_row(r, "corr(flux_B axial, -dh/dy)|%s|%s|>= %.1f", ms(x, N, 3).s,
          of(drumca_count_at_least(x, (size_t)N, DRUMCA_CRIT_CORR_B_MIN), N).s,
          DRUMCA_CRIT_CORR_B_MIN);
  GATHER(R, s, x, cr->c5_measured ? cr->fig4.corr_a : NAN);
  rep_row(r, "corr(flux_A axial, -dh/dy)|%s||", ms(x, N, 3).s);
  GATHER(R, s, x, cr->c5_measured ? cr->fig4.corr_b - cr->fig4.corr_a : NAN);
  rep_row(
      r, "corr_B - corr_A|%s|%s|>= %.1f", ms(x, N, 3).s,
      of(drumca_count_at_least(x, (size_t)N, DRUMCA_CRIT_CORR_GAP_MIN), N).s,
      DRUMCA_CRIT_CORR_GAP_MIN);
  GATHER(R, s, y, cr->c5_measured && cr->fig4.b_follows);
  GATHER(R, s, x, cr->c5_measured ? (double)cr->fig4.n_columns : NAN);
  rep_row(r, "B follows, A does not (both rows above)|occupied columns %s|%s|",
          ms(x, N, 0).s, of(count_true(y, N), N).s);
  rep_table_end(r);
  rep_verdict(r, 5, v, &e,
              "A seed reproduces the claim when both the asymmetry and the "
              "flux alignment hold, partly when one does.");
}

/* The fit of the seed-mean wavelength: L averaged over the seeds at each
 * fitted time, from the seeds whose fitted times are seed `ref`'s (all of
 * them when every run was sampled alike, as here). *used is their count. */
static drumca_growth_fit mean_growth(const repro *R, const repro_scenario *s,
                                     const drumca_criteria *ref, int *used) {
  double sum[DRUMCA_FIT_MAX_POINTS] = {0};
  *used = 0;
  for (int i = 0; i < R->seeds; i++) {
    const drumca_criteria *c = crit_at(s, i);
    if (c == NULL || c->growth_n != ref->growth_n ||
        memcmp(c->growth_t, ref->growth_t, ref->growth_n * sizeof(double)) != 0)
      continue;
    for (size_t k = 0; k < c->growth_n; k++)
      sum[k] += c->growth_L[k];
    (*used)++;
  }
  for (size_t k = 0; k<ref->growth_n && * used> 0; k++)
    sum[k] /= *used;
  return drumca_fit_growth(ref->growth_t, sum, *used > 0 ? ref->growth_n : 0);
}

static void fit_row(report *r, const char *label, const drumca_growth_fit *g) {
  if (g->n == 0) {
    rep_row(r, "%s|%zu|no fit|||||||", label, g->n);
    return;
  }
  rep_row(r,
          "%s|%zu|%.0f..%.0f|%.2f + %.3f ln t|%.4f|%.1f|%.3f t^%.4f|%.4f|"
          "%.1f|%s",
          label, g->n, g->t_lo, g->t_hi, g->log_a, g->log_b, g->log_r2,
          g->log_aic, g->pow_c, g->pow_alpha, g->pow_r2, g->pow_aic,
          drumca_fit_better(g));
}

/* C6's wavelength fits: per seed, their seed means, and the fit of the
 * seed-mean L(t). Not part of the verdict: they say how the coarsening
 * proceeds, which the claim does not. */
static void growth_fits(report *r, repro *R, const repro_scenario *s,
                        const drumca_criteria *c) {
  const int N = R->seeds;
  rep_para(r,
           "The band wavelength L = 2 pi / <k> (<k> the power-weighted mean "
           "wavenumber of rho(y), which changes smoothly where k* jumps) "
           "against t from t = %ld to the end, thinned to %d samples a "
           "decade, fitted to a logarithm L = a + b ln t and to a power law "
           "L = c t^alpha (docs/criteria.md, C6; scripts/coarsening_fit.py "
           "computes the same). AIC = n ln(RSS/n) + 4 for each, in the "
           "residuals of L itself; \"better\" is the lower AIC where the two "
           "differ by %.0f or more.",
           c->coarsening.t1, DRUMCA_FIT_PER_DECADE, DRUMCA_FIT_AIC_SAME);
  const char *head[] = {"seed", "samples",   "t",   "log fit", "R^2",
                        "AIC",  "power fit", "R^2", "AIC",     "better"};
  rep_table_start(r, head, 10);
  size_t n_log = 0, n_pow = 0, n_fit = 0;
  for (int i = 0; i < N; i++) {
    const drumca_criteria *ci = crit_at(s, i);
    if (ci == NULL) {
      rep_row(r, "%d|not measured|||||||||", i + 1);
      continue;
    }
    char label[16];
    snprintf(label, sizeof label, "%d", i + 1);
    fit_row(r, label, &ci->growth);
    const char *b = drumca_fit_better(&ci->growth);
    n_fit += ci->growth.n > 0;
    n_log += strcmp(b, "log") == 0;
    n_pow += strcmp(b, "power") == 0;
  }
  double a[REPRO_MAX_SEEDS], b[REPRO_MAX_SEEDS], q[REPRO_MAX_SEEDS],
      z[REPRO_MAX_SEEDS];
  GATHER(R, s, a, cr->growth.n > 0 ? cr->growth.log_b : NAN);
  GATHER(R, s, b, cr->growth.n > 0 ? cr->growth.log_r2 : NAN);
  GATHER(R, s, q, cr->growth.n > 0 ? cr->growth.pow_alpha : NAN);
  GATHER(R, s, z, cr->growth.n > 0 ? cr->growth.pow_r2 : NAN);
  rep_row(r,
          "mean ± s.e.|||b = %s|%s||alpha = %s|%s||log in %zu, power in "
          "%zu of %d",
          ms(a, N, 3).s, ms(b, N, 4).s, ms(q, N, 4).s, ms(z, N, 4).s, n_log,
          n_pow, N);
  int used = 0;
  const drumca_growth_fit m = mean_growth(R, s, c, &used);
  char label[48];
  snprintf(label, sizeof label, "seed-mean L(t) (%d seeds)", used);
  fit_row(r, label, &m);
  rep_table_end(r);
  if (m.n == 0)
    rep_para(r,
             "No fit: fewer than %d samples from t = %ld on (the run is too "
             "short for the fit).",
             DRUMCA_FIT_MIN_POINTS, c->coarsening.t1);
  else
    rep_para(r,
             "On the seed-mean wavelength the %s (AIC(log) - AIC(power) = "
             "%.1f); seed by seed the logarithm fits better in %zu and the "
             "power law in %zu of the %zu fitted seeds.",
             strcmp(drumca_fit_better(&m), "neither") == 0
                 ? "two fits are not told apart"
             : strcmp(drumca_fit_better(&m), "log") == 0
                 ? "logarithm fits better"
                 : "power law fits better",
             m.daic, n_log, n_pow, n_fit);
}

static void claim6(report *r, repro *R) {
  const repro_scenario *s = find(R, SC_FIG5);
  const drumca_criteria *c = any_crit(R, s);
  const int N = R->seeds;
  rep_heading(r, 2, "Claim 6: coarsening, k*(t) decreases (Fig. 5)");
  rep_quote(r, "After calculating the power spectrum of rho(x), we can "
               "determine the characteristic wave number which takes a "
               "maxima of the power spectrum. The characteristic wave number "
               "decreased with time, indicating the coarsening process of "
               "the band pattern.");
  const char *img[] = {
      "fig5/s1/figures/fig5_rho.png", "fig5/s1/figures/fig5_spectrum.png",
      "fig5/s1/figures/fig5_kstar.png", "fig5/s1/figures/spacetime.png"};
  rep_images(r, img, 4);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 6, &v);
  if (c == NULL) {
    rep_verdict(r, 6, v, &e, "No fig5 run was measured.");
    return;
  }
  const drumca_coarsening *k = &c->coarsening;
  const char *head[] = {"samples", "mean k*", "wavelength 2 pi / k* (cells)"};
  rep_table_start(r, head, 3);
  double x[REPRO_MAX_SEEDS], y[REPRO_MAX_SEEDS];
  GATHER(R, s, x, cr->coarsening.k_early);
  GATHER(R, s, y, cr->coarsening.wl_early);
  rep_row(r, "t = %ld..%ld (nearest t1 = %ld)|%s|%s", k->t_early_lo,
          k->t_early_hi, k->t1, ms(x, N, 4).s, ms(y, N, 1).s);
  GATHER(R, s, x, cr->coarsening.k_late);
  GATHER(R, s, y, cr->coarsening.wl_late);
  rep_row(r, "t = %ld..%ld (the last)|%s|%s", k->t_late_lo, k->t_late_hi,
          ms(x, N, 4).s, ms(y, N, 1).s);
  rep_table_end(r);
  GATHER(R, s, x, cr->coarsening.fall);
  GATHER(R, s, y, cr->axial_end);
  size_t any_fall = 0;
  for (int i = 0; i < N; i++)
    any_fall += x[i] > 0; /* NaN compares false */
  char why[1024];
  snprintf(
      why, sizeof why,
      "k* fell by %s (as a fraction; seed means and s.e.); at least "
      "%.2f in %s seeds, any fall in %s. A seed reproduces the claim "
      "when k* falls by at least %.0f%%, partly on any fall; it is not "
      "measurable when the run is too short for the two windows to be "
      "apart (%s here). For context: the axial index at the end is %s "
      "(C2's undulation threshold %.2f, met in %s seeds): below it the "
      "pattern whose k* is measured is a modulation, not bands.",
      ms(x, N, 3).s, DRUMCA_CRIT_COARSEN_MIN,
      of(drumca_count_at_least(x, (size_t)N, DRUMCA_CRIT_COARSEN_MIN), N).s,
      of(any_fall, N).s, 100 * DRUMCA_CRIT_COARSEN_MIN,
      k->measurable ? "they are" : "they are not", ms(y, N, 4).s,
      DRUMCA_CRIT_UNDULATION_MIN,
      of(drumca_count_at_least(y, (size_t)N, DRUMCA_CRIT_UNDULATION_MIN), N).s);
  growth_fits(r, R, s, c);
  rep_verdict(r, 6, v, &e, why);
}

static void claim7(report *r, repro *R) {
  const int N = R->seeds;
  rep_heading(r, 2, "Claim 7: regimes in fab and fbb");
  rep_quote(r, "Furthermore, the axial segregation slows down and the "
               "wavelength of the undulation increases with decreasing f_BB "
               "while 0.5 < f_BB < 0.7. When f_AB increases to f_BB = 1.0, "
               "the axial segregation is also weakened and, if f_AB > f_BB, "
               "no radial and axial segregations are observed. While 0.2 < "
               "f_AB < 0.8, f_AA = 0.4, and f_BB = 1.0, complete axial "
               "segregation is observed.");
  const char *head[] = {"run",         "fab",
                        "fbb",         "radial_index",
                        "axial_index", "clean fraction",
                        "n_bands",     "wavelength (cells)"};
  rep_para(r,
           "All at the end of the run (t = %ld), mean ± s.e. over the seeds; "
           "the wavelength is 2 pi over the mean k* of the last 5 samples.",
           R->mode->steps);
  rep_table_start(r, head, 8);
  size_t n_none_seeds = 0, n_none_ok = 0, n_cpl_seeds = 0, n_cpl_ok = 0;
  for (int k = 0; k < R->n; k++) {
    const repro_scenario *s = &R->sc[k];
    if (!s->in_fab_sweep && !s->in_fbb_sweep)
      continue;
    double a[REPRO_MAX_SEEDS], b[REPRO_MAX_SEEDS], c[REPRO_MAX_SEEDS],
        d[REPRO_MAX_SEEDS], w[REPRO_MAX_SEEDS];
    GATHER(R, s, a, cr->radial_end);
    GATHER(R, s, b, cr->axial_end);
    GATHER(R, s, c, cr->clean_end);
    GATHER(R, s, d, cr->n_bands_end);
    GATHER(R, s, w, cr->coarsening.wl_late);
    rep_row(r, "%s|%g|%g|%s|%s|%s|%s|%s", s->name, s->fab, s->fbb,
            ms(a, N, 3).s, ms(b, N, 4).s, ms(c, N, 3).s, ms(d, N, 1).s,
            ms(w, N, 1).s);
    /* The seeds of each point that meet its part's criterion. */
    if (s->in_fab_sweep && s->fab > s->fbb)
      for (int i = 0; i < N; i++) {
        n_none_seeds += crit_at(s, i) != NULL;
        n_none_ok += a[i] < DRUMCA_CRIT_NONE_RADIAL_MAX &&
                     b[i] < DRUMCA_CRIT_NONE_AXIAL_MAX;
      }
    if (s->in_fab_sweep && s->fab > 0.2 && s->fab < 0.8) {
      n_cpl_seeds += drumca_seed_stat_of(c, (size_t)N).n;
      n_cpl_ok += drumca_count_at_least(c, (size_t)N, DRUMCA_CRIT_COMPLETE_MIN);
    }
  }
  rep_table_end(r);
  const drumca_regimes g = mean_regimes(R);
  const char *h2[] = {"part", "on the seed means", "runs of all seeds",
                      "criterion", "verdict"};
  rep_table_start(r, h2, 5);
  rep_row(r,
          "no segregation when fab > fbb|%d of %d points|%zu of %zu "
          "runs|radial < %.2f and axial < %.2f|%s",
          g.n_none_ok, g.n_none, n_none_ok, n_none_seeds,
          DRUMCA_CRIT_NONE_RADIAL_MAX, DRUMCA_CRIT_NONE_AXIAL_MAX,
          drumca_verdict_name(g.none));
  rep_row(r,
          "complete banding for 0.2 < fab < 0.8|%d of %d points|%zu of %zu "
          "runs|clean fraction >= %.1f|%s",
          g.n_complete_ok, g.n_complete, n_cpl_ok, n_cpl_seeds,
          DRUMCA_CRIT_COMPLETE_MIN, drumca_verdict_name(g.complete));
  /* Below the undulation threshold the orderings are not read (criteria.h):
   * say so rather than print "monotone no". */
  char slower[160], longer[160];
  if (g.fbb_banded) {
    snprintf(slower, sizeof slower,
             "every point with undulations; monotone %s, beyond the s.e. %s, "
             "ends %s",
             yn(g.slower_monotone), yn(g.slower_resolved), yn(g.slower_ends));
    snprintf(longer, sizeof longer, "monotone %s, beyond the s.e. %s, ends %s",
             yn(g.longer_monotone), yn(g.longer_resolved), yn(g.longer_ends));
  } else {
    snprintf(slower, sizeof slower,
             "not read: a point's mean axial index is below %.2f",
             DRUMCA_CRIT_UNDULATION_MIN);
    snprintf(longer, sizeof longer, "not read (as above)");
  }
  rep_row(r,
          "slower as fbb falls in 0.5..0.7 (%d points)|%s||axial_index >= "
          "%.2f at every fbb, rising with fbb by more than the combined "
          "s.e.|%s (with the next row)",
          g.n_fbb, slower, DRUMCA_CRIT_UNDULATION_MIN,
          drumca_verdict_name(g.fbb_trend));
  rep_row(r,
          "longer wavelength as fbb falls|%s||wavelength falls as fbb rises, "
          "by more than the combined s.e.|%s",
          longer, drumca_verdict_name(g.fbb_trend));
  rep_table_end(r);
  drumca_verdict v;
  const drumca_ensemble_verdict e = vote(R, 7, &v);
  rep_verdict(r, 7, v, &e,
              "Judged on the seed means: reproduced when every part is, "
              "partly when some part is reproduced or partly. A trend is read "
              "only where every point's mean has undulations (below that the "
              "axial index is a random mixture's and there is no wavelength "
              "to compare), and it is reproduced only where each step between "
              "neighbouring points exceeds their combined standard error "
              "sqrt(se_1^2 + se_2^2); an ordering within the error bars is "
              "partly. The seeds counted are those whose own sweep, judged "
              "alone, gives the verdict.");
}

static void rep_runs(report *r, const repro *R) {
  rep_heading(r, 2, "The runs");
  const char *head[] = {"scenario", "what", "command line (seed 1)",
                        "seeds failed or overflowed (run exit, plot "
                        "exit)",
                        "run seconds (mean ± s.e.)"};
  rep_table_start(r, head, 5);
  for (int k = 0; k < R->n; k++) {
    const repro_scenario *s = &R->sc[k];
    argv_buf a = {.used = 0, .argc = 0};
    run_args(R, s, 1, &a);
    char line[1024] = "", bad[512] = "";
    size_t u = 0, ub = 0;
    for (int i = 1; i < a.argc && u < sizeof line; i++)
      u += (size_t)snprintf(line + u, sizeof line - u, "%s%s", i > 1 ? " " : "",
                            a.argv[i]);
    double t[REPRO_MAX_SEEDS];
    for (int i = 0; i < R->seeds; i++) {
      const repro_run *x = &s->run[i];
      t[i] = run_seconds(R, s, i + 1);
      /* An overflow is a result (its outputs are measured), but the table
       * names it: that seed's drum ended early. */
      const bool ok = x->run_code == CLI_EXIT_OK &&
                      x->plot_code == CLI_EXIT_OK && x->measured;
      if (!ok && ub < sizeof bad)
        ub +=
            (size_t)snprintf(bad + ub, sizeof bad - ub, "%ss%d (%d, %d)",
                             ub ? ", " : "", i + 1, x->run_code, x->plot_code);
    }
    rep_row(r, "%s|%s|drumca %s|%s|%s", s->name, s->what, line,
            ub ? bad : "none", ms(t, R->seeds, 1).s);
  }
  rep_table_end(r);
  rep_para(r, "Seed S of a scenario runs the same command line with "
              "--seed=S into <scenario>/sS/; a run that overflowed (exit "
              "3) kept its outputs up to the overflow and is measured on "
              "them. Each run's log (its command "
              "lines and output) is logs/<scenario>_sS.log, its measured "
              "criteria criteria/<scenario>_sS.json (the output of drumca "
              "criteria --json). The figures are seed 1's.");
}

static int write_report(repro *R, double seconds) {
  /* Each of the two replaces its old self whole (atomic_file.h): a
   * failure leaves the earlier report and no .tmp. */
  char md_path[REPRO_PATH], html_path[REPRO_PATH];
  snprintf(md_path, sizeof md_path, "%s/report.md", R->out);
  snprintf(html_path, sizeof html_path, "%s/report.html", R->out);
  drumca_error err;
  drumca_atomic_file md, html;
  if (drumca_atomic_open(&md, md_path, "w", &err) != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  if (drumca_atomic_open(&html, html_path, "w", &err) != DRUMCA_OK) {
    drumca_atomic_abort(&md);
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  report r = {md.f, html.f, R->out};
  fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n"
        "<title>drumca: reproduction of Yanagita, PRL 82, 3488 (1999)</title>\n"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto;"
        "padding:1em}img{max-width:48%;margin:2px;border:1px solid #ccc}"
        "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid "
        "#bbb;padding:2px 6px;font-size:90%}blockquote{font-style:italic;"
        "border-left:3px solid #999;margin-left:0;padding-left:1em}"
        ".verdict{padding:4px}.ok{background:#dfd}.partly{background:#ffd}"
        ".no{background:#fdd}</style></head><body>\n",
        r.html);
  fprintf(r.md, "# drumca: reproduction of Yanagita, PRL 82, 3488 (1999)\n");
  fputs("<h1>drumca: reproduction of Yanagita, PRL 82, 3488 (1999)</h1>\n",
        r.html);
  rep_para(&r,
           "Written by drumca reproduce in %s mode with %d seeds per scenario"
           "%s in %.0f s. Each claim of the paper (docs/model.md, \"The "
           "paper's claims\") is measured on every seed by the criteria of "
           "docs/criteria.md; every value is given as the mean ± standard "
           "error over the seeds, with the count of seeds that meet its "
           "threshold. A claim is reproduced when at least three quarters of "
           "the seeds reproduce it, partly when at least a quarter reproduce "
           "it at least partly, not reproduced otherwise; the regimes (claim "
           "7) are judged on the seed means (docs/criteria.md, \"Seed "
           "ensembles\"). drumca's x runs across the drum (downhill towards "
           "+x), y along the axis; the paper swaps the two names from its "
           "Fig. 3 on.",
           R->mode->name, R->seeds,
           R->report_only ? " (--report-only: the runs measured again)" : "",
           seconds);
  rep_reading(&r, R);

  /* The summary first, from the same calls the claim sections make. */
  static const char *const names[7] = {
      "radial segregation by t = 100 (Fig. 1a)",
      "axial bands by 1000, coarser by 10^4 (Fig. 1b, c)",
      "fbb = 0.7: undulations do not reach the front wall (Fig. 1d)",
      "S-shaped profile, upper plateau wider; straightens (Fig. 3)",
      "asymmetric gradient, B flux follows it, A does not (Fig. 4)",
      "coarsening: k* decreases (Fig. 5)",
      "regimes in fab and fbb (on the seed means)"};
  rep_heading(&r, 2, "Summary");
  const char *head[] = {"claim", "", "verdict", "seeds"};
  rep_table_start(&r, head, 4);
  for (int i = 0; i < 7; i++) {
    drumca_verdict v;
    const drumca_ensemble_verdict e = vote(R, i + 1, &v);
    rep_row(&r, "%d|%s|%s|%zu of %zu", i + 1, names[i], drumca_verdict_name(v),
            drumca_ensemble_support(&e, v), e.seeds);
  }
  rep_table_end(&r);

  claim1(&r, R);
  claim2(&r, R);
  claim3(&r, R);
  claim4(&r, R);
  claim5(&r, R);
  claim6(&r, R);
  claim7(&r, R);
  rep_runs(&r, R);
  fputs("</body></html>\n", r.html);
  if (ferror(r.md) != 0 || ferror(r.html) != 0) {
    cli_error("cannot write %s: %s", ferror(r.md) ? md.tmp : html.tmp,
              strerror(errno));
    drumca_atomic_abort(&md);
    drumca_atomic_abort(&html);
    return CLI_EXIT_FAILURE;
  }
  if (drumca_atomic_commit(&md, &err) != DRUMCA_OK) {
    drumca_atomic_abort(&html);
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  if (drumca_atomic_commit(&html, &err) != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  return CLI_EXIT_OK;
}

/* ----------------------------------------------------------------- main -- */

static int reproduce(repro *R, int argc, char **argv);

int cli_reproduce(int argc, char **argv) {
  repro *R = calloc(1, sizeof *R);
  if (R == NULL) {
    cli_error("out of memory");
    return CLI_EXIT_FAILURE;
  }
  R->lock = -1;
  const int code = reproduce(R, argc, argv);
  if (R->lock >= 0)
    close(R->lock); /* held to the end, the report's writing included */
  free(R->list);
  free(R->mine);
  free(R);
  return code;
}

/* Parses an integer flag value into *out; false after one error line. */
static bool int_value(const char *flag, const char *v, long lo, long hi,
                      int *out) {
  long t = 0;
  drumca_error err;
  if (drumca_parse_integer(flag, v, lo, hi, &t, &err) != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return false;
  }
  *out = (int)t;
  return true;
}

/* Rank 0, once every run is over: the report, and the exit code. */
static int finish(repro *R, double t0) {
  bool all_ran = true;
  for (int k = 0; k < R->n; k++)
    for (int i = 0; i < R->seeds; i++) {
      const repro_run *u = &R->sc[k].run[i];
      all_ran &=
          (u->run_code == CLI_EXIT_OK || u->run_code == CLI_EXIT_OVERFLOW) &&
          u->plot_code == CLI_EXIT_OK && u->measured;
    }
  const int code = write_report(R, cli_now() - t0);
  if (code != CLI_EXIT_OK)
    return code;
  printf("reproduce: report in %s/report.md and %s/report.html (%.0f s)\n",
         R->out, R->out, cli_now() - t0);
  if (!all_ran) {
    cli_error("some runs failed (see %s/logs/)", R->out);
    return CLI_EXIT_FAILURE;
  }
  return CLI_EXIT_OK;
}

/* Reads the flags into R and *force (every rank does, to the same result
 * but for the processor count, a machine's own). Returns -1 to go on, or
 * the exit code to stop with (0 after --help). Touches no file. */
static int parse_args(repro *R, int argc, char **argv, bool *force) {
  R->mode = &MODE_FULL;
  R->engine = DRUMCA_ENGINE_FAST;
  snprintf(R->out, sizeof R->out, "drumca-reproduce");
  cli_seen seen = {0};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const bool valued = strcmp(a, "--out") == 0 ||
                        strcmp(a, "--threads") == 0 ||
                        strcmp(a, "--seeds") == 0 || strcmp(a, "--jobs") == 0 ||
                        strcmp(a, "--engine") == 0;
    const bool known =
        valued || strcmp(a, "--quick") == 0 || strcmp(a, "--tiny") == 0 ||
        strcmp(a, "--report-only") == 0 || strcmp(a, "--force") == 0;
    if (known && !cli_once(&seen, a))
      return CLI_EXIT_USAGE;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      if (drumca_world_rank() == 0)
        reproduce_usage(stdout);
      return CLI_EXIT_OK;
    } else if (strcmp(a, "--quick") == 0) {
      R->mode = &MODE_QUICK;
    } else if (strcmp(a, "--tiny") == 0) { /* undocumented: the test suite */
      R->mode = &MODE_TINY;
    } else if (strcmp(a, "--report-only") == 0) {
      R->report_only = true;
    } else if (strcmp(a, "--force") == 0) {
      *force = true;
    } else if (valued) {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') {
        cli_error("option '%s' needs a value", a);
        return CLI_EXIT_USAGE;
      }
      const char *v = argv[++i];
      drumca_error err;
      if (strcmp(a, "--engine") == 0) {
        if (drumca_engine_parse(v, &R->engine, &err) != DRUMCA_OK ||
            R->engine == DRUMCA_ENGINE_REFERENCE) {
          cli_error("--engine: '%s' is not one of: fast, event", v);
          return CLI_EXIT_USAGE;
        }
      } else if (strcmp(a, "--out") == 0) {
        if (snprintf(R->out, sizeof R->out, "%s", v) >= (int)sizeof R->out) {
          cli_error("--out path too long");
          return CLI_EXIT_USAGE;
        }
      } else if (!int_value(a, v, 1,
                            strcmp(a, "--seeds") == 0 ? REPRO_MAX_SEEDS : 1024,
                            strcmp(a, "--seeds") == 0  ? &R->seeds
                            : strcmp(a, "--jobs") == 0 ? &R->jobs
                                                       : &R->threads)) {
        return CLI_EXIT_USAGE;
      }
    } else {
      cli_error("unknown %s '%s' (see 'drumca reproduce --help')",
                strncmp(a, "--", 2) == 0 ? "option" : "argument", a);
      return CLI_EXIT_USAGE;
    }
  }
  /* The Fig. 5 seeds, the costliest runs, start first and may all run at
   * once: J of them with T threads each must fit the processors. */
  const int procs = omp_get_num_procs();
  if (R->seeds == 0)
    R->seeds = R->mode->seeds;
  if (R->jobs == 0)
    R->jobs = procs;
  if (R->threads == 0)
    R->threads = procs / R->jobs > 1 ? procs / R->jobs : 1;
  if (R->threads > 1 && R->jobs * R->threads > procs) {
    cli_error("--jobs %d x --threads %d = %d threads exceed the %d "
              "processors; lower one (see 'drumca reproduce --help')",
              R->jobs, R->threads, R->jobs * R->threads, procs);
    return CLI_EXIT_USAGE;
  }
  size_t len = strlen(R->out);
  while (len > 1 && R->out[len - 1] == '/')
    R->out[--len] = '\0';
  return -1;
}

/* The file that says DIR is a reproduce's, and with which settings: those
 * that change its runs' results (the mode and the seed count; --jobs and
 * --threads do not). Written before the first run, its status last. */
#define REPRO_MARK "reproduce.json"

/* Whether name, at the top of DIR, is one reproduce writes. */
static bool reproduce_file(const repro *R, const char *name) {
  static const char *const fixed[] = {
      DRUMCA_RUN_LOCK_FILE, REPRO_MARK,    REPRO_MARK ".tmp",
      "report.md",          "report.html", "report.md.tmp",
      "report.html.tmp",    "logs",        "criteria"};
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
    if (strcmp(name, fixed[i]) == 0)
      return true;
  for (int k = 0; k < R->n; k++)
    if (strcmp(name, R->sc[k].name) == 0)
      return true;
  return false;
}

/* The first entry of DIR that reproduce does not write (into buf), and
 * whether DIR holds anything but its lock file; false when it cannot be
 * read (as a missing DIR). */
static bool scan_out(const repro *R, char *foreign, size_t size,
                     bool *anything) {
  foreign[0] = '\0';
  *anything = false;
  DIR *d = opendir(R->out);
  if (d == NULL)
    return false;
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
      continue;
    *anything |= strcmp(e->d_name, DRUMCA_RUN_LOCK_FILE) != 0;
    if (foreign[0] == '\0' && !reproduce_file(R, e->d_name))
      snprintf(foreign, size, "%s", e->d_name);
  }
  closedir(d);
  return true;
}

/* Rank 0's checks of DIR, before anything is written; -1 to go on. A DIR
 * in use by another drumca process (a reproduce still running) is refused.
 * An empty or missing DIR starts afresh, and so does --force (every run
 * started again, the user's files left). Otherwise DIR must be this same
 * reproduce's, stopped or done (its reproduce.json with the same mode and
 * seeds, nothing at its top reproduce does not write): then it continues
 * (R->continuing). --report-only measures what DIR holds. */
static int check_out(repro *R) {
  struct stat st;
  if (stat(R->out, &st) == 0 && !S_ISDIR(st.st_mode)) {
    cli_error("--out '%s' exists and is not a directory", R->out);
    return CLI_EXIT_USAGE;
  }
  if (drumca_rundir_busy(R->out)) {
    cli_error("--out '%s' is in use by another drumca process (a reproduce "
              "still running?); wait for it to finish or stop it first",
              R->out);
    return CLI_EXIT_USAGE;
  }
  char foreign[256];
  bool anything = false;
  if (R->report_only || R->force ||
      !scan_out(R, foreign, sizeof foreign, &anything) || !anything)
    return -1;
  char path[REPRO_PATH];
  snprintf(path, sizeof path, "%s/%s", R->out, REPRO_MARK);
  cJSON *mark = NULL;
  drumca_error ignored;
  if (drumca_read_json_file(path, &mark, &ignored) != DRUMCA_OK) {
    cli_error("--out '%s' is not empty and holds no readable %s, so it is "
              "not a drumca reproduce's; choose another directory or add "
              "--force to write into it",
              R->out, REPRO_MARK);
    return CLI_EXIT_USAGE;
  }
  const cJSON *mode = cJSON_GetObjectItemCaseSensitive(mark, "mode");
  const cJSON *seeds = cJSON_GetObjectItemCaseSensitive(mark, "seeds");
  /* Absent: the default engine (a reproduce.json from before --engine). */
  const cJSON *engine = cJSON_GetObjectItemCaseSensitive(mark, "engine");
  const char *engine_name = cJSON_IsString(engine)
                                ? engine->valuestring
                                : drumca_engine_name(DRUMCA_ENGINE_FAST);
  const bool same = cJSON_IsString(mode) && cJSON_IsNumber(seeds) &&
                    strcmp(mode->valuestring, R->mode->name) == 0 &&
                    seeds->valueint == R->seeds &&
                    strcmp(engine_name, drumca_engine_name(R->engine)) == 0;
  if (!same) {
    cli_error("--out '%s' holds a drumca reproduce in %s mode with %d "
              "seed(s) and engine %s, not %s mode with %d and engine %s; run "
              "it with its own settings to continue it, choose another "
              "directory, or add --force to start over",
              R->out, cJSON_IsString(mode) ? mode->valuestring : "another",
              cJSON_IsNumber(seeds) ? seeds->valueint : 0, engine_name,
              R->mode->name, R->seeds, drumca_engine_name(R->engine));
    cJSON_Delete(mark);
    return CLI_EXIT_USAGE;
  }
  cJSON_Delete(mark);
  if (foreign[0] != '\0') {
    cli_error("--out '%s' holds '%s', which drumca reproduce does not "
              "write; choose another directory or add --force to write "
              "into it",
              R->out, foreign);
    return CLI_EXIT_USAGE;
  }
  R->continuing = true;
  return -1;
}

/* Rank 0 writes DIR/reproduce.json with `status` ("running", then
 * "completed", "failed" or "interrupted"), whole through a .tmp. */
static int write_mark(const repro *R, const char *status) {
  char path[REPRO_PATH];
  snprintf(path, sizeof path, "%s/%s", R->out, REPRO_MARK);
  cJSON *o = cJSON_CreateObject();
  char *text = NULL;
  if (o != NULL && cJSON_AddStringToObject(o, "program", "drumca reproduce") &&
      cJSON_AddStringToObject(o, "mode", R->mode->name) &&
      cJSON_AddNumberToObject(o, "seeds", R->seeds) &&
      (R->engine == DRUMCA_ENGINE_FAST ||
       cJSON_AddStringToObject(o, "engine", drumca_engine_name(R->engine))) &&
      cJSON_AddStringToObject(o, "status", status))
    text = cJSON_Print(o);
  cJSON_Delete(o);
  if (text == NULL) {
    cli_error("out of memory writing %s", path);
    return CLI_EXIT_FAILURE;
  }
  drumca_error err;
  drumca_atomic_file af;
  drumca_status st = drumca_atomic_open(&af, path, "w", &err);
  if (st == DRUMCA_OK && (fputs(text, af.f) < 0 || fputc('\n', af.f) == EOF)) {
    st = drumca_fail(&err, DRUMCA_EIO, "cannot write %s: %s", af.tmp,
                     strerror(errno));
    drumca_atomic_abort(&af);
  } else if (st == DRUMCA_OK) {
    st = drumca_atomic_commit(&af, &err);
  }
  free(text);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* Rank 0 creates DIR and takes its lock for the whole command (a second
 * reproduce into DIR is refused, not run beside this one), then, unless
 * --report-only, writes reproduce.json ("running"), removes with --force
 * the report of an earlier reproduce (the runs it summed up are started
 * again), and creates DIR/logs and DIR/criteria; -1 when done. */
static int make_out(repro *R) {
  if (cli_make_dirs(R->out) != 0) {
    cli_error("cannot create --out '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  drumca_error err;
  const drumca_status st = drumca_rundir_lock(R->out, &R->lock, &err);
  if (st != DRUMCA_OK) {
    cli_error("%s", err.msg);
    return cli_exit_code(st);
  }
  char sub[REPRO_PATH];
  if (!R->report_only) {
    if (R->force) {
      snprintf(sub, sizeof sub, "%s/report.md", R->out);
      remove(sub);
      snprintf(sub, sizeof sub, "%s/report.html", R->out);
      remove(sub);
    }
    const int code = write_mark(R, "running");
    if (code >= 0)
      return code;
  }
  snprintf(sub, sizeof sub, "%s/logs", R->out);
  const int e1 = cli_make_dirs(sub);
  snprintf(sub, sizeof sub, "%s/criteria", R->out);
  if (e1 != 0 || cli_make_dirs(sub) != 0) {
    cli_error("cannot create --out '%s': %s", R->out, strerror(errno));
    return CLI_EXIT_FAILURE;
  }
  return -1;
}

/* Under mpirun every rank runs this: rank 0 checks DIR while the others
 * wait to learn whether it refused (every rank then exits with its code);
 * every rank plans its own jobs from the files (the same plan on any
 * number of ranks, as each run's files are its own); rank 0 prepares DIR;
 * the runs are shared out (run_all); rank 0 writes the report once every
 * rank's runs are over, then reproduce.json's status, and every rank exits
 * with its code. */
static int reproduce(repro *R, int argc, char **argv) {
  const bool root = drumca_world_rank() == 0;
  int code = parse_args(R, argc, argv, &R->force);
  if (code < 0)
    build_scenarios(R);
  if (code < 0 && root)
    code = check_out(R);
  code = drumca_world_max_int(code);
  if (code >= 0)
    return code;
  R->continuing = drumca_world_max_int(R->continuing ? 1 : 0) > 0;
  if (!make_jobs(R)) {
    print_prefix();
    printf("out of memory\n");
    code = CLI_EXIT_FAILURE;
  }
  char ranks[64] = "";
  if (drumca_world_size() > 1)
    snprintf(ranks, sizeof ranks, " over %d ranks", drumca_world_size());
  if (code < 0 && root && R->report_only)
    printf("reproduce: measuring %d scenarios x %d seeds (%s mode) in %s/%s\n",
           R->n, R->seeds, R->mode->name, R->out, ranks);
  else if (code < 0 && root)
    printf("reproduce: %d scenarios x %d seeds in %s mode into %s/%s, %d at a "
           "time%s, %d thread%s per sector-mode run\n",
           R->n, R->seeds, R->mode->name, R->out, ranks, R->jobs,
           drumca_world_size() > 1 ? " a rank" : "", R->threads,
           R->threads > 1 ? "s" : "");
  fflush(stdout);
  if (code < 0 && !R->report_only)
    code = plan_jobs(R);
  code = drumca_world_max_int(code);
  if (code < 0 && root)
    code = make_out(R);
  code = drumca_world_max_int(code);
  if (code >= 0)
    return code;
  const double t0 = cli_now();
  code = gather_runs(R, run_all(R));
  if (code != CLI_EXIT_OK) {
    if (root && !R->report_only)
      write_mark(R, code == CLI_EXIT_FAILURE ? "failed" : "interrupted");
    if (root && code != CLI_EXIT_FAILURE)
      printf("reproduce: stopped; no report written. Run the same command "
             "again (without --force) to continue: the finished runs are "
             "kept, the stopped ones resumed from their checkpoints\n");
    return code;
  }
  if (root) {
    code = finish(R, t0);
    /* Last: the status says the report is there, and whether every run
     * ran. */
    if (!R->report_only &&
        write_mark(R, code == CLI_EXIT_OK ? "completed" : "failed") >= 0 &&
        code == CLI_EXIT_OK)
      code = CLI_EXIT_FAILURE;
  }
  return drumca_world_max_int(code);
}
