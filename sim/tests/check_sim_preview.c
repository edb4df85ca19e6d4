/* SPDX-License-Identifier: MIT */
/*
 * The rear-wheel preview's road estimate (core/ctl_preview) against the simulator's road: the
 * escooter rides a bump and a class C road on a fixed setting; the front's signals go
 * through the core's own conditioning (the stroke's derivative filter, the body velocity
 * estimate) into ctl_preview every 2 ms, as in the core, and every 10 ms the predicted road
 * velocity under the rear tyre is compared with the road the rear tyre then meets.
 */
#include "tests/unit/check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/cond.h"
#include "adv/spring.h"
#include "core/ctl_preview.h"
#include "sim/sim_road.h"
#include "sim/sim_vehicle.h"

#define RIDE_S	  4.0
#define SAMPLE_US 2000 /* the stroke's cycle in the core's defaults */
#define N_SAMPLE  ((int)(RIDE_S * 1e6 / SAMPLE_US))
#define LEAD_S	  0.012
#define WINDOW_S  0.010

struct fit {
	double rms_true, rms_err, peak_true, peak_est;
	int n, n_all;
	/* commands (not scored) whose window the front wheel rode off the road, or on it with
	 * less than a fifth of its static load */
	int n_air, n_low;
};

/*
 * Ride road r at speed_m_s with tyre (true: the inversion includes the tyre's deflection, false:
 * the wheel is taken to follow the road) and compare, from x0_m on.
 */
static struct fit ride(const struct sim_road *r, double speed_m_s, double x0_m, bool tyre)
{
	static const struct sim_damper_setting mid[SIM_AXLES] = { { 0.5, 0.5, 0.5 },
								  { 0.5, 0.5, 0.5 } };
	const double c_front = 1200.0;
	struct sim_vehicle_params vp;
	struct sim_vehicle *v = malloc(sizeof(*v));
	double *zr = malloc(sizeof(double) * N_SAMPLE), *est = malloc(sizeof(double) * N_SAMPLE);
	bool *have = calloc(N_SAMPLE, sizeof(bool));
	double *ft = malloc(sizeof(double) * N_SAMPLE);
	struct cond_deriv deriv;
	struct cond_bodyvel body;
	struct ctl_preview pv;
	struct fit f = { 0 };

	ck_assert(v && zr && est && have && ft);
	sim_vehicle_params_escooter(&vp);
	/* linear (the coefficient the inversion is told); at the shaft, the wheel's times the
	 * leverage squared */
	sim_damper_params_linear(&vp.axle[SIM_FRONT].damper,
				 c_front * vp.axle[0].spring.lr.ratio * vp.axle[0].spring.lr.ratio);
	ck_assert_int_eq(sim_vehicle_init(v, &vp, r, 0.0, mid, 20.0), 0);
	const struct ctl_preview_plant pl = {
		.tyre_n_per_m = tyre ? vp.axle[0].tyre_rate_n_per_m : 0.0,
		.wheel_n_per_m = spring_rate_n_per_m(&vp.axle[0].spring, v->static_travel_m[0]),
		.unsprung_kg = vp.axle[0].unsprung_mass_kg,
		.static_tyre_n = v->static_tyre_n[0],
		.wheelbase_m = vp.wheelbase_m,
	};
	ctl_preview_init(&pv, &pl);
	cond_deriv_init(&deriv, 50.0, 1e6 / SAMPLE_US, 100000);
	cond_bodyvel_init(&body, 0.3, 100000);
	int steps = (int)lround(SAMPLE_US * 1e-6 / SIM_VEHICLE_DT_S);

	for (int k = 0; k < N_SAMPLE; k++) {
		for (int j = 0; j < steps; j++)
			sim_vehicle_step(v, r, SIM_VEHICLE_DT_S, speed_m_s, 0.0);
		uint64_t t_us = (uint64_t)(k + 1) * SAMPLE_US;
		double vrel = cond_deriv_push(&deriv, v->obs.travel_m[0] * 1e3, t_us) * 1e-3;
		double vb = cond_bodyvel_push(&body, v->obs.axle_acc_m_per_s2[0], t_us);

		ctl_preview_push(&pv, v->obs.travel_m[0], vrel, vb, body.accel_hp, c_front, v->x_m,
				 t_us);
		zr[k] = v->obs.road_z_m[SIM_REAR];
		have[k] = ctl_preview_road_vel(&pv, v->x_m, speed_m_s, LEAD_S, WINDOW_S, &est[k]);
		ft[k] = v->obs.tyre_force_n[0];
	}
	int lead = (int)lround(LEAD_S * 1e6 / SAMPLE_US),
	    win = (int)lround(WINDOW_S * 1e6 / SAMPLE_US);
	/* the front was where the rear's window starts this many samples before */
	int back = (int)lround((vp.wheelbase_m / speed_m_s - LEAD_S) * 1e6 / SAMPLE_US);

	for (int k = 0; k + lead + win < N_SAMPLE; k += 5) {
		if (v->x_m - (N_SAMPLE - k) * SAMPLE_US * 1e-6 * speed_m_s < x0_m)
			continue;
		double tv = (zr[k + lead + win] - zr[k + lead]) / WINDOW_S;

		f.n_all++;
		ck_assert_msg(have[k], "no preview %d samples after the start", k);
		bool air = true, low = false;

		for (int j = k - back - 3; j <= k - back + win + 3; j++) {
			air &= ft[j] <= 0.0;
			low |= ft[j] < 0.2 * v->static_tyre_n[0];
		}
		if (low && !air) {
			f.n_low++;
			continue;
		}
		if (air) {
			f.n_air++;
			continue;
		}
		f.rms_true += tv * tv;
		f.rms_err += (est[k] - tv) * (est[k] - tv);
		if (fabs(tv) > fabs(f.peak_true))
			f.peak_true = tv;
		if (fabs(est[k]) > fabs(f.peak_est))
			f.peak_est = est[k];
		f.n++;
	}
	f.rms_true = sqrt(f.rms_true / f.n);
	f.rms_err = sqrt(f.rms_err / f.n);
	free(v);
	free(zr);
	free(est);
	free(have);
	free(ft);
	return f;
}

static struct fit ride_seg(enum sim_road_kind kind, double height_m, double length_m, int cls,
			   double speed_m_s, bool tyre)
{
	struct sim_road r;

	sim_road_init(&r);
	ck_assert_int_eq(sim_road_add(&r, &(struct sim_road_seg){ .kind = kind,
								  .start_m = 8.0,
								  .length_m = length_m,
								  .height_m = height_m,
								  .cls = cls,
								  .seed = 7 }),
			 0);
	ck_assert_int_eq(sim_road_build(&r), 0);
	struct fit f = ride(&r, speed_m_s, 4.0, tyre);

	sim_road_free(&r);
	printf("  preview %s (%s): road velocity RMS %.3f m/s, error RMS %.3f m/s, peak %.2f "
	       "predicted %.2f m/s, %d of %d commands scored (%d off the road, %d lightly on it)\n",
	       kind == SIM_ROAD_ISO    ? "class C"
	       : kind == SIM_ROAD_BUMP ? "bump"
				       : "pothole",
	       tyre ? "tyre inverted" : "wheel only", f.rms_true, f.rms_err, f.peak_true,
	       f.peak_est, f.n, f.n_all, f.n_air, f.n_low);
	return f;
}

/*
 * A 60 mm bump over 0.4 m at 20 km/h. The wheel's travel alone lags and smooths the edges (the
 * tyre takes a third of the rise); the inversion gives the edge's speed. Over the crest the light
 * front wheel leaves the road for about 0.1 s (not scored: the road is not seen there).
 */
START_TEST(test_bump)
{
	struct fit t = ride_seg(SIM_ROAD_BUMP, 0.06, 0.4, 0, 20 / 3.6, true);
	struct fit w = ride_seg(SIM_ROAD_BUMP, 0.06, 0.4, 0, 20 / 3.6, false);

	ck_assert_int_gt(t.n_air, 5);
	ck_assert_int_gt(t.n, 250);
	ck_assert_double_lt(t.rms_err, 0.45 * t.rms_true);
	ck_assert_double_lt(fabs(t.peak_est - t.peak_true), 0.2 * fabs(t.peak_true));
	ck_assert_double_lt(t.rms_err, 0.5 * w.rms_err);
}
END_TEST

/*
 * A class C road: its velocity over 10 ms is mostly short waves of a millimetre or two, which
 * the tyre envelopes; the estimate still follows it, better than the wheel alone.
 */
START_TEST(test_rough)
{
	struct fit t = ride_seg(SIM_ROAD_ISO, 0.0, 30.0, 2, 20 / 3.6, true);
	struct fit w = ride_seg(SIM_ROAD_ISO, 0.0, 30.0, 2, 20 / 3.6, false);

	ck_assert_int_gt(t.n, 300);
	ck_assert_double_lt(t.rms_err, 0.8 * t.rms_true);
	ck_assert_double_lt(t.rms_err, 0.6 * w.rms_err);
}
END_TEST

static Suite *preview_suite(void)
{
	Suite *s = suite_create("sim_preview");
	TCase *tc = tcase_create("road");

	tcase_add_test(tc, test_bump);
	tcase_add_test(tc, test_rough);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(preview_suite)
