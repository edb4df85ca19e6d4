/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of adv/spring: the worked values of docs/physics.md, each spring kind's force
 * curve against hand-computed points, the regressive knee of the hydro-pneumatic spring,
 * leverage tables, the inverse, the adjuster and the validation messages.
 */
#include "adv/spring.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define N_PER_MM 1000.0
#define MM	 0.001

static struct spring_model coil_model(double rate_n_per_mm, double preload_mm, double lr,
				      double travel_mm)
{
	struct spring_model m = {
		.kind = SPRING_KIND_COIL,
		.coil = { .rate_n_per_m = rate_n_per_mm * N_PER_MM, .preload_m = preload_mm * MM },
		.lr = { .kind = SPRING_LR_CONST, .ratio = lr },
		.wheel_travel_m = travel_mm * MM,
	};
	return m;
}

START_TEST(test_energy_90j)
{
	struct spring_model m = coil_model(50, 0, 1, 80);

	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	ck_assert_double_eq_tol(spring_energy_j(&m, 60 * MM), 90.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 60 * MM), 3000.0, 1e-9);
	ck_assert_double_eq_tol(spring_energy_j(&m, -1 * MM), 0.0, 1e-12);
}
END_TEST

START_TEST(test_natural_freq)
{
	ck_assert_double_eq_tol(spring_natural_freq_hz(70 * N_PER_MM, 52), 5.84, 0.005);
	ck_assert_double_eq_tol(spring_natural_freq_hz(25 * N_PER_MM, 52), 3.49, 0.005);
	/* exact: sqrt(70000/52)/(2 pi) */
	ck_assert_double_eq_tol(spring_natural_freq_hz(70000, 52), 5.83936, 1e-4);
}
END_TEST

START_TEST(test_static_deflection)
{
	/* the worked values to their printed 0.1 mm */
	ck_assert_double_eq(round(spring_static_deflection_m(2.5) / MM * 10) / 10, 39.8);
	ck_assert_double_eq(round(spring_static_deflection_m(4.0) / MM * 10) / 10, 15.5);
	ck_assert_double_eq_tol(spring_static_deflection_m(2.5), 9.81 / pow(5 * M_PI, 2), 1e-12);
}
END_TEST

START_TEST(test_wheel_rate)
{
	struct spring_model m = coil_model(60, 0, 2.5, 120);

	ck_assert_double_eq_tol(spring_wheel_rate_n_per_m(60 * N_PER_MM, 2.5) / N_PER_MM, 9.6,
				1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 30 * MM) / N_PER_MM, 9.6, 1e-9);
	/* wheel travel 120 mm at LR 2.4 is 50 mm of stroke */
	m.lr.ratio = 2.4;
	ck_assert_double_eq_tol(spring_stroke_m(&m, 120 * MM) / MM, 50.0, 1e-9);
}
END_TEST

START_TEST(test_rate_combos)
{
	ck_assert_double_eq_tol(spring_series_rate_n_per_m(30, 60), 20.0, 1e-12);
	ck_assert_double_eq_tol(spring_parallel_rate_n_per_m(30, 60), 90.0, 1e-12);
	/* 2x wire: 16x rate; 3x coil diameter: 1/27 */
	double k = spring_coil_rate_n_per_m(79e9, 5 * MM, 40 * MM, 8);
	ck_assert_double_eq_tol(spring_coil_rate_n_per_m(79e9, 10 * MM, 40 * MM, 8) / k, 16.0,
				1e-9);
	ck_assert_double_eq_tol(spring_coil_rate_n_per_m(79e9, 5 * MM, 120 * MM, 8) / k, 1.0 / 27.0,
				1e-12);
	/* 79e9 * (5e-3)^4 / (8 * (40e-3)^3 * 8) = 12056 N/m */
	ck_assert_double_eq_tol(k, 79e9 * 625e-12 / (8 * 64e-6 * 8), 1e-6);
}
END_TEST

START_TEST(test_overshoot)
{
	ck_assert_double_eq_tol(spring_step_overshoot(0.3), 0.372, 0.001);
	ck_assert_double_eq_tol(spring_step_overshoot(1.2), 0.0, 1e-12);
	ck_assert_double_eq_tol(spring_damping_ratio(2 * sqrt(50000.0 * 50.0) * 0.3, 50000, 50),
				0.3, 1e-12);
}
END_TEST

START_TEST(test_coil_preload)
{
	/* 50 N/mm, 5 mm preload, LR 2: wheel force at 20 mm = 50*(5+10)/2 = 375 N */
	struct spring_model m = coil_model(50, 5, 2, 100);

	ck_assert_double_eq_tol(spring_force_n(&m, 0), 125.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 20 * MM), 375.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, -5 * MM), 125.0, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 20 * MM), 12500.0, 1e-9);
	/* energy = 50000*(0.005*0.01 + 0.01^2/2) = 5 J */
	ck_assert_double_eq_tol(spring_energy_j(&m, 20 * MM), 5.0, 1e-9);
	/* inverse */
	ck_assert_double_eq_tol(spring_travel_at_force_m(&m, 375.0) / MM, 20.0, 1e-3);
	ck_assert_double_eq_tol(spring_travel_at_force_m(&m, 50.0), 0.0, 1e-12);
	ck_assert_double_eq_tol(spring_travel_at_force_m(&m, 1e6), 0.1, 1e-12);
	ck_assert_int_eq(spring_adjuster_unit(&m), SPRING_ADJ_PRELOAD_M);
	spring_adjuster_set(&m, 7 * MM);
	ck_assert_double_eq_tol(spring_adjuster_get(&m), 7 * MM, 1e-15);
	ck_assert_double_eq_tol(spring_force_n(&m, 0), 175.0, 1e-9);
	ck_assert_int_eq(spring_rates_scale(&m, 2.0), 0);
	ck_assert_double_eq_tol(spring_nominal_rate_n_per_m(&m), 100000.0, 1e-9);
	ck_assert_int_eq(spring_rates_scale(&m, -1.0), -EINVAL);
}
END_TEST

START_TEST(test_dual_rate)
{
	/* 30 N/mm to 20 mm coil compression, 60 N/mm beyond; 5 mm preload, LR 1 */
	struct spring_model m = {
		.kind = SPRING_KIND_DUAL_RATE,
		.dual = { 30 * N_PER_MM, 60 * N_PER_MM, 20 * MM, 5 * MM },
		.lr = { .kind = SPRING_LR_CONST, .ratio = 1 },
		.wheel_travel_m = 60 * MM,
	};
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	ck_assert_double_eq_tol(spring_force_n(&m, 0), 150.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 10 * MM), 450.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 15 * MM), 600.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 25 * MM), 600.0 + 600.0, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 14 * MM), 30000.0, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 15 * MM), 60000.0, 1e-9);
	/* energy 0..25 mm: (150+600)/2*0.015 + (600+1200)/2*0.010 = 5.625 + 9 = 14.625 J */
	ck_assert_double_eq_tol(spring_energy_j(&m, 25 * MM), 14.625, 1e-9);
}
END_TEST

START_TEST(test_table)
{
	/* progressive: 0, 20 mm: 400 N, 40 mm: 1200 N, 50 mm: 2000 N; 10 mm preload */
	struct spring_model m = {
		.kind = SPRING_KIND_TABLE,
		.table = { .n = 4,
			   .defl_m = { 0, 20 * MM, 40 * MM, 50 * MM },
			   .force_n = { 0, 400, 1200, 2000 },
			   .preload_m = 10 * MM },
		.lr = { .kind = SPRING_LR_CONST, .ratio = 1 },
		.wheel_travel_m = 40 * MM,
	};
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	ck_assert_double_eq_tol(spring_force_n(&m, 0), 200.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 20 * MM), 800.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 35 * MM), 1600.0, 1e-9);
	/* extended beyond the table at 80 N/mm */
	ck_assert_double_eq_tol(spring_force_n(&m, 45 * MM), 2400.0, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 5 * MM), 20000.0, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 10 * MM), 40000.0, 1e-9);
	/* energy 0..30 mm: (200+400)/2*0.01 + (400+1200)/2*0.02 = 3 + 16 = 19 J */
	ck_assert_double_eq_tol(spring_energy_j(&m, 30 * MM), 19.0, 1e-9);
	ck_assert_double_eq_tol(spring_nominal_rate_n_per_m(&m), 20000.0, 1e-9);
}
END_TEST

START_TEST(test_air_boyle)
{
	/* 100 kPa gauge, 100 cm^3, 5 cm^2 piston; halve the volume at 100 mm of stroke */
	struct spring_model m = {
		.kind = SPRING_KIND_AIR,
		.air = { .pressure_pa = 100e3,
			 .volume_m3 = 100e-6,
			 .area_m2 = 5e-4,
			 .polytropic_n = 1.0,
			 .atmos_pa = 100e3 },
		.lr = { .kind = SPRING_LR_CONST, .ratio = 1 },
		.wheel_travel_m = 100 * MM,
	};
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	ck_assert_double_eq_tol(spring_force_n(&m, 0), 50.0, 1e-9);
	/* half volume: p_abs 400 kPa, gauge 300 kPa -> 150 N */
	ck_assert_double_eq_tol(spring_force_n(&m, 100 * MM), 150.0, 1e-9);
	/* rate = p_abs A^2 / V = 400e3 * 25e-8 / 50e-6 = 2000 N/m */
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 100 * MM), 2000.0, 1e-9);
	/* energy = p0 V0 ln 2 - p_atm A s = 200e3*100e-6*ln2 - 100e3*5e-4*0.1 */
	ck_assert_double_eq_tol(spring_energy_j(&m, 100 * MM), 20.0 * log(2.0) - 5.0, 1e-9);
	/* progressive: rate rises */
	ck_assert(spring_rate_n_per_m(&m, 80 * MM) > spring_rate_n_per_m(&m, 20 * MM));
	ck_assert_int_eq(spring_adjuster_unit(&m), SPRING_ADJ_PRESSURE_PA);
	ck_assert_int_eq(spring_rates_scale(&m, 2.0), -EINVAL);
	/* adiabatic: p_abs 200e3 * 2^1.4 */
	m.air.polytropic_n = 1.4;
	ck_assert_double_eq_tol(spring_force_n(&m, 100 * MM), (200e3 * pow(2, 1.4) - 100e3) * 5e-4,
				1e-9);
	/* energy numerically equals the integral of force */
	double e = 0, ds = 1e-5;
	for (double s = 0; s < 0.1 - ds / 2; s += ds)
		e += spring_force_n(&m, s + ds / 2) * ds;
	ck_assert_double_eq_tol(spring_energy_j(&m, 100 * MM), e, 1e-5);
	/* sweeping more than 95 % of the chamber is refused */
	m.wheel_travel_m = 195 * MM;
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), -EINVAL);
}
END_TEST

static struct spring_model hydro_model(void)
{
	/* paper-like: coil 80 N/mm, 2 mm coil preload (160 N), gas 40 N/mm, 3 kN hydraulic */
	struct spring_model m = {
		.kind = SPRING_KIND_HYDRO,
		.hydro = { .coil_rate_n_per_m = 80e3,
			   .coil_preload_m = 2 * MM,
			   .gas_rate_n_per_m = 40e3,
			   .hyd_preload_n = 3000 },
		.lr = { .kind = SPRING_LR_CONST, .ratio = 1 },
		.wheel_travel_m = 100 * MM,
	};
	return m;
}

START_TEST(test_hydro_knee)
{
	struct spring_model m = hydro_model();
	double knee_mm = (3000.0 - 160.0) / 80.0; /* 35.5 mm */
	double ks = 80e3 * 40e3 / 120e3;	  /* 26.67 N/mm */

	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	ck_assert_double_eq_tol(spring_force_n(&m, 0), 160.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, 20 * MM), 160.0 + 1600.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, knee_mm * MM), 3000.0, 1e-6);
	ck_assert_double_eq_tol(spring_force_n(&m, (knee_mm + 30) * MM), 3000.0 + ks * 0.03, 1e-6);
	/* stiff below the knee, softer above: regressive */
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, (knee_mm - 0.1) * MM), 80e3, 1e-9);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, (knee_mm + 0.1) * MM), ks, 1e-9);
	ck_assert(ks < 40e3 && ks < 80e3);
	/* energy: area under the two segments */
	double k = knee_mm * MM;
	double e = 0.5 * (160 + 3000) * k + 3000 * 0.03 + 0.5 * ks * 0.03 * 0.03;
	ck_assert_double_eq_tol(spring_energy_j(&m, k + 0.03), e, 1e-9);
	/* more hydraulic preload moves the knee up the coil line, rate unchanged */
	spring_adjuster_set(&m, 3500);
	ck_assert_double_eq_tol(spring_force_n(&m, 20 * MM), 1760.0, 1e-9);
	ck_assert_double_eq_tol(spring_force_n(&m, (3340.0 / 80.0) * MM), 3500.0, 1e-6);
	ck_assert_int_eq(spring_adjuster_unit(&m), SPRING_ADJ_HYD_PRELOAD_N);
	/* hydraulic preload below the coil preload force is refused */
	spring_adjuster_set(&m, 100);
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), -EINVAL);
}
END_TEST

START_TEST(test_lr_table)
{
	/* LR falls from 3 to 2 over 60 mm, flat beyond: rising rate */
	struct spring_model m = coil_model(60, 0, 1, 90);
	m.lr = (struct spring_leverage){
		.kind = SPRING_LR_TABLE, .n = 2, .travel_m = { 0, 60 * MM }, .ratio_tab = { 3, 2 }
	};
	ck_assert_int_eq(spring_model_check(&m, NULL, 0), 0);
	/* stroke = integral dw/(3 - w/60mm) = 60mm * ln(3/2) at 60 mm */
	ck_assert_double_eq_tol(spring_stroke_m(&m, 60 * MM), 0.06 * log(1.5), 1e-12);
	ck_assert_double_eq_tol(spring_stroke_m(&m, 90 * MM), 0.06 * log(1.5) + 0.015, 1e-12);
	ck_assert_double_eq_tol(spring_leverage_ratio(&m, 30 * MM), 2.5, 1e-12);
	double s = 0.06 * log(3.0 / 2.5);
	ck_assert_double_eq_tol(spring_force_n(&m, 30 * MM), 60e3 * s / 2.5, 1e-9);
	/* rate matches the numerical derivative of force */
	double h = 1e-6;
	double num = (spring_force_n(&m, 0.03 + h) - spring_force_n(&m, 0.03 - h)) / (2 * h);
	ck_assert_double_eq_tol(spring_rate_n_per_m(&m, 0.03), num, 1e-3);
	/* energy is the integral of wheel force */
	double e = 0, dw = 1e-5;
	for (double w = 0; w < 0.09 - dw / 2; w += dw)
		e += spring_force_n(&m, w + dw / 2) * dw;
	ck_assert_double_eq_tol(spring_energy_j(&m, 0.09), e, 1e-4);
}
END_TEST

struct bad_case {
	const char *field;
	void (*spoil)(struct spring_model *m);
};

static void spoil_rate(struct spring_model *m)
{
	m->coil.rate_n_per_m = -5;
}
static void spoil_preload(struct spring_model *m)
{
	m->coil.preload_m = NAN;
}
static void spoil_lr(struct spring_model *m)
{
	m->lr.ratio = 0;
}
static void spoil_travel(struct spring_model *m)
{
	m->wheel_travel_m = 0;
}
static void spoil_kind(struct spring_model *m)
{
	m->kind = (enum spring_kind)42;
}
static void spoil_lr_table(struct spring_model *m)
{
	m->lr = (struct spring_leverage){ .kind = SPRING_LR_TABLE,
					  .n = 3,
					  .travel_m = { 0, 0.05, 0.04 },
					  .ratio_tab = { 2, 2, 2 } };
}

static const struct bad_case bad_cases[] = {
	{ "coil.rate_n_per_m: -5 must be > 0", spoil_rate },
	{ "coil.preload_m: nan", spoil_preload },
	{ "lr.ratio: 0 must be >= 0.1", spoil_lr },
	{ "wheel_travel_m: 0 must be > 0", spoil_travel },
	{ "kind: 42", spoil_kind },
	{ "lr.travel_m[2]: 0.04 must be > 0.05", spoil_lr_table },
};

START_TEST(test_check_messages)
{
	struct spring_model m = coil_model(50, 0, 1, 80);
	char msg[128];

	bad_cases[_i].spoil(&m);
	ck_assert_int_eq(spring_model_check(&m, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strncmp(msg, bad_cases[_i].field, strlen(bad_cases[_i].field)) == 0,
		      "got '%s'", msg);
	/* a tiny buffer is still terminated */
	ck_assert_int_eq(spring_model_check(&m, msg, 4), -EINVAL);
	ck_assert_uint_eq(strlen(msg), 3);
}
END_TEST

static Suite *spring_suite(void)
{
	Suite *s = suite_create("spring");
	TCase *tc = tcase_create("physics");

	tcase_add_test(tc, test_energy_90j);
	tcase_add_test(tc, test_natural_freq);
	tcase_add_test(tc, test_static_deflection);
	tcase_add_test(tc, test_wheel_rate);
	tcase_add_test(tc, test_rate_combos);
	tcase_add_test(tc, test_overshoot);
	suite_add_tcase(s, tc);
	tc = tcase_create("models");
	tcase_add_test(tc, test_coil_preload);
	tcase_add_test(tc, test_dual_rate);
	tcase_add_test(tc, test_table);
	tcase_add_test(tc, test_air_boyle);
	tcase_add_test(tc, test_hydro_knee);
	tcase_add_test(tc, test_lr_table);
	suite_add_tcase(s, tc);
	tc = tcase_create("check");
	tcase_add_loop_test(tc, test_check_messages, 0,
			    (int)(sizeof(bad_cases) / sizeof(bad_cases[0])));
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(spring_suite)
