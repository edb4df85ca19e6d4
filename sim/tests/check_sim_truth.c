/* SPDX-License-Identifier: MIT */
/*
 * sim_truth: the verdict logic (sag tolerance at its boundary, a missing estimate, exact and
 * one-off classes against the 80 % share, a class two off, skipped segments, nothing judged)
 * and a real subset: a standstill with the rider on and a ride over classes A, C and E at
 * 20 km/h, advisory and core fed as the daemon feeds them, within the criteria; the truth
 * command's usage errors.
 */
#include <errno.h>

#include "tests/unit/check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim_truth.h"

static struct sim_truth_run run;

static struct sim_truth_result result(double err_front_mm, double err_rear_mm)
{
	struct sim_truth_result r = { .true_sag_mm = { 8.0, 20.0 } };

	r.rider[0] = (struct sag_estimate){ .valid = true, .sag_m = (8.0 + err_front_mm) * 1e-3 };
	r.rider[1] = (struct sag_estimate){ .valid = true, .sag_m = (20.0 + err_rear_mm) * 1e-3 };
	return r;
}

static void add_seg(struct sim_truth_result *r, int true_cls, int est_cls, double judged_s)
{
	r->seg[r->n_seg++] = (struct sim_truth_seg){ .length_m = 100.0,
						     .true_class = true_cls,
						     .est_class = est_cls,
						     .judged_s = judged_s };
}

START_TEST(test_verdict_sag)
{
	struct sim_truth_verdict v;
	struct sim_truth_result r = result(0.99, -0.99);

	add_seg(&r, 2, 2, 5.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(sim_truth_verdict_finish(&v));
	ck_assert_double_eq_tol(v.sag_worst_mm, 0.99, 1e-9);
	{
		char buf[512] = "";
		FILE *f = fmemopen(buf, sizeof(buf), "w");

		ck_assert_ptr_nonnull(f);
		sim_truth_print_verdict(f, &v);
		fclose(f);
		ck_assert_msg(strstr(buf, "sag within 1.0 mm 2/2") && strstr(buf, "; PASS\n"), "%s",
			      buf);
	}
	/* 1.01 mm off fails */
	r = result(0.0, 1.01);
	add_seg(&r, 2, 2, 5.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
	ck_assert_uint_eq(v.sag_ok, 1);
	/* no estimate on an axle fails, and the worst is infinite */
	r = result(0.0, 0.0);
	r.rider[1].valid = false;
	add_seg(&r, 2, 2, 5.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
	ck_assert(isinf(v.sag_worst_mm));
}
END_TEST

START_TEST(test_verdict_classes)
{
	struct sim_truth_verdict v;
	struct sim_truth_result r = result(0.0, 0.0);
	int k;

	/* 8 exact, 2 one off: 80 % exactly passes */
	for (k = 0; k < 8; k++)
		add_seg(&r, k % 5, k % 5, 3.0);
	add_seg(&r, 3, 2, 3.0);
	add_seg(&r, 1, 2, 3.0);
	/* too short to judge: skipped, whatever it says */
	add_seg(&r, 4, 0, 0.5);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(sim_truth_verdict_finish(&v));
	ck_assert_uint_eq(v.segs, 10);
	ck_assert_uint_eq(v.exact, 8);
	ck_assert_uint_eq(v.near, 10);
	ck_assert_uint_eq(v.skipped, 1);
	ck_assert_int_eq(v.worst_class_off, 1);
	/* a third one off: 8 of 11 = 73 % fails */
	add_seg(&r, 0, 1, 3.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
	/* one segment two classes off fails, however many are exact */
	r = result(0.0, 0.0);
	for (k = 0; k < 12; k++)
		add_seg(&r, 2, 2, 3.0);
	add_seg(&r, 2, 4, 3.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
	ck_assert_int_eq(v.worst_class_off, 2);
	/* judged but never estimated counts as far off */
	r = result(0.0, 0.0);
	add_seg(&r, 2, -1, 3.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
	/* nothing judged at all is no pass */
	r = result(0.0, 0.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert(!sim_truth_verdict_finish(&v));
}
END_TEST

/* Classes A, C, E (120 m each) at 20 km/h after a standstill with the rider on. */
START_TEST(test_real_subset)
{
	static const char text[] = "vehicle = escooter\nseed = 1\nlength_m = 360\n"
				   "temperature_c = 25\nspeed 0 20\nroad iso A 0 120 100\n"
				   "road iso C 120 120 101\nroad iso E 240 120 102\n";
	struct sim_vehicle_params vp;
	struct sim_truth_verdict v;
	struct sim_err err = { 0 };
	struct sim_scenario sc;

	ck_assert_msg(sim_scenario_parse(text, NULL, &sc, &err) == 0, "%d: %s", err.line, err.msg);
	ck_assert_int_eq(sim_scenario_build(&sc), 0);
	sim_vehicle_params_escooter(&vp);
	/* the advisory knows the vehicle's springs and travels */
	struct adv_params ap = sim_truth_adv_params(&vp);

	ck_assert_double_eq_tol(ap.setup[1].model.wheel_travel_m, vp.axle[1].spring.wheel_travel_m,
				1e-12);
	ck_assert_int_eq(adv_params_check(&ap, NULL, 0), 0);
	ck_assert_int_eq(sim_truth_ride(&run, &sc, &vp, true, 1), 0);
	sim_scenario_free(&sc);
	sim_truth_print(stdout, "check_sim_truth", &run.res);
	/* the rear sits at 27.7 %: its standstill estimate exists and is within the tolerance */
	ck_assert(run.res.standstill[1].valid);
	ck_assert_uint_ge(run.res.standstill[1].n, 4);
	ck_assert_double_le(fabs(run.res.standstill[1].sag_m * 1e3 - run.res.true_sag_mm[1]),
			    SIM_TRUTH_SAG_TOL_MM);
	/* steady riding on the smooth segment gave riding estimates on both axles */
	ck_assert(run.res.riding[0].valid && run.res.riding[1].valid);
	ck_assert_uint_eq(run.res.n_seg, 3);
	for (size_t k = 0; k < run.res.n_seg; k++)
		ck_assert_double_ge(run.res.seg[k].judged_s, 10.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &run.res);
	ck_assert(sim_truth_verdict_finish(&v));
	ck_assert_uint_eq(v.segs, 3);
	ck_assert_uint_eq(v.exact, 3);
}
END_TEST

/* The kind of each segment from what starts in it; the per-kind tally of the verdict. */
START_TEST(test_kinds)
{
	static const char text[] =
		"vehicle = escooter\nlength_m = 700\nspeed 0 20\n"
		"road iso A 0 100\nroad iso B 100 100\nroad bump 150 0.06\n"
		"road iso B 200 100\nroad pothole 250 0.08\n"
		"road iso C 300 100\nroad curb_drop 350 0.1\n"
		"road iso C 400 100\nbrake 440 4.9 8\nspeed 480 20\n"
		"road iso B 500 100\nspeed 540 20\nspeed 560 10\n"
		"road iso B 600 100\nroad bump 610 0.05\nroad pothole 620 0.05\n";
	static const enum sim_truth_kind want[] = {
		SIM_TRUTH_STEADY,  SIM_TRUTH_BUMP,	   SIM_TRUTH_POTHOLE, SIM_TRUTH_CURB,
		SIM_TRUTH_BRAKING, SIM_TRUTH_SPEED_CHANGE, SIM_TRUTH_MIXED,
	};
	struct sim_err err = { 0 };
	struct sim_scenario sc;
	struct sim_truth_verdict v;
	struct sim_truth_result r = result(0.0, 0.0);

	ck_assert_msg(sim_scenario_parse(text, NULL, &sc, &err) == 0, "%d: %s", err.line, err.msg);
	for (int k = 0; k < 7; k++)
		ck_assert_msg(sim_truth_kind_of(&sc, 100.0 * k, 100.0) == want[k], "segment %d: %s",
			      k, sim_truth_kind_name(sim_truth_kind_of(&sc, 100.0 * k, 100.0)));
	ck_assert_str_eq(sim_truth_kind_name(SIM_TRUTH_SPEED_CHANGE), "speed change");
	/* at 45 km/h every point scales by 2.25 and the braking's ramp is longer */
	double end20 = sc.speed[2].at_m;

	ck_assert_double_eq_tol(sc.speed[1].at_m, 440.0, 1e-9);
	ck_assert_int_eq(sim_truth_set_speed(&sc, 45.0), 0);
	ck_assert_double_eq_tol(sc.speed[0].speed_m_per_s, 12.5, 1e-9);
	ck_assert_double_eq_tol(sc.speed[2].speed_m_per_s, 8.0 * 2.25 / 3.6, 1e-9);
	ck_assert_double_eq_tol(sc.speed[2].at_m, 440.0 + (12.5 * 12.5 - 5.0 * 5.0) / (2.0 * 4.9),
				1e-9);
	ck_assert_double_gt(sc.speed[2].at_m, end20);
	ck_assert_int_eq(sim_truth_set_speed(&sc, 0.5), -EINVAL);
	sim_scenario_free(&sc);

	add_seg(&r, 1, 1, 3.0);
	r.seg[0].kind = SIM_TRUTH_BUMP;
	add_seg(&r, 1, 2, 3.0);
	r.seg[1].kind = SIM_TRUTH_BUMP;
	add_seg(&r, 2, 2, 3.0);
	sim_truth_verdict_init(&v);
	sim_truth_verdict_add(&v, &r);
	ck_assert_uint_eq(v.kind_segs[SIM_TRUTH_BUMP], 2);
	ck_assert_uint_eq(v.kind_exact[SIM_TRUTH_BUMP], 1);
	ck_assert_uint_eq(v.kind_near[SIM_TRUTH_BUMP], 2);
	ck_assert_uint_eq(v.kind_segs[SIM_TRUTH_STEADY], 1);
	ck_assert_uint_eq(v.kind_exact[SIM_TRUTH_STEADY], 1);
}
END_TEST

/*
 * The core set up for another vehicle (ride-bench --vehicle): its travels, leverages, stroke
 * ranges and damper maps at the wheel, and gains that follow its masses and rates: the kick
 * scooter's skyhook gain is the same damping ratio of its own body as the escooter's.
 */
START_TEST(test_ctl_params_vehicle)
{
	struct sim_vehicle_params kick, esc;
	struct sim_err err = { 0 };
	struct ctl_params p, q;
	char msg[160];

	ck_assert_int_eq(sim_vehicle_params_load("sim/vehicles/kick.conf", &kick, &err), 0);
	ck_assert_int_eq(sim_vehicle_params_load("escooter", &esc, &err), 0);
	sim_truth_ctl_params_vehicle(&kick, &p);
	sim_truth_ctl_params_vehicle(&esc, &q);
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), 0);
	ck_assert_double_eq_tol(p.axle[0].travel_mm, 40.0, 1e-9);
	ck_assert_double_eq_tol(p.axle[1].leverage_ratio, 1.5, 1e-12);
	ck_assert_double_eq_tol(p.sig[CTL_SIG_STROKE1].max, 40.0 / 1.5, 1e-9);
	ck_assert_uint_eq(p.axle[1].damper.n_map, 2);
	/* rear shaft 300..4000 compression, 450..6000 rebound, at the wheel / 1.5^2 */
	ck_assert_double_eq_tol(p.axle[1].damper.map_comp_ns_m[0], 300.0 / 2.25, 1e-9);
	ck_assert_double_eq_tol(p.axle[1].damper.map_reb_ns_m[1], 6000.0 / 2.25, 1e-9);
	ck_assert_double_eq_tol(p.ad_mass_kg, 68.0, 1e-9);
	/* full anti-dive at a 1 g stop as a configuration derives it: 68 kg x 9.81 x 1.0 m /
	 * 0.85 m, not the defaults' 735 N */
	ck_assert_double_eq_tol(p.ad_full_n, 68.0 * 9.81 * 1.0 / 0.85, 1e-9);
	ctl_params_resolve(&p);
	ctl_params_resolve(&q);
	for (int i = 0; i < 2; i++) {
		struct ctl_axle_modes mp, mq;

		ctl_axle_modes(&p, i, &mp);
		ctl_axle_modes(&q, i, &mq);
		ck_assert_double_eq_tol(p.axle[i].c_sky_ns_m / mp.body_crit_ns_m,
					q.axle[i].c_sky_ns_m / mq.body_crit_ns_m, 1e-12);
	}
	/* the light front (30 N/mm, 29 kg) takes far less than the escooter's (50 N/mm, 42.5 kg) */
	ck_assert_double_lt(p.axle[0].c_sky_ns_m, 0.7 * q.axle[0].c_sky_ns_m);
}
END_TEST

START_TEST(test_usage)
{
	char a0[] = "truth", a1[] = "--nope", a2[] = "extra";
	char *bad_opt[] = { a0, a1, NULL };
	char *bad_arg[] = { a0, a2, NULL };
	FILE *null = fopen("/dev/null", "w");

	ck_assert_ptr_nonnull(null);
	ck_assert_int_eq(sim_truth_main(2, bad_opt, null, null), 2);
	ck_assert_int_eq(sim_truth_main(2, bad_arg, null, null), 2);
	/* one scenario that cannot be read: a run failure, status 1 */
	{
		char a3[] = "--scenario", a4[] = "/nonexistent/x.scn";
		char *missing[] = { a0, a3, a4, NULL };

		ck_assert_int_eq(sim_truth_main(3, missing, null, null), 1);
	}
	fclose(null);
}
END_TEST

static Suite *suite(void)
{
	Suite *s = suite_create("sim_truth");
	TCase *tc = tcase_create("verdict");

	tcase_add_test(tc, test_verdict_sag);
	tcase_add_test(tc, test_verdict_classes);
	tcase_add_test(tc, test_usage);
	tcase_add_test(tc, test_ctl_params_vehicle);
	tcase_add_test(tc, test_kinds);
	suite_add_tcase(s, tc);
	tc = tcase_create("ride");
	tcase_add_test(tc, test_real_subset);
	tcase_set_timeout(tc, 120);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(suite)
