/* SPDX-License-Identifier: MIT */
/*
 * check_candump.c: unit tests of the candump -L line parser (daemon/tools/candump.c) that
 * suspd-dbc decode and suspctl replay share: every kind of frame candump prints, the time in
 * microseconds, and each malformed line rejected with the reason it names.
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

static Suite *candump_suite(void)
{
	Suite *s = suite_create("candump");
	TCase *tc = tcase_create("frames");

	tcase_add_test(tc, test_classic);
	tcase_add_test(tc, test_extended_remote_error);
	tcase_add_test(tc, test_fd);
	tcase_add_loop_test(tc, test_malformed, 0, (int)(sizeof(bad_lines) / sizeof(bad_lines[0])));
	suite_add_tcase(s, tc);
	tc = tcase_create("time");
	tcase_add_test(tc, test_time);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(candump_suite)
