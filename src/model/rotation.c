/*
 * rotation.c: Rule 2 of docs/model.md (see rotation.h). All-or-nothing: every
 * pair is checked for overflow before any column moves, so a failed
 * rotation leaves a valid state behind.
 */
#include "drumca/rotation.h"

#include <stdbool.h>
#include <string.h>

bool drumca_rotation_overflow(const drumca_lattice *lat, int y_lo, int y_hi,
                              int *x_out, int *y_out) {
  const int half = lat->nx / 2;
  for (int y = y_lo; y < y_hi; y++) {
    for (int xl = lat->nx - 1; xl >= half; xl--) {
      const int xh = lat->nx - 1 - xl;
      if (lat->h[drumca_col(lat, xl, y)] > 0 &&
          lat->h[drumca_col(lat, xh, y)] >= lat->nz) {
        *x_out = xh;
        *y_out = y;
        return true;
      }
    }
  }
  return false;
}

drumca_status drumca_rotation_overflow_error(drumca_error *err, int x, int y,
                                             int nz) {
  return drumca_fail(
      err, DRUMCA_EOVERFLOW,
      "overflow: the rotation would push column (x = %d, y = %d) past "
      "nz = %d; use a larger --nz or a smaller --fill/--h0",
      x, y, nz);
}

void drumca_rotate_slices(drumca_lattice *lat, int y_lo, int y_hi) {
  const int half = lat->nx / 2;
  const size_t nz = (size_t)lat->nz;
  for (int xl = half; xl < lat->nx; xl++) {
    const int xh = lat->nx - 1 - xl;
    for (int y = y_lo; y < y_hi; y++) {
      const size_t cl = drumca_col(lat, xl, y), ch = drumca_col(lat, xh, y);
      const int32_t hl = lat->h[cl], hh = lat->h[ch];
      if (hl == 0)
        continue;
      uint8_t *low = lat->sigma + cl * nz, *high = lat->sigma + ch * nz;
      const uint8_t bottom = low[0];
      memmove(low, low + 1, (size_t)(hl - 1));
      low[hl - 1] = 0;
      memmove(high + 1, high, (size_t)hh);
      high[0] = bottom;
      lat->h[cl] = hl - 1;
      lat->h[ch] = hh + 1;
    }
  }
}

drumca_status drumca_rotate(drumca_lattice *lat, drumca_error *err) {
  int xo, yo;
  if (drumca_rotation_overflow(lat, 0, lat->ny, &xo, &yo))
    return drumca_rotation_overflow_error(err, xo, yo, lat->nz);
  drumca_rotate_slices(lat, 0, lat->ny);
  return DRUMCA_OK;
}
