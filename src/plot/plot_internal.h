/*
 * plot_internal.h: what the plot module's files share and nobody else sees:
 * the loaded run (struct drumca_plot_run) and its snapshot reader, over the
 * reader of a run directory (io/rundir_read.h).
 *
 * Invariant: every array in a drumca_plot_run has the shape run.json gives
 * (nx, ny, nz) or was not loaded (NULL, with a note saying why).
 */
#ifndef DRUMCA_PLOT_INTERNAL_H
#define DRUMCA_PLOT_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "io/rundir_read.h"
#include "plot/plot.h"

/* Longest path the module builds. */
#define PLOT_PATH_MAX DRUMCA_RUNDIR_PATH_MAX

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

/* Joins dir and name into buf; DRUMCA_EINVAL if it does not fit. */
drumca_status plot_path(char *buf, size_t size, const char *dir,
                        const char *name, drumca_error *err);

/* Reads sigma_<t>.npy of run into a new nx*ny*nz uint8 array (the caller
 * frees), checked as drumca_rundir_read_snapshot does: its shape, its values
 * (0..2) and that every column is packed. */
drumca_status plot_read_sigma(const drumca_plot_run *run, long t, uint8_t **out,
                              drumca_error *err);

#endif
