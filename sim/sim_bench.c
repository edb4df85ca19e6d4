/* SPDX-License-Identifier: MIT */
/*
 * Ride-quality benchmark: cell preparation and the aggregation over the matrix (see
 * sim_bench.h for the definitions). No I/O; the runs themselves are sim_sweep_run's.
 */
#include "sim/sim_bench.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void sim_bench_figs_of(const struct sim_metrics *m, struct sim_bench_figs *ret)
{
	*ret = (struct sim_bench_figs){
		.acc_rms_m_per_s2 = m->acc_rms_m_per_s2,
		.acc_wk_rms_m_per_s2 = m->acc_wk_rms_m_per_s2,
		.grip_low_frac = m->grip_low_any_frac,
		.bottom_outs = m->bottom_outs[SIM_FRONT] + m->bottom_outs[SIM_REAR],
		.bo_depth_mm = m->bo_depth_mm[SIM_FRONT] + m->bo_depth_mm[SIM_REAR],
	};
}

void sim_bench_cell_from_sweep(const struct sim_sweep *w, int cls, double speed_kph, int scenario,
			       struct sim_bench_cell *ret)
{
	memset(ret, 0, sizeof(*ret));
	ret->cls = cls;
	ret->speed_kph = speed_kph;
	ret->scenario = scenario;
	ret->n = w->n;
	for (size_t i = 0; i < w->n; i++) {
		ret->u[i] = w->u[i];
		sim_bench_figs_of(&w->fixed[i], &ret->fixed[i]);
	}
	sim_bench_figs_of(&w->core, &ret->core);
	sim_bench_cell_best(ret);
}

void sim_bench_cell_best(struct sim_bench_cell *c)
{
	c->best_comfort = 0;
	c->best_grip = 0;
	for (size_t j = 1; j < c->n; j++) {
		if (c->fixed[j].acc_rms_m_per_s2 < c->fixed[c->best_comfort].acc_rms_m_per_s2)
			c->best_comfort = j;
		if (c->fixed[j].grip_low_frac < c->fixed[c->best_grip].grip_low_frac)
			c->best_grip = j;
	}
}

void sim_bench_cell_wk(struct sim_bench_cell *c)
{
	for (size_t j = 0; j < c->n; j++)
		c->fixed[j].acc_rms_m_per_s2 = c->fixed[j].acc_wk_rms_m_per_s2;
	c->core.acc_rms_m_per_s2 = c->core.acc_wk_rms_m_per_s2;
	sim_bench_cell_best(c);
}

double sim_bench_brake_max_m_per_s2(const struct sim_vehicle_params *vp)
{
	return SIM_BENCH_BRAKE_LIFT_FRAC * sim_vehicle_lift_decel_m_per_s2(vp);
}

int sim_bench_prepare(struct sim_scenario *sc, int cls, double kph, uint64_t seed,
		      const struct sim_vehicle_params *vp)
{
	bool has_iso = false;

	if (cls < -1 || cls >= SIM_ROAD_CLASSES)
		return -EINVAL;
	if (vp) {
		double max = sim_bench_brake_max_m_per_s2(vp);

		for (size_t i = 0; i < sc->n_brake; i++)
			sc->brake[i].decel_m_per_s2 = fmin(sc->brake[i].decel_m_per_s2, max);
	}
	if (sim_scenario_set_speed(sc, kph) < 0)
		return -EINVAL;
	if (cls < 0)
		return 0;
	for (size_t i = 0; i < sc->road.n; i++)
		has_iso |= sc->road.seg[i].kind == SIM_ROAD_ISO;
	if (!has_iso) {
		struct sim_road_seg seg = {
			.kind = SIM_ROAD_ISO, .start_m = 0.0, .length_m = sc->length_m, .cls = cls
		};
		int rc = sim_road_add(&sc->road, &seg);

		if (rc < 0)
			return rc;
	}
	sim_scenario_set_class(sc, cls);
	sc->seed = seed;
	for (size_t i = 0; i < sc->road.n; i++)
		sc->road.seg[i].seed = seed + i;
	return 0;
}

/* Normalised score of setting j in cell c (1 = best at comfort and grip). */
static double cell_score(const struct sim_bench_cell *c, size_t j)
{
	double acc_best = c->fixed[c->best_comfort].acc_rms_m_per_s2;
	double grip_best = c->fixed[c->best_grip].grip_low_frac;
	double a = acc_best > 0.0 ? c->fixed[j].acc_rms_m_per_s2 / acc_best : 1.0;
	double g =
		(c->fixed[j].grip_low_frac + SIM_BENCH_GRIP_EPS) / (grip_best + SIM_BENCH_GRIP_EPS);

	return (a + g) / 2.0;
}

static bool counted(const struct sim_bench_cell *c, uint32_t class_mask)
{
	return c->cls >= 0 && c->cls < 32 && (class_mask & (1u << c->cls));
}

size_t sim_bench_sums(const struct sim_bench_cell *cells, size_t n_cells, uint32_t class_mask,
		      int scenario, size_t j, double *ret_acc, double *ret_grip,
		      double *ret_core_acc, double *ret_core_grip)
{
	double acc = 0.0, grip = 0.0, core_acc = 0.0, core_grip = 0.0;
	size_t n = 0;

	for (size_t k = 0; k < n_cells; k++) {
		const struct sim_bench_cell *c = &cells[k];
		bool best = j == SIM_BENCH_CELL_BEST;

		if (!counted(c, class_mask) || (scenario >= 0 && c->scenario != scenario) ||
		    (!best && j >= c->n))
			continue;
		acc += c->fixed[best ? c->best_comfort : j].acc_rms_m_per_s2;
		grip += c->fixed[best ? c->best_grip : j].grip_low_frac;
		core_acc += c->core.acc_rms_m_per_s2;
		core_grip += c->core.grip_low_frac;
		n++;
	}
	*ret_acc = acc;
	*ret_grip = grip;
	if (ret_core_acc)
		*ret_core_acc = core_acc;
	if (ret_core_grip)
		*ret_core_grip = core_grip;
	return n;
}

int sim_bench_summarise(const struct sim_bench_cell *cells, size_t n_cells, uint32_t class_mask,
			struct sim_bench_summary *ret)
{
	size_t n = 0;

	memset(ret, 0, sizeof(*ret));
	for (size_t k = 0; k < n_cells; k++) {
		const struct sim_bench_cell *c = &cells[k];

		if (!counted(c, class_mask))
			continue;
		if (n == 0)
			n = c->n;
		if (c->n != n || n < 2 || n > SIM_SWEEP_MAX)
			return -EINVAL;
		for (size_t j = 0; j < n; j++)
			ret->score[j] += cell_score(c, j);
		ret->n_cells++;
	}
	if (!ret->n_cells)
		return -EINVAL;
	ret->n = n;
	for (size_t j = 0; j < n; j++) {
		ret->score[j] /= (double)ret->n_cells;
		if (ret->score[j] < ret->score[ret->best_single])
			ret->best_single = j;
	}
	sim_bench_sums(cells, n_cells, class_mask, -1, ret->best_single, &ret->acc_single,
		       &ret->grip_single, &ret->acc_core, &ret->grip_core);
	sim_bench_sums(cells, n_cells, class_mask, -1, SIM_BENCH_CELL_BEST, &ret->acc_cell_best,
		       &ret->grip_cell_best, NULL, NULL);
	ret->comfort_gain = sim_sweep_gain(ret->acc_single, ret->acc_core);
	ret->grip_gain = sim_sweep_gain(ret->grip_single, ret->grip_core);
	ret->comfort_gain_cell = sim_sweep_gain(ret->acc_cell_best, ret->acc_core);
	ret->grip_gain_cell = sim_sweep_gain(ret->grip_cell_best, ret->grip_core);
	ret->comfort_gain_passive = sim_sweep_gain(ret->acc_single, ret->acc_cell_best);
	ret->grip_gain_passive = sim_sweep_gain(ret->grip_single, ret->grip_cell_best);
	return 0;
}

int sim_bench_worst_cell(const struct sim_bench_cell *cells, size_t n_cells,
			 struct sim_bench_worst *ret)
{
	memset(ret, 0, sizeof(*ret));
	for (size_t k = 0; k < n_cells; k++) {
		const struct sim_bench_cell *c = &cells[k];
		double g;

		if (c->cls < 0 || c->best_comfort >= c->n)
			continue;
		g = sim_sweep_gain(c->fixed[c->best_comfort].acc_rms_m_per_s2,
				   c->core.acc_rms_m_per_s2);
		if (!ret->n_cells || g < ret->comfort_gain) {
			ret->cell = k;
			ret->comfort_gain = g;
		}
		ret->n_cells++;
		if (g < SIM_BENCH_CELL_FLOOR)
			ret->n_below_floor++;
	}
	return ret->n_cells ? 0 : -EINVAL;
}

/*
 * The law gains as they were before they became relative (issue 13 item 1): every axle gets the
 * absolute c_sky_ns_m, c_ground_ns_m and mix_cross_hz that ctl_params_default() derives for the
 * escooter, whatever the vehicle, and no relative gain that would derive them again.
 */
void sim_bench_absolute_gains(struct ctl_params *p)
{
	struct ctl_params d;

	ctl_params_default(&d);
	ctl_params_resolve(&d);
	for (int i = 0; i < CTL_MAX_AXLES; i++) {
		struct ctl_axle_params *a = &p->axle[i];

		a->sky_damping_ratio = 0.0;
		a->ground_damping_ratio = 0.0;
		a->mix_cross_frac = -1.0;
		a->c_sky_ns_m = d.axle[i].c_sky_ns_m;
		a->c_ground_ns_m = d.axle[i].c_ground_ns_m;
		a->mix_cross_hz = d.axle[i].mix_cross_hz;
	}
}

/* A gain in percent rounded to one decimal, with -0.0 printed as +0.0. */
static double pct1(double frac)
{
	double v = round(frac * 1000.0) / 10.0;

	return v == 0.0 ? 0.0 : v;
}

int sim_bench_last_line(char *buf, size_t size, double comfort_gain, double grip_gain,
			uint32_t curb_bottom_outs)
{
	int n = snprintf(buf, size,
			 "ride-bench: comfort %+.1f%% grip %+.1f%% vs best fixed setting "
			 "(classes C-E); curb bottom-outs %u",
			 pct1(comfort_gain), pct1(grip_gain), curb_bottom_outs);

	if (n < 0 || (size_t)n >= size) {
		if (size > 0)
			buf[0] = '\0';
		return -ENOSPC;
	}
	return n;
}
