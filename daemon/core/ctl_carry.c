/* SPDX-License-Identifier: MIT */
/*
 * ctl_carry: a reload without a blip. Moves the running core's state into a core initialised
 * on the new parameters, part by part, wherever the new parameters leave that part's meaning
 * unchanged (the same role, the same unit, the same filter rate, corner and gap); a part that
 * cannot be kept starts as it would at the old core's last step, and says so in a CTL_CARRY_*
 * bit. It never keeps what would hide a fault: a signal's pending or confirmed fault, its
 * recovery and its timeout are carried with the role. Decides nothing about the mode selection
 * (the caller's rule, ctl_set_mode_sel). Pure: no I/O, no clock, no logging, no allocation.
 */
#include "core/ctl.h"

#include <errno.h>
#include <string.h>

#include "core/ctl_internal.h"

static struct ctl_core *carry_core(struct ctl_state *st)
{
	return (struct ctl_core *)(void *)st->opaque.bytes;
}

static const struct ctl_core *carry_core_c(const struct ctl_state *st)
{
	return (const struct ctl_core *)(const void *)st->opaque.bytes;
}

/* The gap that restarts a role's filters, as ctl_intake_init() takes it. */
static uint64_t carry_gap_us(const struct ctl_core *c, int sig)
{
	return c->p.reset_gap_us ? c->p.reset_gap_us : c->pc[sig].timeout_us;
}

/* The value of role s means the same under both parameter sets. */
static bool carry_same_unit(const struct ctl_core *n, const struct ctl_core *o, int s)
{
	if (s == CTL_SIG_STROKE0 || s == CTL_SIG_STROKE1) {
		int i = s - CTL_SIG_STROKE0;

		return n->p.axle[i].stroke_kind == o->p.axle[i].stroke_kind;
	}
	if (s == CTL_SIG_BRAKE)
		return n->p.brake_kind == o->p.brake_kind;
	return true;
}

/* A role's plausibility machine; the counts since init start from 0. */
static uint32_t carry_signal(struct ctl_core *n, const struct ctl_core *o, int s)
{
	bool np = ctl_sig_present(n, s), op = ctl_sig_present(o, s);
	struct plaus *ps = &n->sig[s];

	if (!np)
		return op ? CTL_CARRY_SIGNALS : 0; /* ABSENT from ctl_core_start() */
	if (!op)
		return CTL_CARRY_SIGNALS; /* WAITING from ctl_core_start() */
	*ps = o->sig[s];
	ps->n_dup = ps->n_old = ps->n_missing = ps->n_rejected = 0;
	if (carry_same_unit(n, o, s))
		return 0;
	/* the next sample is taken as a first value: no rate or stuck-at against the old unit */
	ps->have_value = false;
	ps->stuck_since_us = 0;
	return CTL_CARRY_VALUES;
}

/* Axle i's travel, velocity and guards: the same stroke clock, filter and leverage. */
static bool carry_stroke_same(const struct ctl_core *n, const struct ctl_core *o, int i)
{
	const struct ctl_axle_params *na = &n->p.axle[i], *oa = &o->p.axle[i];

	return n->p.sig[CTL_SIG_STROKE0].cycle_us == o->p.sig[CTL_SIG_STROKE0].cycle_us &&
	       n->p.deriv_cutoff_hz == o->p.deriv_cutoff_hz &&
	       carry_gap_us(n, CTL_SIG_STROKE0) == carry_gap_us(o, CTL_SIG_STROKE0) &&
	       na->stroke_kind == oa->stroke_kind && na->leverage_ratio == oa->leverage_ratio &&
	       na->travel_mm == oa->travel_mm;
}

static bool carry_road_same(const struct ctl_core *n, const struct ctl_core *o, int i)
{
	const struct ctl_params *np = &n->p, *op = &o->p;

	return carry_stroke_same(n, o, i) && np->rough_hp_hz == op->rough_hp_hz &&
	       np->rough_lp_hz == op->rough_lp_hz && np->rough_tau_s == op->rough_tau_s &&
	       np->rough_min_kph == op->rough_min_kph;
}

static bool carry_damper_same(const struct ctl_damper_params *a, const struct ctl_damper_params *b)
{
	return a->act_min == b->act_min && a->act_max == b->act_max && a->act_step == b->act_step &&
	       a->has_hs == b->has_hs && a->invert == b->invert;
}

static uint32_t carry_axle(struct ctl_core *n, const struct ctl_core *o, int i)
{
	struct ctl_axle_rt *na = &n->ax[i];
	const struct ctl_axle_rt *oa = &o->ax[i];
	uint32_t reset = 0;

	if (carry_stroke_same(n, o, i)) {
		na->clk = oa->clk;
		na->deriv = oa->deriv;
		na->have_stroke = oa->have_stroke;
		na->travel_mm = oa->travel_mm;
		na->travel_pct = oa->travel_pct;
		na->wheel_vel_mm_s = oa->wheel_vel_mm_s;
		na->shaft_vel_mm_s = oa->shaft_vel_mm_s;
		na->vrel_ms_m2_s2 = oa->vrel_ms_m2_s2;
		na->vrel_ms_us = oa->vrel_ms_us;
		na->bo_on = oa->bo_on;
		na->to_on = oa->to_on;
		na->bo_trig_us = oa->bo_trig_us;
		na->to_trig_us = oa->to_trig_us;
	} else if (oa->have_stroke) {
		reset |= CTL_CARRY_STROKE_FILTER;
	}
	if (n->p.body_hp_hz == o->p.body_hp_hz &&
	    carry_gap_us(n, CTL_SIG_ACCEL0 + i) == carry_gap_us(o, CTL_SIG_ACCEL0 + i))
		na->body = oa->body;
	else if (oa->body.have)
		reset |= CTL_CARRY_BODY_FILTER;
	if (carry_road_same(n, o, i)) {
		/* the estimate carries over; the new quarter car's gain table is the one ctl_init
		 * made (copied, not made again: it is most of a core's start, and this runs in the
		 * swap) */
		struct roadclass fresh = n->rc[i];

		n->rc[i] = o->rc[i];
		roadclass_take_plant(&n->rc[i], &fresh);
	} else if (o->rc[i].n_blk) {
		reset |= CTL_CARRY_ROAD;
	}
	if (ctl_sig_present(n, CTL_SIG_TEMP0 + i) && ctl_sig_present(o, CTL_SIG_TEMP0 + i)) {
		/* the cached factor is for the new reference (ctl_setting recomputes it) */
		na->temp_on = oa->temp_on;
		na->temp_c = oa->temp_c;
	}
	if (ctl_sig_present(n, CTL_SIG_DAMPER0 + i) && ctl_sig_present(o, CTL_SIG_DAMPER0 + i)) {
		na->damper_fault = oa->damper_fault;
		/* the actual setting and the commands' envelope are in the damper's own units */
		na->damper_have = oa->damper_have;
		na->damper_act = oa->damper_act;
		na->ach = oa->ach;
	}
	if (carry_damper_same(&n->p.axle[i].damper, &o->p.axle[i].damper)) {
		na->q_have = oa->q_have;
		na->q = oa->q;
	} else if (oa->q_have) {
		reset |= CTL_CARRY_QUANT;
	}
	return reset;
}

/* The vehicle's speed, its acceleration filter and the brake. */
static uint32_t carry_vehicle(struct ctl_core *n, const struct ctl_core *o)
{
	const struct ctl_params *np = &n->p, *op = &o->p;

	if (ctl_sig_present(n, CTL_SIG_BRAKE) && ctl_sig_present(o, CTL_SIG_BRAKE) &&
	    np->brake_kind == op->brake_kind)
		n->brake_value = o->brake_value;
	n->speed_kph = o->speed_kph;
	if (ctl_sig_present(n, CTL_SIG_SPEED) && ctl_sig_present(o, CTL_SIG_SPEED))
		n->xspeed = o->xspeed; /* a latched implausible speed stays implausible */
	n->last_speed_us = o->last_speed_us;
	n->last_speed_kph = o->last_speed_kph;
	memcpy(n->speed_hist_us, o->speed_hist_us, sizeof(n->speed_hist_us));
	memcpy(n->speed_hist_kph, o->speed_hist_kph, sizeof(n->speed_hist_kph));
	n->n_speed_hist = o->n_speed_hist;
	if (np->sig[CTL_SIG_SPEED].cycle_us == op->sig[CTL_SIG_SPEED].cycle_us &&
	    np->accel_cutoff_hz == op->accel_cutoff_hz &&
	    carry_gap_us(n, CTL_SIG_SPEED) == carry_gap_us(o, CTL_SIG_SPEED)) {
		n->speed_clk = o->speed_clk;
		n->accel = o->accel;
		n->accel_m_s2 = o->accel_m_s2;
		return 0;
	}
	return o->accel.have ? CTL_CARRY_SPEED_FILTER : 0;
}

/*
 * The rear-wheel preview's road record: kept when both cores have the preview on the same front
 * quarter car and wheelbase; the new core's distance starts again from 0, so the record is
 * rebased by the old one's.
 */
static uint32_t carry_preview(struct ctl_core *n, const struct ctl_core *o)
{
	const struct ctl_preview_plant *a = &n->pv.pl, *b = &o->pv.pl;

	if (!o->p.preview_window_us || !o->pv.have)
		return 0;
	if (!n->p.preview_window_us || a->tyre_n_per_m != b->tyre_n_per_m ||
	    a->wheel_n_per_m != b->wheel_n_per_m || a->unsprung_kg != b->unsprung_kg ||
	    a->static_tyre_n != b->static_tyre_n || a->wheelbase_m != b->wheelbase_m)
		return n->p.preview_window_us ? CTL_CARRY_PREVIEW : 0;
	n->pv = o->pv;
	ctl_preview_rebase(&n->pv, o->distance_m - n->distance_m);
	return 0;
}

int ctl_carry(struct ctl_state *st, const struct ctl_state *old, uint32_t *ret_reset)
{
	struct ctl_core *n = carry_core(st);
	const struct ctl_core *o = carry_core_c(old);
	uint64_t now_us = o->last_now_us;
	uint32_t reset = 0;

	if (n->magic != CTL_MAGIC || o->magic != CTL_MAGIC || n->started)
		return -EINVAL;
	if (ret_reset)
		*ret_reset = 0;
	if (!o->started)
		return 0;
	ctl_core_start(n, now_us);
	n->last_now_us = now_us;
	for (int s = 0; s < CTL_SIG_COUNT; s++)
		reset |= carry_signal(n, o, s);
	if (n->p.n_axles == o->p.n_axles) {
		n->fs = o->fs;
		n->last_fs = o->last_fs;
		for (int i = 0; i < n->p.n_axles; i++)
			reset |= carry_axle(n, o, i);
	} else {
		reset |= CTL_CARRY_FAILSAFE | CTL_CARRY_STROKE_FILTER | CTL_CARRY_ROAD;
	}
	reset |= carry_vehicle(n, o);
	reset |= carry_preview(n, o);
	n->ad = o->ad;
	n->rough = o->rough;
	n->sm = o->sm;
	n->mode_switched_once = o->mode_switched_once;
	n->mode_changed_us = o->mode_changed_us;
	n->mode_req_bad = o->mode_req_bad;
	n->key = o->key;
	n->have_key = o->have_key;
	/* the next command one new period after the last one (the old schedule's) */
	n->next_cmd_us = o->next_cmd_us - o->p.cmd_period_us + n->p.cmd_period_us;
	n->deadline_us = o->deadline_us < n->next_cmd_us ? o->deadline_us : n->next_cmd_us;
	if (ret_reset)
		*ret_reset = reset;
	return 0;
}

const char *ctl_carry_name(unsigned int bit)
{
	static const char *const names[CTL_CARRY_COUNT] = {
		"fail-safe",	  "signals",	       "values",
		"stroke filters", "body filters",      "speed filter",
		"road estimate",  "output hysteresis", "road preview",
	};

	return bit < CTL_CARRY_COUNT ? names[bit] : "?";
}
