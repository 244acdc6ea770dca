/*
 * attempt_floor.c: the cost of what every slide attempt must do under the
 * draw protocol (sim.h), with nothing else: the floor below which no engine
 * that keeps the protocol can go. A measuring harness, not part of the
 * build; bench/attempt-floor.sh builds and runs it.
 *
 *   attempt_floor [N [NY [LEVEL]]]   (N attempts a level, default 3e8;
 *                                     NY 1024; LEVEL one level only, for
 *                                     valgrind --tool=callgrind)
 *
 * Levels, each adding to the one before:
 *   next      one xoshiro256** output (drumca_rng_next), summed
 *   below     drumca_rng_below(6 nx ny): the 128-bit multiply, the rare
 *             rejection test
 *   split     column u / 6, x = column / ny (multiply-high by the inverse,
 *             one correction, as fast.c does), y, direction u % 6
 *   decide    the two height loads of a fast_cell-like padded array of
 *             10 x NY (int16 height, uint16 threshold), the threshold load
 *             and the compare fast.c makes; the thresholds are set so that
 *             no attempt is accepted (the floor: nothing to move)
 * It prints ns per attempt (median of 5 repetitions) for each level.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "drumca/rng.h"

typedef struct cell {
  int16_t h;
  uint16_t thr;
} cell;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline uint64_t divide(uint64_t q, uint64_t w, uint64_t inverse) {
  __extension__ typedef unsigned __int128 u128;
  uint64_t x = (uint64_t)(((u128)q * inverse) >> 64);
  return x + ((x + 1) * w <= q);
}

static volatile uint64_t sink;

static double level(int which, uint64_t n, int nx, int ny, const cell *cells,
                    const int64_t off[6]) {
  drumca_rng rng;
  drumca_rng_seed(&rng, 1, 0);
  const uint64_t choices = 6 * (uint64_t)nx * (uint64_t)ny;
  const uint64_t inv = UINT64_MAX / (uint64_t)ny;
  const size_t stride = (size_t)ny + 2;
  uint64_t acc = 0;
  const double t0 = now();
  switch (which) {
  case 0:
    for (uint64_t i = 0; i < n; i++)
      acc += drumca_rng_next(&rng);
    break;
  case 1:
    for (uint64_t i = 0; i < n; i++)
      acc += drumca_rng_below(&rng, choices);
    break;
  case 2:
    for (uint64_t i = 0; i < n; i++) {
      const uint64_t u = drumca_rng_below(&rng, choices);
      const uint64_t col = u / 6;
      const uint64_t x = divide(col, (uint64_t)ny, inv);
      acc += x * 7 + (col - x * (uint64_t)ny) + (u - 6 * col);
    }
    break;
  default:
    for (uint64_t i = 0; i < n; i++) {
      const uint64_t u = drumca_rng_below(&rng, choices);
      const uint64_t col = u / 6;
      const uint64_t x = divide(col, (uint64_t)ny, inv);
      const size_t p = (x + 1) * stride + (col - x * (uint64_t)ny) + 1;
      const int32_t dh = cells[p].h - cells[(int64_t)p + off[u - 6 * col]].h;
      acc += dh >= (int32_t)cells[p].thr;
    }
    break;
  }
  const double t = now() - t0;
  sink = acc;
  return t * 1e9 / (double)n;
}

static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  const uint64_t n = argc > 1 ? (uint64_t)atof(argv[1]) : 300000000u;
  const int ny = argc > 2 ? atoi(argv[2]) : 1024, nx = 10;
  const size_t stride = (size_t)ny + 2;
  cell *cells = calloc((size_t)(nx + 2) * stride, sizeof *cells);
  if (cells == NULL)
    return 1;
  drumca_rng r;
  drumca_rng_seed(&r, 7, 0);
  for (size_t i = 0; i < (size_t)(nx + 2) * stride; i++) {
    cells[i].h = (int16_t)drumca_rng_below(&r, 40);
    cells[i].thr = 100; /* above every dh: nothing is accepted */
  }
  int64_t off[6];
  for (int d = 0; d < 6; d++)
    off[d] = (d / 3) * (int64_t)stride + (d % 3) - 1;
  const char *names[] = {"next", "below", "split", "decide"};
  printf("attempt floor, 10 x %d, %.3g attempts a level, median of 5:\n", ny,
         (double)n);
  for (int w = 0; w < 4; w++) {
    if (argc > 3 && strcmp(argv[3], names[w]) != 0)
      continue;
    double t[5];
    for (int k = 0; k < 5; k++)
      t[k] = level(w, n, nx, ny, cells, off);
    qsort(t, 5, sizeof t[0], cmp);
    printf("  %-7s %6.2f ns/attempt (min %.2f max %.2f)\n", names[w], t[2],
           t[0], t[4]);
  }
  free(cells);
  return 0;
}
