/*
 * ensemble.h: a criterion measured on N runs that differ only in their
 * seed, reduced to what `drumca reproduce` reports: the mean and standard
 * error of a value over the seeds, and the verdict of a claim from the
 * verdicts of its seeds (docs/criteria.md, "Seed ensembles").
 *
 * Invariant: pure functions of their arguments; they never print or exit.
 * A seed whose value is NaN (not measured) enters no mean; a seed whose
 * verdict is not measured or not measurable supports no verdict but still
 * counts among the N seeds, so a failed run can only weaken a claim.
 *
 * Part of the program's analysis library (with criteria.h); not installed.
 */
#ifndef DRUMCA_ENSEMBLE_H
#define DRUMCA_ENSEMBLE_H

#include <stddef.h>

#include "analysis/criteria.h"

/* Over the finite values of v[0..n-1]: their count, mean, and the standard
 * error of the mean, s / sqrt(count) with s the sample standard deviation
 * (divisor count - 1). mean is NaN when count = 0, se when count < 2. */
typedef struct drumca_seed_stat {
  size_t n;
  double mean, se;
} drumca_seed_stat;

drumca_seed_stat drumca_seed_stat_of(const double *v, size_t n);

/* The count of the finite values of v[0..n-1] with v >= min (at_least) or
 * v < max, for "k of N seeds satisfy the threshold". */
size_t drumca_count_at_least(const double *v, size_t n, double min);
size_t drumca_count_below(const double *v, size_t n, double max);

/* A claim's verdict over N seeds. With R seeds reproduced and P partly:
 * reproduced when 4 R >= 3 N (at least three quarters of the seeds),
 * partly when 4 (R + P) >= N (at least a quarter of them at least partly),
 * else not reproduced; when no seed was measured, not measurable if some
 * seed was not measurable, else not measured. `support` is the count of
 * seeds that agree with the verdict: R for reproduced, R + P for partly,
 * the not reproduced ones for not reproduced, and the unmeasured ones for
 * the last two. */
typedef struct drumca_ensemble_verdict {
  drumca_verdict verdict;
  size_t seeds;
  size_t reproduced, partly, not_reproduced, not_measured, not_measurable;
  size_t support;
} drumca_ensemble_verdict;

drumca_ensemble_verdict drumca_ensemble_verdict_of(const drumca_verdict *v,
                                                   size_t n);

/* The support of verdict `v` among the seeds' own verdicts (as above), for
 * a claim whose verdict is not the seeds' vote (C7, judged on the seed
 * means). */
size_t drumca_ensemble_support(const drumca_ensemble_verdict *e,
                               drumca_verdict v);

#endif
