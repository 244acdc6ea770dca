/*
 * testutil.h: helpers shared by the unit tests: building lattices by hand
 * column by column, comparing them, and the constructors in the form a
 * test line wants (the object or NULL).
 */
#ifndef DRUMCA_TESTUTIL_H
#define DRUMCA_TESTUTIL_H

#include <string.h>

#include "drumca/averages.h"
#include "drumca/lattice.h"
#include "drumca/observe.h"
#include "drumca/sim.h"

/* drumca_sim_new, drumca_observer_new and drumca_averages_new giving the
 * object, NULL on failure (err, which may be NULL, says why). The
 * simulation runs the reference engine, not drumca_sim_new's fast default:
 * the tests hold the other engines against it, and some edit its lattice
 * by hand, which the reference, caching nothing, sees at once. */
static inline drumca_sim *sim_or_null(const drumca_params *p,
                                      drumca_error *err) {
  drumca_sim *sim;
  if (drumca_sim_new(p, &sim, err) != DRUMCA_OK)
    return NULL;
  if (drumca_sim_set_engine(sim, DRUMCA_ENGINE_REFERENCE, err) != DRUMCA_OK) {
    drumca_sim_free(sim);
    return NULL;
  }
  return sim;
}
static inline drumca_observer *observer_or_null(int nx, int ny,
                                                drumca_error *err) {
  drumca_observer *obs;
  return drumca_observer_new(nx, ny, &obs, err) == DRUMCA_OK ? obs : NULL;
}
static inline drumca_averages *averages_or_null(int nx, int ny, bool periodic_y,
                                                drumca_error *err) {
  drumca_averages *avg;
  return drumca_averages_new(nx, ny, periodic_y, &avg, err) == DRUMCA_OK ? avg
                                                                         : NULL;
}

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
