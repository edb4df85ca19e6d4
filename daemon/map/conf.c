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
#include <stdlib.h>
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

/* The control core's field names (ctl_params_check()'s messages) as the file's keys. A key
 * ending in '.' takes the rest of the core name; AXLE and IDX take the index. */
static const struct {
	const char *core;
	const char *key;
} core_keys[] = {
	{ "n_axles", "vehicle.axles" },
	{ "axle.pos", "vehicle.axles" },
	{ "axle.damper.map_", "vehicle.AXLE.damper.map" },
	{ "axle.damper.n_map", "vehicle.AXLE.damper.map" },
	{ "axle.damper.response_us", "vehicle.AXLE.damper.response_ms" },
	{ "axle.", "vehicle.AXLE." },
	{ "tyre_rate_n_per_mm", "vehicle.AXLE.tyre_rate_n_per_mm" },
	{ "wheel_rate_n_per_mm", "vehicle.AXLE.wheel_rate_n_per_mm" },
	{ "sprung_mass_kg", "vehicle.AXLE.sprung_mass_kg" },
	{ "unsprung_mass_kg", "vehicle.AXLE.unsprung_mass_kg" },
	{ "preview_window_us", "vehicle.rear.preview_window_ms" },
	{ "preview_lead_us", "vehicle.rear.preview_lead_ms" },
	{ "preview_span_us", "vehicle.rear.preview_span_ms" },
	{ "pitch_inertia_kgm2", "vehicle.pitch_inertia_kgm2" },
	{ "preview_pitch_ratio", "vehicle.front.preview_pitch_ratio" },
	{ "modes.axle", "modes[IDX]" },
	{ "n_modes", "modes" },
	{ "default_mode", "mode.default" },
	{ "auto_base_mode", "mode.auto_base" },
	{ "overlays_manual", "mode.overlays_manual" },
	{ "overlays_auto", "mode.overlays_auto" },
	{ "n_speed_points", "speed_map.points" },
	{ "speed_map.speed_kph", "speed_map.points[IDX].speed_kph" },
	{ "speed_map.offset", "speed_map.points[IDX]" },
	{ "sm_off_kph", "speed_map.off_kph" },
	{ "sm_on_kph", "speed_map.on_kph" },
	{ "bo_", "bottom_out." },
	{ "ad_mass_kg", "vehicle.mass_kg" },
	{ "ad_cg_height_m", "vehicle.cg_height_m" },
	{ "ad_wheelbase_m", "vehicle.wheelbase_m" },
	{ "ad_", "anti_dive." },
	{ "to_", "top_out." },
	{ "rough_offset", "roughness.offset" },
	{ "rough_", "roughness." },
	{ "temp_", "temperature." },
	{ "ftt_us", "failsafe.ftt_ms" },
	{ "reaction_us", "failsafe.reaction_ms" },
	{ "recover_n", "failsafe.recover_n" },
	{ "cmd_period_us", "failsafe.command_period_ms" },
	{ "moving_kph", "failsafe.moving_kph" },
	{ "excite_window_us", "failsafe.excite_window_ms" },
	{ "excite_accel_m_s2", "failsafe.excite_accel_m_s2" },
	{ "excite_travel_mm", "failsafe.excite_travel_mm" },
	{ "excite_road_class", "failsafe.excite_road_class" },
	{ "speed_xcheck_us", "failsafe.speed_xcheck_ms" },
	{ "speed_xcheck_travel_mm", "failsafe.speed_xcheck_travel_mm" },
	{ "speed_xcheck_frozen_kph", "failsafe.speed_xcheck_frozen_kph" },
	{ "deriv_cutoff_hz", "conditioning.deriv_cutoff_hz" },
	{ "accel_cutoff_hz", "conditioning.accel_cutoff_hz" },
	{ "body_hp_hz", "conditioning.body_hp_hz" },
	{ "quant_hyst", "conditioning.quant_hyst" },
	{ "brake_kind", "inputs.brake.kind" },
	{ "stroke1.cycle_us", "inputs.stroke_rear.cycle_ms" },
};

/* Writes the file's key for the core's field `field` (index idx, -1 for none) into buf. */
static void conf_core_key(const char *field, long idx, char *buf, size_t len)
{
	for (unsigned int s = 0; s < CTL_SIG_COUNT; s++) {
		if (strcmp(field, ctl_sig_name(s)) == 0) {
			snprintf(buf, len, "%s", in_paths[s]);
			return;
		}
	}
	for (size_t i = 0; i < sizeof(core_keys) / sizeof(core_keys[0]); i++) {
		size_t n = strlen(core_keys[i].core);
		const char *k = core_keys[i].key, *mark;
		char tmp[CONF_KEY_MAX];

		if (strncmp(field, core_keys[i].core, n) != 0 ||
		    (core_keys[i].core[n - 1] != '_' && core_keys[i].core[n - 1] != '.' &&
		     field[n] != '\0'))
			continue;
		snprintf(tmp, sizeof(tmp), "%s%s", k, k[strlen(k) - 1] == '.' ? field + n : "");
		if ((mark = strstr(tmp, "AXLE")))
			snprintf(buf, len, "%.*s%s%s", (int)(mark - tmp), tmp,
				 idx == 1 ? "rear" : "front", mark + 4);
		else if ((mark = strstr(tmp, "IDX")))
			snprintf(buf, len, "%.*s%ld%s", (int)(mark - tmp), tmp, idx < 0 ? 0 : idx,
				 mark + 3);
		else
			snprintf(buf, len, "%s", tmp);
		return;
	}
	snprintf(buf, len, "%s", field);
}

int conf_finish(struct conf *c, const uint32_t cycle_us[CTL_SIG_COUNT], struct conf_errors *errs)
{
	char msg[256];

	for (unsigned int i = 0; i < CTL_SIG_COUNT; i++) {
		char key[CONF_KEY_MAX];

		if (c->in[i].cycle_set || !cycle_us[i])
			continue;
		c->ctl.sig[i].cycle_us = cycle_us[i];
		snprintf(key, sizeof(key), "%s.cycle_ms", in_paths[i]);
		(void)conf_origin_derive(c, key, conf_derived_source(key));
	}
	if (conf_check(c, errs) < 0)
		return -EINVAL;
	if (ctl_params_check(&c->ctl, msg, sizeof(msg)) == 0)
		return 0;
	/* "field[idx] = value: why": the same in the file's key */
	{
		char field[CONF_KEY_MAX], key[CONF_KEY_MAX], group[CONF_KEY_MAX];
		const char *eq = strstr(msg, " = "), *br;
		const char *file;
		uint32_t line;
		long idx = -1;
		size_t n = eq ? (size_t)(eq - msg) : 0;

		br = eq ? memchr(msg, '[', n) : NULL;
		if (br) {
			idx = strtol(br + 1, NULL, 10);
			n = (size_t)(br - msg);
		}
		snprintf(field, sizeof(field), "%.*s", (int)n, msg);
		conf_core_key(field, idx, key, sizeof(key));
		snprintf(group, sizeof(group), "%.*s", (int)strcspn(key, ".["), key);
		conf_locate(c, key, group, &file, &line);
		conf_errors_add(errs, "%s:%u: '%s'%s (the control core's check)", file, line, key,
				eq ? eq : msg);
	}
	return -EINVAL;
}

static struct conf_origin *conf_origin_slot(struct conf *c, const char *key)
{
	for (unsigned int i = 0; i < c->n_origins; i++)
		if (strcmp(c->origin[i].key, key) == 0)
			return &c->origin[i];
	if (c->n_origins >= CONF_MAX_ORIGINS || strlen(key) >= CONF_KEY_MAX) {
		c->origins_full = true;
		return NULL;
	}
	return &c->origin[c->n_origins++];
}

int conf_origin_set(struct conf *c, const char *key, unsigned int file, uint32_t line)
{
	struct conf_origin *o = conf_origin_slot(c, key);

	if (!o)
		return -ENOSPC;
	snprintf(o->key, sizeof(o->key), "%s", key);
	o->kind = CONF_ORIGIN_FILE;
	o->file = (uint8_t)file;
	o->line = line;
	o->source = NULL;
	return 0;
}

int conf_origin_derive(struct conf *c, const char *key, const char *source)
{
	struct conf_origin *o = conf_origin_slot(c, key);

	if (!o)
		return -ENOSPC;
	snprintf(o->key, sizeof(o->key), "%s", key);
	o->kind = CONF_ORIGIN_DERIVED;
	o->file = 0;
	o->line = 0;
	o->source = source;
	return 0;
}

const struct conf_origin *conf_origin_find(const struct conf *c, const char *key)
{
	for (unsigned int i = 0; i < c->n_origins; i++)
		if (strcmp(c->origin[i].key, key) == 0)
			return &c->origin[i];
	return NULL;
}

bool conf_given(const struct conf *c, const char *key)
{
	const struct conf_origin *o = conf_origin_find(c, key);

	return o && o->kind == CONF_ORIGIN_FILE;
}

static const char *conf_file_name(const struct conf *c, unsigned int i)
{
	if (i < c->n_files && c->files[i][0])
		return c->files[i];
	return c->file;
}

const char *conf_binding_file(const struct conf *c, const struct conf_binding *b)
{
	return conf_file_name(c, b->file);
}

const char *conf_where(const struct conf *c, const char *key, char *buf, size_t len)
{
	const struct conf_origin *o = conf_origin_find(c, key);

	if (!len)
		return buf;
	if (o && o->kind == CONF_ORIGIN_FILE)
		snprintf(buf, len, "%s:%u", conf_file_name(c, o->file), o->line);
	else if (o && o->kind == CONF_ORIGIN_DERIVED)
		snprintf(buf, len, "derived from %s", o->source ? o->source : "?");
	else
		snprintf(buf, len, "default");
	return buf;
}

void conf_locate(const struct conf *c, const char *key, const char *fallback, const char **ret_file,
		 uint32_t *ret_line)
{
	const struct conf_origin *o = conf_origin_find(c, key);

	if ((!o || o->kind != CONF_ORIGIN_FILE) && fallback)
		o = conf_origin_find(c, fallback);
	if (o && o->kind == CONF_ORIGIN_FILE) {
		*ret_file = conf_file_name(c, o->file);
		*ret_line = o->line ? o->line : 1;
		return;
	}
	/* no record of the group's file (a conf built by hand): the main file */
	*ret_file = conf_file_name(c, 0);
	*ret_line = fallback ? conf_line_of(c, fallback) : 1;
}

/* Optimal string alignment distance, capped: words are keys and DBC names (< 128 bytes). */
static unsigned int conf_distance(const char *a, const char *b)
{
	enum { W = 128 };
	unsigned int d[3][W + 1];
	size_t la = strlen(a), lb = strlen(b);

	if (la > W || lb > W)
		return 1000;
	for (size_t j = 0; j <= lb; j++)
		d[0][j] = (unsigned int)j;
	for (size_t i = 1; i <= la; i++) {
		unsigned int *cur = d[i % 3], *prev = d[(i - 1) % 3], *prev2 = d[(i + 1) % 3];

		cur[0] = (unsigned int)i;
		for (size_t j = 1; j <= lb; j++) {
			unsigned int cost = a[i - 1] == b[j - 1] ? 0u : 1u;
			unsigned int v = prev[j] + 1;

			if (cur[j - 1] + 1 < v)
				v = cur[j - 1] + 1;
			if (prev[j - 1] + cost < v)
				v = prev[j - 1] + cost;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
			    prev2[j - 2] + 1 < v)
				v = prev2[j - 2] + 1;
			cur[j] = v;
		}
	}
	return d[la % 3][lb];
}

const char *conf_nearest(const char *word, const char *const *cands, size_t n)
{
	size_t len = strlen(word);
	unsigned int best = 1000, limit = len / 3 > 2 ? (unsigned int)(len / 3) : 2u;
	const char *pick = NULL;

	for (size_t i = 0; i < n; i++) {
		unsigned int d;

		if (!cands[i] || strcmp(cands[i], word) == 0)
			continue;
		d = conf_distance(word, cands[i]);
		if (d < best) {
			best = d;
			pick = cands[i];
		}
	}
	return best <= limit ? pick : NULL;
}
