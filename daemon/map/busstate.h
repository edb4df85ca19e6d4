/* SPDX-License-Identifier: MIT */
/*
 * busstate: the CAN controller's error state, from the error frames the kernel reports, as the
 * bus level the core is given (enum ctl_bus_state: CTL_BUS_OK, _ERROR_WARNING, _ERROR_PASSIVE,
 * _OFF; interface loss, CTL_BUS_DOWN, is the caller's). Error warning and passive are levels that
 * end when no error frame has renewed them for BUSSTATE_HOLD_US; bus-off lasts until the
 * controller reports a restart, a data frame arrives (a bus-off controller receives nothing) or
 * the interface is reopened, and schedules a restart of the controller when configured. The
 * caller owns the state, passes the time (monotonic µs) and does the restart and the logging:
 * each change is returned as enum busstate_event bits, one log line each. No clock, no I/O, no
 * allocation.
 */
#ifndef SUSPD_BUSSTATE_H
#define SUSPD_BUSSTATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Error passive or warning ends this long after the last error frame that reported it. */
#define BUSSTATE_HOLD_US 1000000u

/* What a call changed, as bits of its return value. */
enum busstate_event {
	BUSSTATE_EV_BUS_OFF = 1u << 0,	 /* bus-off began (a restart is scheduled if configured) */
	BUSSTATE_EV_RESTARTED = 1u << 1, /* the controller reported its restart after bus-off */
	BUSSTATE_EV_PASSIVE = 1u << 2,	 /* the level became error passive */
	BUSSTATE_EV_WARNING = 1u << 3,	 /* the level went from OK to error warning */
	BUSSTATE_EV_ACTIVE = 1u << 4,	 /* warning or passive ended after the hold */
	BUSSTATE_EV_RECEIVES = 1u << 5,	 /* a data frame ended bus-off */
	BUSSTATE_EV_RX_OVERFLOW = 1u << 6, /* the controller lost received frames (a report) */
};

struct busstate {
	bool restart_on_bus_off;
	uint32_t restart_delay_us;
	bool bus_off;
	uint8_t err_level;	/* CTL_BUS_OK, _ERROR_WARNING or _ERROR_PASSIVE */
	uint64_t err_seen_us;	/* the last error frame that reported err_level */
	uint64_t restart_at_us; /* the controller restart due, 0 for none */
};

/* An error-active bus with no restart scheduled; after bus-off the controller is restarted
 * restart_delay_us later when restart_on_bus_off. */
void busstate_init(struct busstate *st, bool restart_on_bus_off, uint32_t restart_delay_us);

/* New restart settings (a reload) for the bus-offs to come; the state is kept. */
void busstate_set_restart(struct busstate *st, bool restart_on_bus_off, uint32_t restart_delay_us);

/*
 * One error frame at now_us: can_id with or without CAN_ERR_FLAG, data[0..len) its payload.
 * CAN_ERR_BUSOFF starts bus-off (and schedules the restart once, when it begins);
 * CAN_ERR_RESTARTED ends it and the error level; a controller report (CAN_ERR_CRTL, data[1])
 * of RX/TX passive makes the level error passive, of RX/TX warning at least error warning, and
 * either renews the hold; of an RX overflow (frames lost in the controller, before the kernel
 * saw them) it returns BUSSTATE_EV_RX_OVERFLOW, each time, for the caller to count as a
 * receive loss, and changes no level. Other reports (TX overflow, bus and protocol errors)
 * change nothing. Returns the enum busstate_event bits of what changed, 0 for nothing.
 */
unsigned int busstate_on_error_frame(struct busstate *st, uint32_t can_id, const uint8_t *data,
				     size_t len, uint64_t now_us);

/* A data frame was received: ends bus-off and cancels its restart. Returns
 * BUSSTATE_EV_RECEIVES when it did, else 0. */
unsigned int busstate_on_data_frame(struct busstate *st);

/* The hold at now_us (the caller runs it at each command tick): ends error warning or passive
 * BUSSTATE_HOLD_US after the last error frame that reported it. Returns BUSSTATE_EV_ACTIVE
 * when it did, else 0. */
unsigned int busstate_check_hold(struct busstate *st, uint64_t now_us);

/* Whether the scheduled restart is due at now_us; true once (the restart is then no longer
 * scheduled), and the caller restarts the controller. */
bool busstate_restart_due(struct busstate *st, uint64_t now_us);

/* The interface was reopened: no bus-off, error active. A scheduled restart stays. */
void busstate_reopened(struct busstate *st);

/* The level for the core: CTL_BUS_OFF during bus-off, else the error level. */
uint8_t busstate_level(const struct busstate *st);

/* When busstate_restart_due() becomes true (absolute monotonic µs), 0 for never. */
uint64_t busstate_next_us(const struct busstate *st);

#endif
