/* SPDX-License-Identifier: MIT */
/*
 * suspd: start-up order and the event loop. One thread; epoll over a CAN socket, a periodic
 * timerfd (absolute, so the tick does not drift), a reopen timer and a signalfd. Signals are
 * blocked first thing and read from the signalfd: no asynchronous handlers. The CAN socket may
 * vanish at run time (interface down or deleted): the daemon keeps running and reopens it by
 * name on a retry timer. It never exits after READY=1 except on SIGTERM/SIGINT.
 */
#include "shell/suspd.h"

#include <errno.h>
#include <getopt.h>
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

#include "shell/bind.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "shell/conf.h"
#include "shell/log.h"
#include "shell/notify.h"

#define SUSPD_RX_BUDGET	       64 /* frames drained per wake, so a flood cannot starve the tick */
#define SUSPD_REOPEN_PERIOD_US 500000u

enum suspd_src_kind {
	SUSPD_SRC_CAN,
	SUSPD_SRC_TICK,
	SUSPD_SRC_REOPEN,
	SUSPD_SRC_SIGNAL,
};

struct suspd_src {
	enum suspd_src_kind kind;
	int fd;
};

struct suspd_counters {
	uint64_t rx_frames;
	uint64_t rx_bad_size;
	uint64_t rx_kernel_drops;
	uint64_t tx_frames;
	uint64_t tx_dropped;
	uint64_t tick_overruns;
};

#define SUSPD_HEARTBEAT_ID	  0x3F0u
#define SUSPD_HEARTBEAT_PERIOD_MS 100u

struct suspd {
	struct conf conf;
	struct bind bind;
	int epfd;
	struct suspd_src can, tick, reopen, sig;
	bool can_up;
	bool tx_blocked;     /* last send found the queue full: logged once per transition */
	uint32_t drops_base; /* SO_RXQ_OVFL value when the current socket opened */
	uint64_t next_tick_us;
	uint64_t period_us;
	uint64_t watchdog_us;
	uint64_t last_watchdog_us;
	uint8_t hb_seq;
	struct suspd_counters cnt;
	char status[256];
	bool stop;
};

static void suspd_usage(FILE *f)
{
	fprintf(f, "usage: suspd -c FILE [-i IFACE] [-n] [-v]\n"
		   "  -c FILE   configuration file (libconfig)\n"
		   "  -i IFACE  CAN interface, overrides the configuration\n"
		   "  -n        check the configuration and exit (0 when it is valid)\n"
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

static int suspd_can_open(struct suspd *d)
{
	struct cansock_opts opts = { .error_frames = true };
	int fd, r;

	r = cansock_open(d->conf.interface, &opts, &fd);
	if (r < 0)
		return r;
	d->can.kind = SUSPD_SRC_CAN;
	d->can.fd = fd;
	r = suspd_epoll_add(d, &d->can);
	if (r < 0) {
		close(fd);
		return r;
	}
	d->can_up = true;
	d->drops_base = 0;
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

/* The interface went away or down: keep running, retry by name (a re-created interface gets a
 * new index, so the old socket can never recover). Logged once per transition. */
static void suspd_can_lost(struct suspd *d, int err)
{
	log_warn("interface '%s' lost (%s); reopening every %u ms", d->conf.interface,
		 strerror(-err), SUSPD_REOPEN_PERIOD_US / 1000u);
	suspd_can_close(d);
	(void)suspd_arm_abs(d->reopen.fd, clock_now_us() + SUSPD_REOPEN_PERIOD_US,
			    SUSPD_REOPEN_PERIOD_US);
	suspd_set_status(d, "interface %s lost; retrying", d->conf.interface);
}

static void suspd_on_reopen(struct suspd *d)
{
	uint64_t exp;
	int r;

	if (read(d->reopen.fd, &exp, sizeof(exp)) < 0 && errno != EAGAIN)
		return;
	if (d->can_up)
		return;
	r = suspd_can_open(d);
	if (r < 0)
		return;
	(void)suspd_arm_abs(d->reopen.fd, 0, 0);
	log_notice("interface '%s' is back", d->conf.interface);
}

static void suspd_on_can(struct suspd *d)
{
	struct cansock_rx rx;

	for (int i = 0; i < SUSPD_RX_BUDGET && d->can_up; i++) {
		int r = cansock_recv(d->can.fd, &rx);

		if (r == -EAGAIN)
			return;
		if (r == -EMSGSIZE) {
			d->cnt.rx_bad_size++;
			continue;
		}
		if (r < 0) {
			suspd_can_lost(d, r);
			return;
		}
		if (rx.have_drops) {
			d->cnt.rx_kernel_drops += (uint32_t)(rx.drops - d->drops_base);
			d->drops_base = rx.drops;
		}
		if (rx.frame.can_id & CAN_ERR_FLAG)
			continue;
		d->cnt.rx_frames++;
	}
}

/* Placeholder status frame until the DBC-bound status frame replaces it: bytes 0-3 the count of
 * received frames (little-endian), byte 4 a sequence counter, byte 5 bit 0 "interface up". */
static void suspd_send_heartbeat(struct suspd *d)
{
	struct canfd_frame f;
	uint64_t n = d->cnt.rx_frames;
	int r;

	if (!d->can_up)
		return;
	memset(&f, 0, sizeof(f));
	f.can_id = SUSPD_HEARTBEAT_ID;
	f.len = 8;
	for (int i = 0; i < 4; i++)
		f.data[i] = (uint8_t)(n >> (8 * i));
	f.data[4] = d->hb_seq++;
	f.data[5] = 1;
	r = cansock_send(d->can.fd, &f, false);
	if (r == 0) {
		d->cnt.tx_frames++;
		if (d->tx_blocked)
			log_notice("transmit queue on '%s' accepts frames again",
				   d->conf.interface);
		d->tx_blocked = false;
	} else if (r == -EAGAIN || r == -ENOBUFS) {
		d->cnt.tx_dropped++;
		if (!d->tx_blocked)
			log_warn("transmit queue on '%s' full: dropping frames", d->conf.interface);
		d->tx_blocked = true;
	} else {
		suspd_can_lost(d, r);
	}
}

static void suspd_on_tick(struct suspd *d)
{
	uint64_t exp = 0, now;

	if (read(d->tick.fd, &exp, sizeof(exp)) < 0)
		return;
	if (exp > 1)
		d->cnt.tick_overruns += exp - 1;
	now = clock_now_us();
	suspd_send_heartbeat(d);
	if (d->can_up)
		suspd_set_status(d, "running on %s; rx %llu frames", d->conf.interface,
				 (unsigned long long)d->cnt.rx_frames);
	if (d->watchdog_us && now - d->last_watchdog_us >= d->watchdog_us / 4) {
		(void)notify_watchdog();
		d->last_watchdog_us = now;
	}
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
			log_info("received SIGHUP; reload comes with the full configuration");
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

		if (n < 0) {
			if (errno == EINTR)
				continue;
			log_err("epoll_wait: %s", strerror(errno));
			return -errno;
		}
		/* Order within a wake: frames first, then the tick, so the step sees fresh input. */
		for (int i = 0; i < n; i++) {
			struct suspd_src *s = evs[i].data.ptr;

			if (s->kind == SUSPD_SRC_CAN && d->can_up)
				suspd_on_can(d);
		}
		for (int i = 0; i < n; i++) {
			struct suspd_src *s = evs[i].data.ptr;

			switch (s->kind) {
			case SUSPD_SRC_CAN:
				break;
			case SUSPD_SRC_TICK:
				suspd_on_tick(d);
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
	d->reopen.kind = SUSPD_SRC_REOPEN;
	d->reopen.fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	d->epfd = epoll_create1(EPOLL_CLOEXEC);
	if (d->sig.fd < 0 || d->tick.fd < 0 || d->reopen.fd < 0 || d->epfd < 0)
		return -errno;
	r = suspd_epoll_add(d, &d->sig);
	if (r == 0)
		r = suspd_epoll_add(d, &d->tick);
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
	if (d->tick.fd >= 0)
		close(d->tick.fd);
	if (d->sig.fd >= 0)
		close(d->sig.fd);
}

int suspd_main(int argc, char **argv)
{
	static struct suspd d;
	struct conf_errors errs = { .len = 0 };
	const char *conf_file = NULL, *ifname = NULL;
	bool check_only = false, verbose = false;
	sigset_t mask;
	int r;

	/* Block the signals before anything else so none is lost before the signalfd exists. */
	sigemptyset(&mask);
	sigaddset(&mask, SIGTERM);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGHUP);
	sigprocmask(SIG_BLOCK, &mask, NULL);

	memset(&d, 0, sizeof(d));
	d.epfd = d.tick.fd = d.reopen.fd = d.sig.fd = -1;
	r = suspd_parse_args(argc, argv, &conf_file, &ifname, &check_only, &verbose);
	if (r > 0)
		return 0;
	if (r < 0)
		return 2;
	log_init("suspd", verbose);

	r = conf_load(conf_file, &d.conf, &errs);
	if (r == 0)
		r = bind_load(&d.conf, &d.bind, &errs);
	if (r < 0) {
		fputs(errs.text, stderr);
		if (check_only)
			fprintf(stderr, "configuration has %u error%s\n", errs.count,
				errs.count == 1 ? "" : "s");
		return 1;
	}
	if (ifname) {
		if (!cansock_ifname_valid(ifname)) {
			log_err("invalid interface name '%s'", ifname);
			return 2;
		}
		snprintf(d.conf.interface, sizeof(d.conf.interface), "%s", ifname);
	}
	if (check_only) {
		printf("configuration OK\n");
		bind_free(&d.bind);
		return 0;
	}

	r = suspd_setup_fds(&d);
	if (r < 0) {
		log_err("cannot set up the event loop: %s", strerror(-r));
		goto out_fail;
	}
	r = suspd_can_open(&d);
	if (r == -ENODEV) {
		log_err("CAN interface '%s' does not exist", d.conf.interface);
		goto out_fail;
	} else if (r == -EAFNOSUPPORT) {
		log_err("this kernel has no SocketCAN support (interface '%s')", d.conf.interface);
		goto out_fail;
	} else if (r < 0) {
		log_err("cannot open CAN interface '%s': %s", d.conf.interface, strerror(-r));
		goto out_fail;
	}
	d.period_us = (uint64_t)SUSPD_HEARTBEAT_PERIOD_MS * 1000u;
	d.next_tick_us = clock_now_us() + d.period_us;
	r = suspd_arm_abs(d.tick.fd, d.next_tick_us, d.period_us);
	if (r < 0) {
		log_err("cannot arm the tick timer: %s", strerror(-r));
		goto out_fail;
	}
	d.watchdog_us = notify_init();
	d.last_watchdog_us = clock_now_us();
	log_info("running on '%s', status frame 0x%03X every %u ms", d.conf.interface,
		 SUSPD_HEARTBEAT_ID, SUSPD_HEARTBEAT_PERIOD_MS);
	(void)notify_ready();
	suspd_set_status(&d, "running on %s; rx 0 frames", d.conf.interface);

	r = suspd_loop(&d);
	(void)notify_stopping();
	log_info("stopped: rx %llu frames, tx %llu, tx dropped %llu, kernel drops %llu",
		 (unsigned long long)d.cnt.rx_frames, (unsigned long long)d.cnt.tx_frames,
		 (unsigned long long)d.cnt.tx_dropped, (unsigned long long)d.cnt.rx_kernel_drops);
	suspd_close_fds(&d);
	bind_free(&d.bind);
	return r < 0 ? 1 : 0;

out_fail:
	suspd_close_fds(&d);
	bind_free(&d.bind);
	return 1;
}
