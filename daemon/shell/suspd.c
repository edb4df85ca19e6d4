/* SPDX-License-Identifier: MIT */
/*
 * suspd: start-up order and the event loop. One thread; epoll over a CAN socket, the command
 * tick (an absolute periodic timerfd, so it does not drift), a one-shot deadline timer armed at
 * the core's ctl_next_deadline_us(), a reopen timer and a signalfd. Signals are blocked first
 * thing and read from the signalfd: no asynchronous handlers. In a wake: received frames are
 * applied to the inputs, the core steps (on a stroke frame, the tick or the deadline, whichever
 * comes first), frames are encoded and sent, the watchdog is pinged from the tick. The CAN
 * socket may vanish at run time (interface down or deleted): the core is told the bus is DOWN
 * (fail-safe) and the socket is reopened by name on a retry timer. SIGHUP reloads the
 * configuration and DBC as one unit and swaps only when every check passes. Everything is
 * allocated before READY=1 or during a reload; it never exits after READY=1 except on
 * SIGTERM/SIGINT.
 */
#include "shell/suspd.h"

#include <errno.h>
#include <getopt.h>
#include <libsocketcan.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>
#include <linux/can/error.h>

#include "adv/adv.h"
#include "core/ctl.h"
#include "core/statefile.h"
#include "map/map.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "shell/conf_load.h"
#include "shell/log.h"
#include "shell/notify.h"
#include "map/runner.h"
#include "shell/state.h"

#define SUSPD_PASSIVE_HOLD_US 1000000u /* error passive/warning clears after this long */
#define SUSPD_TS_MAX_AGE_US   1000000u /* older kernel timestamps are clamped */

enum suspd_src_kind {
	SUSPD_SRC_CAN,
	SUSPD_SRC_TICK,
	SUSPD_SRC_DEADLINE,
	SUSPD_SRC_REOPEN,
	SUSPD_SRC_SIGNAL,
};

struct suspd_src {
	enum suspd_src_kind kind;
	int fd;
};

/* Everything a reload replaces. */
struct suspd_cfg {
	struct conf conf;
	struct map map;
};

struct suspd {
	struct suspd_cfg cfg[2];
	unsigned int cur;
	const char *conf_file;
	const char *ifname_override;
	int epfd;
	struct suspd_src can, tick, deadline, reopen, sig;
	bool can_up;
	bool tx_blocked; /* last send found the queue full: logged once per transition */
	uint32_t drops_last;
	bool have_drops;
	int64_t real_off_us; /* CLOCK_REALTIME - CLOCK_MONOTONIC, refreshed every tick */
	uint64_t deadline_armed_us;

	struct runner run; /* the core and the schedule */

	/* Bus health as a level for the core. */
	bool bus_off;
	uint8_t err_level; /* CTL_BUS_OK, _ERROR_WARNING or _ERROR_PASSIVE */
	uint64_t err_seen_us;
	uint64_t restart_at_us;
	bool restart_failed_logged;

	struct adv_state adv;
	bool adv_on;

	uint64_t next_save_us;
	uint64_t tick_overruns;

	/* Persisted across restarts (plus what the core counted since its last init). */
	double odo_base_m;
	uint64_t starts;
	uint64_t run_base_s;
	uint64_t start_us;
	uint8_t *adv_buf;
	size_t adv_len;
	uint8_t *file_buf;
	size_t file_cap;

	uint64_t watchdog_us;
	uint64_t last_watchdog_us;
	char status[256];
	bool status_valid;
	uint8_t st_mode, st_sel, st_fs;
	uint32_t st_fault;
	bool st_up;
	bool stop;
};

static struct conf *suspd_conf(struct suspd *d)
{
	return &d->cfg[d->cur].conf;
}

static struct map *suspd_bind(struct suspd *d)
{
	return &d->cfg[d->cur].map;
}

static void suspd_usage(FILE *f)
{
	fprintf(f, "usage: suspd -c FILE [-i IFACE] [-n] [-v]\n"
		   "  -c FILE   configuration file (libconfig)\n"
		   "  -i IFACE  CAN interface, overrides the configuration\n"
		   "  -n        check the configuration and the DBC, then exit (0 when valid)\n"
		   "  -v        verbose (debug) logging\n");
}

static int suspd_epoll_add(struct suspd *d, struct suspd_src *src)
{
	struct epoll_event ev = { .events = EPOLLIN, .data.ptr = src };

	if (epoll_ctl(d->epfd, EPOLL_CTL_ADD, src->fd, &ev) < 0)
		return -errno;
	return 0;
}

static void suspd_set_status(struct suspd *d, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

static void suspd_set_status(struct suspd *d, const char *fmt, ...)
{
	char buf[sizeof(d->status)];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof(buf), fmt, ap);
	va_end(ap);
	if (strcmp(buf, d->status) == 0)
		return;
	memcpy(d->status, buf, sizeof(buf));
	(void)notify_status(d->status);
}

static int suspd_arm_abs(int fd, uint64_t first_us, uint64_t period_us)
{
	struct itimerspec its = {
		.it_value = clock_ts_from_us(first_us),
		.it_interval = clock_ts_from_us(period_us),
	};

	if (timerfd_settime(fd, TFD_TIMER_ABSTIME, &its, NULL) < 0)
		return -errno;
	return 0;
}

/* ---- CAN socket --------------------------------------------------------------------------- */

static int suspd_can_open(struct suspd *d)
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

static void suspd_can_close(struct suspd *d)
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
static void suspd_can_lost(struct suspd *d, int err)
{
	uint32_t period = suspd_conf(d)->can_reopen_us;

	log_warn("interface '%s' lost (%s); fail-safe, reopening every %u ms",
		 suspd_conf(d)->interface, strerror(-err), period / 1000u);
	suspd_can_close(d);
	(void)suspd_arm_abs(d->reopen.fd, clock_now_us() + period, period);
}

static void suspd_on_reopen(struct suspd *d)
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

/* runner_send_fn: one frame on the bus, never blocking. A full queue drops the frame (logged
 * once per transition); any other error means the interface went away. */
static int suspd_send(void *ctx, enum conf_frame kind, const struct dbc_message *m,
		      const uint8_t *data, int len, uint64_t now_us)
{
	struct suspd *d = ctx;
	struct canfd_frame f;
	int r;

	(void)kind;
	(void)now_us;
	if (!d->can_up || len < 0)
		return -ENETDOWN;
	memset(&f, 0, sizeof(f));
	f.can_id = m->id | (m->extended ? CAN_EFF_FLAG : 0u);
	f.len = (uint8_t)len;
	memcpy(f.data, data, (size_t)len);
	r = cansock_send(d->can.fd, &f, m->fd);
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

static uint8_t suspd_bus_level(const struct suspd *d)
{
	if (!d->can_up)
		return CTL_BUS_DOWN;
	if (d->bus_off)
		return CTL_BUS_OFF;
	return d->err_level;
}

static void suspd_on_error_frame(struct suspd *d, const struct canfd_frame *f, uint64_t now)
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
static void suspd_bus_housekeeping(struct suspd *d, uint64_t now)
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

static uint64_t suspd_rx_time(const struct suspd *d, const struct cansock_rx *rx, uint64_t now)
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
static void suspd_count_drops(struct suspd *d, const struct cansock_rx *rx)
{
	if (!rx->have_drops)
		return;
	d->run.cnt.rx_kernel_drops +=
		d->have_drops ? (uint32_t)(rx->drops - d->drops_last) : rx->drops;
	d->drops_last = rx->drops;
	d->have_drops = true;
}

static void suspd_step(struct suspd *d, uint64_t now, enum runner_cause cause);

/* One frame read from the socket: to the runner; a stroke frame steps the core at once. */
static void suspd_on_frame(struct suspd *d, const struct cansock_rx *rx, uint64_t now)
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

	suspd_count_drops(d, rx);
	if (!rx->mtu) {
		d->run.cnt.rx_ignored++;
		return;
	}
	k = runner_frame(&d->run, &f, suspd_rx_time(d, rx, now), now);
	if (k == RUNNER_RX_ERROR) {
		uint8_t before = suspd_bus_level(d);

		suspd_on_error_frame(d, &rx->frame, now);
		/* A data frame right behind a bus-off report ends it: step now, so the core goes
		 * fail-safe on it even when no tick comes in between. */
		if (suspd_bus_level(d) != before)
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
static void suspd_on_can(struct suspd *d, uint64_t now)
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
			suspd_on_frame(d, &rx[i], now);
		if ((unsigned int)n < want)
			return;
		left -= (uint32_t)n;
	}
}

/* ---- the control step and what follows it -------------------------------------------------- */

static void suspd_status_text(struct suspd *d)
{
	const struct ctl_output *o = &d->run.out;
	const struct ctl_params *p = &suspd_conf(d)->ctl;
	bool up = d->can_up;

	if (d->status_valid && o->mode == d->st_mode && o->mode_sel == d->st_sel &&
	    o->fs_state == d->st_fs && o->fault == d->st_fault && up == d->st_up)
		return;
	if (!d->status_valid || o->fs_state != d->st_fs || o->fault != d->st_fault) {
		char sigs[CTL_SIG_COUNT * 3 + 1];

		for (int i = 0; i < CTL_SIG_COUNT; i++)
			snprintf(sigs + 3 * i, 4, "%2u ", o->sig_state[i] % 10u);
		log_notice("fail-safe state %s, faults 0x%05x, reason 0x%04x (signal states:%s)",
			   ctl_fs_state_name(o->fs_state), o->fault, o->reason, sigs);
	}
	d->status_valid = true;
	d->st_mode = o->mode;
	d->st_sel = o->mode_sel;
	d->st_fs = o->fs_state;
	d->st_fault = o->fault;
	d->st_up = up;
	suspd_set_status(d, "mode %s%s, %s, faults 0x%05x, %s %s",
			 o->mode < p->n_modes ? p->modes[o->mode].name : "?",
			 o->mode_sel == CTL_MODE_AUTO ? " (auto)" : "",
			 ctl_fs_state_name(o->fs_state), o->fault, suspd_conf(d)->interface,
			 up ? "up" : "down");
}

/* The one-shot deadline timer, set only when the runner wants another time; disarmed (time 0)
 * when it no longer wants one, so a stale deadline does not wake the loop for nothing. */
static void suspd_arm_deadline(struct suspd *d)
{
	uint64_t t = runner_deadline_us(&d->run);

	if (t == d->deadline_armed_us)
		return;
	d->deadline_armed_us = t;
	(void)suspd_arm_abs(d->deadline.fd, t, 0);
}

/* The step, then the deadline timer. The STATUS= text and the fail-safe log line follow from
 * the tick and deadline steps only: sd_notify() is a blocking sendmsg on a socket of its own
 * (three system calls) and the log a write to the journal, and neither belongs between one
 * stroke frame's command and the next stroke frame. They lag by at most one command period. */
static void suspd_step(struct suspd *d, uint64_t now, enum runner_cause cause)
{
	if (runner_step(&d->run, now, suspd_bus_level(d), cause) < 0)
		return;
	if (cause != RUNNER_CAUSE_STROKE)
		suspd_status_text(d);
	suspd_arm_deadline(d);
}

/* ---- persistence -------------------------------------------------------------------------- */

static void suspd_state_save(struct suspd *d, uint64_t now)
{
	struct statefile_data sd = {
		.odometer_m = d->odo_base_m + (d->run.have_out ? d->run.out.distance_m : 0.0),
		.mode_switches = runner_bind_counters(&d->run).mode_switches,
		.starts = d->starts,
		.run_time_s = d->run_base_s + (now - d->start_us) / 1000000u,
		.rx_frames = d->run.cnt.rx_frames,
		.rx_drops = d->run.cnt.rx_kernel_drops,
		.tx_drops = d->run.cnt.tx_dropped,
		.rx_ignored = d->run.cnt.rx_ignored,
	};
	int len, r;

	if (d->adv_on && d->adv_buf) {
		r = adv_state_save(&d->adv, d->adv_buf, d->adv_len);
		if (r > 0) {
			sd.adv = d->adv_buf;
			sd.adv_len = (size_t)r;
		}
	}
	len = statefile_encode(&sd, d->file_buf, d->file_cap);
	if (len < 0) {
		log_warn("cannot encode the state: %s", strerror(-len));
		return;
	}
	r = state_write(suspd_conf(d)->state_dir, d->file_buf, (size_t)len);
	if (r < 0)
		log_warn("cannot save the state in '%s': %s", suspd_conf(d)->state_dir,
			 strerror(-r));
	else
		log_debug("state saved (%d bytes, odometer %.0f m)", len, sd.odometer_m);
}

static void suspd_state_load(struct suspd *d)
{
	const char *dir = suspd_conf(d)->state_dir;
	struct statefile_data sd;
	int len, r;

	len = state_read(dir, d->file_buf, d->file_cap);
	if (len == -ENOENT) {
		log_info("no saved state in '%s': fresh start", dir);
		return;
	}
	if (len < 0) {
		log_warn("cannot read the saved state in '%s': %s; fresh start", dir,
			 strerror(-len));
		return;
	}
	r = statefile_decode(d->file_buf, (size_t)len, &sd);
	if (r < 0) {
		log_warn("saved state in '%s/%s' is %s; fresh start", dir, STATE_FILE_NAME,
			 r == -EPROTO ? "of another version" : "corrupt");
		return;
	}
	d->odo_base_m = sd.odometer_m;
	d->run.switches_base = sd.mode_switches;
	d->starts = sd.starts;
	d->run_base_s = sd.run_time_s;
	if (d->adv_on && sd.adv_len) {
		r = adv_state_load(&d->adv, sd.adv, sd.adv_len);
		if (r < 0)
			log_warn("advisory state in the saved state not usable (%s); it starts "
				 "fresh",
				 strerror(-r));
	}
	log_info("state loaded: odometer %.0f m, %llu mode switches, start %llu", d->odo_base_m,
		 (unsigned long long)d->run.switches_base, (unsigned long long)d->starts + 1);
}

/* ---- timers and signals ------------------------------------------------------------------- */

static void suspd_on_tick(struct suspd *d, uint64_t now)
{
	uint64_t exp = 0;

	if (read(d->tick.fd, &exp, sizeof(exp)) < 0)
		return;
	if (exp > 1)
		d->tick_overruns += exp - 1;
	d->real_off_us = (int64_t)clock_real_us() - (int64_t)now;
	suspd_bus_housekeeping(d, now);
	suspd_step(d, now, RUNNER_CAUSE_TICK);
	if (d->watchdog_us && now - d->last_watchdog_us >= d->watchdog_us / 4) {
		(void)notify_watchdog();
		d->last_watchdog_us = now;
	}
	if (suspd_conf(d)->state_save_period_s && now >= d->next_save_us) {
		d->next_save_us = now + suspd_conf(d)->state_save_period_s * 1000000ull;
		suspd_state_save(d, now);
	}
}

static void suspd_on_deadline(struct suspd *d, uint64_t now)
{
	uint64_t exp;

	if (read(d->deadline.fd, &exp, sizeof(exp)) < 0)
		return;
	d->deadline_armed_us = 0;
	suspd_step(d, now, RUNNER_CAUSE_DEADLINE);
}

static int suspd_cfg_load(struct suspd *d, unsigned int slot, struct conf_errors *errs)
{
	struct suspd_cfg *c = &d->cfg[slot];
	int r;

	memset(c, 0, sizeof(*c));
	r = conf_load(d->conf_file, &c->conf, errs);
	if (r < 0)
		return r;
	if (d->ifname_override)
		snprintf(c->conf.interface, sizeof(c->conf.interface), "%s", d->ifname_override);
	return map_load(&c->conf, &c->map, errs);
}

/* The core and the schedule for the current configuration, first tick one period after now.
 * A reload keeps the advisory and the counters (runner_restart). */
static int suspd_core_init(struct suspd *d, uint64_t now, bool reload)
{
	d->status_valid = false;
	d->deadline_armed_us = 0;
	if (reload)
		return runner_restart(&d->run, suspd_conf(d), suspd_bind(d), now);
	return runner_init(&d->run, suspd_conf(d), suspd_bind(d), d->adv_on ? &d->adv : NULL,
			   suspd_send, d, now);
}

/* New advisory parameters; what was learned stays unless a wheel travel changed. */
static void suspd_reload_adv(struct suspd *d)
{
	int r = adv_set_params(&d->adv, &suspd_conf(d)->adv);

	d->adv_on = r >= 0;
	if (r == 1)
		log_notice("advisory: a wheel travel changed, learned sag and diagnostics reset");
	else if (r < 0)
		log_warn("advisory disabled: its parameters do not check");
}

static void suspd_reload(struct suspd *d)
{
	static struct conf_errors errs;
	unsigned int slot = d->cur ^ 1u, old = d->cur;
	uint64_t now;
	int r;

	(void)notify_reloading();
	memset(&errs, 0, sizeof(errs));
	r = suspd_cfg_load(d, slot, &errs);
	if (r < 0) {
		char first[160];
		size_t n = strcspn(errs.text, "\n");

		for (char *line = errs.text; *line;) {
			size_t len = strcspn(line, "\n");

			log_err("reload refused: %.*s", (int)len, line);
			line += len + (line[len] == '\n');
		}
		snprintf(first, sizeof(first), "%.*s", (int)(n < 150 ? n : 150), errs.text);
		map_free(&d->cfg[slot].map);
		d->status[0] = '\0';
		suspd_set_status(d,
				 "reload refused (%u error%s, the previous configuration runs): %s",
				 errs.count, errs.count == 1 ? "" : "s", first);
		(void)notify_ready();
		return;
	}
	/* The core restarts with the new parameters; what it counted moves to the bases. */
	if (d->run.have_out)
		d->odo_base_m += d->run.out.distance_m;
	d->cur = slot;
	map_free(&d->cfg[old].map);
	suspd_reload_adv(d);
	suspd_can_close(d);
	r = suspd_can_open(d);
	if (r < 0)
		suspd_can_lost(d, r);
	now = clock_now_us();
	(void)suspd_core_init(d, now, true);
	(void)suspd_arm_abs(d->tick.fd, runner_next_tick_us(&d->run), d->run.period_us);
	log_info("configuration reloaded from '%s' (interface '%s', DBC '%s')", d->conf_file,
		 suspd_conf(d)->interface, suspd_conf(d)->dbc_path);
	d->status[0] = '\0';
	suspd_set_status(d, "configuration reloaded; %s %s", suspd_conf(d)->interface,
			 d->can_up ? "up" : "down");
	(void)notify_ready();
}

static void suspd_on_signal(struct suspd *d)
{
	struct signalfd_siginfo si;

	while (read(d->sig.fd, &si, sizeof(si)) == (ssize_t)sizeof(si)) {
		switch (si.ssi_signo) {
		case SIGTERM:
		case SIGINT:
			log_info("received %s, stopping", strsignal((int)si.ssi_signo));
			d->stop = true;
			break;
		case SIGHUP:
			log_info("received SIGHUP: reloading '%s'", d->conf_file);
			suspd_reload(d);
			break;
		default:
			break;
		}
	}
}

static int suspd_loop(struct suspd *d)
{
	struct epoll_event evs[8];

	while (!d->stop) {
		int n = epoll_wait(d->epfd, evs, 8, -1);
		uint64_t now;

		if (n < 0) {
			if (errno == EINTR)
				continue;
			log_err("epoll_wait: %s", strerror(errno));
			return -errno;
		}
		now = clock_now_us();
		/* Frames first, so a timer's step in this wake sees them; a stroke frame steps at
		 * once, in suspd_on_can(). */
		for (int i = 0; i < n; i++) {
			struct suspd_src *s = evs[i].data.ptr;

			if (s->kind == SUSPD_SRC_CAN && d->can_up)
				suspd_on_can(d, now);
		}
		for (int i = 0; i < n; i++) {
			struct suspd_src *s = evs[i].data.ptr;

			switch (s->kind) {
			case SUSPD_SRC_CAN:
				break;
			case SUSPD_SRC_TICK:
				suspd_on_tick(d, now);
				break;
			case SUSPD_SRC_DEADLINE:
				suspd_on_deadline(d, now);
				break;
			case SUSPD_SRC_REOPEN:
				suspd_on_reopen(d);
				break;
			case SUSPD_SRC_SIGNAL:
				suspd_on_signal(d);
				break;
			}
		}
	}
	return 0;
}

/* SIGTERM: the damper gets the safe setting before we go. */
static void suspd_send_safe(struct suspd *d)
{
	struct map *b = suspd_bind(d);
	uint8_t data[DBC_MAX_FRAME_BYTES];
	uint8_t mode = d->run.have_out ? d->run.out.mode_sel : suspd_conf(d)->ctl.default_mode;

	if (suspd_send(d, CONF_FRAME_COMMAND, b->tx[CONF_FRAME_COMMAND].msg, data,
		       map_build_safe_command(b, mode, data), clock_now_us()) == 0)
		d->run.cnt.tx_frames++;
}

/* ---- start-up ----------------------------------------------------------------------------- */

static int suspd_parse_args(int argc, char **argv, const char **ret_conf, const char **ret_if,
			    bool *ret_check, bool *ret_verbose)
{
	int c;

	opterr = 0;
	optind = 1;
	while ((c = getopt(argc, argv, ":c:i:nvh")) != -1) {
		switch (c) {
		case 'c':
			*ret_conf = optarg;
			break;
		case 'i':
			*ret_if = optarg;
			break;
		case 'n':
			*ret_check = true;
			break;
		case 'v':
			*ret_verbose = true;
			break;
		case 'h':
			suspd_usage(stdout);
			return 1;
		case ':':
			fprintf(stderr, "suspd: option -%c needs an argument\n", optopt);
			suspd_usage(stderr);
			return -EINVAL;
		default:
			fprintf(stderr, "suspd: unknown option -%c\n", optopt);
			suspd_usage(stderr);
			return -EINVAL;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "suspd: unexpected argument '%s'\n", argv[optind]);
		suspd_usage(stderr);
		return -EINVAL;
	}
	if (!*ret_conf) {
		fprintf(stderr, "suspd: a configuration file is required (-c FILE)\n");
		suspd_usage(stderr);
		return -EINVAL;
	}
	return 0;
}

static int suspd_setup_fds(struct suspd *d)
{
	sigset_t mask;
	int r;

	sigemptyset(&mask);
	sigaddset(&mask, SIGTERM);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGHUP);
	d->sig.kind = SUSPD_SRC_SIGNAL;
	d->sig.fd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
	d->tick.kind = SUSPD_SRC_TICK;
	d->tick.fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	d->deadline.kind = SUSPD_SRC_DEADLINE;
	d->deadline.fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	d->reopen.kind = SUSPD_SRC_REOPEN;
	d->reopen.fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	d->epfd = epoll_create1(EPOLL_CLOEXEC);
	if (d->sig.fd < 0 || d->tick.fd < 0 || d->deadline.fd < 0 || d->reopen.fd < 0 ||
	    d->epfd < 0)
		return -errno;
	r = suspd_epoll_add(d, &d->sig);
	if (r == 0)
		r = suspd_epoll_add(d, &d->tick);
	if (r == 0)
		r = suspd_epoll_add(d, &d->deadline);
	if (r == 0)
		r = suspd_epoll_add(d, &d->reopen);
	return r;
}

static void suspd_close_fds(struct suspd *d)
{
	suspd_can_close(d);
	if (d->epfd >= 0)
		close(d->epfd);
	if (d->reopen.fd >= 0)
		close(d->reopen.fd);
	if (d->deadline.fd >= 0)
		close(d->deadline.fd);
	if (d->tick.fd >= 0)
		close(d->tick.fd);
	if (d->sig.fd >= 0)
		close(d->sig.fd);
}

/* The advisory and the state buffers: the last allocations of the process. */
static int suspd_setup_state(struct suspd *d)
{
	/* conf_load checked the advisory group (adv_params_check): this cannot fail. */
	d->adv_on = adv_init(&d->adv, &suspd_conf(d)->adv) == 0;
	if (!d->adv_on)
		log_warn("advisory disabled: its parameters do not check");
	d->adv_len = adv_state_bytes();
	if (d->adv_len > STATEFILE_ADV_MAX)
		d->adv_len = 0;
	d->adv_buf = d->adv_len ? malloc(d->adv_len) : NULL;
	d->file_cap = statefile_size(d->adv_len);
	d->file_buf = malloc(d->file_cap);
	if (!d->file_buf || (d->adv_len && !d->adv_buf))
		return -ENOMEM;
	return 0;
}

int suspd_main(int argc, char **argv)
{
	static struct suspd d;
	static struct conf_errors errs;
	const char *conf_file = NULL, *ifname = NULL;
	bool check_only = false, verbose = false;
	sigset_t mask;
	uint64_t now;
	int r;

	/* Block the signals before anything else so none is lost before the signalfd exists. */
	sigemptyset(&mask);
	sigaddset(&mask, SIGTERM);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGHUP);
	sigprocmask(SIG_BLOCK, &mask, NULL);

	/* d and errs are static, so already zero, and suspd_main() runs once per process: no
	 * memset, which would make all of them resident (the reload slot cfg[1] and the error
	 * text stay untouched until a reload or an error needs them). */
	d.epfd = d.tick.fd = d.deadline.fd = d.reopen.fd = d.sig.fd = -1;
	r = suspd_parse_args(argc, argv, &conf_file, &ifname, &check_only, &verbose);
	if (r > 0)
		return 0;
	if (r < 0)
		return 2;
	log_init("suspd", verbose);
	if (ifname && !cansock_ifname_valid(ifname)) {
		log_err("invalid interface name '%s'", ifname);
		return 2;
	}
	d.conf_file = conf_file;
	d.ifname_override = ifname;

	r = suspd_cfg_load(&d, 0, &errs);
	if (r < 0) {
		fputs(errs.text, stderr);
		if (check_only)
			fprintf(stderr, "configuration has %u error%s\n", errs.count,
				errs.count == 1 ? "" : "s");
		return 1;
	}
	if (check_only) {
		printf("configuration OK\n");
		map_free(suspd_bind(&d));
		return 0;
	}
	r = suspd_setup_state(&d);
	if (r < 0) {
		log_err("cannot allocate the state buffers: %s", strerror(-r));
		goto out_fail;
	}

	r = suspd_setup_fds(&d);
	if (r < 0) {
		log_err("cannot set up the event loop: %s", strerror(-r));
		goto out_fail;
	}
	r = suspd_can_open(&d);
	if (r == -ENODEV) {
		log_err("CAN interface '%s' does not exist", suspd_conf(&d)->interface);
		goto out_fail;
	} else if (r == -EAFNOSUPPORT) {
		log_err("this kernel has no SocketCAN support (interface '%s')",
			suspd_conf(&d)->interface);
		goto out_fail;
	} else if (r < 0) {
		log_err("cannot open CAN interface '%s': %s", suspd_conf(&d)->interface,
			strerror(-r));
		goto out_fail;
	}
	now = clock_now_us();
	if (suspd_core_init(&d, now, false) < 0) {
		log_err("control core refused the parameters");
		goto out_fail;
	}
	suspd_state_load(&d);
	d.starts++;
	d.start_us = now;
	d.real_off_us = (int64_t)clock_real_us() - (int64_t)now;
	d.next_save_us = now + suspd_conf(&d)->state_save_period_s * 1000000ull;
	r = suspd_arm_abs(d.tick.fd, runner_next_tick_us(&d.run), d.run.period_us);
	if (r < 0) {
		log_err("cannot arm the tick timer: %s", strerror(-r));
		goto out_fail;
	}
	d.watchdog_us = notify_init();
	d.last_watchdog_us = now;
	log_info("running on '%s': %u input messages, command every %u us, DBC '%s'",
		 suspd_conf(&d)->interface, suspd_bind(&d)->n_rx, (unsigned)d.run.period_us,
		 suspd_conf(&d)->dbc_path);
	(void)notify_ready();
	suspd_set_status(&d, "starting on %s", suspd_conf(&d)->interface);

	r = suspd_loop(&d);
	suspd_send_safe(&d);
	(void)notify_stopping();
	suspd_state_save(&d, clock_now_us());
	log_info("stopped: rx %llu frames, ignored %llu, kernel drops %llu, tx %llu, tx dropped "
		 "%llu, steps %llu, tick overruns %llu",
		 (unsigned long long)d.run.cnt.rx_frames, (unsigned long long)d.run.cnt.rx_ignored,
		 (unsigned long long)d.run.cnt.rx_kernel_drops,
		 (unsigned long long)d.run.cnt.tx_frames, (unsigned long long)d.run.cnt.tx_dropped,
		 (unsigned long long)d.run.cnt.steps, (unsigned long long)d.tick_overruns);
	suspd_close_fds(&d);
	map_free(suspd_bind(&d));
	free(d.adv_buf);
	free(d.file_buf);
	return r < 0 ? 1 : 0;

out_fail:
	suspd_close_fds(&d);
	map_free(suspd_bind(&d));
	free(d.adv_buf);
	free(d.file_buf);
	return 1;
}
