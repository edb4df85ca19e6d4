/* SPDX-License-Identifier: MIT */
/*
 * check_candump.c: unit tests of the candump line parsers (daemon/tools/candump.c) that
 * suspd-dbc decode and suspctl replay share: every kind of frame candump prints, -L and plain
 * (with each -t form and none), the per-line choice between them, the time in microseconds,
 * and each malformed line rejected with the reason it names.
 */
#include "tools/candump.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int parse(const char *line, struct candump_frame *fr, const char **reason)
{
	*reason = NULL;
	return candump_parse(line, strlen(line), fr, reason);
}

static void assert_text(const char *p, size_t n, const char *want)
{
	ck_assert_uint_eq(n, strlen(want));
	ck_assert_msg(memcmp(p, want, n) == 0, "'%.*s' != '%s'", (int)n, p, want);
}

START_TEST(test_classic)
{
	static const uint8_t want[4] = { 0xde, 0xad, 0xbe, 0xef };
	struct candump_frame fr;
	const char *reason;

	ck_assert_int_eq(parse("(1700000000.123456) vcan0 123#DEADBEEF", &fr, &reason), 0);
	ck_assert_ptr_null(reason);
	assert_text(fr.ts, fr.ts_len, "1700000000.123456");
	assert_text(fr.ifname, fr.ifname_len, "vcan0");
	ck_assert_uint_eq(fr.id, 0x123);
	ck_assert(!fr.extended && !fr.fd && !fr.remote && !fr.error_frame);
	ck_assert_uint_eq(fr.len, 4);
	ck_assert_mem_eq(fr.data, want, sizeof(want));

	/* Lower-case digits, no data, trailing '\r' and blanks, more than one space. */
	ck_assert_int_eq(parse("(0.5)  can1   7ff#\r \t", &fr, &reason), 0);
	assert_text(fr.ifname, fr.ifname_len, "can1");
	ck_assert_uint_eq(fr.id, 0x7ff);
	ck_assert_uint_eq(fr.len, 0);
	ck_assert_int_eq(parse("(0.5) can1 7ff#0011223344556677", &fr, &reason), 0);
	ck_assert_uint_eq(fr.len, 8);
	ck_assert_uint_eq(fr.data[7], 0x77);
}
END_TEST

START_TEST(test_extended_remote_error)
{
	struct candump_frame fr;
	const char *reason;

	ck_assert_int_eq(parse("(1.000001) vcan0 18FEF100#00112233", &fr, &reason), 0);
	ck_assert(fr.extended && !fr.error_frame);
	ck_assert_uint_eq(fr.id, 0x18fef100);
	ck_assert_uint_eq(fr.len, 4);
	/* An 11-bit value written with 8 digits is still an extended frame. */
	ck_assert_int_eq(parse("(1.0) vcan0 00000123#", &fr, &reason), 0);
	ck_assert(fr.extended);
	ck_assert_uint_eq(fr.id, 0x123);

	ck_assert_int_eq(parse("(1.0) vcan0 123#R", &fr, &reason), 0);
	ck_assert(fr.remote && !fr.extended);
	ck_assert_uint_eq(fr.id, 0x123);
	ck_assert_uint_eq(fr.len, 0);
	ck_assert_int_eq(parse("(1.0) vcan0 1ABCDEF0#r", &fr, &reason), 0);
	ck_assert(fr.remote && fr.extended);
	ck_assert_uint_eq(fr.id, 0x1abcdef0);

	/* CAN_ERR_FLAG in the id: an error frame, the class bits kept (0x40 = bus-off). */
	ck_assert_int_eq(parse("(1.0) vcan0 20000040#0000000000000000", &fr, &reason), 0);
	ck_assert(fr.error_frame && fr.extended);
	ck_assert_uint_eq(fr.id, 0x40);
	ck_assert_uint_eq(fr.len, 8);
}
END_TEST

START_TEST(test_fd)
{
	struct candump_frame fr;
	const char *reason;
	char line[200];
	size_t n;

	ck_assert_int_eq(parse("(1.5) can1 1A0##10102030405060708090a0b0c", &fr, &reason), 0);
	ck_assert(fr.fd && !fr.extended);
	ck_assert_uint_eq(fr.id, 0x1a0);
	ck_assert_uint_eq(fr.len, 12);
	ck_assert_uint_eq(fr.data[0], 0x01);
	ck_assert_uint_eq(fr.data[11], 0x0c);
	ck_assert_int_eq(parse("(1.5) can1 12345678##3", &fr, &reason), 0);
	ck_assert(fr.fd && fr.extended);
	ck_assert_uint_eq(fr.len, 0);

	/* 64 bytes is the most an FD frame carries; 65 are rejected. */
	n = (size_t)snprintf(line, sizeof(line), "(1.5) can1 100##1");
	for (int i = 0; i < 64; i++)
		n += (size_t)snprintf(line + n, sizeof(line) - n, "%02X", i);
	ck_assert_int_eq(candump_parse(line, n, &fr, &reason), 0);
	ck_assert_uint_eq(fr.len, 64);
	ck_assert_uint_eq(fr.data[63], 63);
	n += (size_t)snprintf(line + n, sizeof(line) - n, "40");
	ck_assert_int_eq(candump_parse(line, n, &fr, &reason), -EINVAL);
	ck_assert_str_eq(reason, "64 data bytes at most");
}
END_TEST

/* Each malformed line and the reason it is rejected with. */
static const struct {
	const char *line, *reason;
} bad_lines[] = {
	{ "", "empty line" },
	{ " \r", "empty line" },
	{ "1700000000.0 vcan0 123#00", "no '(' time at the start" },
	{ "(1700000000.0 vcan0 123#00", "no ')' after the time" },
	{ "(1.0) vcan0 12#00", "id of neither 3 (11-bit) nor 8 (29-bit) digits" },
	{ "(1.0) vcan0 1234#00", "id of neither 3 (11-bit) nor 8 (29-bit) digits" },
	{ "(1.0) vcan0 123456789#00", "id of more than 8 digits" },
	{ "(1.0) vcan0 12G#00", "not a hex digit in the id" },
	{ "(1.0) vcan0 123", "no '#' after the id" },
	{ "(1.0) 123#00", "no '#' after the id" }, /* the frame read as the interface */
	{ "(1.0) vcan0 123#0", "odd number of data digits" },
	{ "(1.0) vcan0 123#0G", "not a hex digit in the data" },
	{ "(1.0) vcan0 123#00 trailing", "not a hex digit in the data" },
	{ "(1.0) vcan0 123#00112233445566778", "odd number of data digits" },
	{ "(1.0) vcan0 123#001122334455667788", "8 data bytes at most in a classic frame" },
	{ "(1.0) vcan0 123##", "no flags digit after '##'" },
	{ "(1.0) vcan0 123##X00", "no flags digit after '##'" },
};

START_TEST(test_malformed)
{
	struct candump_frame fr;
	const char *reason;

	ck_assert_int_eq(parse(bad_lines[_i].line, &fr, &reason), -EINVAL);
	ck_assert_ptr_nonnull(reason);
	ck_assert_str_eq(reason, bad_lines[_i].reason);
	/* A NULL reason pointer is allowed. */
	ck_assert_int_eq(candump_parse(bad_lines[_i].line, strlen(bad_lines[_i].line), &fr, NULL),
			 -EINVAL);
}
END_TEST

START_TEST(test_time)
{
	uint64_t us = 7;

	ck_assert_int_eq(candump_time_us("1700000000.123456", 17, &us), 0);
	ck_assert_uint_eq(us, 1700000000123456ull);
	ck_assert_int_eq(candump_time_us("2.5", 3, &us), 0);
	ck_assert_uint_eq(us, 2500000u);
	/* Digits beyond the sixth are dropped, not rounded. */
	ck_assert_int_eq(candump_time_us("0.0000019", 9, &us), 0);
	ck_assert_uint_eq(us, 1u);
	ck_assert_int_eq(candump_time_us("999999999999.000001", 19, &us), 0);
	ck_assert_uint_eq(us, 999999999999000001ull);

	us = 7;
	ck_assert_int_eq(candump_time_us("1000000000000.0", 15, &us), -EINVAL); /* 13 digits */
	ck_assert_int_eq(candump_time_us("12", 2, &us), -EINVAL);
	ck_assert_int_eq(candump_time_us("12.", 3, &us), -EINVAL);
	ck_assert_int_eq(candump_time_us(".5", 2, &us), -EINVAL);
	ck_assert_int_eq(candump_time_us("1.5s", 4, &us), -EINVAL);
	ck_assert_int_eq(candump_time_us("", 0, &us), -EINVAL);
	ck_assert_uint_eq(us, 7u); /* nothing written on failure */
}
END_TEST

/* Plain candump lines, as candump (can-utils 2023.03) prints them without -L. */
struct plain_case {
	const char *line;
	const char *ts;
	uint32_t id;
	bool extended, fd, remote, error_frame;
	uint8_t len;
	uint8_t b0, blast; /* first and last data byte */
};

static const struct plain_case plain_lines[] = {
	{ "  vcan0  123   [8]  11 22 33 44 55 66 77 88", "", 0x123, false, false, false, false, 8,
	  0x11, 0x88 },
	{ " (1700000000.000100)  vcan0  123   [2]  DE AD", "1700000000.000100", 0x123, false, false,
	  false, false, 2, 0xde, 0xad },
	{ " (000.010058)  vcan0  7FF   [1]  01", "000.010058", 0x7ff, false, false, false, false, 1,
	  0x01, 0x01 },
	{ "(1700000000.001000)  vcan0  18FEF100   [4]  00 11 22 33               '..\"3'",
	  "1700000000.001000", 0x18fef100, true, false, false, false, 4, 0x00, 0x33 },
	/* the ASCII column may hold a '#': it is not a -L line for that */
	{ "(1.000000)  vcan0       420   [8]  94 23 97 20 23 42 FB D4   '.#. #B..'", "1.000000",
	  0x420, false, false, false, false, 8, 0x94, 0xd4 },
	{ "  vcan0  1A0  [12]  00 11 22 33 44 55 66 77 88 99 AA BB", "", 0x1a0, false, true, false,
	  false, 12, 0x00, 0xbb },
	{ "  vcan0  1A0  [08]  00 11 22 33 44 55 66 77", "", 0x1a0, false, true, false, false, 8,
	  0x00, 0x77 },
	{ "  vcan0  123   [0]  remote request", "", 0x123, false, false, true, false, 0, 0, 0 },
	{ "  vcan0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME", "", 0x4, true, false,
	  false, true, 8, 0x00, 0x00 },
	{ "  can1  000   [0]", "", 0, false, false, false, false, 0, 0, 0 },
};

START_TEST(test_plain)
{
	const struct plain_case *c = &plain_lines[_i];
	struct candump_frame fr;
	const char *reason = NULL;

	ck_assert_msg(candump_parse_any(c->line, strlen(c->line), &fr, &reason) == 0, "%s: %s",
		      c->line, reason);
	assert_text(fr.ts ? fr.ts : "", fr.ts_len, c->ts);
	ck_assert_uint_eq(fr.id, c->id);
	ck_assert_int_eq(fr.extended, c->extended);
	ck_assert_int_eq(fr.fd, c->fd);
	ck_assert_int_eq(fr.remote, c->remote);
	ck_assert_int_eq(fr.error_frame, c->error_frame);
	ck_assert_uint_eq(fr.len, c->len);
	if (c->len) {
		ck_assert_uint_eq(fr.data[0], c->b0);
		ck_assert_uint_eq(fr.data[c->len - 1], c->blast);
	}
	ck_assert_uint_gt(fr.ifname_len, 0);
}
END_TEST

static const struct {
	const char *line, *reason;
} bad_plain[] = {
	{ "  vcan0  123   [8]  11 22 33", "fewer data bytes than the length" },
	{ "  vcan0  123   [2]  11 22 33", "more data bytes than the length" },
	{ "  vcan0  123   [9]  11 22 33 44 55 66 77 88 99",
	  "8 data bytes at most in a classic frame" },
	{ "  vcan0  123  [65]  00", "64 data bytes at most" },
	{ "  vcan0  123   8  11", "no '[length]' after the id" },
	{ "  vcan0  12345   [1]  11", "id of neither 3 (11-bit) nor 8 (29-bit) digits" },
	{ "  vcan0  12G   [1]  11", "not a hex digit in the id" },
	{ " (1.0  vcan0  123   [1]  11", "no ')' after the time" },
	{ "   ", "empty line" },
};

START_TEST(test_plain_malformed)
{
	struct candump_frame fr;
	const char *reason = NULL;
	const char *line = bad_plain[_i].line;

	ck_assert_int_eq(candump_parse_any(line, strlen(line), &fr, &reason), -EINVAL);
	ck_assert_ptr_nonnull(reason);
	ck_assert_str_eq(reason, bad_plain[_i].reason);
}
END_TEST

/* The same frame in both forms gives the same frame. */
START_TEST(test_any_same_frame)
{
	const char *l = "(1700000000.000100) vcan0 18FEF100#00112233";
	const char *p = "(1700000000.000100)  vcan0  18FEF100   [4]  00 11 22 33   '..\"3'";
	struct candump_frame a, b;

	ck_assert_int_eq(candump_parse_any(l, strlen(l), &a, NULL), 0);
	ck_assert_int_eq(candump_parse_any(p, strlen(p), &b, NULL), 0);
	ck_assert_uint_eq(a.id, b.id);
	ck_assert_int_eq(a.extended, b.extended);
	ck_assert_uint_eq(a.len, b.len);
	ck_assert_mem_eq(a.data, b.data, a.len);
	assert_text(b.ts, b.ts_len, "1700000000.000100");
	assert_text(b.ifname, b.ifname_len, "vcan0");
}
END_TEST

static Suite *candump_suite(void)
{
	Suite *s = suite_create("candump");
	TCase *tc = tcase_create("frames");

	tcase_add_test(tc, test_classic);
	tcase_add_test(tc, test_extended_remote_error);
	tcase_add_test(tc, test_fd);
	tcase_add_loop_test(tc, test_malformed, 0, (int)(sizeof(bad_lines) / sizeof(bad_lines[0])));
	suite_add_tcase(s, tc);
	tc = tcase_create("plain");
	tcase_add_loop_test(tc, test_plain, 0, (int)(sizeof(plain_lines) / sizeof(plain_lines[0])));
	tcase_add_loop_test(tc, test_plain_malformed, 0,
			    (int)(sizeof(bad_plain) / sizeof(bad_plain[0])));
	tcase_add_test(tc, test_any_same_frame);
	suite_add_tcase(s, tc);
	tc = tcase_create("time");
	tcase_add_test(tc, test_time);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(candump_suite)
