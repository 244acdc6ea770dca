/*
 * write_fixtures.c: `write_fixtures OUTDIR` writes small known arrays with
 * the library's .npy and .vti writers, for check_writers.py to read back
 * with numpy and VTK. Every value is a simple function of its index, so the
 * checker recomputes it rather than trusting anything written here.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "drumca/lattice.h"
#include "drumca/npy.h"
#include "drumca/vti.h"

static int fail(const char *what, const drumca_error *err) {
  fprintf(stderr, "write_fixtures: %s: %s\n", what, err->msg);
  return 0;
}

static int join(char *out, size_t cap, const char *dir, const char *name) {
  const int n = snprintf(out, cap, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= cap) {
    fprintf(stderr, "write_fixtures: path too long: %s/%s\n", dir, name);
    return 0;
  }
  return 1;
}

static int write_npy_fixtures(const char *dir) {
  char path[4096];
  drumca_error err = {{0}};

  uint8_t u8[24];
  for (int i = 0; i < 24; i++)
    u8[i] = (uint8_t)(i % 3);
  const size_t s_u8[3] = {2, 3, 4};
  if (!join(path, sizeof path, dir, "u8.npy") ||
      (drumca_npy_write(path, DRUMCA_NPY_U8, u8, s_u8, 3, &err) != DRUMCA_OK &&
       !fail("u8.npy", &err)))
    return 0;

  float f32[5];
  for (int i = 0; i < 5; i++)
    f32[i] = (float)i * 0.5f;
  const size_t s_f32[1] = {5};
  if (!join(path, sizeof path, dir, "f32.npy") ||
      (drumca_npy_write(path, DRUMCA_NPY_F32, f32, s_f32, 1, &err) !=
           DRUMCA_OK &&
       !fail("f32.npy", &err)))
    return 0;

  if (!join(path, sizeof path, dir, "stream.npy"))
    return 0;
  drumca_npy_stream *s = drumca_npy_stream_open(path, 4, &err);
  if (s == NULL)
    return fail("stream.npy", &err);
  for (int r = 0; r < 3; r++) {
    float row[4];
    for (int c = 0; c < 4; c++)
      row[c] = (float)(r * 10 + c);
    if (drumca_npy_stream_append(s, row, &err) != DRUMCA_OK) {
      drumca_npy_stream_close(s, NULL);
      return fail("stream.npy", &err);
    }
  }
  if (drumca_npy_stream_close(s, &err) != DRUMCA_OK)
    return fail("stream.npy", &err);

  if (!join(path, sizeof path, dir, "stream0.npy"))
    return 0;
  s = drumca_npy_stream_open(path, 7, &err);
  if (s == NULL)
    return fail("stream0.npy", &err);
  if (drumca_npy_stream_close(s, &err) != DRUMCA_OK)
    return fail("stream0.npy", &err);
  return 1;
}

/* Writes lat as NAME.vti and its sigma as NAME.npy (x, y, z). */
static int write_lattice_pair(const char *dir, const char *name,
                              const drumca_lattice *lat) {
  char file[256], path[4096];
  drumca_error err = {{0}};
  snprintf(file, sizeof file, "%s.vti", name);
  if (!join(path, sizeof path, dir, file) ||
      (drumca_vti_write(path, lat, &err) != DRUMCA_OK && !fail(file, &err)))
    return 0;
  snprintf(file, sizeof file, "%s.npy", name);
  const size_t shape[3] = {(size_t)lat->nx, (size_t)lat->ny, (size_t)lat->nz};
  if (!join(path, sizeof path, dir, file) ||
      (drumca_npy_write(path, DRUMCA_NPY_U8, lat->sigma, shape, 3, &err) !=
           DRUMCA_OK &&
       !fail(file, &err)))
    return 0;
  return 1;
}

/* The packed 4 x 3 x 5 lattice: h(x, y) = min((x + y) % 6, 5), species
 * ((x + 2y + z) % 2) + 1 below h. */
static int write_lattice_fixture(const char *dir) {
  drumca_error err = {{0}};
  drumca_lattice *lat = drumca_lattice_alloc(4, 3, 5, &err);
  if (lat == NULL)
    return fail("lattice", &err);
  for (int x = 0; x < lat->nx; x++)
    for (int y = 0; y < lat->ny; y++) {
      int h = (x + y) % 6;
      if (h > 5)
        h = 5;
      lat->h[drumca_col(lat, x, y)] = h;
      uint8_t *col = drumca_column(lat, x, y);
      for (int z = 0; z < h; z++)
        col[z] = (uint8_t)(((x + 2 * y + z) % 2) + 1);
    }
  int ok = drumca_lattice_check(lat, &err) == DRUMCA_OK ||
           fail("lattice check", &err);
  ok = ok && write_lattice_pair(dir, "lattice", lat);
  drumca_lattice_free(lat);
  return ok;
}

/* Lattices whose snapshot spans several 32 KiB compressed blocks, one with a
 * partial last block and one that fills its blocks exactly; labelled per
 * cell (not a physical state: the writer must not care). */
static int write_block_fixtures(const char *dir) {
  static const struct {
    const char *name;
    int nx, ny, nz;
  } sizes[2] = {{"lattice_big", 41, 37, 45}, {"lattice_exact", 64, 32, 32}};
  for (int i = 0; i < 2; i++) {
    drumca_error err = {{0}};
    drumca_lattice *lat =
        drumca_lattice_alloc(sizes[i].nx, sizes[i].ny, sizes[i].nz, &err);
    if (lat == NULL)
      return fail(sizes[i].name, &err);
    for (int x = 0; x < lat->nx; x++)
      for (int y = 0; y < lat->ny; y++)
        for (int z = 0; z < lat->nz; z++)
          drumca_column(lat, x, y)[z] =
              (uint8_t)((x * 7 + y * 31 + z * 101) & 0xff);
    const int ok = write_lattice_pair(dir, sizes[i].name, lat);
    drumca_lattice_free(lat);
    if (!ok)
      return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: write_fixtures OUTDIR\n");
    return 2;
  }
  const char *dir = argv[1];
  if (!write_npy_fixtures(dir) || !write_lattice_fixture(dir) ||
      !write_block_fixtures(dir))
    return 1;
  return 0;
}
