/* SPDX-License-Identifier: MIT */
/*
 * check_main: the one main() of every Check program (tests/unit/check_*.c, sim/tests/
 * check_sim_*.c). A test file builds its suite in `static Suite *NAME_suite(void)` and ends with
 * CHECK_MAIN(NAME_suite). The program runs every test of the suite with Check's normal output
 * (its last line "N%: Checks: N, Failures: N, Errors: N" is the summary tests/run-unit parses)
 * and exits EXIT_SUCCESS when none failed, EXIT_FAILURE otherwise. Fork mode is Check's: the
 * CK_FORK environment variable decides (tests/run-unit sets CK_FORK=yes), except under
 * CHECK_MAIN_FORKED, for suites whose tests must run in a child process of their own whatever
 * CK_FORK says (they exit or crash on purpose).
 */
#ifndef SUSPD_CHECK_MAIN_H
#define SUSPD_CHECK_MAIN_H

#include <check.h>
#include <stdbool.h>
#include <stdlib.h>

/* Runs suite s (the runner frees it); always_fork forces CK_FORK. Returns the exit status. */
static inline int check_main_run(Suite *s, bool always_fork)
{
	SRunner *sr = srunner_create(s);
	int failed;

	if (always_fork)
		srunner_set_fork_status(sr, CK_FORK);
	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

#define CHECK_MAIN(make_suite)                                                                     \
	int main(void)                                                                             \
	{                                                                                          \
		return check_main_run(make_suite(), false);                                        \
	}

#define CHECK_MAIN_FORKED(make_suite)                                                              \
	int main(void)                                                                             \
	{                                                                                          \
		return check_main_run(make_suite(), true);                                         \
	}

#endif /* SUSPD_CHECK_MAIN_H */
