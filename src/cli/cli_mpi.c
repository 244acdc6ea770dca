/*
 * cli_mpi.c: the CLI's MPI job (cli_mpi.h); with DRUMCA_HAVE_MPI unset,
 * every function is that of a single rank.
 */
#include "cli_mpi.h"

#include <stdlib.h>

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

void cli_mpi_start(int *argc, char ***argv) {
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

#else

void cli_mpi_start(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
}
void cli_mpi_stop(void) {}
bool cli_mpi_built(void) { return false; }

#endif
