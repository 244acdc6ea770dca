/*
 * test_consistency.c: the consistency argument of claim 7
 * (docs/interpretation.md, "Why no pair-sum stencil switches segregation
 * off at fAB > fBB"), checked against the library's own friction sum
 * (drumca_friction). Over a neighbourhood whose occupied cells are A or B
 * with probability 1/2 each, independently of the occupancy,
 *
 *   E[F_A] - E[F_B] = (self + n / 2) (fAA - fBB),
 *
 * n the expected number of occupied stencil cells besides the mover's own
 * and self 1 with the self term, 0 without: fAB cancels. Three checks: the
 * exact mean over all 2^11 species patterns of a full stencil, a sampled
 * mean over random heights and species (fixed seeds), and the top grains of
 * the library's own initial mixture away from the walls.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#include "drumca/rng.h"
#include "drumca/slide.h"
#include "testutil.h"

#define NANO(f) ((int64_t)llround((f)*1e9))

/* fAA = 0.4 with fBB = 1.0 (the paper's) and fBB = 0.7 (Fig. 1d), each
 * with fAB below, at and above fBB: the regime claim 7 says has no
 * segregation is fAB > fBB. */
typedef struct triple {
  double faa, fab, fbb;
} triple;

static const triple triples[] = {
    {0.4, 0.1, 1.0}, {0.4, 0.44, 1.0}, {0.4, 1.0, 1.0},
    {0.4, 1.2, 1.0}, {0.4, 2.0, 1.0},  {0.4, 3.0, 1.0},
    {0.4, 0.2, 0.7}, {0.4, 0.44, 0.7}, {0.4, 1.5, 0.7},
};
#define N_TRIPLES (sizeof triples / sizeof triples[0])

/* The mover sits at (MX, MY, MZ) of a 4 x 3 x 3 box, so both stencil sides
 * (x in {1, 0} uphill, {1, 2} downhill) and y in {0, 1, 2} lie inside:
 * no wall, x-wall or floor cell enters the sum. */
enum { NX = 4, NY = 3, NZ = 3, MX = 1, MY = 1, MZ = 1 };

static drumca_rules rules_for(const triple *t, drumca_friction_side side,
                              bool self_term) {
  drumca_params p = drumca_params_default();
  p.nx = NX;
  p.ny = NY;
  p.nz = NZ;
  p.faa = t->faa;
  p.fab = t->fab;
  p.fbb = t->fbb;
  p.friction_side = side;
  p.self_term = self_term;
  drumca_rules rules;
  drumca_rules_init(&rules, &p);
  return rules;
}

static int stencil_x(drumca_friction_side side) {
  return MX + (side == DRUMCA_FRICTION_DOWNHILL ? 1 : -1);
}

/* Every pattern of A and B on the 11 cells of a full stencil besides the
 * mover's: the mean of F_A - F_B over them is the expectation exactly, so
 * the sum must equal 2^11 (self + 11/2) (fAA - fBB) to the nano-unit, for
 * every fAB. */
static void test_exact_mean_over_all_patterns(void **state) {
  (void)state;
  drumca_lattice *lat = NULL;
  assert_int_equal(drumca_lattice_alloc(NX, NY, NZ, &lat, NULL), DRUMCA_OK);
  const drumca_friction_side sides[] = {DRUMCA_FRICTION_DOWNHILL,
                                        DRUMCA_FRICTION_UPHILL};
  for (int si = 0; si < 2; si++) {
    const int xs[2] = {MX, stencil_x(sides[si])};
    for (int self = 0; self <= 1; self++) {
      for (size_t k = 0; k < N_TRIPLES; k++) {
        const drumca_rules rules = rules_for(&triples[k], sides[si], self);
        int64_t sum = 0;
        for (unsigned mask = 0; mask < 1u << 11; mask++) {
          fill_all(lat, "");
          unsigned bit = 0;
          for (int i = 0; i < 2; i++)
            for (int y = 0; y < NY; y++) {
              char col[3] = "AA";
              for (int z = 0; z < 2; z++) {
                if (xs[i] == MX && y == MY && z == MZ)
                  continue;
                col[z] = (mask >> bit++) & 1u ? 'B' : 'A';
              }
              set_col(lat, xs[i], y, col);
            }
          assert_int_equal(bit, 11);
          uint8_t *own = drumca_column(lat, MX, MY);
          own[MZ] = DRUMCA_A;
          const int64_t fa = drumca_friction(lat, &rules, MX, MY, MZ, DRUMCA_A);
          own[MZ] = DRUMCA_B;
          const int64_t fb = drumca_friction(lat, &rules, MX, MY, MZ, DRUMCA_B);
          sum += fa - fb;
        }
        /* 2^11 (self + 11/2) = 2^10 (2 self + 11). */
        const int64_t want = 1024 * (2 * self + 11) *
                             (NANO(triples[k].faa) - NANO(triples[k].fbb));
        assert_int_equal(sum, want);
      }
    }
  }
  drumca_lattice_free(lat);
}

/* Draws the stencil's columns around the mover: its own column height 2
 * (the mover on top of one grain), the five others uniform in 0..3, every
 * grain but the mover A or B with probability 1/2. The mover gets s. */
static void draw_neighbourhood(drumca_lattice *lat, drumca_rng *rng,
                               drumca_friction_side side, uint8_t s) {
  const int xs[2] = {MX, stencil_x(side)};
  fill_all(lat, "");
  for (int i = 0; i < 2; i++)
    for (int y = 0; y < NY; y++) {
      const bool own = xs[i] == MX && y == MY;
      const int h = own ? 2 : (int)drumca_rng_below(rng, 4);
      char col[4] = {0};
      for (int z = 0; z < h; z++)
        col[z] = drumca_rng_below(rng, 2) ? 'B' : 'A';
      set_col(lat, xs[i], y, col);
    }
  drumca_column(lat, MX, MY)[MZ] = s;
}

/* Random heights and species, 20000 independent neighbourhoods for each
 * mover (seed 22, streams 0 and 1, the same for every triple). The cells
 * the sum reads besides the mover's: its own z = 0, always occupied, and
 * z = 0, 1 of five columns of height uniform in 0..3, which hold
 * min(h, 2) of them: 1 + 5 (0 + 1 + 2 + 2) / 4 = 29/4 expected, so
 * E[F_A - F_B] = (self + 29/8) (fAA - fBB). The sampled mean must lie
 * within 4 standard errors of it, and the means of two triples that differ
 * only in fAB within 4 combined standard errors of each other. */
static void test_sampled_mean_ignores_fab(void **state) {
  (void)state;
  enum { SAMPLES = 20000 };
  drumca_lattice *lat = NULL;
  assert_int_equal(drumca_lattice_alloc(NX, NY, NZ, &lat, NULL), DRUMCA_OK);
  const drumca_friction_side sides[] = {DRUMCA_FRICTION_DOWNHILL,
                                        DRUMCA_FRICTION_UPHILL};
  for (int si = 0; si < 2; si++)
    for (int self = 0; self <= 1; self++) {
      double mean[N_TRIPLES], se[N_TRIPLES];
      for (size_t k = 0; k < N_TRIPLES; k++) {
        const drumca_rules rules = rules_for(&triples[k], sides[si], self);
        drumca_rng ra, rb;
        drumca_rng_seed(&ra, 22, 0);
        drumca_rng_seed(&rb, 22, 1);
        double sum = 0, sum2 = 0;
        for (int i = 0; i < SAMPLES; i++) {
          draw_neighbourhood(lat, &ra, sides[si], DRUMCA_A);
          const double fa =
              1e-9 * (double)drumca_friction(lat, &rules, MX, MY, MZ, DRUMCA_A);
          draw_neighbourhood(lat, &rb, sides[si], DRUMCA_B);
          const double fb =
              1e-9 * (double)drumca_friction(lat, &rules, MX, MY, MZ, DRUMCA_B);
          sum += fa - fb;
          sum2 += (fa - fb) * (fa - fb);
        }
        mean[k] = sum / SAMPLES;
        const double var = (sum2 - SAMPLES * mean[k] * mean[k]) / (SAMPLES - 1);
        se[k] = sqrt(var / SAMPLES);
        const double want =
            (self + 29.0 / 8.0) * (triples[k].faa - triples[k].fbb);
        if (fabs(mean[k] - want) > 4 * se[k])
          fail_msg("side %d self %d (%g, %g, %g): mean %.4f, formula %.4f, "
                   "s.e. %.4f",
                   si, self, triples[k].faa, triples[k].fab, triples[k].fbb,
                   mean[k], want, se[k]);
      }
      for (size_t j = 0; j < N_TRIPLES; j++)
        for (size_t k = j + 1; k < N_TRIPLES; k++) {
          if (triples[j].faa != triples[k].faa ||
              triples[j].fbb != triples[k].fbb)
            continue;
          const double tol = 4 * sqrt(se[j] * se[j] + se[k] * se[k]);
          if (fabs(mean[j] - mean[k]) > tol)
            fail_msg("fAB %g and %g: means %.4f and %.4f differ by more than "
                     "%.4f",
                     triples[j].fab, triples[k].fab, mean[j], mean[k], tol);
        }
    }
  drumca_lattice_free(lat);
}

/* The model's own start (drumca_lattice_init_mixed, 10 x 200 x 16, lambda
 * 0.5, seed 1): the top grain of every column whose stencil stays clear of
 * the walls (x in 1..nx-2, y in 1..ny-2) sees a full 50/50 neighbourhood,
 * so mean F over its A tops minus mean F over its B tops is 6.5 (fAA - fBB)
 * within 4 standard errors, whatever fAB. */
static void test_initial_mixture(void **state) {
  (void)state;
  enum { LX = 10, LY = 200, LZ = 16 };
  drumca_lattice *lat = NULL;
  assert_int_equal(drumca_lattice_alloc(LX, LY, LZ, &lat, NULL), DRUMCA_OK);
  drumca_rng rng;
  drumca_rng_seed(&rng, 1, 0);
  drumca_lattice_init_mixed(lat, LZ, 0.5, &rng);
  for (size_t k = 0; k < N_TRIPLES; k++) {
    drumca_params p = drumca_params_default();
    p.nx = LX;
    p.ny = LY;
    p.nz = LZ;
    p.faa = triples[k].faa;
    p.fab = triples[k].fab;
    p.fbb = triples[k].fbb;
    drumca_rules rules;
    drumca_rules_init(&rules, &p);
    double sum[3] = {0}, sum2[3] = {0};
    int n[3] = {0};
    for (int x = 1; x < LX - 1; x++)
      for (int y = 1; y < LY - 1; y++) {
        const uint8_t s = drumca_cell(lat, x, y, LZ - 1);
        const double f =
            1e-9 * (double)drumca_friction(lat, &rules, x, y, LZ - 1, s);
        sum[s] += f;
        sum2[s] += f * f;
        n[s]++;
      }
    double mean[3], var_of_mean[3];
    for (int s = DRUMCA_A; s <= DRUMCA_B; s++) {
      assert_true(n[s] > 100);
      mean[s] = sum[s] / n[s];
      var_of_mean[s] = (sum2[s] - n[s] * mean[s] * mean[s]) / (n[s] - 1) / n[s];
    }
    const double diff = mean[DRUMCA_A] - mean[DRUMCA_B];
    const double want = 6.5 * (triples[k].faa - triples[k].fbb);
    const double se = sqrt(var_of_mean[DRUMCA_A] + var_of_mean[DRUMCA_B]);
    if (fabs(diff - want) > 4 * se)
      fail_msg("(%g, %g, %g): mean F_A - F_B %.4f, formula %.4f, s.e. %.4f",
               triples[k].faa, triples[k].fab, triples[k].fbb, diff, want, se);
  }
  drumca_lattice_free(lat);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_mean_over_all_patterns),
      cmocka_unit_test(test_sampled_mean_ignores_fab),
      cmocka_unit_test(test_initial_mixture),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
