/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of suspctl: each subcommand called in-process through suspctl_main() with
 * memory streams (text and JSON, physics.md's worked values), the usage errors and their exit
 * status, and one run of the built program ($B/bin/suspctl, B defaulting to build/host).
 */
#include "tools/suspctl.h"

#include <check.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

struct run {
	int rc;
	char *out;
	char *err;
};

static struct run run_argv(int argc, char **argv)
{
	struct run r = { 0 };
	size_t on = 0, en = 0;
	FILE *out = open_memstream(&r.out, &on);
	FILE *err = open_memstream(&r.err, &en);

	ck_assert_ptr_nonnull(out);
	ck_assert_ptr_nonnull(err);
	r.rc = suspctl_main(argc, argv, out, err);
	fclose(out);
	fclose(err);
	return r;
}

#define RUN(...)                                                                                   \
	({                                                                                         \
		char *argv_[] = { "suspctl", __VA_ARGS__, NULL };                                  \
		run_argv((int)(sizeof(argv_) / sizeof(argv_[0])) - 1, argv_);                      \
	})

static void run_free(struct run *r)
{
	free(r->out);
	free(r->err);
}

/* The number after "key": in a JSON object; NaN if absent. */
static double json_get(const char *json, const char *key)
{
	char pat[64];
	const char *p;

	snprintf(pat, sizeof(pat), "\"%s\":", key);
	p = strstr(json, pat);
	return p ? strtod(p + strlen(pat), NULL) : NAN;
}

START_TEST(test_sag_example)
{
	struct run r = RUN("sag", "--l1", "510", "--l2", "488", "--l3", "492", "--travel", "80");

	ck_assert_int_eq(r.rc, 0);
	ck_assert_ptr_nonnull(strstr(r.out, "sag:      20.0 mm = 25.0 % of 80.0 mm travel\n"));
	ck_assert_ptr_nonnull(strstr(r.out, "verdict:  sag is in the band\n"));
	ck_assert_str_eq(r.err, "");
	run_free(&r);
	r = RUN("sag", "--json", "--l1=510", "--l2=488", "--l3=492", "--travel=80");
	ck_assert_int_eq(r.rc, 0);
	ck_assert_double_eq_tol(json_get(r.out, "sag_mm"), 20.0, 1e-9);
	ck_assert_double_eq_tol(json_get(r.out, "sag_pct"), 25.0, 1e-9);
	ck_assert_double_eq_tol(json_get(r.out, "stiction_mm"), 4.0, 1e-9);
	ck_assert_double_eq_tol(json_get(r.out, "target_mid_mm"), 22.0, 1e-9);
	ck_assert_ptr_nonnull(strstr(r.out, "\"style\":\"street\""));
	ck_assert_ptr_nonnull(strstr(r.out, "\"verdict\":\"in band\""));
	ck_assert(r.out[0] == '{' && strcmp(r.out + strlen(r.out) - 2, "}\n") == 0);
	run_free(&r);
	/* for racing the same sag is too little */
	r = RUN("--json", "sag", "--l1", "510", "--l2", "488", "--l3", "492", "--travel", "80",
		"--style", "race");
	ck_assert_int_eq(r.rc, 0);
	ck_assert_ptr_nonnull(strstr(r.out, "\"verdict\":\"reduce preload\""));
	ck_assert_double_eq_tol(json_get(r.out, "change_to_mid_mm"), 0.315 * 80 - 20, 1e-9);
	run_free(&r);
	/* 40 % is a spring swap */
	r = RUN("sag", "--l1", "510", "--l2", "478", "--l3", "478", "--travel", "80");
	ck_assert_int_eq(r.rc, 0);
	ck_assert_ptr_nonnull(strstr(r.out, "spring too soft"));
	run_free(&r);
}
END_TEST

START_TEST(test_spring)
{
	struct run r = RUN("--json", "spring", "--rate", "70", "--mass", "52");

	ck_assert_int_eq(r.rc, 0);
	ck_assert_double_eq_tol(json_get(r.out, "f_n_hz"), 5.84, 0.005);
	ck_assert_double_eq_tol(json_get(r.out, "wheel_rate_n_per_mm"), 70.0, 1e-9);
	ck_assert_double_eq_tol(json_get(r.out, "band_lo_deflection_mm"), 39.8, 0.05);
	ck_assert_double_eq_tol(json_get(r.out, "band_hi_deflection_mm"), 15.5, 0.05);
	ck_assert_ptr_nonnull(strstr(r.out, "\"in_band\":false"));
	run_free(&r);
	r = RUN("spring", "--rate", "25", "--mass", "52");
	ck_assert_int_eq(r.rc, 0);
	ck_assert_ptr_nonnull(strstr(r.out, "ride frequency:    3.49 Hz with 52.0 kg (inside"));
	ck_assert_ptr_nonnull(strstr(r.out, "2.5 Hz needs 39.8 mm, 4.0 Hz needs 15.5 mm"));
	run_free(&r);
	/* leverage: 60 N/mm at 2.5 is 9.6 N/mm at the wheel; deflection m g / k */
	r = RUN("spring", "--json", "--rate", "60", "--mass", "40", "--lr", "2.5");
	ck_assert_double_eq_tol(json_get(r.out, "wheel_rate_n_per_mm"), 9.6, 1e-9);
	ck_assert_double_eq_tol(json_get(r.out, "static_deflection_mm"), 40 * 9.81 / 9.6, 1e-6);
	ck_assert_double_eq_tol(json_get(r.out, "shock_deflection_mm"), 40 * 9.81 / 9.6 / 2.5,
				1e-6);
	run_free(&r);
}
END_TEST

START_TEST(test_wheel_rate)
{
	struct run r = RUN("wheel-rate", "--spring", "60", "--lr", "2.5");

	ck_assert_int_eq(r.rc, 0);
	ck_assert_str_eq(r.out, "wheel rate: 9.60 N/mm (60.0 N/mm / 2.50^2)\n");
	run_free(&r);
	r = RUN("wheel-rate", "--json", "--spring", "60", "--lr", "2.5");
	ck_assert_str_eq(r.out, "{\"spring_rate_n_per_mm\":60,\"leverage_ratio\":2.5,\"wheel_rate_"
				"n_per_mm\":9.6}\n");
	run_free(&r);
}
END_TEST

struct bad_usage {
	const char *args[12];
	const char *msg;
};

static const struct bad_usage bad[] = {
	{ { NULL }, "usage: suspctl" },
	{ { "frobnicate" }, "suspctl: unknown command 'frobnicate'" },
	{ { "advise", "--config", "x", "--sag-mm", "20" }, "unknown command 'advise'" },
	{ { "sag", "--l1", "510", "--l2", "488", "--l3", "492" }, "sag: --travel is required" },
	{ { "sag", "--l1", "5l0", "--l2", "488", "--l3", "492", "--travel", "80" },
	  "sag: --l1: '5l0' is not a number" },
	{ { "sag", "--l1", "480", "--l2", "488", "--l3", "492", "--travel", "80" },
	  "L2 and L3 must not exceed L1" },
	{ { "sag", "--l1", "510", "--l2", "488", "--l3", "492", "--travel", "15" },
	  "sag 20 mm is not below --travel 15 mm" },
	{ { "sag", "--l1", "510", "--l2", "488", "--l3", "492", "--travel", "80", "--style",
	    "comfy" },
	  "--style: 'comfy' is not one of street, race, heavy" },
	{ { "spring", "--rate", "-3", "--mass", "52" }, "--rate: -3 must be > 0" },
	{ { "spring", "--rate", "50", "--mass" }, "--mass needs a value" },
	{ { "spring", "--rate", "50", "--rate", "60", "--mass", "5" }, "--rate given twice" },
	{ { "wheel-rate", "--spring", "60", "--leverage", "2" }, "unknown option '--leverage'" },
	{ { "wheel-rate", "60" }, "unexpected argument '60'" },
};

START_TEST(test_bad_usage)
{
	char *argv[16] = { "suspctl" };
	int argc = 1, k;
	struct run r;

	for (k = 0; bad[_i].args[k]; k++)
		argv[argc++] = (char *)bad[_i].args[k];
	argv[argc] = NULL;
	r = run_argv(argc, argv);
	ck_assert_int_eq(r.rc, 2);
	ck_assert_msg(strstr(r.err, bad[_i].msg) != NULL, "stderr: '%s'", r.err);
	ck_assert_str_eq(r.out, "");
	run_free(&r);
}
END_TEST

START_TEST(test_help)
{
	struct run r = RUN("--help");

	ck_assert_int_eq(r.rc, 0);
	ck_assert_ptr_nonnull(strstr(r.out, "wheel-rate --spring N_PER_MM --lr RATIO"));
	/* not offered until they work */
	ck_assert_ptr_null(strstr(r.out, "advise"));
	ck_assert_ptr_null(strstr(r.out, "replay"));
	run_free(&r);
}
END_TEST

START_TEST(test_program)
{
	const char *b = getenv("B");
	char path[512], buf[512];
	int pipefd[2], status;
	ssize_t n;
	size_t got = 0;
	pid_t pid;

	const char *fork_mode = getenv("CK_FORK");

	snprintf(path, sizeof(path), "%s/bin/suspctl", b && *b ? b : "build/host");
	if (access(path, X_OK) != 0) {
		fprintf(stderr, "check_suspctl: %s not built, program test not run\n", path);
		return;
	}
	/* CK_FORK=no is how tests/check-cross runs under qemu-user, where fork() hangs. */
	if (fork_mode && strcmp(fork_mode, "no") == 0) {
		fprintf(stderr, "check_suspctl: CK_FORK=no, program test not run\n");
		return;
	}
	ck_assert_int_eq(pipe(pipefd), 0);
	pid = fork();
	ck_assert_int_ge(pid, 0);
	if (pid == 0) {
		dup2(pipefd[1], 1);
		close(pipefd[0]);
		execl(path, "suspctl", "--json", "wheel-rate", "--spring", "60", "--lr", "2.5",
		      (char *)NULL);
		_exit(127);
	}
	close(pipefd[1]);
	while ((n = read(pipefd[0], buf + got, sizeof(buf) - 1 - got)) > 0)
		got += (size_t)n;
	buf[got] = '\0';
	close(pipefd[0]);
	ck_assert_int_eq(waitpid(pid, &status, 0), pid);
	ck_assert(WIFEXITED(status));
	if (WEXITSTATUS(status) == 127) {
		/* exec failed: e.g. a cross-built program without binfmt_misc */
		fprintf(stderr, "check_suspctl: cannot run %s here, program test not run\n", path);
		return;
	}
	ck_assert_int_eq(WEXITSTATUS(status), 0);
	ck_assert_double_eq_tol(json_get(buf, "wheel_rate_n_per_mm"), 9.6, 1e-9);
	/* and the usage exit status */
	pid = fork();
	ck_assert_int_ge(pid, 0);
	if (pid == 0) {
		int devnull = open("/dev/null", O_WRONLY);

		dup2(devnull, 2);
		execl(path, "suspctl", "sag", (char *)NULL);
		_exit(127);
	}
	ck_assert_int_eq(waitpid(pid, &status, 0), pid);
	ck_assert_int_eq(WEXITSTATUS(status), 2);
}
END_TEST

static Suite *suspctl_suite(void)
{
	Suite *s = suite_create("suspctl");
	TCase *tc = tcase_create("commands");

	tcase_add_test(tc, test_sag_example);
	tcase_add_test(tc, test_spring);
	tcase_add_test(tc, test_wheel_rate);
	tcase_add_test(tc, test_help);
	tcase_add_test(tc, test_program);
	suite_add_tcase(s, tc);
	tc = tcase_create("usage");
	tcase_add_loop_test(tc, test_bad_usage, 0, (int)(sizeof(bad) / sizeof(bad[0])));
	suite_add_tcase(s, tc);
	return s;
}

int main(void)
{
	SRunner *sr = srunner_create(suspctl_suite());
	int failed;

	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
