/* SPDX-License-Identifier: MIT */
/*
 * ctl_law: the semi-active control laws of the core (enum ctl_law): skyhook, groundhook, ADD,
 * split skyhook and the mixed skyhook-ADD split law. Reads the conditioned state of an axle
 * and sets the channels of its setting; the overlays around it are ctl_setting's. The damper
 * model (ctl_damper_*: the map, compression and rebound apart) is inline in ctl_internal.h: the
 * intake and the setting use it too.
 * Pure: no I/O, no clock, no logging, no allocation.
 */
#include "core/ctl_internal.h"

#include <math.h>
#include <stdbool.h>

/*
 * Both channels of a split law: the one that pulls the body down (rebound, when up is true)
 * or pushes it up (compression) gets the coefficient giving force_n at the current stroke
 * velocity (floored), the other act_min + sky_soft. Both are set, so when the stroke reverses
 * between two commands (wheel hop is 15-30 Hz, the command 100 Hz plus the valve's lag) the
 * valve already holds the right one.
 */
static void split_set(const struct ctl_axle_params *ap, bool up, double force_n, double v_rel,
		      double v_rms, double v_pred, struct ctl_setting *s)
{
	const struct ctl_damper_params *d = &ap->damper;
	double vr = fmax(fmax(fabs(v_rel), ap->sky_vrel_floor_m_s), ap->sky_vrel_rms_ratio * v_rms);

	/* the previewed travel velocity of the firm channel's direction (0: none) */
	if (up ? v_pred < 0.0 : v_pred > 0.0)
		vr = fmax(vr, fabs(v_pred));
	double firm =
		ctl_clampd(ctl_damper_setting_of_c(d, up ? CTL_CH_REB : CTL_CH_COMP, force_n / vr),
			   d->act_min, d->act_max);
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
			  double v_rms, double v_pred, struct ctl_setting *s)
{
	split_set(ap, v_body > 0.0, ap->c_sky_ns_m * fabs(v_body), v_rel, v_rms, v_pred, s);
}

/*
 * Mixed skyhook-ADD, split form (see enum ctl_law). Where the body acceleration dominates
 * (|a_b| > alpha |v_b|) the body motion is above the crossover and the damper is set against
 * the acceleration rather than the velocity, so the firm channel is chosen by the sign of a_b;
 * the demand force c_sky |a_b| / alpha equals c_sky |v_b| on the switching surface.
 */
static void sh_add_split(const struct ctl_axle_params *ap, double v_body, double a_body,
			 double v_rel, double v_rms, double v_pred, struct ctl_setting *s)
{
	double alpha = 2.0 * M_PI * ap->mix_cross_hz;

	if (fabs(a_body) <= alpha * fabs(v_body))
		split_set(ap, v_body > 0.0, ap->c_sky_ns_m * fabs(v_body), v_rel, v_rms, v_pred, s);
	else
		split_set(ap, a_body > 0.0, ap->c_sky_ns_m * fabs(a_body) / alpha, v_rel, v_rms,
			  v_pred, s);
}

/*
 * The rear's travel velocity that the preview foresees for the valve (rel. compression positive),
 * 0 when there is none or when following it would use up the travel: a rise ahead that would
 * take the travel past the bottom-out guard's fast threshold, or a fall that would take it to
 * full extension, is met on the law's own setting (a soft valve there runs into a stop).
 */
static double preview_vrel(const struct ctl_core *c, const struct ctl_axle_rt *a, double v_body)
{
	const struct ctl_params *p = &c->p;
	double dist = ctl_distance_at(c, c->last_now_us), v = c->speed_kph / 3.6;
	double v_road, rise, drop, travel_m = p->axle[1].travel_mm * 1e-3, x = a->travel_mm * 1e-3;

	if (!ctl_preview_road_vel(&c->pv, dist, v, p->preview_lead_us * 1e-6,
				  p->preview_window_us * 1e-6, &v_road) ||
	    !ctl_preview_span(&c->pv, dist, v, p->preview_span_us * 1e-6, &rise, &drop))
		return 0.0;
	double vr = v_road - v_body;

	if (vr > 0.0 && x + rise > p->bo_fast_travel_pct / 100.0 * travel_m)
		return 0.0;
	if (vr < 0.0 && x - drop < 0.0)
		return 0.0;
	return vr;
}

/* The rear's suspension force at travel velocity v_m_s (compression positive) from its damper
 * on the setting s, through the channel of that direction. */
static double rear_damper_n(const struct ctl_damper_params *d, const struct ctl_setting *s,
			    double v_m_s)
{
	enum ctl_damper_ch ch = v_m_s >= 0.0 ? CTL_CH_COMP : CTL_CH_REB;

	return ctl_damper_c_of_setting(d, ch, ch == CTL_CH_COMP ? s->comp_ls : s->rebound) * v_m_s;
}

/*
 * The front law through the body's pitch (ctl_params.preview_pitch_ratio): the acceleration
 * that the rear's coming stroke will add at the body point over the front axle by the end of
 * the valve's lag, up positive; *ret_h_s is that horizon (lead plus half the window). The rear
 * force changes by its damper's force at the previewed travel velocity less the present one
 * (on the rear's last command, which the preview has already set for it) plus its spring over
 * the travel until then; a rigid body passes each newton at the rear to the front point as
 * 1/m - a b / I (negative when I < m a b: a rear pushed up pitches the nose down). 0 when the
 * record does not reach the rear wheel's next stretch or the rear's signals are not usable.
 */
static double pitch_accel_m_s2(const struct ctl_core *c, double *ret_h_s)
{
	const struct ctl_params *p = &c->p;
	const struct ctl_axle_rt *r = &c->ax[1];
	double h_s = (p->preview_lead_us + 0.5 * p->preview_window_us) * 1e-6;
	double dist = ctl_distance_at(c, c->last_now_us), v_road;

	*ret_h_s = h_s;
	if (!plaus_usable(&c->sig[CTL_SIG_STROKE1]) || !plaus_usable(&c->sig[CTL_SIG_ACCEL1]) ||
	    !ctl_preview_road_vel(&c->pv, dist, c->speed_kph / 3.6, p->preview_lead_us * 1e-6,
				  p->preview_window_us * 1e-6, &v_road))
		return 0.0;
	const struct ctl_setting *q = ctl_last_setting(c, 1);
	const struct ctl_damper_params *d = &p->axle[1].damper;
	double v_now = r->wheel_vel_mm_s * 1e-3, v_next = v_road - r->body.vel;
	double df_n = rear_damper_n(d, q, v_next) - rear_damper_n(d, q, v_now) +
		      p->wheel_rate_n_per_mm[1] * 1e3 * 0.5 * (v_now + v_next) * h_s;
	double mf = p->sprung_mass_kg[0], mr = p->sprung_mass_kg[1], m = mf + mr;
	double a_m = p->ad_wheelbase_m * mr / m, b_m = p->ad_wheelbase_m * mf / m;

	return p->preview_pitch_ratio * (1.0 / m - a_m * b_m / p->pitch_inertia_kgm2) * df_n;
}

/* Semi-active law: sets the channel of the current stroke direction (split laws: both). */
bool ctl_law_apply(const struct ctl_core *c, int i, struct ctl_setting *s)
{
	const struct ctl_axle_params *ap = &c->p.axle[i];
	const struct ctl_damper_params *d = &ap->damper;
	const struct ctl_axle_rt *a = &c->ax[i];
	double v_rel = a->wheel_vel_mm_s * 1e-3; /* compression positive */
	double v_body = a->body.vel, v_wheel = v_body + v_rel;
	double v_rms = sqrt(a->vrel_ms_m2_s2);
	enum ctl_damper_ch ch = v_rel >= 0.0 ? CTL_CH_COMP : CTL_CH_REB;
	double cd = ctl_damper_c_of_setting(d, ch, d->act_min);

	double v_pred = 0.0;

	if (ap->law == CTL_LAW_NONE || !plaus_usable(&c->sig[CTL_SIG_ACCEL0 + i]))
		return false;
	double a_body = a->body.accel_hp;

	if (i == 1 && c->p.preview_window_us && ctl_speed_valid(c) &&
	    plaus_usable(&c->sig[CTL_SIG_STROKE0]))
		v_pred = preview_vrel(c, a, v_body);
	if (i == 0 && c->p.preview_pitch_ratio > 0.0 && ctl_speed_valid(c) &&
	    plaus_usable(&c->sig[CTL_SIG_STROKE0]) &&
	    (ap->law == CTL_LAW_SKYHOOK_SPLIT || ap->law == CTL_LAW_SH_ADD_SPLIT)) {
		double h_s, a_pitch = pitch_accel_m_s2(c, &h_s);

		/* the body as it will be when the valve has moved: the pitch's push grows from 0 */
		v_body += 0.5 * a_pitch * h_s;
		a_body += a_pitch;
	}
	if (ap->law == CTL_LAW_SKYHOOK_SPLIT) {
		skyhook_split(ap, v_body, v_rel, v_rms, v_pred, s);
		return true;
	}
	if (ap->law == CTL_LAW_SH_ADD_SPLIT) {
		sh_add_split(ap, v_body, a_body, v_rel, v_rms, v_pred, s);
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
			cd = ctl_damper_c_of_setting(d, ch, d->act_max);
		break;
	case CTL_LAW_NONE:
	case CTL_LAW_SKYHOOK_SPLIT: /* handled above: the split laws set both channels */
	case CTL_LAW_SH_ADD_SPLIT:
		return false;
	}
	double set = ctl_clampd(ctl_damper_setting_of_c(d, ch, cd), d->act_min, d->act_max);

	if (v_rel >= 0.0) {
		s->comp_ls = set;
		s->comp_hs = set;
	} else {
		s->rebound = set;
	}
	return true;
}
