/*
 * fft_fftw.c: fft.h over FFTW's r2c transform, in double precision.
 *
 * An FFTW_ESTIMATE plan does not depend on timing, as an FFTW_MEASURE plan
 * would, so the same input gives the same bytes on every run.
 */
#include "observe/fft.h"

#include <fftw3.h>
#include <float.h>
#include <stddef.h>
#include <stdlib.h>

struct drumca_fft {
  int n;
  double *in;        /* n */
  fftw_complex *out; /* n/2 + 1 */
  fftw_plan plan;    /* NULL only while new is unwinding */
};

void drumca_fft_free(drumca_fft *f) {
  if (f == NULL)
    return;
  if (f->plan != NULL)
    fftw_destroy_plan(f->plan);
  fftw_free(f->in);
  fftw_free(f->out);
  free(f);
}

drumca_status drumca_fft_new(int n, drumca_fft **out, drumca_error *err) {
  *out = NULL;
  drumca_fft *f = calloc(1, sizeof *f);
  if (f == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory allocating an FFT");
  f->n = n;
  f->in = fftw_malloc(sizeof(double) * (size_t)n);
  f->out = fftw_malloc(sizeof(fftw_complex) * ((size_t)n / 2 + 1));
  if (f->in == NULL || f->out == NULL) {
    drumca_fft_free(f);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating an FFT of length %d", n);
  }
  /* FFTW_ESTIMATE leaves in and out untouched while planning. */
  f->plan = fftw_plan_dft_r2c_1d(n, f->in, f->out, FFTW_ESTIMATE);
  if (f->plan == NULL) {
    drumca_fft_free(f);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "FFTW could not plan a length-%d r2c transform", n);
  }
  *out = f;
  return DRUMCA_OK;
}

void drumca_fft_power(drumca_fft *f, const double *x, double *power) {
  for (int y = 0; y < f->n; y++)
    f->in[y] = x[y];
  fftw_execute(f->plan);
  const size_t nm = (size_t)f->n / 2 + 1;
  for (size_t m = 0; m < nm; m++) {
    const double re = f->out[m][0], im = f->out[m][1];
    power[m] = re * re + im * im;
  }
}

const char *drumca_fft_name(void) { return "fftw"; }

double drumca_fft_epsilon(void) { return DBL_EPSILON; }
