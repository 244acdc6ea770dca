/*
 * rng.c: seeding and jumping of xoshiro256** streams (see rng.h).
 * The constants are those of the reference implementation at
 * prng.di.unimi.it (xoshiro256starstar.c, splitmix64.c).
 */
#include "drumca/rng.h"

uint64_t drumca_splitmix64(uint64_t *state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void drumca_rng_jump(drumca_rng *rng) {
  static const uint64_t jump[] = {0x180ec6d33cfd0abaULL, 0xd5a61266f0c9392cULL,
                                  0xa9582618e03fc9aaULL, 0x39abdc4529b1661cULL};
  uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (int i = 0; i < 4; i++) {
    for (int b = 0; b < 64; b++) {
      if (jump[i] & (UINT64_C(1) << b)) {
        s0 ^= rng->s[0];
        s1 ^= rng->s[1];
        s2 ^= rng->s[2];
        s3 ^= rng->s[3];
      }
      drumca_rng_next(rng);
    }
  }
  rng->s[0] = s0;
  rng->s[1] = s1;
  rng->s[2] = s2;
  rng->s[3] = s3;
}

void drumca_rng_seed(drumca_rng *rng, uint64_t seed, uint64_t stream) {
  uint64_t state = seed;
  for (int i = 0; i < 4; i++)
    rng->s[i] = drumca_splitmix64(&state);
  /* splitmix64 never yields four zero words from one seed, but be explicit:
   * the all-zero state is xoshiro's only fixed point. */
  if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0)
    rng->s[0] = 1;
  for (uint64_t k = 0; k < stream; k++)
    drumca_rng_jump(rng);
}
