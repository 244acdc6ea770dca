/*
 * checkpoint_format.h (private to the library): the checkpoint file's
 * layout and the codec of its fixed part, shared by the one-process
 * reader and writer (checkpoint.c) and the MPI ones (dist_checkpoint.c),
 * so that both write and accept the same bytes.
 */
#ifndef DRUMCA_IO_CHECKPOINT_FORMAT_H
#define DRUMCA_IO_CHECKPOINT_FORMAT_H

#include <stdint.h>

#include "drumca/checkpoint.h"
#include "drumca/config.h"
#include "drumca/status.h"

extern const char drumca_ck_magic[8]; /* "DRUMCACK" */
#define CK_BOM 0x01020304u
#define CK_BOM_SWAPPED 0x04030201u

enum {
  CK_PREFIX = 24, /* magic, version, byte-order mark, total length */
  CK_HEAD = 272,  /* the fixed part, prefix included; a multiple of 8 */
  CK_CRC = 4
};

/* The fixed part of the file, as its fields lie in order from CK_PREFIX,
 * and the format version from the prefix (decode fills it; the writers put
 * DRUMCA_CHECKPOINT_VERSION in the prefix). */
typedef struct ck_head {
  uint32_t version;
  int32_t nx, ny, nz, h0;
  double fill, faa, fab, fbb, lambda;
  int64_t r;
  uint64_t seed;
  uint8_t end_wall, x_wall, floor, slide_unit, friction_side, self_term,
      engine, has_flux;
  int64_t steps, sample_every, average_from, checkpoint_every;
  uint64_t n_snapshots;
  int32_t n_sectors, relax_cap; /* relax_cap: 0 in version 1 */
  int64_t t;
  uint64_t attempts, accepted;
  uint64_t rng[4];
  int64_t flux_steps, n_profile, avg_samples;
  uint64_t marks[5];
} ck_head;

/* Every field of drumca_params is saved (head_of, config_of). A parameter
 * added there must be added here too, with a new format version; this
 * trips on x86-64 when the struct grows, as a reminder. */
#if defined(__x86_64__)
_Static_assert(sizeof(drumca_params) == 104,
               "drumca_params changed: save the new field in the checkpoint "
               "(ck_head) and raise DRUMCA_CHECKPOINT_VERSION");
#endif

/* The length of a file of this fixed part, and of each variable region. */
typedef struct ck_layout {
  uint64_t snapshots, sectors, flux, profile, sums, heights, sigma, total;
} ck_layout;

/* a + b and a * b that stick at UINT64_MAX on overflow. */
uint64_t drumca_ck_add_sat(uint64_t a, uint64_t b);
uint64_t drumca_ck_mul_sat(uint64_t a, uint64_t b);

/* The regions' lengths for h (total 0 when they overflow). */
void drumca_ck_layout(const ck_head *h, ck_layout *l);

/* The settings part of the fixed part, from a run's config. */
void drumca_ck_head_of(ck_head *h, const drumca_config *cfg, int has_flux);

/* The fixed part's fields after the prefix, into or out of buf (CK_HEAD
 * bytes). */
void drumca_ck_head_encode(const ck_head *h, uint8_t *buf);
void drumca_ck_head_decode(ck_head *h, const uint8_t *buf);

/* The checks on the file's first CK_PREFIX bytes (buf; the file is len
 * bytes): the magic, byte order, version, the length the prefix states and
 * room for the fixed part. DRUMCA_EFORMAT naming `name` and the check. */
drumca_status drumca_ck_check_prefix(const uint8_t *buf, uint64_t len,
                                     const char *name, drumca_error *err);

/* The checks on a decoded fixed part that need no allocation
 * (DRUMCA_EFORMAT naming `name` and the check). */
drumca_status drumca_ck_check_head(const ck_head *h, const char *name,
                                   drumca_error *err);

/* The decoded settings as a config; snaps is the snapshot list region. */
drumca_status drumca_ck_config_of(const ck_head *h, const uint8_t *snaps,
                                  int threads, drumca_config *cfg,
                                  const char *name, drumca_error *err);

/* Makes room for a new checkpoint at path: the current one becomes prev. */
drumca_status drumca_ck_rotate(const char *path, const char *prev,
                               drumca_error *err);

#endif
