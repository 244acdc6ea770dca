/*
 * compact.c: docs/model.md's rules in a compact first implementation (see
 * compact.h). The lattice is padded: a row of x-wall columns at x = -1
 * and x = nx, a column of end wall (or, with periodic ends, a mirror of
 * the column across the seam) at y = -1 and y = ny, and a floor cell under
 * every column, so the twelve stencil cells are read with no test; the
 * heights are padded the same way, a ghost too tall to be a target.
 * Frictions are the rules' integers in units of 1e-9, so each decision is
 * the reference's, exactly.
 */
#include "compact.h"

#include <stdlib.h>
#include <string.h>

#include "drumca/lattice.h"
#include "drumca/rng.h"
#include "drumca/slide.h"
#include "engine/sim_internal.h"

#define CP_GHOST (INT32_MAX / 2)

struct cp_sim {
  int nx, ny, nz;
  size_t row;     /* ny + 2 columns a padded row */
  size_t depth;   /* nz + 1 cells a column: the floor's, then z = 0 .. */
  uint8_t *cells; /* (nx + 2) rows */
  int32_t *h;     /* padded like cells */
  int64_t f[5];   /* friction of the product of two species codes */
  int64_t far;    /* offset of the stencil's other x row: ex rows */
  bool self_term, periodic, single_attempts;
  long r;
  drumca_rng rng;
  uint64_t attempts, accepted;
};

static size_t column(const cp_sim *s, int x, int y) {
  return (size_t)(x + 1) * s->row + (size_t)(y + 1);
}

/* With periodic ends, the ghost columns across the seam copy (x, y)
 * when it is the first or last of its row. */
static void mirror(cp_sim *s, int x, int y) {
  if (!s->periodic)
    return;
  const size_t from = column(s, x, y);
  if (y == 0) {
    memcpy(s->cells + column(s, x, s->ny) * s->depth,
           s->cells + from * s->depth, s->depth);
    s->h[column(s, x, s->ny)] = s->h[from];
  }
  if (y == s->ny - 1) {
    memcpy(s->cells + column(s, x, -1) * s->depth, s->cells + from * s->depth,
           s->depth);
    s->h[column(s, x, -1)] = s->h[from];
  }
}

cp_sim *cp_alloc(const drumca_sim *sim) {
  const drumca_lattice *lat = sim->lat;
  if (sim->params.slide_unit == DRUMCA_SLIDE_UNIT_RELAX)
    return NULL;
  cp_sim *s = calloc(1, sizeof *s);
  if (s == NULL)
    return NULL;
  s->nx = lat->nx;
  s->ny = lat->ny;
  s->nz = lat->nz;
  s->row = (size_t)lat->ny + 2;
  s->depth = (size_t)lat->nz + 1;
  const size_t n = ((size_t)lat->nx + 2) * s->row;
  s->cells = malloc(n * s->depth);
  s->h = malloc(n * sizeof *s->h);
  if (s->cells == NULL || s->h == NULL) {
    cp_free(s);
    return NULL;
  }
  const drumca_rules *rules = &sim->rules;
  for (int x = -1; x <= s->nx; x++)
    for (int y = -1; y <= s->ny; y++) {
      const size_t c = column(s, x, y);
      uint8_t *cells = s->cells + c * s->depth;
      s->h[c] = CP_GHOST;
      if (x < 0 || x >= s->nx) {
        memset(cells, rules->x_wall, s->depth);
      } else if (y < 0 || y >= s->ny) {
        memset(cells, rules->end_wall, s->depth); /* periodic: mirrored */
      } else {
        cells[0] = rules->floor;
        memcpy(cells + 1, lat->sigma + drumca_col(lat, x, y) * (size_t)s->nz,
               (size_t)s->nz);
        s->h[c] = lat->h[drumca_col(lat, x, y)];
      }
    }
  memcpy(s->f, rules->f_nano, sizeof s->f);
  s->far = rules->ex * (int64_t)s->row;
  s->self_term = rules->self_term;
  s->periodic = rules->periodic_y;
  for (int x = 0; x < s->nx; x++) {
    mirror(s, x, 0);
    mirror(s, x, s->ny - 1);
  }
  s->single_attempts = sim->params.slide_unit == DRUMCA_SLIDE_UNIT_ATTEMPT;
  s->r = sim->params.r;
  s->rng = sim->rng;
  s->attempts = sim->attempts;
  s->accepted = sim->accepted;
  return s;
}

void cp_free(cp_sim *s) {
  if (s == NULL)
    return;
  free(s->cells);
  free(s->h);
  free(s);
}

/* Rule 1 at column (x, y), direction d. */
static void attempt(cp_sim *s, int x, int y, int d) {
  const size_t p = column(s, x, y);
  const int32_t hs = s->h[p];
  if (hs == 0)
    return;
  const int dx = d / 3, dy = d % 3 - 1;
  const int32_t ht = s->h[(int64_t)p + dx * (int64_t)s->row + dy];
  const size_t depth = s->depth, z = (size_t)hs; /* the top's slot */
  const uint8_t species = s->cells[p * depth + z];
  const int64_t *f = s->f;
  int64_t friction = 0;
  /* The cells z - 1 and z (slots z - 1 and z) of the six columns. */
  for (int k = -1; k <= 1; k++) {
    const uint8_t *near = s->cells + ((int64_t)p + k) * (int64_t)depth;
    const uint8_t *far = near + s->far * (int64_t)depth;
    friction += f[species * near[z - 1]] + f[species * near[z]] +
                f[species * far[z - 1]] + f[species * far[z]];
  }
  if (!s->self_term)
    friction -= f[species * species];
  if ((int64_t)(hs - ht) * DRUMCA_FRICTION_SCALE <= friction)
    return;
  const int tx = x + dx;
  int ty = y + dy;
  if (s->periodic)
    ty = (ty + s->ny) % s->ny;
  const size_t q = column(s, tx, ty);
  s->cells[p * depth + z] = 0;
  s->cells[q * depth + (size_t)ht + 1] = species;
  s->h[p] = hs - 1;
  s->h[q] = ht + 1;
  mirror(s, x, y);
  mirror(s, tx, ty);
  s->accepted++;
}

/* Rule 2; false (and nothing moved) on overflow. */
static bool rotate(cp_sim *s) {
  const int half = s->nx / 2;
  for (int xl = half; xl < s->nx; xl++)
    for (int y = 0; y < s->ny; y++)
      if (s->h[column(s, xl, y)] > 0 &&
          s->h[column(s, s->nx - 1 - xl, y)] >= s->nz)
        return false;
  for (int xl = half; xl < s->nx; xl++)
    for (int y = 0; y < s->ny; y++) {
      int32_t *hl = &s->h[column(s, xl, y)];
      int32_t *hh = &s->h[column(s, s->nx - 1 - xl, y)];
      if (*hl == 0)
        continue;
      uint8_t *low = s->cells + column(s, xl, y) * s->depth + 1;
      uint8_t *high = s->cells + column(s, s->nx - 1 - xl, y) * s->depth + 1;
      const uint8_t bottom = low[0];
      memmove(low, low + 1, (size_t)*hl - 1);
      low[*hl - 1] = 0;
      memmove(high + 1, high, (size_t)*hh);
      high[0] = bottom;
      (*hl)--;
      (*hh)++;
    }
  for (int x = 0; x < s->nx; x++) {
    mirror(s, x, 0);
    mirror(s, x, s->ny - 1);
  }
  return true;
}

bool cp_step(cp_sim *s) {
  const uint64_t ny = (uint64_t)s->ny;
  const uint64_t choices = 6 * (uint64_t)s->nx * ny;
  const uint64_t n = s->single_attempts ? (uint64_t)s->r
                                        : (uint64_t)s->r * (uint64_t)s->nx * ny;
  for (uint64_t i = 0; i < n; i++) {
    const uint64_t u = drumca_rng_below(&s->rng, choices);
    const uint64_t c = u / 6;
    attempt(s, (int)(c / ny), (int)(c % ny), (int)(u % 6));
  }
  s->attempts += n;
  return rotate(s);
}

void cp_lattice(const cp_sim *s, uint8_t *sigma, int32_t *h) {
  for (int x = 0; x < s->nx; x++)
    for (int y = 0; y < s->ny; y++) {
      const size_t c = column(s, x, y);
      const size_t out = (size_t)x * (size_t)s->ny + (size_t)y;
      memcpy(sigma + out * (size_t)s->nz, s->cells + c * s->depth + 1,
             (size_t)s->nz);
      h[out] = s->h[c];
    }
}

uint64_t cp_attempts(const cp_sim *s) { return s->attempts; }
uint64_t cp_accepted(const cp_sim *s) { return s->accepted; }
