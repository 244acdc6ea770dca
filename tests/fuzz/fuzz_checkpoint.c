/*
 * fuzz_checkpoint.c: libFuzzer target for the checkpoint reader
 * (drumca_checkpoint_decode). Each input is decoded as it is, and again
 * with its CRC-32 set right, so that mutations get past the checksum to
 * every later check.
 * Invariant: any bytes are refused with a message or decoded into a state
 * that passes every check, never a crash, a leak or undefined behaviour.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "engine/sim_internal.h"
#include "drumca/checkpoint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void decode(const uint8_t *data, size_t size) {
  drumca_checkpoint ck;
  drumca_error err;
  if (drumca_checkpoint_decode(data, size, "fuzz", 1, &ck, &err) == DRUMCA_OK) {
    /* A decoded state must run: one step (unless the step is legitimately
     * long: r may be anything up to LONG_MAX). */
    if (ck.sim->t < ck.cfg.steps && ck.sim->params.r <= 64 &&
        drumca_sim_attempts_per_step(ck.sim) <= (1u << 16))
      (void)drumca_sim_step(ck.sim, &err);
    drumca_checkpoint_free(&ck);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20))
    return 0;
  decode(data, size);
  if (size < 28)
    return 0;
  uint8_t *copy = malloc(size);
  if (copy == NULL)
    return 0;
  memcpy(copy, data, size);
  /* Let the length field match too, so the layout checks are reached. */
  const uint64_t len = size;
  memcpy(copy + 16, &len, 8);
  const uint32_t crc = (uint32_t)crc32(0L, copy, (uInt)(size - 4));
  memcpy(copy + size - 4, &crc, 4);
  decode(copy, size);
  free(copy);
  return 0;
}
