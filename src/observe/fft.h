/*
 * fft.h: the one transform the spectrum needs (observe.c), a real DFT of
 * fixed length, behind the FFT library chosen at configure time
 * (-DDRUMCA_FFT=fftw|kissfft, README "Licence"): fft_fftw.c over FFTW
 * (GPL-2.0-or-later, double precision) or fft_kissfft.c over kissfft
 * (BSD-3-Clause, single precision as Debian ships it). Exactly one of the
 * two is in libdrumca.
 *
 * Invariant: everything is allocated by drumca_fft_new; drumca_fft_power
 * allocates nothing and cannot fail, so sampling inside the run loop
 * cannot either, and the same input always gives the same bytes.
 */
#ifndef DRUMCA_FFT_H
#define DRUMCA_FFT_H

#include "drumca/status.h"

typedef struct drumca_fft drumca_fft;

/* A transform of length n >= 1, into *out. DRUMCA_OK, or with *out NULL and
 * err set: DRUMCA_ENOMEM. Under FFTW this plans, and FFTW's planner is not
 * thread-safe: two threads must not call it at once. Free with
 * drumca_fft_free. */
drumca_status drumca_fft_new(int n, drumca_fft **out, drumca_error *err);
/* Frees f; NULL is a no-op. */
void drumca_fft_free(drumca_fft *f);
/* power[m] = |sum_y x[y] exp(-2 pi i m y / n)|^2 for m = 0 .. n/2 (n/2 + 1
 * values), x holding n values. Distinct f may run on distinct threads. */
void drumca_fft_power(drumca_fft *f, const double *x, double *power);
/* The library's name: "fftw" or "kissfft". */
const char *drumca_fft_name(void);
/* The relative precision of the transform's arithmetic (DBL_EPSILON under
 * FFTW, FLT_EPSILON under kissfft): what a test of its power may expect. */
double drumca_fft_epsilon(void);

#endif
