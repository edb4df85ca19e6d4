/* SPDX-License-Identifier: MIT */
/*
 * notify: the systemd notify protocol (sd_notify(3)) for the daemon: READY, STATUS, STOPPING,
 * RELOADING and WATCHDOG. Without $NOTIFY_SOCKET every call is a no-op that succeeds.
 */
#ifndef SUSPD_NOTIFY_H
#define SUSPD_NOTIFY_H

#include <stdbool.h>
#include <stdint.h>

/* Reads the watchdog settings once. Returns the watchdog period in µs that systemd asked for
 * (0 when there is none). */
uint64_t notify_init(void);

/* Each returns 0 or -errno from sd_notify; a missing notify socket is not an error. */
int notify_ready(void);
int notify_stopping(void);
int notify_reloading(void);
int notify_watchdog(void);
/* Sends STATUS=<text>; `text` must be one line. */
int notify_status(const char *text);

#endif
