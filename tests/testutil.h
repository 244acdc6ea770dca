/*
 * testutil.h: helpers shared by the unit tests: building lattices by hand
 * column by column, and comparing them.
 */
#ifndef DRUMCA_TESTUTIL_H
#define DRUMCA_TESTUTIL_H

#include <string.h>

#include "drumca/lattice.h"

/* Sets column (x, y) from a string read bottom to top: 'A', 'B'. */
static inline void set_col(drumca_lattice *lat, int x, int y, const char *s) {
  uint8_t *c = drumca_column(lat, x, y);
  memset(c, 0, (size_t)lat->nz);
  int n = 0;
  for (; s[n]; n++)
    c[n] = s[n] == 'A' ? DRUMCA_A : DRUMCA_B;
  lat->h[drumca_col(lat, x, y)] = n;
}

/* Writes column (x, y) bottom to top into buf as 'A'/'B' characters. */
static inline const char *col_str(const drumca_lattice *lat, int x, int y,
                                  char *buf) {
  const int h = lat->h[drumca_col(lat, x, y)];
  for (int z = 0; z < h; z++)
    buf[z] = drumca_cell(lat, x, y, z) == DRUMCA_A ? 'A' : 'B';
  buf[h] = '\0';
  return buf;
}

/* Fills every column with the same string. */
static inline void fill_all(drumca_lattice *lat, const char *s) {
  for (int x = 0; x < lat->nx; x++)
    for (int y = 0; y < lat->ny; y++)
      set_col(lat, x, y, s);
}

#endif
