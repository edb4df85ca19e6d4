/* SPDX-License-Identifier: MIT */
/*
 * can_echo: the floor of the latency benchmark. The least a receive-and-send program can do on
 * SocketCAN: one raw socket on IFACE (the shell's cansock, blocking) with a kernel filter for
 * id RXID, a read of each frame as it arrives and, at once, a write of a frame with id TXID,
 * the same DLC and the same data. No epoll, no timers, no decoding, no clock reads: whatever
 * latency it shows is the environment's (the kernel, the scheduler, the syscall cost), which is
 * what the daemon's figure is compared with. An optional MASK (hex, default 7FF) widens the
 * kernel filter: with MASK 0 it reads every frame on the bus, as the daemon does with its
 * receive set, and still echoes only RXID. Runs until killed. Not part of the daemon.
 */
#include <errno.h>
#include <linux/can.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shell/cansock.h"

int main(int argc, char **argv)
{
	struct can_filter filt;
	struct cansock_opts opts = { .filters = &filt, .n_filters = 1, .blocking = true };
	struct cansock_rx rx;
	uint32_t rx_id, tx_id, mask = CAN_SFF_MASK;
	int fd, r;

	if ((argc != 4 && argc != 5) || !cansock_ifname_valid(argv[1])) {
		fprintf(stderr, "usage: can_echo IFACE RXID TXID [MASK]   (hex, 11-bit ids)\n");
		return 2;
	}
	rx_id = (uint32_t)strtoul(argv[2], NULL, 16) & CAN_SFF_MASK;
	tx_id = (uint32_t)strtoul(argv[3], NULL, 16) & CAN_SFF_MASK;
	if (argc == 5)
		mask = (uint32_t)strtoul(argv[4], NULL, 16) & CAN_SFF_MASK;
	filt.can_id = rx_id & mask;
	filt.can_mask = mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
	r = cansock_open(argv[1], &opts, &fd);
	if (r < 0) {
		fprintf(stderr, "can_echo: %s: %s\n", argv[1], strerror(-r));
		return 1;
	}
	for (;;) {
		r = cansock_recv_batch(fd, &rx, 1);
		if (r == -EINTR)
			continue;
		if (r < 0 || rx.mtu != CAN_MTU) {
			fprintf(stderr, "can_echo: read: %s\n",
				r < 0 ? strerror(-r) : "not a classic CAN frame");
			return 1;
		}
		if (rx.frame.can_id != rx_id)
			continue;
		rx.frame.can_id = tx_id;
		r = cansock_send(fd, &rx.frame, false);
		if (r < 0 && r != -ENOBUFS && r != -EAGAIN) {
			fprintf(stderr, "can_echo: write: %s\n", strerror(-r));
			return 1;
		}
	}
}
