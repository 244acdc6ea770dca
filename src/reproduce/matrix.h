/*
 * matrix.h: the readings matrix of criteria version 2 in the report
 * (src/reproduce/matrix.c, docs/criteria.md V2): the claims judged under
 * each reading of the paper against their identical-grain controls, the
 * score that ranks the readings, and the tables beside them.
 *
 * Invariant: every value shown is measured on the runs of R (mean ± s.e.
 * over the seeds that measured it); a quantity no seed measured is "n/a",
 * never guessed.
 */
#ifndef DRUMCA_REPRODUCE_MATRIX_H
#define DRUMCA_REPRODUCE_MATRIX_H

#include "report.h"
#include "reproduce.h"

/* Writes the matrix's sections of the report of a --matrix reproduce. */
void repro_matrix_sections(report *r, const repro *R);
/* Whether every figure of seed 1 of matrix scenario s that the report
 * shows is in its figures/. */
bool repro_mx_have_figures(const repro *R, const repro_scenario *s);

#endif
