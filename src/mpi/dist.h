/*
 * dist.h: the sector mode (sim.h) spread over MPI ranks by cutting the
 * axis: each rank holds the slabs of a contiguous range and two ghost
 * slices beyond each inner edge, copies of its neighbours' own.
 *
 * Invariant: after every run of passes of one colour (sectors.c: the second
 * pass of a sweep and the first of the next share theirs), each ghost slice
 * equals the slice its owner holds, so the slabs of a pass read and write
 * exactly the cells they would in one process (within a run the idle side
 * of an edge stays idle, so it needs no copy until the run ends). With the same
 * sectors K the trajectory is therefore bit for bit that of
 * `drumca_sim_set_sectors(sim, K, ...)` in one process, for any number of ranks
 * (<= K) and threads; the tests check it on 1, 2 and 4 ranks
 * (tests/mpi_test.sh).
 *
 * Why two ghost slices: a slab's attempts read as far past its edge as an
 * engine reads (DRUMCA_ENGINE_READ_REACH, sim.h: 2, the fast engine
 * relearning a threshold), so the ghost depth is that reach, which also
 * keeps the local lattice's own end (with its wall rule) out of reach of
 * every attempt. The lattice is written DRUMCA_SLIDE_WRITE_REACH (1) past
 * the edge; after a pass the rank whose edge slab was active sends the
 * DRUMCA_DIST_SENT slices around the edge it may have changed (its last
 * two and the first ghost, or the mirror image), and the other rank, idle
 * on that side, takes them.
 *
 * Every function here is collective over the communicator unless it says
 * otherwise: every rank calls it, in the same order. Only built with MPI
 * (DRUMCA_HAVE_MPI).
 */
#ifndef DRUMCA_DIST_H
#define DRUMCA_DIST_H

#include <mpi.h>
#include <stdbool.h>
#include <stdint.h>

#include "drumca/averages.h"
#include "drumca/observe.h"
#include "drumca/sim.h"
#include "drumca/status.h"

/* Ghost slices beyond an inner edge of a rank's range: as many as an
 * attempt at the edge reads past it. */
#define DRUMCA_DIST_GHOST DRUMCA_ENGINE_READ_REACH
/* The slices a pass sends across an edge: those written past it, and the
 * sender's own slices that are the receiver's ghosts. */
#define DRUMCA_DIST_SENT (DRUMCA_SLIDE_WRITE_REACH + DRUMCA_DIST_GHOST)
/* Every slice a pass writes past the edge is a ghost, and every ghost the
 * receiver holds is one of the sender's own slices (a rank holds a slab at
 * least, DRUMCA_SECTOR_MIN_WIDTH slices). */
_Static_assert(DRUMCA_DIST_GHOST >= DRUMCA_SLIDE_WRITE_REACH,
               "a pass writes past the ghost slices");
_Static_assert(DRUMCA_SECTOR_MIN_WIDTH >= DRUMCA_DIST_GHOST,
               "a ghost would lie beyond the neighbour's own slices");

typedef struct drumca_dist {
  MPI_Comm comm;
  int rank, size;
  drumca_params global;       /* the whole drum's parameters */
  int k;                      /* sectors of the whole axis */
  int slab_first, slab_count; /* this rank's slabs */
  int y_first, y_count;       /* and its slices of the whole, y_first .. */
  int ghost_lo, ghost_hi;     /* ghost slices below and above its own */
  int neighbour[2];           /* ranks across the low and high edges, or
                                 MPI_PROC_NULL at an end wall */
  int *all_first, *all_count; /* every rank's y_first and y_count */
  drumca_sim *sim;            /* this rank's part: local slice ghost_lo + i is
                                 the whole's y_first + i */
  uint8_t *buf[2];            /* the exchange across each edge, room for
                                 DRUMCA_DIST_SENT slices and for twice
                                 DRUMCA_DIST_GHOST */
  size_t buf_bytes;           /* one pass's message: DRUMCA_DIST_SENT
                                 slices */
  double *rho;                /* rho(y) of the own slices */
  uint64_t *h_x, *h_x_sum;    /* per-x heights of the own slices, and summed */
} drumca_dist;

/* Cuts the whole drum of parameters p into the sector layout of k slabs
 * over the ranks of comm (rank r gets slabs [r k / size, (r + 1) k / size))
 * and allocates this rank's part, its sectors on `threads` threads and the
 * engine. With `draw` the initial state is drawn (the slices of the
 * one-process state, lattice.h) and the fast engine primed; without, the
 * part is left empty for a checkpoint to fill (then call
 * drumca_dist_prime), into *out. DRUMCA_OK, or on every rank when any
 * rank fails the lowest failing rank's status, with *out NULL and its
 * message in err: EINVAL (k < size, the checks of drumca_sectors_validate,
 * a part too large to address), ENOMEM. Free with drumca_dist_free. */
drumca_status drumca_dist_alloc(MPI_Comm comm, const drumca_params *p, int k,
                                int threads, drumca_engine engine, bool draw,
                                drumca_dist **out, drumca_error *err);

/* The first of the slabs rank `rank` of `size` holds in a layout of k
 * (not collective). */
int drumca_dist_slab_first(int rank, int size, int k);

/* drumca_dist_agree over a communicator, for before a layout exists. */
drumca_status drumca_mpi_agree(MPI_Comm comm, drumca_status st,
                               drumca_error *err);

/* Sets every ghost slice from its owner (after the own slices were filled
 * from a file). The fast engine is not told: call before
 * drumca_dist_prime. */
void drumca_dist_fill_ghosts(drumca_dist *d);

/* Frees d (not collective); NULL is a no-op. */
void drumca_dist_free(drumca_dist *d);

/* Sets the engine once the part holds its final content (a restored
 * checkpoint). ENOMEM/EINVAL as drumca_sim_set_engine, agreed. */
drumca_status drumca_dist_prime(drumca_dist *d, drumca_engine engine,
                                drumca_error *err);

/* One time step of the whole drum: the r sweeps of the sector mode with
 * the ghost exchange after each run of passes of one colour (r + 1 a step
 * for an even r), then the rotation. DRUMCA_OK, or
 * DRUMCA_EOVERFLOW on every rank with err naming the first overflowing
 * column of the whole (as drumca_rotate would): then no rank rotated and t
 * is unchanged. */
drumca_status drumca_dist_step(drumca_dist *d, drumca_error *err);

/* Agrees on a status: returns DRUMCA_OK when st is DRUMCA_OK on every rank,
 * else the status of the lowest failing rank, with its message copied into
 * err on every rank. */
drumca_status drumca_dist_agree(const drumca_dist *d, drumca_status st,
                                drumca_error *err);

/* The whole drum's attempts and accepted slides since step 0 (the parts'
 * counters summed), on every rank. */
void drumca_dist_counters(const drumca_dist *d, uint64_t *attempts,
                          uint64_t *accepted);

/* drumca_observe of the whole drum: on rank 0, obs (an nx x ny observer)
 * and *out get what drumca_observe would give on the whole lattice, bit
 * for bit; other ranks pass obs = NULL and out is left alone. Only rho(y)
 * (ny values) travels to rank 0, never a lattice. */
void drumca_dist_observe(drumca_dist *d, drumca_observer *obs,
                         drumca_sample *out);

/* drumca_observer_add_profile of the whole drum into rank 0's obs (NULL on
 * the others). */
void drumca_dist_add_profile(drumca_dist *d, drumca_observer *obs);

#endif
