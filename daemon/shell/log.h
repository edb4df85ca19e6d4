/* SPDX-License-Identifier: MIT */
/*
 * log: the daemon's only way to report. Lines go to stderr; under systemd ($JOURNAL_STREAM set)
 * each line starts with the sd-daemon priority marker ("<3>" ...) so the journal keeps the
 * level. Pure rings never call this; the shell logs on transitions, never per frame.
 */
#ifndef SUSPD_LOG_H
#define SUSPD_LOG_H

#include <stdbool.h>

enum log_level {
	LOG_LEVEL_ERR = 3,
	LOG_LEVEL_WARNING = 4,
	LOG_LEVEL_NOTICE = 5,
	LOG_LEVEL_INFO = 6,
	LOG_LEVEL_DEBUG = 7,
};

/* Sets the program name shown on terminals and whether debug lines are printed. Reads
 * $JOURNAL_STREAM once to decide on priority markers. */
void log_init(const char *progname, bool verbose);

/* printf-style; a trailing newline is added. */
void log_msg(enum log_level level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#define log_err(...)	log_msg(LOG_LEVEL_ERR, __VA_ARGS__)
#define log_warn(...)	log_msg(LOG_LEVEL_WARNING, __VA_ARGS__)
#define log_notice(...) log_msg(LOG_LEVEL_NOTICE, __VA_ARGS__)
#define log_info(...)	log_msg(LOG_LEVEL_INFO, __VA_ARGS__)
#define log_debug(...)	log_msg(LOG_LEVEL_DEBUG, __VA_ARGS__)

#endif
