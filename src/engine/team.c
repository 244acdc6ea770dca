/*
 * team.c: the sector mode's self-sizing team, and the guard of its
 * threads in a forked child (team.h).
 *
 * Invariant: every recorded step updates the mean of the level it ran at;
 * the current level changes only to a level whose mean is below the
 * current one's by the margin, so noise of a few per cent between steps
 * does not make the team flap between sizes.
 */
#define _POSIX_C_SOURCE 200809L
#include "team.h"

#include <stdatomic.h>
#include <stdbool.h>
#include <unistd.h>

/* Steps between two probes of a level at first, and at most: a probe at a
 * worse size costs up to its steps' time, so a losing level is probed less
 * and less often (doubling), which keeps the cost on an idle machine under
 * 1 % once it has settled. */
enum { FIRST_PROBE = 16, PROBE_MIN = 64, PROBE_MAX = 2048 };

/* Steps a probe lasts: the first settles the new size in, the others are
 * measured. */
enum { PROBE_STEPS = 3 };

/* A level must be this much faster (its mean below this fraction of the
 * current level's) to be taken. */
static const double MARGIN = 0.92;

/* Weight of the newest step in a level's running mean. */
static const double WEIGHT = 0.3;

/* The current level's mean this far above its lowest: the machine has
 * changed (another process took a core, or gave one back), and the
 * neighbours are probed again at once. */
static const double RISE = 1.3;

static void probe_soon(drumca_team *t) {
  for (int i = 0; i < t->levels; i++)
    t->backoff[i] = PROBE_MIN;
  t->next_probe = t->steps;
}

void drumca_team_init(drumca_team *t, int max, int adaptive) {
  t->levels = 0;
  for (int n = max < 1 ? 1 : max; t->levels < DRUMCA_TEAM_LEVELS; n /= 2) {
    t->size[t->levels] = n;
    t->cost[t->levels] = 0;
    t->backoff[t->levels] = PROBE_MIN;
    t->levels++;
    if (n == 1)
      break;
  }
  t->current = t->running = t->previous = 0;
  t->probe_left = 0;
  t->low = 0;
  t->steps = 0;
  t->next_probe = FIRST_PROBE;
  t->probe_up = 0;
  t->adaptive = adaptive && t->levels > 1;
}

int drumca_team_size(drumca_team *t) {
  if (t->probe_left > 0)
    return t->size[t->running];
  t->running = t->current;
  if (t->adaptive && t->steps >= t->next_probe) {
    /* Alternate between the smaller and the larger neighbour, where both
     * exist. */
    const int down = t->current + 1, up = t->current - 1;
    int probe = t->probe_up ? up : down;
    if (probe < 0 || probe >= t->levels)
      probe = t->probe_up ? down : up;
    t->probe_up = !t->probe_up;
    if (probe >= 0 && probe < t->levels) {
      t->running = probe;
      t->probe_left = PROBE_STEPS;
    }
  }
  return t->size[t->running];
}

void drumca_team_record(drumca_team *t, double seconds) {
  const int l = t->running;
  /* The first step at a new size pays for moving the drum's slabs into
   * other caches (and starting threads): it says nothing of the size. */
  const bool settled = l == t->previous;
  t->previous = l;
  if (settled)
    t->cost[l] =
        t->cost[l] > 0 ? (1 - WEIGHT) * t->cost[l] + WEIGHT * seconds : seconds;
  t->steps++;
  if (!t->adaptive)
    return;
  if (t->probe_left == 0) {
    if (!settled)
      return;
    if (t->low <= 0 || t->cost[l] < t->low)
      t->low = t->cost[l];
    else if (t->cost[l] > RISE * t->low) {
      t->low = t->cost[l];
      probe_soon(t);
    }
    return;
  }
  if (--t->probe_left > 0)
    return;
  /* The end of a probe: take its level if it is clearly cheaper; else
   * probe it less often from now on. */
  if (t->cost[l] > 0 && t->cost[l] < MARGIN * t->cost[t->current]) {
    t->current = l;
    t->low = t->cost[l];
    for (int i = 0; i < t->levels; i++)
      t->backoff[i] = PROBE_MIN;
  } else if (t->backoff[l] < PROBE_MAX) {
    t->backoff[l] *= 2;
  }
  const int down = t->current + 1, up = t->current - 1;
  long wait = PROBE_MAX;
  if (down < t->levels && t->backoff[down] < wait)
    wait = t->backoff[down];
  if (up >= 0 && t->backoff[up] < wait)
    wait = t->backoff[up];
  t->next_probe = t->steps + wait;
}

/* The process that started libgomp's threads for this library's regions;
 * 0 before any region of several threads. A child of fork keeps the
 * parent's pid here, and libgomp's record of threads it does not have. */
static atomic_long threads_owner;

int drumca_team_fork_safe(int n) {
  if (n <= 1)
    return n;
  const long me = (long)getpid();
  long owner = 0;
  if (atomic_compare_exchange_strong(&threads_owner, &owner, me))
    return n;
  return owner == me ? n : 1;
}
