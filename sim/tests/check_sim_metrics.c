/* SPDX-License-Identifier: MIT */
/*
 * sim_metrics: RMS, normalised velocity RMS and kurtosis of known signals, the Wk-weighted RMS
 * of a sinusoid, grip and lift-off fractions of known tyre-force waves, bottom-out counting
 * with hysteresis and their depth, travel used, true sag, road class and mode switches per km.
 */
#include "tests/unit/check_main.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_metrics.h"
#include "sim/sim_wk.h"

#define FS 2000.0

static void fake_vehicle(struct sim_vehicle *v)
{
	memset(v, 0, sizeof(*v));
	for (int i = 0; i < SIM_AXLES; i++) {
		v->static_tyre_n[i] = 500.0;
		v->static_travel_m[i] = 0.020;
		v->p.axle[i].spring.wheel_travel_m = 0.070;
		v->obs.travel_m[i] = 0.020;
	}
}

/* Fresh accumulator for the fake vehicle on an empty road. */
static void start(struct sim_metrics_acc *a, struct sim_vehicle *v, struct sim_road *r)
{
	sim_road_init(r);
	fake_vehicle(v);
	ck_assert_int_eq(sim_metrics_init(a, v, FS), 0);
}

START_TEST(test_comfort_of_sine)
{
	const double f = 4.0, w = 2.0 * M_PI * f, av = 0.1, road = 0.4, T = 30.0;
	struct sim_metrics_acc a;
	struct sim_vehicle v;
	struct sim_road r;
	struct sim_metrics m;

	start(&a, &v, &r);
	for (int i = 0; i < (int)(T * FS); i++) {
		double t = i / FS;

		v.obs.rider_vel_m_per_s = av * sin(w * t);
		v.obs.rider_acc_m_per_s2 = av * w * cos(w * t);
		v.obs.road_vel_m_per_s[SIM_FRONT] = road * sin(w * t + 1.0);
		for (int k = 0; k < SIM_AXLES; k++)
			v.obs.tyre_force_n[k] = 500.0;
		sim_metrics_add(&a, &v, &r, 1.0 / FS, 0.01, 0);
	}
	sim_metrics_finish(&a, &m);
	ck_assert_double_eq_tol(m.duration_s, T, 1e-6);
	ck_assert_double_eq_tol(m.distance_m, T * FS * 0.01, 1e-6);
	ck_assert_double_eq_tol(m.vel_rms_m_per_s, av / sqrt(2.0), 1e-6);
	ck_assert_double_eq_tol(m.acc_rms_m_per_s2, av * w / sqrt(2.0), 1e-5);
	ck_assert_double_eq_tol(m.vel_rms_norm, av / road, 1e-5);
	/* A sine's kurtosis is 1.5. */
	ck_assert_double_eq_tol(m.vel_kurtosis, 1.5, 1e-3);
	/* The weighted RMS is the Wk gain times the RMS (the start-up transient is small). */
	ck_assert_double_eq_tol(m.acc_wk_rms_m_per_s2 / m.acc_rms_m_per_s2, sim_wk_gain(f), 0.01);
	ck_assert_double_eq(m.grip_low_any_frac, 0.0);
	ck_assert_uint_eq(m.mode_switches, 0);
	ck_assert_int_eq(m.road_class, -1);
}
END_TEST

START_TEST(test_kurtosis_of_spikes)
{
	struct sim_metrics_acc a;
	struct sim_vehicle v;
	struct sim_road r;
	struct sim_metrics m;

	start(&a, &v, &r);
	/* A spike every 100 samples: kurtosis about 100 - 3 + 1/100 ~ 97. */
	for (int i = 0; i < 100000; i++) {
		v.obs.rider_vel_m_per_s = i % 100 == 0 ? 1.0 : 0.0;
		sim_metrics_add(&a, &v, &r, 1.0 / FS, 0.0, 0);
	}
	sim_metrics_finish(&a, &m);
	ck_assert_double_eq_tol(m.vel_kurtosis, (1.0 - 3 * 0.01 + 3 * 1e-4) / (0.99 * 0.01), 0.01);
}
END_TEST

START_TEST(test_grip_and_liftoff)
{
	const double w = 2.0 * M_PI * 2.0;
	struct sim_metrics_acc a;
	struct sim_vehicle v;
	struct sim_road r;
	struct sim_metrics m;

	start(&a, &v, &r);
	for (int i = 0; i < (int)(50.0 * FS); i++) {
		double s = sin(w * (i + 0.5) / FS);

		v.obs.tyre_force_n[SIM_FRONT] = 500.0 * (1.0 + 0.8 * s);
		v.obs.tyre_force_n[SIM_REAR] = fmax(0.0, 500.0 * (1.0 + 2.0 * s));
		sim_metrics_add(&a, &v, &r, 1.0 / FS, 0.0, 0);
	}
	sim_metrics_finish(&a, &m);
	/* Fraction of a period with sin < -c is acos(c) / pi. */
	ck_assert_double_eq_tol(m.grip_low_frac[SIM_FRONT], acos(0.67 / 0.8) / M_PI, 1e-3);
	ck_assert_double_eq(m.liftoff_frac[SIM_FRONT], 0.0);
	ck_assert_double_eq_tol(m.grip_low_frac[SIM_REAR], acos(0.67 / 2.0) / M_PI, 1e-3);
	ck_assert_double_eq_tol(m.liftoff_frac[SIM_REAR], acos(0.5) / M_PI, 1e-3);
	/* The front's low-grip time lies inside the rear's: 'any' is the rear's. */
	ck_assert_double_eq_tol(m.grip_low_any_frac, m.grip_low_frac[SIM_REAR], 1e-3);
}
END_TEST

START_TEST(test_bottom_outs_travel_sag)
{
	/* Travel pattern (mm): dips below the hysteresis only between the 2nd and 3rd touch. */
	static const double travel_mm[] = { 20, 69, 70, 71, 69, 68.5, 70.5, 60, 30, 72.5, 40 };
	struct sim_metrics_acc a;
	struct sim_vehicle v;
	struct sim_road r;
	struct sim_metrics m;

	start(&a, &v, &r);
	for (size_t i = 0; i < sizeof(travel_mm) / sizeof(travel_mm[0]); i++) {
		v.obs.travel_m[SIM_FRONT] = travel_mm[i] * 1e-3;
		/* the rear bottoms out at the last sample: a bottom-out still going on counts */
		if (i + 1 == sizeof(travel_mm) / sizeof(travel_mm[0]))
			v.obs.travel_m[SIM_REAR] = 0.0712;
		sim_metrics_add(&a, &v, &r, 1.0 / FS, 0.0, 0);
	}
	sim_metrics_finish(&a, &m);
	ck_assert_uint_eq(m.bottom_outs[SIM_FRONT], 2);
	ck_assert_uint_eq(m.bottom_outs[SIM_REAR], 1);
	/* depth: the first bottom-out's deepest is 71 (1 mm in), the second's 72.5 (2.5 mm) */
	ck_assert_double_eq_tol(m.bo_depth_mm[SIM_FRONT], 3.5, 1e-9);
	ck_assert_double_eq_tol(m.bo_depth_mm[SIM_REAR], 1.2, 1e-9);
	ck_assert_double_eq_tol(m.max_travel_mm[SIM_FRONT], 72.5, 1e-9);
	ck_assert_double_eq_tol(m.max_travel_pct[SIM_FRONT], 100.0 * 72.5 / 70.0, 1e-9);
	ck_assert_double_eq_tol(m.sag_mm[SIM_REAR], 20.0, 1e-9); /* the static travel */
	ck_assert_double_eq_tol(m.sag_pct[SIM_REAR], 100.0 * 20.0 / 70.0, 1e-9);
}
END_TEST

START_TEST(test_class_and_modes)
{
	struct sim_road_seg c = { .kind = SIM_ROAD_ISO, .start_m = 0, .length_m = 300, .cls = 2 };
	struct sim_road_seg d = { .kind = SIM_ROAD_ISO, .start_m = 300, .length_m = 200, .cls = 3 };
	struct sim_metrics_acc a;
	struct sim_vehicle v;
	struct sim_road r;
	struct sim_metrics m;

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &c), 0);
	ck_assert_int_eq(sim_road_add(&r, &d), 0);
	fake_vehicle(&v);
	ck_assert_int_eq(sim_metrics_init(&a, &v, FS), 0);
	/* 500 m in 1 m steps; the mode goes 1 -> 2 -> 1 -> 3: three switches. */
	for (int i = 0; i < 500; i++) {
		int mode = i < 100 ? 1 : i < 200 ? 2 : i < 400 ? 1 : 3;

		v.x_m = i + 0.5;
		sim_metrics_add(&a, &v, &r, 0.1, 1.0, mode);
	}
	sim_metrics_finish(&a, &m);
	ck_assert_int_eq(m.road_class, 2);
	ck_assert_uint_eq(m.mode_switches, 3);
	ck_assert_double_eq_tol(m.mode_switches_per_km, 6.0, 1e-9);
}
END_TEST

static Suite *sim_metrics_suite(void)
{
	Suite *s = suite_create("sim_metrics");
	TCase *tc = tcase_create("metrics");

	tcase_add_test(tc, test_comfort_of_sine);
	tcase_add_test(tc, test_kurtosis_of_spikes);
	tcase_add_test(tc, test_grip_and_liftoff);
	tcase_add_test(tc, test_bottom_outs_travel_sag);
	tcase_add_test(tc, test_class_and_modes);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_metrics_suite)
