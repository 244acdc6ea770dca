/*
 * team.h (private to the engine): how many threads the sector mode's next
 * step uses, learnt from the steps' wall times.
 *
 * Why: the thread count never changes a result (docs/sectors.md), so it
 * is free to follow the machine. On an idle machine every thread asked for
 * pays; where other processes hold cores, the threads of a team wait at
 * every barrier for whichever of them is descheduled, and 2 threads sharing
 * one free core measured 1.4-1.7x the time of 1 thread (docs/sectors.md).
 * The team keeps a running mean of a step's wall time for each size it
 * may take (the size asked for, then halved down to 1; the first step after
 * a change of size is not counted: it pays for moving the drum into other
 * caches), and now and then runs a few steps at a neighbouring size to
 * learn its cost again (soon after
 * the current size's own mean rises well above its lowest: the machine has
 * changed); it moves to a size whose mean is clearly lower.
 *
 * Invariant: drumca_team_size returns a value in 1 .. the size asked for;
 * the choice depends only on wall times, never on the lattice, so the
 * trajectory is the same whatever it chooses.
 */
#ifndef DRUMCA_ENGINE_TEAM_H
#define DRUMCA_ENGINE_TEAM_H

enum { DRUMCA_TEAM_LEVELS = 8 }; /* sizes max, max/2, ... (>= 1) */

typedef struct drumca_team {
  int levels;                       /* sizes the team may take */
  int size[DRUMCA_TEAM_LEVELS];     /* threads at each level */
  double cost[DRUMCA_TEAM_LEVELS];  /* mean seconds a step; 0: unknown */
  double low;                       /* the current level's lowest mean
                                       since it was taken */
  long backoff[DRUMCA_TEAM_LEVELS]; /* steps between probes of a level */
  int current;                      /* the level of ordinary steps */
  int running;                      /* the level of the step in progress */
  int previous;                     /* the level of the step before */
  int probe_left;                   /* steps left of the probe running */
  long steps;                       /* steps recorded */
  long next_probe;                  /* the step that probes next */
  int probe_up;                     /* which neighbour is probed next */
  int adaptive;                     /* 0: always the size asked for */
} drumca_team;

/* A team of at most max >= 1 threads, starting at max. With adaptive 0 it
 * never leaves max (for tests and benchmarks that need a fixed count). */
void drumca_team_init(drumca_team *t, int max, int adaptive);

/* The threads of the next step (and remembers it as the step in progress). */
int drumca_team_size(drumca_team *t);

/* Records the wall seconds of the step drumca_team_size sized. */
void drumca_team_record(drumca_team *t, double seconds);

/* The threads a parallel region of this library may have: n, or 1 in a
 * process forked from one where the library had run a region of several
 * threads. Why: libgomp keeps a region's threads for the next region, and
 * fork copies only the calling thread, so in the child a region of
 * several threads waits forever for threads that are not there (a region
 * of one thread uses none of them). Results do not depend on the threads.
 * Every region of several threads takes its count from here. */
int drumca_team_fork_safe(int n);

#endif
