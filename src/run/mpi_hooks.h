/*
 * mpi_hooks.h: what libdrumca_mpi plugs into libdrumca. The serial library
 * links no MPI: until drumca_mpi_use (drumca/mpi.h, in libdrumca_mpi) sets
 * these hooks, world.h answers one rank of one and every run is one
 * process; once set, they are world.h over MPI_COMM_WORLD and the MPI
 * branch of run_part.c (a part of the drum per rank, src/mpi/dist.h).
 *
 * Invariant: the hooks are set before the first run and never change; a
 * run holds rs->dist only when they are set, so each hook that takes a
 * run is called with rs->dist set (start and restore set it).
 */
#ifndef DRUMCA_MPI_HOOKS_H
#define DRUMCA_MPI_HOOKS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/status.h"
#include "run_internal.h"

typedef struct drumca_mpi_hooks {
  /* world.h over MPI_COMM_WORLD, each as documented there. */
  bool (*active)(void);
  int (*rank)(void);
  int (*size)(void);
  int (*max_int)(int value);
  drumca_status (*agree)(drumca_status st, drumca_error *err);
  /* The MPI branch of each run_part_* of run_internal.h, as documented
   * there. start allocates rs->dist and sets rs->sim to its part (not the
   * observers), agreed; ranks is the number of ranks rs->dist spans. */
  drumca_status (*start)(drumca_run *rs, drumca_error *err);
  drumca_status (*restore)(drumca_run *rs, const char *path, int threads,
                           drumca_config *cfg, drumca_checkpoint_marks *marks,
                           drumca_error *err);
  void (*free)(drumca_run *rs);
  int (*ranks)(const drumca_run *rs);
  drumca_status (*step)(drumca_run *rs, drumca_error *err);
  void (*observe)(drumca_run *rs, drumca_sample *s);
  void (*add_profile)(drumca_run *rs);
  void (*counters)(drumca_run *rs, uint64_t *attempts, uint64_t *accepted);
  drumca_status (*agree_run)(drumca_run *rs, drumca_status st,
                             drumca_error *err);
  drumca_status (*snapshot)(drumca_run *rs, drumca_error *err);
  drumca_status (*write_npy)(drumca_run *rs, const char *path,
                             drumca_npy_dtype dtype, const void *data,
                             const size_t *shape, int ndim, drumca_error *err);
  drumca_status (*checkpoint)(drumca_run *rs,
                              const drumca_checkpoint_marks *marks,
                              drumca_error *err);
} drumca_mpi_hooks;

/* Sets the hooks (h is not copied: it must outlive every run). */
void drumca_mpi_hooks_set(const drumca_mpi_hooks *h);
/* The hooks set, or NULL: the serial library. */
const drumca_mpi_hooks *drumca_mpi_hooks_get(void);

#endif
