/* SPDX-License-Identifier: MIT */
/*
 * failsafe: the control core's fail-safe state machine (enum ctl_fs_state). It combines the
 * health of the stroke signals (from plaus), the bus state and whether an optional signal is
 * lost into one state; it does not judge samples itself and does not choose settings (ctl does).
 * Caller-owned state, time as numbers; no I/O, no clock, no allocation.
 *
 *   INIT       -> OK/DEGRADED  every stroke has a good sample
 *   any        -> SAFE         a stroke signal is in FAULT, or the bus is off or down
 *   SAFE       -> RECOVERING   no stroke in FAULT and the bus is up, but a stroke is still
 *                              RECOVERING (N good samples + hold) or the bus hold is running
 *   RECOVERING -> OK/DEGRADED  every stroke OK and the bus up for recover_hold_us
 *   OK <-> DEGRADED            an optional signal (speed, brake, ...) faulted or back
 */
#ifndef SUSPD_FAILSAFE_H
#define SUSPD_FAILSAFE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

struct failsafe {
	uint8_t state;		  /* enum ctl_fs_state */
	bool bus_hold;		  /* the bus was off/down and has not been up for the hold yet */
	uint64_t since_us;	  /* entry into the current state */
	uint64_t bus_up_since_us; /* bus back up (valid while bus_hold) */
	uint32_t n_safe;	  /* entries into SAFE since init */
};

void failsafe_init(struct failsafe *fs, uint64_t now_us);

/*
 * Evaluate at now_us. stroke_state: the n_axles stroke signal states (enum ctl_sig_state);
 * bus_state: enum ctl_bus_state; degraded: an optional signal is faulted. Returns the state.
 */
uint8_t failsafe_update(struct failsafe *fs, const uint8_t *stroke_state, unsigned int n_axles,
			uint8_t bus_state, bool degraded, uint64_t hold_us, uint64_t now_us);

/* Next time failsafe_update() may change on its own (the bus hold), or UINT64_MAX. */
uint64_t failsafe_deadline(const struct failsafe *fs, uint64_t hold_us);

/* The state commands the safe setting (INIT, SAFE, RECOVERING). */
bool failsafe_is_safe(uint8_t state);

#endif /* SUSPD_FAILSAFE_H */
