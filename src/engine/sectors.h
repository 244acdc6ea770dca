/*
 * sectors.h (private to the engine): the slide loops of one sector, one per
 * engine, called by the sector mode's scheduler in sim.c.
 */
#ifndef DRUMCA_ENGINE_SECTORS_H
#define DRUMCA_ENGINE_SECTORS_H

#include <stdint.h>

#include "drumca/sim.h"

/* n attempts inside sector sec, drawn from its stream: u = below(6 * nx *
 * width), local column u / 6 (x = local / width, y = y0 + local % width),
 * direction u % 6 as in the serial protocol. Adds to sec->accepted and to
 * the flux sums; touches no counter of sim (other sectors run at once). */
void drumca_reference_sector_slides(drumca_sim *sim, drumca_sector *sec,
                                    uint64_t n);
void drumca_fast_sector_slides(struct drumca_fast *fast, drumca_sim *sim,
                               drumca_sector *sec, uint64_t n);

#endif
