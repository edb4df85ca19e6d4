/* SPDX-License-Identifier: MIT */
/*
 * failsafe: the fail-safe state machine (transitions in failsafe.h). Owns the combination of
 * signal health and bus state only. No I/O, no clock, no allocation.
 */
#include "core/failsafe.h"

#include "core/ctl_states.h"

void failsafe_init(struct failsafe *fs, uint64_t now_us)
{
	*fs = (struct failsafe){ .state = CTL_FS_INIT, .since_us = now_us };
}

static void bus_update(struct failsafe *fs, uint8_t bus_state, uint64_t hold_us, uint64_t now_us)
{
	/* bus-off, interface down, and any level this code does not know */
	if (bus_state >= CTL_BUS_OFF) {
		fs->bus_hold = true;
		fs->bus_up_since_us = UINT64_MAX;
		return;
	}
	if (!fs->bus_hold)
		return;
	if (fs->bus_up_since_us == UINT64_MAX)
		fs->bus_up_since_us = now_us;
	if (now_us - fs->bus_up_since_us >= hold_us)
		fs->bus_hold = false;
}

uint8_t failsafe_update(struct failsafe *fs, const uint8_t *stroke_state, unsigned int n_axles,
			uint8_t bus_state, bool degraded, uint64_t hold_us, uint64_t now_us)
{
	bool fault = false, recovering = false, waiting = false;
	uint8_t next;

	bus_update(fs, bus_state, hold_us, now_us);
	for (unsigned int i = 0; i < n_axles; i++) {
		switch ((enum ctl_sig_state)stroke_state[i]) {
		case CTL_SIG_FAULT:
		case CTL_SIG_ABSENT:
			fault = true;
			break;
		case CTL_SIG_RECOVERING:
			recovering = true;
			break;
		case CTL_SIG_WAITING:
			waiting = true;
			break;
		case CTL_SIG_OK:
		case CTL_SIG_PENDING:
			break;
		}
	}
	if (fault || (fs->bus_hold && fs->bus_up_since_us == UINT64_MAX))
		next = CTL_FS_SAFE;
	else if ((fs->state == CTL_FS_SAFE || fs->state == CTL_FS_RECOVERING) &&
		 (recovering || waiting || fs->bus_hold))
		next = CTL_FS_RECOVERING;
	else if (waiting || recovering)
		next = fs->state == CTL_FS_INIT ? CTL_FS_INIT : CTL_FS_SAFE;
	else
		next = degraded ? CTL_FS_DEGRADED : CTL_FS_OK;

	if (next != fs->state) {
		if (next == CTL_FS_SAFE)
			fs->n_safe++;
		fs->state = next;
		fs->since_us = now_us;
	}
	return fs->state;
}

uint64_t failsafe_deadline(const struct failsafe *fs, uint64_t hold_us)
{
	if (!fs->bus_hold || fs->bus_up_since_us == UINT64_MAX)
		return UINT64_MAX;
	return fs->bus_up_since_us + hold_us;
}

bool failsafe_is_safe(uint8_t state)
{
	return state == CTL_FS_INIT || state == CTL_FS_SAFE || state == CTL_FS_RECOVERING;
}
