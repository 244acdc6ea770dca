/*
 * dist.c: the sector mode over MPI ranks (see dist.h): the layout, the
 * step with its ghost exchange, and the reductions that give the whole
 * drum's observables without any rank holding it (its parallel files are
 * src/mpi/dist_io.c's).
 *
 * Invariant: between passes every ghost slice equals its owner's slice,
 * and the fast engine's padded heights equal the part's lattice (received
 * slices are reloaded with drumca_fast_reload_columns).
 */
#define _POSIX_C_SOURCE 200809L
#include "mpi/dist.h"

#include <limits.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/barrier.h"
#include "engine/sim_internal.h"
#include "drumca/rotation.h"
#include "engine/fast.h"
#include "engine/sectors.h"

/* ------------------------------------------------------------- layout -- */

/* Slab i of k along ny: [i ny / k, (i + 1) ny / k), as drumca_sim_set_sectors.
 */
static int slab_start(int ny, int k, int i) {
  return (int)((int64_t)i * ny / k);
}

int drumca_dist_slab_first(int rank, int size, int k) {
  return (int)((int64_t)rank * k / size);
}

static int slab_first_of(int rank, int size, int k) {
  return drumca_dist_slab_first(rank, size, k);
}

drumca_status drumca_mpi_agree(MPI_Comm comm, drumca_status st,
                               drumca_error *err) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int mine = st != DRUMCA_OK ? rank : size;
  int first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size)
    return DRUMCA_OK;
  int code = (int)st;
  MPI_Bcast(&code, 1, MPI_INT, first, comm);
  char scratch[DRUMCA_ERROR_LEN];
  MPI_Bcast(err != NULL ? err->msg : scratch, DRUMCA_ERROR_LEN, MPI_CHAR, first,
            comm);
  return (drumca_status)code;
}

drumca_status drumca_dist_agree(const drumca_dist *d, drumca_status st,
                                drumca_error *err) {
  return drumca_mpi_agree(d->comm, st, err);
}

void drumca_dist_free(drumca_dist *d) {
  if (d == NULL)
    return;
  drumca_sim_free(d->sim);
  free(d->buf[0]);
  free(d->buf[1]);
  free(d->all_first);
  free(d->all_count);
  free(d->rho);
  free(d->h_x);
  free(d->h_x_sum);
  free(d);
}

/* The part's sectors: its slabs, at their local place, each with the
 * stream of its index in the whole (1 + index). */
static drumca_status set_local_sectors(drumca_dist *d, int threads,
                                       drumca_error *err) {
  drumca_sim *sim = d->sim;
  sim->sectors = calloc((size_t)d->slab_count, sizeof *sim->sectors);
  if (sim->sectors == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory for %d sectors",
                       d->slab_count);
  const int ny = d->global.ny;
  for (int i = 0; i < d->slab_count; i++) {
    const int g = d->slab_first + i;
    const int y0 = slab_start(ny, d->k, g), y1 = slab_start(ny, d->k, g + 1);
    drumca_sector *s = &sim->sectors[i];
    s->y0 = d->ghost_lo + (y0 - d->y_first);
    s->width = y1 - y0;
    s->width_inverse = UINT64_MAX / (uint64_t)s->width;
    drumca_rng_seed(&s->rng, d->global.seed, (uint64_t)g + 1);
  }
  sim->n_sectors = d->slab_count;
  sim->threads = threads;
  return DRUMCA_OK;
}

static drumca_status alloc_part(drumca_dist *d, int threads,
                                drumca_engine engine, bool draw,
                                drumca_error *err) {
  const drumca_params *p = &d->global;
  const bool periodic = p->end_wall == DRUMCA_WALL_PERIODIC;
  d->slab_first = slab_first_of(d->rank, d->size, d->k);
  d->slab_count = slab_first_of(d->rank + 1, d->size, d->k) - d->slab_first;
  for (int r = 0; r < d->size; r++) {
    const int s0 = slab_first_of(r, d->size, d->k);
    const int s1 = slab_first_of(r + 1, d->size, d->k);
    d->all_first[r] = slab_start(p->ny, d->k, s0);
    d->all_count[r] = slab_start(p->ny, d->k, s1) - d->all_first[r];
  }
  d->y_first = d->all_first[d->rank];
  d->y_count = d->all_count[d->rank];
  const bool alone = d->size == 1;
  d->ghost_lo = !alone && (periodic || d->rank > 0) ? DRUMCA_DIST_GHOST : 0;
  d->ghost_hi =
      !alone && (periodic || d->rank < d->size - 1) ? DRUMCA_DIST_GHOST : 0;
  d->neighbour[0] =
      d->ghost_lo > 0 ? (d->rank + d->size - 1) % d->size : MPI_PROC_NULL;
  d->neighbour[1] = d->ghost_hi > 0 ? (d->rank + 1) % d->size : MPI_PROC_NULL;

  /* The part is a drum of its own whose ends are never reached when they
   * are inner edges (see dist.h), so their wall rule does not matter; a
   * periodic whole cut in pieces has only inner edges. */
  drumca_params local = *p;
  local.ny = d->ghost_lo + d->y_count + d->ghost_hi;
  if (!alone && periodic)
    local.end_wall = DRUMCA_WALL_EMPTY;
  drumca_status st = drumca_sim_new_blank(&local, &d->sim, err);
  if (st != DRUMCA_OK)
    return st;
  st = set_local_sectors(d, threads, err);
  if (st != DRUMCA_OK)
    return st;
  const size_t nx = (size_t)p->nx;
  /* A pass sends DRUMCA_DIST_SENT slices; filling the ghosts sends
   * DRUMCA_DIST_GHOST and takes as many through the same buffer. */
  const size_t slice = nx * ((size_t)p->nz + sizeof(int32_t));
  d->buf_bytes = slice * DRUMCA_DIST_SENT;
  const size_t room =
      slice * DRUMCA_REACH_MAX(DRUMCA_DIST_SENT, 2 * DRUMCA_DIST_GHOST);
  d->buf[0] = malloc(room);
  d->buf[1] = malloc(room);
  d->rho = malloc((size_t)d->y_count * sizeof *d->rho);
  d->h_x = malloc(nx * sizeof *d->h_x);
  d->h_x_sum = malloc(nx * sizeof *d->h_x_sum);
  if (d->buf[0] == NULL || d->buf[1] == NULL || d->rho == NULL ||
      d->h_x == NULL || d->h_x_sum == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory for the exchange buffers");
  if (!draw)
    return DRUMCA_OK;
  st = drumca_lattice_init_mixed_slices(
      d->sim->lat, p->ny, d->y_first - d->ghost_lo, drumca_params_h0(p),
      p->lambda, &d->sim->rng, err);
  if (st == DRUMCA_OK)
    st = drumca_sim_set_engine(d->sim, engine, err);
  return st;
}

drumca_status drumca_dist_alloc(MPI_Comm comm, const drumca_params *p, int k,
                                int threads, drumca_engine engine, bool draw,
                                drumca_dist **out, drumca_error *err) {
  *out = NULL;
  drumca_dist probe = {.comm = comm};
  MPI_Comm_rank(comm, &probe.rank);
  MPI_Comm_size(comm, &probe.size);
  drumca_status st = drumca_params_validate(p, err);
  if (st == DRUMCA_OK)
    st = drumca_sectors_validate(p, k, threads, err);
  if (st == DRUMCA_OK && k < probe.size)
    st = drumca_fail(err, DRUMCA_EINVAL,
                     "%d MPI ranks need at least as many sectors, not "
                     "--sectors %d",
                     probe.size, k);
  if (st == DRUMCA_OK && threads < 1)
    st = drumca_fail(err, DRUMCA_EINVAL, "threads = %d must be >= 1", threads);
  drumca_dist *d = NULL;
  if (st == DRUMCA_OK) {
    d = calloc(1, sizeof *d);
    if (d != NULL) {
      *d = probe;
      d->global = *p;
      d->k = k;
      d->all_first = calloc((size_t)probe.size, sizeof *d->all_first);
      d->all_count = calloc((size_t)probe.size, sizeof *d->all_count);
    }
    if (d == NULL || d->all_first == NULL || d->all_count == NULL)
      st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory for an MPI layout");
    else
      st = alloc_part(d, threads, engine, draw, err);
  }
  st = drumca_dist_agree(&probe, st, err);
  if (st != DRUMCA_OK) {
    drumca_dist_free(d);
    return st;
  }
  *out = d;
  return DRUMCA_OK;
}

drumca_status drumca_dist_prime(drumca_dist *d, drumca_engine engine,
                                drumca_error *err) {
  return drumca_dist_agree(d, drumca_sim_set_engine(d->sim, engine, err), err);
}

/* ----------------------------------------------------------- exchange -- */

/* n slices from local slice y on, every x: cells, then heights. */
static void pack(const drumca_lattice *lat, int y, int n, uint8_t *buf) {
  const size_t nz = (size_t)lat->nz, m = (size_t)n;
  for (int x = 0; x < lat->nx; x++) {
    const size_t c = drumca_col(lat, x, y);
    memcpy(buf, lat->sigma + c * nz, m * nz);
    memcpy(buf + m * nz, lat->h + c, m * sizeof(int32_t));
    buf += m * (nz + sizeof(int32_t));
  }
}

static void unpack(drumca_lattice *lat, int y, int n, const uint8_t *buf) {
  const size_t nz = (size_t)lat->nz, m = (size_t)n;
  for (int x = 0; x < lat->nx; x++) {
    const size_t c = drumca_col(lat, x, y);
    memcpy(lat->sigma + c * nz, buf, m * nz);
    memcpy(lat->h + c, buf + m * nz, m * sizeof(int32_t));
    buf += m * (nz + sizeof(int32_t));
  }
}

/* After a pass of `colour`: across each inner edge, the side whose edge
 * slab was active sends the three slices around the edge it may have
 * written, the idle side takes them. A message crossing my low edge lands
 * at my neighbour's high edge, so its tag names the receiver's side. */
static void exchange(drumca_dist *d, int colour) {
  drumca_sim *sim = d->sim;
  const int own_lo = d->ghost_lo, own_hi = d->ghost_lo + d->y_count;
  MPI_Request req[2];
  int at[2] = {-1, -1}; /* the first local slice received per side */
  int n = 0;
  for (int side = 0; side < 2; side++) {
    const int peer = d->neighbour[side];
    if (peer == MPI_PROC_NULL)
      continue;
    const int edge_slab =
        side == 0 ? d->slab_first : d->slab_first + d->slab_count - 1;
    const int count = (int)d->buf_bytes;
    if (edge_slab % 2 == colour) {
      pack(sim->lat,
           side == 0 ? own_lo - DRUMCA_SLIDE_WRITE_REACH
                     : own_hi - DRUMCA_DIST_GHOST,
           DRUMCA_DIST_SENT, d->buf[side]);
      MPI_Isend(d->buf[side], count, MPI_BYTE, peer, 1 - side, d->comm,
                &req[n++]);
    } else {
      at[side] = side == 0 ? own_lo - DRUMCA_DIST_GHOST
                           : own_hi - DRUMCA_SLIDE_WRITE_REACH;
      MPI_Irecv(d->buf[side], count, MPI_BYTE, peer, side, d->comm, &req[n++]);
    }
  }
  MPI_Waitall(n, req, MPI_STATUSES_IGNORE);
  for (int side = 0; side < 2; side++) {
    if (at[side] < 0)
      continue;
    unpack(sim->lat, at[side], DRUMCA_DIST_SENT, d->buf[side]);
    sim->ops->reload_columns(sim, at[side], at[side] + DRUMCA_DIST_SENT);
  }
}

void drumca_dist_fill_ghosts(drumca_dist *d) {
  drumca_lattice *lat = d->sim->lat;
  const int own_lo = d->ghost_lo, own_hi = d->ghost_lo + d->y_count;
  const int g = DRUMCA_DIST_GHOST;
  const int count =
      (int)((size_t)lat->nx * (size_t)g * ((size_t)lat->nz + sizeof(int32_t)));
  uint8_t *out[2] = {d->buf[0], d->buf[1]};
  uint8_t *in[2] = {d->buf[0] + count, d->buf[1] + count};
  MPI_Request req[4];
  int n = 0;
  for (int side = 0; side < 2; side++) {
    const int peer = d->neighbour[side];
    if (peer == MPI_PROC_NULL)
      continue;
    pack(lat, side == 0 ? own_lo : own_hi - g, g, out[side]);
    MPI_Isend(out[side], count, MPI_BYTE, peer, 1 - side, d->comm, &req[n++]);
    MPI_Irecv(in[side], count, MPI_BYTE, peer, side, d->comm, &req[n++]);
  }
  MPI_Waitall(n, req, MPI_STATUSES_IGNORE);
  for (int side = 0; side < 2; side++)
    if (d->neighbour[side] != MPI_PROC_NULL)
      unpack(lat, side == 0 ? own_lo - g : own_hi, g, in[side]);
}

/* --------------------------------------------------------------- step -- */

drumca_status drumca_dist_step(drumca_dist *d, drumca_error *err) {
  drumca_sim *sim = d->sim;
  const long sweeps = sim->params.r;
  const uint64_t nx = (uint64_t)sim->params.nx;
  drumca_sector *sectors = sim->sectors;
  const int k = sim->n_sectors;
  for (int i = 0; i < k; i++)
    sectors[i].accepted = 0;
  /* MPI is called from the master thread only (MPI_THREAD_FUNNELED); the
   * barrier after it lets no thread start the next pass before the ghosts
   * are in. */
  drumca_barrier team;
  const int local_ny = sim->lat->ny;
  /* The first overflowing column of the whole, in drumca_rotate's order
   * (y, then x): the smallest key y * nx + x over the ranks. */
  long long first_key = LLONG_MAX;
#pragma omp parallel num_threads(sim->threads) if (sim->threads > 1)
  {
    /* The team's own barrier, as in sectors.c (barrier.h: it does not spin
     * away a core another process needs). */
#pragma omp single
    drumca_barrier_init(&team, omp_get_num_threads());
    const int me = omp_get_thread_num();
    for (long h = 0; h < 2 * sweeps;) {
      /* A run of passes of one colour goes as one, as in sectors.c, with one
       * exchange after it: the idle side of an edge stays idle all run. */
      const int colour =
          drumca_sector_colour(sim->t, sweeps, h / 2, (int)(h % 2));
      const long run = drumca_sector_run(sim->t, sweeps, h);
      const int first = (colour - d->slab_first % 2 + 2) % 2;
      int lo, hi;
      drumca_team_share((k - first + 1) / 2, me, team.n, &lo, &hi);
      for (int j = lo; j < hi; j++) {
        drumca_sector *sec = &sectors[first + 2 * j];
        const uint64_t n = (uint64_t)run * nx * (uint64_t)sec->width;
        sim->ops->sector_slides(sim, sec, n);
      }
      drumca_barrier_wait(&team);
      if (me == 0)
        exchange(d, colour);
      drumca_barrier_wait(&team);
      h += run;
    }
    /* The rotation, by the same team: the master learns from every rank
     * whether it would overflow; then each thread rotates its share of the
     * part's slices, ghosts included (copies of owned slices, which cannot
     * overflow now), in the engine's two phases (sim_internal.h). */
    if (me == 0) {
      int xo = 0, yo = 0;
      long long key = LLONG_MAX;
      if (drumca_rotation_overflow(sim->lat, d->ghost_lo,
                                   d->ghost_lo + d->y_count, &xo, &yo))
        key = (long long)(d->y_first + yo - d->ghost_lo) * (long long)nx + xo;
      MPI_Allreduce(&key, &first_key, 1, MPI_LONG_LONG, MPI_MIN, d->comm);
    }
    drumca_barrier_wait(&team);
    if (first_key == LLONG_MAX) {
      int lo, hi;
      drumca_team_share(local_ny, me, team.n, &lo, &hi);
      sim->ops->rotate_forget(sim, lo, hi);
      drumca_barrier_wait(&team);
      sim->ops->rotate_slices(sim, lo, hi);
    }
  }
  for (int i = 0; i < k; i++)
    sim->accepted += sectors[i].accepted;
  sim->attempts += (uint64_t)sweeps * nx * (uint64_t)d->y_count;
  if (first_key != LLONG_MAX)
    return drumca_rotation_overflow_error(err, (int)(first_key % (long long)nx),
                                          (int)(first_key / (long long)nx),
                                          sim->params.nz);
  sim->t++;
  sim->flux_steps += sim->flux != NULL;
  return DRUMCA_OK;
}

void drumca_dist_counters(const drumca_dist *d, uint64_t *attempts,
                          uint64_t *accepted) {
  const uint64_t mine[2] = {d->sim->attempts, d->sim->accepted};
  uint64_t all[2] = {0, 0};
  MPI_Allreduce(mine, all, 2, MPI_UINT64_T, MPI_SUM, d->comm);
  *attempts = all[0];
  *accepted = all[1];
}

/* ------------------------------------------------------------ observe -- */

void drumca_dist_observe(drumca_dist *d, drumca_observer *obs,
                         drumca_sample *out) {
  const drumca_lattice *lat = d->sim->lat;
  const int lo = d->ghost_lo, hi = d->ghost_lo + d->y_count;
  drumca_tally mine, all;
  drumca_tally_columns(lat, lo, hi, &mine, NULL);
  drumca_slice_counts(lat, lo, hi, d->rho);
  uint64_t *m = (uint64_t *)&mine, *a = (uint64_t *)&all;
  MPI_Reduce(m, a, DRUMCA_TALLY_SUMS, MPI_UINT64_T, MPI_SUM, 0, d->comm);
  MPI_Reduce(&mine.h_max, &all.h_max, 1, MPI_UINT64_T, MPI_MAX, 0, d->comm);
  MPI_Gatherv(d->rho, d->y_count, MPI_DOUBLE,
              d->rank == 0 ? drumca_observer_rho_buffer(obs) : NULL,
              d->all_count, d->all_first, MPI_DOUBLE, 0, d->comm);
  if (d->rank == 0)
    drumca_observe_tally(obs, &all, out);
}

void drumca_dist_add_profile(drumca_dist *d, drumca_observer *obs) {
  const drumca_lattice *lat = d->sim->lat;
  drumca_tally mine;
  drumca_tally_columns(lat, d->ghost_lo, d->ghost_lo + d->y_count, &mine,
                       d->h_x);
  MPI_Reduce(d->h_x, d->h_x_sum, lat->nx, MPI_UINT64_T, MPI_SUM, 0, d->comm);
  if (d->rank == 0)
    drumca_observer_add_profile_sums(obs, d->h_x_sum);
}
