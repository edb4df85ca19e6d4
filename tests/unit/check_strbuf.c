/* SPDX-License-Identifier: MIT */
/*
 * check_strbuf.c: unit tests of the pure rings' text builder (daemon/util/strbuf): numbers as
 * "%.*f" and "%g" would print them, integers, hexadecimal, raw bytes, the one-line mode of
 * the DBC diagnostics, truncation with the full length counted, and the no-op builder.
 * Links only the util library's code.
 */
#include "util/strbuf.h"

#include "tests/unit/check_main.h"
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct num_case {
	double v;
	int dec; /* -1: strbuf_num_g */
	const char *want;
};

static const struct num_case num_cases[] = {
	{ 1.5, 2, "1.50" },
	{ -0.004, 2, "0.00" },
	{ -0.006, 2, "-0.01" },
	{ 2.675, 0, "3" },
	{ 123456.789, 3, "123456.789" },
	{ NAN, 1, "nan" },
	{ -INFINITY, 1, "-inf" },
	{ 1e30, 1, "1e+30" },
	{ 0.0, -1, "0" },
	{ 1e8, -1, "1e+08" },
	{ 100000, -1, "100000" },
	{ 0.1, -1, "0.1" },
	{ -5, -1, "-5" },
	{ 0.000123456, -1, "0.000123456" },
	{ 1.5e-7, -1, "1.5e-07" },
	{ 79e9, -1, "7.9e+10" },
	{ 9.9999999, -1, "10" },
};

START_TEST(test_text_numbers)
{
	char buf[64];
	struct strbuf t;

	strbuf_init(&t, buf, sizeof(buf));
	if (num_cases[_i].dec < 0)
		strbuf_num_g(&t, num_cases[_i].v);
	else
		strbuf_num(&t, num_cases[_i].v, num_cases[_i].dec);
	ck_assert_str_eq(buf, num_cases[_i].want);
	ck_assert_uint_eq(strbuf_len(&t), strlen(num_cases[_i].want));
}
END_TEST

START_TEST(test_text_buffer)
{
	char buf[6];
	struct strbuf t;

	strbuf_init(&t, buf, sizeof(buf));
	strbuf_str(&t, "abc");
	strbuf_int(&t, -1234567890123LL);
	ck_assert_str_eq(buf, "abc-1");
	ck_assert(strbuf_truncated(&t));
	ck_assert_uint_eq(strbuf_len(&t), 17);
	strbuf_init(&t, NULL, 0);
	strbuf_str(&t, "x");
	ck_assert(strbuf_truncated(&t));
	ck_assert_uint_eq(strbuf_len(&t), 1);
}
END_TEST

START_TEST(test_text_integers)
{
	char buf[96];
	struct strbuf t;

	strbuf_init(&t, buf, sizeof(buf));
	strbuf_uint(&t, UINT64_MAX);
	strbuf_chr(&t, ' ');
	strbuf_int(&t, INT64_MIN);
	strbuf_chr(&t, ' ');
	strbuf_hex(&t, 0);
	strbuf_chr(&t, ' ');
	strbuf_hex(&t, 0x1fffffffu);
	strbuf_chr(&t, ' ');
	strbuf_hex(&t, UINT64_MAX);
	ck_assert_str_eq(buf, "18446744073709551615 -9223372036854775808 0x0 0x1fffffff "
			      "0xffffffffffffffff");
	ck_assert_uint_eq(strbuf_len(&t), strlen(buf));
	ck_assert(!strbuf_truncated(&t));
}
END_TEST

START_TEST(test_text_mem_and_one_line)
{
	char buf[32];
	struct strbuf t;

	strbuf_init(&t, buf, sizeof(buf));
	strbuf_mem(&t, "a\nb\tc\x7f", 6);
	strbuf_mem(&t, "xyz", 2);
	ck_assert_str_eq(buf, "a\nb\tc\x7fxy");
	strbuf_init(&t, buf, sizeof(buf));
	t.one_line = true;
	strbuf_str(&t, "a\nb\tc\x7f\xe9!");
	ck_assert_str_eq(buf, "a b c \xe9!");
	ck_assert_uint_eq(strbuf_len(&t), 8);
}
END_TEST

/* A builder on a zero-sized buffer (the DBC diagnostics past their cap) writes nothing. */
START_TEST(test_text_no_op)
{
	char buf[4] = "zzz";
	struct strbuf t;

	strbuf_init(&t, buf, 0);
	strbuf_str(&t, "abc");
	strbuf_hex(&t, 255);
	ck_assert_str_eq(buf, "zzz");
	ck_assert(strbuf_truncated(&t));
	ck_assert_uint_eq(strbuf_len(&t), 7);
	strbuf_init(&t, buf, 1);
	strbuf_str(&t, "abc");
	ck_assert_str_eq(buf, "");
}
END_TEST

static Suite *strbuf_suite(void)
{
	Suite *s = suite_create("strbuf");
	TCase *tc = tcase_create("text");

	tcase_add_loop_test(tc, test_text_numbers, 0,
			    (int)(sizeof(num_cases) / sizeof(num_cases[0])));
	tcase_add_test(tc, test_text_buffer);
	tcase_add_test(tc, test_text_integers);
	tcase_add_test(tc, test_text_mem_and_one_line);
	tcase_add_test(tc, test_text_no_op);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(strbuf_suite)
