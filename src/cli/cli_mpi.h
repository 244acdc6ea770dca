/*
 * cli_mpi.h: the CLI's view of the MPI job it runs in. A build without MPI
 * (or a program started without mpirun) is one rank of one.
 *
 * Invariant: cli_mpi_start is called once, first thing in main, and
 * cli_mpi_stop once before main returns; between them every other call is
 * valid. Subcommands that do not use MPI refuse to start on more than one
 * rank (main), naming the command.
 */
#ifndef DRUMCA_CLI_MPI_H
#define DRUMCA_CLI_MPI_H

#include <stdbool.h>

#include "drumca/world.h"

/* Initialises MPI (MPI_THREAD_FUNNELED) when built with it and started by
 * an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE; PMIx and PMI are
 * recognised too); otherwise the program is one rank without MPI. */
void cli_mpi_start(int *argc, char ***argv);
/* How many processes the launcher started, from its environment (1 when
 * none did): a build without MPI refuses to run as one of several. */
int cli_mpi_launched_size(void);
/* Finalises MPI. */
void cli_mpi_stop(void);
/* Whether the binary was built with MPI. The rank, the size and the
 * collectives of the running job are the library's (drumca/world.h). */
bool cli_mpi_built(void);
/* v[0..n-1] replaced by the largest of every rank's v[i], on every rank (a
 * collective; nothing happens on one rank). The wait for the other ranks
 * sleeps rather than spins, leaving the cores to this rank's children. */
void cli_mpi_max_ints(int *v, int n);

#endif
