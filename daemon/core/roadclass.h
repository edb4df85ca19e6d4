/* SPDX-License-Identifier: MIT */
/*
 * roadclass: a running estimate of the ISO 8608 road class (A..H) from the filtered wheel
 * velocity and the vehicle speed. Model: with G_d(n) = G0 (n/n0)^-2 the road's vertical
 * velocity is white in time with the one-sided PSD 4 pi^2 n0^2 G0 v (v in m/s). Between the body
 * mode and wheel hop the body hardly moves and the wheel follows the road, so the wheel travel
 * rate, band-limited by the derivative filter, a one-pole high-pass and a 2nd-order low-pass
 * (the band where that holds), has the variance
 * 4 pi^2 n0^2 G0 v B, B being the band's noise bandwidth (computed at init from the exact
 * discrete responses). The estimator averages v_wheel^2 / v exponentially and inverts.
 * Pure: caller-owned state, time as numbers; no I/O, no clock, no allocation.
 */
#ifndef SUSPD_ROADCLASS_H
#define SUSPD_ROADCLASS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/cond.h"

#define ROADCLASS_N0	    0.1	  /* cycles/m */
#define ROADCLASS_A_GEOMEAN 16e-6 /* m^3, class A geometric mean of G_d(n0) */
#define ROADCLASS_UNKNOWN   255

struct roadclass {
	struct cond_hp1 hp;
	struct cond_biquad lp; /* upper band edge (below wheel hop); lp_hz 0 = none */
	bool has_lp;
	double rate_hz;
	double band_hz; /* noise bandwidth B of derivative low-pass x high-pass */
	double tau_s;
	double min_m_s;
	double q;	/* running mean of v_wheel^2 / v, m/s */
	double t_acc_s; /* time accumulated (for the warm-up) */
	double gd_m3;	/* current G_d(n0) estimate, 0 until warmed up */
	uint8_t cls;	/* 0 = A .. 7 = H, ROADCLASS_UNKNOWN */
	uint64_t last_us;
	uint64_t gap_us; /* a longer gap is not averaged over */
};

/*
 * deriv: the derivative filter whose output is pushed (for its response); rate_hz its nominal
 * rate; hp_hz and lp_hz the band edges (lp_hz 0: the derivative's own low-pass only); tau_s the
 * averaging time; min_kph the lowest speed used.
 */
void roadclass_init(struct roadclass *rc, const struct cond_deriv *deriv, double rate_hz,
		    double hp_hz, double lp_hz, double tau_s, double min_kph, uint64_t gap_us);

/* One wheel velocity sample (mm/s, from the derivative filter) at t_us with speed in km/h. */
void roadclass_push(struct roadclass *rc, double wheel_vel_mm_s, double speed_kph, uint64_t t_us);

/* Class of a G_d(n0) value in m^3: round(log4(G / 16e-6)) clamped to 0..7. */
uint8_t roadclass_of(double gd_m3);

/* Lower and upper bound of a class in m^3 (A's lower bound is 0, H's upper is +inf). */
double roadclass_lower_m3(uint8_t cls);
double roadclass_upper_m3(uint8_t cls);

#endif /* SUSPD_ROADCLASS_H */
