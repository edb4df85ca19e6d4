/* SPDX-License-Identifier: MIT */
/*
 * bench_frames: the daemon's per-frame work in one process, without the bus. Loads the shipped
 * configuration and DBC exactly as suspd does (conf_load_all, ctl_init), builds 3 s of
 * the vehicle's frames in memory with the simulator's sim_frames (every message of
 * dbc/suspension.dbc at its GenMsgCycleTime, E2E-protected where configured; 3 s makes every
 * protected message a multiple of 15 frames, so the replay never breaks an E2E counter
 * sequence), then replays them with time advancing through the daemon's own schedule,
 * map/runner: each frame goes through runner_frame (map_rx_find, map_rx_apply: decode, E2E
 * check), a stroke frame steps the core at once (runner_step: ctl_step, map_build_command when
 * the core says a command is due, status, counters and advice at their cycles, the advisory
 * feed), the 10 ms tick and the deadlines between ticks step it at their times. The frames the
 * runner sends are counted, not sent. Prints
 * frames per second on one core (best and median of 5 timed runs: the machine is shared) and
 * the heap use across the timed runs (mallinfo2: must not change).
 *
 * "bench_frames --count N" processes exactly N frames and prints only the counts, for
 * tests/bench/cpu.sh to run under callgrind. Prints figures; never fails on speed.
 */
#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adv/adv.h"
#include "core/ctl.h"
#include "dbc/dbc.h"
#include "map/map.h"
#include "shell/conf_load.h"
#include "map/runner.h"
#include "sim/sim_frames.h"

#define CONF_PATH  "config/suspd.conf"
#define SPAN_US	   3000000u /* one pass of the recorded frames */
#define MAX_FRAMES 8192
#define RUNS	   5

struct rec_frame {
	uint64_t t_us;
	uint32_t id;
	uint8_t len;
	uint8_t data[DBC_MAX_FRAME_BYTES];
};

struct bench {
	struct conf conf;
	struct map map;
	struct conf_errors errs;
	struct adv_state adv;
	struct runner run;
	struct rec_frame fr[MAX_FRAMES];
	size_t n_fr;
	uint64_t base_us;
	unsigned long cmds, sent; /* commands, all frames the runner sent */
};

static uint64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void sensors_at(struct sim_sensors *s, uint64_t t_us)
{
	double t = (double)t_us * 1e-6;

	memset(s, 0, sizeof(*s));
	s->now_us = t_us;
	s->travel_mm[0] = 30.0 + 12.0 * sin(2 * M_PI * 1.7 * t) + 2.0 * sin(2 * M_PI * 11.0 * t);
	s->stroke_mm[0] = s->travel_mm[0];
	s->stroke_mm[1] = 12.0 + 5.0 * sin(2 * M_PI * 1.3 * t) + 1.0 * sin(2 * M_PI * 13.0 * t);
	s->travel_mm[1] = 2.0 * s->stroke_mm[1];
	s->speed_kph = 25.0 + 2.0 * sin(2 * M_PI * 0.4 * t);
	s->accel_long_m_per_s2 = -0.5 * sin(2 * M_PI * 0.4 * t);
	for (int i = 0; i < SIM_AXLES; i++) {
		s->accel_vert_m_per_s2[i] = 0.8 * sin(2 * M_PI * (2.0 + i) * t);
		s->temp_c[i] = 45.0;
		s->damper_act[i] = (struct sim_damper_setting){ 0.3, 0.3, 0.3 };
	}
	s->brake = fmod(t, 1.5) > 1.2;
}

static int record(struct bench *b)
{
	struct sim_frames sf;
	struct sim_sensors s;
	struct sim_err err;
	uint8_t data[DBC_MAX_FRAME_BYTES];
	uint32_t id;
	size_t len;

	memset(&err, 0, sizeof(err));
	if (sim_frames_init(&sf, b->map.db, &err) < 0) {
		fprintf(stderr, "bench_frames: sim_frames_init: %s\n", err.msg);
		return -1;
	}
	for (uint64_t t = 0; t < SPAN_US; t += 1000) {
		sensors_at(&s, t);
		while (sim_frames_next(&sf, &s, t, data, &id, &len) >= 0) {
			struct rec_frame *f = &b->fr[b->n_fr];

			if (b->n_fr == MAX_FRAMES || len > sizeof(f->data))
				return -1;
			f->t_us = t;
			f->id = id;
			f->len = (uint8_t)len;
			memcpy(f->data, data, len);
			b->n_fr++;
		}
	}
	return 0;
}

/* runner_send_fn: counts (the payload is built; nothing goes to a socket). */
static int count_sent(void *ctx, enum conf_frame kind, const struct map_tx_frame *f,
		      uint64_t now_us)
{
	struct bench *b = ctx;

	(void)f;
	(void)now_us;
	b->sent++;
	b->cmds += kind == CONF_FRAME_COMMAND;
	return 0;
}

/* The timer wakes (deadline first on a tie) that came before a frame at t, as suspd's timer
 * would; one due at t itself comes after the frame (as suspctl replay orders them). */
static void timers(struct bench *b, uint64_t t)
{
	for (;;) {
		uint64_t dl = runner_deadline_us(&b->run), tick = runner_next_tick_us(&b->run);
		bool deadline = dl && dl <= tick;
		uint64_t at = deadline ? dl : tick;

		if (at >= t)
			return;
		(void)runner_step(&b->run, at, CTL_BUS_OK,
				  deadline ? RUNNER_CAUSE_DEADLINE : RUNNER_CAUSE_TICK);
	}
}

/* Frames n of the endless replay, from frame number `first`. */
static void replay(struct bench *b, unsigned long first, unsigned long n)
{
	for (unsigned long k = first; k < first + n; k++) {
		const struct rec_frame *f = &b->fr[k % b->n_fr];
		uint64_t t = b->base_us + (k / b->n_fr) * (uint64_t)SPAN_US + f->t_us;
		struct runner_frame rf = { .id = f->id, .data = f->data, .len = f->len };

		timers(b, t);
		if (runner_frame(&b->run, &rf, t, t) == RUNNER_RX_STROKE)
			(void)runner_step(&b->run, t, CTL_BUS_OK, RUNNER_CAUSE_STROKE);
		runner_answer_pending(&b->run, t); /* one frame a wake, as suspd after a batch */
	}
}

static int setup(struct bench *b)
{
	int r = conf_load_all(CONF_PATH, NULL, &b->conf, &b->map, &b->errs);

	if (r < 0) {
		fprintf(stderr, "bench_frames: %s: %s", CONF_PATH, b->errs.text);
		return -1;
	}
	struct adv_params ap = adv_params_default();

	b->base_us = 1000000;
	if (adv_init(&b->adv, &ap) < 0 ||
	    runner_init(&b->run, &b->conf, &b->map, &b->adv, count_sent, b, b->base_us) < 0 ||
	    record(b) < 0) {
		fprintf(stderr, "bench_frames: set-up failed\n");
		return -1;
	}
	return 0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

static int timed(struct bench *b)
{
	unsigned long per_run = 40 * b->n_fr, pos = 0;
	double fps[RUNS];
	struct mallinfo2 m0, m1;
	uint64_t t0;

	replay(b, pos, 2 * b->n_fr); /* warm-up: filters, recovery holds */
	pos += 2 * b->n_fr;
	if (b->run.out.fs_state != CTL_FS_OK) {
		fprintf(stderr,
			"bench_frames: the core is not in normal operation (%s, faults 0x%x)\n",
			ctl_fs_state_name(b->run.out.fs_state), (unsigned)b->run.out.fault);
		return 1;
	}
	b->cmds = b->sent = 0;
	memset(&b->run.cnt, 0, sizeof(b->run.cnt));
	m0 = mallinfo2();
	for (int r = 0; r < RUNS; r++) {
		t0 = now_ns();
		replay(b, pos, per_run);
		fps[r] = (double)per_run / ((double)(now_ns() - t0) * 1e-9);
		pos += per_run;
	}
	m1 = mallinfo2();
	qsort(fps, RUNS, sizeof(fps[0]), cmp_double);
	printf("frames through map/runner (map_rx_apply -> ctl_step on stroke frames, the 10 ms "
	       "tick and deadlines -> map_build_* and the advisory feed), shipped config, "
	       "%zu-frame recording replayed:\n",
	       b->n_fr);
	printf("  %.0f frames/s best, %.0f frames/s median of %d runs of %lu frames (one core; "
	       "%.0f ns/frame best)\n",
	       fps[RUNS - 1], fps[RUNS / 2], RUNS, per_run, 1e9 / fps[RUNS - 1]);
	printf("  per run: %llu steps, %lu commands encoded (%lu frames built in all), %llu frames "
	       "ignored; core state %s, faults 0x%x, reason 0x%x\n",
	       (unsigned long long)b->run.cnt.steps / RUNS, b->cmds / RUNS, b->sent / RUNS,
	       (unsigned long long)b->run.cnt.rx_ignored / RUNS,
	       ctl_fs_state_name(b->run.out.fs_state), (unsigned)b->run.out.fault,
	       (unsigned)b->run.out.reason);
	printf("  heap across the timed runs (mallinfo2): in-use delta %ld bytes, mmap blocks "
	       "delta %ld\n",
	       (long)m1.uordblks - (long)m0.uordblks, (long)m1.hblks - (long)m0.hblks);
	return 0;
}

int main(int argc, char **argv)
{
	static struct bench b;
	int rc;

	if (setup(&b) < 0)
		return 1;
	if (argc == 3 && strcmp(argv[1], "--count") == 0) {
		unsigned long n = strtoul(argv[2], NULL, 10);

		replay(&b, 0, n);
		printf("frames %lu steps %llu commands %lu ignored %llu fs %s\n", n,
		       (unsigned long long)b.run.cnt.steps, b.cmds,
		       (unsigned long long)b.run.cnt.rx_ignored,
		       ctl_fs_state_name(b.run.out.fs_state));
		rc = 0;
	} else if (argc == 1) {
		rc = timed(&b);
	} else {
		fprintf(stderr, "usage: bench_frames [--count N]\n");
		rc = 2;
	}
	map_free(&b.map);
	return rc;
}
