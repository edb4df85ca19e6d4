/* SPDX-License-Identifier: MIT */
/*
 * sim_wk: the Wk weighting's gain against the values tabulated in ISO 2631-1 (Table 3, the
 * realised weighting including band limits) and the discrete filter's steady-state gain on
 * sinusoids against the exact gain.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "sim/sim_wk.h"

/* ISO 2631-1 Table 3, Wk x 1000, at one-third-octave centre frequencies. */
static const double iso_table[][2] = {
	{ 0.5, 418 },  { 0.63, 459 }, { 0.8, 477 },  { 1.0, 482 },  { 1.25, 484 }, { 1.6, 494 },
	{ 2.0, 531 },  { 2.5, 631 },  { 3.15, 804 }, { 4.0, 967 },  { 5.0, 1039 }, { 6.3, 1054 },
	{ 8.0, 1036 }, { 10.0, 988 }, { 12.5, 902 }, { 16.0, 768 }, { 20.0, 636 }, { 25.0, 513 },
	{ 31.5, 405 }, { 40.0, 314 }, { 50.0, 246 }, { 63.0, 186 }, { 80.0, 132 },
};

START_TEST(test_gain_table)
{
	for (size_t i = 0; i < sizeof(iso_table) / sizeof(iso_table[0]); i++) {
		double want = iso_table[i][1] / 1000.0;

		ck_assert_msg(fabs(sim_wk_gain(iso_table[i][0]) / want - 1.0) < 0.01,
			      "Wk(%g Hz) = %g, table %g", iso_table[i][0],
			      sim_wk_gain(iso_table[i][0]), want);
	}
	/* Band limits: strong attenuation far outside 0.4-100 Hz. */
	ck_assert_double_lt(sim_wk_gain(0.05), 0.02);
	ck_assert_double_lt(sim_wk_gain(400.0), 0.02);
}
END_TEST

static double steady_gain(double f_hz, double fs_hz)
{
	struct sim_wk w;
	double peak = 0.0;
	int n = (int)(fs_hz * (20.0 + 10.0 / f_hz));

	ck_assert_int_eq(sim_wk_init(&w, fs_hz), 0);
	for (int i = 0; i < n; i++) {
		double t = i / fs_hz, y = sim_wk_filter(&w, sin(2.0 * M_PI * f_hz * t));

		/* Skip the start-up transient (the 0.4 Hz high-pass settles slowly). */
		if (t > 15.0)
			peak = fmax(peak, fabs(y));
	}
	return peak;
}

START_TEST(test_discrete_gain)
{
	static const double freqs[] = { 1.0, 4.0, 8.0, 16.0, 50.0 };

	for (size_t i = 0; i < sizeof(freqs) / sizeof(freqs[0]); i++) {
		double g = steady_gain(freqs[i], 10000.0), want = sim_wk_gain(freqs[i]);

		ck_assert_msg(fabs(g / want - 1.0) < 0.01, "%g Hz: %g vs %g", freqs[i], g, want);
	}
	/* At 1 kHz the pre-warped sections still hold within 2 %. */
	ck_assert_double_eq_tol(steady_gain(8.0, 1000.0), sim_wk_gain(8.0), 0.02);
}
END_TEST

START_TEST(test_bad_rate)
{
	struct sim_wk w;

	ck_assert_int_eq(sim_wk_init(&w, 150.0), -EINVAL);
	ck_assert_int_eq(sim_wk_init(&w, NAN), -EINVAL);
}
END_TEST

static Suite *sim_wk_suite(void)
{
	Suite *s = suite_create("sim_wk");
	TCase *tc = tcase_create("wk");

	tcase_add_test(tc, test_gain_table);
	tcase_add_test(tc, test_discrete_gain);
	tcase_add_test(tc, test_bad_rate);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_wk_suite)
