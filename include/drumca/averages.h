/*
 * averages.h: time averages of per-column fields over a window of samples:
 * the surface height h(x,y), the mixing ratio rho(x,y) and the gradient of h
 * (the paper's Fig. 3 and Fig. 4 fields).
 *
 * Invariant: heights and gradient numerators are summed as integers, so a
 * mean is exact to one rounding whatever the number of samples, and two runs
 * that see the same lattices produce the same bytes.
 */
#ifndef DRUMCA_AVERAGES_H
#define DRUMCA_AVERAGES_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/lattice.h"
#include "drumca/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct drumca_averages drumca_averages;

/* Workspace for nx x ny lattices, into *out. periodic_y makes the
 * y-gradient wrap at the ends (end-wall = periodic). DRUMCA_OK, or with
 * *out NULL and err set: DRUMCA_EINVAL (nx or ny < 1), DRUMCA_ENOMEM. */
drumca_status drumca_averages_new(int nx, int ny, bool periodic_y,
                                  drumca_averages **out, drumca_error *err);

void drumca_averages_free(drumca_averages *avg);

/* Adds one sample. The lattice must be nx x ny (EINVAL otherwise, nothing
 * added). */
drumca_status drumca_averages_add(drumca_averages *avg,
                                  const drumca_lattice *lat, drumca_error *err);

/* Samples added so far. */
long drumca_averages_samples(const drumca_averages *avg);

/* The means so far, into caller-owned arrays laid out as lattice.h's h
 * (index x * ny + y); NaN everywhere while no sample was added.
 * h_mean and rho_mean take nx * ny values; grad takes 2 * nx * ny: first
 * dh/dx, then dh/dy. The gradient is numpy.gradient's: central differences
 * inside, one-sided at the edges (0 along an axis of length 1); along y it
 * wraps when periodic. */
void drumca_averages_h(const drumca_averages *avg, double *h_mean);
void drumca_averages_rho(const drumca_averages *avg, double *rho_mean);
void drumca_averages_grad(const drumca_averages *avg, double *grad);

/* ------------------------------------------------------ saved state -- */

/* The sums behind the means (what a checkpoint saves): samples added, and
 * per column (nx * ny values each, index x * ny + y) the sum of h, of the
 * x- and y-difference numerators, and of rho. The pointers are views into
 * avg, valid until it is freed or the next drumca_averages_add. */
typedef struct drumca_averages_state {
  long samples;
  const int64_t *h_sum, *gx_num, *gy_num;
  const double *rho_sum;
} drumca_averages_state;

void drumca_averages_export(const drumca_averages *avg,
                            drumca_averages_state *out);

/* Replaces avg's sums with copies of in's (nx * ny values each, for the
 * shape avg was made for); the means then are those of the run that
 * exported them, bit for bit. EINVAL (nothing changed) when samples < 0. */
drumca_status drumca_averages_import(drumca_averages *avg,
                                     const drumca_averages_state *in,
                                     drumca_error *err);

#ifdef __cplusplus
}
#endif

#endif
