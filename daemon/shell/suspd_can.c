/* SPDX-License-Identifier: MIT */
/*
 * suspd_can: the daemon's CAN socket life cycle. Opens the socket with the DBC's receive
 * filters, drains it (a stroke frame steps the core at once), sends without blocking, and turns
 * error frames into the bus level the core is given (map/busstate decides; this file logs and
 * restarts the controller). The socket may vanish at run time (interface down or deleted): the
 * core is told the bus is DOWN (fail-safe) and the socket is reopened by name every
 * can_reopen_us, at a wake of the daemon's one timer. Logged once per transition, never per
 * frame.
 */
#include <errno.h>
#include <libsocketcan.h>
#include <stdbool.h>
#include <string.h>
#include <sys/epoll.h>
#include <unistd.h>

#include "core/ctl.h"
#include "map/busstate.h"
#include "map/map.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "shell/log.h"
#include "map/runner.h"
#include "map/sched.h"
#include "shell/suspd_internal.h"

#define SUSPD_TS_MAX_AGE_US 1000000u /* older kernel timestamps are clamped */

/* The kernel filter of the binding's receive set; returns how many. Remote frames of a bound id
 * pass it (the RTR bit is not in the mask) so they are counted and ignored like other malformed
 * frames. */
static size_t suspd_can_filters(const struct map *b, struct can_filter *filters)
{
	for (unsigned int i = 0; i < b->n_rx; i++) {
		const struct dbc_message *m = b->rx[i].msg;

		filters[i].can_id = m->id | (m->extended ? CAN_EFF_FLAG : 0u);
		filters[i].can_mask = (m->extended ? CAN_EFF_MASK : CAN_SFF_MASK) | CAN_EFF_FLAG;
	}
	return b->n_rx;
}

int suspd_can_open(struct suspd *d)
{
	struct can_filter filters[MAP_MAX_RX];
	/* FD frames are received even on a classic matrix, to count and ignore them. */
	struct cansock_opts opts = {
		.fd_frames = true,
		.filters = filters,
		.n_filters = suspd_can_filters(suspd_bind(d), filters),
		.error_frames = true,
		.rcvbuf_bytes = suspd_conf(d)->can_rcvbuf_bytes,
	};
	int fd, r;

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

int suspd_can_refilter(struct suspd *d)
{
	struct can_filter filters[MAP_MAX_RX];
	size_t n = suspd_can_filters(suspd_bind(d), filters);

	return d->can_up ? cansock_set_filters(d->can.fd, filters, n) : 0;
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
	d->reopen_us = clock_now_us() + period;
}

void suspd_can_on_reopen(struct suspd *d, uint64_t now)
{
	if (d->can_up) {
		d->reopen_us = 0;
		return;
	}
	if (suspd_can_open(d) < 0) {
		/* the next attempt on the grid of the first, as a periodic timer would have it */
		d->reopen_us = sched_next_tick_us(d->reopen_us, suspd_conf(d)->can_reopen_us, now);
		return;
	}
	d->reopen_us = 0;
	busstate_reopened(&d->bus);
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
	return busstate_level(&d->bus);
}

/* One line for each change map/busstate reports, in the order it made them. */
static void suspd_can_log_bus(struct suspd *d, unsigned int ev)
{
	const char *ifname = suspd_conf(d)->interface;

	if (ev & BUSSTATE_EV_BUS_OFF)
		log_warn("bus-off on '%s': fail-safe%s", ifname,
			 suspd_conf(d)->can_restart_on_bus_off ? "; restart scheduled"
							       : "; waiting for the bus");
	if (ev & BUSSTATE_EV_RESTARTED)
		log_notice("controller on '%s' restarted after bus-off", ifname);
	if (ev & BUSSTATE_EV_PASSIVE)
		log_warn("'%s' is error passive", ifname);
	if (ev & BUSSTATE_EV_WARNING)
		log_notice("'%s' reached the error warning level", ifname);
	if (ev & BUSSTATE_EV_ACTIVE)
		log_notice("'%s' error counters back to active", ifname);
	if (ev & BUSSTATE_EV_RECEIVES)
		log_notice("'%s' receives again after bus-off", ifname);
}

/* At each tick: passive/warning levels decay when no error frame came for a while (bus-off
 * clears on a restart report or on any received data frame). */
void suspd_can_housekeeping(struct suspd *d, uint64_t now)
{
	suspd_can_log_bus(d, busstate_check_hold(&d->bus, now));
}

/* The bus-off restart, at its time. */
void suspd_can_on_restart(struct suspd *d, uint64_t now)
{
	if (!busstate_restart_due(&d->bus, now))
		return;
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

/* ---- receive ------------------------------------------------------------------------------ */

#define SUSPD_OVERFLOW_LOG_US 10000000u /* at most one overflow line per 10 s */

/* A controller RX-overflow report: a receive loss, counted with the kernel's queue drops in the
 * counters frame; the first one is logged, then at most one line per 10 s with the count. */
static void suspd_can_on_overflow(struct suspd *d, uint64_t now)
{
	uint64_t n = ++d->run.cnt.rx_ctrl_overflows;

	if (n != 1 && now - d->ovf_logged_us < SUSPD_OVERFLOW_LOG_US)
		return;
	log_warn("controller on '%s' reports a receive overflow: frames lost (%llu report%s, "
		 "%llu since the last line)",
		 suspd_conf(d)->interface, (unsigned long long)n, n == 1 ? "" : "s",
		 (unsigned long long)(n - d->ovf_logged_n));
	d->ovf_logged_us = now;
	d->ovf_logged_n = n;
}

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

/* One frame read from the socket: to the runner; a stroke frame steps the core at once, at the
 * frame's receive time: after a stall of the loop the frames behind it in the queue (other
 * roles' too) arrived later, so judged at the wall clock they would look timed out. */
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
	uint64_t rx_us = suspd_can_rx_time(d, rx, now);

	if (rx_us > d->rx_seen_us)
		d->rx_seen_us = rx_us;
	k = runner_frame(&d->run, &f, rx_us, now);
	if (k == RUNNER_RX_ERROR) {
		uint8_t before = suspd_can_bus_level(d);
		unsigned int ev = busstate_on_error_frame(&d->bus, rx->frame.can_id, rx->frame.data,
							  rx->frame.len, now);

		if (ev & BUSSTATE_EV_RX_OVERFLOW)
			suspd_can_on_overflow(d, now);
		suspd_can_log_bus(d, ev);
		/* A data frame right behind a bus-off report ends it: step now, so the core goes
		 * fail-safe on it even when no tick comes in between; at the report's receive time,
		 * as a stroke frame steps, not judging the frames behind it that wait unread. */
		if (suspd_can_bus_level(d) != before)
			suspd_step(d, rx_us, RUNNER_CAUSE_BUS);
		return;
	}
	if (k != RUNNER_RX_IGNORED)
		suspd_can_log_bus(d, busstate_on_data_frame(&d->bus));
	if (k == RUNNER_RX_STROKE)
		suspd_step(d, rx_us, RUNNER_CAUSE_STROKE);
}

/* Drains up to rx_budget frames, CANSOCK_BATCH_MAX per system call (each costs about as much
 * as the whole control step). A stroke frame steps the core at once, before the frames behind
 * it are applied, so its command does not wait for the backlog. A short batch means the queue
 * was empty: epoll wakes us again for what arrives after. *now is read again after every
 * batch: frames that arrived after the wake's clock read would otherwise have a receive time
 * later than now, be clamped to it, share one receive time and be dropped as duplicates (21 %
 * of the frames on a loaded User-Mode Linux guest, issue 21). The caller goes on with it. */
void suspd_can_on_readable(struct suspd *d, uint64_t *now_io)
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
		uint64_t now = clock_now_us();

		if (now < *now_io)
			now = *now_io;
		*now_io = now;
		for (int i = 0; i < n && d->can_up; i++)
			suspd_can_on_frame(d, &rx[i], now);
		/* service requests no stroke step answered: after the batch, in this wake */
		runner_answer_pending(&d->run, now);
		if ((unsigned int)n < want)
			return;
		left -= (uint32_t)n;
	}
	d->rx_backlog = d->can_up && left == 0;
}
