/*
 * world.c: world.h, one rank of one unless libdrumca_mpi set its hooks
 * (mpi_hooks.h), then over MPI_COMM_WORLD.
 *
 * Invariant: nothing here initialises MPI; the hooks ask MPI_Initialized
 * and MPI_Finalized first, so the library is usable from a program that
 * never starts MPI (a Python session, a test) even with them set.
 */
#include "drumca/world.h"

#include <stddef.h>

#include "mpi_hooks.h"

static const drumca_mpi_hooks *hooks;

void drumca_mpi_hooks_set(const drumca_mpi_hooks *h) { hooks = h; }

const drumca_mpi_hooks *drumca_mpi_hooks_get(void) { return hooks; }

bool drumca_world_active(void) { return hooks != NULL && hooks->active(); }

int drumca_world_rank(void) { return hooks != NULL ? hooks->rank() : 0; }

int drumca_world_size(void) { return hooks != NULL ? hooks->size() : 1; }

int drumca_world_max_int(int value) {
  return hooks != NULL ? hooks->max_int(value) : value;
}

drumca_status drumca_world_agree(drumca_status st, drumca_error *err) {
  return hooks != NULL ? hooks->agree(st, err) : st;
}
