/*
 * lattice.c: allocation, the mixed initial state, and invariant checks of
 * the drum lattice (see lattice.h).
 */
#include "drumca/lattice.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

size_t drumca_lattice_bytes(int nx, int ny, int nz) {
  if (nx <= 0 || ny <= 0 || nz <= 0)
    return 0;
  const size_t cols = (size_t)nx * (size_t)ny;
  if (cols / (size_t)nx != (size_t)ny)
    return 0;
  const size_t cells = cols * (size_t)nz;
  if (cells / (size_t)nz != cols)
    return 0;
  const size_t heights = cols * sizeof(int32_t);
  if (heights / sizeof(int32_t) != cols || cells + heights < cells)
    return 0;
  return cells + heights;
}

drumca_status drumca_lattice_alloc(int nx, int ny, int nz, drumca_lattice **out,
                                   drumca_error *err) {
  *out = NULL;
  const size_t bytes = drumca_lattice_bytes(nx, ny, nz);
  if (bytes == 0)
    return drumca_fail(err, DRUMCA_EINVAL,
                       "a %d x %d x %d lattice is too large to address", nx, ny,
                       nz);
  drumca_lattice *lat = calloc(1, sizeof *lat);
  if (lat == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating a lattice");
  lat->nx = nx;
  lat->ny = ny;
  lat->nz = nz;
  const size_t cols = (size_t)nx * (size_t)ny;
  lat->sigma = calloc(cols * (size_t)nz, 1);
  lat->h = calloc(cols, sizeof *lat->h);
  if (lat->sigma == NULL || lat->h == NULL) {
    drumca_lattice_free(lat);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory: a %d x %d x %d lattice needs %.3g GB",
                       nx, ny, nz, (double)bytes / 1e9);
  }
  *out = lat;
  return DRUMCA_OK;
}

void drumca_lattice_free(drumca_lattice *lat) {
  if (lat == NULL)
    return;
  free(lat->sigma);
  free(lat->h);
  free(lat);
}

void drumca_lattice_init_mixed(drumca_lattice *lat, int h0, double lambda,
                               drumca_rng *rng) {
  const size_t cols = (size_t)lat->nx * (size_t)lat->ny;
  const size_t nz = (size_t)lat->nz;
  memset(lat->sigma, DRUMCA_EMPTY, cols * nz);
  const size_t per_col = (size_t)h0;
  const size_t n = cols * per_col;
  const size_t n_a = (size_t)llround(lambda * (double)n);
  /* Lay the particles out in column order: position i is column i / h0,
   * height i % h0. First n_a are A, then shuffle. */
  for (size_t c = 0; c < cols; c++) {
    lat->h[c] = (int32_t)h0;
    for (size_t z = 0; z < per_col; z++) {
      const size_t i = c * per_col + z;
      lat->sigma[c * nz + z] = i < n_a ? DRUMCA_A : DRUMCA_B;
    }
  }
  for (size_t i = n; i > 1; i--) {
    const size_t j = (size_t)drumca_rng_below(rng, (uint64_t)i);
    uint8_t *a = &lat->sigma[((i - 1) / per_col) * nz + (i - 1) % per_col];
    uint8_t *b = &lat->sigma[(j / per_col) * nz + j % per_col];
    const uint8_t tmp = *a;
    *a = *b;
    *b = tmp;
  }
}

drumca_status drumca_lattice_init_mixed_slices(drumca_lattice *lat,
                                               int ny_global, int y_first,
                                               int h0, double lambda,
                                               drumca_rng *rng,
                                               drumca_error *err) {
  const size_t per_col = (size_t)h0;
  const size_t n = (size_t)lat->nx * (size_t)ny_global * per_col;
  /* One bit a particle, set for A: the same shuffle as
   * drumca_lattice_init_mixed on positions, an eighth of a lattice. */
  uint64_t *is_a = calloc(n / 64 + 1, sizeof *is_a);
  if (is_a == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory for the initial shuffle of %zu "
                       "particles (%zu MB)",
                       n, n / 8 / 1000000 + 1);
  const size_t n_a = (size_t)llround(lambda * (double)n);
  for (size_t i = 0; i < n_a; i++)
    is_a[i / 64] |= UINT64_C(1) << (i % 64);
  for (size_t i = n; i > 1; i--) {
    const size_t j = (size_t)drumca_rng_below(rng, (uint64_t)i);
    const size_t a = i - 1;
    const uint64_t bit_a = (is_a[a / 64] >> (a % 64)) & 1u;
    const uint64_t bit_j = (is_a[j / 64] >> (j % 64)) & 1u;
    if (bit_a != bit_j) {
      is_a[a / 64] ^= UINT64_C(1) << (a % 64);
      is_a[j / 64] ^= UINT64_C(1) << (j % 64);
    }
  }
  const size_t nz = (size_t)lat->nz;
  memset(lat->sigma, DRUMCA_EMPTY, (size_t)lat->nx * (size_t)lat->ny * nz);
  for (int x = 0; x < lat->nx; x++) {
    for (int y = 0; y < lat->ny; y++) {
      const int gy = ((y_first + y) % ny_global + ny_global) % ny_global;
      const size_t c = drumca_col(lat, x, y);
      const size_t first =
          ((size_t)x * (size_t)ny_global + (size_t)gy) * per_col;
      lat->h[c] = (int32_t)h0;
      for (size_t z = 0; z < per_col; z++) {
        const size_t i = first + z;
        lat->sigma[c * nz + z] =
            (is_a[i / 64] >> (i % 64)) & 1u ? DRUMCA_A : DRUMCA_B;
      }
    }
  }
  free(is_a);
  return DRUMCA_OK;
}

void drumca_lattice_count(const drumca_lattice *lat, uint64_t counts[3]) {
  counts[0] = counts[1] = counts[2] = 0;
  const size_t cells = (size_t)lat->nx * (size_t)lat->ny * (size_t)lat->nz;
  for (size_t i = 0; i < cells; i++)
    counts[lat->sigma[i] <= 2 ? lat->sigma[i] : 0]++;
}

drumca_status drumca_lattice_check(const drumca_lattice *lat,
                                   drumca_error *err) {
  for (int x = 0; x < lat->nx; x++) {
    for (int y = 0; y < lat->ny; y++) {
      const int32_t hc = lat->h[drumca_col(lat, x, y)];
      if (hc < 0 || hc > lat->nz)
        return drumca_fail(err, DRUMCA_EFORMAT,
                           "column (%d, %d) has height %d outside [0, %d]", x,
                           y, (int)hc, lat->nz);
      for (int z = 0; z < lat->nz; z++) {
        const uint8_t s = drumca_cell(lat, x, y, z);
        if (s > DRUMCA_B)
          return drumca_fail(err, DRUMCA_EFORMAT,
                             "cell (%d, %d, %d) holds %u, not 0, 1 or 2", x, y,
                             z, (unsigned)s);
        if ((s != DRUMCA_EMPTY) != (z < hc))
          return drumca_fail(err, DRUMCA_EFORMAT,
                             "column (%d, %d) is not packed: cell z = %d is "
                             "%s but h = %d",
                             x, y, z, s ? "full" : "empty", (int)hc);
      }
    }
  }
  return DRUMCA_OK;
}

drumca_status drumca_sigma_check(const uint8_t *sigma, int nx, int ny, int nz,
                                 const char *name, uint64_t counts[3],
                                 drumca_error *err) {
  uint64_t c[3] = {0, 0, 0};
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      const uint8_t *col =
          sigma + ((size_t)x * (size_t)ny + (size_t)y) * (size_t)nz;
      int empty_at = -1; /* the lowest empty cell so far */
      for (int z = 0; z < nz; z++) {
        const uint8_t s = col[z];
        if (s > DRUMCA_B)
          return drumca_fail(err, DRUMCA_EINVAL,
                             "%s: cell (x=%d, y=%d, z=%d) holds %u, not 0 "
                             "(empty), 1 (A) or 2 (B)",
                             name, x, y, z, (unsigned)s);
        if (s == DRUMCA_EMPTY && empty_at < 0)
          empty_at = z;
        if (s != DRUMCA_EMPTY && empty_at >= 0)
          return drumca_fail(err, DRUMCA_EINVAL,
                             "%s: column (x=%d, y=%d) has an empty cell at "
                             "z=%d under a grain (at z=%d): columns are "
                             "packed",
                             name, x, y, empty_at, z);
        c[s]++;
      }
    }
  if (counts != NULL)
    memcpy(counts, c, sizeof c);
  return DRUMCA_OK;
}
