/* SPDX-License-Identifier: MIT */
/*
 * Bus mode (see sim_bus.h): raw CAN socket set-up, wall-clock pacing, frame send and receive
 * around sim_offline_run. Never logs; errors go back as -errno and in struct sim_err.
 */
#include "sim/sim_bus.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include "sim/sim_offline.h"
#include "sim/sim_rng.h"

/* The fastest frames are 2 ms apart: one wake per 2 ms, frames of a wake in one syscall. */
#define TICK_US	  2000
#define RX_BUDGET 64
#define TX_BATCH  16

struct bus {
	int fd, sfd;
	struct sim_frames fr;
	struct sim_sensor_noise noise;
	struct sim_rng rng;
	uint64_t t0_us;
	double factor;
	struct sim_damper_setting cmd[SIM_AXLES];
	int mode;
	struct sim_bus_stats *st;
};

static uint64_t mono_us(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int open_can(const char *iface, uint32_t cmd_id)
{
	struct can_filter filt = { .can_id = cmd_id, .can_mask = CAN_SFF_MASK | CAN_EFF_FLAG };
	struct sockaddr_can addr = { .can_family = AF_CAN };
	struct ifreq ifr;
	int fd, rc;

	if (strlen(iface) >= IFNAMSIZ)
		return -ENAMETOOLONG;
	fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
	if (fd < 0)
		return -errno;
	memset(&ifr, 0, sizeof(ifr));
	memcpy(ifr.ifr_name, iface, strlen(iface));
	if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0)
		goto out_errno;
	addr.can_ifindex = ifr.ifr_ifindex;
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filt, sizeof(filt)) < 0)
		goto out_errno;
	if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0)
		goto out_errno;
	return fd;

out_errno:
	rc = -errno;
	close(fd);
	return rc;
}

static void noisy(struct bus *b, const struct sim_sensors *in, struct sim_sensors *out)
{
	*out = *in;
	for (int i = 0; i < SIM_AXLES; i++) {
		out->travel_mm[i] =
			sim_sensor_read(&b->rng, in->travel_mm[i], b->noise.stroke_mm, 0);
		out->stroke_mm[i] =
			sim_sensor_read(&b->rng, in->stroke_mm[i], b->noise.stroke_mm, 0);
		out->accel_vert_m_per_s2[i] = sim_sensor_read(&b->rng, in->accel_vert_m_per_s2[i],
							      b->noise.accel_m_s2, 0);
	}
	out->speed_kph = sim_sensor_read(&b->rng, in->speed_kph, b->noise.speed_kph, 0);
}

static void send_due(struct bus *b, const struct sim_sensors *s)
{
	struct can_frame cf[TX_BATCH];
	struct mmsghdr msg[TX_BATCH];
	struct iovec iov[TX_BATCH];
	uint8_t data[DBC_MAX_FRAME_BYTES];
	unsigned int n = 0;
	uint32_t id;
	size_t len;
	int sent;

	while (n < TX_BATCH && sim_frames_next(&b->fr, s, s->now_us, data, &id, &len) >= 0) {
		memset(&cf[n], 0, sizeof(cf[n]));
		cf[n].can_id = id;
		cf[n].can_dlc = (uint8_t)(len > CAN_MAX_DLEN ? CAN_MAX_DLEN : len);
		memcpy(cf[n].data, data, cf[n].can_dlc);
		iov[n] = (struct iovec){ .iov_base = &cf[n], .iov_len = CAN_MTU };
		msg[n] = (struct mmsghdr){ .msg_hdr = { .msg_iov = &iov[n], .msg_iovlen = 1 } };
		n++;
	}
	if (n == 0)
		return;
	/* Never block: what a full queue refuses is dropped, as on a busy bus. */
	sent = sendmmsg(b->fd, msg, n, MSG_DONTWAIT);
	if (sent < 0)
		sent = 0;
	b->st->tx_frames += (unsigned int)sent;
	b->st->tx_drops += n - (unsigned int)sent;
}

static void receive(struct bus *b, uint64_t now_us)
{
	struct can_frame cf;

	for (int n = 0; n < RX_BUDGET; n++) {
		ssize_t got = read(b->fd, &cf, sizeof(cf));
		struct sim_damper_setting set[SIM_AXLES];
		int mode;

		if (got < 0)
			return;
		b->st->rx_frames++;
		if (got != CAN_MTU) {
			b->st->rx_bad_size++;
			continue;
		}
		if (sim_frames_rx(&b->fr, cf.can_id & CAN_EFF_MASK, cf.data, cf.can_dlc, now_us,
				  set, &mode) == 1) {
			memcpy(b->cmd, set, sizeof(set));
			b->mode = mode;
			if (!b->st->first_cmd_us)
				b->st->first_cmd_us = now_us ? now_us : 1;
		}
	}
}

static int bus_tick(void *ctx, const struct sim_sensors *s,
		    struct sim_damper_setting ret[SIM_AXLES], int *ret_mode)
{
	struct bus *b = ctx;
	struct signalfd_siginfo si;
	struct sim_sensors ns;
	uint64_t target = b->t0_us + (uint64_t)((double)s->now_us / b->factor), now = mono_us();

	if (now < target) {
		struct timespec ts = { .tv_sec = (time_t)(target / 1000000u),
				       .tv_nsec = (long)(target % 1000000u) * 1000 };

		while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
			;
	} else if (now - target > b->st->late_max_us) {
		b->st->late_max_us = now - target;
	}
	if (read(b->sfd, &si, sizeof(si)) == (ssize_t)sizeof(si))
		return -EINTR;
	noisy(b, s, &ns);
	send_due(b, &ns);
	receive(b, s->now_us);
	memcpy(ret, b->cmd, sizeof(b->cmd));
	*ret_mode = b->mode;
	return 0;
}

int sim_bus_run(const struct sim_scenario *sc, const struct sim_vehicle_params *vp,
		const struct dbc_db *db, const struct sim_bus_opts *o, struct sim_metrics *ret,
		struct sim_bus_stats *st, struct sim_err *err)
{
	double u = o->initial > 0.0 ? o->initial : 0.5;
	struct sim_offline_opts oo;
	struct bus b = { .fd = -1, .sfd = -1, .st = st };
	sigset_t mask, old;
	int rc;

	memset(st, 0, sizeof(*st));
	rc = sim_frames_init(&b.fr, db, err);
	if (rc < 0)
		return rc;
	sim_sensor_noise_default(&b.noise);
	sim_rng_seed(&b.rng, o->seed);
	b.factor = o->realtime_factor > 0.0 ? o->realtime_factor : 1.0;
	sigemptyset(&mask);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGTERM);
	if (sigprocmask(SIG_BLOCK, &mask, &old) < 0)
		return -errno;
	b.sfd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
	if (b.sfd < 0) {
		rc = -errno;
		goto out_mask;
	}
	b.fd = open_can(o->iface, b.fr.cmd->id);
	if (b.fd < 0) {
		rc = b.fd;
		sim_kv_fail(err, 0, "interface '%s': %s", o->iface, strerror(-rc));
		goto out_sfd;
	}
	sim_offline_opts_fixed(&oo, u);
	memcpy(b.cmd, oo.fixed, sizeof(b.cmd));
	oo.ctl = bus_tick;
	oo.ctl_ctx = &b;
	oo.ctl_period_us = TICK_US;
	b.t0_us = mono_us();
	rc = sim_offline_run(sc, vp, &oo, ret);
	st->cmd_ok = b.fr.n_cmd_ok;
	st->cmd_bad = b.fr.n_cmd_bad;
	close(b.fd);
out_sfd:
	close(b.sfd);
out_mask:
	sigprocmask(SIG_SETMASK, &old, NULL);
	return rc;
}
