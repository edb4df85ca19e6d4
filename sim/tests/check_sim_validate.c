/* SPDX-License-Identifier: MIT */
/*
 * sim_validate: the decay estimator recovers the damped frequency and damping ratio of an
 * analytic damped cosine, refuses signals that do not oscillate, and the full validation
 * report passes every check.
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

START_TEST(test_report_passes)
{
	FILE *f = tmpfile();
	char line[256];
	int fails = 0, oks = 0;

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(sim_validate_print(f), 0);
	rewind(f);
	while (fgets(line, sizeof(line), f)) {
		oks += line[2] == 'o';
		fails += line[2] == 'F';
	}
	fclose(f);
	ck_assert_int_eq(fails, 0);
	ck_assert_int_eq(oks, 3 + 1 + 5 + 1);
}
END_TEST

static Suite *sim_validate_suite(void)
{
	Suite *s = suite_create("sim_validate");
	TCase *tc = tcase_create("validate");

	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_decay_analytic);
	tcase_add_test(tc, test_report_passes);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_validate_suite)
