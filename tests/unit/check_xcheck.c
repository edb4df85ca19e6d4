/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/xcheck: the command-achieved and the speed-against-strokes monitors, every
 * transition at exact times.
 */
#include "core/xcheck.h"

#include "tests/unit/check_main.h"

#define MS 1000u
#define T0 1000000u

static const struct xcheck_achieve_cfg acfg = { .tol = 1.0, .response_us = 200 * MS };

/* Steps every 10 ms from *t to t_end with a constant command and actual setting. */
static void ach_run(struct xcheck_achieve *a, uint64_t *t, uint64_t t_end, double cmd,
		    double actual)
{
	for (; *t <= t_end; *t += 10 * MS)
		xcheck_achieve_step(a, &acfg, cmd, true, actual, *t);
	*t -= 10 * MS;
}

START_TEST(test_achieve_follows)
{
	struct xcheck_achieve a;
	uint64_t t = T0;

	xcheck_achieve_init(&a);
	ach_run(&a, &t, T0 + 1000 * MS, 12.0, 12.0);
	ck_assert(a.tested);
	ck_assert(!a.failed);
	/* within the tolerance: achieved */
	ach_run(&a, &t, t + 1000 * MS, 12.0, 13.0);
	ck_assert(!a.failed);
	/* a step from 12 to 5: the actuator moves for 150 ms, then sits at 5 */
	for (int k = 1; k <= 15; k++) {
		t += 10 * MS;
		xcheck_achieve_step(&a, &acfg, 5.0, true, 12.0 - 7.0 * k / 15.0, t);
		ck_assert(!a.failed);
	}
	ach_run(&a, &t, t + 1000 * MS, 5.0, 5.0);
	ck_assert(!a.failed);
	/* a command moving every step (a law) the actuator follows one step late */
	for (int k = 0; k < 200; k++) {
		t += 10 * MS;
		xcheck_achieve_step(&a, &acfg, 5.0 + (k % 7), true, 5.0 + ((k + 6) % 7), t);
		ck_assert(!a.failed);
	}
}
END_TEST

START_TEST(test_achieve_stuck)
{
	struct xcheck_achieve a;
	uint64_t t = T0, t_change, t_fail = 0;
	double lo, hi;

	xcheck_achieve_init(&a);
	ach_run(&a, &t, T0 + 1000 * MS, 12.0, 12.0);
	/* the valve sticks at 12 and the command goes to 5 */
	t_change = t + 10 * MS;
	for (t = t_change; t <= t_change + 2000 * MS; t += 10 * MS) {
		xcheck_achieve_step(&a, &acfg, 5.0, true, 12.0, t);
		if (a.failed && !t_fail)
			t_fail = t;
	}
	ck_assert_uint_ne(t_fail, 0);
	/* the old command stays in the envelope for response_us .. 2 x response_us, then the
	 * actual setting must be away for response_us more */
	ck_assert_uint_ge(t_fail - t_change, 2 * acfg.response_us - 10 * MS);
	ck_assert_uint_le(t_fail - t_change, 3 * acfg.response_us + 10 * MS);
	xcheck_achieve_envelope(&a, &lo, &hi);
	ck_assert(lo == 5.0 && hi == 5.0);
	/* it moves again: passes after response_us inside */
	t -= 10 * MS;
	for (int k = 0; k < 20; k++) {
		t += 10 * MS;
		xcheck_achieve_step(&a, &acfg, 5.0, true, 5.5, t);
		ck_assert(a.failed);
	}
	t += 10 * MS;
	xcheck_achieve_step(&a, &acfg, 5.0, true, 5.5, t);
	ck_assert(!a.failed);
}
END_TEST

START_TEST(test_achieve_no_status_no_verdict)
{
	struct xcheck_achieve a;
	struct xcheck_achieve_cfg off = acfg;
	uint64_t t = T0;

	xcheck_achieve_init(&a);
	for (; t < T0 + 2000 * MS; t += 10 * MS) {
		xcheck_achieve_step(&a, &acfg, 5.0, false, 12.0, t);
		ck_assert(!a.tested && !a.failed);
	}
	ach_run(&a, &t, t + 1000 * MS, 5.0, 12.0);
	ck_assert(a.failed);
	/* the status is lost: no verdict, the failure ends (the status timeout is its own DTC) */
	xcheck_achieve_step(&a, &acfg, 5.0, false, 12.0, t + 10 * MS);
	ck_assert(!a.tested && !a.failed);
	/* back, still away: no verdict until it has been away for response_us again */
	xcheck_achieve_step(&a, &acfg, 5.0, true, 12.0, t + 20 * MS);
	ck_assert(!a.tested && !a.failed);
	xcheck_achieve_step(&a, &acfg, 5.0, true, 12.0, t + 20 * MS + acfg.response_us);
	ck_assert(a.tested && a.failed);
	/* the check switched off */
	off.response_us = 0;
	xcheck_achieve_init(&a);
	for (t = T0; t < T0 + 2000 * MS; t += 10 * MS) {
		xcheck_achieve_step(&a, &off, 5.0, true, 12.0, t);
		ck_assert(!a.tested && !a.failed);
	}
}
END_TEST

static const struct xcheck_speed_cfg scfg = {
	.window_us = 10000 * MS,
	.moving_kph = 5.0,
	.frozen_kph = 0.02,
};

START_TEST(test_speed_standstill_while_riding)
{
	struct xcheck_speed x;
	uint64_t t;

	xcheck_speed_init(&x);
	/* standing, calm: no verdict */
	for (t = T0; t < T0 + 20000 * MS; t += 20 * MS) {
		xcheck_speed_step(&x, &scfg, true, 0.0, false, t);
		ck_assert(!x.tested && !x.failed);
	}
	/* both strokes ride while the speed reads 0: fails after the window, not before */
	uint64_t t1 = t;

	for (; t < t1 + 10000 * MS; t += 20 * MS) {
		xcheck_speed_step(&x, &scfg, true, 0.0, true, t);
		ck_assert(!x.failed);
	}
	xcheck_speed_step(&x, &scfg, true, 0.0, true, t);
	ck_assert(x.failed && x.tested);
	/* latched while the vehicle calms down */
	xcheck_speed_step(&x, &scfg, true, 0.0, false, t + 20 * MS);
	ck_assert(x.failed && x.tested);
	/* the speed comes alive: passes */
	xcheck_speed_step(&x, &scfg, true, 12.0, true, t + 40 * MS);
	ck_assert(!x.failed && x.tested);
}
END_TEST

START_TEST(test_speed_interrupted_excitation)
{
	struct xcheck_speed x;
	uint64_t t = T0;

	xcheck_speed_init(&x);
	/* 9 s riding, a calm moment, 9 s again: never 10 s without a break */
	for (int round = 0; round < 3; round++) {
		uint64_t t1 = t;

		for (; t < t1 + 9000 * MS; t += 20 * MS) {
			xcheck_speed_step(&x, &scfg, true, 0.0, true, t);
			ck_assert(!x.failed);
		}
		xcheck_speed_step(&x, &scfg, true, 0.0, false, t);
		t += 20 * MS;
	}
}
END_TEST

START_TEST(test_speed_frozen_and_alive)
{
	struct xcheck_speed x;
	uint64_t t = T0, t1;
	unsigned int passes = 0;

	xcheck_speed_init(&x);
	/* riding at a speed that changes by 0.05 km/h once a second: alive, passes each time */
	for (int k = 0; t < T0 + 30000 * MS; t += 20 * MS, k++) {
		xcheck_speed_step(&x, &scfg, true, 25.0 + 0.05 * (k / 50 % 2), true, t);
		ck_assert(!x.failed);
		passes += x.tested;
	}
	ck_assert_uint_eq(passes, 30);
	/* frozen within the tolerance at 25.01: fails after the window */
	t1 = t;
	for (int k = 0; t < t1 + 10000 * MS; t += 20 * MS, k++) {
		xcheck_speed_step(&x, &scfg, true, 25.0 + 0.01 * (k % 2), true, t);
		ck_assert(!x.failed);
	}
	/* the first frozen sample was a change from 25.05: the window starts at the second */
	xcheck_speed_step(&x, &scfg, true, 25.0, true, t);
	ck_assert(!x.failed);
	t += 20 * MS;
	xcheck_speed_step(&x, &scfg, true, 25.0, true, t);
	ck_assert(x.failed);
	/* the speed is lost: no verdict, but the failure stays latched (071 saw a stall of the
	 * guest end it, and a DTC clear let through while the wheels rode) */
	xcheck_speed_step(&x, &scfg, false, 25.0, true, t + 20 * MS);
	ck_assert(!x.tested && x.failed);
	/* back at the frozen reading: still failed */
	xcheck_speed_step(&x, &scfg, true, 25.0, true, t + 40 * MS);
	ck_assert(x.failed);
	/* lost again, then back alive (moving and changed): passes */
	xcheck_speed_step(&x, &scfg, false, 25.0, true, t + 60 * MS);
	xcheck_speed_step(&x, &scfg, true, 26.0, true, t + 80 * MS);
	ck_assert(x.tested && !x.failed);
	/* a loss restarts the suspicion: frozen at 26 for 5 s, lost, then a whole window again */
	t += 100 * MS;
	for (t1 = t; t < t1 + 5000 * MS; t += 20 * MS)
		xcheck_speed_step(&x, &scfg, true, 26.0, true, t);
	xcheck_speed_step(&x, &scfg, false, 26.0, true, t);
	for (t += 20 * MS, t1 = t; t < t1 + 10000 * MS; t += 20 * MS) {
		xcheck_speed_step(&x, &scfg, true, 26.0, true, t);
		ck_assert(!x.failed);
	}
	xcheck_speed_step(&x, &scfg, true, 26.0, true, t + 20 * MS);
	ck_assert(x.failed);
}
END_TEST

START_TEST(test_speed_off)
{
	struct xcheck_speed_cfg off = scfg;
	struct xcheck_speed x;

	off.window_us = 0;
	xcheck_speed_init(&x);
	for (uint64_t t = T0; t < T0 + 30000 * MS; t += 20 * MS) {
		xcheck_speed_step(&x, &off, true, 0.0, true, t);
		ck_assert(!x.tested && !x.failed);
	}
}
END_TEST

static Suite *xcheck_suite(void)
{
	Suite *s = suite_create("xcheck");
	TCase *tc = tcase_create("achieve");
	TCase *ts = tcase_create("speed");

	tcase_add_test(tc, test_achieve_follows);
	tcase_add_test(tc, test_achieve_stuck);
	tcase_add_test(tc, test_achieve_no_status_no_verdict);
	suite_add_tcase(s, tc);
	tcase_add_test(ts, test_speed_standstill_while_riding);
	tcase_add_test(ts, test_speed_interrupted_excitation);
	tcase_add_test(ts, test_speed_frozen_and_alive);
	tcase_add_test(ts, test_speed_off);
	suite_add_tcase(s, ts);
	return s;
}

CHECK_MAIN(xcheck_suite)
