/* SPDX-License-Identifier: MIT */
/*
 * log: formats one line per call onto stderr. Owns the choice between plain lines (terminal,
 * tests) and sd-daemon priority markers (journal). No buffering across calls, so a crash loses
 * nothing already logged.
 */
#include "shell/log.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *log_progname = "suspd";
static bool log_verbose;
static bool log_journal;

void log_init(const char *progname, bool verbose)
{
	const char *js = getenv("JOURNAL_STREAM");

	log_progname = progname;
	log_verbose = verbose;
	log_journal = js && *js;
}

void log_msg(enum log_level level, const char *fmt, ...)
{
	char line[1024];
	va_list ap;
	int n;

	if (level == LOG_LEVEL_DEBUG && !log_verbose)
		return;
	va_start(ap, fmt);
	n = vsnprintf(line, sizeof(line), fmt, ap);
	va_end(ap);
	if (n < 0)
		return;
	if (log_journal)
		fprintf(stderr, "<%d>%s\n", (int)level, line);
	else
		fprintf(stderr, "%s: %s\n", log_progname, line);
}
