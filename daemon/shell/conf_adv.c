/* SPDX-License-Identifier: MIT */
/*
 * conf_adv: the advisory group's schema tables and the few settings a table cannot express
 * (the spring type, which picks the spring's own schema; number arrays; the riding style;
 * preload in turns). Cross-field checks that need the rest of the file are here; the checks
 * of the resulting parameters are adv_params_check()'s (pure ring).
 */
#include "shell/conf_adv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "shell/conf_schema.h"

#define MM   1e-3 /* mm -> m */
#define NMM  1e3  /* N/mm -> N/m */
#define BAR  1e5  /* bar -> Pa */
#define KN   1e3  /* kN -> N */
#define CC   1e-6 /* cm^3 -> m^3 */
#define MM2  1e-6 /* mm^2 -> m^2 */
#define MM_S 1e-3 /* mm/s -> m/s */
#define P    struct adv_params
#define S    struct sag_setup

static const struct conf_key adv_schema[] = {
	KLIST("style"),
	KDBL(P, "min_confidence", 0, 1, min_confidence),
	KDBL(P, "stiction_max_mm", 0.1, 50, stiction_max_mm),
	KDBL(P, "targets.street.min_pct", 0, 100, targets.rider_pct[SAG_STYLE_STREET].lo),
	KDBL(P, "targets.street.max_pct", 0, 100, targets.rider_pct[SAG_STYLE_STREET].hi),
	KDBL(P, "targets.race.min_pct", 0, 100, targets.rider_pct[SAG_STYLE_RACE].lo),
	KDBL(P, "targets.race.max_pct", 0, 100, targets.rider_pct[SAG_STYLE_RACE].hi),
	KDBL(P, "targets.heavy.min_pct", 0, 100, targets.rider_pct[SAG_STYLE_HEAVY].lo),
	KDBL(P, "targets.heavy.max_pct", 0, 100, targets.rider_pct[SAG_STYLE_HEAVY].hi),
	KDBL(P, "targets.free.min_pct", 0, 100, targets.free_pct.lo),
	KDBL(P, "targets.free.max_pct", 0, 100, targets.free_pct.hi),
	KDBL(P, "targets.swap_below_pct", 0, 100, targets.swap_lo_pct),
	KDBL(P, "targets.swap_above_pct", 0, 100, targets.swap_hi_pct),
	KDBL(P, "targets.ride_freq.min_hz", 0.1, 20, targets.ride_freq_hz.lo),
	KDBL(P, "targets.ride_freq.max_hz", 0.1, 20, targets.ride_freq_hz.hi),

	KDBL(P, "estimator.standstill_kph", 0.1, 10, est.standstill_kph),
	KDBLS(P, "estimator.settle_speed_mm_s", 0.1, 1000, MM_S, est.settle_speed_m_per_s),
	KDBLS(P, "estimator.move_speed_mm_s", 0.1, 10000, MM_S, est.move_speed_m_per_s),
	KMS(P, "estimator.settle_ms", 10, 60000, est.settle_us),
	KDBL(P, "estimator.free_split_pct", 1, 50, est.free_split_pct),
	KDBL(P, "estimator.ride_min_kph", 1, 300, est.ride_min_kph),
	KDBL(P, "estimator.ride_max_decel_m_s2", 0.01, 20, est.ride_max_decel_m_per_s2),
	KMS(P, "estimator.ride_block_ms", 100, 600000, est.ride_block_us),
	KDBLS(P, "estimator.ride_max_std_mm", 0.01, 100, MM, est.ride_max_std_m),
	KU32(P, "estimator.n_cap", 1, 100000, est.n_cap),
	KU32(P, "estimator.n_full", 1, 100000, est.n_full),
	KDBLS(P, "estimator.spread_max_mm", 0.01, 100, MM, est.spread_max_m),

	KDBL(P, "procedure.standstill_kph", 0.1, 10, proc.standstill_kph),
	KDBLS(P, "procedure.settle_speed_mm_s", 0.1, 1000, MM_S, proc.settle_speed_m_per_s),
	KMS(P, "procedure.settle_ms", 10, 60000, proc.settle_us),
	KMS(P, "procedure.step_timeout_ms", 100, 3600000, proc.step_timeout_us),

	KDBL(P, "diagnostics.moving_kph", 0.1, 50, diag.moving_kph),
	KDBL(P, "diagnostics.min_km", 0, 1000, diag.min_km),
	KU32(P, "diagnostics.min_events", 1, 100000, diag.min_events),
	KDBL(P, "diagnostics.bottom_pct", 50, 100, diag.bottom_pct),
	KDBL(P, "diagnostics.bottom_rearm_pct", 0, 100, diag.bottom_rearm_pct),
	KDBL(P, "diagnostics.bottom_max_per_km", 0, 1000, diag.bottom_max_per_km),
	KDBL(P, "diagnostics.unused_max_pct", 0, 100, diag.unused_max_pct),
	KDBL(P, "diagnostics.topout_pct", 0, 50, diag.topout_pct),
	KDBL(P, "diagnostics.topout_speed_m_s", 0.01, 10, diag.topout_speed_m_per_s),
	KDBL(P, "diagnostics.topout_rearm_pct", 0, 100, diag.topout_rearm_pct),
	KDBL(P, "diagnostics.topout_max_per_km", 0, 1000, diag.topout_max_per_km),
	KDBL(P, "diagnostics.hit_speed_m_s", 0.01, 10, diag.hit_speed_m_per_s),
	KMS(P, "diagnostics.hit_gap_ms", 10, 10000, diag.hit_gap_us),
	KU32(P, "diagnostics.packing_min_hits", 3, 1000, diag.packing_min_hits),
	KDBL(P, "diagnostics.packing_rise_pct", 0.1, 100, diag.packing_rise_pct),
	KU32(P, "diagnostics.packing_min_events", 1, 100000, diag.packing_min_events),
	KDBL(P, "diagnostics.dive_min_decel_m_s2", 0.1, 20, diag.dive_min_decel_m_per_s2),
	KMS(P, "diagnostics.dive_min_ms", 0, 10000, diag.dive_min_us),
	KDBL(P, "diagnostics.dive_max_ratio", 0.1, 100, diag.dive_max_ratio),
	KU32(P, "diagnostics.dive_min_events", 1, 100000, diag.dive_min_events),
	KDBL(P, "diagnostics.fade_ref_c", -40, 150, diag.fade_ref_c),
	KDBL(P, "diagnostics.fade_per_c", 0, 0.2, diag.fade_per_c),
	KDBL(P, "diagnostics.fade_min_ratio", 0, 1, diag.fade_min_ratio),
	KDBL(P, "diagnostics.bounce_speed_m_s", 0.001, 20, diag.bounce_speed_m_per_s),
	KDBLS(P, "diagnostics.bounce_min_mm", 0.1, 500, MM, diag.bounce_min_m),
	KDBLS(P, "diagnostics.bounce_still_mm_s", 0.1, 1000, MM_S, diag.bounce_still_m_per_s),
	KMS(P, "diagnostics.bounce_still_ms", 1, 60000, diag.bounce_still_us),
	KMS(P, "diagnostics.bounce_timeout_ms", 10, 600000, diag.bounce_timeout_us),
	KU32(P, "diagnostics.bounce_min_events", 1, 100000, diag.bounce_min_events),
	KDBL(P, "diagnostics.zeta_lo", 0, 2, diag.zeta_lo),
	KDBL(P, "diagnostics.zeta_hi", 0, 2, diag.zeta_hi),
	KDBL(P, "diagnostics.wallow_p50_pct", 1, 100, diag.wallow_p50_pct),
	KDBL(P, "diagnostics.wallow_ls_share_pct", 0, 100, diag.wallow_ls_share_pct),
	KDBL(P, "diagnostics.harsh_max_ratio", 0, 100, diag.harsh_max_ratio),
	KU32(P, "diagnostics.harsh_min_samples", 1, 10000000, diag.harsh_min_samples),

	KLIST("front"),
	KLIST("rear"),
};

static const struct conf_key axle_schema[] = {
	KDBLS(S, "travel_mm", 5, 500, MM, model.wheel_travel_m),
	KLIST("spring"),
	KLIST("leverage_table"),
	KLIST("springs_n_per_mm"),
};

static const struct conf_key lr_schema[] = {
	KLIST("travel_mm"),
	KLIST("ratio"),
};

/* The adjuster of a mechanical preload: range in mm, or in turns of a collar of some pitch. */
#define PRELOAD_ADJ_KEYS                                                                           \
	KDBLS(S, "preload_min_mm", 0, 200, MM, adj.min),                                           \
		KDBLS(S, "preload_max_mm", 0, 200, MM, adj.max),                                   \
		KDBLS(S, "mm_per_turn", 0, 10, MM, adj.per_turn_m), KLIST("preload_max_turns")

static const struct conf_key linear_schema[] = {
	KLIST("type"),
	KDBLS_REQ(S, "rate_n_per_mm", 0.01, 10000, NMM, model.coil.rate_n_per_m),
	KDBLS(S, "preload_mm", 0, 200, MM, model.coil.preload_m),
	PRELOAD_ADJ_KEYS,
};

static const struct conf_key dual_schema[] = {
	KLIST("type"),
	KDBLS_REQ(S, "rate_n_per_mm", 0.01, 10000, NMM, model.dual.rate1_n_per_m),
	KDBLS_REQ(S, "rate2_n_per_mm", 0.01, 10000, NMM, model.dual.rate2_n_per_m),
	KDBLS_REQ(S, "knee_mm", 0, 500, MM, model.dual.knee_m),
	KDBLS(S, "preload_mm", 0, 200, MM, model.dual.preload_m),
	PRELOAD_ADJ_KEYS,
};

static const struct conf_key table_schema[] = {
	KLIST("type"),	  KLIST("table_mm"),
	KLIST("table_n"), KDBLS(S, "preload_mm", 0, 200, MM, model.table.preload_m),
	PRELOAD_ADJ_KEYS,
};

static const struct conf_key air_schema[] = {
	KLIST("type"),
	KDBLS_REQ(S, "pressure_bar", 0, 50, BAR, model.air.pressure_pa),
	KDBLS_REQ(S, "volume_cc", 0.1, 10000, CC, model.air.volume_m3),
	KDBLS_REQ(S, "piston_area_mm2", 1, 100000, MM2, model.air.area_m2),
	KDBL(S, "polytropic_n", 1, 1.67, model.air.polytropic_n),
	KDBLS(S, "atmos_bar", 0.5, 1.2, BAR, model.air.atmos_pa),
	KDBLS_REQ(S, "pressure_min_bar", 0, 50, BAR, adj.min),
	KDBLS_REQ(S, "pressure_max_bar", 0, 50, BAR, adj.max),
};

static const struct conf_key hydro_schema[] = {
	KLIST("type"),
	KDBLS_REQ(S, "rate_n_per_mm", 0.01, 10000, NMM, model.hydro.coil_rate_n_per_m),
	KDBLS(S, "preload_mm", 0, 200, MM, model.hydro.coil_preload_m),
	KDBLS_REQ(S, "gas_rate_n_per_mm", 0.01, 100000, NMM, model.hydro.gas_rate_n_per_m),
	KDBLS_REQ(S, "hyd_preload_kn", 0, 100, KN, model.hydro.hyd_preload_n),
	KDBLS_REQ(S, "hyd_preload_min_kn", 0, 100, KN, adj.min),
	KDBLS_REQ(S, "hyd_preload_max_kn", 0, 100, KN, adj.max),
};

static const struct {
	const char *name;
	enum spring_kind kind;
	const struct conf_key *schema;
	size_t n;
} spring_types[] = {
	{ "linear", SPRING_KIND_COIL, linear_schema, N_OF(linear_schema) },
	{ "dual_rate", SPRING_KIND_DUAL_RATE, dual_schema, N_OF(dual_schema) },
	{ "progressive", SPRING_KIND_TABLE, table_schema, N_OF(table_schema) },
	{ "air", SPRING_KIND_AIR, air_schema, N_OF(air_schema) },
	{ "hydro_pneumatic", SPRING_KIND_HYDRO, hydro_schema, N_OF(hydro_schema) },
};

static const char *const axle_names[ADV_AXLES] = { "front", "rear" };

static unsigned int line_of(const config_setting_t *s)
{
	unsigned int l = s ? config_setting_source_line(s) : 0u;

	return l ? l : 1u;
}

/*
 * An array or list of numbers at path in group, each within lo..hi (file unit), stored times
 * scale into out[]; n_min..n_max elements. Returns the count (0 when absent) or -EINVAL
 * (reported).
 */
static int numbers(const struct conf_ctx *c, config_setting_t *group, const char *shown,
		   const char *path, double lo, double hi, double scale, double *out,
		   unsigned int n_min, unsigned int n_max)
{
	config_setting_t *s = config_setting_lookup(group, path);
	int t, n;

	if (!s)
		return 0;
	t = config_setting_type(s);
	n = config_setting_length(s);
	if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST) {
		conf_errors_add(c->errs, "%s:%u: '%s%s' must be an array of numbers [ ... ]",
				conf_src(c, s), line_of(s), shown, path);
		return -EINVAL;
	}
	if (n < (int)n_min || n > (int)n_max) {
		conf_errors_add(c->errs, "%s:%u: '%s%s' must have %u..%u entries, found %d",
				conf_src(c, s), line_of(s), shown, path, n_min, n_max, n);
		return -EINVAL;
	}
	for (int i = 0; i < n; i++) {
		config_setting_t *e = config_setting_get_elem(s, (unsigned int)i);
		int et = config_setting_type(e);
		double v;
		char a[32], b[32], f[32];

		if (et != CONFIG_TYPE_INT && et != CONFIG_TYPE_INT64 && et != CONFIG_TYPE_FLOAT) {
			conf_errors_add(c->errs, "%s:%u: '%s%s[%d]' must be a number",
					conf_src(c, s), line_of(s), shown, path, i);
			return -EINVAL;
		}
		v = et == CONFIG_TYPE_FLOAT ? config_setting_get_float(e)
					    : (double)config_setting_get_int64(e);
		if (!(v >= lo && v <= hi)) {
			conf_fmt_num(a, sizeof(a), lo);
			conf_fmt_num(b, sizeof(b), hi);
			conf_fmt_num(f, sizeof(f), v);
			conf_errors_add(c->errs, "%s:%u: '%s%s[%d]' must be in %s..%s, found %s",
					conf_src(c, s), line_of(s), shown, path, i, a, b, f);
			return -EINVAL;
		}
		out[i] = v * scale;
	}
	return n;
}

/* Two arrays that describe one table must be as long as each other. */
static void same_length(const struct conf_ctx *c, config_setting_t *group, const char *shown,
			const char *a, int na, const char *b, int nb)
{
	if (na > 0 && nb > 0 && na != nb)
		conf_errors_add(c->errs, "%s:%u: '%s%s' has %d entries, '%s%s' %d: they must agree",
				conf_src(c, config_setting_lookup(group, b)),
				line_of(config_setting_lookup(group, b)), shown, a, na, shown, b,
				nb);
	else if ((na > 0) != (nb > 0))
		conf_errors_add(c->errs, "%s:%u: '%s%s' and '%s%s' go together", conf_src(c, group),
				line_of(group), shown, a, shown, b);
}

/* preload_max_turns: the range's top as turns of the collar (needs mm_per_turn). */
static void preload_turns(const struct conf_ctx *c, config_setting_t *sp, const char *shown,
			  struct sag_setup *s)
{
	config_setting_t *t = config_setting_lookup(sp, "preload_max_turns");
	double turns;

	if (!t)
		return;
	if (config_setting_lookup(sp, "preload_max_mm")) {
		conf_errors_add(c->errs,
				"%s:%u: '%spreload_max_turns' and '%spreload_max_mm' both given: "
				"set one",
				conf_src(c, t), line_of(t), shown, shown);
		return;
	}
	if (config_setting_type(t) != CONFIG_TYPE_INT &&
	    config_setting_type(t) != CONFIG_TYPE_INT64 &&
	    config_setting_type(t) != CONFIG_TYPE_FLOAT) {
		conf_errors_add(c->errs, "%s:%u: '%spreload_max_turns' must be a number",
				conf_src(c, t), line_of(t), shown);
		return;
	}
	turns = config_setting_type(t) == CONFIG_TYPE_FLOAT ? config_setting_get_float(t)
							    : (double)config_setting_get_int64(t);
	if (!(turns > 0.0 && turns <= 100.0)) {
		char f[32];

		conf_fmt_num(f, sizeof(f), turns);
		conf_errors_add(c->errs, "%s:%u: '%spreload_max_turns' must be in 0..100, found %s",
				conf_src(c, t), line_of(t), shown, f);
		return;
	}
	if (!(s->adj.per_turn_m > 0.0)) {
		conf_errors_add(c->errs, "%s:%u: '%spreload_max_turns' needs '%smm_per_turn' > 0",
				conf_src(c, t), line_of(t), shown, shown);
		return;
	}
	s->adj.max = s->adj.min + turns * s->adj.per_turn_m;
}

static void load_spring(const struct conf_ctx *c, config_setting_t *sp, const char *shown,
			struct sag_setup *s)
{
	config_setting_t *type = config_setting_lookup(sp, "type");
	const char *name = type ? config_setting_get_string(type) : NULL;
	double defl[SPRING_TABLE_MAX], force[SPRING_TABLE_MAX];
	size_t i;
	int nd, nf;

	if (config_setting_type(sp) != CONFIG_TYPE_GROUP) {
		conf_errors_add(c->errs, "%s:%u: '%s' must be a group { ... }", conf_src(c, sp),
				line_of(sp), shown);
		return;
	}
	for (i = 0; name && i < N_OF(spring_types); i++)
		if (strcmp(name, spring_types[i].name) == 0)
			break;
	if (!name || i == N_OF(spring_types)) {
		conf_errors_add(c->errs,
				"%s:%u: '%stype' must be one of \"linear\", \"dual_rate\", "
				"\"progressive\", \"air\", \"hydro_pneumatic\"%s%s%s",
				conf_src(c, type ? type : sp), line_of(type ? type : sp), shown,
				name ? ", found \"" : "", name ? name : "", name ? "\"" : "");
		return;
	}
	/* A new spring starts from nothing but the defaults that make sense for every one. */
	memset(&s->model.coil, 0, sizeof(s->model.coil));
	memset(&s->model.dual, 0, sizeof(s->model.dual));
	memset(&s->model.table, 0, sizeof(s->model.table));
	memset(&s->model.hydro, 0, sizeof(s->model.hydro));
	s->model.air = (struct spring_air){ .polytropic_n = 1.0, .atmos_pa = SPRING_ATMOS_PA };
	s->model.kind = spring_types[i].kind;
	if (s->model.kind == SPRING_KIND_AIR || s->model.kind == SPRING_KIND_HYDRO)
		s->adj.per_turn_m = 0.0;
	conf_walk(c, sp, shown, spring_types[i].schema, spring_types[i].n, s);
	if (s->model.kind == SPRING_KIND_TABLE) {
		nd = numbers(c, sp, shown, "table_mm", 0, 500, MM, defl, 2, SPRING_TABLE_MAX);
		nf = numbers(c, sp, shown, "table_n", 0, 1e6, 1.0, force, 2, SPRING_TABLE_MAX);
		if (nd == 0 && nf == 0)
			conf_errors_add(c->errs,
					"%s:%u: '%s' of type \"progressive\" needs 'table_mm' and "
					"'table_n'",
					conf_src(c, sp), line_of(sp), shown);
		else if (nd > 0 && nf > 0 && nd == nf) {
			s->model.table.n = (uint32_t)nd;
			memcpy(s->model.table.defl_m, defl, sizeof(defl[0]) * (size_t)nd);
			memcpy(s->model.table.force_n, force, sizeof(force[0]) * (size_t)nd);
		} else if (nd >= 0 && nf >= 0) {
			same_length(c, sp, shown, "table_mm", nd, "table_n", nf);
		}
	}
	if (s->model.kind != SPRING_KIND_AIR && s->model.kind != SPRING_KIND_HYDRO)
		preload_turns(c, sp, shown, s);
}

static void load_leverage(const struct conf_ctx *c, config_setting_t *g, const char *shown,
			  struct spring_leverage *lr)
{
	double x[SPRING_TABLE_MAX], r[SPRING_TABLE_MAX];
	int nx, nr;

	if (config_setting_type(g) != CONFIG_TYPE_GROUP) {
		conf_errors_add(c->errs,
				"%s:%u: '%s' must be a group { travel_mm = [...]; ratio = "
				"[...]; }",
				conf_src(c, g), line_of(g), shown);
		return;
	}
	conf_walk(c, g, shown, lr_schema, N_OF(lr_schema), lr);
	nx = numbers(c, g, shown, "travel_mm", 0, 500, MM, x, 2, SPRING_TABLE_MAX);
	nr = numbers(c, g, shown, "ratio", 0.1, 10, 1.0, r, 2, SPRING_TABLE_MAX);
	if (nx < 0 || nr < 0)
		return;
	if (nx == 0 || nx != nr) {
		same_length(c, g, shown, "travel_mm", nx, "ratio", nr);
		if (nx == 0 && nr == 0)
			conf_errors_add(c->errs, "%s:%u: '%s' needs 'travel_mm' and 'ratio'",
					conf_src(c, g), line_of(g), shown);
		return;
	}
	lr->kind = SPRING_LR_TABLE;
	lr->n = (uint32_t)nx;
	memcpy(lr->travel_m, x, sizeof(x[0]) * (size_t)nx);
	memcpy(lr->ratio_tab, r, sizeof(r[0]) * (size_t)nx);
}

/* Wheel travel and constant leverage ratio from the vehicle group, for the defaults. */
static void from_vehicle(struct sag_setup *s, const struct ctl_axle_params *a)
{
	double ratio = s->model.lr.ratio;

	s->model.wheel_travel_m = a->travel_mm * MM;
	s->model.lr = (struct spring_leverage){ .kind = SPRING_LR_CONST, .ratio = ratio };
	if (a->leverage_ratio > 0.0)
		s->model.lr.ratio = a->leverage_ratio;
}

static void load_axle(const struct conf_ctx *c, config_setting_t *g, unsigned int i,
		      const struct ctl_params *ctl, struct sag_setup *s)
{
	char shown[40], sub[64];
	config_setting_t *x;
	double rates[SAG_SPRINGS_MAX];
	int n;

	snprintf(shown, sizeof(shown), "advisory.%s.", axle_names[i]);
	if (config_setting_type(g) != CONFIG_TYPE_GROUP) {
		conf_errors_add(c->errs, "%s:%u: 'advisory.%s' must be a group { ... }",
				conf_src(c, g), line_of(g), axle_names[i]);
		return;
	}
	conf_walk(c, g, shown, axle_schema, N_OF(axle_schema), s);
	if (c->conf && !config_setting_lookup(g, "travel_mm")) {
		snprintf(sub, sizeof(sub), "%stravel_mm", shown);
		(void)conf_origin_derive(c->conf, sub,
					 i ? "vehicle.rear.travel_mm" : "vehicle.front.travel_mm");
	}
	if (fabs(s->model.wheel_travel_m - ctl->axle[i].travel_mm * MM) > 1e-9 &&
	    i < ctl->n_axles) {
		char a[32], b[32], key[CONF_KEY_MAX], w[CONF_FILE_MAX + 32] = "";

		snprintf(key, sizeof(key), "vehicle.%s.travel_mm", axle_names[i]);
		if (c->conf)
			conf_where(c->conf, key, w, sizeof(w));
		conf_fmt_num(a, sizeof(a), s->model.wheel_travel_m / MM);
		conf_fmt_num(b, sizeof(b), ctl->axle[i].travel_mm);
		conf_errors_add(
			c->errs,
			"%s:%u: '%stravel_mm' is %s mm but 'vehicle.%s.travel_mm' is %s mm (%s): "
			"they must agree; leave '%stravel_mm' out (it is derived)",
			conf_src(c, config_setting_lookup(g, "travel_mm")),
			line_of(config_setting_lookup(g, "travel_mm")), shown, a, axle_names[i], b,
			w, shown);
	}
	x = config_setting_lookup(g, "spring");
	snprintf(sub, sizeof(sub), "%sspring.", shown);
	if (x)
		load_spring(c, x, sub, s);
	x = config_setting_lookup(g, "leverage_table");
	snprintf(sub, sizeof(sub), "%sleverage_table.", shown);
	if (x)
		load_leverage(c, x, sub, &s->model.lr);
	n = numbers(c, g, shown, "springs_n_per_mm", 0.01, 10000, NMM, rates, 0, SAG_SPRINGS_MAX);
	if (n >= 0 && config_setting_lookup(g, "springs_n_per_mm")) {
		s->n_springs = (uint32_t)n;
		memcpy(s->spring_rates_n_per_m, rates, sizeof(rates[0]) * (size_t)n);
	}
}

static void load_style(const struct conf_ctx *c, config_setting_t *g, struct adv_params *p)
{
	config_setting_t *s = config_setting_lookup(g, "style");
	const char *v = s ? config_setting_get_string(s) : NULL;

	if (!s)
		return;
	if (!v || sag_style_parse(v, &p->style) < 0)
		conf_errors_add(c->errs,
				"%s:%u: 'advisory.style' must be one of \"street\", \"race\", "
				"\"heavy\"%s%s%s",
				conf_src(c, s), line_of(s), v ? ", found \"" : "", v ? v : "",
				v ? "\"" : "");
}

size_t conf_adv_schema(struct conf_schema_part *parts, size_t max, const struct ctl_params *ctl)
{
	static struct adv_params d;
	static const char *const notes[] = {
		"the spring of type \"linear\"",	  "the spring of type \"dual_rate\"",
		"the spring of type \"progressive\"",	  "the spring of type \"air\"",
		"the spring of type \"hydro_pneumatic\"",
	};
	size_t n = 0;

	d = adv_params_default();
	for (unsigned int i = 0; i < ADV_AXLES; i++)
		from_vehicle(&d.setup[i], &ctl->axle[i]);
	if (n < max)
		parts[n++] = (struct conf_schema_part){ "advisory.", adv_schema, N_OF(adv_schema),
							&d, "the preload and sag advisory" };
	if (n < max)
		parts[n++] = (struct conf_schema_part){
			"advisory.AXLE.", axle_schema, N_OF(axle_schema), &d.setup[0],
			"AXLE is front or rear; travel_mm follows vehicle.AXLE.travel_mm"
		};
	for (size_t t = 0; t < N_OF(spring_types) && n < max; t++)
		parts[n++] =
			(struct conf_schema_part){ "advisory.AXLE.spring.", spring_types[t].schema,
						   spring_types[t].n, NULL, notes[t] };
	return n;
}

void conf_adv_fill(config_setting_t *root, const struct conf *c)
{
	config_setting_t *g = config_setting_lookup(root, "advisory");

	if (!g)
		g = config_setting_add(root, "advisory", CONFIG_TYPE_GROUP);
	if (!g || !config_setting_is_group(g))
		return;
	conf_fill(g, adv_schema, N_OF(adv_schema), &c->adv);
	if (!config_setting_lookup(g, "style"))
		config_setting_set_string(config_setting_add(g, "style", CONFIG_TYPE_STRING),
					  sag_style_name(c->adv.style));
	for (unsigned int i = 0; i < ADV_AXLES && i < c->ctl.n_axles; i++) {
		const struct sag_setup *s = &c->adv.setup[i];
		config_setting_t *a = config_setting_lookup(g, axle_names[i]), *sp;

		if (!a)
			a = config_setting_add(g, axle_names[i], CONFIG_TYPE_GROUP);
		if (!a || !config_setting_is_group(a))
			continue;
		conf_fill(a, axle_schema, N_OF(axle_schema), s);
		sp = config_setting_lookup(a, "spring");
		for (size_t t = 0; sp && config_setting_is_group(sp) && t < N_OF(spring_types);
		     t++) {
			/* preload_max_turns stands for preload_max_mm: never both */
			bool turns = config_setting_lookup(sp, "preload_max_turns") != NULL;

			if (spring_types[t].kind != s->model.kind)
				continue;
			for (size_t j = 0; j < spring_types[t].n; j++)
				if (!turns || !spring_types[t].schema[j].path ||
				    strcmp(spring_types[t].schema[j].path, "preload_max_mm") != 0)
					conf_fill(sp, &spring_types[t].schema[j], 1, s);
		}
	}
}

bool conf_adv_load(const struct conf_ctx *c, config_setting_t *root, const struct ctl_params *ctl,
		   struct adv_params *ret)
{
	config_setting_t *g = config_setting_lookup(root, "advisory");
	unsigned int errs_before = c->errs->count;
	struct adv_params p = adv_params_default();
	char msg[200];

	for (unsigned int i = 0; i < ADV_AXLES; i++)
		from_vehicle(&p.setup[i], &ctl->axle[i]);
	p.diag.mass_kg = ctl->ad_mass_kg;
	p.diag.h_cg_m = ctl->ad_cg_height_m;
	p.diag.wheelbase_m = ctl->ad_wheelbase_m;
	if (g && config_setting_type(g) != CONFIG_TYPE_GROUP) {
		conf_errors_add(c->errs, "%s:%u: 'advisory' must be a group { ... }",
				conf_src(c, g), line_of(g));
		return true;
	}
	if (g) {
		conf_walk(c, g, "advisory.", adv_schema, N_OF(adv_schema), &p);
		load_style(c, g, &p);
		for (unsigned int i = 0; i < ADV_AXLES; i++) {
			config_setting_t *a = config_setting_lookup(g, axle_names[i]);

			if (a)
				load_axle(c, a, i, ctl, &p.setup[i]);
		}
	}
	if (c->errs->count != errs_before)
		return g != NULL;
	if (adv_params_check(&p, msg, sizeof(msg)) < 0)
		conf_errors_add(c->errs, "%s:%u: advisory: %s",
				conf_src(c, g ? g : config_setting_lookup(root, "vehicle")),
				line_of(g ? g : config_setting_lookup(root, "vehicle")), msg);
	else
		*ret = p;
	return g != NULL;
}
