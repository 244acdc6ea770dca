/*
 * sim_internal.h: the state of a simulation (sim.h's opaque drumca_sim),
 * for the library's own modules that drive or save it: the engines, the
 * sector mode, the MPI part, checkpoints and the run driver, and the
 * white-box tests and benchmarks. Not installed.
 *
 * Invariant: lat, rules and params agree (drumca_sim_alloc made them from
 * the same validated parameters); fast is non-NULL exactly when engine is
 * DRUMCA_ENGINE_FAST; sectors holds n_sectors slabs, none when serial.
 */
#ifndef DRUMCA_SIM_INTERNAL_H
#define DRUMCA_SIM_INTERNAL_H

#include "drumca/sim.h"

struct drumca_fast;

/* One sector of the sector mode: the slab y0 <= y < y0 + width of the axis,
 * with its own random stream (stream 1 + its index). */
typedef struct drumca_sector {
  int y0, width;
  uint64_t width_inverse; /* floor((2^64 - 1) / width), for index / width */
  drumca_rng rng;
  uint64_t accepted;      /* accepted slides of the current step */
  int overflow_x, overflow_y; /* the slab's first column the step's rotation
                                 would overflow; overflow_x < 0 if none */
} drumca_sector;

struct drumca_sim {
  drumca_params params;
  drumca_rules rules;
  drumca_lattice *lat;
  drumca_rng rng;
  long t;            /* completed steps */
  uint64_t attempts; /* slide attempts made since step 0 */
  uint64_t accepted; /* slides accepted since step 0 */
  uint64_t step_attempts; /* slide attempts of the last step made (also one
                             that overflowed); 0 before the first step of
                             this process: not saved in a checkpoint */
  int64_t *flux;     /* NULL, or the slide-flux sums (drumca_sim_enable_flux) */
  long flux_steps;   /* steps completed while the flux sums were on */
  drumca_engine engine;
  struct drumca_fast *fast; /* the fast engine's workspace, or NULL */
  int n_sectors;            /* 0: serial random-sequential updating */
  drumca_sector *sectors;
  int threads;              /* OpenMP threads of the sector mode, at most */
  struct drumca_team *team; /* how many of them a step uses (engine/team.h) */
};

#endif
