/* SPDX-License-Identifier: MIT */
/*
 * busstate: error frames -> the bus level for the core, with the error hold and the bus-off
 * restart time. Pure: <linux/can/error.h> is read for its constants only.
 */
#include "map/busstate.h"

#include <string.h>
#include <linux/can/error.h>

#include "core/ctl.h"

void busstate_init(struct busstate *st, bool restart_on_bus_off, uint32_t restart_delay_us)
{
	memset(st, 0, sizeof(*st));
	st->err_level = CTL_BUS_OK;
	busstate_set_restart(st, restart_on_bus_off, restart_delay_us);
}

void busstate_set_restart(struct busstate *st, bool restart_on_bus_off, uint32_t restart_delay_us)
{
	st->restart_on_bus_off = restart_on_bus_off;
	st->restart_delay_us = restart_delay_us;
}

/* The controller's report in data[1]: passive outranks warning; both renew the hold. */
static unsigned int busstate_on_controller(struct busstate *st, uint8_t c, uint64_t now_us)
{
	unsigned int ev = (c & CAN_ERR_CRTL_RX_OVERFLOW) ? BUSSTATE_EV_RX_OVERFLOW : 0u;

	if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
		if (st->err_level != CTL_BUS_ERROR_PASSIVE)
			ev |= BUSSTATE_EV_PASSIVE;
		st->err_level = CTL_BUS_ERROR_PASSIVE;
		st->err_seen_us = now_us;
	} else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
		if (st->err_level == CTL_BUS_OK)
			ev |= BUSSTATE_EV_WARNING;
		if (st->err_level < CTL_BUS_ERROR_WARNING)
			st->err_level = CTL_BUS_ERROR_WARNING;
		st->err_seen_us = now_us;
	}
	return ev;
}

unsigned int busstate_on_error_frame(struct busstate *st, uint32_t can_id, const uint8_t *data,
				     size_t len, uint64_t now_us)
{
	uint32_t e = can_id; /* the error classes are below the flag bits: no mask needed */
	unsigned int ev = 0;

	if (e & CAN_ERR_BUSOFF) {
		if (!st->bus_off) {
			ev |= BUSSTATE_EV_BUS_OFF;
			if (st->restart_on_bus_off)
				st->restart_at_us = now_us + st->restart_delay_us;
		}
		st->bus_off = true;
	}
	if (e & CAN_ERR_RESTARTED) {
		if (st->bus_off)
			ev |= BUSSTATE_EV_RESTARTED;
		st->bus_off = false;
		st->err_level = CTL_BUS_OK;
	}
	if ((e & CAN_ERR_CRTL) && len > 1)
		ev |= busstate_on_controller(st, data[1], now_us);
	return ev;
}

unsigned int busstate_on_data_frame(struct busstate *st)
{
	if (!st->bus_off)
		return 0;
	st->bus_off = false;
	st->restart_at_us = 0;
	return BUSSTATE_EV_RECEIVES;
}

unsigned int busstate_check_hold(struct busstate *st, uint64_t now_us)
{
	if (st->err_level == CTL_BUS_OK || now_us - st->err_seen_us < BUSSTATE_HOLD_US)
		return 0;
	st->err_level = CTL_BUS_OK;
	return BUSSTATE_EV_ACTIVE;
}

bool busstate_restart_due(struct busstate *st, uint64_t now_us)
{
	if (!st->restart_at_us || now_us < st->restart_at_us)
		return false;
	st->restart_at_us = 0;
	return true;
}

void busstate_reopened(struct busstate *st)
{
	st->bus_off = false;
	st->err_level = CTL_BUS_OK;
}

uint8_t busstate_level(const struct busstate *st)
{
	return st->bus_off ? CTL_BUS_OFF : st->err_level;
}

uint64_t busstate_next_us(const struct busstate *st)
{
	return st->restart_at_us;
}
