/*
 * straightforward.c: docs/model.md's rules as a first implementation
 * would write them (see straightforward.h). Deliberately plain: one
 * function per rule, one lookup per stencil cell through the wall rules,
 * no cache, no padding, no blocking. Frictions are the rules' integers in
 * units of 1e-9, so each decision is the reference's, exactly.
 */
#include "straightforward.h"

#include <stdlib.h>
#include <string.h>

#include "drumca/lattice.h"
#include "drumca/rng.h"
#include "drumca/slide.h"
#include "engine/sim_internal.h"

struct sf_sim {
  int nx, ny, nz;
  uint8_t *sigma; /* sigma[(x ny + y) nz + z] */
  int32_t *h;     /* h[x ny + y] */
  int64_t f[5];   /* friction of the product of two species codes */
  int ex;         /* the stencil's x side */
  bool self_term, periodic;
  uint8_t x_wall, end_wall, floor;
  bool single_attempts; /* slide unit attempt: r attempts a step */
  long r;
  drumca_rng rng;
  uint64_t attempts, accepted;
};

sf_sim *sf_alloc(const drumca_sim *sim) {
  const drumca_lattice *lat = sim->lat;
  if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_RELAX)
    return NULL;
  sf_sim *s = calloc(1, sizeof *s);
  if (s == NULL)
    return NULL;
  const size_t cols = (size_t)lat->nx * (size_t)lat->ny;
  s->sigma = malloc(cols * (size_t)lat->nz);
  s->h = malloc(cols * sizeof *s->h);
  if (s->sigma == NULL || s->h == NULL) {
    sf_free(s);
    return NULL;
  }
  memcpy(s->sigma, lat->sigma, cols * (size_t)lat->nz);
  memcpy(s->h, lat->h, cols * sizeof *s->h);
  s->nx = lat->nx;
  s->ny = lat->ny;
  s->nz = lat->nz;
  memcpy(s->f, sim->rules.f_nano, sizeof s->f);
  s->ex = sim->rules.ex;
  s->self_term = sim->rules.self_term;
  s->periodic = sim->rules.periodic_y;
  s->x_wall = sim->rules.x_wall;
  s->end_wall = sim->rules.end_wall;
  s->floor = sim->rules.floor;
  s->single_attempts = sim->params.slide_unit == DRUMCA_SLIDE_UNIT_ATTEMPT;
  s->r = sim->params.r;
  s->rng = sim->rng;
  s->attempts = sim->attempts;
  s->accepted = sim->accepted;
  return s;
}

void sf_free(sf_sim *s) {
  if (s == NULL)
    return;
  free(s->sigma);
  free(s->h);
  free(s);
}

/* What the stencil sees at (x, y, z): a wall, the floor, empty space above
 * a column, or the cell. */
static uint8_t material(const sf_sim *s, int x, int y, int z) {
  if (x < 0 || x >= s->nx)
    return s->x_wall;
  if (y < 0 || y >= s->ny) {
    if (!s->periodic)
      return s->end_wall;
    y = (y + s->ny) % s->ny;
  }
  if (z < 0)
    return s->floor;
  if (z >= s->h[x * s->ny + y])
    return 0;
  return s->sigma[((size_t)x * (size_t)s->ny + (size_t)y) * (size_t)s->nz +
                  (size_t)z];
}

/* Rule 1 at column (x, y), direction (dx, dy). */
static void attempt(sf_sim *s, int x, int y, int dx, int dy) {
  const int hs = s->h[x * s->ny + y];
  if (hs == 0)
    return;
  const int tx = x + dx;
  int ty = y + dy;
  if (s->periodic)
    ty = (ty + s->ny) % s->ny;
  if (tx >= s->nx || ty < 0 || ty >= s->ny)
    return;
  const int z = hs - 1;
  const uint8_t species = material(s, x, y, z);
  int64_t friction = 0;
  for (int i = 0; i < 2; i++)
    for (int ey = -1; ey <= 1; ey++)
      for (int ez = 0; ez >= -1; ez--)
        if (s->self_term || i != 0 || ey != 0 || ez != 0)
          friction +=
              s->f[species * material(s, x + i * s->ex, y + ey, z + ez)];
  const int ht = s->h[tx * s->ny + ty];
  if ((int64_t)(hs - ht) * DRUMCA_FRICTION_SCALE <= friction)
    return;
  const size_t nz = (size_t)s->nz;
  s->sigma[((size_t)x * (size_t)s->ny + (size_t)y) * nz + (size_t)z] = 0;
  s->sigma[((size_t)tx * (size_t)s->ny + (size_t)ty) * nz + (size_t)ht] =
      species;
  s->h[x * s->ny + y] = hs - 1;
  s->h[tx * s->ny + ty] = ht + 1;
  s->accepted++;
}

/* Rule 2; false (and nothing moved) on overflow. */
static bool rotate(sf_sim *s) {
  const int half = s->nx / 2;
  for (int xl = half; xl < s->nx; xl++)
    for (int y = 0; y < s->ny; y++)
      if (s->h[xl * s->ny + y] > 0 &&
          s->h[(s->nx - 1 - xl) * s->ny + y] >= s->nz)
        return false;
  const size_t nz = (size_t)s->nz;
  for (int xl = half; xl < s->nx; xl++)
    for (int y = 0; y < s->ny; y++) {
      const int xh = s->nx - 1 - xl;
      int32_t *hl = &s->h[xl * s->ny + y], *hh = &s->h[xh * s->ny + y];
      if (*hl == 0)
        continue;
      uint8_t *low = s->sigma + ((size_t)xl * (size_t)s->ny + (size_t)y) * nz;
      uint8_t *high = s->sigma + ((size_t)xh * (size_t)s->ny + (size_t)y) * nz;
      const uint8_t bottom = low[0];
      for (int z = 0; z + 1 < *hl; z++)
        low[z] = low[z + 1];
      low[*hl - 1] = 0;
      for (int z = *hh; z > 0; z--)
        high[z] = high[z - 1];
      high[0] = bottom;
      (*hl)--;
      (*hh)++;
    }
  return true;
}

bool sf_step(sf_sim *s) {
  const uint64_t choices = 6 * (uint64_t)s->nx * (uint64_t)s->ny;
  const uint64_t n = s->single_attempts
                         ? (uint64_t)s->r
                         : (uint64_t)s->r * (uint64_t)s->nx * (uint64_t)s->ny;
  for (uint64_t i = 0; i < n; i++) {
    const uint64_t u = drumca_rng_below(&s->rng, choices);
    const uint64_t column = u / 6, d = u % 6;
    attempt(s, (int)(column / (uint64_t)s->ny), (int)(column % (uint64_t)s->ny),
            (int)(d / 3), (int)(d % 3) - 1);
  }
  s->attempts += n;
  return rotate(s);
}

const uint8_t *sf_sigma(const sf_sim *s) { return s->sigma; }
const int32_t *sf_heights(const sf_sim *s) { return s->h; }
uint64_t sf_attempts(const sf_sim *s) { return s->attempts; }
uint64_t sf_accepted(const sf_sim *s) { return s->accepted; }
