/* SPDX-License-Identifier: MIT */
/*
 * bench_frames: the daemon's per-frame work in one process, without the bus. Loads the shipped
 * configuration and DBC exactly as suspd does (conf_load, bind_load, ctl_init), builds 3 s of
 * the vehicle's frames in memory with the simulator's sim_frames (every message of
 * dbc/suspension.dbc at its GenMsgCycleTime, E2E-protected where configured; 3 s makes every
 * protected message a multiple of 15 frames, so the replay never breaks an E2E counter
 * sequence), then replays them with time advancing: each frame goes through bind_rx_find and
 * bind_rx_apply (decode, E2E check), a stroke frame runs ctl_step and, when the core says a
 * command is due, bind_build_command encodes it; the 10 ms tick steps as in the daemon. Prints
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

#include "core/ctl.h"
#include "dbc/dbc.h"
#include "shell/bind.h"
#include "shell/conf.h"
#include "sim/sim_frames.h"

#define CONF_PATH  "config/suspd.conf"
#define SPAN_US	   3000000u /* one pass of the recorded frames */
#define TICK_US	   10000u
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
	struct bind bind;
	struct conf_errors errs;
	struct ctl_state st;
	struct ctl_inputs in;
	struct ctl_output out;
	struct rec_frame fr[MAX_FRAMES];
	size_t n_fr;
	uint64_t base_us, next_tick_us;
	unsigned long steps, cmds, ignored;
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
	if (sim_frames_init(&sf, b->bind.db, &err) < 0) {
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

static void step(struct bench *b, uint64_t t)
{
	uint8_t data[DBC_MAX_FRAME_BYTES];

	if (ctl_step(&b->st, &b->in, t, &b->out) < 0)
		return;
	ctl_inputs_clear(&b->in);
	b->steps++;
	if (b->out.cmd_due && bind_build_command(&b->bind, &b->out, data) > 0)
		b->cmds++;
}

/* Frames n of the endless replay, from frame number `first`. */
static void replay(struct bench *b, unsigned long first, unsigned long n)
{
	for (unsigned long k = first; k < first + n; k++) {
		const struct rec_frame *f = &b->fr[k % b->n_fr];
		uint64_t t = b->base_us + (k / b->n_fr) * (uint64_t)SPAN_US + f->t_us;
		struct bind_svc svc = { .seen = false };
		struct bind_rx_msg *rm;
		uint32_t overflow = 0;

		while (b->next_tick_us <= t) {
			step(b, b->next_tick_us);
			b->next_tick_us += TICK_US;
		}
		rm = bind_rx_find(&b->bind, f->id, false);
		if (!rm || bind_rx_apply(rm, f->data, f->len, t, &b->in, &svc, &overflow) < 0) {
			b->ignored++;
			continue;
		}
		if (rm->has_stroke)
			step(b, t);
	}
}

static int setup(struct bench *b)
{
	int r = conf_load(CONF_PATH, &b->conf, &b->errs);

	if (r == 0)
		r = bind_load(&b->conf, &b->bind, &b->errs);
	if (r < 0) {
		fprintf(stderr, "bench_frames: %s: %s", CONF_PATH, b->errs.text);
		return -1;
	}
	if (ctl_init(&b->st, &b->conf.ctl) < 0 || record(b) < 0) {
		fprintf(stderr, "bench_frames: set-up failed\n");
		return -1;
	}
	ctl_inputs_clear(&b->in);
	b->base_us = 1000000;
	b->next_tick_us = b->base_us + TICK_US;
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
	if (b->out.fs_state != CTL_FS_OK) {
		fprintf(stderr,
			"bench_frames: the core is not in normal operation (%s, faults 0x%x)\n",
			ctl_fs_state_name(b->out.fs_state), (unsigned)b->out.fault);
		return 1;
	}
	b->steps = b->cmds = b->ignored = 0;
	m0 = mallinfo2();
	for (int r = 0; r < RUNS; r++) {
		t0 = now_ns();
		replay(b, pos, per_run);
		fps[r] = (double)per_run / ((double)(now_ns() - t0) * 1e-9);
		pos += per_run;
	}
	m1 = mallinfo2();
	qsort(fps, RUNS, sizeof(fps[0]), cmp_double);
	printf("frames through bind_rx_apply -> ctl_step (stroke frames, 10 ms tick) -> "
	       "bind_build_command, shipped config, %zu-frame recording replayed:\n",
	       b->n_fr);
	printf("  %.0f frames/s best, %.0f frames/s median of %d runs of %lu frames (one core; "
	       "%.0f ns/frame best)\n",
	       fps[RUNS - 1], fps[RUNS / 2], RUNS, per_run, 1e9 / fps[RUNS - 1]);
	printf("  per run: %lu steps, %lu commands encoded, %lu frames ignored; core state %s, "
	       "faults 0x%x, reason 0x%x\n",
	       b->steps / RUNS, b->cmds / RUNS, b->ignored / RUNS,
	       ctl_fs_state_name(b->out.fs_state), (unsigned)b->out.fault, (unsigned)b->out.reason);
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
		printf("frames %lu steps %lu commands %lu ignored %lu fs %s\n", n, b.steps, b.cmds,
		       b.ignored, ctl_fs_state_name(b.out.fs_state));
		rc = 0;
	} else if (argc == 1) {
		rc = timed(&b);
	} else {
		fprintf(stderr, "usage: bench_frames [--count N]\n");
		rc = 2;
	}
	bind_free(&b.bind);
	return rc;
}
