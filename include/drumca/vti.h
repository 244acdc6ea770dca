/*
 * vti.h: VTK XML ImageData (.vti) snapshots of sigma, for ParaView.
 *
 * The file holds one UInt8 point array "sigma" on an nx x ny x nz grid with
 * spacing 1 and origin 0, in VTK order (x fastest), zlib-compressed in the
 * appended section (vtkZLibDataCompressor, UInt64 headers). Contouring it
 * at 0.5 and 1.5 gives the sigma = 1, 2 isosurfaces of the paper's Fig. 1.
 * Written to PATH.tmp, fsynced and renamed into place.
 */
#ifndef DRUMCA_VTI_H
#define DRUMCA_VTI_H

#include <stddef.h>

#include "drumca/lattice.h"
#include "drumca/status.h"

/* Writes lat's sigma to path. DRUMCA_OK, DRUMCA_ENOMEM, or DRUMCA_EIO naming
 * the path. */
drumca_status drumca_vti_write(const char *path, const drumca_lattice *lat,
                               drumca_error *err);

/* The slices y_lo <= y < y_hi of lat as a .vti of its own, its points at
 * y = y_origin .. y_origin + (y_hi - y_lo) - 1: one piece of a snapshot
 * that MPI ranks write in parallel, tied together by drumca_pvti_write.
 * Fails as drumca_vti_write, and with DRUMCA_EINVAL for an empty or
 * out-of-range slice range. */
drumca_status drumca_vti_write_slices(const char *path,
                                      const drumca_lattice *lat, int y_lo,
                                      int y_hi, int y_origin,
                                      drumca_error *err);

/* A .pvti (VTK parallel ImageData) index of an nx x ny x nz sigma cut into
 * n_pieces pieces along y: piece i holds y_first[i] .. + y_count[i] - 1 in
 * the file sources[i] (relative to the index). Written atomically.
 * DRUMCA_OK or DRUMCA_EIO naming the path. */
drumca_status drumca_pvti_write(const char *path, int nx, int ny, int nz,
                                int n_pieces, const int *y_first,
                                const int *y_count, const char *const *sources,
                                drumca_error *err);

/* A ParaView time series (.pvd collection) of the snapshots taken at the n
 * steps `steps` (ascending): each the file sigma_<t><suffix> (".vti", or
 * ".pvti" for an MPI run's index) beside the collection, with the step
 * number as its timestep, so ParaView's time axis counts steps. Written
 * atomically. DRUMCA_OK, or DRUMCA_EIO naming the path. */
drumca_status drumca_pvd_write(const char *path, const long *steps, size_t n,
                               const char *suffix, drumca_error *err);

#endif
