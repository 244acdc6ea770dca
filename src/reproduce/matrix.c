/*
 * matrix.c: the readings matrix in the report (matrix.h).
 *
 * Invariant: the tables read only the seeds' measured criteria (R's runs),
 * in the order of the readings (P, T, W, TW) and of V2.1's scenarios.
 */
#include <math.h>
#include <stdio.h>

#include "claims.h"
#include "matrix.h"

/* The measured seeds' values of one quantity of a scenario, into v; the
 * count. */
static int seed_values(const repro *R, const repro_scenario *s,
                       double (*get)(const drumca_criteria *), double *v) {
  int n = 0;
  for (int i = 0; s != NULL && i < R->seeds; i++)
    v[n++] = s->run[i].measured ? get(&s->run[i].crit) : NAN;
  return n;
}

static double radial_100(const drumca_criteria *c) {
  return c->c1_radial_index;
}
static double axial_early(const drumca_criteria *c) {
  return c->early.axial_index;
}
static double axial_late(const drumca_criteria *c) {
  return c->late.axial_index;
}
static double clean_late(const drumca_criteria *c) {
  return c->late.clean_fraction;
}
static double bend(const drumca_criteria *c) { return c->shape.bend; }

typedef struct mx_column {
  const char *head;
  double (*get)(const drumca_criteria *);
  int prec;
} mx_column;

/* One table per reading: each scenario's seed means of the quantities the
 * claims read. */
static void reading_table(report *r, const repro *R, int reading) {
  static const mx_column cols[] = {
      {"radial index, t = 100", radial_100, 3},
      {"axial index, 2nd snapshot time", axial_early, 4},
      {"axial index, end", axial_late, 4},
      {"clean fraction, end", clean_late, 3},
      {"bend", bend, 2}};
  enum { NCOLS = sizeof cols / sizeof cols[0] };
  const char *head[NCOLS + 1] = {"scenario"};
  for (int k = 0; k < NCOLS; k++)
    head[k + 1] = cols[k].head;
  char title[96];
  snprintf(title, sizeof title, "Reading %s: r = %ld, %s",
           repro_reading_name(reading), repro_reading_r(reading),
           repro_reading_b_walls(reading) ? "B at every wall" : "B end walls");
  rep_heading(r, 3, title);
  rep_table_start(r, head, NCOLS + 1);
  for (int i = 0; i < R->n; i++) {
    const repro_scenario *s = &R->sc[i];
    if (s->reading != reading || s->role == MX_RSERIES || s->role == MX_PAPER5)
      continue;
    double v[REPRO_MAX_SEEDS];
    repro_cell c[NCOLS];
    for (int k = 0; k < NCOLS; k++)
      c[k] = repro_ms(v, seed_values(R, s, cols[k].get, v), cols[k].prec);
    rep_row(r, "%s (%s)|%s|%s|%s|%s|%s", s->name, s->what, c[0].s, c[1].s,
            c[2].s, c[3].s, c[4].s);
  }
  rep_table_end(r);
}

void repro_matrix_sections(report *r, const repro *R) {
  rep_heading(r, 2, "The readings matrix (criteria version 2)");
  rep_para(r, "Each reading's scenarios (docs/criteria.md, V2.1), measured by "
              "the single-run criteria on every seed: mean ± s.e. over the "
              "seeds that measured the quantity.");
  for (int k = 0; k < RD_COUNT; k++)
    reading_table(r, R, k);
}
