/*
 * progress.c: the one-line progress report on stderr (steps/s and ETA, and
 * the observables --thermo names), redrawn at most twice a second so it
 * never costs measurable time.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>

#include "cli.h"
#include "drumca/config.h"
#include "drumca/run.h"

double cli_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_start(cli_progress *p, bool enabled, long first, long total) {
  p->enabled = enabled;
  p->first = first;
  p->total = total;
  p->start = p->last_print = cli_now();
  p->thermo = 0;
  p->run = NULL;
}

/* The observables of the run's last sample, in DRUMCA_THERMO_* order, each
 * "name value" at a fixed width so that a redrawn line does not jitter;
 * "-" before the first sample (a resumed run until its next one). The
 * sample is the one timeseries.csv holds: computing afresh here would be
 * a collective under MPI, and never the numbers the run records. */
static void print_thermo(const cli_progress *p) {
  drumca_sample s;
  const bool have = p->run != NULL && drumca_run_last_sample(p->run, &s);
  for (int i = 0; i < DRUMCA_THERMO_COUNT; i++) {
    const unsigned bit = 1u << i;
    if (!(p->thermo & bit))
      continue;
    const char *name = drumca_thermo_name(i);
    if (!have)
      fprintf(stderr, " %s -", name);
    else if (bit == DRUMCA_THERMO_BANDS)
      fprintf(stderr, " %s %3d", name, s.n_bands);
    else
      fprintf(stderr, " %s %7.4f", name,
              bit == DRUMCA_THERMO_RADIAL  ? s.radial_index
              : bit == DRUMCA_THERMO_AXIAL ? s.axial_index
              : bit == DRUMCA_THERMO_KSTAR ? s.k_star
                                           : s.surface_b_fraction);
  }
}

static void print_line(const cli_progress *p, long done, double now) {
  const double elapsed = now - p->start;
  /* The rate of this process's steps: a resumed run starts at `first`. */
  const double rate = elapsed > 0 ? (double)(done - p->first) / elapsed : 0.0;
  const double eta = rate > 0 ? (double)(p->total - done) / rate : 0.0;
  fprintf(stderr, "\rstep %ld/%ld  %.1f steps/s  ETA %02ld:%02ld:%02ld ", done,
          p->total, rate, (long)eta / 3600, ((long)eta / 60) % 60,
          (long)eta % 60);
  if (p->thermo != 0) {
    fputc('|', stderr);
    print_thermo(p);
    fputc(' ', stderr);
  }
  fflush(stderr);
}

void cli_progress_update(cli_progress *p, long done) {
  if (!p->enabled)
    return;
  const double now = cli_now();
  if (now - p->last_print < 0.5)
    return;
  p->last_print = now;
  print_line(p, done, now);
}

void cli_progress_finish(cli_progress *p, long done) {
  if (!p->enabled)
    return;
  print_line(p, done, cli_now());
  fputc('\n', stderr);
}
