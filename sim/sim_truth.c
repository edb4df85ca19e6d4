/* SPDX-License-Identifier: MIT */
/*
 * The advisory against ground truth: the core and the advisory fed from the simulated
 * vehicle as the daemon would feed them, the comparison and the verdict. Simulated time only;
 * output only in the print functions and sim_truth_main.
 */
#include "sim/sim_truth.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_args.h"
#include "sim/sim_offline.h"

struct adv_params sim_truth_adv_params(const struct sim_vehicle_params *vp)
{
	struct adv_params p = adv_params_default();

	for (int i = 0; i < SIM_AXLES; i++)
		p.setup[i].model = vp->axle[i].spring;
	return p;
}

void sim_truth_ctl_params(const struct sim_vehicle_params *vp, struct ctl_params *ret)
{
	double m_tot = sim_vehicle_total_mass_kg(vp);

	ctl_params_default(ret);
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sim_axle_params *a = &vp->axle[i];
		double share = i == SIM_REAR ? vp->rear_load_share : 1.0 - vp->rear_load_share;

		double sprung_kg = m_tot * share - a->unsprung_mass_kg;
		/* the wheel rate at the static travel, where the ride is */
		double sag_m = spring_travel_at_force_m(&a->spring, sprung_kg * SIM_G);

		ret->tyre_rate_n_per_mm[i] = a->tyre_rate_n_per_m * 1e-3;
		ret->wheel_rate_n_per_mm[i] = spring_rate_n_per_m(&a->spring, sag_m) * 1e-3;
		ret->unsprung_mass_kg[i] = a->unsprung_mass_kg;
		ret->sprung_mass_kg[i] = sprung_kg;
	}
}

void sim_truth_ctl_params_vehicle(const struct sim_vehicle_params *vp, struct ctl_params *p)
{
	sim_truth_ctl_params(vp, p);
	p->ad_mass_kg = sim_vehicle_total_mass_kg(vp);
	p->ad_cg_height_m = vp->cg_height_m;
	p->ad_wheelbase_m = vp->wheelbase_m;
	p->ad_full_n = ctl_params_ad_full_n(p);
	/* the simulator's 0 is the decoupled body, I = m a b = L^2 m_f m_r / m */
	double mf = p->sprung_mass_kg[SIM_FRONT], mr = p->sprung_mass_kg[SIM_REAR];

	p->pitch_inertia_kgm2 = vp->pitch_inertia_kgm2 > 0.0
					? vp->pitch_inertia_kgm2
					: vp->wheelbase_m * vp->wheelbase_m * mf * mr / (mf + mr);
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sim_axle_params *ax = &vp->axle[i];
		const struct sim_damper_params *dp = &ax->damper;
		struct ctl_axle_params *a = &p->axle[i];
		struct ctl_damper_params *d = &a->damper;
		double lr = ax->spring.lr.kind == SPRING_LR_CONST ? ax->spring.lr.ratio : 1.0;
		double lr2 = lr * lr;
		int sig = i == SIM_FRONT ? CTL_SIG_STROKE0 : CTL_SIG_STROKE1;

		a->travel_mm = ax->spring.wheel_travel_m * 1e3;
		a->leverage_ratio = a->stroke_kind == CTL_STROKE_SHOCK ? lr : 1.0;
		p->sig[sig].max = a->travel_mm / a->leverage_ratio;
		d->n_map = 2;
		d->map_setting[0] = d->act_min;
		d->map_setting[1] = d->act_max;
		d->map_comp_ns_m[0] = dp->comp_low_min_ns_per_m / lr2;
		d->map_comp_ns_m[1] = dp->comp_low_max_ns_per_m / lr2;
		d->map_reb_ns_m[0] = dp->reb_min_ns_per_m / lr2;
		d->map_reb_ns_m[1] = dp->reb_max_ns_per_m / lr2;
		d->c_min_ns_m = (d->map_comp_ns_m[0] + d->map_reb_ns_m[0]) / 2.0;
		d->c_max_ns_m = (d->map_comp_ns_m[1] + d->map_reb_ns_m[1]) / 2.0;
	}
}

static const char *const kind_names[SIM_TRUTH_KINDS] = {
	"steady", "bump", "pothole", "curb", "braking", "speed change", "mixed",
};

const char *sim_truth_kind_name(enum sim_truth_kind k)
{
	return k < SIM_TRUTH_KINDS ? kind_names[k] : "?";
}

static void kind_add(enum sim_truth_kind *k, enum sim_truth_kind e)
{
	*k = *k == SIM_TRUTH_STEADY || *k == e ? e : SIM_TRUTH_MIXED;
}

static bool in_seg(double x_m, double start_m, double length_m)
{
	return x_m >= start_m && x_m < start_m + length_m;
}

enum sim_truth_kind sim_truth_kind_of(const struct sim_scenario *sc, double start_m,
				      double length_m)
{
	enum sim_truth_kind k = SIM_TRUTH_STEADY;

	for (size_t i = 0; i < sc->road.n; i++) {
		const struct sim_road_seg *g = &sc->road.seg[i];

		if (!in_seg(g->start_m, start_m, length_m))
			continue;
		if (g->kind == SIM_ROAD_BUMP)
			kind_add(&k, SIM_TRUTH_BUMP);
		else if (g->kind == SIM_ROAD_POTHOLE)
			kind_add(&k, SIM_TRUTH_POTHOLE);
		else if (g->kind == SIM_ROAD_CURB_DROP)
			kind_add(&k, SIM_TRUTH_CURB);
	}
	for (size_t b = 0; b < sc->n_brake; b++)
		if (in_seg(sc->brake[b].start_m, start_m, length_m))
			kind_add(&k, SIM_TRUTH_BRAKING);
	/* a change of speed; in a segment with a braking, its ramps and the way back up */
	for (size_t i = 1; i < sc->n_speed && k != SIM_TRUTH_BRAKING; i++)
		if (in_seg(sc->speed[i].at_m, start_m, length_m) &&
		    fabs(sc->speed[i].speed_m_per_s - sc->speed[i - 1].speed_m_per_s) >= 0.1)
			kind_add(&k, SIM_TRUTH_SPEED_CHANGE);
	return k;
}

int sim_truth_set_speed(struct sim_scenario *sc, double kph)
{
	if (!(kph >= 1.0 && kph <= 200.0) || !sc->n_speed || !(sc->speed[0].speed_m_per_s > 0.0))
		return -EINVAL;
	if (sc->n_speed == 1 && !sc->n_brake)
		return sim_scenario_set_speed(sc, kph);
	double f = kph / 3.6 / sc->speed[0].speed_m_per_s;

	for (size_t i = 0; i < sc->n_speed; i++)
		sc->speed[i].speed_m_per_s *= f;
	for (size_t b = 0; b < sc->n_brake; b++) {
		struct sim_brake_event *e = &sc->brake[b];

		e->to_m_per_s *= f;
		/* the ramp: the point at the start, then the one where the target is reached */
		for (size_t i = 0; i + 1 < sc->n_speed; i++) {
			double v0 = sc->speed[i].speed_m_per_s;

			if (fabs(sc->speed[i].at_m - e->start_m) > 1e-9)
				continue;
			sc->speed[i + 1].at_m =
				e->start_m + (v0 * v0 - e->to_m_per_s * e->to_m_per_s) /
						     (2.0 * e->decel_m_per_s2);
			if (i + 2 < sc->n_speed && sc->speed[i + 1].at_m >= sc->speed[i + 2].at_m)
				return -EINVAL;
			break;
		}
	}
	return 0;
}

/* The random segment under x_m (the last added, as sim_road_class_at), or -1. */
static int seg_at(const struct sim_truth_result *res, double x_m)
{
	for (int k = (int)res->n_seg - 1; k >= 0; k--)
		if (x_m >= res->seg[k].start_m && x_m < res->seg[k].start_m + res->seg[k].length_m)
			return k;
	return -1;
}

/* suspd_feed_adv(): the core's conditioned output as one advisory sample. */
static void feed_adv(struct sim_truth_run *r, uint64_t now)
{
	const struct ctl_output *o = &r->ctl.out;
	const struct ctl_inputs *in = &r->ctl.in;
	struct adv_sample s = { .t_us = now };

	if (in->n_sample[CTL_SIG_BRAKE])
		r->brake_on =
			in->sample[CTL_SIG_BRAKE][in->n_sample[CTL_SIG_BRAKE] - 1].value > 0.5;
	if (!o->speed_valid)
		return;
	for (int i = 0; i < ADV_AXLES && i < o->n_axles; i++) {
		s.travel_mm[i] = o->axle[i].travel_mm;
		s.velocity_mm_per_s[i] = o->axle[i].wheel_vel_mm_s;
		s.valid[i] = o->axle[i].valid;
		s.oil_c[i] = o->axle[i].oil_temp_c;
	}
	s.speed_kph = o->speed_kph;
	s.brake = r->brake_on;
	s.decel_m_per_s2 = -o->accel_m_s2;
	(void)adv_feed(&r->adv, &s);
}

/* Time on the segment under the front wheel, once the estimator had time to settle on it. */
static void judge(struct sim_truth_run *r, const struct sim_sensors *s, double dt_s)
{
	int k = seg_at(&r->res, s->distance_m);
	struct sim_truth_seg *g;
	double v = s->speed_kph / 3.6;

	if (k < 0 || v <= 0.0)
		return;
	g = &r->res.seg[k];
	/* the distance the settle takes at the present speed */
	if (s->distance_m - g->start_m < SIM_TRUTH_SETTLE_TAU * r->tau_s * v)
		return;
	g->judged_s += dt_s;
	g->class_s[r->ctl.out.road_class < SIM_TRUTH_CLASS_UNKNOWN ? r->ctl.out.road_class
								   : SIM_TRUTH_CLASS_UNKNOWN] +=
		dt_s;
	g->gd_sum_m3_s += r->ctl.out.road_gd_m3 * dt_s;
}

static int truth_callback(void *ctx, const struct sim_sensors *s,
			  struct sim_damper_setting ret[SIM_AXLES], int *ret_mode)
{
	struct sim_truth_run *r = ctx;
	struct sim_sensors sh = *s;
	uint64_t now;
	int rc;

	/* one time line for the core and the advisory across the standstill and the ride */
	sh.now_us += r->t_offset_us;
	now = SIM_CTL_T0_US + sh.now_us;
	rc = sim_ctl_callback(&r->ctl, &sh, ret, ret_mode);
	if (rc < 0)
		return rc;
	feed_adv(r, now);
	if (r->last_us && r->sc)
		judge(r, s, (double)(now - r->last_us) * 1e-6);
	r->last_us = now;
	return 0;
}

/*
 * Standing with the rider on: released alternately from a push down and from a lift (the L2
 * and L3 of the Race Tech method), each followed by a still period. Time runs on from 0.
 */
static int stand(struct sim_truth_run *r, const struct sim_scenario *sc,
		 const struct sim_vehicle_params *vp, uint64_t *ret_us)
{
	const uint64_t dt_us = (uint64_t)llround(SIM_VEHICLE_DT_S * 1e6);
	const uint64_t hold_us = (uint64_t)llround(SIM_TRUTH_RELEASE_S * 1e6);
	struct sim_damper_setting set[SIM_AXLES];
	struct sim_vehicle v;
	uint64_t now = 0, next_ctl = 0;
	int rc, mode;

	for (int i = 0; i < SIM_AXLES; i++)
		set[i] = r->ctl.cmd[i];
	rc = sim_vehicle_init(&v, vp, &sc->road, 0.0, set, sc->temp_c);
	if (rc < 0)
		return rc;
	for (int k = 0; k < SIM_TRUTH_RELEASES; k++) {
		/* body pushed down (even k) or lifted, wheels where they were, at rest */
		v.st.z_m += (k % 2 ? 1.0 : -1.0) * SIM_TRUTH_PUSH_MM * 1e-3;
		v.st.vz_m_per_s = 0.0;
		for (uint64_t end = now + hold_us; now < end; now += dt_us) {
			if (now >= next_ctl) {
				struct sim_sensors s;

				sim_offline_sensors(&v, sc, now, 0.0, &s);
				rc = truth_callback(r, &s, set, &mode);
				if (rc < 0)
					return rc;
				for (int i = 0; i < SIM_AXLES; i++)
					sim_damper_command(&v.damper[i], &set[i]);
				next_ctl += SIM_CTL_PERIOD_US;
			}
			sim_vehicle_step(&v, &sc->road, SIM_VEHICLE_DT_S, 0.0, 0.0);
		}
	}
	*ret_us = now;
	return 0;
}

int sim_truth_ride(struct sim_truth_run *r, const struct sim_scenario *sc,
		   const struct sim_vehicle_params *vp, bool standstill, uint64_t noise_seed)
{
	struct adv_params ap = sim_truth_adv_params(vp);
	struct sim_offline_opts o;
	struct ctl_params cp;
	struct sim_metrics m;
	struct adv_report rep;
	int rc;

	memset(r, 0, sizeof(*r));
	sim_truth_ctl_params(vp, &cp);
	rc = sim_ctl_init(&r->ctl, &cp, noise_seed);
	if (rc < 0)
		return rc;
	rc = adv_init(&r->adv, &ap);
	if (rc < 0)
		return rc;
	r->tau_s = cp.rough_tau_s;
	for (size_t i = 0; i < sc->road.n && r->res.n_seg < SIM_TRUTH_SEGS_MAX; i++) {
		const struct sim_road_seg *g = &sc->road.seg[i];

		if (g->kind != SIM_ROAD_ISO)
			continue;
		r->res.seg[r->res.n_seg++] = (struct sim_truth_seg){
			.start_m = g->start_m,
			.length_m = g->length_m,
			.kind = sim_truth_kind_of(sc, g->start_m, g->length_m),
			.true_class = g->cls,
			.est_class = -1,
		};
	}
	if (standstill) {
		rc = stand(r, sc, vp, &r->t_offset_us);
		if (rc < 0)
			return rc;
	}
	r->sc = sc;
	r->last_us = 0;
	sim_ctl_opts(&r->ctl, &o);
	o.ctl = truth_callback;
	o.ctl_ctx = r;
	rc = sim_offline_run(sc, vp, &o, &m);
	if (rc < 0)
		return rc;
	adv_report(&r->adv, &rep);
	for (int i = 0; i < SIM_AXLES; i++) {
		r->res.true_sag_mm[i] = m.sag_mm[i];
		r->res.rider[i] = rep.rider[i];
		r->res.standstill[i] = sag_est_rider_standstill(&r->adv.est[i], &ap.est);
		r->res.riding[i] = sag_est_riding(&r->adv.est[i], &ap.est);
	}
	for (size_t k = 0; k < r->res.n_seg; k++) {
		struct sim_truth_seg *g = &r->res.seg[k];
		double best = 0.0;

		if (g->judged_s < SIM_TRUTH_MIN_JUDGE_S)
			continue;
		for (int c = 0; c <= SIM_TRUTH_CLASS_UNKNOWN; c++)
			if (g->class_s[c] > best) {
				best = g->class_s[c];
				g->est_class = c == SIM_TRUTH_CLASS_UNKNOWN ? -1 : c;
			}
	}
	return 0;
}

void sim_truth_verdict_init(struct sim_truth_verdict *v)
{
	memset(v, 0, sizeof(*v));
}

void sim_truth_verdict_add(struct sim_truth_verdict *v, const struct sim_truth_result *res)
{
	v->runs++;
	for (int i = 0; i < SIM_AXLES; i++) {
		double err = res->rider[i].valid
				     ? fabs(res->rider[i].sag_m * 1e3 - res->true_sag_mm[i])
				     : INFINITY;

		v->sag_checked++;
		if (err <= SIM_TRUTH_SAG_TOL_MM)
			v->sag_ok++;
		if (err > v->sag_worst_mm)
			v->sag_worst_mm = err;
	}
	for (size_t k = 0; k < res->n_seg; k++) {
		const struct sim_truth_seg *g = &res->seg[k];
		/* a judged segment without an estimate counts as far off */
		int off = g->est_class < 0 ? 8 : abs(g->est_class - g->true_class);

		if (g->judged_s < SIM_TRUTH_MIN_JUDGE_S) {
			v->skipped++;
			continue;
		}
		v->segs++;
		v->exact += off == 0;
		v->near += off <= 1;
		if (g->kind < SIM_TRUTH_KINDS) {
			v->kind_segs[g->kind]++;
			v->kind_exact[g->kind] += off == 0;
			v->kind_near[g->kind] += off <= 1;
		}
		if (off > v->worst_class_off)
			v->worst_class_off = off;
	}
}

bool sim_truth_verdict_finish(struct sim_truth_verdict *v)
{
	v->pass = v->runs > 0 && v->sag_ok == v->sag_checked && v->segs > 0 &&
		  (double)v->exact >= SIM_TRUTH_EXACT_FRAC * (double)v->segs && v->near == v->segs;
	return v->pass;
}

static char class_letter(int c)
{
	return c >= 0 && c < 8 ? (char)('A' + c) : '-';
}

void sim_truth_print(FILE *f, const char *label, const struct sim_truth_result *res)
{
	static const char *const axle[SIM_AXLES] = { "front", "rear" };

	for (int i = 0; i < SIM_AXLES; i++) {
		const struct sag_estimate *e = &res->rider[i];
		double err = e->valid ? e->sag_m * 1e3 - res->true_sag_mm[i] : NAN;

		fprintf(f,
			"%-24s sag %-5s true %6.2f mm est %6.2f mm (%+.2f, conf %.2f; "
			"standstill %s%.2f n %u, riding %s%.2f n %u) %s\n",
			label, axle[i], res->true_sag_mm[i], e->valid ? e->sag_m * 1e3 : NAN, err,
			e->confidence, res->standstill[i].valid ? "" : "-",
			res->standstill[i].sag_m * 1e3, res->standstill[i].n,
			res->riding[i].valid ? "" : "-", res->riding[i].sag_m * 1e3,
			res->riding[i].n,
			e->valid && fabs(err) <= SIM_TRUTH_SAG_TOL_MM ? "ok" : "FAIL");
	}
	for (size_t k = 0; k < res->n_seg; k++) {
		const struct sim_truth_seg *g = &res->seg[k];
		double gd = g->judged_s > 0.0 ? g->gd_sum_m3_s / g->judged_s : 0.0;
		int off = g->est_class < 0 ? 8 : abs(g->est_class - g->true_class);

		if (g->judged_s < SIM_TRUTH_MIN_JUDGE_S) {
			fprintf(f,
				"%-24s seg %5.0f-%-5.0f m %-12s true %c: judged %.1f s, skipped\n",
				label, g->start_m, g->start_m + g->length_m, kind_names[g->kind],
				class_letter(g->true_class), g->judged_s);
			continue;
		}
		fprintf(f,
			"%-24s seg %5.0f-%-5.0f m %-12s true %c est %c (%.0f %% of %.1f s; G_d "
			"%.3g "
			"m^3 = %+.2f classes) %s\n",
			label, g->start_m, g->start_m + g->length_m, kind_names[g->kind],
			class_letter(g->true_class), class_letter(g->est_class),
			g->est_class >= 0 ? 100.0 * g->class_s[g->est_class] / g->judged_s : 0.0,
			g->judged_s, gd,
			gd > 0.0 ? 0.5 * log2(gd / (16e-6 * pow(4.0, g->true_class))) : NAN,
			off == 0   ? "exact"
			: off == 1 ? "one off"
				   : "FAIL");
	}
}

void sim_truth_print_verdict(FILE *f, const struct sim_truth_verdict *v)
{
	for (int k = 0; k < SIM_TRUTH_KINDS; k++)
		if (v->kind_segs[k])
			fprintf(f,
				"truth: road class on %s segments: exact %u/%u (%.1f %%), within "
				"one "
				"%u/%u\n",
				kind_names[k], v->kind_exact[k], v->kind_segs[k],
				100.0 * v->kind_exact[k] / v->kind_segs[k], v->kind_near[k],
				v->kind_segs[k]);
	fprintf(f,
		"truth: sag within %.1f mm %u/%u (worst %.2f mm); road class exact %u/%u "
		"(%.1f %%, need %.0f %%), within one %u/%u, worst %d off, %u skipped; %s\n",
		SIM_TRUTH_SAG_TOL_MM, v->sag_ok, v->sag_checked, v->sag_worst_mm, v->exact, v->segs,
		v->segs ? 100.0 * v->exact / v->segs : 0.0, 100.0 * SIM_TRUTH_EXACT_FRAC, v->near,
		v->segs, v->worst_class_off, v->skipped, v->pass ? "PASS" : "FAIL");
}

/* The shipped matrix: scenario, speeds, seeds. */
static const char *const truth_scenarios[] = { "truth-classes.scn", "truth-rough.scn",
					       "truth-events.scn" };
static const double truth_speeds_kph[] = { 10.0, 20.0, 30.0, 45.0 };
static const uint64_t truth_seeds[] = { 1, 2, 3 };

/* kph 0 keeps the scenario's speed profile and seed 0 its seeds. */
static int truth_one(const char *path, double kph, uint64_t seed, bool standstill, bool report,
		     FILE *out, FILE *err, struct sim_truth_verdict *v)
{
	static struct sim_truth_run run;
	struct sim_vehicle_params vp;
	struct sim_err e = { 0 };
	struct sim_scenario sc;
	char label[64];
	int rc;

	rc = sim_scenario_load(path, &sc, &e);
	if (rc < 0) {
		fprintf(err, "scooter-sim: %s:%d: %s\n", path, e.line, e.msg);
		return rc;
	}
	if (seed) {
		sc.seed = seed;
		for (size_t i = 0; i < sc.road.n; i++)
			sc.road.seg[i].seed = seed * 100 + i;
	}
	rc = kph > 0.0 ? sim_truth_set_speed(&sc, kph) : 0;
	if (rc == 0)
		rc = sim_vehicle_params_load(sc.vehicle, &vp, &e);
	if (rc == 0)
		rc = sim_scenario_build(&sc);
	if (rc == 0)
		rc = sim_truth_ride(&run, &sc, &vp, standstill, seed ? seed : sc.seed);
	if (rc < 0) {
		fprintf(err, "scooter-sim: truth %s at %g km/h, seed %llu: %s\n", path, kph,
			(unsigned long long)seed, strerror(-rc));
	} else {
		const char *base = strrchr(path, '/');

		if (kph > 0.0)
			snprintf(label, sizeof(label), "%s %2.0fkph s%llu", base ? base + 1 : path,
				 kph, (unsigned long long)seed);
		else
			snprintf(label, sizeof(label), "%s", base ? base + 1 : path);
		sim_truth_print(out, label, &run.res);
		sim_truth_verdict_add(v, &run.res);
		if (report) {
			static char text[8192];
			struct adv_report rep;

			adv_report(&run.adv, &rep);
			adv_report_text(&rep, text, sizeof(text));
			fprintf(out, "advisory report:\n%s", text);
		}
	}
	sim_scenario_free(&sc);
	return rc;
}

static void truth_usage(FILE *f)
{
	fprintf(f, "usage: scooter-sim truth [--dir SCENARIO_DIR] [--quick]\n"
		   "                         [--scenario FILE [--no-standstill]]\n"
		   "  the advisory (sag, preload) against the simulator's truth over the truth\n"
		   "  scenarios, speeds and seeds; exit 1 when the verdict fails\n"
		   "  --quick     two speeds and one seed\n"
		   "  --scenario FILE  one scenario, with its advisory report\n"
		   "  --no-standstill  with --scenario: no standstill sag measurement first\n");
}

int sim_truth_main(int argc, char **argv, FILE *out, FILE *err)
{
	static const struct option opts[] = {
		{ "dir", required_argument, NULL, 'd' },
		{ "quick", no_argument, NULL, 'q' },
		{ "scenario", required_argument, NULL, 's' },
		{ "no-standstill", no_argument, NULL, 'n' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 },
	};
	const char *dir = "sim/scenarios", *one = NULL;
	struct sim_truth_verdict v;
	bool quick = false, standstill = true;
	char path[512];
	int c;

	optind = 1;
	opterr = 0;
	while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
		if (c == 'd') {
			dir = optarg;
		} else if (c == 'q') {
			quick = true;
		} else if (c == 's') {
			one = optarg;
		} else if (c == 'n') {
			standstill = false;
		} else if (c == 'h') {
			truth_usage(out);
			return 0;
		} else if (c == 'V') {
			sim_args_version(out);
			return 0;
		} else {
			fprintf(err, "scooter-sim truth: unknown option '%s'\n", argv[optind - 1]);
			truth_usage(err);
			return 2;
		}
	}
	if (optind != argc) {
		fprintf(err, "scooter-sim truth: unexpected argument '%s'\n", argv[optind]);
		return 2;
	}
	sim_truth_verdict_init(&v);
	if (one) {
		if (truth_one(one, 0.0, 0, standstill, true, out, err, &v) < 0)
			return 1;
		sim_truth_verdict_finish(&v);
		sim_truth_print_verdict(out, &v);
		return v.pass ? 0 : 1;
	}
	for (size_t s = 0; s < sizeof(truth_scenarios) / sizeof(truth_scenarios[0]); s++)
		for (size_t k = 0; k < sizeof(truth_speeds_kph) / sizeof(truth_speeds_kph[0]); k++)
			for (size_t i = 0; i < (quick ? 1 : sizeof(truth_seeds) / sizeof(uint64_t));
			     i++) {
				if (quick && k != 0 && k != 3)
					continue;
				snprintf(path, sizeof(path), "%s/%s", dir, truth_scenarios[s]);
				if (truth_one(path, truth_speeds_kph[k], truth_seeds[i], true,
					      false, out, err, &v) < 0)
					return 1;
			}
	sim_truth_verdict_finish(&v);
	sim_truth_print_verdict(out, &v);
	return v.pass ? 0 : 1;
}
