/* SPDX-License-Identifier: MIT */
/*
 * Streaming ride metrics. Only sim_metrics_print writes (to the caller's stream).
 */
#include "sim/sim_metrics.h"

#include <math.h>
#include <string.h>

int sim_metrics_init(struct sim_metrics_acc *a, const struct sim_vehicle *v, double fs_hz)
{
	memset(a, 0, sizeof(*a));
	for (int i = 0; i < SIM_AXLES; i++) {
		a->static_tyre_n[i] = v->static_tyre_n[i];
		a->travel_m[i] = v->p.axle[i].spring.wheel_travel_m;
		a->sag_m[i] = v->static_travel_m[i];
		a->max_travel_m[i] = v->obs.travel_m[i];
	}
	a->last_mode = -1;
	return sim_wk_init(&a->wk, fs_hz);
}

void sim_metrics_add(struct sim_metrics_acc *a, const struct sim_vehicle *v,
		     const struct sim_road *r, double dt_s, double dist_m, int mode)
{
	const struct sim_vehicle_obs *o = &v->obs;
	double acc = o->rider_acc_m_per_s2, vel = o->rider_vel_m_per_s, wk;
	bool low_any = false;
	int cls;

	a->n += 1.0;
	a->t_s += dt_s;
	a->dist_m += dist_m;
	wk = sim_wk_filter(&a->wk, acc);
	a->s_acc2 += acc * acc;
	a->s_wk2 += wk * wk;
	a->s_rv2 += o->road_vel_m_per_s[SIM_FRONT] * o->road_vel_m_per_s[SIM_FRONT];
	a->s_v1 += vel;
	a->s_v2 += vel * vel;
	a->s_v3 += vel * vel * vel;
	a->s_v4 += vel * vel * vel * vel;
	for (int i = 0; i < SIM_AXLES; i++) {
		double f = o->tyre_force_n[i], s = o->travel_m[i];

		if (f < SIM_METRICS_GRIP_FRAC * a->static_tyre_n[i]) {
			a->t_low[i] += dt_s;
			low_any = true;
		}
		if (f <= 0.0)
			a->t_lift[i] += dt_s;
		if (!a->in_bo[i] && s >= a->travel_m[i]) {
			a->in_bo[i] = true;
			a->bo[i]++;
			a->bo_peak_m[i] = 0.0;
		} else if (a->in_bo[i] && s < a->travel_m[i] - SIM_METRICS_BO_HYST_M) {
			a->in_bo[i] = false;
			a->bo_depth_m[i] += a->bo_peak_m[i];
			a->bo_peak_m[i] = 0.0;
		}
		if (a->in_bo[i] && s - a->travel_m[i] > a->bo_peak_m[i])
			a->bo_peak_m[i] = s - a->travel_m[i];
		if (s > a->max_travel_m[i])
			a->max_travel_m[i] = s;
	}
	if (low_any)
		a->t_low_any += dt_s;
	cls = sim_road_class_at(r, v->x_m);
	if (cls >= 0)
		a->class_dist_m[cls] += dist_m;
	if (a->last_mode >= 0 && mode != a->last_mode)
		a->switches++;
	a->last_mode = mode;
}

void sim_metrics_finish(const struct sim_metrics_acc *a, struct sim_metrics *m)
{
	double n = a->n > 0.0 ? a->n : 1.0, t = a->t_s > 0.0 ? a->t_s : 1.0;
	double mean = a->s_v1 / n, m2, m4, best = 0.0;

	memset(m, 0, sizeof(*m));
	m->duration_s = a->t_s;
	m->distance_m = a->dist_m;
	m->acc_rms_m_per_s2 = sqrt(a->s_acc2 / n);
	m->acc_wk_rms_m_per_s2 = sqrt(a->s_wk2 / n);
	m->vel_rms_m_per_s = sqrt(a->s_v2 / n);
	m->road_vel_rms_m_per_s = sqrt(a->s_rv2 / n);
	m->vel_rms_norm =
		m->road_vel_rms_m_per_s > 0.0 ? m->vel_rms_m_per_s / m->road_vel_rms_m_per_s : 0.0;
	m2 = a->s_v2 / n - mean * mean;
	m4 = a->s_v4 / n - 4.0 * mean * a->s_v3 / n + 6.0 * mean * mean * a->s_v2 / n -
	     3.0 * mean * mean * mean * mean;
	m->vel_kurtosis = m2 > 0.0 ? m4 / (m2 * m2) : 0.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		m->grip_low_frac[i] = a->t_low[i] / t;
		m->liftoff_frac[i] = a->t_lift[i] / t;
		m->bottom_outs[i] = a->bo[i];
		m->bo_depth_mm[i] =
			(a->bo_depth_m[i] + (a->in_bo[i] ? a->bo_peak_m[i] : 0.0)) * 1e3;
		m->max_travel_mm[i] = a->max_travel_m[i] * 1e3;
		m->max_travel_pct[i] = 100.0 * a->max_travel_m[i] / a->travel_m[i];
		m->sag_mm[i] = a->sag_m[i] * 1e3;
		m->sag_pct[i] = 100.0 * a->sag_m[i] / a->travel_m[i];
	}
	m->grip_low_any_frac = a->t_low_any / t;
	m->road_class = -1;
	for (int c = 0; c < SIM_ROAD_CLASSES; c++) {
		if (a->class_dist_m[c] > best) {
			best = a->class_dist_m[c];
			m->road_class = c;
		}
	}
	m->mode_switches = a->switches;
	m->mode_switches_per_km = a->dist_m > 0.0 ? a->switches / (a->dist_m / 1000.0) : 0.0;
}

void sim_metrics_print(FILE *f, const struct sim_metrics *m)
{
	static const char *const ax[SIM_AXLES] = { "front", "rear" };

	fprintf(f, "duration %.3f s\n", m->duration_s);
	fprintf(f, "distance %.2f m\n", m->distance_m);
	fprintf(f, "acc_rms %.4f m/s^2\n", m->acc_rms_m_per_s2);
	fprintf(f, "acc_wk_rms %.4f m/s^2\n", m->acc_wk_rms_m_per_s2);
	fprintf(f, "vel_rms %.5f m/s\n", m->vel_rms_m_per_s);
	fprintf(f, "road_vel_rms %.5f m/s\n", m->road_vel_rms_m_per_s);
	fprintf(f, "vel_rms_norm %.4f\n", m->vel_rms_norm);
	fprintf(f, "vel_kurtosis %.3f\n", m->vel_kurtosis);
	for (int i = 0; i < SIM_AXLES; i++) {
		fprintf(f, "%s.grip_low %.3f %%\n", ax[i], 100.0 * m->grip_low_frac[i]);
		fprintf(f, "%s.liftoff %.3f %%\n", ax[i], 100.0 * m->liftoff_frac[i]);
		fprintf(f, "%s.bottom_outs %u\n", ax[i], m->bottom_outs[i]);
		fprintf(f, "%s.bottom_out_depth %.2f mm\n", ax[i], m->bo_depth_mm[i]);
		fprintf(f, "%s.max_travel %.1f mm %.1f %%\n", ax[i], m->max_travel_mm[i],
			m->max_travel_pct[i]);
		fprintf(f, "%s.sag %.2f mm %.1f %%\n", ax[i], m->sag_mm[i], m->sag_pct[i]);
	}
	fprintf(f, "grip_low_any %.3f %%\n", 100.0 * m->grip_low_any_frac);
	fprintf(f, "road_class %c\n", sim_road_class_letter(m->road_class));
	fprintf(f, "mode_switches %u %.2f /km\n", m->mode_switches, m->mode_switches_per_km);
}
