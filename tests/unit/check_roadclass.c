/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/roadclass: the ISO 8608 class table, the estimator's noise bandwidth and
 * its estimate on a synthetic road velocity (white, as the PSD formula gives), plus the
 * fail-safe combination of core/failsafe.
 */
#include "core/roadclass.h"

#include "tests/unit/check_main.h"
#include <errno.h>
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

/* White velocity with the one-sided PSD 4 pi^2 n0^2 G0 v of a road of G0 at v m/s. */
static double road_vel_sigma(double g0_m3, double v_m_s, double fs_hz)
{
	/* white with one-sided PSD S over 0..fs/2 has variance S fs / 2 */
	return sqrt(4.0 * M_PI * M_PI * 0.01 * g0_m3 * v_m_s * fs_hz / 2.0);
}

static double uniform_unit(uint32_t *seed)
{
	*seed = *seed * 1664525u + 1013904223u;
	return (*seed / 4294967296.0 - 0.5) * sqrt(12.0); /* zero mean, unit variance */
}

/* No plant: the travel is the road. Classes B, E, G at 3, 10 and 12.5 m/s. */
START_TEST(test_estimate_white_velocity)
{
	static const double g0[] = { 64e-6, 4096e-6, 65536e-6 };
	static const double speed_m_s[] = { 3.0, 10.0, 12.5 };
	double g = g0[_i % 3], v = speed_m_s[_i / 3], fs = 500.0, z = 0.0;
	struct cond_deriv d;
	struct roadclass rc;
	uint32_t seed = 7u + (uint32_t)_i;
	uint64_t t = 1000000;

	cond_deriv_init(&d, 50.0, fs, 0);
	roadclass_init(&rc, &d, fs, 7.0, 14.0, 20.0, 8.0, 6000);
	double sigma = road_vel_sigma(g, v, fs);

	for (int k = 0; k < 500 * 60; k++, t += 2000) {
		z += sigma * uniform_unit(&seed) / fs * 1000.0; /* travel in mm */
		roadclass_push(&rc, z, v * 3.6, t, false);
	}
	ck_assert_uint_eq(rc.cls, roadclass_of(g));
	/* within 0.1 class (4^0.1 = 1.15): 60 s of a 7 Hz band leave a few % of scatter */
	ck_assert_msg(fabs(0.5 * log2(rc.gd_m3 / g)) < 0.1, "%g m/s: %g for %g", v, rc.gd_m3, g);
	/* below the minimum speed nothing changes */
	double q = rc.q;
	roadclass_push(&rc, 1000.0, 5.0, t, false);
	ck_assert_double_eq(rc.q, q);
}
END_TEST

/* The e-scooter's front quarter car (docs/simulator.md) with the core's damper range. */
static const struct roadclass_plant front = {
	.tyre_n_per_m = 30e3,
	.wheel_n_per_m = 50e3,
	.sprung_kg = 42.5,
	.unsprung_kg = 2.5,
	.c_min_ns_m = 300.0,
	.c_max_ns_m = 2500.0,
};

START_TEST(test_plant_gain)
{
	struct roadclass_plant p = front;
	double ratio = 30.0 / 80.0;

	/* no plant, or a rate of 0: the travel is the road */
	ck_assert_double_eq(roadclass_plant_gain(NULL, 10.0, 1000.0), 1.0);
	p.tyre_n_per_m = 0.0;
	ck_assert_double_eq(roadclass_plant_gain(&p, 10.0, 1000.0), 1.0);
	/* massless, undamped: the tyre and the spring in series at every frequency */
	p = (struct roadclass_plant){ .tyre_n_per_m = 30e3, .wheel_n_per_m = 50e3 };
	for (double f = 0.5; f < 100.0; f *= 2.0)
		ck_assert_double_eq_tol(roadclass_plant_gain(&p, f, 0.0), ratio * ratio, 1e-12);
	/*
	 * With the masses: no travel far below the body mode; undamped at 10 Hz the series share
	 * amplified by the body above its mode, (1 + (3.3/10)^2)^2, and the wheel below its hop,
	 * 1 / (1 - (10/28)^2)^2, about 1.6 in all; much less with the firm damper.
	 */
	ck_assert_double_lt(roadclass_plant_gain(&front, 0.2, 300.0), 1e-3);
	double mid = roadclass_plant_gain(&front, 10.0, 0.0);

	ck_assert_double_gt(mid, ratio * ratio);
	ck_assert_double_lt(mid, 1.8 * ratio * ratio);
	ck_assert_double_gt(mid, 1.4 * ratio * ratio);
	ck_assert_double_lt(roadclass_plant_gain(&front, 10.0, 2500.0), 0.5 * mid);
	/* the table: G falls with the damping; out-of-range plants are refused */
	struct cond_deriv d;
	struct roadclass rc;

	cond_deriv_init(&d, 50.0, 500.0, 0);
	roadclass_init(&rc, &d, 500.0, 7.0, 14.0, 2.0, 8.0, 6000);
	ck_assert_int_eq(roadclass_set_plant(&rc, &front), 0);
	for (int k = 1; k < ROADCLASS_N_DAMP; k++)
		ck_assert_double_lt(rc.gain[k], rc.gain[k - 1]);
	roadclass_set_damping(&rc, 0.0); /* clamped to c_min */
	ck_assert_double_eq(rc.gain_now, rc.gain[0]);
	roadclass_set_damping(&rc, 1e9);
	ck_assert_double_eq(rc.gain_now, rc.gain[ROADCLASS_N_DAMP - 1]);
	roadclass_set_damping(&rc, (300.0 + 2500.0) / 2.0);
	ck_assert_double_eq_tol(rc.gain_now, rc.gain[ROADCLASS_N_DAMP / 2], 1e-12);
	p = front;
	p.c_max_ns_m = 100.0; /* below c_min */
	ck_assert_int_eq(roadclass_set_plant(&rc, &p), -EINVAL);
	p = front;
	p.sprung_kg = -1.0;
	ck_assert_int_eq(roadclass_set_plant(&rc, &p), -EINVAL);
	ck_assert_double_eq(rc.c_max_ns_m, 2500.0);
}
END_TEST

/*
 * A linear quarter car in the time domain (semi-implicit Euler at 10 kHz), white road
 * velocity of a class C road, the travel sampled at 500 Hz: with the plant at the damping that
 * acts, the estimate is the road's at both ends of the damper range and at two speeds. Without
 * the plant the same travel reads more than a class apart between the two dampings.
 */
START_TEST(test_estimate_quarter_car)
{
	static const double speed_m_s[] = { 4.0, 12.5 };
	const double g = 256e-6, fs = 500.0, dt = 1e-4;
	double c = _i % 2 ? front.c_max_ns_m : front.c_min_ns_m, v = speed_m_s[_i / 2];
	double zr = 0.0, zu = 0.0, vu = 0.0, zs = 0.0, vs = 0.0;
	struct cond_deriv d;
	struct roadclass rc, rc0;
	uint32_t seed = 11u + (uint32_t)_i;
	uint64_t t = 1000000;

	cond_deriv_init(&d, 50.0, fs, 0);
	roadclass_init(&rc, &d, fs, 7.0, 14.0, 20.0, 8.0, 6000);
	rc0 = rc;
	ck_assert_int_eq(roadclass_set_plant(&rc, &front), 0);
	roadclass_set_damping(&rc, c);
	double sigma = road_vel_sigma(g, v, 1.0 / dt);

	for (int k = 0; k < 10000 * 60; k++) {
		double fsusp = front.wheel_n_per_m * (zu - zs) + c * (vu - vs);
		double ft = front.tyre_n_per_m * (zr - zu);

		vu += (ft - fsusp) / front.unsprung_kg * dt;
		vs += fsusp / front.sprung_kg * dt;
		zu += vu * dt;
		zs += vs * dt;
		zr += sigma * uniform_unit(&seed) * dt;
		if (k % 20 == 19) {
			t += 2000;
			double s_mm = (zu - zs) * 1000.0;

			roadclass_push(&rc, s_mm, v * 3.6, t, false);
			roadclass_push(&rc0, s_mm, v * 3.6, t, false);
		}
	}
	double err = 0.5 * log2(rc.gd_m3 / g);

	ck_assert_msg(fabs(err) < 0.15, "c %g, %g m/s: %+.2f classes", c, v, err);
	ck_assert_uint_eq(rc.cls, roadclass_of(g));
	/* the uncorrected reading: the series share alone would be +-0.2 class; the damping
	 * makes the difference */
	double raw = 0.5 * log2(rc0.gd_m3 / g);

	if (_i % 2)
		ck_assert_msg(raw < -1.0, "c_max, %g m/s: uncorrected %+.2f", v, raw);
	else
		ck_assert_msg(raw < -0.3 && raw > -1.0, "c_min, %g m/s: uncorrected %+.2f", v, raw);
}
END_TEST

/*
 * A road's white travel velocity at 5.5 m/s (or speed_kph(k)), 500 Hz, tau_s 2: n samples into
 * rc, the receive time of sample k from rx_us(k), the travel plus extra_mm(k).
 */
struct ride {
	double (*extra_mm)(int k);
	double (*speed_kph)(int k);
	uint64_t (*rx_us)(int k);
	int lose_every; /* every lose_every-th sample is lost (0: none) */
	bool tell_lost; /* and the next one says so (the E2E counter jumped) */
};

static void ride_run(struct roadclass *rc, double g_m3, int n, const struct ride *r)
{
	const double fs = 500.0;
	double z = 0.0;
	uint32_t seed = 4711u;
	struct cond_deriv d;

	cond_deriv_init(&d, 50.0, fs, 40000);
	roadclass_init(rc, &d, fs, 7.0, 14.0, 2.0, 8.0, 40000);
	for (int k = 0; k < n; k++) {
		double kph = r && r->speed_kph ? r->speed_kph(k) : 5.5 * 3.6;

		z += road_vel_sigma(g_m3, kph / 3.6, fs) * uniform_unit(&seed) / fs * 1000.0;
		if (r && r->lose_every && k % r->lose_every == r->lose_every - 1)
			continue;
		bool lost = r && r->lose_every && r->tell_lost && k && k % r->lose_every == 0;

		roadclass_push(rc, z + (r && r->extra_mm ? r->extra_mm(k) : 0.0), kph,
			       r && r->rx_us ? r->rx_us(k) : 1000000 + 2000 * (uint64_t)k, lost);
	}
}

/* The sender stalls 30 ms (below the 40 ms gap), then sends its 15 samples 2 us apart. */
static uint64_t rx_burst(int k)
{
	return 1000000 + 30000 * (uint64_t)(k / 15) + 2 * (uint64_t)(k % 15);
}

/*
 * Bursts of consecutive samples after stalls read as the same road as the regular stream:
 * the estimator counts samples, not receive intervals (a derivative over the 2 us intervals
 * read class B as G and above).
 */
START_TEST(test_burst_timing)
{
	struct roadclass a, b;
	const struct ride burst = { .rx_us = rx_burst };

	ride_run(&a, 64e-6, 500 * 20, NULL);
	ride_run(&b, 64e-6, 500 * 20, &burst);
	ck_assert_uint_eq(a.cls, 1);
	ck_assert_uint_eq(b.cls, 1);
	ck_assert_double_eq_tol(b.gd_m3, a.gd_m3, 1e-9 * a.gd_m3);
	ck_assert_double_eq(b.held_s, 0.0);
	/* a gap of gap_us restarts: nothing averaged across it, the estimate kept */
	double q = b.q;

	roadclass_push(&b, 500.0, 20.0, b.clk.last_rx_us + 40000, false);
	ck_assert_double_eq(b.q, q);
}
END_TEST

/* The travel at 10 Hz, in the band, 0.3 mm: about class C at 5.5 m/s. */
static double extra_tone(int k)
{
	return 0.3 * sin(2.0 * M_PI * 10.0 * k / 500.0);
}

/*
 * Lost samples the sender's counter reports count the periods their receive interval holds:
 * with every 4th sample lost the estimate is the full stream's within a fifth of a class (the
 * band filters run per sample); taken as consecutive, the steps over two periods read rougher.
 */
START_TEST(test_lost_samples)
{
	struct roadclass full, told, untold;
	const struct ride r_full = { .extra_mm = extra_tone };
	const struct ride r_told = { .extra_mm = extra_tone, .lose_every = 4, .tell_lost = true };
	const struct ride r_untold = { .extra_mm = extra_tone, .lose_every = 4 };

	ride_run(&full, 1e-12, 500 * 20, &r_full);
	ride_run(&told, 1e-12, 500 * 20, &r_told);
	ride_run(&untold, 1e-12, 500 * 20, &r_untold);
	double e_told = 0.5 * log2(told.gd_m3 / full.gd_m3);
	double e_untold = 0.5 * log2(untold.gd_m3 / full.gd_m3);

	ck_assert_msg(fabs(e_told) < 0.2, "told %+.2f classes (%g)", e_told, full.gd_m3);
	ck_assert_msg(e_untold > 0.3, "untold %+.2f classes", e_untold);
	ck_assert_uint_eq(told.cls, full.cls);
}
END_TEST

/* A 60 mm bump, 0.1 s long, at 12 s; a 100 mm drop (a curb) at 16 s. */
static double extra_events(int k)
{
	double t = k / 500.0;

	if (t >= 12.0 && t < 12.1)
		return 60.0 * sin(M_PI * (t - 12.0) / 0.1);
	return t >= 16.0 ? -100.0 : 0.0;
}

/* The travel rings at 10 Hz, 20 mm, while the rider brakes from 10 to 13 s. */
static double extra_braking(int k)
{
	double t = k / 500.0;

	return t >= 10.0 && t < 13.0 ? 20.0 * sin(2.0 * M_PI * 10.0 * t) : 0.0;
}

/* 5.5 m/s; from 10 s down at 3 m/s^2 to 2.5 m/s, held for 1 s, back up at 3 m/s^2 by 13 s. */
static double speed_braking(int k)
{
	double t = k / 500.0, v = 5.5;

	if (t >= 10.0 && t < 11.0)
		v = 5.5 - 3.0 * (t - 10.0);
	else if (t >= 11.0 && t < 12.0)
		v = 2.5;
	else if (t >= 12.0 && t < 13.0)
		v = 2.5 + 3.0 * (t - 12.0);
	return v * 3.6;
}

/*
 * Discrete events do not raise the class: a bump and a curb are left out (counted), the
 * estimate stays within a tenth of a class of the same road without them; a braking's travel
 * is not averaged while the speed changes and for ROADCLASS_HOLD_S after.
 */
START_TEST(test_events_left_out)
{
	const struct ride ev = { .extra_mm = extra_events };
	const struct ride br = { .extra_mm = extra_braking, .speed_kph = speed_braking };
	struct roadclass plain, a, b;

	ride_run(&plain, 64e-6, 500 * 20, NULL);
	ride_run(&a, 64e-6, 500 * 20, &ev);
	ck_assert_uint_eq(a.cls, 1);
	ck_assert_uint_ge(a.n_events, 2);
	ck_assert_uint_eq(plain.n_events, 0);
	ck_assert_msg(fabs(0.5 * log2(a.gd_m3 / plain.gd_m3)) < 0.1, "%g for %g", a.gd_m3,
		      plain.gd_m3);
	ride_run(&b, 64e-6, 500 * 20, &br);
	ck_assert_uint_eq(b.cls, 1);
	/*
	 * from the rate's crossing (its 2 Hz filter lags) to ROADCLASS_HOLD_S after it falls back,
	 * less the middle of the second at a steady low speed
	 */
	ck_assert_msg(b.held_s > 2.8 && b.held_s < 3.0 + ROADCLASS_HOLD_S, "held %g s", b.held_s);
	ck_assert_msg(fabs(0.5 * log2(b.gd_m3 / plain.gd_m3)) < 0.15, "%g for %g", b.gd_m3,
		      plain.gd_m3);
}
END_TEST

#define CHANGE_N (500 * 30)

/*
 * Class B for 10 s, D for 10 s, B for 10 s at 5.5 m/s, 500 Hz, tau_s 2: the class after each
 * sample into cls_at[CHANGE_N].
 */
static void change_ride(uint8_t *cls_at, uint32_t seed)
{
	const double fs = 500.0, v = 5.5;
	struct cond_deriv d;
	struct roadclass rc;
	double z = 0.0;
	uint64_t t = 1000000;

	cond_deriv_init(&d, 50.0, fs, 40000);
	roadclass_init(&rc, &d, fs, 7.0, 14.0, 2.0, 8.0, 40000);
	for (int k = 0; k < CHANGE_N; k++, t += 2000) {
		double g = k >= 500 * 10 && k < 500 * 20 ? 1024e-6 : 64e-6;

		z += road_vel_sigma(g, v, fs) * uniform_unit(&seed) / fs * 1000.0;
		roadclass_push(&rc, z, v * 3.6, t, false);
		cls_at[k] = rc.cls;
	}
}

/*
 * A change of road is not an event: from class B to D and back to B, the estimate follows
 * within 2 tau_s (the window) each way.
 */
START_TEST(test_road_change_followed)
{
	static uint8_t cls[CHANGE_N];

	change_ride(cls, 99u);
	for (int k = 0; k < CHANGE_N; k++) {
		if (k == 500 * 10 - 1 || k == 500 * 20 - 1 || k == 500 * 30 - 1)
			ck_assert_uint_eq(cls[k], k < 500 * 15 || k > 500 * 25 ? 1 : 3);
		if (k == 500 * 14 - 1)
			ck_assert_uint_eq(cls[k], 3);
		if (k == 500 * 24 - 1)
			ck_assert_uint_eq(cls[k], 1);
	}
}
END_TEST

/*
 * A smoother road is believed at once: from class D to B the estimate reads B from the second
 * clean block of B (an event only raises the travel's energy, so two blocks a class below the
 * median can only be road), where the median would need half the window (2 tau_s); a rougher
 * road is not believed from two blocks (they could be an event) and takes over with the median.
 */
START_TEST(test_smoother_road_quick)
{
	static uint8_t cls[CHANGE_N];

	change_ride(cls, 1234u);
	/* two blocks (1 s) into the rougher road: still B */
	ck_assert_uint_eq(cls[500 * 11 - 1], 1);
	ck_assert_uint_eq(cls[500 * 19 - 1], 3);
	/* 1.5 s into the smoother road: B, with D holding the window's median */
	ck_assert_uint_eq(cls[500 * 21 + 250 - 1], 1);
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
	tcase_add_loop_test(tc, test_estimate_white_velocity, 0, 9);
	tcase_add_test(tc, test_plant_gain);
	tcase_add_loop_test(tc, test_estimate_quarter_car, 0, 4);
	tcase_add_test(tc, test_burst_timing);
	tcase_add_test(tc, test_lost_samples);
	tcase_add_test(tc, test_events_left_out);
	tcase_add_test(tc, test_road_change_followed);
	tcase_add_test(tc, test_smoother_road_quick);
	suite_add_tcase(s, tc);
	tc = tcase_create("failsafe");
	tcase_add_test(tc, test_failsafe_paths);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(roadclass_suite)
