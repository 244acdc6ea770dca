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

#include "drumca/lattice.h"
#include "drumca/status.h"

/* Writes lat's sigma to path. DRUMCA_OK, DRUMCA_ENOMEM, or DRUMCA_EIO naming
 * the path. */
drumca_status drumca_vti_write(const char *path, const drumca_lattice *lat,
                               drumca_error *err);

#endif
