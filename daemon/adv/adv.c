/* SPDX-License-Identifier: MIT */
/*
 * The advisory facade (see adv.h): wiring of sag estimators, diagnostics and the guided
 * procedure; the report, its text, and the portable state serialisation.
 * Pure: no I/O, no clock, no logging, no allocation.
 */
#include "adv/adv.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "adv/adv_text.h"
#include "util/strbuf.h"

static const char *const axle_names[ADV_AXLES] = { "front", "rear" };

static struct sag_setup default_setup(double rate_n_per_m, double lr, double travel_m,
				      const double *springs, uint32_t n)
{
	struct sag_setup s = {
		.model = { .kind = SPRING_KIND_COIL,
			   .coil = { rate_n_per_m, 0.002 },
			   .lr = { .kind = SPRING_LR_CONST, .ratio = lr },
			   .wheel_travel_m = travel_m },
		.adj = { .min = 0.0, .max = 0.010, .per_turn_m = 0.001 },
		.n_springs = n,
	};
	uint32_t i;

	for (i = 0; i < n && i < SAG_SPRINGS_MAX; i++)
		s.spring_rates_n_per_m[i] = springs[i];
	return s;
}

struct adv_params adv_params_default(void)
{
	static const double front[] = { 15e3, 20e3, 25e3, 30e3 };
	static const double rear[] = { 50e3, 60e3, 70e3, 80e3, 90e3 };
	struct adv_params p = {
		.setup = { default_setup(20e3, 1.0, 0.080, front, 4),
			   default_setup(70e3, 2.0, 0.100, rear, 5) },
		.targets = sag_targets_default(),
		.style = SAG_STYLE_STREET,
		.est = sag_est_params_default(),
		.proc = sag_proc_params_default(),
		.diag = diag_params_default(),
		.min_confidence = 0.5,
		.stiction_max_mm = 5.0,
	};
	return p;
}

/* diag parameters as adv uses them: travels and the front rate from the models. */
static struct diag_params effective_diag(const struct adv_params *p)
{
	struct diag_params d = p->diag;
	const struct spring_model *front = &p->setup[0].model;
	struct sag_band b = p->targets.rider_pct[(unsigned)p->style < SAG_STYLES ? p->style : 0];
	int i;

	for (i = 0; i < ADV_AXLES; i++)
		d.wheel_travel_m[i] = p->setup[i].model.wheel_travel_m;
	d.front_wheel_rate_n_per_m =
		spring_rate_n_per_m(front, 0.5 * (b.lo + b.hi) / 100.0 * front->wheel_travel_m);
	return d;
}

static int prefixed(char *msg, size_t len, const char *prefix, int err)
{
	char tmp[160];
	struct strbuf t;

	if (!err || !msg || len == 0)
		return err;
	memcpy(tmp, msg, sizeof(tmp) - 1 < len ? sizeof(tmp) - 1 : len);
	tmp[sizeof(tmp) - 1] = '\0';
	strbuf_init(&t, msg, len);
	strbuf_str(&t, prefix);
	strbuf_str(&t, tmp);
	return err;
}

int adv_params_check(const struct adv_params *p, char *msg, size_t msg_len)
{
	struct diag_params d;
	struct strbuf t;
	int i, err;

	if (msg && msg_len)
		msg[0] = '\0';
	for (i = 0; i < ADV_AXLES; i++) {
		err = sag_setup_check(&p->setup[i], msg, msg_len);
		if (err)
			return prefixed(msg, msg_len, i == 0 ? "front." : "rear.", err);
	}
	err = sag_targets_check(&p->targets, msg, msg_len);
	if (err)
		return prefixed(msg, msg_len, "targets.", err);
	if ((unsigned)p->style >= SAG_STYLES) {
		strbuf_init(&t, msg, msg_len);
		strbuf_str(&t, "style: ");
		strbuf_int(&t, (long long)p->style);
		strbuf_str(&t, " is not a riding style");
		return -EINVAL;
	}
	err = sag_est_params_check(&p->est, msg, msg_len);
	if (err)
		return prefixed(msg, msg_len, "est.", err);
	if (!(p->proc.standstill_kph > 0.0 && p->proc.standstill_kph <= 10.0) ||
	    !(p->proc.settle_speed_m_per_s > 0.0 && p->proc.settle_speed_m_per_s <= 1.0) ||
	    p->proc.settle_us < 10000 || p->proc.step_timeout_us <= p->proc.settle_us) {
		strbuf_init(&t, msg, msg_len);
		strbuf_str(&t, "proc: standstill_kph 0..10, settle_speed_m_per_s 0..1, settle_us "
			       ">= 10000 and step_timeout_us > settle_us required");
		return -EINVAL;
	}
	d = effective_diag(p);
	err = diag_params_check(&d, msg, msg_len);
	if (err)
		return prefixed(msg, msg_len, "diag.", err);
	if (!(p->min_confidence >= 0.0 && p->min_confidence <= 1.0)) {
		strbuf_init(&t, msg, msg_len);
		strbuf_str(&t, "min_confidence: ");
		strbuf_num_g(&t, p->min_confidence);
		strbuf_str(&t, " must be 0..1");
		return -EINVAL;
	}
	if (!(p->stiction_max_mm > 0.0 && p->stiction_max_mm <= 50.0)) {
		strbuf_init(&t, msg, msg_len);
		strbuf_str(&t, "stiction_max_mm: ");
		strbuf_num_g(&t, p->stiction_max_mm);
		strbuf_str(&t, " must be > 0 and <= 50");
		return -EINVAL;
	}
	return 0;
}

int adv_init(struct adv_state *st, const struct adv_params *p)
{
	int i;

	if (adv_params_check(p, NULL, 0))
		return -EINVAL;
	memset(st, 0, sizeof(*st));
	st->p = *p;
	st->p.diag = effective_diag(p);
	for (i = 0; i < ADV_AXLES; i++)
		sag_est_init(&st->est[i], p->setup[i].model.wheel_travel_m);
	sag_proc_init(&st->proc);
	diag_init(&st->diag);
	return 0;
}

int adv_set_params(struct adv_state *st, const struct adv_params *p)
{
	int i;

	if (adv_params_check(p, NULL, 0))
		return -EINVAL;
	for (i = 0; i < ADV_AXLES; i++)
		if (p->setup[i].model.wheel_travel_m != st->p.setup[i].model.wheel_travel_m)
			return adv_init(st, p) == 0 ? 1 : -EINVAL;
	st->p = *p;
	st->p.diag = effective_diag(p);
	for (i = 0; i < ADV_AXLES; i++)
		sag_est_break(&st->est[i]);
	diag_break(&st->diag);
	return 0;
}

/*
 * Bounds of a plausible conditioned sample; anything outside is treated as invalid (travel,
 * velocity) or unknown (speed, oil temperature), or as no deceleration, so that nothing absurd
 * is learned and saved.
 */
#define SPEED_MAX_KPH	   300.0
#define DECEL_MAX_M_PER_S2 50.0
#define VEL_MAX_M_PER_S	   20.0
#define OIL_MIN_C	   -60.0
#define OIL_MAX_C	   250.0

static bool plausible(double v, double lo, double hi)
{
	return isfinite(v) && v >= lo && v <= hi;
}

bool adv_feed(struct adv_state *st, const struct adv_sample *s)
{
	struct diag_input in;
	double x[ADV_AXLES], v[ADV_AXLES];
	int i;

	in.t_us = s->t_us;
	in.speed_kph = plausible(s->speed_kph, 0.0, SPEED_MAX_KPH) ? s->speed_kph : NAN;
	in.brake = s->brake;
	in.decel_m_per_s2 = plausible(s->decel_m_per_s2, -DECEL_MAX_M_PER_S2, DECEL_MAX_M_PER_S2)
				    ? s->decel_m_per_s2
				    : 0.0;
	for (i = 0; i < ADV_AXLES; i++) {
		double travel = st->p.setup[i].model.wheel_travel_m;
		bool ok = s->valid[i] &&
			  plausible(s->travel_mm[i] / 1000.0, -0.5 * travel, 1.5 * travel) &&
			  plausible(s->velocity_mm_per_s[i] / 1000.0, -VEL_MAX_M_PER_S,
				    VEL_MAX_M_PER_S);

		x[i] = ok ? s->travel_mm[i] / 1000.0 : NAN;
		v[i] = ok ? s->velocity_mm_per_s[i] / 1000.0 : NAN;
		in.travel_m[i] = x[i];
		in.velocity_m_per_s[i] = v[i];
		in.valid[i] = ok;
		in.oil_c[i] = plausible(s->oil_c[i], OIL_MIN_C, OIL_MAX_C) ? s->oil_c[i] : NAN;
		if (ok)
			sag_est_feed(&st->est[i], &st->p.est, s->t_us, x[i], v[i], s->speed_kph,
				     s->brake, s->decel_m_per_s2);
		else
			sag_est_break(&st->est[i]);
	}
	diag_feed(&st->diag, &st->p.diag, &in);
	st->last_speed_kph = s->speed_kph;
	st->have_sample = true;
	st->last_us = s->t_us;
	return sag_proc_feed(&st->proc, &st->p.proc, s->t_us, x, v, s->speed_kph);
}

enum sag_proc_resp adv_service_request(struct adv_state *st, uint64_t t_us, enum sag_proc_req req)
{
	double speed = st->have_sample ? st->last_speed_kph : INFINITY;

	return sag_proc_request(&st->proc, &st->p.proc, t_us, req, speed);
}

int adv_set_style(struct adv_state *st, enum sag_style style)
{
	if ((unsigned)style >= SAG_STYLES)
		return -EINVAL;
	st->p.style = style;
	st->p.diag = effective_diag(&st->p);
	return 0;
}

void adv_reset_sag(struct adv_state *st)
{
	int i;

	for (i = 0; i < ADV_AXLES; i++)
		sag_est_init(&st->est[i], st->p.setup[i].model.wheel_travel_m);
}

void adv_reset_diag(struct adv_state *st)
{
	diag_init(&st->diag);
}

/* Report. */

static struct adv_finding *push(struct adv_report *r, enum adv_code code, unsigned axle,
				double value, double limit)
{
	const struct adv_code_info *info = adv_code_info(code);
	struct adv_finding *f;

	r->n_fired++;
	if (r->n_findings >= ADV_FINDINGS_MAX)
		return NULL;
	f = &r->findings[r->n_findings++];
	memset(f, 0, sizeof(*f));
	f->code = code;
	f->axle = (uint8_t)axle;
	f->value = value;
	f->limit = limit;
	f->aux[0] = f->aux[1] = f->aux[2] = NAN;
	f->knob = info->knob;
	f->clicks = info->clicks;
	return f;
}

const struct adv_adj_disp *adv_adj_disp(enum spring_adj_unit u)
{
	static const struct adv_adj_disp preload = { "mm", "mm", "preload", 1e3 };
	static const struct adv_adj_disp pressure = { "kPa", "kpa", "pressure", 1e-3 };
	static const struct adv_adj_disp hyd = { "kN", "kn", "hydraulic preload", 1e-3 };
	static const struct adv_adj_disp unknown = { "", "", "", NAN };

	switch (u) {
	case SPRING_ADJ_PRELOAD_M:
		return &preload;
	case SPRING_ADJ_PRESSURE_PA:
		return &pressure;
	case SPRING_ADJ_HYD_PRELOAD_N:
		return &hyd;
	}
	return &unknown;
}

static void sag_findings(struct adv_report *r, const struct adv_params *p, unsigned i,
			 const struct sag_advice *a)
{
	struct adv_finding *f = NULL;
	double lim;

	switch (a->verdict) {
	case SAG_VERDICT_IN_BAND:
		break;
	case SAG_VERDICT_ADD_PRELOAD:
	case SAG_VERDICT_REDUCE_PRELOAD:
		f = push(r,
			 a->verdict == SAG_VERDICT_ADD_PRELOAD ? ADV_CODE_SAG_ADD_PRELOAD
							       : ADV_CODE_SAG_REDUCE_PRELOAD,
			 i, a->sag_pct,
			 a->verdict == SAG_VERDICT_ADD_PRELOAD ? a->band_pct.hi : a->band_pct.lo);
		if (f) {
			f->aux[0] = a->target_pct;
			f->aux[1] = a->adj_delta * adv_adj_disp(a->adj_unit)->scale;
			f->aux[2] = a->adj_unit == SPRING_ADJ_PRELOAD_M && a->turns != 0.0
					    ? a->turns
					    : NAN;
			f->adj_unit = (uint8_t)a->adj_unit;
		}
		break;
	case SAG_VERDICT_SPRING_TOO_SOFT:
	case SAG_VERDICT_SPRING_TOO_STIFF:
		if (a->verdict == SAG_VERDICT_SPRING_TOO_SOFT)
			lim = a->sag_pct > p->targets.swap_hi_pct ? p->targets.swap_hi_pct
								  : a->band_pct.hi;
		else
			lim = a->sag_pct < p->targets.swap_lo_pct ? p->targets.swap_lo_pct
								  : a->band_pct.lo;
		f = push(r,
			 a->verdict == SAG_VERDICT_SPRING_TOO_SOFT ? ADV_CODE_SAG_STIFFER_SPRING
								   : ADV_CODE_SAG_SOFTER_SPRING,
			 i, a->sag_pct, lim);
		if (f) {
			f->aux[0] = a->target_pct;
			f->aux[1] = a->rate_needed_n_per_m / 1000.0;
			f->aux[2] = a->nearest_rate_n_per_m > 0.0 ? a->nearest_rate_n_per_m / 1000.0
								  : NAN;
		}
		break;
	case SAG_VERDICT_OUT_OF_RANGE:
		f = push(r, ADV_CODE_SAG_OUT_OF_RANGE, i, a->sag_pct, a->target_pct);
		if (f) {
			f->aux[0] = a->target_pct;
			f->aux[1] = a->adj_new * adv_adj_disp(a->adj_unit)->scale;
			f->adj_unit = (uint8_t)a->adj_unit;
		}
		break;
	}
	if (a->ride_freq_hz > 0.0 && !a->freq_in_band) {
		bool low = a->ride_freq_hz < p->targets.ride_freq_hz.lo;

		f = push(r, low ? ADV_CODE_RIDE_FREQ_LOW : ADV_CODE_RIDE_FREQ_HIGH, i,
			 a->ride_freq_hz,
			 low ? p->targets.ride_freq_hz.lo : p->targets.ride_freq_hz.hi);
		if (f)
			f->aux[0] = a->mass_kg;
	}
}

static void axle_report(const struct adv_state *st, struct adv_report *r, unsigned i)
{
	const struct adv_params *p = &st->p;
	double travel = p->setup[i].model.wheel_travel_m;
	struct adv_finding *f;

	r->rider[i] = sag_est_rider(&st->est[i], &p->est);
	r->free[i] = sag_est_free(&st->est[i], &p->est);
	if (r->rider[i].valid && r->rider[i].confidence >= p->min_confidence &&
	    sag_advise(&p->setup[i], &p->targets, p->style, r->rider[i].sag_m, &r->advice[i]) ==
		    0) {
		r->have_advice[i] = true;
		sag_findings(r, p, i, &r->advice[i]);
	}
	if (r->rider[i].valid && r->rider[i].hysteresis_m * 1000.0 > p->stiction_max_mm) {
		f = push(r, ADV_CODE_STICTION, i, r->rider[i].hysteresis_m * 1000.0,
			 p->stiction_max_mm);
		if (f)
			f->aux[0] = r->rider[i].n;
	}
	if (r->free[i].valid && r->free[i].confidence >= p->min_confidence) {
		double pct = 100.0 * r->free[i].sag_m / travel;

		if (pct < p->targets.free_pct.lo)
			push(r, ADV_CODE_FREE_SAG_LOW, i, pct, p->targets.free_pct.lo);
		else if (pct > p->targets.free_pct.hi)
			push(r, ADV_CODE_FREE_SAG_HIGH, i, pct, p->targets.free_pct.hi);
	}
	r->travel_max_pct[i] = 100.0 * st->diag.axle[i].travel_max_m / travel;
	r->travel_p95_pct[i] =
		100.0 * diag_travel_quantile_m(&st->diag, &p->diag, i, 0.95) / travel;
	r->bottom_outs[i] = st->diag.axle[i].bottom_outs;
	r->top_outs[i] = st->diag.axle[i].top_outs;
	if (st->proc.state == SAG_PROC_DONE) {
		double sag = st->proc.result.sag_m[i];

		r->have_proc_advice[i] = sag_advise(&p->setup[i], &p->targets, p->style, sag,
						    &r->proc_advice[i]) == 0;
	}
}

void adv_report(const struct adv_state *st, struct adv_report *ret)
{
	struct adv_finding diag_f[ADV_FINDINGS_MAX];
	size_t n, k;
	unsigned i;

	memset(ret, 0, sizeof(*ret));
	n = diag_findings(&st->diag, &st->p.diag, diag_f, ADV_FINDINGS_MAX);
	for (k = 0; k < n && k < ADV_FINDINGS_MAX; k++)
		ret->findings[k] = diag_f[k];
	ret->n_findings = k;
	ret->n_fired = n;
	for (i = 0; i < ADV_AXLES; i++)
		axle_report(st, ret, i);
	ret->proc_state = st->proc.state;
	ret->proc_resp = st->proc.resp;
	ret->proc_result = st->proc.result;
	ret->distance_km = st->diag.distance_m / 1000.0;
	for (i = 0; i < ADV_AXLES; i++)
		ret->wheel_travel_m[i] = st->p.setup[i].model.wheel_travel_m;
}

/* Text. */

static void num_unit(struct strbuf *t, double v, int dec, const char *unit)
{
	strbuf_num(t, v, dec);
	strbuf_str(t, unit);
}

/* " mm", " kPa", " kN": the unit of a finding's adjuster value; nothing when unknown. */
static void adj_unit_text(struct strbuf *t, uint8_t adj_unit)
{
	const char *unit = adv_adj_disp((enum spring_adj_unit)adj_unit)->unit;

	if (*unit) {
		strbuf_chr(t, ' ');
		strbuf_str(t, unit);
	}
}

/* "value unit rule limit unit" */
static void compare(struct strbuf *t, const struct adv_finding *f, int dec, const char *unit)
{
	num_unit(t, f->value, dec, unit);
	strbuf_chr(t, ' ');
	strbuf_str(t, adv_code_info(f->code)->rule);
	strbuf_chr(t, ' ');
	num_unit(t, f->limit, dec, unit);
}

static void signed_num(struct strbuf *t, double v, int dec)
{
	if (v >= 0.0)
		strbuf_chr(t, '+');
	strbuf_num(t, v, dec);
}

static void finding_body(struct strbuf *t, const struct adv_finding *f)
{
	switch (f->code) {
	case ADV_CODE_BOTTOM_OUT:
	case ADV_CODE_TOP_OUT:
		compare(t, f, 2, " /km");
		strbuf_str(t, " (");
		strbuf_int(t, (long long)f->aux[0]);
		strbuf_str(t, " in ");
		num_unit(t, f->aux[1], 1, " km");
		if (f->code == ADV_CODE_BOTTOM_OUT) {
			strbuf_str(t, ", max ");
			num_unit(t, f->aux[2], 1, " %");
		}
		strbuf_chr(t, ')');
		return;
	case ADV_CODE_TRAVEL_UNUSED:
		strbuf_str(t, "max ");
		compare(t, f, 1, " %");
		strbuf_str(t, " (95th percentile ");
		num_unit(t, f->aux[0], 0, " %");
		strbuf_str(t, ", ");
		num_unit(t, f->aux[1], 1, " km)");
		return;
	case ADV_CODE_PACKING:
		strbuf_str(t, "sank ");
		compare(t, f, 1, " mm");
		strbuf_str(t, " over a series of hits (");
		strbuf_int(t, (long long)f->aux[0]);
		strbuf_str(t, " series)");
		return;
	case ADV_CODE_BRAKE_DIVE:
		compare(t, f, 0, " % of predicted");
		strbuf_str(t, " (last ");
		num_unit(t, f->aux[0], 1, " mm, predicted ");
		num_unit(t, f->aux[1], 2, " mm, ");
		strbuf_int(t, (long long)f->aux[2]);
		strbuf_str(t, " stops)");
		return;
	case ADV_CODE_FADE:
		strbuf_str(t, "oil ");
		num_unit(t, f->aux[0], 0, " C leaves viscosity ");
		compare(t, f, 0, " %");
		strbuf_str(t, " of its value at ");
		num_unit(t, f->aux[1], 0, " C");
		return;
	case ADV_CODE_REBOUND_FAST:
	case ADV_CODE_REBOUND_SLOW:
		strbuf_str(t, "damping ratio ");
		compare(t, f, 2, "");
		strbuf_str(t, " after a bounce (first overshoot ");
		num_unit(t, f->aux[0], 0, " %, settled in ");
		num_unit(t, f->aux[1], 1, " s, ");
		strbuf_int(t, (long long)f->aux[2]);
		strbuf_str(t, " bounces)");
		return;
	case ADV_CODE_WALLOW:
		strbuf_str(t, "median travel ");
		compare(t, f, 0, " %");
		strbuf_str(t, " with ");
		num_unit(t, f->aux[0], 0, " % of compression at low speed (95th percentile ");
		num_unit(t, f->aux[1], 0, " %, ");
		num_unit(t, f->aux[2], 1, " km)");
		return;
	case ADV_CODE_HARSH:
		strbuf_str(t, "fast compression / fast rebound ");
		compare(t, f, 2, "");
		strbuf_str(t, " (");
		strbuf_int(t, (long long)f->aux[0]);
		strbuf_str(t, " / ");
		strbuf_int(t, (long long)f->aux[1]);
		strbuf_str(t, " samples at 0.5 m/s or more, ");
		num_unit(t, f->aux[2], 1, " km)");
		return;
	case ADV_CODE_STICTION:
		strbuf_str(t, "sag hysteresis ");
		compare(t, f, 1, " mm");
		return;
	case ADV_CODE_SAG_ADD_PRELOAD:
	case ADV_CODE_SAG_REDUCE_PRELOAD:
		strbuf_str(t, "sag ");
		compare(t, f, 1, " %");
		strbuf_str(t, "; to ");
		num_unit(t, f->aux[0], 1, " %: ");
		strbuf_str(t, f->adj_unit == SPRING_ADJ_PRESSURE_PA ? "pressure " : "preload ");
		signed_num(t, f->aux[1], 2);
		adj_unit_text(t, f->adj_unit);
		if (isfinite(f->aux[2])) {
			strbuf_str(t, " (");
			signed_num(t, f->aux[2], 1);
			strbuf_str(t, " turns)");
		}
		return;
	case ADV_CODE_SAG_STIFFER_SPRING:
	case ADV_CODE_SAG_SOFTER_SPRING:
		strbuf_str(t, "sag ");
		compare(t, f, 1, " %");
		strbuf_str(t, "; to ");
		num_unit(t, f->aux[0], 1, " % needs ");
		if (!isfinite(f->aux[1])) {
			strbuf_str(t, "a rate beyond 1/64..64 times the present spring");
			return;
		}
		num_unit(t, f->aux[1], 1, " N/mm");
		if (isfinite(f->aux[2])) {
			strbuf_str(t, ", nearest available ");
			num_unit(t, f->aux[2], 1, " N/mm");
		}
		return;
	case ADV_CODE_SAG_OUT_OF_RANGE:
		strbuf_str(t, "sag ");
		num_unit(t, f->value, 1, " %");
		strbuf_str(t, "; to ");
		num_unit(t, f->aux[0], 1, " % needs ");
		strbuf_num(t, f->aux[1], 1);
		adj_unit_text(t, f->adj_unit);
		return;
	case ADV_CODE_FREE_SAG_LOW:
	case ADV_CODE_FREE_SAG_HIGH:
		strbuf_str(t, "free sag ");
		compare(t, f, 1, " %");
		return;
	case ADV_CODE_RIDE_FREQ_LOW:
	case ADV_CODE_RIDE_FREQ_HIGH:
		compare(t, f, 2, " Hz");
		strbuf_str(t, " (sprung ");
		num_unit(t, f->aux[0], 1, " kg on this wheel)");
		return;
	case ADV_CODE_NONE:
		break;
	}
	num_unit(t, f->value, 2, "");
}

static void finding_line(struct strbuf *t, const struct adv_finding *f)
{
	const struct adv_code_info *info = adv_code_info(f->code);

	strbuf_str(t, f->axle < ADV_AXLES ? axle_names[f->axle] : "?");
	strbuf_chr(t, ' ');
	strbuf_str(t, info->name);
	strbuf_str(t, " [");
	strbuf_int(t, (long long)f->code);
	strbuf_str(t, "]: ");
	finding_body(t, f);
	strbuf_str(t, " -> ");
	strbuf_str(t, info->advice);
}

size_t adv_finding_text(const struct adv_finding *f, char *buf, size_t len)
{
	struct strbuf t;

	strbuf_init(&t, buf, len);
	finding_line(&t, f);
	return strbuf_len(&t);
}

static void sag_line(struct strbuf *t, const struct adv_report *r, unsigned i)
{
	const struct sag_estimate *e = &r->rider[i];

	strbuf_str(t, axle_names[i]);
	if (!e->valid) {
		strbuf_str(t, " sag: not measured yet");
		return;
	}
	strbuf_str(t, " sag: ");
	num_unit(t, e->sag_m * 1000.0, 1, " mm");
	if (r->have_advice[i]) {
		strbuf_str(t, " = ");
		num_unit(t, r->advice[i].sag_pct, 1, " % (band ");
		strbuf_num(t, r->advice[i].band_pct.lo, 0);
		strbuf_chr(t, '-');
		num_unit(t, r->advice[i].band_pct.hi, 0, " %), ");
		strbuf_str(t, sag_verdict_name(r->advice[i].verdict));
		strbuf_str(t, "; load ");
		num_unit(t, r->advice[i].load_n, 0, " N, ride ");
		num_unit(t, r->advice[i].ride_freq_hz, 2, " Hz");
	}
	strbuf_str(t, "; confidence ");
	num_unit(t, 100.0 * e->confidence, 0, " % from ");
	strbuf_int(t, e->n);
	strbuf_str(t, " values, spread ");
	num_unit(t, e->spread_m * 1000.0, 1, " mm");
}

size_t adv_report_text(const struct adv_report *r, char *buf, size_t len)
{
	struct strbuf t;
	size_t k;
	unsigned i;

	strbuf_init(&t, buf, len);
	for (i = 0; i < ADV_AXLES; i++) {
		sag_line(&t, r, i);
		strbuf_chr(&t, '\n');
	}
	for (i = 0; i < ADV_AXLES; i++) {
		strbuf_str(&t, axle_names[i]);
		strbuf_str(&t, " travel: max ");
		num_unit(&t, r->travel_max_pct[i], 1, " %, 95th percentile ");
		num_unit(&t, r->travel_p95_pct[i], 0, " %, ");
		strbuf_int(&t, r->bottom_outs[i]);
		strbuf_str(&t, " bottom-outs, ");
		strbuf_int(&t, r->top_outs[i]);
		strbuf_str(&t, " top-outs in ");
		num_unit(&t, r->distance_km, 2, " km\n");
	}
	if (r->proc_state != SAG_PROC_IDLE) {
		strbuf_str(&t, "sag procedure: ");
		strbuf_str(&t, sag_proc_resp_name(r->proc_resp));
		if (r->proc_state == SAG_PROC_DONE) {
			for (i = 0; i < ADV_AXLES; i++) {
				strbuf_str(&t, i == 0 ? ", front " : ", rear ");
				num_unit(&t, r->proc_result.sag_m[i] * 1000.0, 1, " mm");
				if (r->have_proc_advice[i]) {
					strbuf_str(&t, " = ");
					num_unit(&t, r->proc_advice[i].sag_pct, 1, " % ");
					strbuf_str(&t, sag_verdict_name(r->proc_advice[i].verdict));
				}
			}
		}
		strbuf_chr(&t, '\n');
	}
	for (k = 0; k < r->n_findings; k++) {
		finding_line(&t, &r->findings[k]);
		strbuf_chr(&t, '\n');
	}
	if (r->n_fired > r->n_findings) {
		strbuf_int(&t, (long long)(r->n_fired - r->n_findings));
		strbuf_str(&t, " more findings not shown\n");
	}
	return strbuf_len(&t);
}

size_t adv_status_text(const struct adv_report *r, char *buf, size_t len)
{
	struct strbuf t;
	size_t k;
	unsigned i;

	strbuf_init(&t, buf, len);
	strbuf_str(&t, "sag");
	for (i = 0; i < ADV_AXLES; i++) {
		strbuf_str(&t, i == 0 ? " F " : " R ");
		if (r->have_advice[i])
			num_unit(&t, r->advice[i].sag_pct, 1, "%");
		else
			strbuf_chr(&t, '-');
	}
	strbuf_str(&t, "; ");
	strbuf_int(&t, (long long)r->n_fired);
	strbuf_str(&t, r->n_fired == 1 ? " finding" : " findings");
	for (k = 0; k < r->n_findings && k < 4; k++) {
		strbuf_str(&t, k == 0 ? ": " : ", ");
		strbuf_str(&t, r->findings[k].axle == 0 ? "F " : "R ");
		strbuf_str(&t, adv_code_info(r->findings[k].code)->name);
	}
	if (r->n_fired > 4)
		strbuf_str(&t, ", ...");
	return strbuf_len(&t);
}

/* Serialisation. */

#define SER_MAGIC	 "SUSA"
#define SER_HEADER_BYTES 10u
#define SER_STAT_BYTES	 20u
#define SER_STATS	 5u
#define SER_DIAG_BYTES                                                                             \
	((DIAG_TRAVEL_BINS + 2u * DIAG_VEL_BINS) * 4u + 8u + 12u + 8u + 4u + 24u + 4u + 24u)
#define SER_AXLE_BYTES	  (8u + SER_STATS * SER_STAT_BYTES + SER_DIAG_BYTES)
#define SER_PAYLOAD_BYTES (ADV_AXLES * SER_AXLE_BYTES + 8u)
#define SER_TOTAL_BYTES	  (SER_HEADER_BYTES + SER_PAYLOAD_BYTES + 4u)

size_t adv_state_bytes(void)
{
	return SER_TOTAL_BYTES;
}

static uint32_t crc32_ieee(const uint8_t *p, size_t n)
{
	uint32_t c = 0xffffffffu;
	size_t i;
	int k;

	for (i = 0; i < n; i++) {
		c ^= p[i];
		for (k = 0; k < 8; k++)
			c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
	}
	return c ^ 0xffffffffu;
}

struct wr {
	uint8_t *p;
	size_t pos;
};

static void put_u16(struct wr *w, uint16_t v)
{
	w->p[w->pos++] = (uint8_t)(v & 0xffu);
	w->p[w->pos++] = (uint8_t)(v >> 8);
}

static void put_u32(struct wr *w, uint32_t v)
{
	int i;

	for (i = 0; i < 4; i++)
		w->p[w->pos++] = (uint8_t)((v >> (8 * i)) & 0xffu);
}

static void put_f64(struct wr *w, double d)
{
	uint64_t v;
	int i;

	memcpy(&v, &d, sizeof(v));
	for (i = 0; i < 8; i++)
		w->p[w->pos++] = (uint8_t)((v >> (8 * i)) & 0xffu);
}

static void put_stat(struct wr *w, const struct sag_stat *s)
{
	put_u32(w, s->n);
	put_f64(w, s->mean_m);
	put_f64(w, s->var_m2);
}

static void put_axle(struct wr *w, const struct adv_state *st, unsigned i)
{
	const struct sag_est *e = &st->est[i];
	const struct diag_axle *a = &st->diag.axle[i];
	int k;

	put_f64(w, st->p.setup[i].model.wheel_travel_m);
	put_stat(w, &e->rider_from_comp);
	put_stat(w, &e->rider_from_ext);
	put_stat(w, &e->free_from_comp);
	put_stat(w, &e->free_from_ext);
	put_stat(w, &e->ride);
	for (k = 0; k < DIAG_TRAVEL_BINS; k++)
		put_u32(w, a->travel_hist[k]);
	for (k = 0; k < DIAG_VEL_BINS; k++)
		put_u32(w, a->comp_hist[k]);
	for (k = 0; k < DIAG_VEL_BINS; k++)
		put_u32(w, a->reb_hist[k]);
	put_f64(w, a->travel_max_m);
	put_u32(w, a->bottom_outs);
	put_u32(w, a->top_outs);
	put_u32(w, a->packing_events);
	put_f64(w, a->packing_max_rise_m);
	put_u32(w, a->dive_events);
	put_f64(w, a->dive_ratio_sum);
	put_f64(w, a->dive_last_m);
	put_f64(w, a->dive_last_pred_m);
	put_u32(w, a->bounces);
	put_f64(w, a->bounce_zeta_sum);
	put_f64(w, a->bounce_os_sum);
	put_f64(w, a->bounce_settle_s_sum);
}

int adv_state_save(const struct adv_state *st, uint8_t *buf, size_t len)
{
	struct wr w = { buf, 0 };
	unsigned i;

	if (!buf || len < SER_TOTAL_BYTES)
		return -ENOSPC;
	memcpy(buf, SER_MAGIC, 4);
	w.pos = 4;
	put_u16(&w, ADV_STATE_VERSION);
	put_u32(&w, SER_PAYLOAD_BYTES);
	for (i = 0; i < ADV_AXLES; i++)
		put_axle(&w, st, i);
	put_f64(&w, st->diag.distance_m);
	put_u32(&w, crc32_ieee(buf, w.pos));
	return (int)w.pos;
}

struct rd {
	const uint8_t *p;
	size_t pos;
	bool bad;
};

static uint32_t get_u32(struct rd *r)
{
	uint32_t v = 0;
	int i;

	for (i = 0; i < 4; i++)
		v |= (uint32_t)r->p[r->pos++] << (8 * i);
	return v;
}

static double get_f64(struct rd *r)
{
	uint64_t v = 0;
	double d;
	int i;

	for (i = 0; i < 8; i++)
		v |= (uint64_t)r->p[r->pos++] << (8 * i);
	memcpy(&d, &v, sizeof(d));
	return d;
}

/* A finite value within [lo, hi], else mark the buffer bad. */
static double get_f64_in(struct rd *r, double lo, double hi)
{
	double d = get_f64(r);

	if (!(isfinite(d) && d >= lo && d <= hi))
		r->bad = true;
	return d;
}

static void get_stat(struct rd *r, struct sag_stat *s, uint32_t n_cap)
{
	s->n = get_u32(r);
	s->mean_m = get_f64_in(r, -1.0, 2.0);
	s->var_m2 = get_f64_in(r, 0.0, 4.0);
	/* A smaller cap in the new parameters: keep the values, cap the weight. */
	if (s->n > n_cap)
		s->n = n_cap;
}

static void get_axle(struct rd *r, struct sag_est *e, struct diag_axle *a, uint32_t n_cap)
{
	int k;

	get_stat(r, &e->rider_from_comp, n_cap);
	get_stat(r, &e->rider_from_ext, n_cap);
	get_stat(r, &e->free_from_comp, n_cap);
	get_stat(r, &e->free_from_ext, n_cap);
	get_stat(r, &e->ride, n_cap);
	for (k = 0; k < DIAG_TRAVEL_BINS; k++)
		a->travel_hist[k] = get_u32(r);
	for (k = 0; k < DIAG_VEL_BINS; k++)
		a->comp_hist[k] = get_u32(r);
	for (k = 0; k < DIAG_VEL_BINS; k++)
		a->reb_hist[k] = get_u32(r);
	a->travel_max_m = get_f64_in(r, 0.0, 2.0);
	a->bottom_outs = get_u32(r);
	a->top_outs = get_u32(r);
	a->packing_events = get_u32(r);
	a->packing_max_rise_m = get_f64_in(r, 0.0, 2.0);
	a->dive_events = get_u32(r);
	a->dive_ratio_sum = get_f64_in(r, 0.0, DBL_MAX);
	a->dive_last_m = get_f64_in(r, -2.0, 2.0);
	a->dive_last_pred_m = get_f64_in(r, 0.0, DBL_MAX);
	a->bounces = get_u32(r);
	a->bounce_zeta_sum = get_f64_in(r, 0.0, DBL_MAX);
	a->bounce_os_sum = get_f64_in(r, 0.0, DBL_MAX);
	a->bounce_settle_s_sum = get_f64_in(r, 0.0, DBL_MAX);
}

int adv_state_load(struct adv_state *st, const uint8_t *buf, size_t len)
{
	struct rd r = { buf, 0, false };
	struct sag_est est[ADV_AXLES];
	struct diag_state diag;
	uint32_t crc, payload;
	bool stale = false;
	unsigned i;

	if (!buf || len < SER_HEADER_BYTES || memcmp(buf, SER_MAGIC, 4) != 0)
		return -EINVAL;
	if ((uint16_t)(buf[4] | (buf[5] << 8)) != ADV_STATE_VERSION)
		return -EPROTO;
	r.pos = 6;
	payload = get_u32(&r);
	if (payload != SER_PAYLOAD_BYTES || len != SER_TOTAL_BYTES)
		return -EINVAL;
	r.pos = SER_TOTAL_BYTES - 4;
	crc = get_u32(&r);
	if (crc != crc32_ieee(buf, SER_TOTAL_BYTES - 4))
		return -EINVAL;
	r.pos = SER_HEADER_BYTES;
	diag = st->diag;
	for (i = 0; i < ADV_AXLES; i++) {
		double travel = get_f64(&r);

		est[i] = st->est[i];
		if (travel != st->p.setup[i].model.wheel_travel_m)
			stale = true;
		get_axle(&r, &est[i], &diag.axle[i], st->p.est.n_cap);
	}
	diag.distance_m = get_f64_in(&r, 0.0, 1e12);
	if (r.bad)
		return -EINVAL;
	if (stale)
		return -ESTALE;
	for (i = 0; i < ADV_AXLES; i++) {
		st->est[i] = est[i];
		sag_est_break(&st->est[i]);
	}
	st->diag = diag;
	diag_break(&st->diag);
	return 0;
}
