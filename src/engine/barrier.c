/*
 * barrier.c: the sector team's barrier (barrier.h): a counter and a round
 * number; the last thread to arrive resets the counter and advances the
 * round; the others spin a little on the round, then sleep on it (futex).
 *
 * Invariant: a sleeper is counted in `sleepers` before it checks the
 * round in the kernel (FUTEX_WAIT compares the word atomically), and the
 * last thread advances the round before it reads `sleepers`; so either it
 * sees the sleeper and wakes it, or the sleeper sees the new round and does
 * not sleep. No wake-up is lost, and none is made when nobody sleeps.
 */
#define _GNU_SOURCE /* syscall */
#include "barrier.h"

#include <limits.h>
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

/* Spin rounds before sleeping: a few microseconds, the imbalance between
 * the threads of one pass on an idle machine; past that the partner is
 * most likely not running and the core is better given away. */
enum { BARRIER_SPINS = 4000 };

static inline void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  __asm__ __volatile__("yield");
#endif
}

void drumca_barrier_init(drumca_barrier *b, int n) {
  b->n = n;
  atomic_init(&b->arrived, 0u);
  atomic_init(&b->round, 0u);
  atomic_init(&b->sleepers, 0u);
}

void drumca_barrier_wait(drumca_barrier *b) {
  if (b->n <= 1)
    return;
  const unsigned round = atomic_load(&b->round);
  if (atomic_fetch_add(&b->arrived, 1u) + 1u == (unsigned)b->n) {
    atomic_store(&b->arrived, 0u);
    atomic_fetch_add(&b->round, 1u);
    if (atomic_load(&b->sleepers) > 0u)
      syscall(SYS_futex, &b->round, FUTEX_WAKE_PRIVATE, INT_MAX, NULL, NULL, 0);
    return;
  }
  for (int i = 0; i < BARRIER_SPINS; i++) {
    if (atomic_load_explicit(&b->round, memory_order_acquire) != round)
      return;
    cpu_relax();
  }
  atomic_fetch_add(&b->sleepers, 1u);
  while (atomic_load(&b->round) == round)
    syscall(SYS_futex, &b->round, FUTEX_WAIT_PRIVATE, round, NULL, NULL, 0);
  atomic_fetch_sub(&b->sleepers, 1u);
}
