/* SPDX-License-Identifier: MIT */
/*
 * sim_damper: the force law (low/high speed with a knee, rebound ratio), linear adjuster
 * interpolation, the compounded viscosity loss (physics.md: 25 -> 65 deg C leaves 0.985^40 =
 * 55 %), the first-order actuator lag and clamping.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "sim/sim_damper.h"

static const struct sim_damper_params P = {
	.comp_low_min_ns_per_m = 200.0,
	.comp_low_max_ns_per_m = 2200.0,
	.comp_high_min_ns_per_m = 100.0,
	.comp_high_max_ns_per_m = 1100.0,
	.reb_min_ns_per_m = 300.0,
	.reb_max_ns_per_m = 3300.0,
	.reb_high_ratio = 0.5,
	.knee_m_per_s = 0.2,
	.tau_s = 0.010,
	.temp_ref_c = 25.0,
	.visc_per_c = 0.015,
};

START_TEST(test_force_law)
{
	/* Vector table: setting (all three), velocity, expected force. */
	static const double cases[][3] = {
		{ 0.0, 0.1, 200.0 * 0.1 },
		{ 1.0, 0.1, 2200.0 * 0.1 },
		{ 0.5, 0.1, 1200.0 * 0.1 },
		{ 0.5, 0.2, 1200.0 * 0.2 },
		{ 0.5, 0.5, 1200.0 * 0.2 + 600.0 * 0.3 },
		{ 0.0, -0.1, -300.0 * 0.1 },
		{ 1.0, -0.5, -(3300.0 * 0.2 + 1650.0 * 0.3) },
		{ 0.5, 0.0, 0.0 },
	};
	struct sim_damper d;

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct sim_damper_setting s = { cases[i][0], cases[i][0], cases[i][0] };

		sim_damper_init(&d, &P, &s, 25.0);
		ck_assert_double_eq_tol(sim_damper_force_n(&d, cases[i][1]), cases[i][2], 1e-9);
	}
}
END_TEST

START_TEST(test_independent_adjusters)
{
	struct sim_damper_setting s = { 1.0, 0.0, 0.0 };
	struct sim_damper d;

	sim_damper_init(&d, &P, &s, 25.0);
	ck_assert_double_eq_tol(sim_damper_force_n(&d, 0.6), 2200.0 * 0.2 + 100.0 * 0.4, 1e-9);
	ck_assert_double_eq_tol(sim_damper_force_n(&d, -0.1), -30.0, 1e-9);
}
END_TEST

START_TEST(test_viscosity)
{
	struct sim_damper_setting s = { 0.5, 0.5, 0.5 };
	struct sim_damper d;
	double f25;

	ck_assert_double_eq_tol(sim_damper_visc_factor(&P, 65.0), pow(0.985, 40.0), 1e-12);
	ck_assert_double_eq_tol(sim_damper_visc_factor(&P, 65.0), 0.5463, 1e-4);
	ck_assert_double_eq_tol(sim_damper_visc_factor(&P, 24.0), 1.0 / 0.985, 1e-12);
	sim_damper_init(&d, &P, &s, 25.0);
	f25 = sim_damper_force_n(&d, 0.3);
	sim_damper_set_temp(&d, 65.0);
	ck_assert_double_eq_tol(sim_damper_force_n(&d, 0.3) / f25, pow(0.985, 40.0), 1e-12);
}
END_TEST

START_TEST(test_actuator_lag)
{
	struct sim_damper_setting s0 = { 0, 0, 0 }, s1 = { 1, 1, 1 };
	struct sim_damper d, e;
	struct sim_damper_params instant = P;

	sim_damper_init(&d, &P, &s0, 25.0);
	sim_damper_init(&e, &P, &s0, 25.0);
	sim_damper_command(&d, &s1);
	sim_damper_command(&e, &s1);
	ck_assert_double_eq(d.act.comp_low, 0.0);
	for (int i = 0; i < 100; i++)
		sim_damper_advance(&d, 1e-4);
	sim_damper_advance(&e, 0.010);
	/* One time constant: 1 - 1/e, the same in one step or a hundred. */
	ck_assert_double_eq_tol(d.act.comp_low, 1.0 - exp(-1.0), 1e-12);
	ck_assert_double_eq_tol(e.act.rebound, d.act.rebound, 1e-12);
	for (int i = 0; i < 400; i++)
		sim_damper_advance(&d, 1e-4);
	ck_assert_double_gt(d.act.comp_high, 0.99);

	instant.tau_s = 0.0;
	sim_damper_init(&d, &instant, &s0, 25.0);
	sim_damper_command(&d, &s1);
	sim_damper_advance(&d, 1e-4);
	ck_assert_double_eq(d.act.comp_low, 1.0);
}
END_TEST

START_TEST(test_clamp_and_check)
{
	struct sim_damper_setting s = { 1.5, -1.0, NAN };
	struct sim_damper_params bad = P;
	struct sim_damper d;

	sim_damper_init(&d, &P, &s, 25.0);
	ck_assert_double_eq(d.cmd.comp_low, 1.0);
	ck_assert_double_eq(d.cmd.comp_high, 0.0);
	ck_assert_double_eq(d.cmd.rebound, 0.0);
	ck_assert_int_eq(sim_damper_params_check(&P), 0);
	bad.comp_low_min_ns_per_m = 3000.0;
	ck_assert_int_eq(sim_damper_params_check(&bad), -EINVAL);
	bad = P;
	bad.knee_m_per_s = 0.0;
	ck_assert_int_eq(sim_damper_params_check(&bad), -EINVAL);
	bad = P;
	bad.visc_per_c = 0.2;
	ck_assert_int_eq(sim_damper_params_check(&bad), -EINVAL);
}
END_TEST

static Suite *sim_damper_suite(void)
{
	Suite *s = suite_create("sim_damper");
	TCase *tc = tcase_create("damper");

	tcase_add_test(tc, test_force_law);
	tcase_add_test(tc, test_independent_adjusters);
	tcase_add_test(tc, test_viscosity);
	tcase_add_test(tc, test_actuator_lag);
	tcase_add_test(tc, test_clamp_and_check);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_damper_suite)
