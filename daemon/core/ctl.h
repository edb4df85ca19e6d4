/* SPDX-License-Identifier: MIT */
/*
 * ctl: the control core's public API. From validated parameters, the input samples that
 * arrived since the previous step (each with its receive time) and the current time, the core
 * decides the damper settings, the active mode, the reason and fault bits and when it must run
 * next. It is a pure module: no I/O, no clock, no logging and no allocation at all (the caller
 * owns every byte of state). It never looks a signal name up: the shell maps DBC signals to the
 * roles below once, at load time. docs/control.md describes the algorithms and every parameter.
 *
 * Conventions: time is uint64_t microseconds of CLOCK_MONOTONIC (read only by the caller).
 * Travel is positive in compression (0 = fully extended). Velocities of the wheel relative to
 * the body are positive in compression. Body velocity and acceleration are positive upward.
 * Damper settings are in the actuator's units (clicks or valve current in %) with larger meaning
 * firmer; set ctl_damper_params.invert when the damper counts the other way round.
 * Axle index 0 is the first configured axle (normally the front), 1 the second.
 */
#ifndef SUSPD_CTL_H
#define SUSPD_CTL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/ctl_states.h"

#define CTL_MAX_AXLES	     2
#define CTL_MAX_MODES	     8
#define CTL_MAX_SPEED_POINTS 16
#define CTL_DAMPER_MAP_MAX   16 /* points of a damper map */
#define CTL_MODE_NAME_LEN    16
/* Samples per role per step the inputs can carry (stroke at 500 Hz with a 10 ms tick: 5). */
#define CTL_IN_MAX_STROKE 64
#define CTL_IN_MAX_OTHER  16

/* Mode numbers, as carried on the bus: 0..n_modes-1 index the mode table. */
#define CTL_MODE_AUTO 15  /* automatic mode: base mode params.auto_base_mode plus overlays */
#define CTL_MODE_NONE 255 /* no request / unknown */

/* Where an axle sits (anti-dive firms the front compression and the rear rebound). */
enum ctl_axle_pos {
	CTL_AXLE_FRONT = 0,
	CTL_AXLE_REAR = 1,
};

/* What the stroke signal measures. */
enum ctl_stroke_kind {
	CTL_STROKE_WHEEL = 0, /* wheel travel in mm (a fork, or a sensor at the wheel) */
	CTL_STROKE_SHOCK = 1, /* shock stroke in mm; wheel travel = stroke * leverage_ratio */
};

/* What the brake signal carries. */
enum ctl_brake_kind {
	CTL_BRAKE_ABSENT = 0,
	CTL_BRAKE_SWITCH = 1,	/* value 0 = released, nonzero = applied */
	CTL_BRAKE_PRESSURE = 2, /* value in bar */
};

/* Optional semi-active law per axle (needs the body acceleration of that axle). */
enum ctl_law {
	CTL_LAW_NONE = 0,
	CTL_LAW_SKYHOOK = 1,	/* force -c_sky * body velocity where the damper can give it */
	CTL_LAW_GROUNDHOOK = 2, /* force -c_ground * wheel velocity where the damper can give it */
	CTL_LAW_ADD = 3,	/* acceleration-driven: c_max when a_body * v_rel < 0, else c_min */
	/*
	 * Skyhook for a damper with separate compression and rebound valves, by the sign of the
	 * body velocity v_b only: the channel that pulls the body back (rebound while it moves
	 * up, compression while it moves down) gets c = c_sky * |v_b| / max(|v_rel|,
	 * sky_vrel_floor_m_s), the other act_min + sky_soft. The valve itself picks the channel
	 * by the stroke direction, so the command follows the body (a few Hz), not the wheel.
	 */
	CTL_LAW_SKYHOOK_SPLIT = 4,
	/*
	 * Mixed skyhook-ADD (Savaresi & Spelta) in the split form: per sample, where
	 * |a_b| <= alpha * |v_b| (alpha = 2 pi mix_cross_hz: body motion below the crossover) it is
	 * the split skyhook above; where the acceleration dominates (above the crossover, the
	 * band the rider feels most) the channel that opposes the body acceleration a_b takes the
	 * demand c_sky * |a_b| / alpha / max(|v_rel|, sky_vrel_floor_m_s) (the same force at the
	 * switching surface, so the demand is continuous) and the other is soft.
	 */
	CTL_LAW_SH_ADD_SPLIT = 5,
};

/* Signal roles, the index of ctl_output.sig_state[]. */
enum ctl_sig {
	CTL_SIG_STROKE0 = 0,
	CTL_SIG_STROKE1,
	CTL_SIG_SPEED,
	CTL_SIG_BRAKE,
	CTL_SIG_ACCEL0,
	CTL_SIG_ACCEL1,
	CTL_SIG_TEMP0,
	CTL_SIG_TEMP1,
	CTL_SIG_DAMPER0,
	CTL_SIG_DAMPER1,
	CTL_SIG_MODE_REQ,
	CTL_SIG_COUNT,
};

/*
 * Reason bits: which overlays shape this output (carried in the command frame). Several may be
 * set; the priority is fail-safe > bottom-out > anti-dive > top-out > law/roughness > speed map
 * > base mode, temperature compensation applies on top of everything but the fail-safe.
 */
#define CTL_REASON_FAILSAFE   (1u << 0)	 /* safe setting commanded */
#define CTL_REASON_BOTTOM_OUT (1u << 1)	 /* bottom-out guard: firmest compression (any axle) */
#define CTL_REASON_ANTI_DIVE  (1u << 2)	 /* braking: front compression and rear rebound up */
#define CTL_REASON_TOP_OUT    (1u << 3)	 /* top-out / wheel-hop guard: rebound up (any axle) */
#define CTL_REASON_ROUGH      (1u << 4)	 /* road-roughness overlay active */
#define CTL_REASON_SPEED_MAP  (1u << 5)	 /* speed map applied */
#define CTL_REASON_LAW	      (1u << 6)	 /* semi-active law in control (any axle) */
#define CTL_REASON_TEMP_COMP  (1u << 7)	 /* oil-temperature compensation applied */
#define CTL_REASON_AUTO	      (1u << 8)	 /* automatic mode selected */
#define CTL_REASON_CLIPPED    (1u << 9)	 /* a setting was clipped to the damper's range */
#define CTL_REASON_NO_SPEED   (1u << 10) /* speed lost: speed-independent map */
#define CTL_REASON_MODE_HELD  (1u << 11) /* a requested mode waits for the minimum dwell */

/* Fault bits (carried in the status frame). A bit is set while the condition lasts. */
#define CTL_FAULT_STROKE0	(1u << 0)  /* axle 0 stroke: confirmed fault or recovering */
#define CTL_FAULT_STROKE1	(1u << 1)  /* axle 1 stroke: confirmed fault or recovering */
#define CTL_FAULT_SPEED		(1u << 2)  /* vehicle speed (also: implausible, bit 20) */
#define CTL_FAULT_BRAKE		(1u << 3)  /* brake input */
#define CTL_FAULT_ACCEL		(1u << 4)  /* a body acceleration input */
#define CTL_FAULT_TEMP		(1u << 5)  /* an oil temperature input */
#define CTL_FAULT_DAMPER_STATUS (1u << 6)  /* damper status frame lost or implausible */
#define CTL_FAULT_DAMPER0	(1u << 7)  /* damper on axle 0 reports a fault */
#define CTL_FAULT_DAMPER1	(1u << 8)  /* damper on axle 1 reports a fault */
#define CTL_FAULT_MODE_REQ	(1u << 9)  /* mode request lost, implausible or unknown mode */
#define CTL_FAULT_BUS_OFF	(1u << 10) /* CAN controller bus-off */
#define CTL_FAULT_BUS_PASSIVE	(1u << 11) /* error warning or error passive */
#define CTL_FAULT_BUS_DOWN	(1u << 12) /* interface down or gone */
#define CTL_FAULT_TIMEOUT	(1u << 13) /* some signal timed out */
#define CTL_FAULT_RANGE		(1u << 14) /* some signal out of range or too fast a change */
#define CTL_FAULT_STUCK		(1u << 15) /* some signal stuck while excited */
#define CTL_FAULT_E2E		(1u << 16) /* some signal failed its E2E check */
#define CTL_FAULT_PENDING	(1u << 17) /* some fault is being confirmed */
#define CTL_FAULT_CMD_NA0	(1u << 18) /* axle 0's damper does not achieve its command */
#define CTL_FAULT_CMD_NA1	(1u << 19) /* axle 1's damper does not achieve its command */
#define CTL_FAULT_SPEED_XCHECK	(1u << 20) /* speed implausible against the strokes */

/* Fault causes of a signal (ctl_output.sig_cause[]): why it left CTL_SIG_OK, kept until it is OK
 * again (several may be set). */
#define CTL_CAUSE_TIMEOUT (1u << 0) /* no intact frame within the timeout */
#define CTL_CAUSE_RANGE	  (1u << 1) /* out of range, not a number or marked invalid */
#define CTL_CAUSE_STUCK	  (1u << 2) /* no change while excited */
#define CTL_CAUSE_E2E	  (1u << 3) /* CRC or counter error */
#define CTL_CAUSE_RATE	  (1u << 4) /* too fast a change */

/* The status frame's fault bit of a signal role's input (CTL_SIG_*): both accelerometers share
 * CTL_FAULT_ACCEL, both temperatures CTL_FAULT_TEMP, both damper statuses
 * CTL_FAULT_DAMPER_STATUS. 0 for a role out of range. The one mapping, used by the core and by
 * the diagnostic clients that infer DTCs from the fault bits. */
uint32_t ctl_fault_of_role(unsigned int role);

/* The fault bits of a set of causes (CTL_CAUSE_*): range and rate share CTL_FAULT_RANGE.
 * 0 for no cause. */
uint32_t ctl_fault_of_causes(unsigned int causes);

/* ctl_sample.flags */
#define CTL_SAMPLE_INVALID (1u << 0) /* the frame marks the value invalid / not available */
#define CTL_SAMPLE_FAULT   (1u << 1) /* damper status: the damper reports a fault */

/* One received value. */
struct ctl_sample {
	uint64_t rx_us;	    /* receive time (kernel timestamp when available) */
	double value;	    /* in the role's unit (see struct ctl_inputs) */
	uint8_t e2e_status; /* enum e2e_status from core/e2e.h; 0 (E2E_STATUS_NONE) = no E2E */
	uint8_t flags;	    /* CTL_SAMPLE_* */
};

/*
 * The samples that arrived since the previous step, as one table indexed by role (enum
 * ctl_sig), each role's in any order (the core sorts by rx_us, drops duplicates and samples
 * older than the last one it accepted, and counts missing ones). The caller sets the counts,
 * at most ctl_inputs_cap(role); entries beyond a count are not read. A role absent in the
 * params is ignored. The structure is caller-owned and only read by ctl_step().
 * Units, by role: stroke mm (see stroke_kind); speed km/h; brake switch 0/1 or pressure in
 * bar; accel body vertical m/s^2; temp oil temperature deg C; damper the actual setting in
 * actuator units (CTL_SAMPLE_FAULT = fault); mode request the mode number or CTL_MODE_AUTO.
 */
struct ctl_inputs {
	struct ctl_sample sample[CTL_SIG_COUNT][CTL_IN_MAX_STROKE];
	uint8_t n_sample[CTL_SIG_COUNT];
	uint8_t bus_state; /* enum ctl_bus_state, the current level (unknown values: as down) */
};

/* How many samples of a role one step takes: CTL_IN_MAX_STROKE for the strokes (the fastest
 * messages), CTL_IN_MAX_OTHER for the rest. */
static inline unsigned int ctl_inputs_cap(unsigned int role)
{
	return role == CTL_SIG_STROKE0 || role == CTL_SIG_STROKE1 ? CTL_IN_MAX_STROKE
								  : CTL_IN_MAX_OTHER;
}

/* Plausibility of one signal. Units are the role's unit (mm, km/h, bar, m/s^2, deg C). */
struct ctl_signal_params {
	bool present;		/* role configured (stroke and speed must be) */
	uint32_t cycle_us;	/* nominal period (DBC GenMsgCycleTime); 0 = event-driven */
	uint32_t timeout_us;	/* 0 = 3 * cycle_us (none if event-driven); from last intact rx */
	double min, max;	/* plausible range */
	double tolerance;	/* accepted beyond min/max (sensor and calibration error) */
	double max_rate_per_s;	/* largest plausible |change| per second; 0 = no check */
	uint32_t stuck_us;	/* stuck-at: no change for this long while excited; 0 = off */
	double stuck_tolerance; /* a change below this counts as no change */
};

/* One damper setting (per axle) in actuator units. */
struct ctl_setting {
	double comp_ls; /* low-speed compression */
	double comp_hs; /* high-speed compression (= comp_ls on a single-valve damper) */
	double rebound;
};

struct ctl_mode {
	char name[CTL_MODE_NAME_LEN]; /* NUL-terminated, for reports only */
	struct ctl_setting axle[CTL_MAX_AXLES];
};

/* One point of the speed map: offsets added to the base mode at this speed. */
struct ctl_speed_point {
	double speed_kph;
	struct ctl_setting offset[CTL_MAX_AXLES];
};

struct ctl_damper_params {
	double act_min;	     /* softest setting, actuator units */
	double act_max;	     /* firmest setting */
	double act_step;     /* quantum (1 for clicks), 0 = continuous */
	bool has_hs;	     /* separate high-speed compression adjuster */
	bool invert;	     /* the damper's units grow softer: command act_min+act_max-x */
	double c_min_ns_m;   /* wheel-referred damping coefficient at act_min, N*s/m */
	double c_max_ns_m;   /* at act_max (linear in between; used by laws and temp comp) */
	double viscous_frac; /* fraction of the damping that is viscous (temp-dependent), 0..1 */
	/*
	 * The damper map (issue 13): n_map points of setting -> wheel-referred damping (N*s/m at
	 * the velocity the adjuster was measured at), compression and rebound apart, linear
	 * between points and beyond the ends along the end segments. Settings strictly ascending
	 * from act_min to act_max, each channel's damping strictly ascending. n_map 0: the linear
	 * map c_min_ns_m..c_max_ns_m on both channels (the two-point special case).
	 */
	uint8_t n_map; /* 0 or 2..CTL_DAMPER_MAP_MAX */
	double map_setting[CTL_DAMPER_MAP_MAX];
	double map_comp_ns_m[CTL_DAMPER_MAP_MAX];
	double map_reb_ns_m[CTL_DAMPER_MAP_MAX];
	/*
	 * Command achieved (docs/control.md, "Cross-checks"): the damper's actual setting (the
	 * damper role's value) may differ from the commanded compression setting by up to
	 * achieve_tol (actuator units) for as long as response_us after the command changed; away
	 * by more for longer, the command is not achieved. response_us 0 turns the check off.
	 */
	double achieve_tol;
	uint32_t response_us;
};

/* The damper's channels, for its map. */
enum ctl_damper_ch {
	CTL_CH_COMP = 0, /* compression (low- and high-speed) */
	CTL_CH_REB = 1,	 /* rebound */
};

#define CTL_VREL_RMS_TAU_US 500000 /* time constant of the RMS travel velocity */

struct ctl_axle_params {
	uint8_t pos;	       /* enum ctl_axle_pos */
	uint8_t stroke_kind;   /* enum ctl_stroke_kind */
	double leverage_ratio; /* wheel travel / shock stroke (also used for shaft velocity) */
	double travel_mm;      /* full wheel travel */
	struct ctl_damper_params damper;
	uint8_t law;	      /* enum ctl_law */
	double c_sky_ns_m;    /* skyhook gain, N*s/m */
	double c_ground_ns_m; /* groundhook gain, N*s/m */
	double sky_soft;      /* split skyhook: other channel at act_min + this, actuator units */
	double sky_vrel_floor_m_s; /* split skyhook: |v_rel| floor of the demand, m/s, > 0 */
	/*
	 * split laws: the demand's divisor is also at least this x the RMS travel velocity of
	 * the last CTL_VREL_RMS_TAU_US (an exponential mean of v_rel^2): the valve acts after its
	 * lag, at the travel velocity it will meet, which a reversal or a top-out does not show.
	 * 0 = off, 0..10.
	 */
	double sky_vrel_rms_ratio;
	double mix_cross_hz;	 /* sh_add_split: skyhook/ADD crossover, Hz, 0.5..20 */
	struct ctl_setting safe; /* fail-safe setting (default medium-firm) */
	/*
	 * The gains in the vehicle's own terms (issue 13; see ctl_params_resolve()): > 0 (>= 0 for
	 * mix_cross_frac) derives the absolute gain above from this axle's wheel rate, tyre rate,
	 * sprung and unsprung mass, so that one tuning means the same on another vehicle; 0 (< 0)
	 * keeps the absolute gain as set.
	 */
	double sky_damping_ratio;    /* c_sky_ns_m = this x 2 sqrt(k_wheel m_sprung) */
	double ground_damping_ratio; /* c_ground_ns_m = this x 2 sqrt((k_wheel + k_tyre) m_unsprung) */
	double mix_cross_frac;	     /* mix_cross_hz = f_body (f_hop / f_body)^this, 0..1 */
};

/*
 * One axle's natural frequencies and critical dampings as the relative gains use them (SI):
 * the body mode on the suspension and the tyre in series, f_body = sqrt(k_ride / m_sprung) / 2 pi
 * with k_ride = k_wheel k_tyre / (k_wheel + k_tyre) (k_wheel alone when the tyre rate is 0), its
 * critical damping 2 sqrt(k_wheel m_sprung) (the damper acts across the spring); wheel hop
 * f_hop = sqrt((k_wheel + k_tyre) / m_unsprung) / 2 pi, critical damping
 * 2 sqrt((k_wheel + k_tyre) m_unsprung). A quantity whose inputs are not > 0 is 0.
 */
struct ctl_axle_modes {
	double body_hz, hop_hz;
	double body_crit_ns_m, hop_crit_ns_m;
};

struct ctl_params {
	uint8_t n_axles; /* 1 or 2 */
	struct ctl_axle_params axle[CTL_MAX_AXLES];

	/* Signals (index enum ctl_sig). Stroke values are mm of the stroke_kind. */
	struct ctl_signal_params sig[CTL_SIG_COUNT];
	uint8_t brake_kind; /* enum ctl_brake_kind (sig[CTL_SIG_BRAKE].present must agree) */

	/* Conditioning */
	double deriv_cutoff_hz; /* stroke velocity low-pass (2nd-order Butterworth) */
	double accel_cutoff_hz; /* vehicle acceleration low-pass on d(speed)/dt */
	double body_hp_hz;	/* body velocity: drift removal corner (bias and leak) */
	uint32_t reset_gap_us;	/* a gap this long re-initialises a filter; 0 = timeout */

	/* Modes */
	uint8_t n_modes; /* 1..CTL_MAX_MODES */
	struct ctl_mode modes[CTL_MAX_MODES];
	uint8_t default_mode;	  /* at start and when no request: index or CTL_MODE_AUTO */
	uint8_t auto_base_mode;	  /* base of the automatic mode */
	uint32_t mode_dwell_us;	  /* minimum time between base-mode switches */
	uint32_t overlays_manual; /* CTL_REASON_* overlays enabled in manual modes */
	uint32_t overlays_auto;	  /* CTL_REASON_* overlays enabled in the automatic mode */

	/* Fail-safe */
	uint32_t ftt_us;	  /* fault-tolerant time: fault to safe command */
	uint32_t reaction_us;	  /* share of ftt_us left for step, send and actuator */
	uint32_t recover_n;	  /* consecutive good samples before a signal recovers */
	uint32_t recover_hold_us; /* and the time since it turned good */
	uint32_t cmd_period_us;	  /* command frame period */
	double moving_kph;	  /* "moving" for stuck-at detection and distance */

	/* Bottom-out guard: firmest compression on that axle for a hold time */
	double bo_travel_pct;	   /* enter at this travel */
	double bo_fast_travel_pct; /* or beyond this travel when compressing fast: */
	double bo_fast_vel_mm_s;   /* wheel velocity (compression) at least this */
	double bo_exit_pct;	   /* leave below this travel once the hold is over */
	uint32_t bo_hold_us;	   /* hold after the last trigger */

	/* Anti-dive: scaled by load transfer dF = m*a*h/wheelbase */
	double ad_mass_kg; /* rider + vehicle */
	double ad_cg_height_m;
	double ad_wheelbase_m;
	double ad_decel_on_m_s2;     /* braking from deceleration: enter */
	double ad_decel_off_m_s2;    /* and leave */
	double ad_pressure_on_bar;   /* braking from pressure: enter */
	double ad_pressure_off_bar;  /* and leave */
	double ad_switch_decel_m_s2; /* deceleration assumed while the brake is applied */
	double ad_bar_decel_m_s2;    /* deceleration assumed per bar of brake pressure */
	double ad_min_kph;	     /* no anti-dive below this speed (when speed is valid) */
	double ad_full_n;	     /* load transfer giving the full offsets */
	double ad_front_comp_add;    /* full offset on the front compression (ls and hs) */
	double ad_rear_reb_add;	     /* full offset on the rear rebound */
	uint32_t ad_min_on_us;	     /* minimum dwell once entered */
	uint32_t ad_min_off_us;	     /* minimum dwell once left */

	/* Top-out / wheel-hop guard */
	double to_vel_on_mm_s;	/* extension velocity to enter */
	double to_vel_off_mm_s; /* and to leave (after the hold) */
	uint32_t to_hold_us;
	double to_reb_add; /* offset on the rebound */

	/* Road roughness (ISO 8608) */
	double rough_hp_hz;		 /* lower band edge of the velocity used (2nd-order) */
	double rough_tau_s;		 /* averaging time constant */
	double rough_min_kph;		 /* no update below this speed */
	uint8_t rough_class_on;		 /* 0 = A .. 7 = H: enter at this class or rougher */
	uint8_t rough_class_off;	 /* leave at this class or smoother */
	uint32_t rough_dwell_us;	 /* minimum dwell on either side */
	struct ctl_setting rough_offset; /* added (both axles) while active */

	/* Speed map */
	uint8_t n_speed_points; /* 0 = no map; else ascending speed_kph */
	struct ctl_speed_point speed_map[CTL_MAX_SPEED_POINTS];
	double sm_on_kph;  /* the map is applied from this speed */
	double sm_off_kph; /* and dropped below this one */

	/* Oil temperature compensation */
	double temp_ref_c;	/* temperature at which the mode table is tuned */
	double temp_visc_per_c; /* viscosity factor per deg C (0.985: -1.5 %/deg C) */
	double temp_deadband_c; /* no compensation within +-this of temp_ref_c */

	/* Output quantisation hysteresis, in steps (0.5 + this before the value moves) */
	double quant_hyst;

	/* Added after the first version (fields only ever appended): */
	double rough_lp_hz; /* upper band edge of the roughness estimate (below wheel hop); 0 = off */
	/*
	 * Per axle, for the roughness estimate's quarter car (with the masses below and the
	 * damper's c_min..c_max): between the body mode and wheel hop, undamped, the travel is about
	 * road x tyre / (tyre + wheel rate), the tyre and the suspension in series. 0 for either
	 * means the travel is taken as the road (ratio 1).
	 */
	double tyre_rate_n_per_mm[CTL_MAX_AXLES];  /* tyre radial rate */
	double wheel_rate_n_per_mm[CTL_MAX_AXLES]; /* suspension rate at the wheel */
	/*
	 * Per axle, for the roughness estimate's quarter car (roadclass_plant): the sprung mass
	 * carried by the axle (its static tyre load / g less the unsprung mass) and the unsprung
	 * mass. 0 = unknown: a body that stays still in the band, a massless wheel.
	 */
	double sprung_mass_kg[CTL_MAX_AXLES];
	double unsprung_mass_kg[CTL_MAX_AXLES];
	/*
	 * Stuck-at needs excitation (docs/control.md, "Stuck-at"): a stroke or body acceleration
	 * that stays within its stuck_tolerance is a fault only while the vehicle moves and shows
	 * motion the signal should follow, seen in the other signals: a stroke's own axle's and the
	 * other axle's body acceleration (low-passed at CTL_EXCITE_ACCEL_LP_HZ) swinging by
	 * excite_accel_m_s2 peak to peak, the other axle's wheel travel swinging by
	 * excite_travel_mm, or the other axle's road estimate at excite_road_class or rougher; an
	 * acceleration's: either axle's wheel travel or the other axle's acceleration. The swings
	 * are over about excite_window_us; the stuck window of stuck_us restarts whenever there is
	 * no excitation. 0 turns a swing off.
	 */
	double excite_accel_m_s2;
	double excite_travel_mm;
	uint8_t excite_road_class; /* 0 = A .. 7 = H */
	uint32_t excite_window_us;
	/*
	 * Speed against strokes (docs/control.md, "Cross-checks"): a usable speed that reads
	 * below moving_kph, or moves by no more than speed_xcheck_frozen_kph, while every stroke
	 * swings by speed_xcheck_travel_mm or more (over excite_window_us) for speed_xcheck_us
	 * without a break is implausible; 0 turns the check off.
	 */
	uint32_t speed_xcheck_us;
	double speed_xcheck_travel_mm;
	double speed_xcheck_frozen_kph;
	/*
	 * Rear-wheel preview (issue 13 item 3; core/ctl_preview.h, docs/control.md "Rear-wheel
	 * preview"): the front axle's quarter car is inverted into the road under the front tyre,
	 * recorded by distance, and the rear's split law takes as its demand's divisor also the
	 * rear travel velocity that road gives between preview_lead_us and preview_lead_us +
	 * preview_window_us ahead (the valve's lag and one command period), when the rise or fall
	 * of the road within preview_span_us ahead leaves the travel inside the bottom-out guard's
	 * fast threshold and above full extension.
	 * preview_window_us 0 = off. Needs two axles and ad_wheelbase_m; uses the front's tyre and
	 * wheel rates and masses above.
	 */
	uint32_t preview_lead_us;
	uint32_t preview_window_us;
	uint32_t preview_span_us;
	/*
	 * The front law through the body's pitch (docs/control.md, "Rear-wheel preview"): the
	 * rear's stroke that the preview foresees changes the rear's suspension force, and a rigid
	 * body of pitch inertia pitch_inertia_kgm2 (about its CG, the sprung body alone) passes it
	 * to the point over the front axle as (1/m - a b / I) per newton (m the two sprung masses
	 * above, a and b the CG's distances to the axles from their shares of m). The front's split
	 * law then takes its body acceleration and velocity as they will be after the valve's lag,
	 * scaled by preview_pitch_ratio (0 = off; 1 = the rigid body as configured). Needs the
	 * preview on, both sprung masses and pitch_inertia_kgm2 (0 = unknown) above 0.
	 */
	double pitch_inertia_kgm2;
	double preview_pitch_ratio;
};

/* The low-pass applied to a body acceleration before its swing is taken (the body modes pass,
 * sensor noise and vibration from the drive do not); at most 0.4 x its sample rate. */
#define CTL_EXCITE_ACCEL_LP_HZ 10.0

/* Conditioned values for the advisory and the status frames. */
struct ctl_axle_out {
	struct ctl_setting cmd; /* commanded setting, actuator units (after inversion) */
	struct ctl_setting eff; /* the same before inversion (larger = firmer) */
	bool valid;		/* stroke usable (not faulted, at least one sample) */
	double travel_mm;	/* wheel travel */
	double travel_pct;	/* of travel_mm */
	double wheel_vel_mm_s;	/* filtered, compression positive */
	double shaft_vel_mm_s;	/* wheel_vel / leverage ratio */
	double body_vel_m_s;	/* from integrated acceleration, 0 when absent */
	double oil_temp_c;	/* last valid, NaN-free: temp_ref_c when absent */
	bool bottom_out, top_out, law;
	double road_gd_m3; /* this axle's own ISO 8608 G_d(n0) estimate, m^3 (0 until estimated) */
};

struct ctl_output {
	struct ctl_axle_out axle[CTL_MAX_AXLES];
	uint8_t n_axles;
	uint8_t mode;			  /* active base mode index */
	uint8_t mode_sel;		  /* selected mode number: index or CTL_MODE_AUTO */
	uint8_t fs_state;		  /* enum ctl_fs_state */
	uint8_t road_class;		  /* 0 = A .. 7 = H; 255 = no estimate yet */
	uint32_t reason;		  /* CTL_REASON_* */
	uint32_t fault;			  /* CTL_FAULT_* */
	uint8_t sig_state[CTL_SIG_COUNT]; /* enum ctl_sig_state */
	uint8_t sig_cause[CTL_SIG_COUNT]; /* CTL_CAUSE_* while not OK, 0 when OK or absent */
	bool send_now; /* mode, overlay set or fail-safe state changed: send at once */
	bool cmd_due;  /* send_now or the command period has elapsed */
	bool speed_valid;
	double speed_kph;
	double accel_m_s2;	/* vehicle longitudinal, positive forward */
	double load_transfer_n; /* braking load transfer used by anti-dive */
	double road_gd_m3;	/* ISO 8608 G_d(n0) estimate, m^3 (0 until estimated) */
	uint32_t mode_switches; /* changes of (base mode, overlay set) since init */
	double mode_switches_per_km;
	double distance_m;
	/* The cross-checks that gave a verdict this step (pass or fail), as their fault bits:
	 * CTL_FAULT_CMD_NA0, _CMD_NA1, _SPEED_XCHECK (the fault bit itself says failed). */
	uint32_t xcheck_tested;
	/* Sample bookkeeping since init, all roles together. */
	uint32_t n_dup, n_old, n_missing, n_rejected;
	uint64_t next_deadline_us; /* = ctl_next_deadline_us() after this step */
};

/*
 * Caller-owned core state. Opaque: the layout lives in ctl_internal.h; never read or write it.
 * It may be copied with memcpy (e.g. to snapshot a simulation).
 */
#define CTL_STATE_SIZE 12288
struct ctl_state {
	union {
		max_align_t align;
		unsigned char bytes[CTL_STATE_SIZE];
	} opaque;
};

/* Fill p with the e-scooter defaults (docs/control.md lists them). Never fails. */
void ctl_params_default(struct ctl_params *p);

/* Axle i's natural frequencies and critical dampings from p (see struct ctl_axle_modes). */
void ctl_axle_modes(const struct ctl_params *p, int i, struct ctl_axle_modes *ret);

/*
 * Derive the absolute law gains of every axle from its relative ones where they are set
 * (sky_damping_ratio > 0, ground_damping_ratio > 0, mix_cross_frac >= 0); the others stay as
 * they are. A gain whose vehicle quantities are missing (0) is left as it is: ctl_params_check()
 * refuses that. Idempotent. ctl_init() and ctl_params_check() call it on their copy; the
 * configuration calls it to show the derived values.
 */
void ctl_params_resolve(struct ctl_params *p);

/* The anti-dive's full_n as a configuration derives it: the load transfer of a 1 g stop,
 * ad_mass_kg x g x ad_cg_height_m / ad_wheelbase_m, N. Pure. */
double ctl_params_ad_full_n(const struct ctl_params *p);

/* p has what the front law through the pitch needs (preview_pitch_ratio > 0 asks for it): the
 * preview on, pitch_inertia_kgm2 and both sprung masses above 0. Pure. */
bool ctl_params_pitch_possible(const struct ctl_params *p);

/*
 * Cross-field validation. Returns 0, or -EINVAL and a NUL-terminated message in msg (up to
 * msg_len bytes, may be truncated) naming the field and the value found. msg may be NULL when
 * msg_len is 0. Pure.
 */
int ctl_params_check(const struct ctl_params *p, char *msg, size_t msg_len);

/*
 * Initialise st from p (copied; p may go away). Returns 0 or -EINVAL when ctl_params_check()
 * fails. After ctl_init() the core starts in CTL_FS_INIT with the safe setting.
 */
int ctl_init(struct ctl_state *st, const struct ctl_params *p);

/*
 * The rider's selection carried over a restart of the core (a reload, or the daemon's restart
 * from its state): mode_sel, an index below the params' n_modes or CTL_MODE_AUTO, becomes the
 * selected mode as if it had been requested, without a dwell before the next request. Call it
 * right after ctl_init(). Returns 0, or -EINVAL for a mode the params do not have (nothing
 * changes then).
 */
int ctl_set_mode_sel(struct ctl_state *st, uint8_t mode_sel);

/* What ctl_carry() could not keep over (bits of its *ret_reset). */
#define CTL_CARRY_FAILSAFE	(1u << 0) /* the fail-safe machine restarts: safe until strokes */
#define CTL_CARRY_SIGNALS	(1u << 1) /* a role's plausibility restarts (it is new or gone) */
#define CTL_CARRY_VALUES	(1u << 2) /* a role's last value is dropped (its unit changed) */
#define CTL_CARRY_STROKE_FILTER (1u << 3) /* an axle's travel and velocity filter restarts */
#define CTL_CARRY_BODY_FILTER	(1u << 4) /* an axle's body velocity restarts */
#define CTL_CARRY_SPEED_FILTER	(1u << 5) /* the acceleration from the speed restarts */
#define CTL_CARRY_ROAD		(1u << 6) /* an axle's road-class estimate restarts */
#define CTL_CARRY_QUANT		(1u << 7) /* an axle's output hysteresis restarts */
#define CTL_CARRY_PREVIEW	(1u << 8) /* the rear-wheel preview's road record restarts */
#define CTL_CARRY_COUNT		9	  /* number of bits above */

/*
 * Carry a running core's state over to st, a core just initialised (ctl_init) with the new
 * parameters of a reload, so that the reload itself sends no safe setting and loses no filter.
 * Whatever the new parameters allow is kept: every role's plausibility machine (its state,
 * timeout, pending fault and recovery, and a fault stays a fault) when the role is configured in
 * both, its last value unless the value's unit changed (stroke kind, brake kind), the fail-safe
 * state when the number of axles is the same, each axle's travel and velocity filter, body
 * velocity and road-class estimate when their rates, corners and gaps are the same (the road
 * estimate takes the new quarter car and keeps its mean), the acceleration from the speed on
 * the same condition, the cross-checks' states (a damper's command achieved when its role is
 * configured in both, the speed against the strokes likewise), the overlays' states and dwells, the mode's dwell and the command timing
 * (the next command one new period after the last one). What is not kept starts as at ctl_init() at
 * the old core's last step; its CTL_CARRY_* bit is set in *ret_reset (may be NULL). The mode
 * selection itself is not carried (ctl_set_mode_sel() after this call does, by the caller's
 * rule); the counts since init (distance, mode switches, sample bookkeeping) start from 0. An
 * old core that never stepped leaves st as it is. Call it before st's first step. Returns 0,
 * or -EINVAL when st or old is not initialised or st has stepped (nothing changes then).
 */
int ctl_carry(struct ctl_state *st, const struct ctl_state *old, uint32_t *ret_reset);

/* The name of one CTL_CARRY_* bit (index 0..CTL_CARRY_COUNT-1) for reports; never NULL. */
const char *ctl_carry_name(unsigned int bit);

/*
 * Run one step at now_us (monotonic, never earlier than the previous step's now_us) with the
 * samples in (NULL = none arrived). Samples with rx_us > now_us are dropped. Fills *out
 * completely. Returns 0, or -EINVAL when st was not initialised or now_us went backwards (out
 * is then left untouched).
 */
int ctl_step(struct ctl_state *st, const struct ctl_inputs *in, uint64_t now_us,
	     struct ctl_output *out);

/* The latest time at which ctl_step() must run next (timeouts, holds, dwells, command period). */
uint64_t ctl_next_deadline_us(const struct ctl_state *st);

/*
 * The receive timeout of a signal, from its last intact sample: timeout_us, or 3 cycles when it
 * is 0 (0 for an event-driven signal without a timeout).
 */
uint64_t ctl_timeout_us(const struct ctl_signal_params *sp);

/* Clear every count of a ctl_inputs (cheaper than clearing the whole structure). */
void ctl_inputs_clear(struct ctl_inputs *in);

/* Name of a fail-safe state (enum ctl_fs_state: names_name(NAMES_FS_STATE, ...) of core/names.h)
 * or of a signal role (enum ctl_sig, as the configuration names it) for reports; never NULL. */
const char *ctl_fs_state_name(unsigned int fs_state);
const char *ctl_sig_name(unsigned int sig);

#endif /* SUSPD_CTL_H */
