/* SPDX-License-Identifier: MIT */
/*
 * sim_cli: exit status 2 for usage errors, 1 for unreadable or invalid files, 0 for a run,
 * passive and with the control core; the metrics go to stdout.
 */
#include "tests/unit/check_main.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/sim_cli.h"

static int run(int argc, const char *const *argv)
{
	char *args[16];
	int rc;

	for (int i = 0; i < argc; i++)
		args[i] = strdup(argv[i]);
	args[argc] = NULL;
	/* Keep Check's output clean: the metrics and messages go to /dev/null. */
	ck_assert_ptr_nonnull(freopen("/dev/null", "w", stdout));
	ck_assert_ptr_nonnull(freopen("/dev/null", "w", stderr));
	rc = sim_cli_main(argc, args);
	for (int i = 0; i < argc; i++)
		free(args[i]);
	return rc;
}

START_TEST(test_usage)
{
	static const char *const none[] = { "scooter-sim" };
	static const char *const what[] = { "scooter-sim", "fly" };
	static const char *const noscn[] = { "scooter-sim", "offline" };
	static const char *const badfix[] = { "scooter-sim", "offline", "--scenario",
					      "x",	     "--fixed", "2" };
	static const char *const badcls[] = { "scooter-sim", "offline", "--scenario",
					      "x",	     "--class", "Z" };
	static const char *const badsteps[] = { "scooter-sim", "sweep",	  "--scenario",
						"x",	       "--steps", "1" };

	ck_assert_int_eq(run(1, none), 2);
	ck_assert_int_eq(run(2, what), 2);
	ck_assert_int_eq(run(2, noscn), 2);
	ck_assert_int_eq(run(6, badfix), 2);
	ck_assert_int_eq(run(6, badcls), 2);
	ck_assert_int_eq(run(6, badsteps), 2);
}
END_TEST

/* --help and --version: exit 0 at the top and in every command (the tools suite checks what
 * they print); a stray argument after validate is a usage error. */
START_TEST(test_help_version)
{
	static const char *const cmds[] = { NULL,    "validate", "offline",    "bus",
					    "sweep", "truth",	 "ride-bench", "tune" };
	static const char *const opts[] = { "--help", "--version" };
	static const char *const stray[] = { "scooter-sim", "validate", "now" };

	for (size_t c = 0; c < sizeof(cmds) / sizeof(cmds[0]); c++)
		for (size_t o = 0; o < 2; o++) {
			const char *argv[] = { "scooter-sim", cmds[c] ? cmds[c] : opts[o],
					       opts[o] };

			ck_assert_msg(run(cmds[c] ? 3 : 2, argv) == 0, "%s %s",
				      cmds[c] ? cmds[c] : "", opts[o]);
		}
	ck_assert_int_eq(run(3, stray), 2);
}
END_TEST

START_TEST(test_files)
{
	static const char *const missing[] = { "scooter-sim", "offline", "--scenario",
					       "/nonexistent.scn" };
	static const char *const badveh[] = { "scooter-sim", "offline",
					      "--scenario",  "sim/scenarios/bump.scn",
					      "--vehicle",   "/nonexistent.conf" };

	ck_assert_int_eq(run(4, missing), 1);
	ck_assert_int_eq(run(6, badveh), 1);
}
END_TEST

START_TEST(test_runs)
{
	static const char *const passive[] = { "scooter-sim", "offline",
					       "--scenario",  "sim/scenarios/bump.scn",
					       "--fixed",     "0.3",
					       "--speed",     "15" };
	static const char *const core[] = { "scooter-sim",
					    "offline",
					    "--scenario",
					    "sim/scenarios/random.scn",
					    "--ctl",
					    "--class",
					    "B",
					    "--seed",
					    "4" };

	ck_assert_int_eq(run(8, passive), 0);
	ck_assert_int_eq(run(9, core), 0);
}
END_TEST

START_TEST(test_ride_bench)
{
	static const char *const badcls[] = { "scooter-sim", "ride-bench", "--classes", "BZ" };
	static const char *const badspd[] = { "scooter-sim", "ride-bench", "--speeds", "10,x" };
	static const char *const extra[] = { "scooter-sim", "ride-bench", "junk" };
	static const char *const nodir[] = { "scooter-sim", "ride-bench", "--dir", "/nonexistent" };
	static const char *const novehicles[] = { "scooter-sim", "ride-bench", "--vehicles", "," };
	static const char *const many[] = { "scooter-sim", "ride-bench", "--vehicles",
					    "a,b,c,d,e,f,g,h,i" };
	static const char *const badveh[] = { "scooter-sim", "ride-bench", "--vehicle",
					      "/nonexistent.conf" };
	static const char *const small[] = { "scooter-sim", "ride-bench", "--classes",
					     "D",	    "--speeds",	  "45",
					     "--steps",	    "2",	  "--brief" };
	char *args[10], line[256], last[256] = "";
	FILE *f;

	ck_assert_int_eq(run(4, badcls), 2);
	ck_assert_int_eq(run(4, badspd), 2);
	ck_assert_int_eq(run(3, extra), 2);
	ck_assert_int_eq(run(4, nodir), 1);
	ck_assert_int_eq(run(4, novehicles), 2);
	ck_assert_int_eq(run(4, many), 2);
	ck_assert_int_eq(run(4, badveh), 1);
	/* A one-class, one-speed matrix: exit 0 and the summary line last. */
	for (int i = 0; i < 9; i++)
		args[i] = strdup(small[i]);
	args[9] = NULL;
	ck_assert_ptr_nonnull(freopen("ride-bench.out", "w", stdout));
	ck_assert_int_eq(sim_cli_main(9, args), 0);
	fflush(stdout);
	for (int i = 0; i < 9; i++)
		free(args[i]);
	f = fopen("ride-bench.out", "r");
	ck_assert_ptr_nonnull(f);
	while (fgets(line, sizeof(line), f))
		memcpy(last, line, sizeof(line));
	fclose(f);
	unlink("ride-bench.out");
	ck_assert_msg(strncmp(last, "ride-bench: comfort ", 20) == 0, "last line '%s'", last);
	ck_assert_ptr_nonnull(
		strstr(last, " vs best fixed setting (classes C-E); curb bottom-outs "));
}
END_TEST

static Suite *sim_cli_suite(void)
{
	Suite *s = suite_create("sim_cli");
	TCase *tc = tcase_create("cli");

	/* the limit catches a hang, not a slow host: test_ride_bench rides a small matrix, which
	 * took over 30 s at load 10 on two cores */
	tcase_set_timeout(tc, 120);
	tcase_add_test(tc, test_usage);
	tcase_add_test(tc, test_help_version);
	tcase_add_test(tc, test_files);
	tcase_add_test(tc, test_runs);
	tcase_add_test(tc, test_ride_bench);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN_FORKED(sim_cli_suite)
