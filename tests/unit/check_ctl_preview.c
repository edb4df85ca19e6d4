/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/ctl_preview, the rear-wheel preview's road record, on hand-made inputs
 * with known answers: with the tyre taken as rigid and the body still the recorded road is the
 * travel, so a ramp of the travel is a road rising at slope x speed under the rear a wheelbase
 * later; the tyre's deflection from a known force; the span's rise and fall; a gap, a reversal
 * and a rebase. (Against a simulated vehicle: sim/tests/check_sim_preview.c.)
 */
#include "core/ctl_preview.h"

#include "tests/unit/check_main.h"
#include <math.h>

#define DT_US 2000

/* wheelbase 1.2 m; tyre rigid unless tyre_n_per_m is given */
static void setup_pv(struct ctl_preview *p, double tyre_n_per_m)
{
	const struct ctl_preview_plant pl = { .tyre_n_per_m = tyre_n_per_m,
					      .wheel_n_per_m = 50e3,
					      .unsprung_kg = 2.5,
					      .static_tyre_n = 400.0,
					      .wheelbase_m = 1.2 };

	ctl_preview_init(p, &pl);
}

/*
 * Ride at v_m_s for n samples from t0 with the front travel travel(s) (m) at distance s, the
 * body still; returns the time after the last sample.
 */
static uint64_t ride(struct ctl_preview *p, double v_m_s, double s0, uint64_t t0, int n,
		     double (*travel)(double s), double *ret_s)
{
	double prev = travel(s0), s = s0;

	for (int k = 0; k < n; k++, t0 += DT_US) {
		s = s0 + v_m_s * (double)k * DT_US * 1e-6;
		double x = travel(s);

		ctl_preview_push(p, x, (x - prev) / (DT_US * 1e-6), 0.0, 0.0, 0.0, s, t0);
		prev = x;
	}
	*ret_s = s;
	return t0;
}

/* flat to 2 m, then rising 1 % (10 mm per m) */
static double ramp(double s)
{
	return 0.02 + (s > 2.0 ? 0.01 * (s - 2.0) : 0.0);
}

START_TEST(test_ramp_reaches_the_rear)
{
	struct ctl_preview p;
	double s, v;

	setup_pv(&p, 0.0);
	/* 5 m/s for 0.8 s: to 4 m; the rear is at 2.8 m, on the ramp */
	ride(&p, 5.0, 0.0, 1000000, 400, ramp, &s);
	ck_assert(ctl_preview_road_vel(&p, s, 5.0, 0.012, 0.010, &v));
	/* the travel's mean over 1 s lags the ramp: a rigid tyre gives the travel less it, whose
	 * slope is still most of 1 % x 5 m/s (and at most 1 % more: samples 1 cm apart in bins of
	 * 1 cm, one on a bin's edge may be rounded into the bin before) */
	ck_assert_double_gt(v, 0.03);
	ck_assert_double_lt(v, 0.0505);
	/* the rear, still on the flat (front at 2.5 m, rear at 1.3 m): nothing */
	setup_pv(&p, 0.0);
	ride(&p, 5.0, 0.0, 1000000, 250, ramp, &s);
	ck_assert(ctl_preview_road_vel(&p, s, 5.0, 0.012, 0.010, &v));
	ck_assert_double_eq_tol(v, 0.0, 1e-9);
}
END_TEST

/* a 30 mm step up over 0.1 m at 3 m */
static double step(double s)
{
	return 0.02 + (s < 3.0 ? 0.0 : s > 3.1 ? 0.03 : 0.3 * (s - 3.0));
}

START_TEST(test_span)
{
	struct ctl_preview p;
	double s, rise = -1, drop = -1;

	setup_pv(&p, 0.0);
	/* front to 4.1 m: the rear at 2.9 m, the step 0.1 m ahead of it */
	ride(&p, 5.0, 0.0, 1000000, 411, step, &s);
	ck_assert(ctl_preview_span(&p, s, 5.0, 0.1, &rise, &drop));
	ck_assert_double_gt(rise, 0.028); /* the step, less what the mean took in 0.2 s */
	ck_assert_double_lt(rise, 0.0301);
	ck_assert_double_lt(drop, 0.002);
	/* 10 ms ahead only: the step is 20 ms away */
	ck_assert(ctl_preview_span(&p, s, 5.0, 0.01, &rise, &drop));
	ck_assert_double_lt(rise, 1e-6);
	/* a span past the front wheel ends at it */
	ck_assert(ctl_preview_span(&p, s, 5.0, 10.0, &rise, &drop));
	ck_assert_double_gt(rise, 0.028);
}
END_TEST

/* The tyre: a constant travel, the body still, a wheel force of k_wheel x: the road is the
 * travel plus the tyre's deflection (k_wheel x / k_tyre), no faster than that. */
static double hold(double s)
{
	(void)s;
	return 0.02;
}

START_TEST(test_tyre_and_lift)
{
	struct ctl_preview p;
	double s, rise, drop;

	/* a wheel rising 10 mm over 20 ms (0.5 m/s) then held: the tyre adds k_w / k_t of it */
	setup_pv(&p, 25e3);
	ride(&p, 5.0, 0.0, 1000000, 300, hold, &s);
	ck_assert(ctl_preview_span(&p, s, 5.0, 0.1, &rise, &drop));
	ck_assert_double_lt(rise + drop, 1e-9);
	for (int k = 0; k < 10; k++) {
		s += 0.01;
		ctl_preview_push(&p, 0.02 + 0.001 * (k + 1), 0.5, 0.0, 0.0, 0.0, s,
				 1600000 + (uint64_t)k * DT_US);
	}
	/* the front is 1.2 m on: the rear meets those 10 cm now */
	for (int k = 0; k < 110; k++) {
		s += 0.01;
		ctl_preview_push(&p, 0.03, 0.0, 0.0, 0.0, 0.0, s, 1620000 + (uint64_t)k * DT_US);
	}
	ck_assert(ctl_preview_span(&p, s - 0.1, 5.0, 0.05, &rise, &drop));
	/* 10 mm of travel and 50 N/mm x 10 mm / 25 N/mm = 20 mm of tyre, less the means' drift */
	ck_assert_double_gt(rise, 0.027);
	ck_assert_double_lt(rise, 0.0301);
	/* a wheel force pulling the tyre off the road by more than its load: floored at -400 N */
	setup_pv(&p, 25e3);
	ride(&p, 5.0, 0.0, 1000000, 300, hold, &s);
	for (int k = 0; k < 20; k++) {
		s += 0.01;
		/* rebounding hard: 5 m/s of travel velocity through 2000 N s/m is -10 kN */
		ctl_preview_push(&p, 0.02, -5.0, 0.0, 0.0, 2000.0, s,
				 1600000 + (uint64_t)k * DT_US);
	}
	for (int k = 0; k < 100; k++) {
		s += 0.01;
		ctl_preview_push(&p, 0.02, 0.0, 0.0, 0.0, 0.0, s, 1640000 + (uint64_t)k * DT_US);
	}
	ck_assert(ctl_preview_span(&p, s - 0.1, 5.0, 0.06, &rise, &drop));
	ck_assert_double_eq_tol(drop, 400.0 / 25e3, 1e-4);
}
END_TEST

START_TEST(test_gap_reversal_rebase)
{
	struct ctl_preview p;
	double s, v;

	setup_pv(&p, 0.0);
	uint64_t t = ride(&p, 5.0, 0.0, 1000000, 400, ramp, &s);

	ck_assert(ctl_preview_road_vel(&p, s, 5.0, 0.012, 0.010, &v));
	/* a 60 ms gap: the record starts again, and reaches the rear only a wheelbase later */
	ctl_preview_push(&p, ramp(s + 0.3), 0.05, 0.0, 0.0, 0.0, s + 0.3, t + 60000);
	ck_assert(!ctl_preview_road_vel(&p, s + 0.3, 5.0, 0.012, 0.010, &v));
	/* backwards: the same */
	setup_pv(&p, 0.0);
	t = ride(&p, 5.0, 0.0, 1000000, 400, ramp, &s);
	ctl_preview_push(&p, ramp(s), 0.0, 0.0, 0.0, 0.0, s - 0.05, t);
	ck_assert(!ctl_preview_road_vel(&p, s - 0.05, 5.0, 0.012, 0.010, &v));
	/* a rebase: distances from 0 again read the same record */
	setup_pv(&p, 0.0);
	ride(&p, 5.0, 0.0, 1000000, 400, ramp, &s);
	double v0, v1;

	ck_assert(ctl_preview_road_vel(&p, s, 5.0, 0.012, 0.010, &v0));
	ctl_preview_rebase(&p, s);
	ck_assert(ctl_preview_road_vel(&p, 0.0, 5.0, 0.012, 0.010, &v1));
	ck_assert_double_eq(v0, v1);
	ctl_preview_reset(&p);
	ck_assert(!ctl_preview_road_vel(&p, 0.0, 5.0, 0.012, 0.010, &v1));
}
END_TEST

static Suite *ctl_preview_suite(void)
{
	Suite *s = suite_create("ctl_preview");
	TCase *tc = tcase_create("record");

	tcase_add_test(tc, test_ramp_reaches_the_rear);
	tcase_add_test(tc, test_span);
	tcase_add_test(tc, test_tyre_and_lift);
	tcase_add_test(tc, test_gap_reversal_rebase);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(ctl_preview_suite)
