/* SPDX-License-Identifier: MIT */
/*
 * ctl_params: the control core's default parameters (a typical e-scooter), their cross-field
 * validation and the names used in reports. Pure: formats messages into the caller's buffer
 * with its own tiny formatter (the pure ring has no printf). No I/O, no allocation.
 */
#include "core/ctl.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "core/ctl_internal.h"
#include "core/names.h"
#include "util/strbuf.h"

/*
 * Signal defaults. The roles of the two axles share one set each (accel, temp, damper); the
 * strokes differ: the front measures wheel travel, the rear the shock (half the travel).
 */
static const struct ctl_signal_params sig_stroke_front = {
	.present = true,
	.cycle_us = 2000,
	.min = 0.0,
	.max = 70.0,
	.tolerance = 5.0,
	.max_rate_per_s = 10000.0,
	.stuck_us = 1000000,
	.stuck_tolerance = 0.02,
};

static const struct ctl_signal_params sig_accel = {
	.present = true,
	.cycle_us = 2000,
	.min = -80.0,
	.max = 80.0,
	.tolerance = 0.0,
	.stuck_us = 1000000,
	.stuck_tolerance = 1e-4,
};

static const struct ctl_signal_params sig_temp = {
	.present = true,
	.cycle_us = 1000000,
	.min = -30.0,
	.max = 150.0,
	.tolerance = 5.0,
	.max_rate_per_s = 10.0,
};

static const struct ctl_signal_params sig_damper = {
	.present = true,
	.cycle_us = 10000,
	.min = 0.0,
	.max = 20.0,
	.tolerance = 0.5,
};

static void sig_defaults(struct ctl_signal_params *sig)
{
	sig[CTL_SIG_STROKE0] = sig_stroke_front;
	sig[CTL_SIG_STROKE1] = sig_stroke_front;
	sig[CTL_SIG_STROKE1].max = 35.0;
	sig[CTL_SIG_STROKE1].tolerance = 2.5;
	sig[CTL_SIG_STROKE1].max_rate_per_s = 5000.0;
	sig[CTL_SIG_STROKE1].stuck_tolerance = 0.01;
	sig[CTL_SIG_SPEED] = (struct ctl_signal_params){ .present = true,
							 .cycle_us = 20000,
							 .min = 0.0,
							 .max = 60.0,
							 .tolerance = 5.0,
							 .max_rate_per_s = 60.0 };
	sig[CTL_SIG_BRAKE] =
		(struct ctl_signal_params){ .present = true, .cycle_us = 20000, .max = 1.0 };
	sig[CTL_SIG_ACCEL0] = sig[CTL_SIG_ACCEL1] = sig_accel;
	sig[CTL_SIG_TEMP0] = sig[CTL_SIG_TEMP1] = sig_temp;
	sig[CTL_SIG_DAMPER0] = sig[CTL_SIG_DAMPER1] = sig_damper;
	sig[CTL_SIG_MODE_REQ] = (struct ctl_signal_params){
		.present = true, .cycle_us = 100000, .min = 0.0, .max = 15.0
	};
}

static const struct ctl_damper_params damper_default = {
	.act_min = 0.0,
	.act_max = 20.0,
	.act_step = 1.0,
	.has_hs = true,
	.invert = false,
	.c_min_ns_m = 300.0,
	.c_max_ns_m = 2500.0,
	.viscous_frac = 1.0,
	/*
	 * Command achieved: the shipped damper's actuator is a first-order lag of 10 ms
	 * (sim_vehicle.c), so a full 20-click step settles within half a click in about 40 ms;
	 * add a status period (10 ms) and a command period (10 ms) and the status frame shows the
	 * new setting within about 60 ms. 200 ms leaves three times that for a cold, slow valve.
	 * One click of tolerance: the status has half-click resolution and the command is quantised
	 * to act_step (1 click), so a working damper can sit half a step off plus its resolution.
	 */
	.achieve_tol = 1.0,
	.response_us = 200000,
};

static void set(struct ctl_setting *s, double ls, double hs, double reb)
{
	*s = (struct ctl_setting){ .comp_ls = ls, .comp_hs = hs, .rebound = reb };
}

static void mode(struct ctl_mode *m, const char *name, double ls, double hs, double reb)
{
	size_t n = strlen(name);

	memset(m->name, 0, sizeof(m->name));
	memcpy(m->name, name, n < sizeof(m->name) ? n : sizeof(m->name) - 1);
	for (int i = 0; i < CTL_MAX_AXLES; i++)
		set(&m->axle[i], ls, hs, reb);
}

static void speed_point(struct ctl_speed_point *sp, double kph, double ls, double hs, double reb)
{
	sp->speed_kph = kph;
	for (int i = 0; i < CTL_MAX_AXLES; i++)
		set(&sp->offset[i], ls, hs, reb);
}

void ctl_params_default(struct ctl_params *p)
{
	memset(p, 0, sizeof(*p));
	p->n_axles = 2;
	p->axle[0] = (struct ctl_axle_params){
		.pos = CTL_AXLE_FRONT,
		.stroke_kind = CTL_STROKE_WHEEL,
		.leverage_ratio = 1.0,
		.travel_mm = 70.0,
		.damper = damper_default,
		.law = CTL_LAW_SH_ADD_SPLIT,
		.c_sky_ns_m = 3000.0,
		.c_ground_ns_m = 800.0,
		.sky_soft = 0.0,
		.sky_vrel_floor_m_s = 0.1,
		.sky_vrel_rms_ratio = 0.0,
		.mix_cross_hz = 5.0,
		/* relative gains: on this vehicle (the rates and masses below) they give c_sky
		 * 3000 N s/m, c_ground 800 N s/m and a 5.0 Hz crossover on both axles, the gains
		 * the law was tuned with (config/suspd.conf states its own, for 30 N/mm tyres) */
		.sky_damping_ratio = 1.029,
		.ground_damping_ratio = 0.924,
		.mix_cross_frac = 0.213,
	};
	p->axle[1] = p->axle[0];
	p->axle[1].sky_damping_ratio = 1.348;
	p->axle[1].ground_damping_ratio = 0.763;
	p->axle[1].mix_cross_frac = 0.380;
	p->axle[1].pos = CTL_AXLE_REAR;
	p->axle[1].stroke_kind = CTL_STROKE_SHOCK;
	p->axle[1].leverage_ratio = 2.0;
	set(&p->axle[0].safe, 12.0, 12.0, 12.0);
	set(&p->axle[1].safe, 12.0, 12.0, 12.0);

	sig_defaults(p->sig);
	p->brake_kind = CTL_BRAKE_SWITCH;

	p->deriv_cutoff_hz = 50.0;
	p->accel_cutoff_hz = 2.0;
	p->body_hp_hz = 0.3;
	p->reset_gap_us = 0;

	p->n_modes = 3;
	mode(&p->modes[0], "comfort", 5.0, 4.0, 6.0);
	mode(&p->modes[1], "sport", 10.0, 9.0, 11.0);
	mode(&p->modes[2], "firm", 15.0, 14.0, 15.0);
	p->default_mode = CTL_MODE_AUTO;
	p->auto_base_mode = 0;
	p->mode_dwell_us = 200000;
	p->overlays_manual = CTL_REASON_BOTTOM_OUT | CTL_REASON_ANTI_DIVE | CTL_REASON_TOP_OUT |
			     CTL_REASON_TEMP_COMP;
	p->overlays_auto =
		p->overlays_manual | CTL_REASON_ROUGH | CTL_REASON_SPEED_MAP | CTL_REASON_LAW;

	p->ftt_us = 50000;
	p->reaction_us = 10000;
	p->recover_n = 10;
	p->recover_hold_us = 1000000;
	p->cmd_period_us = 10000;
	p->moving_kph = 5.0;

	p->bo_travel_pct = 90.0;
	p->bo_fast_travel_pct = 75.0;
	p->bo_fast_vel_mm_s = 1000.0;
	p->bo_exit_pct = 80.0;
	p->bo_hold_us = 150000;

	p->ad_mass_kg = 100.0;
	p->ad_cg_height_m = 0.9;
	p->ad_wheelbase_m = 1.2;
	p->ad_decel_on_m_s2 = 2.0;
	p->ad_decel_off_m_s2 = 1.2;
	p->ad_pressure_on_bar = 3.0;
	p->ad_pressure_off_bar = 1.5;
	p->ad_switch_decel_m_s2 = 3.0;
	p->ad_bar_decel_m_s2 = 0.5;
	p->ad_min_kph = 5.0;
	p->ad_full_n = 735.0;
	p->ad_front_comp_add = 6.0;
	p->ad_rear_reb_add = 4.0;
	p->ad_min_on_us = 100000;
	p->ad_min_off_us = 50000;

	p->to_vel_on_mm_s = 1200.0;
	p->to_vel_off_mm_s = 600.0;
	p->to_hold_us = 100000;
	p->to_reb_add = 4.0;

	p->rough_tau_s = 2.0;
	p->rough_min_kph = 8.0;
	p->rough_class_on = 3;
	p->rough_class_off = 2;
	p->rough_dwell_us = 2000000;
	set(&p->rough_offset, -2.0, -3.0, 1.0);

	p->n_speed_points = 4;
	speed_point(&p->speed_map[0], 0.0, 0.0, 0.0, 0.0);
	speed_point(&p->speed_map[1], 15.0, 1.0, 1.0, 1.0);
	speed_point(&p->speed_map[2], 30.0, 3.0, 2.0, 2.0);
	speed_point(&p->speed_map[3], 45.0, 5.0, 4.0, 3.0);
	p->sm_on_kph = 5.0;
	p->sm_off_kph = 3.0;

	p->temp_ref_c = 30.0;
	p->temp_visc_per_c = 0.985;
	p->temp_deadband_c = 3.0;

	p->quant_hyst = 0.25;
	/*
	 * Between the body modes (2.5-4 Hz) and the front wheel hop (near 30 Hz), clear of both, so
	 * the travel is the tyre-spring share of the road with little body motion in it.
	 */
	p->rough_hp_hz = 7.0;
	p->rough_lp_hz = 14.0;
	/* physics.md: 8.5-inch tyre about 25 N/mm, fork spring about 50 N/mm; rear 100 N/mm at
	 * leverage 2.0 = 25 N/mm at the wheel */
	p->tyre_rate_n_per_mm[0] = 25.0;
	p->tyre_rate_n_per_mm[1] = 25.0;
	p->wheel_rate_n_per_mm[0] = 50.0;
	p->wheel_rate_n_per_mm[1] = 25.0;
	/*
	 * 100 kg with rider, 55 % on the rear tyre; unsprung 2.5 kg front (plain 10-inch wheel),
	 * 5.5 kg rear (hub motor): physics.md and docs/simulator.md
	 */
	p->sprung_mass_kg[0] = 45.0 - 2.5;
	p->sprung_mass_kg[1] = 55.0 - 5.5;
	p->unsprung_mass_kg[0] = 2.5;
	p->unsprung_mass_kg[1] = 5.5;
	/*
	 * Excitation for stuck-at: a body swinging 0.3 m/s^2 peak to peak in its own modes moves
	 * a working stroke by far more than its 0.02 mm tolerance; sensor noise (0.05 m/s^2 rms,
	 * about 0.01 m/s^2 after the 10 Hz low-pass) and a smooth road do not reach it. 2 mm of
	 * the other wheel's travel, or a class C road, say the same from the other axle.
	 */
	p->excite_accel_m_s2 = 0.3;
	p->excite_travel_mm = 2.0;
	p->excite_road_class = 2;
	p->excite_window_us = 500000;
	/*
	 * Speed against strokes: 10 mm peak to peak on both wheels within half a second is well
	 * above a rider shifting on a standing scooter (a few millimetres) and sensor noise, and a
	 * mechanic pumping one end moves one axle only; a smooth road swings less and gives no
	 * verdict (no test, never a false failure). 10 s of that with a speed at standstill, or
	 * frozen within 0.02 km/h (two raw steps of VEH_SPEED, which a motor controller's measured
	 * speed does not hold for 10 s on a road rough enough to swing both wheels), is an
	 * implausible speed.
	 */
	p->speed_xcheck_us = 10000000;
	p->speed_xcheck_travel_mm = 10.0;
	p->speed_xcheck_frozen_kph = 0.02;
	/*
	 * Rear-wheel preview: off (docs/tuning.md, "Rear-wheel preview": it helps the seated
	 * scooter and costs the other two). When on: the valve's lag ahead, and the rise or fall
	 * of the next 0.1 s against the travel left.
	 */
	p->preview_lead_us = 12000;
	p->preview_window_us = 0;
	p->preview_span_us = 100000;
	p->pitch_inertia_kgm2 = 0.0;
	p->preview_pitch_ratio = 0.0;
}

void ctl_axle_modes(const struct ctl_params *p, int i, struct ctl_axle_modes *ret)
{
	double kw = p->wheel_rate_n_per_mm[i] * 1e3, kt = p->tyre_rate_n_per_mm[i] * 1e3;
	double ms = p->sprung_mass_kg[i], mu = p->unsprung_mass_kg[i];
	double kride = kt > 0.0 ? kw * kt / (kw + kt) : kw;

	*ret = (struct ctl_axle_modes){ 0 };
	if (!(kw > 0.0))
		return;
	if (ms > 0.0) {
		ret->body_hz = sqrt(kride / ms) / (2.0 * M_PI);
		ret->body_crit_ns_m = 2.0 * sqrt(kw * ms);
	}
	if (mu > 0.0) {
		ret->hop_hz = sqrt((kw + fmax(kt, 0.0)) / mu) / (2.0 * M_PI);
		ret->hop_crit_ns_m = 2.0 * sqrt((kw + fmax(kt, 0.0)) * mu);
	}
}

void ctl_params_resolve(struct ctl_params *p)
{
	for (int i = 0; i < CTL_MAX_AXLES; i++) {
		struct ctl_axle_params *a = &p->axle[i];
		struct ctl_axle_modes m;

		ctl_axle_modes(p, i, &m);
		if (a->sky_damping_ratio > 0.0 && m.body_crit_ns_m > 0.0)
			a->c_sky_ns_m = a->sky_damping_ratio * m.body_crit_ns_m;
		if (a->ground_damping_ratio > 0.0 && m.hop_crit_ns_m > 0.0)
			a->c_ground_ns_m = a->ground_damping_ratio * m.hop_crit_ns_m;
		if (a->mix_cross_frac >= 0.0 && m.body_hz > 0.0 && m.hop_hz > m.body_hz)
			a->mix_cross_hz = m.body_hz * pow(m.hop_hz / m.body_hz, a->mix_cross_frac);
	}
}

/*
 * The number of a parameter message: three decimals at most, trailing zeros dropped, "nan",
 * "inf" and "-inf" (and "inf" from 1e18 up).
 */
static void put_double(struct strbuf *m, double v)
{
	if (isnan(v)) {
		strbuf_str(m, "nan");
		return;
	}
	if (v < 0) {
		strbuf_chr(m, '-');
		v = -v;
	}
	if (isinf(v) || v >= 1e18) {
		strbuf_str(m, "inf");
		return;
	}
	uint64_t scaled = (uint64_t)llround(v * 1000.0);

	strbuf_uint(m, scaled / 1000);
	if (scaled % 1000) {
		char frac[5] = { '.', (char)('0' + scaled / 100 % 10),
				 (char)('0' + scaled / 10 % 10), (char)('0' + scaled % 10), '\0' };
		int end = 3;

		while (frac[end] == '0')
			frac[end--] = '\0';
		strbuf_str(m, frac);
	}
}

/* "<field>[<idx>] = <value>: <why>" into msg (no index when idx < 0). Returns -EINVAL. */
static int fail_d(char *msg, size_t len, const char *field, int idx, double v, const char *why)
{
	struct strbuf m;

	strbuf_init(&m, msg, len);
	strbuf_str(&m, field);
	if (idx >= 0) {
		strbuf_chr(&m, '[');
		strbuf_uint(&m, (uint64_t)idx);
		strbuf_chr(&m, ']');
	}
	strbuf_str(&m, " = ");
	put_double(&m, v);
	strbuf_str(&m, ": ");
	strbuf_str(&m, why);
	return -EINVAL;
}

#define FAIL(field, idx, v, why) return fail_d(msg, msg_len, field, idx, (double)(v), why)
#define NEED(cond, field, idx, v, why)                                                             \
	do {                                                                                       \
		if (!(cond))                                                                       \
			FAIL(field, idx, v, why);                                                  \
	} while (0)

static bool finite_pos(double v)
{
	return isfinite(v) && v > 0.0;
}

static bool in_range(double v, double lo, double hi)
{
	return isfinite(v) && v >= lo && v <= hi;
}

static int check_setting(const struct ctl_setting *s, const struct ctl_damper_params *d,
			 const char *field, int idx, char *msg, size_t msg_len)
{
	NEED(in_range(s->comp_ls, d->act_min, d->act_max), field, idx, s->comp_ls,
	     "comp_ls outside the damper's act_min..act_max");
	NEED(in_range(s->comp_hs, d->act_min, d->act_max), field, idx, s->comp_hs,
	     "comp_hs outside the damper's act_min..act_max");
	NEED(in_range(s->rebound, d->act_min, d->act_max), field, idx, s->rebound,
	     "rebound outside the damper's act_min..act_max");
	return 0;
}

static int check_offset(const struct ctl_setting *s, const struct ctl_damper_params *d,
			const char *field, int idx, char *msg, size_t msg_len)
{
	double span = d->act_max - d->act_min;

	NEED(in_range(s->comp_ls, -span, span), field, idx, s->comp_ls,
	     "comp_ls offset larger than the damper's range");
	NEED(in_range(s->comp_hs, -span, span), field, idx, s->comp_hs,
	     "comp_hs offset larger than the damper's range");
	NEED(in_range(s->rebound, -span, span), field, idx, s->rebound,
	     "rebound offset larger than the damper's range");
	return 0;
}

/* Axle i's damper map: from act_min to act_max, settings and each channel ascending. */
static int check_map(const struct ctl_damper_params *d, int i, char *msg, size_t msg_len)
{
	unsigned int n = d->n_map;

	if (!n)
		return 0;
	NEED(n >= 2 && n <= CTL_DAMPER_MAP_MAX, "axle.damper.n_map", i, n,
	     "must be 0 (linear) or 2..16 points");
	NEED(d->map_setting[0] == d->act_min, "axle.damper.map_setting", i, d->map_setting[0],
	     "the first point must be at act_min");
	NEED(d->map_setting[n - 1] == d->act_max, "axle.damper.map_setting", i,
	     d->map_setting[n - 1], "the last point must be at act_max");
	for (unsigned int k = 0; k < n; k++) {
		NEED(finite_pos(d->map_comp_ns_m[k]), "axle.damper.map_comp_ns_m", i,
		     d->map_comp_ns_m[k], "must be above 0");
		NEED(finite_pos(d->map_reb_ns_m[k]), "axle.damper.map_reb_ns_m", i,
		     d->map_reb_ns_m[k], "must be above 0");
		if (!k)
			continue;
		NEED(d->map_setting[k] > d->map_setting[k - 1], "axle.damper.map_setting", i,
		     d->map_setting[k], "must ascend strictly");
		NEED(d->map_comp_ns_m[k] > d->map_comp_ns_m[k - 1], "axle.damper.map_comp_ns_m", i,
		     d->map_comp_ns_m[k], "must ascend strictly (firmer settings damp more)");
		NEED(d->map_reb_ns_m[k] > d->map_reb_ns_m[k - 1], "axle.damper.map_reb_ns_m", i,
		     d->map_reb_ns_m[k], "must ascend strictly (firmer settings damp more)");
	}
	return 0;
}

/* The relative gains of axle i and the vehicle quantities each needs. */
static int check_relative(const struct ctl_params *p, int i, char *msg, size_t msg_len)
{
	const struct ctl_axle_params *a = &p->axle[i];
	struct ctl_axle_modes m;

	ctl_axle_modes(p, i, &m);
	NEED(in_range(a->sky_damping_ratio, 0.0, 20.0), "axle.sky_damping_ratio", i,
	     a->sky_damping_ratio, "must be within 0..20");
	NEED(in_range(a->ground_damping_ratio, 0.0, 20.0), "axle.ground_damping_ratio", i,
	     a->ground_damping_ratio, "must be within 0..20");
	NEED(isfinite(a->mix_cross_frac) && a->mix_cross_frac <= 1.0, "axle.mix_cross_frac", i,
	     a->mix_cross_frac, "must be at most 1 (negative: mix_cross_hz as set)");
	NEED(!(a->sky_damping_ratio > 0.0) || m.body_crit_ns_m > 0.0, "axle.sky_damping_ratio", i,
	     a->sky_damping_ratio, "needs wheel_rate_n_per_mm and sprung_mass_kg above 0");
	NEED(!(a->ground_damping_ratio > 0.0) || m.hop_crit_ns_m > 0.0, "axle.ground_damping_ratio",
	     i, a->ground_damping_ratio, "needs wheel_rate_n_per_mm and unsprung_mass_kg above 0");
	NEED(a->mix_cross_frac < 0.0 || (m.body_hz > 0.0 && m.hop_hz > m.body_hz),
	     "axle.mix_cross_frac", i, a->mix_cross_frac,
	     "needs the wheel rate and both masses above 0, wheel hop above the body mode");
	return 0;
}

static int check_axles(const struct ctl_params *p, char *msg, size_t msg_len)
{
	int front = 0, rear = 0, rc;

	NEED(p->n_axles >= 1 && p->n_axles <= CTL_MAX_AXLES, "n_axles", -1, p->n_axles,
	     "must be 1 or 2");
	for (int i = 0; i < p->n_axles; i++) {
		const struct ctl_axle_params *a = &p->axle[i];
		const struct ctl_damper_params *d = &a->damper;

		NEED(a->pos <= CTL_AXLE_REAR, "axle.pos", i, a->pos,
		     "must be 0 (front) or 1 (rear)");
		front += a->pos == CTL_AXLE_FRONT;
		rear += a->pos == CTL_AXLE_REAR;
		NEED(a->stroke_kind <= CTL_STROKE_SHOCK, "axle.stroke_kind", i, a->stroke_kind,
		     "must be 0 (wheel) or 1 (shock)");
		NEED(in_range(a->leverage_ratio, 0.2, 10.0), "axle.leverage_ratio", i,
		     a->leverage_ratio, "must be within 0.2..10");
		NEED(in_range(a->travel_mm, 5.0, 500.0), "axle.travel_mm", i, a->travel_mm,
		     "must be within 5..500 mm");
		NEED(isfinite(d->act_min) && isfinite(d->act_max) && d->act_max > d->act_min,
		     "axle.damper.act_max", i, d->act_max, "must be above act_min");
		NEED(in_range(d->act_step, 0.0, (d->act_max - d->act_min) / 2.0),
		     "axle.damper.act_step", i, d->act_step, "must be within 0..half the range");
		NEED(finite_pos(d->c_min_ns_m), "axle.damper.c_min_ns_m", i, d->c_min_ns_m,
		     "must be positive");
		NEED(isfinite(d->c_max_ns_m) && d->c_max_ns_m > d->c_min_ns_m,
		     "axle.damper.c_max_ns_m", i, d->c_max_ns_m, "must be above c_min_ns_m");
		NEED(in_range(d->viscous_frac, 0.0, 1.0), "axle.damper.viscous_frac", i,
		     d->viscous_frac, "must be within 0..1");
		NEED(in_range(d->achieve_tol, 0.0, d->act_max - d->act_min),
		     "axle.damper.achieve_tol", i, d->achieve_tol,
		     "must be within 0..the damper's range");
		NEED(d->response_us <= 10000000, "axle.damper.response_us", i, d->response_us,
		     "must be within 0..10000000");
		rc = check_map(d, i, msg, msg_len);
		if (rc)
			return rc;
		NEED(a->law <= CTL_LAW_SH_ADD_SPLIT, "axle.law", i, a->law, "unknown law (0..5)");
		NEED(a->law != CTL_LAW_SH_ADD_SPLIT || in_range(a->mix_cross_hz, 0.5, 20.0),
		     "axle.mix_cross_hz", i, a->mix_cross_hz, "must be within 0.5..20");
		NEED(in_range(a->sky_soft, 0.0, d->act_max - d->act_min), "axle.sky_soft", i,
		     a->sky_soft, "must be within 0..the damper's range");
		NEED(in_range(a->sky_vrel_floor_m_s, 0.01, 10.0), "axle.sky_vrel_floor_m_s", i,
		     a->sky_vrel_floor_m_s, "must be within 0.01..10");
		NEED(in_range(a->sky_vrel_rms_ratio, 0.0, 10.0), "axle.sky_vrel_rms_ratio", i,
		     a->sky_vrel_rms_ratio, "must be within 0..10");
		rc = check_relative(p, i, msg, msg_len);
		if (rc)
			return rc;
		NEED(in_range(a->c_sky_ns_m, 0.0, 1e6), "axle.c_sky_ns_m", i, a->c_sky_ns_m,
		     "must be within 0..1e6");
		NEED(in_range(a->c_ground_ns_m, 0.0, 1e6), "axle.c_ground_ns_m", i,
		     a->c_ground_ns_m, "must be within 0..1e6");
		NEED(in_range(p->tyre_rate_n_per_mm[i], 0.0, 1e5), "tyre_rate_n_per_mm", i,
		     p->tyre_rate_n_per_mm[i], "must be within 0..1e5");
		NEED(in_range(p->wheel_rate_n_per_mm[i], 0.0, 1e5), "wheel_rate_n_per_mm", i,
		     p->wheel_rate_n_per_mm[i], "must be within 0..1e5");
		NEED(in_range(p->sprung_mass_kg[i], 0.0, 1e4), "sprung_mass_kg", i,
		     p->sprung_mass_kg[i], "must be within 0..1e4");
		NEED(in_range(p->unsprung_mass_kg[i], 0.0, 1e3), "unsprung_mass_kg", i,
		     p->unsprung_mass_kg[i], "must be within 0..1e3");
		NEED(a->law == CTL_LAW_NONE || p->sig[CTL_SIG_ACCEL0 + i].present, "axle.law", i,
		     a->law, "needs the body acceleration of this axle");
		rc = check_setting(&a->safe, d, "axle.safe", i, msg, msg_len);
		if (rc)
			return rc;
		for (int m = 0; m < p->n_modes && m < CTL_MAX_MODES; m++) {
			rc = check_setting(&p->modes[m].axle[i], d, "modes.axle", m, msg, msg_len);
			if (rc)
				return rc;
		}
		for (int s = 0; s < p->n_speed_points && s < CTL_MAX_SPEED_POINTS; s++) {
			rc = check_offset(&p->speed_map[s].offset[i], d, "speed_map.offset", s, msg,
					  msg_len);
			if (rc)
				return rc;
		}
		rc = check_offset(&p->rough_offset, d, "rough_offset", -1, msg, msg_len);
		if (rc)
			return rc;
	}
	NEED(front <= 1 && rear <= 1, "axle.pos", 1, p->axle[1].pos,
	     "two axles must be one front and one rear");
	return 0;
}

static int check_signals(const struct ctl_params *p, char *msg, size_t msg_len)
{
	for (int s = 0; s < CTL_SIG_COUNT; s++) {
		const struct ctl_signal_params *sp = &p->sig[s];
		bool axle_sig = s == CTL_SIG_STROKE1 || s == CTL_SIG_ACCEL1 || s == CTL_SIG_TEMP1 ||
				s == CTL_SIG_DAMPER1;

		if (axle_sig && p->n_axles < 2)
			continue;
		if (s == CTL_SIG_STROKE0 || s == CTL_SIG_STROKE1 || s == CTL_SIG_SPEED)
			NEED(sp->present, ctl_sig_name((unsigned)s), -1, 0, "must be present");
		if (!sp->present)
			continue;
		if (s == CTL_SIG_STROKE0 || s == CTL_SIG_STROKE1 || s == CTL_SIG_SPEED)
			NEED(sp->cycle_us >= 100 && sp->cycle_us <= 1000000,
			     ctl_sig_name((unsigned)s), -1, sp->cycle_us,
			     "cycle_us must be within 100..1000000");
		NEED(sp->cycle_us <= 10000000, ctl_sig_name((unsigned)s), -1, sp->cycle_us,
		     "cycle_us must be at most 10 s");
		NEED(isfinite(sp->min) && isfinite(sp->max) && sp->max >= sp->min,
		     ctl_sig_name((unsigned)s), -1, sp->max, "max below min");
		NEED(in_range(sp->tolerance, 0.0, 1e9), ctl_sig_name((unsigned)s), -1,
		     sp->tolerance, "tolerance must be >= 0");
		NEED(in_range(sp->max_rate_per_s, 0.0, 1e12), ctl_sig_name((unsigned)s), -1,
		     sp->max_rate_per_s, "max_rate_per_s must be >= 0");
		NEED(in_range(sp->stuck_tolerance, 0.0, 1e9), ctl_sig_name((unsigned)s), -1,
		     sp->stuck_tolerance, "stuck_tolerance must be >= 0");
		uint64_t to = ctl_timeout_us(sp);

		if (s == CTL_SIG_STROKE0 || s == CTL_SIG_STROKE1)
			NEED(to + p->reaction_us <= p->ftt_us, ctl_sig_name((unsigned)s), -1,
			     (double)to, "timeout_us + reaction_us exceeds ftt_us");
		NEED(!sp->cycle_us || to > sp->cycle_us, ctl_sig_name((unsigned)s), -1, (double)to,
		     "timeout_us must exceed cycle_us");
	}
	NEED(p->brake_kind <= CTL_BRAKE_PRESSURE, "brake_kind", -1, p->brake_kind,
	     "must be 0 (absent), 1 (switch) or 2 (pressure)");
	NEED((p->brake_kind != CTL_BRAKE_ABSENT) == p->sig[CTL_SIG_BRAKE].present, "brake_kind", -1,
	     p->brake_kind, "disagrees with the brake signal's presence");
	return 0;
}

static int check_modes(const struct ctl_params *p, char *msg, size_t msg_len)
{
	const uint32_t known = CTL_REASON_BOTTOM_OUT | CTL_REASON_ANTI_DIVE | CTL_REASON_TOP_OUT |
			       CTL_REASON_ROUGH | CTL_REASON_SPEED_MAP | CTL_REASON_LAW |
			       CTL_REASON_TEMP_COMP;

	NEED(p->n_modes >= 1 && p->n_modes <= CTL_MAX_MODES, "n_modes", -1, p->n_modes,
	     "must be within 1..8");
	NEED(p->default_mode < p->n_modes || p->default_mode == CTL_MODE_AUTO, "default_mode", -1,
	     p->default_mode, "must index the mode table or be 15 (auto)");
	NEED(p->auto_base_mode < p->n_modes, "auto_base_mode", -1, p->auto_base_mode,
	     "must index the mode table");
	NEED(!(p->overlays_manual & ~known), "overlays_manual", -1, p->overlays_manual,
	     "unknown overlay bits");
	NEED(!(p->overlays_auto & ~known), "overlays_auto", -1, p->overlays_auto,
	     "unknown overlay bits");
	NEED(p->n_speed_points <= CTL_MAX_SPEED_POINTS, "n_speed_points", -1, p->n_speed_points,
	     "must be at most 16");
	for (int i = 0; i < p->n_speed_points; i++) {
		NEED(in_range(p->speed_map[i].speed_kph, 0.0, 400.0), "speed_map.speed_kph", i,
		     p->speed_map[i].speed_kph, "must be within 0..400");
		if (i)
			NEED(p->speed_map[i].speed_kph > p->speed_map[i - 1].speed_kph,
			     "speed_map.speed_kph", i, p->speed_map[i].speed_kph,
			     "must be ascending");
	}
	NEED(isfinite(p->sm_on_kph) && p->sm_off_kph <= p->sm_on_kph, "sm_off_kph", -1,
	     p->sm_off_kph, "must not exceed sm_on_kph");
	return 0;
}

static int check_overlays(const struct ctl_params *p, char *msg, size_t msg_len)
{
	NEED(in_range(p->bo_travel_pct, 50.0, 100.0), "bo_travel_pct", -1, p->bo_travel_pct,
	     "must be within 50..100");
	NEED(in_range(p->bo_fast_travel_pct, 0.0, p->bo_travel_pct), "bo_fast_travel_pct", -1,
	     p->bo_fast_travel_pct, "must be within 0..bo_travel_pct");
	NEED(finite_pos(p->bo_fast_vel_mm_s), "bo_fast_vel_mm_s", -1, p->bo_fast_vel_mm_s,
	     "must be positive");
	NEED(in_range(p->bo_exit_pct, 0.0, p->bo_travel_pct), "bo_exit_pct", -1, p->bo_exit_pct,
	     "must be within 0..bo_travel_pct");
	NEED(finite_pos(p->ad_mass_kg), "ad_mass_kg", -1, p->ad_mass_kg, "must be positive");
	NEED(finite_pos(p->ad_cg_height_m), "ad_cg_height_m", -1, p->ad_cg_height_m,
	     "must be positive");
	NEED(finite_pos(p->ad_wheelbase_m), "ad_wheelbase_m", -1, p->ad_wheelbase_m,
	     "must be positive");
	NEED(finite_pos(p->ad_decel_on_m_s2), "ad_decel_on_m_s2", -1, p->ad_decel_on_m_s2,
	     "must be positive");
	NEED(in_range(p->ad_decel_off_m_s2, 0.0, p->ad_decel_on_m_s2), "ad_decel_off_m_s2", -1,
	     p->ad_decel_off_m_s2, "must be within 0..ad_decel_on_m_s2");
	NEED(in_range(p->ad_pressure_off_bar, 0.0, p->ad_pressure_on_bar), "ad_pressure_off_bar",
	     -1, p->ad_pressure_off_bar, "must be within 0..ad_pressure_on_bar");
	NEED(in_range(p->ad_switch_decel_m_s2, 0.0, 20.0), "ad_switch_decel_m_s2", -1,
	     p->ad_switch_decel_m_s2, "must be within 0..20");
	NEED(in_range(p->ad_bar_decel_m_s2, 0.0, 20.0), "ad_bar_decel_m_s2", -1,
	     p->ad_bar_decel_m_s2, "must be within 0..20");
	NEED(in_range(p->ad_min_kph, 0.0, 100.0), "ad_min_kph", -1, p->ad_min_kph,
	     "must be within 0..100");
	NEED(finite_pos(p->ad_full_n), "ad_full_n", -1, p->ad_full_n, "must be positive");
	NEED(isfinite(p->ad_front_comp_add), "ad_front_comp_add", -1, p->ad_front_comp_add,
	     "must be finite");
	NEED(isfinite(p->ad_rear_reb_add), "ad_rear_reb_add", -1, p->ad_rear_reb_add,
	     "must be finite");
	NEED(finite_pos(p->to_vel_on_mm_s), "to_vel_on_mm_s", -1, p->to_vel_on_mm_s,
	     "must be positive");
	NEED(in_range(p->to_vel_off_mm_s, 0.0, p->to_vel_on_mm_s), "to_vel_off_mm_s", -1,
	     p->to_vel_off_mm_s, "must be within 0..to_vel_on_mm_s");
	NEED(isfinite(p->to_reb_add), "to_reb_add", -1, p->to_reb_add, "must be finite");
	NEED(in_range(p->rough_hp_hz, 0.1, p->deriv_cutoff_hz / 2.0), "rough_hp_hz", -1,
	     p->rough_hp_hz, "must be within 0.1..deriv_cutoff_hz/2");
	NEED(in_range(p->rough_tau_s, 0.05, 600.0), "rough_tau_s", -1, p->rough_tau_s,
	     "must be within 0.05..600 s");
	NEED(in_range(p->rough_min_kph, 1.0, 400.0), "rough_min_kph", -1, p->rough_min_kph,
	     "must be within 1..400");
	NEED(p->rough_class_on <= 7, "rough_class_on", -1, p->rough_class_on,
	     "must be 0 (A) .. 7 (H)");
	NEED(p->rough_class_off < p->rough_class_on, "rough_class_off", -1, p->rough_class_off,
	     "must be below rough_class_on");
	NEED(in_range(p->temp_ref_c, -30.0, 150.0), "temp_ref_c", -1, p->temp_ref_c,
	     "must be within -30..150");
	NEED(in_range(p->temp_visc_per_c, 0.9, 1.0), "temp_visc_per_c", -1, p->temp_visc_per_c,
	     "must be within 0.9..1 (0.985 = -1.5 %/degC)");
	NEED(in_range(p->temp_deadband_c, 0.0, 50.0), "temp_deadband_c", -1, p->temp_deadband_c,
	     "must be within 0..50");
	NEED(in_range(p->quant_hyst, 0.0, 1.0), "quant_hyst", -1, p->quant_hyst,
	     "must be within 0..1 step");
	NEED(p->rough_lp_hz == 0.0 ||
		     in_range(p->rough_lp_hz, 2.0 * p->rough_hp_hz, p->deriv_cutoff_hz),
	     "rough_lp_hz", -1, p->rough_lp_hz,
	     "must be 0 or within 2 x rough_hp_hz..deriv_cutoff_hz");
	return 0;
}

double ctl_params_ad_full_n(const struct ctl_params *p)
{
	return p->ad_mass_kg * CTL_G_M_S2 * p->ad_cg_height_m / p->ad_wheelbase_m;
}

bool ctl_params_pitch_possible(const struct ctl_params *p)
{
	return p->preview_window_us && p->pitch_inertia_kgm2 > 0.0 && p->sprung_mass_kg[0] > 0.0 &&
	       p->sprung_mass_kg[1] > 0.0;
}

int ctl_params_check(const struct ctl_params *given, char *msg, size_t msg_len)
{
	/* the checks see the gains the core will use: the relative ones resolved */
	struct ctl_params resolved = *given;
	const struct ctl_params *p = &resolved;
	int rc;

	ctl_params_resolve(&resolved);

	if (msg_len)
		msg[0] = '\0';
	rc = check_modes(p, msg, msg_len);
	if (rc)
		return rc;
	rc = check_axles(p, msg, msg_len);
	if (rc)
		return rc;
	NEED(in_range(p->ftt_us, 1000, 10000000), "ftt_us", -1, p->ftt_us,
	     "must be within 1000..10000000");
	NEED(p->reaction_us < p->ftt_us, "reaction_us", -1, p->reaction_us, "must be below ftt_us");
	NEED(p->recover_n >= 1 && p->recover_n <= 100000, "recover_n", -1, p->recover_n,
	     "must be within 1..100000");
	NEED(p->cmd_period_us >= 1000 && p->cmd_period_us <= 1000000, "cmd_period_us", -1,
	     p->cmd_period_us, "must be within 1000..1000000");
	NEED(p->cmd_period_us <= p->reaction_us, "cmd_period_us", -1, p->cmd_period_us,
	     "must not exceed reaction_us (a command must go out within the reaction time)");
	NEED(in_range(p->moving_kph, 0.5, 100.0), "moving_kph", -1, p->moving_kph,
	     "must be within 0.5..100");
	NEED(in_range(p->excite_accel_m_s2, 0.0, 1000.0), "excite_accel_m_s2", -1,
	     p->excite_accel_m_s2, "must be within 0..1000");
	NEED(in_range(p->excite_travel_mm, 0.0, 1000.0), "excite_travel_mm", -1,
	     p->excite_travel_mm, "must be within 0..1000");
	NEED(p->excite_road_class <= 7, "excite_road_class", -1, p->excite_road_class,
	     "must be 0 (A)..7 (H)");
	NEED(p->excite_window_us >= 10000 && p->excite_window_us <= 60000000, "excite_window_us",
	     -1, p->excite_window_us, "must be within 10000..60000000");
	NEED(p->speed_xcheck_us <= 600000000, "speed_xcheck_us", -1, p->speed_xcheck_us,
	     "must be within 0..600000000");
	NEED(!p->speed_xcheck_us || in_range(p->speed_xcheck_travel_mm, 0.1, 1000.0),
	     "speed_xcheck_travel_mm", -1, p->speed_xcheck_travel_mm, "must be within 0.1..1000");
	NEED(in_range(p->speed_xcheck_frozen_kph, 0.0, 10.0), "speed_xcheck_frozen_kph", -1,
	     p->speed_xcheck_frozen_kph, "must be within 0..10");
	NEED(p->preview_lead_us <= 200000, "preview_lead_us", -1, p->preview_lead_us,
	     "must be within 0..200000");
	NEED(p->preview_window_us <= 100000, "preview_window_us", -1, p->preview_window_us,
	     "must be within 0..100000 (0 = off)");
	NEED(p->preview_span_us <= 1000000, "preview_span_us", -1, p->preview_span_us,
	     "must be within 0..1000000");
	NEED(!p->preview_window_us || p->n_axles == 2, "preview_window_us", -1,
	     p->preview_window_us, "needs two axles (the rear meets the front's road)");
	NEED(in_range(p->pitch_inertia_kgm2, 0.0, 1e4), "pitch_inertia_kgm2", -1,
	     p->pitch_inertia_kgm2, "must be within 0..1e4 (0 = unknown)");
	NEED(in_range(p->preview_pitch_ratio, 0.0, 2.0), "preview_pitch_ratio", -1,
	     p->preview_pitch_ratio, "must be within 0..2 (0 = off)");
	NEED(!(p->preview_pitch_ratio > 0.0) || ctl_params_pitch_possible(p), "preview_pitch_ratio",
	     -1, p->preview_pitch_ratio,
	     "needs the preview on, pitch_inertia_kgm2 and both sprung masses above 0");
	rc = check_signals(p, msg, msg_len);
	if (rc)
		return rc;
	double rate = 1e6 / p->sig[CTL_SIG_STROKE0].cycle_us;

	NEED(in_range(p->deriv_cutoff_hz, 1.0, rate * 0.45), "deriv_cutoff_hz", -1,
	     p->deriv_cutoff_hz, "must be within 1 Hz..0.45 x the stroke sample rate");
	if (p->n_axles > 1)
		NEED(p->sig[CTL_SIG_STROKE1].cycle_us == p->sig[CTL_SIG_STROKE0].cycle_us,
		     "stroke1.cycle_us", -1, p->sig[CTL_SIG_STROKE1].cycle_us,
		     "must equal stroke0.cycle_us");
	rate = 1e6 / p->sig[CTL_SIG_SPEED].cycle_us;
	NEED(in_range(p->accel_cutoff_hz, 0.05, rate * 0.45), "accel_cutoff_hz", -1,
	     p->accel_cutoff_hz, "must be within 0.05 Hz..0.45 x the speed sample rate");
	NEED(in_range(p->body_hp_hz, 0.01, 5.0), "body_hp_hz", -1, p->body_hp_hz,
	     "must be within 0.01..5 Hz");
	return check_overlays(p, msg, msg_len);
}

uint64_t ctl_timeout_us(const struct ctl_signal_params *sp)
{
	if (sp->timeout_us)
		return sp->timeout_us;
	return 3ull * sp->cycle_us;
}

void ctl_inputs_clear(struct ctl_inputs *in)
{
	memset(in->n_sample, 0, sizeof(in->n_sample));
	in->bus_state = CTL_BUS_OK;
}

const char *ctl_fs_state_name(unsigned int fs_state)
{
	return names_name(NAMES_FS_STATE, fs_state);
}

const char *ctl_sig_name(unsigned int sig)
{
	static const char *const names[] = {
		[CTL_SIG_STROKE0] = "stroke0",	 [CTL_SIG_STROKE1] = "stroke1",
		[CTL_SIG_SPEED] = "speed",	 [CTL_SIG_BRAKE] = "brake",
		[CTL_SIG_ACCEL0] = "accel0",	 [CTL_SIG_ACCEL1] = "accel1",
		[CTL_SIG_TEMP0] = "temp0",	 [CTL_SIG_TEMP1] = "temp1",
		[CTL_SIG_DAMPER0] = "damper0",	 [CTL_SIG_DAMPER1] = "damper1",
		[CTL_SIG_MODE_REQ] = "mode_req",
	};

	return sig < sizeof(names) / sizeof(names[0]) ? names[sig] : "unknown";
}
