/* SPDX-License-Identifier: MIT */
/*
 * ctl_intake: the control core's input side. Sets up the conditioning filters and the
 * plausibility machine of every role, takes the samples of a step in (in time order, each
 * through its role's plausibility machine, the accepted ones into the filters and the bottom-
 * and top-out triggers), and reports the validity of each role: fault bits and the conditioned
 * values of the output. Decides nothing about the dampers (ctl_law, ctl_setting) or the mode.
 * Pure: no I/O, no clock, no logging, no allocation; everything lives in the caller's state.
 */
#include "core/ctl_internal.h"
#include "core/e2e.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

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

void ctl_intake_plant(const struct ctl_core *c, int i, struct roadclass_plant *pl)
{
	const struct ctl_params *p = &c->p;

	*pl = (struct roadclass_plant){
		.tyre_n_per_m = p->tyre_rate_n_per_mm[i] * 1e3,
		.wheel_n_per_m = p->wheel_rate_n_per_mm[i] * 1e3,
		.sprung_kg = p->sprung_mass_kg[i],
		.unsprung_kg = p->unsprung_mass_kg[i],
		.c_min_ns_m = ctl_damper_c_mean(&p->axle[i].damper, p->axle[i].damper.act_min,
						p->axle[i].damper.act_min),
		.c_max_ns_m = ctl_damper_c_mean(&p->axle[i].damper, p->axle[i].damper.act_max,
						p->axle[i].damper.act_max),
	};
}

void ctl_intake_init(struct ctl_core *c)
{
	const struct ctl_params *p = &c->p;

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

		cond_clock_init(&a->clk, p->sig[CTL_SIG_STROKE0].cycle_us, gap);
		cond_deriv_init(&a->deriv, p->deriv_cutoff_hz, stroke_hz, gap);
		cond_bodyvel_init(&a->body, p->body_hp_hz,
				  p->reset_gap_us ? p->reset_gap_us
						  : c->pc[CTL_SIG_ACCEL0 + i].timeout_us);
		cond_swing_init(&a->travel_swing, p->excite_window_us);
		cond_swing_init(&a->accel_swing, p->excite_window_us);
		uint32_t acc_us = p->sig[CTL_SIG_ACCEL0 + i].cycle_us;

		a->accel_lp_on = acc_us > 0;
		if (a->accel_lp_on) {
			double acc_hz = 1e6 / acc_us;

			cond_biquad_lowpass(&a->accel_lp,
					    fmin(CTL_EXCITE_ACCEL_LP_HZ, 0.4 * acc_hz), acc_hz);
		}
		a->temp_c = p->temp_ref_c;
		a->temp_factor_c = p->temp_ref_c;
		a->temp_factor = 1.0;
		roadclass_init(&c->rc[i], &a->deriv, stroke_hz, p->rough_hp_hz, p->rough_lp_hz,
			       p->rough_tau_s, p->rough_min_kph, gap);
		struct roadclass_plant pl;

		ctl_intake_plant(c, i, &pl);
		/* ranges checked by ctl_params_check: cannot fail */
		(void)roadclass_set_plant(&c->rc[i], &pl);
	}
	if (p->n_axles > 1 && p->preview_window_us) {
		const struct ctl_preview_plant pl = {
			.tyre_n_per_m = p->tyre_rate_n_per_mm[0] * 1e3,
			.wheel_n_per_m = p->wheel_rate_n_per_mm[0] * 1e3,
			.unsprung_kg = p->unsprung_mass_kg[0],
			.static_tyre_n =
				(p->sprung_mass_kg[0] + p->unsprung_mass_kg[0]) * CTL_G_M_S2,
			.wheelbase_m = p->ad_wheelbase_m,
		};

		ctl_preview_init(&c->pv, &pl);
	}
	uint64_t speed_gap = p->reset_gap_us ? p->reset_gap_us : c->pc[CTL_SIG_SPEED].timeout_us;

	cond_clock_init(&c->speed_clk, p->sig[CTL_SIG_SPEED].cycle_us, speed_gap);
	cond_deriv_init(&c->accel, p->accel_cutoff_hz, 1e6 / p->sig[CTL_SIG_SPEED].cycle_us,
			speed_gap);
}

void ctl_intake_start(struct ctl_core *c, uint64_t now_us)
{
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		plaus_init(&c->sig[s], now_us);
		if (!ctl_sig_present(c, s))
			c->sig[s].state = CTL_SIG_ABSENT;
	}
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

/* Signal sig (usable) swings by thr or more at t_us; thr 0 = this evidence is off. */
static bool swings(const struct ctl_core *c, int sig, const struct cond_swing *sw, double thr,
		   uint64_t t_us)
{
	return thr > 0.0 && ctl_sig_present(c, sig) && plaus_usable(&c->sig[sig]) &&
	       cond_swing_pp(sw, t_us) >= thr;
}

/*
 * The vehicle shows motion that signal sig (a stroke or a body acceleration) should follow at
 * t_us, judged from the other signals only (see struct ctl_params, excite_*): a frozen signal
 * must not vouch for itself, and a constant reading on a smooth road is no fault.
 */
static bool excited(const struct ctl_core *c, int sig, uint64_t t_us)
{
	const struct ctl_params *p = &c->p;
	bool stroke = sig == CTL_SIG_STROKE0 || sig == CTL_SIG_STROKE1;
	int i = stroke ? sig - CTL_SIG_STROKE0 : sig - CTL_SIG_ACCEL0;
	int o = 1 - i;
	bool two = p->n_axles > 1;

	if (swings(c, CTL_SIG_ACCEL0 + i, &c->ax[i].accel_swing, stroke ? p->excite_accel_m_s2 : 0,
		   t_us) ||
	    swings(c, CTL_SIG_STROKE0 + i, &c->ax[i].travel_swing, stroke ? 0 : p->excite_travel_mm,
		   t_us))
		return true;
	if (!two)
		return false;
	if (swings(c, CTL_SIG_ACCEL0 + o, &c->ax[o].accel_swing, p->excite_accel_m_s2, t_us) ||
	    swings(c, CTL_SIG_STROKE0 + o, &c->ax[o].travel_swing, p->excite_travel_mm, t_us))
		return true;
	/* the other axle's road estimate: its own stroke's, not the one under test */
	return stroke && plaus_usable(&c->sig[CTL_SIG_STROKE0 + o]) &&
	       c->rc[o].cls != ROADCLASS_UNKNOWN && c->rc[o].cls >= p->excite_road_class;
}

/* Hand the samples of one role to its plausibility machine in time order; cb on each accepted.
 * stuck: the role has a stuck-at check that needs excitation (moving: the vehicle moves). */
typedef void (*ctl_take_fn)(struct ctl_core *c, int sig, const struct ctl_sample *x);

static void take_all(struct ctl_core *c, const struct ctl_inputs *in, int sig, uint64_t now_us,
		     bool moving, bool stuck, ctl_take_fn cb)
{
	const struct ctl_sample *s = in->sample[sig];
	unsigned int n = in->n_sample[sig];
	uint8_t idx[CTL_IN_MAX_STROKE];

	if (!ctl_sig_present(c, sig) || !n)
		return;
	if (n > ctl_inputs_cap((unsigned int)sig))
		n = ctl_inputs_cap((unsigned int)sig);
	sort_idx(s, n, idx);
	for (unsigned int k = 0; k < n; k++) {
		const struct ctl_sample *x = &s[idx[k]];

		if (x->rx_us > now_us) {
			c->n_future++;
			continue;
		}
		bool ex = moving && (!stuck || excited(c, sig, x->rx_us));

		if (plaus_sample(&c->sig[sig], &c->pc[sig], x->value, x->rx_us, x->e2e_status,
				 x->flags & CTL_SAMPLE_INVALID, ex) == PLAUS_ACCEPT &&
		    cb)
			cb(c, sig, x);
	}
}

/*
 * A derivative's time for a sample of a periodic role: its sender's sample clock (the E2E
 * status says when samples were lost), so that a burst after a stall is not read as a rate.
 */
static uint64_t sample_time_us(struct cond_clock *k, const struct ctl_sample *x)
{
	uint64_t t = cond_clock_tick(k, x->rx_us, x->e2e_status == E2E_STATUS_LOST, NULL);

	/* plaus took it, so it is later than the last one; the clock has it too */
	return t ? t : k->t_us;
}

static void on_speed(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	double v = x->value;
	uint64_t rx_us = x->rx_us;

	(void)sig;
	c->accel_m_s2 = cond_deriv_push(&c->accel, v, sample_time_us(&c->speed_clk, x)) / 3.6;
	if (c->last_speed_us && rx_us > c->last_speed_us &&
	    rx_us - c->last_speed_us < c->pc[CTL_SIG_SPEED].timeout_us) {
		double dt = (double)(rx_us - c->last_speed_us) * 1e-6;

		c->distance_m += (v + c->last_speed_kph) / 2.0 / 3.6 * dt;
	}
	c->last_speed_us = rx_us;
	c->last_speed_kph = v;
	c->speed_kph = v;
	c->speed_hist_us[c->n_speed_hist % CTL_IN_MAX_OTHER] = rx_us;
	c->speed_hist_kph[c->n_speed_hist % CTL_IN_MAX_OTHER] = v;
	c->n_speed_hist++;
}

static void on_brake(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	(void)sig;
	c->brake_value = x->value;
}

static void on_accel(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	struct ctl_axle_rt *a = &c->ax[sig - CTL_SIG_ACCEL0];
	double v = x->value;

	cond_bodyvel_push(&a->body, v, x->rx_us);
	if (a->accel_lp_on) {
		/* restart the low-pass after a gap: its state belongs to the samples before */
		if (!a->accel_have || x->rx_us - a->accel_last_us >= c->pc[sig].timeout_us)
			cond_biquad_settle(&a->accel_lp, v);
		v = cond_biquad_run(&a->accel_lp, v);
	}
	a->accel_have = true;
	a->accel_last_us = x->rx_us;
	cond_swing_push(&a->accel_swing, v, x->rx_us);
}

static void on_temp(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	c->ax[sig - CTL_SIG_TEMP0].temp_c = x->value;
}

static void on_damper(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	struct ctl_axle_rt *a = &c->ax[sig - CTL_SIG_DAMPER0];

	a->damper_fault = x->flags & CTL_SAMPLE_FAULT;
	a->damper_act = x->value;
	a->damper_have = true;
}

static void on_mode_req(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	double r = nearbyint(x->value);

	(void)sig;
	if (r != x->value || !((r >= 0 && r < c->p.n_modes) || r == CTL_MODE_AUTO)) {
		c->mode_req_bad = true;
		return;
	}
	c->mode_req_bad = false;
	c->mode_req = (uint8_t)r;
}

/*
 * The estimate that is reported and acts: the front axle's, whose wheel hop (about 28 Hz on the
 * e-scooter) lies well above the band, so its wheel follows the road there; the rear's hub-motor
 * wheel hops at about 16 Hz, close above the band, where its travel is amplified. The rear's
 * own estimate takes over only while the front stroke is unusable.
 */
const struct roadclass *ctl_intake_road_est(const struct ctl_core *c)
{
	if (c->p.n_axles > 1 && !plaus_usable(&c->sig[CTL_SIG_STROKE0]) &&
	    plaus_usable(&c->sig[CTL_SIG_STROKE1]))
		return &c->rc[1];
	return &c->rc[0];
}

/*
 * The wheel-referred damping acting on axle i for the roughness estimate: the last setting
 * sent (the safe setting before the first), the mean of its compression and rebound valves'
 * damping (each through its channel's map),
 * since the travel in the band reverses many times per body cycle and meets both.
 */
static double road_damping_ns_m(const struct ctl_core *c, int i)
{
	const struct ctl_setting *s = ctl_last_setting(c, i);

	return ctl_damper_c_mean(&c->p.axle[i].damper, s->comp_ls, s->rebound);
}

/*
 * The speed the roughness estimate refers a stroke sample at rx_us to (*ret_kph): the last
 * speed sample the plausibility check took at or before rx_us (the oldest one kept when all are
 * later), while it is within the speed's timeout of rx_us. A step takes every speed sample of
 * its batch before the strokes, and after a stall a batch spans a second or more: the newest
 * speed would be too late for the first strokes, and the speed would step from batch to batch.
 * Not plaus_usable(): after a timeout the speed is not used for control until it has recovered,
 * but its samples are good, and the estimate would otherwise lose every stall's riding.
 */
static bool road_speed(const struct ctl_core *c, uint64_t rx_us, double *ret_kph)
{
	uint32_t n = c->n_speed_hist < CTL_IN_MAX_OTHER ? c->n_speed_hist : CTL_IN_MAX_OTHER;
	uint32_t k = 0, j = 0;

	if (!n || c->sig[CTL_SIG_SPEED].state == CTL_SIG_FAULT)
		return false;
	/* newest first: stop at the first at or before rx_us */
	for (; k < n; k++) {
		j = (c->n_speed_hist - 1 - k) % CTL_IN_MAX_OTHER;
		if (c->speed_hist_us[j] <= rx_us)
			break;
	}
	uint64_t t = c->speed_hist_us[j];
	uint64_t age = rx_us > t ? rx_us - t : t - rx_us;

	if (age >= c->pc[CTL_SIG_SPEED].timeout_us)
		return false;
	*ret_kph = c->speed_hist_kph[j];
	return true;
}

static void on_stroke(struct ctl_core *c, int sig, const struct ctl_sample *x)
{
	int i = sig - CTL_SIG_STROKE0;
	const struct ctl_axle_params *ap = &c->p.axle[i];
	struct ctl_axle_rt *a = &c->ax[i];
	const struct ctl_params *p = &c->p;
	double v = x->value;
	uint64_t rx_us = x->rx_us;

	a->travel_mm = ap->stroke_kind == CTL_STROKE_SHOCK ? v * ap->leverage_ratio : v;
	a->travel_pct = a->travel_mm / ap->travel_mm * 100.0;
	a->wheel_vel_mm_s = cond_deriv_push(&a->deriv, a->travel_mm, sample_time_us(&a->clk, x));
	a->shaft_vel_mm_s = a->wheel_vel_mm_s / ap->leverage_ratio;
	if (a->have_stroke && rx_us > a->vrel_ms_us) {
		double vr = a->wheel_vel_mm_s * 1e-3;
		double w = 1.0 - exp(-(double)(rx_us - a->vrel_ms_us) / CTL_VREL_RMS_TAU_US);

		a->vrel_ms_m2_s2 += w * (vr * vr - a->vrel_ms_m2_s2);
	}
	a->vrel_ms_us = rx_us;
	a->have_stroke = true;
	cond_swing_push(&a->travel_swing, a->travel_mm, rx_us);
	double kph;

	if (road_speed(c, rx_us, &kph)) {
		roadclass_set_damping(&c->rc[i], road_damping_ns_m(c, i));
		roadclass_push(&c->rc[i], a->travel_mm, kph, rx_us,
			       x->e2e_status == E2E_STATUS_LOST);
	}
	if (i == 0 && p->n_axles > 1 && p->preview_window_us) {
		if (ctl_speed_valid(c) && plaus_usable(&c->sig[CTL_SIG_ACCEL0]) &&
		    x->e2e_status != E2E_STATUS_LOST)
			ctl_preview_push(&c->pv, a->travel_mm * 1e-3, a->wheel_vel_mm_s * 1e-3,
					 a->body.vel, a->body.accel_hp, road_damping_ns_m(c, 0),
					 ctl_distance_at(c, rx_us), rx_us);
		else
			ctl_preview_reset(&c->pv);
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

	take_all(c, in, CTL_SIG_SPEED, now_us, false, false, on_speed);
	moving = ctl_speed_valid(c) && c->speed_kph >= c->p.moving_kph;
	take_all(c, in, CTL_SIG_BRAKE, now_us, false, false, on_brake);
	take_all(c, in, CTL_SIG_MODE_REQ, now_us, false, false, on_mode_req);
	for (int i = 0; i < c->p.n_axles; i++) {
		take_all(c, in, CTL_SIG_ACCEL0 + i, now_us, moving, true, on_accel);
		take_all(c, in, CTL_SIG_TEMP0 + i, now_us, false, false, on_temp);
		take_all(c, in, CTL_SIG_DAMPER0 + i, now_us, false, false, on_damper);
		take_all(c, in, CTL_SIG_STROKE0 + i, now_us, moving, true, on_stroke);
	}
}

/*
 * Riding excitation for the speed's cross-check: every stroke usable and swinging by
 * speed_xcheck_travel_mm or more. A rider shifting on a standing scooter, or a mechanic pumping
 * one end, moves one axle or a few millimetres; the road moves both.
 */
static bool riding_excited(const struct ctl_core *c, uint64_t now_us)
{
	const struct ctl_params *p = &c->p;

	for (int i = 0; i < p->n_axles; i++)
		if (!swings(c, CTL_SIG_STROKE0 + i, &c->ax[i].travel_swing,
			    p->speed_xcheck_travel_mm, now_us))
			return false;
	return true;
}

void ctl_intake_step(struct ctl_core *c, const struct ctl_inputs *in, uint64_t now_us)
{
	const struct ctl_params *p = &c->p;
	const struct xcheck_speed_cfg xc = {
		.window_us = p->speed_xcheck_us,
		.moving_kph = p->moving_kph,
		.frozen_kph = p->speed_xcheck_frozen_kph,
	};

	if (in)
		take_inputs(c, in, now_us);
	for (int s = 0; s < CTL_SIG_COUNT; s++)
		if (ctl_sig_present(c, s))
			plaus_tick(&c->sig[s], &c->pc[s], now_us);
	xcheck_speed_step(&c->xspeed, &xc, plaus_usable(&c->sig[CTL_SIG_SPEED]), c->speed_kph,
			  riding_excited(c, now_us), now_us);
}

void ctl_intake_achieve(struct ctl_core *c, int i, const struct ctl_setting *cmd, uint64_t now_us)
{
	const struct ctl_damper_params *d = &c->p.axle[i].damper;
	const struct xcheck_achieve_cfg ac = { .tol = d->achieve_tol,
					       .response_us = d->response_us };
	struct ctl_axle_rt *a = &c->ax[i];
	int s = CTL_SIG_DAMPER0 + i;
	bool ok = ctl_sig_present(c, s) && a->damper_have && plaus_usable(&c->sig[s]);

	/* the damper role carries the compression setting: it is compared with comp_ls */
	xcheck_achieve_step(&a->ach, &ac, cmd->comp_ls, ok, a->damper_act, now_us);
}

/* ctl_output.sig_cause[] carries plaus.cause as it is. */
_Static_assert(PLAUS_CAUSE_TIMEOUT == CTL_CAUSE_TIMEOUT && PLAUS_CAUSE_RANGE == CTL_CAUSE_RANGE &&
		       PLAUS_CAUSE_STUCK == CTL_CAUSE_STUCK && PLAUS_CAUSE_E2E == CTL_CAUSE_E2E &&
		       PLAUS_CAUSE_RATE == CTL_CAUSE_RATE,
	       "plaus and ctl fault causes differ");

uint32_t ctl_fault_of_role(unsigned int role)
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

	return role < CTL_SIG_COUNT ? role_bit[role] : 0;
}

uint32_t ctl_fault_of_causes(unsigned int causes)
{
	uint32_t f = 0;

	if (causes & CTL_CAUSE_TIMEOUT)
		f |= CTL_FAULT_TIMEOUT;
	if (causes & (CTL_CAUSE_RANGE | CTL_CAUSE_RATE))
		f |= CTL_FAULT_RANGE;
	if (causes & CTL_CAUSE_STUCK)
		f |= CTL_FAULT_STUCK;
	if (causes & CTL_CAUSE_E2E)
		f |= CTL_FAULT_E2E;
	return f;
}

static uint32_t fault_bits(const struct ctl_core *c)
{
	uint32_t f = 0;

	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		const struct plaus *pl = &c->sig[s];

		if (!ctl_sig_present(c, s))
			continue;
		if (pl->state == CTL_SIG_FAULT || pl->state == CTL_SIG_RECOVERING)
			f |= ctl_fault_of_role((unsigned int)s);
		if (pl->state == CTL_SIG_PENDING)
			f |= CTL_FAULT_PENDING;
		if (pl->state != CTL_SIG_OK && pl->state != CTL_SIG_WAITING)
			f |= ctl_fault_of_causes(pl->cause);
	}
	for (int i = 0; i < c->p.n_axles; i++) {
		if (ctl_sig_present(c, CTL_SIG_DAMPER0 + i) && c->ax[i].damper_fault &&
		    plaus_usable(&c->sig[CTL_SIG_DAMPER0 + i]))
			f |= i ? CTL_FAULT_DAMPER1 : CTL_FAULT_DAMPER0;
		if (c->ax[i].ach.failed)
			f |= i ? CTL_FAULT_CMD_NA1 : CTL_FAULT_CMD_NA0;
	}
	if (c->xspeed.failed)
		f |= CTL_FAULT_SPEED | CTL_FAULT_SPEED_XCHECK;
	if (c->mode_req_bad)
		f |= CTL_FAULT_MODE_REQ;
	return f;
}

bool ctl_intake_optional_fault(const struct ctl_core *c)
{
	for (int s = CTL_SIG_SPEED; s < CTL_SIG_COUNT; s++) {
		uint8_t st = c->sig[s].state;

		if (ctl_sig_present(c, s) && (st == CTL_SIG_FAULT || st == CTL_SIG_RECOVERING))
			return true;
	}
	for (int i = 0; i < c->p.n_axles; i++)
		if ((c->ax[i].damper_fault && plaus_usable(&c->sig[CTL_SIG_DAMPER0 + i])) ||
		    c->ax[i].ach.failed)
			return true;
	return c->xspeed.failed;
}

void ctl_intake_fill(const struct ctl_core *c, struct ctl_output *out)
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
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		out->sig_state[s] = ctl_sig_present(c, s) ? c->sig[s].state : CTL_SIG_ABSENT;
		out->sig_cause[s] = out->sig_state[s] == CTL_SIG_ABSENT ||
						    out->sig_state[s] == CTL_SIG_OK ||
						    out->sig_state[s] == CTL_SIG_WAITING
					    ? 0
					    : c->sig[s].cause;
	}
	out->n_axles = c->p.n_axles;
	out->speed_valid = ctl_speed_valid(c);
	out->speed_kph = out->speed_valid ? c->speed_kph : 0.0;
	out->accel_m_s2 = out->speed_valid ? c->accel_m_s2 : 0.0;
	out->road_class = ctl_intake_road_est(c)->cls;
	out->road_gd_m3 = ctl_intake_road_est(c)->gd_m3;
	out->distance_m = c->distance_m;
	out->fault = fault_bits(c);
	for (int i = 0; i < c->p.n_axles; i++)
		if (c->ax[i].ach.tested)
			out->xcheck_tested |= i ? CTL_FAULT_CMD_NA1 : CTL_FAULT_CMD_NA0;
	if (c->xspeed.tested)
		out->xcheck_tested |= CTL_FAULT_SPEED_XCHECK;
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		out->n_dup += c->sig[s].n_dup;
		out->n_old += c->sig[s].n_old;
		out->n_missing += c->sig[s].n_missing;
		out->n_rejected += c->sig[s].n_rejected;
	}
	out->n_old += c->n_future;
}
