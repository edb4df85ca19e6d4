/* SPDX-License-Identifier: MIT */
/*
 * ctl_internal: the layout behind the opaque struct ctl_state and the functions the parts of the
 * step share: ctl.c (init, modes, overlays, the step's order and the output), ctl_intake.c (the
 * samples in, conditioning, plausibility, validity of each role), ctl_law.c (the control laws
 * and the damper model) and ctl_setting.c (an axle's setting in the overlays' priority, clipped
 * and quantised). Not part of the API: callers, other modules and the unit tests must not
 * include it (they test through ctl.h).
 */
#ifndef SUSPD_CTL_INTERNAL_H
#define SUSPD_CTL_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/cond.h"
#include "core/ctl.h"
#include "core/ctl_preview.h"
#include "core/failsafe.h"
#include "core/plaus.h"
#include "core/roadclass.h"
#include "core/xcheck.h"

#define CTL_MAGIC 0x5355534bu /* "SUSK" */
/* Gravity, m/s^2: SPRING_G_M_PER_S2 of adv/spring.h (a sibling ring, not included here). */
#define CTL_G_M_S2 9.81

/* An on/off overlay with hysteresis (by the caller's thresholds) and minimum dwell. */
struct ctl_ovl {
	bool on;
	uint64_t changed_us;
};

struct ctl_axle_rt {
	struct cond_clock clk; /* the stroke's sample clock, for deriv */
	struct cond_deriv deriv;
	struct cond_bodyvel body;
	bool have_stroke;
	double travel_mm, travel_pct, wheel_vel_mm_s, shaft_vel_mm_s;
	double vrel_ms_m2_s2; /* mean square of the travel velocity (CTL_VREL_RMS_TAU_US), m^2/s^2 */
	uint64_t vrel_ms_us;  /* its last sample */
	bool bo_on, to_on;
	uint64_t bo_trig_us, to_trig_us;
	bool temp_on;
	double temp_c;
	double temp_factor_c; /* temperature the cached factor is for */
	double temp_factor;   /* damping at temp_c relative to temp_ref_c */
	bool damper_fault;
	bool damper_have;	   /* damper_act holds the damper's last reported setting */
	double damper_act;	   /* actual (compression) setting, actuator units */
	struct xcheck_achieve ach; /* command achieved */
	bool q_have;
	struct ctl_setting q; /* last quantised setting (before inversion) */
	/* motion for the other signals' stuck-at checks (ctl_params excite_*) */
	struct cond_swing travel_swing; /* wheel travel */
	struct cond_swing accel_swing;	/* body acceleration through accel_lp */
	struct cond_biquad accel_lp;
	bool accel_lp_on, accel_have;
	uint64_t accel_last_us;
};

struct ctl_core {
	uint32_t magic;
	struct ctl_params p;
	struct plaus_cfg pc[CTL_SIG_COUNT];
	struct plaus sig[CTL_SIG_COUNT];
	bool present[CTL_SIG_COUNT]; /* role configured (and its axle exists) */
	struct ctl_axle_rt ax[CTL_MAX_AXLES];
	struct cond_clock speed_clk; /* the speed's sample clock, for accel */
	struct cond_deriv accel;
	/*
	 * One estimator per axle: each filter state sees one stroke signal at its own sample rate
	 * (interleaving the axles through one state doubled its rate and mixed the signals).
	 */
	struct roadclass rc[CTL_MAX_AXLES];
	struct ctl_preview pv; /* the front's road for the rear (preview_window_us > 0) */
	struct failsafe fs;
	struct xcheck_speed xspeed; /* speed against strokes */
	struct ctl_ovl ad, rough, sm;
	bool started;
	uint64_t last_now_us;
	uint64_t next_cmd_us;
	uint64_t deadline_us;
	/* modes */
	uint8_t mode_sel, mode_base, mode_req;
	bool mode_switched_once;
	bool mode_req_bad;
	uint64_t mode_changed_us;
	/* vehicle */
	double speed_kph, accel_m_s2;
	uint64_t last_speed_us;
	double last_speed_kph;
	/* the last speed samples taken (a ring; n_speed_hist counts all), for the stroke samples
	 * of the same batch: the road estimate refers each to the speed at its time */
	uint64_t speed_hist_us[CTL_IN_MAX_OTHER];
	double speed_hist_kph[CTL_IN_MAX_OTHER];
	uint32_t n_speed_hist;
	double brake_value;
	double distance_m;
	/* bookkeeping */
	uint32_t key;
	bool have_key;
	uint8_t last_fs;
	uint32_t mode_switches;
	uint32_t n_future;
};

_Static_assert(sizeof(struct ctl_core) <= CTL_STATE_SIZE, "CTL_STATE_SIZE too small");
_Static_assert(_Alignof(struct ctl_core) <= _Alignof(max_align_t), "ctl_state alignment");

static inline double ctl_clampd(double v, double lo, double hi)
{
	return v < lo ? lo : (v > hi ? hi : v);
}

/* Role s is configured (and its axle exists). */
static inline bool ctl_sig_present(const struct ctl_core *c, int s)
{
	return c->present[s];
}

/* The speed is fresh and plausible, also against the strokes (the overlays and the road
 * estimate need it). */
static inline bool ctl_speed_valid(const struct ctl_core *c)
{
	return plaus_usable(&c->sig[CTL_SIG_SPEED]) && !c->xspeed.failed;
}

/* The distance ridden at t_us: the last speed sample's distance, run on at that speed. */
static inline double ctl_distance_at(const struct ctl_core *c, uint64_t t_us)
{
	double dt = ((double)t_us - (double)c->last_speed_us) * 1e-6;

	return c->distance_m + c->speed_kph / 3.6 * dt;
}

/*
 * The damper model the laws, the temperature compensation and the road estimate use: the setting
 * giving wheel-referred damping coefficient c (N s/m) on channel ch (enum ctl_damper_ch), not
 * clipped, and its inverse. The map of the damper params (n_map points, linear between them and
 * along the end segments beyond), or the linear map c_min_ns_m..c_max_ns_m on both channels.
 * Inline: they run on every stroke sample and every channel of every command.
 */
static inline double ctl_damper_interp(const double *x, const double *y, unsigned int n, double v)
{
	unsigned int k = 1;

	while (k < n - 1 && v > x[k])
		k++;
	return y[k - 1] + (v - x[k - 1]) / (x[k] - x[k - 1]) * (y[k] - y[k - 1]);
}

static inline double ctl_damper_setting_of_c(const struct ctl_damper_params *d,
					     enum ctl_damper_ch ch, double c)
{
	if (d->n_map >= 2)
		return ctl_damper_interp(ch == CTL_CH_REB ? d->map_reb_ns_m : d->map_comp_ns_m,
					 d->map_setting, d->n_map, c);
	return d->act_min +
	       (c - d->c_min_ns_m) / (d->c_max_ns_m - d->c_min_ns_m) * (d->act_max - d->act_min);
}

static inline double ctl_damper_c_of_setting(const struct ctl_damper_params *d,
					     enum ctl_damper_ch ch, double s)
{
	if (d->n_map >= 2)
		return ctl_damper_interp(d->map_setting,
					 ch == CTL_CH_REB ? d->map_reb_ns_m : d->map_comp_ns_m,
					 d->n_map, s);
	return d->c_min_ns_m +
	       (s - d->act_min) / (d->act_max - d->act_min) * (d->c_max_ns_m - d->c_min_ns_m);
}

/* Axle i's last setting sent (before inversion), or its safe setting before the first. */
static inline const struct ctl_setting *ctl_last_setting(const struct ctl_core *c, int i)
{
	return c->ax[i].q_have ? &c->ax[i].q : &c->p.axle[i].safe;
}

/* The mean of both channels' damping at setting s (the road estimate's damping). */
static inline double ctl_damper_c_mean(const struct ctl_damper_params *d, double s_comp,
				       double s_reb)
{
	return (ctl_damper_c_of_setting(d, CTL_CH_COMP, s_comp) +
		ctl_damper_c_of_setting(d, CTL_CH_REB, s_reb)) /
	       2.0;
}
/* ctl.c: the first step at now_us: every machine starts (INIT, the safe setting), the overlays'
 * dwells count as passed, the first command is due at once. */
void ctl_core_start(struct ctl_core *c, uint64_t now_us);

/* ctl_intake.c: the input side. */

/* Set up every role's plausibility configuration and the conditioning filters from c->p. */
void ctl_intake_init(struct ctl_core *c);

/* Axle i's quarter car for its road-class estimate, from c->p. */
void ctl_intake_plant(const struct ctl_core *c, int i, struct roadclass_plant *pl);

/* First step at now_us: every role waits for its first sample (absent roles: absent). */
void ctl_intake_start(struct ctl_core *c, uint64_t now_us);

/*
 * Take the samples of in (NULL: none arrived), per role in receive-time order, through the
 * role's plausibility machine; the accepted ones feed the filters, the road estimate and the
 * bottom-out and top-out triggers. Samples later than now_us are dropped and counted in
 * n_future. Then advance every configured role's plausibility machine to now_us (timeouts,
 * confirmation).
 */
void ctl_intake_step(struct ctl_core *c, const struct ctl_inputs *in, uint64_t now_us);

/* The road-class estimate that is reported and acts (the front's unless its stroke is lost). */
const struct roadclass *ctl_intake_road_est(const struct ctl_core *c);

/* An optional role (anything but the strokes) is faulted or a damper reports a fault. */
bool ctl_intake_optional_fault(const struct ctl_core *c);

/*
 * Fill what out reports of the inputs: per axle the conditioned values, the roles' states, the
 * speed, the road estimate, the distance, the CTL_FAULT_* bits of the roles (the caller adds
 * the bus's) and the sample bookkeeping (n_dup, n_old, n_missing, n_rejected).
 */
void ctl_intake_fill(const struct ctl_core *c, struct ctl_output *out);

/* Run axle i's command-achieved check on the command just composed (actuator units). */
void ctl_intake_achieve(struct ctl_core *c, int i, const struct ctl_setting *cmd, uint64_t now_us);

/* ctl_law.c: the control laws. */

/*
 * Apply axle i's semi-active law to s: the channel of the current stroke direction (split laws:
 * both). Returns false, leaving s as it was, when the axle has no law or its body acceleration
 * is not usable.
 */
bool ctl_law_apply(const struct ctl_core *c, int i, struct ctl_setting *s);

/* ctl_setting.c: an axle's setting. */

/*
 * Compose axle i's setting in s: the safe setting when safe, otherwise the base mode and the
 * overlays of en (CTL_REASON_*) that are on, load_k (0..1) scaling anti-dive; then clipped and
 * quantised. Returns the reason bits it contributes.
 */
uint32_t ctl_setting_compose(struct ctl_core *c, int i, uint32_t en, bool safe, double load_k,
			     struct ctl_setting *s);

#endif /* SUSPD_CTL_INTERNAL_H */
