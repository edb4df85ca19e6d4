/* SPDX-License-Identifier: MIT */
/*
 * conf: loads the daemon's libconfig file into a plain struct by walking a schema table. Owns
 * type checks (int and float both accepted for numbers), ranges with the value found, defaults,
 * required keys and the rejection of unknown keys. Every error is reported as "file:line:
 * message". Semantic cross-checks live in the pure rings; this file only reads.
 */
#ifndef SUSPD_CONF_H
#define SUSPD_CONF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define CONF_PATH_MAX	4096
#define CONF_IFNAME_MAX 16

struct conf {
	char file[CONF_PATH_MAX]; /* the file that was read */
	char interface[CONF_IFNAME_MAX];
	uint32_t heartbeat_id;	      /* CAN id of the status/heartbeat frame (11-bit) */
	uint32_t heartbeat_period_ms; /* period of the status/heartbeat frame */
};

/* Collects error lines for the caller to print; never logs by itself. */
struct conf_errors {
	char text[8192];
	size_t len;
	unsigned int count;
};

/* Reads `file` into *ret. Returns 0, or -EINVAL with every problem appended to `errs` (one
 * "file:line: message" line each), or -errno when the file cannot be read. *ret is written
 * only on success. */
int conf_load(const char *file, struct conf *ret, struct conf_errors *errs);

/* printf-style append of one error line. */
void conf_errors_add(struct conf_errors *errs, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

#endif
