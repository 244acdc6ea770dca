/*
 * sim.c: the reference engine (see sim.h). A plain loop over Rule 1 and
 * Rule 2, kept obviously right; faster engines must match it bit for bit.
 */
#include "drumca/sim.h"

#include <stdlib.h>

#include <string.h>

#include "drumca/rotation.h"
#include "fast.h"

drumca_sim *drumca_sim_alloc(const drumca_params *p, drumca_error *err) {
  if (drumca_params_validate(p, err) != DRUMCA_OK)
    return NULL;
  drumca_sim *sim = calloc(1, sizeof *sim);
  if (sim == NULL) {
    drumca_fail(err, DRUMCA_ENOMEM, "out of memory allocating a simulation");
    return NULL;
  }
  sim->params = *p;
  sim->lat = drumca_lattice_alloc(p->nx, p->ny, p->nz, err);
  if (sim->lat == NULL) {
    free(sim);
    return NULL;
  }
  drumca_rules_init(&sim->rules, p);
  drumca_rng_seed(&sim->rng, p->seed, 0);
  drumca_lattice_init_mixed(sim->lat, drumca_params_h0(p), p->lambda, &sim->rng);
  return sim;
}

void drumca_sim_free(drumca_sim *sim) {
  if (sim == NULL)
    return;
  drumca_fast_free(sim->fast);
  drumca_lattice_free(sim->lat);
  free(sim->flux);
  free(sim);
}

const char *drumca_engine_name(drumca_engine e) {
  return e == DRUMCA_ENGINE_FAST ? "fast" : "reference";
}

drumca_status drumca_engine_parse(const char *name, drumca_engine *out,
                                  drumca_error *err) {
  if (strcmp(name, "reference") == 0)
    *out = DRUMCA_ENGINE_REFERENCE;
  else if (strcmp(name, "fast") == 0)
    *out = DRUMCA_ENGINE_FAST;
  else
    return drumca_fail(err, DRUMCA_EINVAL,
                       "engine: '%s' is not one of: fast, reference", name);
  return DRUMCA_OK;
}

drumca_status drumca_sim_set_engine(drumca_sim *sim, drumca_engine engine,
                                    drumca_error *err) {
  if (engine == DRUMCA_ENGINE_FAST && sim->fast == NULL) {
    const drumca_status st = drumca_fast_alloc(sim, &sim->fast, err);
    if (st != DRUMCA_OK)
      return st;
  }
  if (engine == DRUMCA_ENGINE_FAST)
    drumca_fast_reload(sim->fast, sim);
  sim->engine = engine;
  return DRUMCA_OK;
}

drumca_status drumca_sim_enable_flux(drumca_sim *sim, drumca_error *err) {
  if (sim->flux != NULL)
    return DRUMCA_OK;
  const size_t cols = (size_t)sim->params.nx * (size_t)sim->params.ny;
  sim->flux = calloc(4 * cols, sizeof *sim->flux);
  if (sim->flux == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory for the slide fluxes of %zu columns",
                       cols);
  return DRUMCA_OK;
}

uint64_t drumca_sim_attempts_per_step(const drumca_sim *sim) {
  const uint64_t r = (uint64_t)sim->params.r;
  if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_ATTEMPT)
    return r;
  return r * (uint64_t)sim->params.nx * (uint64_t)sim->params.ny;
}

void drumca_sim_slides(drumca_sim *sim, uint64_t n) {
  if (sim->engine == DRUMCA_ENGINE_FAST) {
    drumca_fast_slides(sim->fast, sim, n);
    return;
  }
  drumca_lattice *lat = sim->lat;
  const uint64_t ny = (uint64_t)lat->ny;
  const uint64_t choices = 6 * (uint64_t)lat->nx * ny;
  const size_t cols = (size_t)choices / 6;
  uint64_t accepted = 0;
  for (uint64_t i = 0; i < n; i++) {
    const uint64_t u = drumca_rng_below(&sim->rng, choices);
    const uint64_t col = u / 6, d = u % 6;
    const int dx = (int)(d / 3), dy = (int)(d % 3) - 1;
    drumca_slide_result res;
    if (!drumca_slide(lat, &sim->rules, (int)(col / ny), (int)(col % ny), dx,
                      dy, &res))
      continue;
    accepted++;
    if (sim->flux != NULL) {
      int64_t *sums = sim->flux + 2 * (size_t)(res.species - 1) * cols;
      sums[col] += dx;
      sums[cols + col] += dy;
    }
  }
  sim->attempts += n;
  sim->accepted += accepted;
}

drumca_status drumca_sim_step(drumca_sim *sim, drumca_error *err) {
  drumca_sim_slides(sim, drumca_sim_attempts_per_step(sim));
  const drumca_status st = sim->engine == DRUMCA_ENGINE_FAST
                               ? drumca_fast_rotate(sim->fast, sim, err)
                               : drumca_rotate(sim->lat, err);
  if (st == DRUMCA_OK) {
    sim->t++;
    sim->flux_steps += sim->flux != NULL;
  }
  return st;
}
