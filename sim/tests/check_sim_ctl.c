/* SPDX-License-Identifier: MIT */
/*
 * sim_ctl: actuator-unit mapping (with inversion), the sample schedule at each role's cycle
 * time with simulated receive times, noise and quantisation, and a closed-loop run of the
 * real control core: it stays out of fail-safe on a sound ride, its commands reach the
 * dampers, and the anti-dive overlay shows up in a braking event.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_ctl.h"

static struct sim_ctl ctl;

START_TEST(test_units)
{
	struct ctl_damper_params d = { .act_min = 0.0, .act_max = 20.0 };

	ck_assert_double_eq(sim_ctl_fraction(&d, 5.0), 0.25);
	ck_assert_double_eq(sim_ctl_units(&d, 0.25), 5.0);
	d.act_min = 4.0;
	ck_assert_double_eq(sim_ctl_fraction(&d, 4.0), 0.0);
	ck_assert_double_eq(sim_ctl_fraction(&d, 20.0), 1.0);
	ck_assert_double_eq_tol(sim_ctl_units(&d, sim_ctl_fraction(&d, 13.3)), 13.3, 1e-12);
}
END_TEST

static void sensors_at(struct sim_sensors *s, uint64_t now_us)
{
	memset(s, 0, sizeof(*s));
	s->now_us = now_us;
	s->stroke_mm[0] = 10.0;
	s->travel_mm[0] = 10.0;
	s->stroke_mm[1] = 9.5;
	s->travel_mm[1] = 19.0;
	s->speed_kph = 20.0;
	s->temp_c[0] = s->temp_c[1] = 30.4;
}

START_TEST(test_schedule)
{
	struct ctl_params p;
	struct sim_sensors s;
	struct sim_damper_setting set[SIM_AXLES];
	int mode, n_stroke0 = 0, n_speed = 0, n_temp = 0, n_damper = 0;

	ctl_params_default(&p);
	ck_assert_int_eq(sim_ctl_init(&ctl, &p, 3), 0);
	/* Starts at the safe setting. */
	ck_assert_double_eq_tol(ctl.cmd[0].comp_low,
				sim_ctl_fraction(&p.axle[0].damper, p.axle[0].safe.comp_ls), 1e-12);
	for (uint64_t t = 0; t < 1000000; t += SIM_CTL_PERIOD_US) {
		sensors_at(&s, t);
		ck_assert_int_eq(sim_ctl_callback(&ctl, &s, set, &mode), 0);
		n_stroke0 += ctl.in.n_sample[CTL_SIG_STROKE0];
		n_speed += ctl.in.n_sample[CTL_SIG_SPEED];
		n_temp += ctl.in.n_sample[CTL_SIG_TEMP0];
		n_damper += ctl.in.n_sample[CTL_SIG_DAMPER1];
		if (ctl.in.n_sample[CTL_SIG_STROKE0]) {
			const struct ctl_sample *x = &ctl.in.sample[CTL_SIG_STROKE0][0];

			ck_assert_uint_eq(x->rx_us, SIM_CTL_T0_US + t);
			/* Front is wheel travel, noise 0.05 mm, quantised to 0.01 mm. */
			ck_assert_double_eq_tol(x->value, 10.0, 0.3);
			ck_assert_double_eq_tol(x->value * 100.0, round(x->value * 100.0), 1e-6);
		}
		if (ctl.in.n_sample[CTL_SIG_STROKE1])
			ck_assert_double_eq_tol(ctl.in.sample[CTL_SIG_STROKE1][0].value, 9.5, 0.3);
		if (ctl.in.n_sample[CTL_SIG_TEMP0])
			ck_assert_double_eq(ctl.in.sample[CTL_SIG_TEMP0][0].value, 30.0);
	}
	ck_assert_int_eq(n_stroke0, (int)(1000000 / p.sig[CTL_SIG_STROKE0].cycle_us));
	ck_assert_int_eq(n_speed, (int)(1000000 / p.sig[CTL_SIG_SPEED].cycle_us));
	ck_assert_int_eq(n_temp, (int)(1000000 / p.sig[CTL_SIG_TEMP0].cycle_us));
	ck_assert_int_eq(n_damper, (int)(1000000 / p.sig[CTL_SIG_DAMPER1].cycle_us));
	ck_assert_uint_eq(ctl.stats.steps, 500);
	ck_assert_int_eq(ctl.out.fs_state, CTL_FS_OK);
}
END_TEST

/* Ride text with the core, its commands delay_us late, through fn (NULL: the core's own). */
static void run_with(const char *text, uint64_t delay_us, sim_offline_ctl_fn fn,
		     struct sim_metrics *m)
{
	struct sim_vehicle_params vp;
	struct sim_offline_opts o;
	struct ctl_params p;
	struct sim_scenario sc;
	struct sim_err err = { 0 };

	ck_assert_msg(sim_scenario_parse(text, NULL, &sc, &err) == 0, "%d: %s", err.line, err.msg);
	ck_assert_int_eq(sim_scenario_build(&sc), 0);
	sim_vehicle_params_escooter(&vp);
	ctl_params_default(&p);
	ck_assert_int_eq(sim_ctl_init(&ctl, &p, 1), 0);
	ck_assert_int_eq(sim_ctl_set_cmd_delay(&ctl, delay_us), 0);
	sim_ctl_opts(&ctl, &o);
	if (fn)
		o.ctl = fn;
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, m), 0);
	sim_scenario_free(&sc);
}

static void run(const char *text, struct sim_metrics *m)
{
	run_with(text, 0, NULL, m);
}

/* What the core commanded and what the dampers got, step by step (test_cmd_delay). */
#define DELAY_STEPS 5
static struct sim_damper_setting sent[8000], got[8000];
static int n_steps;

static int record(void *ctx, const struct sim_sensors *s, struct sim_damper_setting ret[SIM_AXLES],
		  int *ret_mode)
{
	int rc = sim_ctl_callback(ctx, s, ret, ret_mode);

	if (n_steps < 8000) {
		sent[n_steps] = ctl.cmd[0];
		got[n_steps] = ret[0];
		n_steps++;
	}
	return rc;
}

/* --cmd-delay: the dampers get each step's setting delay_us later, the first until then. */
START_TEST(test_cmd_delay)
{
	struct ctl_params p;
	struct sim_metrics m;
	int changes = 0;

	ctl_params_default(&p);
	ck_assert_int_eq(sim_ctl_init(&ctl, &p, 1), 0);
	ck_assert_int_eq(sim_ctl_set_cmd_delay(&ctl, 5002000), -EINVAL);
	n_steps = 0;
	run_with("length_m = 40\nspeed 0 20\nroad iso C 0 40\n", DELAY_STEPS * SIM_CTL_PERIOD_US,
		 record, &m);
	ck_assert_int_gt(n_steps, 3000);
	for (int k = 0; k < n_steps; k++) {
		const struct sim_damper_setting *want =
			&sent[k >= DELAY_STEPS ? k - DELAY_STEPS : 0];

		ck_assert_double_eq(got[k].comp_low, want->comp_low);
		ck_assert_double_eq(got[k].rebound, want->rebound);
		changes += k && sent[k].rebound != sent[k - 1].rebound;
	}
	/* the law moved the setting, so the delay was seen */
	ck_assert_int_gt(changes, 10);
}
END_TEST

START_TEST(test_closed_loop)
{
	struct sim_metrics m;
	uint64_t total = 0;

	run("length_m = 60\nspeed 0 20\nroad iso C 0 60\nroad bump 30 0.06\n", &m);
	for (int i = 0; i < 5; i++)
		total += ctl.stats.fs_us[i];
	/* 60 m at 20 km/h = 10.8 s, all of it in OK, a command every 10 ms. */
	ck_assert_double_eq_tol((double)total / 1e6, 10.8, 0.01);
	ck_assert_uint_eq(ctl.stats.fs_us[CTL_FS_OK], total);
	ck_assert_uint_eq(ctl.stats.fault_union, 0);
	ck_assert_uint_ge(ctl.stats.cmds, 1070);
	/* The core's command is what the dampers were told: the last step's when it was due (the
	 * semi-active law moves the setting between commands), else a whole click. */
	for (int i = 0; i < SIM_AXLES; i++) {
		double clicks = ctl.cmd[i].rebound * 20.0;

		if (ctl.out.cmd_due)
			ck_assert_double_eq_tol(ctl.cmd[i].rebound,
						sim_ctl_fraction(&ctl.p.axle[i].damper,
								 ctl.out.axle[i].cmd.rebound),
						1e-12);
		else
			ck_assert_double_eq_tol(clicks, nearbyint(clicks), 1e-9);
	}
	ck_assert_uint_eq(m.mode_switches, ctl.out.mode_switches);
	/* Road-class bookkeeping: only time on the random road with an estimate counts. */
	ck_assert_uint_gt(ctl.stats.class_us, 0);
	ck_assert_uint_lt(ctl.stats.class_us, total);
	ck_assert_uint_le(ctl.stats.class_exact_us, ctl.stats.class_near_us);
	ck_assert_uint_le(ctl.stats.class_near_us, ctl.stats.class_us);
}
END_TEST

START_TEST(test_stroke_dropout_fails_safe)
{
	struct sim_metrics m;

	/* 10 m without the front stroke at 20 km/h: 1.8 s, far beyond the timeout. */
	run("length_m = 60\nspeed 0 20\nroad iso B 0 60\ndropout stroke_front 20 10\n", &m);
	ck_assert_uint_gt(ctl.stats.fs_us[CTL_FS_SAFE], 1000000);
	ck_assert_uint_lt(ctl.stats.fs_us[CTL_FS_SAFE], 1900000);
	ck_assert(ctl.stats.fault_union & CTL_FAULT_STROKE0);
	/* And it comes back: the ride ends in OK. */
	ck_assert_int_eq(ctl.out.fs_state, CTL_FS_OK);
}
END_TEST

START_TEST(test_anti_dive_seen)
{
	struct sim_metrics m;

	run("length_m = 60\nspeed 0 25\nbrake 20 4.9 5\nroad iso A 0 60\n", &m);
	ck_assert_uint_gt(ctl.stats.reason_us[2], 200000); /* CTL_REASON_ANTI_DIVE */
	ck_assert_uint_eq(ctl.stats.fs_us[CTL_FS_SAFE], 0);
}
END_TEST

static Suite *sim_ctl_suite(void)
{
	Suite *s = suite_create("sim_ctl");
	TCase *tc = tcase_create("ctl");

	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_units);
	tcase_add_test(tc, test_schedule);
	tcase_add_test(tc, test_cmd_delay);
	tcase_add_test(tc, test_closed_loop);
	tcase_add_test(tc, test_anti_dive_seen);
	tcase_add_test(tc, test_stroke_dropout_fails_safe);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_ctl_suite)
