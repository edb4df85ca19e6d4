/* SPDX-License-Identifier: MIT */
/*
 * roadclass: a running estimate of the ISO 8608 road class (A..H) from one axle's filtered
 * wheel-travel velocity and the vehicle speed; one state per axle (the filters assume one signal
 * at its own sample rate). Model: with G_d(n) = G0 (n/n0)^-2 the road's vertical velocity is
 * white in time with the one-sided PSD 4 pi^2 n0^2 G0 v (v in m/s). The travel velocity is that
 * through the axle's quarter-car transfer H(f, c) = travel / road (tyre, spring, damper, body and
 * wheel masses; see roadclass_set_plant), band-limited by the derivative filter, a 2nd-order
 * high-pass (two 1st-order sections at hp_hz) and a 2nd-order low-pass at lp_hz: its variance is
 * 4 pi^2 n0^2 G0 v B G(c), B the band's noise bandwidth and G(c) the band-weighted mean of
 * |H|^2 at the damping c, both from the exact discrete filter responses. The band sits between the
 * body modes and the front wheel hop, clear of both resonances; there the damper's j w c is of
 * the order of the tyre and spring rates, so G(c) is taken at the damping the core commands
 * (roadclass_set_damping). The estimator averages v_travel^2 / (v G(c)) exponentially and
 * inverts.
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
#define ROADCLASS_N_DAMP    9 /* points of the G(c) table, c_min..c_max */

/*
 * One axle's quarter car, as the roughness estimate sees it (SI units). tyre_n_per_m and
 * wheel_n_per_m (the suspension rate at the wheel) > 0; sprung_kg 0 = a body that does not move
 * in the band; unsprung_kg 0 = a massless wheel; c_min_ns_m..c_max_ns_m the wheel-referred
 * damping range (equal: one value).
 */
struct roadclass_plant {
	double tyre_n_per_m;
	double wheel_n_per_m;
	double sprung_kg;
	double unsprung_kg;
	double c_min_ns_m;
	double c_max_ns_m;
};

struct roadclass {
	struct cond_hp1 hp, hp2; /* the 2nd-order high-pass: two sections at hp_hz */
	struct cond_biquad lp;	 /* upper band edge (below wheel hop); lp_hz 0 = none */
	bool has_lp;
	struct cond_deriv deriv; /* copy of the pushing filter, for its response only */
	double rate_hz;
	double band_hz; /* noise bandwidth B of derivative low-pass x high-pass */
	/* |H|^2 over the band, relative to B, at ROADCLASS_N_DAMP dampings (all 1: no plant) */
	double gain[ROADCLASS_N_DAMP];
	double c_min_ns_m, c_max_ns_m;
	double gain_now; /* gain at the damping last set */
	double tau_s;
	double min_m_s;
	double q;	/* running mean of v_travel^2 / (v G), m/s */
	double t_acc_s; /* time accumulated (for the warm-up) */
	double gd_m3;	/* current G_d(n0) estimate, 0 until warmed up */
	uint8_t cls;	/* 0 = A .. 7 = H, ROADCLASS_UNKNOWN */
	uint64_t last_us;
	uint64_t gap_us; /* a longer gap is not averaged over */
};

/*
 * deriv: the derivative filter whose output is pushed (for its response), copied; rate_hz its
 * nominal rate; hp_hz and lp_hz the band edges (lp_hz 0: the derivative's own low-pass only);
 * tau_s the averaging time; min_kph the lowest speed used. No plant (G = 1) until
 * roadclass_set_plant.
 */
void roadclass_init(struct roadclass *rc, const struct cond_deriv *deriv, double rate_hz,
		    double hp_hz, double lp_hz, double tau_s, double min_kph, uint64_t gap_us);

/*
 * Use the quarter car pl for the transfer from road to travel (until then, and after a plant
 * of tyre or wheel rate 0, the pushed velocity is taken as the road's: G = 1). Keeps the
 * running mean. Returns 0, or -EINVAL for a plant out of its ranges (rc is then unchanged).
 */
int roadclass_set_plant(struct roadclass *rc, const struct roadclass_plant *pl);

/* The wheel-referred damping now acting (N*s/m, clamped to the plant's range). */
void roadclass_set_damping(struct roadclass *rc, double c_ns_m);

/* |travel / road|^2 of the plant at f_hz and damping c_ns_m (1 without a plant). */
double roadclass_plant_gain(const struct roadclass_plant *pl, double f_hz, double c_ns_m);

/*
 * One wheel-travel velocity sample (mm/s, from the derivative filter) at t_us with speed in
 * km/h.
 */
void roadclass_push(struct roadclass *rc, double wheel_vel_mm_s, double speed_kph, uint64_t t_us);

/* Class of a G_d(n0) value in m^3: round(log4(G / 16e-6)) clamped to 0..7. */
uint8_t roadclass_of(double gd_m3);

/* Lower and upper bound of a class in m^3 (A's lower bound is 0, H's upper is +inf). */
double roadclass_lower_m3(uint8_t cls);
double roadclass_upper_m3(uint8_t cls);

#endif /* SUSPD_ROADCLASS_H */
