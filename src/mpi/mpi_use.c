/*
 * mpi_use.c: drumca/mpi.h, the hooks of mpi_hooks.h over MPI_COMM_WORLD
 * and dist.h: the MPI branch of run_part.c and world.h, here so that
 * libdrumca links no MPI.
 *
 * Invariant: no call initialises MPI; each asks MPI_Initialized and
 * MPI_Finalized first (active), so a program that links libdrumca_mpi and
 * never starts MPI is one rank of one.
 */
#include "drumca/mpi.h"

#include "mpi/dist.h"
#include "mpi/dist_checkpoint.h"
#include "mpi/dist_io.h"
#include "run/mpi_hooks.h"

static bool active(void) {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  return init && !done;
}

static int rank(void) {
  int r = 0;
  if (active())
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

static int size(void) {
  int n = 1;
  if (active())
    MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

static int max_int(int value) {
  int out = value;
  if (active())
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

static drumca_status agree(drumca_status st, drumca_error *err) {
  return active() ? drumca_mpi_agree(MPI_COMM_WORLD, st, err) : st;
}

static drumca_status start(drumca_run *rs, drumca_error *err) {
  const drumca_config *cfg = rs->cfg;
  const drumca_status st =
      drumca_dist_alloc(MPI_COMM_WORLD, &cfg->model, cfg->sectors, cfg->threads,
                        cfg->engine, true, &rs->dist, err);
  if (st == DRUMCA_OK)
    rs->sim = rs->dist->sim;
  return st;
}

static drumca_status restore(drumca_run *rs, const char *path, int threads,
                             drumca_config *cfg, drumca_checkpoint_marks *marks,
                             drumca_error *err) {
  drumca_dist_checkpoint ck;
  const drumca_status st =
      drumca_dist_checkpoint_read(MPI_COMM_WORLD, path, threads, &ck, err);
  if (st != DRUMCA_OK)
    return st;
  rs->dist = ck.dist;
  rs->sim = ck.dist->sim;
  rs->obs = ck.obs;
  rs->avg = ck.avg;
  *cfg = ck.cfg;
  *marks = ck.marks;
  return DRUMCA_OK;
}

static void free_part(drumca_run *rs) { drumca_dist_free(rs->dist); }

static int ranks(const drumca_run *rs) { return rs->dist->size; }

static drumca_status step(drumca_run *rs, drumca_error *err) {
  return drumca_dist_step(rs->dist, err);
}

static void observe(drumca_run *rs, drumca_sample *s) {
  drumca_dist_observe(rs->dist, rs->rank == 0 ? rs->obs : NULL, s);
}

static void add_profile(drumca_run *rs) {
  drumca_dist_add_profile(rs->dist, rs->rank == 0 ? rs->obs : NULL);
}

static void counters(drumca_run *rs, uint64_t *attempts, uint64_t *accepted) {
  drumca_dist_counters(rs->dist, attempts, accepted);
}

static drumca_status agree_run(drumca_run *rs, drumca_status st,
                               drumca_error *err) {
  return drumca_dist_agree(rs->dist, st, err);
}

static drumca_status snapshot(drumca_run *rs, drumca_error *err) {
  return drumca_dist_write_snapshot(rs->dist, rs->cfg->out_dir, err);
}

static drumca_status write_npy(drumca_run *rs, const char *path,
                               drumca_npy_dtype dtype, const void *data,
                               const size_t *shape, int ndim,
                               drumca_error *err) {
  return drumca_dist_write_npy(rs->dist, path, dtype, data, shape, ndim,
                               ndim - 1, err);
}

static drumca_status checkpoint(drumca_run *rs,
                                const drumca_checkpoint_marks *marks,
                                drumca_error *err) {
  return drumca_dist_checkpoint_write(rs->dist, rs->cfg->out_dir, rs->cfg,
                                      rs->obs, rs->avg, marks, err);
}

static const drumca_mpi_hooks hooks = {
    .active = active,
    .rank = rank,
    .size = size,
    .max_int = max_int,
    .agree = agree,
    .start = start,
    .restore = restore,
    .free = free_part,
    .ranks = ranks,
    .step = step,
    .observe = observe,
    .add_profile = add_profile,
    .counters = counters,
    .agree_run = agree_run,
    .snapshot = snapshot,
    .write_npy = write_npy,
    .checkpoint = checkpoint,
};

void drumca_mpi_use(void) { drumca_mpi_hooks_set(&hooks); }
