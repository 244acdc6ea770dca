/*
 * params.h: the model's parameters, with the defaults and ranges of
 * docs/model.md ("Parameters").
 *
 * Invariant: a drumca_params that passed drumca_params_validate describes a
 * runnable model: even nx >= 2, ny >= 1, nz >= 1, a fill that fits, frictions
 * that are finite and non-negative, 0 <= lambda <= 1, r >= 1,
 * relax-cap >= 1.
 */
#ifndef DRUMCA_PARAMS_H
#define DRUMCA_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a cell outside the box holds, as seen by the friction sum. The values
 * of A and B equal their sigma codes. PERIODIC is only valid for end-wall. */
typedef enum drumca_wall {
  DRUMCA_WALL_EMPTY = 0,
  DRUMCA_WALL_A = 1,
  DRUMCA_WALL_B = 2,
  DRUMCA_WALL_PERIODIC = 3
} drumca_wall;

typedef enum drumca_slide_unit {
  DRUMCA_SLIDE_UNIT_SWEEP = 0,   /* r sweeps of Nx*Ny attempts per step */
  DRUMCA_SLIDE_UNIT_ATTEMPT = 1, /* r single attempts per step (literal) */
  DRUMCA_SLIDE_UNIT_RELAX = 2    /* sweeps until no slide is possible, at
                                    most relax_cap of them; r unused */
} drumca_slide_unit;

typedef enum drumca_friction_side {
  DRUMCA_FRICTION_UPHILL = 0,  /* ex in {0,-1}, as printed */
  DRUMCA_FRICTION_DOWNHILL = 1 /* ex in {0,+1} */
} drumca_friction_side;

/* The fill of the literal reading and drumca's default reading, and the
 * default's friction side (h0 = round(fill * nz)); docs/interpretation.md
 * says how they were chosen. */
#define DRUMCA_LITERAL_FILL 0.3
#define DRUMCA_DEFAULT_FILL 0.4
#define DRUMCA_DEFAULT_FRICTION_SIDE DRUMCA_FRICTION_DOWNHILL

/* The paper's printed time unit, which the presets "literal" and "printed"
 * keep. */
#define DRUMCA_PRINTED_R 30
/* The time unit and the walls of drumca's default reading: the reading
 * that docs/criteria.md's score (version 2, V2.9) picks among r = 30 or
 * 100 and B at the end walls or at every wall. drumca_params_default and
 * the preset "default" read them, and nothing else names them. */
#define DRUMCA_DEFAULT_R 100
#define DRUMCA_DEFAULT_END_WALL DRUMCA_WALL_B
#define DRUMCA_DEFAULT_X_WALL DRUMCA_WALL_B
#define DRUMCA_DEFAULT_FLOOR DRUMCA_WALL_B

/* The default and the largest relax-cap: the most sweeps one step of
 * slide-unit = relax makes before it rotates anyway (docs/model.md, Rule 3,
 * says why 1000). */
#define DRUMCA_DEFAULT_RELAX_CAP 1000
#define DRUMCA_RELAX_CAP_MAX 2147483647

/* Largest accepted friction value; 12 of them in nano-units fit in int64. */
#define DRUMCA_FRICTION_MAX 1.0e6
/* Frictions are compared in units of 1e-9 (see slide.h). */
#define DRUMCA_FRICTION_SCALE 1000000000LL

typedef struct drumca_params {
  int nx, ny, nz;
  int h0;      /* initial column height in cells; < 0 means "use fill" */
  double fill; /* h0 = round(fill * nz) when h0 < 0 */
  double faa, fab, fbb;
  long r;        /* slide sweeps (or attempts) per rotation */
  double lambda; /* fraction of A particles */
  uint64_t seed;
  drumca_wall end_wall, x_wall, floor;
  drumca_slide_unit slide_unit;
  drumca_friction_side friction_side;
  bool self_term;
  int relax_cap; /* most sweeps of a step with slide_unit = relax */
} drumca_params;

/* The paper's parameters (docs/model.md) with drumca's default reading of its
 * open choices (docs/interpretation.md); relax_cap is
 * DRUMCA_DEFAULT_RELAX_CAP. */
drumca_params drumca_params_default(void);

/* Sets the reading called `name`: its r and its open choices (friction
 * side, self term, fill, walls, floor, slide unit), leaving sizes,
 * frictions, relax-cap, lambda and seed alone. "default" is drumca's
 * default reading (docs/interpretation.md says why); "printed" is the
 * default but for the printed time unit and walls (r = 30, B end walls,
 * empty x-wall and floor); "literal" is the paper's most literal reading
 * (docs/model.md), at r = 30. DRUMCA_EINVAL naming the valid presets for
 * any other name. */
drumca_status drumca_params_preset(drumca_params *p, const char *name,
                                   drumca_error *err);

/* The name of the i-th preset ("default", "printed", "literal"), or NULL
 * past the last: the one list that help texts and completions read. A
 * static string. */
const char *drumca_params_preset_name(size_t i);

/* The initial column height the parameters ask for (h0, or fill * nz). */
int drumca_params_h0(const drumca_params *p);

/* Returns DRUMCA_OK, or DRUMCA_EINVAL with a message naming the first bad
 * value. */
drumca_status drumca_params_validate(const drumca_params *p, drumca_error *err);

/* Names of enum values as used in flags and files ("B", "periodic",
 * "sweep", "relax", "uphill", "on"...). The parse functions return
 * DRUMCA_EINVAL with a message listing the valid names when `name` is not one
 * of them. */
const char *drumca_wall_name(drumca_wall w);
const char *drumca_slide_unit_name(drumca_slide_unit u);
const char *drumca_friction_side_name(drumca_friction_side s);
drumca_status drumca_wall_parse(const char *name, bool allow_periodic,
                                drumca_wall *out, drumca_error *err);
drumca_status drumca_slide_unit_parse(const char *name, drumca_slide_unit *out,
                                      drumca_error *err);
drumca_status drumca_friction_side_parse(const char *name,
                                         drumca_friction_side *out,
                                         drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
