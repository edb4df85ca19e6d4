/* SPDX-License-Identifier: MIT */
/*
 * xcheck: the command-achieved and speed-against-strokes monitors (contract in xcheck.h).
 * No clock, no I/O, no allocation.
 */
#include "core/xcheck.h"

#include <math.h>
#include <string.h>

void xcheck_achieve_init(struct xcheck_achieve *a)
{
	memset(a, 0, sizeof(*a));
}

/* The commands of the last response_us at least: the current block and the one before. */
static void achieve_track(struct xcheck_achieve *a, uint64_t blk_us, double cmd, uint64_t now_us)
{
	if (!a->have) {
		a->have = true;
		a->blk_us = now_us;
		a->lo = a->hi = a->plo = a->phi = cmd;
	} else if (blk_us == 0 || now_us - a->blk_us >= blk_us) {
		/* a new block starts with the command that was in force when it began */
		a->plo = a->lo;
		a->phi = a->hi;
		a->blk_us = now_us;
		a->lo = fmin(a->last_cmd, cmd);
		a->hi = fmax(a->last_cmd, cmd);
	} else {
		a->lo = fmin(a->lo, cmd);
		a->hi = fmax(a->hi, cmd);
	}
	a->last_cmd = cmd;
}

void xcheck_achieve_envelope(const struct xcheck_achieve *a, double *ret_lo, double *ret_hi)
{
	*ret_lo = fmin(a->lo, a->plo);
	*ret_hi = fmax(a->hi, a->phi);
}

void xcheck_achieve_step(struct xcheck_achieve *a, const struct xcheck_achieve_cfg *cfg, double cmd,
			 bool actual_ok, double actual, uint64_t now_us)
{
	double lo, hi;

	achieve_track(a, cfg->response_us, cmd, now_us);
	if (!cfg->response_us || !actual_ok || !isfinite(actual)) {
		a->tested = a->failed = a->away = a->inside = false;
		return;
	}
	xcheck_achieve_envelope(a, &lo, &hi);
	a->tested = true;
	if (actual < lo - cfg->tol || actual > hi + cfg->tol) {
		a->inside = false;
		if (!a->away) {
			a->away = true;
			a->away_us = now_us;
		}
		if (now_us - a->away_us >= cfg->response_us)
			a->failed = true;
		/* away, not for long enough yet: no verdict (the actuator may still be moving) */
		a->tested = a->failed;
	} else {
		a->away = false;
		if (!a->inside) {
			a->inside = true;
			a->inside_us = now_us;
		}
		if (now_us - a->inside_us >= cfg->response_us)
			a->failed = false;
	}
}

void xcheck_speed_init(struct xcheck_speed *x)
{
	memset(x, 0, sizeof(*x));
}

void xcheck_speed_step(struct xcheck_speed *x, const struct xcheck_speed_cfg *cfg, bool speed_ok,
		       double speed_kph, bool excited, uint64_t now_us)
{
	bool changed;

	if (!cfg->window_us) {
		x->tested = x->failed = x->suspect = false;
		x->have_ref = false;
		return;
	}
	/* a lost speed gives no verdict; its return proves nothing until it reads moving and
	 * changes from the value it had, so a failure and the reference stay across the loss */
	if (!speed_ok) {
		x->tested = x->suspect = false;
		return;
	}
	changed = !x->have_ref || fabs(speed_kph - x->ref_kph) > cfg->frozen_kph;
	if (changed) {
		x->have_ref = true;
		x->ref_kph = speed_kph;
	}
	x->tested = false;
	if (speed_kph >= cfg->moving_kph && changed) {
		/* moving, and the reading is alive */
		x->suspect = x->failed = false;
		x->tested = true;
		return;
	}
	if (!excited) {
		x->suspect = false;
		x->tested = x->failed;
		return;
	}
	/* excited: a standstill reading, or a frozen one (the reference is the value it sticks to) */
	if (!x->suspect) {
		x->suspect = true;
		x->suspect_us = now_us;
	}
	if (now_us - x->suspect_us >= cfg->window_us)
		x->failed = true;
	x->tested = x->failed;
}
