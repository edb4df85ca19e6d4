/* SPDX-License-Identifier: MIT */
/*
 * sim_road: ISO 8608 class levels and bounds; the PSD and variance of a synthesised profile,
 * sampled the way the vehicle sees it (interpolated, over a window that is not the synthesis
 * period), against the class value; reproducibility from the seed; the 5th-degree bump and
 * pothole shapes; the curb drop; segment composition and validation.
 */
#include "tests/unit/check_main.h"
#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "sim/sim_road.h"
#include "sim/sim_validate.h"

START_TEST(test_class_levels)
{
	static const double want_e6[] = { 16, 64, 256, 1024, 4096, 16384, 65536, 262144 };

	for (int c = 0; c < SIM_ROAD_CLASSES; c++) {
		double g = sim_road_class_gd0_m3(c);

		ck_assert_double_eq_tol(g, want_e6[c] * 1e-6, 1e-12 * want_e6[c]);
		ck_assert_int_eq(sim_road_class_of_gd0(g), c);
		/* Bounds at the geometric midpoints: x2 either side. */
		ck_assert_int_eq(sim_road_class_of_gd0(g * 1.99), c);
		ck_assert_int_eq(sim_road_class_of_gd0(g / 1.99), c);
		if (c < SIM_ROAD_CLASSES - 1)
			ck_assert_int_eq(sim_road_class_of_gd0(g * 2.01), c + 1);
		if (c > 0)
			ck_assert_int_eq(sim_road_class_of_gd0(g / 2.01), c - 1);
	}
	ck_assert_int_eq(sim_road_class_of_gd0(0.0), 0);
	ck_assert_int_eq(sim_road_class_of_gd0(1.0), 7);
	ck_assert_int_eq(sim_road_class_letter(2), 'C');
	ck_assert_int_eq(sim_road_class_letter(8), '-');
	ck_assert_int_eq(sim_road_class_parse('e'), 4);
	ck_assert_int_eq(sim_road_class_parse('I'), -1);
	ck_assert_double_eq_tol(sim_road_psd_m3(256e-6, 1.0), 256e-6 / 100.0, 1e-15);
}
END_TEST

START_TEST(test_profile_psd_matches_class)
{
	/* Vector table: class, seed. */
	static const int cases[][2] = { { 1, 3 }, { 2, 11 }, { 4, 12345 } };
	for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
		struct sim_road_profile p;
		double g0 = sim_road_class_gd0_m3(cases[c][0]), var = 0.0, ratio;
		double want_var = g0 * SIM_ROAD_N0 * SIM_ROAD_N0 *
				  (1.0 / SIM_ROAD_N_MIN - 1.0 / SIM_ROAD_N_MAX);

		ck_assert_int_eq(sim_road_profile_make(&p, g0, 300.0, SIM_ROAD_DX_M, SIM_ROAD_N_MIN,
						       SIM_ROAD_N_MAX, (uint64_t)cases[c][1]),
				 0);
		/* Over the whole synthesis period, the variance is the PSD's integral. */
		for (size_t j = 0; j < p.n; j++)
			var += p.z_m[j] * p.z_m[j];
		var /= (double)p.n;
		ck_assert_double_eq_tol(var, want_var, 0.03 * want_var);
		/* Sampled off-grid from 37.3 m over 160 m: interpolation, a window not the period. */
		ck_assert_int_eq(sim_validate_psd_ratio(&p, 37.3, 160.0, 0.02, 0.05, 5.0, &ratio),
				 0);
		ck_assert_msg(fabs(ratio - 1.0) < 0.15, "class %c: PSD ratio %g",
			      sim_road_class_letter(cases[c][0]), ratio);
		ck_assert_int_eq(sim_road_class_of_gd0(ratio * g0), cases[c][0]);
		/* Each octave with 32 or more lines follows the -2 slope too. */
		for (double lo = 0.32; lo < 4.0; lo *= 2.0) {
			ck_assert_int_eq(
				sim_validate_psd_ratio(&p, 37.3, 160.0, 0.02, lo, 2.0 * lo, &ratio),
				0);
			ck_assert_msg(fabs(ratio - 1.0) < 0.35, "octave %g: ratio %g", lo, ratio);
		}
		sim_road_profile_free(&p);
	}
}
END_TEST

START_TEST(test_profile_reproducible)
{
	struct sim_road_profile a, b, c;
	double diff = 0.0;
	size_t same = 0;

	ck_assert_int_eq(sim_road_profile_make(&a, 256e-6, 50.0, 0.01, 0.01, 10.0, 9), 0);
	ck_assert_int_eq(sim_road_profile_make(&b, 256e-6, 50.0, 0.01, 0.01, 10.0, 9), 0);
	ck_assert_int_eq(sim_road_profile_make(&c, 256e-6, 50.0, 0.01, 0.01, 10.0, 10), 0);
	ck_assert_uint_eq(a.n, b.n);
	for (size_t i = 0; i < a.n; i++) {
		same += a.z_m[i] == b.z_m[i];
		diff += fabs(a.z_m[i] - c.z_m[i]);
	}
	ck_assert_uint_eq(same, a.n);
	ck_assert_double_gt(diff / (double)a.n, 1e-3);
	/* The interpolated slope is the derivative of the interpolated height. */
	for (double x = 1.0; x < 2.0; x += 0.0137) {
		double s, h = 1e-6;
		double d = (sim_road_profile_height_m(&a, x + h, NULL) -
			    sim_road_profile_height_m(&a, x - h, NULL)) /
			   (2.0 * h);

		sim_road_profile_height_m(&a, x, &s);
		ck_assert_double_eq_tol(s, d, 1e-4 + 1e-3 * fabs(d));
	}
	sim_road_profile_free(&a);
	sim_road_profile_free(&b);
	sim_road_profile_free(&c);
	/* 10 cycles/m is above the Nyquist frequency of a 0.05 m grid. */
	ck_assert_int_eq(sim_road_profile_make(&c, 256e-6, 50.0, 0.05, 0.01, 10.0, 1), -EINVAL);
	ck_assert_ptr_null(c.z_m);
}
END_TEST

START_TEST(test_bump_shape)
{
	double d, area = 0.0;

	ck_assert_double_eq(sim_road_bump_shape(0.0, &d), 0.0);
	ck_assert_double_eq(d, 0.0);
	ck_assert_double_eq(sim_road_bump_shape(1.0, &d), 0.0);
	ck_assert_double_eq_tol(sim_road_bump_shape(0.5, &d), 1.0, 1e-15);
	ck_assert_double_eq_tol(d, 0.0, 1e-12);
	ck_assert_double_eq_tol(sim_road_bump_shape(0.25, NULL), 0.5, 1e-15);
	for (double u = 0.001; u < 0.5; u += 0.01) {
		ck_assert_double_eq_tol(sim_road_bump_shape(u, NULL),
					sim_road_bump_shape(1.0 - u, NULL), 1e-12);
		sim_road_bump_shape(u, &d);
		ck_assert_double_ge(d, 0.0);
	}
	/* Slope vanishes at the ends (tangent continuity with the road). */
	sim_road_bump_shape(1e-4, &d);
	ck_assert_double_lt(d, 1e-5);
	for (int i = 0; i < 10000; i++)
		area += sim_road_bump_shape((i + 0.5) / 10000.0, NULL) / 10000.0;
	ck_assert_double_eq_tol(area, 0.5, 1e-6);
}
END_TEST

START_TEST(test_segments)
{
	struct sim_road r;
	struct sim_road_seg bump = {
		.kind = SIM_ROAD_BUMP, .start_m = 10, .length_m = 0.6, .height_m = 0.08
	};
	struct sim_road_seg hole = {
		.kind = SIM_ROAD_POTHOLE, .start_m = 20, .length_m = 0.6, .height_m = 0.05
	};
	struct sim_road_seg curb = { .kind = SIM_ROAD_CURB_DROP, .start_m = 30, .height_m = 0.1 };
	struct sim_road_seg iso = {
		.kind = SIM_ROAD_ISO, .start_m = 40, .length_m = 20, .cls = 3, .seed = 5
	};
	double s;

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &bump), 0);
	ck_assert_int_eq(sim_road_add(&r, &hole), 0);
	ck_assert_int_eq(sim_road_add(&r, &curb), 0);
	ck_assert_int_eq(sim_road_add(&r, &iso), 0);
	ck_assert_int_eq(sim_road_build(&r), 0);
	ck_assert_double_eq(sim_road_height_m(&r, 5.0, &s), 0.0);
	ck_assert_double_eq_tol(sim_road_height_m(&r, 10.3, &s), 0.08, 1e-12);
	ck_assert_double_eq_tol(s, 0.0, 1e-9);
	sim_road_height_m(&r, 10.15, &s);
	ck_assert_double_gt(s, 0.1);
	ck_assert_double_eq_tol(sim_road_height_m(&r, 20.3, NULL), -0.05, 1e-12);
	ck_assert_double_eq(sim_road_height_m(&r, 29.999, NULL), 0.0);
	ck_assert_double_eq_tol(sim_road_height_m(&r, 30.0, NULL), -0.1, 1e-12);
	ck_assert_double_eq_tol(sim_road_height_m(&r, 35.0, NULL), -0.1, 1e-12);
	/* The random segment fades in from the level before it and out at its end. */
	ck_assert_double_eq_tol(sim_road_height_m(&r, 40.0001, NULL), -0.1, 1e-6);
	ck_assert_double_eq_tol(sim_road_height_m(&r, 59.9999, NULL), -0.1, 1e-6);
	ck_assert_double_gt(fabs(sim_road_height_m(&r, 50.0, NULL) + 0.1), 1e-5);
	ck_assert_int_eq(sim_road_class_at(&r, 50.0), 3);
	ck_assert_int_eq(sim_road_class_at(&r, 35.0), -1);
	sim_road_free(&r);
}
END_TEST

START_TEST(test_segment_validation)
{
	struct sim_road r;
	struct sim_road_seg s = {
		.kind = SIM_ROAD_BUMP, .start_m = 1, .length_m = 0.6, .height_m = 0.6
	};

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &s), -EINVAL);
	s.height_m = 0.05;
	s.start_m = -1.0;
	ck_assert_int_eq(sim_road_add(&r, &s), -EINVAL);
	s.start_m = 1.0;
	s.length_m = 0.0;
	ck_assert_int_eq(sim_road_add(&r, &s), -EINVAL);
	s = (struct sim_road_seg){ .kind = SIM_ROAD_ISO, .length_m = 10, .cls = 8 };
	ck_assert_int_eq(sim_road_add(&r, &s), -EINVAL);
	s.cls = 0;
	for (int i = 0; i < SIM_ROAD_SEG_MAX; i++)
		ck_assert_int_eq(sim_road_add(&r, &s), 0);
	ck_assert_int_eq(sim_road_add(&r, &s), -ENOSPC);
}
END_TEST

static Suite *sim_road_suite(void)
{
	Suite *s = suite_create("sim_road");
	TCase *tc = tcase_create("iso8608");

	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_class_levels);
	tcase_add_test(tc, test_profile_psd_matches_class);
	tcase_add_test(tc, test_profile_reproducible);
	suite_add_tcase(s, tc);
	tc = tcase_create("features");
	tcase_add_test(tc, test_bump_shape);
	tcase_add_test(tc, test_segments);
	tcase_add_test(tc, test_segment_validation);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_road_suite)
