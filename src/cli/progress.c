/*
 * progress.c: the one-line progress report on stderr (steps/s and ETA),
 * redrawn at most twice a second so it never costs measurable time.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>

#include "cli.h"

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
}

static void print_line(const cli_progress *p, long done, double now) {
  const double elapsed = now - p->start;
  /* The rate of this process's steps: a resumed run starts at `first`. */
  const double rate = elapsed > 0 ? (double)(done - p->first) / elapsed : 0.0;
  const double eta = rate > 0 ? (double)(p->total - done) / rate : 0.0;
  fprintf(stderr, "\rstep %ld/%ld  %.1f steps/s  ETA %02ld:%02ld:%02ld ", done,
          p->total, rate, (long)eta / 3600, ((long)eta / 60) % 60,
          (long)eta % 60);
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
