/* SPDX-License-Identifier: MIT */
/*
 * stroke_drive: the vehicle's side of the bus for the latency and memory benchmarks. Sends the
 * frames of dbc/suspension.dbc (E2E where the matrix says so, built by the simulator's
 * sim_frames) at their GenMsgCycleTime for a fixed wall-clock time: one wake per 2 ms, the
 * frames of a wake in one sendmmsg with the front stroke frame (0x100) last, so that it is the
 * frame the daemon's step answers. Every TOGGLE-th wake the front travel jumps between a
 * normal travel (55 mm, below the bottom-out exit of 80 %) and a deep one (64 mm, above the
 * bottom-out entry of 90 %): with bottom_out.hold_ms = 0 each jump changes the overlay set, so
 * the core asks for the command at once (send_now) and a command frame follows that stroke
 * frame. Speed is 20 km/h, the other sensors carry small variations (no stuck-at fault).
 * Measures nothing itself; prints what it sent on stderr. Not part of the daemon.
 */
#include <linux/can.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dbc/dbc.h"
#include "shell/cansock.h"
#include "shell/clock.h"
#include "sim/sim_cli.h"
#include "sim/sim_frames.h"
#include "sim/sim_kv.h"

#define WAKE_US	 2000u
#define BATCH	 CANSOCK_BATCH_MAX
#define FRONT_ID 0x100u

static void sensors_at(struct sim_sensors *s, uint64_t t_us, bool deep)
{
	double t = (double)t_us * 1e-6;

	s->now_us = t_us;
	s->travel_mm[0] = deep ? 64.0 : 55.0;
	s->stroke_mm[0] = s->travel_mm[0];
	s->stroke_mm[1] = 11.0 + sin(2 * M_PI * 1.3 * t);
	s->travel_mm[1] = 2.0 * s->stroke_mm[1];
	s->speed_kph = 20.0 + 0.5 * sin(2 * M_PI * 0.7 * t);
	s->accel_long_m_per_s2 = 0.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		s->accel_vert_m_per_s2[i] = 0.3 * sin(2 * M_PI * (2.0 + i) * t);
		s->temp_c[i] = 30.0;
		s->damper_act[i] = (struct sim_damper_setting){ 0.5, 0.5, 0.5 };
	}
	s->brake = false;
}

/* The frames due at t, the front stroke frame last. Returns how many were sent. */
static unsigned int send_wake(int fd, struct sim_frames *fr, const struct sim_sensors *s)
{
	struct canfd_frame cf[BATCH];
	uint8_t data[DBC_MAX_FRAME_BYTES];
	unsigned int n = 0;
	int front = -1;
	uint32_t id;
	size_t len;
	int sent;

	while (n < BATCH && sim_frames_next(fr, s, s->now_us, data, &id, &len) >= 0) {
		memset(&cf[n], 0, sizeof(cf[n]));
		cf[n].can_id = id;
		cf[n].len = (uint8_t)(len > CAN_MAX_DLEN ? CAN_MAX_DLEN : len);
		memcpy(cf[n].data, data, cf[n].len);
		if (id == FRONT_ID)
			front = (int)n;
		n++;
	}
	if (front >= 0 && front != (int)n - 1) {
		struct canfd_frame tmp = cf[front];

		memmove(&cf[front], &cf[front + 1], (n - 1 - (unsigned int)front) * sizeof(cf[0]));
		cf[n - 1] = tmp;
	}
	if (n == 0)
		return 0;
	sent = cansock_send_batch(fd, cf, n, false);
	return sent < 0 ? 0 : (unsigned int)sent;
}

int main(int argc, char **argv)
{
	struct sim_frames fr;
	struct sim_sensors s;
	struct sim_err err;
	struct can_filter none = { 0 };
	struct dbc_db *db;
	unsigned long toggle, wakes = 0, frames = 0, late = 0;
	uint64_t t0, end, next;
	bool deep = false;
	double secs;
	int fd, rc;

	if (argc != 5) {
		fprintf(stderr, "usage: stroke_drive IFACE DBC SECONDS TOGGLE\n"
				"  TOGGLE: the front travel jumps every TOGGLE wakes of 2 ms "
				"(0 = never)\n");
		return 2;
	}
	secs = strtod(argv[3], NULL);
	toggle = strtoul(argv[4], NULL, 10);
	if (sim_cli_load_dbc("stroke_drive", argv[2], &db) < 0)
		return 1;
	memset(&err, 0, sizeof(err));
	if (sim_frames_init(&fr, db, &err) < 0) {
		fprintf(stderr, "stroke_drive: %s\n", err.msg);
		return 1;
	}
	/* Send only: a filter list of none receives nothing. */
	rc = cansock_open(argv[1], &(struct cansock_opts){ .filters = &none, .n_filters = 0 }, &fd);
	if (rc < 0) {
		fprintf(stderr, "stroke_drive: %s: %s\n", argv[1], strerror(-rc));
		return 1;
	}
	memset(&s, 0, sizeof(s));
	t0 = clock_now_us();
	end = t0 + (uint64_t)(secs * 1e6);
	for (next = t0; next < end; next += WAKE_US) {
		struct timespec ts = { .tv_sec = (time_t)(next / 1000000u),
				       .tv_nsec = (long)(next % 1000000u) * 1000 };
		uint64_t now;

		clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
		now = clock_now_us();
		if (now > next + WAKE_US / 4) {
			/* Late (a loaded guest): start again from now, never catch up in a burst
			 * (two stroke frames close together would read as an implausible rate). */
			late++;
			next = now;
		}
		if (toggle && wakes % toggle == 0)
			deep = !deep;
		sensors_at(&s, next - t0, deep);
		frames += send_wake(fd, &fr, &s);
		wakes++;
	}
	rc = 0;
	fprintf(stderr, "stroke_drive: %lu wakes, %lu frames sent, %lu wakes late by > 0.5 ms\n",
		wakes, frames, late);
	close(fd);
	dbc_free(db);
	return rc;
}
