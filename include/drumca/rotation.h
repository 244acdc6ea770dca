/*
 * rotation.h: Rule 2 of docs/model.md, one turn of the container.
 *
 * Reach: the rotation reads and writes the two columns (xl, y) and
 * (nx-1-xl, y) of each pair, for every y; no column of another y.
 */
#ifndef DRUMCA_ROTATION_H
#define DRUMCA_ROTATION_H

#include <stdbool.h>

#include "drumca/lattice.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* For every y and every low-side column xl >= nx/2 that is not empty, moves
 * its bottom particle to the bottom of the high-side column nx-1-xl (the low
 * column sinks one cell, the high one rises one). Conserves every species.
 *
 * Returns DRUMCA_OK, or DRUMCA_EOVERFLOW when some high column is full and
 * would be fed: then the lattice is left untouched and err names the first
 * such column (lowest y, then x) and suggests a remedy. */
drumca_status drumca_rotate(drumca_lattice *lat, drumca_error *err);

/* drumca_rotate for the slices y_lo <= y < y_hi only, with no overflow
 * check: the caller has made sure (drumca_rotation_overflow) that no column
 * of them overflows. Slices are independent, so disjoint ranges may be
 * rotated at once on different threads. */
void drumca_rotate_slices(drumca_lattice *lat, int y_lo, int y_hi);

/* Whether the rotation would overflow a column of the slices y_lo <= y <
 * y_hi; if so, the first such column in drumca_rotate's order is put in
 * (*x, *y). Reads only those slices. */
bool drumca_rotation_overflow(const drumca_lattice *lat, int y_lo, int y_hi,
                              int *x, int *y);

/* drumca_rotate's overflow error for column (x, y) of a drum nz tall:
 * returns DRUMCA_EOVERFLOW with err set. */
drumca_status drumca_rotation_overflow_error(drumca_error *err, int x, int y,
                                             int nz);

#ifdef __cplusplus
}
#endif

#endif
