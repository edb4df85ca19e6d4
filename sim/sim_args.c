/* SPDX-License-Identifier: MIT */
/*
 * sim_args: the command-line helpers of the scooter-sim front ends (see sim_args.h).
 */
#include "sim/sim_args.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "util/version.h"

int sim_args_parse_ll(const char *opt, const char *arg, long long lo, long long hi, long long *ret)
{
	char *end;
	long long v;

	errno = 0;
	v = strtoll(arg, &end, 10);
	if (end == arg || *end || errno || v < lo || v > hi) {
		fprintf(stderr, "scooter-sim: %s '%s' must be a number %lld..%lld\n", opt, arg, lo,
			hi);
		return -EINVAL;
	}
	*ret = v;
	return 0;
}

void sim_args_version(FILE *f)
{
	fprintf(f, "scooter-sim %s\n", version_string());
}
