/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_live.c: suspd-dbc decode FILE -i IFACE: reads frames from a raw CAN socket
 * (classic and FD), opened and read through the shell's socket module (shell/cansock.h), and
 * writes the same lines as the log decoder (JSON or text, after the same filters), timestamped with the kernel's receive time
 * (SO_TIMESTAMP). Runs until SIGINT/SIGTERM (then exit status 0, every line written) or a read
 * error. SIGINT and SIGTERM are blocked and read from a signalfd polled with the socket; they
 * are reset to their default first, because a shell starts background jobs with SIGINT
 * ignored. Fails with a clear message when the kernel has no AF_CAN. Test on a vcan bus (or
 * tests/integration/090-suspd-dbc-live.sh):
 *   ip link add dev vcan0 type vcan && ip link set vcan0 up
 *   suspd-dbc decode FILE.dbc -i vcan0 & cansend vcan0 123#0011223344556677
 */
#include "tools/dbc_tool_live.h"

#include <errno.h>
#include <linux/can.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "shell/cansock.h"
#include "tools/dbc_tool_decode.h"

/* The descriptor of a socket on iface that receives classic and FD frames; -1 after a
 * message to err. */
static int dbc_tool_live_open(const char *iface, FILE *err)
{
	struct cansock_opts opts = { .fd_frames = true };
	int fd = -1, r;

	if (strlen(iface) >= IFNAMSIZ) {
		fprintf(err, "suspd-dbc: interface name '%s' is too long\n", iface);
		return -1;
	}
	r = cansock_open(iface, &opts, &fd);
	if (r == -ENOPROTOOPT) {
		/* FD frames are optional: a kernel without CAN FD still decodes classic frames. */
		opts.fd_frames = false;
		r = cansock_open(iface, &opts, &fd);
	}
	if (r == -EAFNOSUPPORT || r == -EPROTONOSUPPORT)
		fprintf(err, "suspd-dbc: this kernel has no CAN support (AF_CAN: %s)\n",
			strerror(-r));
	else if (r == -ENODEV || r == -EINVAL)
		fprintf(err, "suspd-dbc: no interface '%s': %s\n", iface, strerror(ENODEV));
	else if (r < 0)
		fprintf(err, "suspd-dbc: cannot open a CAN socket on '%s': %s\n", iface,
			strerror(-r));
	return r < 0 ? -1 : fd;
}

/* SIGINT and SIGTERM as a descriptor; -1 after a message. */
static int dbc_tool_live_signals(FILE *err)
{
	sigset_t mask;
	int sfd;

	sigemptyset(&mask);
	sigaddset(&mask, SIGINT);
	sigaddset(&mask, SIGTERM);
	signal(SIGINT, SIG_DFL);
	signal(SIGTERM, SIG_DFL);
	if (sigprocmask(SIG_BLOCK, &mask, NULL) < 0 ||
	    (sfd = signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK)) < 0) {
		fprintf(err, "suspd-dbc: cannot set up signals: %s\n", strerror(errno));
		return -1;
	}
	return sfd;
}

/* One received frame as the decoder's frame, its time as "seconds.micros" in ts[40]. */
static void dbc_tool_live_frame(const struct cansock_rx *rx, char *ts, struct candump_frame *fr)
{
	const struct canfd_frame *cf = &rx->frame;

	memset(fr, 0, sizeof(*fr));
	fr->ts_len =
		(size_t)snprintf(ts, 40, "%llu.%06llu", (unsigned long long)(rx->ts_us / 1000000u),
				 (unsigned long long)(rx->ts_us % 1000000u));
	fr->ts = ts;
	fr->extended = cf->can_id & CAN_EFF_FLAG;
	fr->remote = cf->can_id & CAN_RTR_FLAG;
	fr->error_frame = cf->can_id & CAN_ERR_FLAG;
	fr->id = cf->can_id & (fr->extended ? CAN_EFF_MASK : CAN_SFF_MASK);
	fr->fd = rx->mtu == CANFD_MTU;
	fr->len = cf->len > 64 ? 64 : cf->len;
	memcpy(fr->data, cf->data, fr->len);
}

int dbc_tool_decode_live(const struct dbc_db *db, const struct dbc_tool_decode_opts *opts,
			 const char *iface, FILE *out, FILE *err)
{
	static struct dbc_tool_out o;
	static struct cansock_rx rx[CANSOCK_BATCH_MAX];
	struct dbc_tool_names nm;
	int fd, sfd, status = 0;

	sfd = dbc_tool_live_signals(err);
	if (sfd < 0)
		return 1;
	fd = dbc_tool_live_open(iface, err);
	if (fd < 0) {
		close(sfd);
		return 1;
	}
	if (dbc_tool_names_init(&nm, db) < 0) {
		close(fd);
		close(sfd);
		return 1;
	}
	o.f = out;
	for (;;) {
		struct pollfd pfd[2] = { { .fd = fd, .events = POLLIN },
					 { .fd = sfd, .events = POLLIN } };
		struct candump_frame fr;
		char ts[40];
		int n;

		if (poll(pfd, 2, -1) < 0) {
			if (errno == EINTR)
				continue;
			fprintf(err, "suspd-dbc: poll: %s\n", strerror(errno));
			status = 1;
			break;
		}
		if (pfd[1].revents) {
			struct signalfd_siginfo si;

			if (read(sfd, &si, sizeof(si)) == (ssize_t)sizeof(si))
				break; /* SIGINT or SIGTERM: a normal end */
		}
		if (!(pfd[0].revents & (POLLIN | POLLERR | POLLHUP)))
			continue;
		n = cansock_recv_batch(fd, rx, CANSOCK_BATCH_MAX);
		if (n == -EAGAIN || n == -EINTR)
			continue;
		if (n < 0) {
			fprintf(err, "suspd-dbc: read from '%s': %s\n", iface, strerror(-n));
			status = 1;
			break;
		}
		for (int i = 0; i < n; i++) {
			if (!rx[i].mtu)
				continue; /* not a whole frame */
			dbc_tool_live_frame(&rx[i], ts, &fr);
			fr.ifname = iface;
			fr.ifname_len = strlen(iface);
			dbc_tool_decode_one(&o, &nm, opts, &fr);
		}
		dbc_tool_out_flush(&o);
		fflush(out);
	}
	dbc_tool_names_free(&nm);
	close(fd);
	close(sfd);
	fflush(out);
	return status;
}
