/*
 * cmd_reproduce.c: `drumca reproduce [--matrix [--preset P]] [--quick]
 * [--seeds N] [--jobs J] [--threads T] [--out DIR]`: runs the scenarios of the
 * paper's Figs. 1a-d, 3, 4, 5 and its regime sweeps, each for the seeds 1..N,
 * as child `drumca run` processes into DIR/<scenario>/s<seed>/ (J at a time;
 * under mpirun the runs are shared out over the ranks, J at a time on each),
 * draws the figures of seed 1 with a child `drumca plot`, measures the criteria
 * of docs/criteria.md on every run, and writes DIR/report.md and
 * DIR/report.html: claim by claim the paper's sentence, the figures, every
 * measured value as mean ± standard error over the seeds with the count of
 * seeds that meet its threshold, and a verdict from the seeds' verdicts
 * (ensemble.h).
 *
 * This file is the command's shell: its flags, its messages and its exit
 * codes. The work is the reproduction room's (src/reproduce/: scenarios,
 * jobs, claims, the report, DIR; reproduce.h), whose jobs the batch room
 * runs (src/batch/); it prints through the hooks given here (say,
 * say_error).
 *
 * Invariant: J x T is at most the processors whenever T > 1; every check
 * (the flags, then DIR on rank 0) comes before the first write. A stop
 * signal stops every running child (each with its checkpoint) and writes
 * no report. The same command run again continues; DIR/reproduce.json's
 * status is written last, after the report.
 */
#define _POSIX_C_SOURCE 200809L
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_mpi.h"
#include "drumca/config.h"
#include "io/suggest.h"
#include "reproduce/reproduce.h"

static void reproduce_usage(FILE *out) {
  fputs(
      "usage: drumca reproduce [--matrix [--preset P]] [--quick | --tiny] "
      "[--seeds N]\n"
      "                        [--jobs J] [--threads T]"
      " [--engine E] [--out DIR]\n"
      "                        [--force] [--report-only]\n"
      "\n"
      "Runs the scenarios of the paper's figures (Fig. 1a-d, 3, 4, 5) and\n"
      "its regime sweeps in the printed reading (r = 30, B end walls:\n"
      "drumca run --preset printed), each for the seeds 1..N, into\n"
      "DIR/<scenario>/s<seed>/; draws the figures of seed 1,\n"
      "measures the criteria of docs/criteria.md on every run and writes\n"
      "DIR/report.md and DIR/report.html: each value as mean +- standard\n"
      "error over the seeds and the count of seeds meeting its threshold,\n"
      "one verdict per claim from the seeds' verdicts (reproduced when at\n"
      "least 3/4 of the seeds reproduce it, partly when at least 1/4 do at\n"
      "least partly; docs/criteria.md, \"Seed ensembles\").\n"
      "\n"
      "options:\n"
      "  --matrix      the readings matrix of criteria version 2 instead\n"
      "                (docs/criteria.md, V2.1): every claim under four\n"
      "                readings of the paper (r = 30 or 100, B end walls or\n"
      "                B at every wall), with identical-grain controls, the\n"
      "                r-series and, in full mode, the paper's Fig. 5 drum\n"
      "                in the default reading (run last)\n"
      "  --preset P    with --matrix, whose reading's per-claim sections\n"
      "                follow the matrix: default (drumca's default\n"
      "                reading) or printed (P: r = 30, B end walls). The\n"
      "                report's alone: it changes no run, so it may differ\n"
      "                when a DIR is continued or with --report-only\n"
      "  --quick       reduced sizes and times (ny = 200 for 3000 steps,\n"
      "                Fig. 5 at ny = 512 for 10^4 steps) instead of the\n"
      "                paper's (ny = 200 for 10^4 steps, Fig. 5 at\n"
      "                ny = 1024 for 10^5 steps)\n"
      "  --tiny        the smallest mode, for tests: ny = 64 for 300 steps,\n"
      "                Fig. 5 at ny = 512 for 400 steps; its verdicts say\n"
      "                nothing of the paper\n"
      "  --seeds N     seeds per scenario, 1..64 (default 8; 3 with --quick,\n"
      "                2 with --tiny)\n"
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
      "The same command run again into the same DIR (the same mode,\n"
      "--matrix, --seeds and --engine; --jobs and --threads may differ; no "
      "--force)\n"
      "continues a stopped, killed or finished reproduce: the runs whose\n"
      "run.json says\n"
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

/* The room's progress lines (repro_hooks.say): "reproduce: ", or
 * "reproduce[rank R]: " on one of several ranks, then the line. */
static void say(void *ctx, const char *line) {
  (void)ctx;
  if (drumca_world_size() > 1)
    printf("reproduce[rank %d]: %s\n", drumca_world_rank(), line);
  else
    printf("reproduce: %s\n", line);
  fflush(stdout);
}

/* The room's error lines (repro_hooks.error). */
static void say_error(void *ctx, const char *msg) {
  (void)ctx;
  cli_error("%s", msg);
}

static int reproduce(repro *R, int argc, char **argv);

int cli_reproduce(int argc, char **argv) {
  repro *R = calloc(1, sizeof *R);
  if (R == NULL) {
    cli_error("out of memory");
    return CLI_EXIT_FAILURE;
  }
  R->lock = -1;
  R->hooks = (repro_hooks){NULL, say, say_error, cli_mpi_max_ints};
  const int code = reproduce(R, argc, argv);
  if (R->lock >= 0)
    close(R->lock); /* held to the end, the report's writing included */
  repro_free_runs(R);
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
  const bool all_ran = repro_all_ran(R);
  const int code = repro_write_report(R, cli_now() - t0);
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
  R->mode = &REPRO_MODE_FULL;
  R->engine = DRUMCA_ENGINE_FAST;
  snprintf(R->out, sizeof R->out, "drumca-reproduce");
  cli_seen seen = {0};
  bool preset = false;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const bool valued =
        strcmp(a, "--out") == 0 || strcmp(a, "--threads") == 0 ||
        strcmp(a, "--seeds") == 0 || strcmp(a, "--jobs") == 0 ||
        strcmp(a, "--engine") == 0 || strcmp(a, "--preset") == 0;
    const bool known = valued || strcmp(a, "--quick") == 0 ||
                       strcmp(a, "--tiny") == 0 || strcmp(a, "--matrix") == 0 ||
                       strcmp(a, "--report-only") == 0 ||
                       strcmp(a, "--force") == 0;
    if (known && !cli_once(&seen, a))
      return CLI_EXIT_USAGE;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      if (drumca_world_rank() == 0)
        reproduce_usage(stdout);
      return CLI_EXIT_OK;
    } else if (strcmp(a, "--quick") == 0) {
      R->mode = &REPRO_MODE_QUICK;
    } else if (strcmp(a, "--tiny") == 0) {
      R->mode = &REPRO_MODE_TINY;
    } else if (strcmp(a, "--matrix") == 0) {
      R->matrix = true;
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
          const char *engines[] = {drumca_engine_name(DRUMCA_ENGINE_FAST),
                                   drumca_engine_name(DRUMCA_ENGINE_EVENT)};
          const char *near = drumca_suggest(v, engines, 2);
          cli_error("--engine: '%s' is not one of: fast, event%s%s%s", v,
                    near ? "; did you mean '" : "", near ? near : "",
                    near ? "'?" : "");
          return CLI_EXIT_USAGE;
        }
      } else if (strcmp(a, "--preset") == 0) {
        /* Only the readings of the matrix have sections of their own. */
        if (strcmp(v, "printed") != 0 && strcmp(v, "default") != 0) {
          cli_error("--preset: '%s' is not one of: default, printed", v);
          return CLI_EXIT_USAGE;
        }
        R->printed_sections = strcmp(v, "printed") == 0;
        preset = true;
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
      static const char *const options[] = {
          "quick", "tiny", "matrix",  "report-only", "force",  "out",
          "seeds", "jobs", "threads", "engine",      "preset", "help"};
      if (strncmp(a, "--", 2) == 0)
        cli_unknown_option("reproduce", a, options,
                           sizeof options / sizeof options[0]);
      else
        cli_error("unknown argument '%s' (see 'drumca reproduce --help')", a);
      return CLI_EXIT_USAGE;
    }
  }
  if (preset && !R->matrix) {
    cli_error("--preset chooses the reading of the matrix's per-claim "
              "sections: it needs --matrix (see 'drumca reproduce --help')");
    return CLI_EXIT_USAGE;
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

/* Under mpirun every rank runs this: rank 0 checks DIR while the others
 * wait to learn whether it refused (every rank then exits with its code);
 * every rank plans its own jobs from the files (the same plan on any
 * number of ranks, as each run's files are its own); rank 0 prepares DIR;
 * the runs are shared out (repro_run_all); rank 0 writes the report once every
 * rank's runs are over, then reproduce.json's status, and every rank exits
 * with its code. */
static int reproduce(repro *R, int argc, char **argv) {
  const bool root = drumca_world_rank() == 0;
  int code = parse_args(R, argc, argv, &R->force);
  if (code < 0)
    repro_build_scenarios(R);
  if (code < 0 && root)
    code = repro_check_out(R);
  code = drumca_world_max_int(code);
  if (code >= 0)
    return code;
  R->continuing = drumca_world_max_int(R->continuing ? 1 : 0) > 0;
  if (!repro_make_jobs(R)) {
    say(NULL, "out of memory");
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
    code = repro_plan_jobs(R);
  code = drumca_world_max_int(code);
  if (code < 0 && root)
    code = repro_make_out(R);
  code = drumca_world_max_int(code);
  if (code >= 0)
    return code;
  const double t0 = cli_now();
  code = repro_gather_runs(R, repro_run_all(R));
  if (code != CLI_EXIT_OK) {
    if (root && !R->report_only)
      repro_write_mark(R, code == CLI_EXIT_FAILURE ? "failed" : "interrupted");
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
        repro_write_mark(R, code == CLI_EXIT_OK ? "completed" : "failed") >=
            0 &&
        code == CLI_EXIT_OK)
      code = CLI_EXIT_FAILURE;
  }
  return drumca_world_max_int(code);
}
