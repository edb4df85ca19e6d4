/* SPDX-License-Identifier: MIT */
/*
 * candump: the one parser of candump log lines, shared by suspd-dbc decode and suspctl
 * replay (which reads -L logs only). A candump -L line is "(SECONDS.FRACTION) IFACE ID#DATA":
 * classic frames "123#DEADBEEF" (at most 8 bytes), CAN FD frames "123##1DEADBEEF" (a flags
 * nibble after "##", at most 64 bytes), 11-bit ids as 3 hex digits and 29-bit ids as 8, remote
 * frames "123#R" (what follows the R is not read), error frames as an 8-digit id with CAN_ERR_FLAG (0x20000000) set. Pure: no I/O,
 * no allocation; the frame points into the line.
 */
#ifndef SUSPD_CANDUMP_H
#define SUSPD_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

struct candump_frame {
	const char *ts; /* points into the line: the text between '(' and ')', unchecked */
	size_t ts_len;
	const char *ifname; /* points into the line: the word after the time (may be empty) */
	size_t ifname_len;
	uint32_t id; /* without flags: 11 or 29 bits, or the error class of an error frame */
	bool extended;
	bool fd;
	bool remote;
	bool error_frame;
	uint8_t len;	  /* data bytes, 0..8 (classic) or 0..64 (FD); 0 for a remote frame */
	uint8_t data[64]; /* data[0..len) */
};

/*
 * Parses one candump -L line of n bytes (no newline; trailing '\r', blanks and tabs are
 * ignored). Returns 0 and fills *ret, or -EINVAL for a malformed line: then *ret is
 * unspecified and, when ret_reason is not NULL, *ret_reason is a static text that says what is
 * wrong ("no ')' after the time", "8 data bytes at most in a classic frame", ...).
 */
int candump_parse(const char *line, size_t n, struct candump_frame *ret, const char **ret_reason);

/*
 * Parses one line of plain candump output ("  vcan0  123   [8]  11 22 33 ..."), as candump
 * writes it without -L, with or without a time in parentheses before the interface (-ta
 * absolute, -td delta, -tz zero-based: the text is kept as written in ret->ts, ts_len 0 when
 * the line has none). The length in brackets has one digit for a classic frame and two for a
 * CAN FD frame ("[12]", "[08]"), as candump writes them; "remote request" marks a remote frame,
 * an 8-digit id with CAN_ERR_FLAG an error frame; candump's ASCII column ('...', -a) and the
 * ERRORFRAME text of -e after the data are ignored. Returns 0 and fills *ret, or -EINVAL with
 * *ret_reason as for candump_parse().
 */
int candump_parse_plain(const char *line, size_t n, struct candump_frame *ret,
			const char **ret_reason);

/* Either form, told apart per line: in a candump -L line a '#' follows the id (the third
 * word), in a plain line blanks and "[N]" do. Returns what candump_parse() or
 * candump_parse_plain() returns. */
int candump_parse_any(const char *line, size_t n, struct candump_frame *ret,
		      const char **ret_reason);

/*
 * The time of a line, "SECONDS.FRACTION" as candump_frame.ts holds it (at most 12 digits of
 * seconds, at least one of fraction; digits beyond the sixth are dropped), in microseconds.
 * Returns 0, or -EINVAL (nothing written).
 */
int candump_time_us(const char *ts, size_t n, uint64_t *ret_us);

#endif /* SUSPD_CANDUMP_H */
