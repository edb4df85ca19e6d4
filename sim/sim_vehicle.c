/* SPDX-License-Identifier: MIT */
/*
 * Half-vehicle (heave, pitch, two wheels) with unilateral tyres, stops and semi-active
 * dampers, integrated by RK4; builtin parameter sets and the parameter-file reader. The
 * integrator path is allocation-free and does no I/O; only sim_vehicle_params_load reads a
 * file (through sim_kv_read_file).
 */
#include "sim/sim_vehicle.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* State vector layout for the integrator. */
enum {
	Y_Z,
	Y_TH,
	Y_ZU0,
	Y_ZU1,
	Y_VZ,
	Y_VTH,
	Y_VU0,
	Y_VU1,
	Y_EDISS,
	Y_EROAD,
	Y_N,
};

static void coil_spring(struct spring_model *m, double rate_n_per_m, double preload_m, double lr,
			double travel_m)
{
	memset(m, 0, sizeof(*m));
	m->kind = SPRING_KIND_COIL;
	m->coil.rate_n_per_m = rate_n_per_m;
	m->coil.preload_m = preload_m;
	m->lr.kind = SPRING_LR_CONST;
	m->lr.ratio = lr;
	m->wheel_travel_m = travel_m;
}

void sim_vehicle_params_escooter(struct sim_vehicle_params *p)
{
	struct sim_axle_params *f = &p->axle[SIM_FRONT], *r = &p->axle[SIM_REAR];

	memset(p, 0, sizeof(*p));
	snprintf(p->name, sizeof(p->name), "escooter");
	/* 80 kg rider + 20 kg scooter = 100 kg, of which 2.5 + 5.5 kg unsprung. */
	p->sprung_mass_kg = 92.0;
	p->pitch_inertia_kgm2 = 18.0;
	p->wheelbase_m = 1.0;
	p->cg_height_m = 0.95;
	p->rear_load_share = 0.55;
	p->rider_point_m = 0.55;

	/* Front: plain 10-inch wheel in a telescopic fork, 50 N/mm, 70 mm travel. */
	f->unsprung_mass_kg = 2.5;
	coil_spring(&f->spring, 50e3, 0.0, 1.0, 0.070);
	f->bumpstop_rate_n_per_m = 1e6;
	f->bumpstop_damping_ns_per_m = 2000.0;
	f->topout_rate_n_per_m = 1e6;
	f->tyre_rate_n_per_m = 30e3;
	f->tyre_damping_ns_per_m = 50.0;
	f->tyre_contact_m = 0.05;
	f->damper = (struct sim_damper_params){
		.comp_low_min_ns_per_m = 200.0,
		.comp_low_max_ns_per_m = 2500.0,
		.comp_high_min_ns_per_m = 100.0,
		.comp_high_max_ns_per_m = 1200.0,
		.reb_min_ns_per_m = 300.0,
		.reb_max_ns_per_m = 3500.0,
		.reb_high_ratio = 0.6,
		.knee_m_per_s = 0.2,
		.tau_s = 0.010,
		.temp_ref_c = 20.0,
		.visc_per_c = 0.015,
	};

	/* Rear: 10-inch hub-motor wheel on a swing arm, 100 N/mm shock at leverage 2. */
	r->unsprung_mass_kg = 5.5;
	coil_spring(&r->spring, 100e3, 0.0, 2.0, 0.070);
	r->bumpstop_rate_n_per_m = 1e6;
	r->bumpstop_damping_ns_per_m = 2000.0;
	r->topout_rate_n_per_m = 1e6;
	r->tyre_rate_n_per_m = 30e3;
	r->tyre_damping_ns_per_m = 50.0;
	r->tyre_contact_m = 0.05;
	/* Shaft-side coefficients: the wheel sees them divided by LR^2 = 4. */
	r->damper = f->damper;
	r->damper.comp_low_min_ns_per_m = 600.0;
	r->damper.comp_low_max_ns_per_m = 9000.0;
	r->damper.comp_high_min_ns_per_m = 400.0;
	r->damper.comp_high_max_ns_per_m = 4500.0;
	r->damper.reb_min_ns_per_m = 1200.0;
	r->damper.reb_max_ns_per_m = 13000.0;
	r->damper.knee_m_per_s = 0.1;
}

void sim_vehicle_params_naked(struct sim_vehicle_params *p)
{
	struct sim_axle_params *f = &p->axle[SIM_FRONT], *r = &p->axle[SIM_REAR];

	memset(p, 0, sizeof(*p));
	snprintf(p->name, sizeof(p->name), "naked");
	p->sprung_mass_kg = 228.6;
	p->pitch_inertia_kgm2 = 50.0;
	p->wheelbase_m = 1.4595;
	p->cg_height_m = 0.60;
	/* 1370 N static rear tyre load of (228.6 + 33) kg g. */
	p->rear_load_share = 1370.0 / ((228.6 + 15.0 + 18.0) * SIM_G);
	p->rider_point_m = 0.85;

	f->unsprung_mass_kg = 15.0;
	coil_spring(&f->spring, 16e3, 0.0156, 1.0, 0.150);
	f->bumpstop_rate_n_per_m = 2e6;
	f->bumpstop_damping_ns_per_m = 5000.0;
	f->topout_rate_n_per_m = 2e6;
	f->tyre_rate_n_per_m = 180e3;
	f->tyre_damping_ns_per_m = 100.0;
	/* Linear damper: setting 0.5 everywhere gives the paper's 0.74 kN s/m. */
	f->damper = (struct sim_damper_params){
		.comp_low_min_ns_per_m = 370.0,
		.comp_low_max_ns_per_m = 1110.0,
		.comp_high_min_ns_per_m = 370.0,
		.comp_high_max_ns_per_m = 1110.0,
		.reb_min_ns_per_m = 370.0,
		.reb_max_ns_per_m = 1110.0,
		.reb_high_ratio = 1.0,
		.knee_m_per_s = 0.2,
		.tau_s = 0.010,
		.temp_ref_c = 20.0,
		.visc_per_c = 0.015,
	};

	/* Rear mono-shock 80 kN/m over 57 mm stroke; leverage 2.3 is assumed. */
	r->unsprung_mass_kg = 18.0;
	coil_spring(&r->spring, 80e3, 0.0126, 2.3, 0.057 * 2.3);
	r->bumpstop_rate_n_per_m = 2e6;
	r->bumpstop_damping_ns_per_m = 5000.0;
	r->topout_rate_n_per_m = 2e6;
	r->tyre_rate_n_per_m = 180e3;
	r->tyre_damping_ns_per_m = 100.0;
	r->damper = f->damper;
	r->damper.comp_low_min_ns_per_m = 1170.0;
	r->damper.comp_low_max_ns_per_m = 3510.0;
	r->damper.comp_high_min_ns_per_m = 1170.0;
	r->damper.comp_high_max_ns_per_m = 3510.0;
	r->damper.reb_min_ns_per_m = 1170.0;
	r->damper.reb_max_ns_per_m = 3510.0;
}

double sim_vehicle_total_mass_kg(const struct sim_vehicle_params *p)
{
	return p->sprung_mass_kg + p->axle[0].unsprung_mass_kg + p->axle[1].unsprung_mass_kg;
}

double sim_vehicle_lift_decel_m_per_s2(const struct sim_vehicle_params *p)
{
	if (!(p->cg_height_m > 0.0))
		return INFINITY;
	return SIM_G * p->rear_load_share * p->wheelbase_m / p->cg_height_m;
}

static bool in_range(double v, double lo, double hi)
{
	return isfinite(v) && v >= lo && v <= hi;
}

/* Sprung loads of each suspension and the CG position they imply. */
static void static_loads(const struct sim_vehicle_params *p, double ret_ws[SIM_AXLES],
			 double ret_tyre[SIM_AXLES], double *ret_a, double *ret_b)
{
	double w = sim_vehicle_total_mass_kg(p) * SIM_G;

	ret_tyre[SIM_REAR] = p->rear_load_share * w;
	ret_tyre[SIM_FRONT] = w - ret_tyre[SIM_REAR];
	for (int i = 0; i < SIM_AXLES; i++)
		ret_ws[i] = ret_tyre[i] - p->axle[i].unsprung_mass_kg * SIM_G;
	*ret_b = p->wheelbase_m * ret_ws[SIM_FRONT] / (p->sprung_mass_kg * SIM_G);
	*ret_a = p->wheelbase_m - *ret_b;
}

static int check_axle(const struct sim_axle_params *a, const char *which, struct sim_err *err)
{
	char msg[160];

	if (spring_model_check(&a->spring, msg, sizeof(msg)) < 0)
		return sim_kv_fail(err, 0, "%s spring: %s", which, msg);
	if (!in_range(a->unsprung_mass_kg, 0.0, 200.0))
		return sim_kv_fail(err, 0, "%s.unsprung_mass_kg: %g out of [0, 200]", which,
				   a->unsprung_mass_kg);
	if (a->unsprung_mass_kg > 0.0 && !in_range(a->tyre_rate_n_per_m, 1e3, 1e7))
		return sim_kv_fail(err, 0, "%s.tyre_rate: %g N/m out of [1e3, 1e7]", which,
				   a->tyre_rate_n_per_m);
	if (!in_range(a->tyre_contact_m, 0.0, 0.5))
		return sim_kv_fail(err, 0, "%s.tyre_contact_mm: %g out of [0, 500]", which,
				   a->tyre_contact_m * 1e3);
	if (!in_range(a->tyre_damping_ns_per_m, 0.0, 1e5) ||
	    !in_range(a->bumpstop_damping_ns_per_m, 0.0, 1e6))
		return sim_kv_fail(err, 0, "%s: tyre or bump-stop damping out of range", which);
	if (!in_range(a->bumpstop_rate_n_per_m, 1e4, 1e8) ||
	    !in_range(a->topout_rate_n_per_m, 1e4, 1e8))
		return sim_kv_fail(err, 0, "%s: stop rates must be in [1e4, 1e8] N/m", which);
	if (sim_damper_params_check(&a->damper) < 0)
		return sim_kv_fail(err, 0,
				   "%s.damper: a coefficient, knee, tau or viscosity is "
				   "out of range",
				   which);
	return 0;
}

int sim_vehicle_params_check(const struct sim_vehicle_params *p, struct sim_err *err)
{
	static const char *const names[SIM_AXLES] = { "front", "rear" };
	double ws[SIM_AXLES], tyre[SIM_AXLES], a, b;
	int rc;

	if (!in_range(p->sprung_mass_kg, 1.0, 5000.0))
		return sim_kv_fail(err, 0, "sprung_mass_kg: %g out of [1, 5000]",
				   p->sprung_mass_kg);
	if (!in_range(p->wheelbase_m, 0.2, 5.0))
		return sim_kv_fail(err, 0, "wheelbase_m: %g out of [0.2, 5]", p->wheelbase_m);
	if (!in_range(p->cg_height_m, 0.0, 3.0))
		return sim_kv_fail(err, 0, "cg_height_m: %g out of [0, 3]", p->cg_height_m);
	if (!in_range(p->pitch_inertia_kgm2, 0.0, 1e5))
		return sim_kv_fail(err, 0, "pitch_inertia_kgm2: %g out of [0, 1e5]",
				   p->pitch_inertia_kgm2);
	if (!in_range(p->rear_load_share, 0.01, 0.99))
		return sim_kv_fail(err, 0, "rear_load_share: %g out of [0.01, 0.99]",
				   p->rear_load_share);
	if (!in_range(p->rider_point_m, -1.0, p->wheelbase_m + 1.0))
		return sim_kv_fail(err, 0, "rider_point_m: %g out of reach", p->rider_point_m);
	for (int i = 0; i < SIM_AXLES; i++) {
		rc = check_axle(&p->axle[i], names[i], err);
		if (rc < 0)
			return rc;
	}
	static_loads(p, ws, tyre, &a, &b);
	if (!(ws[0] > 0.0 && ws[1] > 0.0 && a > 0.0 && b > 0.0))
		return sim_kv_fail(err, 0, "rear_load_share %g leaves an axle without sprung load",
				   p->rear_load_share);
	return 0;
}

/* Parameter-file keys: a double at an offset, scaled from file units to SI. */
struct key_def {
	const char *name;
	size_t off;
	double scale, lo, hi;
};

#define VK(n, field, sc, l, h)                                                                     \
	{                                                                                          \
		n, offsetof(struct sim_vehicle_params, field), sc, l, h                            \
	}
#define AK(n, field, sc, l, h)                                                                     \
	{                                                                                          \
		n, offsetof(struct sim_axle_params, field), sc, l, h                               \
	}

static const struct key_def vehicle_keys[] = {
	VK("sprung_mass_kg", sprung_mass_kg, 1.0, 1.0, 5000.0),
	VK("pitch_inertia_kgm2", pitch_inertia_kgm2, 1.0, 0.0, 1e5),
	VK("wheelbase_m", wheelbase_m, 1.0, 0.2, 5.0),
	VK("cg_height_m", cg_height_m, 1.0, 0.0, 3.0),
	VK("rear_load_share", rear_load_share, 1.0, 0.01, 0.99),
	VK("rider_point_m", rider_point_m, 1.0, -1.0, 6.0),
};

static const struct key_def axle_keys[] = {
	AK("unsprung_mass_kg", unsprung_mass_kg, 1.0, 0.0, 200.0),
	AK("spring_rate_n_per_mm", spring.coil.rate_n_per_m, 1e3, 0.1, 1e4),
	AK("spring_preload_mm", spring.coil.preload_m, 1e-3, 0.0, 200.0),
	AK("spring_rate2_n_per_mm", spring.dual.rate2_n_per_m, 1e3, 0.1, 1e4),
	AK("spring_knee_mm", spring.dual.knee_m, 1e-3, 0.0, 500.0),
	AK("hydro_gas_rate_n_per_mm", spring.hydro.gas_rate_n_per_m, 1e3, 0.1, 1e4),
	AK("hydro_preload_n", spring.hydro.hyd_preload_n, 1.0, 0.0, 1e5),
	AK("leverage", spring.lr.ratio, 1.0, 0.2, 5.0),
	AK("wheel_travel_mm", spring.wheel_travel_m, 1e-3, 5.0, 500.0),
	AK("bumpstop_rate_n_per_mm", bumpstop_rate_n_per_m, 1e3, 10.0, 1e5),
	AK("bumpstop_damping_ns_per_m", bumpstop_damping_ns_per_m, 1.0, 0.0, 1e6),
	AK("topout_rate_n_per_mm", topout_rate_n_per_m, 1e3, 10.0, 1e5),
	AK("tyre_rate_n_per_mm", tyre_rate_n_per_m, 1e3, 1.0, 1e4),
	AK("tyre_damping_ns_per_m", tyre_damping_ns_per_m, 1.0, 0.0, 1e5),
	AK("tyre_contact_mm", tyre_contact_m, 1e-3, 0.0, 500.0),
	AK("damper.comp_low_min_ns_per_m", damper.comp_low_min_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.comp_low_max_ns_per_m", damper.comp_low_max_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.comp_high_min_ns_per_m", damper.comp_high_min_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.comp_high_max_ns_per_m", damper.comp_high_max_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.reb_min_ns_per_m", damper.reb_min_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.reb_max_ns_per_m", damper.reb_max_ns_per_m, 1.0, 1.0, 1e6),
	AK("damper.reb_high_ratio", damper.reb_high_ratio, 1.0, 0.01, 10.0),
	AK("damper.knee_m_per_s", damper.knee_m_per_s, 1.0, 0.001, 10.0),
	AK("damper.tau_ms", damper.tau_s, 1e-3, 0.0, 1000.0),
	AK("damper.temp_ref_c", damper.temp_ref_c, 1.0, -40.0, 150.0),
	AK("damper.visc_per_c", damper.visc_per_c, 1.0, 0.0, 0.099),
};

static const struct key_def *find_key(const struct key_def *tab, size_t n, const char *name)
{
	for (size_t i = 0; i < n; i++)
		if (strcmp(tab[i].name, name) == 0)
			return &tab[i];
	return NULL;
}

static int set_spring_kind(struct spring_model *m, const char *kind, int lineno,
			   struct sim_err *err)
{
	/* Carry the coil values over so the kind may be given before or after them. */
	double rate = m->coil.rate_n_per_m, pre = m->coil.preload_m;

	if (strcmp(kind, "coil") == 0) {
		m->kind = SPRING_KIND_COIL;
	} else if (strcmp(kind, "dual") == 0) {
		m->kind = SPRING_KIND_DUAL_RATE;
	} else if (strcmp(kind, "hydro") == 0) {
		m->kind = SPRING_KIND_HYDRO;
	} else {
		return sim_kv_fail(err, lineno, "spring_kind: '%s' is not coil, dual or hydro",
				   kind);
	}
	m->coil.rate_n_per_m = rate;
	m->coil.preload_m = pre;
	return 0;
}

/* Copy the coil rate and preload into the dual and hydro members, which share them. */
static void sync_springs(struct sim_vehicle_params *p)
{
	for (int i = 0; i < SIM_AXLES; i++) {
		struct spring_model *m = &p->axle[i].spring;

		m->dual.rate1_n_per_m = m->coil.rate_n_per_m;
		m->dual.preload_m = m->coil.preload_m;
		m->hydro.coil_rate_n_per_m = m->coil.rate_n_per_m;
		m->hydro.coil_preload_m = m->coil.preload_m;
		m->lr.kind = SPRING_LR_CONST;
	}
}

static int apply_setting(struct sim_vehicle_params *p, const char *key, const char *val, int lineno,
			 struct sim_err *err)
{
	const struct key_def *k;
	unsigned char *base = (unsigned char *)p;
	const char *sub = key;
	double v;
	int rc;

	if (strcmp(key, "name") == 0) {
		snprintf(p->name, sizeof(p->name), "%s", val);
		return 0;
	}
	if (strncmp(key, "front.", 6) == 0 || strncmp(key, "rear.", 5) == 0) {
		int ax = key[0] == 'f' ? SIM_FRONT : SIM_REAR;

		sub = key + (ax == SIM_FRONT ? 6 : 5);
		if (strcmp(sub, "spring_kind") == 0)
			return set_spring_kind(&p->axle[ax].spring, val, lineno, err);
		k = find_key(axle_keys, sizeof(axle_keys) / sizeof(axle_keys[0]), sub);
		base = (unsigned char *)&p->axle[ax];
	} else {
		k = find_key(vehicle_keys, sizeof(vehicle_keys) / sizeof(vehicle_keys[0]), key);
	}
	if (!k)
		return sim_kv_fail(err, lineno, "unknown key '%s'", key);
	rc = sim_kv_parse_double(val, k->lo, k->hi, key, lineno, err, &v);
	if (rc < 0)
		return rc;
	memcpy(base + k->off, &(double){ v * k->scale }, sizeof(double));
	return 0;
}

int sim_vehicle_params_parse(const char *text, struct sim_vehicle_params *p, struct sim_err *err)
{
	struct sim_vehicle_params tmp = *p;
	struct sim_kv_iter it;
	struct sim_kv_line l;
	bool first = true;
	int rc;

	sim_kv_iter_init(&it, text);
	while ((rc = sim_kv_next(&it, &l, err)) > 0) {
		if (!sim_kv_is_setting(&l))
			return sim_kv_fail(err, l.lineno, "expected 'key = value'");
		if (strcmp(l.tok[0], "base") == 0) {
			if (!first)
				return sim_kv_fail(err, l.lineno, "'base' must come first");
			if (strcmp(l.tok[2], "escooter") == 0)
				sim_vehicle_params_escooter(&tmp);
			else if (strcmp(l.tok[2], "naked") == 0)
				sim_vehicle_params_naked(&tmp);
			else
				return sim_kv_fail(err, l.lineno,
						   "base: '%s' is not escooter or naked", l.tok[2]);
		} else {
			rc = apply_setting(&tmp, l.tok[0], l.tok[2], l.lineno, err);
			if (rc < 0)
				return rc;
		}
		first = false;
	}
	if (rc < 0)
		return rc;
	sync_springs(&tmp);
	rc = sim_vehicle_params_check(&tmp, err);
	if (rc < 0)
		return rc;
	*p = tmp;
	return 0;
}

int sim_vehicle_params_load(const char *name_or_path, struct sim_vehicle_params *p,
			    struct sim_err *err)
{
	char *text;
	int rc;

	if (strcmp(name_or_path, "escooter") == 0) {
		sim_vehicle_params_escooter(p);
		return 0;
	}
	if (strcmp(name_or_path, "naked") == 0) {
		sim_vehicle_params_naked(p);
		return 0;
	}
	rc = sim_kv_read_file(name_or_path, &text);
	if (rc < 0) {
		sim_kv_fail(err, 0, "%s", strerror(-rc));
		return rc;
	}
	sim_vehicle_params_escooter(p);
	rc = sim_vehicle_params_parse(text, p, err);
	free(text);
	return rc;
}

/* ---- dynamics ------------------------------------------------------------------------ */

/* Road under each wheel at front-axle position x. */
struct road_in {
	double z[SIM_AXLES], v[SIM_AXLES];
};

/* Points of the contact-patch average (Simpson weights over the contact length). */
#define PATCH_POINTS 5

static void road_at(const struct sim_vehicle *v, const struct sim_road *r, double x, double speed,
		    struct road_in *ret)
{
	static const double w[PATCH_POINTS] = { 1.0 / 12, 4.0 / 12, 2.0 / 12, 4.0 / 12, 1.0 / 12 };
	double pos[SIM_AXLES] = { x, x - v->p.wheelbase_m };

	for (int i = 0; i < SIM_AXLES; i++) {
		double len = v->p.axle[i].tyre_contact_m, slope, z = 0.0, sl = 0.0;

		if (len <= 0.0) {
			ret->z[i] = sim_road_height_m(r, pos[i], &slope);
			ret->v[i] = slope * speed;
			continue;
		}
		for (int k = 0; k < PATCH_POINTS; k++) {
			double xk = pos[i] + len * ((double)k / (PATCH_POINTS - 1) - 0.5);

			z += w[k] * sim_road_height_m(r, xk, &slope);
			sl += w[k] * slope;
		}
		ret->z[i] = z;
		ret->v[i] = sl * speed;
	}
}

/* Forces of one axle for body point (zs, vs), wheel (zu, vu) and road (rz, rv). */
struct axle_force {
	double susp_n, tyre_n, damper_n, travel_m, travel_vel;
	double p_diss_w; /* dissipated power */
	bool contact, bump;
};

static void axle_force(const struct sim_vehicle *v, int i, double zs, double vs, double zu,
		       double vu, double rz, double rv, struct axle_force *f)
{
	const struct sim_axle_params *a = &v->p.axle[i];
	double s = zu - zs, sd = vu - vs, travel = a->spring.wheel_travel_m;
	double lr = spring_leverage_ratio(&a->spring, s);
	double fsp = spring_force_n(&a->spring, s), fst = 0.0, fd;

	f->p_diss_w = 0.0;
	f->bump = false;
	if (s < 0.0) {
		fst = a->topout_rate_n_per_m * s;
	} else if (s > travel) {
		f->bump = true;
		fst = a->bumpstop_rate_n_per_m * (s - travel);
		if (sd > 0.0) {
			fst += a->bumpstop_damping_ns_per_m * sd;
			f->p_diss_w += a->bumpstop_damping_ns_per_m * sd * sd;
		}
	}
	fd = sim_damper_force_n(&v->damper[i], sd / lr) / lr;
	f->p_diss_w += fd * sd;
	f->damper_n = fd;
	f->susp_n = fsp + fst + fd;
	f->travel_m = s;
	f->travel_vel = sd;
	f->tyre_n = 0.0;
	f->contact = false;
	if (a->unsprung_mass_kg <= 0.0) {
		/* Rigid wheel: the road carries whatever the suspension pushes. */
		f->tyre_n = f->susp_n;
		f->contact = true;
		return;
	}
	if (rz - zu > 0.0) {
		double d = rz - zu, dd = rv - vu;
		double ft = a->tyre_rate_n_per_m * d + a->tyre_damping_ns_per_m * dd;

		if (ft < 0.0)
			ft = 0.0;
		f->tyre_n = ft;
		f->contact = ft > 0.0;
		/* Work into the tyre minus what its spring stores. */
		f->p_diss_w += (ft - a->tyre_rate_n_per_m * d) * dd;
	}
}

struct deriv_out {
	struct axle_force ax[SIM_AXLES];
	double zs[SIM_AXLES], vs[SIM_AXLES], acc_s[SIM_AXLES];
	double zdd, thdd;
};

/* dy/dt of the state y with the road r_in; fills *o when not NULL. */
static void deriv(const struct sim_vehicle *v, const double *y, const struct road_in *rin,
		  double accel, double *dy, struct deriv_out *o)
{
	struct deriv_out tmp;
	struct deriv_out *d = o ? o : &tmp;
	double m = v->p.sprung_mass_kg, moment, p_road = 0.0, p_diss = 0.0;

	d->zs[SIM_FRONT] = y[Y_Z] + v->a_m * y[Y_TH];
	d->zs[SIM_REAR] = y[Y_Z] - v->b_m * y[Y_TH];
	d->vs[SIM_FRONT] = y[Y_VZ] + v->a_m * y[Y_VTH];
	d->vs[SIM_REAR] = y[Y_VZ] - v->b_m * y[Y_VTH];
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sim_axle_params *a = &v->p.axle[i];
		bool rigid = a->unsprung_mass_kg <= 0.0;
		double zu = rigid ? rin->z[i] : y[Y_ZU0 + i];
		double vu = rigid ? rin->v[i] : y[Y_VU0 + i];
		struct axle_force *f = &d->ax[i];

		axle_force(v, i, d->zs[i], d->vs[i], zu, vu, rin->z[i], rin->v[i], f);
		dy[Y_ZU0 + i] = rigid ? 0.0 : vu;
		dy[Y_VU0 + i] = rigid ? 0.0 : (f->tyre_n - f->susp_n) / a->unsprung_mass_kg - SIM_G;
		p_road += f->tyre_n * rin->v[i];
		p_diss += f->p_diss_w;
	}
	moment = sim_vehicle_total_mass_kg(&v->p) * accel * v->p.cg_height_m;
	d->zdd = (d->ax[0].susp_n + d->ax[1].susp_n) / m - SIM_G;
	d->thdd = (v->a_m * d->ax[0].susp_n - v->b_m * d->ax[1].susp_n + moment) / v->inertia_kgm2;
	d->acc_s[SIM_FRONT] = d->zdd + v->a_m * d->thdd;
	d->acc_s[SIM_REAR] = d->zdd - v->b_m * d->thdd;
	dy[Y_Z] = y[Y_VZ];
	dy[Y_TH] = y[Y_VTH];
	dy[Y_VZ] = d->zdd;
	dy[Y_VTH] = d->thdd;
	dy[Y_EDISS] = p_diss;
	dy[Y_EROAD] = p_road + moment * y[Y_VTH];
}

static void state_to_y(const struct sim_vehicle_state *st, double *y)
{
	y[Y_Z] = st->z_m;
	y[Y_TH] = st->theta_rad;
	y[Y_ZU0] = st->zu_m[0];
	y[Y_ZU1] = st->zu_m[1];
	y[Y_VZ] = st->vz_m_per_s;
	y[Y_VTH] = st->vtheta_rad_per_s;
	y[Y_VU0] = st->vu_m_per_s[0];
	y[Y_VU1] = st->vu_m_per_s[1];
	y[Y_EDISS] = st->e_diss_j;
	y[Y_EROAD] = st->e_road_j;
}

static void y_to_state(const double *y, struct sim_vehicle_state *st)
{
	st->z_m = y[Y_Z];
	st->theta_rad = y[Y_TH];
	st->zu_m[0] = y[Y_ZU0];
	st->zu_m[1] = y[Y_ZU1];
	st->vz_m_per_s = y[Y_VZ];
	st->vtheta_rad_per_s = y[Y_VTH];
	st->vu_m_per_s[0] = y[Y_VU0];
	st->vu_m_per_s[1] = y[Y_VU1];
	st->e_diss_j = y[Y_EDISS];
	st->e_road_j = y[Y_EROAD];
}

static void observe(struct sim_vehicle *v, const struct sim_road *r)
{
	struct sim_vehicle_obs *ob = &v->obs;
	double y[Y_N], dy[Y_N], off = v->a_m - v->p.rider_point_m;
	struct road_in rin;
	struct deriv_out d;

	state_to_y(&v->st, y);
	road_at(v, r, v->x_m, v->speed_m_per_s, &rin);
	deriv(v, y, &rin, v->accel_m_per_s2, dy, &d);
	for (int i = 0; i < SIM_AXLES; i++) {
		ob->travel_m[i] = d.ax[i].travel_m;
		ob->travel_vel_m_per_s[i] = d.ax[i].travel_vel;
		ob->stroke_m[i] = spring_stroke_m(&v->p.axle[i].spring, d.ax[i].travel_m);
		ob->tyre_force_n[i] = d.ax[i].tyre_n;
		ob->susp_force_n[i] = d.ax[i].susp_n;
		ob->damper_force_n[i] = d.ax[i].damper_n;
		ob->road_z_m[i] = rin.z[i];
		ob->road_vel_m_per_s[i] = rin.v[i];
		ob->axle_acc_m_per_s2[i] = d.acc_s[i];
		ob->axle_vel_m_per_s[i] = d.vs[i];
		ob->in_contact[i] = d.ax[i].contact;
		ob->bumpstop[i] = d.ax[i].bump;
	}
	/* zdd is already the dynamic acceleration: 0 at rest. */
	ob->cg_acc_m_per_s2 = d.zdd;
	ob->rider_acc_m_per_s2 = d.zdd + off * d.thdd;
	ob->rider_vel_m_per_s = y[Y_VZ] + off * y[Y_VTH];
}

/* Total static force of the suspension at travel s (spring and stops, no damper). */
static double static_force(const struct sim_axle_params *a, double s)
{
	double f = spring_force_n(&a->spring, s);

	if (s < 0.0)
		f += a->topout_rate_n_per_m * s;
	else if (s > a->spring.wheel_travel_m)
		f += a->bumpstop_rate_n_per_m * (s - a->spring.wheel_travel_m);
	return f;
}

static double static_travel(const struct sim_axle_params *a, double load_n)
{
	double lo = -0.2, hi = a->spring.wheel_travel_m + 0.2;

	for (int k = 0; k < 200 && hi - lo > 1e-12; k++) {
		double mid = 0.5 * (lo + hi);

		if (static_force(a, mid) < load_n)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

int sim_vehicle_init(struct sim_vehicle *v, const struct sim_vehicle_params *p,
		     const struct sim_road *r, double x_m,
		     const struct sim_damper_setting set[SIM_AXLES], double temp_c)
{
	double zs[SIM_AXLES], a, b;
	struct road_in rin;
	struct sim_err err;
	int rc;

	rc = sim_vehicle_params_check(p, &err);
	if (rc < 0)
		return rc;
	memset(v, 0, sizeof(*v));
	v->p = *p;
	static_loads(p, v->static_load_n, v->static_tyre_n, &a, &b);
	v->a_m = a;
	v->b_m = b;
	v->inertia_kgm2 =
		p->pitch_inertia_kgm2 > 0.0 ? p->pitch_inertia_kgm2 : p->sprung_mass_kg * a * b;
	v->x_m = x_m;
	for (int i = 0; i < SIM_AXLES; i++)
		sim_damper_init(&v->damper[i], &p->axle[i].damper, &set[i], temp_c);
	road_at(v, r, x_m, 0.0, &rin);
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sim_axle_params *ax = &p->axle[i];
		double s = static_travel(ax, v->static_load_n[i]), zu = rin.z[i];

		v->static_travel_m[i] = s;
		if (ax->unsprung_mass_kg > 0.0) {
			zu -= v->static_tyre_n[i] / ax->tyre_rate_n_per_m;
			v->st.zu_m[i] = zu;
		}
		zs[i] = zu - s;
	}
	v->st.theta_rad = (zs[SIM_FRONT] - zs[SIM_REAR]) / p->wheelbase_m;
	v->st.z_m = zs[SIM_FRONT] - a * v->st.theta_rad;
	observe(v, r);
	return 0;
}

void sim_vehicle_step(struct sim_vehicle *v, const struct sim_road *r, double dt_s,
		      double speed_m_per_s, double accel_m_per_s2)
{
	double y[Y_N], k1[Y_N], k2[Y_N], k3[Y_N], k4[Y_N], t[Y_N];
	struct road_in r0, rh, r1;
	double x = v->x_m;

	v->speed_m_per_s = speed_m_per_s;
	v->accel_m_per_s2 = accel_m_per_s2;
	road_at(v, r, x, speed_m_per_s, &r0);
	road_at(v, r, x + 0.5 * dt_s * speed_m_per_s, speed_m_per_s, &rh);
	road_at(v, r, x + dt_s * speed_m_per_s, speed_m_per_s, &r1);
	state_to_y(&v->st, y);
	deriv(v, y, &r0, accel_m_per_s2, k1, NULL);
	for (int j = 0; j < Y_N; j++)
		t[j] = y[j] + 0.5 * dt_s * k1[j];
	deriv(v, t, &rh, accel_m_per_s2, k2, NULL);
	for (int j = 0; j < Y_N; j++)
		t[j] = y[j] + 0.5 * dt_s * k2[j];
	deriv(v, t, &rh, accel_m_per_s2, k3, NULL);
	for (int j = 0; j < Y_N; j++)
		t[j] = y[j] + dt_s * k3[j];
	deriv(v, t, &r1, accel_m_per_s2, k4, NULL);
	for (int j = 0; j < Y_N; j++)
		y[j] += dt_s / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
	y_to_state(y, &v->st);
	v->x_m = x + dt_s * speed_m_per_s;
	v->t_s += dt_s;
	for (int i = 0; i < SIM_AXLES; i++)
		sim_damper_advance(&v->damper[i], dt_s);
	observe(v, r);
}

double sim_vehicle_energy_j(const struct sim_vehicle *v, const struct sim_vehicle_state *st,
			    const struct sim_road *r)
{
	const struct sim_vehicle_params *p = &v->p;
	double zs[SIM_AXLES], e;
	struct road_in rin;

	road_at(v, r, v->x_m, 0.0, &rin);
	zs[SIM_FRONT] = st->z_m + v->a_m * st->theta_rad;
	zs[SIM_REAR] = st->z_m - v->b_m * st->theta_rad;
	e = 0.5 * p->sprung_mass_kg * st->vz_m_per_s * st->vz_m_per_s +
	    0.5 * v->inertia_kgm2 * st->vtheta_rad_per_s * st->vtheta_rad_per_s +
	    p->sprung_mass_kg * SIM_G * st->z_m;
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sim_axle_params *a = &p->axle[i];
		bool rigid = a->unsprung_mass_kg <= 0.0;
		double zu = rigid ? rin.z[i] : st->zu_m[i];
		double s = zu - zs[i], travel = a->spring.wheel_travel_m, d = rin.z[i] - zu;

		if (!rigid) {
			e += 0.5 * a->unsprung_mass_kg * st->vu_m_per_s[i] * st->vu_m_per_s[i] +
			     a->unsprung_mass_kg * SIM_G * zu;
			if (d > 0.0)
				e += 0.5 * a->tyre_rate_n_per_m * d * d;
		}
		if (s > 0.0)
			e += spring_energy_j(&a->spring, s);
		else
			e += spring_force_n(&a->spring, 0.0) * s;
		if (s < 0.0)
			e += 0.5 * a->topout_rate_n_per_m * s * s;
		else if (s > travel)
			e += 0.5 * a->bumpstop_rate_n_per_m * (s - travel) * (s - travel);
	}
	return e;
}
