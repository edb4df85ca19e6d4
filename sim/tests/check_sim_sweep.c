/* SPDX-License-Identifier: MIT */
/*
 * sim_sweep: the grid of fixed settings, the best-setting choice (argmin of comfort and of
 * grip), the core run and the signed gains against the best fixed setting.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "sim/sim_offline.h"
#include "sim/sim_sweep.h"

static struct sim_sweep w;

START_TEST(test_gain)
{
	ck_assert_double_eq_tol(sim_sweep_gain(2.0, 1.5), 0.25, 1e-12);
	ck_assert_double_eq_tol(sim_sweep_gain(2.0, 2.5), -0.25, 1e-12);
	ck_assert_double_eq(sim_sweep_gain(0.0, 0.0), 0.0);
	ck_assert_double_eq(sim_sweep_gain(0.0, 0.1), -1.0);
}
END_TEST

START_TEST(test_sweep_cell)
{
	struct sim_vehicle_params vp;
	struct sim_scenario sc;
	struct ctl_params p;
	struct sim_err err = { 0 };
	struct sim_offline_opts o;
	struct sim_metrics m;

	ck_assert_int_eq(
		sim_scenario_parse("length_m = 25\nspeed 0 25\nroad iso D 0 25\n", NULL, &sc, &err),
		0);
	ck_assert_int_eq(sim_scenario_build(&sc), 0);
	sim_vehicle_params_escooter(&vp);
	ctl_params_default(&p);
	ck_assert_int_eq(sim_sweep_run(&sc, &vp, 1, &p, &w), -EINVAL);
	ck_assert_int_eq(sim_sweep_run(&sc, &vp, SIM_SWEEP_MAX + 1, &p, &w), -EINVAL);
	ck_assert_int_eq(sim_sweep_run(&sc, &vp, 5, &p, &w), 0);
	ck_assert_uint_eq(w.n, 5);
	ck_assert_double_eq(w.u[0], 0.0);
	ck_assert_double_eq(w.u[2], 0.5);
	ck_assert_double_eq(w.u[4], 1.0);
	for (size_t i = 0; i < w.n; i++) {
		ck_assert_double_ge(w.fixed[i].acc_rms_m_per_s2,
				    w.fixed[w.best_comfort].acc_rms_m_per_s2);
		ck_assert_double_ge(w.fixed[i].grip_low_any_frac,
				    w.fixed[w.best_grip].grip_low_any_frac);
	}
	/* On class D the softest end is far from best: too little damping, wheel hop. */
	ck_assert_uint_gt(w.best_comfort, 0);
	ck_assert_double_gt(w.fixed[0].grip_low_any_frac, w.fixed[w.best_grip].grip_low_any_frac);
	/* The stored runs are the runs. */
	sim_offline_opts_fixed(&o, 0.5);
	ck_assert_int_eq(sim_offline_run(&sc, &vp, &o, &m), 0);
	ck_assert_double_eq(m.acc_rms_m_per_s2, w.fixed[2].acc_rms_m_per_s2);
	ck_assert_double_gt(w.core.duration_s, 3.0);
	ck_assert_double_eq_tol(
		w.comfort_gain,
		sim_sweep_gain(w.fixed[w.best_comfort].acc_rms_m_per_s2, w.core.acc_rms_m_per_s2),
		1e-12);
	ck_assert_double_eq_tol(
		w.grip_gain,
		sim_sweep_gain(w.fixed[w.best_grip].grip_low_any_frac, w.core.grip_low_any_frac),
		1e-12);
	ck_assert_int_eq(sim_sweep_run(&sc, &vp, 2, NULL, &w), 0);
	ck_assert_double_eq(w.core.duration_s, 0.0);
	ck_assert_double_eq(w.comfort_gain, 0.0);
	sim_scenario_free(&sc);
}
END_TEST

static Suite *sim_sweep_suite(void)
{
	Suite *s = suite_create("sim_sweep");
	TCase *tc = tcase_create("sweep");

	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_gain);
	tcase_add_test(tc, test_sweep_cell);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_sweep_suite)
