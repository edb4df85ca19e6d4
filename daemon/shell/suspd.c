/* SPDX-License-Identifier: MIT */
/*
 * suspd: start-up order and the event loop. One loop thread; epoll over a CAN socket, one
 * timerfd, a signalfd and the eventfd of a reload's worker (suspd_reload.c: the only other
 * thread, which parses a new configuration into the spare slot and touches nothing else). The timer is armed (TFD_TIMER_ABSTIME) at the earliest of everything that
 * must happen (map/sched): the command tick on its grid t0 + k * period, so it does not drift,
 * the core's deadline between ticks, the reopen of a lost interface and the bus-off restart; a
 * timer wake runs what is due (deadline, tick, reopen, restart). Signals are blocked first
 * thing and read from the signalfd: no asynchronous handlers. In a wake: received frames are
 * applied to the inputs, the core steps (on a stroke frame, the tick or the deadline, whichever
 * comes first), frames are encoded and sent, the watchdog is pinged from the tick. The CAN
 * socket's life cycle is suspd_can.c, the reload suspd_reload.c, the state file suspd_state.c.
 * Everything is allocated before READY=1 or during a reload; it never exits after READY=1
 * except on SIGTERM/SIGINT.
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

#include "core/ctl.h"
#include "core/names.h"
#include "map/map.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "shell/conf_load.h"
#include "shell/conf_print.h"
#include "shell/log.h"
#include "shell/notify.h"
#include "map/busstate.h"
#include "map/runner.h"
#include "map/sched.h"
#include "shell/suspd_internal.h"
#include "util/version.h"

static void suspd_usage(FILE *f)
{
	fprintf(f,
		"usage: suspd -c FILE|DIR [-i IFACE] [-n [--print]] [-v]\n"
		"  -c, --config FILE|DIR configuration file (libconfig), with its drop-ins "
		"FILE.d/*.conf;\n"
		"                        or a folder whose *.conf are read in lexical order\n"
		"  -i, --interface IFACE CAN interface, overrides the configuration\n"
		"  -n, --check           check the configuration and the DBC, then exit (0 when "
		"valid)\n"
		"      --print           with -n: print the effective configuration (every key, "
		"its\n"
		"                        unit and origin), in libconfig syntax that loads again\n"
		"  -v, --verbose         verbose (debug) logging\n"
		"  -h, --help            this help, then exit\n"
		"      --version         the version, then exit\n");
}

int suspd_epoll_add(struct suspd *d, struct suspd_src *src)
{
	struct epoll_event ev = { .events = EPOLLIN, .data.ptr = src };

	if (epoll_ctl(d->epfd, EPOLL_CTL_ADD, src->fd, &ev) < 0)
		return -errno;
	return 0;
}

void suspd_set_status(struct suspd *d, const char *fmt, ...)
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

/* The one timer, at the earliest time something is due; a system call only when that time
 * changed (a stroke step seldom changes it). A time already past fires at once. */
static int suspd_arm_wake(struct suspd *d)
{
	struct sched_wake w = {
		.tick_us = runner_next_tick_us(&d->run),
		.deadline_us = runner_deadline_us(&d->run),
		.reopen_us = d->reopen_us,
		.restart_us = busstate_next_us(&d->bus),
		.reload_us = d->reload.start_at_us,
	};
	uint64_t t = sched_next_wake_us(&w);
	struct itimerspec its = { .it_value = clock_ts_from_us(t) };

	if (t == d->wake_armed_us)
		return 0;
	if (timerfd_settime(d->timer.fd, TFD_TIMER_ABSTIME, &its, NULL) < 0)
		return -errno;
	d->wake_armed_us = t;
	return 0;
}

/* ---- the control step and what follows it -------------------------------------------------- */

/* The lines map/evlog has for the log (force: every open window's summary, at exit), and the
 * program-wide line bound's note of what it refused, when there is room for it. */
void suspd_log_events(struct suspd *d, uint64_t now, bool force)
{
	struct evlog_line l;

	while (evlog_pop(&d->evlog, now, force, &l))
		log_msg((enum log_level)l.prio, "%s", l.text);
	log_flush();
}

static void suspd_status_text(struct suspd *d)
{
	const struct ctl_output *o = &d->run.out;
	const struct ctl_params *p = &suspd_conf(d)->ctl;
	bool up = d->can_up;
	char faults[96];

	if (d->status_valid && o->mode == d->st_mode && o->mode_sel == d->st_sel &&
	    o->fs_state == d->st_fs && o->fault == d->st_fault && up == d->st_up)
		return;
	d->status_valid = true;
	d->st_mode = o->mode;
	d->st_sel = o->mode_sel;
	d->st_fs = o->fs_state;
	d->st_fault = o->fault;
	d->st_up = up;
	names_bits(NAMES_FAULT_BIT, o->fault, faults, sizeof(faults));
	suspd_set_status(d, "mode %s%s, %s, faults %s, %s%s%s (suspd %s)",
			 o->mode < p->n_modes ? p->modes[o->mode].name : "?",
			 o->mode_sel == CTL_MODE_AUTO ? " (auto)" : "",
			 ctl_fs_state_name(o->fs_state), faults, up ? "" : "waiting for ",
			 suspd_conf(d)->interface, up ? " up" : "", version_string());
}

/* The step; the timer is armed at the end of the wake (suspd_arm_wake). The STATUS= text and
 * the fail-safe log line follow from the tick and deadline steps only: sd_notify() is a
 * blocking sendmsg on a socket of its own (three system calls) and the log a write to the
 * journal, and neither belongs between one stroke frame's command and the next stroke frame.
 * They lag by at most one command period. */
void suspd_step(struct suspd *d, uint64_t now, enum runner_cause cause)
{
	if (now < d->last_step_us)
		now = d->last_step_us;
	d->last_step_us = now;
	if (runner_step(&d->run, now, suspd_can_bus_level(d), cause) < 0)
		return;
	/* every step: a transition between two ticks is counted too */
	evlog_observe(&d->evlog, &suspd_conf(d)->ctl, &d->run.out, now);
	if (cause != RUNNER_CAUSE_STROKE) {
		suspd_log_events(d, now, false);
		suspd_status_text(d);
	}
}

/* ---- timers and signals ------------------------------------------------------------------- */

/*
 * CLOCK_REALTIME - CLOCK_MONOTONIC, to turn the kernel's receive timestamps into monotonic
 * time: both clocks read back to back, so that the reading exceeds the true offset only by what
 * passed between the two reads. A reading paired with a monotonic time taken earlier in the
 * wake, or interrupted, is too large by up to tens of ms on a loaded guest, and an offset that
 * jumps by more than a frame period makes frames arrive "before" the one ahead of them (dropped
 * as old), and one that is too large makes every frame look older than it is, so that an input
 * times out early. So the smallest reading of a sliding window of SUSPD_REAL_OFF_WINDOW_US is
 * used (sched_offset_update): a step of the real-time clock is followed within two windows.
 * (It used to take the reading as it came once none smaller had come for 10 s: on a loaded
 * guest an inflated one then timed the stroke out with frames 210 ms apart and a 300 ms
 * timeout.)
 */
#define SUSPD_REAL_OFF_WINDOW_US 1000000u

static void suspd_clock_offset(struct suspd *d)
{
	uint64_t mono = clock_now_us();
	int64_t off = (int64_t)clock_real_us() - (int64_t)mono;

	d->real_off_us = sched_offset_update(&d->real_off, off, mono, SUSPD_REAL_OFF_WINDOW_US);
}

/* The tick due at runner_next_tick_us(), run at now: a wake more than a period late counts the
 * ticks it missed as overruns (once per due tick) and steps once, at step_us (now, or the
 * newest receive time while a backlog waits; the tick then stays due and runs again at the
 * next wake, after more of the backlog is read). */
static void suspd_on_tick(struct suspd *d, uint64_t now, uint64_t step_us)
{
	uint64_t due = runner_next_tick_us(&d->run);

	/* how late the loop ran while a reload loads beside it (logged with the reload) */
	if (d->reload.running && now > due && now - due > d->reload.late_max_us)
		d->reload.late_max_us = now - due;
	if (due != d->overrun_tick_us) {
		d->tick_overruns += sched_overruns(due, d->run.period_us, now);
		d->overrun_tick_us = due;
	}
	suspd_clock_offset(d);
	suspd_can_housekeeping(d, now);
	suspd_step(d, step_us, RUNNER_CAUSE_TICK);
	if (d->watchdog_us && now - d->last_watchdog_us >= d->watchdog_us / 4) {
		(void)notify_watchdog();
		d->last_watchdog_us = now;
	}
	if (suspd_conf(d)->state_save_period_s && now >= d->next_save_us) {
		d->next_save_us = now + suspd_conf(d)->state_save_period_s * 1000000ull;
		suspd_state_save(d, now);
	}
	/* after the tick's command: the next one is a period away */
	suspd_state_save_dtc(d, now);
}

/* The timer expired: what is due runs, in a fixed order. The core's deadline is always before
 * the tick (sched_deadline_us() drops one the tick covers), so a wake late enough for both runs
 * them in time order, as the expirations of separate timers would come; suspctl replay models
 * the same order. */
static void suspd_on_timer(struct suspd *d, uint64_t now)
{
	/* frames wait unread: judge the inputs as of the newest one read (suspd_can_on_readable) */
	uint64_t step_us = d->rx_backlog && d->rx_seen_us < now ? d->rx_seen_us : now;
	uint64_t exp;

	if (read(d->timer.fd, &exp, sizeof(exp)) < 0)
		return;
	d->wake_armed_us = 0; /* expired: armed again at the end of this wake */
	if (sched_due(runner_deadline_us(&d->run), now))
		suspd_step(d, step_us, RUNNER_CAUSE_DEADLINE);
	if (sched_due(runner_next_tick_us(&d->run), now))
		suspd_on_tick(d, now, step_us);
	if (sched_due(d->reopen_us, now))
		suspd_can_on_reopen(d, now);
	if (sched_due(busstate_next_us(&d->bus), now))
		suspd_can_on_restart(d, now);
	if (sched_due(d->reload.start_at_us, now))
		suspd_reload_on_settled(d);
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
			suspd_reload(d, clock_now_us());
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
		 * once, in suspd_can_on_readable(), which also tells whether frames still wait. Read
		 * whether or not this wake reported the socket: a loop held up between epoll_wait()
		 * and the clock read (preempted, stopped) would step at a clock later than frames
		 * that came meanwhile and wait unread, and judge their inputs timed out. An empty
		 * queue costs one system call. */
		d->rx_backlog = false;
		if (d->can_up)
			suspd_can_on_readable(d, &now);
		for (int i = 0; i < n; i++) {
			struct suspd_src *s = evs[i].data.ptr;

			switch (s->kind) {
			case SUSPD_SRC_CAN:
				break;
			case SUSPD_SRC_TIMER:
				suspd_on_timer(d, now);
				break;
			case SUSPD_SRC_SIGNAL:
				suspd_on_signal(d);
				break;
			case SUSPD_SRC_RELOAD:
				suspd_reload_on_done(d);
				break;
			case SUSPD_SRC_SAVE:
				suspd_state_on_written(d, now);
				break;
			}
		}
		/* steps, a lost interface and a reload all move the next wake */
		(void)suspd_arm_wake(d);
	}
	return 0;
}

/* SIGTERM: the damper gets the safe setting before we go. */
static void suspd_send_safe(struct suspd *d)
{
	struct map_tx_frame f;
	uint8_t mode = d->run.have_out ? d->run.out.mode_sel : suspd_conf(d)->ctl.default_mode;

	if (map_build_safe_command(suspd_bind(d), mode, &f) == 0 &&
	    suspd_can_send(d, CONF_FRAME_COMMAND, &f, clock_now_us()) == 0)
		d->run.cnt.tx_frames++;
}

/* ---- start-up ----------------------------------------------------------------------------- */

static int suspd_parse_args(int argc, char **argv, const char **ret_conf, const char **ret_if,
			    bool *ret_check, bool *ret_verbose, bool *ret_print)
{
	static const struct option longopts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "interface", required_argument, NULL, 'i' },
		{ "check", no_argument, NULL, 'n' },
		{ "verbose", no_argument, NULL, 'v' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ "print", no_argument, NULL, 'p' },
		{ NULL, 0, NULL, 0 },
	};
	int c;

	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, ":c:i:nvhp", longopts, NULL)) != -1) {
		switch (c) {
		case 'p':
			*ret_print = true;
			break;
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
		case 'V':
			printf("suspd %s\n", version_string());
			return 1;
		case ':':
			fprintf(stderr,
				"suspd: option '%s' needs an argument\n(see 'suspd --help')\n",
				argv[optind - 1]);
			return -EINVAL;
		default:
			fprintf(stderr, "suspd: unknown option '%s'\n(see 'suspd --help')\n",
				argv[optind - 1]);
			return -EINVAL;
		}
	}
	if (optind < argc) {
		fprintf(stderr, "suspd: unexpected argument '%s'\n(see 'suspd --help')\n",
			argv[optind]);
		return -EINVAL;
	}
	if (!*ret_conf) {
		fprintf(stderr, "suspd: a configuration file is required (-c FILE)\n"
				"(see 'suspd --help')\n");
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
	d->timer.kind = SUSPD_SRC_TIMER;
	d->timer.fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	d->epfd = epoll_create1(EPOLL_CLOEXEC);
	if (d->sig.fd < 0 || d->timer.fd < 0 || d->epfd < 0)
		return -errno;
	r = suspd_epoll_add(d, &d->sig);
	if (r == 0)
		r = suspd_epoll_add(d, &d->timer);
	if (r == 0)
		r = suspd_reload_setup(d);
	if (r == 0) {
		d->save_src.kind = SUSPD_SRC_SAVE;
		d->save_src.fd = state_writer_fd(&d->writer);
		r = suspd_epoll_add(d, &d->save_src);
	}
	return r;
}

static void suspd_close_fds(struct suspd *d)
{
	suspd_reload_finish(d);
	suspd_can_close(d);
	if (d->epfd >= 0)
		close(d->epfd);
	if (d->timer.fd >= 0)
		close(d->timer.fd);
	if (d->sig.fd >= 0)
		close(d->sig.fd);
}

int suspd_main(int argc, char **argv)
{
	static struct suspd d;
	static struct conf_errors errs;
	const char *conf_file = NULL, *ifname = NULL;
	bool check_only = false, verbose = false, print = false;
	sigset_t mask;
	uint64_t now;
	int r, save_r;

	/* Block the signals before anything else so none is lost before the signalfd exists. */
	sigemptyset(&mask);
	sigaddset(&mask, SIGTERM);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGHUP);
	sigprocmask(SIG_BLOCK, &mask, NULL);

	/* d and errs are static, so already zero, and suspd_main() runs once per process: no
	 * memset, which would make all of them resident (the reload slot cfg[1] and the error
	 * text stay untouched until a reload or an error needs them). */
	d.epfd = d.timer.fd = d.sig.fd = d.reload.src.fd = -1;
	r = suspd_parse_args(argc, argv, &conf_file, &ifname, &check_only, &verbose, &print);
	if (r > 0)
		return 0;
	if (r < 0 || (print && !check_only)) {
		if (r == 0)
			fprintf(stderr, "suspd: --print goes with -n\n(see 'suspd --help')\n");
		return 2;
	}
	if (print) {
		r = conf_print_file(stdout, conf_file, ifname, &errs);
		if (r < 0) {
			fputs(errs.text, stderr);
			fprintf(stderr, "configuration has %u error%s\n", errs.count,
				errs.count == 1 ? "" : "s");
			return 1;
		}
		return fflush(stdout) == 0 ? 0 : 1;
	}
	log_init("suspd", verbose);
	if (ifname && !cansock_ifname_valid(ifname)) {
		log_err("invalid interface name '%s'", ifname);
		return 2;
	}
	d.conf_file = conf_file;
	d.ifname_override = ifname;

	r = suspd_reload_cfg_load(&d, 0, &errs);
	if (r < 0) {
		fputs(errs.text, stderr);
		if (check_only)
			fprintf(stderr, "configuration has %u error%s\n", errs.count,
				errs.count == 1 ? "" : "s");
		return 1;
	}
	if (check_only) {
		printf("configuration OK\n");
		if (!suspd_conf(&d)->interface[0])
			fprintf(stderr, "note: no CAN interface is set: the daemon needs -i IFACE, "
					"suspd@IFACE.service or 'interface' in a drop-in\n");
		map_free(suspd_bind(&d));
		return 0;
	}
	if (!suspd_conf(&d)->interface[0]) {
		log_err("%s: no CAN interface: set 'interface = \"can0\";' in a drop-in "
			"(%s.d/10-interface.conf), run suspd -i IFACE, or start "
			"suspd@IFACE.service",
			conf_file, conf_file);
		map_free(suspd_bind(&d));
		return 1;
	}
	busstate_init(&d.bus, suspd_conf(&d)->can_restart_on_bus_off,
		      suspd_conf(&d)->can_restart_delay_us);
	r = suspd_state_setup(&d);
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
	if ((r == -ENODEV || r == -ENETDOWN) && suspd_conf(&d)->can_wait_at_start) {
		/* As when it goes away at run time: fail-safe, READY, reopened on the retry grid;
		 * the safe setting goes out as soon as it is up. */
		log_warn("CAN interface '%s' %s at start: fail-safe, waiting for it (retry every "
			 "%u ms)",
			 suspd_conf(&d)->interface, r == -ENODEV ? "does not exist" : "is down",
			 suspd_conf(&d)->can_reopen_us / 1000u);
		d.reopen_us = clock_now_us() + suspd_conf(&d)->can_reopen_us;
	} else if (r == -ENODEV) {
		log_err("CAN interface '%s' does not exist (can.wait_at_start = false)",
			suspd_conf(&d)->interface);
		goto out_fail;
	} else if (r == -ENETDOWN) {
		log_err("CAN interface '%s' is down (can.wait_at_start = false)",
			suspd_conf(&d)->interface);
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
	if (suspd_reload_core_init(&d, now, false) < 0) {
		log_err("control core refused the parameters");
		goto out_fail;
	}
	suspd_state_load(&d, now);
	d.starts++;
	d.start_us = now;
	suspd_clock_offset(&d);
	d.next_save_us = now + suspd_conf(&d)->state_save_period_s * 1000000ull;
	r = suspd_arm_wake(&d);
	if (r < 0) {
		log_err("cannot arm the timer: %s", strerror(-r));
		goto out_fail;
	}
	d.watchdog_us = notify_init();
	d.last_watchdog_us = now;
	log_info("suspd %s running on '%s': %u input messages, command every %u us, DBC '%s'",
		 version_string(), suspd_conf(&d)->interface, suspd_bind(&d)->n_rx,
		 (unsigned)d.run.period_us, suspd_conf(&d)->dbc_path);
	(void)notify_ready();
	suspd_set_status(&d, "suspd %s %s %s", version_string(),
			 d.can_up ? "starting on" : "waiting for", suspd_conf(&d)->interface);

	r = suspd_loop(&d);
	suspd_log_events(&d, clock_now_us(), true);
	suspd_send_safe(&d);
	(void)notify_stopping();
	save_r = suspd_state_save_final(&d, clock_now_us());
	log_info("stopped: rx %llu frames, ignored %llu, kernel drops %llu, controller overflows "
		 "%llu, tx %llu, tx dropped %llu, steps %llu, tick overruns %llu",
		 (unsigned long long)d.run.cnt.rx_frames, (unsigned long long)d.run.cnt.rx_ignored,
		 (unsigned long long)d.run.cnt.rx_kernel_drops,
		 (unsigned long long)d.run.cnt.rx_ctrl_overflows,
		 (unsigned long long)d.run.cnt.tx_frames, (unsigned long long)d.run.cnt.tx_dropped,
		 (unsigned long long)d.run.cnt.steps, (unsigned long long)d.tick_overruns);
	suspd_close_fds(&d);
	map_free(suspd_bind(&d));
	free(d.adv_buf);
	free(d.file_buf);
	/* a stop that lost the state is not a clean one (systemd shows the unit failed) */
	return r < 0 || save_r < 0 ? 1 : 0;

out_fail:
	state_writer_close(&d.writer);
	suspd_close_fds(&d);
	map_free(suspd_bind(&d));
	free(d.adv_buf);
	free(d.file_buf);
	return 1;
}
