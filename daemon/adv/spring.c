/* SPDX-License-Identifier: MIT */
/*
 * Spring and linkage models (see spring.h): the shock-side force, rate and energy of each
 * spring kind, the leverage ratio and stroke integral, and their combination at the wheel.
 * Pure: no I/O, no clock, no logging, no allocation; does not know about advice or config.
 */
#include "adv/spring.h"

#include <errno.h>
#include <math.h>

#include "adv/adv_text.h"
#include "util/strbuf.h"

/* Shock side: force, rate and energy over coil or chamber, as a function of shock stroke. */
struct shock_point {
	double force_n;
	double rate_n_per_m;
	double energy_j; /* work from stroke 0 */
};

static double coil_energy_at(double rate, double c)
{
	return 0.5 * rate * c * c;
}

static void coil_eval(const struct spring_coil *c, double s, struct shock_point *p)
{
	double x = c->preload_m + s;

	p->force_n = c->rate_n_per_m * x;
	p->rate_n_per_m = c->rate_n_per_m;
	p->energy_j =
		coil_energy_at(c->rate_n_per_m, x) - coil_energy_at(c->rate_n_per_m, c->preload_m);
}

/* Dual-rate: energy integral from free length to compression c. */
static double dual_energy_at(const struct spring_dual *d, double c)
{
	double over;

	if (c <= d->knee_m)
		return 0.5 * d->rate1_n_per_m * c * c;
	over = c - d->knee_m;
	return 0.5 * d->rate1_n_per_m * d->knee_m * d->knee_m +
	       d->rate1_n_per_m * d->knee_m * over + 0.5 * d->rate2_n_per_m * over * over;
}

static void dual_eval(const struct spring_dual *d, double s, struct shock_point *p)
{
	double c = d->preload_m + s;

	if (c < d->knee_m) {
		p->force_n = d->rate1_n_per_m * c;
		p->rate_n_per_m = d->rate1_n_per_m;
	} else {
		p->force_n = d->rate1_n_per_m * d->knee_m + d->rate2_n_per_m * (c - d->knee_m);
		p->rate_n_per_m = d->rate2_n_per_m;
	}
	p->energy_j = dual_energy_at(d, c) - dual_energy_at(d, d->preload_m);
}

/* Index of the table segment holding x: the last i with x_tab[i] <= x, at most n - 2. */
static uint32_t segment_of(const double *x_tab, uint32_t n, double x)
{
	uint32_t i = 0;

	while (i + 2 < n && x >= x_tab[i + 1])
		i++;
	return i;
}

static double table_slope(const struct spring_table *t, uint32_t i)
{
	return (t->force_n[i + 1] - t->force_n[i]) / (t->defl_m[i + 1] - t->defl_m[i]);
}

/* Force table: force, slope and energy from free length at compression c (c >= 0). */
static void table_at(const struct spring_table *t, double c, double *ret_f, double *ret_k,
		     double *ret_e)
{
	uint32_t i, seg = segment_of(t->defl_m, t->n, c);
	double e = 0.0, k = table_slope(t, seg), dx = c - t->defl_m[seg];

	for (i = 0; i < seg; i++)
		e += 0.5 * (t->force_n[i] + t->force_n[i + 1]) * (t->defl_m[i + 1] - t->defl_m[i]);
	e += t->force_n[seg] * dx + 0.5 * k * dx * dx;
	*ret_f = t->force_n[seg] + k * dx;
	*ret_k = k;
	*ret_e = e;
}

static void table_eval(const struct spring_table *t, double s, struct shock_point *p)
{
	double f0, k0, e0;

	table_at(t, t->preload_m + s, &p->force_n, &p->rate_n_per_m, &p->energy_j);
	table_at(t, t->preload_m, &f0, &k0, &e0);
	p->energy_j -= e0;
}

static void air_eval(const struct spring_air *a, double s, struct shock_point *p)
{
	double p0 = a->pressure_pa + a->atmos_pa;
	double v = a->volume_m3 - a->area_m2 * s;
	double ratio, pabs, n = a->polytropic_n;

	/* Guard the singularity at zero volume; a checked model never gets near it. */
	if (v < a->volume_m3 * 1e-6)
		v = a->volume_m3 * 1e-6;
	ratio = a->volume_m3 / v;
	pabs = p0 * pow(ratio, n);
	p->force_n = (pabs - a->atmos_pa) * a->area_m2;
	p->rate_n_per_m = n * pabs * a->area_m2 * a->area_m2 / v;
	if (fabs(n - 1.0) < 1e-9)
		p->energy_j = p0 * a->volume_m3 * log(ratio);
	else
		p->energy_j = p0 * a->volume_m3 * (pow(ratio, n - 1.0) - 1.0) / (n - 1.0);
	p->energy_j -= a->atmos_pa * a->area_m2 * s;
}

static double hydro_series_rate(const struct spring_hydro *h)
{
	return spring_series_rate_n_per_m(h->coil_rate_n_per_m, h->gas_rate_n_per_m);
}

/* Stroke of the regressive knee: where the coil force reaches the hydraulic preload. */
static double hydro_knee_m(const struct spring_hydro *h)
{
	double f0 = h->coil_rate_n_per_m * h->coil_preload_m;

	return (h->hyd_preload_n - f0) / h->coil_rate_n_per_m;
}

static void hydro_eval(const struct spring_hydro *h, double s, struct shock_point *p)
{
	double f0 = h->coil_rate_n_per_m * h->coil_preload_m;
	double knee = hydro_knee_m(h), ks = hydro_series_rate(h), over;

	if (s < knee) {
		p->force_n = f0 + h->coil_rate_n_per_m * s;
		p->rate_n_per_m = h->coil_rate_n_per_m;
		p->energy_j = f0 * s + 0.5 * h->coil_rate_n_per_m * s * s;
		return;
	}
	over = s - knee;
	p->force_n = h->hyd_preload_n + ks * over;
	p->rate_n_per_m = ks;
	p->energy_j = f0 * knee + 0.5 * h->coil_rate_n_per_m * knee * knee +
		      h->hyd_preload_n * over + 0.5 * ks * over * over;
}

static void shock_eval(const struct spring_model *m, double s, struct shock_point *p)
{
	switch (m->kind) {
	case SPRING_KIND_COIL:
		coil_eval(&m->coil, s, p);
		return;
	case SPRING_KIND_DUAL_RATE:
		dual_eval(&m->dual, s, p);
		return;
	case SPRING_KIND_TABLE:
		table_eval(&m->table, s, p);
		return;
	case SPRING_KIND_AIR:
		air_eval(&m->air, s, p);
		return;
	case SPRING_KIND_HYDRO:
		hydro_eval(&m->hydro, s, p);
		return;
	}
	p->force_n = 0.0;
	p->rate_n_per_m = 0.0;
	p->energy_j = 0.0;
}

/* Leverage ratio at w and its slope d LR / d w. */
static double lr_at(const struct spring_leverage *lr, double w, double *ret_slope)
{
	uint32_t i;
	double b;

	*ret_slope = 0.0;
	if (lr->kind != SPRING_LR_TABLE)
		return lr->ratio;
	if (w >= lr->travel_m[lr->n - 1])
		return lr->ratio_tab[lr->n - 1];
	i = segment_of(lr->travel_m, lr->n, w);
	b = (lr->ratio_tab[i + 1] - lr->ratio_tab[i]) / (lr->travel_m[i + 1] - lr->travel_m[i]);
	*ret_slope = b;
	return lr->ratio_tab[i] + b * (w - lr->travel_m[i]);
}

/* Integral of dw / LR(w) over one linear segment from LR r0, slope b, for a length dw. */
static double inv_lr_integral(double r0, double b, double dw)
{
	if (b == 0.0)
		return dw / r0;
	return log1p(b * dw / r0) / b;
}

double spring_stroke_m(const struct spring_model *m, double wheel_travel_m)
{
	const struct spring_leverage *lr = &m->lr;
	double w = wheel_travel_m > 0.0 ? wheel_travel_m : 0.0, s = 0.0, b;
	uint32_t i;

	if (lr->kind != SPRING_LR_TABLE)
		return w / lr->ratio;
	for (i = 0; i + 1 < lr->n; i++) {
		double w0 = lr->travel_m[i], w1 = lr->travel_m[i + 1];
		double end = w < w1 ? w : w1;

		b = (lr->ratio_tab[i + 1] - lr->ratio_tab[i]) / (w1 - w0);
		s += inv_lr_integral(lr->ratio_tab[i], b, end - w0);
		if (w <= w1)
			return s;
	}
	return s + (w - lr->travel_m[lr->n - 1]) / lr->ratio_tab[lr->n - 1];
}

double spring_leverage_ratio(const struct spring_model *m, double wheel_travel_m)
{
	double slope;

	return lr_at(&m->lr, wheel_travel_m > 0.0 ? wheel_travel_m : 0.0, &slope);
}

double spring_force_n(const struct spring_model *m, double wheel_travel_m)
{
	struct shock_point p;
	double slope, w = wheel_travel_m > 0.0 ? wheel_travel_m : 0.0;
	double lr = lr_at(&m->lr, w, &slope);

	shock_eval(m, spring_stroke_m(m, w), &p);
	return p.force_n / lr;
}

double spring_rate_n_per_m(const struct spring_model *m, double wheel_travel_m)
{
	struct shock_point p;
	double slope, w = wheel_travel_m > 0.0 ? wheel_travel_m : 0.0;
	double lr = lr_at(&m->lr, w, &slope);

	shock_eval(m, spring_stroke_m(m, w), &p);
	/* d(F_s / LR)/dw with ds/dw = 1 / LR. */
	return p.rate_n_per_m / (lr * lr) - p.force_n * slope / (lr * lr);
}

double spring_energy_j(const struct spring_model *m, double wheel_travel_m)
{
	struct shock_point p;

	if (!(wheel_travel_m > 0.0))
		return 0.0;
	shock_eval(m, spring_stroke_m(m, wheel_travel_m), &p);
	return p.energy_j;
}

double spring_travel_at_force_m(const struct spring_model *m, double wheel_force_n)
{
	double lo = 0.0, hi = m->wheel_travel_m;
	int i;

	if (wheel_force_n <= spring_force_n(m, lo))
		return lo;
	if (wheel_force_n >= spring_force_n(m, hi))
		return hi;
	for (i = 0; i < 64 && hi - lo > 1e-7; i++) {
		double mid = 0.5 * (lo + hi);

		if (spring_force_n(m, mid) < wheel_force_n)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

enum spring_adj_unit spring_adjuster_unit(const struct spring_model *m)
{
	switch (m->kind) {
	case SPRING_KIND_AIR:
		return SPRING_ADJ_PRESSURE_PA;
	case SPRING_KIND_HYDRO:
		return SPRING_ADJ_HYD_PRELOAD_N;
	case SPRING_KIND_COIL:
	case SPRING_KIND_DUAL_RATE:
	case SPRING_KIND_TABLE:
		break;
	}
	return SPRING_ADJ_PRELOAD_M;
}

double spring_adjuster_get(const struct spring_model *m)
{
	switch (m->kind) {
	case SPRING_KIND_COIL:
		return m->coil.preload_m;
	case SPRING_KIND_DUAL_RATE:
		return m->dual.preload_m;
	case SPRING_KIND_TABLE:
		return m->table.preload_m;
	case SPRING_KIND_AIR:
		return m->air.pressure_pa;
	case SPRING_KIND_HYDRO:
		return m->hydro.hyd_preload_n;
	}
	return 0.0;
}

void spring_adjuster_set(struct spring_model *m, double value)
{
	switch (m->kind) {
	case SPRING_KIND_COIL:
		m->coil.preload_m = value;
		return;
	case SPRING_KIND_DUAL_RATE:
		m->dual.preload_m = value;
		return;
	case SPRING_KIND_TABLE:
		m->table.preload_m = value;
		return;
	case SPRING_KIND_AIR:
		m->air.pressure_pa = value;
		return;
	case SPRING_KIND_HYDRO:
		m->hydro.hyd_preload_n = value;
		return;
	}
}

double spring_nominal_rate_n_per_m(const struct spring_model *m)
{
	struct shock_point p;

	switch (m->kind) {
	case SPRING_KIND_COIL:
		return m->coil.rate_n_per_m;
	case SPRING_KIND_DUAL_RATE:
		return m->dual.rate1_n_per_m;
	case SPRING_KIND_TABLE:
		return table_slope(&m->table, 0);
	case SPRING_KIND_AIR:
		air_eval(&m->air, 0.0, &p);
		return p.rate_n_per_m;
	case SPRING_KIND_HYDRO:
		return m->hydro.coil_rate_n_per_m;
	}
	return 0.0;
}

int spring_rates_scale(struct spring_model *m, double factor)
{
	uint32_t i;

	if (!isfinite(factor) || !(factor > 0.0))
		return -EINVAL;
	switch (m->kind) {
	case SPRING_KIND_COIL:
		m->coil.rate_n_per_m *= factor;
		return 0;
	case SPRING_KIND_DUAL_RATE:
		m->dual.rate1_n_per_m *= factor;
		m->dual.rate2_n_per_m *= factor;
		return 0;
	case SPRING_KIND_TABLE:
		for (i = 0; i < m->table.n && i < SPRING_TABLE_MAX; i++)
			m->table.force_n[i] *= factor;
		return 0;
	case SPRING_KIND_HYDRO:
		m->hydro.coil_rate_n_per_m *= factor;
		return 0;
	case SPRING_KIND_AIR:
		break;
	}
	return -EINVAL;
}

/* Validation. */

struct check_ctx {
	char *msg;
	size_t len;
};

static int check_fail(const struct check_ctx *c, const char *field, double value, const char *why)
{
	return adv_text_fail(c->msg, c->len, field, value, why);
}

/* value must be finite and within [lo, hi] (lo_open makes the lower bound exclusive). */
static int check_range(const struct check_ctx *c, const char *field, double value, double lo,
		       bool lo_open, double hi)
{
	struct strbuf t;

	if (isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi)
		return 0;
	strbuf_init(&t, c->msg, c->len);
	strbuf_str(&t, field);
	strbuf_str(&t, ": ");
	strbuf_num_g(&t, value);
	strbuf_str(&t, lo_open ? " must be > " : " must be >= ");
	strbuf_num_g(&t, lo);
	strbuf_str(&t, " and <= ");
	strbuf_num_g(&t, hi);
	return -EINVAL;
}

#define RATE_MAX_N_PER_M 1e8
#define LENGTH_MAX_M	 1.0
#define FORCE_MAX_N	 1e6
#define PRESSURE_MAX_PA	 1e8

static int check_coil(const struct check_ctx *c, const struct spring_coil *k)
{
	int err = check_range(c, "coil.rate_n_per_m", k->rate_n_per_m, 0.0, true, RATE_MAX_N_PER_M);

	if (!err)
		err = check_range(c, "coil.preload_m", k->preload_m, 0.0, false, LENGTH_MAX_M);
	return err;
}

static int check_dual(const struct check_ctx *c, const struct spring_dual *d)
{
	int err =
		check_range(c, "dual.rate1_n_per_m", d->rate1_n_per_m, 0.0, true, RATE_MAX_N_PER_M);

	if (!err)
		err = check_range(c, "dual.rate2_n_per_m", d->rate2_n_per_m, 0.0, true,
				  RATE_MAX_N_PER_M);
	if (!err)
		err = check_range(c, "dual.knee_m", d->knee_m, 0.0, false, LENGTH_MAX_M);
	if (!err)
		err = check_range(c, "dual.preload_m", d->preload_m, 0.0, false, LENGTH_MAX_M);
	return err;
}

static int check_table(const struct check_ctx *c, const struct spring_table *t)
{
	char name[32];
	uint32_t i;
	int err;

	if (t->n < 2 || t->n > SPRING_TABLE_MAX)
		return check_fail(c, "table.n", t->n, "must be 2..16");
	if (t->defl_m[0] != 0.0)
		return check_fail(c, "table.defl_m[0]", t->defl_m[0], "must be 0");
	if (t->force_n[0] != 0.0)
		return check_fail(c, "table.force_n[0]", t->force_n[0], "must be 0");
	for (i = 1; i < t->n; i++) {
		err = check_range(c, adv_text_indexed(name, sizeof(name), "table.defl_m", i),
				  t->defl_m[i], t->defl_m[i - 1], true, LENGTH_MAX_M);
		if (!err)
			err = check_range(c,
					  adv_text_indexed(name, sizeof(name), "table.force_n", i),
					  t->force_n[i], t->force_n[i - 1], false, FORCE_MAX_N);
		if (err)
			return err;
	}
	if (!(t->force_n[t->n - 1] > 0.0))
		return check_fail(c, "table.force_n[n-1]", t->force_n[t->n - 1], "must be > 0");
	return check_range(c, "table.preload_m", t->preload_m, 0.0, false, LENGTH_MAX_M);
}

static int check_air(const struct check_ctx *c, const struct spring_air *a, double stroke_max_m)
{
	int err = check_range(c, "air.pressure_pa", a->pressure_pa, 0.0, false, PRESSURE_MAX_PA);

	if (!err)
		err = check_range(c, "air.volume_m3", a->volume_m3, 0.0, true, 1.0);
	if (!err)
		err = check_range(c, "air.area_m2", a->area_m2, 0.0, true, 1.0);
	if (!err)
		err = check_range(c, "air.polytropic_n", a->polytropic_n, 1.0, false, 1.67);
	if (!err)
		err = check_range(c, "air.atmos_pa", a->atmos_pa, 0.0, false, 2e5);
	if (err)
		return err;
	/* Keep at least 5 % of the chamber at full stroke: a compression ratio of 20 at most. */
	if (a->volume_m3 - a->area_m2 * stroke_max_m < 0.05 * a->volume_m3)
		return check_fail(c, "air.volume_m3", a->volume_m3,
				  "is too small: the piston sweeps more than 95 % of it over the "
				  "full stroke");
	return 0;
}

static int check_hydro(const struct check_ctx *c, const struct spring_hydro *h)
{
	int err = check_range(c, "hydro.coil_rate_n_per_m", h->coil_rate_n_per_m, 0.0, true,
			      RATE_MAX_N_PER_M);

	if (!err)
		err = check_range(c, "hydro.coil_preload_m", h->coil_preload_m, 0.0, false,
				  LENGTH_MAX_M);
	if (!err)
		err = check_range(c, "hydro.gas_rate_n_per_m", h->gas_rate_n_per_m, 0.0, true,
				  RATE_MAX_N_PER_M);
	if (!err)
		err = check_range(c, "hydro.hyd_preload_n", h->hyd_preload_n,
				  h->coil_rate_n_per_m * h->coil_preload_m, false, FORCE_MAX_N);
	return err;
}

static int check_lr(const struct check_ctx *c, const struct spring_leverage *lr)
{
	char name[32];
	uint32_t i;
	int err;

	switch (lr->kind) {
	case SPRING_LR_CONST:
		return check_range(c, "lr.ratio", lr->ratio, 0.1, false, 10.0);
	case SPRING_LR_TABLE:
		break;
	default:
		return check_fail(c, "lr.kind", (double)lr->kind, "is not a leverage kind");
	}
	if (lr->n < 2 || lr->n > SPRING_TABLE_MAX)
		return check_fail(c, "lr.n", lr->n, "must be 2..16");
	if (lr->travel_m[0] != 0.0)
		return check_fail(c, "lr.travel_m[0]", lr->travel_m[0], "must be 0");
	for (i = 0; i < lr->n; i++) {
		err = check_range(c, adv_text_indexed(name, sizeof(name), "lr.ratio_tab", i),
				  lr->ratio_tab[i], 0.1, false, 10.0);
		if (!err && i > 0)
			err = check_range(c, adv_text_indexed(name, sizeof(name), "lr.travel_m", i),
					  lr->travel_m[i], lr->travel_m[i - 1], true, LENGTH_MAX_M);
		if (err)
			return err;
	}
	return 0;
}

int spring_model_check(const struct spring_model *m, char *msg, size_t msg_len)
{
	struct check_ctx c = { msg, msg_len };
	int err;

	if (msg && msg_len > 0)
		msg[0] = '\0';
	err = check_range(&c, "wheel_travel_m", m->wheel_travel_m, 0.0, true, LENGTH_MAX_M);
	if (!err)
		err = check_lr(&c, &m->lr);
	if (err)
		return err;
	switch (m->kind) {
	case SPRING_KIND_COIL:
		return check_coil(&c, &m->coil);
	case SPRING_KIND_DUAL_RATE:
		return check_dual(&c, &m->dual);
	case SPRING_KIND_TABLE:
		return check_table(&c, &m->table);
	case SPRING_KIND_AIR:
		return check_air(&c, &m->air, spring_stroke_m(m, m->wheel_travel_m));
	case SPRING_KIND_HYDRO:
		return check_hydro(&c, &m->hydro);
	}
	return check_fail(&c, "kind", (double)m->kind, "is not a spring kind");
}

/* Closed-form helpers. */

double spring_wheel_rate_n_per_m(double spring_rate_n_per_m, double leverage_ratio)
{
	return spring_rate_n_per_m / (leverage_ratio * leverage_ratio);
}

double spring_natural_freq_hz(double rate_n_per_m, double mass_kg)
{
	return sqrt(rate_n_per_m / mass_kg) / (2.0 * M_PI);
}

double spring_static_deflection_m(double freq_hz)
{
	double w = 2.0 * M_PI * freq_hz;

	return SPRING_G_M_PER_S2 / (w * w);
}

double spring_series_rate_n_per_m(double k1_n_per_m, double k2_n_per_m)
{
	return k1_n_per_m * k2_n_per_m / (k1_n_per_m + k2_n_per_m);
}

double spring_parallel_rate_n_per_m(double k1_n_per_m, double k2_n_per_m)
{
	return k1_n_per_m + k2_n_per_m;
}

double spring_coil_rate_n_per_m(double shear_modulus_pa, double wire_d_m, double coil_d_m,
				double active_coils)
{
	double d2 = wire_d_m * wire_d_m;

	return shear_modulus_pa * d2 * d2 / (8.0 * coil_d_m * coil_d_m * coil_d_m * active_coils);
}

double spring_damping_ratio(double damping_n_s_per_m, double rate_n_per_m, double mass_kg)
{
	return damping_n_s_per_m / (2.0 * sqrt(rate_n_per_m * mass_kg));
}

double spring_step_overshoot(double zeta)
{
	if (zeta >= 1.0)
		return 0.0;
	if (zeta <= 0.0)
		return 1.0;
	return exp(-M_PI * zeta / sqrt(1.0 - zeta * zeta));
}
