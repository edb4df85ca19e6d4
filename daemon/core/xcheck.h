/* SPDX-License-Identifier: MIT */
/*
 * xcheck: the control core's cross-checks, monitors that compare two things which must agree
 * (docs/dtc.md, docs/control.md "Cross-checks"):
 * - command achieved: the damper's actual setting (its status frame) against the setting
 *   commanded, per axle, allowing for the actuator's response time after a change;
 * - speed against strokes: a speed that reads standstill, or does not change at all, while
 *   both strokes show riding excitation is implausible.
 * Each monitor says whether its test ran (a verdict this step) and whether it is failed. The
 * core (ctl_intake, ctl) feeds them and decides what a failure means.
 * Pure: no I/O, no clock (time is passed in as monotonic µs), no logging, no allocation; the
 * caller owns the state.
 */
#ifndef SUSPD_XCHECK_H
#define SUSPD_XCHECK_H

#include <stdbool.h>
#include <stdint.h>

/* ---- command achieved --------------------------------------------------------------------- */

struct xcheck_achieve_cfg {
	double tol;	      /* accepted |actual - command|, actuator units, >= 0 */
	uint64_t response_us; /* the actuator's response time; 0 = the check is off */
};

/*
 * The commands of about the last response_us (two blocks of response_us: the current one and
 * the one before, so at least the last response_us and at most twice that) form an envelope
 * [lo, hi]: while the actuator moves from an old command to a new one its actual setting lies
 * inside it. The actual setting is away when it is outside the envelope by more than tol; the
 * check fails when it has been away for response_us without a break, and passes again after
 * response_us inside. A verdict (tested): a pass while inside (failed until response_us
 * inside), a failure; away for less than response_us is no verdict yet.
 */
struct xcheck_achieve {
	bool have;	 /* a command was seen */
	uint64_t blk_us; /* start of the current block */
	double lo, hi;	 /* commands of the current block */
	double plo, phi; /* commands of the block before */
	double last_cmd; /* the command in force */
	bool away;	 /* the actual setting is away (since away_us) */
	bool inside;	 /* the actual setting is inside (since inside_us) */
	uint64_t away_us, inside_us;
	bool tested; /* the last step gave a verdict */
	bool failed; /* the command is not achieved */
};

void xcheck_achieve_init(struct xcheck_achieve *a);

/*
 * One step at now_us (never earlier than the previous one): cmd is the setting commanded now
 * (actuator units, as the damper reports it), actual the damper's last reported setting when
 * actual_ok (its status is fresh and plausible). Without an actual setting, or with the check
 * off, there is no verdict: not tested, not failed (the command envelope still follows cmd).
 */
void xcheck_achieve_step(struct xcheck_achieve *a, const struct xcheck_achieve_cfg *cfg, double cmd,
			 bool actual_ok, double actual, uint64_t now_us);

/* The envelope of the commands at the last step: *ret_lo .. *ret_hi (cmd, cmd before any). */
void xcheck_achieve_envelope(const struct xcheck_achieve *a, double *ret_lo, double *ret_hi);

/* ---- speed against strokes ---------------------------------------------------------------- */

struct xcheck_speed_cfg {
	uint64_t
		window_us; /* excitation this long with a standstill or frozen speed fails; 0 off */
	double moving_kph; /* below this the speed reads standstill */
	double frozen_kph; /* a speed that moves less than this from its value is frozen, >= 0 */
};

/*
 * The speed is judged while its own plausibility check finds it usable. It passes when it
 * reads moving (>= moving_kph) and has changed by more than frozen_kph since the last change
 * (it is alive). It is suspect while the strokes show riding excitation (the caller's excited:
 * both strokes swing) and it reads standstill or has not changed by more than frozen_kph; it
 * fails after window_us of that without a break, and stays failed until it passes (a latched
 * fault: a calm vehicle cannot tell a dead sensor from a standing one).
 */
struct xcheck_speed {
	bool have_ref;
	double ref_kph; /* the speed at its last change */
	bool suspect;	/* since suspect_us */
	uint64_t suspect_us;
	bool tested; /* the last step gave a verdict */
	bool failed;
};

void xcheck_speed_init(struct xcheck_speed *x);

/*
 * One step at now_us: speed_ok the speed is usable by its own checks, speed_kph its value,
 * excited the strokes show riding excitation. A speed that is not usable gives no verdict and
 * restarts the suspicion (its own fault takes over), but a failure stays latched: a speed that
 * drops out and comes back at the same reading is no more alive than before.
 */
void xcheck_speed_step(struct xcheck_speed *x, const struct xcheck_speed_cfg *cfg, bool speed_ok,
		       double speed_kph, bool excited, uint64_t now_us);

#endif /* SUSPD_XCHECK_H */
