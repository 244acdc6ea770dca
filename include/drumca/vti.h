/*
 * vti.h: VTK XML ImageData (.vti) snapshots of sigma, for ParaView.
 *
 * The file holds one UInt8 cell array "sigma": cell (x, y, z) is the unit
 * cube [x, x+1] x [y, y+1] x [z, z+1] (extent 0..nx, 0..ny, 0..nz of
 * points, spacing 1, origin 0, so the bounds are the drum's), in VTK order
 * (x fastest), zlib-compressed in the appended section
 * (vtkZLibDataCompressor, UInt64 headers). Threshold on sigma >= 1 shows
 * the particles as cubes; Cell Data to Point Data then Contour at 0.5 and
 * 1.5 gives isosurfaces as in the paper's Fig. 1. With a drumca_vti_meta
 * the file's FieldData also holds the step and the model's parameters.
 * Written to PATH.tmp, fsynced and renamed into place.
 *
 * Why no point array beside it: an image's points and cells are fixed by
 * one extent, so a point form of sigma (nx x ny x nz points, as before)
 * cannot share the file with the cell form; keeping it would take a second
 * file per snapshot for what Cell Data to Point Data gives in ParaView, and
 * scripts that want the plain array have sigma_<t>.npy.
 */
#ifndef DRUMCA_VTI_H
#define DRUMCA_VTI_H

#include <stddef.h>

#include "drumca/lattice.h"
#include "drumca/params.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a snapshot's FieldData says: "step" (Int64), "drumca-version", and
 * with a model its parameters under run.json's names (nx, ny, nz, h0, fill
 * when h0 comes from it, faa, fab, fbb, r, lambda, seed as UInt64, the
 * walls, slide-unit, relax-cap, friction-side and self-term as strings)
 * and "sectors" (0: serial updating). */
typedef struct drumca_vti_meta {
  long step;
  const drumca_params *model; /* the whole drum's; NULL: only the step */
  int sectors;
} drumca_vti_meta;

/* Step 0 and no model (only "step" and "drumca-version" are written), to
 * fill in member by member; a braced list in member order, for C and C++. */
#define DRUMCA_VTI_META_INIT                                                   \
  { 0, NULL, 0 }

/* Writes lat's sigma to path, with meta's FieldData unless meta is NULL.
 * DRUMCA_OK, DRUMCA_ENOMEM, or DRUMCA_EIO naming the path. */
drumca_status drumca_vti_write(const char *path, const drumca_lattice *lat,
                               const drumca_vti_meta *meta, drumca_error *err);

/* The slices y_lo <= y < y_hi of lat as a .vti of its own, its cells at
 * y = y_origin .. y_origin + (y_hi - y_lo) - 1: one piece of a snapshot
 * that MPI ranks write in parallel, tied together by drumca_pvti_write.
 * Fails as drumca_vti_write, and with DRUMCA_EINVAL for an empty or
 * out-of-range slice range. */
drumca_status drumca_vti_write_slices(const char *path,
                                      const drumca_lattice *lat, int y_lo,
                                      int y_hi, int y_origin,
                                      const drumca_vti_meta *meta,
                                      drumca_error *err);

/* A .pvti (VTK parallel ImageData) index of an nx x ny x nz sigma cut into
 * n_pieces pieces along y: piece i holds the cells y_first[i] .. +
 * y_count[i] - 1 in the file sources[i] (relative to the index). Written
 * atomically. DRUMCA_OK or DRUMCA_EIO naming the path. */
drumca_status drumca_pvti_write(const char *path, int nx, int ny, int nz,
                                int n_pieces, const int *y_first,
                                const int *y_count, const char *const *sources,
                                drumca_error *err);

/* A ParaView time series (.pvd collection) of the snapshots taken at the n
 * steps `steps` (ascending): step i the file sigma_<t><suffixes[i]>
 * (".vti", or ".pvti" for the index of an MPI run's pieces: a run resumed
 * on another number of ranks has both kinds) beside the collection, with
 * the step number as its timestep, so ParaView's time axis counts steps.
 * Written atomically. DRUMCA_OK, or DRUMCA_EIO naming the path. */
drumca_status drumca_pvd_write(const char *path, const long *steps, size_t n,
                               const char *const *suffixes, drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
