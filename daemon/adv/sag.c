/* SPDX-License-Identifier: MIT */
/*
 * Sag measurement and preload/spring advice (see sag.h): targets, Race Tech arithmetic, the
 * advice solver over the spring models, the automatic estimator and the guided procedure.
 * Pure: no I/O, no clock, no logging, no allocation.
 */
#include "adv/sag.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "adv/adv_text.h"

static const char *const style_names[SAG_STYLES] = { "street", "race", "heavy" };

int sag_style_parse(const char *name, enum sag_style *ret_style)
{
	int i;

	if (!name)
		return -EINVAL;
	for (i = 0; i < SAG_STYLES; i++) {
		if (strcmp(name, style_names[i]) == 0) {
			*ret_style = (enum sag_style)i;
			return 0;
		}
	}
	if (strcmp(name, "offroad") == 0) {
		*ret_style = SAG_STYLE_HEAVY;
		return 0;
	}
	return -EINVAL;
}

const char *sag_style_name(enum sag_style style)
{
	if ((unsigned)style < SAG_STYLES)
		return style_names[style];
	return "?";
}

struct sag_targets sag_targets_default(void)
{
	struct sag_targets t = {
		.rider_pct = { [SAG_STYLE_STREET] = { 25.0, 30.0 },
			       [SAG_STYLE_RACE] = { 30.0, 33.0 },
			       [SAG_STYLE_HEAVY] = { 20.0, 25.0 } },
		.free_pct = { 5.0, 15.0 },
		.swap_lo_pct = 20.0,
		.swap_hi_pct = 35.0,
		.ride_freq_hz = { 2.5, 4.0 },
	};
	return t;
}

static int check_band(char *msg, size_t len, const char *lo_name, const char *hi_name,
		      struct sag_band b, double max)
{
	if (!isfinite(b.lo) || b.lo < 0.0 || b.lo > max)
		return adv_text_fail(msg, len, lo_name, b.lo, "is out of range");
	if (!isfinite(b.hi) || b.hi <= b.lo || b.hi > max)
		return adv_text_fail(msg, len, hi_name, b.hi,
				     "must be above the low end and in range");
	return 0;
}

int sag_targets_check(const struct sag_targets *t, char *msg, size_t msg_len)
{
	static const char *const lo_names[SAG_STYLES] = { "rider_pct.street.lo",
							  "rider_pct.race.lo",
							  "rider_pct.heavy.lo" };
	static const char *const hi_names[SAG_STYLES] = { "rider_pct.street.hi",
							  "rider_pct.race.hi",
							  "rider_pct.heavy.hi" };
	int i, err;

	if (msg && msg_len)
		msg[0] = '\0';
	for (i = 0; i < SAG_STYLES; i++) {
		err = check_band(msg, msg_len, lo_names[i], hi_names[i], t->rider_pct[i], 100.0);
		if (err)
			return err;
	}
	err = check_band(msg, msg_len, "free_pct.lo", "free_pct.hi", t->free_pct, 100.0);
	if (!err)
		err = check_band(msg, msg_len, "ride_freq_hz.lo", "ride_freq_hz.hi",
				 t->ride_freq_hz, 50.0);
	if (err)
		return err;
	if (!isfinite(t->swap_lo_pct) || t->swap_lo_pct < 0.0 || t->swap_lo_pct > 100.0)
		return adv_text_fail(msg, msg_len, "swap_lo_pct", t->swap_lo_pct,
				     "is out of range");
	if (!isfinite(t->swap_hi_pct) || t->swap_hi_pct <= t->swap_lo_pct || t->swap_hi_pct > 100.0)
		return adv_text_fail(msg, msg_len, "swap_hi_pct", t->swap_hi_pct,
				     "must be above swap_lo_pct and <= 100");
	return 0;
}

double sag_race_tech(double l1, double l2, double l3)
{
	return l1 - 0.5 * (l2 + l3);
}

const char *sag_verdict_name(enum sag_verdict v)
{
	switch (v) {
	case SAG_VERDICT_IN_BAND:
		return "in band";
	case SAG_VERDICT_ADD_PRELOAD:
		return "add preload";
	case SAG_VERDICT_REDUCE_PRELOAD:
		return "reduce preload";
	case SAG_VERDICT_SPRING_TOO_SOFT:
		return "spring too soft: fit a stiffer spring";
	case SAG_VERDICT_SPRING_TOO_STIFF:
		return "spring too stiff: fit a softer spring";
	case SAG_VERDICT_OUT_OF_RANGE:
		return "beyond the adjuster's range";
	}
	return "?";
}

enum sag_verdict sag_classify(double sag_pct, struct sag_band band, double swap_lo_pct,
			      double swap_hi_pct)
{
	if (sag_pct >= band.lo && sag_pct <= band.hi)
		return SAG_VERDICT_IN_BAND;
	if (sag_pct < swap_lo_pct)
		return SAG_VERDICT_SPRING_TOO_STIFF;
	if (sag_pct > swap_hi_pct)
		return SAG_VERDICT_SPRING_TOO_SOFT;
	return sag_pct > band.hi ? SAG_VERDICT_ADD_PRELOAD : SAG_VERDICT_REDUCE_PRELOAD;
}

int sag_setup_check(const struct sag_setup *s, char *msg, size_t msg_len)
{
	char name[40];
	uint32_t i;
	int err = spring_model_check(&s->model, msg, msg_len);

	if (err)
		return err;
	if (!isfinite(s->adj.min))
		return adv_text_fail(msg, msg_len, "adj.min", s->adj.min, "must be finite");
	if (!isfinite(s->adj.max) || s->adj.max < s->adj.min)
		return adv_text_fail(msg, msg_len, "adj.max", s->adj.max, "must be >= adj.min");
	if (!isfinite(s->adj.per_turn_m) || s->adj.per_turn_m < 0.0 || s->adj.per_turn_m > 0.01)
		return adv_text_fail(msg, msg_len, "adj.per_turn_m", s->adj.per_turn_m,
				     "must be >= 0 and <= 0.01");
	if (s->n_springs > SAG_SPRINGS_MAX)
		return adv_text_fail(msg, msg_len, "n_springs", s->n_springs, "must be <= 16");
	for (i = 0; i < s->n_springs; i++) {
		double r = s->spring_rates_n_per_m[i];

		if (!isfinite(r) || r <= 0.0 || r > 1e8)
			return adv_text_fail(
				msg, msg_len,
				adv_text_indexed(name, sizeof(name), "spring_rates_n_per_m", i), r,
				"must be > 0 and <= 1e8");
	}
	return 0;
}

/* Force at target_m of m with its adjuster at v (or its rates scaled by v). */
static double force_with_adj(const struct spring_model *m, double v, double target_m)
{
	struct spring_model t = *m;

	spring_adjuster_set(&t, v);
	return spring_force_n(&t, target_m);
}

static double force_with_scale(const struct spring_model *m, double f, double target_m)
{
	struct spring_model t = *m;

	if (spring_rates_scale(&t, f))
		return NAN;
	return spring_force_n(&t, target_m);
}

double sag_adjuster_needed(const struct spring_model *m, double sag_m, double target_m)
{
	double load = spring_force_n(m, sag_m), lo, hi;
	int i;

	switch (spring_adjuster_unit(m)) {
	case SPRING_ADJ_PRESSURE_PA:
		lo = -m->air.atmos_pa;
		hi = 1e8;
		break;
	case SPRING_ADJ_HYD_PRELOAD_N:
		lo = 0.0;
		hi = 1e6;
		break;
	case SPRING_ADJ_PRELOAD_M:
	default:
		lo = -1.0;
		hi = 1.0;
		break;
	}
	if (force_with_adj(m, lo, target_m) > load || force_with_adj(m, hi, target_m) < load)
		return NAN;
	for (i = 0; i < 200 && hi - lo > 1e-12 * (1.0 + fabs(hi)); i++) {
		double mid = 0.5 * (lo + hi);

		if (force_with_adj(m, mid, target_m) < load)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

double sag_rate_needed_n_per_m(const struct spring_model *m, double sag_m, double target_m)
{
	double load = spring_force_n(m, sag_m), lo = 1.0 / 64.0, hi = 64.0;
	int i;

	if (!(force_with_scale(m, lo, target_m) <= load) ||
	    !(force_with_scale(m, hi, target_m) >= load))
		return NAN;
	for (i = 0; i < 200 && hi / lo > 1.0 + 1e-12; i++) {
		double mid = sqrt(lo * hi);

		if (force_with_scale(m, mid, target_m) < load)
			lo = mid;
		else
			hi = mid;
	}
	return spring_nominal_rate_n_per_m(m) * sqrt(lo * hi);
}

static bool in_range(const struct sag_adjuster *a, double v)
{
	double eps = 1e-9 * (1.0 + fabs(a->max) + fabs(a->min));

	return isfinite(v) && v >= a->min - eps && v <= a->max + eps;
}

static void advise_swap(const struct sag_setup *s, double sag_m, double target_m,
			struct sag_advice *a)
{
	struct spring_model t = s->model;
	double best = 0.0, need, sag2, v, travel = s->model.wheel_travel_m;
	uint32_t i;

	need = sag_rate_needed_n_per_m(&s->model, sag_m, target_m);
	a->rate_needed_n_per_m = need;
	a->nearest_rate_n_per_m = 0.0;
	a->nearest_sag_pct = NAN;
	a->nearest_adj = NAN;
	if (!isfinite(need))
		return;
	for (i = 0; i < s->n_springs; i++) {
		double r = s->spring_rates_n_per_m[i];

		/* Nearest; on a tie the stiffer one. */
		if (best == 0.0 || fabs(r - need) < fabs(best - need) ||
		    (fabs(r - need) == fabs(best - need) && r > best))
			best = r;
	}
	a->nearest_rate_n_per_m = best;
	if (best == 0.0 || spring_rates_scale(&t, best / spring_nominal_rate_n_per_m(&s->model)))
		return;
	/* The sag the listed spring gives, then the adjuster that trims it to the target. */
	sag2 = spring_travel_at_force_m(&t, a->load_n);
	a->nearest_sag_pct = 100.0 * sag2 / travel;
	v = sag2 > 0.0 && sag2 < travel ? sag_adjuster_needed(&t, sag2, target_m) : NAN;
	a->nearest_adj = in_range(&s->adj, v) ? v : NAN;
}

int sag_advise(const struct sag_setup *s, const struct sag_targets *t, enum sag_style style,
	       double sag_m, struct sag_advice *ret)
{
	const struct spring_model *m = &s->model;
	double travel = m->wheel_travel_m, target_m;
	struct sag_advice a;
	bool air = m->kind == SPRING_KIND_AIR, high;

	if ((unsigned)style >= SAG_STYLES || !isfinite(sag_m) || sag_m <= 0.0 || sag_m >= travel)
		return -EINVAL;
	memset(&a, 0, sizeof(a));
	a.sag_m = sag_m;
	a.sag_pct = 100.0 * sag_m / travel;
	a.band_pct = t->rider_pct[style];
	a.target_pct = 0.5 * (a.band_pct.lo + a.band_pct.hi);
	target_m = a.target_pct / 100.0 * travel;
	a.load_n = spring_force_n(m, sag_m);
	a.mass_kg = a.load_n / SPRING_G_M_PER_S2;
	a.wheel_rate_n_per_m = spring_rate_n_per_m(m, sag_m);
	a.ride_freq_hz = a.mass_kg > 0.0 && a.wheel_rate_n_per_m > 0.0
				 ? spring_natural_freq_hz(a.wheel_rate_n_per_m, a.mass_kg)
				 : 0.0;
	a.freq_in_band =
		a.ride_freq_hz >= t->ride_freq_hz.lo && a.ride_freq_hz <= t->ride_freq_hz.hi;
	a.adj_unit = spring_adjuster_unit(m);
	a.adj_now = spring_adjuster_get(m);
	a.adj_new = sag_adjuster_needed(m, sag_m, target_m);
	a.adj_delta = a.adj_new - a.adj_now;
	a.adj_in_range = in_range(&s->adj, a.adj_new);
	if (a.adj_unit == SPRING_ADJ_PRELOAD_M && s->adj.per_turn_m > 0.0)
		a.turns = a.adj_delta / s->adj.per_turn_m;
	a.rate_now_n_per_m = spring_nominal_rate_n_per_m(m);
	a.rate_needed_n_per_m = NAN;
	a.nearest_sag_pct = NAN;
	a.nearest_adj = NAN;

	high = a.sag_pct > a.band_pct.hi;
	if (a.sag_pct >= a.band_pct.lo && !high)
		a.verdict = SAG_VERDICT_IN_BAND;
	else if (air)
		a.verdict = !a.adj_in_range ? SAG_VERDICT_OUT_OF_RANGE
			    : high	    ? SAG_VERDICT_ADD_PRELOAD
					    : SAG_VERDICT_REDUCE_PRELOAD;
	else if (a.sag_pct > t->swap_hi_pct || (high && !a.adj_in_range))
		a.verdict = SAG_VERDICT_SPRING_TOO_SOFT;
	else if (a.sag_pct < t->swap_lo_pct || !a.adj_in_range)
		a.verdict = SAG_VERDICT_SPRING_TOO_STIFF;
	else
		a.verdict = high ? SAG_VERDICT_ADD_PRELOAD : SAG_VERDICT_REDUCE_PRELOAD;

	if (a.verdict == SAG_VERDICT_SPRING_TOO_SOFT || a.verdict == SAG_VERDICT_SPRING_TOO_STIFF)
		advise_swap(s, sag_m, target_m, &a);
	*ret = a;
	return 0;
}

/* Estimator. */

void sag_stat_add(struct sag_stat *st, double x, uint32_t n_cap)
{
	double a, d;

	if (n_cap < 1)
		n_cap = 1;
	if (st->n < n_cap)
		st->n++;
	a = 1.0 / (double)st->n;
	d = x - st->mean_m;
	st->mean_m += a * d;
	/* With a = 1/n this is the exact population-variance recurrence; capped, an EWMA. */
	st->var_m2 = (1.0 - a) * (st->var_m2 + a * d * d);
}

struct sag_est_params sag_est_params_default(void)
{
	struct sag_est_params p = {
		.standstill_kph = 1.0,
		.settle_speed_m_per_s = 0.005,
		.move_speed_m_per_s = 0.020,
		.settle_us = 500000,
		.free_split_pct = 17.5,
		.ride_min_kph = 10.0,
		.ride_max_decel_m_per_s2 = 1.0,
		.ride_block_us = 2000000,
		.ride_max_std_m = 0.003,
		.n_cap = 32,
		.n_full = 6,
		.spread_max_m = 0.005,
	};
	return p;
}

int sag_est_params_check(const struct sag_est_params *p, char *msg, size_t msg_len)
{
	if (msg && msg_len)
		msg[0] = '\0';
	if (!(p->standstill_kph > 0.0 && p->standstill_kph <= 10.0))
		return adv_text_fail(msg, msg_len, "standstill_kph", p->standstill_kph,
				     "must be > 0 and <= 10");
	if (!(p->settle_speed_m_per_s > 0.0 && p->settle_speed_m_per_s < p->move_speed_m_per_s))
		return adv_text_fail(msg, msg_len, "settle_speed_m_per_s", p->settle_speed_m_per_s,
				     "must be > 0 and below move_speed_m_per_s");
	if (!(p->move_speed_m_per_s <= 1.0))
		return adv_text_fail(msg, msg_len, "move_speed_m_per_s", p->move_speed_m_per_s,
				     "must be <= 1");
	if (p->settle_us < 10000 || p->settle_us > 60000000)
		return adv_text_fail(msg, msg_len, "settle_us", (double)p->settle_us,
				     "must be 10000..60000000");
	if (!(p->free_split_pct > 0.0 && p->free_split_pct < 100.0))
		return adv_text_fail(msg, msg_len, "free_split_pct", p->free_split_pct,
				     "must be > 0 and < 100");
	if (!(p->ride_min_kph > p->standstill_kph && p->ride_min_kph <= 100.0))
		return adv_text_fail(msg, msg_len, "ride_min_kph", p->ride_min_kph,
				     "must be above standstill_kph and <= 100");
	if (!(p->ride_max_decel_m_per_s2 > 0.0 && p->ride_max_decel_m_per_s2 <= 20.0))
		return adv_text_fail(msg, msg_len, "ride_max_decel_m_per_s2",
				     p->ride_max_decel_m_per_s2, "must be > 0 and <= 20");
	if (p->ride_block_us < 100000 || p->ride_block_us > 60000000)
		return adv_text_fail(msg, msg_len, "ride_block_us", (double)p->ride_block_us,
				     "must be 100000..60000000");
	if (!(p->ride_max_std_m > 0.0 && p->ride_max_std_m <= 0.05))
		return adv_text_fail(msg, msg_len, "ride_max_std_m", p->ride_max_std_m,
				     "must be > 0 and <= 0.05");
	if (p->n_cap < 1 || p->n_cap > 100000)
		return adv_text_fail(msg, msg_len, "n_cap", p->n_cap, "must be 1..100000");
	if (p->n_full < 1 || p->n_full > p->n_cap)
		return adv_text_fail(msg, msg_len, "n_full", p->n_full, "must be 1..n_cap");
	if (!(p->spread_max_m > 0.0 && p->spread_max_m <= 0.1))
		return adv_text_fail(msg, msg_len, "spread_max_m", p->spread_max_m,
				     "must be > 0 and <= 0.1");
	return 0;
}

void sag_est_init(struct sag_est *e, double wheel_travel_m)
{
	memset(e, 0, sizeof(*e));
	e->wheel_travel_m = wheel_travel_m;
}

static void still_reset(struct sag_est *e)
{
	e->still_n = 0;
	e->still_sum_m = 0.0;
}

static void block_reset(struct sag_est *e)
{
	e->block_n = 0;
	e->block_sum_m = 0.0;
	e->block_sum2_m2 = 0.0;
}

void sag_est_break(struct sag_est *e)
{
	e->last_dir = 0;
	e->recorded = false;
	still_reset(e);
	block_reset(e);
	e->have_time = false;
	e->have_vel = false;
}

static void feed_riding(struct sag_est *e, const struct sag_est_params *p, uint64_t t_us, double x)
{
	double mean, var;

	if (e->block_n == 0)
		e->block_start_us = t_us;
	e->block_sum_m += x;
	e->block_sum2_m2 += x * x;
	e->block_n++;
	if (t_us - e->block_start_us < p->ride_block_us)
		return;
	mean = e->block_sum_m / e->block_n;
	var = e->block_sum2_m2 / e->block_n - mean * mean;
	if (e->block_n >= 10 && var < p->ride_max_std_m * p->ride_max_std_m)
		sag_stat_add(&e->ride, mean, p->n_cap);
	block_reset(e);
}

static void feed_standstill(struct sag_est *e, const struct sag_est_params *p, uint64_t t_us,
			    double x, double v)
{
	double pos, pct;
	bool free_sag;

	if (fabs(v) > p->move_speed_m_per_s) {
		e->last_dir = v > 0.0 ? 1 : -1;
		e->recorded = false;
		still_reset(e);
		return;
	}
	if (fabs(v) >= p->settle_speed_m_per_s) {
		still_reset(e);
		return;
	}
	if (e->still_n == 0)
		e->still_since_us = t_us;
	e->still_sum_m += x;
	e->still_n++;
	if (e->recorded || e->last_dir == 0 || t_us - e->still_since_us < p->settle_us)
		return;
	pos = e->still_sum_m / e->still_n;
	pct = 100.0 * pos / e->wheel_travel_m;
	free_sag = pct < p->free_split_pct;
	/* Moving in extension before settling: approached from the compressed side (L2). */
	if (e->last_dir < 0)
		sag_stat_add(free_sag ? &e->free_from_comp : &e->rider_from_comp, pos, p->n_cap);
	else
		sag_stat_add(free_sag ? &e->free_from_ext : &e->rider_from_ext, pos, p->n_cap);
	e->recorded = true;
}

/*
 * The velocity the settle logic judges: the sample's, through two first-order low-passes of
 * SAG_VEL_SMOOTH_US each. A stroke sensor's noise, differentiated at its frame rate, is
 * several mm/s (0.05 mm at 500 Hz through a 50 Hz derivative is about 8 mm/s RMS on a rear
 * wheel at leverage 2), more than the 5 mm/s that counts as still, so the raw velocity would
 * never stay still long enough; smoothed, that noise is below 0.5 mm/s while a rider's push
 * (about 3 Hz) keeps two thirds of its speed.
 */
static double smooth_velocity(struct sag_est *e, uint64_t dt_us, double v)
{
	double k;

	if (!e->have_vel) {
		e->vel_f1_m_per_s = e->vel_f2_m_per_s = v;
		e->have_vel = true;
		return v;
	}
	k = 1.0 - exp(-(double)dt_us / (double)SAG_VEL_SMOOTH_US);
	e->vel_f1_m_per_s += (v - e->vel_f1_m_per_s) * k;
	e->vel_f2_m_per_s += (e->vel_f1_m_per_s - e->vel_f2_m_per_s) * k;
	return e->vel_f2_m_per_s;
}

void sag_est_feed(struct sag_est *e, const struct sag_est_params *p, uint64_t t_us, double travel_m,
		  double velocity_m_per_s, double speed_kph, bool brake, double decel_m_per_s2)
{
	uint64_t dt_us = e->have_time && t_us >= e->last_us ? t_us - e->last_us : 0;
	double ride_min_kph;

	/* A gap or a step back in time: the settle and block in progress mean nothing. */
	if (e->have_time && (t_us < e->last_us || t_us - e->last_us > 1000000))
		sag_est_break(e);
	e->have_time = true;
	e->last_us = t_us;
	if (!isfinite(travel_m) || !isfinite(velocity_m_per_s) || !isfinite(speed_kph)) {
		sag_est_break(e);
		return;
	}
	velocity_m_per_s = smooth_velocity(e, dt_us, velocity_m_per_s);
	if (speed_kph < p->standstill_kph) {
		block_reset(e);
		feed_standstill(e, p, t_us, travel_m, velocity_m_per_s);
		return;
	}
	e->last_dir = 0;
	e->recorded = false;
	still_reset(e);
	/* A block under way survives speed noise around the threshold (riding at 10 km/h). */
	ride_min_kph = p->ride_min_kph - (e->block_n ? SAG_RIDE_HYST_KPH : 0.0);
	if (speed_kph >= ride_min_kph && !brake &&
	    fabs(decel_m_per_s2) < p->ride_max_decel_m_per_s2)
		feed_riding(e, p, t_us, travel_m);
	else
		block_reset(e);
}

static double count_spread_conf(const struct sag_est_params *p, uint32_t n, double spread)
{
	double c = (double)n / (double)p->n_full, s = 1.0 - spread / p->spread_max_m;

	if (c > 1.0)
		c = 1.0;
	if (s < 0.0)
		s = 0.0;
	return c * s;
}

static struct sag_estimate two_sided(const struct sag_stat *comp, const struct sag_stat *ext,
				     const struct sag_est_params *p)
{
	struct sag_estimate r = { 0 };
	double sc = sqrt(comp->var_m2), se = sqrt(ext->var_m2);

	if (comp->n > 0 && ext->n > 0) {
		r.sag_m = 0.5 * (comp->mean_m + ext->mean_m);
		r.hysteresis_m = comp->mean_m - ext->mean_m;
		r.spread_m = sc > se ? sc : se;
		r.n = comp->n + ext->n;
		r.confidence = count_spread_conf(p, r.n, r.spread_m);
	} else if (comp->n > 0 || ext->n > 0) {
		const struct sag_stat *one = comp->n > 0 ? comp : ext;

		r.sag_m = one->mean_m;
		r.spread_m = sqrt(one->var_m2);
		r.n = one->n;
		/* Stiction is not cancelled from one side only. */
		r.confidence = 0.5 * count_spread_conf(p, r.n, r.spread_m);
	} else {
		return r;
	}
	r.valid = true;
	return r;
}

struct sag_estimate sag_est_rider_standstill(const struct sag_est *e,
					     const struct sag_est_params *p)
{
	return two_sided(&e->rider_from_comp, &e->rider_from_ext, p);
}

struct sag_estimate sag_est_free(const struct sag_est *e, const struct sag_est_params *p)
{
	return two_sided(&e->free_from_comp, &e->free_from_ext, p);
}

struct sag_estimate sag_est_riding(const struct sag_est *e, const struct sag_est_params *p)
{
	struct sag_estimate r = { 0 };

	if (e->ride.n == 0)
		return r;
	r.valid = true;
	r.sag_m = e->ride.mean_m;
	r.spread_m = sqrt(e->ride.var_m2);
	r.n = e->ride.n;
	r.confidence = count_spread_conf(p, r.n, r.spread_m);
	return r;
}

struct sag_estimate sag_est_rider(const struct sag_est *e, const struct sag_est_params *p)
{
	struct sag_estimate s = sag_est_rider_standstill(e, p), r = sag_est_riding(e, p), b;
	double w;

	if (!s.valid || !r.valid)
		return s.valid ? s : r;
	w = s.confidence + r.confidence;
	b = s;
	if (w > 0.0)
		b.sag_m = (s.confidence * s.sag_m + r.confidence * r.sag_m) / w;
	else
		b.sag_m = 0.5 * (s.sag_m + r.sag_m);
	b.spread_m = s.spread_m > r.spread_m ? s.spread_m : r.spread_m;
	b.n = s.n + r.n;
	b.confidence = s.confidence > r.confidence ? s.confidence : r.confidence;
	return b;
}

/* Guided procedure. */

const char *sag_proc_resp_name(enum sag_proc_resp r)
{
	switch (r) {
	case SAG_RESP_IDLE:
		return "idle";
	case SAG_RESP_DO_L1:
		return "L1: rider off, wheels off the ground, then confirm";
	case SAG_RESP_DO_L2:
		return "L2: rider on, push down and release, then confirm";
	case SAG_RESP_DO_L3:
		return "L3: rider on, lift and release, then confirm";
	case SAG_RESP_DONE:
		return "done";
	case SAG_RESP_ABORT_MOVING:
		return "aborted: vehicle moved";
	case SAG_RESP_ABORT_CANCELLED:
		return "aborted: cancelled";
	case SAG_RESP_ABORT_TIMEOUT:
		return "aborted: step not confirmed in time";
	case SAG_RESP_REJECT_MOVING:
		return "refused: not at standstill";
	case SAG_RESP_NOT_SETTLED:
		return "refused: suspension not settled, confirm again";
	case SAG_RESP_BAD_REQUEST:
		return "refused: request not valid now";
	case SAG_RESP_BAD_RESULT:
		return "failed: L2/L3 not compressed from L1";
	}
	return "?";
}

struct sag_proc_params sag_proc_params_default(void)
{
	struct sag_proc_params p = {
		.standstill_kph = 1.0,
		.settle_speed_m_per_s = 0.005,
		.settle_us = 500000,
		.step_timeout_us = 120000000,
	};
	return p;
}

void sag_proc_init(struct sag_proc *pr)
{
	memset(pr, 0, sizeof(*pr));
	pr->state = SAG_PROC_IDLE;
	pr->resp = SAG_RESP_IDLE;
}

static bool proc_running(const struct sag_proc *pr)
{
	return pr->state == SAG_PROC_L1 || pr->state == SAG_PROC_L2 || pr->state == SAG_PROC_L3;
}

static void proc_abort(struct sag_proc *pr, enum sag_proc_resp why)
{
	pr->state = SAG_PROC_ABORTED;
	pr->resp = why;
}

bool sag_proc_feed(struct sag_proc *pr, const struct sag_proc_params *p, uint64_t t_us,
		   const double travel_m[SAG_AXLES], const double velocity_m_per_s[SAG_AXLES],
		   double speed_kph)
{
	enum sag_proc_resp before = pr->resp;
	bool still = true;
	int i;

	for (i = 0; i < SAG_AXLES; i++)
		if (!isfinite(travel_m[i]) ||
		    !(fabs(velocity_m_per_s[i]) < p->settle_speed_m_per_s))
			still = false;
	if (still && !pr->still) {
		pr->still_since_us = t_us;
		pr->still_n = 0;
		for (i = 0; i < SAG_AXLES; i++)
			pr->still_sum_m[i] = 0.0;
	}
	pr->still = still;
	if (still) {
		for (i = 0; i < SAG_AXLES; i++)
			pr->still_sum_m[i] += travel_m[i];
		pr->still_n++;
	}
	if (proc_running(pr)) {
		if (!(speed_kph <= p->standstill_kph))
			proc_abort(pr, SAG_RESP_ABORT_MOVING);
		else if (t_us - pr->step_since_us > p->step_timeout_us)
			proc_abort(pr, SAG_RESP_ABORT_TIMEOUT);
	}
	return pr->resp != before;
}

static enum sag_proc_resp proc_finish(struct sag_proc *pr)
{
	struct sag_proc_result *r = &pr->result;
	int i;

	for (i = 0; i < SAG_AXLES; i++) {
		r->sag_m[i] = 0.5 * (r->l2_travel_m[i] + r->l3_travel_m[i]) - r->l1_travel_m[i];
		r->hysteresis_m[i] = r->l2_travel_m[i] - r->l3_travel_m[i];
		if (!(r->sag_m[i] > 0.0)) {
			proc_abort(pr, SAG_RESP_BAD_RESULT);
			return pr->resp;
		}
	}
	pr->state = SAG_PROC_DONE;
	pr->resp = SAG_RESP_DONE;
	return pr->resp;
}

static enum sag_proc_resp proc_confirm(struct sag_proc *pr, const struct sag_proc_params *p,
				       uint64_t t_us)
{
	double *dst;
	int i;

	if (!pr->still || pr->still_n == 0 || t_us - pr->still_since_us < p->settle_us)
		return SAG_RESP_NOT_SETTLED;
	dst = pr->state == SAG_PROC_L1	 ? pr->result.l1_travel_m
	      : pr->state == SAG_PROC_L2 ? pr->result.l2_travel_m
					 : pr->result.l3_travel_m;
	for (i = 0; i < SAG_AXLES; i++)
		dst[i] = pr->still_sum_m[i] / pr->still_n;
	pr->step_since_us = t_us;
	switch (pr->state) {
	case SAG_PROC_L1:
		pr->state = SAG_PROC_L2;
		pr->resp = SAG_RESP_DO_L2;
		return pr->resp;
	case SAG_PROC_L2:
		pr->state = SAG_PROC_L3;
		pr->resp = SAG_RESP_DO_L3;
		return pr->resp;
	case SAG_PROC_L3:
		return proc_finish(pr);
	case SAG_PROC_IDLE:
	case SAG_PROC_DONE:
	case SAG_PROC_ABORTED:
		break;
	}
	return SAG_RESP_BAD_REQUEST;
}

enum sag_proc_resp sag_proc_request(struct sag_proc *pr, const struct sag_proc_params *p,
				    uint64_t t_us, enum sag_proc_req req, double speed_kph)
{
	bool standstill = speed_kph <= p->standstill_kph;

	switch (req) {
	case SAG_REQ_NONE:
	case SAG_REQ_STATUS:
		return pr->resp;
	case SAG_REQ_START:
		if (!standstill)
			return SAG_RESP_REJECT_MOVING;
		memset(&pr->result, 0, sizeof(pr->result));
		pr->state = SAG_PROC_L1;
		pr->resp = SAG_RESP_DO_L1;
		pr->step_since_us = t_us;
		return pr->resp;
	case SAG_REQ_CANCEL:
		if (!proc_running(pr))
			return SAG_RESP_BAD_REQUEST;
		proc_abort(pr, SAG_RESP_ABORT_CANCELLED);
		return pr->resp;
	case SAG_REQ_CONFIRM:
		if (!proc_running(pr))
			return SAG_RESP_BAD_REQUEST;
		if (!standstill) {
			proc_abort(pr, SAG_RESP_ABORT_MOVING);
			return pr->resp;
		}
		return proc_confirm(pr, p, t_us);
	}
	return SAG_RESP_BAD_REQUEST;
}
