/* SPDX-License-Identifier: MIT */
/*
 * conf_check: the configuration's derived values and its cross-field checks in the file's
 * terms. conf_derive() fills every value that follows from stated keys (stroke and damper input
 * ranges, the anti-dive force, sprung masses, wheel rates) unless the file set it, and marks it
 * derived; conf_check() refuses overrides that contradict their source and the cross-field
 * limits of the core, each message naming the keys at their own file:line, in the file's units
 * and with the limit computed. Pure: no I/O, no allocation; works on struct conf alone.
 */
#include "map/conf.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "adv/spring.h"

/* A derived value may exceed its source by this share of it (sensor mounting, top-out). */
#define CONF_RANGE_SLACK 0.10
/* A wheel rate agrees with the advisory spring within this share. */
#define CONF_RATE_TOL 0.01
/* Sprung plus unsprung mass agrees with the axle's static load within this share. */
#define CONF_MASS_TOL 0.02

static const char *const axle_names[CTL_MAX_AXLES] = { "front", "rear" };
static const unsigned int stroke_sig[CTL_MAX_AXLES] = { CTL_SIG_STROKE0, CTL_SIG_STROKE1 };
static const unsigned int damper_sig[CTL_MAX_AXLES] = { CTL_SIG_DAMPER0, CTL_SIG_DAMPER1 };

/* Every derived key and what it follows (also the reference documentation's "derived" column). */
static const struct {
	const char *key;
	const char *source;
} derived_keys[] = {
	{ "inputs.stroke_front.min",
	  "vehicle.front.travel_mm, vehicle.front.stroke_kind and vehicle.front.leverage_ratio" },
	{ "inputs.stroke_front.max",
	  "vehicle.front.travel_mm, vehicle.front.stroke_kind and vehicle.front.leverage_ratio" },
	{ "inputs.stroke_rear.min",
	  "vehicle.rear.travel_mm, vehicle.rear.stroke_kind and vehicle.rear.leverage_ratio" },
	{ "inputs.stroke_rear.max",
	  "vehicle.rear.travel_mm, vehicle.rear.stroke_kind and vehicle.rear.leverage_ratio" },
	{ "inputs.damper_front.min", "vehicle.front.damper.act_min and act_max" },
	{ "inputs.damper_front.max", "vehicle.front.damper.act_min and act_max" },
	{ "inputs.damper_rear.min", "vehicle.rear.damper.act_min and act_max" },
	{ "inputs.damper_rear.max", "vehicle.rear.damper.act_min and act_max" },
	{ "vehicle.front.sprung_mass_kg",
	  "vehicle.mass_kg, vehicle.front_load_pct and vehicle.front.unsprung_mass_kg" },
	{ "vehicle.rear.sprung_mass_kg",
	  "vehicle.mass_kg, vehicle.front_load_pct and vehicle.rear.unsprung_mass_kg" },
	{ "vehicle.front.wheel_rate_n_per_mm",
	  "advisory.front.spring and vehicle.front.leverage_ratio" },
	{ "vehicle.rear.wheel_rate_n_per_mm",
	  "advisory.rear.spring and vehicle.rear.leverage_ratio" },
	{ "vehicle.front.c_sky_ns_m",
	  "vehicle.front.sky_damping_ratio, wheel_rate_n_per_mm and sprung_mass_kg" },
	{ "vehicle.rear.c_sky_ns_m",
	  "vehicle.rear.sky_damping_ratio, wheel_rate_n_per_mm and sprung_mass_kg" },
	{ "vehicle.front.c_ground_ns_m", "vehicle.front.ground_damping_ratio, wheel_rate_n_per_mm, "
					 "tyre_rate_n_per_mm and unsprung_mass_kg" },
	{ "vehicle.rear.c_ground_ns_m", "vehicle.rear.ground_damping_ratio, wheel_rate_n_per_mm, "
					"tyre_rate_n_per_mm and unsprung_mass_kg" },
	{ "vehicle.front.mix_cross_hz", "vehicle.front.mix_cross_frac and the axle's body and "
					"wheel-hop frequencies (rates and masses)" },
	{ "vehicle.rear.mix_cross_hz", "vehicle.rear.mix_cross_frac and the axle's body and "
				       "wheel-hop frequencies (rates and masses)" },
	{ "vehicle.front.damper.c_min_ns_m",
	  "vehicle.front.damper.map when it has one (both channels' mean)" },
	{ "vehicle.front.damper.c_max_ns_m",
	  "vehicle.front.damper.map when it has one (both channels' mean)" },
	{ "vehicle.rear.damper.c_min_ns_m",
	  "vehicle.rear.damper.map when it has one (both channels' mean)" },
	{ "vehicle.rear.damper.c_max_ns_m",
	  "vehicle.rear.damper.map when it has one (both channels' mean)" },
	{ "anti_dive.full_n", "vehicle.mass_kg, vehicle.cg_height_m and vehicle.wheelbase_m" },
	{ "advisory.AXLE.travel_mm", "vehicle.AXLE.travel_mm" },
};

const char *conf_derived_source(const char *key)
{
	size_t n = strlen(key);

	for (size_t i = 0; i < sizeof(derived_keys) / sizeof(derived_keys[0]); i++)
		if (strcmp(derived_keys[i].key, key) == 0)
			return derived_keys[i].source;
	if (strncmp(key, "inputs.", 7) == 0 && n > 9 && strcmp(key + n - 9, ".cycle_ms") == 0)
		return "the message's GenMsgCycleTime in the DBC";
	return NULL;
}

static void fmt(char *buf, size_t len, double v)
{
	if (fabs(v) < 1e15 && fabs(v - round(v)) < 1e-9)
		snprintf(buf, len, "%.0f", round(v));
	else
		snprintf(buf, len, "%.4g", v);
}

/* The stroke the sensor of axle i sees at full travel, mm. */
static double conf_stroke_span_mm(const struct ctl_axle_params *a)
{
	if (a->stroke_kind == CTL_STROKE_SHOCK && a->leverage_ratio > 0.0)
		return a->travel_mm / a->leverage_ratio;
	return a->travel_mm;
}

static double conf_axle_load_kg(const struct conf *c, unsigned int i)
{
	double pct = i == 0 ? c->front_load_pct : 100.0 - c->front_load_pct;

	if (c->ctl.n_axles < 2)
		return c->ctl.ad_mass_kg;
	/* mass x pct / 100, not x (1 - share): 100 kg x 55 / 100 is exactly 55 kg */
	return c->ctl.ad_mass_kg * pct / 100.0;
}

/* The advisory spring's rate at the wheel, N/mm, or NAN when it is not one constant rate. */
static double conf_adv_wheel_rate(const struct conf *c, unsigned int i, double *ret_spring)
{
	const struct spring_model *m = &c->adv.setup[i].model;
	double k;

	if (!c->adv_given || m->lr.kind != SPRING_LR_CONST || !(m->lr.ratio > 0.0))
		return NAN;
	if (m->kind == SPRING_KIND_COIL)
		k = m->coil.rate_n_per_m / 1e3;
	else if (m->kind == SPRING_KIND_DUAL_RATE)
		k = m->dual.rate1_n_per_m / 1e3;
	else
		return NAN;
	*ret_spring = k;
	return k / (m->lr.ratio * m->lr.ratio);
}

static void derive(struct conf *c, const char *key, double *field, double v)
{
	if (conf_given(c, key))
		return;
	*field = v;
	(void)conf_origin_derive(c, key, conf_derived_source(key));
}

/* The law gains of each axle and the relative key each is derived from. */
static const struct {
	const char *abs, *rel;
	size_t abs_off, rel_off;
	double absolute; /* the relative field's value that keeps the absolute gain as set */
} gain_keys[] = {
	{ "c_sky_ns_m", "sky_damping_ratio", offsetof(struct ctl_axle_params, c_sky_ns_m),
	  offsetof(struct ctl_axle_params, sky_damping_ratio), 0.0 },
	{ "c_ground_ns_m", "ground_damping_ratio", offsetof(struct ctl_axle_params, c_ground_ns_m),
	  offsetof(struct ctl_axle_params, ground_damping_ratio), 0.0 },
	{ "mix_cross_hz", "mix_cross_frac", offsetof(struct ctl_axle_params, mix_cross_hz),
	  offsetof(struct ctl_axle_params, mix_cross_frac), -1.0 },
};

#define N_GAINS (sizeof(gain_keys) / sizeof(gain_keys[0]))

static double *axle_field(struct ctl_axle_params *a, size_t off)
{
	return (double *)(void *)((char *)a + off);
}

/*
 * The gains in the vehicle's own terms: an absolute gain the file sets (an older file) is used
 * as it is, its relative key then off; otherwise it is derived from the relative one (the
 * default or the file's) by ctl_params_resolve(). Both set: conf_check() refuses it.
 */
static void derive_gains(struct conf *c)
{
	struct ctl_params *p = &c->ctl;
	char key[CONF_KEY_MAX], rel[CONF_KEY_MAX];

	double kept[CTL_MAX_AXLES][N_GAINS];
	bool both[CTL_MAX_AXLES][N_GAINS] = { { false } };

	for (unsigned int i = 0; i < CTL_MAX_AXLES; i++)
		for (size_t g = 0; g < N_GAINS; g++) {
			double *r = axle_field(&p->axle[i], gain_keys[g].rel_off);

			snprintf(key, sizeof(key), "vehicle.%s.%s", axle_names[i],
				 gain_keys[g].abs);
			snprintf(rel, sizeof(rel), "vehicle.%s.%s", axle_names[i],
				 gain_keys[g].rel);
			if (!conf_given(c, key))
				continue;
			/* both set (a --print read back): the given value stays, conf_check()
			 * compares it with the derived one */
			both[i][g] = conf_given(c, rel);
			kept[i][g] = *r;
			*r = gain_keys[g].absolute;
		}
	ctl_params_resolve(p);
	for (unsigned int i = 0; i < CTL_MAX_AXLES; i++)
		for (size_t g = 0; g < N_GAINS; g++)
			if (both[i][g])
				*axle_field(&p->axle[i], gain_keys[g].rel_off) = kept[i][g];
	for (unsigned int i = 0; i < CTL_MAX_AXLES; i++)
		for (size_t g = 0; g < N_GAINS; g++) {
			snprintf(key, sizeof(key), "vehicle.%s.%s", axle_names[i],
				 gain_keys[g].abs);
			if (!conf_given(c, key) &&
			    *axle_field(&p->axle[i], gain_keys[g].rel_off) != gain_keys[g].absolute)
				(void)conf_origin_derive(c, key, conf_derived_source(key));
		}
}

void conf_derive(struct conf *c)
{
	struct ctl_params *p = &c->ctl;
	char key[CONF_KEY_MAX];

	for (unsigned int i = 0; i < CTL_MAX_AXLES; i++) {
		struct ctl_signal_params *st = &p->sig[stroke_sig[i]];
		struct ctl_signal_params *dm = &p->sig[damper_sig[i]];
		const struct ctl_damper_params *d = &p->axle[i].damper;
		double spring = 0.0, rate = conf_adv_wheel_rate(c, i, &spring);

		snprintf(key, sizeof(key), "%s.min", conf_in_path(stroke_sig[i]));
		derive(c, key, &st->min, 0.0);
		snprintf(key, sizeof(key), "%s.max", conf_in_path(stroke_sig[i]));
		derive(c, key, &st->max, conf_stroke_span_mm(&p->axle[i]));
		snprintf(key, sizeof(key), "%s.min", conf_in_path(damper_sig[i]));
		derive(c, key, &dm->min, d->act_min);
		snprintf(key, sizeof(key), "%s.max", conf_in_path(damper_sig[i]));
		derive(c, key, &dm->max, d->act_max);
		if (d->n_map >= 2) {
			/* a map: the linear range is its ends (the road estimate's range too) */
			snprintf(key, sizeof(key), "vehicle.%s.damper.c_min_ns_m", axle_names[i]);
			derive(c, key, &p->axle[i].damper.c_min_ns_m,
			       (d->map_comp_ns_m[0] + d->map_reb_ns_m[0]) / 2.0);
			snprintf(key, sizeof(key), "vehicle.%s.damper.c_max_ns_m", axle_names[i]);
			derive(c, key, &p->axle[i].damper.c_max_ns_m,
			       (d->map_comp_ns_m[d->n_map - 1] + d->map_reb_ns_m[d->n_map - 1]) /
				       2.0);
		}
		snprintf(key, sizeof(key), "vehicle.%s.sprung_mass_kg", axle_names[i]);
		derive(c, key, &p->sprung_mass_kg[i],
		       fmax(0.0, conf_axle_load_kg(c, i) - p->unsprung_mass_kg[i]));
		snprintf(key, sizeof(key), "vehicle.%s.wheel_rate_n_per_mm", axle_names[i]);
		if (isfinite(rate))
			derive(c, key, &p->wheel_rate_n_per_mm[i], rate);
	}
	derive(c, "anti_dive.full_n", &p->ad_full_n, ctl_params_ad_full_n(p));
	derive_gains(c);
}

/* ---- checks ------------------------------------------------------------------------------ */

struct conf_chk {
	const struct conf *c;
	struct conf_errors *errs;
	unsigned int n;
};

/* "file:line" of a key for the text of a message (its origin, or "default"). */
static const char *at(const struct conf *c, const char *key, char *buf, size_t len)
{
	return conf_where(c, key, buf, len);
}

/* Reports at key's own line (or its group's when it has none). */
static void report(struct conf_chk *k, const char *key, const char *group, const char *fmt_, ...)
	__attribute__((format(printf, 4, 5)));
static void report(struct conf_chk *k, const char *key, const char *group, const char *fmt_, ...)
{
	const char *file;
	uint32_t line;
	char text[640];
	va_list ap;

	va_start(ap, fmt_);
	vsnprintf(text, sizeof(text), fmt_, ap);
	va_end(ap);
	conf_locate(k->c, key, group, &file, &line);
	conf_errors_add(k->errs, "%s:%u: %s", file, line, text);
	k->n++;
}

/* True when a's setting comes from a later file than b's (a drop-in that changed it). */
static bool conf_later(const struct conf *c, const char *a, const char *b)
{
	const struct conf_origin *oa = conf_origin_find(c, a), *ob = conf_origin_find(c, b);

	if (!oa || oa->kind != CONF_ORIGIN_FILE)
		return false;
	if (!ob || ob->kind != CONF_ORIGIN_FILE)
		return true;
	return oa->file > ob->file;
}

/* lo_key <= hi_key (both in unit), else report at hi_key. */
static void need_order(struct conf_chk *k, const char *lo_key, double lo, const char *hi_key,
		       double hi, const char *unit, bool strict, const char *group)
{
	char a[32], b[32], w[CONF_PATH_MAX + 32];

	if (strict ? hi > lo : hi >= lo)
		return;
	fmt(a, sizeof(a), hi);
	fmt(b, sizeof(b), lo);
	report(k, conf_later(k->c, lo_key, hi_key) ? lo_key : hi_key, group,
	       "'%s' = %s%s must be %s '%s' = %s%s (%s)", hi_key, a, unit,
	       strict ? "above" : "at least", lo_key, b, unit, at(k->c, lo_key, w, sizeof(w)));
}

/* A value in lo..hi (unit); why names where the limits come from. */
static void need_within(struct conf_chk *k, const char *key, double v, double lo, double hi,
			const char *unit, const char *why, const char *group)
{
	char a[32], l[32], h[32];

	if (v >= lo && v <= hi && isfinite(v))
		return;
	fmt(a, sizeof(a), v);
	fmt(l, sizeof(l), lo);
	fmt(h, sizeof(h), hi);
	report(k, key, group, "'%s' = %s%s must be within %s..%s%s (%s)", key, a, unit, l, h, unit,
	       why);
}

/* An input range given in the file must cover lo..hi of its source and exceed it by at most
 * CONF_RANGE_SLACK of the span on either side. */
static void check_cover(struct conf_chk *k, unsigned int sig, double lo, double hi,
			const char *unit, const char *src_key, const char *src_text)
{
	const struct ctl_signal_params *sp = &k->c->ctl.sig[sig];
	double slack = (hi - lo) * CONF_RANGE_SLACK;
	char key[CONF_KEY_MAX], w[CONF_PATH_MAX + 32], a[32], l[32], h[32];
	const char *ends[2] = { "min", "max" };

	for (int e = 0; e < 2; e++) {
		double v = e ? sp->max : sp->min;
		bool bad = e ? (v < hi - 1e-9 || v > hi + slack + 1e-9)
			     : (v > lo + 1e-9 || v < lo - slack - 1e-9);

		snprintf(key, sizeof(key), "%s.%s", conf_in_path(sig), ends[e]);
		if (!conf_given(k->c, key) || !bad)
			continue;
		fmt(a, sizeof(a), v);
		fmt(l, sizeof(l), lo);
		fmt(h, sizeof(h), hi);
		report(k, key, NULL,
		       "'%s' = %s%s contradicts '%s' (%s): %s gives %s..%s%s; leave '%s' out "
		       "(it is derived) or keep it within %s of that range",
		       key, a, unit, src_key, at(k->c, src_key, w, sizeof(w)), src_text, l, h, unit,
		       key, e ? "+10 %" : "-10 %");
	}
}

static void check_setting(struct conf_chk *k, const char *prefix, const struct ctl_setting *s,
			  const struct ctl_damper_params *d, unsigned int axle, const char *group)
{
	const double v[3] = { s->comp_ls, s->comp_hs, s->rebound };
	const char *names[3] = { "comp_ls", "comp_hs", "rebound" };
	char key[CONF_KEY_MAX], why[128];

	snprintf(why, sizeof(why), "the damper's range 'vehicle.%s.damper.act_min'..'act_max'",
		 axle_names[axle]);
	for (int j = 0; j < 3; j++) {
		snprintf(key, sizeof(key), "%s.%s", prefix, names[j]);
		need_within(k, key, v[j], d->act_min, d->act_max, " clicks", why, group);
	}
}

static void check_axle(struct conf_chk *k, unsigned int i)
{
	const struct conf *c = k->c;
	const struct ctl_axle_params *a = &c->ctl.axle[i];
	const struct ctl_damper_params *d = &a->damper;
	const char *x = axle_names[i];
	char kmin[CONF_KEY_MAX], kmax[CONF_KEY_MAX], key[CONF_KEY_MAX], why[160];
	double spring = 0.0, rate, load;

	snprintf(kmin, sizeof(kmin), "vehicle.%s.damper.act_min", x);
	snprintf(kmax, sizeof(kmax), "vehicle.%s.damper.act_max", x);
	need_order(k, kmin, d->act_min, kmax, d->act_max, " clicks", true, "vehicle");
	if (!(d->act_max > d->act_min))
		return; /* everything below is measured against the range */
	snprintf(key, sizeof(key), "vehicle.%s.damper.act_step", x);
	need_within(k, key, d->act_step, 0.0, (d->act_max - d->act_min) / 2.0, " clicks",
		    "half of the damper's range act_min..act_max", "vehicle");
	snprintf(kmin, sizeof(kmin), "vehicle.%s.damper.c_min_ns_m", x);
	snprintf(kmax, sizeof(kmax), "vehicle.%s.damper.c_max_ns_m", x);
	need_order(k, kmin, d->c_min_ns_m, kmax, d->c_max_ns_m, " N s/m", true, "vehicle");
	if (d->n_map >= 2 && (conf_given(c, kmin) || conf_given(c, kmax)))
		report(k, conf_given(c, kmin) ? kmin : kmax, "vehicle",
		       "'%s' is derived from 'vehicle.%s.damper.map' when the damper has a map: "
		       "leave it out",
		       conf_given(c, kmin) ? kmin : kmax, x);
	snprintf(key, sizeof(key), "vehicle.%s.safe", x);
	check_setting(k, key, &a->safe, d, i, "vehicle");
	for (unsigned int m = 0; m < c->ctl.n_modes; m++) {
		snprintf(key, sizeof(key), "modes[%u].%s", m, x);
		check_setting(k, key, &c->ctl.modes[m].axle[i], d, i, "modes");
	}

	snprintf(key, sizeof(key), "vehicle.%s.travel_mm", x);
	if (a->stroke_kind == CTL_STROKE_SHOCK)
		snprintf(why, sizeof(why), "a wheel travel of %g mm at leverage_ratio %g",
			 a->travel_mm, a->leverage_ratio);
	else
		snprintf(why, sizeof(why), "a wheel travel of %g mm", a->travel_mm);
	check_cover(k, stroke_sig[i], 0.0, conf_stroke_span_mm(a), " mm", key, why);
	snprintf(kmax, sizeof(kmax), "vehicle.%s.damper.act_max", x);
	check_cover(k, damper_sig[i], d->act_min, d->act_max, " clicks", kmax,
		    "the damper's range act_min..act_max");

	snprintf(key, sizeof(key), "vehicle.%s.wheel_rate_n_per_mm", x);
	rate = conf_adv_wheel_rate(c, i, &spring);
	if (isfinite(rate) && conf_given(c, key) &&
	    fabs(c->ctl.wheel_rate_n_per_mm[i] - rate) > CONF_RATE_TOL * rate) {
		char src[CONF_KEY_MAX], w[CONF_PATH_MAX + 32], v[32], s[32], r[32];

		snprintf(src, sizeof(src), "advisory.%s.spring.rate_n_per_mm", x);
		fmt(v, sizeof(v), c->ctl.wheel_rate_n_per_mm[i]);
		fmt(s, sizeof(s), spring);
		fmt(r, sizeof(r), rate);
		report(k, key, "vehicle",
		       "'%s' = %s N/mm is not the advisory spring: '%s' = %s N/mm (%s) at "
		       "leverage_ratio %g gives %s N/mm at the wheel; leave '%s' out (it is "
		       "derived)",
		       key, v, src, s, at(c, src, w, sizeof(w)), c->adv.setup[i].model.lr.ratio, r,
		       key);
	}

	snprintf(key, sizeof(key), "vehicle.%s.sprung_mass_kg", x);
	load = conf_axle_load_kg(c, i);
	if (conf_given(c, key) && fabs(c->ctl.sprung_mass_kg[i] + c->ctl.unsprung_mass_kg[i] -
				       load) > CONF_MASS_TOL * load) {
		char w[CONF_PATH_MAX + 32], v[32], u[32], l[32];

		fmt(v, sizeof(v), c->ctl.sprung_mass_kg[i]);
		fmt(u, sizeof(u), c->ctl.unsprung_mass_kg[i]);
		fmt(l, sizeof(l), load);
		report(k, key, "vehicle",
		       "'%s' = %s kg plus 'vehicle.%s.unsprung_mass_kg' = %s kg is not the %s "
		       "wheel's static load of %s kg from 'vehicle.mass_kg' (%s) and "
		       "'vehicle.front_load_pct'; leave '%s' out (it is derived)",
		       key, v, x, u, x, l, at(c, "vehicle.mass_kg", w, sizeof(w)), key);
	}
}

/* An offset (speed map point, roughness) may move a setting by at most the damper's range. */
static void check_offset(struct conf_chk *k, const char *prefix, const struct ctl_setting *s,
			 double span, const char *group)
{
	const double v[3] = { s->comp_ls, s->comp_hs, s->rebound };
	const char *names[3] = { "comp_ls", "comp_hs", "rebound" };
	char key[CONF_KEY_MAX];

	for (int j = 0; j < 3; j++) {
		snprintf(key, sizeof(key), "%s.%s", prefix, names[j]);
		need_within(k, key, v[j], -span, span, " clicks",
			    "an offset of at most the damper's range act_max - act_min", group);
	}
}

/* A gain set both ways (a --print read back) must be the one its relative key gives. */
static void check_gains(struct conf_chk *k, unsigned int i)
{
	const struct conf *c = k->c;
	struct ctl_params set = c->ctl, r = c->ctl;
	char key[CONF_KEY_MAX], rel[CONF_KEY_MAX], a[32], b[32];

	ctl_params_resolve(&r);
	for (size_t g = 0; g < N_GAINS; g++) {
		double given = *axle_field(&set.axle[i], gain_keys[g].abs_off);
		double derived = *axle_field(&r.axle[i], gain_keys[g].abs_off);

		snprintf(key, sizeof(key), "vehicle.%s.%s", axle_names[i], gain_keys[g].abs);
		snprintf(rel, sizeof(rel), "vehicle.%s.%s", axle_names[i], gain_keys[g].rel);
		if (!conf_given(c, key) || !conf_given(c, rel) ||
		    fabs(given - derived) <= 1e-9 * fmax(fabs(derived), 1.0))
			continue;
		fmt(a, sizeof(a), given);
		fmt(b, sizeof(b), derived);
		report(k, key, "vehicle",
		       "'%s' = %s contradicts '%s', which gives %s on this vehicle: leave '%s' out "
		       "(it is derived) or '%s' (to set it absolutely)",
		       key, a, rel, b, key, rel);
	}
}

static void check_axle_more(struct conf_chk *k, unsigned int i)
{
	const struct conf *c = k->c;
	const struct ctl_axle_params *a = &c->ctl.axle[i];
	double span = a->damper.act_max - a->damper.act_min;
	char key[CONF_KEY_MAX], acc[CONF_KEY_MAX];

	if (!(span > 0.0))
		return;
	snprintf(key, sizeof(key), "vehicle.%s.sky_soft", axle_names[i]);
	need_within(k, key, a->sky_soft, 0.0, span, " clicks", "the damper's range", "vehicle");
	check_gains(k, i);
	snprintf(key, sizeof(key), "vehicle.%s.law", axle_names[i]);
	snprintf(acc, sizeof(acc), "%s.signal", conf_in_path(CTL_SIG_ACCEL0 + i));
	if (a->law != CTL_LAW_NONE && !c->ctl.sig[CTL_SIG_ACCEL0 + i].present)
		report(k, key, "vehicle",
		       "'%s' needs the body acceleration of that axle: bind '%s' or set the law "
		       "to \"none\"",
		       key, acc);
	for (unsigned int p = 0; p < c->ctl.n_speed_points; p++) {
		snprintf(key, sizeof(key), "speed_map.points[%u].%s", p, axle_names[i]);
		check_offset(k, key, &c->ctl.speed_map[p].offset[i], span, "speed_map");
	}
	if (i == 0)
		check_offset(k, "roughness.offset", &c->ctl.rough_offset, span, "roughness");
}

/* Presence, ranges and timing of the input roles. */
static void check_signals(struct conf_chk *k)
{
	const struct ctl_params *p = &k->c->ctl;
	char key[CONF_KEY_MAX], lo[CONF_KEY_MAX], a[32], b[32];

	for (unsigned int s = 0; s < CTL_SIG_COUNT; s++) {
		const struct ctl_signal_params *sp = &p->sig[s];
		bool rear = s == CTL_SIG_STROKE1 || s == CTL_SIG_ACCEL1 || s == CTL_SIG_TEMP1 ||
			    s == CTL_SIG_DAMPER1;
		bool needed = s == CTL_SIG_STROKE0 || s == CTL_SIG_STROKE1 || s == CTL_SIG_SPEED;
		uint64_t to;

		if (rear && p->n_axles < 2)
			continue;
		snprintf(key, sizeof(key), "%s.signal", conf_in_path(s));
		if (needed && !sp->present)
			report(k, key, "inputs", "'%s' is required: the core cannot run without %s",
			       key, conf_in_path(s) + 7);
		if (!sp->present)
			continue;
		snprintf(lo, sizeof(lo), "%s.min", conf_in_path(s));
		snprintf(key, sizeof(key), "%s.max", conf_in_path(s));
		need_order(k, lo, sp->min, key, sp->max, "", false, conf_in_path(s));
		to = ctl_timeout_us(sp);
		snprintf(key, sizeof(key), "%s.timeout_ms", conf_in_path(s));
		if (sp->cycle_us && to <= sp->cycle_us) {
			fmt(a, sizeof(a), (double)to / 1e3);
			fmt(b, sizeof(b), sp->cycle_us / 1e3);
			report(k, key, conf_in_path(s),
			       "'%s' = %s ms must be longer than the cycle of %s ms ('%s.cycle_ms' "
			       "or "
			       "the message's GenMsgCycleTime)",
			       key, a, b, conf_in_path(s));
		}
	}
	if (p->n_axles > 1 && p->sig[CTL_SIG_STROKE0].present && p->sig[CTL_SIG_STROKE1].present &&
	    p->sig[CTL_SIG_STROKE1].cycle_us != p->sig[CTL_SIG_STROKE0].cycle_us) {
		fmt(a, sizeof(a), p->sig[CTL_SIG_STROKE1].cycle_us / 1e3);
		fmt(b, sizeof(b), p->sig[CTL_SIG_STROKE0].cycle_us / 1e3);
		report(k, "inputs.stroke_rear.cycle_ms", "inputs.stroke_rear",
		       "'inputs.stroke_rear.cycle_ms' = %s ms must equal "
		       "'inputs.stroke_front.cycle_ms' = %s ms (one sample clock for both strokes)",
		       a, b);
	}
	if (p->sig[CTL_SIG_BRAKE].present && p->brake_kind == CTL_BRAKE_ABSENT)
		report(k, "inputs.brake.kind", "inputs.brake",
		       "'inputs.brake.kind' = \"absent\" but 'inputs.brake.signal' is bound: "
		       "\"switch\" or \"pressure\"");
	if (p->rough_class_off >= p->rough_class_on)
		report(k, "roughness.class_off", "roughness",
		       "'roughness.class_off' = \"%c\" must be below 'roughness.class_on' = \"%c\"",
		       'A' + p->rough_class_off, 'A' + p->rough_class_on);
}

static void check_timing(struct conf_chk *k)
{
	const struct ctl_params *p = &k->c->ctl;
	char a[32], b[32], l[32], f[32], w[CONF_PATH_MAX + 32], key[CONF_KEY_MAX];

	need_order(k, "failsafe.reaction_ms", p->reaction_us / 1e3, "failsafe.ftt_ms",
		   p->ftt_us / 1e3, " ms", true, "failsafe");
	need_order(k, "failsafe.command_period_ms", p->cmd_period_us / 1e3, "failsafe.reaction_ms",
		   p->reaction_us / 1e3, " ms", false, "failsafe");
	for (unsigned int i = 0; i < p->n_axles && i < CTL_MAX_AXLES; i++) {
		const struct ctl_signal_params *sp = &p->sig[stroke_sig[i]];
		uint64_t to = ctl_timeout_us(sp);

		if (!sp->present || to + p->reaction_us <= p->ftt_us || p->reaction_us >= p->ftt_us)
			continue;
		snprintf(key, sizeof(key), "%s.timeout_ms", conf_in_path(stroke_sig[i]));
		fmt(a, sizeof(a), (double)to / 1e3);
		fmt(b, sizeof(b), p->reaction_us / 1e3);
		fmt(l, sizeof(l), (double)(p->ftt_us - p->reaction_us) / 1e3);
		fmt(f, sizeof(f), p->ftt_us / 1e3);
		report(k, key, conf_in_path(stroke_sig[i]),
		       "'%s' = %s ms%s plus 'failsafe.reaction_ms' = %s ms exceeds "
		       "'failsafe.ftt_ms' = %s ms (%s): the timeout may be at most %s ms",
		       key, a, sp->timeout_us ? "" : " (3 cycles)", b, f,
		       at(k->c, "failsafe.ftt_ms", w, sizeof(w)), l);
	}
}

static void check_filters(struct conf_chk *k)
{
	const struct ctl_params *p = &k->c->ctl;
	const struct ctl_signal_params *st = &p->sig[CTL_SIG_STROKE0];
	const struct ctl_signal_params *sp = &p->sig[CTL_SIG_SPEED];
	char why[160], r[32];

	if (st->present && st->cycle_us) {
		double rate = 1e6 / st->cycle_us;

		fmt(r, sizeof(r), rate);
		snprintf(why, sizeof(why), "0.45 x the %s Hz sample rate of inputs.stroke_front",
			 r);
		need_within(k, "conditioning.deriv_cutoff_hz", p->deriv_cutoff_hz, 1.0, rate * 0.45,
			    " Hz", why, "conditioning");
		snprintf(why, sizeof(why), "half of 'conditioning.deriv_cutoff_hz' = %g Hz",
			 p->deriv_cutoff_hz);
		need_within(k, "roughness.hp_hz", p->rough_hp_hz, 0.1, p->deriv_cutoff_hz / 2.0,
			    " Hz", why, "roughness");
		if (p->rough_lp_hz != 0.0) {
			snprintf(why, sizeof(why),
				 "0 = off, or 2 x 'roughness.hp_hz' .. "
				 "'conditioning.deriv_cutoff_hz'");
			need_within(k, "roughness.lp_hz", p->rough_lp_hz, 2.0 * p->rough_hp_hz,
				    p->deriv_cutoff_hz, " Hz", why, "roughness");
		}
	}
	if (sp->present && sp->cycle_us) {
		double rate = 1e6 / sp->cycle_us;

		fmt(r, sizeof(r), rate);
		snprintf(why, sizeof(why), "0.45 x the %s Hz sample rate of inputs.speed", r);
		need_within(k, "conditioning.accel_cutoff_hz", p->accel_cutoff_hz, 0.05,
			    rate * 0.45, " Hz", why, "conditioning");
	}
}

static void check_pairs(struct conf_chk *k)
{
	const struct ctl_params *p = &k->c->ctl;

	need_within(k, "bottom_out.travel_pct", p->bo_travel_pct, 50.0, 100.0, " %",
		    "bottom-out is near the end of the travel", "bottom_out");
	need_order(k, "bottom_out.fast_travel_pct", p->bo_fast_travel_pct, "bottom_out.travel_pct",
		   p->bo_travel_pct, " %", false, "bottom_out");
	need_order(k, "bottom_out.exit_pct", p->bo_exit_pct, "bottom_out.travel_pct",
		   p->bo_travel_pct, " %", false, "bottom_out");
	need_order(k, "anti_dive.decel_off_m_s2", p->ad_decel_off_m_s2, "anti_dive.decel_on_m_s2",
		   p->ad_decel_on_m_s2, " m/s^2", false, "anti_dive");
	need_order(k, "anti_dive.pressure_off_bar", p->ad_pressure_off_bar,
		   "anti_dive.pressure_on_bar", p->ad_pressure_on_bar, " bar", false, "anti_dive");
	need_order(k, "top_out.vel_off_mm_s", p->to_vel_off_mm_s, "top_out.vel_on_mm_s",
		   p->to_vel_on_mm_s, " mm/s", false, "top_out");
	need_order(k, "speed_map.off_kph", p->sm_off_kph, "speed_map.on_kph", p->sm_on_kph, " km/h",
		   false, "speed_map");
	for (unsigned int i = 1; i < p->n_speed_points; i++) {
		char lo[CONF_KEY_MAX], hi[CONF_KEY_MAX];

		snprintf(lo, sizeof(lo), "speed_map.points[%u].speed_kph", i - 1);
		snprintf(hi, sizeof(hi), "speed_map.points[%u].speed_kph", i);
		need_order(k, lo, p->speed_map[i - 1].speed_kph, hi, p->speed_map[i].speed_kph,
			   " km/h", true, "speed_map");
	}
}

int conf_check(const struct conf *c, struct conf_errors *errs)
{
	struct conf_chk k = { .c = c, .errs = errs };

	for (unsigned int i = 0; i < c->ctl.n_axles && i < CTL_MAX_AXLES; i++) {
		check_axle(&k, i);
		check_axle_more(&k, i);
	}
	check_signals(&k);
	check_timing(&k);
	check_filters(&k);
	check_pairs(&k);
	return k.n ? -EINVAL : 0;
}
