/* SPDX-License-Identifier: MIT */
/*
 * roadclass: the ISO 8608 road-class estimator (model in roadclass.h). Owns the estimate
 * only; the overlay that acts on it lives in ctl. No I/O, no clock, no allocation.
 */
#include "core/roadclass.h"

#include <math.h>

/* Class changes need the estimate this factor beyond the bound (a quarter class in log4). */
#define ROADCLASS_HYST 1.4142135623730951

void roadclass_init(struct roadclass *rc, const struct cond_deriv *deriv, double rate_hz,
		    double hp_hz, double lp_hz, double tau_s, double min_kph, uint64_t gap_us)
{
	*rc = (struct roadclass){
		.rate_hz = rate_hz,
		.tau_s = tau_s,
		.min_m_s = min_kph / 3.6,
		.cls = ROADCLASS_UNKNOWN,
		.gap_us = gap_us,
	};
	cond_hp1_init(&rc->hp, hp_hz, rate_hz);
	rc->has_lp = lp_hz > 0.0;
	if (rc->has_lp)
		cond_biquad_lowpass(&rc->lp, lp_hz, rate_hz);

	/* B = integral over (0, rate/2) of |derivative / ideal|^2 |band|^2, midpoint rule */
	const int n = 2000;
	double df = rate_hz / 2.0 / n, b = 0.0;

	for (int i = 0; i < n; i++) {
		double f = (i + 0.5) * df;
		double g =
			cond_deriv_rel_mag(deriv, f, rate_hz) * cond_hp1_mag(&rc->hp, f, rate_hz);

		if (rc->has_lp)
			g *= cond_biquad_mag(&rc->lp, f, rate_hz);
		b += g * g * df;
	}
	rc->band_hz = b;
}

uint8_t roadclass_of(double gd_m3)
{
	if (!(gd_m3 > 0.0))
		return 0;
	double k = floor(0.5 * log2(gd_m3 / ROADCLASS_A_GEOMEAN) + 0.5);

	if (k < 0.0)
		return 0;
	if (k > 7.0)
		return 7;
	return (uint8_t)k;
}

double roadclass_lower_m3(uint8_t cls)
{
	return cls == 0 ? 0.0 : ROADCLASS_A_GEOMEAN * pow(4.0, cls) / 2.0;
}

double roadclass_upper_m3(uint8_t cls)
{
	return cls >= 7 ? INFINITY : ROADCLASS_A_GEOMEAN * pow(4.0, cls) * 2.0;
}

void roadclass_push(struct roadclass *rc, double wheel_vel_mm_s, double speed_kph, uint64_t t_us)
{
	double v = wheel_vel_mm_s * 1e-3;
	double y = cond_hp1_run(&rc->hp, v);

	if (rc->has_lp)
		y = cond_biquad_run(&rc->lp, y);
	double speed = speed_kph / 3.6;
	uint64_t last = rc->last_us;

	rc->last_us = t_us;
	if (!last || t_us <= last || t_us - last >= rc->gap_us || speed < rc->min_m_s)
		return;
	double dt = (double)(t_us - last) * 1e-6;

	/* a plain mean until tau_s is covered (no start-up bias), then exponential */
	rc->t_acc_s += dt;
	double k = dt / (rc->t_acc_s < rc->tau_s ? rc->t_acc_s : rc->tau_s);

	rc->q += (y * y / speed - rc->q) * k;
	if (rc->t_acc_s < rc->tau_s)
		return;
	rc->gd_m3 = rc->q / (4.0 * M_PI * M_PI * ROADCLASS_N0 * ROADCLASS_N0 * rc->band_hz);
	if (rc->cls == ROADCLASS_UNKNOWN ||
	    rc->gd_m3 < roadclass_lower_m3(rc->cls) / ROADCLASS_HYST ||
	    rc->gd_m3 > roadclass_upper_m3(rc->cls) * ROADCLASS_HYST)
		rc->cls = roadclass_of(rc->gd_m3);
}
