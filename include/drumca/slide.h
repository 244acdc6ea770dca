/*
 * slide.h: Rule 1 of docs/model.md, one slide attempt, in its reference form.
 *
 * Reach (what sizes sectors and ghost layers): an attempt at column (x, y)
 * reads columns x-1..x+1 and y-1..y+1 (the friction stencil and the
 * target) and writes columns (x, y) and (x+dx, y+dy), dx in {0,1},
 * |dy| <= 1.
 *
 * Frictions are compared exactly: each f is rounded once to an integer
 * number of units of 1e-9 (DRUMCA_FRICTION_SCALE), F is a sum of integers
 * and the rule dh > F becomes dh * 1e9 > F. So "dh > F, strictly" means what
 * it says for decimal parameters like 0.4, independent of summation order,
 * and every engine can reproduce it bit for bit.
 */
#ifndef DRUMCA_SLIDE_H
#define DRUMCA_SLIDE_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/lattice.h"
#include "drumca/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The Reach above along y, as numbers: an attempt at slice y reads the
 * slices y - DRUMCA_SLIDE_READ_REACH .. y + DRUMCA_SLIDE_READ_REACH and
 * writes y - DRUMCA_SLIDE_WRITE_REACH .. y + DRUMCA_SLIDE_WRITE_REACH. The
 * sector width and the MPI ghost depth are derived from them (sim.h,
 * mpi/dist.h); a rule that reached further would change these two
 * numbers and nothing else by hand. */
#define DRUMCA_SLIDE_READ_REACH 1
#define DRUMCA_SLIDE_WRITE_REACH 1

/* The rules derived once from drumca_params. */
typedef struct drumca_rules {
  int64_t f_nano[5]; /* f(product of species codes): [0]=0, [1]=fAA,
                        [2]=fAB, [4]=fBB, in units of 1e-9; [3] unused */
  bool periodic_y;   /* end-wall = periodic */
  uint8_t end_wall;  /* material at y < 0 and y >= ny when not periodic */
  uint8_t x_wall;    /* material at x outside [0, nx) */
  uint8_t floor;     /* material at z < 0 */
  int ex;            /* -1: stencil on the uphill side (ex in {0,-1});
                        +1: downhill (ex in {0,+1}) */
  bool self_term;    /* the particle's own cell is one of the 12 terms */
} drumca_rules;

/* Derives the rules from validated parameters. Never fails. */
void drumca_rules_init(drumca_rules *rules, const drumca_params *p);

/* What the friction sum sees at (x, y, z), which may lie outside the box:
 * the cell's species, or the wall, x-wall or floor material. */
uint8_t drumca_rules_material(const drumca_lattice *lat,
                              const drumca_rules *rules, int x, int y, int z);

/* The effective friction F, in units of 1e-9, on a particle of species s at
 * (x, y, z): the sum of f(s * material) over the stencil of docs/model.md,
 * Rule 1.5. */
int64_t drumca_friction(const drumca_lattice *lat, const drumca_rules *rules,
                        int x, int y, int z, uint8_t s);

typedef enum drumca_slide_outcome {
  DRUMCA_SLIDE_EMPTY = 0,    /* the chosen column is empty */
  DRUMCA_SLIDE_OUTSIDE = 1,  /* the target lies outside the box */
  DRUMCA_SLIDE_REJECTED = 2, /* dh <= F */
  DRUMCA_SLIDE_ACCEPTED = 3  /* the particle moved */
} drumca_slide_outcome;

typedef struct drumca_slide_result {
  drumca_slide_outcome outcome;
  uint8_t species;  /* the moving particle (0 if the column was empty) */
  int tx, ty;       /* target column (ty wrapped when periodic) */
  int dh;           /* h(x,y) - h(tx,ty), when the target is inside */
  int64_t friction; /* F in units of 1e-9, when the target is inside
                       and dh > 0 (else 0: dh <= 0 never slides) */
} drumca_slide_result;

/* Rule 1 at column (x, y) with direction (dx, dy), dx in {0,1},
 * dy in {-1,0,1}. Moves the top particle when dh > F. Fills *res if res is
 * non-NULL. Returns true when the particle moved. */
bool drumca_slide(drumca_lattice *lat, const drumca_rules *rules, int x, int y,
                  int dx, int dy, drumca_slide_result *res);

/* Whether drumca_slide at column (x, y) would move its top particle in at
 * least one of the six directions now; changes nothing. The stop test of
 * slide-unit = relax (sim.h). */
bool drumca_slide_possible(const drumca_lattice *lat, const drumca_rules *rules,
                           int x, int y);

#ifdef __cplusplus
}
#endif

#endif
