/* SPDX-License-Identifier: MIT */
/*
 * Reproducible pseudo-random numbers for the simulator: xoshiro256** seeded through
 * splitmix64, so one 64-bit seed gives the same road and the same sensor noise on every
 * machine and every libc. Never rand(): its sequence differs between C libraries.
 *
 * Owns only the state the caller holds; no statics, no I/O.
 */
#ifndef SUSPD_SIM_RNG_H
#define SUSPD_SIM_RNG_H

#include <stdint.h>

struct sim_rng {
	uint64_t s[4];
};

/* One splitmix64 step: advances *state and returns the next output. */
uint64_t sim_rng_splitmix64(uint64_t *state);

/* Seed from a 64-bit value (any value, 0 included, gives a valid non-zero state). */
void sim_rng_seed(struct sim_rng *r, uint64_t seed);

/* Next 64 random bits (xoshiro256**). */
uint64_t sim_rng_next(struct sim_rng *r);

/* Uniform double in [0, 1) with 53 random bits. */
double sim_rng_uniform(struct sim_rng *r);

/* Standard normal deviate (Box-Muller, mean 0, variance 1). */
double sim_rng_gauss(struct sim_rng *r);

#endif /* SUSPD_SIM_RNG_H */
