/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of adv/sag: Race Tech arithmetic, targets, advice for each spring kind
 * (preload, pressure, hydraulic preload, spring swap), the automatic estimator and the
 * guided L1/L2/L3 procedure including its aborts.
 */
#include "adv/sag.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MM 0.001

static struct sag_setup coil_setup(double rate_n_per_mm, double preload_mm, double adj_max_mm)
{
	struct sag_setup s = {
		.model = { .kind = SPRING_KIND_COIL,
			   .coil = { rate_n_per_mm * 1000.0, preload_mm * MM },
			   .lr = { .kind = SPRING_LR_CONST, .ratio = 1.0 },
			   .wheel_travel_m = 80 * MM },
		.adj = { .min = 0.0, .max = adj_max_mm * MM, .per_turn_m = 1 * MM },
		.n_springs = 4,
		.spring_rates_n_per_m = { 60e3, 70e3, 80e3, 40e3 },
	};
	return s;
}

START_TEST(test_race_tech_example)
{
	struct sag_targets t = sag_targets_default();
	double sag = sag_race_tech(510, 488, 492);

	ck_assert_double_eq_tol(sag, 20.0, 1e-12);
	ck_assert_double_eq_tol(100.0 * sag / 80.0, 25.0, 1e-12);
	ck_assert_int_eq(
		sag_classify(25.0, t.rider_pct[SAG_STYLE_STREET], t.swap_lo_pct, t.swap_hi_pct),
		SAG_VERDICT_IN_BAND);
	ck_assert_int_eq(
		sag_classify(25.0, t.rider_pct[SAG_STYLE_RACE], t.swap_lo_pct, t.swap_hi_pct),
		SAG_VERDICT_REDUCE_PRELOAD);
	ck_assert_int_eq(
		sag_classify(19.9, t.rider_pct[SAG_STYLE_STREET], t.swap_lo_pct, t.swap_hi_pct),
		SAG_VERDICT_SPRING_TOO_STIFF);
	ck_assert_int_eq(
		sag_classify(35.1, t.rider_pct[SAG_STYLE_STREET], t.swap_lo_pct, t.swap_hi_pct),
		SAG_VERDICT_SPRING_TOO_SOFT);
	ck_assert_int_eq(
		sag_classify(32.0, t.rider_pct[SAG_STYLE_STREET], t.swap_lo_pct, t.swap_hi_pct),
		SAG_VERDICT_ADD_PRELOAD);
}
END_TEST

START_TEST(test_targets)
{
	struct sag_targets t = sag_targets_default();
	enum sag_style st;
	char msg[96];

	ck_assert_int_eq(sag_targets_check(&t, msg, sizeof(msg)), 0);
	ck_assert_double_eq(t.rider_pct[SAG_STYLE_RACE].lo, 30.0);
	ck_assert_double_eq(t.rider_pct[SAG_STYLE_HEAVY].hi, 25.0);
	ck_assert_double_eq(t.free_pct.hi, 15.0);
	ck_assert_double_eq(t.ride_freq_hz.lo, 2.5);
	t.rider_pct[SAG_STYLE_RACE].hi = 29.0;
	ck_assert_int_eq(sag_targets_check(&t, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "rider_pct.race.hi: 29 must be above the low end and in range");
	ck_assert_int_eq(sag_style_parse("race", &st), 0);
	ck_assert_int_eq(st, SAG_STYLE_RACE);
	ck_assert_int_eq(sag_style_parse("offroad", &st), 0);
	ck_assert_int_eq(st, SAG_STYLE_HEAVY);
	ck_assert_int_eq(sag_style_parse("comfy", &st), -EINVAL);
	ck_assert_str_eq(sag_style_name(SAG_STYLE_STREET), "street");
}
END_TEST

START_TEST(test_swap_not_preload_40pct)
{
	/* seed 000: 40 % sag on 50 N/mm, no preload, constant leverage */
	struct sag_setup s = coil_setup(50, 0, 15);
	struct sag_targets t = sag_targets_default();
	struct sag_advice a;

	ck_assert_int_eq(sag_setup_check(&s, NULL, 0), 0);
	{
		char msg[96];
		struct sag_setup bad = s;

		bad.spring_rates_n_per_m[2] = 0.0;
		ck_assert_int_eq(sag_setup_check(&bad, msg, sizeof(msg)), -EINVAL);
		ck_assert_str_eq(msg, "spring_rates_n_per_m[2]: 0 must be > 0 and <= 1e8");
	}
	/* sag scales as 1/k: 80 N/mm brings 40 % to 25 % */
	ck_assert_double_eq_tol(sag_rate_needed_n_per_m(&s.model, 32 * MM, 20 * MM), 80e3, 1e-3);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 32 * MM, &a), 0);
	ck_assert_double_eq_tol(a.sag_pct, 40.0, 1e-9);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_SOFT);
	/* even though 10 mm of preload would reach the band middle, it is a swap */
	ck_assert(a.adj_in_range);
	ck_assert_double_eq_tol(a.adj_new / MM, 10.0, 1e-6);
	/* to the street middle, 27.5 %: 50 * 40 / 27.5 */
	ck_assert_double_eq_tol(a.rate_needed_n_per_m, 50e3 * 40.0 / 27.5, 1e-3);
	ck_assert_double_eq_tol(a.nearest_rate_n_per_m, 70e3, 1e-9);
	ck_assert_double_eq_tol(a.nearest_sag_pct, 40.0 * 50.0 / 70.0, 1e-3);
	/* then trimmed with preload: 1600 N / 70 N/mm - 22 mm */
	ck_assert_double_eq_tol(a.nearest_adj / MM, 1600.0 / 70.0 - 22.0, 1e-4);
	/* sprung load from sag: 50 N/mm * 32 mm */
	ck_assert_double_eq_tol(a.load_n, 1600.0, 1e-9);
	ck_assert_double_eq_tol(a.mass_kg, 1600.0 / 9.81, 1e-9);
	ck_assert_double_eq_tol(a.ride_freq_hz, sqrt(9.81 / 0.032) / (2 * M_PI), 1e-9);
	ck_assert(a.freq_in_band);
}
END_TEST

START_TEST(test_preload_change)
{
	struct sag_setup s = coil_setup(50, 5, 15);
	struct sag_targets t = sag_targets_default();
	struct sag_advice a;

	/* 33 %: load 50*(5+26.4) = 1570 N; to 22 mm needs 31.4 - 22 = 9.4 mm of preload */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 26.4 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_ADD_PRELOAD);
	ck_assert_int_eq(a.adj_unit, SPRING_ADJ_PRELOAD_M);
	ck_assert_double_eq_tol(a.adj_new / MM, 9.4, 1e-6);
	ck_assert_double_eq_tol(a.adj_delta / MM, 4.4, 1e-6);
	ck_assert_double_eq_tol(a.turns, 4.4, 1e-6);
	ck_assert(isnan(a.rate_needed_n_per_m));
	/* the same with only 8 mm of adjuster: a swap to a stiffer spring */
	s.adj.max = 8 * MM;
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 26.4 * MM, &a), 0);
	ck_assert(!a.adj_in_range);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_SOFT);
	/* k' (5 + 22) = 1570 */
	ck_assert_double_eq_tol(a.rate_needed_n_per_m, 1570.0 / 27.0 * 1000.0, 1e-3);
	ck_assert_double_eq_tol(a.nearest_rate_n_per_m, 60e3, 1e-9);
	/* 22 %: reduce preload by 4.4 mm */
	s.adj.max = 15 * MM;
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 17.6 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_REDUCE_PRELOAD);
	ck_assert_double_eq_tol(a.adj_delta / MM, -4.4, 1e-6);
	/* 27 %: in band, still tells the way to the middle */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 21.6 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_IN_BAND);
	ck_assert_double_eq_tol(a.adj_delta / MM, -0.4, 1e-6);
	/* 18 %: too stiff, swap softer */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 14.4 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_STIFF);
	ck_assert_double_eq_tol(a.rate_needed_n_per_m, 50e3 * 19.4 / 27.0, 1e-3);
	ck_assert_double_eq_tol(a.nearest_rate_n_per_m, 40e3, 1e-9);
	/* the swap limits: 34.9 % is still preload, 35.1 % a swap; 20.1 % preload, 19.9 % a swap */
	s.adj.max = 30 * MM;
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.349 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_ADD_PRELOAD);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.351 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_SOFT);
	s.adj.min = -30 * MM; /* a model with room to reduce: only the limit decides */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.201 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_REDUCE_PRELOAD);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.199 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_STIFF);
	s.adj.min = 0;
	s.adj.max = 15 * MM;
	/* band edges: 25.0 and 30.0 % are in the band */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.2501 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_IN_BAND);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.2999 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_IN_BAND);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.3001 * 80 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_ADD_PRELOAD);
	/* bad input */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 0.0, &a), -EINVAL);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 80 * MM, &a), -EINVAL);
	ck_assert_int_eq(sag_advise(&s, &t, (enum sag_style)7, 20 * MM, &a), -EINVAL);
}
END_TEST

START_TEST(test_air_pressure)
{
	struct sag_setup s = {
		.model = { .kind = SPRING_KIND_AIR,
			   .air = { 800e3, 150e-6, 8e-4, 1.0, SPRING_ATMOS_PA },
			   .lr = { .kind = SPRING_LR_CONST, .ratio = 1.0 },
			   .wheel_travel_m = 80 * MM },
		.adj = { .min = 300e3, .max = 1500e3 },
	};
	struct sag_targets t = sag_targets_default();
	struct sag_advice a;
	double load, want;

	ck_assert_int_eq(sag_setup_check(&s, NULL, 0), 0);
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 28 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_ADD_PRELOAD);
	ck_assert_int_eq(a.adj_unit, SPRING_ADJ_PRESSURE_PA);
	/* Boyle: (p0abs V0 / (V0 - A s) - atm) A = load at s = 22 mm */
	load = ((800e3 + SPRING_ATMOS_PA) * 150e-6 / (150e-6 - 8e-4 * 0.028) - SPRING_ATMOS_PA) *
	       8e-4;
	ck_assert_double_eq_tol(a.load_n, load, 1e-6);
	want = (load / 8e-4 + SPRING_ATMOS_PA) * (150e-6 - 8e-4 * 0.022) / 150e-6 - SPRING_ATMOS_PA;
	ck_assert_double_eq_tol(a.adj_new, want, 1.0);
	ck_assert(a.adj_new > 800e3);
	/* out of the pump range: no swap for air, out of range */
	s.adj.max = 820e3;
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 28 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_OUT_OF_RANGE);
}
END_TEST

START_TEST(test_hydro_preload)
{
	/* coil 60 N/mm, no coil preload, gas 30 N/mm: series 20 N/mm; 1.2 kN hydraulic preload */
	struct sag_setup s = {
		.model = { .kind = SPRING_KIND_HYDRO,
			   .hydro = { 60e3, 0.0, 30e3, 1200.0 },
			   .lr = { .kind = SPRING_LR_CONST, .ratio = 1.0 },
			   .wheel_travel_m = 100 * MM },
		.adj = { .min = 500.0, .max = 3000.0 },
	};
	struct sag_targets t = sag_targets_default();
	struct sag_advice a;
	double kc = 60e3, ks = 20e3, load, want, target = 0.0275;

	/* knee at 20 mm; sag 40 mm is above it: 1200 + 20 N/mm * 20 mm = 1600 N */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 40 * MM, &a), 0);
	load = 1200.0 + ks * 0.020;
	ck_assert_double_eq_tol(a.load_n, load, 1e-9);
	ck_assert_int_eq(a.adj_unit, SPRING_ADJ_HYD_PRELOAD_N);
	/* Fp' (1 - ks/kc) + ks t = load */
	want = (load - ks * target) / (1.0 - ks / kc);
	ck_assert_double_eq_tol(a.adj_new, want, 1e-3);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_SPRING_TOO_SOFT); /* 40 % > 35 % */
	/* 32 %: preload change */
	ck_assert_int_eq(sag_advise(&s, &t, SAG_STYLE_STREET, 32 * MM, &a), 0);
	ck_assert_int_eq(a.verdict, SAG_VERDICT_ADD_PRELOAD);
	load = 1200.0 + ks * 0.012;
	ck_assert_double_eq_tol(a.adj_new, (load - ks * target) / (1.0 - ks / kc), 1e-3);
	/* the wheel rate at sag is the soft series rate, as the paper describes */
	ck_assert_double_eq_tol(a.wheel_rate_n_per_m, ks, 1e-9);
}
END_TEST

/* Estimator: feed a sequence of (duration, travel ramp) at 100 Hz. */
struct est_run {
	struct sag_est e;
	struct sag_est_params p;
	uint64_t t_us;
	double x_m;
};

static void run_to(struct est_run *r, double x_to_m, double dur_s, double speed_kph)
{
	int n = (int)(dur_s * 100.0 + 0.5), i;
	double dx = (x_to_m - r->x_m) / (n > 0 ? n : 1);

	for (i = 0; i < n; i++) {
		r->x_m += dx;
		r->t_us += 10000;
		sag_est_feed(&r->e, &r->p, r->t_us, r->x_m, dx * 100.0, speed_kph, false, 0.0);
	}
}

START_TEST(test_estimator_standstill)
{
	struct est_run r = { .p = sag_est_params_default(), .x_m = 0.0 };
	struct sag_estimate st;
	int k;

	sag_est_init(&r.e, 80 * MM);
	/* free: the scooter alone settles at 8 mm coming down */
	run_to(&r, 8 * MM, 0.2, 0);
	run_to(&r, 8 * MM, 1.0, 0);
	st = sag_est_free(&r.e, &r.p);
	ck_assert(st.valid);
	ck_assert_double_eq_tol(st.sag_m / MM, 8.0, 1e-6);
	ck_assert_double_eq_tol(st.confidence, 0.5 * 1.0 / 6.0, 1e-9);
	ck_assert(!sag_est_rider_standstill(&r.e, &r.p).valid);
	/* rider on: 19 mm from extension, pushed down and back to 21 mm from compression */
	for (k = 0; k < 3; k++) {
		run_to(&r, 10 * MM, 0.1, 0);
		run_to(&r, 19 * MM, 0.1, 0);
		run_to(&r, 19 * MM, 0.8, 0);
		run_to(&r, 30 * MM, 0.2, 0);
		run_to(&r, 21 * MM, 0.2, 0);
		run_to(&r, 21 * MM, 0.8, 0);
		if (k == 0) {
			st = sag_est_rider_standstill(&r.e, &r.p);
			ck_assert_uint_eq(st.n, 2);
			ck_assert_double_eq_tol(st.confidence, 2.0 / 6.0, 1e-9);
		}
	}
	st = sag_est_rider_standstill(&r.e, &r.p);
	ck_assert(st.valid);
	ck_assert_uint_eq(st.n, 6);
	ck_assert_double_eq_tol(st.sag_m / MM, 20.0, 1e-6);
	ck_assert_double_eq_tol(st.hysteresis_m / MM, 2.0, 1e-6);
	ck_assert_double_eq_tol(st.confidence, 1.0, 1e-9);
	/* a settle too short (0.3 s) is not recorded */
	run_to(&r, 40 * MM, 0.2, 0);
	run_to(&r, 40 * MM, 0.3, 0);
	run_to(&r, 20 * MM, 0.2, 0);
	ck_assert_uint_eq(sag_est_rider_standstill(&r.e, &r.p).n, 6);
	/* spread lowers confidence: one settle at 26 mm from compression */
	run_to(&r, 26 * MM, 0.2, 0);
	run_to(&r, 26 * MM, 0.8, 0);
	st = sag_est_rider_standstill(&r.e, &r.p);
	ck_assert_uint_eq(st.n, 7);
	ck_assert(st.confidence < 0.9 && st.confidence > 0.0);
}
END_TEST

START_TEST(test_estimator_riding)
{
	struct sag_est e;
	struct sag_est_params p = sag_est_params_default();
	struct sag_estimate st;
	uint64_t t = 0;
	int i;

	sag_est_init(&e, 80 * MM);
	/* smooth road: 22 mm +- 1 mm at 20 km/h for 10 s -> 5 blocks */
	for (i = 0; i < 1000; i++) {
		t += 10000;
		double x = 0.022 + 0.001 * sin(i * 0.7);
		sag_est_feed(&e, &p, t, x, 0.0, 20.0, false, 0.2);
	}
	st = sag_est_riding(&e, &p);
	ck_assert(st.valid);
	ck_assert_uint_ge(st.n, 4);
	ck_assert_double_eq_tol(st.sag_m / MM, 22.0, 0.1);
	/* rough road (std > 3 mm), braking and slow rolling add nothing */
	t += 10000;
	sag_est_feed(&e, &p, t, 0.022, 0.0, 5.0, false, 0.0);
	uint32_t n0 = sag_est_riding(&e, &p).n;
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.022 + 0.008 * sin(i * 0.7), 0.0, 20.0, false, 0.0);
	}
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.030, 0.0, 20.0, true, 3.0);
	}
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.030, 0.0, 5.0, false, 0.0);
	}
	ck_assert_uint_eq(sag_est_riding(&e, &p).n, n0);
	/* rider estimate blends in the riding value when there is nothing at standstill */
	ck_assert_double_eq_tol(sag_est_rider(&e, &p).sag_m, st.sag_m, 1e-12);
}
END_TEST

/* A deterministic noise in -1..1 (the sum of three uniforms, roughly Gaussian, sigma 0.5). */
static double noise(uint32_t *st)
{
	double sum = 0.0;

	for (int k = 0; k < 3; k++) {
		*st = *st * 1664525u + 1013904223u;
		sum += (double)(*st >> 8) / 16777216.0 - 0.5;
	}
	return sum * 2.0 / 3.0;
}

/*
 * Standstill with a noisy sensor at 500 Hz: 0.1 mm of noise differentiated per sample is tens
 * of mm/s, far above settle_speed; the smoothed velocity still sees the settles, from both
 * sides, at the true position.
 */
START_TEST(test_estimator_noisy_standstill)
{
	struct sag_est_params p = sag_est_params_default();
	struct sag_est e;
	struct sag_estimate st;
	uint32_t rng = 7;
	double x_prev = 0.020, raw_peak = 0.0;
	uint64_t t = 0;

	sag_est_init(&e, 70 * MM);
	for (int k = 0; k < 6; k++) {
		/* released from 12 mm below or above: a damped 3 Hz return to 20 mm */
		double a = (k % 2 ? -12.0 : 12.0) * MM;

		for (int i = 0; i < 1250; i++) {
			double ts = i * 0.002;
			double x = 0.020 + a * exp(-5.0 * ts) * cos(2.0 * M_PI * 3.0 * ts) +
				   0.1 * MM * noise(&rng);
			double v = (x - x_prev) / 0.002;

			if (ts > 1.5 && fabs(v) > raw_peak)
				raw_peak = fabs(v);
			x_prev = x;
			t += 2000;
			sag_est_feed(&e, &p, t, x, v, 0.0, false, 0.0);
		}
	}
	ck_assert_double_gt(raw_peak, 10.0 * p.settle_speed_m_per_s);
	st = sag_est_rider_standstill(&e, &p);
	ck_assert(st.valid);
	ck_assert_uint_ge(e.rider_from_comp.n, 2);
	ck_assert_uint_ge(e.rider_from_ext.n, 2);
	ck_assert_double_eq_tol(st.sag_m / MM, 20.0, 0.05);
}
END_TEST

/* Riding at the threshold speed: noise around ride_min_kph does not break every block. */
START_TEST(test_estimator_riding_at_threshold)
{
	struct sag_est_params p = sag_est_params_default();
	struct sag_est e;
	uint64_t t = 0;
	int i;

	sag_est_init(&e, 80 * MM);
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.022, 0.0, p.ride_min_kph + (i % 2 ? 0.05 : -0.05), false,
			     0.0);
	}
	ck_assert_uint_ge(sag_est_riding(&e, &p).n, 4);
	/* but a block does not start below the threshold, nor go on below the hysteresis */
	sag_est_init(&e, 80 * MM);
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.022, 0.0, p.ride_min_kph - 0.05, false, 0.0);
	}
	ck_assert_uint_eq(sag_est_riding(&e, &p).n, 0);
	for (i = 0; i < 1000; i++) {
		t += 10000;
		sag_est_feed(&e, &p, t, 0.022, 0.0,
			     i % 2 ? p.ride_min_kph : p.ride_min_kph - SAG_RIDE_HYST_KPH - 0.01,
			     false, 0.0);
	}
	ck_assert_uint_eq(sag_est_riding(&e, &p).n, 0);
}
END_TEST

START_TEST(test_stat_cap)
{
	struct sag_stat s = { 0 };
	int i;

	sag_stat_add(&s, 1.0, 4);
	sag_stat_add(&s, 3.0, 4);
	ck_assert_double_eq_tol(s.mean_m, 2.0, 1e-12);
	ck_assert_double_eq_tol(s.var_m2, 1.0, 1e-12);
	for (i = 0; i < 200; i++)
		sag_stat_add(&s, 10.0, 4);
	ck_assert_uint_eq(s.n, 4);
	ck_assert_double_eq_tol(s.mean_m, 10.0, 1e-9);
}
END_TEST

START_TEST(test_est_params_check)
{
	struct sag_est_params p = sag_est_params_default();
	char msg[96];

	ck_assert_int_eq(sag_est_params_check(&p, msg, sizeof(msg)), 0);
	p.n_full = 0;
	ck_assert_int_eq(sag_est_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_str_eq(msg, "n_full: 0 must be 1..n_cap");
}
END_TEST

/* Guided procedure. */
struct proc_run {
	struct sag_proc pr;
	struct sag_proc_params p;
	uint64_t t_us;
};

static bool proc_hold(struct proc_run *r, double front_m, double rear_m, double dur_s,
		      double speed_kph)
{
	double x[SAG_AXLES] = { front_m, rear_m }, v[SAG_AXLES] = { 0, 0 };
	bool changed = false;
	int i, n = (int)(dur_s * 100.0 + 0.5);

	for (i = 0; i < n; i++) {
		r->t_us += 10000;
		changed |= sag_proc_feed(&r->pr, &r->p, r->t_us, x, v, speed_kph);
	}
	return changed;
}

static void proc_bounce(struct proc_run *r)
{
	double x[SAG_AXLES] = { 0.03, 0.03 }, v[SAG_AXLES] = { 0.2, -0.2 };

	r->t_us += 10000;
	sag_proc_feed(&r->pr, &r->p, r->t_us, x, v, 0.0);
}

START_TEST(test_proc_complete)
{
	struct proc_run r = { .p = sag_proc_params_default() };

	sag_proc_init(&r.pr);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0),
			 SAG_RESP_BAD_REQUEST);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0), SAG_RESP_DO_L1);
	proc_hold(&r, 2 * MM, 3 * MM, 0.3, 0);
	/* not settled long enough yet */
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0),
			 SAG_RESP_NOT_SETTLED);
	ck_assert_int_eq(r.pr.resp, SAG_RESP_DO_L1);
	proc_hold(&r, 2 * MM, 3 * MM, 0.3, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0), SAG_RESP_DO_L2);
	proc_bounce(&r);
	proc_hold(&r, 22 * MM, 25 * MM, 1.0, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0), SAG_RESP_DO_L3);
	proc_bounce(&r);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0),
			 SAG_RESP_NOT_SETTLED);
	proc_hold(&r, 18 * MM, 21 * MM, 1.0, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0), SAG_RESP_DONE);
	ck_assert_int_eq(r.pr.state, SAG_PROC_DONE);
	ck_assert_double_eq_tol(r.pr.result.sag_m[0] / MM, 18.0, 1e-9);
	ck_assert_double_eq_tol(r.pr.result.sag_m[1] / MM, 20.0, 1e-9);
	ck_assert_double_eq_tol(r.pr.result.hysteresis_m[0] / MM, 4.0, 1e-9);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_STATUS, 0), SAG_RESP_DONE);
	/* moving after done changes nothing */
	ck_assert(!proc_hold(&r, 18 * MM, 21 * MM, 0.1, 10));
	ck_assert_int_eq(r.pr.resp, SAG_RESP_DONE);
}
END_TEST

START_TEST(test_proc_aborts)
{
	struct proc_run r = { .p = sag_proc_params_default() };

	sag_proc_init(&r.pr);
	/* start refused while rolling */
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 5.0),
			 SAG_RESP_REJECT_MOVING);
	ck_assert_int_eq(r.pr.state, SAG_PROC_IDLE);
	/* aborted when the vehicle moves mid-step */
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0), SAG_RESP_DO_L1);
	ck_assert(!proc_hold(&r, 2 * MM, 2 * MM, 1.0, 0.5));
	ck_assert(proc_hold(&r, 2 * MM, 2 * MM, 0.1, 3.0));
	ck_assert_int_eq(r.pr.resp, SAG_RESP_ABORT_MOVING);
	ck_assert_int_eq(r.pr.state, SAG_PROC_ABORTED);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0),
			 SAG_RESP_BAD_REQUEST);
	/* a confirm that arrives while moving aborts too */
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0);
	proc_hold(&r, 2 * MM, 2 * MM, 1.0, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 2.0),
			 SAG_RESP_ABORT_MOVING);
	/* cancel */
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CANCEL, 0),
			 SAG_RESP_ABORT_CANCELLED);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CANCEL, 0),
			 SAG_RESP_BAD_REQUEST);
	/* timeout */
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0);
	r.p.step_timeout_us = 2000000;
	ck_assert(!proc_hold(&r, 2 * MM, 2 * MM, 1.9, 0));
	ck_assert(proc_hold(&r, 2 * MM, 2 * MM, 0.2, 0));
	ck_assert_int_eq(r.pr.resp, SAG_RESP_ABORT_TIMEOUT);
	/* L2/L3 not below L1: bad result */
	r.p.step_timeout_us = 120000000;
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_START, 0);
	proc_bounce(&r);
	proc_hold(&r, 20 * MM, 20 * MM, 1.0, 0);
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0);
	proc_bounce(&r);
	proc_hold(&r, 20 * MM, 20 * MM, 1.0, 0);
	sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0);
	proc_bounce(&r);
	proc_hold(&r, 20 * MM, 20 * MM, 1.0, 0);
	ck_assert_int_eq(sag_proc_request(&r.pr, &r.p, r.t_us, SAG_REQ_CONFIRM, 0),
			 SAG_RESP_BAD_RESULT);
	ck_assert_str_eq(sag_proc_resp_name(SAG_RESP_ABORT_MOVING), "aborted: vehicle moved");
}
END_TEST

static Suite *sag_suite(void)
{
	Suite *s = suite_create("sag");
	TCase *tc = tcase_create("targets");

	tcase_add_test(tc, test_race_tech_example);
	tcase_add_test(tc, test_targets);
	suite_add_tcase(s, tc);
	tc = tcase_create("advice");
	tcase_add_test(tc, test_swap_not_preload_40pct);
	tcase_add_test(tc, test_preload_change);
	tcase_add_test(tc, test_air_pressure);
	tcase_add_test(tc, test_hydro_preload);
	suite_add_tcase(s, tc);
	tc = tcase_create("estimator");
	tcase_add_test(tc, test_estimator_standstill);
	tcase_add_test(tc, test_estimator_riding);
	tcase_add_test(tc, test_estimator_noisy_standstill);
	tcase_add_test(tc, test_estimator_riding_at_threshold);
	tcase_add_test(tc, test_stat_cap);
	tcase_add_test(tc, test_est_params_check);
	suite_add_tcase(s, tc);
	tc = tcase_create("procedure");
	tcase_add_test(tc, test_proc_complete);
	tcase_add_test(tc, test_proc_aborts);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sag_suite)
