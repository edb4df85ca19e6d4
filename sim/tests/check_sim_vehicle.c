/* SPDX-License-Identifier: MIT */
/*
 * Physics checks of the simulated vehicle (sim_vehicle): the linear 1-DOF free response
 * against f_n and zeta from the formulas, static equilibrium, braking load transfer, energy
 * balance with and without damping and with a moving road, and tyre lift-off exactly where the
 * linear frequency response says the dynamic tyre force exceeds the static one.
 */
#include "tests/unit/check_main.h"
#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_road.h"
#include "sim/sim_validate.h"
#include "sim/sim_vehicle.h"

static const struct sim_damper_setting mid[SIM_AXLES] = { { 0.5, 0.5, 0.5 }, { 0.5, 0.5, 0.5 } };

/* A damper that is linear with coefficient c in both directions at any setting, no lag. */
static void linear_damper(struct sim_damper_params *d, double c)
{
	sim_damper_params_linear(d, c);
	d->temp_ref_c = 20.0;
}

/* Decoupled axles (I = m a b), coil springs k, travel 150 mm, linear dampers c. */
static void linear_vehicle(struct sim_vehicle_params *p, double k, double c, bool rigid)
{
	sim_vehicle_params_escooter(p);
	p->pitch_inertia_kgm2 = 0.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		struct sim_axle_params *a = &p->axle[i];

		a->spring.coil.rate_n_per_m = k;
		a->spring.coil.preload_m = 0.0;
		a->spring.lr.ratio = 1.0;
		a->spring.wheel_travel_m = 0.150;
		a->tyre_contact_m = 0.0; /* point contact: the closed forms assume it */
		if (rigid)
			a->unsprung_mass_kg = 0.0;
		linear_damper(&a->damper, c);
	}
}

static struct sim_road flat;

static void setup(void)
{
	sim_road_init(&flat);
}

START_TEST(test_free_response_fn_zeta)
{
	/* Vector table: spring rate, damping coefficient. */
	static const double cases[][2] = {
		{ 20e3, 200.0 }, { 50e3, 300.0 }, { 25e3, 500.0 }, { 25e3, 1500.0 }
	};

	for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
		struct sim_validate_free r;

		ck_assert_int_eq(sim_validate_free_response(cases[c][0], cases[c][1], &r), 0);
		/* The front's sprung share of the escooter: 92 kg x 0.45 m / 1 m. */
		ck_assert_double_eq_tol(r.mass_kg, 92.0 * 0.45, 0.05);
		ck_assert_double_eq_tol(r.fn_formula_hz, sqrt(cases[c][0] / r.mass_kg) / (2 * M_PI),
					1e-12);
		ck_assert_double_eq_tol(r.fn_meas_hz, r.fn_formula_hz, 0.01 * r.fn_formula_hz);
		ck_assert_double_eq_tol(r.zeta_meas, r.zeta_formula, 0.01 * r.zeta_formula);
	}
}
END_TEST

START_TEST(test_static_equilibrium)
{
	struct sim_vehicle_params p;
	struct sim_vehicle v;
	double w, fr;

	sim_vehicle_params_escooter(&p);
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	w = sim_vehicle_total_mass_kg(&p) * SIM_G;
	fr = p.rear_load_share * w;
	ck_assert_double_eq_tol(v.obs.tyre_force_n[SIM_REAR], fr, 1e-6 * w);
	ck_assert_double_eq_tol(v.obs.tyre_force_n[SIM_FRONT], w - fr, 1e-6 * w);
	/* Front: no preload, 50 N/mm at leverage 1. */
	ck_assert_double_eq_tol(v.static_travel_m[SIM_FRONT],
				(w - fr - p.axle[0].unsprung_mass_kg * SIM_G) / 50e3, 1e-9);
	/* Rear: 100 N/mm shock at leverage 2 is 25 N/mm at the wheel. */
	ck_assert_double_eq_tol(v.static_travel_m[SIM_REAR],
				(fr - p.axle[1].unsprung_mass_kg * SIM_G) / 25e3, 1e-9);
	/* At rest it stays at rest. */
	for (int i = 0; i < 5000; i++)
		sim_vehicle_step(&v, &flat, SIM_VEHICLE_DT_S, 0.0, 0.0);
	ck_assert_double_eq_tol(v.obs.travel_m[SIM_FRONT], v.static_travel_m[SIM_FRONT], 1e-8);
	ck_assert_double_eq_tol(v.obs.rider_acc_m_per_s2, 0.0, 1e-6);
}
END_TEST

START_TEST(test_braking_load_transfer)
{
	/* physics.md: 100 kg, 4.9 m/s^2, h 0.9 m, wheelbase 1.2 m -> 367.5 N, 7.35 mm at 50 N/mm */
	struct sim_vehicle_params p;
	struct sim_vehicle v;
	double s0, f0;

	linear_vehicle(&p, 50e3, 1500.0, false);
	p.wheelbase_m = 1.2;
	p.cg_height_m = 0.9;
	p.sprung_mass_kg = 100.0 - p.axle[0].unsprung_mass_kg - p.axle[1].unsprung_mass_kg;
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	s0 = v.obs.travel_m[SIM_FRONT];
	f0 = v.obs.tyre_force_n[SIM_FRONT];
	while (v.t_s < 4.0)
		sim_vehicle_step(&v, &flat, SIM_VEHICLE_DT_S, 5.0, -4.9);
	ck_assert_double_eq_tol(v.obs.tyre_force_n[SIM_FRONT] - f0, 367.5, 0.5);
	ck_assert_double_eq_tol(v.obs.travel_m[SIM_FRONT] - s0, 7.35e-3, 0.01e-3);
}
END_TEST

START_TEST(test_energy_conservative)
{
	struct sim_vehicle_params p;
	struct sim_vehicle v;
	double e0, emax = 0.0;

	sim_vehicle_params_escooter(&p);
	for (int i = 0; i < SIM_AXLES; i++) {
		linear_damper(&p.axle[i].damper, 1e-9);
		p.axle[i].tyre_damping_ns_per_m = 0.0;
	}
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	v.st.z_m -= 0.004;
	v.st.vtheta_rad_per_s = 0.05;
	e0 = sim_vehicle_energy_j(&v, &v.st, &flat);
	while (v.t_s < 2.0) {
		double de;

		sim_vehicle_step(&v, &flat, SIM_VEHICLE_DT_S, 0.0, 0.0);
		de = fabs(sim_vehicle_energy_j(&v, &v.st, &flat) - e0);
		if (de > emax)
			emax = de;
	}
	/* The oscillation holds about 0.5 * k * x^2 ~ 0.3 J; RK4 keeps it to micro-joules. */
	ck_assert_double_lt(emax, 1e-6);
}
END_TEST

START_TEST(test_energy_balance_damped)
{
	struct sim_vehicle_params p;
	struct sim_vehicle v;
	double e0, e1;

	sim_vehicle_params_escooter(&p);
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	v.st.z_m -= 0.015;
	e0 = sim_vehicle_energy_j(&v, &v.st, &flat);
	while (v.t_s < 2.0)
		sim_vehicle_step(&v, &flat, SIM_VEHICLE_DT_S, 0.0, 0.0);
	e1 = sim_vehicle_energy_j(&v, &v.st, &flat);
	ck_assert_double_gt(v.st.e_diss_j, 0.5 * (e0 - e1));
	ck_assert_double_eq_tol(e0 - e1, v.st.e_diss_j, 1e-4 * v.st.e_diss_j);
}
END_TEST

START_TEST(test_energy_balance_road)
{
	/* Over a bump with lift-off, bump-stops and the knee: road work = stored + dissipated. */
	struct sim_vehicle_params p;
	struct sim_road r;
	struct sim_road_seg s = {
		.kind = SIM_ROAD_BUMP, .start_m = 2.0, .length_m = 0.6, .height_m = 0.10
	};
	struct sim_vehicle v;
	double e0, e1, wmax = 0.0;
	bool lift = false, bump = false;

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &s), 0);
	sim_vehicle_params_escooter(&p);
	p.axle[SIM_FRONT].spring.wheel_travel_m = 0.030; /* short, to reach the bump-stop */
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &r, 0.0, mid, 20.0), 0);
	e0 = sim_vehicle_energy_j(&v, &v.st, &r);
	while (v.x_m < 12.0) {
		sim_vehicle_step(&v, &r, SIM_VEHICLE_DT_S, 7.0, 0.0);
		lift |= !v.obs.in_contact[SIM_FRONT];
		bump |= v.obs.bumpstop[SIM_FRONT] || v.obs.bumpstop[SIM_REAR];
		if (fabs(v.st.e_road_j) > wmax)
			wmax = fabs(v.st.e_road_j);
	}
	e1 = sim_vehicle_energy_j(&v, &v.st, &r);
	ck_assert(lift);
	ck_assert(bump);
	ck_assert_double_gt(wmax, 10.0);
	ck_assert_double_eq_tol(e1 - e0, v.st.e_road_j - v.st.e_diss_j, 2e-3 * wmax);
}
END_TEST

/* Linear quarter-car: dynamic tyre force amplitude per metre of road amplitude at w. */
static double tyre_gain(double ms, double mu, double k, double c, double kt, double ct, double w)
{
	double complex a11 = -w * w * ms + I * w * c + k, a12 = -(I * w * c + k);
	double complex a22 = -w * w * mu + I * w * (c + ct) + k + kt, rhs = kt + I * w * ct;
	double complex zu = rhs * a11 / (a11 * a22 - a12 * a12);

	return cabs(rhs * (1.0 - zu));
}

/* A single sinusoid of amplitude amp and wavelength lambda as a "random" segment. */
static void sine_road(struct sim_road *r, double amp, double lambda, double length)
{
	struct sim_road_seg s = { .kind = SIM_ROAD_ISO, .start_m = 0.0, .length_m = length };
	struct sim_road_profile *pr = &r->seg[0].prof;

	sim_road_init(r);
	ck_assert_int_eq(sim_road_add(r, &s), 0);
	pr->dx_m = lambda / 64.0;
	pr->n = (size_t)ceil(length / pr->dx_m) + 4;
	pr->z_m = calloc(pr->n, sizeof(double));
	ck_assert_ptr_nonnull(pr->z_m);
	for (size_t i = 0; i < pr->n; i++)
		pr->z_m[i] = amp * sin(2.0 * M_PI * (double)i * pr->dx_m / lambda);
}

/* Fraction of time in [t0, t1] with the front tyre off the ground on a sine of amp. */
static double liftoff_fraction(const struct sim_vehicle_params *p, double amp, double lambda,
			       double speed)
{
	struct sim_vehicle v;
	struct sim_road r;
	double off = 0.0, n = 0.0;
	int outside = 0;

	sine_road(&r, amp, lambda, 60.0);
	ck_assert_int_eq(sim_vehicle_init(&v, p, &r, 0.0, mid, 20.0), 0);
	while (v.x_m < 55.0) {
		sim_vehicle_step(&v, &r, SIM_VEHICLE_DT_S, speed, 0.0);
		if (v.t_s < 4.0)
			continue;
		n += 1.0;
		off += v.obs.tyre_force_n[SIM_FRONT] <= 0.0 ? 1.0 : 0.0;
		/* The linear prediction holds only between the stops. */
		outside += v.obs.bumpstop[SIM_FRONT] || !(v.obs.travel_m[SIM_FRONT] > 0.0);
	}
	ck_assert_int_eq(outside, 0);
	sim_road_free(&r);
	return off / n;
}

START_TEST(test_liftoff_threshold)
{
	static const double freqs_hz[] = { 3.0, 9.0, 16.0 };
	struct sim_vehicle_params p;
	struct sim_vehicle v;

	linear_vehicle(&p, 20e3, 600.0, false);
	p.axle[SIM_REAR].unsprung_mass_kg = 0.0; /* the rear is rigid: only the front may lift */
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	for (size_t i = 0; i < sizeof(freqs_hz) / sizeof(freqs_hz[0]); i++) {
		const struct sim_axle_params *a = &p.axle[SIM_FRONT];
		double speed = 6.0, lambda = speed / freqs_hz[i], w = 2.0 * M_PI * freqs_hz[i];
		double g = tyre_gain(v.static_load_n[0] / SIM_G, a->unsprung_mass_kg, 20e3, 600.0,
				     a->tyre_rate_n_per_m, a->tyre_damping_ns_per_m, w);
		double crit = v.static_tyre_n[SIM_FRONT] / g;

		ck_assert_double_eq(liftoff_fraction(&p, 0.95 * crit, lambda, speed), 0.0);
		ck_assert_double_gt(liftoff_fraction(&p, 1.05 * crit, lambda, speed), 0.01);
	}
}
END_TEST

START_TEST(test_liftoff_curb_drop)
{
	struct sim_vehicle_params p;
	struct sim_road r;
	struct sim_road_seg s = { .kind = SIM_ROAD_CURB_DROP, .start_m = 3.0, .height_m = 0.1 };
	struct sim_vehicle v;
	double t_off = -1.0, t_land = -1.0;
	int early_off = 0;

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &s), 0);
	sim_vehicle_params_escooter(&p);
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &r, 0.0, mid, 20.0), 0);
	while (v.x_m < 3.0 + 2.0) {
		sim_vehicle_step(&v, &r, SIM_VEHICLE_DT_S, 7.0, 0.0);
		/* The contact patch reaches the edge half its length early. */
		if (v.x_m < 3.0 - 0.5 * p.axle[SIM_FRONT].tyre_contact_m)
			early_off += !v.obs.in_contact[SIM_FRONT];
		if (t_off < 0.0 && !v.obs.in_contact[SIM_FRONT])
			t_off = v.t_s;
		if (t_off >= 0.0 && t_land < 0.0 && v.obs.in_contact[SIM_FRONT])
			t_land = v.t_s;
	}
	ck_assert_int_eq(early_off, 0);
	ck_assert_double_ge(t_off, 0.0);
	ck_assert_double_ge(t_land, 0.0);
	/*
	 * The wheel falls 100 mm less the tyre's static deflection and the extension of the
	 * fork; the spring pushes it down, so it lands sooner than free fall would.
	 */
	ck_assert_double_lt(t_land - t_off, sqrt(2.0 * 0.1 / SIM_G));
	ck_assert_double_gt(t_land - t_off, 0.5 * sqrt(2.0 * 0.05 / SIM_G));
	sim_road_free(&r);
}
END_TEST

START_TEST(test_params_parse)
{
	static const char good[] = "base = naked\n"
				   "# comment\n"
				   "front.spring_rate_n_per_mm = 20   # trailing\n"
				   "rear.damper.tau_ms=5\n"
				   "rear.spring_kind = hydro\n"
				   "rear.hydro_gas_rate_n_per_mm = 60\n"
				   "rear.hydro_preload_n = 3000\n";
	struct sim_vehicle_params p, q;
	struct sim_err err;

	sim_vehicle_params_escooter(&p);
	ck_assert_int_eq(sim_vehicle_params_parse(good, &p, &err), 0);
	ck_assert_str_eq(p.name, "naked");
	ck_assert_double_eq_tol(p.axle[0].spring.coil.rate_n_per_m, 20e3, 1e-9);
	ck_assert_double_eq_tol(p.axle[1].damper.tau_s, 0.005, 1e-12);
	ck_assert_int_eq(p.axle[1].spring.kind, SPRING_KIND_HYDRO);
	ck_assert_double_eq_tol(p.axle[1].spring.hydro.coil_rate_n_per_m, 80e3, 1e-9);

	sim_vehicle_params_escooter(&q);
	ck_assert_int_eq(sim_vehicle_params_parse("front.tyre_rate_n_per_mm = 0\n", &q, &err),
			 -EINVAL);
	ck_assert_int_eq(err.line, 1);
	ck_assert_ptr_nonnull(strstr(err.msg, "out of range"));
	ck_assert_int_eq(sim_vehicle_params_parse("\nfront.spring_rat = 3\n", &q, &err), -EINVAL);
	ck_assert_int_eq(err.line, 2);
	ck_assert_ptr_nonnull(strstr(err.msg, "unknown key"));
	ck_assert_int_eq(sim_vehicle_params_parse("rear_load_share = 0.999\n", &q, &err), -EINVAL);
	ck_assert_int_eq(sim_vehicle_params_parse("x = 1\nbase = naked\n", &q, &err), -EINVAL);
	/* Failures leave the parameters untouched. */
	ck_assert_double_eq(q.axle[0].tyre_rate_n_per_m, 30e3);
}
END_TEST

START_TEST(test_shipped_files_match_builtins)
{
	static const char *const names[] = { "escooter", "naked" };
	char path[128];

	for (int i = 0; i < 2; i++) {
		struct sim_vehicle_params b, f;
		struct sim_err err = { 0 };

		snprintf(path, sizeof(path), "sim/vehicles/%s.conf", names[i]);
		ck_assert_int_eq(sim_vehicle_params_load(names[i], &b, &err), 0);
		ck_assert_msg(sim_vehicle_params_load(path, &f, &err) == 0, "%s:%d: %s", path,
			      err.line, err.msg);
		ck_assert_double_eq_tol(f.rear_load_share, b.rear_load_share, 1e-4);
		for (int a = 0; a < SIM_AXLES; a++) {
			ck_assert_double_eq_tol(f.axle[a].spring.coil.rate_n_per_m,
						b.axle[a].spring.coil.rate_n_per_m, 1e-9);
			ck_assert_double_eq_tol(f.axle[a].spring.wheel_travel_m,
						b.axle[a].spring.wheel_travel_m, 1e-4);
			ck_assert_double_eq_tol(f.axle[a].damper.reb_max_ns_per_m,
						b.axle[a].damper.reb_max_ns_per_m, 1e-9);
			ck_assert_double_eq_tol(f.axle[a].unsprung_mass_kg,
						b.axle[a].unsprung_mass_kg, 1e-9);
		}
	}
}
END_TEST

START_TEST(test_naked_modes_and_sag)
{
	/* Seed 001: rider sag about 50 mm at static equilibrium on both axles. */
	struct sim_vehicle_params p;
	struct sim_vehicle v;

	sim_vehicle_params_naked(&p);
	ck_assert_int_eq(sim_vehicle_init(&v, &p, &flat, 0.0, mid, 20.0), 0);
	ck_assert_double_eq_tol(v.static_travel_m[SIM_FRONT], 0.050, 0.002);
	ck_assert_double_eq_tol(v.static_travel_m[SIM_REAR], 0.050, 0.002);
	ck_assert_double_eq_tol(v.static_tyre_n[SIM_REAR], 1370.0, 1.0);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("sim_vehicle");
	TCase *tc;

	tc = tcase_create("free_response");
	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, test_free_response_fn_zeta);
	tcase_add_test(tc, test_static_equilibrium);
	tcase_add_test(tc, test_braking_load_transfer);
	tcase_add_test(tc, test_naked_modes_and_sag);
	suite_add_tcase(s, tc);

	tc = tcase_create("energy");
	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, test_energy_conservative);
	tcase_add_test(tc, test_energy_balance_damped);
	tcase_add_test(tc, test_energy_balance_road);
	suite_add_tcase(s, tc);

	tc = tcase_create("liftoff");
	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_liftoff_threshold);
	tcase_add_test(tc, test_liftoff_curb_drop);
	suite_add_tcase(s, tc);

	tc = tcase_create("params");
	tcase_add_test(tc, test_params_parse);
	tcase_add_test(tc, test_shipped_files_match_builtins);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(suite)
