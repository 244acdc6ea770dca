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

static bool active(void) {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  return init && !done;
}

void cli_mpi_start(int *argc, char ***argv) {
  if (!launched())
    return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

void cli_mpi_stop(void) {
  if (active())
    MPI_Finalize();
}

int cli_mpi_rank(void) {
  int r = 0;
  if (active())
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int cli_mpi_size(void) {
  int n = 1;
  if (active())
    MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

bool cli_mpi_built(void) { return true; }

bool cli_mpi_active(void) { return active(); }

void cli_mpi_barrier(void) {
  if (active())
    MPI_Barrier(MPI_COMM_WORLD);
}

int cli_mpi_max_int(int value) {
  int out = value;
  if (active())
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

#else

void cli_mpi_start(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
}
void cli_mpi_stop(void) {}
int cli_mpi_rank(void) { return 0; }
int cli_mpi_size(void) { return 1; }
bool cli_mpi_built(void) { return false; }
bool cli_mpi_active(void) { return false; }
void cli_mpi_barrier(void) {}
int cli_mpi_max_int(int value) { return value; }

#endif
