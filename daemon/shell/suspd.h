/* SPDX-License-Identifier: MIT */
/*
 * suspd: the daemon's start-up and single-threaded event loop. Owns argument parsing, the order
 * of start-up (config, signals, CAN socket, timers, READY=1), the epoll loop and shutdown. It
 * exits only during start-up; afterwards faults degrade and are logged once per transition.
 */
#ifndef SUSPD_SUSPD_H
#define SUSPD_SUSPD_H

/* The whole program. Returns the process exit status: 0 after SIGTERM/SIGINT or a successful
 * -n check, 1 for a bad configuration or a start-up failure, 2 for a usage error. */
int suspd_main(int argc, char **argv);

#endif
