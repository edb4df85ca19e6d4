/* SPDX-License-Identifier: MIT */
/*
 * suspctl: the field engineers' tool. Subcommands over the pure advisory modules
 * (core/sag, core/spring): sag from L1/L2/L3, spring rate to ride frequency and static
 * deflection, wheel rate from spring rate and leverage. Each prints readable text or, with
 * --json, one JSON object whose keys name their SI-derived units (sag_mm, sag_pct, f_n_hz).
 *
 * Owns argument parsing and output formatting only; the physics is in core/. Subcommands
 * that need the configuration loader or the daemon core ("advise", "replay") are added to the
 * command table in suspctl.c when those exist.
 */
#ifndef SUSPD_SUSPCTL_H
#define SUSPD_SUSPCTL_H

#include <stdio.h>

/*
 * Run suspctl with argv[0..argc-1] (argv[0] is the program name), writing results to out and
 * errors to err. Returns the exit status: 0 on success, 2 on bad usage (unknown command or
 * option, missing or malformed value, values that contradict each other), 1 if writing the
 * output failed.
 */
int suspctl_main(int argc, char **argv, FILE *out, FILE *err);

#endif /* SUSPD_SUSPCTL_H */
