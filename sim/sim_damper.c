/* SPDX-License-Identifier: MIT */
/*
 * Semi-active damper force law, actuator lag and viscosity. Pure arithmetic on the caller's
 * struct; must stay allocation-free, it runs in every integrator stage.
 */
#include "sim/sim_damper.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>

static bool range_ok(double lo, double hi)
{
	return isfinite(lo) && isfinite(hi) && lo > 0.0 && lo <= hi;
}

void sim_damper_params_linear(struct sim_damper_params *p, double c_ns_per_m)
{
	p->comp_low_min_ns_per_m = p->comp_low_max_ns_per_m = c_ns_per_m;
	p->comp_high_min_ns_per_m = p->comp_high_max_ns_per_m = c_ns_per_m;
	p->reb_min_ns_per_m = p->reb_max_ns_per_m = c_ns_per_m;
	p->reb_high_ratio = 1.0;
	p->tau_s = 0.0;
}

int sim_damper_params_check(const struct sim_damper_params *p)
{
	if (!range_ok(p->comp_low_min_ns_per_m, p->comp_low_max_ns_per_m) ||
	    !range_ok(p->comp_high_min_ns_per_m, p->comp_high_max_ns_per_m) ||
	    !range_ok(p->reb_min_ns_per_m, p->reb_max_ns_per_m))
		return -EINVAL;
	if (!(p->reb_high_ratio > 0.0 && isfinite(p->reb_high_ratio)) ||
	    !(p->knee_m_per_s > 0.0 && isfinite(p->knee_m_per_s)))
		return -EINVAL;
	if (!(p->tau_s >= 0.0 && isfinite(p->tau_s)) || !isfinite(p->temp_ref_c) ||
	    !(p->visc_per_c >= 0.0 && p->visc_per_c < 0.1))
		return -EINVAL;
	return 0;
}

static double clamp01(double v)
{
	if (!(v > 0.0))
		return 0.0;
	return v > 1.0 ? 1.0 : v;
}

static void clamp_setting(struct sim_damper_setting *dst, const struct sim_damper_setting *s)
{
	dst->comp_low = clamp01(s->comp_low);
	dst->comp_high = clamp01(s->comp_high);
	dst->rebound = clamp01(s->rebound);
}

void sim_damper_init(struct sim_damper *d, const struct sim_damper_params *p,
		     const struct sim_damper_setting *s, double temp_c)
{
	d->p = *p;
	clamp_setting(&d->cmd, s);
	d->act = d->cmd;
	d->temp_c = temp_c;
}

void sim_damper_command(struct sim_damper *d, const struct sim_damper_setting *s)
{
	clamp_setting(&d->cmd, s);
}

void sim_damper_advance(struct sim_damper *d, double dt_s)
{
	double k = d->p.tau_s > 0.0 ? 1.0 - exp(-dt_s / d->p.tau_s) : 1.0;

	d->act.comp_low += (d->cmd.comp_low - d->act.comp_low) * k;
	d->act.comp_high += (d->cmd.comp_high - d->act.comp_high) * k;
	d->act.rebound += (d->cmd.rebound - d->act.rebound) * k;
}

void sim_damper_set_temp(struct sim_damper *d, double temp_c)
{
	d->temp_c = temp_c;
}

double sim_damper_visc_factor(const struct sim_damper_params *p, double temp_c)
{
	return pow(1.0 - p->visc_per_c, temp_c - p->temp_ref_c);
}

double sim_damper_coef(double min_ns_per_m, double max_ns_per_m, double u)
{
	return min_ns_per_m + (max_ns_per_m - min_ns_per_m) * clamp01(u);
}

double sim_damper_force_n(const struct sim_damper *d, double v_m_per_s)
{
	const struct sim_damper_params *p = &d->p;
	double c_low, c_high, av = fabs(v_m_per_s), f;

	if (v_m_per_s >= 0.0) {
		c_low = sim_damper_coef(p->comp_low_min_ns_per_m, p->comp_low_max_ns_per_m,
					d->act.comp_low);
		c_high = sim_damper_coef(p->comp_high_min_ns_per_m, p->comp_high_max_ns_per_m,
					 d->act.comp_high);
	} else {
		c_low = sim_damper_coef(p->reb_min_ns_per_m, p->reb_max_ns_per_m, d->act.rebound);
		c_high = c_low * p->reb_high_ratio;
	}
	if (av <= p->knee_m_per_s)
		f = c_low * av;
	else
		f = c_low * p->knee_m_per_s + c_high * (av - p->knee_m_per_s);
	f *= sim_damper_visc_factor(p, d->temp_c);
	return v_m_per_s >= 0.0 ? f : -f;
}
