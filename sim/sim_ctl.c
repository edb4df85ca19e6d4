/* SPDX-License-Identifier: MIT */
/*
 * Offline adapter between the simulator and the pure control core: sample scheduling at the
 * bus rates, stepping, and mapping commands to the simulated dampers. Simulated time only;
 * must not read a clock or do I/O.
 */
#include "sim/sim_ctl.h"

#include <errno.h>
#include <math.h>
#include <string.h>

double sim_ctl_fraction(const struct ctl_damper_params *d, double act)
{
	double span = d->act_max - d->act_min;

	return span > 0.0 ? (act - d->act_min) / span : 0.0;
}

double sim_ctl_units(const struct ctl_damper_params *d, double frac)
{
	return d->act_min + frac * (d->act_max - d->act_min);
}

/* The damper's own fraction (0 softest) for a commanded value in its units. */
static double damper_fraction(const struct ctl_damper_params *d, double act)
{
	double f = sim_ctl_fraction(d, act);

	return d->invert ? 1.0 - f : f;
}

static void to_fractions(const struct ctl_damper_params *d, const struct ctl_setting *s,
			 struct sim_damper_setting *ret)
{
	ret->comp_low = damper_fraction(d, s->comp_ls);
	ret->comp_high = damper_fraction(d, d->has_hs ? s->comp_hs : s->comp_ls);
	ret->rebound = damper_fraction(d, s->rebound);
}

int sim_ctl_init(struct sim_ctl *c, const struct ctl_params *p, uint64_t seed)
{
	int rc;

	memset(c, 0, sizeof(*c));
	c->p = *p;
	sim_sensor_noise_default(&c->noise);
	sim_rng_seed(&c->rng, seed);
	c->mode_req = CTL_MODE_AUTO;
	rc = ctl_init(&c->st, &c->p);
	if (rc < 0)
		return rc;
	/* The safe setting is in the core's 'larger = firmer' terms: re-invert for the damper. */
	for (int i = 0; i < SIM_AXLES && i < p->n_axles; i++) {
		const struct ctl_damper_params *d = &p->axle[i].damper;
		struct ctl_setting s = p->axle[i].safe;

		if (d->invert) {
			s.comp_ls = d->act_min + d->act_max - s.comp_ls;
			s.comp_hs = d->act_min + d->act_max - s.comp_hs;
			s.rebound = d->act_min + d->act_max - s.rebound;
		}
		to_fractions(d, &s, &c->cmd[i]);
	}
	return 0;
}

void sim_ctl_opts(struct sim_ctl *c, struct sim_offline_opts *o)
{
	memset(o, 0, sizeof(*o));
	for (int i = 0; i < SIM_AXLES; i++)
		o->fixed[i] = c->cmd[i];
	o->ctl = sim_ctl_callback;
	o->ctl_ctx = c;
	o->ctl_period_us = SIM_CTL_PERIOD_US;
}

/* True when role sig is configured and a sample is due at now; schedules the next one. */
/* The scenario's dropout bit of each role (0: never silent). */
static uint32_t drop_bit(int sig)
{
	switch (sig) {
	case CTL_SIG_STROKE0:
		return SIM_DROP_STROKE_F;
	case CTL_SIG_STROKE1:
		return SIM_DROP_STROKE_R;
	case CTL_SIG_SPEED:
		return SIM_DROP_SPEED;
	case CTL_SIG_BRAKE:
		return SIM_DROP_BRAKE;
	case CTL_SIG_ACCEL0:
	case CTL_SIG_ACCEL1:
		return SIM_DROP_ACCEL;
	case CTL_SIG_TEMP0:
	case CTL_SIG_TEMP1:
		return SIM_DROP_TEMP;
	default:
		return 0;
	}
}

/*
 * True when role sig is configured, not silenced and a sample is due at now; schedules the
 * next one (a silenced sensor keeps its schedule: its samples are simply lost).
 */
static bool due(struct sim_ctl *c, int sig, uint64_t now, uint32_t dropped)
{
	const struct ctl_signal_params *sp = &c->p.sig[sig];

	if (!sp->present || sp->cycle_us == 0 || now < c->next_us[sig])
		return false;
	c->next_us[sig] += sp->cycle_us;
	if (c->next_us[sig] <= now)
		c->next_us[sig] = now + sp->cycle_us;
	return !(dropped & drop_bit(sig));
}

static void put(struct ctl_sample *arr, uint8_t *n, unsigned int max, uint64_t rx, double v)
{
	if (*n >= max)
		return;
	arr[*n] = (struct ctl_sample){ .rx_us = rx, .value = v };
	(*n)++;
}

/* A sensor reads within its mechanical range only. */
static double clamp(double v, double lo, double hi)
{
	return v < lo ? lo : v > hi ? hi : v;
}

static void collect(struct sim_ctl *c, const struct sim_sensors *s, uint64_t now)
{
	const struct sim_sensor_noise *nz = &c->noise;

	struct ctl_inputs *in = &c->in;

	for (int i = 0; i < SIM_AXLES && i < c->p.n_axles; i++) {
		const struct ctl_axle_params *ax = &c->p.axle[i];
		double v = ax->stroke_kind == CTL_STROKE_SHOCK ? s->stroke_mm[i] : s->travel_mm[i];
		double full = ax->stroke_kind == CTL_STROKE_SHOCK
				      ? ax->travel_mm / ax->leverage_ratio
				      : ax->travel_mm;

		if (due(c, CTL_SIG_STROKE0 + i, now, s->dropped))
			put(in->sample[CTL_SIG_STROKE0 + i], &in->n_sample[CTL_SIG_STROKE0 + i],
			    CTL_IN_MAX_STROKE, now,
			    clamp(sim_sensor_read(&c->rng, v, nz->stroke_mm, nz->stroke_q_mm), 0.0,
				  full));
		if (due(c, CTL_SIG_ACCEL0 + i, now, s->dropped))
			put(in->sample[CTL_SIG_ACCEL0 + i], &in->n_sample[CTL_SIG_ACCEL0 + i],
			    CTL_IN_MAX_OTHER, now,
			    sim_sensor_read(&c->rng, s->accel_vert_m_per_s2[i], nz->accel_m_s2,
					    nz->accel_q_m_s2));
		if (due(c, CTL_SIG_TEMP0 + i, now, s->dropped))
			put(in->sample[CTL_SIG_TEMP0 + i], &in->n_sample[CTL_SIG_TEMP0 + i],
			    CTL_IN_MAX_OTHER, now,
			    sim_sensor_read(&c->rng, s->temp_c[i], 0.0, nz->temp_q_c));
		if (due(c, CTL_SIG_DAMPER0 + i, now, s->dropped))
			put(in->sample[CTL_SIG_DAMPER0 + i], &in->n_sample[CTL_SIG_DAMPER0 + i],
			    CTL_IN_MAX_OTHER, now,
			    sim_ctl_units(&ax->damper, ax->damper.invert
							       ? 1.0 - s->damper_act[i].comp_low
							       : s->damper_act[i].comp_low));
	}
	if (due(c, CTL_SIG_SPEED, now, s->dropped))
		put(in->sample[CTL_SIG_SPEED], &in->n_sample[CTL_SIG_SPEED], CTL_IN_MAX_OTHER, now,
		    fmax(0.0,
			 sim_sensor_read(&c->rng, s->speed_kph, nz->speed_kph, nz->speed_q_kph)));
	if (due(c, CTL_SIG_MODE_REQ, now, s->dropped))
		put(in->sample[CTL_SIG_MODE_REQ], &in->n_sample[CTL_SIG_MODE_REQ], CTL_IN_MAX_OTHER,
		    now, c->mode_req);
	if (due(c, CTL_SIG_BRAKE, now, s->dropped))
		put(in->sample[CTL_SIG_BRAKE], &in->n_sample[CTL_SIG_BRAKE], CTL_IN_MAX_OTHER, now,
		    s->brake ? 1.0 : 0.0);
}

static void account(struct sim_ctl *c, uint64_t dt_us, int true_class)
{
	const struct ctl_output *o = &c->out;

	if (o->fs_state < 5)
		c->stats.fs_us[o->fs_state] += dt_us;
	for (int b = 0; b < 12; b++)
		if (o->reason & (1u << b))
			c->stats.reason_us[b] += dt_us;
	c->stats.fault_union |= o->fault;
	c->stats.last_mode_switches = o->mode_switches;
	c->stats.last_road_class = o->road_class;
	if (true_class >= 0 && o->road_class < 8) {
		int d = (int)o->road_class - true_class;

		c->stats.class_us += dt_us;
		if (d == 0)
			c->stats.class_exact_us += dt_us;
		if (d >= -1 && d <= 1)
			c->stats.class_near_us += dt_us;
	}
}

int sim_ctl_set_cmd_delay(struct sim_ctl *c, uint64_t delay_us)
{
	uint64_t n = (delay_us + SIM_CTL_PERIOD_US / 2) / SIM_CTL_PERIOD_US;

	if (n > SIM_CTL_DELAY_MAX)
		return -EINVAL;
	c->delay_steps = (uint32_t)n;
	c->delay_n = 0;
	return 0;
}

/* The settings the dampers get this step: the newest, or the one delay_steps steps old. */
static void delay(struct sim_ctl *c, struct sim_damper_setting ret[SIM_AXLES])
{
	uint32_t k = c->delay_n % (c->delay_steps ? c->delay_steps : 1);

	for (int i = 0; i < SIM_AXLES; i++) {
		ret[i] = c->cmd[i];
		if (!c->delay_steps)
			continue;
		/* the slot holds the setting of delay_steps steps ago, once filled */
		struct sim_damper_setting old = c->delayed[k][i];

		c->delayed[k][i] = c->cmd[i];
		if (c->delay_n < c->delay_steps)
			ret[i] = c->delayed[0][i];
		else
			ret[i] = old;
	}
	c->delay_n++;
}

int sim_ctl_callback(void *ctx, const struct sim_sensors *s,
		     struct sim_damper_setting ret[SIM_AXLES], int *ret_mode)
{
	struct sim_ctl *c = ctx;
	uint64_t now = SIM_CTL_T0_US + s->now_us;
	int rc;

	if (!c->started) {
		for (int k = 0; k < CTL_SIG_COUNT; k++)
			c->next_us[k] = now;
		c->last_step_us = now;
		c->started = true;
	}
	ctl_inputs_clear(&c->in);
	collect(c, s, now);
	rc = ctl_step(&c->st, &c->in, now, &c->out);
	if (rc < 0)
		return rc;
	account(c, now - c->last_step_us, s->true_class);
	c->last_step_us = now;
	c->stats.steps++;
	if (c->out.cmd_due) {
		for (int i = 0; i < SIM_AXLES && i < c->out.n_axles; i++)
			to_fractions(&c->p.axle[i].damper, &c->out.axle[i].cmd, &c->cmd[i]);
		c->stats.cmds++;
	}
	delay(c, ret);
	*ret_mode = (int)c->out.mode_switches;
	return 0;
}
