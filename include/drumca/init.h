/*
 * init.h: a given initial state (docs/init.md): a sigma array of the
 * drum's shape, checked, read from an .npy file (`drumca run --init`) or
 * made for a study (`drumca init`: a sinusoidal modulation of the
 * composition along the axis, presegregated bands, a radial core).
 *
 * A sigma array is lattice.h's layout: one byte a cell, C order (x, y, z)
 * with z fastest, codes DRUMCA_EMPTY, DRUMCA_A, DRUMCA_B, every column
 * packed (no empty cell under a grain); the snapshots sigma_<t>.npy are
 * such arrays.
 */
#ifndef DRUMCA_INIT_H
#define DRUMCA_INIT_H

#include <stddef.h>
#include <stdint.h>

#include "drumca/config.h"
#include "drumca/lattice.h"
#include "drumca/params.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The checks of a given state are lattice.h's drumca_sigma_check. */

/* The FNV-1a 64-bit hash of n bytes, continuing from h
 * (DRUMCA_FNV1A64_INIT to start): the checksum run.json and config.ini
 * record of an --init file, over all of the file's bytes. */
#define DRUMCA_FNV1A64_INIT UINT64_C(14695981039346656037)
uint64_t drumca_fnv1a64(const void *data, size_t n, uint64_t h);

/* Reads the initial state at path: an .npy (version 1.0) of dtype uint8
 * ('|u1'), C order, shape (nx, ny, nz) and nothing after the data, whose
 * content passes drumca_sigma_check. A symbolic link to a regular file is
 * read; anything that is not a regular file (a FIFO, a device) is refused
 * without blocking. On success *sigma (malloc'd, the caller frees it)
 * holds the array, *checksum the FNV-1a of the whole file and counts the
 * grains (as drumca_sigma_check). On failure *sigma is NULL and err names
 * the path and what is wrong: DRUMCA_EINVAL (cannot be opened, not such
 * an array, a bad cell), DRUMCA_EIO (a read error), DRUMCA_ENOMEM. */
drumca_status drumca_init_read(const char *path, int nx, int ny, int nz,
                               uint8_t **sigma, uint64_t *checksum,
                               uint64_t counts[3], drumca_error *err);

/* With cfg->init set: reads that file for cfg's drum (drumca_init_read),
 * checks it against cfg->init_checksum when that is not 0, and records in
 * cfg what the state fixes, as run.json and the checkpoint hold it: the
 * checksum, init_grains and init_a, h0 (the mean column height,
 * rounded), fill (NaN) and lambda (the A fraction; unchanged for an empty
 * state). *sigma (when sigma is not NULL) gets the state, which the
 * caller frees. Without init: DRUMCA_OK, nothing read or changed. On
 * failure cfg is unchanged and err set: drumca_init_read's, or
 * DRUMCA_EINVAL "PATH: its checksum is X, init-checksum says Y". */
drumca_status drumca_config_load_init(drumca_config *cfg, uint8_t **sigma,
                                      drumca_error *err);

/* The generated states of `drumca init`. */
typedef enum drumca_init_kind {
  /* A mixture whose B fraction along the axis is
   * (1 - lambda) + a cos(2 pi m y / ny): in slice y, that fraction of the
   * slice's nx * h0 grains (rounded) is B, at places drawn from the seed. */
  DRUMCA_INIT_SINE = 0,
  /* Bands along the axis of period 2 * band_width slices: in each, the
   * first round(2 band_width (1 - lambda)) slices B, the rest A (pure
   * bands of band_width slices at lambda = 0.5), from y = 0. */
  DRUMCA_INIT_BANDS = 1,
  /* A radially segregated core: in every slice the B grains, as many as
   * the sine kind gives the slice, on the cells nearest the middle of the
   * slice's bed (x, z) = ((nx - 1) / 2, (h0 - 1) / 2), distances scaled
   * by nx and h0 (ties broken by the seed), the A grains around them: a B
   * core under an A shell, its size modulated along the axis when a > 0. */
  DRUMCA_INIT_CORE = 2
} drumca_init_kind;

const char *drumca_init_kind_name(drumca_init_kind kind);
/* DRUMCA_EINVAL naming the kinds ("sine, bands, core") for another name. */
drumca_status drumca_init_kind_parse(const char *name, drumca_init_kind *out,
                                     drumca_error *err);

typedef struct drumca_init_spec {
  drumca_init_kind kind;
  int m;          /* sine, core: the modulation's wavenumber index, >= 0 */
  double a;       /* sine, core: its amplitude, in [0, min(lambda, 1 -
                     lambda)] so that no slice's fraction leaves [0, 1] */
  int band_width; /* bands: slices in a band, >= 1 */
} drumca_init_spec;

/* Makes the state `spec` asks for, of p's drum (nx, ny, nz), every column
 * h0 = drumca_params_h0(p) grains high, its composition from p->lambda,
 * its draws from p->seed (stream 0): the same p and spec give the same
 * bytes. sigma holds nx * ny * nz bytes. DRUMCA_OK, or DRUMCA_EINVAL
 * (parameters drumca_params_validate refuses, an amplitude or band width
 * out of range; sigma then unchanged), DRUMCA_ENOMEM. */
drumca_status drumca_init_make(const drumca_params *p,
                               const drumca_init_spec *spec, uint8_t *sigma,
                               drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
