/*
 * barrier.h (private to the engine): the barrier of the sector mode's
 * thread team, and the static share of a loop among its threads.
 *
 * Why not OpenMP's own: libgomp's threads spin at a barrier for up to
 * about 300000 rounds before they sleep, and its wait policy is read from
 * the environment once, when the library loads. On a machine where another
 * process holds a core, a spinning thread takes the time slice of the
 * thread it waits for, and at 31 barriers a step the sector mode ran 7x
 * slower on 2 threads than on 1. This barrier spins briefly (about the
 * time one pass's imbalance takes), then sleeps in the kernel (futex) until
 * the last thread arrives, so a team that cannot have every core at once
 * degrades to about one thread's speed instead of collapsing.
 *
 * Invariant: drumca_barrier_wait returns in a thread only after all n
 * threads of the team have called it the same number of times; every
 * write before the call is visible to every thread after it.
 */
#ifndef DRUMCA_ENGINE_BARRIER_H
#define DRUMCA_ENGINE_BARRIER_H

#include <stdatomic.h>

typedef struct drumca_barrier {
  int n;                /* threads of the team */
  atomic_uint arrived;  /* threads at the barrier of this round */
  atomic_uint round;    /* rounds completed; the futex word */
  atomic_uint sleepers; /* threads asleep on the futex word */
} drumca_barrier;

/* A barrier for a team of n >= 1 threads. */
void drumca_barrier_init(drumca_barrier *b, int n);

/* Waits until all the team's threads have arrived. A team of one returns
 * at once. */
void drumca_barrier_wait(drumca_barrier *b);

/* The items [*lo, *hi) of 0 .. count-1 that thread `me` of a team of n
 * takes: contiguous runs in thread order, the first count % n threads one
 * item more (OpenMP's schedule(static)), so a thread's slabs of one pass
 * and its slabs of the rotation are the same part of the drum. */
static inline void drumca_team_share(int count, int me, int n, int *lo,
                                     int *hi) {
  int q = count / n, rest = count % n;
  if (me < rest) {
    q++;
    rest = 0;
  }
  *lo = q * me + rest;
  *hi = *lo + q;
}

#endif
