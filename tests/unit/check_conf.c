/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the configuration loader: the shipped file loads, defaults apply, and each
 * invalid fixture is rejected with "file:line: message" naming the setting and the value.
 */
#include <check.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shell/cansock.h"
#include "shell/conf.h"

static const char *conf_dir(void)
{
	const char *d = getenv("SUSPD_TEST_DATA");

	return d ? d : "tests/data";
}

static int load(const char *name, struct conf *c, struct conf_errors *e)
{
	char path[512];

	snprintf(path, sizeof(path), "%s/conf/%s", conf_dir(), name);
	memset(e, 0, sizeof(*e));
	return conf_load(path, c, e);
}

START_TEST(test_shipped_config_loads)
{
	struct conf c;
	struct conf_errors e = { .len = 0 };

	ck_assert_int_eq(conf_load("config/suspd.conf", &c, &e), 0);
	ck_assert_str_eq(c.interface, "vcan0");
	ck_assert_uint_eq(c.heartbeat_id, 0x3F0);
	ck_assert_uint_eq(c.heartbeat_period_ms, 100);
	ck_assert_uint_eq(e.count, 0);
}
END_TEST

START_TEST(test_defaults)
{
	struct conf c;
	struct conf_errors e;

	ck_assert_int_eq(load("good-defaults.conf", &c, &e), 0);
	ck_assert_str_eq(c.interface, "vcan0");
	ck_assert_uint_eq(c.heartbeat_period_ms, 100);
}
END_TEST

struct bad_case {
	const char *file;
	const char *expect; /* substring of the error text */
};

static const struct bad_case bad_cases[] = {
	{ "bad-unknown-key.conf", "bad-unknown-key.conf:4: unknown setting 'heartbeat.perod_ms'" },
	{ "bad-range.conf",
	  "bad-range.conf:3: 'heartbeat.period_ms' must be in 10..10000, found 5" },
	{ "bad-type.conf", "bad-type.conf:2: 'interface' must be a string" },
	{ "bad-syntax.conf", "bad-syntax.conf:3: syntax error" },
};

START_TEST(test_bad_files)
{
	const struct bad_case *bc = &bad_cases[_i];
	struct conf c;
	struct conf_errors e;

	memset(&c, 0x5a, sizeof(c));
	ck_assert_int_eq(load(bc->file, &c, &e), -EINVAL);
	ck_assert_msg(strstr(e.text, bc->expect), "%s: got '%s'", bc->file, e.text);
	ck_assert_uint_ge(e.count, 1);
	/* Nothing is written on failure. */
	ck_assert_uint_eq((unsigned char)c.interface[0], 0x5a);
}
END_TEST

START_TEST(test_missing_file)
{
	struct conf c;
	struct conf_errors e;

	ck_assert_int_eq(load("does-not-exist.conf", &c, &e), -ENOENT);
	ck_assert_ptr_nonnull(strstr(e.text, "cannot open"));
}
END_TEST

START_TEST(test_ifname_valid)
{
	ck_assert(cansock_ifname_valid("vcan0"));
	ck_assert(cansock_ifname_valid("can-hat_1"));
	ck_assert(cansock_ifname_valid("abcdefghijklmno")); /* 15 characters: the limit */
	ck_assert(!cansock_ifname_valid("abcdefghijklmnop"));
	ck_assert(!cansock_ifname_valid(""));
	ck_assert(!cansock_ifname_valid("a/b"));
	ck_assert(!cansock_ifname_valid("a b"));
	ck_assert(!cansock_ifname_valid(NULL));
}
END_TEST

int main(void)
{
	Suite *s = suite_create("conf");
	TCase *tc = tcase_create("load");
	SRunner *sr;
	int failed;

	tcase_add_test(tc, test_shipped_config_loads);
	tcase_add_test(tc, test_defaults);
	tcase_add_loop_test(tc, test_bad_files, 0, (int)(sizeof(bad_cases) / sizeof(bad_cases[0])));
	tcase_add_test(tc, test_missing_file);
	tcase_add_test(tc, test_ifname_valid);
	suite_add_tcase(s, tc);
	sr = srunner_create(s);
	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
