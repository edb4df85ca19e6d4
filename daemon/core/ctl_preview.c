/* SPDX-License-Identifier: MIT */
/*
 * ctl_preview: the road under the front tyre, by distance, for the rear law (ctl_preview.h).
 * Pure: no I/O, no clock, no logging, no allocation.
 */
#include "core/ctl_preview.h"

#include <math.h>

/* The front body height is a leaky integral of its velocity: drift is removed below this
 * corner; the preview reads differences over tens of milliseconds. */
#define PREVIEW_ZB_LEAK_HZ 0.5
/* The static travel (sag under the present load) is the travel's mean over this time. */
#define PREVIEW_TRAVEL_TAU_S 1.0
/* Samples further apart than this restart the inversion. */
#define PREVIEW_GAP_US 50000

void ctl_preview_init(struct ctl_preview *p, const struct ctl_preview_plant *pl)
{
	*p = (struct ctl_preview){ .pl = *pl };
	/* bins of 1 cm, longer where 512 of them would not hold a wheelbase and half a metre */
	p->bin_m = fmax(0.01, (pl->wheelbase_m + 0.5) / CTL_PREVIEW_BINS);
}

void ctl_preview_reset(struct ctl_preview *p)
{
	p->have = false;
	p->have_sample = false;
}

void ctl_preview_rebase(struct ctl_preview *p, double delta_m)
{
	p->origin_m += delta_m;
}

static int ring(int64_t b)
{
	int64_t r = b % CTL_PREVIEW_BINS;

	return (int)(r < 0 ? r + CTL_PREVIEW_BINS : r);
}

void ctl_preview_push(struct ctl_preview *p, double travel_m, double v_rel_m_s, double v_body_m_s,
		      double a_body_m_s2, double c_ns_m, double dist_m, uint64_t t_us)
{
	const struct ctl_preview_plant *pl = &p->pl;

	if (!p->have_sample || t_us <= p->last_us || t_us - p->last_us > PREVIEW_GAP_US) {
		p->have_sample = true;
		p->have = false;
		p->last_us = t_us;
		p->zb_m = 0.0;
		p->travel_mean_m = travel_m;
		p->wheel_vel_m_s = v_rel_m_s;
		return;
	}
	double dt = (double)(t_us - p->last_us) * 1e-6;
	double a_rel = (v_rel_m_s - p->wheel_vel_m_s) / dt;

	p->last_us = t_us;
	p->wheel_vel_m_s = v_rel_m_s;
	p->zb_m += (v_body_m_s - 2.0 * M_PI * PREVIEW_ZB_LEAK_HZ * p->zb_m) * dt;
	p->travel_mean_m += (travel_m - p->travel_mean_m) * (1.0 - exp(-dt / PREVIEW_TRAVEL_TAU_S));
	double x = travel_m - p->travel_mean_m;
	/* the tyre's dynamic force: the wheel's inertia and the suspension's force on it */
	double f_tyre = pl->unsprung_kg * (a_body_m_s2 + a_rel) + pl->wheel_n_per_m * x +
			c_ns_m * v_rel_m_s;
	if (pl->static_tyre_n > 0.0 && f_tyre < -pl->static_tyre_n)
		f_tyre = -pl->static_tyre_n; /* off the road */
	double zr = p->zb_m + x + (pl->tyre_n_per_m > 0.0 ? f_tyre / pl->tyre_n_per_m : 0.0);
	int64_t b = (int64_t)floor((dist_m + p->origin_m) / p->bin_m);

	if (!p->have || b < p->last_bin || b - p->last_bin > CTL_PREVIEW_BINS / 2) {
		p->have = true;
		p->first_bin = p->last_bin = b;
		p->zr_m[ring(b)] = (float)zr;
		p->zr_last_m = zr;
		return;
	}
	/* the bins ridden over since the last sample, interpolated */
	int64_t n = b - p->last_bin;

	for (int64_t k = 1; k <= n; k++)
		p->zr_m[ring(p->last_bin + k)] =
			(float)(p->zr_last_m + (zr - p->zr_last_m) * (double)k / (double)n);
	if (!n)
		p->zr_m[ring(b)] = (float)zr;
	p->last_bin = b;
	p->zr_last_m = zr;
	if (p->last_bin - p->first_bin >= CTL_PREVIEW_BINS)
		p->first_bin = p->last_bin - CTL_PREVIEW_BINS + 1;
}

/* Where the rear wheel is, in the record's distance, when the front is at dist_m. */
static double rear_m(const struct ctl_preview *p, double dist_m)
{
	return dist_m + p->origin_m - p->pl.wheelbase_m;
}

/* The road height at distance s_m, interpolated between bins; false outside the record. */
static bool height(const struct ctl_preview *p, double s_m, double *ret_m)
{
	double u = s_m / p->bin_m;
	int64_t b = (int64_t)floor(u);

	if (b < p->first_bin || b + 1 > p->last_bin)
		return false;
	double f = u - (double)b;

	*ret_m = (1.0 - f) * p->zr_m[ring(b)] + f * p->zr_m[ring(b + 1)];
	return true;
}

bool ctl_preview_road_vel(const struct ctl_preview *p, double dist_m, double speed_m_s,
			  double lead_s, double window_s, double *ret_m_s)
{
	double s_r = rear_m(p, dist_m), z1, z2;

	if (!p->have || speed_m_s <= 0.0 || window_s <= 0.0 ||
	    !height(p, s_r + speed_m_s * lead_s, &z1) ||
	    !height(p, s_r + speed_m_s * (lead_s + window_s), &z2))
		return false;
	*ret_m_s = (z2 - z1) / window_s;
	return true;
}

bool ctl_preview_span(const struct ctl_preview *p, double dist_m, double speed_m_s, double span_s,
		      double *ret_rise_m, double *ret_drop_m)
{
	double s0 = rear_m(p, dist_m), s1 = s0 + speed_m_s * span_s, z0, z1, hi, lo;
	double end_m = (double)(p->last_bin - 1) * p->bin_m;

	/* at speed the span can reach past the front wheel: up to it, then */
	if (s1 > end_m)
		s1 = end_m;
	if (!p->have || speed_m_s <= 0.0 || s1 < s0 || !height(p, s0, &z0) || !height(p, s1, &z1))
		return false;
	hi = lo = z0;
	if (z1 > hi)
		hi = z1;
	if (z1 < lo)
		lo = z1;
	/* the bins between (both ends are in the record, so are they) */
	for (int64_t b = (int64_t)floor(s0 / p->bin_m) + 1; (double)b * p->bin_m < s1; b++) {
		double z = p->zr_m[ring(b)];

		if (z > hi)
			hi = z;
		if (z < lo)
			lo = z;
	}
	*ret_rise_m = hi - z0;
	*ret_drop_m = z0 - lo;
	return true;
}
