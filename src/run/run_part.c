/*
 * run_part.c: the run as one process or as one MPI rank's part of the
 * drum (run_internal.h, "one process or a part"). The MPI branch is
 * libdrumca_mpi's (mpi_hooks.h, src/mpi/dist.h), which keeps every output
 * byte for byte that of one process with the same sectors; this library
 * links no MPI.
 *
 * Invariant: under MPI every function here is entered by every rank in
 * the same order, and returns the same status on every rank.
 */
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "drumca/checkpoint.h"
#include "drumca/vti.h"
#include "drumca/world.h"
#include "mpi_hooks.h"
#include "run_internal.h"

/* The part's observer and averages: the observer sees the whole drum (only
 * rank 0's is fed), the averages this process's lattice. */
static drumca_status alloc_observers(drumca_run *rs, bool periodic_avg,
                                     drumca_error *err) {
  const drumca_config *cfg = rs->cfg;
  const drumca_status st =
      drumca_observer_new(cfg->model.nx, cfg->model.ny, &rs->obs, err);
  if (st != DRUMCA_OK)
    return st;
  return drumca_averages_new(cfg->model.nx, rs->sim->lat->ny, periodic_avg,
                             &rs->avg, err);
}

drumca_status run_part_start(drumca_run *rs, drumca_error *err) {
  drumca_config *cfg = rs->cfg;
  if (cfg->threads == 0)
    cfg->threads = omp_get_num_procs();
  const bool periodic = cfg->model.end_wall == DRUMCA_WALL_PERIODIC;
  rs->rank = drumca_world_rank();
  const drumca_mpi_hooks *mpi = drumca_mpi_hooks_get();
  if (drumca_world_active() && cfg->sectors > 0) {
    drumca_status st = mpi->start(rs, err);
    if (st != DRUMCA_OK)
      return st;
    st = alloc_observers(rs, periodic && mpi->ranks(rs) == 1, err);
    return mpi->agree_run(rs, st, err);
  }
  drumca_status st =
      rs->init_sigma != NULL
          ? drumca_sim_new_from(&cfg->model, rs->init_sigma, &rs->sim, err)
          : drumca_sim_new(&cfg->model, &rs->sim, err);
  if (st == DRUMCA_OK)
    st = drumca_sim_set_engine(rs->sim, cfg->engine, err);
  if (st == DRUMCA_OK && cfg->sectors > 0)
    st = drumca_sim_set_sectors(rs->sim, cfg->sectors, cfg->threads, err);
  if (st == DRUMCA_OK)
    st = alloc_observers(rs, periodic, err);
  return st;
}

void run_part_free(drumca_run *rs) {
  drumca_averages_free(rs->avg);
  drumca_observer_free(rs->obs);
  rs->avg = NULL;
  rs->obs = NULL;
  if (rs->dist != NULL) {
    drumca_mpi_hooks_get()->free(rs);
    rs->dist = NULL;
    rs->sim = NULL;
    return;
  }
  drumca_sim_free(rs->sim);
  rs->sim = NULL;
}

drumca_status run_part_step(drumca_run *rs, drumca_error *err) {
  if (rs->dist != NULL)
    return drumca_mpi_hooks_get()->step(rs, err);
  return drumca_sim_step(rs->sim, err);
}

void run_part_observe(drumca_run *rs, drumca_sample *s) {
  if (rs->dist != NULL) {
    drumca_mpi_hooks_get()->observe(rs, s);
    return;
  }
  drumca_observe(rs->obs, rs->sim->lat, s);
}

void run_part_add_profile(drumca_run *rs) {
  if (rs->dist != NULL) {
    drumca_mpi_hooks_get()->add_profile(rs);
    return;
  }
  drumca_observer_add_profile(rs->obs, rs->sim->lat);
}

void run_part_counters(drumca_run *rs, uint64_t *attempts, uint64_t *accepted) {
  if (rs->dist != NULL) {
    drumca_mpi_hooks_get()->counters(rs, attempts, accepted);
    return;
  }
  *attempts = rs->sim->attempts;
  *accepted = rs->sim->accepted;
}

drumca_status run_part_agree(drumca_run *rs, drumca_status st,
                             drumca_error *err) {
  if (rs->dist != NULL)
    return drumca_mpi_hooks_get()->agree_run(rs, st, err);
  return st;
}

int run_part_stop(drumca_run *rs, int sig) {
  return rs->dist != NULL ? drumca_world_max_int(sig) : sig;
}

drumca_status run_part_snapshot(drumca_run *rs, drumca_error *err) {
  if (rs->dist != NULL)
    return drumca_mpi_hooks_get()->snapshot(rs, err);
  const drumca_lattice *lat = rs->sim->lat;
  char name[64];
  snprintf(name, sizeof name, "sigma_%ld.npy", rs->sim->t);
  const size_t shape[3] = {(size_t)lat->nx, (size_t)lat->ny, (size_t)lat->nz};
  drumca_status st = drumca_npy_write(run_path(rs, name), DRUMCA_NPY_U8,
                                      lat->sigma, shape, 3, err);
  if (st != DRUMCA_OK)
    return st;
  snprintf(name, sizeof name, "sigma_%ld.vti", rs->sim->t);
  const drumca_vti_meta meta = {rs->sim->t, &rs->cfg->model, rs->cfg->sectors};
  return drumca_vti_write(run_path(rs, name), lat, &meta, err);
}

const char *run_part_vti_suffix(const drumca_run *rs) {
  /* One rank writes the whole .vti itself (drumca_dist_write_snapshot). */
  if (rs->dist != NULL && drumca_mpi_hooks_get()->ranks(rs) > 1)
    return ".pvti";
  return ".vti";
}

drumca_status run_part_write_npy(drumca_run *rs, const char *name,
                                 drumca_npy_dtype dtype, const void *data,
                                 const size_t *shape, int ndim,
                                 drumca_error *err) {
  if (rs->dist != NULL)
    return drumca_mpi_hooks_get()->write_npy(rs, run_path(rs, name), dtype,
                                             data, shape, ndim, err);
  return drumca_npy_write(run_path(rs, name), dtype, data, shape, ndim, err);
}

drumca_status run_part_checkpoint(drumca_run *rs,
                                  const drumca_checkpoint_marks *marks,
                                  drumca_error *err) {
  if (rs->dist != NULL)
    return drumca_mpi_hooks_get()->checkpoint(rs, marks, err);
  return drumca_checkpoint_write(rs->cfg->out_dir, rs->cfg, rs->sim, rs->obs,
                                 rs->avg, marks, err);
}

drumca_status run_part_restore(drumca_run *rs, const char *path, int threads,
                               drumca_config *cfg,
                               drumca_checkpoint_marks *marks,
                               drumca_error *err) {
  rs->rank = drumca_world_rank();
  if (drumca_world_active())
    return drumca_mpi_hooks_get()->restore(rs, path, threads, cfg, marks, err);
  drumca_checkpoint ck;
  const drumca_status st = drumca_checkpoint_read(path, threads, &ck, err);
  if (st != DRUMCA_OK)
    return st;
  rs->sim = ck.sim;
  rs->obs = ck.obs;
  rs->avg = ck.avg;
  *cfg = ck.cfg;
  *marks = ck.marks;
  return DRUMCA_OK;
}
