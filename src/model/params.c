/*
 * params.c: defaults, validation and option names of the model parameters
 * (see params.h and docs/model.md, "Parameters").
 */
#include "drumca/params.h"

#include <math.h>
#include <string.h>

/* The largest size accepted along any axis; keeps index arithmetic far from
 * overflow. Whether the whole lattice fits in memory is the allocator's
 * question (lattice.h). */
#define DRUMCA_AXIS_MAX (1 << 30)

/* The literal reading of the open choices (docs/model.md, "The open
 * choices"), at the printed r. */
static void literal_reading(drumca_params *p) {
  p->h0 = -1;
  p->fill = DRUMCA_LITERAL_FILL;
  p->r = DRUMCA_PRINTED_R;
  p->end_wall = DRUMCA_WALL_B;
  p->x_wall = DRUMCA_WALL_EMPTY;
  p->floor = DRUMCA_WALL_EMPTY;
  p->slide_unit = DRUMCA_SLIDE_UNIT_SWEEP;
  p->friction_side = DRUMCA_FRICTION_UPHILL;
  p->self_term = true;
}

/* drumca's default: the literal reading but for the study's choices
 * (docs/interpretation.md) and the score's (docs/criteria.md, V2.9). */
static void default_reading(drumca_params *p) {
  literal_reading(p);
  p->fill = DRUMCA_DEFAULT_FILL;
  p->friction_side = DRUMCA_DEFAULT_FRICTION_SIDE;
  p->r = DRUMCA_DEFAULT_R;
  p->end_wall = DRUMCA_DEFAULT_END_WALL;
  p->x_wall = DRUMCA_DEFAULT_X_WALL;
  p->floor = DRUMCA_DEFAULT_FLOOR;
}

/* The default but for the paper's printed r and walls: the reading the
 * score of docs/criteria.md calls P, kept a flag away whatever it picks. */
static void printed_reading(drumca_params *p) {
  default_reading(p);
  p->r = DRUMCA_PRINTED_R;
  p->end_wall = DRUMCA_WALL_B;
  p->x_wall = DRUMCA_WALL_EMPTY;
  p->floor = DRUMCA_WALL_EMPTY;
}

static const struct {
  const char *name;
  void (*set)(drumca_params *p);
} presets[] = {{"default", default_reading},
               {"printed", printed_reading},
               {"literal", literal_reading}};

const char *drumca_params_preset_name(size_t i) {
  return i < sizeof presets / sizeof presets[0] ? presets[i].name : NULL;
}

drumca_status drumca_params_preset(drumca_params *p, const char *name,
                                   drumca_error *err) {
  for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
    if (strcmp(name, presets[i].name) == 0) {
      presets[i].set(p);
      return DRUMCA_OK;
    }
  }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "preset: '%s' is not one of: default, printed, literal",
                     name);
}

drumca_params drumca_params_default(void) {
  drumca_params p;
  memset(&p, 0, sizeof p);
  p.nx = 10;
  p.ny = 200;
  p.nz = 40;
  p.faa = 0.4;
  p.fab = 0.44;
  p.fbb = 1.0;
  p.lambda = 0.5;
  p.seed = 1;
  p.relax_cap = DRUMCA_DEFAULT_RELAX_CAP;
  default_reading(&p);
  return p;
}

int drumca_params_h0(const drumca_params *p) {
  if (p->h0 >= 0)
    return p->h0;
  return (int)lround(p->fill * p->nz);
}

static drumca_status check_friction(const char *name, double f,
                                    drumca_error *err) {
  if (!isfinite(f) || f < 0.0 || f > DRUMCA_FRICTION_MAX)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "%s = %g is out of range: a friction must be in [0, %g]",
                       name, f, DRUMCA_FRICTION_MAX);
  return DRUMCA_OK;
}

drumca_status drumca_params_validate(const drumca_params *p,
                                     drumca_error *err) {
  if (p->nx < 2 || p->nx > DRUMCA_AXIS_MAX)
    return drumca_fail(err, DRUMCA_EINVAL, "nx = %d is out of range [2, %d]",
                       p->nx, DRUMCA_AXIS_MAX);
  if (p->nx % 2 != 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "nx = %d is odd: the rotation splits the box at nx/2, "
                       "so nx must be even",
                       p->nx);
  if (p->ny < 1 || p->ny > DRUMCA_AXIS_MAX)
    return drumca_fail(err, DRUMCA_EINVAL, "ny = %d is out of range [1, %d]",
                       p->ny, DRUMCA_AXIS_MAX);
  if (p->nz < 1 || p->nz > DRUMCA_AXIS_MAX)
    return drumca_fail(err, DRUMCA_EINVAL, "nz = %d is out of range [1, %d]",
                       p->nz, DRUMCA_AXIS_MAX);
  if (p->h0 < 0 && (!isfinite(p->fill) || p->fill < 0.0 || p->fill > 1.0))
    return drumca_fail(err, DRUMCA_EINVAL, "fill = %g is out of range [0, 1]",
                       p->fill);
  const int h0 = drumca_params_h0(p);
  if (h0 > p->nz)
    return drumca_fail(err, DRUMCA_EINVAL, "h0 = %d is larger than nz = %d", h0,
                       p->nz);
  drumca_status st;
  if ((st = check_friction("faa", p->faa, err)) != DRUMCA_OK ||
      (st = check_friction("fab", p->fab, err)) != DRUMCA_OK ||
      (st = check_friction("fbb", p->fbb, err)) != DRUMCA_OK)
    return st;
  if (p->r < 1)
    return drumca_fail(err, DRUMCA_EINVAL, "r = %ld is out of range: r >= 1",
                       p->r);
  /* The attempts of one step, r * nx * ny, are counted in 64 bits; keep
   * them (and a run's total) far from wrapping. */
  if ((double)p->r * (double)p->nx * (double)p->ny > 0x1p52)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "r = %ld is too large: r * nx * ny = %.3g slide "
                       "attempts a step (at most 2^52)",
                       p->r, (double)p->r * (double)p->nx * (double)p->ny);
  if (p->relax_cap < 1)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "relax-cap = %d is out of range: relax-cap >= 1",
                       p->relax_cap);
  /* With slide-unit = relax a step makes up to relax-cap sweeps: the same
   * bound as r * nx * ny above. */
  if (p->slide_unit == DRUMCA_SLIDE_UNIT_RELAX &&
      (double)p->relax_cap * (double)p->nx * (double)p->ny > 0x1p52)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "relax-cap = %d is too large: relax-cap * nx * ny = "
                       "%.3g slide attempts a step at most (at most 2^52)",
                       p->relax_cap,
                       (double)p->relax_cap * (double)p->nx * (double)p->ny);
  if (!isfinite(p->lambda) || p->lambda < 0.0 || p->lambda > 1.0)
    return drumca_fail(err, DRUMCA_EINVAL, "lambda = %g is out of range [0, 1]",
                       p->lambda);
  if (p->end_wall > DRUMCA_WALL_PERIODIC)
    return drumca_fail(err, DRUMCA_EINVAL, "end-wall has an unknown value");
  if (p->x_wall > DRUMCA_WALL_B || p->floor > DRUMCA_WALL_B)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "x-wall and floor must be empty, A or B");
  if (p->slide_unit > DRUMCA_SLIDE_UNIT_RELAX ||
      p->friction_side > DRUMCA_FRICTION_DOWNHILL)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "slide-unit or friction-side has an unknown value");
  return DRUMCA_OK;
}

/* ---------------------------------------------------------------- names -- */

static const char *const wall_names[] = {"empty", "A", "B", "periodic"};
static const char *const slide_unit_names[] = {"sweep", "attempt", "relax"};
static const char *const friction_side_names[] = {"uphill", "downhill"};

const char *drumca_wall_name(drumca_wall w) {
  return (unsigned)w < 4 ? wall_names[w] : "?";
}

const char *drumca_slide_unit_name(drumca_slide_unit u) {
  return (unsigned)u < 3 ? slide_unit_names[u] : "?";
}

const char *drumca_friction_side_name(drumca_friction_side s) {
  return (unsigned)s < 2 ? friction_side_names[s] : "?";
}

/* Wall names are matched without regard to case: "b" and "B" are one. */
static bool same_name_ignoring_case(const char *a, const char *b) {
  for (; *a && *b; a++, b++) {
    const char ca = (*a >= 'A' && *a <= 'Z') ? (char)(*a - 'A' + 'a') : *a;
    const char cb = (*b >= 'A' && *b <= 'Z') ? (char)(*b - 'A' + 'a') : *b;
    if (ca != cb)
      return false;
  }
  return *a == *b;
}

drumca_status drumca_wall_parse(const char *name, bool allow_periodic,
                                drumca_wall *out, drumca_error *err) {
  const unsigned n = allow_periodic ? 4u : 3u;
  for (unsigned i = 0; i < n; i++) {
    if (same_name_ignoring_case(name, wall_names[i])) {
      *out = (drumca_wall)i;
      return DRUMCA_OK;
    }
  }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "'%s' is not one of: B, A, empty%s (any case)", name,
                     allow_periodic ? ", periodic" : "");
}

drumca_status drumca_slide_unit_parse(const char *name, drumca_slide_unit *out,
                                      drumca_error *err) {
  for (unsigned i = 0; i < 3; i++) {
    if (strcmp(name, slide_unit_names[i]) == 0) {
      *out = (drumca_slide_unit)i;
      return DRUMCA_OK;
    }
  }
  return drumca_fail(err, DRUMCA_EINVAL,
                     "'%s' is not one of: sweep, attempt, relax", name);
}

drumca_status drumca_friction_side_parse(const char *name,
                                         drumca_friction_side *out,
                                         drumca_error *err) {
  for (unsigned i = 0; i < 2; i++) {
    if (strcmp(name, friction_side_names[i]) == 0) {
      *out = (drumca_friction_side)i;
      return DRUMCA_OK;
    }
  }
  return drumca_fail(err, DRUMCA_EINVAL, "'%s' is not one of: uphill, downhill",
                     name);
}
