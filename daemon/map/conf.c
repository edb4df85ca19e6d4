/* SPDX-License-Identifier: MIT */
/*
 * conf: the daemon's configuration as plain data (what conf_load() in the shell fills from the
 * libconfig file): the bindings of the core's roles and of the output frames to DBC names, the
 * E2E entries, the core's and the advisory's parameters, and where in the file each group was
 * set. Owns the names of the inputs, outputs and groups as the file spells them, the error
 * collector every loading step appends to, and the last loading step (conf_finish: the DBC
 * cycle times and the core's cross-field check). Pure: no I/O, no allocation.
 */
#include "map/conf.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const in_paths[CTL_SIG_COUNT] = {
	[CTL_SIG_STROKE0] = "inputs.stroke_front",  [CTL_SIG_STROKE1] = "inputs.stroke_rear",
	[CTL_SIG_SPEED] = "inputs.speed",	    [CTL_SIG_BRAKE] = "inputs.brake",
	[CTL_SIG_ACCEL0] = "inputs.accel_front",    [CTL_SIG_ACCEL1] = "inputs.accel_rear",
	[CTL_SIG_TEMP0] = "inputs.temp_front",	    [CTL_SIG_TEMP1] = "inputs.temp_rear",
	[CTL_SIG_DAMPER0] = "inputs.damper_front",  [CTL_SIG_DAMPER1] = "inputs.damper_rear",
	[CTL_SIG_MODE_REQ] = "inputs.mode_request",
};

static const char *const out_paths[CONF_OUT_COUNT] = {
	[CONF_OUT_CMD_MODE] = "outputs.command.mode",
	[CONF_OUT_CMD_COMP_LS_F] = "outputs.command.comp_ls_front",
	[CONF_OUT_CMD_COMP_HS_F] = "outputs.command.comp_hs_front",
	[CONF_OUT_CMD_REB_F] = "outputs.command.rebound_front",
	[CONF_OUT_CMD_COMP_LS_R] = "outputs.command.comp_ls_rear",
	[CONF_OUT_CMD_COMP_HS_R] = "outputs.command.comp_hs_rear",
	[CONF_OUT_CMD_REB_R] = "outputs.command.rebound_rear",
	[CONF_OUT_ST_MODE] = "outputs.status.mode",
	[CONF_OUT_ST_MODE_SEL] = "outputs.status.mode_select",
	[CONF_OUT_ST_FS_STATE] = "outputs.status.fs_state",
	[CONF_OUT_ST_ROAD_CLASS] = "outputs.status.road_class",
	[CONF_OUT_ST_REASON] = "outputs.status.reason",
	[CONF_OUT_ST_FAULT] = "outputs.status.fault",
	[CONF_OUT_ST_ALIVE] = "outputs.status.alive",
	[CONF_OUT_CNT_RX_FRAMES] = "outputs.counters.rx_frames",
	[CONF_OUT_CNT_RX_DROPS] = "outputs.counters.rx_drops",
	[CONF_OUT_CNT_TX_DROPS] = "outputs.counters.tx_drops",
	[CONF_OUT_CNT_MODE_SWITCHES] = "outputs.counters.mode_switches",
	[CONF_OUT_CNT_RX_IGNORED] = "outputs.counters.rx_ignored",
	[CONF_OUT_ADV_PAGE] = "outputs.advice.page",
	[CONF_OUT_ADV_ROAD_CLASS] = "outputs.advice.road_class",
	[CONF_OUT_ADV_SAG_F_PCT] = "outputs.advice.sag_front_pct",
	[CONF_OUT_ADV_SAG_R_PCT] = "outputs.advice.sag_rear_pct",
	[CONF_OUT_ADV_CONFIDENCE] = "outputs.advice.confidence",
	[CONF_OUT_ADV_FINDINGS] = "outputs.advice.finding_count",
	[CONF_OUT_ADV_CODE] = "outputs.advice.code",
	[CONF_OUT_ADV_AXLE] = "outputs.advice.axle",
	[CONF_OUT_ADV_INDEX] = "outputs.advice.index",
	[CONF_OUT_ADV_VALUE] = "outputs.advice.value",
	[CONF_OUT_ADV_LIMIT] = "outputs.advice.limit",
	[CONF_OUT_ADV_SUGGEST] = "outputs.advice.suggest_clicks",
	[CONF_OUT_ADV_SAG_AXLE] = "outputs.advice.sag_axle",
	[CONF_OUT_ADV_ADJ_CHANGE] = "outputs.advice.adjuster_change",
	[CONF_OUT_ADV_ADJ_UNIT] = "outputs.advice.adjuster_unit",
	[CONF_OUT_ADV_SPRING_RATE] = "outputs.advice.spring_rate",
	[CONF_OUT_ADV_RIDE_FREQ] = "outputs.advice.ride_freq",
	[CONF_OUT_ADV_VERDICT] = "outputs.advice.verdict",
	[CONF_OUT_ADV_SAG_MM] = "outputs.advice.sag_mm",
	[CONF_OUT_ADV_DIAG_AXLE] = "outputs.advice.diag_axle",
	[CONF_OUT_ADV_BOTTOM_PER_KM] = "outputs.advice.bottom_outs_per_km",
	[CONF_OUT_ADV_TOP_PER_KM] = "outputs.advice.top_outs_per_km",
	[CONF_OUT_ADV_TRAVEL_MAX] = "outputs.advice.travel_max_pct",
	[CONF_OUT_ADV_TRAVEL_P95] = "outputs.advice.travel_p95_pct",
	[CONF_OUT_ADV_DISTANCE] = "outputs.advice.distance_km",
	[CONF_OUT_SVC_CODE] = "outputs.service_response.code",
	[CONF_OUT_SVC_SEQ] = "outputs.service_response.seq",
	[CONF_OUT_SVC_AXLE] = "outputs.service_response.axle",
	[CONF_OUT_SVC_SAG_MM] = "outputs.service_response.sag_mm",
	[CONF_OUT_SVC_SAG_PCT] = "outputs.service_response.sag_pct",
	[CONF_OUT_SVC_VERDICT] = "outputs.service_response.verdict",
	[CONF_OUT_SVC_HYST] = "outputs.service_response.hysteresis_mm",
};

enum conf_frame conf_out_frame(enum conf_out o)
{
	if (o <= CONF_OUT_CMD_REB_R)
		return CONF_FRAME_COMMAND;
	if (o <= CONF_OUT_ST_ALIVE)
		return CONF_FRAME_STATUS;
	if (o <= CONF_OUT_CNT_RX_IGNORED)
		return CONF_FRAME_COUNTERS;
	if (o <= CONF_OUT_ADV_DISTANCE)
		return CONF_FRAME_ADVICE;
	return CONF_FRAME_SERVICE;
}

const char *conf_out_path(enum conf_out o)
{
	return (unsigned)o < CONF_OUT_COUNT ? out_paths[o] : "outputs.?";
}

static const char *const group_paths[CONF_GROUP_COUNT] = {
	[CONF_GROUP_INPUTS] = "inputs",
	[CONF_GROUP_OUTPUTS] = "outputs",
	[CONF_GROUP_VEHICLE] = "vehicle",
	[CONF_GROUP_MODES] = "modes",
	[CONF_GROUP_MODE] = "mode",
	[CONF_GROUP_FAILSAFE] = "failsafe",
	[CONF_GROUP_CONDITIONING] = "conditioning",
	[CONF_GROUP_BOTTOM_OUT] = "bottom_out",
	[CONF_GROUP_ANTI_DIVE] = "anti_dive",
	[CONF_GROUP_TOP_OUT] = "top_out",
	[CONF_GROUP_ROUGHNESS] = "roughness",
	[CONF_GROUP_SPEED_MAP] = "speed_map",
	[CONF_GROUP_TEMPERATURE] = "temperature",
};

const char *conf_group_path(unsigned int g)
{
	return g < CONF_GROUP_COUNT ? group_paths[g] : "?";
}

uint32_t conf_line_of(const struct conf *c, const char *path)
{
	for (unsigned int i = 0; i < CTL_SIG_COUNT; i++)
		if (strcmp(path, in_paths[i]) == 0 && c->in[i].group_line)
			return c->in[i].group_line;
	for (unsigned int g = 0; g < CONF_GROUP_COUNT; g++)
		if (strcmp(path, group_paths[g]) == 0 && c->group_line[g])
			return c->group_line[g];
	return 1;
}

const char *conf_in_path(unsigned int sig)
{
	return sig < CTL_SIG_COUNT ? in_paths[sig] : "inputs.?";
}

void conf_errors_add(struct conf_errors *errs, const char *fmt, ...)
{
	va_list ap;
	int n;

	errs->count++;
	if (errs->len >= sizeof(errs->text) - 1)
		return;
	va_start(ap, fmt);
	n = vsnprintf(errs->text + errs->len, sizeof(errs->text) - errs->len, fmt, ap);
	va_end(ap);
	if (n < 0)
		return;
	errs->len += (size_t)n;
	if (errs->len >= sizeof(errs->text) - 1)
		errs->len = sizeof(errs->text) - 1;
	else
		errs->text[errs->len++] = '\n';
	errs->text[errs->len] = '\0';
}

/* Where the core's field names live in the file, for the line of a cross-check error. */
static const struct {
	const char *prefix;
	const char *path;
} conf_ctl_paths[] = {
	{ "stroke0", "inputs.stroke_front" },
	{ "stroke1", "inputs.stroke_rear" },
	{ "speed_map", "speed_map" },
	{ "speed", "inputs.speed" },
	{ "brake", "inputs.brake" },
	{ "accel0", "inputs.accel_front" },
	{ "accel1", "inputs.accel_rear" },
	{ "accel_cutoff", "conditioning" },
	{ "temp0", "inputs.temp_front" },
	{ "temp1", "inputs.temp_rear" },
	{ "temp_", "temperature" },
	{ "damper0", "inputs.damper_front" },
	{ "damper1", "inputs.damper_rear" },
	{ "mode_req", "inputs.mode_request" },
	{ "axle", "vehicle" },
	{ "n_axles", "vehicle" },
	{ "modes", "modes" },
	{ "n_modes", "modes" },
	{ "default_mode", "mode" },
	{ "auto_base", "mode" },
	{ "overlays", "mode" },
	{ "ftt", "failsafe" },
	{ "reaction", "failsafe" },
	{ "recover", "failsafe" },
	{ "cmd_period", "failsafe" },
	{ "moving", "failsafe" },
	{ "deriv", "conditioning" },
	{ "body_hp", "conditioning" },
	{ "quant", "conditioning" },
	{ "bo_", "bottom_out" },
	{ "ad_", "anti_dive" },
	{ "to_", "top_out" },
	{ "rough", "roughness" },
	{ "sm_", "speed_map" },
	{ "n_speed", "speed_map" },
};

int conf_finish(struct conf *c, const uint32_t cycle_us[CTL_SIG_COUNT], struct conf_errors *errs)
{
	char msg[256];
	const char *path = NULL;

	for (unsigned int i = 0; i < CTL_SIG_COUNT; i++)
		if (!c->in[i].cycle_set && cycle_us[i])
			c->ctl.sig[i].cycle_us = cycle_us[i];
	if (ctl_params_check(&c->ctl, msg, sizeof(msg)) == 0)
		return 0;
	for (size_t i = 0; i < sizeof(conf_ctl_paths) / sizeof(conf_ctl_paths[0]); i++) {
		if (strncmp(msg, conf_ctl_paths[i].prefix, strlen(conf_ctl_paths[i].prefix)) == 0) {
			path = conf_ctl_paths[i].path;
			break;
		}
	}
	conf_errors_add(errs, "%s:%u: %s%s%s%s(core parameter check; core units: us, mm)", c->file,
			path ? conf_line_of(c, path) : 1u, msg, path ? " -- see '" : " ",
			path ? path : "", path ? "' " : "");
	return -EINVAL;
}
