/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/cond: the filters' step and frequency responses, measured by running them,
 * against the figures docs/control.md documents (stroke derivative at 500 Hz with a 50 Hz
 * cutoff: 5.35 ms delay, -3.15 dB at 50 Hz, -16.1 dB white-noise gain against the raw
 * difference; vehicle acceleration at 50 Hz with 2 Hz; body velocity drift removal).
 */
#include "core/cond.h"

#include "tests/unit/check_main.h"
#include <math.h>
#include <stdlib.h>

#define FS   500.0
#define T_US 2000u

/* Run a sine of amplitude a at f_hz through a fresh derivative filter; the steady-state output
 * amplitude and its delay behind the ideal derivative (a cosine), from a least-squares fit. */
static void deriv_sine(double f_hz, double *ret_gain, double *ret_delay_s)
{
	struct cond_deriv d;
	double a = 1.0, w = 2.0 * M_PI * f_hz;
	double sc = 0.0, ss = 0.0, cc = 0.0, sn = 0.0, nn = 0.0;
	uint64_t t = 1000000;
	int settle = (int)(FS * 1.0), n = (int)(FS * 4.0);

	cond_deriv_init(&d, 50.0, FS, 0);
	for (int k = 0; k < settle + n; k++, t += T_US) {
		double s = (double)t * 1e-6;
		double y = cond_deriv_push(&d, a * sin(w * s), t);

		if (k < settle)
			continue;
		/* y ~ A cos(w s) + B sin(w s) */
		cc += cos(w * s) * cos(w * s);
		ss += sin(w * s) * sin(w * s);
		sc += sin(w * s) * cos(w * s);
		sn += y * cos(w * s);
		nn += y * sin(w * s);
	}
	double det = cc * ss - sc * sc;
	double A = (sn * ss - nn * sc) / det, B = (nn * cc - sn * sc) / det;
	double amp = sqrt(A * A + B * B), ph = atan2(B, A); /* y = amp cos(w s - ph) */

	*ret_gain = amp / (a * w);
	*ret_delay_s = ph / w;
}

static const struct {
	double f_hz, gain, delay_ms;
} deriv_vec[] = {
	/* the documented table (docs/control.md) */
	{ 1.0, 1.0000, 5.353 },	  { 5.0, 0.9998, 5.367 },  { 10.0, 0.9986, 5.411 },
	{ 20.0, 0.9862, 5.574 },  { 30.0, 0.9398, 5.789 }, { 50.0, 0.6955, 6.000 },
	{ 100.0, 0.1835, 4.935 },
};

START_TEST(test_deriv_frequency_response)
{
	struct cond_deriv d;
	double g, dl;

	cond_deriv_init(&d, 50.0, FS, 0);
	deriv_sine(deriv_vec[_i].f_hz, &g, &dl);
	/* measured = documented, and the analytic response agrees */
	ck_assert_double_eq_tol(g, deriv_vec[_i].gain, 2e-4 + 1e-3 * deriv_vec[_i].gain);
	ck_assert_double_eq_tol(cond_deriv_rel_mag(&d, deriv_vec[_i].f_hz, FS), deriv_vec[_i].gain,
				1e-4);
	ck_assert_double_eq_tol(dl * 1e3, deriv_vec[_i].delay_ms, 0.01);
}
END_TEST

START_TEST(test_deriv_stopband)
{
	struct cond_deriv d;

	cond_deriv_init(&d, 50.0, FS, 0);
	ck_assert_double_eq_tol(20.0 * log10(cond_deriv_rel_mag(&d, 50.0, FS)), -3.15, 0.01);
	ck_assert_double_lt(20.0 * log10(cond_deriv_rel_mag(&d, 150.0, FS)), -26.0);
	ck_assert_double_lt(20.0 * log10(cond_deriv_rel_mag(&d, 200.0, FS)), -41.0);
	/* the low-pass alone is -3.01 dB at its cutoff (pre-warped bilinear Butterworth) */
	ck_assert_double_eq_tol(cond_biquad_mag(&d.lp, 50.0, FS), M_SQRT1_2, 1e-9);
	ck_assert_double_eq_tol(cond_biquad_mag(&d.lp, 0.0, FS), 1.0, 1e-12);
}
END_TEST

/* A velocity step (a ramp of the position): 90 % after 10 ms, 5.0 % overshoot at 14 ms, within
 * 1 % after 22 ms. */
START_TEST(test_deriv_ramp_step)
{
	struct cond_deriv d;
	uint64_t t = 1000000;
	double peak = 0.0;
	int t90 = -1, tpk = -1, tset = -1;

	cond_deriv_init(&d, 50.0, FS, 0);
	cond_deriv_push(&d, 0.0, t);
	for (int k = 1; k < 200; k++) {
		t += T_US;
		double y = cond_deriv_push(&d, 2.0 * k, t) / 1000.0; /* 1000 mm/s */

		if (y > peak) {
			peak = y;
			tpk = k * 2;
		}
		if (t90 < 0 && y >= 0.9)
			t90 = k * 2;
		if (fabs(y - 1.0) > 0.01)
			tset = (k + 1) * 2;
	}
	ck_assert_int_eq(t90, 10);
	ck_assert_int_eq(tpk, 14);
	ck_assert_double_eq_tol(peak - 1.0, 0.0498, 0.0005);
	ck_assert_int_eq(tset, 22);
	/* and it settles exactly on the slope */
	ck_assert_double_eq_tol(d.rate, 1000.0, 1e-6);
}
END_TEST

/* White position noise: the output RMS is 110.35/s x the input RMS (raw difference: 707/s). */
START_TEST(test_deriv_noise_rejection)
{
	struct cond_deriv d;
	uint32_t seed = 1;
	uint64_t t = 1000000;
	double sx = 0.0, sy = 0.0;
	int n = 200000;

	cond_deriv_init(&d, 50.0, FS, 0);
	for (int k = 0; k < n; k++, t += T_US) {
		seed = seed * 1664525u + 1013904223u;
		double x = (seed / 4294967296.0 - 0.5) * sqrt(12.0); /* unit variance */
		double y = cond_deriv_push(&d, x, t);

		if (k > 1000) {
			sx += x * x;
			sy += y * y;
		}
	}
	double ratio = sqrt(sy / sx);

	ck_assert_double_eq_tol(ratio, 110.35, 110.35 * 0.02);
	ck_assert_double_eq_tol(20.0 * log10(ratio / (M_SQRT2 * FS)), -16.1, 0.2);
}
END_TEST

START_TEST(test_deriv_jitter_and_gap)
{
	struct cond_deriv d;
	uint64_t t = 1000000;

	cond_deriv_init(&d, 50.0, FS, 6000);
	/* a ramp of 500 mm/s with +-400 us jitter: the real interval keeps the slope right */
	for (int k = 0; k < 300; k++) {
		uint64_t tj = t + (k % 3 == 0 ? 400 : (k % 3 == 1 ? 0 : 1600)) - 400;

		cond_deriv_push(&d, 500.0 * (double)(tj - 1000000) * 1e-6, tj);
		t += T_US;
	}
	ck_assert_double_eq_tol(d.rate, 500.0, 500.0 * 0.1);
	/* a gap of the reset length restarts the filter at rate 0 */
	double r = cond_deriv_push(&d, 100.0, t + 6000);
	ck_assert_double_eq(r, 0.0);
	ck_assert_uint_eq(d.n_resets, 1);
	/* time not advancing restarts it too (never divides by zero) */
	r = cond_deriv_push(&d, 5.0, t + 6000);
	ck_assert_double_eq(r, 0.0);
}
END_TEST

/* Vehicle acceleration: 2 Hz at 50 Hz: 122 ms delay at low frequency, -26.6 dB noise gain. */
START_TEST(test_accel_filter)
{
	struct cond_deriv a;
	uint64_t t = 1000000;

	cond_deriv_init(&a, 2.0, 50.0, 0);
	/* 36 km/h falling at 4.9 m/s^2 (17.64 km/h/s) */
	for (int k = 0; k < 100; k++, t += 20000)
		cond_deriv_push(&a, 36.0 - 17.64 * k * 0.02, t);
	ck_assert_double_eq_tol(a.rate / 3.6, -4.9, 1e-6);
	ck_assert_double_eq_tol(cond_deriv_rel_mag(&a, 0.8, 50.0), 0.9872, 1e-4);
	double ph = cond_biquad_phase(&a.lp, 0.2, 50.0) - M_PI * 0.2 / 50.0;
	ck_assert_double_eq_tol(-ph / (2 * M_PI * 0.2) * 1e3, 122.3, 0.1);
}
END_TEST

START_TEST(test_hp1)
{
	struct cond_hp1 h;

	cond_hp1_init(&h, 3.0, FS);
	ck_assert_double_eq_tol(cond_hp1_mag(&h, 3.0, FS), M_SQRT1_2, 0.01);
	ck_assert_double_lt(cond_hp1_mag(&h, 0.1, FS), 0.04);
	ck_assert_double_gt(cond_hp1_mag(&h, 50.0, FS), 0.97);
	/* a constant input decays to zero */
	double y = 0.0;
	for (int k = 0; k < 2000; k++)
		y = cond_hp1_run(&h, 5.0);
	ck_assert_double_eq_tol(y, 0.0, 1e-9);
}
END_TEST

/* Body velocity: gravity and bias give no velocity; a 3 Hz motion is integrated within 1 %. */
START_TEST(test_bodyvel)
{
	struct cond_bodyvel b;
	uint64_t t = 1000000;
	double w = 2.0 * M_PI * 3.0, vmax = 0.0, v = 0.0;

	cond_bodyvel_init(&b, 0.3, 6000);
	for (int k = 0; k < 500 * 30; k++, t += T_US)
		v = cond_bodyvel_push(&b, 9.81 + 0.3, t);
	ck_assert_double_eq_tol(v, 0.0, 1e-6);
	ck_assert_double_eq_tol(b.bias, 10.11, 1e-6);
	/* a(t) = A w cos(w t) -> v = A sin(w t), A = 0.1 m/s; gain w^2/(w^2+wc^2) = 0.990 */
	for (int k = 0; k < 500 * 30; k++, t += T_US) {
		double s = (double)t * 1e-6;

		v = cond_bodyvel_push(&b, 9.81 + 0.3 + 0.1 * w * cos(w * s), t);
		if (k > 500 * 20 && fabs(v) > vmax)
			vmax = fabs(v);
	}
	double wc = 2.0 * M_PI * 0.3;
	ck_assert_double_eq_tol(vmax, 0.1 * w * w / (w * w + wc * wc), 0.002);
	/* a gap restarts it at rest */
	ck_assert_double_eq(cond_bodyvel_push(&b, 3.0, t + 10000), 0.0);
}
END_TEST

/*
 * The sample clock: one period per consecutive sample whatever the receive interval (jitter,
 * a burst 2 us apart), the periods the interval holds (2 at least) after an E2E counter jump,
 * the receive interval itself at the first sample and across a gap; an old sample is refused.
 */
START_TEST(test_clock)
{
	struct cond_clock k;
	bool gap = false;

	cond_clock_init(&k, 2000, 40000);
	ck_assert_uint_eq(cond_clock_tick(&k, 1000000, false, &gap), 2000);
	ck_assert(gap);
	ck_assert_uint_eq(cond_clock_tick(&k, 1002100, false, &gap), 4000);
	ck_assert(!gap);
	ck_assert_uint_eq(cond_clock_tick(&k, 1002102, false, &gap), 6000);
	ck_assert_uint_eq(cond_clock_tick(&k, 1032102, false, &gap), 8000);
	ck_assert(!gap);
	/* at or before the last receive time: refused, the clock unchanged */
	ck_assert_uint_eq(cond_clock_tick(&k, 1032102, false, &gap), 0);
	ck_assert_uint_eq(cond_clock_tick(&k, 1000000, false, NULL), 0);
	ck_assert_uint_eq(k.t_us, 8000);
	/* lost: 6.1 ms hold 3 periods; 0.5 ms after a jump still 2 */
	ck_assert_uint_eq(cond_clock_tick(&k, 1038202, true, &gap), 14000);
	ck_assert(!gap);
	ck_assert_uint_eq(cond_clock_tick(&k, 1038702, true, NULL), 18000);
	/* a gap: the receive interval, so that a derivative with the same reset gap restarts */
	ck_assert_uint_eq(cond_clock_tick(&k, 1078702, false, &gap), 58000);
	ck_assert(gap);
	ck_assert_uint_eq(k.n_gaps, 1);
	/* gap_us 0: no interval is a gap */
	cond_clock_init(&k, 5000, 0);
	ck_assert_uint_eq(cond_clock_tick(&k, 10, false, NULL), 5000);
	ck_assert_uint_eq(cond_clock_tick(&k, 9000000, false, &gap), 10000);
	ck_assert(!gap);
}
END_TEST

/* A derivative on the sample clock reads a burst of consecutive samples at the sender's rate. */
START_TEST(test_clock_deriv_burst)
{
	struct cond_clock k;
	struct cond_deriv d;
	double rate = 0.0;
	uint64_t rx = 1000000;

	cond_clock_init(&k, 2000, 40000);
	cond_deriv_init(&d, 50.0, 500.0, 40000);
	/* 1 mm per sample = 500 mm/s; every 10th sample after a 20 ms stall, the rest 2 us apart */
	for (int n = 0; n < 500; n++) {
		rx += n % 10 ? 2 : 20000;
		rate = cond_deriv_push(&d, n * 1.0, cond_clock_tick(&k, rx, false, NULL));
	}
	ck_assert_double_eq_tol(rate, 500.0, 1.0);
	ck_assert_uint_eq(d.n_resets, 0);
}
END_TEST

/*
 * The swing: the range of the samples of the current block and the one before it together; a
 * block skipped (a gap) drops the one before; 2 blocks after the current one began with no
 * sample, it is 0.
 */
START_TEST(test_swing)
{
	struct cond_swing w;

	cond_swing_init(&w, 200000); /* blocks of 100 ms */
	ck_assert_double_eq(cond_swing_pp(&w, 1000000), 0.0);
	cond_swing_push(&w, 1.0, 1000000);
	ck_assert_double_eq(cond_swing_pp(&w, 1000000), 0.0);
	cond_swing_push(&w, 3.0, 1050000);
	cond_swing_push(&w, 2.5, 1099999);
	ck_assert_double_eq(cond_swing_pp(&w, 1099999), 2.0);
	/* a new block at 1.1 s: the range of the one before stays in */
	cond_swing_push(&w, 2.0, 1100000);
	ck_assert_double_eq(cond_swing_pp(&w, 1100000), 2.0);
	cond_swing_push(&w, 2.2, 1150000);
	ck_assert_double_eq(cond_swing_pp(&w, 1150000), 2.0);
	/* the next block: only 2.0..2.2 of the last one stays */
	cond_swing_push(&w, 2.1, 1200000);
	ck_assert_double_eq_tol(cond_swing_pp(&w, 1200000), 0.2, 1e-12);
	cond_swing_push(&w, 2.1, 1250000);
	ck_assert_double_eq_tol(cond_swing_pp(&w, 1250000), 0.2, 1e-12);
	/* no samples: the current block (2.1 only, from 1.2 s) counts until 1.4 s */
	ck_assert_double_eq_tol(cond_swing_pp(&w, 1399999), 0.2, 1e-12);
	ck_assert_double_eq(cond_swing_pp(&w, 1400000), 0.0);
	/* after a gap of more than a block the block before is not carried over */
	cond_swing_push(&w, 9.0, 1500000);
	ck_assert_double_eq(cond_swing_pp(&w, 1500000), 0.0);
	cond_swing_push(&w, 8.0, 1510000);
	ck_assert_double_eq(cond_swing_pp(&w, 1510000), 1.0);
	/* a swing split over two blocks (8..9 in one, 9..10 in the next) reads whole: 2, not the
	 * larger of the two blocks' ranges, 1 */
	cond_swing_push(&w, 10.0, 1600000);
	ck_assert_double_eq(cond_swing_pp(&w, 1600000), 2.0);
	/* and so does one that a block holds only part of: a rise 0 -> 10 over 120 ms, sampled
	 * each 40 ms, the block boundary in the middle of it */
	cond_swing_init(&w, 200000);
	for (int k = 0; k <= 3; k++)
		cond_swing_push(&w, k * 10.0 / 3.0, 2060000 + (uint64_t)k * 40000);
	ck_assert_double_eq_tol(cond_swing_pp(&w, 2180000), 10.0, 1e-12);
}
END_TEST

static Suite *cond_suite(void)
{
	Suite *s = suite_create("cond");
	TCase *tc = tcase_create("deriv");

	tcase_add_loop_test(tc, test_deriv_frequency_response, 0,
			    sizeof(deriv_vec) / sizeof(deriv_vec[0]));
	tcase_add_test(tc, test_deriv_stopband);
	tcase_add_test(tc, test_deriv_ramp_step);
	tcase_add_test(tc, test_deriv_noise_rejection);
	tcase_add_test(tc, test_deriv_jitter_and_gap);
	tcase_add_test(tc, test_clock);
	tcase_add_test(tc, test_clock_deriv_burst);
	tcase_add_test(tc, test_accel_filter);
	suite_add_tcase(s, tc);
	tc = tcase_create("other");
	tcase_add_test(tc, test_hp1);
	tcase_add_test(tc, test_bodyvel);
	tcase_add_test(tc, test_swing);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(cond_suite)
