/* SPDX-License-Identifier: MIT */
/*
 * sim_args: what the scooter-sim front ends (sim_cli, sim_bench_cli, sim_truth) share to read
 * their command lines, so that none includes another. Writes one line to stderr on a bad
 * argument, and the version line where asked; nothing else.
 */
#ifndef SUSPD_SIM_ARGS_H
#define SUSPD_SIM_ARGS_H

#include <stdio.h>

/*
 * Parse option opt's argument arg as a decimal integer in [lo, hi] into *ret. Returns 0, or
 * -EINVAL after one line on stderr naming the option, the value and the range (*ret is then
 * untouched).
 */
int sim_args_parse_ll(const char *opt, const char *arg, long long lo, long long hi, long long *ret);

/* The answer to --version of scooter-sim and each of its commands: "scooter-sim VERSION". */
void sim_args_version(FILE *f);

#endif /* SUSPD_SIM_ARGS_H */
