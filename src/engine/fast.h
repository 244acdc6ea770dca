/*
 * fast.h (private to the engine): the fast engine, which follows the
 * reference engine's trajectory bit for bit (see sim.h for the draw
 * protocol) with cheaper bookkeeping.
 */
#ifndef DRUMCA_ENGINE_FAST_H
#define DRUMCA_ENGINE_FAST_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/sim.h"
#include "drumca/status.h"
#include "sim_internal.h"

typedef struct drumca_fast drumca_fast;

/* Makes a workspace for sim's lattice into *out, reading the current
 * heights. DRUMCA_OK, DRUMCA_EINVAL (nz too tall for the threshold cache)
 * or DRUMCA_ENOMEM, with err set and *out NULL. */
drumca_status drumca_fast_alloc(const drumca_sim *sim, drumca_fast **out,
                                drumca_error *err);
void drumca_fast_free(drumca_fast *fast);

/* Makes n slide attempts on sim by the draw protocol of sim.h, exactly as
 * drumca_sim_slides does with the reference rules. */
void drumca_fast_slides(drumca_fast *fast, drumca_sim *sim, uint64_t n);

/* drumca_sim_can_slide with the fast engine's heights and thresholds
 * (learning those it needs): the same answer as the reference's scan. */
bool drumca_fast_can_slide(drumca_fast *fast, const drumca_sim *sim);

/* Rule 2 on sim's lattice (drumca_rotate) with the cache kept: a column
 * keeps its threshold when the rotation shifts it and every column of its
 * stencil by the same amount, away from the floor. Returns what
 * drumca_rotate returns; on overflow nothing changed. */
drumca_status drumca_fast_rotate(drumca_fast *fast, drumca_sim *sim,
                                 drumca_error *err);

/* drumca_fast_rotate in two phases over slices, for threads that rotate
 * disjoint ranges of y at once (the sector mode): first every range calls
 * drumca_fast_rotate_forget, which forgets the thresholds of the slices
 * y_lo <= y < y_hi that the rotation changes (it reads the padded heights
 * of y_lo - 1 .. y_hi, and writes only the thresholds of its range); then,
 * after all have finished, every range calls drumca_fast_rotate_slices,
 * which rotates those slices of the lattice (drumca_rotate_slices: the
 * caller has ruled out an overflow) and copies their new heights. */
void drumca_fast_rotate_forget(drumca_fast *fast, const drumca_sim *sim,
                               int y_lo, int y_hi);
void drumca_fast_rotate_slices(drumca_fast *fast, drumca_sim *sim, int y_lo,
                               int y_hi);

/* Re-reads every height from sim->lat, forgets every cached friction
 * threshold and fills the friction tables from sim->rules anew: to be
 * called after anything but drumca_fast_slides changed the lattice, or the
 * rules changed (drumca_sim_set_params). */
void drumca_fast_reload(drumca_fast *fast, const drumca_sim *sim);

/* As drumca_fast_reload for the slices y_lo <= y < y_hi only (after
 * dist.c replaced them with a neighbour's copy): re-reads their heights and
 * forgets the thresholds of every column whose stencil reads them. Not for
 * periodic ends, whose ghosts mirror the seam. */
void drumca_fast_reload_columns(drumca_fast *fast, const drumca_sim *sim,
                                int y_lo, int y_hi);

/* ------------------------------------- what the event engine builds on -- */

/* A column's entry in the padded array: its height (a ghost's: INT16_MAX,
 * or the mirrored column's with periodic ends) and its cached threshold,
 * the smallest dh that moves its top particle (0: not known; nz + 1 for
 * an empty column). */
typedef struct drumca_fast_cell {
  int16_t h;
  uint16_t thr;
} drumca_fast_cell;

/* Entries the padded array has past its end, zero, so that a read of a
 * few entries at once from any column may run over (the event engine's). */
#define DRUMCA_FAST_SLACK 4

/* The padded array, owned by the workspace: column (x, y) at index
 * (x + 1) * (ny + 2) + y + 1, for -1 <= x <= nx and -1 <= y <= ny; the
 * target of direction d lies (d / 3) * (ny + 2) + d % 3 - 1 entries away;
 * DRUMCA_FAST_SLACK entries follow it. Valid until drumca_fast_free. */
drumca_fast_cell *drumca_fast_cells(drumca_fast *fast);

/* Learns the threshold of column (x, y) from its stencil and returns it. */
uint16_t drumca_fast_learn(drumca_fast *fast, const drumca_sim *sim, int x,
                           int y);

/* The accepted move of the top of column (x, y) in direction d (whose
 * target lies in the box and whose threshold is known): the lattice, the
 * flux sums and the cache, as an accepted attempt of the fast engine makes
 * it. Afterwards the source's and the target's thresholds are known, and
 * every threshold that was known is still known and exact. */
void drumca_fast_move(drumca_fast *fast, drumca_sim *sim, int x, int y, int d);

/* Compares every cached threshold and padded height with a recomputation
 * from the lattice. DRUMCA_OK, or DRUMCA_EFORMAT naming the first stale
 * entry (for tests). */
drumca_status drumca_fast_check(const drumca_fast *fast, const drumca_sim *sim,
                                drumca_error *err);

#endif
