/* SPDX-License-Identifier: MIT */
/*
 * can_echo: the floor of the latency benchmark. The least a receive-and-send program can do on
 * SocketCAN: one raw socket on IFACE with a kernel filter for id RXID, a blocking read of each
 * frame and, at once, a write of a frame with id TXID, the same DLC and the same data. No
 * epoll, no timers, no decoding, no clock reads: whatever latency it shows is the environment's
 * (the kernel, the scheduler, the syscall cost), which is what the daemon's figure is compared
 * with. An optional MASK (hex, default 7FF) widens the kernel filter: with MASK 0 it reads
 * every frame on the bus, as the daemon does with its receive set, and still echoes only
 * RXID. Runs until killed. Not part of the daemon.
 */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

int main(int argc, char **argv)
{
	struct sockaddr_can addr = { .can_family = AF_CAN };
	struct can_filter filt;
	struct can_frame f;
	struct ifreq ifr;
	uint32_t rx_id, tx_id, mask = CAN_SFF_MASK;
	int fd;

	if ((argc != 4 && argc != 5) || strlen(argv[1]) >= IFNAMSIZ) {
		fprintf(stderr, "usage: can_echo IFACE RXID TXID [MASK]   (hex, 11-bit ids)\n");
		return 2;
	}
	rx_id = (uint32_t)strtoul(argv[2], NULL, 16) & CAN_SFF_MASK;
	tx_id = (uint32_t)strtoul(argv[3], NULL, 16) & CAN_SFF_MASK;
	if (argc == 5)
		mask = (uint32_t)strtoul(argv[4], NULL, 16) & CAN_SFF_MASK;
	fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
	if (fd < 0) {
		perror("can_echo: socket");
		return 1;
	}
	memset(&ifr, 0, sizeof(ifr));
	memcpy(ifr.ifr_name, argv[1], strlen(argv[1]));
	if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
		perror("can_echo: SIOCGIFINDEX");
		return 1;
	}
	filt.can_id = rx_id & mask;
	filt.can_mask = mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
	addr.can_ifindex = ifr.ifr_ifindex;
	if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filt, sizeof(filt)) < 0 ||
	    bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		perror("can_echo: bind");
		return 1;
	}
	for (;;) {
		ssize_t n = read(fd, &f, sizeof(f));

		if (n < 0 && errno == EINTR)
			continue;
		if (n != (ssize_t)CAN_MTU) {
			perror("can_echo: read");
			return 1;
		}
		if (f.can_id != rx_id)
			continue;
		f.can_id = tx_id;
		if (write(fd, &f, CAN_MTU) < 0 && errno != ENOBUFS && errno != EAGAIN) {
			perror("can_echo: write");
			return 1;
		}
	}
}
