/* SPDX-License-Identifier: MIT */
/*
 * sim_offline: a controller callback that returns the passive setting reproduces the passive
 * run exactly; it is called at its period; firmer fixed damping uses less travel over a bump;
 * mode changes are counted; errors abort the run; a
 * braking event to a stop ends the run; lift-off happens over the curb drop and never on a
 * smooth flat road.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_offline.h"

static struct sim_scenario sc;
static struct sim_vehicle_params vp;

static void load(const char *text)
{
	struct sim_err err = { 0 };

	ck_assert_msg(sim_scenario_parse(text, NULL, &sc, &err) == 0, "%d: %s", err.line, err.msg);
	ck_assert_int_eq(sim_scenario_build(&sc), 0);
	sim_vehicle_params_escooter(&vp);
}

static void teardown(void)
{
	sim_scenario_free(&sc);
}

struct ctl_probe {
	int calls;
	double u;
	uint64_t last_us;
	int mode_every;
	int fail_at;
	int class_seen; /* bit c + 1 for every true class seen (bit 0: none) */
};

static int probe(void *ctx, const struct sim_sensors *s, struct sim_damper_setting ret[SIM_AXLES],
		 int *ret_mode)
{
	struct ctl_probe *p = ctx;

	if (p->calls > 0)
		ck_assert_uint_eq(s->now_us - p->last_us, 10000);
	p->last_us = s->now_us;
	p->calls++;
	p->class_seen |= 1 << (s->true_class + 1);
	if (p->fail_at && p->calls == p->fail_at)
		return -EIO;
	for (int i = 0; i < SIM_AXLES; i++)
		ret[i] = (struct sim_damper_setting){ p->u, p->u, p->u };
	if (p->mode_every)
		*ret_mode = (p->calls / p->mode_every) % 2;
	return 0;
}

START_TEST(test_callback_equals_passive)
{
	struct sim_offline_opts o;
	struct sim_metrics a, b;
	struct ctl_probe pr = { .u = 0.3 };

	load("length_m = 30\nspeed 0 20\nroad iso C 0 30\nroad bump 15 0.06\n");
	sim_offline_opts_fixed(&o, 0.3);
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &a), 0);
	o.ctl = probe;
	o.ctl_ctx = &pr;
	o.ctl_period_us = 10000;
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &b), 0);
	ck_assert_double_eq(a.acc_rms_m_per_s2, b.acc_rms_m_per_s2);
	ck_assert_double_eq(a.grip_low_any_frac, b.grip_low_any_frac);
	ck_assert_double_eq(a.max_travel_mm[SIM_FRONT], b.max_travel_mm[SIM_FRONT]);
	/* 30 m at 20 km/h = 5.4 s: one call per 10 ms (and maybe one on the last step). */
	ck_assert_int_ge(pr.calls, 540);
	ck_assert_int_le(pr.calls, 541);
	ck_assert_int_eq(b.road_class, 2);
	/* The sensors carry the true class of the road under the front wheel: C all along. */
	ck_assert_int_eq(pr.class_seen, 1 << 3);
	ck_assert_double_eq_tol(b.distance_m, 30.0, 0.01);
}
END_TEST

START_TEST(test_firmer_uses_less_travel)
{
	struct sim_offline_opts o;
	struct sim_metrics soft, firm;

	load("length_m = 30\nspeed 0 20\nroad bump 10 0.08\n");
	sim_offline_opts_fixed(&o, 0.0);
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &soft), 0);
	sim_offline_opts_fixed(&o, 1.0);
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &firm), 0);
	ck_assert_double_lt(firm.max_travel_mm[SIM_FRONT], soft.max_travel_mm[SIM_FRONT]);
	ck_assert_double_lt(firm.max_travel_mm[SIM_REAR], soft.max_travel_mm[SIM_REAR]);
	ck_assert_double_gt(soft.sag_mm[SIM_REAR], 1.0);
	ck_assert_double_eq(soft.sag_mm[SIM_REAR], firm.sag_mm[SIM_REAR]);
}
END_TEST

START_TEST(test_modes_and_errors)
{
	struct sim_offline_opts o;
	struct sim_metrics m;
	struct ctl_probe pr = { .u = 0.5, .mode_every = 100 };

	load("length_m = 50\nspeed 0 18\n");
	sim_offline_opts_fixed(&o, 0.5);
	o.ctl = probe;
	o.ctl_ctx = &pr;
	o.ctl_period_us = 10000;
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &m), 0);
	/* 10 s, a mode change every second: 10 switches in 50 m = 200 per km. */
	ck_assert_uint_eq(m.mode_switches, 10);
	ck_assert_double_eq_tol(m.mode_switches_per_km, 200.0, 1e-6);
	pr = (struct ctl_probe){ .u = 0.5, .fail_at = 7 };
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &m), -EIO);
	o.dt_s = 0.01;
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &m), -EINVAL);
}
END_TEST

START_TEST(test_brake_to_stop_ends)
{
	struct sim_offline_opts o;
	struct sim_metrics m;

	load("length_m = 100\nspeed 0 18\nbrake 10 4 0\n");
	sim_offline_opts_fixed(&o, 0.5);
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &m), 0);
	/* 10 m at 5 m/s, then 25/8 = 3.1 m in 1.25 s. */
	ck_assert_double_lt(m.distance_m, 13.2);
	ck_assert_double_gt(m.distance_m, 13.0);
	ck_assert_double_lt(m.duration_s, 2.0 + 1.3);
}
END_TEST

START_TEST(test_liftoff_only_when_due)
{
	struct sim_offline_opts o;
	struct sim_metrics flat, curb;

	sim_offline_opts_fixed(&o, 0.5);
	load("length_m = 40\nspeed 0 30\n");
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &flat), 0);
	sim_scenario_free(&sc);
	load("length_m = 40\nspeed 0 25\nroad curb_drop 20 0.1\n");
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &curb), 0);
	for (int i = 0; i < SIM_AXLES; i++) {
		ck_assert_double_eq(flat.liftoff_frac[i], 0.0);
		ck_assert_double_eq(flat.grip_low_frac[i], 0.0);
		ck_assert_double_gt(curb.liftoff_frac[i], 0.0);
	}
	ck_assert_double_eq_tol(flat.acc_rms_m_per_s2, 0.0, 1e-9);
}
END_TEST

static Suite *sim_offline_suite(void)
{
	Suite *s = suite_create("sim_offline");
	TCase *tc = tcase_create("offline");

	tcase_add_checked_fixture(tc, NULL, teardown);
	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_callback_equals_passive);
	tcase_add_test(tc, test_firmer_uses_less_travel);
	tcase_add_test(tc, test_modes_and_errors);
	tcase_add_test(tc, test_brake_to_stop_ends);
	tcase_add_test(tc, test_liftoff_only_when_due);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_offline_suite)
