/*
 * sector_sched.c: where the time of one sector-mode step goes, and what a
 * different schedule of the same work would save. A measuring harness over
 * the library (not part of the build; bench/sector-sched.sh builds it):
 *
 *   sector_sched NY K THREADS STEPS RUNS MODE
 *
 * THREADS 1:2 alternates 1 and 2 threads on one drum (sim->threads, which
 * changes no byte of the result), STEPS steps each, RUNS times, and prints
 * the ratio of the summed times: a slow spell of the machine (another
 * process, or, on a virtual machine, the host's) then hits both thread
 * counts alike; with MODE lib, fixed, merged or dynamic.
 *
 * MODE lib:     drumca_sim_step, as drumca run does it: runs of one colour
 *               merged (below) and the rotation shared out by slab
 *               (drumca_sector_rotate), in one parallel region.
 *      split:   lib's schedule, with each thread's busy time, each barrier
 *               and the rotation in the region timed.
 *      fixed:   drumca's schedule before the merged runs, one `omp for`
 *               per half-sweep (2 r barriers a step) and the rotation on
 *               one thread after the region (drumca_fast_rotate), with
 *               each thread's busy time and each barrier timed.
 *      merged:  the same work with the barriers that separate two
 *               consecutive half-sweeps of the same colour left out (with
 *               drumca_sector_colour the colours go E,O | O,E | E,O ...,
 *               so a slab's two passes at a sweep boundary run as one call
 *               of 2 nx w attempts; r + 1 barriers a step for an even r).
 *      dynamic: as fixed, schedule(dynamic, 1).
 *      slabs:   the fixed schedule, each slab's call timed: per slab, the
 *               mean and sd over phases of its time and of its accepted
 *               slides, in the fastest run (with the static schedule a
 *               slab is always run by the same thread).
 *      check:   runs fixed, merged and dynamic against lib from the same
 *               state for STEPS steps and compares lattice, heights,
 *               streams and counters (they must be equal: slabs of one
 *               colour never interact, docs/sectors.md).
 *
 * The drum is drumca's default (10 x NY x 40, default reading), warmed up
 * 50 steps serially as drumca bench does. Prints the median over RUNS of
 * ns per attempt and, for fixed/merged/dynamic, a breakdown per step:
 * slides wall, the rotation, the thread-time of the slowest thread summed
 * over phases (busy_max), the mean (busy_mean), and the remainder (barrier
 * and fork/join).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine/sim_internal.h"
#include "drumca/sim.h"
#include "barrier.h"
#include "fast.h"
#include "sectors.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { MAX_THREADS = 8, MAX_PHASES = 4096 };

typedef struct acc {
  double busy_max, busy_mean, slides, rotate, phases;
} acc;

/* The imbalance (max - mean busy time) of every phase of the current run,
 * for its distribution. */
enum { MAX_SAMPLES = 1 << 20 };
static double *gap;
static long n_gap;

static double busy[MAX_PHASES][MAX_THREADS];
/* per phase index and thread: summed busy time over the steps of a run */
static double busy_sum[MAX_PHASES][MAX_THREADS];
static int n_phases_seen;
static double busy_sum_best[MAX_PHASES][MAX_THREADS];

enum { MAX_SLABS = 256 };
static int time_slabs;
/* per slab: sum and sum of squares of its time, of its accepted slides,
 * and the number of calls */
static double slab_t[MAX_SLABS], slab_t2[MAX_SLABS], slab_a[MAX_SLABS],
    slab_a2[MAX_SLABS], slab_n[MAX_SLABS];

static void slab(drumca_sim *sim, int i, uint64_t n) {
  if (!time_slabs) {
    drumca_fast_sector_slides(sim->fast, sim, &sim->sectors[i], n);
    return;
  }
  const uint64_t a0 = sim->sectors[i].accepted;
  const double t0 = now();
  drumca_fast_sector_slides(sim->fast, sim, &sim->sectors[i], n);
  const double t = now() - t0;
  const double a = (double)(sim->sectors[i].accepted - a0);
  slab_t[i] += t;
  slab_t2[i] += t * t;
  slab_a[i] += a;
  slab_a2[i] += a * a;
  slab_n[i] += 1;
}

/* One step: `mode` 0 fixed, 1 merged, 2 dynamic, 3 split. */
static int step(drumca_sim *sim, int mode, acc *a) {
  const int k = sim->n_sectors;
  const long r = sim->params.r;
  const uint64_t nx = (uint64_t)sim->params.nx;
  /* The colour sequence of the 2 r half-sweeps, cut into runs. */
  int colour[MAX_PHASES], len[MAX_PHASES], nphase = 0;
  for (long h = 0; h < 2 * r; h++) {
    const int c = drumca_sector_colour(sim->t, r, h / 2, (int)(h % 2));
    if ((mode == 1 || mode == 3) && nphase > 0 && colour[nphase - 1] == c)
      len[nphase - 1]++;
    else {
      colour[nphase] = c;
      len[nphase++] = 1;
    }
  }
  for (int i = 0; i < k; i++)
    sim->sectors[i].accepted = 0;
  const int threads = sim->threads;
  double in_region = 0; /* the rotation's time in the region (split) */
  int overflowing = -1;
  const double t0 = now();
  drumca_barrier team;
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
#pragma omp single
    drumca_barrier_init(&team, omp_get_num_threads());
    const int me = omp_get_thread_num();
    for (int ph = 0; ph < nphase; ph++) {
      const double b0 = now();
      if (mode == 2) {
#pragma omp for schedule(dynamic, 1) nowait
        for (int i = colour[ph]; i < k; i += 2)
          slab(sim, i,
               (uint64_t)len[ph] * nx * (uint64_t)sim->sectors[i].width);
      } else {
#pragma omp for schedule(static) nowait
        for (int i = colour[ph]; i < k; i += 2)
          slab(sim, i,
               (uint64_t)len[ph] * nx * (uint64_t)sim->sectors[i].width);
      }
      busy[ph][me] = now() - b0;
#pragma omp barrier
    }
    if (mode == 3) {
      const double r0 = now();
      const int first = drumca_sector_rotate(sim, &team);
#pragma omp barrier
#pragma omp master
      {
        in_region = now() - r0;
        overflowing = first;
      }
    }
  }
  const double t1 = now() - in_region;
  for (int i = 0; i < k; i++)
    sim->accepted += sim->sectors[i].accepted;
  sim->attempts += drumca_sim_attempts_per_step(sim);
  drumca_error err;
  if (mode == 3 ? overflowing >= 0
                : drumca_fast_rotate(sim->fast, sim, &err) != DRUMCA_OK) {
    fprintf(stderr, "rotate: overflow\n");
    return -1;
  }
  sim->t++;
  sim->flux_steps += sim->flux != NULL;
  const double t2 = mode == 3 ? t1 + in_region : now();
  for (int ph = 0; ph < nphase; ph++) {
    double mx = 0, sum = 0;
    for (int j = 0; j < threads; j++) {
      mx = busy[ph][j] > mx ? busy[ph][j] : mx;
      sum += busy[ph][j];
    }
    a->busy_max += mx;
    a->busy_mean += sum / threads;
    for (int j = 0; j < threads; j++)
      busy_sum[ph][j] += busy[ph][j];
    if (gap != NULL && n_gap < MAX_SAMPLES)
      gap[n_gap++] = mx - sum / threads;
  }
  a->slides += t1 - t0;
  a->rotate += t2 - t1;
  a->phases += nphase;
  n_phases_seen = nphase;
  return 0;
}

static drumca_sim *make(int ny, int k, int threads) {
  drumca_params p = drumca_params_default();
  p.ny = ny;
  drumca_error err;
  drumca_sim *sim = NULL;
  if (drumca_sim_new(&p, &sim, &err) != DRUMCA_OK ||
      drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, &err)) {
    fprintf(stderr, "alloc: %s\n", err.msg);
    exit(1);
  }
  for (int t = 0; t < 50; t++)
    if (drumca_sim_step(sim, &err) != DRUMCA_OK) {
      fprintf(stderr, "step: %s\n", err.msg);
      exit(1);
    }
  if (drumca_sim_set_sectors(sim, k, threads, &err) != DRUMCA_OK) {
    fprintf(stderr, "sectors: %s\n", err.msg);
    exit(1);
  }
  return sim;
}

static int same(const drumca_sim *a, const drumca_sim *b) {
  const drumca_lattice *la = a->lat, *lb = b->lat;
  const size_t cols = (size_t)la->nx * (size_t)la->ny;
  if (memcmp(la->h, lb->h, cols * sizeof la->h[0]) != 0 ||
      memcmp(la->sigma, lb->sigma, cols * (size_t)la->nz) != 0)
    return 0;
  for (int i = 0; i < a->n_sectors; i++)
    if (memcmp(&a->sectors[i].rng, &b->sectors[i].rng,
               sizeof a->sectors[i].rng))
      return 0;
  return a->accepted == b->accepted && a->attempts == b->attempts &&
         a->t == b->t;
}

static int cmp(const void *x, const void *y) {
  const double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

int main(int argc, char **argv) {
  if (argc != 7) {
    fprintf(stderr, "usage: sector_sched NY K THREADS STEPS RUNS "
                    "lib|split|fixed|merged|dynamic|slabs|check\n");
    return 2;
  }
  const int ny = atoi(argv[1]), k = atoi(argv[2]);
  const int alternate = strcmp(argv[3], "1:2") == 0;
  const int threads = alternate ? 2 : atoi(argv[3]);
  const long steps = atol(argv[4]);
  const int runs = atoi(argv[5]);
  const char *mode = argv[6];
  drumca_error err;
  if (strcmp(mode, "check") == 0) {
    const char *names[] = {"fixed", "merged", "dynamic", "split"};
    drumca_sim *ref = make(ny, k, threads);
    for (long t = 0; t < steps; t++)
      drumca_sim_step(ref, &err);
    int bad = 0;
    for (int m = 0; m < 4; m++) {
      drumca_sim *s = make(ny, k, threads);
      acc a = {0};
      for (long t = 0; t < steps; t++)
        step(s, m, &a);
      const int ok = same(ref, s);
      bad += !ok;
      printf("check ny %d K %d threads %d steps %ld: %s %s lib\n", ny, k,
             threads, steps, names[m], ok ? "==" : "!=");
      drumca_sim_free(s);
    }
    drumca_sim_free(ref);
    return bad != 0;
  }
  time_slabs = strcmp(mode, "slabs") == 0;
  if (time_slabs && k > MAX_SLABS) {
    fprintf(stderr, "slabs: at most %d slabs\n", MAX_SLABS);
    return 2;
  }
  const int m = time_slabs                     ? 0
                : strcmp(mode, "fixed") == 0   ? 0
                : strcmp(mode, "merged") == 0  ? 1
                : strcmp(mode, "dynamic") == 0 ? 2
                : strcmp(mode, "split") == 0   ? 3
                                               : -1;
  if (alternate) {
    const int mm = time_slabs ? -1 : m;
    drumca_sim *sim = make(ny, k, 2);
    double total[2] = {0, 0}, att[2] = {0, 0};
    double ratio[64];
    for (int run = 0; run < runs && run < 64; run++) {
      double tr[2] = {0, 0}, ar[2] = {0, 0};
      for (int th = 0; th < 2; th++) {
        sim->threads = th + 1;
        acc a = {0};
        const uint64_t a0 = sim->attempts;
        const double t0 = now();
        for (long t = 0; t < steps; t++) {
          if (mm < 0)
            drumca_sim_step(sim, &err);
          else if (step(sim, mm, &a) != 0)
            return 1;
        }
        tr[th] = now() - t0;
        ar[th] = (double)(sim->attempts - a0);
        total[th] += tr[th];
        att[th] += ar[th];
      }
      ratio[run] = (tr[0] / ar[0]) / (tr[1] / ar[1]);
    }
    const int n = runs < 64 ? runs : 64;
    qsort(ratio, (size_t)n, sizeof ratio[0], cmp);
    printf("%-8s ny %6d K %3d threads 1:2: 1 thread %.2f ns/att, 2 threads "
           "%.2f ns/att, ratio of sums %.3f (per alternation: median %.3f, "
           "quartiles %.3f %.3f; %d of %ld steps)\n",
           mode, ny, k, 1e9 * total[0] / att[0], 1e9 * total[1] / att[1],
           (total[0] / att[0]) / (total[1] / att[1]), ratio[n / 2],
           ratio[n / 4], ratio[(3 * n) / 4], n, steps);
    drumca_sim_free(sim);
    return 0;
  }
  drumca_sim *sim = make(ny, k, threads);
  gap = malloc(sizeof(double) * MAX_SAMPLES);
  double gap_q[5] = {0}, gap_top = 0;
  double ns[64];
  acc best = {0};
  double best_ns = 1e300;
  for (int run = 0; run < runs && run < 64; run++) {
    acc a = {0};
    n_gap = 0;
    memset(busy_sum, 0, sizeof busy_sum);
    if (time_slabs)
      memset(slab_n, 0, sizeof slab_n), memset(slab_t, 0, sizeof slab_t),
          memset(slab_t2, 0, sizeof slab_t2), memset(slab_a, 0, sizeof slab_a),
          memset(slab_a2, 0, sizeof slab_a2);
    const uint64_t a0 = sim->attempts;
    const double t0 = now();
    for (long t = 0; t < steps; t++) {
      if (m < 0)
        drumca_sim_step(sim, &err);
      else if (step(sim, m, &a) != 0)
        return 1;
    }
    ns[run] = (now() - t0) * 1e9 / (double)(sim->attempts - a0);
    if (ns[run] < best_ns) {
      best_ns = ns[run];
      best = a;
      memcpy(busy_sum_best, busy_sum, sizeof busy_sum);
      if (gap != NULL && n_gap > 0) {
        qsort(gap, (size_t)n_gap, sizeof gap[0], cmp);
        const double qs[5] = {0.1, 0.5, 0.9, 0.99, 1.0};
        double total = 0, top = 0;
        for (long i = 0; i < n_gap; i++) {
          total += gap[i];
          if (i >= n_gap - n_gap / 100)
            top += gap[i];
        }
        for (int i = 0; i < 5; i++)
          gap_q[i] = gap[(long)(qs[i] * (double)(n_gap - 1))];
        gap_top = total > 0 ? top / total : 0;
      }
      if (time_slabs) {
        printf("run %d, per slab call (nx * width attempts): mean +- sd of "
               "its time (us) and accepted slides\n",
               run);
        for (int i = 0; i < k; i++) {
          const double n = slab_n[i], mt = slab_t[i] / n, ma = slab_a[i] / n;
          printf("  slab %3d (y %5d..%5d, colour %d): %8.2f +- %6.2f us  "
                 "%8.1f +- %6.1f accepted\n",
                 i, sim->sectors[i].y0,
                 sim->sectors[i].y0 + sim->sectors[i].width - 1, i % 2,
                 1e6 * mt, 1e6 * sqrt(slab_t2[i] / n - mt * mt), ma,
                 sqrt(slab_a2[i] / n - ma * ma));
        }
      }
    }
  }
  double sorted[64];
  memcpy(sorted, ns, sizeof(double) * (size_t)runs);
  qsort(sorted, (size_t)runs, sizeof(double), cmp);
  const double med = runs % 2 ? sorted[runs / 2]
                              : 0.5 * (sorted[runs / 2 - 1] + sorted[runs / 2]);
  printf("%-8s ny %6d K %3d threads %d: median %.2f ns/att (min %.2f max %.2f, "
         "%d runs of %ld steps)",
         mode, ny, k, threads, med, sorted[0], sorted[runs - 1], runs, steps);
  if (m >= 0) {
    const double us = 1e6 / (double)steps;
    printf("\n   fastest run, per step: slides %.1f us, rotation %.1f us, "
           "phases %.0f; busy_max %.1f us, busy_mean %.1f us, "
           "imbalance %.1f us, barrier+fork %.1f us",
           best.slides * us, best.rotate * us, best.phases / (double)steps,
           best.busy_max * us, best.busy_mean * us,
           (best.busy_max - best.busy_mean) * us,
           (best.slides - best.busy_max) * us);
    printf("\n   busy per thread (us a step): the phase after the rotation");
    for (int j = 0; j < threads; j++)
      printf(" %.1f", 1e6 * busy_sum_best[0][j] / (double)steps);
    printf(", the next");
    for (int j = 0; j < threads; j++)
      printf(" %.1f", 1e6 * busy_sum_best[1][j] / (double)steps);
    printf(", the mean of the others");
    for (int j = 0; j < threads; j++) {
      double o = 0;
      for (int ph = 2; ph < n_phases_seen; ph++)
        o += busy_sum_best[ph][j];
      printf(" %.1f", 1e6 * o / (double)steps / (n_phases_seen - 2));
    }
    if (threads > 1)
      printf("\n   imbalance per phase (us): 10%% %.2f, median %.2f, 90%% "
             "%.2f, 99%% %.2f, max %.1f; the worst 1%% of phases hold %.0f%% "
             "of it",
             1e6 * gap_q[0], 1e6 * gap_q[1], 1e6 * gap_q[2], 1e6 * gap_q[3],
             1e6 * gap_q[4], 100 * gap_top);
  }
  printf("\n");
  drumca_sim_free(sim);
  return 0;
}
