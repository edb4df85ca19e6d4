/* SPDX-License-Identifier: MIT */
/*
 * The calibration's set, vehicle, knobs, objective and figures (see sim_tune.h). No I/O.
 */
#include "sim/sim_tune.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim_rng.h"
#include "sim/sim_sweep.h"

const double sim_tune_speeds_kph[SIM_TUNE_N_SPEEDS] = { 10.0, 17.0, 25.0, 35.0, 45.0 };
const char *const sim_tune_scen_names[SIM_TUNE_SCEN] = { "random", "bump", "pothole", "curb",
							 "braking" };

static const char *const gain_keys[] = { "sky_damping_ratio", "ground_damping_ratio",
					 "mix_cross_frac", "sky_vrel_rms_ratio",
					 "preview_pitch_ratio" };

const char *sim_tune_gain_key(enum sim_tune_gain g)
{
	return (size_t)g < sizeof(gain_keys) / sizeof(gain_keys[0]) ? gain_keys[g] : "?";
}

int sim_tune_design(uint64_t seed, uint32_t class_mask, struct sim_tune_cell *cells)
{
	struct sim_rng r;
	int n = 0;

	if (!(class_mask & 0x1fu))
		return -EINVAL;
	sim_rng_seed(&r, seed);
	for (int cls = 0; cls < 5; cls++) {
		if (!(class_mask & (1u << cls)))
			continue;
		for (int sc = 0; sc < SIM_TUNE_SCEN; sc++) {
			/* two different speeds, 1 or 2 places apart on the list, and a coin for
			 * which one trains */
			size_t a = (size_t)(sim_rng_next(&r) % SIM_TUNE_N_SPEEDS);
			size_t b = (a + 1 + (size_t)(sim_rng_next(&r) % 2)) % SIM_TUNE_N_SPEEDS;
			bool a_trains = sim_rng_next(&r) & 1;

			for (int k = 0; k < 2; k++, n++) {
				cells[n] = (struct sim_tune_cell){
					.cls = cls,
					.speed_kph = sim_tune_speeds_kph[k ? b : a],
					.scenario = sc,
					.seed = sim_rng_next(&r) >> 16,
					.train = k ? !a_trains : a_trains,
				};
			}
		}
	}
	cells[n] = (struct sim_tune_cell){ .cls = -1,
					   .speed_kph = SIM_TUNE_CURB_KPH,
					   .scenario = 3,
					   .seed = seed,
					   .train = true,
					   .constraint = true };
	return n + 1;
}

static double ratio_or(double num, double den, double fallback)
{
	return den > 0.0 ? num / den : fallback;
}

int sim_tune_vehicle_of_conf(const struct conf *c, const struct sim_vehicle_params *base,
			     struct sim_vehicle_params *ret, char *msg, size_t msg_len)
{
	const struct ctl_params *p = &c->ctl;
	struct sim_vehicle_params v = *base;
	struct sim_err err = { 0 };
	double m = p->ad_mass_kg;

	snprintf(v.name, sizeof(v.name), "configured");
	v.sprung_mass_kg = m - p->unsprung_mass_kg[0] - p->unsprung_mass_kg[1];
	/* the configured inertia, else the base vehicle's scaled by mass and wheelbase squared */
	v.pitch_inertia_kgm2 =
		p->pitch_inertia_kgm2 > 0.0
			? p->pitch_inertia_kgm2
			: base->pitch_inertia_kgm2 *
				  ratio_or(m, sim_vehicle_total_mass_kg(base), 1.0) *
				  pow(ratio_or(p->ad_wheelbase_m, base->wheelbase_m, 1.0), 2);
	v.rider_point_m = base->rider_point_m * ratio_or(p->ad_wheelbase_m, base->wheelbase_m, 1.0);
	v.wheelbase_m = p->ad_wheelbase_m;
	v.cg_height_m = p->ad_cg_height_m;
	v.rear_load_share = 1.0 - c->front_load_pct / 100.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		const struct ctl_damper_params *d = &p->axle[i].damper;
		const struct sim_damper_params *bd = &base->axle[i].damper;
		struct sim_axle_params *a = &v.axle[i];
		double lr2, hi_lo_min, hi_lo_max;
		size_t last = d->n_map >= 2 ? d->n_map - 1 : 0;

		a->unsprung_mass_kg = p->unsprung_mass_kg[i];
		if (p->tyre_rate_n_per_mm[i] > 0.0)
			a->tyre_rate_n_per_m = p->tyre_rate_n_per_mm[i] * 1e3;
		a->spring = c->adv.setup[i].model;
		a->spring.wheel_travel_m = p->axle[i].travel_mm * 1e-3;
		lr2 = a->spring.lr.kind == SPRING_LR_CONST
			      ? a->spring.lr.ratio * a->spring.lr.ratio
			      : p->axle[i].leverage_ratio * p->axle[i].leverage_ratio;
		hi_lo_min = bd->comp_high_min_ns_per_m / bd->comp_low_min_ns_per_m;
		hi_lo_max = bd->comp_high_max_ns_per_m / bd->comp_low_max_ns_per_m;
		if (d->n_map >= 2) {
			a->damper.comp_low_min_ns_per_m = d->map_comp_ns_m[0] * lr2;
			a->damper.comp_low_max_ns_per_m = d->map_comp_ns_m[last] * lr2;
			a->damper.reb_min_ns_per_m = d->map_reb_ns_m[0] * lr2;
			a->damper.reb_max_ns_per_m = d->map_reb_ns_m[last] * lr2;
		} else {
			a->damper.comp_low_min_ns_per_m = d->c_min_ns_m * lr2;
			a->damper.comp_low_max_ns_per_m = d->c_max_ns_m * lr2;
			a->damper.reb_min_ns_per_m = d->c_min_ns_m * lr2;
			a->damper.reb_max_ns_per_m = d->c_max_ns_m * lr2;
		}
		a->damper.comp_high_min_ns_per_m = a->damper.comp_low_min_ns_per_m * hi_lo_min;
		a->damper.comp_high_max_ns_per_m = a->damper.comp_low_max_ns_per_m * hi_lo_max;
	}
	if (sim_vehicle_params_check(&v, &err) < 0) {
		snprintf(msg, msg_len, "the configured vehicle does not fit the simulator: %s",
			 err.msg);
		return -EINVAL;
	}
	*ret = v;
	return 0;
}

static double *knob_ptr(struct ctl_params *p, int i, enum sim_tune_gain g)
{
	struct ctl_axle_params *a = &p->axle[i];

	return g == SIM_TUNE_SKY      ? &a->sky_damping_ratio
	       : g == SIM_TUNE_GROUND ? &a->ground_damping_ratio
	       : g == SIM_TUNE_CROSS  ? &a->mix_cross_frac
	       : g == SIM_TUNE_PITCH  ? &p->preview_pitch_ratio
				      : &a->sky_vrel_rms_ratio;
}

/* A knob's value in p (a copy: knob_ptr serves both reading and writing). */
static double knob_value(const struct ctl_params *p, int i, enum sim_tune_gain g)
{
	struct ctl_params q = *p;

	return *knob_ptr(&q, i, g);
}

static bool law_uses(enum ctl_law law, enum sim_tune_gain g)
{
	switch (law) {
	case CTL_LAW_SKYHOOK:
		return g == SIM_TUNE_SKY;
	case CTL_LAW_SKYHOOK_SPLIT:
		return g == SIM_TUNE_SKY || g == SIM_TUNE_VREL_RMS || g == SIM_TUNE_PITCH;
	case CTL_LAW_GROUNDHOOK:
		return g == SIM_TUNE_GROUND;
	case CTL_LAW_SH_ADD_SPLIT:
		return g == SIM_TUNE_SKY || g == SIM_TUNE_CROSS || g == SIM_TUNE_VREL_RMS ||
		       g == SIM_TUNE_PITCH;
	case CTL_LAW_NONE:
	case CTL_LAW_ADD:
		return false;
	}
	return false;
}

int sim_tune_knobs(const struct ctl_params *p, struct sim_tune_knob *ret, char *msg, size_t msg_len)
{
	static const double lo[] = { 0.2, 0.1, 0.0, 0.0, 0.0 }, hi[] = { 3.0, 3.0, 1.0, 3.0, 2.0 };
	static const char *const axle_names[] = { "front", "rear" };
	int n = 0;

	for (int i = 0; i < SIM_AXLES; i++) {
		for (int g = SIM_TUNE_SKY; g <= SIM_TUNE_PITCH; g++) {
			double x0 = knob_value(p, i, (enum sim_tune_gain)g);

			if (!law_uses((enum ctl_law)p->axle[i].law, (enum sim_tune_gain)g))
				continue;
			if (g == SIM_TUNE_PITCH && (i != 0 || !ctl_params_pitch_possible(p)))
				continue;
			/* a crossover fraction or an RMS floor of 0 is a valid ratio; a damping
			 * ratio of 0 means the absolute gain is configured instead */
			if ((g == SIM_TUNE_SKY || g == SIM_TUNE_GROUND) && !(x0 > 0.0)) {
				snprintf(msg, msg_len,
					 "vehicle.%s.%s is off: the configuration gives the "
					 "absolute gain (%s); set the ratio instead to tune it",
					 axle_names[i], gain_keys[g],
					 g == SIM_TUNE_SKY ? "c_sky_ns_m" : "c_ground_ns_m");
				return -EINVAL;
			}
			if (n >= SIM_OPT_MAX)
				return -EINVAL;
			ret[n] = (struct sim_tune_knob){ .axle = i,
							 .gain = (enum sim_tune_gain)g,
							 .lo = lo[g],
							 .hi = hi[g],
							 .x0 = fmin(hi[g], fmax(lo[g], x0)) };
			n++;
		}
	}
	return n;
}

void sim_tune_apply(const struct ctl_params *base, const struct sim_tune_knob *k, size_t n,
		    const double *x, struct ctl_params *ret)
{
	*ret = *base;
	for (size_t i = 0; i < n; i++)
		*knob_ptr(ret, k[i].axle, k[i].gain) = x[i];
	ctl_params_resolve(ret);
}

/* Sums over the rides of one half: j (a grid index) or the core (j == SIZE_MAX) or each
 * ride's best (j == SIM_BENCH_CELL_BEST - 1). */
#define CORE ((size_t)-2)
struct sums {
	double wk, acc, grip;
	uint32_t bo;
	double depth_mm; /* bottom-out depth (sim_metrics.bo_depth_mm), both axles */
	size_t n;
};

static const struct sim_bench_figs *figs_of(const struct sim_tune_cell *c, size_t j)
{
	return j == CORE ? &c->core : &c->fixed[j];
}

static void sum_half(const struct sim_tune_cell *cells, size_t n, bool train, size_t j,
		     struct sums *ret)
{
	memset(ret, 0, sizeof(*ret));
	for (size_t k = 0; k < n; k++) {
		const struct sim_tune_cell *c = &cells[k];

		if (c->train != train || c->constraint)
			continue;
		if (j == SIM_BENCH_CELL_BEST) {
			double wk = c->fixed[0].acc_wk_rms_m_per_s2,
			       acc = c->fixed[0].acc_rms_m_per_s2;
			double grip = c->fixed[0].grip_low_frac;
			uint32_t bo = c->fixed[0].bottom_outs;
			double depth = c->fixed[0].bo_depth_mm;

			for (size_t i = 1; i < c->n_fixed; i++) {
				wk = fmin(wk, c->fixed[i].acc_wk_rms_m_per_s2);
				acc = fmin(acc, c->fixed[i].acc_rms_m_per_s2);
				grip = fmin(grip, c->fixed[i].grip_low_frac);
				bo = bo < c->fixed[i].bottom_outs ? bo : c->fixed[i].bottom_outs;
				depth = fmin(depth, c->fixed[i].bo_depth_mm);
			}
			ret->wk += wk;
			ret->acc += acc;
			ret->grip += grip;
			ret->bo += bo;
			ret->depth_mm += depth;
		} else {
			const struct sim_bench_figs *f = figs_of(c, j);

			ret->wk += f->acc_wk_rms_m_per_s2;
			ret->acc += f->acc_rms_m_per_s2;
			ret->grip += f->grip_low_frac;
			ret->bo += f->bottom_outs;
			ret->depth_mm += f->bo_depth_mm;
		}
		ret->n++;
	}
}

static double score(const struct sums *x, const struct sums *best)
{
	double e = SIM_BENCH_GRIP_EPS * (double)x->n;

	return SIM_TUNE_W_COMFORT * (best->wk > 0.0 ? x->wk / best->wk : 1.0) +
	       SIM_TUNE_W_GRIP * (x->grip + e) / (best->grip + e);
}

size_t sim_tune_best_single(const struct sim_tune_cell *cells, size_t n)
{
	struct sums best, s;
	size_t n_fixed = 0, j_best = 0;
	double f_best = HUGE_VAL;

	for (size_t k = 0; k < n && !n_fixed; k++)
		n_fixed = cells[k].n_fixed;
	sum_half(cells, n, true, SIM_BENCH_CELL_BEST, &best);
	for (size_t j = 0; j < n_fixed; j++) {
		double f;

		sum_half(cells, n, true, j, &s);
		f = score(&s, &best);
		if (f < f_best) {
			f_best = f;
			j_best = j;
		}
	}
	return j_best;
}

static uint32_t curb_bottom_outs(const struct sim_tune_cell *cells, size_t n)
{
	uint32_t bo = 0;

	for (size_t k = 0; k < n; k++)
		if (cells[k].constraint)
			bo += cells[k].core.bottom_outs;
	return bo;
}

double sim_tune_objective(const struct sim_tune_cell *cells, size_t n, size_t j_single)
{
	struct sums best, core, single;

	sum_half(cells, n, true, SIM_BENCH_CELL_BEST, &best);
	sum_half(cells, n, true, CORE, &core);
	sum_half(cells, n, true, j_single, &single);
	return score(&core, &best) +
	       SIM_TUNE_P_DEPTH * fmax(0.0, core.depth_mm - single.depth_mm) /
		       (double)(core.n ? core.n : 1) +
	       SIM_TUNE_P_BOTTOM * (double)curb_bottom_outs(cells, n);
}

void sim_tune_figures(const struct sim_tune_cell *cells, size_t n, bool train, size_t j_single,
		      struct sim_tune_figs *ret)
{
	struct sums best, core, single;

	sum_half(cells, n, train, SIM_BENCH_CELL_BEST, &best);
	sum_half(cells, n, train, CORE, &core);
	sum_half(cells, n, train, j_single, &single);
	*ret = (struct sim_tune_figs){
		.n_cells = core.n,
		.wk_gain_single = sim_sweep_gain(single.wk, core.wk),
		.acc_gain_single = sim_sweep_gain(single.acc, core.acc),
		.grip_gain_single = sim_sweep_gain(single.grip, core.grip),
		.wk_gain_cell = sim_sweep_gain(best.wk, core.wk),
		.acc_gain_cell = sim_sweep_gain(best.acc, core.acc),
		.grip_gain_cell = sim_sweep_gain(best.grip, core.grip),
		.bottom_outs = core.bo,
		.bottom_outs_single = single.bo,
	};
}
