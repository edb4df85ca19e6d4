/* SPDX-License-Identifier: MIT */
/*
 * "scooter-sim ride-bench": runs the ride-quality matrix (sim_bench.h) and prints a table per
 * cell, the summary and, last, the benchmark line. Writes to stdout/stderr; reads the
 * scenario files and the monotonic clock (for the run time it reports) only.
 */
#ifndef SUSPD_SIM_BENCH_CLI_H
#define SUSPD_SIM_BENCH_CLI_H

/*
 * argv[0] is "ride-bench". Options: --dir DIR (scenario files, default
 * sim/scenarios), --classes LETTERS (default BCDE), --speeds LIST (km/h, comma
 * separated, default 10,20,30,45), --steps N (fixed settings 0..1, default 9), --seed N (base
 * seed of the random roads, default 1), --brief (no per-cell tables). Returns the exit
 * status: 0 done (whether the aim is met or not), 1 a file or run error, 2 usage.
 */
int sim_bench_main(int argc, char **argv);

#endif /* SUSPD_SIM_BENCH_CLI_H */
