/* SPDX-License-Identifier: MIT */
/*
 * cond: the conditioning filters (see cond.h). Owns only the arithmetic; the decisions about
 * which samples reach a filter belong to plaus and ctl. No I/O, no clock, no allocation.
 */
#include "core/cond.h"

#include <math.h>

void cond_biquad_lowpass(struct cond_biquad *bq, double cutoff_hz, double rate_hz)
{
	double k = tan(M_PI * cutoff_hz / rate_hz);
	double norm = 1.0 / (1.0 + M_SQRT2 * k + k * k);

	bq->b0 = k * k * norm;
	bq->b1 = 2.0 * bq->b0;
	bq->b2 = bq->b0;
	bq->a1 = 2.0 * (k * k - 1.0) * norm;
	bq->a2 = (1.0 - M_SQRT2 * k + k * k) * norm;
	bq->z1 = 0.0;
	bq->z2 = 0.0;
}

void cond_biquad_settle(struct cond_biquad *bq, double u)
{
	bq->z2 = (bq->b2 - bq->a2) * u;
	bq->z1 = (bq->b1 - bq->a1) * u + bq->z2;
}

double cond_biquad_run(struct cond_biquad *bq, double x)
{
	double y = bq->b0 * x + bq->z1;

	bq->z1 = bq->b1 * x - bq->a1 * y + bq->z2;
	bq->z2 = bq->b2 * x - bq->a2 * y;
	return y;
}

static void biquad_resp(const struct cond_biquad *bq, double f_hz, double rate_hz, double *re,
			double *im)
{
	double w = 2.0 * M_PI * f_hz / rate_hz;
	double c1 = cos(w), s1 = sin(w), c2 = cos(2.0 * w), s2 = sin(2.0 * w);
	double nr = bq->b0 + bq->b1 * c1 + bq->b2 * c2, ni = -bq->b1 * s1 - bq->b2 * s2;
	double dr = 1.0 + bq->a1 * c1 + bq->a2 * c2, di = -bq->a1 * s1 - bq->a2 * s2;
	double dd = dr * dr + di * di;

	*re = (nr * dr + ni * di) / dd;
	*im = (ni * dr - nr * di) / dd;
}

double cond_biquad_mag(const struct cond_biquad *bq, double f_hz, double rate_hz)
{
	double re, im;

	biquad_resp(bq, f_hz, rate_hz, &re, &im);
	return sqrt(re * re + im * im);
}

double cond_biquad_phase(const struct cond_biquad *bq, double f_hz, double rate_hz)
{
	double re, im;

	biquad_resp(bq, f_hz, rate_hz, &re, &im);
	return atan2(im, re);
}

void cond_deriv_init(struct cond_deriv *d, double cutoff_hz, double rate_hz, uint64_t reset_gap_us)
{
	*d = (struct cond_deriv){ .reset_gap_us = reset_gap_us };
	cond_biquad_lowpass(&d->lp, cutoff_hz, rate_hz);
}

double cond_deriv_push(struct cond_deriv *d, double x, uint64_t t_us)
{
	if (!d->have || t_us <= d->last_us ||
	    (d->reset_gap_us && t_us - d->last_us >= d->reset_gap_us)) {
		if (d->have)
			d->n_resets++;
		d->have = true;
		d->last_x = x;
		d->last_us = t_us;
		cond_biquad_settle(&d->lp, 0.0);
		d->rate = 0.0;
		return d->rate;
	}
	double raw = (x - d->last_x) * 1e6 / (double)(t_us - d->last_us);

	d->last_x = x;
	d->last_us = t_us;
	d->rate = cond_biquad_run(&d->lp, raw);
	return d->rate;
}

double cond_deriv_rel_mag(const struct cond_deriv *d, double f_hz, double rate_hz)
{
	double w = 2.0 * M_PI * f_hz;
	/* |1 - exp(-jwT)| / T = 2 sin(wT/2) / T */
	double diff = 2.0 * sin(w / (2.0 * rate_hz)) * rate_hz;

	return diff / w * cond_biquad_mag(&d->lp, f_hz, rate_hz);
}

void cond_clock_init(struct cond_clock *k, uint64_t period_us, uint64_t gap_us)
{
	*k = (struct cond_clock){ .period_us = period_us ? period_us : 1, .gap_us = gap_us };
}

uint64_t cond_clock_tick(struct cond_clock *k, uint64_t rx_us, bool lost, bool *ret_gap)
{
	uint64_t last = k->last_rx_us, dt = rx_us - last;
	bool gap = !last || (k->gap_us && dt >= k->gap_us);

	if (last && rx_us <= last)
		return 0;
	if (ret_gap)
		*ret_gap = gap;
	k->last_rx_us = rx_us;
	if (gap && last)
		k->n_gaps++;
	if (!last) {
		k->t_us += k->period_us;
	} else if (gap) {
		k->t_us += dt;
	} else if (lost) {
		uint64_t n = (dt + k->period_us / 2) / k->period_us;

		k->t_us += (n < 2 ? 2 : n) * k->period_us;
	} else {
		k->t_us += k->period_us;
	}
	return k->t_us;
}

void cond_hp1_init(struct cond_hp1 *h, double corner_hz, double rate_hz)
{
	*h = (struct cond_hp1){ .a = 1.0 / (1.0 + 2.0 * M_PI * corner_hz / rate_hz) };
}

double cond_hp1_run(struct cond_hp1 *h, double x)
{
	if (!h->have) {
		h->have = true;
		h->x1 = x;
		h->y1 = 0.0;
		return 0.0;
	}
	h->y1 = h->a * (h->y1 + x - h->x1);
	h->x1 = x;
	return h->y1;
}

double cond_hp1_mag(const struct cond_hp1 *h, double f_hz, double rate_hz)
{
	/* H(z) = a (1 - z^-1) / (1 - a z^-1) */
	double w = 2.0 * M_PI * f_hz / rate_hz;
	double nr = 1.0 - cos(w), ni = sin(w);
	double dr = 1.0 - h->a * cos(w), di = h->a * sin(w);

	return h->a * sqrt((nr * nr + ni * ni) / (dr * dr + di * di));
}

void cond_bodyvel_init(struct cond_bodyvel *b, double corner_hz, uint64_t reset_gap_us)
{
	*b = (struct cond_bodyvel){ .w = 2.0 * M_PI * corner_hz, .reset_gap_us = reset_gap_us };
}

double cond_bodyvel_push(struct cond_bodyvel *b, double a_m_s2, uint64_t t_us)
{
	if (!b->have || t_us <= b->last_us ||
	    (b->reset_gap_us && t_us - b->last_us >= b->reset_gap_us)) {
		b->have = true;
		b->bias = a_m_s2;
		b->vel = 0.0;
		b->accel_hp = 0.0;
		b->last_us = t_us;
		return 0.0;
	}
	double dt = (double)(t_us - b->last_us) * 1e-6;
	double k = b->w * dt;

	if (k > 1.0)
		k = 1.0;
	b->last_us = t_us;
	b->bias += (a_m_s2 - b->bias) * k;
	b->accel_hp = a_m_s2 - b->bias;
	b->vel += (b->accel_hp - b->w * b->vel) * dt;
	return b->vel;
}

void cond_swing_init(struct cond_swing *s, uint64_t window_us)
{
	*s = (struct cond_swing){ .block_us = window_us >= 2 ? window_us / 2 : 1 };
}

void cond_swing_push(struct cond_swing *s, double x, uint64_t t_us)
{
	if (s->have && t_us >= s->start_us && t_us - s->start_us < s->block_us) {
		s->lo = x < s->lo ? x : s->lo;
		s->hi = x > s->hi ? x : s->hi;
		return;
	}
	/* a new block: the one ending now is the one before it only when no block was skipped */
	s->have_prev = s->have && t_us >= s->start_us && t_us - s->start_us < 2 * s->block_us;
	s->prev_lo = s->lo;
	s->prev_hi = s->hi;
	s->start_us = t_us;
	s->lo = s->hi = x;
	s->have = true;
}

double cond_swing_pp(const struct cond_swing *s, uint64_t now_us)
{
	if (!s->have || (now_us > s->start_us && now_us - s->start_us >= 2 * s->block_us))
		return 0.0;
	/* the range of both blocks' samples together, not the larger of their ranges: a swing
	 * that one block holds only half of (a lost frame, a block that begins at a peak) still
	 * reads whole */
	if (!s->have_prev)
		return s->hi - s->lo;
	return fmax(s->hi, s->prev_hi) - fmin(s->lo, s->prev_lo);
}
