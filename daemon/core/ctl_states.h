/* SPDX-License-Identifier: MIT */
/*
 * ctl_states: the state enums of the control core, shared by its public API (ctl.h) and the
 * state machines below it (plaus: a signal's health, failsafe: the fail-safe state and the bus
 * level it reads), so that those include this header and not the core's API above them.
 * Types only.
 */
#ifndef SUSPD_CTL_STATES_H
#define SUSPD_CTL_STATES_H

/* Fail-safe state (docs/control.md has the state machine). */
enum ctl_fs_state {
	CTL_FS_INIT = 0,       /* no stroke sample yet: safe setting, not a fault */
	CTL_FS_OK = 1,	       /* everything fresh and plausible */
	CTL_FS_DEGRADED = 2,   /* an optional signal or the speed is lost; control continues */
	CTL_FS_SAFE = 3,       /* stroke lost/implausible or bus off: the safe setting */
	CTL_FS_RECOVERING = 4, /* still the safe setting, waiting for N good samples + hold time */
};

/* Per-signal health, as reported in ctl_output.sig_state[]. */
enum ctl_sig_state {
	CTL_SIG_ABSENT = 0,	/* not configured */
	CTL_SIG_WAITING = 1,	/* configured, no sample yet */
	CTL_SIG_OK = 2,		/* fresh and plausible */
	CTL_SIG_PENDING = 3,	/* a fault is seen and being confirmed (value still used) */
	CTL_SIG_FAULT = 4,	/* confirmed fault: the value is not used */
	CTL_SIG_RECOVERING = 5, /* good again, waiting for N good samples and the hold time */
};

/* Bus state reported by the shell at each step (a level, not an edge). */
enum ctl_bus_state {
	CTL_BUS_OK = 0,
	CTL_BUS_ERROR_WARNING = 1, /* reported as a fault bit only */
	CTL_BUS_ERROR_PASSIVE = 2, /* reported as a fault bit only */
	CTL_BUS_OFF = 3,	   /* fail-safe at once */
	CTL_BUS_DOWN = 4,	   /* interface down or gone (ENETDOWN/ENODEV): fail-safe at once */
};

#endif /* SUSPD_CTL_STATES_H */
