/*
 * dist_checkpoint.h: checkpoints of an MPI run (dist.h), written and read
 * by every rank in parallel, in the very format of checkpoint.h.
 *
 * Invariant: the file an MPI run writes is byte for byte the one a
 * one-process run with the same sectors writes at the same step, so either
 * kind of run resumes from either kind of file, on any number of ranks up
 * to the number of sectors. Every rank writes and reads its own slices
 * with MPI-IO; rank 0 writes the fixed part and the small regions. The
 * CRC-32 of the whole file is assembled from each rank's row CRCs with
 * crc32_combine, so no rank ever reads or holds the whole lattice.
 * Collective over the ranks.
 */
#ifndef DRUMCA_DIST_CHECKPOINT_H
#define DRUMCA_DIST_CHECKPOINT_H

#include <mpi.h>

#include "drumca/averages.h"
#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "mpi/dist.h"
#include "drumca/observe.h"
#include "drumca/status.h"

/* Writes DIR/checkpoint.bin of the whole drum as drumca_checkpoint_write
 * does (the previous one kept as checkpoint.prev.bin): cfg and marks as on
 * rank 0, obs rank 0's observer, avg this rank's averages. DRUMCA_OK or
 * DRUMCA_EIO/ENOMEM, agreed; on failure the previous checkpoint stays. */
drumca_status drumca_dist_checkpoint_write(
    const drumca_dist *d, const char *dir, const drumca_config *cfg,
    const drumca_observer *obs, const drumca_averages *avg,
    const drumca_checkpoint_marks *marks, drumca_error *err);

/* A restored MPI run. */
typedef struct drumca_dist_checkpoint {
  drumca_config cfg;    /* as drumca_checkpoint's */
  drumca_dist *dist;    /* this rank's part, engine set, ghosts filled */
  drumca_observer *obs; /* the whole drum's observer, profile restored */
  drumca_averages *avg; /* this part's averages */
  drumca_checkpoint_marks marks;
} drumca_dist_checkpoint;

/* Reads the checkpoint at path on the ranks of comm, each taking its
 * slices, with `threads` threads each. Every check of
 * drumca_checkpoint_read is made (on the fixed part by every rank, on the
 * slices by their owner, the grain counts and the CRC over all), with the
 * same messages. DRUMCA_OK with *out filled (free with
 * drumca_dist_checkpoint_free), or DRUMCA_EIO, DRUMCA_EFORMAT,
 * DRUMCA_EINVAL (a checkpoint without sectors, or with fewer than the
 * ranks), DRUMCA_ENOMEM: agreed, *out then holding nothing. */
drumca_status drumca_dist_checkpoint_read(MPI_Comm comm, const char *path,
                                          int threads,
                                          drumca_dist_checkpoint *out,
                                          drumca_error *err);

/* Frees what *ck holds (not collective); safe on a zeroed struct. */
void drumca_dist_checkpoint_free(drumca_dist_checkpoint *ck);

#endif
