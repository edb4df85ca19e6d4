/* SPDX-License-Identifier: MIT */
/*
 * sim_validate: the decay estimator recovers the damped frequency and damping ratio of an
 * analytic damped cosine and refuses signals that do not oscillate; the validation results (the
 * free response's natural frequency and damping ratio, the energy balance, the road PSD by class,
 * the Wk gains) are each within their tolerance of the closed-form or standard value; and each
 * verdict fails on a figure outside it.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sim/sim_validate.h"

START_TEST(test_decay_analytic)
{
	/* Vector table: natural frequency (Hz), damping ratio. */
	static const double cases[][2] = { { 2.5, 0.1 }, { 5.0, 0.3 }, { 1.2, 0.05 } };
	const double dt = 1e-4;
	size_t n = 40000;
	double *x = malloc(n * sizeof(*x));

	ck_assert_ptr_nonnull(x);
	for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
		double wn = 2.0 * M_PI * cases[c][0], z = cases[c][1], wd = wn * sqrt(1.0 - z * z);
		double fd, zeta;

		/* Released from rest at 1: x = e^(-z wn t) (cos wd t + z wn / wd sin wd t). */
		for (size_t i = 0; i < n; i++) {
			double t = (double)i * dt;

			x[i] = exp(-z * wn * t) * (cos(wd * t) + z * wn / wd * sin(wd * t));
		}
		ck_assert_int_eq(sim_validate_decay(x, n, dt, &fd, &zeta), 0);
		ck_assert_double_eq_tol(fd, wd / (2.0 * M_PI), 1e-4 * fd);
		ck_assert_double_eq_tol(zeta, z, 1e-4);
	}
	for (size_t i = 0; i < n; i++)
		x[i] = exp(-(double)i * dt);
	ck_assert_int_eq(sim_validate_decay(x, n, dt, &(double){ 0 }, &(double){ 0 }), -EINVAL);
	free(x);
}
END_TEST

/* The simulated free response matches the closed-form 1-DOF figures of the same k, c and m. */
START_TEST(test_results_free_response)
{
	struct sim_validate_results res;

	ck_assert_int_eq(sim_validate_run(&res), 0);
	for (size_t i = 0; i < SIM_VALIDATE_FREE_CASES; i++) {
		const struct sim_validate_free_case *c = &res.free[i];
		double m = c->r.mass_kg, k = c->k_n_per_m;
		double fn = sqrt(k / m) / (2.0 * M_PI), zeta = c->c_ns_per_m / (2.0 * sqrt(k * m));

		ck_assert_double_eq_tol(m, res.free[0].r.mass_kg, 1e-12);
		ck_assert(m > 0.0);
		ck_assert_double_eq_tol(c->r.fn_formula_hz, fn, 1e-9 * fn);
		ck_assert_double_eq_tol(c->r.zeta_formula, zeta, 1e-9 * zeta);
		ck_assert_double_eq_tol(c->r.fn_meas_hz, fn, SIM_VALIDATE_FREE_TOL * fn);
		ck_assert_double_eq_tol(c->r.zeta_meas, zeta, SIM_VALIDATE_FREE_TOL * zeta);
		ck_assert(sim_validate_free_ok(&c->r));
	}
	/* Three distinct springs and dampers, so three distinct natural frequencies. */
	ck_assert(res.free[0].r.fn_formula_hz != res.free[1].r.fn_formula_hz);
	ck_assert(res.free[0].r.zeta_formula != res.free[2].r.zeta_formula);
}
END_TEST

/* Energy balance, road PSD by class and the Wk gains, each within its tolerance. */
START_TEST(test_results_energy_psd_wk)
{
	struct sim_validate_results res;
	bool band = false;

	ck_assert_int_eq(sim_validate_run(&res), 0);
	ck_assert(res.energy_work_j > 10.0); /* lifting the scooter over a 0.1 m bump: tens of J */
	ck_assert(res.energy_rel >= 0.0);
	ck_assert(res.energy_rel < SIM_VALIDATE_ENERGY_TOL);
	for (int i = 0; i < SIM_VALIDATE_PSD_CASES; i++) {
		const struct sim_validate_psd_case *c = &res.psd[i];

		ck_assert_int_eq(c->cls, SIM_VALIDATE_PSD_FIRST + i);
		ck_assert_double_eq_tol(c->ratio, 1.0, SIM_VALIDATE_PSD_TOL);
		ck_assert_int_eq(c->est_cls, c->cls);
	}
	ck_assert_double_eq_tol(res.wk_worst_rel, 0.0, SIM_VALIDATE_WK_TOL);
	for (int i = 0; i < SIM_VALIDATE_WK_POINTS; i++)
		band |= sim_validate_wk_table[i][0] == res.wk_worst_hz;
	ck_assert(band);
	ck_assert_int_eq(sim_validate_failures(&res), 0);
}
END_TEST

/* Each verdict fails on a figure outside its tolerance, and the report returns the count. */
START_TEST(test_results_verdicts)
{
	struct sim_validate_results res;
	FILE *f = tmpfile();

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(sim_validate_print(f), 0);
	fclose(f);
	ck_assert_int_eq(sim_validate_run(&res), 0);
	res.free[1].r.zeta_meas = res.free[1].r.zeta_formula * (1.0 + 2.0 * SIM_VALIDATE_FREE_TOL);
	ck_assert(!sim_validate_free_ok(&res.free[1].r));
	ck_assert_int_eq(sim_validate_failures(&res), 1);
	res.energy_rel = 2.0 * SIM_VALIDATE_ENERGY_TOL;
	ck_assert(!sim_validate_energy_ok(&res));
	ck_assert_int_eq(sim_validate_failures(&res), 2);
	res.psd[3].ratio = 1.0 - 2.0 * SIM_VALIDATE_PSD_TOL;
	ck_assert(!sim_validate_psd_ok(&res.psd[3]));
	ck_assert_int_eq(sim_validate_failures(&res), 3);
	res.wk_worst_rel = -2.0 * SIM_VALIDATE_WK_TOL;
	ck_assert(!sim_validate_wk_ok(&res));
	ck_assert_int_eq(sim_validate_failures(&res), 4);
}
END_TEST

static Suite *sim_validate_suite(void)
{
	Suite *s = suite_create("sim_validate");
	TCase *tc = tcase_create("validate");

	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_decay_analytic);
	tcase_add_test(tc, test_results_free_response);
	tcase_add_test(tc, test_results_energy_psd_wk);
	tcase_add_test(tc, test_results_verdicts);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_validate_suite)
