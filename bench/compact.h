/*
 * compact.h: the second yardstick of `drumca bench`'s whole-run rows
 * (issue 23): a compact straightforward implementation of docs/model.md's
 * rules 1 to 3, as a careful first version would be written: one byte a
 * cell in a lattice padded with a layer of wall cells (x-wall, end wall,
 * floor) so that the stencil needs no bounds test, padded heights whose
 * ghosts reject every move out of the box, and the 12-term friction sum at
 * every attempt from xoshiro256** draws. It keeps the draw protocol
 * (sim.h), so from the state of a drumca_sim it makes the same trajectory,
 * which tests/test_bench.c checks; it is not part of the library.
 */
#ifndef DRUMCA_BENCH_COMPACT_H
#define DRUMCA_BENCH_COMPACT_H

#include <stdbool.h>
#include <stdint.h>

#include "drumca/sim.h"

typedef struct cp_sim cp_sim;

/* A copy of sim's lattice, random stream and rules (serial, slide unit
 * sweep or attempt; not relax). NULL when out of memory or when sim's
 * slide unit is relax. The caller owns the result: cp_free. */
cp_sim *cp_alloc(const drumca_sim *sim);
void cp_free(cp_sim *s);

/* One time step, rule 3; false when the rotation would overflow (nothing
 * rotated then). */
bool cp_step(cp_sim *s);

/* Copies the lattice out in drumca_lattice's layout (nx ny nz cells, nx ny
 * heights), for the comparison with drumca. */
void cp_lattice(const cp_sim *s, uint8_t *sigma, int32_t *h);
uint64_t cp_attempts(const cp_sim *s);
uint64_t cp_accepted(const cp_sim *s);

#endif
