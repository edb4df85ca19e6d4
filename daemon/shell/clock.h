/* SPDX-License-Identifier: MIT */
/*
 * clock: the only place the shell reads time. Monotonic microseconds are what the pure rings
 * are given as "now".
 */
#ifndef SUSPD_CLOCK_H
#define SUSPD_CLOCK_H

#include <stdint.h>
#include <time.h>

/* CLOCK_MONOTONIC in µs. */
uint64_t clock_now_us(void);

/* CLOCK_REALTIME in µs: only to convert kernel receive timestamps (SO_TIMESTAMP). */
uint64_t clock_real_us(void);

/* Converts µs of CLOCK_MONOTONIC to a timespec for timerfd_settime(TFD_TIMER_ABSTIME). */
struct timespec clock_ts_from_us(uint64_t t_us);

#endif
