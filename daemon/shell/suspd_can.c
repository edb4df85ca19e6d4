/* SPDX-License-Identifier: MIT */
/*
 * suspd_can: the daemon's CAN socket life cycle. Opens the socket with the DBC's receive
 * filters, drains it (a stroke frame steps the core at once), sends without blocking, and turns
 * error frames into the bus level the core is given. The socket may vanish at run time
 * (interface down or deleted): the core is told the bus is DOWN (fail-safe) and the socket is
 * reopened by name on a retry timer. Logged once per transition, never per frame.
 */
#include <errno.h>
#include <libsocketcan.h>
#include <stdbool.h>
#include <string.h>
#include <sys/epoll.h>
#include <unistd.h>
#include <linux/can/error.h>

#include "core/ctl.h"
#include "map/map.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "shell/log.h"
#include "map/runner.h"
#include "shell/suspd_internal.h"

#define SUSPD_PASSIVE_HOLD_US 1000000u /* error passive/warning clears after this long */
#define SUSPD_TS_MAX_AGE_US   1000000u /* older kernel timestamps are clamped */

int suspd_can_open(struct suspd *d)
{
	struct map *b = suspd_bind(d);
	struct can_filter filters[MAP_MAX_RX];
	/* FD frames are received even on a classic matrix, to count and ignore them. */
	struct cansock_opts opts = {
		.fd_frames = true,
		.filters = filters,
		.n_filters = b->n_rx,
		.error_frames = true,
		.rcvbuf_bytes = suspd_conf(d)->can_rcvbuf_bytes,
	};
	int fd, r;

	/* Remote frames of a bound id pass the filter (the RTR bit is not in the mask) so they
	 * are counted and ignored like other malformed frames. */
	for (unsigned int i = 0; i < b->n_rx; i++) {
		const struct dbc_message *m = b->rx[i].msg;

		filters[i].can_id = m->id | (m->extended ? CAN_EFF_FLAG : 0u);
		filters[i].can_mask = (m->extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG;
	}
	r = cansock_open(suspd_conf(d)->interface, &opts, &fd);
	if (r < 0)
		return r;
	r = cansock_if_up(fd, suspd_conf(d)->interface);
	if (r <= 0) {
		close(fd);
		return r < 0 ? r : -ENETDOWN;
	}
	d->can.kind = SUSPD_SRC_CAN;
	d->can.fd = fd;
	r = suspd_epoll_add(d, &d->can);
	if (r < 0) {
		close(fd);
		return r;
	}
	d->can_up = true;
	d->have_drops = false;
	d->tx_blocked = false;
	return 0;
}

void suspd_can_close(struct suspd *d)
{
	if (!d->can_up)
		return;
	epoll_ctl(d->epfd, EPOLL_CTL_DEL, d->can.fd, NULL);
	close(d->can.fd);
	d->can_up = false;
}

/* The interface went away or down: keep running (the core sees CTL_BUS_DOWN and goes
 * fail-safe), retry by name (a re-created interface gets a new index, so the old socket can
 * never recover). Logged once per transition. */
void suspd_can_lost(struct suspd *d, int err)
{
	uint32_t period = suspd_conf(d)->can_reopen_us;

	log_warn("interface '%s' lost (%s); fail-safe, reopening every %u ms",
		 suspd_conf(d)->interface, strerror(-err), period / 1000u);
	suspd_can_close(d);
	(void)suspd_arm_abs(d->reopen.fd, clock_now_us() + period, period);
}

void suspd_can_on_reopen(struct suspd *d)
{
	uint64_t exp;

	if (read(d->reopen.fd, &exp, sizeof(exp)) < 0 && errno != EAGAIN)
		return;
	if (d->can_up)
		return;
	if (suspd_can_open(d) < 0)
		return;
	(void)suspd_arm_abs(d->reopen.fd, 0, 0);
	d->bus_off = false;
	d->err_level = CTL_BUS_OK;
	log_notice("interface '%s' is back", suspd_conf(d)->interface);
}

/* runner_send_fn: one frame on the bus, never blocking; the one place a map_tx_frame becomes
 * a canfd_frame. A full queue drops the frame (logged once per transition); any other error
 * means the interface went away. */
int suspd_can_send(void *ctx, enum conf_frame kind, const struct map_tx_frame *tx, uint64_t now_us)
{
	struct suspd *d = ctx;
	struct canfd_frame f;
	int r;

	(void)kind;
	(void)now_us;
	if (!d->can_up)
		return -ENETDOWN;
	memset(&f, 0, sizeof(f));
	f.can_id = tx->id | (tx->flags & MAP_TX_EXTENDED ? CAN_EFF_FLAG : 0u);
	f.len = tx->len;
	memcpy(f.data, tx->data, tx->len);
	r = cansock_send(d->can.fd, &f, (tx->flags & MAP_TX_FD) != 0);
	if (r == 0) {
		if (d->tx_blocked)
			log_notice("transmit queue on '%s' accepts frames again",
				   suspd_conf(d)->interface);
		d->tx_blocked = false;
	} else if (r == -EAGAIN || r == -ENOBUFS) {
		if (!d->tx_blocked)
			log_warn("transmit queue on '%s' full: dropping frames",
				 suspd_conf(d)->interface);
		d->tx_blocked = true;
	} else {
		suspd_can_lost(d, r);
	}
	return r;
}

/* ---- bus state ---------------------------------------------------------------------------- */

uint8_t suspd_can_bus_level(const struct suspd *d)
{
	if (!d->can_up)
		return CTL_BUS_DOWN;
	if (d->bus_off)
		return CTL_BUS_OFF;
	return d->err_level;
}

static void suspd_can_on_error_frame(struct suspd *d, const struct canfd_frame *f, uint64_t now)
{
	canid_t e = f->can_id & CAN_ERR_MASK;

	if (e & CAN_ERR_BUSOFF) {
		if (!d->bus_off) {
			log_warn("bus-off on '%s': fail-safe%s", suspd_conf(d)->interface,
				 suspd_conf(d)->can_restart_on_bus_off ? "; restart scheduled"
								       : "; waiting for the bus");
			if (suspd_conf(d)->can_restart_on_bus_off)
				d->restart_at_us = now + suspd_conf(d)->can_restart_delay_us;
		}
		d->bus_off = true;
	}
	if (e & CAN_ERR_RESTARTED) {
		if (d->bus_off)
			log_notice("controller on '%s' restarted after bus-off",
				   suspd_conf(d)->interface);
		d->bus_off = false;
		d->err_level = CTL_BUS_OK;
	}
	if ((e & CAN_ERR_CRTL) && f->len > 1) {
		uint8_t c = f->data[1];

		if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
			if (d->err_level != CTL_BUS_ERROR_PASSIVE)
				log_warn("'%s' is error passive", suspd_conf(d)->interface);
			d->err_level = CTL_BUS_ERROR_PASSIVE;
			d->err_seen_us = now;
		} else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
			if (d->err_level == CTL_BUS_OK)
				log_notice("'%s' reached the error warning level",
					   suspd_conf(d)->interface);
			if (d->err_level < CTL_BUS_ERROR_WARNING)
				d->err_level = CTL_BUS_ERROR_WARNING;
			d->err_seen_us = now;
		}
	}
}

/* Passive/warning levels decay when no error frame came for a while; bus-off clears on a
 * restart report or on any received data frame (a bus-off controller receives nothing). */
void suspd_can_housekeeping(struct suspd *d, uint64_t now)
{
	if (d->err_level != CTL_BUS_OK && now - d->err_seen_us >= SUSPD_PASSIVE_HOLD_US) {
		log_notice("'%s' error counters back to active", suspd_conf(d)->interface);
		d->err_level = CTL_BUS_OK;
	}
	if (d->restart_at_us && now >= d->restart_at_us) {
		d->restart_at_us = 0;
		/* libsocketcan prints its own failure on a virtual interface: not fatal. */
		if (can_do_restart(suspd_conf(d)->interface) < 0) {
			if (!d->restart_failed_logged)
				log_warn("bus-off restart of '%s' failed (no CAP_NET_ADMIN or a "
					 "virtual interface); waiting for the bus",
					 suspd_conf(d)->interface);
			d->restart_failed_logged = true;
		} else {
			log_notice("bus-off restart of '%s' requested", suspd_conf(d)->interface);
		}
	}
}

/* ---- receive ------------------------------------------------------------------------------ */

static uint64_t suspd_can_rx_time(const struct suspd *d, const struct cansock_rx *rx, uint64_t now)
{
	int64_t t;

	if (!rx->ts_us)
		return now;
	t = (int64_t)rx->ts_us - d->real_off_us;
	if (t > (int64_t)now)
		return now;
	if (t < (int64_t)now - (int64_t)SUSPD_TS_MAX_AGE_US)
		return now - SUSPD_TS_MAX_AGE_US;
	return (uint64_t)t;
}

/* The kernel's cumulative SO_RXQ_OVFL counter, as increments into the runner's count. */
static void suspd_can_count_drops(struct suspd *d, const struct cansock_rx *rx)
{
	if (!rx->have_drops)
		return;
	d->run.cnt.rx_kernel_drops +=
		d->have_drops ? (uint32_t)(rx->drops - d->drops_last) : rx->drops;
	d->drops_last = rx->drops;
	d->have_drops = true;
}

/* One frame read from the socket: to the runner; a stroke frame steps the core at once. */
static void suspd_can_on_frame(struct suspd *d, const struct cansock_rx *rx, uint64_t now)
{
	struct runner_frame f = {
		.id = rx->frame.can_id & CAN_EFF_MASK,
		.extended = (rx->frame.can_id & CAN_EFF_FLAG) != 0,
		.remote = (rx->frame.can_id & CAN_RTR_FLAG) != 0,
		.fd = rx->mtu == CANFD_MTU,
		.error = (rx->frame.can_id & CAN_ERR_FLAG) != 0,
		.data = rx->frame.data,
		.len = rx->frame.len,
	};
	enum runner_rx k;

	suspd_can_count_drops(d, rx);
	if (!rx->mtu) {
		d->run.cnt.rx_ignored++;
		return;
	}
	k = runner_frame(&d->run, &f, suspd_can_rx_time(d, rx, now), now);
	if (k == RUNNER_RX_ERROR) {
		uint8_t before = suspd_can_bus_level(d);

		suspd_can_on_error_frame(d, &rx->frame, now);
		/* A data frame right behind a bus-off report ends it: step now, so the core goes
		 * fail-safe on it even when no tick comes in between. */
		if (suspd_can_bus_level(d) != before)
			suspd_step(d, now, RUNNER_CAUSE_BUS);
		return;
	}
	if (k != RUNNER_RX_IGNORED && d->bus_off) {
		log_notice("'%s' receives again after bus-off", suspd_conf(d)->interface);
		d->bus_off = false;
		d->restart_at_us = 0;
	}
	if (k == RUNNER_RX_STROKE)
		suspd_step(d, now, RUNNER_CAUSE_STROKE);
}

/* Drains up to rx_budget frames, CANSOCK_BATCH_MAX per system call (each costs about as much
 * as the whole control step). A stroke frame steps the core at once, before the frames behind
 * it are applied, so its command does not wait for the backlog. A short batch means the queue
 * was empty: epoll wakes us again for what arrives after. */
void suspd_can_on_readable(struct suspd *d, uint64_t now)
{
	static struct cansock_rx rx[CANSOCK_BATCH_MAX];
	uint32_t left = suspd_conf(d)->rx_budget;

	while (left && d->can_up) {
		unsigned int want = left < CANSOCK_BATCH_MAX ? left : CANSOCK_BATCH_MAX;
		int n = cansock_recv_batch(d->can.fd, rx, want);

		if (n == -EAGAIN)
			return;
		if (n < 0) {
			suspd_can_lost(d, n);
			return;
		}
		for (int i = 0; i < n && d->can_up; i++)
			suspd_can_on_frame(d, &rx[i], now);
		/* service requests no stroke step answered: after the batch, in this wake */
		runner_answer_pending(&d->run, now);
		if ((unsigned int)n < want)
			return;
		left -= (uint32_t)n;
	}
}
