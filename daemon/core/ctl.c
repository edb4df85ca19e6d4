/* SPDX-License-Identifier: MIT */
/*
 * ctl: the control core's step: takes the samples in, conditions them, runs the plausibility
 * and fail-safe machines, selects the mode, applies the overlays in their priority and fills the
 * output. Owns the decisions; the filters (cond), the signal judgement (plaus), the fail-safe
 * combination (failsafe) and the road-class estimate (roadclass) are separate modules.
 * Pure: no I/O, no clock, no logging, no allocation; everything lives in the caller's state.
 */
#include "core/ctl.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "core/ctl_internal.h"
#include "core/e2e.h"

_Static_assert(E2E_STATUS_NONE == 0, "ctl_sample.e2e_status 0 means no E2E");

/* The overlays whose entering or leaving counts as a mode switch and is sent at once. */
#define CTL_KEY_REASONS                                                                            \
	(CTL_REASON_FAILSAFE | CTL_REASON_BOTTOM_OUT | CTL_REASON_ANTI_DIVE | CTL_REASON_TOP_OUT | \
	 CTL_REASON_ROUGH | CTL_REASON_SPEED_MAP | CTL_REASON_LAW)

static struct ctl_core *core(struct ctl_state *st)
{
	return (struct ctl_core *)(void *)st->opaque.bytes;
}

static const struct ctl_core *core_c(const struct ctl_state *st)
{
	return (const struct ctl_core *)(const void *)st->opaque.bytes;
}

static double clampd(double v, double lo, double hi)
{
	return v < lo ? lo : (v > hi ? hi : v);
}

static uint64_t min_u64(uint64_t a, uint64_t b)
{
	return a < b ? a : b;
}

static void plaus_cfg_from(struct plaus_cfg *c, const struct ctl_signal_params *sp,
			   const struct ctl_params *p)
{
	*c = (struct plaus_cfg){
		.min = sp->min - sp->tolerance,
		.max = sp->max + sp->tolerance,
		.max_rate_per_s = sp->max_rate_per_s,
		.stuck_us = sp->stuck_us,
		.stuck_tolerance = sp->stuck_tolerance,
		.timeout_us = sp->cycle_us ? ctl_timeout_us(sp) : sp->timeout_us,
		.cycle_us = sp->cycle_us,
		.confirm_us = p->ftt_us - p->reaction_us,
		.recover_n = p->recover_n,
		.recover_hold_us = p->recover_hold_us,
	};
}

int ctl_init(struct ctl_state *st, const struct ctl_params *p)
{
	struct ctl_core *c = core(st);

	if (ctl_params_check(p, NULL, 0))
		return -EINVAL;
	memset(st, 0, sizeof(*st));
	c->p = *p;
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		bool second = s == CTL_SIG_STROKE1 || s == CTL_SIG_ACCEL1 || s == CTL_SIG_TEMP1 ||
			      s == CTL_SIG_DAMPER1;

		plaus_cfg_from(&c->pc[s], &p->sig[s], p);
		c->present[s] = p->sig[s].present && (!second || p->n_axles > 1);
	}

	double stroke_hz = 1e6 / p->sig[CTL_SIG_STROKE0].cycle_us;
	uint64_t gap = p->reset_gap_us ? p->reset_gap_us : c->pc[CTL_SIG_STROKE0].timeout_us;

	for (int i = 0; i < p->n_axles; i++) {
		struct ctl_axle_rt *a = &c->ax[i];

		cond_deriv_init(&a->deriv, p->deriv_cutoff_hz, stroke_hz, gap);
		cond_bodyvel_init(&a->body, p->body_hp_hz,
				  p->reset_gap_us ? p->reset_gap_us
						  : c->pc[CTL_SIG_ACCEL0 + i].timeout_us);
		a->temp_c = p->temp_ref_c;
		a->temp_factor_c = p->temp_ref_c;
		a->temp_factor = 1.0;
		roadclass_init(&c->rc[i], &a->deriv, stroke_hz, p->rough_hp_hz, p->rough_lp_hz,
			       p->rough_tau_s, p->rough_min_kph, gap);
		/* ranges checked by ctl_params_check: cannot fail */
		(void)roadclass_set_plant(&c->rc[i],
					  &(struct roadclass_plant){
						  .tyre_n_per_m = p->tyre_rate_n_per_mm[i] * 1e3,
						  .wheel_n_per_m = p->wheel_rate_n_per_mm[i] * 1e3,
						  .sprung_kg = p->sprung_mass_kg[i],
						  .unsprung_kg = p->unsprung_mass_kg[i],
						  .c_min_ns_m = p->axle[i].damper.c_min_ns_m,
						  .c_max_ns_m = p->axle[i].damper.c_max_ns_m,
					  });
	}
	cond_deriv_init(&c->accel, p->accel_cutoff_hz, 1e6 / p->sig[CTL_SIG_SPEED].cycle_us,
			p->reset_gap_us ? p->reset_gap_us : c->pc[CTL_SIG_SPEED].timeout_us);
	c->mode_sel = p->default_mode;
	c->mode_req = CTL_MODE_NONE;
	c->mode_base = p->default_mode == CTL_MODE_AUTO ? p->auto_base_mode : p->default_mode;
	c->magic = CTL_MAGIC;
	return 0;
}

static bool sig_present(const struct ctl_core *c, int s)
{
	return c->present[s];
}

/* Sort the indices of n samples by receive time (insertion sort: batches are nearly sorted). */
static void sort_idx(const struct ctl_sample *s, unsigned int n, uint8_t *idx)
{
	for (unsigned int i = 0; i < n; i++) {
		unsigned int j = i;

		while (j && s[idx[j - 1]].rx_us > s[i].rx_us) {
			idx[j] = idx[j - 1];
			j--;
		}
		idx[j] = (uint8_t)i;
	}
}

/* Hand the samples of one role to its plausibility machine in time order; cb on each accepted. */
typedef void (*ctl_take_fn)(struct ctl_core *c, int sig, double value, uint64_t rx_us,
			    uint8_t flags);

static void take_all(struct ctl_core *c, int sig, const struct ctl_sample *s, unsigned int n,
		     unsigned int max, uint64_t now_us, bool moving, ctl_take_fn cb)
{
	uint8_t idx[CTL_IN_MAX_STROKE];

	if (!sig_present(c, sig) || !n)
		return;
	if (n > max)
		n = max;
	sort_idx(s, n, idx);
	for (unsigned int k = 0; k < n; k++) {
		const struct ctl_sample *x = &s[idx[k]];

		if (x->rx_us > now_us) {
			c->n_future++;
			continue;
		}
		if (plaus_sample(&c->sig[sig], &c->pc[sig], x->value, x->rx_us, x->e2e_status,
				 x->flags & CTL_SAMPLE_INVALID, moving) == PLAUS_ACCEPT &&
		    cb)
			cb(c, sig, x->value, x->rx_us, x->flags);
	}
}

static void on_speed(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)sig;
	(void)flags;
	c->accel_m_s2 = cond_deriv_push(&c->accel, v, rx_us) / 3.6;
	if (c->last_speed_us && rx_us > c->last_speed_us &&
	    rx_us - c->last_speed_us < c->pc[CTL_SIG_SPEED].timeout_us) {
		double dt = (double)(rx_us - c->last_speed_us) * 1e-6;

		c->distance_m += (v + c->last_speed_kph) / 2.0 / 3.6 * dt;
	}
	c->last_speed_us = rx_us;
	c->last_speed_kph = v;
	c->speed_kph = v;
}

static void on_brake(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)sig;
	(void)rx_us;
	(void)flags;
	c->brake_value = v;
}

static void on_accel(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)flags;
	cond_bodyvel_push(&c->ax[sig - CTL_SIG_ACCEL0].body, v, rx_us);
}

static void on_temp(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)rx_us;
	(void)flags;
	c->ax[sig - CTL_SIG_TEMP0].temp_c = v;
}

static void on_damper(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)v;
	(void)rx_us;
	c->ax[sig - CTL_SIG_DAMPER0].damper_fault = flags & CTL_SAMPLE_FAULT;
}

static void on_mode_req(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	(void)sig;
	(void)rx_us;
	(void)flags;
	double r = nearbyint(v);

	if (r != v || !((r >= 0 && r < c->p.n_modes) || r == CTL_MODE_AUTO)) {
		c->mode_req_bad = true;
		return;
	}
	c->mode_req_bad = false;
	c->mode_req = (uint8_t)r;
}

static bool speed_valid(const struct ctl_core *c)
{
	return plaus_usable(&c->sig[CTL_SIG_SPEED]);
}

/*
 * The estimate that is reported and acts: the front axle's, whose wheel hop (about 28 Hz on the
 * e-scooter) lies well above the band, so its wheel follows the road there; the rear's hub-motor
 * wheel hops at about 16 Hz, close above the band, where its travel is amplified. The rear's
 * own estimate takes over only while the front stroke is unusable.
 */
static const struct roadclass *road_est(const struct ctl_core *c)
{
	if (c->p.n_axles > 1 && !plaus_usable(&c->sig[CTL_SIG_STROKE0]) &&
	    plaus_usable(&c->sig[CTL_SIG_STROKE1]))
		return &c->rc[1];
	return &c->rc[0];
}

static double c_of_setting(const struct ctl_damper_params *d, double s);

/*
 * The wheel-referred damping acting on axle i for the roughness estimate: the last setting
 * sent (the safe setting before the first), the mean of its compression and rebound valves,
 * since the travel in the band reverses many times per body cycle and meets both.
 */
static double road_damping_ns_m(const struct ctl_core *c, int i)
{
	const struct ctl_axle_rt *a = &c->ax[i];
	const struct ctl_setting *s = a->q_have ? &a->q : &c->p.axle[i].safe;

	return c_of_setting(&c->p.axle[i].damper, (s->comp_ls + s->rebound) / 2.0);
}

static void on_stroke(struct ctl_core *c, int sig, double v, uint64_t rx_us, uint8_t flags)
{
	int i = sig - CTL_SIG_STROKE0;
	const struct ctl_axle_params *ap = &c->p.axle[i];
	struct ctl_axle_rt *a = &c->ax[i];
	const struct ctl_params *p = &c->p;

	(void)flags;
	a->travel_mm = ap->stroke_kind == CTL_STROKE_SHOCK ? v * ap->leverage_ratio : v;
	a->travel_pct = a->travel_mm / ap->travel_mm * 100.0;
	a->wheel_vel_mm_s = cond_deriv_push(&a->deriv, a->travel_mm, rx_us);
	a->shaft_vel_mm_s = a->wheel_vel_mm_s / ap->leverage_ratio;
	a->have_stroke = true;
	if (speed_valid(c)) {
		roadclass_set_damping(&c->rc[i], road_damping_ns_m(c, i));
		roadclass_push(&c->rc[i], a->travel_mm, c->speed_kph, rx_us);
	}

	/* The guards trigger on every sample so a hit between two steps is not missed. */
	if (a->travel_pct >= p->bo_travel_pct ||
	    (a->travel_pct >= p->bo_fast_travel_pct && a->wheel_vel_mm_s >= p->bo_fast_vel_mm_s)) {
		a->bo_on = true;
		a->bo_trig_us = rx_us;
	}
	if (-a->wheel_vel_mm_s >= p->to_vel_on_mm_s) {
		a->to_on = true;
		a->to_trig_us = rx_us;
	}
}

static void take_inputs(struct ctl_core *c, const struct ctl_inputs *in, uint64_t now_us)
{
	bool moving;

	take_all(c, CTL_SIG_SPEED, in->speed, in->n_speed, CTL_IN_MAX_OTHER, now_us, false,
		 on_speed);
	moving = speed_valid(c) && c->speed_kph >= c->p.moving_kph;
	take_all(c, CTL_SIG_BRAKE, in->brake, in->n_brake, CTL_IN_MAX_OTHER, now_us, false,
		 on_brake);
	take_all(c, CTL_SIG_MODE_REQ, in->mode_req, in->n_mode_req, CTL_IN_MAX_OTHER, now_us, false,
		 on_mode_req);
	for (int i = 0; i < c->p.n_axles; i++) {
		take_all(c, CTL_SIG_ACCEL0 + i, in->accel[i], in->n_accel[i], CTL_IN_MAX_OTHER,
			 now_us, moving, on_accel);
		take_all(c, CTL_SIG_TEMP0 + i, in->temp[i], in->n_temp[i], CTL_IN_MAX_OTHER, now_us,
			 false, on_temp);
		take_all(c, CTL_SIG_DAMPER0 + i, in->damper[i], in->n_damper[i], CTL_IN_MAX_OTHER,
			 now_us, false, on_damper);
		take_all(c, CTL_SIG_STROKE0 + i, in->stroke[i], in->n_stroke[i], CTL_IN_MAX_STROKE,
			 now_us, moving, on_stroke);
	}
}

/* Hysteresis is in want_on/want_off; the dwell blocks a change until it has lasted long enough. */
static void ovl_update(struct ctl_ovl *o, bool want_on, bool want_off, uint64_t now_us,
		       uint64_t min_on_us, uint64_t min_off_us)
{
	if (!o->on && want_on && now_us - o->changed_us >= min_off_us) {
		o->on = true;
		o->changed_us = now_us;
	} else if (o->on && want_off && now_us - o->changed_us >= min_on_us) {
		o->on = false;
		o->changed_us = now_us;
	}
}

static void ovl_force_off(struct ctl_ovl *o, uint64_t now_us)
{
	if (o->on) {
		o->on = false;
		o->changed_us = now_us;
	}
}

/* Brake input as a level: 1/0 for a switch, bar for a pressure sensor, 0 when not usable. */
static double brake_level(const struct ctl_core *c)
{
	if (!plaus_usable(&c->sig[CTL_SIG_BRAKE]))
		return 0.0;
	if (c->p.brake_kind == CTL_BRAKE_SWITCH)
		return c->brake_value >= 0.5 ? 1.0 : 0.0;
	return c->brake_value;
}

/* Deceleration anti-dive works with, m/s^2 (>= 0). */
static double braking_decel(const struct ctl_core *c)
{
	const struct ctl_params *p = &c->p;
	double lvl = brake_level(c), a = 0.0;

	if (p->brake_kind == CTL_BRAKE_PRESSURE)
		a = lvl * p->ad_bar_decel_m_s2;
	if (speed_valid(c)) {
		if (-c->accel_m_s2 > a)
			a = -c->accel_m_s2;
	} else if (p->brake_kind == CTL_BRAKE_SWITCH && lvl > 0.0) {
		a = p->ad_switch_decel_m_s2;
	}
	return a;
}

static void update_overlays(struct ctl_core *c, uint64_t now_us)
{
	const struct ctl_params *p = &c->p;
	bool sv = speed_valid(c);
	double decel = sv ? -c->accel_m_s2 : 0.0;
	bool fast_enough = !sv || c->speed_kph >= p->ad_min_kph;

	/* anti-dive */
	double lvl = brake_level(c);
	bool sw = p->brake_kind == CTL_BRAKE_SWITCH;
	bool on = fast_enough && ((sw && lvl > 0.0) || (!sw && lvl >= p->ad_pressure_on_bar) ||
				  (sv && decel >= p->ad_decel_on_m_s2));
	bool still = (sw && lvl > 0.0) || (!sw && lvl > p->ad_pressure_off_bar) ||
		     (sv && decel > p->ad_decel_off_m_s2);

	ovl_update(&c->ad, on, !still || !fast_enough, now_us, p->ad_min_on_us, p->ad_min_off_us);

	/* road roughness: speed-dependent, dropped at once when the speed is lost */
	if (!sv) {
		ovl_force_off(&c->rough, now_us);
		ovl_force_off(&c->sm, now_us);
	} else {
		uint8_t cls = road_est(c)->cls;
		bool known = cls != ROADCLASS_UNKNOWN;

		ovl_update(&c->rough, known && cls >= p->rough_class_on,
			   !known || cls <= p->rough_class_off, now_us, p->rough_dwell_us,
			   p->rough_dwell_us);
		ovl_update(&c->sm, c->speed_kph >= p->sm_on_kph, c->speed_kph < p->sm_off_kph,
			   now_us, 0, 0);
	}

	for (int i = 0; i < p->n_axles; i++) {
		struct ctl_axle_rt *a = &c->ax[i];

		if (a->bo_on && now_us - a->bo_trig_us >= p->bo_hold_us &&
		    a->travel_pct < p->bo_exit_pct)
			a->bo_on = false;
		if (a->to_on && now_us - a->to_trig_us >= p->to_hold_us &&
		    -a->wheel_vel_mm_s < p->to_vel_off_mm_s)
			a->to_on = false;
		if (!plaus_usable(&c->sig[CTL_SIG_TEMP0 + i])) {
			a->temp_on = false;
		} else {
			double d = fabs(a->temp_c - p->temp_ref_c);

			if (d >= p->temp_deadband_c && d > 0.0)
				a->temp_on = true;
			else if (d < p->temp_deadband_c / 2.0 || d == 0.0)
				a->temp_on = false;
		}
	}
}

static void update_mode(struct ctl_core *c, uint64_t now_us, uint32_t *reason)
{
	const struct ctl_params *p = &c->p;

	if (c->mode_req != CTL_MODE_NONE && c->mode_req != c->mode_sel) {
		if (!c->mode_switched_once || now_us - c->mode_changed_us >= p->mode_dwell_us) {
			c->mode_sel = c->mode_req;
			c->mode_changed_us = now_us;
			c->mode_switched_once = true;
		} else {
			*reason |= CTL_REASON_MODE_HELD;
		}
	}
	c->mode_base = c->mode_sel == CTL_MODE_AUTO ? p->auto_base_mode : c->mode_sel;
}

static void add_setting(struct ctl_setting *s, const struct ctl_setting *o, double k)
{
	s->comp_ls += o->comp_ls * k;
	s->comp_hs += o->comp_hs * k;
	s->rebound += o->rebound * k;
}

static void speed_map(const struct ctl_params *p, int axle, double kph, struct ctl_setting *s)
{
	const struct ctl_speed_point *m = p->speed_map;
	int n = p->n_speed_points;

	if (kph <= m[0].speed_kph) {
		add_setting(s, &m[0].offset[axle], 1.0);
		return;
	}
	for (int i = 1; i < n; i++) {
		if (kph <= m[i].speed_kph) {
			double f =
				(kph - m[i - 1].speed_kph) / (m[i].speed_kph - m[i - 1].speed_kph);

			add_setting(s, &m[i - 1].offset[axle], 1.0 - f);
			add_setting(s, &m[i].offset[axle], f);
			return;
		}
	}
	add_setting(s, &m[n - 1].offset[axle], 1.0);
}

/* Setting giving damping coefficient c (wheel-referred, linear model), not clipped. */
static double setting_of_c(const struct ctl_damper_params *d, double c)
{
	return d->act_min +
	       (c - d->c_min_ns_m) / (d->c_max_ns_m - d->c_min_ns_m) * (d->act_max - d->act_min);
}

static double c_of_setting(const struct ctl_damper_params *d, double s)
{
	return d->c_min_ns_m +
	       (s - d->act_min) / (d->act_max - d->act_min) * (d->c_max_ns_m - d->c_min_ns_m);
}

/*
 * Both channels of a split law: the one that pulls the body down (rebound, when up is true)
 * or pushes it up (compression) gets the coefficient giving force_n at the current stroke
 * velocity (floored), the other act_min + sky_soft. Both are set, so when the stroke reverses
 * between two commands (wheel hop is 15-30 Hz, the command 100 Hz plus the valve's lag) the
 * valve already holds the right one.
 */
static void split_set(const struct ctl_axle_params *ap, bool up, double force_n, double v_rel,
		      struct ctl_setting *s)
{
	const struct ctl_damper_params *d = &ap->damper;
	double vr = fmax(fabs(v_rel), ap->sky_vrel_floor_m_s);
	double firm = clampd(setting_of_c(d, force_n / vr), d->act_min, d->act_max);
	double soft = d->act_min + ap->sky_soft;

	if (up) {
		s->rebound = firm;
		s->comp_ls = soft;
		s->comp_hs = soft;
	} else {
		s->rebound = soft;
		s->comp_ls = firm;
		s->comp_hs = firm;
	}
}

/*
 * Split skyhook (see enum ctl_law). A body moving up is pulled down by the damper only while
 * the wheel extends, so the rebound valve takes the skyhook demand and the compression valve,
 * which would push it further up, is soft; the reverse while it moves down.
 */
static void skyhook_split(const struct ctl_axle_params *ap, double v_body, double v_rel,
			  struct ctl_setting *s)
{
	split_set(ap, v_body > 0.0, ap->c_sky_ns_m * fabs(v_body), v_rel, s);
}

/*
 * Mixed skyhook-ADD, split form (see enum ctl_law). Where the body acceleration dominates
 * (|a_b| > alpha |v_b|) the body motion is above the crossover and the damper is set against
 * the acceleration rather than the velocity, so the firm channel is chosen by the sign of a_b;
 * the demand force c_sky |a_b| / alpha equals c_sky |v_b| on the switching surface.
 */
static void sh_add_split(const struct ctl_axle_params *ap, double v_body, double a_body,
			 double v_rel, struct ctl_setting *s)
{
	double alpha = 2.0 * M_PI * ap->mix_cross_hz;

	if (fabs(a_body) <= alpha * fabs(v_body))
		split_set(ap, v_body > 0.0, ap->c_sky_ns_m * fabs(v_body), v_rel, s);
	else
		split_set(ap, a_body > 0.0, ap->c_sky_ns_m * fabs(a_body) / alpha, v_rel, s);
}

/* Semi-active law: sets the channel of the current stroke direction (split laws: both). */
static bool apply_law(const struct ctl_core *c, int i, struct ctl_setting *s)
{
	const struct ctl_axle_params *ap = &c->p.axle[i];
	const struct ctl_damper_params *d = &ap->damper;
	const struct ctl_axle_rt *a = &c->ax[i];
	double v_rel = a->wheel_vel_mm_s * 1e-3; /* compression positive */
	double v_body = a->body.vel, v_wheel = v_body + v_rel;
	double cd = d->c_min_ns_m;

	if (ap->law == CTL_LAW_NONE || !plaus_usable(&c->sig[CTL_SIG_ACCEL0 + i]))
		return false;
	if (ap->law == CTL_LAW_SKYHOOK_SPLIT) {
		skyhook_split(ap, v_body, v_rel, s);
		return true;
	}
	if (ap->law == CTL_LAW_SH_ADD_SPLIT) {
		sh_add_split(ap, v_body, a->body.accel_hp, v_rel, s);
		return true;
	}
	switch ((enum ctl_law)ap->law) {
	case CTL_LAW_SKYHOOK:
		/* force on the body = c * v_rel; wanted -c_sky * v_body */
		if (v_body * v_rel < 0.0)
			cd = -ap->c_sky_ns_m * v_body / v_rel;
		break;
	case CTL_LAW_GROUNDHOOK:
		/* force on the wheel = -c * v_rel; wanted -c_ground * v_wheel */
		if (v_wheel * v_rel > 0.0)
			cd = ap->c_ground_ns_m * v_wheel / v_rel;
		break;
	case CTL_LAW_ADD:
		if (a->body.accel_hp * v_rel < 0.0)
			cd = d->c_max_ns_m;
		break;
	case CTL_LAW_NONE:
	case CTL_LAW_SKYHOOK_SPLIT: /* handled above: the split laws set both channels */
	case CTL_LAW_SH_ADD_SPLIT:
		return false;
	}
	double set = clampd(setting_of_c(d, cd), d->act_min, d->act_max);

	if (v_rel >= 0.0) {
		s->comp_ls = set;
		s->comp_hs = set;
	} else {
		s->rebound = set;
	}
	return true;
}

static double temp_comp_one(const struct ctl_damper_params *d, double factor, double s)
{
	return setting_of_c(d, c_of_setting(d, s) / factor);
}

static void temp_comp(struct ctl_core *c, int i, struct ctl_setting *s)
{
	const struct ctl_params *p = &c->p;
	const struct ctl_damper_params *d = &p->axle[i].damper;
	struct ctl_axle_rt *a = &c->ax[i];

	if (a->temp_factor_c != a->temp_c) {
		double r = pow(p->temp_visc_per_c, a->temp_c - p->temp_ref_c);

		a->temp_factor = 1.0 - d->viscous_frac + d->viscous_frac * r;
		a->temp_factor_c = a->temp_c;
	}
	s->comp_ls = temp_comp_one(d, a->temp_factor, s->comp_ls);
	s->comp_hs = temp_comp_one(d, a->temp_factor, s->comp_hs);
	s->rebound = temp_comp_one(d, a->temp_factor, s->rebound);
}

static double clip(const struct ctl_damper_params *d, double v, bool *clipped)
{
	if (v < d->act_min || v > d->act_max) {
		*clipped = true;
		return clampd(v, d->act_min, d->act_max);
	}
	return v;
}

static double quantise(const struct ctl_damper_params *d, double v, double prev, bool have,
		       double hyst)
{
	if (d->act_step <= 0.0)
		return v;
	double q = d->act_min + nearbyint((v - d->act_min) / d->act_step) * d->act_step;

	if (q > d->act_max)
		q = d->act_max;
	if (have && fabs(v - prev) <= (0.5 + hyst) * d->act_step)
		return prev;
	return q;
}

static void finish(struct ctl_core *c, int i, struct ctl_setting *s, bool hyst, bool *clipped)
{
	const struct ctl_damper_params *d = &c->p.axle[i].damper;
	struct ctl_axle_rt *a = &c->ax[i];
	double h = hyst ? c->p.quant_hyst : 0.0;
	bool have = hyst && a->q_have;

	if (!d->has_hs)
		s->comp_hs = s->comp_ls;
	s->comp_ls = quantise(d, clip(d, s->comp_ls, clipped), a->q.comp_ls, have, h);
	s->comp_hs = quantise(d, clip(d, s->comp_hs, clipped), a->q.comp_hs, have, h);
	s->rebound = quantise(d, clip(d, s->rebound, clipped), a->q.rebound, have, h);
	a->q = *s;
	a->q_have = true;
}

/* Compose axle i's setting; returns the reason bits it contributes. */
static uint32_t compose(struct ctl_core *c, int i, uint32_t en, bool safe, double load_k,
			struct ctl_setting *s)
{
	const struct ctl_params *p = &c->p;
	const struct ctl_axle_params *ap = &p->axle[i];
	struct ctl_axle_rt *a = &c->ax[i];
	uint32_t r = 0;
	bool clipped = false;

	if (safe) {
		*s = ap->safe;
		finish(c, i, s, false, &clipped);
		return CTL_REASON_FAILSAFE;
	}
	*s = p->modes[c->mode_base].axle[i];
	if ((en & CTL_REASON_SPEED_MAP) && c->sm.on && p->n_speed_points) {
		speed_map(p, i, c->speed_kph, s);
		r |= CTL_REASON_SPEED_MAP;
	}
	if ((en & CTL_REASON_ROUGH) && c->rough.on) {
		add_setting(s, &p->rough_offset, 1.0);
		r |= CTL_REASON_ROUGH;
	}
	if ((en & CTL_REASON_LAW) && a->have_stroke && apply_law(c, i, s))
		r |= CTL_REASON_LAW;
	if ((en & CTL_REASON_TOP_OUT) && a->to_on) {
		s->rebound += p->to_reb_add;
		r |= CTL_REASON_TOP_OUT;
	}
	if ((en & CTL_REASON_ANTI_DIVE) && c->ad.on) {
		if (ap->pos == CTL_AXLE_FRONT) {
			s->comp_ls += p->ad_front_comp_add * load_k;
			s->comp_hs += p->ad_front_comp_add * load_k;
		} else {
			s->rebound += p->ad_rear_reb_add * load_k;
		}
		r |= CTL_REASON_ANTI_DIVE;
	}
	if ((en & CTL_REASON_BOTTOM_OUT) && a->bo_on) {
		s->comp_ls = ap->damper.act_max;
		s->comp_hs = ap->damper.act_max;
		r |= CTL_REASON_BOTTOM_OUT;
	}
	if ((en & CTL_REASON_TEMP_COMP) && a->temp_on) {
		temp_comp(c, i, s);
		r |= CTL_REASON_TEMP_COMP;
	}
	finish(c, i, s, true, &clipped);
	if (clipped)
		r |= CTL_REASON_CLIPPED;
	return r;
}

static uint32_t fault_bits(const struct ctl_core *c)
{
	static const uint32_t role_bit[CTL_SIG_COUNT] = {
		[CTL_SIG_STROKE0] = CTL_FAULT_STROKE0,
		[CTL_SIG_STROKE1] = CTL_FAULT_STROKE1,
		[CTL_SIG_SPEED] = CTL_FAULT_SPEED,
		[CTL_SIG_BRAKE] = CTL_FAULT_BRAKE,
		[CTL_SIG_ACCEL0] = CTL_FAULT_ACCEL,
		[CTL_SIG_ACCEL1] = CTL_FAULT_ACCEL,
		[CTL_SIG_TEMP0] = CTL_FAULT_TEMP,
		[CTL_SIG_TEMP1] = CTL_FAULT_TEMP,
		[CTL_SIG_DAMPER0] = CTL_FAULT_DAMPER_STATUS,
		[CTL_SIG_DAMPER1] = CTL_FAULT_DAMPER_STATUS,
		[CTL_SIG_MODE_REQ] = CTL_FAULT_MODE_REQ,
	};
	uint32_t f = 0;

	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		const struct plaus *pl = &c->sig[s];

		if (!sig_present(c, s))
			continue;
		if (pl->state == CTL_SIG_FAULT || pl->state == CTL_SIG_RECOVERING)
			f |= role_bit[s];
		if (pl->state == CTL_SIG_PENDING)
			f |= CTL_FAULT_PENDING;
		if (pl->state != CTL_SIG_OK && pl->state != CTL_SIG_WAITING) {
			if (pl->cause & PLAUS_CAUSE_TIMEOUT)
				f |= CTL_FAULT_TIMEOUT;
			if (pl->cause & PLAUS_CAUSE_RANGE)
				f |= CTL_FAULT_RANGE;
			if (pl->cause & PLAUS_CAUSE_STUCK)
				f |= CTL_FAULT_STUCK;
			if (pl->cause & PLAUS_CAUSE_E2E)
				f |= CTL_FAULT_E2E;
		}
	}
	for (int i = 0; i < c->p.n_axles; i++)
		if (sig_present(c, CTL_SIG_DAMPER0 + i) && c->ax[i].damper_fault &&
		    plaus_usable(&c->sig[CTL_SIG_DAMPER0 + i]))
			f |= i ? CTL_FAULT_DAMPER1 : CTL_FAULT_DAMPER0;
	if (c->mode_req_bad)
		f |= CTL_FAULT_MODE_REQ;
	return f;
}

static uint32_t bus_fault_bits(uint8_t bus)
{
	switch ((enum ctl_bus_state)bus) {
	case CTL_BUS_OK:
		return 0;
	case CTL_BUS_ERROR_WARNING:
	case CTL_BUS_ERROR_PASSIVE:
		return CTL_FAULT_BUS_PASSIVE;
	case CTL_BUS_OFF:
		return CTL_FAULT_BUS_OFF;
	case CTL_BUS_DOWN:
		return CTL_FAULT_BUS_DOWN;
	}
	return CTL_FAULT_BUS_DOWN; /* an unknown level is treated as the worst */
}

static uint64_t after(uint64_t t, uint64_t now_us, uint64_t best)
{
	return t > now_us ? min_u64(t, best) : best;
}

static uint64_t compute_deadline(const struct ctl_core *c, uint64_t now_us)
{
	const struct ctl_params *p = &c->p;
	uint64_t t = c->next_cmd_us;

	for (int s = 0; s < CTL_SIG_COUNT; s++)
		if (sig_present(c, s))
			t = after(plaus_deadline(&c->sig[s], &c->pc[s]), now_us, t);
	t = after(failsafe_deadline(&c->fs, p->recover_hold_us), now_us, t);
	for (int i = 0; i < p->n_axles; i++) {
		if (c->ax[i].bo_on)
			t = after(c->ax[i].bo_trig_us + p->bo_hold_us, now_us, t);
		if (c->ax[i].to_on)
			t = after(c->ax[i].to_trig_us + p->to_hold_us, now_us, t);
	}
	t = after(c->ad.changed_us + (c->ad.on ? p->ad_min_on_us : p->ad_min_off_us), now_us, t);
	t = after(c->rough.changed_us + p->rough_dwell_us, now_us, t);
	if (c->mode_req != CTL_MODE_NONE && c->mode_req != c->mode_sel)
		t = after(c->mode_changed_us + p->mode_dwell_us, now_us, t);
	return t;
}

static bool optional_fault(const struct ctl_core *c)
{
	for (int s = CTL_SIG_SPEED; s < CTL_SIG_COUNT; s++) {
		uint8_t st = c->sig[s].state;

		if (sig_present(c, s) && (st == CTL_SIG_FAULT || st == CTL_SIG_RECOVERING))
			return true;
	}
	for (int i = 0; i < c->p.n_axles; i++)
		if (c->ax[i].damper_fault && plaus_usable(&c->sig[CTL_SIG_DAMPER0 + i]))
			return true;
	return false;
}

static void fill_conditioned(const struct ctl_core *c, struct ctl_output *out)
{
	for (int i = 0; i < c->p.n_axles; i++) {
		const struct ctl_axle_rt *a = &c->ax[i];
		struct ctl_axle_out *o = &out->axle[i];

		o->valid = a->have_stroke && plaus_usable(&c->sig[CTL_SIG_STROKE0 + i]);
		o->travel_mm = a->travel_mm;
		o->travel_pct = a->travel_pct;
		o->wheel_vel_mm_s = a->wheel_vel_mm_s;
		o->shaft_vel_mm_s = a->shaft_vel_mm_s;
		o->body_vel_m_s = plaus_usable(&c->sig[CTL_SIG_ACCEL0 + i]) ? a->body.vel : 0.0;
		o->oil_temp_c = a->temp_c;
		o->road_gd_m3 = c->rc[i].gd_m3;
	}
	for (int s = 0; s < CTL_SIG_COUNT; s++)
		out->sig_state[s] = sig_present(c, s) ? c->sig[s].state : CTL_SIG_ABSENT;
	out->n_axles = c->p.n_axles;
	out->speed_valid = speed_valid(c);
	out->speed_kph = out->speed_valid ? c->speed_kph : 0.0;
	out->accel_m_s2 = out->speed_valid ? c->accel_m_s2 : 0.0;
	out->road_class = road_est(c)->cls;
	out->road_gd_m3 = road_est(c)->gd_m3;
	out->distance_m = c->distance_m;
}

static void start(struct ctl_core *c, uint64_t now_us)
{
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		plaus_init(&c->sig[s], now_us);
		if (!sig_present(c, s))
			c->sig[s].state = CTL_SIG_ABSENT;
	}
	failsafe_init(&c->fs, now_us);
	c->next_cmd_us = now_us;
	c->ad.changed_us = now_us - (now_us < c->p.ad_min_off_us ? now_us : c->p.ad_min_off_us);
	c->rough.changed_us =
		now_us - (now_us < c->p.rough_dwell_us ? now_us : c->p.rough_dwell_us);
	c->last_fs = CTL_FS_INIT;
	c->started = true;
}

int ctl_step(struct ctl_state *st, const struct ctl_inputs *in, uint64_t now_us,
	     struct ctl_output *out)
{
	struct ctl_core *c = core(st);
	const struct ctl_params *p = &c->p;
	uint32_t reason = 0, en;
	uint8_t stroke_state[CTL_MAX_AXLES];
	uint8_t bus = in ? in->bus_state : CTL_BUS_OK;

	if (c->magic != CTL_MAGIC || (c->started && now_us < c->last_now_us))
		return -EINVAL;
	if (!c->started)
		start(c, now_us);
	c->last_now_us = now_us;

	if (in)
		take_inputs(c, in, now_us);
	for (int s = 0; s < CTL_SIG_COUNT; s++)
		if (sig_present(c, s))
			plaus_tick(&c->sig[s], &c->pc[s], now_us);

	update_mode(c, now_us, &reason);
	update_overlays(c, now_us);
	for (int i = 0; i < p->n_axles; i++)
		stroke_state[i] = c->sig[CTL_SIG_STROKE0 + i].state;
	uint8_t fs = failsafe_update(&c->fs, stroke_state, p->n_axles, bus, optional_fault(c),
				     p->recover_hold_us, now_us);
	bool safe = failsafe_is_safe(fs);

	memset(out, 0, sizeof(*out));
	en = c->mode_sel == CTL_MODE_AUTO ? p->overlays_auto : p->overlays_manual;
	double decel = c->ad.on ? braking_decel(c) : 0.0;

	out->load_transfer_n = p->ad_mass_kg * decel * p->ad_cg_height_m / p->ad_wheelbase_m;
	double load_k = clampd(out->load_transfer_n / p->ad_full_n, 0.0, 1.0);

	for (int i = 0; i < p->n_axles; i++) {
		struct ctl_axle_out *o = &out->axle[i];
		const struct ctl_damper_params *d = &p->axle[i].damper;

		reason |= compose(c, i, en, safe, load_k, &o->eff);
		o->cmd = o->eff;
		if (d->invert) {
			o->cmd.comp_ls = d->act_min + d->act_max - o->eff.comp_ls;
			o->cmd.comp_hs = d->act_min + d->act_max - o->eff.comp_hs;
			o->cmd.rebound = d->act_min + d->act_max - o->eff.rebound;
		}
		o->bottom_out = !safe && (en & CTL_REASON_BOTTOM_OUT) && c->ax[i].bo_on;
		o->top_out = !safe && (en & CTL_REASON_TOP_OUT) && c->ax[i].to_on;
		o->law = !safe && (en & CTL_REASON_LAW) && p->axle[i].law != CTL_LAW_NONE &&
			 plaus_usable(&c->sig[CTL_SIG_ACCEL0 + i]) && c->ax[i].have_stroke;
	}
	if (c->mode_sel == CTL_MODE_AUTO)
		reason |= CTL_REASON_AUTO;
	if (!speed_valid(c))
		reason |= CTL_REASON_NO_SPEED;
	if (!(reason & CTL_REASON_ANTI_DIVE))
		out->load_transfer_n = 0.0;

	uint32_t key = c->mode_base | (uint32_t)c->mode_sel << 4 | (reason & CTL_KEY_REASONS) << 8;

	if (c->have_key && key != c->key) {
		c->mode_switches++;
		out->send_now = true;
	}
	c->key = key;
	c->have_key = true;
	if (fs != c->last_fs)
		out->send_now = true;
	c->last_fs = fs;

	if (out->send_now || now_us >= c->next_cmd_us) {
		out->cmd_due = true;
		if (now_us >= c->next_cmd_us)
			c->next_cmd_us = now_us - c->next_cmd_us >= p->cmd_period_us
						 ? now_us + p->cmd_period_us
						 : c->next_cmd_us + p->cmd_period_us;
	}

	fill_conditioned(c, out);
	out->mode = c->mode_base;
	out->mode_sel = c->mode_sel;
	out->fs_state = fs;
	out->reason = reason;
	out->fault = fault_bits(c) | bus_fault_bits(bus);
	out->mode_switches = c->mode_switches;
	out->mode_switches_per_km =
		c->distance_m >= 100.0 ? c->mode_switches / (c->distance_m / 1000.0) : 0.0;
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		out->n_dup += c->sig[s].n_dup;
		out->n_old += c->sig[s].n_old;
		out->n_missing += c->sig[s].n_missing;
		out->n_rejected += c->sig[s].n_rejected;
	}
	out->n_old += c->n_future;
	c->deadline_us = compute_deadline(c, now_us);
	out->next_deadline_us = c->deadline_us;
	return 0;
}

uint64_t ctl_next_deadline_us(const struct ctl_state *st)
{
	const struct ctl_core *c = core_c(st);

	if (c->magic != CTL_MAGIC)
		return UINT64_MAX;
	if (!c->started)
		return 0; /* run at once */
	return c->deadline_us;
}
