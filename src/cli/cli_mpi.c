/*
 * cli_mpi.c: the CLI's MPI job (cli_mpi.h); with DRUMCA_HAVE_MPI unset,
 * every function is that of a single rank.
 */
#include "cli_mpi.h"

#ifdef DRUMCA_HAVE_MPI
#include <mpi.h>

void cli_mpi_start(int *argc, char ***argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
}

void cli_mpi_stop(void) { MPI_Finalize(); }

int cli_mpi_rank(void) {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int cli_mpi_size(void) {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

bool cli_mpi_built(void) { return true; }

void cli_mpi_barrier(void) { MPI_Barrier(MPI_COMM_WORLD); }

int cli_mpi_max_int(int value) {
  int out = value;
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
void cli_mpi_barrier(void) {}
int cli_mpi_max_int(int value) { return value; }

#endif
