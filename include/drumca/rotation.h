/*
 * rotation.h: Rule 2 of SPEC.md, one turn of the container.
 *
 * Reach: the rotation reads and writes the two columns (xl, y) and
 * (nx-1-xl, y) of each pair, for every y; no column of another y.
 */
#ifndef DRUMCA_ROTATION_H
#define DRUMCA_ROTATION_H

#include "drumca/lattice.h"
#include "drumca/status.h"

/* For every y and every low-side column xl >= nx/2 that is not empty, moves
 * its bottom particle to the bottom of the high-side column nx-1-xl (the low
 * column sinks one cell, the high one rises one). Conserves every species.
 *
 * Returns DRUMCA_OK, or DRUMCA_EOVERFLOW when some high column is full and
 * would be fed: then the lattice is left untouched and err names the first
 * such column (lowest y, then x) and suggests a remedy. */
drumca_status drumca_rotate(drumca_lattice *lat, drumca_error *err);

#endif
