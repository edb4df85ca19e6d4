/* SPDX-License-Identifier: MIT */
/*
 * Table-driven test of wrong configurations (issue 14): each case is one drop-in added to
 * tests/data/conf/table-base.conf (a frozen copy of the shipped file, so its lines are stable)
 * through the folder base.d/, loaded with conf_load_all() as suspd -n does. Each case names the
 * exact error line expected ("file:line: message", the folder's prefix removed): typos with
 * their "did you mean", wrong types, out-of-range values, overrides that contradict the key
 * they derive from, cross-field limits in the file's keys and units, bad drop-ins, relative
 * DBC paths and unbalanced braces. A valid drop-in loads (the control case).
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "map/map.h"
#include "shell/conf_load.h"
#include "shell/conf_print.h"

static struct conf conf_buf;
static struct map map_buf;
static char dir[256];

struct table_case {
	const char *dropin; /* the text of base.d/50-case.conf */
	const char *expect; /* one whole line of the errors, with "DIR/" removed */
};

#define D "base.conf.d/50-case.conf:"
#define B "base.conf:"

static const struct table_case cases[] = {
	/* typos, with the nearest key of the group */
	{ "vehicel = { mass_kg = 1.0; };",
	  D "1: unknown setting 'vehicel' (did you mean 'vehicle'?)" },
	{ "vehicle = {\n\tmas_kg = 120.0;\n};",
	  D "2: unknown setting 'vehicle.mas_kg' (did you mean 'vehicle.mass_kg'?)" },
	{ "failsafe = { ftt_sm = 50; };",
	  D "1: unknown setting 'failsafe.ftt_sm' (did you mean 'failsafe.ftt_ms'?)" },
	{ "failsafe = { banana = 1; };", D "1: unknown setting 'failsafe.banana'" },
	{ "advisory = { stiction_mx_mm = 3.0; };",
	  D "1: unknown setting 'advisory.stiction_mx_mm' (did you mean "
	    "'advisory.stiction_max_mm'?)" },
	{ "vehicle = { front = { travle_mm = 80.0; }; };",
	  D "1: unknown setting 'vehicle.front.travle_mm' (did you mean "
	    "'vehicle.front.travel_mm'?)" },
	/* wrong types */
	{ "vehicle = { mass_kg = \"120\"; };", D "1: 'vehicle.mass_kg' must be a number" },
	{ "can = { restart_on_bus_off = 1; };",
	  D "1: 'can.restart_on_bus_off' must be true or false" },
	{ "vehicle = { axles = 2.0; };", D "1: 'vehicle.axles' must be an integer" },
	{ "node = 5;", D "1: 'node' must be a string" },
	{ "vehicle = { mass_kg = { a = 1; }; };", D "1: 'vehicle.mass_kg' must not be a group" },
	{ "vehicle = { front = 3; };", D "1: 'vehicle.front' must be a group { ... }" },
	{ "modes = { a = 1; };", D "1: 'modes' must be a list of groups: ( { ... }, ... )" },
	/* out of range */
	{ "vehicle = { mass_kg = 5000.0; };",
	  D "1: 'vehicle.mass_kg' must be in 1..1000, found 5000" },
	{ "failsafe = { command_period_ms = 5000; };",
	  D "1: 'failsafe.command_period_ms' must be in 1..1000 ms, found 5000" },
	{ "vehicle = { front_load_pct = 0.0; };",
	  D "1: 'vehicle.front_load_pct' must be in 1..99, found 0" },
	{ "vehicle = { front = { stroke_kind = \"fork\"; }; };",
	  D "1: 'vehicle.front.stroke_kind' must be one of \"wheel\", \"shock\", found \"fork\"" },
	{ "interface = \"this-name-is-far-too-long\";",
	  D "1: 'interface' is longer than 15 characters: \"this-name-is-far-too-long\"" },
	{ "mode = { default = \"race\"; };",
	  D "1: 'mode.default' names no entry of 'modes' nor \"auto\": \"race\"" },
	{ "advisory = { front = { spring = { type = \"coil\"; }; }; };",
	  D "1: 'advisory.front.spring.type' must be one of \"linear\", \"dual_rate\", "
	    "\"progressive\", \"air\", \"hydro_pneumatic\", found \"coil\"" },
	/* overrides that contradict their source */
	{ "inputs = { stroke_front = { max = 60.0; }; };", D
	  "1: 'inputs.stroke_front.max' = 60 mm contradicts 'vehicle.front.travel_mm' ("
	  "base.conf:211): a wheel travel of 70 mm gives 0..70 mm; leave 'inputs.stroke_front.max' "
	  "out (it is derived) or keep it within +10 % of that range" },
	{ "inputs = { stroke_rear = { max = 50.0; }; };",
	  D "1: 'inputs.stroke_rear.max' = 50 mm contradicts 'vehicle.rear.travel_mm' ("
	    "base.conf:232): a wheel travel of 70 mm at leverage_ratio 2 gives 0..35 mm; leave "
	    "'inputs.stroke_rear.max' out (it is derived) or keep it within +10 % of that range" },
	{ "inputs = { stroke_front = { min = 5.0; }; };", D
	  "1: 'inputs.stroke_front.min' = 5 mm contradicts 'vehicle.front.travel_mm' ("
	  "base.conf:211): a wheel travel of 70 mm gives 0..70 mm; leave 'inputs.stroke_front.min' "
	  "out (it is derived) or keep it within -10 % of that range" },
	{ "vehicle = { front = { travel_mm = 80.0; }; };\ninputs = { stroke_front = { max = 70.0; "
	  "}; };",
	  D "2: 'inputs.stroke_front.max' = 70 mm contradicts 'vehicle.front.travel_mm' ("
	    "base.conf.d/50-case.conf:1): a wheel travel of 80 mm gives 0..80 mm; leave "
	    "'inputs.stroke_front.max' out (it is derived) or keep it within +10 % of that range" },
	{ "inputs = { damper_front = { max = 10.0; }; };",
	  D "1: 'inputs.damper_front.max' = 10 clicks contradicts 'vehicle.front.damper.act_max' ("
	    "base.conf:219): the damper's range act_min..act_max gives 0..20 clicks; leave "
	    "'inputs.damper_front.max' out (it is derived) or keep it within +10 % of that range" },
	{ "vehicle = { front = { wheel_rate_n_per_mm = 20.0; }; };",
	  D "1: 'vehicle.front.wheel_rate_n_per_mm' = 20 N/mm is not the advisory spring: "
	    "'advisory.front.spring.rate_n_per_mm' = 50 N/mm (base.conf:377) at leverage_ratio 1 "
	    "gives 50 N/mm at the wheel; leave 'vehicle.front.wheel_rate_n_per_mm' out (it is "
	    "derived)" },
	{ "advisory = { front = { spring = { rate_n_per_mm = 20.0; }; }; };\n"
	  "vehicle = { front = { wheel_rate_n_per_mm = 50.0; }; };",
	  D "2: 'vehicle.front.wheel_rate_n_per_mm' = 50 N/mm is not the advisory spring: "
	    "'advisory.front.spring.rate_n_per_mm' = 20 N/mm (base.conf.d/50-case.conf:1) at "
	    "leverage_ratio 1 gives 20 N/mm at the wheel; leave "
	    "'vehicle.front.wheel_rate_n_per_mm' out (it is derived)" },
	{ "vehicle = { rear = { wheel_rate_n_per_mm = 100.0; }; };",
	  D "1: 'vehicle.rear.wheel_rate_n_per_mm' = 100 N/mm is not the advisory spring: "
	    "'advisory.rear.spring.rate_n_per_mm' = 100 N/mm (base.conf:391) at leverage_ratio 2 "
	    "gives 25 N/mm at the wheel; leave 'vehicle.rear.wheel_rate_n_per_mm' out (it is "
	    "derived)" },
	{ "vehicle = { front = { sprung_mass_kg = 60.0; }; };", D
	  "1: 'vehicle.front.sprung_mass_kg' = 60 kg plus 'vehicle.front.unsprung_mass_kg' = 2.5 "
	  "kg is not the front wheel's static load of 45 kg from 'vehicle.mass_kg' (base.conf:204) "
	  "and 'vehicle.front_load_pct'; leave 'vehicle.front.sprung_mass_kg' out (it is "
	  "derived)" },
	{ "advisory = { front = { travel_mm = 80.0; }; };",
	  D "1: 'advisory.front.travel_mm' is 80 mm but 'vehicle.front.travel_mm' is 70 mm "
	    "(base.conf:211): they must agree; leave 'advisory.front.travel_mm' out (it is "
	    "derived)" },
	/* cross-field limits in the file's keys and units */
	{ "vehicle = { front = { damper = { act_min = 20.0; act_max = 0.0; }; }; };",
	  D "1: 'vehicle.front.damper.act_max' = 0 clicks must be above "
	    "'vehicle.front.damper.act_min' = 20 clicks (base.conf.d/50-case.conf:1)" },
	{ "vehicle = {\n\tfront = {\n\t\tdamper = {\n\t\t\tact_max = -5.0;\n\t\t};\n\t};\n};",
	  D "4: 'vehicle.front.damper.act_max' = -5 clicks must be above "
	    "'vehicle.front.damper.act_min' = 0 clicks (base.conf:218)" },
	{ "vehicle = { front = { damper = { act_step = 15.0; }; }; };",
	  D "1: 'vehicle.front.damper.act_step' = 15 clicks must be within 0..10 clicks (half of "
	    "the damper's range act_min..act_max)" },
	{ "vehicle = { rear = { damper = { c_max_ns_m = 100.0; }; }; };",
	  D "1: 'vehicle.rear.damper.c_max_ns_m' = 100 N s/m must be above "
	    "'vehicle.rear.damper.c_min_ns_m' = 300 N s/m (base.conf:244)" },
	{ "vehicle = { front = { safe = { comp_ls = 25.0; }; }; };",
	  D "1: 'vehicle.front.safe.comp_ls' = 25 clicks must be within 0..20 clicks (the damper's "
	    "range 'vehicle.front.damper.act_min'..'act_max')" },
	{ "vehicle = { front = { damper = { act_max = 12.0; }; }; };",
	  B "258: 'modes[2].front.comp_ls' = 15 clicks must be within 0..12 clicks (the damper's "
	    "range 'vehicle.front.damper.act_min'..'act_max')" },
	{ "failsafe = { ftt_ms = 5; };",
	  D "1: 'failsafe.ftt_ms' = 5 ms must be above 'failsafe.reaction_ms' = 10 ms "
	    "(base.conf:273)" },
	{ "failsafe = { reaction_ms = 5; };", D
	  "1: 'failsafe.reaction_ms' = 5 ms must be at least 'failsafe.command_period_ms' = 10 ms "
	  "(base.conf:276)" },
	{ "inputs = { stroke_front = { timeout_ms = 45; }; };",
	  D "1: 'inputs.stroke_front.timeout_ms' = 45 ms plus 'failsafe.reaction_ms' = 10 ms "
	    "exceeds 'failsafe.ftt_ms' = 50 ms (base.conf:272): the timeout may be at most 40 ms" },
	{ "inputs = {\n\tstroke_front = {\n\t\tcycle_ms = 20.0;\n\t};\n};", D
	  "2: 'inputs.stroke_front.timeout_ms' = 60 ms (3 cycles) plus 'failsafe.reaction_ms' = "
	  "10 ms exceeds 'failsafe.ftt_ms' = 50 ms (base.conf:272): the timeout may be at most 40 "
	  "ms" },
	{ "conditioning = { deriv_cutoff_hz = 400.0; };",
	  D "1: 'conditioning.deriv_cutoff_hz' = 400 Hz must be within 1..225 Hz (0.45 x the 500 "
	    "Hz sample rate of inputs.stroke_front)" },
	{ "roughness = { hp_hz = 30.0; };",
	  D "1: 'roughness.hp_hz' = 30 Hz must be within 0.1..25 Hz (half of "
	    "'conditioning.deriv_cutoff_hz' = 50 Hz)" },
	{ "conditioning = { accel_cutoff_hz = 30.0; };",
	  D "1: 'conditioning.accel_cutoff_hz' = 30 Hz must be within 0.05..22.5 Hz (0.45 x the 50 "
	    "Hz sample rate of inputs.speed)" },
	{ "bottom_out = { exit_pct = 95.0; };",
	  D "1: 'bottom_out.travel_pct' = 90 % must be at least 'bottom_out.exit_pct' = 95 % "
	    "(base.conf.d/50-case.conf:1)" },
	{ "anti_dive = { decel_off_m_s2 = 3.0; };",
	  D "1: 'anti_dive.decel_on_m_s2' = 2 m/s^2 must be at least 'anti_dive.decel_off_m_s2' = "
	    "3 m/s^2 (base.conf.d/50-case.conf:1)" },
	{ "top_out = { vel_off_mm_s = 1500.0; };",
	  D "1: 'top_out.vel_on_mm_s' = 1200 mm/s must be at least 'top_out.vel_off_mm_s' = 1500 "
	    "mm/s (base.conf.d/50-case.conf:1)" },
	{ "speed_map = { off_kph = 6.0; };",
	  D "1: 'speed_map.on_kph' = 5 km/h must be at least 'speed_map.off_kph' = 6 km/h "
	    "(base.conf.d/50-case.conf:1)" },
	{ "speed_map = { points = (\n\t{ speed_kph = 10.0; },\n\t{ speed_kph = 5.0; }\n); };",
	  D "3: 'speed_map.points[1].speed_kph' = 5 km/h must be above "
	    "'speed_map.points[0].speed_kph' = 10 km/h (base.conf.d/50-case.conf:2)" },
	{ "inputs = { accel_front = { signal = \"\"; }; };",
	  B "214: 'vehicle.front.law' needs the body acceleration of that axle: bind "
	    "'inputs.accel_front.signal' or set the law to \"none\"" },
	{ "roughness = { class_off = \"E\"; };",
	  D "1: 'roughness.class_off' = \"E\" must be below 'roughness.class_on' = \"D\"" },
	{ "inputs = { speed = { min = 70.0; }; };",
	  D "1: 'inputs.speed.max' = 60 must be at least 'inputs.speed.min' = 70 "
	    "(base.conf.d/50-case.conf:1)" },
	{ "inputs = { speed = { timeout_ms = 15; }; };",
	  D "1: 'inputs.speed.timeout_ms' = 15 ms must be longer than the cycle of 20 ms "
	    "('inputs.speed.cycle_ms' or the message's GenMsgCycleTime)" },
	{ "roughness = { offset = { comp_ls = -25.0; }; };", D
	  "1: 'roughness.offset.comp_ls' = -25 clicks must be within -20..20 clicks (an offset of "
	  "at most the damper's range act_max - act_min)" },
	{ "inputs = { brake = { kind = \"absent\"; }; };",
	  D "1: 'inputs.brake.kind' = \"absent\" but 'inputs.brake.signal' is bound: \"switch\" or "
	    "\"pressure\"" },
	{ "e2e = ( { message = \"VEH_SPEED\"; crc = \"VehSpeed_CRC\"; counter = "
	  "\"VehSpeed_Counter\"; data_id = 0x0120; } );\n"
	  "inputs = { stroke_front = { signal = \"\"; }; };",
	  D
	  "2: 'inputs.stroke_front.signal' is required: the core cannot run without stroke_front" },
	{ "roughness = { min_kph = 0.5; };",
	  D "1: 'roughness.min_kph' must be in 1..400, found 0.5" },
	/* names in the DBC and relative paths */
	{ "e2e = ( { message = \"VEH_SPED\"; crc = \"VehSpeed_CRC\"; counter = "
	  "\"VehSpeed_Counter\"; data_id = 0x0120; } );",
	  D "1: 'e2e[0].message': no message \"VEH_SPED\" in %DBC% (did you mean \"VEH_SPEED\"?)" },
	{ "inputs = { speed = { signal = \"VEH_SPEED.VehSped\"; }; };",
	  D "1: 'inputs.speed.signal': no signal \"VEH_SPEED.VehSped\" in %DBC% (did you mean "
	    "\"VEH_SPEED.VehSpeed\"?)" },
	{ "inputs = { speed = { signal = \"VEH_SPED.VehSpeed\"; }; };",
	  D "1: 'inputs.speed.signal': no signal \"VEH_SPED.VehSpeed\" in %DBC% (did you mean "
	    "\"VEH_SPEED.VehSpeed\"?)" },
	{ "inputs = { speed = { signal = \"VEH_SPEED.Banana\"; }; };",
	  D "1: 'inputs.speed.signal': no signal \"VEH_SPEED.Banana\" in %DBC%" },
	{ "dbc = \"nowhere.dbc\";",
	  D "1: cannot read the DBC file base.conf.d/nowhere.dbc (a relative 'dbc' is taken from "
	    "the folder of its file): No such file or directory" },
	/* unbalanced braces */
	{ "vehicle = {\n\tmass_kg = 120.0;\n",
	  D "1: 'vehicle = {' opened here is never closed (a '}' is missing)" },
	{ "anti_dive = { min_kph = 5.0; };\nvehicle = {\n\tfront = { travel_mm = 80.0; };\n"
	  "# a comment with a { brace\nmodes = \"}\";\n",
	  D "2: 'vehicle = {' opened here is never closed (a '}' is missing)" },
	{ "vehicle = { mass_kg = 120.0; }; };", D "1: '}' closes nothing: a group was closed twice "
						  "or never opened" },
	{ "vehicle = { mass_kg = [ 1.0 ); };", D "1: ')' closes the '[' opened at line 1" },
};

static void write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	ck_assert_msg(f != NULL, "cannot write %s", path);
	fputs(text, f);
	fclose(f);
}

static void setup(void)
{
	const char *d = getenv("SUSPD_TEST_DATA");
	char src[512], dst[600], cmd[1400];

	snprintf(dir, sizeof(dir), "/tmp/suspd-check-conf-table-%ld", (long)getpid());
	snprintf(src, sizeof(src), "%s/conf/table-base.conf", d ? d : "tests/data");
	snprintf(dst, sizeof(dst), "%s/base.conf.d", dir);
	ck_assert_int_eq(mkdir(dir, 0700) == 0 || errno == EEXIST, 1);
	ck_assert_int_eq(mkdir(dst, 0700) == 0 || errno == EEXIST, 1);
	/* The base's dbc line is relative to the fixture folder: make it absolute here. */
	snprintf(cmd, sizeof(cmd),
		 "sed -e \"s|^dbc = .*|dbc = \\\"$(realpath dbc/suspension.dbc)\\\";|\" %s "
		 ">%s/base.conf",
		 src, dir);
	ck_assert_int_eq(system(cmd), 0);
}

static void teardown(void)
{
	char cmd[400];

	snprintf(cmd, sizeof(cmd), "rm -rf %s", dir);
	ck_assert_int_eq(system(cmd), 0);
}

/* errs.text with every "DIR/" removed. */
static void strip_dir(const char *text, char *out, size_t len)
{
	char pre[300];
	size_t pl, o = 0;

	snprintf(pre, sizeof(pre), "%s/", dir);
	pl = strlen(pre);
	for (const char *p = text; *p && o + 1 < len;) {
		if (strncmp(p, pre, pl) == 0) {
			p += pl;
			continue;
		}
		out[o++] = *p++;
	}
	out[o] = '\0';
}

static bool has_line(const char *text, const char *line)
{
	size_t n = strlen(line);

	for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
		if (strncmp(p, line, n) == 0 && (p[n] == '\n' || p[n] == '\0'))
			return true;
	return false;
}

/* The expected line with %DBC% replaced by the absolute path of the DBC the base names. */
static void expect_line(const char *expect, char *out, size_t len)
{
	const char *mark = strstr(expect, "%DBC%");
	char *dbc = realpath("dbc/suspension.dbc", NULL);

	if (mark && dbc)
		snprintf(out, len, "%.*s%s%s", (int)(mark - expect), expect, dbc, mark + 5);
	else
		snprintf(out, len, "%s", expect);
	free(dbc);
}

static int load_case(const char *text, struct conf_errors *e)
{
	char path[400];

	snprintf(path, sizeof(path), "%s/base.conf.d/50-case.conf", dir);
	write_file(path, text);
	snprintf(path, sizeof(path), "%s/base.conf", dir);
	memset(e, 0, sizeof(*e));
	return conf_load_all(path, NULL, &conf_buf, &map_buf, e);
}

START_TEST(test_wrong)
{
	const struct table_case *tc = &cases[_i];
	static char got[sizeof(((struct conf_errors *)0)->text)];
	char want[2048];
	struct conf_errors e;
	int r = load_case(tc->dropin, &e);

	if (r == 0)
		map_free(&map_buf);
	ck_assert_msg(r < 0, "case %d accepted: %s", _i, tc->dropin);
	strip_dir(e.text, got, sizeof(got));
	expect_line(tc->expect, want, sizeof(want));
	ck_assert_msg(has_line(got, want), "case %d: wanted the line\n%s\ngot\n%s", _i, want, got);
}
END_TEST

/* The control case: a drop-in that only restates a value loads, and the folder is read. */
START_TEST(test_valid_dropin)
{
	struct conf_errors e;

	ck_assert_msg(load_case("vehicle = { mass_kg = 100.0; };\n", &e) == 0, "%s", e.text);
	ck_assert_uint_eq(conf_buf.n_files, 2);
	ck_assert_double_eq_tol(conf_buf.ctl.ad_mass_kg, 100.0, 1e-12);
	map_free(&map_buf);
}
END_TEST

/*
 * The "new scooter" (issue 14): the shipped file plus config/examples/new-scooter.conf, which
 * changes masses, geometry, travel, leverage, springs and the damper range. Every derived value
 * follows (figures worked by hand in the comments) and says where it came from, and the
 * effective view prints them.
 */
START_TEST(test_new_scooter)
{
	static char text[1 << 17];
	struct conf_errors e;
	char path[400], cmd[1200], where[600];
	FILE *f;
	size_t n;

	snprintf(cmd, sizeof(cmd),
		 "mkdir -p %s/new/suspd.conf.d && sed -e \"s|^dbc = .*|dbc = \\\"$(realpath "
		 "dbc/suspension.dbc)\\\";|\" config/suspd.conf >%s/new/suspd.conf && cp "
		 "config/examples/new-scooter.conf %s/new/suspd.conf.d/50-new-scooter.conf",
		 dir, dir, dir);
	ck_assert_int_eq(system(cmd), 0);
	snprintf(path, sizeof(path), "%s/new/suspd.conf", dir);
	memset(&e, 0, sizeof(e));
	ck_assert_msg(conf_load_all(path, NULL, &conf_buf, &map_buf, &e) == 0, "%s", e.text);
	map_free(&map_buf);
	/* stroke inputs: the fork sees the wheel's 90 mm; the shock 80 mm / 2.5 = 32 mm */
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_STROKE0].max, 90.0, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_STROKE1].max, 32.0, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_DAMPER0].max, 24.0, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_DAMPER1].max, 24.0, 1e-9);
	/* 130 kg x 9.81 m/s^2 x 1.0 m / 1.1 m = 1159.36 N */
	ck_assert_double_eq_tol(conf_buf.ctl.ad_full_n, 1159.3636, 1e-3);
	/* 42 % of 130 kg = 54.6 kg less 3 kg; 58 % = 75.4 kg less 7 kg */
	ck_assert_double_eq_tol(conf_buf.ctl.sprung_mass_kg[0], 51.6, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.sprung_mass_kg[1], 68.4, 1e-9);
	/* 30 N/mm at LR 1; 150 N/mm / 2.5^2 = 24 N/mm */
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[0], 30.0, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[1], 24.0, 1e-9);
	ck_assert_double_eq_tol(conf_buf.adv.setup[0].model.wheel_travel_m, 0.090, 1e-12);
	ck_assert_double_eq_tol(conf_buf.adv.setup[1].model.lr.ratio, 2.5, 1e-12);
	ck_assert_str_eq(
		conf_where(&conf_buf, "anti_dive.full_n", where, sizeof(where)),
		"derived from vehicle.mass_kg, vehicle.cg_height_m and vehicle.wheelbase_m");
	snprintf(cmd, sizeof(cmd), "%s/new/suspd.conf.d/50-new-scooter.conf:8", dir);
	ck_assert_str_eq(conf_where(&conf_buf, "vehicle.mass_kg", where, sizeof(where)), cmd);

	snprintf(cmd, sizeof(cmd), "%s/print.conf", dir);
	f = fopen(cmd, "w+");
	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(conf_print_file(f, path, NULL, &e), 0);
	rewind(f);
	n = fread(text, 1, sizeof(text) - 1, f);
	text[n] = '\0';
	fclose(f);
	ck_assert_ptr_nonnull(
		strstr(text, "\t\tmax = 90.0;  # mm, derived from vehicle.front.travel_mm"));
	ck_assert_ptr_nonnull(
		strstr(text, "\t\tmax = 32.0;  # mm, derived from vehicle.rear.travel_mm"));
	ck_assert_ptr_nonnull(strstr(text, "\tfull_n = 1159.3636363636363;  # N, derived from"));
	ck_assert_ptr_nonnull(strstr(text, "\t\tsprung_mass_kg = 68.4;  # kg, derived from"));
	ck_assert_ptr_nonnull(
		strstr(text, "\t\twheel_rate_n_per_mm = 24.0;  # N/mm, derived from"));
	/* the printed file loads again to the same core parameters */
	{
		static struct conf again;
		struct ctl_params want = conf_buf.ctl;

		memset(&e, 0, sizeof(e));
		ck_assert_msg(conf_load_all(cmd, "vcan0", &again, &map_buf, &e) == 0, "%s", e.text);
		map_free(&map_buf);
		ck_assert_int_eq(memcmp(&again.ctl, &want, sizeof(want)), 0);
	}
}
END_TEST

/* The shipped vehicle: the derived values are the ones the file used to state by hand (stroke
 * 0..70 and 0..35 mm, dampers 0..20, wheel rates 50 and 25 N/mm, sprung 42.5 and 49.5 kg;
 * anti_dive.full_n was stated rounded, 932 N). */
/* The line of path that starts with text (1-based), 0 when none does. */
static unsigned int line_of_text(const char *path, const char *text)
{
	FILE *f = fopen(path, "r");
	char line[512];
	unsigned int n = 0;

	ck_assert_ptr_nonnull(f);
	while (fgets(line, sizeof(line), f)) {
		n++;
		if (strncmp(line, text, strlen(text)) == 0) {
			fclose(f);
			return n;
		}
	}
	fclose(f);
	return 0;
}

START_TEST(test_shipped_derived)
{
	struct conf_errors e;
	char where[600], want[64];

	memset(&e, 0, sizeof(e));
	ck_assert_msg(conf_load_all("config/suspd.conf", "vcan0", &conf_buf, &map_buf, &e) == 0,
		      "%s", e.text);
	map_free(&map_buf);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_STROKE0].max, 70.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_STROKE1].max, 35.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_STROKE1].min, 0.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sig[CTL_SIG_DAMPER0].max, 20.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[0], 50.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[1], 25.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sprung_mass_kg[0], 42.5, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sprung_mass_kg[1], 49.5, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.ad_full_n, 932.0, 0.06);
	ck_assert_str_eq(conf_where(&conf_buf, "inputs.stroke_rear.max", where, sizeof(where)),
			 "derived from vehicle.rear.travel_mm, vehicle.rear.stroke_kind and "
			 "vehicle.rear.leverage_ratio");
	ck_assert_str_eq(conf_where(&conf_buf, "interface", where, sizeof(where)),
			 "derived from the command line (-i)");
	snprintf(want, sizeof(want), "config/suspd.conf:%u",
		 line_of_text("config/suspd.conf", "\tmoving_kph = "));
	ck_assert_str_eq(conf_where(&conf_buf, "failsafe.moving_kph", where, sizeof(where)), want);
	snprintf(want, sizeof(want), "config/suspd.conf:%u",
		 line_of_text("config/suspd.conf", "\treset_gap_ms = "));
	ck_assert_str_eq(conf_where(&conf_buf, "conditioning.reset_gap_ms", where, sizeof(where)),
			 want);
	ck_assert_str_eq(conf_where(&conf_buf, "inputs.speed.stuck_ms", where, sizeof(where)),
			 "default");
}
END_TEST

/* -c DIR: every *.conf of the folder in lexical order, a later one overriding; errors name the
 * file of the folder they are in. */
START_TEST(test_folder)
{
	char path[400], cmd[2000];
	struct conf_errors e;

	snprintf(cmd, sizeof(cmd),
		 "mkdir -p %s/folder && cp %s/base.conf %s/folder/10-base.conf && printf "
		 "'vehicle = { mass_kg = 90.0; };\\n' >%s/folder/30-mass.conf && printf "
		 "'vehicle = { mass_kg = 80.0; };\\n' >%s/folder/20-mass.conf && touch "
		 "%s/folder/README",
		 dir, dir, dir, dir, dir, dir);
	ck_assert_int_eq(system(cmd), 0);
	snprintf(path, sizeof(path), "%s/folder", dir);
	memset(&e, 0, sizeof(e));
	ck_assert_msg(conf_load_all(path, NULL, &conf_buf, &map_buf, &e) == 0, "%s", e.text);
	map_free(&map_buf);
	ck_assert_uint_eq(conf_buf.n_files, 3);
	ck_assert_double_eq_tol(conf_buf.ctl.ad_mass_kg, 90.0, 1e-12);
	snprintf(cmd, sizeof(cmd),
		 "printf 'failsafe = {\\n\\tftt_sm = 1;\\n};\\n' >%s/folder/40-bad.conf", dir);
	ck_assert_int_eq(system(cmd), 0);
	memset(&e, 0, sizeof(e));
	ck_assert_int_lt(conf_load_all(path, NULL, &conf_buf, &map_buf, &e), 0);
	snprintf(cmd, sizeof(cmd),
		 "%s/folder/40-bad.conf:2: unknown setting 'failsafe.ftt_sm' (did you mean "
		 "'failsafe.ftt_ms'?)\n",
		 dir);
	ck_assert_str_eq(e.text, cmd);
	snprintf(path, sizeof(path), "%s/folder/README", dir);
	snprintf(cmd, sizeof(cmd), "%s/empty", dir);
	ck_assert_int_eq(mkdir(cmd, 0700), 0);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load_all(cmd, NULL, &conf_buf, &map_buf, &e), -ENOENT);
	ck_assert_ptr_nonnull(strstr(e.text, "/empty: the folder has no *.conf file"));
}
END_TEST

static Suite *conf_table_suite(void)
{
	Suite *s = suite_create("conf_table");
	TCase *tc = tcase_create("wrong");

	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_loop_test(tc, test_wrong, 0, (int)(sizeof(cases) / sizeof(cases[0])));
	tcase_add_test(tc, test_valid_dropin);
	tcase_add_test(tc, test_new_scooter);
	tcase_add_test(tc, test_folder);
	tcase_add_test(tc, test_shipped_derived);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(conf_table_suite)
