/* SPDX-License-Identifier: MIT */
/* clock: CLOCK_MONOTONIC (and, for timestamp conversion, CLOCK_REALTIME) in µs for the shell. */
#include "shell/clock.h"

uint64_t clock_now_us(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

uint64_t clock_real_us(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_REALTIME, &ts);
	return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

struct timespec clock_ts_from_us(uint64_t t_us)
{
	struct timespec ts = {
		.tv_sec = (time_t)(t_us / 1000000u),
		.tv_nsec = (long)(t_us % 1000000u) * 1000,
	};

	return ts;
}
