/*
 * world.c: world.h, over MPI_COMM_WORLD when built with MPI and MPI is
 * running, one rank of one otherwise.
 *
 * Invariant: no call initialises MPI; each asks MPI_Initialized and
 * MPI_Finalized first, so the library is usable from a program that never
 * starts MPI (a Python session, a test).
 */
#include "drumca/world.h"

#ifdef DRUMCA_HAVE_MPI
#include "mpi/dist.h"

bool drumca_world_active(void) {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  return init && !done;
}

int drumca_world_rank(void) {
  int r = 0;
  if (drumca_world_active())
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int drumca_world_size(void) {
  int n = 1;
  if (drumca_world_active())
    MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

int drumca_world_max_int(int value) {
  int out = value;
  if (drumca_world_active())
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

drumca_status drumca_world_agree(drumca_status st, drumca_error *err) {
  return drumca_world_active() ? drumca_mpi_agree(MPI_COMM_WORLD, st, err) : st;
}

#else

bool drumca_world_active(void) { return false; }
int drumca_world_rank(void) { return 0; }
int drumca_world_size(void) { return 1; }
int drumca_world_max_int(int value) { return value; }
drumca_status drumca_world_agree(drumca_status st, drumca_error *err) {
  (void)err;
  return st;
}

#endif
