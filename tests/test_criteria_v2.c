/*
 * test_criteria_v2.c: criteria version 2's single-run measurements
 * (analysis/criteria_v2.h, docs/criteria.md "Version 2") on known answers:
 * hand-made maps whose O1, O2, O3 and slope follow by hand, a hand-made
 * lattice for the face and foot readings, small series for the windows,
 * and drumca_v2_load on a real run made here against version 1's
 * drumca_criteria_load of the same files.
 */
#define _XOPEN_SOURCE 700
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "analysis/criteria.h"
#include "analysis/criteria_v2.h"
#include "drumca/config.h"
#include "drumca/run.h"
#include "tempdir.h"

#define EPS 1e-12

/* ------------------------------------------------------------ alignments -- */

/* grad, flux (2, nx, ny) and h_xy (nx, ny) of the tests below. */
#define NX 4
#define NY 8
#define COLS (NX * NY)

static void all_occupied(double *h) {
  for (int i = 0; i < COLS; i++)
    h[i] = 2.0;
}

/* J = 2 g (g = -grad): the flux is the gradient scaled, so every
 * correlation and the cosine are 1 and the slope is the factor 2. */
static void test_flux_twice_the_gradient(void **state) {
  (void)state;
  double grad[2 * COLS], flux[2 * COLS], h[COLS];
  all_occupied(h);
  for (int i = 0; i < 2 * COLS; i++) {
    grad[i] = sin(1.7 * i) + 0.1 * i; /* varied, no row constant */
    flux[i] = -2.0 * grad[i];
  }
  const drumca_v2_align a = drumca_v2_align_of(grad, flux, h, NX, NY);
  assert_true(fabs(a.pooled - 1.0) < EPS);
  assert_true(fabs(a.per_row - 1.0) < EPS);
  assert_int_equal(a.rows, NX);
  assert_true(fabs(a.cosine - 1.0) < EPS);
  assert_true(fabs(a.slope - 2.0) < EPS);
}

/* J[1] = 10 x + a(y), g[1] = 10 x + b(y) on nx = 2 rows of 4, with a = (1,
 * -1, 1, -1) and b = (1, 1, -1, -1): zero-mean and orthogonal over y, so
 * every row's Pearson is 0 (O2 = 0) while the pooled one sees the rows'
 * offsets: deviations 10 (x - 1/2) + a and 10 (x - 1/2) + b give
 * sum dJ dg = 8 * 25 = 200 and sum dJ^2 = sum dg^2 = 200 + 8, so O1 = 200 /
 * 208 and the slope 200 / 208 too. */
static void test_row_offsets_are_not_per_row_alignment(void **state) {
  (void)state;
  enum { nx = 2, ny = 4, cols = nx * ny };
  const double a[ny] = {1, -1, 1, -1}, b[ny] = {1, 1, -1, -1};
  double grad[2 * cols], flux[2 * cols], h[cols];
  for (int x = 0; x < nx; x++)
    for (int y = 0; y < ny; y++) {
      const int i = x * ny + y;
      h[i] = 1.0; /* exactly 1 is occupied */
      grad[i] = flux[i] = 0.0;
      grad[cols + i] = -(10.0 * x + b[y]);
      flux[cols + i] = 10.0 * x + a[y];
    }
  const drumca_v2_align r = drumca_v2_align_of(grad, flux, h, nx, ny);
  assert_true(fabs(r.pooled - 200.0 / 208.0) < EPS);
  assert_true(fabs(r.slope - 200.0 / 208.0) < EPS);
  assert_int_equal(r.rows, 2);
  assert_true(fabs(r.per_row) < EPS);
}

/* A row-constant gradient has no variance within a row: no row's Pearson
 * is defined, so O2 is NaN over 0 rows, while O1 (across rows) is 1 for a
 * flux that follows the row's value. */
static void test_row_constant_field(void **state) {
  (void)state;
  double grad[2 * COLS], flux[2 * COLS], h[COLS];
  all_occupied(h);
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++) {
      const int i = x * NY + y;
      grad[i] = flux[i] = 0.0;
      grad[COLS + i] = -(double)(x + 1);
      flux[COLS + i] = 3.0 * (x + 1);
    }
  const drumca_v2_align a = drumca_v2_align_of(grad, flux, h, NX, NY);
  assert_int_equal(a.rows, 0);
  assert_true(isnan(a.per_row));
  assert_true(fabs(a.pooled - 1.0) < EPS);
  assert_true(fabs(a.slope - 3.0) < EPS);
}

/* O2's rows: a row with 4 of 8 columns occupied (= ny / 2) counts, one
 * with 3 does not although its Pearson over 3 columns is defined. Row 0
 * follows (+1 over its occupied columns), row 1 (4 occupied) opposes (-1),
 * row 2 (3 occupied) follows, row 3 is empty: O2 = (1 - 1) / 2 = 0. */
static void test_half_occupied_rows(void **state) {
  (void)state;
  double grad[2 * COLS], flux[2 * COLS], h[COLS];
  const int occupied[NX] = {NY, NY / 2, NY / 2 - 1, 0};
  const double sign[NX] = {1.0, -1.0, 1.0, 1.0};
  for (int x = 0; x < NX; x++)
    for (int y = 0; y < NY; y++) {
      const int i = x * NY + y;
      h[i] = y < occupied[x] ? 1.5 : 0.5;
      grad[i] = flux[i] = 0.0;
      grad[COLS + i] = -(double)(y * y);
      flux[COLS + i] = sign[x] * y * y;
    }
  const drumca_v2_align a = drumca_v2_align_of(grad, flux, h, NX, NY);
  assert_int_equal(a.rows, 2);
  assert_true(fabs(a.per_row) < EPS);
}

/* O3's weight: g = (1, 0.05), J = (0, 0.05) in every occupied column.
 * With the axial components times 20, g = (1, 1) and J = (0, 1): cosine
 * 1 / sqrt(2) (unweighted it would be 0.05 / sqrt(1.0025), about 0.05).
 * An unoccupied column with a large opposed flux does not enter. */
static void test_cosine_weight(void **state) {
  (void)state;
  double grad[2 * COLS], flux[2 * COLS], h[COLS];
  all_occupied(h);
  for (int i = 0; i < COLS; i++) {
    grad[i] = -1.0;
    grad[COLS + i] = -0.05;
    flux[i] = 0.0;
    flux[COLS + i] = 0.05;
  }
  h[5] = 0.0;
  flux[5] = -100.0;
  flux[COLS + 5] = -100.0;
  const drumca_v2_align a = drumca_v2_align_of(grad, flux, h, NX, NY);
  assert_true(fabs(a.cosine - 1.0 / sqrt(2.0)) < EPS);
}

/* O1 is version 1's corr_b and corr_a on the same maps. */
static void test_pooled_is_version1(void **state) {
  (void)state;
  double grad[2 * COLS], fa[2 * COLS], fb[2 * COLS], h[COLS];
  for (int i = 0; i < 2 * COLS; i++) {
    grad[i] = cos(0.9 * i);
    fa[i] = sin(0.4 * i) - grad[i];
    fb[i] = 0.3 * cos(2.1 * i) - 2.0 * grad[i];
  }
  for (int i = 0; i < COLS; i++)
    h[i] = i % 5 == 0 ? 0.5 : 3.0;
  const drumca_fig4 f = drumca_crit_fig4(grad, fa, fb, h, NX, NY);
  assert_true(drumca_v2_align_of(grad, fa, h, NX, NY).pooled == f.corr_a);
  assert_true(drumca_v2_align_of(grad, fb, h, NX, NY).pooled == f.corr_b);
}

/* --------------------------------------------------------------- faces -- */

/* Column (x, y) of a 4 x 4 x 4 lattice from the bottom: s is a string of
 * 'A' and 'B'. */
static void column(uint8_t *sigma, int x, int y, const char *s) {
  for (int z = 0; s[z] != '\0'; z++)
    sigma[(x * 4 + y) * 4 + z] = s[z] == 'B' ? 2 : 1;
}

/* rho = (0.7, 0.3, 0.6, 0.5): B-rich slices 0 and 2 (0.6 counts), A-rich
 * slice 1, slice 3 neither. Slice 0: face AAB, foot empty; slice 2: face B,
 * foot B under A. B-rich: face heights 3, 1 (mean 2), face B 2 of 4, foot
 * heights 0, 2 (mean 1), one foot of two empty, foot B 1 of 2, bottom B in
 * the one non-empty foot. A-rich: face AA, foot A. Slice 3 is all B and
 * must not enter either. */
static void test_face_and_foot(void **state) {
  (void)state;
  uint8_t sigma[4 * 4 * 4];
  memset(sigma, 0, sizeof sigma);
  column(sigma, 0, 0, "AAB");
  column(sigma, 0, 1, "AA");
  column(sigma, 3, 1, "A");
  column(sigma, 0, 2, "B");
  column(sigma, 3, 2, "BA");
  column(sigma, 0, 3, "BBBB");
  column(sigma, 3, 3, "BBB");
  for (int x = 1; x < 3; x++)
    for (int y = 0; y < 4; y++)
      column(sigma, x, y, "BB");
  const double rho[4] = {0.7, 0.3, 0.6, 0.5};
  const drumca_v2_face b =
      drumca_v2_face_of(sigma, 4, 4, 4, rho, DRUMCA_V2_B_RICH, INFINITY);
  assert_int_equal(b.slices, 2);
  assert_true(fabs(b.face_h - 2.0) < EPS);
  assert_true(fabs(b.face_b - 0.5) < EPS);
  assert_true(fabs(b.foot_h - 1.0) < EPS);
  assert_true(fabs(b.foot_empty - 0.5) < EPS);
  assert_true(fabs(b.foot_b - 0.5) < EPS);
  assert_true(fabs(b.foot_bottom_b - 1.0) < EPS);
  const drumca_v2_face a =
      drumca_v2_face_of(sigma, 4, 4, 4, rho, -INFINITY, DRUMCA_V2_A_RICH);
  assert_int_equal(a.slices, 1);
  assert_true(fabs(a.face_h - 2.0) < EPS);
  assert_true(fabs(a.face_b) < EPS);
  assert_true(fabs(a.foot_h - 1.0) < EPS);
  assert_true(fabs(a.foot_empty) < EPS);
  assert_true(fabs(a.foot_b) < EPS);
  assert_true(fabs(a.foot_bottom_b) < EPS);
}

/* Empty foot columns everywhere: foot height 0, all empty, and no B
 * fraction of grains that are not there (NaN); a class with no slice (and
 * a NaN rho, an empty slice) is all NaN. */
static void test_bare_foot_and_empty_class(void **state) {
  (void)state;
  uint8_t sigma[4 * 4 * 4];
  memset(sigma, 0, sizeof sigma);
  for (int y = 0; y < 4; y++)
    column(sigma, 0, y, "A");
  const double rho[4] = {0.9, 0.8, NAN, 0.65};
  const drumca_v2_face b =
      drumca_v2_face_of(sigma, 4, 4, 4, rho, DRUMCA_V2_B_RICH, INFINITY);
  assert_int_equal(b.slices, 3);
  assert_true(fabs(b.face_h - 1.0) < EPS);
  assert_true(fabs(b.face_b) < EPS);
  assert_true(fabs(b.foot_h) < EPS);
  assert_true(fabs(b.foot_empty - 1.0) < EPS);
  assert_true(isnan(b.foot_b));
  assert_true(isnan(b.foot_bottom_b));
  const drumca_v2_face a =
      drumca_v2_face_of(sigma, 4, 4, 4, rho, -INFINITY, DRUMCA_V2_A_RICH);
  assert_int_equal(a.slices, 0);
  assert_true(isnan(a.face_h) && isnan(a.face_b) && isnan(a.foot_h) &&
              isnan(a.foot_empty) && isnan(a.foot_b) && isnan(a.foot_bottom_b));
}

/* -------------------------------------------------------------- series -- */

/* A series of n samples at t = 0, 10, 20, ... with x[i] = i^2. */
typedef struct series {
  drumca_v2 v;
  double t[16], x[16];
} series;

static void make_series(series *s, size_t n) {
  memset(s, 0, sizeof *s);
  for (size_t i = 0; i < n; i++) {
    s->t[i] = 10.0 * (double)i;
    s->x[i] = (double)(i * i);
  }
  s->v.n = n;
  s->v.t = s->t;
  s->v.axial = s->x;
}

/* Nearest: 15 lies between 10 and 20, the earlier wins; outside the
 * series the end samples; no samples, -1. */
static void test_nearest(void **state) {
  (void)state;
  series s;
  make_series(&s, 12);
  assert_int_equal(drumca_v2_nearest(&s.v, 15.0), 1);
  assert_int_equal(drumca_v2_nearest(&s.v, 16.0), 2);
  assert_int_equal(drumca_v2_nearest(&s.v, -5.0), 0);
  assert_int_equal(drumca_v2_nearest(&s.v, 1e9), 11);
  make_series(&s, 0);
  assert_int_equal(drumca_v2_nearest(&s.v, 15.0), -1);
}

/* Onset: the first t with axial >= U, equality included; none, NaN. */
static void test_onset(void **state) {
  (void)state;
  series s;
  make_series(&s, 5);
  const double axial[5] = {0.01, 0.015, 0.03, 0.01, 0.05};
  memcpy(s.x, axial, sizeof axial);
  assert_true(drumca_v2_onset(&s.v, 0.02) == 20.0);
  assert_true(drumca_v2_onset(&s.v, 0.03) == 20.0);
  assert_true(drumca_v2_onset(&s.v, 0.04) == 40.0);
  assert_true(isnan(drumca_v2_onset(&s.v, 0.1)));
}

/* The window of 5 nearest T = 55 on t = 0..110: 50 (the earlier of 50 and
 * 60), then 60, then 40 (a tie with 70: the earlier), 70, 30 (a tie with
 * 80): samples 3..7, mean of 9, 16, 25, 36, 49 = 27 (the later choice on
 * either tie would give 38). At the ends the first and last five; NaN
 * skipped; a window all NaN is NaN; fewer than 5 samples, all of them. */
static void test_window_mean(void **state) {
  (void)state;
  series s;
  make_series(&s, 12);
  assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, 55.0) - 27.0) < EPS);
  assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, 0.0) - 6.0) < EPS);
  assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, 1e9) - 415.0 / 5) < EPS);
  s.x[5] = NAN;
  assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, 55.0) - 27.5) < EPS);
  for (int i = 3; i <= 7; i++)
    s.x[i] = NAN;
  assert_true(isnan(drumca_v2_window_mean(&s.v, s.x, 55.0)));
  make_series(&s, 3);
  assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, 55.0) - 5.0 / 3) < EPS);
  make_series(&s, 0);
  assert_true(isnan(drumca_v2_window_mean(&s.v, s.x, 55.0)));
}

/* The same samples as C6's drumca_crit_coarsening picks for its early
 * window, at every T of a fine grid (ties included). */
static void test_window_is_c6s(void **state) {
  (void)state;
  series s;
  make_series(&s, 12);
  for (long T = -20; T <= 130; T++) {
    const drumca_coarsening c = drumca_crit_coarsening(s.t, s.x, 12, T);
    assert_true(fabs(drumca_v2_window_mean(&s.v, s.x, (double)T) - c.k_early) <
                EPS);
  }
}

/* Window noise: samples 2..6 mean 2, samples 7..11 mean 1.5: 1 - 1.5 / 2 =
 * 0.25 (samples 0 and 1 do not enter); a NaN is skipped; 10 samples are
 * enough, 9 too few; an earlier mean 0 has no relative change. */
static void test_window_noise(void **state) {
  (void)state;
  series s;
  make_series(&s, 12);
  const double x[12] = {100, 100, 1, 3, 2, 2, 2, 1, 2, 1.5, 1.5, 1.5};
  memcpy(s.x, x, sizeof x);
  assert_true(fabs(drumca_v2_window_noise(&s.v, s.x) - 0.25) < EPS);
  s.x[7] = NAN; /* late mean (2 + 1.5 * 3) / 4 = 1.625 */
  assert_true(fabs(drumca_v2_window_noise(&s.v, s.x) - (1 - 1.625 / 2)) < EPS);
  make_series(&s, 10); /* 1 - mean(25 .. 81) / mean(0 .. 16) = 1 - 51 / 6 */
  assert_true(fabs(drumca_v2_window_noise(&s.v, s.x) + 7.5) < EPS);
  make_series(&s, 9);
  assert_true(isnan(drumca_v2_window_noise(&s.v, s.x)));
  make_series(&s, 10);
  for (int i = 0; i < 5; i++)
    s.x[i] = 0.0;
  assert_true(isnan(drumca_v2_window_noise(&s.v, s.x)));
}

/* ------------------------------------------------------------- one run -- */

/* A 10 x 32 x 40 drum, 200 steps sampled every 10, snapshots at 100 and
 * 200, maps averaged from 100: every file drumca_v2_load reads. */
static void make_run(const char *out) {
  drumca_config cfg;
  drumca_config_init(&cfg);
  cfg.model.nx = 10;
  cfg.model.ny = 32;
  cfg.model.nz = 40;
  cfg.model.h0 = 16;
  cfg.model.seed = 3;
  cfg.engine = DRUMCA_ENGINE_FAST;
  cfg.threads = 1;
  cfg.steps = 200;
  cfg.sample_every = 10;
  cfg.average_from = 100;
  cfg.progress = DRUMCA_PROGRESS_OFF;
  cfg.quiet = true;
  cfg.snapshot_at = malloc(2 * sizeof *cfg.snapshot_at);
  assert_non_null(cfg.snapshot_at);
  cfg.snapshot_at[0] = 100;
  cfg.snapshot_at[1] = 200;
  cfg.n_snapshots = 2;
  snprintf(cfg.out_dir, sizeof cfg.out_dir, "%s", out);
  drumca_run *run;
  drumca_error err = {{0}};
  assert_int_equal(drumca_run_open(&cfg, &run, &err), DRUMCA_OK);
  drumca_status st = drumca_run_step(run, cfg.steps, NULL, &err);
  assert_int_equal(drumca_run_finish(run, st, NULL, &err), DRUMCA_OK);
  assert_int_equal(drumca_run_outcome_of(run), DRUMCA_RUN_COMPLETED);
  drumca_run_free(run);
  drumca_config_free(&cfg);
}

static void test_load_agrees_with_version1(void **state) {
  const tempdir_fixture *fx = *state;
  char dir[128];
  snprintf(dir, sizeof dir, "%s/run", fx->dir);
  make_run(dir);
  /* t1 = 10: C6's wavelength fit then has samples to compare <k> with. */
  const drumca_criteria_opts o = {-1, -1, 10};
  drumca_criteria c;
  drumca_error err = {{0}};
  assert_int_equal(drumca_criteria_load(dir, &o, &c, &err), DRUMCA_OK);
  drumca_v2 v;
  assert_int_equal(drumca_v2_load(dir, &v, &err), DRUMCA_OK);
  assert_int_equal(v.nx, 10);
  assert_int_equal(v.ny, 32);
  assert_int_equal(v.n, c.n_samples);
  assert_true(v.t[v.n - 1] == (double)c.t_end);
  assert_true(v.clean[v.n - 1] == c.clean_end);
  assert_true(v.axial[v.n - 1] == c.axial_end);
  assert_true(v.radial[v.n - 1] == c.radial_end);
  /* <k> is C6's: its fit's L = 2 pi / <k> at the samples it used. */
  assert_true(c.growth_n >= 4);
  for (size_t i = 0; i < c.growth_n; i++) {
    const long j = drumca_v2_nearest(&v, c.growth_t[i]);
    assert_true(v.t[j] == c.growth_t[i]);
    assert_true(c.growth_L[i] == 6.283185307179586476925286766559 / v.kmean[j]);
  }
  /* The windows are C6's. */
  assert_true(drumca_v2_window_mean(&v, v.kstar, 10.0) == c.coarsening.k_early);
  assert_true(drumca_v2_window_mean(&v, v.kstar, 1e9) == c.coarsening.k_late);
  /* Claim 5: O1 is version 1's correlation. */
  assert_true(v.maps_measured && c.c5_measured);
  assert_true(v.align_b.pooled == c.fig4.corr_b);
  assert_true(v.align_a.pooled == c.fig4.corr_a);
  assert_true(v.align_a.rows > 0 && v.align_b.rows > 0);
  /* Claim 3 and the sandwich, at 100 and at the last snapshot. */
  assert_int_equal(v.at100.t, 100);
  assert_int_equal(v.last.t, 200);
  assert_true(v.last.band_fraction == c.front_band_fraction);
  assert_true(v.at100.sandwich_margin == c.sandwich.margin);
  assert_true(v.last.sandwich_margin == c.sandwich_last.margin);
  /* Every slice of the drum is in at most one class. */
  assert_true(v.last.b_rich.slices + v.last.a_rich.slices <= v.ny);
  drumca_v2_free(&v);

  /* Without rho_y.npy, the clean fraction and <k> are NaN; without a map,
   * no alignment; without the snapshot at 100, at100 is absent. */
  char path[192];
  snprintf(path, sizeof path, "%s/rho_y.npy", dir);
  assert_int_equal(unlink(path), 0);
  snprintf(path, sizeof path, "%s/flux_b.npy", dir);
  assert_int_equal(unlink(path), 0);
  snprintf(path, sizeof path, "%s/sigma_100.npy", dir);
  assert_int_equal(unlink(path), 0);
  assert_int_equal(drumca_v2_load(dir, &v, &err), DRUMCA_OK);
  assert_int_equal(v.n, c.n_samples);
  assert_true(isnan(v.clean[0]) && isnan(v.kmean[v.n - 1]));
  assert_false(v.maps_measured);
  assert_true(isnan(v.align_b.pooled) && isnan(v.align_a.cosine));
  assert_int_equal(v.at100.t, -1);
  assert_true(isnan(v.at100.band_fraction));
  assert_int_equal(v.last.t, 200);
  drumca_v2_free(&v);
}

/* Not a run directory: EINVAL, and nothing to free. */
static void test_load_rejects_non_run(void **state) {
  const tempdir_fixture *fx = *state;
  drumca_v2 v;
  drumca_error err = {{0}};
  assert_int_equal(drumca_v2_load(fx->dir, &v, &err), DRUMCA_EINVAL);
  assert_null(v.t);
  assert_true(strlen(err.msg) > 0);
}

static int setup(void **state) { return tempdir_setup(state, "criteria_v2"); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_flux_twice_the_gradient),
      cmocka_unit_test(test_row_offsets_are_not_per_row_alignment),
      cmocka_unit_test(test_row_constant_field),
      cmocka_unit_test(test_half_occupied_rows),
      cmocka_unit_test(test_cosine_weight),
      cmocka_unit_test(test_pooled_is_version1),
      cmocka_unit_test(test_face_and_foot),
      cmocka_unit_test(test_bare_foot_and_empty_class),
      cmocka_unit_test(test_nearest),
      cmocka_unit_test(test_onset),
      cmocka_unit_test(test_window_mean),
      cmocka_unit_test(test_window_is_c6s),
      cmocka_unit_test(test_window_noise),
      cmocka_unit_test(test_load_agrees_with_version1),
      cmocka_unit_test(test_load_rejects_non_run),
  };
  return cmocka_run_group_tests(tests, setup, tempdir_teardown);
}
