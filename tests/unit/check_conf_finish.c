/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of map/conf's conf_finish(), the last loading step, without libconfig or a file:
 * the DBC cycle times go only into the roles whose file did not set cycle_ms (0 keeps the
 * value), and a cross-check failure is one error in the file's terms (keys, ms, the limit)
 * at the line of the key or, when the key has no line of its own, of its group. Links only the
 * pure rings.
 */
#include "map/conf.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct conf c;
static struct conf_errors errs;

static void setup(void)
{
	memset(&c, 0, sizeof(c));
	memset(&errs, 0, sizeof(errs));
	snprintf(c.file, sizeof(c.file), "x.conf");
	ctl_params_default(&c.ctl);
}

START_TEST(test_cycle_times)
{
	uint32_t cycle_us[CTL_SIG_COUNT] = { 0 };

	cycle_us[CTL_SIG_STROKE0] = 2000; /* from the DBC, file silent: taken */
	cycle_us[CTL_SIG_SPEED] = 20000;  /* from the DBC, but the file set cycle_ms: kept */
	c.in[CTL_SIG_SPEED].cycle_set = true;
	c.ctl.sig[CTL_SIG_SPEED].cycle_us = 25000;
	c.ctl.sig[CTL_SIG_TEMP0].cycle_us = 777000; /* the DBC has none (0): kept */
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), 0);
	ck_assert_uint_eq(errs.count, 0);
	ck_assert_uint_eq(c.ctl.sig[CTL_SIG_STROKE0].cycle_us, 2000);
	ck_assert_uint_eq(c.ctl.sig[CTL_SIG_SPEED].cycle_us, 25000);
	ck_assert_uint_eq(c.ctl.sig[CTL_SIG_TEMP0].cycle_us, 777000);
}
END_TEST

START_TEST(test_core_check_names_group)
{
	uint32_t cycle_us[CTL_SIG_COUNT] = { 0 };
	char want[256];

	c.in[CTL_SIG_STROKE0].group_line = 5;
	c.ctl.sig[CTL_SIG_STROKE0].timeout_us = c.ctl.ftt_us; /* leaves no time to react */
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), -EINVAL);
	ck_assert_uint_eq(errs.count, 1);
	snprintf(want, sizeof(want),
		 "x.conf:5: 'inputs.stroke_front.timeout_ms' = %u ms plus 'failsafe.reaction_ms' = "
		 "%u ms exceeds 'failsafe.ftt_ms' = %u ms (default): the timeout may be at most %u "
		 "ms\n",
		 c.ctl.ftt_us / 1000, c.ctl.reaction_us / 1000, c.ctl.ftt_us / 1000,
		 (c.ctl.ftt_us - c.ctl.reaction_us) / 1000);
	ck_assert_str_eq(errs.text, want);
}
END_TEST

START_TEST(test_core_check_unknown_line)
{
	uint32_t cycle_us[CTL_SIG_COUNT] = { 0 };

	/* the group was not in the file (a default failed): line 1 */
	c.ctl.sig[CTL_SIG_STROKE0].timeout_us = c.ctl.ftt_us;
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), -EINVAL);
	ck_assert_int_eq(strncmp(errs.text, "x.conf:1: 'inputs.stroke_front.timeout_ms' = ", 45),
			 0);
}
END_TEST

/* A limit only the core checks (a value the file's tables would already refuse, set here
 * directly) still comes out in the file's key, at its group's line. */
START_TEST(test_core_check_in_file_terms)
{
	uint32_t cycle_us[CTL_SIG_COUNT] = { 0 };

	c.group_line[CONF_GROUP_ROUGHNESS] = 40;
	c.ctl.rough_tau_s = 0.01;
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), -EINVAL);
	ck_assert_str_eq(errs.text, "x.conf:40: 'roughness.tau_s' = 0.01: must be within 0.05..600 "
				    "s (the control core's check)\n");
	memset(&errs, 0, sizeof(errs));
	c.ctl.rough_tau_s = 2.0;
	c.ctl.axle[1].damper.viscous_frac = 2.0;
	c.group_line[CONF_GROUP_VEHICLE] = 7;
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), -EINVAL);
	ck_assert_str_eq(errs.text, "x.conf:7: 'vehicle.rear.damper.viscous_frac' = 2: must be "
				    "within 0..1 (the control core's check)\n");
	/* the front law through the pitch without the preview */
	memset(&errs, 0, sizeof(errs));
	c.ctl.axle[1].damper.viscous_frac = 1.0;
	c.ctl.pitch_inertia_kgm2 = 18.0;
	c.ctl.preview_pitch_ratio = 1.0;
	ck_assert_int_eq(conf_finish(&c, cycle_us, &errs), -EINVAL);
	ck_assert_str_eq(errs.text, "x.conf:7: 'vehicle.front.preview_pitch_ratio' = 1: needs the "
				    "preview on, pitch_inertia_kgm2 and both sprung masses above 0 "
				    "(the control core's check)\n");
}
END_TEST

static Suite *conf_finish_suite(void)
{
	Suite *s = suite_create("conf_finish");
	TCase *tc = tcase_create("finish");

	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, test_cycle_times);
	tcase_add_test(tc, test_core_check_names_group);
	tcase_add_test(tc, test_core_check_unknown_line);
	tcase_add_test(tc, test_core_check_in_file_terms);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(conf_finish_suite)
