/* SPDX-License-Identifier: MIT */
/*
 * suspctl: the field engineers' tool. Subcommands over the pure advisory modules
 * (adv/sag, adv/spring): sag from L1/L2/L3, spring rate to ride frequency and static
 * deflection, wheel rate from spring rate and leverage; and over the daemon's own
 * configuration loader, DBC binding and core: "advise" (the sag advice the daemon gives for a
 * configuration and a measured sag) and "replay" (a candump -L ride log through the daemon's
 * decode -> core -> encode path, offline and deterministic). Each prints readable text or, with
 * --json, JSON whose keys name their SI-derived units (sag_mm, sag_pct, f_n_hz).
 *
 * Owns argument parsing, the offline schedule of replay and output formatting only; the
 * physics is in core/, the decoding and encoding in map/map.
 */
#ifndef SUSPD_SUSPCTL_H
#define SUSPD_SUSPCTL_H

#include <stdbool.h>
#include <stdio.h>

#include "adv/adv.h"

/*
 * Run suspctl with argv[0..argc-1] (argv[0] is the program name), writing results to out and
 * errors to err. Returns the exit status: 0 on success, 2 on bad usage (unknown command or
 * option, missing or malformed value, values that contradict each other), 1 when the
 * configuration or the log is bad or writing the output failed.
 */
int suspctl_main(int argc, char **argv, FILE *out, FILE *err);

/* One "advise" question: a measured rider sag on one axle of a set of advisory parameters. */
struct suspctl_advise_req {
	const struct adv_params *params;
	bool from_conf;	       /* the parameters came from the configuration (else defaults) */
	bool from_inline;      /* the axle's vehicle came from the command line */
	unsigned int axle;     /* 0 front, 1 rear */
	enum sag_style style;  /* the band */
	double sag_mm;	       /* measured rider sag, wheel travel */
	double conf_travel_mm; /* the configuration's travel of that axle, NaN if none: a note is
				  printed when it differs from the model's */
};

/*
 * The advice as "suspctl advise" prints it (text, or one JSON object), for parameters given
 * in-process. Returns 0, 2 when the sag is not within (0, wheel travel) or axle/style is
 * unknown, 1 when the parameters do not pass adv_params_check (message on err).
 */
int suspctl_advise_print(const struct suspctl_advise_req *q, bool json, FILE *out, FILE *err);

#endif /* SUSPD_SUSPCTL_H */
