/*
 * test_barrier.c: the sector team's barrier (src/engine/barrier.h): no
 * thread passes a round before all have arrived, over many rounds and team
 * sizes; a thread that waits long sleeps instead of spinning (the sector
 * mode on a machine where another process holds a core); the static share
 * is OpenMP's; the team's size follows synthetic step times and never
 * changes a result.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <omp.h>
#include <stdatomic.h>
#include <time.h>

#include "engine/barrier.h"
#include "engine/sim_internal.h"
#include "engine/team.h"
#include "drumca/sim.h"
#include "testutil.h"

/* Each thread adds to the round's counter, meets the others, then checks
 * that every thread's add of this round is in and none of the next. */
static void test_rounds_are_separated(void **state) {
  (void)state;
  for (int n = 1; n <= 4; n++) {
    drumca_barrier b;
    drumca_barrier_init(&b, n);
    atomic_int count[2];
    atomic_init(&count[0], 0);
    atomic_init(&count[1], 0);
    atomic_int bad;
    atomic_init(&bad, 0);
    enum { ROUNDS = 3000 };
#pragma omp parallel num_threads(n)
    for (int r = 0; r < ROUNDS; r++) {
      atomic_fetch_add(&count[r % 2], 1);
      drumca_barrier_wait(&b);
      if (atomic_load(&count[r % 2]) != n * (r / 2 + 1))
        atomic_fetch_add(&bad, 1);
      drumca_barrier_wait(&b);
    }
    assert_int_equal(atomic_load(&bad), 0);
    assert_int_equal(atomic_load(&count[0]), n * (ROUNDS / 2));
  }
}

static double thread_cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Thread 1 arrives 300 ms after thread 0: thread 0 must have slept, not
 * spun (a spinning wait would burn the whole 300 ms of CPU). */
static void test_a_long_wait_sleeps(void **state) {
  (void)state;
  drumca_barrier b;
  drumca_barrier_init(&b, 2);
  double waited_cpu = -1;
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
    if (omp_get_thread_num() == 0) {
      const double c0 = thread_cpu_seconds();
      drumca_barrier_wait(&b);
      waited_cpu = thread_cpu_seconds() - c0;
    } else {
      const struct timespec pause = {0, 300000000L};
      nanosleep(&pause, NULL);
      drumca_barrier_wait(&b);
    }
  }
  if (team < 2)
    skip();
  assert_true(waited_cpu >= 0);
  assert_true(waited_cpu < 0.1);
}

/* Expected values: libgomp's schedule(static) without a chunk size gives
 * thread i of n the items [q*i + t, q*(i+1) + t) with q = count / n, the
 * first count % n threads one more (libgomp iter.c, gomp_iter_static_next). */
static void test_share_is_openmps_static(void **state) {
  (void)state;
  int lo, hi;
  drumca_team_share(7, 0, 3, &lo, &hi);
  assert_int_equal(lo, 0);
  assert_int_equal(hi, 3);
  drumca_team_share(7, 1, 3, &lo, &hi);
  assert_int_equal(lo, 3);
  assert_int_equal(hi, 5);
  drumca_team_share(7, 2, 3, &lo, &hi);
  assert_int_equal(lo, 5);
  assert_int_equal(hi, 7);
  drumca_team_share(2, 3, 4, &lo, &hi);
  assert_int_equal(lo, hi);
  for (int count = 0; count < 40; count++)
    for (int n = 1; n <= 5; n++) {
      int next = 0;
      for (int me = 0; me < n; me++) {
        drumca_team_share(count, me, n, &lo, &hi);
        assert_int_equal(lo, next);
        assert_true(hi >= lo);
        next = hi;
      }
      assert_int_equal(next, count);
    }
}

/* Runs steps of the team against a machine whose step time for n threads
 * is cost(n); returns the threads of the last step. */
static int settle(drumca_team *t, double (*cost)(int), long steps,
                  long *probes) {
  int n = 0;
  *probes = 0;
  for (long i = 0; i < steps; i++) {
    const int cur = t->size[t->current];
    n = drumca_team_size(t);
    *probes += n != cur;
    drumca_team_record(t, cost(n));
  }
  return t->size[t->current];
}
/* The step after a change of size costs half a step more (the caches). */
static int last_size = 0;
static double with_transition(double cost, int n) {
  const double extra = last_size != 0 && n != last_size ? 0.5 : 0.0;
  last_size = n;
  return cost + extra;
}
static double idle_machine(int n) { return with_transition(1.0 / n, n); }
static double one_free_core(int n) {
  return with_transition(n == 1 ? 1.0 : 1.5, n);
}
static double four_free_of_eight(int n) {
  return with_transition(n <= 4 ? 1.0 / n : 0.6, n);
}

/* The team goes where steps are cheapest, and probes rarely once there,
 * although the first step at a new size always costs more. */
static void test_team_follows_the_machine(void **state) {
  (void)state;
  drumca_team t;
  long probes;
  drumca_team_init(&t, 2, 1);
  assert_int_equal(settle(&t, idle_machine, 4000, &probes), 2);
  assert_true(probes < 4000 / 50); /* under 2 % of the first 4000 steps */
  assert_int_equal(settle(&t, one_free_core, 200, &probes), 1);
  /* Back on an idle machine within the longest probe interval. */
  assert_int_equal(settle(&t, idle_machine, 2 * 2048 + 16, &probes), 2);
  drumca_team_init(&t, 8, 1);
  assert_int_equal(settle(&t, four_free_of_eight, 2000, &probes), 4);
  drumca_team_init(&t, 2, 0);
  assert_int_equal(settle(&t, one_free_core, 2000, &probes), 2);
  assert_int_equal(probes, 0);
  drumca_team_init(&t, 1, 1);
  assert_int_equal(settle(&t, one_free_core, 100, &probes), 1);
}

/* Steps whose team size changes from one to the next give the bytes of a
 * run on one thread (the size never changes a result). */
static void test_changing_sizes_change_nothing(void **state) {
  (void)state;
  drumca_params p = drumca_params_default();
  p.ny = 64;
  p.r = 4;
  drumca_sim *a = sim_or_null(&p, NULL), *b = sim_or_null(&p, NULL);
  assert_non_null(a);
  assert_non_null(b);
  assert_int_equal(drumca_sim_set_engine(a, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_sim_set_engine(b, DRUMCA_ENGINE_FAST, NULL),
                   DRUMCA_OK);
  assert_int_equal(drumca_sim_set_sectors(a, 8, 1, NULL), DRUMCA_OK);
  assert_int_equal(drumca_sim_set_sectors(b, 8, 4, NULL), DRUMCA_OK);
  for (int t = 0; t < 40; t++) {
    b->team->current = t % b->team->levels; /* 4, 2, 1, 4, ... threads */
    b->team->next_probe = b->team->steps + 1000;
    assert_int_equal(drumca_sim_step(a, NULL), DRUMCA_OK);
    assert_int_equal(drumca_sim_step(b, NULL), DRUMCA_OK);
  }
  const size_t cells = (size_t)p.nx * (size_t)p.ny * (size_t)p.nz;
  assert_memory_equal(a->lat->sigma, b->lat->sigma, cells);
  assert_int_equal(a->accepted, b->accepted);
  drumca_sim_free(a);
  drumca_sim_free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rounds_are_separated),
      cmocka_unit_test(test_a_long_wait_sleeps),
      cmocka_unit_test(test_share_is_openmps_static),
      cmocka_unit_test(test_team_follows_the_machine),
      cmocka_unit_test(test_changing_sizes_change_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
