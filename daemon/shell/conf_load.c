/* SPDX-License-Identifier: MIT */
/*
 * conf_load: the daemon's schema tables and the load sequence. conf_load() walks the tables over
 * the libconfig tree with the walker of conf_schema.c; lists of groups (modes, speed map
 * points, E2E entries) are walked element by element with their own tables. Defaults are
 * whatever the target holds before the walk: the core's from ctl_params_default(), the shell's
 * from conf_defaults(). conf_load_all() is the one sequence from a file name to a complete,
 * checked configuration and its DBC binding.
 */
#include "shell/conf_load.h"

#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/e2e.h"
#include "shell/cansock.h"
#include "map/conf.h"
#include "shell/conf_adv.h"
#include "shell/conf_schema.h"
#include "shell/file.h"
#include "map/map.h"

/* The DBC file's size limit (the shipped one is 30 kB); also a configuration file's. */
#define CONF_DBC_MAX_BYTES (16u * 1024u * 1024u)

static const char *const brake_kinds[] = { "absent", "switch", "pressure", NULL };
static const char *const stroke_kinds[] = { "wheel", "shock", NULL };
static const char *const laws[] = { "none",	     "skyhook",	     "groundhook", "add",
				    "skyhook_split", "sh_add_split", NULL };
static const char *const road_classes[] = { "A", "B", "C", "D", "E", "F", "G", "H", NULL };

/* One input role: the binding, an optional flag and its plausibility parameters. */
#define IN_KEYS(grp, auxname, i)                                                                   \
	KBIND(struct conf, grp ".signal", in[i].signal),                                           \
		KBIND(struct conf, grp "." auxname, in[i].aux),                                    \
		KMS(struct conf, grp ".cycle_ms", 0.1, 10000, ctl.sig[i].cycle_us),                \
		KMS(struct conf, grp ".timeout_ms", 0, 60000, ctl.sig[i].timeout_us),              \
		KDBL(struct conf, grp ".min", -1e6, 1e6, ctl.sig[i].min),                          \
		KDBL(struct conf, grp ".max", -1e6, 1e6, ctl.sig[i].max),                          \
		KDBL(struct conf, grp ".tolerance", 0, 1e6, ctl.sig[i].tolerance),                 \
		KDBL(struct conf, grp ".max_rate_per_s", 0, 1e9, ctl.sig[i].max_rate_per_s),       \
		KMS(struct conf, grp ".stuck_ms", 0, 3600000, ctl.sig[i].stuck_us),                \
		KDBL(struct conf, grp ".stuck_tolerance", 0, 1e6, ctl.sig[i].stuck_tolerance)

#define SETTING_KEYS(T, grp, f)                                                                    \
	KDBL(T, grp ".comp_ls", -1000, 1000, f.comp_ls),                                           \
		KDBL(T, grp ".comp_hs", -1000, 1000, f.comp_hs),                                   \
		KDBL(T, grp ".rebound", -1000, 1000, f.rebound)

#define AXLE_KEYS(grp, i)                                                                          \
	KENUM(struct conf, grp ".stroke_kind", stroke_kinds, ctl.axle[i].stroke_kind),             \
		KDBL(struct conf, grp ".leverage_ratio", 0.2, 10, ctl.axle[i].leverage_ratio),     \
		KDBL(struct conf, grp ".travel_mm", 5, 500, ctl.axle[i].travel_mm),                \
		KENUM(struct conf, grp ".law", laws, ctl.axle[i].law),                             \
		KDBL(struct conf, grp ".c_sky_ns_m", 0, 1e6, ctl.axle[i].c_sky_ns_m),              \
		KDBL(struct conf, grp ".c_ground_ns_m", 0, 1e6, ctl.axle[i].c_ground_ns_m),        \
		KDBL(struct conf, grp ".sky_soft", 0, 1000, ctl.axle[i].sky_soft),                 \
		KDBL(struct conf, grp ".sky_vrel_floor_m_s", 0.01, 10,                             \
		     ctl.axle[i].sky_vrel_floor_m_s),                                              \
		KDBL(struct conf, grp ".sky_vrel_rms_ratio", 0, 10,                                \
		     ctl.axle[i].sky_vrel_rms_ratio),                                              \
		KDBL(struct conf, grp ".mix_cross_hz", 0.5, 20, ctl.axle[i].mix_cross_hz),         \
		KDBL(struct conf, grp ".sky_damping_ratio", 0, 20, ctl.axle[i].sky_damping_ratio), \
		KDBL(struct conf, grp ".ground_damping_ratio", 0, 20,                              \
		     ctl.axle[i].ground_damping_ratio),                                            \
		KDBL(struct conf, grp ".mix_cross_frac", 0, 1, ctl.axle[i].mix_cross_frac),        \
		KDBL(struct conf, grp ".damper.act_min", -1000, 1000, ctl.axle[i].damper.act_min), \
		KDBL(struct conf, grp ".damper.act_max", -1000, 1000, ctl.axle[i].damper.act_max), \
		KDBL(struct conf, grp ".damper.act_step", 0, 1000, ctl.axle[i].damper.act_step),   \
		KBOOL(struct conf, grp ".damper.has_hs", ctl.axle[i].damper.has_hs),               \
		KBOOL(struct conf, grp ".damper.invert", ctl.axle[i].damper.invert),               \
		KDBL(struct conf, grp ".damper.c_min_ns_m", 0, 1e6,                                \
		     ctl.axle[i].damper.c_min_ns_m),                                               \
		KDBL(struct conf, grp ".damper.c_max_ns_m", 0, 1e6,                                \
		     ctl.axle[i].damper.c_max_ns_m),                                               \
		KDBL(struct conf, grp ".damper.viscous_frac", 0, 1,                                \
		     ctl.axle[i].damper.viscous_frac),                                             \
		KDBL(struct conf, grp ".damper.achieve_tol", 0, 2000,                              \
		     ctl.axle[i].damper.achieve_tol),                                              \
		KMS(struct conf, grp ".damper.response_ms", 0, 10000,                              \
		    ctl.axle[i].damper.response_us),                                               \
		KLIST(grp ".damper.map"), SETTING_KEYS(struct conf, grp ".safe", ctl.axle[i].safe)

#define OUT_KEY(i) KBIND(struct conf, NULL, out[i])

static const struct conf_key conf_schema[] = {
	KSTR(struct conf, "interface", interface), KSTR_REQ(struct conf, "dbc", dbc_path),
	KSTR(struct conf, "node", node), KSTR(struct conf, "state_dir", state_dir),
	KU32(struct conf, "state_save_period_s", 0, 86400, state_save_period_s),
	KBOOL(struct conf, "can.restart_on_bus_off", can_restart_on_bus_off),
	KMS(struct conf, "can.restart_delay_ms", 0, 60000, can_restart_delay_us),
	KMS(struct conf, "can.reopen_ms", 10, 60000, can_reopen_us),
	KBOOL(struct conf, "can.wait_at_start", can_wait_at_start),
	KINT(struct conf, "can.rcvbuf_bytes", 0, 64 * 1024 * 1024, can_rcvbuf_bytes),
	KU32(struct conf, "can.rx_budget", 1, 4096, rx_budget),

	IN_KEYS("inputs.stroke_front", "invalid", CTL_SIG_STROKE0),
	IN_KEYS("inputs.stroke_rear", "invalid", CTL_SIG_STROKE1),
	IN_KEYS("inputs.speed", "invalid", CTL_SIG_SPEED),
	IN_KEYS("inputs.brake", "invalid", CTL_SIG_BRAKE),
	KENUM(struct conf, "inputs.brake.kind", brake_kinds, ctl.brake_kind),
	IN_KEYS("inputs.accel_front", "invalid", CTL_SIG_ACCEL0),
	IN_KEYS("inputs.accel_rear", "invalid", CTL_SIG_ACCEL1),
	IN_KEYS("inputs.temp_front", "invalid", CTL_SIG_TEMP0),
	IN_KEYS("inputs.temp_rear", "invalid", CTL_SIG_TEMP1),
	IN_KEYS("inputs.damper_front", "fault", CTL_SIG_DAMPER0),
	IN_KEYS("inputs.damper_rear", "fault", CTL_SIG_DAMPER1),
	IN_KEYS("inputs.mode_request", "invalid", CTL_SIG_MODE_REQ),
	KBIND(struct conf, "inputs.service_request.command", svc_req_cmd),
	KBIND(struct conf, "inputs.service_request.seq", svc_req_seq),

	/* outputs.*: the paths come from out_paths[] (filled in by conf_key_path()). */
	OUT_KEY(CONF_OUT_CMD_MODE), OUT_KEY(CONF_OUT_CMD_COMP_LS_F),
	OUT_KEY(CONF_OUT_CMD_COMP_HS_F), OUT_KEY(CONF_OUT_CMD_REB_F),
	OUT_KEY(CONF_OUT_CMD_COMP_LS_R), OUT_KEY(CONF_OUT_CMD_COMP_HS_R),
	OUT_KEY(CONF_OUT_CMD_REB_R), OUT_KEY(CONF_OUT_ST_MODE), OUT_KEY(CONF_OUT_ST_MODE_SEL),
	OUT_KEY(CONF_OUT_ST_FS_STATE), OUT_KEY(CONF_OUT_ST_ROAD_CLASS), OUT_KEY(CONF_OUT_ST_REASON),
	OUT_KEY(CONF_OUT_ST_FAULT), OUT_KEY(CONF_OUT_ST_ALIVE), OUT_KEY(CONF_OUT_CNT_RX_FRAMES),
	OUT_KEY(CONF_OUT_CNT_RX_DROPS), OUT_KEY(CONF_OUT_CNT_TX_DROPS),
	OUT_KEY(CONF_OUT_CNT_MODE_SWITCHES), OUT_KEY(CONF_OUT_CNT_RX_IGNORED),
	OUT_KEY(CONF_OUT_ADV_PAGE), OUT_KEY(CONF_OUT_ADV_ROAD_CLASS), OUT_KEY(CONF_OUT_SVC_CODE),
	OUT_KEY(CONF_OUT_SVC_SEQ), OUT_KEY(CONF_OUT_ADV_SAG_F_PCT), OUT_KEY(CONF_OUT_ADV_SAG_R_PCT),
	OUT_KEY(CONF_OUT_ADV_CONFIDENCE), OUT_KEY(CONF_OUT_ADV_FINDINGS),
	OUT_KEY(CONF_OUT_ADV_CODE), OUT_KEY(CONF_OUT_ADV_AXLE), OUT_KEY(CONF_OUT_ADV_INDEX),
	OUT_KEY(CONF_OUT_ADV_VALUE), OUT_KEY(CONF_OUT_ADV_LIMIT), OUT_KEY(CONF_OUT_ADV_SUGGEST),
	OUT_KEY(CONF_OUT_ADV_SAG_AXLE), OUT_KEY(CONF_OUT_ADV_ADJ_CHANGE),
	OUT_KEY(CONF_OUT_ADV_ADJ_UNIT), OUT_KEY(CONF_OUT_ADV_SPRING_RATE),
	OUT_KEY(CONF_OUT_ADV_RIDE_FREQ), OUT_KEY(CONF_OUT_ADV_VERDICT),
	OUT_KEY(CONF_OUT_ADV_SAG_MM), OUT_KEY(CONF_OUT_ADV_DIAG_AXLE),
	OUT_KEY(CONF_OUT_ADV_BOTTOM_PER_KM), OUT_KEY(CONF_OUT_ADV_TOP_PER_KM),
	OUT_KEY(CONF_OUT_ADV_TRAVEL_MAX), OUT_KEY(CONF_OUT_ADV_TRAVEL_P95),
	OUT_KEY(CONF_OUT_ADV_DISTANCE), OUT_KEY(CONF_OUT_SVC_AXLE), OUT_KEY(CONF_OUT_SVC_SAG_MM),
	OUT_KEY(CONF_OUT_SVC_SAG_PCT), OUT_KEY(CONF_OUT_SVC_VERDICT), OUT_KEY(CONF_OUT_SVC_HYST),

	KLIST("e2e"),

	KU8(struct conf, "vehicle.axles", 1, 2, ctl.n_axles),
	KDBL(struct conf, "vehicle.mass_kg", 1, 1000, ctl.ad_mass_kg),
	KDBL(struct conf, "vehicle.cg_height_m", 0.05, 3, ctl.ad_cg_height_m),
	KDBL(struct conf, "vehicle.wheelbase_m", 0.2, 5, ctl.ad_wheelbase_m),
	KDBL(struct conf, "vehicle.front_load_pct", 1, 99, front_load_pct),
	AXLE_KEYS("vehicle.front", 0), AXLE_KEYS("vehicle.rear", 1),
	KDBL(struct conf, "vehicle.front.tyre_rate_n_per_mm", 0, 1e5, ctl.tyre_rate_n_per_mm[0]),
	KDBL(struct conf, "vehicle.rear.tyre_rate_n_per_mm", 0, 1e5, ctl.tyre_rate_n_per_mm[1]),
	KDBL(struct conf, "vehicle.front.wheel_rate_n_per_mm", 0, 1e5, ctl.wheel_rate_n_per_mm[0]),
	KDBL(struct conf, "vehicle.rear.wheel_rate_n_per_mm", 0, 1e5, ctl.wheel_rate_n_per_mm[1]),
	KDBL(struct conf, "vehicle.front.sprung_mass_kg", 0, 1e4, ctl.sprung_mass_kg[0]),
	KDBL(struct conf, "vehicle.rear.sprung_mass_kg", 0, 1e4, ctl.sprung_mass_kg[1]),
	KDBL(struct conf, "vehicle.front.unsprung_mass_kg", 0, 1e3, ctl.unsprung_mass_kg[0]),
	KDBL(struct conf, "vehicle.rear.unsprung_mass_kg", 0, 1e3, ctl.unsprung_mass_kg[1]),
	KMS(struct conf, "vehicle.rear.preview_window_ms", 0, 100, ctl.preview_window_us),
	KMS(struct conf, "vehicle.rear.preview_lead_ms", 0, 200, ctl.preview_lead_us),
	KMS(struct conf, "vehicle.rear.preview_span_ms", 0, 1000, ctl.preview_span_us),
	KDBL(struct conf, "vehicle.pitch_inertia_kgm2", 0, 1e4, ctl.pitch_inertia_kgm2),
	KDBL(struct conf, "vehicle.front.preview_pitch_ratio", 0, 2, ctl.preview_pitch_ratio),

	KLIST("modes"), KSTR(struct conf, "mode.default", default_mode),
	KSTR(struct conf, "mode.auto_base", auto_base_mode),
	KMS(struct conf, "mode.dwell_ms", 0, 60000, ctl.mode_dwell_us),
	KOVL(struct conf, "mode.overlays_manual", ctl.overlays_manual),
	KOVL(struct conf, "mode.overlays_auto", ctl.overlays_auto),

	KMS(struct conf, "failsafe.ftt_ms", 1, 10000, ctl.ftt_us),
	KMS(struct conf, "failsafe.reaction_ms", 0, 10000, ctl.reaction_us),
	KU32(struct conf, "failsafe.recover_n", 1, 100000, ctl.recover_n),
	KMS(struct conf, "failsafe.recover_hold_ms", 0, 600000, ctl.recover_hold_us),
	KMS(struct conf, "failsafe.command_period_ms", 1, 1000, ctl.cmd_period_us),
	KBOOL(struct conf, "failsafe.command_on_stroke", cmd_on_stroke),
	KDBL(struct conf, "failsafe.moving_kph", 0.5, 100, ctl.moving_kph),
	KDBL(struct conf, "failsafe.excite_accel_m_s2", 0, 1000, ctl.excite_accel_m_s2),
	KDBL(struct conf, "failsafe.excite_travel_mm", 0, 1000, ctl.excite_travel_mm),
	KENUM(struct conf, "failsafe.excite_road_class", road_classes, ctl.excite_road_class),
	KMS(struct conf, "failsafe.excite_window_ms", 10, 60000, ctl.excite_window_us),
	KMS(struct conf, "failsafe.speed_xcheck_ms", 0, 600000, ctl.speed_xcheck_us),
	KDBL(struct conf, "failsafe.speed_xcheck_travel_mm", 0.1, 1000, ctl.speed_xcheck_travel_mm),
	KDBL(struct conf, "failsafe.speed_xcheck_frozen_kph", 0, 10, ctl.speed_xcheck_frozen_kph),

	KDBL(struct conf, "conditioning.deriv_cutoff_hz", 0.1, 10000, ctl.deriv_cutoff_hz),
	KDBL(struct conf, "conditioning.accel_cutoff_hz", 0.01, 1000, ctl.accel_cutoff_hz),
	KDBL(struct conf, "conditioning.body_hp_hz", 0.01, 5, ctl.body_hp_hz),
	KMS(struct conf, "conditioning.reset_gap_ms", 0, 60000, ctl.reset_gap_us),
	KDBL(struct conf, "conditioning.quant_hyst", 0, 1, ctl.quant_hyst),

	KDBL(struct conf, "bottom_out.travel_pct", 50, 100, ctl.bo_travel_pct),
	KDBL(struct conf, "bottom_out.fast_travel_pct", 0, 100, ctl.bo_fast_travel_pct),
	KDBL(struct conf, "bottom_out.fast_vel_mm_s", 1, 1e6, ctl.bo_fast_vel_mm_s),
	KDBL(struct conf, "bottom_out.exit_pct", 0, 100, ctl.bo_exit_pct),
	KMS(struct conf, "bottom_out.hold_ms", 0, 60000, ctl.bo_hold_us),

	KDBL(struct conf, "anti_dive.decel_on_m_s2", 0.01, 50, ctl.ad_decel_on_m_s2),
	KDBL(struct conf, "anti_dive.decel_off_m_s2", 0, 50, ctl.ad_decel_off_m_s2),
	KDBL(struct conf, "anti_dive.pressure_on_bar", 0, 1000, ctl.ad_pressure_on_bar),
	KDBL(struct conf, "anti_dive.pressure_off_bar", 0, 1000, ctl.ad_pressure_off_bar),
	KDBL(struct conf, "anti_dive.switch_decel_m_s2", 0, 20, ctl.ad_switch_decel_m_s2),
	KDBL(struct conf, "anti_dive.bar_decel_m_s2", 0, 20, ctl.ad_bar_decel_m_s2),
	KDBL(struct conf, "anti_dive.min_kph", 0, 100, ctl.ad_min_kph),
	KDBL(struct conf, "anti_dive.full_n", 1, 1e6, ctl.ad_full_n),
	KDBL(struct conf, "anti_dive.front_comp_add", -1000, 1000, ctl.ad_front_comp_add),
	KDBL(struct conf, "anti_dive.rear_reb_add", -1000, 1000, ctl.ad_rear_reb_add),
	KMS(struct conf, "anti_dive.min_on_ms", 0, 60000, ctl.ad_min_on_us),
	KMS(struct conf, "anti_dive.min_off_ms", 0, 60000, ctl.ad_min_off_us),

	KDBL(struct conf, "top_out.vel_on_mm_s", 1, 1e6, ctl.to_vel_on_mm_s),
	KDBL(struct conf, "top_out.vel_off_mm_s", 0, 1e6, ctl.to_vel_off_mm_s),
	KMS(struct conf, "top_out.hold_ms", 0, 60000, ctl.to_hold_us),
	KDBL(struct conf, "top_out.reb_add", -1000, 1000, ctl.to_reb_add),

	KDBL(struct conf, "roughness.hp_hz", 0.01, 1000, ctl.rough_hp_hz),
	KDBL(struct conf, "roughness.tau_s", 0.05, 600, ctl.rough_tau_s),
	KDBL(struct conf, "roughness.lp_hz", 0, 10000, ctl.rough_lp_hz),
	KDBL(struct conf, "roughness.min_kph", 1, 400, ctl.rough_min_kph),
	KENUM(struct conf, "roughness.class_on", road_classes, ctl.rough_class_on),
	KENUM(struct conf, "roughness.class_off", road_classes, ctl.rough_class_off),
	KMS(struct conf, "roughness.dwell_ms", 0, 600000, ctl.rough_dwell_us),
	SETTING_KEYS(struct conf, "roughness.offset", ctl.rough_offset),

	KDBL(struct conf, "speed_map.on_kph", 0, 400, ctl.sm_on_kph),
	KDBL(struct conf, "speed_map.off_kph", 0, 400, ctl.sm_off_kph), KLIST("speed_map.points"),

	KDBL(struct conf, "temperature.ref_c", -30, 150, ctl.temp_ref_c),
	KDBL(struct conf, "temperature.visc_per_c", 0.9, 1, ctl.temp_visc_per_c),
	KDBL(struct conf, "temperature.deadband_c", 0, 50, ctl.temp_deadband_c),

	KLIST("advisory"), /* conf_adv.c */
};

static const struct conf_key mode_schema[] = {
	KSTR_REQ(struct ctl_mode, "name", name),
	SETTING_KEYS(struct ctl_mode, "front", axle[0]),
	SETTING_KEYS(struct ctl_mode, "rear", axle[1]),
};

static const struct conf_key point_schema[] = {
	KDBL_REQ(struct ctl_speed_point, "speed_kph", 0, 400, speed_kph),
	SETTING_KEYS(struct ctl_speed_point, "front", offset[0]),
	SETTING_KEYS(struct ctl_speed_point, "rear", offset[1]),
};

/* One point of a damper map (copied into ctl_damper_params' parallel arrays). */
struct conf_map_point {
	double setting, comp_ns_m, rebound_ns_m;
};

static const struct conf_key map_schema[] = {
	KDBL_REQ(struct conf_map_point, "setting", -1000, 1000, setting),
	KDBL_REQ(struct conf_map_point, "comp_ns_m", 0, 1e6, comp_ns_m),
	KDBL_REQ(struct conf_map_point, "rebound_ns_m", 0, 1e6, rebound_ns_m),
};

static const char *const map_paths[CTL_MAX_AXLES] = { "vehicle.front.damper.map",
						      "vehicle.rear.damper.map" };

/* One E2E-protected message (core/e2e.h gives the arithmetic of each profile). */
static const struct conf_key e2e_schema[] = {
	KBIND_REQ(struct conf_e2e, "message", message),
	KENUM(struct conf_e2e, "profile", e2e_profile_names, profile),
	KBIND(struct conf_e2e, "crc", crc),
	KBIND_REQ(struct conf_e2e, "counter", counter),
	KU32(struct conf_e2e, "data_id", 0, 0xFFFF, data_id),
	KENUM(struct conf_e2e, "id_mode", e2e_id_mode_names, id_mode),
	KBIND(struct conf_e2e, "nibble", nibble),
	KLIST("data_id_list"),
	KU32(struct conf_e2e, "max_delta_counter", 1, 0xFFFFFFFFu, max_delta_counter),
	KU32(struct conf_e2e, "counter_min", 0, 0xFFFFFFFFu, counter_min),
	KU32(struct conf_e2e, "counter_max", 0, 0xFFFFFFFFu, counter_max),
	KENUM(struct conf_e2e, "checksum", e2e_checksum_names, checksum),
	KENUM(struct conf_e2e, "checksum_cover", e2e_cover_names, cover),
	KBOOL(struct conf_e2e, "checksum_negate", negate),
	KU8(struct conf_e2e, "id_bytes", 0, 2, id_bytes),
	KU32(struct conf_e2e, "crc_width", 0, 32, crc_width),
	KU32(struct conf_e2e, "crc_poly", 0, 0xFFFFFFFFu, crc_poly),
	KU32(struct conf_e2e, "crc_init", 0, 0xFFFFFFFFu, crc_init),
	KU32(struct conf_e2e, "crc_xorout", 0, 0xFFFFFFFFu, crc_xorout),
	KBOOL(struct conf_e2e, "crc_refin", crc_refin),
	KBOOL(struct conf_e2e, "crc_refout", crc_refout),
};

/* The defaults of an e2e entry: the shipped scheme (P01, both id bytes, jumps of 2 lost). */
static void conf_e2e_default(struct conf_e2e *e)
{
	memset(e, 0, sizeof(*e));
	e->profile = E2E_PROFILE_P01;
	e->id_mode = E2E_ID_BOTH;
	e->max_delta_counter = 2;
}

/* e2e[i].data_id_list: 16 integers 0..255, the P02 data id of each counter value. */
static void conf_load_id_list(const struct conf_ctx *c, config_setting_t *elem, unsigned int i,
			      struct conf_e2e *e)
{
	config_setting_t *l = config_setting_lookup(elem, "data_id_list");
	int n;

	if (!l)
		return;
	n = config_setting_length(l);
	if (config_setting_type(l) != CONFIG_TYPE_ARRAY || n != 16) {
		conf_errors_add(c->errs,
				"%s:%u: 'e2e[%u].data_id_list' must be an array of 16 integers "
				"0..255 (one per counter value), found %d element%s",
				conf_src(c, l), config_setting_source_line(l), i, n,
				n == 1 ? "" : "s");
		return;
	}
	for (int k = 0; k < n; k++) {
		config_setting_t *v = config_setting_get_elem(l, (unsigned int)k);
		long long x = config_setting_type(v) == CONFIG_TYPE_INT ||
					      config_setting_type(v) == CONFIG_TYPE_INT64
				      ? config_setting_get_int64(v)
				      : -1;

		if (x < 0 || x > 255) {
			conf_errors_add(c->errs,
					"%s:%u: 'e2e[%u].data_id_list[%d]' must be an integer "
					"0..255",
					conf_src(c, l), config_setting_source_line(l), i, k);
			return;
		}
		e->data_id_list[k] = (uint8_t)x;
	}
	e->n_data_id_list = 16;
}

static void conf_load_modes(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	unsigned int n;
	config_setting_t *list = conf_list(c, root, "modes", CTL_MAX_MODES, &n);

	if (!list)
		return;
	out->ctl.n_modes = (uint8_t)n;
	for (unsigned int i = 0; i < n; i++) {
		struct ctl_mode *m = &out->ctl.modes[i];
		char shown[32];

		memset(m, 0, sizeof(*m));
		for (int a = 0; a < CTL_MAX_AXLES; a++) {
			m->axle[a].comp_ls = NAN;
			m->axle[a].comp_hs = NAN;
			m->axle[a].rebound = NAN;
		}
		snprintf(shown, sizeof(shown), "modes[%u].", i);
		conf_walk(c, config_setting_get_elem(list, i), shown, mode_schema,
			  N_OF(mode_schema), m);
		for (int a = 0; a < CTL_MAX_AXLES; a++) {
			struct ctl_setting *st = &m->axle[a];
			/* The rear defaults to the front; a single-valve damper's hs to its ls. */
			if (a > 0 && isnan(st->comp_ls) && isnan(st->rebound))
				*st = m->axle[0];
			if (isnan(st->comp_hs))
				st->comp_hs = st->comp_ls;
			if (isnan(st->comp_ls) || isnan(st->rebound))
				conf_errors_add(c->errs,
						"%s:%u: 'modes[%u].%s' needs comp_ls and rebound",
						conf_src(c, config_setting_get_elem(list, i)),
						config_setting_source_line(
							config_setting_get_elem(list, i)),
						i, a ? "rear" : "front");
		}
	}
}

static void conf_load_points(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	unsigned int n;
	config_setting_t *list = conf_list(c, root, "speed_map.points", CTL_MAX_SPEED_POINTS, &n);

	if (!list)
		return;
	out->ctl.n_speed_points = (uint8_t)n;
	for (unsigned int i = 0; i < n; i++) {
		struct ctl_speed_point *p = &out->ctl.speed_map[i];
		char shown[40];

		memset(p, 0, sizeof(*p));
		snprintf(shown, sizeof(shown), "speed_map.points[%u].", i);
		conf_walk(c, config_setting_get_elem(list, i), shown, point_schema,
			  N_OF(point_schema), p);
	}
}

/* The damper maps: setting -> N s/m, compression and rebound apart (ctl_damper_params). */
static void conf_load_maps(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	for (unsigned int a = 0; a < CTL_MAX_AXLES; a++) {
		struct ctl_damper_params *d = &out->ctl.axle[a].damper;
		unsigned int n;
		config_setting_t *list = conf_list(c, root, map_paths[a], CTL_DAMPER_MAP_MAX, &n);

		if (!list)
			continue;
		if (n < 2) {
			conf_errors_add(c->errs,
					"%s:%u: '%s' needs 2 points at least (act_min and "
					"act_max: the linear map)",
					conf_src(c, list), config_setting_source_line(list),
					map_paths[a]);
			continue;
		}
		d->n_map = (uint8_t)n;
		for (unsigned int i = 0; i < n; i++) {
			struct conf_map_point pt = { 0 };
			char shown[48];

			snprintf(shown, sizeof(shown), "%s[%u].", map_paths[a], i);
			conf_walk(c, config_setting_get_elem(list, i), shown, map_schema,
				  N_OF(map_schema), &pt);
			d->map_setting[i] = pt.setting;
			d->map_comp_ns_m[i] = pt.comp_ns_m;
			d->map_reb_ns_m[i] = pt.rebound_ns_m;
		}
	}
}

static void conf_load_e2e(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	unsigned int n;
	config_setting_t *list = conf_list(c, root, "e2e", CONF_MAX_E2E, &n);

	if (!list)
		return;
	out->n_e2e = n;
	for (unsigned int i = 0; i < n; i++) {
		struct conf_e2e *e = &out->e2e[i];
		config_setting_t *elem = config_setting_get_elem(list, i);
		char shown[24];

		conf_e2e_default(e);
		snprintf(shown, sizeof(shown), "e2e[%u].", i);
		conf_walk(c, elem, shown, e2e_schema, N_OF(e2e_schema), e);
		e->has_data_id = config_setting_lookup(elem, "data_id") != NULL;
		conf_load_id_list(c, elem, i, e);
	}
}

/* Mode references by name: "auto" or an entry of the mode table. */
static void conf_resolve_mode(const struct conf_ctx *c, config_setting_t *root, const char *path,
			      const char *name, const struct ctl_params *p, bool auto_ok,
			      uint8_t *ret)
{
	config_setting_t *s = config_setting_lookup(root, path);

	if (auto_ok && strcmp(name, "auto") == 0) {
		*ret = CTL_MODE_AUTO;
		return;
	}
	for (uint8_t i = 0; i < p->n_modes; i++) {
		if (strcmp(name, p->modes[i].name) == 0) {
			*ret = i;
			return;
		}
	}
	conf_errors_add(c->errs, "%s:%u: '%s' names no entry of 'modes'%s: \"%s\"", conf_src(c, s),
			s ? config_setting_source_line(s) : 0u, path,
			auto_ok ? " nor \"auto\"" : "", name);
}

/* Shell defaults; the core's come from ctl_params_default(). The tables' ranges are the
 * control core's own limits (ctl_params_check()) where it has one, so the walk reports them in
 * the file's keys and units. */
static void conf_defaults(struct conf *c)
{
	memset(c, 0, sizeof(*c));
	snprintf(c->node, sizeof(c->node), "SUSPD");
	snprintf(c->state_dir, sizeof(c->state_dir), "/var/lib/suspd");
	c->state_save_period_s = 60;
	c->can_restart_delay_us = 100000;
	c->can_reopen_us = 500000;
	c->can_wait_at_start = true;
	c->rx_budget = 64;
	c->front_load_pct = 45.0;
	ctl_params_default(&c->ctl);
	for (int i = 0; i < CTL_SIG_COUNT; i++)
		c->ctl.sig[i].present = false;
	/* A law needs the axle's accelerometer, which a file may not bind: off unless it says. */
	for (int i = 0; i < CTL_MAX_AXLES; i++)
		c->ctl.axle[i].law = CTL_LAW_NONE;
	snprintf(c->default_mode, sizeof(c->default_mode), "auto");
	snprintf(c->auto_base_mode, sizeof(c->auto_base_mode), "%s", c->ctl.modes[0].name);
}

/* dbc = "..." is relative to the folder of the file that set it unless absolute. */
static void conf_resolve_dbc(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	config_setting_t *s = config_setting_lookup(root, "dbc");
	const char *file = conf_src(c, s);
	const char *slash = strrchr(file, '/');
	char raw[CONF_PATH_MAX];
	int w;

	if (!out->dbc_path[0] || out->dbc_path[0] == '/')
		return;
	out->dbc_relative = true;
	snprintf(raw, sizeof(raw), "%s", out->dbc_path);
	if (slash)
		w = snprintf(out->dbc_path, sizeof(out->dbc_path), "%.*s/%s", (int)(slash - file),
			     file, raw);
	else
		w = snprintf(out->dbc_path, sizeof(out->dbc_path), "./%s", raw);
	if (w < 0 || (size_t)w >= sizeof(out->dbc_path))
		conf_errors_add(c->errs, "%s:%u: 'dbc' path too long", file, out->dbc_line);
}

static void conf_resolve(const struct conf_ctx *c, config_setting_t *root, struct conf *out)
{
	config_setting_t *s;
	const char *env;

	s = config_setting_lookup(root, "dbc");
	out->dbc_line = s ? config_setting_source_line(s) : 0;
	conf_resolve_dbc(c, root, out);
	for (int i = 0; i < CTL_SIG_COUNT; i++) {
		char path[64];

		out->ctl.sig[i].present = out->in[i].signal.name[0] != '\0';
		snprintf(path, sizeof(path), "%s.cycle_ms", conf_in_path((unsigned int)i));
		out->in[i].cycle_set = config_setting_lookup(root, path) != NULL;
		s = config_setting_lookup(root, conf_in_path((unsigned int)i));
		out->in[i].group_line = s ? config_setting_source_line(s) : 0;
		/* the group's file too, for messages that point at the group (conf_locate()) */
		conf_note(c, s, "", conf_in_path((unsigned int)i));
	}
	for (unsigned int g = 0; g < CONF_GROUP_COUNT; g++) {
		s = config_setting_lookup(root, conf_group_path(g));
		out->group_line[g] = s ? config_setting_source_line(s) : 0;
		conf_note(c, s, "", conf_group_path(g));
	}
	if (!out->ctl.sig[CTL_SIG_BRAKE].present)
		out->ctl.brake_kind = CTL_BRAKE_ABSENT;
	conf_resolve_mode(c, root, "mode.default", out->default_mode, &out->ctl, true,
			  &out->ctl.default_mode);
	conf_resolve_mode(c, root, "mode.auto_base", out->auto_base_mode, &out->ctl, false,
			  &out->ctl.auto_base_mode);
	if (out->interface[0] && !cansock_ifname_valid(out->interface)) {
		s = config_setting_lookup(root, "interface");
		conf_errors_add(c->errs, "%s:%u: 'interface' is not a valid interface name: \"%s\"",
				conf_src(c, s), s ? config_setting_source_line(s) : 0u,
				out->interface);
	}
	/* systemd's StateDirectory= sets a colon-separated list; the first entry is ours. */
	env = getenv("STATE_DIRECTORY");
	if (env && *env) {
		size_t n = strcspn(env, ":");

		if (n < sizeof(out->state_dir))
			snprintf(out->state_dir, sizeof(out->state_dir), "%.*s", (int)n, env);
	}
}

/* ---- reading and merging the files ------------------------------------------------------ */

static int conf_name_cmp(const void *a, const void *b)
{
	return strcmp((const char *)a, (const char *)b);
}

/* Appends the *.conf files of folder dir (lexical order) to out->files. A missing folder is
 * fine when optional. */
static int conf_scan_dir(const char *dir, bool optional, struct conf *out, struct conf_errors *errs)
{
	unsigned int first = out->n_files;
	struct dirent *de;
	DIR *d = opendir(dir);
	int r = 0;

	if (!d) {
		r = -errno;
		if (optional && (r == -ENOENT || r == -ENOTDIR))
			return 0;
		conf_errors_add(errs, "%s: cannot open the folder: %s", dir, strerror(-r));
		return r;
	}
	while ((de = readdir(d))) {
		size_t n = strlen(de->d_name);
		int w;

		if (de->d_name[0] == '.' || n < 6 || strcmp(de->d_name + n - 5, ".conf") != 0)
			continue;
		if (out->n_files >= CONF_MAX_FILES) {
			conf_errors_add(errs, "%s: more than %d configuration files", dir,
					CONF_MAX_FILES);
			r = -E2BIG;
			break;
		}
		w = snprintf(out->files[out->n_files], CONF_FILE_MAX, "%s/%s", dir, de->d_name);
		if (w < 0 || w >= CONF_FILE_MAX) {
			conf_errors_add(errs, "%s/%s: path too long", dir, de->d_name);
			r = -ENAMETOOLONG;
			break;
		}
		/* a *.conf that is not a regular file is reported by conf_open(), not skipped */
		out->n_files++;
	}
	closedir(d);
	qsort(out->files[first], out->n_files - first, CONF_FILE_MAX, conf_name_cmp);
	return r;
}

/* The files of `path`: a folder's *.conf, or the file and then the *.conf of "path.d/". */
static int conf_find_files(const char *path, struct conf *out, struct conf_errors *errs)
{
	char dropins[CONF_FILE_MAX + 4];
	struct stat st;
	int r;

	out->n_files = 0;
	if (strlen(path) >= CONF_FILE_MAX - 8) {
		conf_errors_add(errs, "%s: path too long", path);
		return -ENAMETOOLONG;
	}
	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
		r = conf_scan_dir(path, false, out, errs);
		if (r == 0 && out->n_files == 0) {
			conf_errors_add(errs, "%s: the folder has no *.conf file", path);
			r = -ENOENT;
		}
		return r;
	}
	snprintf(out->files[out->n_files++], CONF_FILE_MAX, "%s", path);
	snprintf(dropins, sizeof(dropins), "%s.d", path);
	return conf_scan_dir(dropins, true, out, errs);
}

/*
 * libconfig reports a missing '}' at the end of the file. This finds where the group that is
 * never closed was opened (and a closer that closes nothing), skipping strings and comments.
 */
static void conf_brace_hint(const char *file, const char *text, size_t len,
			    struct conf_errors *errs)
{
	struct {
		char ch;
		unsigned int line;
		char name[CONF_KEY_MAX];
	} stack[64];
	unsigned int depth = 0, line = 1;
	char word[CONF_KEY_MAX] = "";
	size_t wl = 0;

	for (size_t i = 0; i < len; i++) {
		char ch = text[i];

		if (ch == '\n') {
			line++;
		} else if (ch == '#' || (ch == '/' && i + 1 < len && text[i + 1] == '/')) {
			while (i + 1 < len && text[i + 1] != '\n')
				i++;
		} else if (ch == '/' && i + 1 < len && text[i + 1] == '*') {
			for (i += 2; i + 1 < len && !(text[i] == '*' && text[i + 1] == '/'); i++)
				line += text[i] == '\n';
			i++;
		} else if (ch == '"') {
			for (i++; i < len && text[i] != '"'; i++) {
				line += text[i] == '\n';
				i += text[i] == '\\';
			}
		} else if (ch == '{' || ch == '(' || ch == '[') {
			if (depth < N_OF(stack)) {
				stack[depth].ch = ch;
				stack[depth].line = line;
				snprintf(stack[depth].name, sizeof(stack[depth].name), "%s", word);
			}
			depth++;
			wl = 0;
			word[0] = '\0';
		} else if (ch == '}' || ch == ')' || ch == ']') {
			char want = ch == '}' ? '{' : ch == ')' ? '(' : '[';

			if (depth == 0) {
				conf_errors_add(errs,
						"%s:%u: '%c' closes nothing: a group was closed "
						"twice or never opened",
						file, line, ch);
				return;
			}
			depth--;
			if (depth < N_OF(stack) && stack[depth].ch != want) {
				conf_errors_add(errs,
						"%s:%u: '%c' closes the '%c' opened at line %u",
						file, line, ch, stack[depth].ch, stack[depth].line);
				return;
			}
		} else if ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_' ||
			   (wl && ch >= '0' && ch <= '9')) {
			if (wl + 1 < sizeof(word))
				word[wl++] = ch;
			word[wl] = '\0';
		} else if (ch != ' ' && ch != '\t' && ch != '=' && ch != ':' && ch != '\r') {
			wl = 0;
			word[0] = '\0';
		} else if (ch == ' ' || ch == '\t') {
			/* "name = {": keep the name across the blanks and the '=' */
		}
	}
	if (depth > 0 && depth <= N_OF(stack)) {
		unsigned int d = 0;

		/* The outermost group still open is the one whose closer is missing. */
		conf_errors_add(errs,
				"%s:%u: '%s%s%c' opened here is never closed (a '%c' is missing)",
				file, stack[d].line, stack[d].name, stack[d].name[0] ? " = " : "",
				stack[d].ch,
				stack[d].ch == '{'   ? '}'
				: stack[d].ch == '(' ? ')'
						     : ']');
	}
}

/*
 * Opens a configuration file for libconfig into *ret: 0, or -errno with an error naming the path
 * and why (-EISDIR a directory, -EINVAL a device, FIFO or socket, else why open failed).
 * Non-blocking open, so a FIFO cannot hang the start; the flag is cleared before reading.
 */
static int conf_open(const char *file, FILE **ret, struct conf_errors *errs)
{
	struct stat st;
	int fd = open(file, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	int r;

	if (fd < 0) {
		r = -errno;
		conf_errors_add(errs, "%s: cannot open: %s", file, strerror(-r));
		return r;
	}
	if (fstat(fd, &st) < 0) {
		r = -errno;
		conf_errors_add(errs, "%s: cannot read: %s", file, strerror(-r));
		goto out_close;
	}
	if (!S_ISREG(st.st_mode)) {
		r = S_ISDIR(st.st_mode) ? -EISDIR : -EINVAL;
		conf_errors_add(errs, "%s: %s, not a configuration file", file,
				S_ISDIR(st.st_mode) ? "is a directory"
						    : "is a device, FIFO or socket");
		goto out_close;
	}
	if (fcntl(fd, F_SETFL, 0) < 0 || !(*ret = fdopen(fd, "r"))) {
		r = -errno;
		conf_errors_add(errs, "%s: cannot read: %s", file, strerror(-r));
		goto out_close;
	}
	return 0;
out_close:
	close(fd);
	return r;
}

/*
 * libconfig says only "cannot open include file": this names the file of the @include on that
 * line (relative to dir, as libconfig resolves it) and why it cannot be read.
 */
static void conf_include_hint(const char *file, const char *dir, const char *text, size_t len,
			      unsigned int line, struct conf_errors *errs)
{
	char path[CONF_FILE_MAX * 2];
	const char *p = text, *end = text + len, *q, *r;
	const char *why = "cannot be read";
	struct stat st;

	for (unsigned int l = 1; l < line && p < end; p++)
		if (*p == '\n')
			l++;
	q = memchr(p, '"', (size_t)(end - p));
	r = q ? memchr(q + 1, '"', (size_t)(end - q - 1)) : NULL;
	if (!q || !r || memchr(p, '\n', (size_t)(q - p)))
		return;
	snprintf(path, sizeof(path), "%s%s%.*s", q[1] == '/' ? "" : dir, q[1] == '/' ? "" : "/",
		 (int)(r - q - 1), q + 1);
	if (stat(path, &st) < 0)
		why = strerror(errno);
	else if (S_ISDIR(st.st_mode))
		why = "is a directory";
	else if (!S_ISREG(st.st_mode))
		why = "is a device, FIFO or socket";
	conf_errors_add(errs, "%s:%u: the @include file %s: %s", file, line, path, why);
}

/* Reads one file into cfg (initialised here; destroy it also on failure). */
static int conf_read_one(const char *file, config_t *cfg, struct conf_errors *errs)
{
	char dir[CONF_FILE_MAX];
	const char *slash = strrchr(file, '/');
	char *text = NULL;
	size_t len = 0;
	FILE *f = NULL;
	int r;

	config_init(cfg);
	snprintf(dir, sizeof(dir), "%.*s", slash ? (int)(slash - file) : 1, slash ? file : ".");
	config_set_include_dir(cfg, dir);
	r = conf_open(file, &f, errs);
	if (r < 0)
		return r;
	if (config_read(cfg, f) == CONFIG_TRUE) {
		fclose(f);
		return 0;
	}
	fclose(f);
	conf_errors_add(errs, "%s:%d: %s", file, config_error_line(cfg), config_error_text(cfg));
	if (file_read_all(file, CONF_DBC_MAX_BYTES, &text, &len) == 0) {
		if (config_error_text(cfg) &&
		    strcmp(config_error_text(cfg), "cannot open include file") == 0)
			conf_include_hint(file, dir, text, len,
					  (unsigned int)config_error_line(cfg), errs);
		else
			conf_brace_hint(file, text, len, errs);
		free(text);
	}
	return -EINVAL;
}

static void conf_copy(config_setting_t *parent, const config_setting_t *src, const char *file);

/* The value of scalar src into dst (of the same type). */
static void conf_set_scalar(config_setting_t *dst, const config_setting_t *src)
{
	switch (config_setting_type(src)) {
	case CONFIG_TYPE_INT:
		config_setting_set_int(dst, config_setting_get_int(src));
		break;
	case CONFIG_TYPE_INT64:
		config_setting_set_int64(dst, config_setting_get_int64(src));
		break;
	case CONFIG_TYPE_FLOAT:
		config_setting_set_float(dst, config_setting_get_float(src));
		break;
	case CONFIG_TYPE_BOOL:
		config_setting_set_bool(dst, config_setting_get_bool(src));
		break;
	case CONFIG_TYPE_STRING:
		config_setting_set_string(dst, config_setting_get_string(src));
		break;
	default:
		break;
	}
	config_setting_set_format(dst, config_setting_get_format(src));
}

static void conf_copy_children(config_setting_t *dst, const config_setting_t *src, const char *file)
{
	int n = config_setting_length(src);

	for (int i = 0; i < n; i++)
		conf_copy(dst, config_setting_get_elem(src, (unsigned int)i), file);
}

/* A deep copy of src as a new child of parent (a member of a group, an element otherwise). */
static void conf_copy(config_setting_t *parent, const config_setting_t *src, const char *file)
{
	const char *name = config_setting_is_group(parent) ? config_setting_name(src) : NULL;
	config_setting_t *dst = config_setting_add(parent, name, config_setting_type(src));

	if (!dst)
		return;
	dst->line = config_setting_source_line(src);
	dst->file = file;
	if (config_setting_is_aggregate(src))
		conf_copy_children(dst, src, file);
	else
		conf_set_scalar(dst, src);
}

/*
 * Merges group src (of `file`) into dst key by key, as systemd drop-ins do: a group merges into
 * the group of the same name; any other setting (a value, an array, a list) replaces the one
 * of the same name in place, whole.
 */
static void conf_merge(config_setting_t *dst, const config_setting_t *src, const char *file)
{
	int n = config_setting_length(src);

	for (int i = 0; i < n; i++) {
		const config_setting_t *s = config_setting_get_elem(src, (unsigned int)i);
		config_setting_t *d = config_setting_get_member(dst, config_setting_name(s));

		if (d && config_setting_is_group(d) && config_setting_is_group(s)) {
			d->line = config_setting_source_line(s);
			d->file = file;
			conf_merge(d, s, file);
			continue;
		}
		if (d && config_setting_type(d) == config_setting_type(s)) {
			d->line = config_setting_source_line(s);
			d->file = file;
			if (!config_setting_is_aggregate(s)) {
				conf_set_scalar(d, s);
				continue;
			}
			while (config_setting_length(d) > 0)
				config_setting_remove_elem(d, 0);
			conf_copy_children(d, s, file);
			continue;
		}
		if (d)
			config_setting_remove(dst, config_setting_name(s));
		conf_copy(dst, s, file);
	}
}

/* Reads every file of out->files and merges them in order into cfg (initialised here). */
static int conf_read_merged(struct conf *out, config_t *cfg, struct conf_errors *errs)
{
	int r = 0;

	config_init(cfg);
	for (unsigned int i = 0; i < out->n_files; i++) {
		config_t one;
		int ri = conf_read_one(out->files[i], &one, errs);

		if (ri == 0)
			conf_merge(config_root_setting(cfg), config_root_setting(&one),
				   out->files[i]);
		else if (r == 0)
			r = ri;
		config_destroy(&one);
	}
	return r;
}

static int conf_load_tree(const char *file, struct conf *out, config_t *cfg,
			  struct conf_errors *errs)
{
	struct conf_ctx c = { .file = file, .errs = errs, .conf = out };
	config_setting_t *root;
	int r;

	conf_defaults(out);
	r = conf_find_files(file, out, errs);
	if (r < 0) {
		config_init(cfg);
		return r;
	}
	c.file = out->files[0];
	snprintf(out->file, sizeof(out->file), "%s", file);
	r = conf_read_merged(out, cfg, errs);
	if (r < 0)
		return r;
	root = config_root_setting(cfg);
	conf_walk(&c, root, "", conf_schema, N_OF(conf_schema), out);
	conf_load_modes(&c, root, out);
	conf_load_points(&c, root, out);
	conf_load_maps(&c, root, out);
	conf_load_e2e(&c, root, out);
	out->adv_given = conf_adv_load(&c, root, &out->ctl, &out->adv);
	if (out->origins_full)
		conf_errors_add(errs, "%s: more than %d settings", file, CONF_MAX_ORIGINS);
	if (errs->count == 0) {
		conf_derive(out);
		conf_resolve(&c, root, out);
	}
	return errs->count ? -EINVAL : 0;
}

int conf_load(const char *file, struct conf *ret, struct conf_errors *errs)
{
	static struct conf out; /* large: kept off the stack; loading is single-threaded */
	config_t cfg;
	int r;

	r = conf_load_tree(file, &out, &cfg, errs);
	config_destroy(&cfg);
	if (r == 0)
		*ret = out;
	return r;
}

size_t conf_load_schema(struct conf_schema_part *parts, size_t max)
{
	static struct conf d; /* the defaults, as conf_load() starts from them */
	static struct conf_e2e e2e_d;
	const struct conf_schema_part mine[] = {
		{ "", conf_schema, N_OF(conf_schema), &d, NULL },
		{ "modes[N].", mode_schema, N_OF(mode_schema), NULL,
		  "one entry per mode, index N = the mode number on the bus; the rear defaults to "
		  "the front, comp_hs to comp_ls" },
		{ "speed_map.points[N].", point_schema, N_OF(point_schema), NULL,
		  "offsets per speed, linear between points, ascending speed_kph" },
		{ "e2e[N].", e2e_schema, N_OF(e2e_schema), &e2e_d,
		  "one entry per E2E-protected message" },
		{ "vehicle.AXLE.damper.map[N].", map_schema, N_OF(map_schema), NULL,
		  "the damper map, setting -> wheel-referred N s/m, compression and rebound apart, "
		  "from act_min to act_max (docs/tuning.md)" },
	};
	size_t n = 0;

	conf_defaults(&d);
	conf_e2e_default(&e2e_d);
	for (size_t i = 0; i < N_OF(mine) && n < max; i++)
		parts[n++] = mine[i];
	return n + conf_adv_schema(parts + n, max - n, &d.ctl);
}

void conf_fill_effective(config_t *tree, const struct conf *c)
{
	config_setting_t *root = config_root_setting(tree);
	config_setting_t *list;

	for (size_t i = 0; i < N_OF(conf_schema); i++) {
		const struct conf_key *k = &conf_schema[i];
		bool role = false;

		/* An absent input role stays absent: its defaults mean nothing. */
		for (unsigned int r = 0; k->path && r < CTL_SIG_COUNT; r++) {
			size_t n = strlen(conf_in_path(r));

			if (strncmp(k->path, conf_in_path(r), n) == 0 && k->path[n] == '.')
				role = !c->in[r].signal.name[0];
		}
		if (!role)
			conf_fill(root, k, 1, c);
	}
	list = config_setting_lookup(root, "modes");
	for (unsigned int i = 0; list && i < c->ctl.n_modes; i++)
		conf_fill(config_setting_get_elem(list, i), mode_schema, N_OF(mode_schema),
			  &c->ctl.modes[i]);
	list = config_setting_lookup(root, "speed_map.points");
	for (unsigned int i = 0; list && i < c->ctl.n_speed_points; i++)
		conf_fill(config_setting_get_elem(list, i), point_schema, N_OF(point_schema),
			  &c->ctl.speed_map[i]);
	for (unsigned int a = 0; a < CTL_MAX_AXLES; a++) {
		const struct ctl_damper_params *d = &c->ctl.axle[a].damper;

		list = config_setting_lookup(root, map_paths[a]);
		for (unsigned int i = 0; list && i < d->n_map; i++) {
			struct conf_map_point pt = { d->map_setting[i], d->map_comp_ns_m[i],
						     d->map_reb_ns_m[i] };

			conf_fill(config_setting_get_elem(list, i), map_schema, N_OF(map_schema),
				  &pt);
		}
	}
	list = config_setting_lookup(root, "e2e");
	for (unsigned int i = 0; list && i < c->n_e2e; i++)
		conf_fill(config_setting_get_elem(list, i), e2e_schema, N_OF(e2e_schema),
			  &c->e2e[i]);
	conf_adv_fill(root, c);
}

int conf_load_effective(const char *file, struct conf *ret, config_t *ret_tree,
			struct conf_errors *errs)
{
	int r = conf_load_tree(file, ret, ret_tree, errs);

	if (r < 0)
		config_destroy(ret_tree);
	return r;
}

int conf_load_all(const char *file, const char *ifname_override, struct conf *ret_conf,
		  struct map *ret_map, struct conf_errors *errs)
{
	static struct map m; /* large: kept off the stack; copied out on success only */
	char *text = NULL;
	size_t len = 0;
	int r;

	r = conf_load(file, ret_conf, errs);
	if (r < 0)
		return r;
	if (ifname_override) {
		snprintf(ret_conf->interface, sizeof(ret_conf->interface), "%s", ifname_override);
		(void)conf_origin_derive(ret_conf, "interface", "the command line (-i)");
	}
	r = file_read_all(ret_conf->dbc_path, CONF_DBC_MAX_BYTES, &text, &len);
	if (r < 0) {
		const char *where;
		uint32_t line;

		conf_locate(ret_conf, "dbc", NULL, &where, &line);
		conf_errors_add(errs, "%s:%u: cannot read the DBC file %s%s%s%s: %s", where, line,
				ret_conf->dbc_path,
				ret_conf->dbc_relative ? " (a relative 'dbc' is " : "",
				ret_conf->dbc_relative ? "taken from the folder of its file" : "",
				ret_conf->dbc_relative ? ")" : "", strerror(-r));
		return r;
	}
	r = map_load_conf(ret_conf, text, len, &m, errs);
	free(text);
	if (r < 0)
		return r;
	*ret_map = m;
	return 0;
}
