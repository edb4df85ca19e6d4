/* SPDX-License-Identifier: MIT */
/*
 * sim_kv: line splitting, comments, "key=value" tokens, line numbers, limits and number
 * parsing with ranges.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_kv.h"

START_TEST(test_lines_and_tokens)
{
	static const char text[] = "# header\n"
				   "\n"
				   "a = 1\n"
				   "  key=value   # comment\n"
				   "road iso C 0 100\r\n"
				   "last";
	struct sim_kv_iter it;
	struct sim_kv_line l;
	struct sim_err err;

	sim_kv_iter_init(&it, text);
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), 1);
	ck_assert_int_eq(l.lineno, 3);
	ck_assert(sim_kv_is_setting(&l));
	ck_assert_str_eq(l.tok[0], "a");
	ck_assert_str_eq(l.tok[2], "1");
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), 1);
	ck_assert_int_eq(l.lineno, 4);
	ck_assert_uint_eq(l.n, 3);
	ck_assert_str_eq(l.tok[0], "key");
	ck_assert_str_eq(l.tok[1], "=");
	ck_assert_str_eq(l.tok[2], "value");
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), 1);
	ck_assert(!sim_kv_is_setting(&l));
	ck_assert_uint_eq(l.n, 5);
	ck_assert_str_eq(l.tok[4], "100");
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), 1);
	ck_assert_str_eq(l.tok[0], "last");
	ck_assert_int_eq(l.lineno, 6);
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), 0);
}
END_TEST

START_TEST(test_limits)
{
	char big[SIM_KV_LINE_MAX + 10];
	struct sim_kv_iter it;
	struct sim_kv_line l;
	struct sim_err err;

	memset(big, 'x', sizeof(big) - 1);
	big[sizeof(big) - 1] = '\0';
	sim_kv_iter_init(&it, big);
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), -EINVAL);
	ck_assert_int_eq(err.line, 1);
	sim_kv_iter_init(&it, "\n1 2 3 4 5 6 7 8 9 10 11 12 13\n");
	ck_assert_int_eq(sim_kv_next(&it, &l, &err), -EINVAL);
	ck_assert_int_eq(err.line, 2);
	ck_assert_ptr_nonnull(strstr(err.msg, "tokens"));
}
END_TEST

START_TEST(test_numbers)
{
	struct sim_err err;
	double v = -1.0;

	ck_assert_int_eq(sim_kv_parse_double("2.5", 0, 10, "k", 7, &err, &v), 0);
	ck_assert_double_eq(v, 2.5);
	ck_assert_int_eq(sim_kv_parse_double("1e3", 0, 1e4, "k", 7, &err, &v), 0);
	ck_assert_double_eq(v, 1000.0);
	ck_assert_int_eq(sim_kv_parse_double("11", 0, 10, "k", 7, &err, &v), -EINVAL);
	ck_assert_int_eq(err.line, 7);
	ck_assert_ptr_nonnull(strstr(err.msg, "out of range"));
	ck_assert_double_eq(v, 1000.0);
	ck_assert_int_eq(sim_kv_parse_double("3x", 0, 10, "k", 7, &err, &v), -EINVAL);
	ck_assert_ptr_nonnull(strstr(err.msg, "not a number"));
	ck_assert_int_eq(sim_kv_parse_double("nan", 0, 10, "k", 7, &err, &v), -EINVAL);
	ck_assert_int_eq(sim_kv_parse_double("", 0, 10, "k", 7, &err, &v), -EINVAL);
}
END_TEST

START_TEST(test_read_file)
{
	char *text = NULL;

	ck_assert_int_eq(sim_kv_read_file("/nonexistent/file", &text), -ENOENT);
	ck_assert_int_eq(sim_kv_read_file("sim/scenarios/bump.scn", &text), 0);
	ck_assert_ptr_nonnull(strstr(text, "road bump"));
	free(text);
}
END_TEST

static Suite *sim_kv_suite(void)
{
	Suite *s = suite_create("sim_kv");
	TCase *tc = tcase_create("kv");

	tcase_add_test(tc, test_lines_and_tokens);
	tcase_add_test(tc, test_limits);
	tcase_add_test(tc, test_numbers);
	tcase_add_test(tc, test_read_file);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_kv_suite)
