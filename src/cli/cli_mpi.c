/*
 * cli_mpi.c: the CLI's MPI job (cli_mpi.h); with DRUMCA_HAVE_MPI unset,
 * every function is that of a single rank.
 */
#define _POSIX_C_SOURCE 200809L
#include "cli_mpi.h"

#include <stdlib.h>
#include <time.h>

/* MPI is started only under a launcher (mpirun, srun), which says so in the
 * environment: a plain `drumca run` then never pays for (or depends on) a
 * singleton MPI start. */
static bool launched(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") != NULL ||
         getenv("PMIX_RANK") != NULL || getenv("PMI_SIZE") != NULL;
}

int cli_mpi_launched_size(void) {
  const char *names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"};
  for (size_t i = 0; i < 2; i++) {
    const char *v = getenv(names[i]);
    if (v != NULL)
      return atoi(v) > 0 ? atoi(v) : 1;
  }
  return launched() ? 2 : 1; /* PMIx alone does not say how many */
}

#ifdef DRUMCA_HAVE_MPI
#include <mpi.h>

#include "drumca/mpi.h"

void cli_mpi_start(int *argc, char ***argv) {
  /* libdrumca_mpi's hooks in libdrumca: a program started without a
   * launcher stays one rank all the same (they ask MPI first). */
  drumca_mpi_use();
  if (!launched())
    return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

void cli_mpi_stop(void) {
  if (drumca_world_active())
    MPI_Finalize();
}

bool cli_mpi_built(void) { return true; }

/* A rank whose children are done waits here for the ranks still running
 * theirs, often on the same cores: a blocking MPI_Allreduce would spin
 * (Open MPI polls unless told to yield), so the wait polls a non-blocking
 * one and sleeps in between; a millisecond's delay at the end is nothing
 * beside a run. */
void cli_mpi_max_ints(int *v, int n) {
  if (!drumca_world_active() || drumca_world_size() < 2)
    return;
  MPI_Request req;
  MPI_Iallreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &req);
  const struct timespec nap = {0, 2000000}; /* 2 ms */
  for (int done = 0; MPI_Test(&req, &done, MPI_STATUS_IGNORE), !done;)
    nanosleep(&nap, NULL);
}

#else

void cli_mpi_start(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
}
void cli_mpi_stop(void) {}
bool cli_mpi_built(void) { return false; }
void cli_mpi_max_ints(int *v, int n) {
  (void)v;
  (void)n;
}

#endif
