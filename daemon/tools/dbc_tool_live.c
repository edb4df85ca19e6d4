/* SPDX-License-Identifier: MIT */
/*
 * dbc_tool_live.c: suspd-dbc decode FILE -i IFACE: reads frames from a raw CAN socket
 * (classic and FD) and writes the same JSON lines as the log decoder, timestamped with the
 * kernel's receive time (SO_TIMESTAMP). Runs until SIGINT/SIGTERM (then exit status 0, every
 * line written) or a read error. SIGINT and SIGTERM are blocked and read from a signalfd
 * polled with the socket; they are reset to their default first, because a shell starts
 * background jobs with SIGINT ignored. Fails with a clear message when the kernel has no
 * AF_CAN. Test on a vcan bus (or tests/integration/090-suspd-dbc-live.sh):
 *   ip link add dev vcan0 type vcan && ip link set vcan0 up
 *   suspd-dbc decode FILE.dbc -i vcan0 & cansend vcan0 123#0011223344556677
 */
#include "tools/dbc_tool.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

static int dbc_tool_live_open(const char *iface)
{
	struct sockaddr_can addr = { 0 };
	int one = 1, fd;

	if (strlen(iface) >= IFNAMSIZ) {
		fprintf(stderr, "suspd-dbc: interface name '%s' is too long\n", iface);
		return -1;
	}
	fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
	if (fd < 0) {
		int e = errno;

		if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
			fprintf(stderr, "suspd-dbc: this kernel has no CAN support (AF_CAN: %s)\n",
				strerror(e));
		else
			fprintf(stderr, "suspd-dbc: cannot open a CAN socket: %s\n", strerror(e));
		return -1;
	}
	addr.can_family = AF_CAN;
	addr.can_ifindex = (int)if_nametoindex(iface);
	if (!addr.can_ifindex) {
		fprintf(stderr, "suspd-dbc: no interface '%s': %s\n", iface, strerror(errno));
		goto out_close;
	}
	/* FD frames are optional: a classic-only interface still works. */
	setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof(one));
	setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof(one));
	if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		fprintf(stderr, "suspd-dbc: cannot bind to '%s': %s\n", iface, strerror(errno));
		goto out_close;
	}
	return fd;
out_close:
	close(fd);
	return -1;
}

/* SIGINT and SIGTERM as a descriptor; -1 after a message. */
static int dbc_tool_live_signals(void)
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
		fprintf(stderr, "suspd-dbc: cannot set up signals: %s\n", strerror(errno));
		return -1;
	}
	return sfd;
}

int dbc_tool_decode_live(const struct dbc_db *db, const char *iface, FILE *out)
{
	static struct dbc_tool_out o;
	struct dbc_tool_names nm;
	int fd, sfd, status = 0;

	sfd = dbc_tool_live_signals();
	if (sfd < 0)
		return 1;
	fd = dbc_tool_live_open(iface);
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
		struct canfd_frame cf;
		char ctrl[CMSG_SPACE(sizeof(struct timeval))];
		struct iovec iov = { &cf, sizeof(cf) };
		struct msghdr mh = { .msg_iov = &iov, .msg_iovlen = 1 };
		struct dbc_tool_frame fr;
		struct timeval tv = { 0 };
		char ts[40];

		if (poll(pfd, 2, -1) < 0) {
			if (errno == EINTR)
				continue;
			fprintf(stderr, "suspd-dbc: poll: %s\n", strerror(errno));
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
		mh.msg_control = ctrl;
		mh.msg_controllen = sizeof(ctrl);
		ssize_t n = recvmsg(fd, &mh, MSG_DONTWAIT);
		if (n < 0) {
			if (errno == EINTR || errno == EAGAIN)
				continue;
			fprintf(stderr, "suspd-dbc: read from '%s': %s\n", iface, strerror(errno));
			status = 1;
			break;
		}
		if (n != CAN_MTU && n != CANFD_MTU)
			continue;
		for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh); c; c = CMSG_NXTHDR(&mh, c))
			if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP)
				memcpy(&tv, CMSG_DATA(c), sizeof(tv));
		memset(&fr, 0, sizeof(fr));
		fr.ts_len = (size_t)snprintf(ts, sizeof(ts), "%lld.%06ld", (long long)tv.tv_sec,
					     (long)tv.tv_usec);
		fr.ts = ts;
		fr.extended = cf.can_id & CAN_EFF_FLAG;
		fr.remote = cf.can_id & CAN_RTR_FLAG;
		fr.error_frame = cf.can_id & CAN_ERR_FLAG;
		fr.id = cf.can_id & (fr.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
		fr.fd = n == CANFD_MTU;
		fr.len = cf.len > 64 ? 64 : cf.len;
		memcpy(fr.data, cf.data, fr.len);
		dbc_tool_decode_json(&o, &nm, &fr);
		dbc_tool_out_flush(&o);
		fflush(out);
	}
	dbc_tool_names_free(&nm);
	close(fd);
	close(sfd);
	fflush(out);
	return status;
}
