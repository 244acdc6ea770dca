/*
 * drumca.h: the whole public API of libdrumca in one include. Each module's
 * own header (drumca/sim.h, drumca/run.h, ...) may be included alone as
 * well; this one includes every header installed in include/drumca/.
 *
 * Invariant: it lists every other header of include/drumca/ (the install
 * test compiles it and checks that the folder and the list agree).
 */
#ifndef DRUMCA_DRUMCA_H
#define DRUMCA_DRUMCA_H

#include "drumca/averages.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/init.h"
#include "drumca/lattice.h"
#include "drumca/mpi.h"
#include "drumca/npy.h"
#include "drumca/observe.h"
#include "drumca/params.h"
#include "drumca/rng.h"
#include "drumca/rotation.h"
#include "drumca/run.h"
#include "drumca/runinfo.h"
#include "drumca/sim.h"
#include "drumca/slide.h"
#include "drumca/status.h"
#include "drumca/timeseries.h"
#include "drumca/version.h"
#include "drumca/vti.h"
#include "drumca/world.h"

/* Every header above declares its API inside extern "C" itself, so that it
 * may be included alone from C++; this one declares nothing of its own,
 * and the block keeps anything added here later a C declaration too. */
#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif
