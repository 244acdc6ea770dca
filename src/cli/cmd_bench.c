/*
 * cmd_bench.c: `drumca bench`: the speed and memory of the engines, as a
 * printed table (not a test: timings depend on the machine).
 *
 * Each case runs in a forked child, so that its peak resident memory
 * (wait4's ru_maxrss) is its own. A case first runs warm-up steps with the
 * fast serial engine (the same trajectory as the reference's), so every
 * engine is timed on the same, relaxed state; then it times `runs` runs of
 * a fixed number of steps and reports the median ns per slide attempt.
 */
#define _DEFAULT_SOURCE /* wait4, for the peak memory of one child */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "drumca/sim.h"

enum { MAX_RUNS = 15 };

typedef struct bench_options {
  int runs;
  double attempts; /* attempt budget of one timed run of the fast engine */
  bool quick;
  bool scaling;
} bench_options;

typedef struct bench_case {
  const char *label;
  drumca_engine engine;
  int sectors, threads;
} bench_case;

typedef struct bench_result {
  double median_ns, min_ns, max_ns;
  long steps, warmup;
  long peak_kb;
  int ok;
} bench_result;

static int compare_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Runs the case in this process; fills times[] (ns per attempt). */
static int run_case(const drumca_params *p, const bench_case *c,
                    const bench_options *o, double *times, long *steps_out,
                    long *warmup_out) {
  drumca_error err;
  drumca_sim *sim = drumca_sim_alloc(p, &err);
  if (sim == NULL || drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, &err)) {
    fprintf(stderr, "drumca: error: %s\n", err.msg);
    return -1;
  }
  const double per_step = (double)drumca_sim_attempts_per_step(sim);
  /* Warm up towards the steady state, within a bounded budget. */
  long warmup = (long)fmin(50.0, 3e8 / per_step);
  if (warmup < 1)
    warmup = 1;
  for (long t = 0; t < warmup; t++)
    if (drumca_sim_step(sim, &err) != DRUMCA_OK)
      goto fail;
  if (drumca_sim_set_engine(sim, c->engine, &err) != DRUMCA_OK ||
      (c->sectors > 0 &&
       drumca_sim_set_sectors(sim, c->sectors, c->threads, &err) != DRUMCA_OK))
    goto fail;
  const double budget =
      o->attempts / (c->engine == DRUMCA_ENGINE_REFERENCE ? 6.0 : 1.0);
  long steps = (long)ceil(budget / per_step);
  if (steps < 1)
    steps = 1;
  for (int r = 0; r < o->runs; r++) {
    const uint64_t a0 = sim->attempts;
    const double t0 = cli_now();
    for (long t = 0; t < steps; t++)
      if (drumca_sim_step(sim, &err) != DRUMCA_OK)
        goto fail;
    times[r] = (cli_now() - t0) * 1e9 / (double)(sim->attempts - a0);
  }
  *steps_out = steps;
  *warmup_out = warmup;
  drumca_sim_free(sim);
  return 0;
fail:
  fprintf(stderr, "drumca: error: %s\n", err.msg);
  drumca_sim_free(sim);
  return -1;
}

/* Runs the case in a child; its timings come back through a pipe. */
static bench_result measure(const drumca_params *p, const bench_case *c,
                            const bench_options *o) {
  bench_result res;
  memset(&res, 0, sizeof res);
  int fds[2];
  if (pipe(fds) != 0)
    return res;
  fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return res;
  }
  if (pid == 0) {
    close(fds[0]);
    double times[MAX_RUNS];
    long msg[2] = {0, 0};
    const int rc = run_case(p, c, o, times, &msg[0], &msg[1]);
    if (rc == 0 && write(fds[1], msg, sizeof msg) == (ssize_t)sizeof msg &&
        write(fds[1], times, sizeof(double) * (size_t)o->runs) ==
            (ssize_t)(sizeof(double) * (size_t)o->runs))
      _exit(0);
    _exit(1);
  }
  close(fds[1]);
  long msg[2];
  double times[MAX_RUNS];
  FILE *in = fdopen(fds[0], "rb");
  const bool got = in != NULL && fread(msg, sizeof msg, 1, in) == 1 &&
                   fread(times, sizeof(double), (size_t)o->runs, in) ==
                       (size_t)o->runs;
  if (in != NULL)
    fclose(in);
  int status = 0;
  struct rusage usage;
  memset(&usage, 0, sizeof usage);
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR)
    ;
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return res;
  qsort(times, (size_t)o->runs, sizeof times[0], compare_double);
  res.median_ns = o->runs % 2 ? times[o->runs / 2]
                              : 0.5 * (times[o->runs / 2 - 1] +
                                       times[o->runs / 2]);
  res.min_ns = times[0];
  res.max_ns = times[o->runs - 1];
  res.steps = msg[0];
  res.warmup = msg[1];
  res.peak_kb = usage.ru_maxrss;
  res.ok = 1;
  return res;
}

/* The peak resident memory of a child that allocates nothing: what every
 * case's peak includes besides its own data (the program, libraries). */
static long baseline_kb(void) {
  fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0)
    _exit(0);
  int status = 0;
  struct rusage usage;
  memset(&usage, 0, sizeof usage);
  if (pid < 0)
    return 0;
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR)
    ;
  return usage.ru_maxrss;
}

static long base_kb;

static drumca_params drum(int ny, int nz) {
  drumca_params p = drumca_params_default();
  p.ny = ny;
  p.nz = nz;
  return p;
}

static void print_row(const drumca_params *p, const bench_case *c,
                      const bench_result *r, double reference_ns) {
  if (!r->ok) {
    printf("  %-24s %7d  (failed)\n", c->label, c->threads);
    return;
  }
  const double cells = (double)p->nx * (double)p->ny * (double)p->nz;
  printf("  %-24s %7d  %9.2f  %9.2f-%-6.2f  %10.3g  %8.2f  %9.1f  %6.2f\n",
         c->label, c->threads, r->median_ns, r->min_ns, r->max_ns,
         1e9 / r->median_ns, reference_ns > 0 ? reference_ns / r->median_ns : 1.0,
         (double)r->peak_kb / 1024.0,
         (double)(r->peak_kb - base_kb) * 1024.0 / cells);
  fflush(stdout);
}

static void size_table(int ny, int sectors, const bench_options *o) {
  const drumca_params p = drum(ny, 40);
  char sec1[48], sec2[48];
  snprintf(sec1, sizeof sec1, "fast --sectors %d", sectors);
  snprintf(sec2, sizeof sec2, "fast --sectors %d", sectors);
  const bench_case cases[] = {
      {"reference", DRUMCA_ENGINE_REFERENCE, 0, 1},
      {"fast", DRUMCA_ENGINE_FAST, 0, 1},
      {sec1, DRUMCA_ENGINE_FAST, sectors, 1},
      {sec2, DRUMCA_ENGINE_FAST, sectors, 2},
  };
  printf("\n%d x %d x %d, r = %ld, h0 = %d, seed %llu: median of %d runs\n",
         p.nx, p.ny, p.nz, p.r, drumca_params_h0(&p),
         (unsigned long long)p.seed, o->runs);
  printf("  %-24s %7s  %9s  %16s  %10s  %8s  %9s  %6s\n", "engine", "threads",
         "ns/att", "min-max", "attempts/s", "vs ref", "peak MB", "B/cell*");
  bench_result r[4];
  for (int i = 0; i < 4; i++) {
    r[i] = measure(&p, &cases[i], o);
    print_row(&p, &cases[i], &r[i], r[0].ok ? r[0].median_ns : 0.0);
  }
  printf("  * (peak - %.1f MB of program and libraries) / (nx * ny * nz)\n",
         (double)base_kb / 1024.0);
  if (r[0].ok && r[1].ok)
    printf("  fast / reference: %.2fx single-threaded\n",
           r[0].median_ns / r[1].median_ns);
  if (r[2].ok && r[3].ok)
    printf("  sectors on 2 threads / on 1: %.2fx (same bytes either way)\n",
           r[2].median_ns / r[3].median_ns);
  printf("  steps per run: reference %ld, fast %ld (after %ld warm-up steps)\n",
         r[0].steps, r[1].steps, r[1].warmup);
}

static void scaling_table(const bench_options *o) {
  printf("\nscaling, fast engine (serial, and 2 threads with slabs of 512):\n");
  printf("  %-10s %5s  %12s  %9s  %12s  %9s  %9s\n", "nx*ny*nz", "", "ms/step",
         "ns/att", "ms/step(2t)", "ns/att", "peak MB");
  const int nys[] = {1000, 10000, 100000, 1000000};
  const int n_ny = o->quick ? 3 : 4;
  bench_options one = *o;
  for (int i = 0; i < n_ny + 4; i++) {
    const bool along_z = i >= n_ny;
    const int ny = along_z ? 1024 : nys[i];
    /* Nz from 40 up: at the default fill 0.4 the high side of a shallower
     * box overflows within the warm-up. */
    const int nz = along_z ? 40 << (i - n_ny) : 40;
    const drumca_params p = drum(ny, nz);
    one.runs = ny >= 100000 ? 1 : (o->runs < 3 ? o->runs : 3);
    int k = ny / 512;
    k = k < 2 ? 2 : k + (k % 2);
    const bench_case serial = {"fast", DRUMCA_ENGINE_FAST, 0, 1};
    const bench_case threads = {"fast", DRUMCA_ENGINE_FAST, k, 2};
    const bench_result a = measure(&p, &serial, &one);
    const bench_result b = measure(&p, &threads, &one);
    const double per_step = 30.0 * p.nx * (double)p.ny;
    char dims[40];
    snprintf(dims, sizeof dims, "%dx%dx%d", p.nx, p.ny, p.nz);
    printf("  %-16s  %12.3f  %9.2f  %12.3f  %9.2f  %9.1f\n", dims,
           a.ok ? a.median_ns * per_step * 1e-6 : NAN, a.ok ? a.median_ns : NAN,
           b.ok ? b.median_ns * per_step * 1e-6 : NAN, b.ok ? b.median_ns : NAN,
           (double)(a.peak_kb > b.peak_kb ? a.peak_kb : b.peak_kb) / 1024.0);
    fflush(stdout);
  }
}

static void bench_usage(FILE *out) {
  fputs("usage: drumca bench [--quick] [--runs N] [--attempts N] "
        "[--no-scaling]\n"
        "\n"
        "Measures ns per slide attempt of the reference engine, the fast\n"
        "engine and the fast engine's sector mode on 1 and 2 threads, on the\n"
        "paper's drum (10 x 1024 x 40) and a long one (10 x 16384 x 40),\n"
        "with peak memory; then the cost per step against ny and nz.\n"
        "\n"
        "  --runs N        timed runs per case, median reported (default 5)\n"
        "  --attempts N    attempts per timed run of the fast engine\n"
        "                  (default 6e7; the reference does a sixth)\n"
        "  --quick         fewer runs and sizes (a smoke test)\n"
        "  --no-scaling    skip the scaling rows\n",
        out);
}

int cli_bench(int argc, char **argv) {
  bench_options o = {5, 6e7, false, true};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0) {
      bench_usage(stdout);
      return CLI_EXIT_OK;
    } else if (strcmp(a, "--quick") == 0) {
      o.quick = true;
      o.runs = 3;
      o.attempts = 1e7;
    } else if (strcmp(a, "--no-scaling") == 0) {
      o.scaling = false;
    } else if ((strcmp(a, "--runs") == 0 || strcmp(a, "--attempts") == 0) &&
               i + 1 < argc) {
      char *end = NULL;
      const double v = strtod(argv[++i], &end);
      const bool runs = strcmp(a, "--runs") == 0;
      if (end == argv[i] || *end != '\0' || !(v >= 1) ||
          (runs && (v > MAX_RUNS || v != floor(v)))) {
        cli_error("%s: '%s' is not %s", a, argv[i],
                  runs ? "an integer in [1, 15]" : "a number >= 1");
        return CLI_EXIT_USAGE;
      }
      if (runs)
        o.runs = (int)v;
      else
        o.attempts = v;
    } else {
      cli_error("unknown option '%s' (see 'drumca bench --help')", a);
      return CLI_EXIT_USAGE;
    }
  }
  base_kb = baseline_kb();
  printf("drumca bench: %d processors, OpenMP max threads %d\n",
         omp_get_num_procs(), omp_get_max_threads());
  size_table(1024, 8, &o);
  if (!o.quick)
    size_table(16384, 16, &o);
  if (o.scaling)
    scaling_table(&o);
  return CLI_EXIT_OK;
}
