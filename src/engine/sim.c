/*
 * sim.c: the reference engine (see sim.h). A plain loop over Rule 1 and
 * Rule 2, kept obviously right; faster engines must match it bit for bit.
 */
#include "drumca/sim.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "barrier.h"
#include "sim_internal.h"
#include "drumca/rotation.h"
#include "team.h"
#include "event.h"
#include "fast.h"
#include "sectors.h"

/* docs/sectors.md's statistics were measured with slabs of at least 4
 * slices: a rule or engine of another reach must measure them again. */
_Static_assert(DRUMCA_SECTOR_MIN_WIDTH == 4,
               "the sector width changed: rerun docs/sectors.md's checks");

/* The engine tables (at the end of this file), by engine. */
static const drumca_engine_ops reference_ops, fast_ops;
static const drumca_engine_ops *const engines[] = {
    [DRUMCA_ENGINE_REFERENCE] = &reference_ops,
    [DRUMCA_ENGINE_FAST] = &fast_ops,
    [DRUMCA_ENGINE_EVENT] = &drumca_event_ops};
#define N_ENGINES (sizeof engines / sizeof engines[0])

/* An out-of-range engine (a caller's bug) falls back to the reference, as
 * drumca_engine_name always has. */
static const drumca_engine_ops *engine_ops_of(drumca_engine e) {
  return (unsigned)e < N_ENGINES ? engines[e] : &reference_ops;
}

drumca_status drumca_sim_new_blank(const drumca_params *p, drumca_sim **out,
                                   drumca_error *err) {
  *out = NULL;
  drumca_status st = drumca_params_validate(p, err);
  if (st != DRUMCA_OK)
    return st;
  drumca_sim *sim = calloc(1, sizeof *sim);
  if (sim == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating a simulation");
  sim->params = *p;
  st = drumca_lattice_alloc(p->nx, p->ny, p->nz, &sim->lat, err);
  if (st != DRUMCA_OK) {
    free(sim);
    return st;
  }
  drumca_rules_init(&sim->rules, p);
  drumca_rng_seed(&sim->rng, p->seed, 0);
  sim->engine = DRUMCA_ENGINE_REFERENCE;
  sim->ops = &reference_ops;
  *out = sim;
  return DRUMCA_OK;
}

drumca_status drumca_sim_new(const drumca_params *p, drumca_sim **out,
                             drumca_error *err) {
  const drumca_status st = drumca_sim_new_blank(p, out, err);
  if (st == DRUMCA_OK)
    drumca_lattice_init_mixed((*out)->lat, drumca_params_h0(p), p->lambda,
                              &(*out)->rng);
  return st;
}

drumca_sim *drumca_sim_alloc_blank(const drumca_params *p, drumca_error *err) {
  drumca_sim *sim;
  (void)drumca_sim_new_blank(p, &sim, err);
  return sim;
}

drumca_sim *drumca_sim_alloc(const drumca_params *p, drumca_error *err) {
  drumca_sim *sim;
  (void)drumca_sim_new(p, &sim, err);
  return sim;
}

void drumca_sim_free(drumca_sim *sim) {
  if (sim == NULL)
    return;
  drumca_event_free(sim->event);
  drumca_fast_free(sim->fast);
  free(sim->sectors);
  free(sim->team);
  drumca_lattice_free(sim->lat);
  free(sim->flux);
  free(sim);
}

const char *drumca_engine_name(drumca_engine e) {
  return engine_ops_of(e)->name;
}

drumca_status drumca_engine_parse(const char *name, drumca_engine *out,
                                  drumca_error *err) {
  for (size_t i = 0; i < N_ENGINES; i++)
    if (strcmp(name, engines[i]->name) == 0) {
      *out = engines[i]->engine;
      return DRUMCA_OK;
    }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "engine: '%s' is not one of: fast, reference, event",
                     name);
}

drumca_status drumca_engine_validate(drumca_engine e, int k,
                                     drumca_error *err) {
  if (e == DRUMCA_ENGINE_EVENT && k > 0)
    return drumca_fail(
        err, DRUMCA_EINVAL,
        "engine = event runs serially, not with sectors = %d (its skip over "
        "rejected attempts needs the whole drum's set of possible moves); "
        "use --engine fast with --sectors, or --engine event without",
        k);
  return DRUMCA_OK;
}

drumca_status drumca_sim_set_engine(drumca_sim *sim, drumca_engine engine,
                                    drumca_error *err) {
  const drumca_engine_ops *ops = engine_ops_of(engine);
  drumca_status st = drumca_engine_validate(engine, sim->n_sectors, err);
  if (st != DRUMCA_OK)
    return st;
  st = ops->prime(sim, err);
  if (st != DRUMCA_OK)
    return st;
  sim->engine = engine;
  sim->ops = ops;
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
  const uint64_t sweep = (uint64_t)sim->params.nx * (uint64_t)sim->params.ny;
  if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_ATTEMPT)
    return r;
  if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_RELAX)
    return (uint64_t)sim->params.relax_cap * sweep;
  return r * sweep;
}

/* Rule 1 at (x, y) in direction d of the draw protocol, with the flux
 * sums; returns 1 when the particle moved. */
static uint64_t reference_attempt(drumca_sim *sim, int x, int y, uint64_t d) {
  const int dx = (int)(d / 3), dy = (int)(d % 3) - 1;
  drumca_slide_result res;
  if (!drumca_slide(sim->lat, &sim->rules, x, y, dx, dy, &res))
    return 0;
  if (sim->flux != NULL) {
    const size_t cols = (size_t)sim->lat->nx * (size_t)sim->lat->ny;
    const size_t col = drumca_col(sim->lat, x, y);
    int64_t *sums = sim->flux + 2 * (size_t)(res.species - 1) * cols;
    sums[col] += dx;
    sums[cols + col] += dy;
  }
  return 1;
}

void drumca_sim_slides(drumca_sim *sim, uint64_t n) {
  sim->ops->slides(sim, n);
}

static void reference_slides(drumca_sim *sim, uint64_t n) {
  const uint64_t ny = (uint64_t)sim->lat->ny;
  const uint64_t choices = 6 * (uint64_t)sim->lat->nx * ny;
  uint64_t accepted = 0;
  for (uint64_t i = 0; i < n; i++) {
    const uint64_t u = drumca_rng_below(&sim->rng, choices);
    const uint64_t col = u / 6;
    accepted += reference_attempt(sim, (int)(col / ny), (int)(col % ny), u % 6);
  }
  sim->attempts += n;
  sim->accepted += accepted;
}

bool drumca_sim_can_slide(drumca_sim *sim) { return sim->ops->can_slide(sim); }

static bool reference_can_slide(drumca_sim *sim) {
  for (int x = 0; x < sim->lat->nx; x++)
    for (int y = 0; y < sim->lat->ny; y++)
      if (drumca_slide_possible(sim->lat, &sim->rules, x, y))
        return true;
  return false;
}

/* The test comes before each sweep, so a step that finds the lattice at
 * rest draws nothing. */
int drumca_sim_relax(drumca_sim *sim) {
  const uint64_t sweep = (uint64_t)sim->lat->nx * (uint64_t)sim->lat->ny;
  int k = 0;
  for (; k < sim->params.relax_cap && drumca_sim_can_slide(sim); k++)
    drumca_sim_slides(sim, sweep);
  return k;
}

/* ---------------------------------------------------------- sector mode -- */

void drumca_reference_sector_slides(drumca_sim *sim, drumca_sector *sec,
                                    uint64_t n) {
  const uint64_t width = (uint64_t)sec->width;
  const uint64_t choices = 6 * (uint64_t)sim->lat->nx * width;
  uint64_t accepted = 0;
  for (uint64_t i = 0; i < n; i++) {
    const uint64_t u = drumca_rng_below(&sec->rng, choices);
    const uint64_t local = u / 6;
    accepted += reference_attempt(sim, (int)(local / width),
                                  sec->y0 + (int)(local % width), u % 6);
  }
  sec->accepted += accepted;
}

drumca_status drumca_sectors_validate(const drumca_params *p, int k,
                                      int threads, drumca_error *err) {
  const int ny = p->ny;
  if (k < 0)
    return drumca_fail(err, DRUMCA_EINVAL, "sectors = %d is negative", k);
  if (threads < 0)
    return drumca_fail(err, DRUMCA_EINVAL, "threads = %d is negative", threads);
  if (k > 0 && ny / k < DRUMCA_SECTOR_MIN_WIDTH)
    return drumca_fail(
        err, DRUMCA_EINVAL,
        "sectors = %d would cut ny = %d into slabs narrower than "
        "%d cells (a slide reaches %d cells along y); use at "
        "most %d sectors",
        k, ny, DRUMCA_SECTOR_MIN_WIDTH, DRUMCA_ENGINE_WRITE_REACH,
        ny / DRUMCA_SECTOR_MIN_WIDTH);
  if (k > 1 && k % 2 != 0 && p->end_wall == DRUMCA_WALL_PERIODIC)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "sectors = %d is odd: with periodic ends the last slab "
                       "touches the first, so the number must be even",
                       k);
  if (k > 0 && p->slide_unit == DRUMCA_SLIDE_UNIT_RELAX)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "sectors need slide-unit = sweep, not relax (relax "
                       "stops when no slide is possible anywhere in the "
                       "drum, a test the slabs cannot share out)");
  if (k > 0 && p->slide_unit != DRUMCA_SLIDE_UNIT_SWEEP)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "sectors need slide-unit = sweep (a sweep is what the "
                       "slabs share out)");
  return DRUMCA_OK;
}

drumca_status drumca_sim_set_sectors(drumca_sim *sim, int k, int threads,
                                     drumca_error *err) {
  const int ny = sim->params.ny;
  if (threads < 1)
    return drumca_fail(err, DRUMCA_EINVAL, "threads = %d must be >= 1",
                       threads);
  drumca_status st = drumca_sectors_validate(&sim->params, k, threads, err);
  if (st == DRUMCA_OK)
    st = drumca_engine_validate(sim->engine, k, err);
  if (st != DRUMCA_OK)
    return st;
  drumca_sector *sectors = NULL;
  if (k > 0) {
    sectors = calloc((size_t)k, sizeof *sectors);
    if (sectors == NULL)
      return drumca_fail(err, DRUMCA_ENOMEM, "out of memory for %d sectors", k);
  }
  for (int i = 0; i < k; i++) {
    /* Near-equal widths: slab i is [i ny / k, (i + 1) ny / k). */
    const int y0 = (int)((int64_t)i * ny / k);
    const int y1 = (int)((int64_t)(i + 1) * ny / k);
    sectors[i].y0 = y0;
    sectors[i].width = y1 - y0;
    sectors[i].width_inverse = UINT64_MAX / (uint64_t)(y1 - y0);
    drumca_rng_seed(&sectors[i].rng, sim->params.seed, (uint64_t)i + 1);
  }
  drumca_team *team = NULL;
  if (k > 0 && (team = malloc(sizeof *team)) == NULL) {
    free(sectors);
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory for %d sectors", k);
  }
  if (team != NULL)
    drumca_team_init(team, threads, 1);
  free(sim->sectors);
  free(sim->team);
  sim->sectors = sectors;
  sim->team = team;
  sim->n_sectors = k;
  sim->threads = threads;
  return DRUMCA_OK;
}

int drumca_sector_rotate(drumca_sim *sim, drumca_barrier *team) {
  const int k = sim->n_sectors;
  const drumca_engine_ops *ops = sim->ops;
  drumca_sector *sectors = sim->sectors;
  int lo = 0, hi = k;
  if (team != NULL)
    drumca_team_share(k, omp_get_thread_num(), team->n, &lo, &hi);
  for (int i = lo; i < hi; i++) {
    drumca_sector *sec = &sectors[i];
    sec->overflow_x = -1;
    if (!drumca_rotation_overflow(sim->lat, sec->y0, sec->y0 + sec->width,
                                  &sec->overflow_x, &sec->overflow_y))
      ops->rotate_forget(sim, sec->y0, sec->y0 + sec->width);
  }
  if (team != NULL)
    drumca_barrier_wait(team);
  /* After the barrier every thread finds the same first slab. */
  for (int i = 0; i < k; i++)
    if (sectors[i].overflow_x >= 0)
      return i;
  for (int i = lo; i < hi; i++) {
    const int y_lo = sectors[i].y0, y_hi = y_lo + sectors[i].width;
    ops->rotate_slices(sim, y_lo, y_hi);
  }
  return -1;
}

/* One step in the sector mode: r sweeps of slides, each one colour of slabs
 * at once and then the other (drumca_sector_colour), then the rotation
 * (drumca_sector_rotate), all in one parallel region whose threads meet at
 * the team's own barrier (barrier.h).
 *
 * Passes follow one another in runs of one colour (the colours take turns
 * going first, so the second pass of a sweep and the first of the next
 * share theirs); in a run each slab makes the run's attempts in one call:
 * the same moves as pass by pass, since slabs of one colour never
 * interact, with one barrier a run instead of one a pass (31 instead of 60
 * a step at r = 30, docs/notes/2026-12-12-engine-speed.md). Which thread
 * takes which slab never changes a result. */
static drumca_status sector_step(drumca_sim *sim, drumca_error *err) {
  const int k = sim->n_sectors;
  const long sweeps = sim->params.r, passes = 2 * sweeps;
  const uint64_t nx = (uint64_t)sim->params.nx;
  const drumca_engine_ops *ops = sim->ops;
  drumca_sector *sectors = sim->sectors;
  int overflowing = -1;
  drumca_barrier team;
  for (int i = 0; i < k; i++)
    sectors[i].accepted = 0;
  /* The team's size follows the machine (team.h); the result does not. */
  const int threads = drumca_team_size(sim->team);
  const double started = omp_get_wtime();
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    /* The team may be smaller than asked for; its size is the barrier's. */
#pragma omp single
    drumca_barrier_init(&team, omp_get_num_threads());
    const int me = omp_get_thread_num();
    for (long h = 0; h < passes;) {
      const int colour =
          drumca_sector_colour(sim->t, sweeps, h / 2, (int)(h % 2));
      const long run = drumca_sector_run(sim->t, sweeps, h);
      int lo, hi;
      drumca_team_share((k - colour + 1) / 2, me, team.n, &lo, &hi);
      for (int j = lo; j < hi; j++) {
        drumca_sector *sec = &sectors[colour + 2 * j];
        const uint64_t n = (uint64_t)run * nx * (uint64_t)sec->width;
        ops->sector_slides(sim, sec, n);
      }
      drumca_barrier_wait(&team);
      h += run;
    }
    const int first = drumca_sector_rotate(sim, &team);
#pragma omp master
    overflowing = first;
  }
  drumca_team_record(sim->team, omp_get_wtime() - started);
  for (int i = 0; i < k; i++)
    sim->accepted += sectors[i].accepted;
  sim->attempts += drumca_sim_attempts_per_step(sim);
  if (overflowing >= 0)
    return drumca_rotation_overflow_error(err, sectors[overflowing].overflow_x,
                                          sectors[overflowing].overflow_y,
                                          sim->params.nz);
  return DRUMCA_OK;
}

drumca_status drumca_sim_step(drumca_sim *sim, drumca_error *err) {
  drumca_status st;
  const uint64_t attempts_before = sim->attempts;
  if (sim->n_sectors > 0) {
    st = sector_step(sim, err);
  } else {
    if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_RELAX)
      (void)drumca_sim_relax(sim);
    else
      drumca_sim_slides(sim, drumca_sim_attempts_per_step(sim));
    st = sim->ops->rotate(sim, err);
  }
  sim->step_attempts = sim->attempts - attempts_before;
  if (st == DRUMCA_OK) {
    sim->t++;
    sim->flux_steps += sim->flux != NULL;
  }
  return st;
}

/* ------------------------------------------------------------ queries -- */

const drumca_lattice *drumca_sim_lattice(const drumca_sim *sim) {
  return sim->lat;
}
const drumca_params *drumca_sim_params(const drumca_sim *sim) {
  return &sim->params;
}
long drumca_sim_t(const drumca_sim *sim) { return sim->t; }
uint64_t drumca_sim_attempts(const drumca_sim *sim) { return sim->attempts; }
uint64_t drumca_sim_accepted(const drumca_sim *sim) { return sim->accepted; }
const int64_t *drumca_sim_flux(const drumca_sim *sim, long *steps) {
  *steps = sim->flux != NULL ? sim->flux_steps : 0;
  return sim->flux;
}
drumca_engine drumca_sim_engine(const drumca_sim *sim) { return sim->engine; }
int drumca_sim_sectors(const drumca_sim *sim) { return sim->n_sectors; }

/* ------------------------------------------------------ engine tables -- */

static drumca_status reference_prime(drumca_sim *sim, drumca_error *err) {
  (void)sim;
  (void)err;
  return DRUMCA_OK;
}

static drumca_status reference_rotate(drumca_sim *sim, drumca_error *err) {
  return drumca_rotate(sim->lat, err);
}

/* The reference keeps nothing of the lattice: nothing goes stale. */
static void reference_forget(drumca_sim *sim, int y_lo, int y_hi) {
  (void)sim;
  (void)y_lo;
  (void)y_hi;
}

static void reference_rotate_slices(drumca_sim *sim, int y_lo, int y_hi) {
  drumca_rotate_slices(sim->lat, y_lo, y_hi);
}

static const drumca_engine_ops reference_ops = {
    .engine = DRUMCA_ENGINE_REFERENCE,
    .name = "reference",
    .prime = reference_prime,
    .slides = reference_slides,
    .sector_slides = drumca_reference_sector_slides,
    .can_slide = reference_can_slide,
    .rotate = reference_rotate,
    .rotate_forget = reference_forget,
    .rotate_slices = reference_rotate_slices,
    .reload_columns = reference_forget,
};

/* The fast engine's entries (fast.h) take its workspace first. */

/* The workspace is made once, then re-read: the lattice may have changed
 * under the reference since. */
static drumca_status fast_prime(drumca_sim *sim, drumca_error *err) {
  if (sim->fast == NULL) {
    const drumca_status st = drumca_fast_alloc(sim, &sim->fast, err);
    if (st != DRUMCA_OK)
      return st;
  }
  drumca_fast_reload(sim->fast, sim);
  return DRUMCA_OK;
}
static void fast_slides(drumca_sim *sim, uint64_t n) {
  drumca_fast_slides(sim->fast, sim, n);
}

static void fast_sector_slides(drumca_sim *sim, drumca_sector *sec,
                               uint64_t n) {
  drumca_fast_sector_slides(sim->fast, sim, sec, n);
}

static bool fast_can_slide(drumca_sim *sim) {
  return drumca_fast_can_slide(sim->fast, sim);
}

static drumca_status fast_rotate(drumca_sim *sim, drumca_error *err) {
  return drumca_fast_rotate(sim->fast, sim, err);
}

static void fast_rotate_forget(drumca_sim *sim, int y_lo, int y_hi) {
  drumca_fast_rotate_forget(sim->fast, sim, y_lo, y_hi);
}

static void fast_rotate_slices(drumca_sim *sim, int y_lo, int y_hi) {
  drumca_fast_rotate_slices(sim->fast, sim, y_lo, y_hi);
}

static void fast_reload_columns(drumca_sim *sim, int y_lo, int y_hi) {
  drumca_fast_reload_columns(sim->fast, sim, y_lo, y_hi);
}

static const drumca_engine_ops fast_ops = {
    .engine = DRUMCA_ENGINE_FAST,
    .name = "fast",
    .prime = fast_prime,
    .slides = fast_slides,
    .sector_slides = fast_sector_slides,
    .can_slide = fast_can_slide,
    .rotate = fast_rotate,
    .rotate_forget = fast_rotate_forget,
    .rotate_slices = fast_rotate_slices,
    .reload_columns = fast_reload_columns,
};
