/*
 * fft_kissfft.c: fft.h over kissfft, in single precision (the only one
 * Debian's libkissfft-dev ships: kiss_fft_scalar is float).
 *
 * The complex transform of length n rather than kiss_fftr: kiss_fftr takes
 * only an even n, and refuses an odd one by printing to stderr, which the
 * library must never do.
 *
 * Why Bluestein for some lengths: kissfft has butterflies of its own for
 * the factors 2, 3, 4 and 5 only; any other prime factor goes through a
 * generic butterfly that mallocs a scratch buffer on every transform (and
 * prints when that fails), which would break fft.h's promise that the
 * transform allocates nothing and cannot fail. A length with such a factor
 * is therefore computed as Bluestein's chirp convolution, over transforms
 * of a length kissfft does without allocating (kiss_fft_next_fast_size).
 */
#include "observe/fft.h"

#include <float.h>
#include <kiss_fft.h>
#include <limits.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

struct drumca_fft {
  int n;
  int len;             /* the length transformed: n, or Bluestein's m */
  bool bluestein;      /* n has a prime factor above 5 */
  kiss_fft_cfg fwd;    /* len, forward */
  kiss_fft_cfg inv;    /* len, inverse (Bluestein only) */
  kiss_fft_cpx *in;    /* len */
  kiss_fft_cpx *out;   /* len */
  kiss_fft_cpx *chirp; /* n: exp(-i pi j^2 / n) (Bluestein only) */
  kiss_fft_cpx *filt;  /* len: the transform of the conjugate chirp,
                          divided by len (Bluestein only) */
};

static bool smooth(int n) {
  const int primes[3] = {2, 3, 5};
  for (int i = 0; i < 3; i++)
    while (n % primes[i] == 0)
      n /= primes[i];
  return n == 1;
}

void drumca_fft_free(drumca_fft *f) {
  if (f == NULL)
    return;
  kiss_fft_free(f->fwd);
  kiss_fft_free(f->inv);
  free(f->in);
  free(f->out);
  free(f->chirp);
  free(f->filt);
  free(f);
}

/* The chirp and the transform of its conjugate, laid out circularly over
 * len so that the circular convolution is the linear one for 0 .. n - 1. */
static void bluestein_setup(drumca_fft *f) {
  const double pi = 3.14159265358979323846264338327950288;
  const int64_t n = f->n;
  for (int64_t j = 0; j < n; j++) {
    /* j^2 mod 2n keeps the angle exact for long axes. */
    const double a = pi * (double)((j * j) % (2 * n)) / (double)n;
    f->chirp[j].r = (kiss_fft_scalar)cos(a);
    f->chirp[j].i = (kiss_fft_scalar)-sin(a);
  }
  for (int j = 0; j < f->len; j++)
    f->in[j].r = f->in[j].i = 0;
  for (int j = 0; j < f->n; j++) {
    const kiss_fft_cpx c = {f->chirp[j].r, -f->chirp[j].i};
    f->in[j] = c;
    if (j > 0)
      f->in[f->len - j] = c;
  }
  kiss_fft(f->fwd, f->in, f->filt);
  const kiss_fft_scalar scale = (kiss_fft_scalar)(1.0 / (double)f->len);
  for (int j = 0; j < f->len; j++) {
    f->filt[j].r *= scale;
    f->filt[j].i *= scale;
  }
}

drumca_status drumca_fft_new(int n, drumca_fft **out, drumca_error *err) {
  *out = NULL;
  drumca_fft *f = calloc(1, sizeof *f);
  if (f == NULL)
    return drumca_fail(err, DRUMCA_ENOMEM, "out of memory allocating an FFT");
  f->n = n;
  f->bluestein = !smooth(n);
  f->len = n;
  if (f->bluestein) {
    if (n > INT_MAX / 4) {
      drumca_fft_free(f);
      return drumca_fail(err, DRUMCA_ENOMEM,
                         "an FFT of length %d is too long for kissfft", n);
    }
    f->len = kiss_fft_next_fast_size(2 * n - 1);
    f->inv = kiss_fft_alloc(f->len, 1, NULL, NULL);
    f->chirp = calloc((size_t)n, sizeof *f->chirp);
    f->filt = calloc((size_t)f->len, sizeof *f->filt);
  }
  f->fwd = kiss_fft_alloc(f->len, 0, NULL, NULL);
  f->in = calloc((size_t)f->len, sizeof *f->in);
  f->out = calloc((size_t)f->len, sizeof *f->out);
  if (f->fwd == NULL || f->in == NULL || f->out == NULL ||
      (f->bluestein &&
       (f->inv == NULL || f->chirp == NULL || f->filt == NULL))) {
    drumca_fft_free(f);
    return drumca_fail(err, DRUMCA_ENOMEM,
                       "out of memory allocating an FFT of length %d", n);
  }
  if (f->bluestein)
    bluestein_setup(f);
  *out = f;
  return DRUMCA_OK;
}

void drumca_fft_power(drumca_fft *f, const double *x, double *power) {
  const size_t nm = (size_t)f->n / 2 + 1;
  if (f->n == 1) {
    /* kissfft would take 1 for a prime of the generic butterfly. */
    power[0] = x[0] * x[0];
    return;
  }
  if (!f->bluestein) {
    for (int y = 0; y < f->n; y++) {
      f->in[y].r = (kiss_fft_scalar)x[y];
      f->in[y].i = 0;
    }
    kiss_fft(f->fwd, f->in, f->out);
  } else {
    /* X(m) = chirp(m) (a * conj chirp)(m), a = x chirp; |chirp| = 1, so
     * the power is that of the convolution. */
    for (int y = 0; y < f->n; y++) {
      f->in[y].r = (kiss_fft_scalar)x[y] * f->chirp[y].r;
      f->in[y].i = (kiss_fft_scalar)x[y] * f->chirp[y].i;
    }
    for (int y = f->n; y < f->len; y++)
      f->in[y].r = f->in[y].i = 0;
    kiss_fft(f->fwd, f->in, f->out);
    for (int j = 0; j < f->len; j++) {
      const kiss_fft_cpx a = f->out[j], b = f->filt[j];
      f->in[j].r = a.r * b.r - a.i * b.i;
      f->in[j].i = a.r * b.i + a.i * b.r;
    }
    kiss_fft(f->inv, f->in, f->out);
  }
  for (size_t m = 0; m < nm; m++) {
    const double re = f->out[m].r, im = f->out[m].i;
    power[m] = re * re + im * im;
  }
}

const char *drumca_fft_name(void) { return "kissfft"; }

double drumca_fft_epsilon(void) { return FLT_EPSILON; }
