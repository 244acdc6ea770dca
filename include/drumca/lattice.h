/*
 * lattice.h: the state of the drum, sigma(x,y,z) and the column heights.
 *
 * Layout: sigma is one byte a cell in C order (x, y, z), z fastest, so a
 * column is contiguous and a snapshot is the array as it lies in memory.
 *
 * Invariant (docs/model.md, "Coordinates and state"): sigma(x,y,z) != 0
 * exactly when z < h(x,y); every column is packed by gravity. Each function
 * below keeps it.
 */
#ifndef DRUMCA_LATTICE_H
#define DRUMCA_LATTICE_H

#include <stddef.h>
#include <stdint.h>

#include "drumca/params.h"
#include "drumca/rng.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { DRUMCA_EMPTY = 0, DRUMCA_A = 1, DRUMCA_B = 2 };

typedef struct drumca_lattice {
  int nx, ny, nz;
  uint8_t *sigma; /* nx*ny*nz cells */
  int32_t *h;     /* nx*ny column heights, index x*ny + y */
} drumca_lattice;

/* Index of column (x, y) in h; the column's cells start at col * nz. */
static inline size_t drumca_col(const drumca_lattice *lat, int x, int y) {
  return (size_t)x * (size_t)lat->ny + (size_t)y;
}

static inline uint8_t *drumca_column(drumca_lattice *lat, int x, int y) {
  return lat->sigma + drumca_col(lat, x, y) * (size_t)lat->nz;
}

static inline uint8_t drumca_cell(const drumca_lattice *lat, int x, int y,
                                  int z) {
  return lat->sigma[drumca_col(lat, x, y) * (size_t)lat->nz + (size_t)z];
}

/* Bytes an nx*ny*nz lattice needs, or 0 if that overflows size_t. */
size_t drumca_lattice_bytes(int nx, int ny, int nz);

/* Allocates an empty lattice into *out. DRUMCA_OK, or with *out NULL and
 * err set: DRUMCA_EINVAL (too large to address), DRUMCA_ENOMEM (naming the
 * bytes it would need). The caller owns the result and frees it with
 * drumca_lattice_free. */
drumca_status drumca_lattice_alloc(int nx, int ny, int nz, drumca_lattice **out,
                                   drumca_error *err);

/* Frees lat and its arrays; NULL is a no-op. */
void drumca_lattice_free(drumca_lattice *lat);

/* The initial state of docs/model.md: every column filled to h0, exactly
 * round(lambda * N) of the N particles A, placed by a Fisher-Yates shuffle
 * drawn from rng (one drumca_rng_below per position, from the last down). */
void drumca_lattice_init_mixed(drumca_lattice *lat, int h0, double lambda,
                               drumca_rng *rng);

/* The slices of drumca_lattice_init_mixed's state that lat holds when it
 * is a part of an nx x ny_global lattice: its slice y is the whole's slice
 * (y_first + y) mod ny_global. Draws what drumca_lattice_init_mixed draws,
 * so rng ends where it would; needs one bit a particle of the whole while
 * it runs. DRUMCA_OK, or DRUMCA_ENOMEM with err set (lat unchanged). */
drumca_status drumca_lattice_init_mixed_slices(drumca_lattice *lat,
                                               int ny_global, int y_first,
                                               int h0, double lambda,
                                               drumca_rng *rng,
                                               drumca_error *err);

/* Counts particles of each species: counts[1] A, counts[2] B. */
void drumca_lattice_count(const drumca_lattice *lat, uint64_t counts[3]);

/* Checks the packing invariant, that every cell holds 0, 1 or 2 and that
 * 0 <= h <= nz. Returns DRUMCA_OK, or DRUMCA_EFORMAT naming the first column
 * that breaks it. */
drumca_status drumca_lattice_check(const drumca_lattice *lat,
                                   drumca_error *err);

/* Checks that sigma (nx * ny * nz bytes, this layout) is a state drumca
 * can run (a given initial state, init.h): every code 0, 1 or 2 and
 * every column packed. Returns DRUMCA_OK with the
 * counts (when not NULL: counts[1] A grains, counts[2] B, counts[0] empty
 * cells), or DRUMCA_EINVAL naming `name` and the first cell at fault:
 * "NAME: cell (x=1, y=2, z=3) holds 7, not 0 (empty), 1 (A) or 2 (B)",
 * "NAME: column (x=3, y=17) has an empty cell at z=4 under a grain". */
drumca_status drumca_sigma_check(const uint8_t *sigma, int nx, int ny, int nz,
                                 const char *name, uint64_t counts[3],
                                 drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
