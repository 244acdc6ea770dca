/*
 * random_params.h: the random parameter sets the engine tests draw (every
 * option but the relax step, sizes down to 2 x 1 x 4, frictions on a grid
 * of 0.05 so that dh == F happens), shared by test_engines.c and
 * test_bench.c.
 */
#ifndef DRUMCA_TESTS_RANDOM_PARAMS_H
#define DRUMCA_TESTS_RANDOM_PARAMS_H

#include "drumca/params.h"
#include "drumca/rng.h"

static inline drumca_params random_params(drumca_rng *pick) {
  drumca_params p = drumca_params_default();
  p.nx = 2 * (1 + (int)drumca_rng_below(pick, 6));
  p.ny = 1 + (int)drumca_rng_below(pick, 12);
  p.nz = 4 + (int)drumca_rng_below(pick, 30);
  p.h0 = (int)drumca_rng_below(pick, (uint64_t)p.nz / 2 + 1);
  /* Frictions on a grid of 0.05 hit dh == F exactly now and then. */
  p.faa = 0.05 * (double)drumca_rng_below(pick, 30);
  p.fab = 0.05 * (double)drumca_rng_below(pick, 30);
  p.fbb = 0.05 * (double)drumca_rng_below(pick, 30);
  p.lambda = drumca_rng_uniform(pick);
  p.r = 1 + (long)drumca_rng_below(pick, 4);
  p.seed = drumca_rng_next(pick);
  p.end_wall = (drumca_wall)drumca_rng_below(pick, 4);
  p.x_wall = (drumca_wall)drumca_rng_below(pick, 3);
  p.floor = (drumca_wall)drumca_rng_below(pick, 3);
  p.slide_unit = (drumca_slide_unit)drumca_rng_below(pick, 2);
  p.friction_side = (drumca_friction_side)drumca_rng_below(pick, 2);
  p.self_term = drumca_rng_below(pick, 2) == 1;
  return p;
}

#endif
