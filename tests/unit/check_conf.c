/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the configuration loader and the DBC binding checks: the shipped file loads and
 * binds, defaults apply, relative DBC paths resolve from the file's directory, $STATE_DIRECTORY
 * wins, and each invalid fixture of tests/data/conf/ is rejected with "file:line: message"
 * naming the setting and the value (one fixture per error class; each names its expected error
 * in its first line).
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "adv/adv.h"
#include "core/e2e.h"
#include "map/map.h"
#include "shell/cansock.h"
#include "shell/conf_load.h"

static struct conf conf_buf;
static struct map map_buf;

static const char *data_dir(void)
{
	const char *d = getenv("SUSPD_TEST_DATA");

	return d ? d : "tests/data";
}

static void fixture(const char *name, char *path, size_t len)
{
	snprintf(path, len, "%s/conf/%s", data_dir(), name);
}

/* The whole load, as "suspd -n" does. */
static int load_all(const char *path, struct conf *c, struct map *b, struct conf_errors *e)
{
	memset(e, 0, sizeof(*e));
	return conf_load_all(path, NULL, c, b, e);
}

START_TEST(test_shipped_config_loads)
{
	struct conf_errors e;

	unsetenv("STATE_DIRECTORY");
	ck_assert_int_eq(load_all("config/suspd.conf", &conf_buf, &map_buf, &e), 0);
	ck_assert_msg(e.count == 0, "%s", e.text);
	/* issue 14: the shipped file names no bus; the unit instance or a drop-in does. */
	ck_assert_str_eq(conf_buf.interface, "");
	ck_assert_str_eq(conf_buf.dbc_path, "config/../dbc/suspension.dbc");
	ck_assert_str_eq(conf_buf.state_dir, "/var/lib/suspd");
	ck_assert_uint_eq(conf_buf.n_e2e, 4);
	ck_assert_uint_eq(conf_buf.ctl.n_modes, 3);
	ck_assert_str_eq(conf_buf.ctl.modes[1].name, "sport");
	ck_assert_uint_eq(conf_buf.ctl.default_mode, CTL_MODE_AUTO);
	ck_assert_uint_eq(conf_buf.ctl.cmd_period_us, 10000);
	ck_assert_uint_eq(conf_buf.ctl.overlays_manual,
			  CTL_REASON_BOTTOM_OUT | CTL_REASON_ANTI_DIVE | CTL_REASON_TOP_OUT |
				  CTL_REASON_TEMP_COMP);
	/* Cycle times come from GenMsgCycleTime when the file does not set cycle_ms. */
	ck_assert_uint_eq(conf_buf.ctl.sig[CTL_SIG_STROKE0].cycle_us, 2000);
	ck_assert_uint_eq(conf_buf.ctl.sig[CTL_SIG_SPEED].cycle_us, 20000);
	ck_assert_uint_eq(conf_buf.ctl.sig[CTL_SIG_TEMP0].cycle_us, 1000000);
	ck_assert(conf_buf.ctl.sig[CTL_SIG_ACCEL1].present);
	ck_assert_uint_eq(conf_buf.ctl.brake_kind, CTL_BRAKE_SWITCH);
	/* Every input message that has E2E in the file is checked; the command is protected. */
	ck_assert_ptr_nonnull(map_rx_find(&map_buf, 0x100, false));
	ck_assert(map_rx_find(&map_buf, 0x100, false)->has_e2e);
	ck_assert(map_rx_find(&map_buf, 0x100, false)->has_stroke);
	ck_assert(!map_rx_find(&map_buf, 0x121, false)->has_e2e);
	ck_assert_ptr_null(map_rx_find(&map_buf, 0x200, false));
	ck_assert(map_buf.tx[CONF_FRAME_COMMAND].has_e2e);
	ck_assert_uint_eq(map_buf.tx[CONF_FRAME_COMMAND].cycle_us, 10000);
	ck_assert_uint_eq(map_buf.tx[CONF_FRAME_STATUS].cycle_us, 100000);
	ck_assert(!map_buf.need_fd);
	map_free(&map_buf);
}
END_TEST

START_TEST(test_minimal_defaults)
{
	char path[512];
	struct conf_errors e;

	unsetenv("STATE_DIRECTORY");
	fixture("good-minimal.conf", path, sizeof(path));
	ck_assert_int_eq(load_all(path, &conf_buf, &map_buf, &e), 0);
	ck_assert_str_eq(conf_buf.node, "SUSPD");
	ck_assert_uint_eq(conf_buf.state_save_period_s, 60);
	ck_assert_uint_eq(conf_buf.can_reopen_us, 500000);
	ck_assert(!conf_buf.can_restart_on_bus_off);
	ck_assert_uint_eq(conf_buf.ctl.ftt_us, 50000);
	ck_assert_uint_eq(conf_buf.ctl.n_axles, 2);
	ck_assert(conf_buf.ctl.sig[CTL_SIG_STROKE0].present);
	ck_assert(!conf_buf.ctl.sig[CTL_SIG_BRAKE].present);
	ck_assert_uint_eq(conf_buf.ctl.brake_kind, CTL_BRAKE_ABSENT);
	ck_assert(!conf_buf.ctl.sig[CTL_SIG_TEMP0].present);
	ck_assert_ptr_null(map_buf.tx[CONF_FRAME_STATUS].msg);
	ck_assert(!map_rx_find(&map_buf, 0x100, false)->has_e2e);
	map_free(&map_buf);
}
END_TEST

/* One E2E scheme per message: each becomes that core/e2e scheme, and a frame its sender protects
 * with it reaches the core as E2E_STATUS_OK through the daemon's own binding. */
START_TEST(test_e2e_schemes)
{
	static const struct {
		uint32_t id;
		uint8_t profile;
		uint8_t len;
	} want[] = { { 0x120, E2E_PROFILE_P02, 4 },
		     { 0x100, E2E_PROFILE_COUNTER, 4 },
		     { 0x101, E2E_PROFILE_P11, 4 } };
	char path[512];
	struct conf_errors e;

	unsetenv("STATE_DIRECTORY");
	fixture("good-e2e-schemes.conf", path, sizeof(path));
	ck_assert_int_eq(load_all(path, &conf_buf, &map_buf, &e), 0);
	ck_assert_msg(e.count == 0, "%s", e.text);
	for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++) {
		struct map_rx_msg *rm = map_rx_find(&map_buf, want[i].id, false);
		struct map_svc svc = { .seen = false };
		struct ctl_inputs in;
		uint32_t ovf = 0, counter = 3;
		uint8_t p[8] = { 0, 0, 0x10, 0x20 };

		ck_assert(rm && rm->has_e2e);
		ck_assert_uint_eq(rm->e2e.profile, want[i].profile);
		ctl_inputs_clear(&in);
		for (int n = 0; n < 2; n++) {
			ck_assert_int_eq(e2e_protect(&rm->e2e, p, want[i].len, &counter), 0);
			ck_assert_int_eq(
				map_rx_apply(rm, p, want[i].len, 1000u * (n + 1), &in, &svc, &ovf),
				0);
		}
		for (int r = 0; r < CTL_SIG_COUNT; r++)
			for (int k = 0; k < in.n_sample[r]; k++)
				ck_assert_uint_eq(in.sample[r][k].e2e_status, E2E_STATUS_OK);
	}
	/* the counter scheme: CRC-8/SMBUS over the id bytes 00 01 and bytes 1..3, counter 0..14 */
	const struct e2e_config *c = &map_rx_find(&map_buf, 0x100, false)->e2e;
	ck_assert_uint_eq(c->crc.poly, 0x07);
	ck_assert_uint_eq(c->crc.width_bits, 8);
	ck_assert_uint_eq(c->id_bytes, 2);
	ck_assert_uint_eq(c->cover, E2E_COVER_SKIP);
	ck_assert_uint_eq(c->counter_max, 14);
	ck_assert_uint_eq(c->max_delta_counter, 3);
	ck_assert_uint_eq(map_rx_find(&map_buf, 0x120, false)->e2e.data_id_list[15], 31);
	ck_assert(map_rx_find(&map_buf, 0x101, false)->e2e.counter.big_endian);
	ck_assert_uint_eq(map_buf.tx[CONF_FRAME_COMMAND].e2e.profile, E2E_PROFILE_P01);
	map_free(&map_buf);
}
END_TEST

START_TEST(test_state_directory_env)
{
	char path[512];
	struct conf_errors e;

	fixture("good-minimal.conf", path, sizeof(path));
	setenv("STATE_DIRECTORY", "/run/x/state:/run/y", 1);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(path, &conf_buf, &e), 0);
	ck_assert_str_eq(conf_buf.state_dir, "/run/x/state");
	unsetenv("STATE_DIRECTORY");
}
END_TEST

struct bad_case {
	const char *file;
	const char *where;  /* "file:line: " the error starts with (after the directory) */
	const char *expect; /* substring of the error text */
};

static const struct bad_case bad_cases[] = {
	{ "bad-axles.conf",
	  "bad-axles.conf:6: ", "'inputs.stroke_rear' is bound but vehicle.axles is 1" },
	{ "bad-bits.conf", "bad-bits.conf:16: ",
	  "'outputs.status.fault': \"SUSP_STATUS.Status_Alive\" must be an unsigned integer "
	  "(factor 1, offset 0) of at least 18 bits, found 8 bits" },
	{ "bad-cross.conf", "bad-cross.conf:5: ",
	  "'inputs.stroke_front.timeout_ms' = 45 ms plus 'failsafe.reaction_ms' = 10 ms exceeds "
	  "'failsafe.ftt_ms' = 50 ms (default): the timeout may be at most 40 ms" },
	{ "bad-dbc-missing-file.conf",
	  "bad-dbc-missing-file.conf:2: ", "cannot read the DBC file" },
	{ "bad-dbc-syntax.conf", "bad-syntax.dbc:4:23: ", "expected ':' after the message name" },
	{ "bad-direction-input.conf", "bad-direction-input.conf:7: ",
	  "'inputs.speed.signal': \"SUSP_STATUS.Status_Mode\" is an input but our node \"SUSPD\" "
	  "sends its message SUSP_STATUS" },
	{ "bad-direction-output.conf", "bad-direction-output.conf:12: ",
	  "'outputs.command.rebound_front': \"VEH_SPEED.VehSpeed\" is an output but its message "
	  "VEH_SPEED is sent by \"MCU\"" },
	{ "bad-dup-id.conf", "bad-dup-id.conf:7: ",
	  "'inputs.speed.signal': message VEH_SPEED shares its CAN id 0x120 with message "
	  "VEH_SPEED_OLD (" },
	{ "bad-e2e-checksum.conf", "bad-e2e-checksum.conf:17: ",
	  "'e2e[0].crc' names \"VehSpeed_CRC\" but 'checksum' is \"none\": say which checksum it "
	  "carries" },
	{ "bad-e2e-counter-range.conf", "bad-e2e-counter-range.conf:17: ",
	  "'e2e[0]': counter_max does not fit the counter field (message VEH_SPEED, profile "
	  "\"counter\")" },
	{ "bad-e2e-crc-width.conf", "bad-e2e-crc-width.conf:17: ",
	  "'e2e[0]': crc_width differs from the checksum field's length (message VEH_SPEED, "
	  "profile \"counter\")" },
	{ "bad-e2e-id-list.conf", "bad-e2e-id-list.conf:18: ",
	  "'e2e[0].data_id_list' must be an array of 16 integers 0..255 (one per counter value), "
	  "found 3 elements" },
	{ "bad-e2e-layout.conf", "bad-e2e-layout.conf:17: ",
	  "'e2e[0].crc': \"VehSpeed_Invalid\" must be one whole byte, found 1 bits at bit 12" },
	{ "bad-e2e-message.conf",
	  "bad-e2e-message.conf:17: ", "'e2e[0].message': no message \"VEH_SPED\"" },
	{ "bad-e2e-required.conf",
	  "bad-e2e-required.conf:17: ", "'e2e[0].data_id' is required for profile \"p11\"" },
	{ "bad-enum.conf", "bad-enum.conf:17: ",
	  "'roughness.class_on' must be one of \"A\", \"B\", \"C\", \"D\", \"E\", \"F\", \"G\", "
	  "\"H\", found \"Z\"" },
	{ "bad-fit.conf", "bad-fit.conf:7: ",
	  "'inputs.speed.signal': \"VEH_SPEED.VehSpeedWide\" (bits 24..+16) does not fit its "
	  "4-byte message VEH_SPEED" },
	{ "bad-frame-mix.conf", "bad-frame-mix.conf:16: ",
	  "'outputs.status.alive': \"SUSP_COUNTERS.Cnt_RxFrames\" is not in SUSP_STATUS, the "
	  "message of the other signals of this frame" },
	{ "bad-ifname.conf", "bad-ifname.conf:3: ", "'interface' is not a valid interface name" },
	{ "bad-missing-dbc.conf", "bad-missing-dbc.conf:1: ", "missing required setting 'dbc'" },
	{ "bad-mode-missing-name.conf",
	  "bad-mode-missing-name.conf:19: ", "missing required setting 'modes[1].name'" },
	{ "bad-mode-ref.conf", "bad-mode-ref.conf:17: ",
	  "'mode.default' names no entry of 'modes' nor \"auto\": \"race\"" },
	{ "bad-modes-list.conf", "bad-modes-list.conf:17: ", "'modes' must be a list of groups" },
	{ "bad-output-range.conf", "bad-output-range.conf:11: ",
	  "'outputs.command.comp_ls_front': \"DAMPER_CMD.DamperCmd_F_CompLS\" can express 0..100, "
	  "but the damper's act_min..act_max needs 0..200" },
	{ "bad-overlay.conf",
	  "bad-overlay.conf:17: ", "'mode.overlays_auto' has an unknown overlay \"antidive\"" },
	{ "bad-range.conf",
	  "bad-range.conf:17: ", "'failsafe.command_period_ms' must be in 1..1000 ms, found 5000" },
	{ "bad-resolution.conf", "bad-resolution.conf:11: ",
	  "'outputs.command.comp_ls_front': \"DAMPER_CMD.DamperCmd_F_CompLS\" has a resolution of "
	  "0.5, coarser than the damper's act_step 0.25" },
	{ "bad-scaling.conf", "bad-scaling.conf:5: ",
	  "'inputs.stroke_front.signal': \"SUSP_STROKE_F.StrokeF_Travel\" can express 0..120 mm, "
	  "but the configured min..max needs 0..200" },
	{ "bad-scaling-zero.conf", "bad-scaling-zero.conf:7: ",
	  "'inputs.speed.signal': \"VEH_SPEED.VehSpeed\" has factor 0: every raw value decodes to "
	  "the offset" },
	{ "bad-signal-missing.conf",
	  "bad-signal-missing.conf:7: ", "'inputs.speed.signal': no signal \"VEH_SPEED.VehSped\"" },
	{ "bad-syntax.conf", "bad-syntax.conf:4: ", "syntax error" },
	{ "bad-type-bool.conf",
	  "bad-type-bool.conf:17: ", "'can.restart_on_bus_off' must be true or false" },
	{ "bad-type-int.conf", "bad-type-int.conf:17: ", "'vehicle.axles' must be an integer" },
	{ "bad-type-number.conf",
	  "bad-type-number.conf:17: ", "'failsafe.ftt_ms' must be a number" },
	{ "bad-type.conf", "bad-type.conf:3: ", "'interface' must be a string" },
	{ "bad-unknown-group.conf", "bad-unknown-group.conf:17: ", "unknown setting 'vehicel'" },
	{ "bad-unknown-key.conf",
	  "bad-unknown-key.conf:18: ", "unknown setting 'failsafe.ftt_sm'" },
};

START_TEST(test_bad_files)
{
	const struct bad_case *bc = &bad_cases[_i];
	struct conf_errors e;
	char path[512], want[1024];
	int r;

	fixture(bc->file, path, sizeof(path));
	memset(&conf_buf, 0x5a, sizeof(conf_buf));
	memset(&map_buf, 0x5a, sizeof(map_buf));
	r = load_all(path, &conf_buf, &map_buf, &e);
	ck_assert_msg(r < 0, "%s: accepted", bc->file);
	ck_assert_uint_ge(e.count, 1);
	snprintf(want, sizeof(want), "/conf/%s%s", bc->where, bc->expect);
	ck_assert_msg(strstr(e.text, want), "%s: wanted '%s', got '%s'", bc->file, want, e.text);
	/* Nothing is written on failure. */
	ck_assert_uint_eq((unsigned char)map_buf.n_axles, 0x5a);
}
END_TEST

START_TEST(test_every_error_reported)
{
	struct conf_errors e;
	static const char text[] =
		"dbc = \"x.dbc\";\nvehicle = { axles = 7; wheelbase_m = \"1\"; };\n"
		"failsafe = { ftt_mss = 1; };\n";
	FILE *f = fopen("/tmp/suspd-check-conf-multi.conf", "w");

	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load("/tmp/suspd-check-conf-multi.conf", &conf_buf, &e), -EINVAL);
	ck_assert_uint_eq(e.count, 3);
	ck_assert_ptr_nonnull(strstr(e.text, ":2: 'vehicle.axles' must be in 1..2, found 7"));
	ck_assert_ptr_nonnull(strstr(e.text, ":2: 'vehicle.wheelbase_m' must be a number"));
	ck_assert_ptr_nonnull(strstr(e.text, ":3: unknown setting 'failsafe.ftt_mss'"));
	remove("/tmp/suspd-check-conf-multi.conf");
}
END_TEST

/* Load text as a file and cross-check it; returns 0 or -EINVAL, the errors in *e. */
static int load_text(const char *text, struct conf_errors *e)
{
	char path[] = "/tmp/suspd-check-conf-XXXXXX";
	int fd = mkstemp(path), rc;
	FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;

	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	fclose(f);
	memset(e, 0, sizeof(*e));
	rc = conf_load(path, &conf_buf, e);
	/* the cross-checks, as conf_finish() runs them once the DBC is bound */
	if (rc == 0)
		rc = conf_check(&conf_buf, e);
	remove(path);
	return rc;
}

/* The bindings every file needs (as tests/data/conf/good-minimal.conf). */
#define MINIMAL_BINDINGS                                                                           \
	"inputs = { stroke_front = { signal = \"SUSP_STROKE_F.StrokeF_Travel\"; };\n"              \
	"stroke_rear = { signal = \"SUSP_STROKE_R.StrokeR_Stroke\"; };\n"                          \
	"speed = { signal = \"VEH_SPEED.VehSpeed\"; }; };\n"

/* A file with these keys in vehicle.front (and a scooter of mass_kg). */
static int load_front(double mass_kg, const char *keys, struct conf_errors *e)
{
	char buf[2048];

	snprintf(buf, sizeof(buf),
		 "dbc = \"x.dbc\";\n" MINIMAL_BINDINGS
		 "vehicle = { mass_kg = %.1f; front = { %s }; };\n",
		 mass_kg, keys);
	return load_text(buf, e);
}

static bool is_derived(const char *key)
{
	const struct conf_origin *o = conf_origin_find(&conf_buf, key);

	return o && o->kind == CONF_ORIGIN_DERIVED;
}

/*
 * The law's gains in the vehicle's own terms (issue 13): from the relative keys the absolute
 * ones are derived (and marked so); an older file's absolute gain is used as it is; both set
 * must agree (a --print read back), else the message names both and the derived value.
 */
START_TEST(test_relative_gains)
{
	struct conf_errors e;

	/* the defaults: relative, derived for this vehicle */
	ck_assert_msg(load_front(100.0, "", &e) == 0, "%s", e.text);
	ck_assert_double_eq_tol(conf_buf.ctl.axle[0].c_sky_ns_m, 3000.0, 1.0);
	ck_assert(is_derived("vehicle.front.c_sky_ns_m"));
	/* a heavier scooter (mass only): c_sky follows sqrt(m) */
	ck_assert_msg(load_front(400.0, "", &e) == 0, "%s", e.text);
	double m = conf_buf.ctl.sprung_mass_kg[0], k = conf_buf.ctl.wheel_rate_n_per_mm[0] * 1e3;

	ck_assert_double_eq_tol(m, 180.0 - 2.5, 1e-9);
	ck_assert_double_eq_tol(conf_buf.ctl.axle[0].c_sky_ns_m,
				conf_buf.ctl.axle[0].sky_damping_ratio * 2.0 * sqrt(k * m), 1e-6);
	/* an older file's absolute gain: as set, not derived */
	ck_assert_int_eq(load_front(100.0, "c_sky_ns_m = 1234.0; mix_cross_hz = 7.0;", &e), 0);
	ck_assert_double_eq(conf_buf.ctl.axle[0].c_sky_ns_m, 1234.0);
	ck_assert_double_eq(conf_buf.ctl.axle[0].mix_cross_hz, 7.0);
	ck_assert_double_eq(conf_buf.ctl.axle[0].sky_damping_ratio, 0.0);
	ck_assert(!is_derived("vehicle.front.c_sky_ns_m"));
	/* the ratio set: derived from it */
	ck_assert_int_eq(load_front(100.0, "sky_damping_ratio = 0.5;", &e), 0);
	ck_assert_double_eq_tol(conf_buf.ctl.axle[0].c_sky_ns_m, 0.5 * 2.0 * sqrt(50e3 * 42.5),
				1e-6);
	/* both, agreeing (to 1e-9): fine; contradicting: refused */
	ck_assert_msg(load_front(100.0, "sky_damping_ratio = 0.5; c_sky_ns_m = 1457.737973711325;",
				 &e) == 0,
		      "%s", e.text);
	ck_assert_int_eq(load_front(100.0, "sky_damping_ratio = 0.5; c_sky_ns_m = 2000.0;", &e),
			 -EINVAL);
	ck_assert_msg(strstr(e.text, "'vehicle.front.c_sky_ns_m' = 2000 contradicts "
				     "'vehicle.front.sky_damping_ratio', which gives 1458"),
		      "%s", e.text);
}
END_TEST

/* The damper map in the file: its points, the linear range derived from its ends. */
START_TEST(test_damper_map_conf)
{
	struct conf_errors e;
	const struct ctl_damper_params *d = &conf_buf.ctl.axle[0].damper;

	ck_assert_msg(load_front(100.0,
				 "damper = { map = ( { setting = 0.0; comp_ns_m = 200.0; "
				 "rebound_ns_m = 400.0; }, { setting = 10.0; comp_ns_m = 600.0; "
				 "rebound_ns_m = 1000.0; }, { setting = 20.0; comp_ns_m = 3000.0; "
				 "rebound_ns_m = 4000.0; } ); };",
				 &e) == 0,
		      "%s", e.text);
	ck_assert_uint_eq(d->n_map, 3);
	ck_assert_double_eq(d->map_setting[1], 10.0);
	ck_assert_double_eq(d->map_comp_ns_m[2], 3000.0);
	ck_assert_double_eq(d->map_reb_ns_m[0], 400.0);
	ck_assert_double_eq(d->c_min_ns_m, 300.0);
	ck_assert_double_eq(d->c_max_ns_m, 3500.0);
	ck_assert(is_derived("vehicle.front.damper.c_max_ns_m"));
	ck_assert_uint_eq(conf_buf.ctl.axle[1].damper.n_map, 0);
	/* one point is no map; c_min_ns_m beside a map is refused */
	ck_assert_int_eq(load_front(100.0,
				    "damper = { map = ( { setting = 0.0; comp_ns_m = 200.0; "
				    "rebound_ns_m = 400.0; } ); };",
				    &e),
			 -EINVAL);
	ck_assert_msg(strstr(e.text, "'vehicle.front.damper.map' needs 2 points at least"), "%s",
		      e.text);
	ck_assert_int_eq(load_front(100.0,
				    "damper = { c_min_ns_m = 100.0; map = ( { setting = 0.0; "
				    "comp_ns_m = 200.0; rebound_ns_m = 400.0; }, { setting = 20.0; "
				    "comp_ns_m = 600.0; rebound_ns_m = 900.0; } ); };",
				    &e),
			 -EINVAL);
	ck_assert_msg(strstr(e.text, "'vehicle.front.damper.c_min_ns_m' is derived from "
				     "'vehicle.front.damper.map'"),
		      "%s", e.text);
}
END_TEST

/* The rear-wheel preview's keys: ms in the file, µs in the core, range-checked, off by default. */
START_TEST(test_preview_conf)
{
	struct conf_errors e;

	/* with the front law through the pitch */
	ck_assert_msg(
		load_text("dbc = \"x.dbc\";\n" MINIMAL_BINDINGS
			  "vehicle = { pitch_inertia_kgm2 = 18.0;"
			  " rear = { preview_window_ms = 10; preview_lead_ms = 8;"
			  " preview_span_ms = 60; }; front = { preview_pitch_ratio = 1.0; }; };\n",
			  &e) == 0,
		"%s", e.text);
	ck_assert_uint_eq(conf_buf.ctl.preview_window_us, 10000);
	ck_assert_uint_eq(conf_buf.ctl.preview_lead_us, 8000);
	ck_assert_uint_eq(conf_buf.ctl.preview_span_us, 60000);
	ck_assert_double_eq(conf_buf.ctl.pitch_inertia_kgm2, 18.0);
	ck_assert_double_eq(conf_buf.ctl.preview_pitch_ratio, 1.0);
	ck_assert_int_eq(load_text("dbc = \"x.dbc\";\n" MINIMAL_BINDINGS
				   "vehicle = { rear = { preview_window_ms = 101; }; };\n",
				   &e),
			 -EINVAL);
	ck_assert_msg(strstr(e.text, "'vehicle.rear.preview_window_ms' must be in 0..100"), "%s",
		      e.text);
	/* off by default */
	ck_assert_int_eq(load_text("dbc = \"x.dbc\";\n" MINIMAL_BINDINGS, &e), 0);
	ck_assert_uint_eq(conf_buf.ctl.preview_window_us, 0);
	ck_assert_double_eq(conf_buf.ctl.preview_pitch_ratio, 0.0);
	ck_assert_double_eq(conf_buf.ctl.pitch_inertia_kgm2, 0.0);
}
END_TEST

START_TEST(test_missing_file)
{
	struct conf_errors e;
	char path[512];

	fixture("does-not-exist.conf", path, sizeof(path));
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(path, &conf_buf, &e), -ENOENT);
	ck_assert_ptr_nonnull(strstr(e.text, "cannot open"));
}
END_TEST

/* Issue 15: a directory, a device or a FIFO where a configuration file is expected is refused
 * with its path and the reason (the start exits 1), never read by libconfig; a FIFO without a
 * writer does not block. A *.conf that is a directory inside a configuration folder too, and an
 * @include that cannot be read is named with its reason. */
START_TEST(test_not_a_file)
{
	char dir[] = "/tmp/suspd-check-conf-XXXXXX", sub[100], fifo[100], want[400];
	struct conf_errors e;

	ck_assert_ptr_nonnull(mkdtemp(dir));
	snprintf(sub, sizeof(sub), "%s/x.conf", dir);
	ck_assert_int_eq(mkdir(sub, 0755), 0);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(dir, &conf_buf, &e), -EISDIR);
	snprintf(want, sizeof(want), "%s: is a directory, not a configuration file", sub);
	ck_assert_msg(strstr(e.text, want), "%s", e.text);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(sub, &conf_buf, &e), -ENOENT); /* an empty folder */
	ck_assert_ptr_nonnull(strstr(e.text, "the folder has no *.conf file"));
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load("/dev/null", &conf_buf, &e), -EINVAL);
	ck_assert_ptr_nonnull(strstr(e.text, "/dev/null: is a device, FIFO or socket"));
	snprintf(fifo, sizeof(fifo), "%s/fifo", dir);
	ck_assert_int_eq(mkfifo(fifo, 0600), 0);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(fifo, &conf_buf, &e), -EINVAL);
	ck_assert_ptr_nonnull(strstr(e.text, "is a device, FIFO or socket"));
	unlink(fifo);
	/* an @include of a folder: libconfig's "cannot open include file", then which and why */
	snprintf(fifo, sizeof(fifo), "%s/inc.conf", dir);
	FILE *f = fopen(fifo, "w");
	ck_assert_ptr_nonnull(f);
	fprintf(f, "# a comment\n@include \"%s\"\n", sub);
	fclose(f);
	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load(fifo, &conf_buf, &e), -EINVAL);
	snprintf(want, sizeof(want), "%s:2: the @include file %s: is a directory", fifo, sub);
	ck_assert_msg(strstr(e.text, want), "%s", e.text);
	unlink(fifo);
	rmdir(sub);
	rmdir(dir);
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

/*
 * The advisory group (shell/conf_adv): the shipped file's e-scooter, the defaults fitted to the
 * vehicle when the group is absent, every spring type and the leverage table converted to SI,
 * the control-core keys without a group of their own (roughness.lp_hz, tyre and wheel rates),
 * and each invalid fixture tests/data/conf/bad-adv-* rejected with "file:line: message" (the
 * expected line and message are the fixture's first line, "# expect: LINE: MESSAGE").
 */
static void load_ok(const char *path)
{
	static struct conf_errors e;

	memset(&e, 0, sizeof(e));
	ck_assert_msg(conf_load(path, &conf_buf, &e) == 0, "%s", e.text);
	ck_assert_uint_eq(e.count, 0);
}

START_TEST(test_adv_shipped)
{
	const struct adv_params *p = &conf_buf.adv;

	/* the simulated escooter (sim/sim_vehicle.c); check_suspctl compares the two */
	load_ok("config/suspd.conf");
	ck_assert(conf_buf.adv_given);
	ck_assert_int_eq(p->style, SAG_STYLE_STREET);
	for (int i = 0; i < ADV_AXLES; i++) {
		ck_assert_int_eq(p->setup[i].model.kind, SPRING_KIND_COIL);
		ck_assert_double_eq_tol(p->setup[i].model.wheel_travel_m, 0.070, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].model.coil.preload_m, 0.0, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].model.wheel_travel_m,
					conf_buf.ctl.axle[i].travel_mm / 1e3, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].adj.min, 0.0, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].adj.max, 0.010, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].adj.per_turn_m, 0.001, 1e-12);
		ck_assert_double_eq_tol(conf_buf.ctl.tyre_rate_n_per_mm[i], 30.0, 1e-12);
	}
	ck_assert_double_eq_tol(p->setup[0].model.coil.rate_n_per_m, 50e3, 1e-9);
	ck_assert_double_eq_tol(p->setup[0].model.lr.ratio, 1.0, 1e-12);
	ck_assert_uint_eq(p->setup[0].n_springs, 9);
	ck_assert_double_eq_tol(p->setup[0].spring_rates_n_per_m[0], 20e3, 1e-9);
	ck_assert_double_eq_tol(p->setup[0].spring_rates_n_per_m[8], 60e3, 1e-9);
	ck_assert_double_eq_tol(p->setup[1].model.coil.rate_n_per_m, 100e3, 1e-9);
	ck_assert_int_eq(p->setup[1].model.lr.kind, SPRING_LR_CONST);
	ck_assert_double_eq_tol(p->setup[1].model.lr.ratio, 2.0, 1e-12);
	/* preload_max_turns = 10 of a 1 mm collar from 0 mm */
	ck_assert_uint_eq(p->setup[1].n_springs, 6);
	ck_assert_double_eq_tol(p->setup[1].spring_rates_n_per_m[5], 140e3, 1e-9);
	/* the wheel rates are the springs': 50 N/mm at LR 1, 100 N/mm / LR^2 = 25 N/mm */
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[0], 50.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[1], 25.0, 1e-12);
	ck_assert_double_eq_tol(p->targets.rider_pct[SAG_STYLE_RACE].lo, 30.0, 1e-12);
	ck_assert_double_eq_tol(p->targets.ride_freq_hz.hi, 4.0, 1e-12);
	ck_assert_double_eq_tol(p->diag.fade_ref_c, 30.0, 1e-12);
	/* masses and geometry come from the vehicle group */
	ck_assert_double_eq_tol(p->diag.mass_kg, 100.0, 1e-12);
	ck_assert_double_eq_tol(p->diag.h_cg_m, 0.95, 1e-12);
	ck_assert_double_eq_tol(p->diag.wheelbase_m, 1.0, 1e-12);
}
END_TEST

/* No advisory group: adv_params_default() with the vehicle's travels and leverage ratios. */
START_TEST(test_absent_defaults_fit_vehicle)
{
	char path[512];
	struct adv_params d = adv_params_default();
	const struct adv_params *p = &conf_buf.adv;

	fixture("good-minimal.conf", path, sizeof(path));
	load_ok(path);
	ck_assert(!conf_buf.adv_given);
	for (int i = 0; i < ADV_AXLES; i++) {
		ck_assert_double_eq_tol(p->setup[i].model.wheel_travel_m,
					conf_buf.ctl.axle[i].travel_mm / 1e3, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].model.lr.ratio,
					conf_buf.ctl.axle[i].leverage_ratio, 1e-12);
		ck_assert_double_eq_tol(p->setup[i].model.coil.rate_n_per_m,
					d.setup[i].model.coil.rate_n_per_m, 1e-9);
		ck_assert_uint_eq(p->setup[i].n_springs, d.setup[i].n_springs);
	}
	ck_assert_double_eq_tol(p->setup[0].model.wheel_travel_m, 0.070, 1e-12);
	ck_assert_double_eq_tol(p->setup[1].model.wheel_travel_m, 0.070, 1e-12);
	ck_assert_int_eq(p->style, d.style);
	ck_assert_double_eq_tol(p->min_confidence, d.min_confidence, 1e-12);
	ck_assert_uint_eq(p->est.n_full, d.est.n_full);
	ck_assert_uint_eq(p->proc.step_timeout_us, d.proc.step_timeout_us);
	/* the control-core keys keep their defaults */
	ck_assert_double_eq_tol(conf_buf.ctl.rough_lp_hz, 14.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.sprung_mass_kg[0], 42.5, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.tyre_rate_n_per_mm[0], 25.0, 1e-12);
}
END_TEST

START_TEST(test_air_hydro_leverage_table)
{
	char path[512];
	const struct adv_params *p = &conf_buf.adv;
	const struct spring_model *f = &p->setup[0].model, *r = &p->setup[1].model;

	fixture("good-adv-kinds.conf", path, sizeof(path));
	load_ok(path);
	ck_assert_int_eq(p->style, SAG_STYLE_RACE);
	ck_assert_int_eq(f->kind, SPRING_KIND_AIR);
	ck_assert_double_eq_tol(f->air.pressure_pa, 8e5, 1e-6);
	ck_assert_double_eq_tol(f->air.volume_m3, 150e-6, 1e-15);
	ck_assert_double_eq_tol(f->air.area_m2, 700e-6, 1e-15);
	ck_assert_double_eq_tol(f->air.polytropic_n, 1.1, 1e-12);
	ck_assert_double_eq_tol(f->air.atmos_pa, SPRING_ATMOS_PA, 1e-9);
	ck_assert_double_eq_tol(p->setup[0].adj.min, 3e5, 1e-6);
	ck_assert_double_eq_tol(p->setup[0].adj.max, 15e5, 1e-6);
	ck_assert_double_eq_tol(p->setup[0].adj.per_turn_m, 0.0, 1e-12);
	ck_assert_int_eq(r->kind, SPRING_KIND_HYDRO);
	ck_assert_double_eq_tol(r->hydro.coil_rate_n_per_m, 90e3, 1e-9);
	ck_assert_double_eq_tol(r->hydro.coil_preload_m, 0.002, 1e-12);
	ck_assert_double_eq_tol(r->hydro.gas_rate_n_per_m, 150e3, 1e-9);
	ck_assert_double_eq_tol(r->hydro.hyd_preload_n, 1500.0, 1e-9);
	ck_assert_double_eq_tol(p->setup[1].adj.min, 1000.0, 1e-9);
	ck_assert_double_eq_tol(p->setup[1].adj.max, 2500.0, 1e-9);
	ck_assert_int_eq(r->lr.kind, SPRING_LR_TABLE);
	ck_assert_uint_eq(r->lr.n, 3);
	ck_assert_double_eq_tol(r->lr.travel_m[1], 0.035, 1e-12);
	ck_assert_double_eq_tol(r->lr.ratio_tab[2], 1.8, 1e-12);
	ck_assert_uint_eq(p->setup[1].n_springs, 3);
	ck_assert_double_eq_tol(p->setup[1].spring_rates_n_per_m[2], 100e3, 1e-9);
	ck_assert_double_eq_tol(p->targets.ride_freq_hz.lo, 2.0, 1e-12);
	ck_assert_uint_eq(p->est.settle_us, 800000);
	ck_assert_double_eq_tol(p->est.ride_max_std_m, 0.004, 1e-12);
	ck_assert_double_eq_tol(p->est.settle_speed_m_per_s, 0.006, 1e-12);
	ck_assert_uint_eq(p->proc.step_timeout_us, 90000000ull);
	ck_assert_uint_eq(p->diag.hit_gap_us, 500000);
	ck_assert_double_eq_tol(p->diag.bottom_pct, 95.0, 1e-12);
	ck_assert_double_eq_tol(p->diag.wallow_p50_pct, 50.0, 1e-12);
	ck_assert_uint_eq(p->diag.harsh_min_samples, 200);
	ck_assert_double_eq_tol(conf_buf.ctl.rough_lp_hz, 12.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.tyre_rate_n_per_mm[0], 25.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.tyre_rate_n_per_mm[1], 30.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[0], 22.0, 1e-12);
	ck_assert_double_eq_tol(conf_buf.ctl.wheel_rate_n_per_mm[1], 24.0, 1e-12);
}
END_TEST

START_TEST(test_dual_rate_and_table)
{
	char path[512];
	const struct adv_params *p = &conf_buf.adv;
	const struct spring_model *f = &p->setup[0].model, *r = &p->setup[1].model;

	fixture("good-adv-tables.conf", path, sizeof(path));
	load_ok(path);
	ck_assert_int_eq(f->kind, SPRING_KIND_DUAL_RATE);
	ck_assert_double_eq_tol(f->dual.rate1_n_per_m, 18e3, 1e-9);
	ck_assert_double_eq_tol(f->dual.rate2_n_per_m, 30e3, 1e-9);
	ck_assert_double_eq_tol(f->dual.knee_m, 0.025, 1e-12);
	ck_assert_double_eq_tol(f->dual.preload_m, 0.002, 1e-12);
	ck_assert_double_eq_tol(p->setup[0].adj.max, 0.008, 1e-12);
	ck_assert_int_eq(r->kind, SPRING_KIND_TABLE);
	ck_assert_uint_eq(r->table.n, 5);
	ck_assert_double_eq_tol(r->table.defl_m[4], 0.040, 1e-12);
	ck_assert_double_eq_tol(r->table.force_n[4], 4200.0, 1e-9);
	ck_assert_double_eq_tol(r->table.preload_m, 0.002, 1e-12);
	/* the default adjuster of the coil kinds stays: 0..10 mm at 1 mm per turn */
	ck_assert_double_eq_tol(p->setup[1].adj.max, 0.010, 1e-12);
	/* the force curve is the table's at the shock: 1700 N at 20 mm of coil compression is
	 * 18 mm of stroke, 36 mm of wheel travel at LR 2, 850 N at the wheel */
	ck_assert_double_eq_tol(spring_force_n(r, 0.036), 850.0, 1e-6);
}
END_TEST

static const char *const bad_adv_files[] = {
	"bad-adv-unknown-key.conf", "bad-adv-travel.conf",	"bad-adv-spring-type.conf",
	"bad-adv-range.conf",	    "bad-adv-required.conf",	"bad-adv-table.conf",
	"bad-adv-array.conf",	    "bad-adv-array-value.conf", "bad-adv-style.conf",
	"bad-adv-turns.conf",	    "bad-adv-ms.conf",		"bad-adv-band.conf",
	"bad-adv-air-volume.conf",  "bad-adv-group.conf",	"bad-adv-page.conf",
	"bad-adv-mass.conf",
};

START_TEST(test_bad_adv_files)
{
	static struct conf_errors e;
	char path[512], want[1024], line[400];
	const char *tag = "# expect: ";
	FILE *f;

	fixture(bad_adv_files[_i], path, sizeof(path));
	f = fopen(path, "r");
	ck_assert_ptr_nonnull(f);
	ck_assert_ptr_nonnull(fgets(line, sizeof(line), f));
	fclose(f);
	ck_assert_int_eq(strncmp(line, tag, strlen(tag)), 0);
	line[strcspn(line, "\n")] = '\0';
	snprintf(want, sizeof(want), "%s:%s", path, line + strlen(tag));
	/* the whole load, as "suspd -n" does */
	ck_assert_int_eq(load_all(path, &conf_buf, &map_buf, &e), -EINVAL);
	ck_assert_msg(strstr(e.text, want) != NULL, "got '%s', want '%s'", e.text, want);
	ck_assert_uint_eq(e.count, 1);
}
END_TEST

/* The shipped configuration with `failsafe.command_on_stroke = VALUE;` in place of the shipped
 * line, written next to it (the DBC path is relative to the file). Returns conf_load's result. */
static int load_key(const char *value, struct conf_errors *e)
{
	char path[] = "config/.check_conf.XXXXXX", line[512];
	FILE *in = fopen("config/suspd.conf", "r"), *out;
	int fd = mkstemp(path), r, found = 0;

	ck_assert_ptr_nonnull(in);
	ck_assert_int_ge(fd, 0);
	out = fdopen(fd, "w");
	ck_assert_ptr_nonnull(out);
	while (fgets(line, sizeof(line), in)) {
		if (strstr(line, "command_on_stroke = ")) {
			fprintf(out, "\tcommand_on_stroke = %s;\n", value);
			found++;
		} else {
			fputs(line, out);
		}
	}
	fclose(in);
	fclose(out);
	ck_assert_int_eq(found, 1);
	memset(e, 0, sizeof(*e));
	r = conf_load(path, &conf_buf, e);
	unlink(path);
	return r;
}

START_TEST(test_conf_key)
{
	struct conf_errors e;

	ck_assert_int_eq(load_all("config/suspd.conf", &conf_buf, &map_buf, &e), 0);
	map_free(&map_buf);
	ck_assert(!conf_buf.cmd_on_stroke); /* shipped: off */
	ck_assert_int_eq(load_key("true", &e), 0);
	ck_assert(conf_buf.cmd_on_stroke);
	ck_assert_int_eq(load_key("false", &e), 0);
	ck_assert(!conf_buf.cmd_on_stroke);
	ck_assert_int_eq(load_key("1", &e), -EINVAL);
	ck_assert_msg(strstr(e.text, "'failsafe.command_on_stroke'") != NULL, "%s", e.text);
}
END_TEST

static Suite *conf_suite(void)
{
	Suite *s = suite_create("conf");
	TCase *tc_good = tcase_create("good");
	TCase *tc_bad = tcase_create("bad");
	TCase *tc_adv = tcase_create("advisory");

	tcase_add_test(tc_good, test_shipped_config_loads);
	tcase_add_test(tc_good, test_minimal_defaults);
	tcase_add_test(tc_good, test_e2e_schemes);
	tcase_add_test(tc_good, test_state_directory_env);
	tcase_add_test(tc_good, test_ifname_valid);
	tcase_add_loop_test(tc_bad, test_bad_files, 0,
			    (int)(sizeof(bad_cases) / sizeof(bad_cases[0])));
	tcase_add_test(tc_bad, test_every_error_reported);
	tcase_add_test(tc_bad, test_missing_file);
	tcase_add_test(tc_bad, test_not_a_file);
	tcase_add_test(tc_adv, test_adv_shipped);
	tcase_add_test(tc_adv, test_absent_defaults_fit_vehicle);
	tcase_add_test(tc_adv, test_air_hydro_leverage_table);
	tcase_add_test(tc_adv, test_dual_rate_and_table);
	tcase_add_loop_test(tc_adv, test_bad_adv_files, 0,
			    sizeof(bad_adv_files) / sizeof(bad_adv_files[0]));
	tcase_add_test(tc_good, test_conf_key);
	tcase_add_test(tc_good, test_relative_gains);
	tcase_add_test(tc_good, test_damper_map_conf);
	tcase_add_test(tc_good, test_preview_conf);
	suite_add_tcase(s, tc_adv);
	suite_add_tcase(s, tc_good);
	suite_add_tcase(s, tc_bad);
	return s;
}

CHECK_MAIN(conf_suite)
