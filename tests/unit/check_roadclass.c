/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/roadclass: the ISO 8608 class table, the estimator's noise bandwidth and
 * its estimate on a synthetic road velocity (white, as the PSD formula gives), plus the
 * fail-safe combination of core/failsafe.
 */
#include "core/roadclass.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "core/ctl.h"
#include "core/failsafe.h"

START_TEST(test_class_table)
{
	static const double mean[8] = { 16e-6,	 64e-6,	   256e-6,   1024e-6,
					4096e-6, 16384e-6, 65536e-6, 262144e-6 };

	for (uint8_t c = 0; c < 8; c++) {
		ck_assert_uint_eq(roadclass_of(mean[c]), c);
		if (c) {
			ck_assert_double_eq_tol(roadclass_lower_m3(c), mean[c] / 2.0, 1e-12);
			ck_assert_uint_eq(roadclass_of(mean[c] / 2.0 * 1.0001), c);
			ck_assert_uint_eq(roadclass_of(mean[c] / 2.0 * 0.9999), c - 1);
		}
		if (c < 7)
			ck_assert_double_eq_tol(roadclass_upper_m3(c), mean[c] * 2.0, 1e-12);
	}
	ck_assert_double_eq(roadclass_lower_m3(0), 0.0);
	ck_assert(isinf(roadclass_upper_m3(7)));
	ck_assert_uint_eq(roadclass_of(0.0), 0);
	ck_assert_uint_eq(roadclass_of(1.0), 7);
}
END_TEST

/*
 * The analog band the discrete filters approximate: the derivative's 2nd-order Butterworth at
 * fd_hz, two 1st-order high-pass sections at hp_hz, a 2nd-order Butterworth at lp_hz (0: none),
 * by the trapezoidal rule on a grid of its own, up to fs/2.
 */
static double analog_band_hz(double fd_hz, double hp_hz, double lp_hz, double fs)
{
	double b = 0.0, df = 0.01;

	for (double f = df; f < fs / 2.0; f += df) {
		double h = (f / hp_hz) * (f / hp_hz);
		double g = h / (1.0 + h) / sqrt(1.0 + pow(f / fd_hz, 4.0));

		if (lp_hz > 0.0)
			g /= sqrt(1.0 + pow(f / lp_hz, 4.0));
		b += g * g * df;
	}
	return b;
}

START_TEST(test_band)
{
	static const struct {
		double hp_hz, lp_hz;
	} band[] = { { 3.0, 0.0 }, { 7.0, 14.0 }, { 6.0, 12.0 }, { 3.0, 10.0 } };
	struct cond_deriv d;
	struct roadclass rc;

	cond_deriv_init(&d, 50.0, 500.0, 0);
	for (size_t k = 0; k < sizeof(band) / sizeof(band[0]); k++) {
		double a = analog_band_hz(50.0, band[k].hp_hz, band[k].lp_hz, 500.0);

		roadclass_init(&rc, &d, 500.0, band[k].hp_hz, band[k].lp_hz, 2.0, 8.0, 6000);
		/* the bilinear filters fall faster towards fs/2 than the analog: 7-13 % less */
		ck_assert_msg(rc.band_hz < a && rc.band_hz > 0.85 * a, "%g..%g Hz: B %g, analog %g",
			      band[k].hp_hz, band[k].lp_hz, rc.band_hz, a);
		ck_assert_uint_eq(rc.cls, ROADCLASS_UNKNOWN);
		for (int i = 0; i < ROADCLASS_N_DAMP; i++)
			ck_assert_double_eq(rc.gain[i], 1.0);
	}
}
END_TEST

/* Feed band-limited white road velocity of the PSD 4 pi^2 n0^2 G0 v through the filters. */
START_TEST(test_estimate_white_velocity)
{
	static const double g0[] = { 64e-6, 1024e-6, 16384e-6 };
	struct cond_deriv d;
	struct roadclass rc;
	double v = 10.0, fs = 500.0, z = 0.0;
	uint32_t seed = 7;
	uint64_t t = 1000000;

	cond_deriv_init(&d, 50.0, fs, 0);
	roadclass_init(&rc, &d, fs, 3.0, 10.0, 2.0, 8.0, 6000);
	/* white velocity with one-sided PSD S over 0..fs/2 has variance S fs / 2 */
	double s = 4.0 * M_PI * M_PI * 0.01 * g0[_i] * v;
	double sigma = sqrt(s * fs / 2.0);

	for (int k = 0; k < 500 * 20; k++, t += 2000) {
		seed = seed * 1664525u + 1013904223u;
		double u = (seed / 4294967296.0 - 0.5) * sqrt(12.0);

		z += sigma * u / fs * 1000.0; /* travel in mm */
		roadclass_push(&rc, cond_deriv_push(&d, z, t), v * 3.6, t);
	}
	ck_assert_uint_eq(rc.cls, roadclass_of(g0[_i]));
	ck_assert_double_eq_tol(rc.gd_m3, g0[_i], g0[_i] * 0.15);
	/* below the minimum speed nothing changes */
	double q = rc.q;
	roadclass_push(&rc, 1000.0, 5.0, t);
	ck_assert_double_eq(rc.q, q);
}
END_TEST

START_TEST(test_failsafe_paths)
{
	struct failsafe fs;
	uint8_t st[2] = { CTL_SIG_WAITING, CTL_SIG_WAITING };
	uint64_t hold = 1000;

	failsafe_init(&fs, 0);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 1), CTL_FS_INIT);
	st[0] = CTL_SIG_OK;
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 2), CTL_FS_INIT);
	st[1] = CTL_SIG_PENDING;
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 3), CTL_FS_OK);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, true, hold, 4), CTL_FS_DEGRADED);
	ck_assert(!failsafe_is_safe(CTL_FS_DEGRADED));
	st[1] = CTL_SIG_FAULT;
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, true, hold, 5), CTL_FS_SAFE);
	ck_assert_uint_eq(fs.n_safe, 1);
	st[1] = CTL_SIG_RECOVERING;
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 6),
			  CTL_FS_RECOVERING);
	ck_assert(failsafe_is_safe(CTL_FS_RECOVERING));
	st[1] = CTL_SIG_OK;
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 7), CTL_FS_OK);
	/* bus off: safe at once; up again: recovering for the hold */
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OFF, false, hold, 10), CTL_FS_SAFE);
	ck_assert_uint_eq(failsafe_deadline(&fs, hold), UINT64_MAX);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 20),
			  CTL_FS_RECOVERING);
	ck_assert_uint_eq(failsafe_deadline(&fs, hold), 1020);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 1019),
			  CTL_FS_RECOVERING);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_OK, false, hold, 1020), CTL_FS_OK);
	/* bus down, and an unknown bus level, are as bad as bus off */
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_DOWN, false, hold, 2000),
			  CTL_FS_SAFE);
	ck_assert_uint_eq(fs.n_safe, 3);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, 9, false, hold, 3000), CTL_FS_SAFE);
	/* error passive alone is not a fail-safe reason */
	failsafe_init(&fs, 0);
	ck_assert_uint_eq(failsafe_update(&fs, st, 2, CTL_BUS_ERROR_PASSIVE, false, hold, 1),
			  CTL_FS_OK);
}
END_TEST

static Suite *roadclass_suite(void)
{
	Suite *s = suite_create("roadclass");
	TCase *tc = tcase_create("estimate");

	tcase_add_test(tc, test_class_table);
	tcase_add_test(tc, test_band);
	tcase_add_loop_test(tc, test_estimate_white_velocity, 0, 3);
	suite_add_tcase(s, tc);
	tc = tcase_create("failsafe");
	tcase_add_test(tc, test_failsafe_paths);
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	SRunner *sr = srunner_create(roadclass_suite());
	int failed;

	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
