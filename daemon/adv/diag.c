/* SPDX-License-Identifier: MIT */
/*
 * Ride diagnostics (see diag.h): statistics over conditioned samples and the rules of the
 * physics.md symptom table. Pure: no I/O, no clock, no logging, no allocation.
 */
#include "adv/diag.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "adv/adv_text.h"

const double diag_vel_edges_m_per_s[DIAG_VEL_BINS - 1] = { 0.01, 0.025, 0.05, 0.1, 0.25,
							   0.5,	 1.0,	2.0,  3.0 };

/* Samples further apart than this are a gap: transient tracking restarts. */
#define GAP_US 1000000u
/* Time constant of the pre-braking travel average. */
#define DIVE_EMA_S 0.3

struct diag_params diag_params_default(void)
{
	struct diag_params p = {
		.wheel_travel_m = { 0.080, 0.080 },
		.moving_kph = 3.0,
		.min_km = 1.0,
		.min_events = 3,
		.bottom_pct = 97.0,
		.bottom_rearm_pct = 90.0,
		.bottom_max_per_km = 0.5,
		.unused_max_pct = 70.0,
		.topout_pct = 2.0,
		.topout_speed_m_per_s = 0.5,
		.topout_rearm_pct = 10.0,
		.topout_max_per_km = 0.5,
		.hit_speed_m_per_s = 0.5,
		.hit_gap_us = 600000,
		.packing_min_hits = 4,
		.packing_rise_pct = 10.0,
		.packing_min_events = 2,
		.dive_min_decel_m_per_s2 = 2.0,
		.dive_min_us = 300000,
		.mass_kg = 100.0,
		.h_cg_m = 0.9,
		.wheelbase_m = 1.2,
		.front_wheel_rate_n_per_m = 50000.0,
		.dive_max_ratio = 1.3,
		.dive_min_events = 3,
		.fade_ref_c = 25.0,
		.fade_per_c = 0.015,
		.fade_min_ratio = 0.6,
		.bounce_speed_m_per_s = 0.1,
		.bounce_min_m = 0.010,
		.bounce_still_m_per_s = 0.005,
		.bounce_still_us = 300000,
		.bounce_timeout_us = 5000000,
		.bounce_min_events = 3,
		.zeta_lo = 0.25,
		.zeta_hi = 0.45,
		.wallow_p50_pct = 45.0,
		.wallow_ls_share_pct = 60.0,
		.harsh_max_ratio = 0.8,
		.harsh_min_samples = 100,
	};
	return p;
}

/* Finite and within [lo, hi]. */
static bool within(double v, double lo, double hi)
{
	return isfinite(v) && v >= lo && v <= hi;
}

int diag_params_check(const struct diag_params *p, char *msg, size_t msg_len)
{
	static const char *const travel_names[DIAG_AXLES] = { "wheel_travel_m[0]",
							      "wheel_travel_m[1]" };
	int i;

	if (msg && msg_len)
		msg[0] = '\0';
	for (i = 0; i < DIAG_AXLES; i++)
		if (!within(p->wheel_travel_m[i], 0.005, 1.0))
			return adv_text_fail(msg, msg_len, travel_names[i], p->wheel_travel_m[i],
					     "must be 0.005..1");
	if (!within(p->moving_kph, 0.1, 50.0))
		return adv_text_fail(msg, msg_len, "moving_kph", p->moving_kph, "must be 0.1..50");
	if (!within(p->min_km, 0.0, 1000.0))
		return adv_text_fail(msg, msg_len, "min_km", p->min_km, "must be 0..1000");
	if (p->min_events < 1)
		return adv_text_fail(msg, msg_len, "min_events", p->min_events, "must be >= 1");
	if (!within(p->bottom_pct, 50.0, 100.0))
		return adv_text_fail(msg, msg_len, "bottom_pct", p->bottom_pct, "must be 50..100");
	if (!within(p->bottom_rearm_pct, 0.0, p->bottom_pct - 0.1))
		return adv_text_fail(msg, msg_len, "bottom_rearm_pct", p->bottom_rearm_pct,
				     "must be below bottom_pct");
	if (!within(p->bottom_max_per_km, 0.0, 1000.0))
		return adv_text_fail(msg, msg_len, "bottom_max_per_km", p->bottom_max_per_km,
				     "must be 0..1000");
	if (!within(p->unused_max_pct, 0.0, 100.0))
		return adv_text_fail(msg, msg_len, "unused_max_pct", p->unused_max_pct,
				     "must be 0..100");
	if (!within(p->topout_pct, 0.0, 50.0))
		return adv_text_fail(msg, msg_len, "topout_pct", p->topout_pct, "must be 0..50");
	if (!within(p->topout_rearm_pct, p->topout_pct + 0.1, 100.0))
		return adv_text_fail(msg, msg_len, "topout_rearm_pct", p->topout_rearm_pct,
				     "must be above topout_pct");
	if (!within(p->topout_speed_m_per_s, 0.01, 10.0))
		return adv_text_fail(msg, msg_len, "topout_speed_m_per_s", p->topout_speed_m_per_s,
				     "must be 0.01..10");
	if (!within(p->topout_max_per_km, 0.0, 1000.0))
		return adv_text_fail(msg, msg_len, "topout_max_per_km", p->topout_max_per_km,
				     "must be 0..1000");
	if (!within(p->hit_speed_m_per_s, 0.01, 10.0))
		return adv_text_fail(msg, msg_len, "hit_speed_m_per_s", p->hit_speed_m_per_s,
				     "must be 0.01..10");
	if (p->hit_gap_us < 10000 || p->hit_gap_us > 10000000)
		return adv_text_fail(msg, msg_len, "hit_gap_us", (double)p->hit_gap_us,
				     "must be 10000..10000000");
	if (p->packing_min_hits < 3 || p->packing_min_hits > 1000)
		return adv_text_fail(msg, msg_len, "packing_min_hits", p->packing_min_hits,
				     "must be 3..1000");
	if (!within(p->packing_rise_pct, 0.1, 100.0))
		return adv_text_fail(msg, msg_len, "packing_rise_pct", p->packing_rise_pct,
				     "must be 0.1..100");
	if (p->packing_min_events < 1)
		return adv_text_fail(msg, msg_len, "packing_min_events", p->packing_min_events,
				     "must be >= 1");
	if (!within(p->dive_min_decel_m_per_s2, 0.1, 20.0))
		return adv_text_fail(msg, msg_len, "dive_min_decel_m_per_s2",
				     p->dive_min_decel_m_per_s2, "must be 0.1..20");
	if (p->dive_min_us > 10000000)
		return adv_text_fail(msg, msg_len, "dive_min_us", (double)p->dive_min_us,
				     "must be <= 10000000");
	if (!within(p->mass_kg, 1.0, 1000.0))
		return adv_text_fail(msg, msg_len, "mass_kg", p->mass_kg, "must be 1..1000");
	if (!within(p->h_cg_m, 0.05, 3.0))
		return adv_text_fail(msg, msg_len, "h_cg_m", p->h_cg_m, "must be 0.05..3");
	if (!within(p->wheelbase_m, 0.2, 5.0))
		return adv_text_fail(msg, msg_len, "wheelbase_m", p->wheelbase_m, "must be 0.2..5");
	if (!within(p->front_wheel_rate_n_per_m, 100.0, 1e8))
		return adv_text_fail(msg, msg_len, "front_wheel_rate_n_per_m",
				     p->front_wheel_rate_n_per_m, "must be 100..1e8");
	if (!within(p->dive_max_ratio, 0.1, 100.0))
		return adv_text_fail(msg, msg_len, "dive_max_ratio", p->dive_max_ratio,
				     "must be 0.1..100");
	if (p->dive_min_events < 1)
		return adv_text_fail(msg, msg_len, "dive_min_events", p->dive_min_events,
				     "must be >= 1");
	if (!within(p->fade_ref_c, -40.0, 150.0))
		return adv_text_fail(msg, msg_len, "fade_ref_c", p->fade_ref_c, "must be -40..150");
	if (!within(p->fade_per_c, 0.0, 0.2))
		return adv_text_fail(msg, msg_len, "fade_per_c", p->fade_per_c, "must be 0..0.2");
	if (!within(p->fade_min_ratio, 0.0, 1.0))
		return adv_text_fail(msg, msg_len, "fade_min_ratio", p->fade_min_ratio,
				     "must be 0..1");
	if (!within(p->wallow_p50_pct, 1.0, 100.0))
		return adv_text_fail(msg, msg_len, "wallow_p50_pct", p->wallow_p50_pct,
				     "must be 1..100");
	if (!within(p->wallow_ls_share_pct, 0.0, 100.0))
		return adv_text_fail(msg, msg_len, "wallow_ls_share_pct", p->wallow_ls_share_pct,
				     "must be 0..100");
	if (!within(p->harsh_max_ratio, 0.0, 100.0))
		return adv_text_fail(msg, msg_len, "harsh_max_ratio", p->harsh_max_ratio,
				     "must be 0..100");
	if (p->harsh_min_samples < 1)
		return adv_text_fail(msg, msg_len, "harsh_min_samples", p->harsh_min_samples,
				     "must be >= 1");
	return 0;
}

double diag_brake_dive_m(double mass_kg, double decel_m_per_s2, double h_cg_m, double wheelbase_m,
			 double front_wheel_rate_n_per_m)
{
	return mass_kg * decel_m_per_s2 * h_cg_m / (wheelbase_m * front_wheel_rate_n_per_m);
}

double diag_viscosity_ratio(double temp_c, double ref_c, double per_c)
{
	if (!(temp_c > ref_c))
		return 1.0;
	return pow(1.0 - per_c, temp_c - ref_c);
}

double diag_zeta_from_overshoot(double os)
{
	double l;

	if (!(os > 0.001))
		return 1.0;
	if (os >= 1.0)
		return 0.0;
	l = log(os);
	return -l / sqrt(M_PI * M_PI + l * l);
}

static void axle_break(struct diag_axle *a)
{
	a->bounce_phase = 0;
	a->bottom_armed = false;
	a->top_armed = false;
	a->hit_armed = false;
	a->series_hits = 0;
	a->braking = false;
	a->have_ema = false;
}

void diag_init(struct diag_state *d)
{
	int i;

	memset(d, 0, sizeof(*d));
	for (i = 0; i < DIAG_AXLES; i++)
		axle_break(&d->axle[i]);
}

void diag_break(struct diag_state *d)
{
	int i;

	for (i = 0; i < DIAG_AXLES; i++)
		axle_break(&d->axle[i]);
	d->have_time = false;
}

static unsigned vel_bin(double speed)
{
	unsigned i;

	for (i = 0; i < DIAG_VEL_BINS - 1; i++)
		if (speed < diag_vel_edges_m_per_s[i])
			return i;
	return DIAG_VEL_BINS - 1;
}

static void count_histograms(struct diag_axle *a, double pct, double v, double x)
{
	int bin = (int)floor(pct);

	if (bin < 0)
		bin = 0;
	if (bin > DIAG_TRAVEL_BINS - 1)
		bin = DIAG_TRAVEL_BINS - 1;
	a->travel_hist[bin]++;
	if (v > 0.0)
		a->comp_hist[vel_bin(v)]++;
	else if (v < 0.0)
		a->reb_hist[vel_bin(-v)]++;
	if (x > a->travel_max_m)
		a->travel_max_m = x;
}

static void count_stops(struct diag_axle *a, const struct diag_params *p, double pct, double v)
{
	if (a->bottom_armed && pct >= p->bottom_pct) {
		a->bottom_outs++;
		a->bottom_armed = false;
	} else if (pct < p->bottom_rearm_pct) {
		a->bottom_armed = true;
	}
	if (a->top_armed && pct <= p->topout_pct && v < -p->topout_speed_m_per_s) {
		a->top_outs++;
		a->top_armed = false;
	} else if (pct > p->topout_rearm_pct) {
		a->top_armed = true;
	}
}

static void end_series(struct diag_axle *a, const struct diag_params *p, double travel_full_m)
{
	double rise = a->last_min_m - a->first_min_m;

	if (a->series_hits >= p->packing_min_hits &&
	    rise >= p->packing_rise_pct / 100.0 * travel_full_m) {
		a->packing_events++;
		if (rise > a->packing_max_rise_m)
			a->packing_max_rise_m = rise;
	}
	a->series_hits = 0;
}

/* Packing: over a series of closely spaced hits, the travel the suspension returns to
 * between hits keeps rising (it does not extend before the next one). */
static void track_packing(struct diag_axle *a, const struct diag_params *p, double travel_full_m,
			  uint64_t t, double x, double v)
{
	if (a->series_hits > 0 && t - a->last_hit_us > p->hit_gap_us)
		end_series(a, p, travel_full_m);
	/* A hit is the rising edge of compression speed through hit_speed, re-armed at the peak
	 * (compression stopped); the return position is the lowest travel from that peak to the
	 * next hit. */
	if (v <= 0.0 && !a->hit_armed) {
		a->hit_armed = true;
		a->cur_min_m = x;
	}
	if (x < a->cur_min_m)
		a->cur_min_m = x;
	if (!a->hit_armed || v <= p->hit_speed_m_per_s)
		return;
	if (a->series_hits > 0) {
		if (a->series_hits == 1)
			a->first_min_m = a->cur_min_m;
		a->last_min_m = a->cur_min_m;
	}
	a->series_hits++;
	a->last_hit_us = t;
	a->cur_min_m = x;
	a->hit_armed = false;
}

static void end_brake(struct diag_axle *a, const struct diag_params *p, uint64_t t)
{
	double decel, dive, pred;

	a->braking = false;
	if (a->brake_n == 0 || t - a->brake_since_us < p->dive_min_us)
		return;
	decel = a->brake_decel_sum / a->brake_n;
	if (decel < p->dive_min_decel_m_per_s2)
		return;
	dive = a->brake_max_m - a->brake_base_m;
	pred = diag_brake_dive_m(p->mass_kg, decel, p->h_cg_m, p->wheelbase_m,
				 p->front_wheel_rate_n_per_m);
	a->dive_events++;
	a->dive_ratio_sum += dive / pred;
	a->dive_last_m = dive;
	a->dive_last_pred_m = pred;
}

static void track_dive(struct diag_axle *a, const struct diag_params *p,
		       const struct diag_input *in, double x, double dt_s, bool moving)
{
	bool on = in->brake && moving;

	if (a->braking) {
		if (on) {
			if (x > a->brake_max_m)
				a->brake_max_m = x;
			a->brake_decel_sum += in->decel_m_per_s2;
			a->brake_n++;
			return;
		}
		end_brake(a, p, in->t_us);
	}
	if (on && a->have_ema) {
		a->braking = true;
		a->brake_since_us = in->t_us;
		a->brake_base_m = a->ema_m;
		a->brake_max_m = x;
		a->brake_decel_sum = in->decel_m_per_s2;
		a->brake_n = 1;
		return;
	}
	if (!a->have_ema) {
		a->ema_m = x;
		a->have_ema = true;
	} else {
		a->ema_m += dt_s / (DIVE_EMA_S + dt_s) * (x - a->ema_m);
	}
}

static void end_bounce(struct diag_axle *a, const struct diag_params *p, uint64_t t)
{
	double rest = a->bounce_still_sum_m / a->bounce_still_n, amp = a->bounce_peak_m - rest;
	double os = 0.0;

	a->bounce_phase = 0;
	if (amp < p->bounce_min_m)
		return;
	/* Settled without turning back: the lowest point reached is the first minimum. */
	if (!a->bounce_have_min && a->bounce_dir < 0) {
		a->bounce_min_m = a->bounce_ext_m;
		a->bounce_have_min = true;
	}
	/* Below 5 % of the push (or 1 mm) it is creep into the rest position, not an overshoot:
	 * that only blurs damping ratios above 0.69, far outside any band. */
	if (a->bounce_have_min && rest - a->bounce_min_m > fmax(0.001, 0.05 * amp))
		os = (rest - a->bounce_min_m) / amp;
	a->bounces++;
	a->bounce_os_sum += os;
	a->bounce_zeta_sum += diag_zeta_from_overshoot(os);
	a->bounce_settle_s_sum += (double)(t - a->bounce_t0_us) * 1e-6;
}

/*
 * Bounce test at standstill: a push down (compression faster than bounce_speed), released at
 * its peak; the half-swings after the release are followed (a direction counts once |v|
 * exceeds the still speed) until the axle is still for bounce_still_us. The first minimum
 * below the rest position, relative to the release height, is the step overshoot.
 */
static void track_bounce(struct diag_axle *a, const struct diag_params *p, uint64_t t, double x,
			 double v)
{
	bool still = fabs(v) < p->bounce_still_m_per_s;

	if (a->bounce_phase == 0) {
		if (v > p->bounce_speed_m_per_s)
			a->bounce_phase = 1;
		return;
	}
	if (a->bounce_phase == 1) {
		if (v > 0.0)
			return;
		a->bounce_phase = 2;
		a->bounce_t0_us = t;
		a->bounce_peak_m = x;
		a->bounce_ext_m = x;
		a->bounce_dir = -1;
		a->bounce_have_min = false;
		a->bounce_still_n = 0;
	}
	if (t - a->bounce_t0_us > p->bounce_timeout_us) {
		a->bounce_phase = 0;
		return;
	}
	if (a->bounce_dir < 0) {
		if (x < a->bounce_ext_m)
			a->bounce_ext_m = x;
		if (v > p->bounce_still_m_per_s) {
			if (!a->bounce_have_min) {
				a->bounce_min_m = a->bounce_ext_m;
				a->bounce_have_min = true;
			}
			a->bounce_dir = 1;
			a->bounce_ext_m = x;
		}
	} else {
		if (x > a->bounce_ext_m)
			a->bounce_ext_m = x;
		if (v < -p->bounce_still_m_per_s) {
			a->bounce_dir = -1;
			a->bounce_ext_m = x;
		}
	}
	if (!still) {
		a->bounce_still_n = 0;
		return;
	}
	if (a->bounce_still_n == 0) {
		a->bounce_still_since_us = t;
		a->bounce_still_sum_m = 0.0;
	}
	a->bounce_still_sum_m += x;
	a->bounce_still_n++;
	if (t - a->bounce_still_since_us >= p->bounce_still_us)
		end_bounce(a, p, a->bounce_still_since_us);
}

void diag_feed(struct diag_state *d, const struct diag_params *p, const struct diag_input *in)
{
	bool moving = in->speed_kph >= p->moving_kph;
	double dt_s = 0.0;
	int i;

	if (d->have_time && (in->t_us < d->last_us || in->t_us - d->last_us > GAP_US))
		diag_break(d);
	if (d->have_time)
		dt_s = (double)(in->t_us - d->last_us) * 1e-6;
	d->have_time = true;
	d->last_us = in->t_us;
	if (moving && isfinite(in->speed_kph))
		d->distance_m += in->speed_kph / 3.6 * dt_s;
	for (i = 0; i < DIAG_AXLES; i++) {
		struct diag_axle *a = &d->axle[i];
		double x = in->travel_m[i], v = in->velocity_m_per_s[i];
		double pct = 100.0 * x / p->wheel_travel_m[i];

		if (isfinite(in->oil_c[i])) {
			a->oil_c = in->oil_c[i];
			a->have_oil = true;
		}
		if (!in->valid[i] || !isfinite(x) || !isfinite(v)) {
			axle_break(a);
			continue;
		}
		if (i == 0)
			track_dive(a, p, in, x, dt_s, moving);
		if (!moving) {
			if (isfinite(in->speed_kph))
				track_bounce(a, p, in->t_us, x, v);
			else
				a->bounce_phase = 0;
			continue;
		}
		a->bounce_phase = 0;
		count_histograms(a, pct, v, x);
		count_stops(a, p, pct, v);
		track_packing(a, p, p->wheel_travel_m[i], in->t_us, x, v);
	}
}

uint64_t diag_samples(const struct diag_state *d, unsigned axle)
{
	uint64_t n = 0;
	int i;

	if (axle >= DIAG_AXLES)
		return 0;
	for (i = 0; i < DIAG_TRAVEL_BINS; i++)
		n += d->axle[axle].travel_hist[i];
	return n;
}

double diag_travel_quantile_m(const struct diag_state *d, const struct diag_params *p,
			      unsigned axle, double q)
{
	uint64_t n = diag_samples(d, axle), acc = 0;
	double need;
	int i;

	if (n == 0)
		return 0.0;
	need = q * (double)n;
	for (i = 0; i < DIAG_TRAVEL_BINS; i++) {
		acc += d->axle[axle].travel_hist[i];
		if ((double)acc >= need)
			break;
	}
	if (i == DIAG_TRAVEL_BINS)
		i = DIAG_TRAVEL_BINS - 1;
	return (double)(i + 1) / 100.0 * p->wheel_travel_m[axle];
}

uint64_t diag_vel_samples(const struct diag_state *d, unsigned axle, bool comp, double lo,
			  double hi)
{
	const uint32_t *h;
	uint64_t n = 0;
	unsigned i, from, to;

	if (axle >= DIAG_AXLES)
		return 0;
	h = comp ? d->axle[axle].comp_hist : d->axle[axle].reb_hist;
	/* vel_bin(v) is the bin whose lower edge is the largest edge <= v */
	from = vel_bin(lo);
	to = isinf(hi) ? DIAG_VEL_BINS : vel_bin(hi);
	for (i = from; i < to; i++)
		n += h[i];
	return n;
}

/* The low- and high-speed regimes of docs/physics.md, m/s. */
#define LS_LO_M_PER_S 0.01
#define LS_HI_M_PER_S 0.1
#define HS_LO_M_PER_S 0.5

struct sink {
	struct adv_finding *out;
	size_t max;
	size_t n;
};

static void emit(struct sink *s, enum adv_code code, unsigned axle, double value, double limit,
		 double aux0, double aux1, double aux2)
{
	const struct adv_code_info *info = adv_code_info(code);

	if (s->n < s->max) {
		struct adv_finding *f = &s->out[s->n];

		f->code = code;
		f->axle = (uint8_t)axle;
		f->value = value;
		f->limit = limit;
		f->aux[0] = aux0;
		f->aux[1] = aux1;
		f->aux[2] = aux2;
		f->knob = info->knob;
		f->clicks = info->clicks;
		f->adj_unit = 0;
	}
	s->n++;
}

static void wallow_rule(const struct diag_state *d, const struct diag_params *p, unsigned i,
			double km, struct sink *s)
{
	double travel = p->wheel_travel_m[i];
	uint64_t ls = diag_vel_samples(d, i, true, LS_LO_M_PER_S, LS_HI_M_PER_S);
	uint64_t all = diag_vel_samples(d, i, true, LS_LO_M_PER_S, INFINITY);
	double p50, share;

	if (diag_samples(d, i) == 0 || all == 0)
		return;
	/* a whole % (a bin edge): drop the rounding noise of the round trip through metres so
	 * that 45 % is not above a 45 % limit */
	p50 = round(100.0 * diag_travel_quantile_m(d, p, i, 0.5) / travel * 1e6) / 1e6;
	share = 100.0 * (double)ls / (double)all;
	if (p50 > p->wallow_p50_pct && share >= p->wallow_ls_share_pct)
		emit(s, ADV_CODE_WALLOW, i, p50, p->wallow_p50_pct, share,
		     100.0 * diag_travel_quantile_m(d, p, i, 0.95) / travel, km);
}

static void harsh_rule(const struct diag_state *d, const struct diag_params *p, unsigned i,
		       double km, struct sink *s)
{
	uint64_t comp = diag_vel_samples(d, i, true, HS_LO_M_PER_S, INFINITY);
	uint64_t reb = diag_vel_samples(d, i, false, HS_LO_M_PER_S, INFINITY);
	double ratio;

	if (reb < p->harsh_min_samples)
		return;
	ratio = (double)comp / (double)reb;
	if (ratio < p->harsh_max_ratio)
		emit(s, ADV_CODE_HARSH, i, ratio, p->harsh_max_ratio, (double)comp, (double)reb,
		     km);
}

static void axle_rules(const struct diag_state *d, const struct diag_params *p, unsigned i,
		       struct sink *s)
{
	const struct diag_axle *a = &d->axle[i];
	double km = d->distance_m / 1000.0, travel = p->wheel_travel_m[i];
	double max_pct = 100.0 * a->travel_max_m / travel;

	if (km >= p->min_km && km > 0.0) {
		double rate = a->bottom_outs / km;

		if (a->bottom_outs >= p->min_events && rate > p->bottom_max_per_km)
			emit(s, ADV_CODE_BOTTOM_OUT, i, rate, p->bottom_max_per_km, a->bottom_outs,
			     km, max_pct);
		if (diag_samples(d, i) > 0 && max_pct < p->unused_max_pct)
			emit(s, ADV_CODE_TRAVEL_UNUSED, i, max_pct, p->unused_max_pct,
			     100.0 * diag_travel_quantile_m(d, p, i, 0.95) / travel, km, NAN);
		rate = a->top_outs / km;
		if (a->top_outs >= p->min_events && rate > p->topout_max_per_km)
			emit(s, ADV_CODE_TOP_OUT, i, rate, p->topout_max_per_km, a->top_outs, km,
			     NAN);
		wallow_rule(d, p, i, km, s);
		harsh_rule(d, p, i, km, s);
	}
	if (a->packing_events >= p->packing_min_events)
		emit(s, ADV_CODE_PACKING, i, a->packing_max_rise_m * 1000.0,
		     p->packing_rise_pct / 100.0 * travel * 1000.0, a->packing_events, NAN, NAN);
	if (i == 0 && a->dive_events >= p->dive_min_events) {
		double ratio = a->dive_ratio_sum / a->dive_events;

		if (ratio > p->dive_max_ratio)
			emit(s, ADV_CODE_BRAKE_DIVE, i, 100.0 * ratio, 100.0 * p->dive_max_ratio,
			     a->dive_last_m * 1000.0, a->dive_last_pred_m * 1000.0, a->dive_events);
	}
	if (a->bounces >= p->bounce_min_events) {
		double zeta = a->bounce_zeta_sum / a->bounces;
		double os = 100.0 * a->bounce_os_sum / a->bounces;
		double settle = a->bounce_settle_s_sum / a->bounces;

		if (zeta < p->zeta_lo)
			emit(s, ADV_CODE_REBOUND_FAST, i, zeta, p->zeta_lo, os, settle, a->bounces);
		else if (zeta > p->zeta_hi)
			emit(s, ADV_CODE_REBOUND_SLOW, i, zeta, p->zeta_hi, os, settle, a->bounces);
	}
	if (a->have_oil) {
		double r = diag_viscosity_ratio(a->oil_c, p->fade_ref_c, p->fade_per_c);

		if (r < p->fade_min_ratio)
			emit(s, ADV_CODE_FADE, i, 100.0 * r, 100.0 * p->fade_min_ratio, a->oil_c,
			     p->fade_ref_c, NAN);
	}
}

size_t diag_findings(const struct diag_state *d, const struct diag_params *p,
		     struct adv_finding *out, size_t max)
{
	struct sink s = { out, out ? max : 0, 0 };
	unsigned i;

	for (i = 0; i < DIAG_AXLES; i++)
		axle_rules(d, p, i, &s);
	return s.n;
}
