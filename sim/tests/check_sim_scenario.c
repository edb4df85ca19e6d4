/* SPDX-License-Identifier: MIT */
/*
 * sim_scenario: parsing of settings, speed points, braking events and road segments; the
 * speed profile with constant deceleration while braking; overrides; error lines; and every
 * shipped scenario parses and builds.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_scenario.h"

START_TEST(test_parse_and_profile)
{
	static const char text[] = "vehicle = naked\n"
				   "seed = 9\n"
				   "length_m = 150\n"
				   "temperature_c = 40\n"
				   "speed 0 36\n"
				   "brake 50 5 18\n"
				   "speed 120 36\n"
				   "road iso D 0 150\n"
				   "road bump 30 0.08\n"
				   "road pothole 60 0.05 0.8\n"
				   "road curb_drop 90 0.1\n";
	struct sim_scenario sc;
	struct sim_err err = { 0 };
	double a, v0 = 10.0, v1 = 5.0, end = 50.0 + (v0 * v0 - v1 * v1) / (2.0 * 5.0);

	ck_assert_msg(sim_scenario_parse(text, NULL, &sc, &err) == 0, "%d: %s", err.line, err.msg);
	ck_assert_str_eq(sc.vehicle, "naked");
	ck_assert_uint_eq(sc.seed, 9);
	ck_assert_double_eq(sc.length_m, 150.0);
	ck_assert_double_eq(sc.temp_c, 40.0);
	ck_assert_uint_eq(sc.road.n, 4);
	ck_assert_int_eq(sc.road.seg[0].cls, 3);
	ck_assert_uint_eq(sc.road.seg[0].seed, 9);
	ck_assert_double_eq(sc.road.seg[2].length_m, 0.8);
	ck_assert_int_eq(sc.road.seg[3].kind, SIM_ROAD_CURB_DROP);
	/* Before braking: 36 km/h steady. */
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 20.0, &a), v0, 1e-9);
	ck_assert_double_eq(a, 0.0);
	/* While braking: v^2 = v0^2 - 2 d (x - x0), constant deceleration. */
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 55.0, &a),
				sqrt(v0 * v0 - 2.0 * 5.0 * 5.0), 1e-9);
	ck_assert_double_eq_tol(a, -5.0, 1e-9);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, end, NULL), v1, 1e-9);
	/* Then up again to 36 km/h at 120 m. */
	ck_assert_double_gt(sim_scenario_speed_at(&sc, 100.0, &a), v1);
	ck_assert_double_gt(a, 0.0);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 140.0, NULL), v0, 1e-9);

	ck_assert_int_eq(sim_scenario_set_speed(&sc, 18.0), -EINVAL);
	ck_assert_int_eq(sim_scenario_set_speed(&sc, 54.0), 0);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 10.0, NULL), 15.0, 1e-9);
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 52.0, &a),
				sqrt(15.0 * 15.0 - 2.0 * 5.0 * 2.0), 1e-9);
	sim_scenario_set_class(&sc, 1);
	ck_assert_int_eq(sc.road.seg[0].cls, 1);
	sim_scenario_free(&sc);
}
END_TEST

START_TEST(test_errors)
{
	/* Vector table: text, line expected, a word of the message. */
	static const struct {
		const char *text;
		int line;
		const char *word;
	} cases[] = {
		{ "seed = 1\nwobble 3\n", 2, "unknown statement" },
		{ "road iso Q 0 10\n", 1, "not A-H" },
		{ "\n\nroad bump 10 0.9\n", 3, "out of range" },
		{ "speed 0\n", 1, "usage" },
		{ "colour = red\n", 1, "unknown key" },
		{ "speed 0 10\nbrake 5 3 20\n", 2, "not below" },
		{ "road hill 0 3\n", 1, "road kind" },
		{ "length_m = -3\n", 1, "out of range" },
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct sim_scenario sc;
		struct sim_err err = { 0 };

		ck_assert_int_eq(sim_scenario_parse(cases[i].text, NULL, &sc, &err), -EINVAL);
		ck_assert_int_eq(err.line, cases[i].line);
		ck_assert_msg(strstr(err.msg, cases[i].word), "case %zu: '%s'", i, err.msg);
	}
}
END_TEST

START_TEST(test_brake_to_stop)
{
	struct sim_scenario sc;
	struct sim_err err;

	ck_assert_int_eq(sim_scenario_parse("speed 0 18\nbrake 10 2.5 0\n", NULL, &sc, &err), 0);
	/* 5 m/s to 0 at 2.5 m/s^2: 5 m. */
	ck_assert_double_eq_tol(sim_scenario_speed_at(&sc, 12.5, NULL), sqrt(25.0 - 12.5), 1e-9);
	ck_assert_double_eq(sim_scenario_speed_at(&sc, 15.0, NULL), 0.0);
	ck_assert_double_eq(sim_scenario_speed_at(&sc, 30.0, NULL), 0.0);
}
END_TEST

START_TEST(test_dropouts)
{
	struct sim_scenario sc;
	struct sim_err err = { 0 };

	ck_assert_int_eq(sim_scenario_parse("dropout stroke_front 10 5\ndropout speed 12 10\n",
					    NULL, &sc, &err),
			 0);
	ck_assert_uint_eq(sim_scenario_dropped(&sc, 9.99), 0);
	ck_assert_uint_eq(sim_scenario_dropped(&sc, 10.0), SIM_DROP_STROKE_F);
	ck_assert_uint_eq(sim_scenario_dropped(&sc, 13.0), SIM_DROP_STROKE_F | SIM_DROP_SPEED);
	ck_assert_uint_eq(sim_scenario_dropped(&sc, 15.0), SIM_DROP_SPEED);
	ck_assert_uint_eq(sim_scenario_dropped(&sc, 22.0), 0);
	ck_assert_int_eq(sim_scenario_parse("\ndropout fork 1 2\n", NULL, &sc, &err), -EINVAL);
	ck_assert_int_eq(err.line, 2);
	ck_assert_int_eq(sim_scenario_parse("dropout speed 1\n", NULL, &sc, &err), -EINVAL);
}
END_TEST

START_TEST(test_shipped_scenarios)
{
	static const char *const files[] = { "random",	"bump",	 "pothole",   "curb",
					     "braking", "mixed", "motorcycle" };

	for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
		struct sim_scenario sc;
		struct sim_err err = { 0 };
		char path[128];

		snprintf(path, sizeof(path), "sim/scenarios/%s.scn", files[i]);
		ck_assert_msg(sim_scenario_load(path, &sc, &err) == 0, "%s:%d: %s", path, err.line,
			      err.msg);
		ck_assert_int_eq(sim_scenario_build(&sc), 0);
		ck_assert_double_gt(sc.length_m, 10.0);
		sim_scenario_free(&sc);
	}
}
END_TEST

static Suite *sim_scenario_suite(void)
{
	Suite *s = suite_create("sim_scenario");
	TCase *tc = tcase_create("scenario");

	tcase_add_test(tc, test_parse_and_profile);
	tcase_add_test(tc, test_errors);
	tcase_add_test(tc, test_brake_to_stop);
	tcase_add_test(tc, test_dropouts);
	tcase_add_test(tc, test_shipped_scenarios);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_scenario_suite)
