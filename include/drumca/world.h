/*
 * world.h: the MPI job a program runs in, as the library sees it. A
 * program that did not call drumca_mpi_use (drumca/mpi.h, libdrumca_mpi)
 * or did not initialise MPI is one rank of one; the program (not the
 * library) initialises and finalises MPI.
 *
 * Invariant: every call is valid at any time; between MPI_Init and
 * MPI_Finalize the collective ones (drumca_world_max_int,
 * drumca_world_agree) must be made by every rank in the same order.
 */
#ifndef DRUMCA_WORLD_H
#define DRUMCA_WORLD_H

#include <stdbool.h>

#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Whether MPI is initialised and not yet finalised. */
bool drumca_world_active(void);
/* This process's rank in MPI_COMM_WORLD and the number of ranks (0 and 1
 * when MPI is not active). */
int drumca_world_rank(void);
int drumca_world_size(void);
/* The largest of every rank's value (the value itself without MPI). */
int drumca_world_max_int(int value);
/* st agreed over the ranks: DRUMCA_OK when every rank passed, else the
 * status and message (into err) of the lowest rank that failed. */
drumca_status drumca_world_agree(drumca_status st, drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
