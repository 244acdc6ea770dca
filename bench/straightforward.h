/*
 * straightforward.h: the yardstick of `drumca bench`'s whole-run rows. A
 * straightforward implementation of docs/model.md's rules 1 to 3, as anyone
 * would first write them: direct arrays, every cell looked up through the
 * wall rules, the 12-term friction sum computed at every attempt, no
 * caches. It keeps the draw protocol (sim.h), so from the state of a
 * drumca_sim it makes the same trajectory, which tests/test_bench.c checks;
 * it is not part of the library.
 */
#ifndef DRUMCA_BENCH_STRAIGHTFORWARD_H
#define DRUMCA_BENCH_STRAIGHTFORWARD_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/sim.h"

typedef struct sf_sim sf_sim;

/* A copy of sim's lattice, random stream and rules (serial, slide unit
 * sweep or attempt; not relax). NULL when out of memory or when sim's
 * slide unit is relax. The caller owns the result: sf_free. */
sf_sim *sf_alloc(const drumca_sim *sim);
void sf_free(sf_sim *s);

/* One time step, rule 3; false when the rotation would overflow (nothing
 * rotated then). */
bool sf_step(sf_sim *s);

/* The lattice (x-major, nz cells a column, as drumca_lattice) and
 * heights, and the counters, for the comparison with drumca. */
const uint8_t *sf_sigma(const sf_sim *s);
const int32_t *sf_heights(const sf_sim *s);
uint64_t sf_attempts(const sf_sim *s);
uint64_t sf_accepted(const sf_sim *s);

#endif
