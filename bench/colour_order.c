/*
 * colour_order.c: the slab-colour contrast of the sector mode under other
 * orders of the two colours than drumca's, to find what causes it. A
 * measuring harness over the library (not part of the build; bench/
 * colour-order.sh builds it). It runs the sector mode's work on one thread,
 * slab by slab (the result does not depend on the thread count), with the
 * colour of pass p of sweep s of step t given by RULE:
 *
 *   sweep   (t r + s + p) mod 2, drumca_sector_colour as drumca runs it
 *           (used to check this harness against drumca run's outputs)
 *   fixed   p: even slabs first in every sweep (drumca before 3fc7174)
 *   step    (t + s + p) mod 2: as `sweep`, but the colour that follows the
 *           rotation alternates from step to step also when r is even
 *
 *   colour_order PRESET NY K RULE STEPS SEED
 *
 * One line per run: the seed, then, over the samples t >= STEPS / 2 taken
 * every 50 steps (drumca run's --sample-every 50 and its default
 * --average-from), odd slabs minus even slabs of the mean rho(y), of the
 * mean height, and of the mean height at each x, then the mean profile
 * h(x) (the quantities of
 * studies/2026-12-12-sector-statistics/sector_stats.py).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/sim_internal.h"
#include "drumca/observe.h"
#include "drumca/sim.h"
#include "fast.h"
#include "sectors.h"

static int colour_of(int rule, long t, long r, long s, int p) {
  if (rule == 0)
    return drumca_sector_colour(t, r, s, p);
  if (rule == 1)
    return p;
  return (int)((t + s + p) & 1);
}

static int step(drumca_sim *sim, int rule) {
  const long r = sim->params.r;
  const uint64_t nx = (uint64_t)sim->params.nx;
  for (int i = 0; i < sim->n_sectors; i++)
    sim->sectors[i].accepted = 0;
  for (long s = 0; s < r; s++)
    for (int p = 0; p < 2; p++)
      for (int i = colour_of(rule, sim->t, r, s, p); i < sim->n_sectors; i += 2)
        drumca_fast_sector_slides(sim->fast, sim, &sim->sectors[i],
                                  nx * (uint64_t)sim->sectors[i].width);
  for (int i = 0; i < sim->n_sectors; i++)
    sim->accepted += sim->sectors[i].accepted;
  sim->attempts += drumca_sim_attempts_per_step(sim);
  drumca_error err;
  if (drumca_fast_rotate(sim->fast, sim, &err) != DRUMCA_OK) {
    fprintf(stderr, "rotate: %s\n", err.msg);
    return -1;
  }
  sim->t++;
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 7) {
    fprintf(stderr,
            "usage: colour_order PRESET NY K sweep|fixed|step STEPS SEED\n");
    return 2;
  }
  drumca_params p = drumca_params_default();
  drumca_error err;
  if (drumca_params_preset(&p, argv[1], &err) != DRUMCA_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  p.ny = atoi(argv[2]);
  const int k = atoi(argv[3]);
  const int rule = strcmp(argv[4], "sweep") == 0   ? 0
                   : strcmp(argv[4], "fixed") == 0 ? 1
                   : strcmp(argv[4], "step") == 0  ? 2
                                                   : -1;
  const long steps = atol(argv[5]);
  p.seed = (uint64_t)strtoull(argv[6], NULL, 10);
  if (rule < 0)
    return 2;
  drumca_sim *sim = NULL;
  if (drumca_sim_new(&p, &sim, &err) != DRUMCA_OK ||
      drumca_sim_set_engine(sim, DRUMCA_ENGINE_FAST, &err) ||
      drumca_sim_set_sectors(sim, k, 1, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  const int nx = p.nx, ny = p.ny;
  double *rho = calloc((size_t)ny, sizeof *rho);
  double *rho_sum = calloc((size_t)ny, sizeof *rho_sum);
  double *h_sum = calloc((size_t)nx * (size_t)ny, sizeof *h_sum);
  int *odd = calloc((size_t)ny, sizeof *odd);
  if (!rho || !rho_sum || !h_sum || !odd)
    return 1;
  for (int i = 0; i < k; i++)
    for (int y = sim->sectors[i].y0;
         y < sim->sectors[i].y0 + sim->sectors[i].width; y++)
      odd[y] = i % 2;
  int samples = 0;
  for (long t = 0; t <= steps; t++) {
    if (t > 0 && step(sim, rule) != 0)
      return 1;
    if (t % 50 != 0 || t < steps / 2)
      continue;
    samples++;
    drumca_rho_y(sim->lat, rho);
    for (int y = 0; y < ny; y++)
      rho_sum[y] += rho[y];
    for (int x = 0; x < nx; x++)
      for (int y = 0; y < ny; y++)
        h_sum[x * ny + y] += sim->lat->h[drumca_col(sim->lat, x, y)];
  }
  /* odd minus even of the time means */
  double c_rho[2] = {0, 0}, c_h[2] = {0, 0}, n_c[2] = {0, 0};
  for (int y = 0; y < ny; y++) {
    double hy = 0;
    for (int x = 0; x < nx; x++)
      hy += h_sum[x * ny + y];
    c_rho[odd[y]] += rho_sum[y] / samples;
    c_h[odd[y]] += hy / samples / nx;
    n_c[odd[y]] += 1;
  }
  printf("%s %.6f %.6f", argv[6], c_rho[1] / n_c[1] - c_rho[0] / n_c[0],
         c_h[1] / n_c[1] - c_h[0] / n_c[0]);
  for (int x = 0; x < nx; x++) {
    double e = 0, o = 0;
    for (int y = 0; y < ny; y++)
      *(odd[y] ? &o : &e) += h_sum[x * ny + y] / samples;
    printf(" %.6f", o / n_c[1] - e / n_c[0]);
  }
  for (int x = 0; x < nx; x++) {
    double m = 0;
    for (int y = 0; y < ny; y++)
      m += h_sum[x * ny + y] / samples;
    printf(" %.6f", m / ny);
  }
  printf("\n");
  drumca_sim_free(sim);
  free(rho);
  free(rho_sum);
  free(h_sum);
  free(odd);
  return 0;
}
