/*
 * dist_io.c: dist_io.h, the parallel files of an MPI run.
 *
 * Invariant: as dist_io.h; every rank's MPI_File_sync and MPI_File_close
 * come before rank 0 installs the file (drumca_atomic_install: fsync,
 * rename, the directory's fsync), whose every failure is the write's.
 */
#define _POSIX_C_SOURCE 200809L
#include "mpi/dist_io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "drumca/vti.h"
#include "engine/sim_internal.h"
#include "io/atomic_file.h"
#include "io/out_file.h"

/* ------------------------------------------------------ parallel files -- */

static drumca_status mpi_io_fail(drumca_error *err, int code, const char *what,
                                 const char *path) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(code, text, &len);
  return drumca_fail(err, DRUMCA_EIO, "cannot %s %s: %s", what, path, text);
}

drumca_status drumca_dist_write_npy(const drumca_dist *d, const char *path,
                                    drumca_npy_dtype dtype, const void *local,
                                    const size_t *shape, int ndim, int y_axis,
                                    drumca_error *err) {
  char header[DRUMCA_NPY_HEADER_MAX];
  const size_t hlen =
      drumca_npy_header(header, sizeof header, dtype, shape, ndim);
  char tmp[4200];
  drumca_status st = DRUMCA_OK;
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
    st = drumca_fail(err, DRUMCA_EINVAL, "npy %s: path too long", path);
  else if (hlen == 0 || ndim > 4)
    st = drumca_fail(err, DRUMCA_EINVAL, "npy %s: bad shape", path);
  /* MPI_File_open cannot take O_NOFOLLOW: rank 0 creates tmp afresh
   * (out_file.h), and the ranks open that file without creating one, so no
   * rank writes through a link at tmp. */
  bool made = false;
  if (st == DRUMCA_OK && d->rank == 0) {
    int fd;
    st = drumca_out_temp(tmp, &fd, err);
    made = st == DRUMCA_OK;
    if (made)
      close(fd);
  }
  st = drumca_dist_agree(d, st, err);
  if (st != DRUMCA_OK) {
    if (made)
      unlink(tmp);
    return st;
  }
  int file_sizes[4], mem_sizes[4], sub[4], file_start[4], mem_start[4];
  for (int i = 0; i < ndim; i++) {
    file_sizes[i] = mem_sizes[i] = sub[i] = (int)shape[i];
    file_start[i] = mem_start[i] = 0;
  }
  file_sizes[y_axis] = d->global.ny;
  mem_sizes[y_axis] = d->sim->lat->ny;
  sub[y_axis] = d->y_count;
  file_start[y_axis] = d->y_first;
  mem_start[y_axis] = d->ghost_lo;
  MPI_Datatype item, file_type, mem_type;
  MPI_Type_contiguous((int)drumca_npy_itemsize(dtype), MPI_BYTE, &item);
  MPI_Type_commit(&item);
  MPI_Type_create_subarray(ndim, file_sizes, sub, file_start, MPI_ORDER_C, item,
                           &file_type);
  MPI_Type_create_subarray(ndim, mem_sizes, sub, mem_start, MPI_ORDER_C, item,
                           &mem_type);
  MPI_Type_commit(&file_type);
  MPI_Type_commit(&mem_type);

  MPI_File fh;
  int rc = MPI_File_open(d->comm, tmp, MPI_MODE_WRONLY, MPI_INFO_NULL, &fh);
  if (rc != MPI_SUCCESS)
    st = mpi_io_fail(err, rc, "open", tmp);
  st = drumca_dist_agree(d, st, err);
  if (st == DRUMCA_OK) {
    size_t total = drumca_npy_itemsize(dtype);
    for (int i = 0; i < ndim; i++)
      total *= i == y_axis ? (size_t)d->global.ny : shape[i];
    rc = MPI_File_set_size(fh, (MPI_Offset)(hlen + total));
    if (rc == MPI_SUCCESS && d->rank == 0)
      rc = MPI_File_write_at(fh, 0, header, (int)hlen, MPI_BYTE,
                             MPI_STATUS_IGNORE);
    if (rc == MPI_SUCCESS)
      rc = MPI_File_set_view(fh, (MPI_Offset)hlen, item, file_type, "native",
                             MPI_INFO_NULL);
    if (rc == MPI_SUCCESS)
      rc = MPI_File_write_all(fh, local, 1, mem_type, MPI_STATUS_IGNORE);
    if (rc == MPI_SUCCESS)
      rc = MPI_File_sync(fh);
    const int rc_close = MPI_File_close(&fh);
    if (rc == MPI_SUCCESS)
      rc = rc_close;
    if (rc != MPI_SUCCESS)
      st = mpi_io_fail(err, rc, "write", tmp);
    st = drumca_dist_agree(d, st, err);
  }
  if (d->rank == 0) {
    /* Every rank has synced and closed tmp; one rank installs it. */
    if (st == DRUMCA_OK)
      st = drumca_atomic_install(tmp, path, err);
    else
      unlink(tmp);
  }
  MPI_Type_free(&mem_type);
  MPI_Type_free(&file_type);
  MPI_Type_free(&item);
  return drumca_dist_agree(d, st, err);
}

drumca_status drumca_dist_write_snapshot(const drumca_dist *d, const char *dir,
                                         drumca_error *err) {
  const drumca_lattice *lat = d->sim->lat;
  const long t = d->sim->t;
  char path[4200];
  snprintf(path, sizeof path, "%s/sigma_%ld.npy", dir, t);
  const size_t shape[3] = {(size_t)lat->nx, (size_t)d->global.ny,
                           (size_t)lat->nz};
  drumca_status st = drumca_dist_write_npy(d, path, DRUMCA_NPY_U8, lat->sigma,
                                           shape, 3, 1, err);
  if (st != DRUMCA_OK)
    return st;
  const drumca_vti_meta meta = {t, &d->global, d->k};
  if (d->size == 1) {
    snprintf(path, sizeof path, "%s/sigma_%ld.vti", dir, t);
    return drumca_dist_agree(d, drumca_vti_write(path, lat, &meta, err), err);
  }
  /* Each piece holds its own cells, no ghost: neighbouring pieces meet on
   * a plane of points, which VTK's cell data does not duplicate. */
  snprintf(path, sizeof path, "%s/sigma_%ld_%d.vti", dir, t, d->rank);
  st = drumca_vti_write_slices(path, lat, d->ghost_lo, d->ghost_lo + d->y_count,
                               d->y_first, &meta, err);
  st = drumca_dist_agree(d, st, err);
  if (st != DRUMCA_OK || d->rank != 0)
    return drumca_dist_agree(d, st, err);
  char **names = calloc((size_t)d->size, sizeof *names);
  for (int r = 0; names != NULL && r < d->size; r++) {
    names[r] = malloc(64);
    if (names[r] == NULL)
      break;
    snprintf(names[r], 64, "sigma_%ld_%d.vti", t, r);
  }
  bool named = names != NULL;
  for (int r = 0; named && r < d->size; r++)
    named = names[r] != NULL;
  if (!named)
    st = drumca_fail(err, DRUMCA_ENOMEM, "out of memory writing a snapshot");
  snprintf(path, sizeof path, "%s/sigma_%ld.pvti", dir, t);
  if (st == DRUMCA_OK)
    st = drumca_pvti_write(path, lat->nx, d->global.ny, lat->nz, d->size,
                           d->all_first, d->all_count,
                           (const char *const *)names, err);
  for (int r = 0; names != NULL && r < d->size; r++)
    free(names[r]);
  free(names);
  return drumca_dist_agree(d, st, err);
}
