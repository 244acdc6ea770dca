/*
 * mpi.h: the MPI parts, a library of their own (libdrumca_mpi: drumca_mpi.pc,
 * CMake drumca::drumca_mpi), so that libdrumca itself links no MPI; link
 * both to run over the ranks of an MPI job (docs/mpi.md).
 */
#ifndef DRUMCA_MPI_H
#define DRUMCA_MPI_H

#ifdef __cplusplus
extern "C" {
#endif

/* Lets libdrumca run over MPI: from this call on, world.h speaks of
 * MPI_COMM_WORLD while MPI is initialised, and a run (run.h) with sectors
 * spreads its drum over the ranks. Without it libdrumca is one rank of
 * one, even under mpirun. Call it once, before the first run; it
 * initialises nothing (the program calls MPI_Init and MPI_Finalize) and
 * cannot fail. Defined in libdrumca_mpi (built where Open MPI is found),
 * not in libdrumca. */
void drumca_mpi_use(void);

#ifdef __cplusplus
}
#endif

#endif
