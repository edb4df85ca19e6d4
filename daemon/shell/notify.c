/* SPDX-License-Identifier: MIT */
/*
 * notify: thin wrapper over libsystemd's sd_notify so the rest of the shell never formats
 * protocol strings itself.
 */
#include "shell/notify.h"

#include <stdio.h>
#include <systemd/sd-daemon.h>

static int notify_send(const char *msg)
{
	int r = sd_notify(0, msg);

	return r < 0 ? r : 0;
}

uint64_t notify_init(void)
{
	uint64_t usec = 0;

	if (sd_watchdog_enabled(0, &usec) <= 0)
		return 0;
	return usec;
}

int notify_ready(void)
{
	return notify_send("READY=1");
}

int notify_stopping(void)
{
	return notify_send("STOPPING=1");
}

int notify_reloading(void)
{
	return notify_send("RELOADING=1");
}

int notify_watchdog(void)
{
	return notify_send("WATCHDOG=1");
}

int notify_status(const char *text)
{
	char buf[512];

	snprintf(buf, sizeof(buf), "STATUS=%s", text);
	return notify_send(buf);
}
