/* SPDX-License-Identifier: MIT */
/*
 * suspd_internal: the daemon's state, shared by its files (suspd.c the start-up and the loop,
 * suspd_can.c the CAN socket, suspd_reload.c the configuration, suspd_state.c the state file).
 * Not for use outside daemon/shell/suspd*.c.
 */
#ifndef SUSPD_SUSPD_INTERNAL_H
#define SUSPD_SUSPD_INTERNAL_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adv/adv.h"
#include "core/dtc.h"
#include "map/busstate.h"
#include "map/conf.h"
#include "map/map.h"
#include "map/evlog.h"
#include "map/runner.h"
#include "map/sched.h"
#include "shell/cansock.h"
#include "shell/conf_load.h"
#include "shell/state_writer.h"

enum suspd_src_kind {
	SUSPD_SRC_CAN,
	SUSPD_SRC_TIMER,
	SUSPD_SRC_SIGNAL,
	SUSPD_SRC_RELOAD,
	SUSPD_SRC_SAVE,
};

struct suspd_src {
	enum suspd_src_kind kind;
	int fd;
};

/* Everything a reload replaces. core is the new configuration's core as ctl_init() makes it,
 * built by the reload's worker (core_err its result) so that the swap only copies it. */
struct suspd_cfg {
	struct conf conf;
	struct map map;
	struct ctl_state core;
	int core_err;
};

/* A reload in progress (suspd_reload.c): the worker fills cfg[slot] and errs, sets result and
 * end_us, then writes src.fd; the loop reads none of them before it has joined the worker. */
struct suspd_reload_job {
	struct suspd_src src; /* an eventfd: readable when the worker is done */
	pthread_t thread;
	bool running;
	bool again;		  /* SIGHUP during the load: load once more after it */
	uint64_t start_at_us;	  /* a SIGHUP came: the load starts then, 0 for none */
	unsigned int n_coalesced; /* further SIGHUPs before start_at_us */
	unsigned int slot;	  /* the spare slot being filled */
	int result;		  /* suspd_reload_cfg_load()'s */
	uint64_t start_us, end_us;
	uint64_t late_max_us; /* the loop's largest tick lateness during the load */
	struct conf_errors errs;
};

struct suspd {
	struct suspd_cfg cfg[2];
	unsigned int cur;
	const char *conf_file;
	const char *ifname_override;
	int epfd;
	struct suspd_src can, timer, sig; /* timer: the one wake-up, armed by suspd_arm_wake() */
	bool can_up;
	bool tx_blocked; /* last send found the queue full: logged once per transition */
	uint32_t drops_last;
	bool have_drops;
	uint64_t ovf_logged_us, ovf_logged_n; /* the last controller-overflow log line */
	int64_t real_off_us;	      /* CLOCK_REALTIME - CLOCK_MONOTONIC (suspd_clock_offset) */
	struct sched_offset real_off; /* the readings it is the smallest of */
	uint64_t wake_armed_us;	      /* the time the timer is armed at, 0 when it must be armed */
	uint64_t reopen_us;	      /* the next attempt to reopen a lost interface, 0 for none */

	struct runner run;  /* the core and the schedule */
	struct evlog evlog; /* what of the core's transitions the log tells (map/evlog) */
	struct suspd_reload_job reload;

	struct busstate bus; /* bus health as a level for the core, and the restart time */
	bool restart_failed_logged;

	struct adv_state adv;
	bool adv_on;

	uint64_t next_save_us;
	uint64_t tick_overruns;
	uint64_t overrun_tick_us; /* the due tick whose overruns were counted */
	/* The core's time (suspd_step): never behind its last step. A frame is stepped at its
	 * receive time, and while frames wait that one wake's budget did not read (rx_backlog),
	 * the timers step at the newest receive time read (rx_seen_us), not the wall clock: the
	 * loop's own lateness must not make inputs that did arrive look timed out. */
	uint64_t last_step_us;
	uint64_t rx_seen_us;
	bool rx_backlog;

	/* Persisted across restarts (plus what the core counted since its last init). */
	double odo_base_m;
	uint64_t starts;
	uint64_t run_base_s;
	uint64_t start_us;
	uint8_t *adv_buf;
	size_t adv_len;
	uint8_t *file_buf;
	size_t file_cap;
	struct state_writer writer; /* the saves' write and fsyncs, off the loop */
	struct suspd_src save_src;  /* writer's eventfd: a save finished */
	bool save_pending;	    /* a save was asked for while one was being written */
	size_t save_len;	    /* bytes of the save being written */
	int save_err;		    /* the last save's result: 0 or -errno */
	uint64_t save_fails;	    /* failed saves since the last good one */

	/* The fault memory: saved with the state whenever it changed, at most once a second
	 * (SUSPD_DTC_SAVE_US), besides the periodic and the final save. */
	struct dtc_state dtc;
	uint8_t *dtc_buf;
	size_t dtc_len;
	uint64_t dtc_save_after_us; /* no fault-memory save before this time */

	uint64_t watchdog_us;
	uint64_t last_watchdog_us;
	char status[256];
	bool status_valid;
	uint8_t st_mode, st_sel, st_fs;
	uint32_t st_fault;
	bool st_up;
	bool stop;
};

static inline struct conf *suspd_conf(struct suspd *d)
{
	return &d->cfg[d->cur].conf;
}

static inline struct map *suspd_bind(struct suspd *d)
{
	return &d->cfg[d->cur].map;
}

/* suspd.c */
int suspd_epoll_add(struct suspd *d, struct suspd_src *src);
void suspd_set_status(struct suspd *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void suspd_step(struct suspd *d, uint64_t now, enum runner_cause cause);
void suspd_log_events(struct suspd *d, uint64_t now, bool force);

/* suspd_can.c */
int suspd_can_open(struct suspd *d);
void suspd_can_close(struct suspd *d);
/* The open socket takes the current binding's receive filter (a reload on the same interface:
 * the frames queued meanwhile are kept). 0, or -errno (the caller reopens). */
int suspd_can_refilter(struct suspd *d);
void suspd_can_lost(struct suspd *d, int err);
void suspd_can_on_reopen(struct suspd *d, uint64_t now);
void suspd_can_on_restart(struct suspd *d, uint64_t now);
int suspd_can_send(void *ctx, enum conf_frame kind, const struct map_tx_frame *f, uint64_t now_us);
uint8_t suspd_can_bus_level(const struct suspd *d);
void suspd_can_housekeeping(struct suspd *d, uint64_t now);
void suspd_can_on_readable(struct suspd *d, uint64_t *now_io);

/* suspd_reload.c */
int suspd_reload_cfg_load(struct suspd *d, unsigned int slot, struct conf_errors *errs);
int suspd_reload_core_init(struct suspd *d, uint64_t now, bool reload);
/* SIGHUP at now: the load starts SUSPD_RELOAD_SETTLE_US after the first signal of a burst
 * (suspd_reload_on_settled); during a load, marks one more after it. */
void suspd_reload(struct suspd *d, uint64_t now);
/* The settle time of a burst is over (reload.start_at_us came): starts the load. */
void suspd_reload_on_settled(struct suspd *d);
/* The eventfd for the worker's end; 0 or -errno. */
int suspd_reload_setup(struct suspd *d);
/* The worker is done: joins it and swaps in the new configuration or logs why not. */
void suspd_reload_on_done(struct suspd *d);
/* At exit: waits for a load in progress and frees what it built; closes the eventfd. */
void suspd_reload_finish(struct suspd *d);

/* suspd_state.c */
#define SUSPD_DTC_SAVE_US 1000000u
/* Encodes the state and hands it to the writer thread (or marks it pending while one write is
 * in progress). */
void suspd_state_save(struct suspd *d, uint64_t now);
/* The writer's eventfd is readable: the save's result, logged on a change, and a pending one. */
void suspd_state_on_written(struct suspd *d, uint64_t now);
/* At stop: waits for the writer, stops it, and saves in the caller. Returns 0 or -errno. */
int suspd_state_save_final(struct suspd *d, uint64_t now);
void suspd_state_load(struct suspd *d, uint64_t now);
void suspd_state_save_dtc(struct suspd *d, uint64_t now);
int suspd_state_setup(struct suspd *d);

#endif
