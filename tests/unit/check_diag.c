/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of adv/diag: the brake-dive and viscosity formulas, histograms and quantiles,
 * and every rule firing and not firing at its thresholds, on synthetic rides at 100 Hz.
 */
#include "adv/diag.h"
#include "adv/spring.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MM 0.001

struct ride {
	struct diag_state d;
	struct diag_params p;
	struct diag_input in;
	double x_m; /* front travel; the rear stays at 20 mm */
};

static void ride_init(struct ride *r)
{
	diag_init(&r->d);
	r->p = diag_params_default();
	memset(&r->in, 0, sizeof(r->in));
	r->in.valid[0] = r->in.valid[1] = true;
	r->in.speed_kph = 18.0; /* 5 m/s: 1 km in 200 s */
	r->in.oil_c[0] = r->in.oil_c[1] = NAN;
	r->x_m = 20 * MM;
}

static void step(struct ride *r, double x_m, double v)
{
	r->in.t_us += 10000;
	r->in.travel_m[0] = x_m;
	r->in.velocity_m_per_s[0] = v;
	r->in.travel_m[1] = 20 * MM;
	r->in.velocity_m_per_s[1] = 0.0;
	r->x_m = x_m;
	diag_feed(&r->d, &r->p, &r->in);
}

/* Move the front linearly to to_m over dur_s. */
static void ramp(struct ride *r, double to_m, double dur_s)
{
	int n = (int)(dur_s * 100.0 + 0.5), i;
	double from = r->x_m, v = (to_m - from) / dur_s;

	for (i = 1; i <= n; i++)
		step(r, from + (to_m - from) * i / n, v);
}

static void hold(struct ride *r, double dur_s)
{
	int n = (int)(dur_s * 100.0 + 0.5), i;

	for (i = 0; i < n; i++)
		step(r, r->x_m, 0.0);
}

static size_t count_code(const struct ride *r, enum adv_code code, struct adv_finding *ret)
{
	struct adv_finding f[16];
	size_t n = diag_findings(&r->d, &r->p, f, 16), i, k = 0;

	/* the rear rides at a constant 20 mm: only the front is judged here */
	for (i = 0; i < n && i < 16; i++) {
		if (f[i].code == code && f[i].axle == 0) {
			if (ret)
				*ret = f[i];
			k++;
		}
	}
	return k;
}

START_TEST(test_formulas)
{
	ck_assert_double_eq_tol(diag_brake_dive_m(100, 4.9, 0.9, 1.2, 50000) / MM, 7.35, 1e-9);
	/* 367.5 N of load transfer */
	ck_assert_double_eq_tol(diag_brake_dive_m(100, 4.9, 0.9, 1.2, 1.0), 367.5, 1e-9);
	ck_assert_double_eq_tol(diag_viscosity_ratio(65, 25, 0.015), pow(0.985, 40), 1e-12);
	ck_assert_double_eq_tol(diag_viscosity_ratio(65, 25, 0.015), 0.55, 0.005);
	ck_assert_double_eq_tol(diag_viscosity_ratio(10, 25, 0.015), 1.0, 1e-12);
}
END_TEST

START_TEST(test_histograms)
{
	struct ride r;

	ride_init(&r);
	hold(&r, 1.0);
	ramp(&r, 60 * MM, 0.2);	 /* 0.2 m/s compression */
	ramp(&r, 10 * MM, 0.02); /* 2.5 m/s rebound */
	ck_assert_uint_eq(diag_samples(&r.d, 0), 122);
	ck_assert_uint_eq(r.d.axle[0].comp_hist[4], 20);     /* 0.1..0.25 m/s */
	ck_assert_uint_eq(r.d.axle[0].reb_hist[8], 2);	     /* 2..3 m/s */
	ck_assert_uint_eq(r.d.axle[0].travel_hist[25], 100); /* 20 mm = 25 % */
	ck_assert_uint_eq(r.d.axle[0].travel_hist[12], 1);
	ck_assert_double_eq_tol(r.d.axle[0].travel_max_m, 60 * MM, 1e-12);
	ck_assert_double_eq_tol(diag_travel_quantile_m(&r.d, &r.p, 0, 0.5) / MM, 20.8, 1e-9);
	ck_assert_double_eq_tol(diag_travel_quantile_m(&r.d, &r.p, 0, 1.0) / MM, 60.8, 1e-9);
	/* standing still counts nothing */
	r.in.speed_kph = 0.0;
	hold(&r, 1.0);
	ck_assert_uint_eq(diag_samples(&r.d, 0), 122);
	ck_assert_double_eq_tol(r.d.distance_m, 5.0 * 1.22, 0.06);
}
END_TEST

/* Ride km kilometres at 20 mm with n excursions to peak_mm spread over it. */
static void ride_with_peaks(struct ride *r, double km, int n, double peak_mm)
{
	double total_s = km * 200.0, per = total_s / (n + 1);
	int k;

	for (k = 0; k < n; k++) {
		hold(r, per - 0.3);
		ramp(r, peak_mm * MM, 0.1);
		ramp(r, 20 * MM, 0.2);
	}
	hold(r, per);
}

START_TEST(test_bottom_out)
{
	struct ride r;
	struct adv_finding f;

	/* 3 in 2 km: 1.5 /km > 0.5 */
	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 79);
	ck_assert_uint_eq(r.d.axle[0].bottom_outs, 3);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, &f), 1);
	ck_assert_uint_eq(f.axle, 0);
	ck_assert_double_eq_tol(f.value, 1.5, 0.02);
	ck_assert_double_eq_tol(f.limit, 0.5, 1e-12);
	ck_assert_double_eq_tol(f.aux[0], 3, 1e-12);
	ck_assert_int_eq(f.knob, ADV_KNOB_REBOUND);
	ck_assert_int_eq(f.clicks, 2);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, NULL), 0);
	/* only 2 events: below min_events */
	ride_init(&r);
	ride_with_peaks(&r, 2.0, 2, 79);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
	/* 96 %: not a bottom-out */
	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 76.8);
	ck_assert_uint_eq(r.d.axle[0].bottom_outs, 0);
	/* exactly 97 % counts */
	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 77.6);
	ck_assert_uint_eq(r.d.axle[0].bottom_outs, 3);
	/* 3 in 8 km: 0.375 /km, below the rate limit */
	ride_init(&r);
	ride_with_peaks(&r, 8.0, 3, 79);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
	/* 5 in 0.9 km: not yet min_km */
	ride_init(&r);
	ride_with_peaks(&r, 0.9, 5, 79);
	ck_assert_uint_eq(r.d.axle[0].bottom_outs, 5);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
}
END_TEST

START_TEST(test_travel_unused)
{
	struct ride r;
	struct adv_finding f;

	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 50); /* 62.5 % */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, &f), 1);
	ck_assert_double_eq_tol(f.value, 62.5, 1e-9);
	ck_assert_double_eq_tol(f.aux[0], 26.0, 1e-9); /* p95 bin upper edge of 25 % */
	ck_assert_int_eq(f.clicks, -2);
	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 60); /* 75 % */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, NULL), 0);
	ride_init(&r);
	ride_with_peaks(&r, 0.5, 3, 50); /* too short to judge */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, NULL), 0);
}
END_TEST

static void ride_topouts(struct ride *r, int n, double rebound_s)
{
	int k;

	for (k = 0; k < n; k++) {
		hold(r, 100.0);
		ramp(r, 1 * MM, rebound_s);
		ramp(r, 20 * MM, 0.3);
	}
	hold(r, 100.0);
}

START_TEST(test_top_out)
{
	struct ride r;
	struct adv_finding f;

	/* 19 mm in 0.02 s: 0.95 m/s rebound into top-out, 3 in 2 km */
	ride_init(&r);
	ride_topouts(&r, 3, 0.02);
	ck_assert_uint_eq(r.d.axle[0].top_outs, 3);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, &f), 1);
	ck_assert_double_eq_tol(f.value, 1.5, 0.02);
	ck_assert_int_eq(f.clicks, 2);
	/* slow extension (0.19 m/s) is not a top-out */
	ride_init(&r);
	ride_topouts(&r, 3, 0.1);
	ck_assert_uint_eq(r.d.axle[0].top_outs, 0);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, NULL), 0);
}
END_TEST

/* A series of hits: each compresses 30 mm at 0.6 m/s, then returns to the next base. */
static void ride_series(struct ride *r, const double *base_mm, int n)
{
	int k;

	ramp(r, base_mm[0] * MM, 0.2);
	for (k = 0; k < n; k++) {
		ramp(r, (base_mm[k] + 30) * MM, 0.05);
		ramp(r, (k + 1 < n ? base_mm[k + 1] : 20) * MM, 0.25);
	}
	hold(r, 2.0);
}

START_TEST(test_packing)
{
	static const double sinking[] = { 20, 20, 24, 28, 32 };
	static const double shallow[] = { 20, 20, 22, 24, 26 };
	static const double steady[] = { 20, 20, 20, 20, 20 };
	static const double steep[] = { 20, 20, 40 };
	struct ride r;
	struct adv_finding f;

	/* minima between hits 20, 24, 28, 32: rises 12 mm >= 8 mm (10 % of 80) */
	ride_init(&r);
	hold(&r, 1.0);
	ride_series(&r, sinking, 5);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 1);
	ck_assert_double_eq_tol(r.d.axle[0].packing_max_rise_m / MM, 12.0, 1e-6);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_PACKING, NULL), 0); /* needs 2 */
	ride_series(&r, sinking, 5);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_PACKING, &f), 1);
	ck_assert_double_eq_tol(f.value, 12.0, 1e-6);
	ck_assert_double_eq_tol(f.limit, 8.0, 1e-9);
	ck_assert_int_eq(f.clicks, -3);
	/* rising 6 mm only, or not at all */
	ride_init(&r);
	hold(&r, 1.0);
	ride_series(&r, shallow, 5);
	ride_series(&r, steady, 5);
	ride_series(&r, shallow, 5);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 0);
	/* 3 hits only, sinking 20 mm: series too short */
	ride_init(&r);
	hold(&r, 1.0);
	ride_series(&r, steep, 3);
	ride_series(&r, steep, 3);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 0);
}
END_TEST

static void brake_event(struct ride *r, double dive_mm, double decel)
{
	hold(r, 2.0);
	r->in.brake = true;
	r->in.decel_m_per_s2 = decel;
	ramp(r, (20 + dive_mm) * MM, 0.2);
	hold(r, 0.8);
	r->in.brake = false;
	r->in.decel_m_per_s2 = 0.0;
	ramp(r, 20 * MM, 0.2);
}

START_TEST(test_brake_dive)
{
	struct ride r;
	struct adv_finding f;
	int k;

	/* predicted 7.35 mm at 4.9 m/s^2; 10 mm measured is 136 % > 130 % */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		brake_event(&r, 10.0, 4.9);
	ck_assert_uint_eq(r.d.axle[0].dive_events, 3);
	ck_assert_double_eq_tol(r.d.axle[0].dive_last_pred_m / MM, 7.35, 1e-9);
	ck_assert_double_eq_tol(r.d.axle[0].dive_last_m / MM, 10.0, 0.01);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, &f), 1);
	ck_assert_double_eq_tol(f.value, 100.0 * 10.0 / 7.35, 0.1);
	ck_assert_double_eq_tol(f.aux[1], 7.35, 1e-9);
	ck_assert_int_eq(f.knob, ADV_KNOB_COMP_LS);
	/* 9 mm is 122 %: within */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		brake_event(&r, 9.0, 4.9);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, NULL), 0);
	/* only two events */
	ride_init(&r);
	for (k = 0; k < 2; k++)
		brake_event(&r, 10.0, 4.9);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, NULL), 0);
	/* gentle braking (1.5 m/s^2) is not an event */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		brake_event(&r, 10.0, 1.5);
	ck_assert_uint_eq(r.d.axle[0].dive_events, 0);
}
END_TEST

START_TEST(test_fade)
{
	struct ride r;
	struct adv_finding f;

	ride_init(&r);
	r.in.oil_c[0] = 65.0; /* 54.6 % < 60 % */
	r.in.oil_c[1] = 55.0; /* 63.5 %: fine */
	hold(&r, 1.0);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, &f), 1);
	ck_assert_uint_eq(f.axle, 0);
	ck_assert_double_eq_tol(f.value, 100.0 * pow(0.985, 40), 1e-9);
	ck_assert_double_eq_tol(f.aux[0], 65.0, 1e-12);
	/* unknown temperature keeps the last one known */
	r.in.oil_c[0] = NAN;
	hold(&r, 0.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, NULL), 1);
	r.in.oil_c[0] = 50.0;
	hold(&r, 0.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, NULL), 0);
}
END_TEST

/* Rules are judged when the report is made: move each limit just across the measured value. */
START_TEST(test_limits_at_threshold)
{
	struct ride r;
	struct adv_finding f;
	double rate;
	int k;

	ride_init(&r);
	ride_with_peaks(&r, 2.0, 3, 79);
	ride_topouts(&r, 3, 0.02);
	for (k = 0; k < 3; k++)
		brake_event(&r, 10.0, 4.9);
	r.in.oil_c[0] = 65.0;
	hold(&r, 0.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, &f), 1);
	rate = f.value;
	r.p.bottom_max_per_km = rate + 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
	r.p.bottom_max_per_km = rate - 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 1);
	r.p.min_events = 4;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, NULL), 0);
	r.p.min_events = 3;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, &f), 1);
	r.p.topout_max_per_km = f.value + 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, NULL), 0);
	r.p.min_km = r.d.distance_m / 1000.0 + 0.01;
	r.p.topout_max_per_km = 0.5;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TOP_OUT, NULL), 0);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BOTTOM_OUT, NULL), 0);
	r.p.min_km = 1.0;
	/* travel unused: strictly below the limit */
	r.p.unused_max_pct = 100.0 * r.d.axle[0].travel_max_m / 0.080;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, NULL), 0);
	r.p.unused_max_pct += 0.01;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_TRAVEL_UNUSED, NULL), 1);
	/* dive ratio 136 % */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, &f), 1);
	r.p.dive_max_ratio = f.value / 100.0 + 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, NULL), 0);
	r.p.dive_max_ratio = f.value / 100.0 - 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, NULL), 1);
	r.p.dive_min_events = 4;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_BRAKE_DIVE, NULL), 0);
	/* fade 54.6 % */
	r.p.fade_min_ratio = pow(0.985, 40) - 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, NULL), 0);
	r.p.fade_min_ratio = pow(0.985, 40) + 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, NULL), 1);
	r.p.fade_ref_c = 65.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_FADE, NULL), 0);
}
END_TEST

START_TEST(test_packing_rise_threshold)
{
	static const double sinking[] = { 20, 20, 24, 28, 32 };
	struct ride r;

	/* the rise is 12 mm = 15 % of 80 mm */
	ride_init(&r);
	r.p.packing_rise_pct = 14.9;
	hold(&r, 1.0);
	ride_series(&r, sinking, 5);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 1);
	ck_assert_double_eq_tol(r.d.axle[0].packing_max_rise_m / MM, 12.0, 1e-6);
	ride_init(&r);
	r.p.packing_rise_pct = 15.1;
	hold(&r, 1.0);
	ride_series(&r, sinking, 5);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 0);
	/* hits further apart than the gap are no series */
	ride_init(&r);
	r.p.hit_gap_us = 250000;
	hold(&r, 1.0);
	ride_series(&r, sinking, 5);
	ck_assert_uint_eq(r.d.axle[0].packing_events, 0);
}
END_TEST

/* Standstill bounce: push the front from 25 mm to 25 + amp mm at 0.2 m/s, release into a
 * second-order response of damping ratio zeta at 2 Hz (zeta >= 1: an exponential return). */
static void bounce(struct ride *r, double zeta, double amp_mm)
{
	double wn = 2.0 * M_PI * 2.0, a = amp_mm * MM, rest = 25 * MM;
	int i;

	r->in.speed_kph = 0.0;
	ramp(r, rest, 0.3);
	hold(r, 0.5);
	ramp(r, rest + a, a / 0.2);
	for (i = 0; i <= 400; i++) {
		double t = i * 0.01, x, v;

		if (zeta < 1.0) {
			double wd = wn * sqrt(1.0 - zeta * zeta), e = exp(-zeta * wn * t);

			x = rest +
			    a * e * (cos(wd * t) + zeta / sqrt(1.0 - zeta * zeta) * sin(wd * t));
			v = -a * wn / sqrt(1.0 - zeta * zeta) * e * sin(wd * t);
		} else {
			x = rest + a * exp(-t / 0.3);
			v = -a / 0.3 * exp(-t / 0.3);
		}
		step(r, x, v);
	}
	hold(r, 0.5);
}

static size_t count_bounce_codes(const struct ride *r, struct adv_finding *ret)
{
	return count_code(r, ADV_CODE_REBOUND_FAST, ret) +
	       count_code(r, ADV_CODE_REBOUND_SLOW, ret);
}

START_TEST(test_zeta_from_overshoot)
{
	double z;

	for (z = 0.05; z < 0.95; z += 0.05)
		ck_assert_double_eq_tol(diag_zeta_from_overshoot(spring_step_overshoot(z)), z,
					1e-9);
	ck_assert_double_eq_tol(diag_zeta_from_overshoot(0.0), 1.0, 1e-12);
	ck_assert_double_eq_tol(diag_zeta_from_overshoot(0.372), 0.3, 0.001);
}
END_TEST

START_TEST(test_bounce_rebound)
{
	struct ride r;
	struct adv_finding f;
	int k;

	/* 0.15: 62 % overshoot, too fast */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		bounce(&r, 0.15, 20);
	ck_assert_uint_eq(r.d.axle[0].bounces, 3);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_REBOUND_FAST, &f), 1);
	ck_assert_double_eq_tol(f.value, 0.15, 0.01);
	ck_assert_double_eq_tol(f.limit, 0.25, 1e-12);
	/* the rest position is judged still below 5 mm/s, +-0.4 mm at 2 Hz: +-2 % */
	ck_assert_double_eq_tol(f.aux[0], 100.0 * spring_step_overshoot(0.15), 2.0);
	ck_assert_int_eq(f.clicks, 2);
	ck_assert_uint_eq(r.d.axle[1].bounces, 0);
	/* 0.3: in the band */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		bounce(&r, 0.3, 20);
	ck_assert_uint_eq(r.d.axle[0].bounces, 3);
	ck_assert_double_eq_tol(r.d.axle[0].bounce_zeta_sum / 3.0, 0.3, 0.01);
	ck_assert_uint_eq(count_bounce_codes(&r, NULL), 0);
	/* 0.6: too slow; and an exponential return (no overshoot) counts as 1 */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		bounce(&r, 0.6, 20);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_REBOUND_SLOW, &f), 1);
	ck_assert_double_eq_tol(f.value, 0.6, 0.02);
	ck_assert_int_eq(f.clicks, -2);
	ride_init(&r);
	for (k = 0; k < 3; k++)
		bounce(&r, 2.0, 20);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_REBOUND_SLOW, &f), 1);
	ck_assert_double_eq_tol(f.value, 1.0, 1e-12);
	/* limits: two bounces are not enough; 5 mm pushes are not judged */
	ride_init(&r);
	bounce(&r, 0.15, 20);
	bounce(&r, 0.15, 20);
	bounce(&r, 0.15, 5);
	ck_assert_uint_eq(r.d.axle[0].bounces, 2);
	ck_assert_uint_eq(count_bounce_codes(&r, NULL), 0);
	/* zeta_lo just across the measured value */
	ride_init(&r);
	for (k = 0; k < 3; k++)
		bounce(&r, 0.3, 20);
	r.p.zeta_lo = r.d.axle[0].bounce_zeta_sum / 3.0 + 1e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_REBOUND_FAST, NULL), 1);
	r.p.zeta_lo -= 2e-6;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_REBOUND_FAST, NULL), 0);
}
END_TEST

START_TEST(test_bounce_rolling_discarded)
{
	struct ride r;
	int i;

	ride_init(&r);
	r.in.speed_kph = 0.0;
	hold(&r, 0.5);
	ramp(&r, 45 * MM, 0.1);
	/* rolls away during the release */
	for (i = 0; i < 100; i++) {
		r.in.speed_kph = i < 20 ? 0.0 : 5.0;
		step(&r, 45 * MM - i * 0.2 * MM, -0.02);
	}
	r.in.speed_kph = 0.0;
	hold(&r, 1.0);
	ck_assert_uint_eq(r.d.axle[0].bounces, 0);
}
END_TEST

START_TEST(test_params_check)
{
	struct diag_params p = diag_params_default();
	char msg[96];

	ck_assert_int_eq(diag_params_check(&p, msg, sizeof(msg)), 0);
	p.bottom_rearm_pct = 98.0;
	ck_assert_int_eq(diag_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "bottom_rearm_pct: 98 must be below bottom_pct");
	p = diag_params_default();
	p.wheel_travel_m[1] = 0;
	ck_assert_int_eq(diag_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "wheel_travel_m[1]: 0 must be 0.005..1");
	p = diag_params_default();
	p.harsh_min_samples = 0;
	ck_assert_int_eq(diag_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "harsh_min_samples: 0 must be >= 1");
	p = diag_params_default();
	p.wallow_p50_pct = 0.5;
	ck_assert_int_eq(diag_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "wallow_p50_pct: 0.5 must be 1..100");
}
END_TEST

/* The histograms of a ridden state, set directly: the rule thresholds are then exact. */
static void fake_ride(struct ride *r, double km)
{
	ride_init(r);
	r->d.distance_m = km * 1000.0;
}

/* Wallow: median moving travel strictly above wallow_p50_pct (45 %) and at least
 * wallow_ls_share_pct (60 %) of the compression at 0.01..0.1 m/s. The 1 % travel histogram
 * gives the median as its bin's upper edge: bin 44 is 45 %, bin 45 is 46 %. */
START_TEST(test_wallow_thresholds)
{
	struct ride r;
	struct diag_axle *a = &r.d.axle[0];
	struct adv_finding f;

	fake_ride(&r, 2.0);
	a->travel_hist[45] = 100; /* median 46 % */
	a->comp_hist[2] = 60;	  /* 0.025..0.05 m/s: low speed */
	a->comp_hist[6] = 40;	  /* 0.5..1 m/s */
	a->comp_hist[0] = 1000;	  /* below 0.01 m/s: not movement, not counted */
	a->comp_hist[5] = 0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, &f), 1);
	ck_assert_double_eq_tol(f.value, 46.0, 1e-9);
	ck_assert_double_eq_tol(f.limit, 45.0, 1e-9);
	ck_assert_double_eq_tol(f.aux[0], 60.0, 1e-9);
	ck_assert_double_eq_tol(f.aux[1], 46.0, 1e-9); /* 95th percentile */
	ck_assert_double_eq_tol(f.aux[2], 2.0, 1e-9);
	ck_assert_int_eq(f.knob, ADV_KNOB_COMP_LS);
	ck_assert_int_eq(f.clicks, 3);
	/* median 45 % (not above) and 44 %: no */
	memset(a->travel_hist, 0, sizeof(a->travel_hist));
	a->travel_hist[44] = 100;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	a->travel_hist[44] = 0;
	a->travel_hist[43] = 100;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	a->travel_hist[43] = 0;
	a->travel_hist[45] = 100;
	/* low-speed share 59 % no, 61 % yes */
	a->comp_hist[2] = 59;
	a->comp_hist[6] = 41;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	a->comp_hist[2] = 61;
	a->comp_hist[6] = 39;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, &f), 1);
	ck_assert_double_eq_tol(f.aux[0], 61.0, 1e-9);
	/* 0.1..0.25 m/s is not low speed: moving samples there lower the share */
	a->comp_hist[4] = 2;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	a->comp_hist[4] = 0;
	/* configurable */
	r.p.wallow_p50_pct = 46.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	r.p.wallow_p50_pct = 45.0;
	r.p.wallow_ls_share_pct = 62.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	r.p.wallow_ls_share_pct = 60.0;
	/* needs min_km */
	r.d.distance_m = 999.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
}
END_TEST

/* Harsh: compression samples at >= 0.5 m/s strictly fewer than harsh_max_ratio (0.8) times the
 * rebound samples there, once there are harsh_min_samples (100) of those. */
START_TEST(test_harsh_thresholds)
{
	struct ride r;
	struct diag_axle *a = &r.d.axle[0];
	struct adv_finding f;

	fake_ride(&r, 2.0);
	a->travel_hist[25] = 100;
	a->reb_hist[6] = 60;
	a->reb_hist[8] = 40;
	a->comp_hist[7] = 79;
	a->comp_hist[5] = 500; /* 0.25..0.5 m/s: not high speed */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, &f), 1);
	ck_assert_double_eq_tol(f.value, 0.79, 1e-12);
	ck_assert_double_eq_tol(f.limit, 0.8, 1e-12);
	ck_assert_double_eq_tol(f.aux[0], 79, 1e-12);
	ck_assert_double_eq_tol(f.aux[1], 100, 1e-12);
	ck_assert_int_eq(f.knob, ADV_KNOB_COMP_HS);
	ck_assert_int_eq(f.clicks, -2);
	a->comp_hist[7] = 80; /* 0.80: not below */
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	a->comp_hist[7] = 81;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	a->comp_hist[7] = 79;
	/* 99 rebound samples: not enough; then 79 / 99 would fire at 100 */
	a->reb_hist[8] = 39;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	r.p.harsh_min_samples = 99;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 1);
	r.p.harsh_max_ratio = 79.0 / 99.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	r.p.harsh_max_ratio = 0.8;
	r.d.distance_m = 999.0;
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	/* the sums behind it */
	ck_assert_uint_eq(diag_vel_samples(&r.d, 0, true, 0.5, INFINITY), 79);
	ck_assert_uint_eq(diag_vel_samples(&r.d, 0, true, 0.25, 0.5), 500);
	ck_assert_uint_eq(diag_vel_samples(&r.d, 0, false, 0.0, INFINITY), 99);
	ck_assert_uint_eq(diag_vel_samples(&r.d, 2, false, 0.0, INFINITY), 0);
}
END_TEST

/* Move the front between lo and hi mm at v_m_s in compression and w_m_s in rebound, for km. */
static void ride_cycles(struct ride *r, double lo_mm, double hi_mm, double v_m_s, double w_m_s,
			double km)
{
	double span = (hi_mm - lo_mm) * MM;

	ramp(r, lo_mm * MM, 0.5);
	while (r->d.distance_m < km * 1000.0) {
		ramp(r, hi_mm * MM, span / v_m_s);
		ramp(r, lo_mm * MM, span / w_m_s);
	}
}

/* The same rules on fed samples (80 mm of travel). */
START_TEST(test_wallow_harsh_ridden)
{
	struct ride r;

	/* 36..44 mm (45..55 %) at 0.05 m/s both ways: deep and slow, wallow */
	ride_init(&r);
	ride_cycles(&r, 36, 44, 0.05, 0.05, 1.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
	/* the same depth reached quickly (0.3 m/s: not low speed): no wallow */
	ride_init(&r);
	ride_cycles(&r, 36, 44, 0.3, 0.3, 1.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	/* slow at a normal ride height (20..30 %): no wallow */
	ride_init(&r);
	ride_cycles(&r, 16, 24, 0.05, 0.05, 1.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_WALLOW, NULL), 0);
	/* bumps: compression at 0.4 m/s, rebound at 0.8 m/s: no fast compression at all */
	ride_init(&r);
	ride_cycles(&r, 16, 40, 0.4, 0.8, 1.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 1);
	/* compression as fast as the rebound: fine */
	ride_init(&r);
	ride_cycles(&r, 16, 40, 0.8, 0.8, 1.1);
	ck_assert_uint_eq(count_code(&r, ADV_CODE_HARSH, NULL), 0);
}
END_TEST

START_TEST(test_findings_capacity)
{
	struct ride r;
	struct adv_finding f[1];

	ride_init(&r);
	r.in.oil_c[0] = r.in.oil_c[1] = 90.0;
	hold(&r, 0.1);
	/* two fired, one written */
	ck_assert_uint_eq(diag_findings(&r.d, &r.p, f, 1), 2);
	ck_assert_uint_eq(f[0].axle, 0);
	ck_assert_uint_eq(diag_findings(&r.d, &r.p, NULL, 0), 2);
}
END_TEST

static Suite *diag_suite(void)
{
	Suite *s = suite_create("diag");
	TCase *tc = tcase_create("stats");

	tcase_add_test(tc, test_formulas);
	tcase_add_test(tc, test_histograms);
	tcase_add_test(tc, test_params_check);
	suite_add_tcase(s, tc);
	tc = tcase_create("rules");
	tcase_set_timeout(tc, 30);
	tcase_add_test(tc, test_bottom_out);
	tcase_add_test(tc, test_travel_unused);
	tcase_add_test(tc, test_top_out);
	tcase_add_test(tc, test_packing);
	tcase_add_test(tc, test_brake_dive);
	tcase_add_test(tc, test_fade);
	tcase_add_test(tc, test_findings_capacity);
	tcase_add_test(tc, test_limits_at_threshold);
	tcase_add_test(tc, test_packing_rise_threshold);
	tcase_add_test(tc, test_zeta_from_overshoot);
	tcase_add_test(tc, test_bounce_rebound);
	tcase_add_test(tc, test_bounce_rolling_discarded);
	tcase_add_test(tc, test_wallow_thresholds);
	tcase_add_test(tc, test_harsh_thresholds);
	tcase_add_test(tc, test_wallow_harsh_ridden);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(diag_suite)
