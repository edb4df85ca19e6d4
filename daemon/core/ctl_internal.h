/* SPDX-License-Identifier: MIT */
/*
 * ctl_internal: the layout behind the opaque struct ctl_state, shared by the ctl_*.c files of the
 * control core only. Not part of the API: callers and other modules must not include it (the
 * unit tests of the core may, to check internals).
 */
#ifndef SUSPD_CTL_INTERNAL_H
#define SUSPD_CTL_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/cond.h"
#include "core/ctl.h"
#include "core/failsafe.h"
#include "core/plaus.h"
#include "core/roadclass.h"

#define CTL_MAGIC 0x5355534bu /* "SUSK" */

/* An on/off overlay with hysteresis (by the caller's thresholds) and minimum dwell. */
struct ctl_ovl {
	bool on;
	uint64_t changed_us;
};

struct ctl_axle_rt {
	struct cond_deriv deriv;
	struct cond_bodyvel body;
	bool have_stroke;
	double travel_mm, travel_pct, wheel_vel_mm_s, shaft_vel_mm_s;
	bool bo_on, to_on;
	uint64_t bo_trig_us, to_trig_us;
	bool temp_on;
	double temp_c;
	double temp_factor_c; /* temperature the cached factor is for */
	double temp_factor;   /* damping at temp_c relative to temp_ref_c */
	bool damper_fault;
	bool q_have;
	struct ctl_setting q; /* last quantised setting (before inversion) */
};

struct ctl_core {
	uint32_t magic;
	struct ctl_params p;
	struct plaus_cfg pc[CTL_SIG_COUNT];
	struct plaus sig[CTL_SIG_COUNT];
	bool present[CTL_SIG_COUNT]; /* role configured (and its axle exists) */
	struct ctl_axle_rt ax[CTL_MAX_AXLES];
	struct cond_deriv accel;
	/*
	 * One estimator per axle: each filter state sees one stroke signal at its own sample rate
	 * (interleaving the axles through one state doubled its rate and mixed the signals).
	 */
	struct roadclass rc[CTL_MAX_AXLES];
	struct failsafe fs;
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

/* 3 cycles when timeout_us is 0. */
uint64_t ctl_timeout_us(const struct ctl_signal_params *sp);

#endif /* SUSPD_CTL_INTERNAL_H */
