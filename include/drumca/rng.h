/*
 * rng.h: xoshiro256** random streams (Blackman & Vigna, 2018), seeded through
 * splitmix64.
 *
 * Invariant: a stream's whole future is a function of (seed, stream index)
 * alone. Stream k is stream 0 advanced by k jumps of 2^128 draws, so streams
 * never overlap in any run that could be made; threads and processes each
 * take their own index.
 *
 * Draw protocol (part of drumca's reproducibility contract; every engine must
 * consume draws exactly this way): drumca_rng_below(n) takes one 64-bit draw,
 * multiplies it by n as a 128-bit product and returns the high word (Lemire's
 * method); in the rare case the low word falls below 2^64 mod n the draw is
 * rejected and another taken, so the result is exactly uniform on [0, n).
 */
#ifndef DRUMCA_RNG_H
#define DRUMCA_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct drumca_rng {
  uint64_t s[4];
} drumca_rng;

/* Seeds stream `stream` of `seed`. Never fails; any seed is valid. */
void drumca_rng_seed(drumca_rng *rng, uint64_t seed, uint64_t stream);

/* Advances rng by 2^128 draws (the reference jump polynomial). */
void drumca_rng_jump(drumca_rng *rng);

/* One step of splitmix64 on *state; returns its output. */
uint64_t drumca_splitmix64(uint64_t *state);

static inline uint64_t drumca_rng_rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

/* The next 64-bit output of the stream. */
static inline uint64_t drumca_rng_next(drumca_rng *rng) {
  uint64_t *s = rng->s;
  const uint64_t result = drumca_rng_rotl(s[1] * 5, 7) * 9;
  const uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = drumca_rng_rotl(s[3], 45);
  return result;
}

/* A uniform integer in [0, n), n >= 1, by the protocol above. */
static inline uint64_t drumca_rng_below(drumca_rng *rng, uint64_t n) {
  __extension__ typedef unsigned __int128 u128;
  u128 m = (u128)drumca_rng_next(rng) * n;
  uint64_t low = (uint64_t)m;
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = (u128)drumca_rng_next(rng) * n;
      low = (uint64_t)m;
    }
  }
  return (uint64_t)(m >> 64);
}

/* A uniform double in [0, 1) with 53 random bits. The factor is 2^-53
 * exactly, as a quotient of decimals: C++ before C++17, which includes this
 * header too, has no hexadecimal floating constants. */
static inline double drumca_rng_uniform(drumca_rng *rng) {
  return (double)(drumca_rng_next(rng) >> 11) * (1.0 / 9007199254740992.0);
}

#ifdef __cplusplus
}
#endif

#endif
