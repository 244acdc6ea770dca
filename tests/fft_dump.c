/*
 * fft_dump.c: what the spectrum gives, printed, so that fft_test.sh can
 * set the FFT libraries side by side (src/observe/fft.h). Built twice,
 * fft_dump_fftw and fft_dump_kissfft, each with one fft_<lib>.c of its
 * own: its definitions of fft.h come before libdrumca.a's, so the archive's
 * fft_<lib>.o is never pulled in and the spectrum code of libdrumca runs on
 * the FFT of the program's name (the first line says which).
 *
 * Lines (space-separated): "fft NAME"; for fixed profiles of many lengths
 * "spec NY CASE kstar K" and "power NY CASE M P"; for a short run
 * "run T kstar K bands N", "runpower T M P" and "wavelength T L".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "analysis/growth_fit.h"
#include "drumca/observe.h"
#include "drumca/params.h"
#include "drumca/sim.h"
#include "observe/fft.h"

static int die(const drumca_error *err) {
  fprintf(stderr, "fft_dump: %s\n", err->msg);
  return 1;
}

/* One spectrum, its k* and every power. */
static int dump(drumca_spectrum *spec, const char *what, const double *rho) {
  const double k = drumca_spectrum_compute(spec, rho);
  printf("spec %s kstar %.17g\n", what, k);
  size_t n = 0;
  const double *p = drumca_spectrum_power(spec, &n);
  for (size_t m = 0; m < n; m++)
    printf("power %s %zu %.17g\n", what, m, p[m]);
  return 0;
}

/* rho of case c over ny slices: two modes, noise as B fractions of columns
 * of 12 (a lattice's rho, with ties), a band profile and its mirror. */
static void profile(int c, int ny, double *rho, unsigned *lcg) {
  const double two_pi = 6.28318530717958647692528676655900577;
  for (int y = 0; y < ny; y++) {
    const double u = (double)y / (double)ny;
    switch (c) {
    case 0:
      rho[y] = 0.5 + 0.3 * cos(two_pi * 3.0 * u) + 0.1 * sin(two_pi * 7.0 * u);
      break;
    case 1:
      *lcg = *lcg * 1664525u + 1013904223u;
      rho[y] = (double)((*lcg >> 16) % 13u) / 12.0;
      break;
    default:
      rho[y] = ((y / (ny / 5 + 1)) % 2 == 0) == (c == 2) ? 0.9 : 0.2;
      break;
    }
  }
}

int main(void) {
  drumca_error err = {{0}};
  printf("fft %s\n", drumca_fft_name());
  /* Powers of two, 2-3-5-smooth lengths (kissfft's own butterflies) and
   * lengths with a larger prime (its Bluestein path), odd and even. */
  const int lengths[] = {2, 3, 5, 7, 16, 60, 64, 97, 140, 200, 231, 256, 1000};
  unsigned lcg = 12345u;
  for (size_t i = 0; i < sizeof lengths / sizeof *lengths; i++) {
    const int ny = lengths[i];
    drumca_spectrum *spec;
    if (drumca_spectrum_alloc(ny, &spec, &err) != DRUMCA_OK)
      return die(&err);
    double *rho = malloc(sizeof *rho * (size_t)ny);
    if (rho == NULL)
      return 1;
    for (int c = 0; c < 4; c++) {
      char what[32];
      snprintf(what, sizeof what, "%d %d", ny, c);
      profile(c, ny, rho, &lcg);
      dump(spec, what, rho);
    }
    free(rho);
    drumca_spectrum_free(spec);
  }

  /* A short run of a small drum: the samples' k* and bands, the spectrum
   * of each rho(y) and the wavelength of the growth fit (criterion C6). */
  drumca_params p = drumca_params_default();
  p.nx = 10;
  p.ny = 210; /* 2 3 5 7: Bluestein under kissfft */
  p.nz = 48;
  p.h0 = 12;
  p.seed = 7;
  drumca_sim *sim;
  drumca_observer *obs;
  drumca_spectrum *spec;
  if (drumca_sim_new(&p, &sim, &err) != DRUMCA_OK ||
      drumca_observer_new(p.nx, p.ny, &obs, &err) != DRUMCA_OK ||
      drumca_spectrum_alloc(p.ny, &spec, &err) != DRUMCA_OK)
    return die(&err);
  enum { SAMPLES = 12, EVERY = 50 };
  double *rho = malloc(sizeof *rho * (size_t)p.ny * SAMPLES);
  double L[SAMPLES];
  if (rho == NULL)
    return 1;
  for (int s = 0; s < SAMPLES; s++) {
    for (int i = 0; i < EVERY; i++)
      if (drumca_sim_step(sim, &err) != DRUMCA_OK)
        return die(&err);
    drumca_sample smp;
    drumca_observe(obs, drumca_sim_lattice(sim), &smp);
    const long t = (long)(s + 1) * EVERY;
    printf("run %ld kstar %.17g bands %d\n", t, smp.k_star, smp.n_bands);
    double *r = rho + (size_t)s * (size_t)p.ny;
    drumca_rho_y(drumca_sim_lattice(sim), r);
    drumca_spectrum_compute(spec, r);
    size_t n = 0;
    const double *pw = drumca_spectrum_power(spec, &n);
    for (size_t m = 0; m < n; m++)
      printf("runpower %ld %zu %.17g\n", t, m, pw[m]);
  }
  if (drumca_wavelengths(rho, SAMPLES, p.ny, L, &err) != DRUMCA_OK)
    return die(&err);
  for (int s = 0; s < SAMPLES; s++)
    printf("wavelength %d %.17g\n", (s + 1) * EVERY, L[s]);
  free(rho);
  drumca_spectrum_free(spec);
  drumca_observer_free(obs);
  drumca_sim_free(sim);
  return 0;
}
