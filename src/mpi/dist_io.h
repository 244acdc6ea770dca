/*
 * dist_io.h (private to the library): the files of an MPI run that no rank
 * could write alone, written in parallel with MPI-IO: the whole drum's
 * .npy arrays and snapshots (dist.h's decomposition, io's formats).
 *
 * Invariant: every function is collective over the part's communicator
 * and returns the same status on every rank; a file appears under its name
 * only complete (PATH.tmp, synced, renamed by rank 0, the directory
 * synced).
 */
#ifndef DRUMCA_IO_DIST_IO_H
#define DRUMCA_IO_DIST_IO_H

#include <stddef.h>

#include "drumca/npy.h"
#include "drumca/status.h"
#include "mpi/dist.h"

/* Writes an .npy of the whole drum's array `shape` (ndim dims, shape[y_axis]
 * the whole ny) from each rank's part `local`, laid out alike but with the
 * part's ny (ghosts included) along y_axis: every rank writes its own
 * slices straight into PATH.tmp with MPI-IO, then rank 0 renames it to
 * PATH. The file is byte for byte what drumca_npy_write gives on the whole
 * array. DRUMCA_OK or DRUMCA_EIO naming the path, agreed. */
drumca_status drumca_dist_write_npy(const drumca_dist *d, const char *path,
                                    drumca_npy_dtype dtype, const void *local,
                                    const size_t *shape, int ndim, int y_axis,
                                    drumca_error *err);

/* A snapshot of sigma: DIR/sigma_<t>.npy (drumca_dist_write_npy) and the
 * VTK view: one rank writes DIR/sigma_<t>.vti as drumca_vti_write does;
 * several write a piece each, DIR/sigma_<t>_<rank>.vti, tied together by
 * DIR/sigma_<t>.pvti from rank 0. DRUMCA_OK or the first failure, agreed. */
drumca_status drumca_dist_write_snapshot(const drumca_dist *d, const char *dir,
                                         drumca_error *err);

#endif
