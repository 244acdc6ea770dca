/*
 * parent_death.c: the parent-death signal of a sweep's job and of an MPI
 * rank (parent_death.h).
 *
 * Invariant: nothing here runs for a process whose environment does not
 * name a managing parent; for one that does, the signal is armed before
 * the parent can be checked, so a parent that dies at any moment is seen
 * (by the kernel's signal after the prctl, by the check before it).
 *
 * Why the child arranges it: jobs are started with posix_spawn, which has
 * no hook to run code in the child, and the death signal must be set by
 * the process that is to receive it. The kernel sends it when the thread
 * that created the child ends (the sweep spawns its jobs from its main
 * thread, which lives as long as the sweep), and again each time a thread
 * of the parent that inherited the child ends.
 */
#define _POSIX_C_SOURCE 200809L
#include "parent_death.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifdef __linux__
#include <sys/prctl.h>

/* The pid in BATCH_PARENT_PID_ENV, or 0 when it is unset or not a pid. */
static pid_t named_parent(void) {
  const char *v = getenv(BATCH_PARENT_PID_ENV);
  if (v == NULL || *v == '\0')
    return 0;
  char *end = NULL;
  errno = 0;
  const long pid = strtol(v, &end, 10);
  if (errno != 0 || *end != '\0' || pid <= 1 || (pid_t)pid != pid)
    return 0;
  return (pid_t)pid;
}

static volatile sig_atomic_t parent_gone = 0;

/* The kernel sends the death signal each time the thread holding this
 * process as its child ends, so a multithreaded parent (an MPI rank's
 * sweep: Open MPI's threads) can send it several times; the runner takes a
 * second SIGTERM as "exit at once, no checkpoint". The first one alone is
 * passed on, as the one SIGTERM of the runner's stop. */
static void on_parent_death(int sig) {
  (void)sig;
  if (parent_gone)
    return;
  parent_gone = 1;
  kill(getpid(), SIGTERM);
}

/* A sweep's job: SIGTERM (through on_parent_death) when the sweep dies. */
static void arm_job(pid_t parent) {
  const int relay = SIGRTMIN + 2; /* one no part of drumca uses */
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_parent_death;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  if (sigaction(relay, &sa, NULL) != 0 || prctl(PR_SET_PDEATHSIG, relay) != 0)
    return;
  /* The sweep may have died between the spawn and the prctl: then the
   * kernel sends nothing, and this process has been reparented. Nothing
   * is written yet, so stopping here leaves the job as the sweep left it,
   * for the next sweep to resume or start. */
  if (getppid() != parent) {
    fputs("drumca: the sweep that started this job has ended; stopping\n",
          stderr);
    _exit(CLI_EXIT_STOPPED);
  }
}

/* An MPI rank: SIGKILL when mpirun dies. A rank is a child of mpirun (or
 * of its orted on another node). The job's stop by SIGTERM is not used
 * here: a rank's stop is collective (the ranks agree on it, then write the
 * checkpoint together through MPI-IO), and Open MPI itself ends every rank
 * about a second after its launcher has gone (exit 195, Open MPI 4.1),
 * wherever it is then; a longer stop would be cut at any point, and a rank
 * whose peer was cut would wait in a collective until its own end came.
 * (A plain SIGTERM was also seen to reach the ranks twice as mpirun's
 * threads ended, and they exited 128 + 15 at once.) SIGKILL ends a rank at
 * once, the same way every time; its last checkpoint stays valid (every
 * file is replaced by rename, and resume cuts the streams back to the
 * checkpoint's rows). */
static void arm_rank(void) {
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0)
    return;
  /* mpirun died before the prctl: this rank is init's already. (Under a
   * subreaper the parent is not 1; then MPI_Init, next in main, fails, as
   * it cannot reach the launcher.) */
  if (getppid() == 1)
    _exit(128 + SIGKILL);
}

void cli_parent_death_arm(void) {
  const pid_t parent = named_parent();
  unsetenv(BATCH_PARENT_PID_ENV);
  if (parent != 0)
    arm_job(parent);
  else if (getenv("OMPI_COMM_WORLD_SIZE") != NULL)
    arm_rank();
}

#else

void cli_parent_death_arm(void) {}

#endif
