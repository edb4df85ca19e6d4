/* SPDX-License-Identifier: MIT */
/*
 * check_dbc_tool.c: unit tests of suspd-dbc's pieces (daemon/tools/dbc_tool*.c): shortest
 * round-trip number formatting, candump -L line parsing, the exact JSON line format of
 * dbc-expected/README.md, the comparator's rules, and the tool's exit statuses.
 */
#include "tools/dbc_tool.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *fmt(double v)
{
	static char buf[40];
	size_t n = dbc_tool_fmt_double(buf, v);

	buf[n] = '\0';
	return buf;
}

START_TEST(test_fmt_double_vectors)
{
	static const struct {
		double v;
		const char *s;
	} cases[] = {
		{ 0.1, "0.1" },
		{ 884.9000000000001, "884.9000000000001" },
		{ 2838.2000000000003, "2838.2000000000003" },
		{ -106.9225, "-106.9225" },
		{ 0.30000000000000004, "0.30000000000000004" },
		{ 1.0 / 3, "0.3333333333333333" },
		{ 1.5, "1.5" },
		{ 3.0, "3.0" },
		{ -2.5e-5, "-0.000025" },
		{ 0.0, "0.0" },
		{ 123456789012345.6, "123456789012345.6" },
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
		ck_assert_str_eq(fmt(cases[i].v), cases[i].s);
	ck_assert_str_eq(fmt(NAN), "\"nan\"");
	ck_assert_str_eq(fmt(INFINITY), "\"inf\"");
	ck_assert_str_eq(fmt(-INFINITY), "\"-inf\"");
}
END_TEST

/* Every finite double reads back exactly, and is never longer than 17 digits. */
START_TEST(test_fmt_double_roundtrip)
{
	uint64_t s = 88172645463325252ull;

	for (int i = 0; i < 200000; i++) {
		double v;

		s ^= s << 13;
		s ^= s >> 7;
		s ^= s << 17;
		if (i % 2) {
			memcpy(&v, &s, sizeof(v));
			if (!isfinite(v))
				continue;
		} else {
			v = (double)(int64_t)(s % 4000000) * 0.01 - 20000;
		}
		const char *out = fmt(v);
		ck_assert_msg(strtod(out, NULL) == v, "%s != %.17g", out, v);
		ck_assert_uint_lt(strlen(out), 32);
	}
}
END_TEST

START_TEST(test_fmt_ints)
{
	char b[24];

	b[dbc_tool_fmt_int(b, INT64_MIN)] = '\0';
	ck_assert_str_eq(b, "-9223372036854775808");
	b[dbc_tool_fmt_uint(b, UINT64_MAX)] = '\0';
	ck_assert_str_eq(b, "18446744073709551615");
	b[dbc_tool_fmt_int(b, 0)] = '\0';
	ck_assert_str_eq(b, "0");
}
END_TEST

START_TEST(test_candump_lines)
{
	struct dbc_tool_frame fr;
	const char *l;

	l = "(1700000000.000000) vcan0 123#0011223344556677";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert_uint_eq(fr.id, 0x123);
	ck_assert(!fr.extended && !fr.fd && !fr.remote);
	ck_assert_uint_eq(fr.len, 8);
	ck_assert_uint_eq(fr.data[7], 0x77);
	ck_assert_uint_eq(fr.ts_len, 17);
	l = "(1700000000.001000) vcan0 18FEF100#00112233\r";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert(fr.extended);
	ck_assert_uint_eq(fr.id, 0x18fef100);
	ck_assert_uint_eq(fr.len, 4);
	l = "(1.5) can1 1A0##10102030405060708090a0b0c";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert(fr.fd);
	ck_assert_uint_eq(fr.len, 12);
	ck_assert_uint_eq(fr.data[11], 0x0c);
	l = "(1.5) can1 123#R";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert(fr.remote);
	l = "(1.5) can1 20000080#0000000000000000";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert(fr.error_frame);
	l = "(1.5) can1 123#";
	ck_assert_int_eq(dbc_tool_parse_candump(l, strlen(l), &fr), 0);
	ck_assert_uint_eq(fr.len, 0);

	static const char *const bad[] = {
		"",
		"1700000000.0 vcan0 123#00",
		"(1.0) vcan0 12#00",		      /* 2 id digits */
		"(1.0) vcan0 123#0",		      /* odd nibble */
		"(1.0) vcan0 123#001122334455667788", /* 9 bytes classic */
		"(1.0) vcan0 12G#00",
		"(1.0) vcan0 123##",
		"(1.0) vcan0 123#00 trailing",
	};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
		ck_assert_msg(dbc_tool_parse_candump(bad[i], strlen(bad[i]), &fr) == -EINVAL, "%s",
			      bad[i]);
}
END_TEST

static const char tool_dbc[] = "BO_ 291 Msg: 2 X\n"
			       " SG_ a : 0|8@1+ (0.5,0) [0|0] \"\" X\n"
			       " SG_ b : 8|8@1- (1,0) [0|0] \"\" X\n"
			       "BO_ 2147483650 Big: 8 X\n"
			       " SG_ S M : 0|8@1+ (1,0) [0|0] \"\" X\n"
			       " SG_ c m1 : 8|8@1+ (1,0) [0|0] \"\" X\n";

/* Decodes one line and returns the JSON written. */
static char *json_of(struct dbc_tool_names *nm, const char *line)
{
	static char out[1024];
	struct dbc_tool_out *o = malloc(sizeof(*o));
	struct dbc_tool_frame fr;
	FILE *f = tmpfile();
	size_t n;

	ck_assert_ptr_nonnull(o);
	ck_assert_ptr_nonnull(f);
	o->f = f;
	o->n = 0;
	ck_assert_int_eq(dbc_tool_parse_candump(line, strlen(line), &fr), 0);
	dbc_tool_decode_json(o, nm, &fr);
	dbc_tool_out_flush(o);
	rewind(f);
	n = fread(out, 1, sizeof(out) - 1, f);
	out[n] = '\0';
	fclose(f);
	free(o);
	return out;
}

START_TEST(test_json_lines)
{
	struct dbc_db *db = NULL;
	struct dbc_tool_names nm;

	ck_assert_int_eq(dbc_parse(tool_dbc, sizeof(tool_dbc) - 1, NULL, &db, NULL), 0);
	ck_assert_int_eq(dbc_tool_names_init(&nm, db), 0);
	ck_assert_str_eq(
		json_of(&nm, "(1700000000.001000) vcan0 123#05FF"),
		"{\"t\": 1700000000.001000, \"id\": 291, \"ext\": false, \"msg\": \"Msg\", "
		"\"signals\": {\"a\": 2.5, \"b\": -1}}\n");
	ck_assert_str_eq(json_of(&nm, "(1.000000) vcan0 00000002#0107000000000000"),
			 "{\"t\": 1.000000, \"id\": 2, \"ext\": true, \"msg\": \"Big\", "
			 "\"signals\": {\"S\": 1, \"c\": 7}}\n");
	ck_assert_str_eq(
		json_of(&nm, "(1.000000) vcan0 00000002#0207000000000000"),
		"{\"t\": 1.000000, \"id\": 2, \"ext\": true, \"msg\": \"Big\", "
		"\"signals\": null, \"error\": \"multiplexer value selects no signal\"}\n");
	ck_assert_str_eq(json_of(&nm, "(1.000000) vcan0 124#00"),
			 "{\"t\": 1.000000, \"id\": 292, \"ext\": false, \"msg\": null, "
			 "\"signals\": null, \"error\": \"unknown id\"}\n");
	ck_assert_str_eq(json_of(&nm, "(1.000000) vcan0 123#05"),
			 "{\"t\": 1.000000, \"id\": 291, \"ext\": false, \"msg\": \"Msg\", "
			 "\"signals\": null, \"error\": \"frame shorter than the message "
			 "length\"}\n");
	dbc_tool_names_free(&nm);
	dbc_free(db);
}
END_TEST

static void write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
}

START_TEST(test_compare_rules)
{
	char e[] = "/tmp/check_dbc_tool_eXXXXXX", a[] = "/tmp/check_dbc_tool_aXXXXXX";
	FILE *devnull = fopen("/dev/null", "w");
	int fe = mkstemp(e), fa = mkstemp(a);

	ck_assert_int_ge(fe, 0);
	ck_assert_int_ge(fa, 0);
	close(fe);
	close(fa);
	write_file(e,
		   "{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": "
		   "1.5, \"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n"
		   "{\"t\": 2.0, \"id\": 9, \"ext\": false, \"msg\": null, \"signals\": null, "
		   "\"error\": \"unknown id\"}\n"
		   "{\"t\": 3.0, \"id\": 1, \"ext\": true, \"msg\": \"M\", \"signals\": null, "
		   "\"error\": \"DecodeError: x\"}\n");
	/* Same values in another order and form, other error texts, msg null for unknown. */
	write_file(a,
		   "{\"t\": 1.0000004, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": "
		   "{\"k\": 3.0, \"i\": \"-inf\", \"n\": NaN, \"x\": 1.5000000001}, \"extra\": 1}\n"
		   "{\"t\": 2.0, \"id\": 9, \"ext\": false, \"msg\": null, \"signals\": {}}\n"
		   "{\"t\": 3.0, \"id\": 1, \"ext\": true, \"msg\": \"M\", \"signals\": null, "
		   "\"error\": \"other\"}\n");
	ck_assert_int_eq(dbc_tool_compare_files(e, a, devnull), 0);
	/* Each rule can fail. */
	static const char *const bad[] = {
		"{\"t\": 1.00001, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": "
		"1.5, "
		"\"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": "
		"1.50001, "
		"\"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": 1.5, "
		"\"n\": 0, \"i\": \"-inf\", \"k\": 3}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": 1.5, "
		"\"n\": \"nan\", \"i\": \"inf\", \"k\": 3}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": 1.5, "
		"\"n\": \"nan\", \"i\": \"-inf\"}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": true, \"msg\": \"M\", \"signals\": {\"x\": 1.5, "
		"\"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n",
		"{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"N\", \"signals\": {\"x\": 1.5, "
		"\"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n",
	};
	const char *rest = "{\"t\": 2.0, \"id\": 9, \"ext\": false, \"msg\": null, \"signals\": "
			   "null, \"error\": \"unknown id\"}\n"
			   "{\"t\": 3.0, \"id\": 1, \"ext\": true, \"msg\": \"M\", \"signals\": "
			   "null, \"error\": \"x\"}\n";
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		char text[1024];

		snprintf(text, sizeof(text), "%s%s", bad[i], rest);
		write_file(a, text);
		ck_assert_msg(dbc_tool_compare_files(e, a, devnull) == 1, "case %zu", i);
	}
	/* A missing line and an expected error that got values. */
	write_file(a, bad[0]);
	ck_assert_int_ge(dbc_tool_compare_files(e, a, devnull), 1);
	write_file(a,
		   "{\"t\": 1.0, \"id\": 1, \"ext\": false, \"msg\": \"M\", \"signals\": {\"x\": "
		   "1.5, \"n\": \"nan\", \"i\": \"-inf\", \"k\": 3}}\n"
		   "{\"t\": 2.0, \"id\": 9, \"ext\": false, \"msg\": \"Q\", \"signals\": {}}\n"
		   "{\"t\": 3.0, \"id\": 1, \"ext\": true, \"msg\": \"M\", \"signals\": {}}\n");
	ck_assert_int_eq(dbc_tool_compare_files(e, a, devnull), 2);
	unlink(e);
	unlink(a);
	fclose(devnull);
}
END_TEST

START_TEST(test_main_status)
{
	char *usage[] = { "suspd-dbc", NULL };
	char *bad_cmd[] = { "suspd-dbc", "frobnicate", "x.dbc", NULL };
	char *missing[] = { "suspd-dbc", "check", "/nonexistent/x.dbc", NULL };
	char *good[] = { "suspd-dbc", "check", "tests/data/dbc/grammar.dbc", NULL };
	char *strict_bad[] = { "suspd-dbc", "check", "--strict", "tests/data/dbc/warn_overlap.dbc",
			       NULL };
	char *enc_unknown[] = { "suspd-dbc", "encode", "tests/data/dbc/grammar.dbc",
				"Status",    "Nope=1", NULL };
	FILE *keep = stderr;

	stderr = fopen("/dev/null", "w");
	ck_assert_int_eq(dbc_tool_main(1, usage), 2);
	ck_assert_int_eq(dbc_tool_main(3, bad_cmd), 2);
	ck_assert_int_eq(dbc_tool_main(3, missing), 1);
	ck_assert_int_eq(dbc_tool_main(4, strict_bad), 1);
	ck_assert_int_eq(dbc_tool_main(5, enc_unknown), 1);
	fclose(stderr);
	stderr = keep;
	FILE *keep_out = stdout;
	stdout = fopen("/dev/null", "w");
	ck_assert_int_eq(dbc_tool_main(3, good), 0);
	fclose(stdout);
	stdout = keep_out;
}
END_TEST

static Suite *dbc_tool_suite(void)
{
	Suite *s = suite_create("dbc_tool");
	TCase *tc;

	tc = tcase_create("format");
	tcase_add_test(tc, test_fmt_double_vectors);
	tcase_add_test(tc, test_fmt_double_roundtrip);
	tcase_add_test(tc, test_fmt_ints);
	tcase_set_timeout(tc, 30);
	suite_add_tcase(s, tc);
	tc = tcase_create("decode");
	tcase_add_test(tc, test_candump_lines);
	tcase_add_test(tc, test_json_lines);
	suite_add_tcase(s, tc);
	tc = tcase_create("compare");
	tcase_add_test(tc, test_compare_rules);
	suite_add_tcase(s, tc);
	tc = tcase_create("main");
	tcase_add_test(tc, test_main_status);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(dbc_tool_suite)
