/*
 * sectors.h (private to the engine): the sector mode's scheduler
 * (sectors.c) and the slide loops of one sector, one per engine, which it
 * calls.
 */
#ifndef DRUMCA_ENGINE_SECTORS_H
#define DRUMCA_ENGINE_SECTORS_H

#include <stdint.h>

#include "drumca/sim.h"
#include "sim_internal.h"

struct drumca_barrier;

/* The colour of slabs (0 even, 1 odd) updated in pass 0 or 1 of sweep
 * `sweep` of step t, r sweeps a step. The colours take turns going first,
 * sweep after sweep across steps: a fixed order would let the slabs updated
 * second always see their neighbours' moves of the same sweep, which
 * leaves a measurable imprint of the slab period on rho(y)
 * (docs/sectors.md). */
static inline int drumca_sector_colour(long t, long r, long sweep, int pass) {
  return (int)(((uint64_t)t * (uint64_t)r + (uint64_t)sweep + (uint64_t)pass) &
               1u);
}

/* How many passes, from pass h of step t (h = 2 * sweep + pass, r sweeps a
 * step), have the colour of pass h: a run of them can go as one, since
 * slabs of one colour never interact (sectors.c, dist.c). */
static inline long drumca_sector_run(long t, long r, long h) {
  const int colour = drumca_sector_colour(t, r, h / 2, (int)(h % 2));
  long run = 1;
  while (h + run < 2 * r &&
         drumca_sector_colour(t, r, (h + run) / 2, (int)((h + run) % 2)) ==
             colour)
    run++;
  return run;
}

/* n attempts inside sector sec, drawn from its stream: u = below(6 * nx *
 * width), local column u / 6 (x = local / width, y = y0 + local % width),
 * direction u % 6 as in the serial protocol. Adds to sec->accepted and to
 * the flux sums; touches no counter of sim (other sectors run at once). */
void drumca_reference_sector_slides(drumca_sim *sim, drumca_sector *sec,
                                    uint64_t n);
void drumca_fast_sector_slides(struct drumca_fast *fast, drumca_sim *sim,
                               drumca_sector *sec, uint64_t n);

/* Rule 2 in the sector mode, shared out by slab: called by every thread of
 * the enclosing parallel region with its team's barrier, or outside one
 * with team NULL (serially, every slab). The static share over slabs
 * 0 .. k-1 (drumca_team_share) gives each thread the contiguous run of
 * slabs whose slides it made, and so the part of the drum already in its
 * cache. Every slab first looks for an overflow and forgets its stale
 * thresholds (drumca_fast_rotate_forget); after a barrier, unless some slab
 * overflows, every slab rotates its slices; the end of the caller's
 * parallel region (or a barrier) must come before the lattice is read. The
 * result is drumca_rotate's (the rotation moves material only within a
 * slice y). Returns -1, or the first slab that would overflow (its
 * overflow_x, overflow_y name the column drumca_rotate would name), with
 * nothing moved. */
int drumca_sector_rotate(drumca_sim *sim, struct drumca_barrier *team);

/* One step in the sector mode (drumca_sim_step with sectors): r sweeps of
 * colour passes on the team's threads, then drumca_sector_rotate. The
 * counters of sim are updated; DRUMCA_EOVERFLOW names the first column that
 * would pass nz, with nothing of the rotation done. */
drumca_status drumca_sector_step(drumca_sim *sim, drumca_error *err);

#endif
