/* SPDX-License-Identifier: MIT */
/*
 * sim_bench: the aggregation of the ride-quality matrix on small synthetic cells (the best
 * single setting by mean normalised score, the sums and signed gains, the class filter), the
 * cell preparation, and the exact format of the benchmark's last line.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_bench.h"

/* A cell of class cls with three settings: acc[] and grip[] per setting, then the core's. */
static void cell(struct sim_bench_cell *c, int cls, int scen, const double acc[3],
		 const double grip[3], double core_acc, double core_grip)
{
	memset(c, 0, sizeof(*c));
	c->cls = cls;
	c->scenario = scen;
	c->n = 3;
	for (size_t j = 0; j < 3; j++) {
		c->u[j] = (double)j / 2.0;
		c->fixed[j].acc_rms_m_per_s2 = acc[j];
		c->fixed[j].grip_low_frac = grip[j];
	}
	c->core.acc_rms_m_per_s2 = core_acc;
	c->core.grip_low_frac = core_grip;
	sim_bench_cell_best(c);
}

#define CLASS_CE ((1u << 2) | (1u << 3) | (1u << 4))

START_TEST(test_best_single)
{
	struct sim_bench_cell cells[3];
	struct sim_bench_summary s;

	/*
	 * Setting 2 is best in cell 0 and worst in cell 1, setting 0 the reverse, setting 1 a
	 * close second in both: the compromise wins on the mean normalised score.
	 */
	cell(&cells[0], 2, 0, (const double[]){ 4.0, 2.1, 2.0 }, (const double[]){ 0.5, 0.11, 0.1 },
	     1.0, 0.05);
	cell(&cells[1], 3, 0, (const double[]){ 2.0, 2.1, 3.0 }, (const double[]){ 0.1, 0.11, 0.3 },
	     1.0, 0.05);
	/* class B: not counted, would favour setting 0 heavily */
	cell(&cells[2], 1, 0, (const double[]){ 0.1, 9.0, 9.0 }, (const double[]){ 0.0, 0.9, 0.9 },
	     9.0, 0.9);
	ck_assert_int_eq(sim_bench_summarise(cells, 3, CLASS_CE, &s), 0);
	ck_assert_uint_eq(s.n_cells, 2);
	ck_assert_uint_eq(s.n, 3);
	/* cell 0, setting 0: (4/2 + 0.51/0.11) / 2; cell 1: (1 + 1) / 2 = 1 */
	ck_assert_double_eq_tol(s.score[0], ((2.0 + 0.51 / 0.11) / 2.0 + 1.0) / 2.0, 1e-12);
	ck_assert_double_eq_tol(
		s.score[1], ((1.05 + 0.12 / 0.11) / 2.0 + (1.05 + 0.12 / 0.11) / 2.0) / 2.0, 1e-12);
	ck_assert_uint_eq(s.best_single, 1);
	/* sums against setting 1 */
	ck_assert_double_eq_tol(s.acc_single, 4.2, 1e-12);
	ck_assert_double_eq_tol(s.grip_single, 0.22, 1e-12);
	ck_assert_double_eq_tol(s.acc_core, 2.0, 1e-12);
	ck_assert_double_eq_tol(s.comfort_gain, 1.0 - 2.0 / 4.2, 1e-12);
	ck_assert_double_eq_tol(s.grip_gain, 1.0 - 0.1 / 0.22, 1e-12);
	/* the per-cell bound: 2.0 + 2.0 and 0.1 + 0.1 */
	ck_assert_double_eq_tol(s.acc_cell_best, 4.0, 1e-12);
	ck_assert_double_eq_tol(s.comfort_gain_cell, 0.5, 1e-12);
	ck_assert_double_eq_tol(s.grip_gain_cell, 0.5, 1e-12);
	ck_assert_double_eq_tol(s.comfort_gain_passive, 1.0 - 4.0 / 4.2, 1e-12);
	/* Class B alone picks setting 0. */
	ck_assert_int_eq(sim_bench_summarise(cells, 3, 1u << 1, &s), 0);
	ck_assert_uint_eq(s.best_single, 0);
}
END_TEST

START_TEST(test_gain_sign)
{
	struct sim_bench_cell c;
	struct sim_bench_summary s;

	/* the core worse than every fixed setting: negative gains */
	cell(&c, 4, 0, (const double[]){ 2.0, 2.0, 2.0 }, (const double[]){ 0.2, 0.2, 0.2 }, 3.0,
	     0.3);
	ck_assert_int_eq(sim_bench_summarise(&c, 1, CLASS_CE, &s), 0);
	ck_assert_uint_eq(s.best_single, 0); /* ties go to the lower index */
	ck_assert_double_eq_tol(s.comfort_gain, -0.5, 1e-12);
	ck_assert_double_eq_tol(s.grip_gain, -0.5, 1e-12);
	/* no grip loss anywhere in the reference and none for the core: 0, not a division */
	cell(&c, 4, 0, (const double[]){ 2.0, 2.0, 2.0 }, (const double[]){ 0.0, 0.0, 0.0 }, 1.0,
	     0.0);
	ck_assert_int_eq(sim_bench_summarise(&c, 1, CLASS_CE, &s), 0);
	ck_assert_double_eq(s.grip_gain, 0.0);
	ck_assert_double_eq_tol(s.comfort_gain, 0.5, 1e-12);
}
END_TEST

START_TEST(test_errors_and_sums)
{
	struct sim_bench_cell cells[2];
	struct sim_bench_summary s;
	double a, g, ca, cg;

	cell(&cells[0], 1, 0, (const double[]){ 1, 1, 1 }, (const double[]){ 0, 0, 0 }, 1, 0);
	ck_assert_int_eq(sim_bench_summarise(cells, 1, CLASS_CE, &s), -EINVAL);
	cell(&cells[0], 2, 0, (const double[]){ 1, 2, 3 }, (const double[]){ 0.3, 0.2, 0.1 }, 1, 0);
	cell(&cells[1], 3, 1, (const double[]){ 2, 2, 2 }, (const double[]){ 0.1, 0.1, 0.1 }, 1, 0);
	cells[1].n = 2;
	ck_assert_int_eq(sim_bench_summarise(cells, 2, CLASS_CE, &s), -EINVAL);
	cells[1].n = 3;
	/* scenario filter and the per-cell best (comfort and grip chosen separately) */
	ck_assert_uint_eq(sim_bench_sums(cells, 2, CLASS_CE, 1, 0, &a, &g, &ca, &cg), 1);
	ck_assert_double_eq(a, 2.0);
	ck_assert_uint_eq(
		sim_bench_sums(cells, 2, CLASS_CE, -1, SIM_BENCH_CELL_BEST, &a, &g, NULL, NULL), 2);
	ck_assert_double_eq(a, 3.0);
	ck_assert_double_eq_tol(g, 0.2, 1e-12);
	ck_assert_uint_eq(sim_bench_sums(cells, 2, CLASS_CE, -1, 7, &a, &g, NULL, NULL), 0);
}
END_TEST

/*
 * A cell's best settings, and the Wk copy: setting 0 is best unweighted, setting 2 best
 * Wk-weighted; grip ties go to the lower index and are not touched by the Wk copy.
 */
START_TEST(test_cell_best_wk)
{
	struct sim_bench_cell c;

	cell(&c, 2, 0, (const double[]){ 2.0, 2.5, 3.0 }, (const double[]){ 0.2, 0.1, 0.1 }, 2.2,
	     0.1);
	ck_assert_uint_eq(c.best_comfort, 0);
	ck_assert_uint_eq(c.best_grip, 1);
	c.fixed[0].acc_wk_rms_m_per_s2 = 1.6;
	c.fixed[1].acc_wk_rms_m_per_s2 = 1.5;
	c.fixed[2].acc_wk_rms_m_per_s2 = 1.2;
	c.core.acc_wk_rms_m_per_s2 = 1.3;
	sim_bench_cell_wk(&c);
	ck_assert_uint_eq(c.best_comfort, 2);
	ck_assert_uint_eq(c.best_grip, 1);
	ck_assert_double_eq(c.fixed[1].acc_rms_m_per_s2, 1.5);
	ck_assert_double_eq(c.core.acc_rms_m_per_s2, 1.3);
	ck_assert_double_eq(c.fixed[2].grip_low_frac, 0.1);
}
END_TEST

/* The worst cell against its own best: any class counts, the curb cell (no class) does not. */
START_TEST(test_worst_cell)
{
	struct sim_bench_cell cells[4];
	struct sim_bench_worst w;

	/* class A, best 2.0, core 2.1: -5 % (below the floor, the worst) */
	cell(&cells[0], 0, 0, (const double[]){ 2.0, 3.0, 4.0 }, (const double[]){ 0, 0, 0 }, 2.1,
	     0);
	/* class D, best 1.0, core 1.02: -2 % (within the floor) */
	cell(&cells[1], 3, 1, (const double[]){ 3.0, 1.0, 2.0 }, (const double[]){ 0, 0, 0 }, 1.02,
	     0);
	/* class E, best 2.0, core 1.5: +25 % */
	cell(&cells[2], 4, 2, (const double[]){ 2.0, 2.5, 3.0 }, (const double[]){ 0, 0, 0 }, 1.5,
	     0);
	/* the curb cell: far worse, but it has no class */
	cell(&cells[3], -1, 3, (const double[]){ 1.0, 1.0, 1.0 }, (const double[]){ 0, 0, 0 }, 9.0,
	     0);
	ck_assert_int_eq(sim_bench_worst_cell(cells, 4, &w), 0);
	ck_assert_uint_eq(w.n_cells, 3);
	ck_assert_uint_eq(w.cell, 0);
	ck_assert_double_eq_tol(w.comfort_gain, -0.05, 1e-12);
	ck_assert_uint_eq(w.n_below_floor, 1);
	ck_assert_int_eq(sim_bench_worst_cell(&cells[1], 2, &w), 0);
	ck_assert_uint_eq(w.cell, 0);
	ck_assert_double_eq_tol(w.comfort_gain, -0.02, 1e-12);
	ck_assert_uint_eq(w.n_below_floor, 0);
	ck_assert_int_eq(sim_bench_worst_cell(&cells[3], 1, &w), -EINVAL);
}
END_TEST

/* --absolute-gains: the escooter's derived gains on another vehicle, kept through resolve. */
START_TEST(test_absolute_gains)
{
	struct ctl_params d, p;

	ctl_params_default(&d);
	ctl_params_resolve(&d);
	ctl_params_default(&p);
	/* another vehicle: a lighter, softer front would derive a smaller skyhook gain */
	p.sprung_mass_kg[0] *= 0.5;
	ctl_params_resolve(&p);
	ck_assert_double_lt(p.axle[0].c_sky_ns_m, d.axle[0].c_sky_ns_m);
	sim_bench_absolute_gains(&p);
	ctl_params_resolve(&p);
	for (int i = 0; i < CTL_MAX_AXLES; i++) {
		ck_assert_double_eq(p.axle[i].c_sky_ns_m, d.axle[i].c_sky_ns_m);
		ck_assert_double_eq(p.axle[i].c_ground_ns_m, d.axle[i].c_ground_ns_m);
		ck_assert_double_eq(p.axle[i].mix_cross_hz, d.axle[i].mix_cross_hz);
	}
	ck_assert_double_eq(p.sprung_mass_kg[0], d.sprung_mass_kg[0] * 0.5);
}
END_TEST

START_TEST(test_last_line)
{
	char buf[160];

	ck_assert_int_gt(sim_bench_last_line(buf, sizeof(buf), 0.2349, -0.101, 0), 0);
	ck_assert_str_eq(buf, "ride-bench: comfort +23.5% grip -10.1% vs best fixed setting "
			      "(classes C-E); curb bottom-outs 0");
	/* a small loss rounds to zero: printed +0.0, never -0.0 */
	ck_assert_int_gt(sim_bench_last_line(buf, sizeof(buf), -0.0004, 1.0, 3), 0);
	ck_assert_str_eq(buf, "ride-bench: comfort +0.0% grip +100.0% vs best fixed setting "
			      "(classes C-E); curb bottom-outs 3");
	ck_assert_int_eq(sim_bench_last_line(buf, 20, 0.1, 0.1, 0), -ENOSPC);
	ck_assert_str_eq(buf, "");
}
END_TEST

START_TEST(test_prepare)
{
	struct sim_scenario sc;
	struct sim_err err = { 0 };

	ck_assert_int_eq(sim_scenario_parse("length_m = 40\nspeed 0 20\nroad bump 20 0.08\n", NULL,
					    &sc, &err),
			 0);
	ck_assert_int_eq(sim_bench_prepare(&sc, 8, 30.0, 5, NULL), -EINVAL);
	ck_assert_int_eq(sim_bench_prepare(&sc, 3, 30.0, 5, NULL), 0);
	ck_assert_uint_eq(sc.road.n, 2);
	ck_assert_int_eq(sc.road.seg[1].kind, SIM_ROAD_ISO);
	ck_assert_int_eq(sc.road.seg[1].cls, 3);
	ck_assert_double_eq(sc.road.seg[1].length_m, 40.0);
	ck_assert_uint_eq(sc.road.seg[1].seed, 6);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 10.0, NULL), 30.0 / 3.6, 1e-9);
	/* a scenario with its own random road only changes class and seed */
	ck_assert_int_eq(sim_bench_prepare(&sc, 4, 20.0, 9, NULL), 0);
	ck_assert_uint_eq(sc.road.n, 2);
	ck_assert_int_eq(sc.road.seg[1].cls, 4);
	ck_assert_uint_eq(sc.road.seg[0].seed, 9);
	/* the curb cell: road untouched */
	ck_assert_int_eq(sim_bench_prepare(&sc, -1, 25.0, 1, NULL), 0);
	ck_assert_uint_eq(sc.road.n, 2);
}
END_TEST

/* A stop the vehicle cannot make without lifting its rear wheel is eased, a milder one kept. */
START_TEST(test_prepare_braking)
{
	static struct sim_scenario sc;
	struct sim_vehicle_params vp;
	struct sim_err err = { 0 };
	const char *text = "length_m = 120\nspeed 0 25\nbrake 40 4.9 5\nbrake 90 2.0 3\n";
	double lift, a, end_m;

	/* the kick scooter of sim/vehicles/kick.conf: 0.55 x 0.85 m / 1.0 m of g */
	sim_vehicle_params_escooter(&vp);
	vp.rear_load_share = 0.55;
	vp.wheelbase_m = 0.85;
	vp.cg_height_m = 1.0;
	lift = sim_vehicle_lift_decel_m_per_s2(&vp);
	ck_assert_double_eq_tol(lift, 9.80665 * 0.55 * 0.85, 1e-9);
	ck_assert_double_eq_tol(sim_bench_brake_max_m_per_s2(&vp), 0.85 * lift, 1e-9);
	ck_assert_int_eq(sim_scenario_parse(text, NULL, &sc, &err), 0);
	ck_assert_int_eq(sim_bench_prepare(&sc, 2, 45.0, 1, &vp), 0);
	ck_assert_double_eq_tol(sc.brake[0].decel_m_per_s2, 0.85 * lift, 1e-9);
	ck_assert_double_eq(sc.brake[1].decel_m_per_s2, 2.0);
	/* the profile follows: 45 km/h down to 5 at the eased rate */
	end_m = 40.0 +
		((45.0 / 3.6) * (45.0 / 3.6) - (5.0 / 3.6) * (5.0 / 3.6)) / (2.0 * 0.85 * lift);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 40.0 + 1e-6, &a), 45.0 / 3.6, 1e-3);
	ck_assert_double_eq_tol(a, -0.85 * lift, 1e-6);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, end_m, NULL), 5.0 / 3.6, 1e-6);
	/* without a vehicle, or with one that can take it, the event stays as written */
	ck_assert_int_eq(sim_scenario_parse(text, NULL, &sc, &err), 0);
	ck_assert_int_eq(sim_bench_prepare(&sc, 2, 45.0, 1, NULL), 0);
	ck_assert_double_eq(sc.brake[0].decel_m_per_s2, 4.9);
	vp.cg_height_m = 0.0;
	ck_assert(isinf(sim_vehicle_lift_decel_m_per_s2(&vp)));
	ck_assert_int_eq(sim_bench_prepare(&sc, 2, 45.0, 1, &vp), 0);
	ck_assert_double_eq(sc.brake[0].decel_m_per_s2, 4.9);
}
END_TEST

static Suite *sim_bench_suite(void)
{
	Suite *s = suite_create("sim_bench");
	TCase *tc = tcase_create("aggregate");

	tcase_add_test(tc, test_best_single);
	tcase_add_test(tc, test_gain_sign);
	tcase_add_test(tc, test_errors_and_sums);
	tcase_add_test(tc, test_cell_best_wk);
	tcase_add_test(tc, test_worst_cell);
	tcase_add_test(tc, test_absolute_gains);
	tcase_add_test(tc, test_last_line);
	tcase_add_test(tc, test_prepare);
	tcase_add_test(tc, test_prepare_braking);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_bench_suite)
