/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/plaus: every transition of one signal's health machine, with exact times.
 */
#include "core/plaus.h"

#include "tests/unit/check_main.h"
#include <math.h>
#include <stdlib.h>

#include "core/ctl.h"
#include "core/e2e.h"

static const struct plaus_cfg cfg = {
	.min = 0.0,
	.max = 100.0,
	.max_rate_per_s = 1000.0,
	.stuck_us = 100000,
	.stuck_tolerance = 0.01,
	.timeout_us = 6000,
	.cycle_us = 2000,
	.confirm_us = 40000,
	.recover_n = 3,
	.recover_hold_us = 50000,
};

static enum plaus_verdict put(struct plaus *p, double v, uint64_t t)
{
	return plaus_sample(p, &cfg, v, t, E2E_STATUS_NONE, false, false);
}

START_TEST(test_waiting_ok_timeout)
{
	struct plaus p;

	plaus_init(&p, 1000);
	ck_assert_uint_eq(p.state, CTL_SIG_WAITING);
	ck_assert(!plaus_usable(&p));
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 1000 + 6000);
	plaus_tick(&p, &cfg, 6999);
	ck_assert_uint_eq(p.state, CTL_SIG_WAITING);
	ck_assert_int_eq(put(&p, 10.0, 5000), PLAUS_ACCEPT);
	ck_assert_uint_eq(p.state, CTL_SIG_OK);
	ck_assert(plaus_usable(&p));
	plaus_tick(&p, &cfg, 10999);
	ck_assert_uint_eq(p.state, CTL_SIG_OK);
	plaus_tick(&p, &cfg, 11000);
	ck_assert_uint_eq(p.state, CTL_SIG_FAULT);
	ck_assert_uint_eq(p.cause, PLAUS_CAUSE_TIMEOUT);
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), UINT64_MAX);
}
END_TEST

START_TEST(test_range_rate_invalid)
{
	struct plaus p;

	plaus_init(&p, 1000);
	put(&p, 10.0, 2000);
	/* the tolerance is already in min/max: 100 is fine, 100.01 not */
	ck_assert_int_eq(put(&p, 11.0, 4000), PLAUS_ACCEPT);  /* 500/s */
	ck_assert_int_eq(put(&p, 13.01, 6000), PLAUS_REJECT); /* 1005/s */
	ck_assert_uint_eq(p.state, CTL_SIG_PENDING);
	ck_assert_uint_eq(p.cause, PLAUS_CAUSE_RATE);
	ck_assert(plaus_usable(&p));
	ck_assert_double_eq(p.value, 11.0);
	/* the rate is judged against the last good value and its time */
	ck_assert_int_eq(put(&p, 13.0, 8000), PLAUS_ACCEPT); /* 2 in 4 ms = 500/s */
	ck_assert_int_eq(put(&p, -0.1, 10000), PLAUS_REJECT);
	ck_assert_int_eq(put(&p, NAN, 12000), PLAUS_REJECT);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 13.0, 14000, E2E_STATUS_OK, true, false),
			 PLAUS_REJECT);
	ck_assert_uint_eq(p.n_rejected, 4);
}
END_TEST

START_TEST(test_pending_confirm_and_clear)
{
	struct plaus p;

	plaus_init(&p, 1000);
	put(&p, 10.0, 2000);
	put(&p, 200.0, 4000);
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 4000 + 6000); /* timeout before confirm */
	/* bad and good alternate: the run of good samples never reaches 3 */
	for (uint64_t t = 6000; t < 44000; t += 2000)
		put(&p, (t / 2000) % 2 ? 200.0 : 10.0, t);
	ck_assert_uint_eq(p.state, CTL_SIG_PENDING);
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 4000 + 40000);
	plaus_tick(&p, &cfg, 43999);
	ck_assert_uint_eq(p.state, CTL_SIG_PENDING);
	plaus_tick(&p, &cfg, 44000);
	ck_assert_uint_eq(p.state, CTL_SIG_FAULT);
	ck_assert(!plaus_usable(&p));

	/* three good samples in a row clear a pending fault */
	plaus_init(&p, 1000);
	put(&p, 10.0, 2000);
	put(&p, 200.0, 4000);
	put(&p, 10.0, 6000);
	put(&p, 10.0, 8000);
	ck_assert_uint_eq(p.state, CTL_SIG_PENDING);
	put(&p, 10.0, 10000);
	ck_assert_uint_eq(p.state, CTL_SIG_OK);
	ck_assert_uint_eq(p.cause, 0);
}
END_TEST

START_TEST(test_recovery)
{
	struct plaus p;

	plaus_init(&p, 1000);
	put(&p, 10.0, 2000);
	plaus_tick(&p, &cfg, 8000);
	ck_assert_uint_eq(p.state, CTL_SIG_FAULT);
	put(&p, 10.0, 20000);
	ck_assert_uint_eq(p.state, CTL_SIG_RECOVERING);
	ck_assert(!plaus_usable(&p));
	put(&p, 10.0, 22000);
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 22000 + 6000);
	put(&p, 10.0, 24000); /* 3 good: the hold decides */
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 24000 + 6000);
	for (uint64_t t = 26000; t < 70000; t += 2000)
		put(&p, 10.0, t);
	ck_assert_uint_eq(p.state, CTL_SIG_RECOVERING);
	ck_assert_uint_eq(plaus_deadline(&p, &cfg), 70000);
	plaus_tick(&p, &cfg, 69999);
	ck_assert_uint_eq(p.state, CTL_SIG_RECOVERING);
	plaus_tick(&p, &cfg, 70000);
	ck_assert_uint_eq(p.state, CTL_SIG_OK);
	/* a bad sample while recovering: straight back to FAULT */
	plaus_tick(&p, &cfg, 80000);
	put(&p, 10.0, 90000);
	ck_assert_uint_eq(p.state, CTL_SIG_RECOVERING);
	put(&p, 500.0, 92000);
	ck_assert_uint_eq(p.state, CTL_SIG_FAULT);
}
END_TEST

START_TEST(test_order_dup_e2e_missing)
{
	struct plaus p;

	plaus_init(&p, 1000);
	put(&p, 10.0, 10000);
	ck_assert_int_eq(put(&p, 10.0, 8000), PLAUS_OLD);
	ck_assert_int_eq(put(&p, 10.0, 10000), PLAUS_DUP);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, 12000, E2E_STATUS_REPEATED, false, false),
			 PLAUS_DUP);
	ck_assert_uint_eq(p.n_old, 1);
	ck_assert_uint_eq(p.n_dup, 2);
	/* 10 ms after the last: 4 missing; 3 ms (1.5 cycles): none */
	put(&p, 10.0, 20000);
	ck_assert_uint_eq(p.n_missing, 4);
	put(&p, 10.0, 23000);
	ck_assert_uint_eq(p.n_missing, 4);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, 25000, E2E_STATUS_LOST, false, false),
			 PLAUS_ACCEPT);
	ck_assert_uint_eq(p.n_missing, 5);
	/* a counter jump with a time gap is counted once, by the gap */
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, 27000, E2E_STATUS_OK, false, false),
			 PLAUS_ACCEPT);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, 33000, E2E_STATUS_LOST, false, false),
			 PLAUS_ACCEPT);
	ck_assert_uint_eq(p.n_missing, 7);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, 35000, E2E_STATUS_CRC_ERROR, false, false),
			 PLAUS_REJECT);
	ck_assert_uint_eq(p.cause, PLAUS_CAUSE_E2E);
	ck_assert_int_eq(
		plaus_sample(&p, &cfg, 10.0, 37000, E2E_STATUS_WRONG_SEQUENCE, false, false),
		PLAUS_REJECT);
	ck_assert_uint_eq(p.state, CTL_SIG_PENDING);
}
END_TEST

START_TEST(test_stuck)
{
	struct plaus p;

	plaus_init(&p, 1000);
	/* standing: constant forever is fine */
	for (uint64_t t = 2000; t < 400000; t += 2000)
		plaus_sample(&p, &cfg, 10.0, t, 0, false, false);
	ck_assert_uint_eq(p.state, CTL_SIG_OK);
	/* moving from 400000: stuck at 500000 exactly; changes below the tolerance do not count */
	uint64_t t;
	for (t = 400000; t < 500000; t += 2000)
		ck_assert_int_eq(
			plaus_sample(&p, &cfg, 10.0 + (t % 4000 ? 0.005 : 0.0), t, 0, false, true),
			PLAUS_ACCEPT);
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.0, t, 0, false, true), PLAUS_REJECT);
	ck_assert_uint_eq(p.state, CTL_SIG_FAULT);
	ck_assert_uint_eq(p.cause, PLAUS_CAUSE_STUCK);
	/* it moves again: recovering */
	ck_assert_int_eq(plaus_sample(&p, &cfg, 10.5, t + 2000, 0, false, true), PLAUS_ACCEPT);
	ck_assert_uint_eq(p.state, CTL_SIG_RECOVERING);
}
END_TEST

START_TEST(test_event_signal_no_timeout)
{
	struct plaus_cfg ev = cfg;
	struct plaus p;

	ev.timeout_us = 0;
	plaus_init(&p, 1000);
	plaus_tick(&p, &ev, 100000000);
	ck_assert_uint_eq(p.state, CTL_SIG_WAITING);
	ck_assert_uint_eq(plaus_deadline(&p, &ev), UINT64_MAX);
}
END_TEST

static Suite *plaus_suite(void)
{
	Suite *s = suite_create("plaus");
	TCase *tc = tcase_create("machine");

	tcase_add_test(tc, test_waiting_ok_timeout);
	tcase_add_test(tc, test_range_rate_invalid);
	tcase_add_test(tc, test_pending_confirm_and_clear);
	tcase_add_test(tc, test_recovery);
	tcase_add_test(tc, test_order_dup_e2e_missing);
	tcase_add_test(tc, test_stuck);
	tcase_add_test(tc, test_event_signal_no_timeout);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(plaus_suite)
