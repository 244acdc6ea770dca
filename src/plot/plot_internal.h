/*
 * plot_internal.h: what the plot module's files share and nobody else sees:
 * the loaded run (struct drumca_plot_run) and the .npy array readers.
 *
 * Invariant: every array in a drumca_plot_run has the shape run.json gives
 * (nx, ny, nz) or was not loaded (NULL, with a note saying why).
 */
#ifndef DRUMCA_PLOT_INTERNAL_H
#define DRUMCA_PLOT_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "drumca/plot.h"

/* Longest path the module builds. */
#define PLOT_PATH_MAX 4096

/* Largest lattice side accepted from run.json (and cells in all). */
#define PLOT_MAX_SIDE (1L << 20)
#define PLOT_MAX_CELLS (1L << 31)

struct drumca_plot_run {
  char dir[PLOT_PATH_MAX];
  int nx, ny, nz;
  long steps, steps_done, average_from;
  double faa, fab, fbb, lambda;
  long r;
  char params[256]; /* "10×200×40  f_AA = 0.4 ..." for subtitles */

  drumca_table ts;    /* timeseries.csv */
  size_t ns;          /* samples: rows of ts (and of rho_y when loaded) */
  const double *t;    /* ns steps (a column of ts) */
  double *rho_y;      /* ns * ny, row i = sample i; NULL if absent */
  char rho_note[160]; /* why rho_y is NULL */
  double *profile;    /* nx mean heights; NULL if absent */
  char profile_note[160];

  long *snaps; /* snapshot steps, increasing */
  size_t nsnaps;
};

/* Whether buf[0..n) is a whole file of the format, not one cut short: a
 * PNG's signature, then chunks each with its CRC, IHDR first, to an IEND
 * that ends it; an SVG from "<?xml" to its closing "</svg>"; a PDF from
 * "%PDF-" to its "%%EOF" (white space may follow either). */
bool plot_file_whole(const unsigned char *buf, size_t n,
                     drumca_plot_format format);

/* Joins dir and name into buf; DRUMCA_EINVAL if it does not fit. */
drumca_status plot_path(char *buf, size_t size, const char *dir,
                        const char *name, drumca_error *err);

/* Reads an .npy array of ndim dimensions and exactly the given shape, of
 * dtype u1, f4 or f8, into a new array of doubles (*out, the caller frees).
 * When absent is non-NULL, a missing file is not an error: *absent is set
 * and *out is NULL. Otherwise DRUMCA_EIO / DRUMCA_EFORMAT / DRUMCA_ENOMEM. */
drumca_status plot_read_npy(const char *path, int ndim, const size_t *shape,
                            double **out, bool *absent, drumca_error *err);

/* Reads sigma_<t>.npy of run into a new nx*ny*nz uint8 array (the caller
 * frees), checking its shape, its values (0..2) and that every column is
 * packed. */
drumca_status plot_read_sigma(const drumca_plot_run *run, long t, uint8_t **out,
                              drumca_error *err);

#endif
