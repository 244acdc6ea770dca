/*
 * derive.h: quantities derived from a run's outputs for the figures and
 * the claim criteria: the B-core height of a column, the plateaus of the
 * mean profile. Part of the program's analysis library (not installed).
 *
 * Invariant: pure functions of their arguments; nothing is allocated.
 */
#ifndef DRUMCA_DERIVE_H
#define DRUMCA_DERIVE_H

#include <stdint.h>

/* The height of the B core of one packed column of height h, whose cells
 * from the floor up are column[0 .. h-1] (0 empty, 1 A, 2 B): the k in 0..h
 * that maximises (B cells below k) - (A cells below k), the smallest such k
 * on ties. It is the split that best matches "B below, A above": h for an
 * all-B column, 0 when no bottom part holds more B than A, b for b B cells
 * under A cells; more than half of the k bottom cells are always B. */
int drumca_core_height(const uint8_t *column, int h);

/* A plateau of the mean profile h(x): the columns x0..x1 (inclusive, at
 * least two) where |h(x+1) - h(x)| < tau for every x0 <= x < x1, maximal. */
typedef struct drumca_plateau {
  int x0, x1;    /* first and last column; x0 = x1 = -1 when there is none */
  double h_mean; /* mean of h over x0..x1 */
} drumca_plateau;

/* The threshold drumca plot uses: a quarter of the mean slope,
 * tau = (max h - min h) / (4 (nx - 1)); 0 when nx < 2 or h is flat or holds a
 * NaN. */
double drumca_plateau_threshold(const double *h, int nx);

/* Finds the upper plateau (the one with the largest mean h) and the lower
 * one (the smallest mean h) of h(x), x = 0..nx-1, for threshold tau. Returns
 * the number of plateaus found (0, 1: both outputs are that one, or more).
 * Columns with a NaN break plateaus. */
int drumca_find_plateaus(const double *h, int nx, double tau,
                         drumca_plateau *upper, drumca_plateau *lower);

#endif
