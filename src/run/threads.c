/*
 * threads.c: drumca_threads_check (run.h), the sector mode's threads
 * created once up front. libgomp, when it cannot create a thread (a limit
 * on processes, RLIMIT_NPROC, or no memory for the stacks), prints
 * "libgomp: Thread creation failed" and exits the whole process from inside
 * the first parallel region: a run would stop half-written, and a program
 * embedding the library would die. So the same threads are created here
 * first, where a failure can be returned, and then libgomp creates its
 * pool, which later regions of the same size reuse.
 *
 * Invariant: the probe threads exist all at once, as libgomp's team will,
 * and with libgomp's stack size, so a limit that would stop the team stops
 * the probe; every probe thread is joined before the check returns.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <omp.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "drumca/run.h"
#include "engine/team.h"

/* libgomp's reading of OMP_STACKSIZE (its env.c, parse_stacksize): a size
 * in KiB, or with a suffix B, K, M, G; blanks around. False when unset or
 * not such a size, as libgomp then keeps the default. */
static bool gomp_stacksize(const char *var, size_t *out) {
  const char *p = getenv(var);
  if (p == NULL)
    return false;
  while (isspace((unsigned char)*p))
    p++;
  if (*p == '\0')
    return false;
  char *end = NULL;
  errno = 0;
  const unsigned long v = strtoul(p, &end, 10);
  if (errno != 0 || end == p)
    return false;
  unsigned shift = 10;
  while (isspace((unsigned char)*end))
    end++;
  if (*end != '\0') {
    switch (tolower((unsigned char)*end)) {
    case 'b':
      shift = 0;
      break;
    case 'k':
      shift = 10;
      break;
    case 'm':
      shift = 20;
      break;
    case 'g':
      shift = 30;
      break;
    default:
      return false;
    }
    for (end++; isspace((unsigned char)*end);)
      end++;
    if (*end != '\0')
      return false;
  }
  if (((v << shift) >> shift) != v)
    return false;
  *out = (size_t)(v << shift);
  return true;
}

/* The probe threads wait here until every one exists. */
typedef struct gate {
  pthread_mutex_t mutex;
  pthread_cond_t opened;
  bool open;
} gate;

static void *wait_at_gate(void *arg) {
  gate *g = arg;
  pthread_mutex_lock(&g->mutex);
  while (!g->open)
    pthread_cond_wait(&g->opened, &g->mutex);
  pthread_mutex_unlock(&g->mutex);
  return NULL;
}

/* Creates `extra` threads at once with attr; 0, or the error of the first
 * pthread_create that failed. */
static int probe(int extra, const pthread_attr_t *attr) {
  pthread_t *ids = malloc((size_t)extra * sizeof *ids);
  if (ids == NULL)
    return ENOMEM;
  gate g = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, false};
  int made = 0, rc = 0;
  while (made < extra &&
         (rc = pthread_create(&ids[made], attr, wait_at_gate, &g)) == 0)
    made++;
  pthread_mutex_lock(&g.mutex);
  g.open = true;
  pthread_cond_broadcast(&g.opened);
  pthread_mutex_unlock(&g.mutex);
  for (int i = 0; i < made; i++)
    pthread_join(ids[i], NULL);
  free(ids);
  return rc;
}

drumca_status drumca_threads_check(int sectors, int threads,
                                   drumca_error *err) {
  const int n = threads > 0 ? threads : omp_get_num_procs();
  /* The run's one parallel region has `if (threads > 1)`. */
  if (sectors <= 0 || n <= 1)
    return DRUMCA_OK;
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "cannot set up the %d threads of the sector mode", n);
  /* As libgomp: a stack size it cannot set leaves the default. */
  size_t stack = 0;
  if (gomp_stacksize("OMP_STACKSIZE", &stack) ||
      gomp_stacksize("GOMP_STACKSIZE", &stack))
    (void)pthread_attr_setstacksize(&attr, stack);
  const int rc = probe(n - 1, &attr);
  pthread_attr_destroy(&attr);
  if (rc != 0)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "cannot create the %d threads of --threads %d%s: %s (a "
                       "limit on processes, ulimit -u, or on memory); give "
                       "fewer --threads",
                       n, threads, threads > 0 ? "" : " (one per processor)",
                       strerror(rc));
  /* libgomp keeps a region's threads for the next one of the same size:
   * created here, the run's regions start none (none at all in a forked
   * child, whose regions have one thread: team.h). */
  const int team = drumca_team_fork_safe(n);
#pragma omp parallel num_threads(team) if (team > 1)
  { (void)omp_get_thread_num(); }
  return DRUMCA_OK;
}
