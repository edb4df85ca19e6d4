/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the control core (core/ctl): parameters, modes, every overlay entering and
 * leaving at its thresholds, priorities, hysteresis and dwell, every fail-safe path at its exact
 * boundary times, sample ordering, and the road-class estimate on a synthetic ISO 8608 road.
 * Time is driven by numbers: no sleeps, no clocks.
 */
#include "core/ctl.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/e2e.h"
#include "core/roadclass.h"

#define T0	  1000000ull /* first step; times are never 0 */
#define STROKE_US 2000u

/* A simulated scooter: every sensor at its configured rate, the core stepped every 2 ms. */
struct rig {
	struct ctl_params p;
	struct ctl_state st;
	struct ctl_inputs in;
	struct ctl_output out;
	uint64_t t;
	double travel_mm[2]; /* wheel travel */
	double speed_kph;    /* target: the sensor slews to it at 40 km/h/s */
	double speed_cur;    /* what the sensor reports */
	double decel_m_s2;   /* speed ramps down at this rate while > 0 */
	double brake;
	double accel[2];
	double temp_c[2];
	bool damper_fault[2];
	/* the damper's actual setting: the last command (a working actuator) unless stuck */
	bool damper_stuck[2];
	double damper_stuck_at[2];
	bool feed_stroke[2], feed_speed, feed_other;
	uint8_t stroke_e2e[2];
	uint8_t bus;
	double (*road)(struct rig *r, int axle); /* travel override */
};

static struct rig *rig_new(void)
{
	struct rig *r = calloc(1, sizeof(*r));

	ck_assert_ptr_nonnull(r);
	ctl_params_default(&r->p);
	r->travel_mm[0] = r->travel_mm[1] = 20.0;
	r->temp_c[0] = r->temp_c[1] = r->p.temp_ref_c;
	r->feed_stroke[0] = r->feed_stroke[1] = r->feed_speed = r->feed_other = true;
	r->t = T0;
	/* steps in the tests are steps: the rate checks have their own tests */
	for (int s = 0; s < CTL_SIG_COUNT; s++)
		if (s != CTL_SIG_SPEED)
			r->p.sig[s].max_rate_per_s = 0.0;
	r->p.sig[CTL_SIG_MODE_REQ].cycle_us = 0; /* requests are events here */
	r->p.sig[CTL_SIG_DAMPER0].cycle_us = 20000;
	r->p.sig[CTL_SIG_DAMPER1].cycle_us = 20000;
	r->p.sig[CTL_SIG_TEMP0].cycle_us = 100000;
	r->p.sig[CTL_SIG_TEMP1].cycle_us = 100000;
	/* no body accelerometers and no law unless a test asks (rig_law): most tests step by
	 * hand and check the mode map's settings */
	r->p.sig[CTL_SIG_ACCEL0].present = false;
	r->p.sig[CTL_SIG_ACCEL1].present = false;
	r->p.axle[0].law = r->p.axle[1].law = CTL_LAW_NONE;
	return r;
}

static uint32_t rig_reload(struct rig *r, void (*mutate)(struct ctl_params *p));

static void rig_init(struct rig *r)
{
	char msg[160];

	ck_assert_msg(ctl_params_check(&r->p, msg, sizeof(msg)) == 0, "params: %s", msg);
	ck_assert_int_eq(ctl_init(&r->st, &r->p), 0);
}

static void add(struct ctl_sample *s, uint8_t *n, uint64_t t, double v, uint8_t flags)
{
	s[*n] = (struct ctl_sample){ .rx_us = t, .value = v, .flags = flags };
	(*n)++;
}

static double stroke_value(const struct rig *r, int i, double travel)
{
	return r->p.axle[i].stroke_kind == CTL_STROKE_SHOCK ? travel / r->p.axle[i].leverage_ratio
							    : travel;
}

/* Add the inputs due at r->t to r->in. */
static void rig_collect(struct rig *r)
{
	uint64_t t = r->t;

	for (int i = 0; i < r->p.n_axles; i++) {
		if (r->feed_stroke[i]) {
			double tr = r->road ? r->road(r, i) : r->travel_mm[i];

			if (!r->road && r->speed_cur >= 5.0)
				tr += 0.1 * sin(2.0 * M_PI * 7.0 * (double)t * 1e-6 + i);

			add(r->in.sample[CTL_SIG_STROKE0 + i], &r->in.n_sample[CTL_SIG_STROKE0 + i],
			    t, stroke_value(r, i, tr), 0);
			r->in.sample[CTL_SIG_STROKE0 + i][0].e2e_status = r->stroke_e2e[i];
		}
		if (!r->feed_other)
			continue;
		if (r->p.sig[CTL_SIG_ACCEL0 + i].present)
			add(r->in.sample[CTL_SIG_ACCEL0 + i], &r->in.n_sample[CTL_SIG_ACCEL0 + i],
			    t, r->accel[i], 0);
		if (t % 100000 == 0)
			add(r->in.sample[CTL_SIG_TEMP0 + i], &r->in.n_sample[CTL_SIG_TEMP0 + i], t,
			    r->temp_c[i], 0);
		if (t % 20000 == 0)
			add(r->in.sample[CTL_SIG_DAMPER0 + i], &r->in.n_sample[CTL_SIG_DAMPER0 + i],
			    t,
			    r->damper_stuck[i] ? r->damper_stuck_at[i] : r->out.axle[i].cmd.comp_ls,
			    r->damper_fault[i] ? CTL_SAMPLE_FAULT : 0);
	}
	if (t % 20000 == 0) {
		if (r->feed_speed) {
			if (r->decel_m_s2 > 0.0) {
				r->speed_cur -= r->decel_m_s2 * 3.6 * 0.02;
				if (r->speed_cur < 0.0)
					r->speed_cur = 0.0;
				r->speed_kph = r->speed_cur;
			} else if (fabs(r->speed_kph - r->speed_cur) <= 0.8) {
				r->speed_cur = r->speed_kph;
			} else {
				r->speed_cur += r->speed_kph > r->speed_cur ? 0.8 : -0.8;
			}
			add(r->in.sample[CTL_SIG_SPEED], &r->in.n_sample[CTL_SIG_SPEED], t,
			    r->speed_cur, 0);
		}
		if (r->feed_other)
			add(r->in.sample[CTL_SIG_BRAKE], &r->in.n_sample[CTL_SIG_BRAKE], t,
			    r->brake, 0);
	}
}

/* Build the inputs due at r->t, step once. */
static void rig_step(struct rig *r)
{
	ctl_inputs_clear(&r->in);
	r->in.bus_state = r->bus;
	rig_collect(r);
	ck_assert_int_eq(ctl_step(&r->st, &r->in, r->t, &r->out), 0);
}

/* Step every 2 ms until (and including) t_end. */
static void rig_run_to(struct rig *r, uint64_t t_end)
{
	while (r->t + STROKE_US <= t_end) {
		r->t += STROKE_US;
		rig_step(r);
	}
}

static void rig_run(struct rig *r, uint64_t dur_us)
{
	rig_run_to(r, r->t + dur_us);
}

/* Slew the speed sensor to kph (40 km/h/s) and stay there for 100 ms. */
static void set_speed(struct rig *r, double kph)
{
	r->speed_kph = kph;
	for (int k = 0; k < 100000 && r->speed_cur != kph; k++)
		rig_run(r, STROKE_US);
	rig_run(r, 100000);
}

/* Step without new samples at time t. */
static void step_empty(struct rig *r, uint64_t t)
{
	ctl_inputs_clear(&r->in);
	r->in.bus_state = r->bus;
	ck_assert_int_eq(ctl_step(&r->st, &r->in, t, &r->out), 0);
}

static struct rig *rig_ready(void)
{
	struct rig *r = rig_new();

	rig_init(r);
	rig_step(r);
	rig_run(r, 100000);
	return r;
}

/* Comfort as a manual mode (no speed map), started; mutate may adjust the params first. */
static struct rig *rig_manual(void (*mutate)(struct ctl_params *p))
{
	struct rig *r = rig_new();

	r->p.default_mode = 0;
	if (mutate)
		mutate(&r->p);
	rig_init(r);
	rig_step(r);
	return r;
}

static void continuous_front(struct ctl_params *p)
{
	p->axle[0].damper.act_step = 0.0; /* continuous, to see exact values */
}

static void no_brake(struct ctl_params *p)
{
	p->sig[CTL_SIG_BRAKE].present = false;
	p->brake_kind = CTL_BRAKE_ABSENT;
}

/* Manual comfort at 40 km/h, braking at decel with the brake switch on for 1.5 s. */
static struct rig *rig_braking(double decel)
{
	struct rig *r = rig_manual(NULL);

	set_speed(r, 40.0);
	rig_run(r, 200000);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	r->decel_m_s2 = decel;
	r->brake = 1.0;
	rig_run(r, 1500000);
	return r;
}

/* Automatic mode with a semi-active law on the front and its body acceleration. */
/* The front axle's parameters for a law test, before rig_init. */
static void rig_law_params(struct rig *r, uint8_t law, bool continuous, bool default_gain)
{
	r->p.sig[CTL_SIG_ACCEL0].present = true;
	r->p.axle[0].law = law;
	/* the law tests pin each law at absolute gains (the defaults' values, 3000 N s/m, 800 N s/m,
	 * 5 Hz, or c_sky 1500): the relative gains off; test_params_relative pins those */
	r->p.axle[0].sky_damping_ratio = 0.0;
	r->p.axle[0].ground_damping_ratio = 0.0;
	r->p.axle[0].mix_cross_frac = -1.0;
	if (!default_gain)
		r->p.axle[0].c_sky_ns_m = 1500.0;
	if (continuous)
		r->p.axle[0].damper.act_step = 0.0;
}

/* A law on the front axle only; rig_law at c_sky 1500 (the gain the older hand-computed cases
 * use), rig_law_default at ctl_params_default()'s. */
static struct rig *rig_law_gain(uint8_t law, bool continuous, bool default_gain)
{
	struct rig *r = rig_new();

	rig_law_params(r, law, continuous, default_gain);
	rig_init(r);
	rig_step(r);
	rig_run(r, 200000);
	return r;
}

static struct rig *rig_law(uint8_t law, bool continuous)
{
	return rig_law_gain(law, continuous, false);
}

/* ---------------------------------------------------------------------------------------- */

START_TEST(test_params_default_valid)
{
	struct ctl_params p;
	char msg[128] = "x";

	ctl_params_default(&p);
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), 0);
	ck_assert_str_eq(msg, "");
	ck_assert_uint_eq(p.ftt_us, 50000);
	ck_assert_uint_eq(ctl_timeout_us(&p.sig[CTL_SIG_STROKE0]), 3 * 2000);
	ck_assert_uint_eq(p.n_modes, 3);
	ck_assert_str_eq(p.modes[0].name, "comfort");
}
END_TEST

static void bad_axles(struct ctl_params *p)
{
	p->n_axles = 3;
}
static void bad_mode(struct ctl_params *p)
{
	p->modes[1].axle[0].comp_ls = 21.0;
}
static void bad_default_mode(struct ctl_params *p)
{
	p->default_mode = 3;
}
static void bad_ftt(struct ctl_params *p)
{
	p->sig[CTL_SIG_STROKE0].timeout_us = 45000;
}
static void bad_speed_map(struct ctl_params *p)
{
	p->speed_map[2].speed_kph = 10.0;
}
static void bad_brake(struct ctl_params *p)
{
	p->brake_kind = CTL_BRAKE_ABSENT;
}
static void bad_law(struct ctl_params *p)
{
	p->sig[CTL_SIG_ACCEL1].present = false;
	p->axle[1].law = CTL_LAW_SKYHOOK_SPLIT;
}
static void bad_visc(struct ctl_params *p)
{
	p->temp_visc_per_c = 1.2;
}
static void bad_rough(struct ctl_params *p)
{
	p->rough_class_off = 3;
}
static void bad_both_front(struct ctl_params *p)
{
	p->axle[1].pos = CTL_AXLE_FRONT;
}
static void bad_speed_absent(struct ctl_params *p)
{
	p->sig[CTL_SIG_SPEED].present = false;
}
static void bad_cutoff(struct ctl_params *p)
{
	p->deriv_cutoff_hz = 300.0;
}
static void bad_preview_window(struct ctl_params *p)
{
	p->preview_window_us = 150000;
}
static void bad_pitch_ratio(struct ctl_params *p)
{
	p->preview_pitch_ratio = 2.5;
}
static void bad_pitch_no_preview(struct ctl_params *p)
{
	p->pitch_inertia_kgm2 = 20.0;
	p->preview_pitch_ratio = 1.0;
}
static void bad_pitch_no_inertia(struct ctl_params *p)
{
	p->preview_window_us = 10000;
	p->preview_pitch_ratio = 1.0;
}
static void bad_preview_one_axle(struct ctl_params *p)
{
	p->n_axles = 1;
	p->preview_window_us = 10000;
}

static const struct {
	void (*mutate)(struct ctl_params *p);
	const char *expect;
} bad_vec[] = {
	{ bad_axles, "n_axles = 3" },
	{ bad_mode, "modes.axle[1] = 21" },
	{ bad_default_mode, "default_mode = 3" },
	{ bad_ftt, "stroke0 = 45000: timeout_us + reaction_us exceeds ftt_us" },
	{ bad_speed_map, "speed_map.speed_kph[2] = 10: must be ascending" },
	{ bad_brake, "brake_kind = 0" },
	{ bad_law, "axle.law[1] = 4: needs the body acceleration" },
	{ bad_visc, "temp_visc_per_c = 1.2" },
	{ bad_rough, "rough_class_off = 3" },
	{ bad_both_front, "axle.pos[1] = 0" },
	{ bad_speed_absent, "speed = 0: must be present" },
	{ bad_cutoff, "deriv_cutoff_hz = 300" },
	{ bad_preview_window, "preview_window_us = 150000: must be within 0..100000" },
	{ bad_preview_one_axle, "preview_window_us = 10000: needs two axles" },
	{ bad_pitch_ratio, "preview_pitch_ratio = 2.5: must be within 0..2 (0 = off)" },
	{ bad_pitch_no_preview, "preview_pitch_ratio = 1: needs the preview on" },
	{ bad_pitch_no_inertia,
	  "preview_pitch_ratio = 1: needs the preview on, pitch_inertia_kgm2" },
};

START_TEST(test_params_invalid)
{
	struct ctl_params p;
	struct ctl_state st;
	char msg[160];

	ctl_params_default(&p);
	bad_vec[_i].mutate(&p);
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, bad_vec[_i].expect), "message '%s' lacks '%s'", msg,
		      bad_vec[_i].expect);
	ck_assert_int_eq(ctl_init(&st, &p), -EINVAL);
	/* a tiny buffer is truncated, never overrun */
	char tiny[6];
	ck_assert_int_eq(ctl_params_check(&p, tiny, sizeof(tiny)), -EINVAL);
	ck_assert_uint_eq(strlen(tiny), 5);
}
END_TEST

START_TEST(test_step_api)
{
	struct rig *r = rig_new();
	struct ctl_state zero;

	memset(&zero, 0, sizeof(zero));
	ck_assert_int_eq(ctl_step(&zero, NULL, T0, &r->out), -EINVAL);
	ck_assert_uint_eq(ctl_next_deadline_us(&zero), UINT64_MAX);
	rig_init(r);
	ck_assert_uint_eq(ctl_next_deadline_us(&r->st), 0);
	ck_assert_int_eq(ctl_step(&r->st, NULL, T0, &r->out), 0);
	/* before any stroke: the safe setting, INIT */
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_INIT);
	ck_assert(r->out.reason & CTL_REASON_FAILSAFE);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 12.0);
	ck_assert(r->out.cmd_due);
	/* time going backwards is refused */
	ck_assert_int_eq(ctl_step(&r->st, NULL, T0 - 1, &r->out), -EINVAL);
	ck_assert_str_eq(ctl_fs_state_name(CTL_FS_RECOVERING), "recovering");
	ck_assert_str_eq(ctl_sig_name(CTL_SIG_MODE_REQ), "mode_req");
	ck_assert_str_eq(ctl_sig_name(99), "unknown");
	free(r);
}
END_TEST

START_TEST(test_start_to_ok_and_base_mode)
{
	struct rig *r = rig_new();

	r->p.default_mode = 0; /* manual comfort */
	rig_init(r);
	r->t = T0;
	rig_step(r); /* strokes + speed at T0? T0 % 20000 == 0 */
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert(r->out.send_now); /* INIT -> OK */
	ck_assert_uint_eq(r->out.mode, 0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_hs, 4.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 6.0);
	ck_assert_double_eq_tol(r->out.axle[0].travel_pct, 20.0 / 70.0 * 100.0, 1e-9);
	/* rear input is shock stroke x leverage 2 */
	ck_assert_double_eq_tol(r->out.axle[1].travel_mm, 20.0, 1e-9);
	rig_run(r, 100000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.fault, 0);
	ck_assert(!(r->out.reason & CTL_REASON_FAILSAFE));
	free(r);
}
END_TEST

static void request_mode(struct rig *r, uint8_t m)
{
	r->t += STROKE_US;
	ctl_inputs_clear(&r->in);
	add(r->in.sample[CTL_SIG_MODE_REQ], &r->in.n_sample[CTL_SIG_MODE_REQ], r->t, m, 0);
	add(r->in.sample[CTL_SIG_STROKE0], &r->in.n_sample[CTL_SIG_STROKE0], r->t, r->travel_mm[0],
	    0);
	add(r->in.sample[CTL_SIG_STROKE1], &r->in.n_sample[CTL_SIG_STROKE1], r->t,
	    r->travel_mm[1] / 2.0, 0);
	ck_assert_int_eq(ctl_step(&r->st, &r->in, r->t, &r->out), 0);
}

START_TEST(test_modes_and_dwell)
{
	struct rig *r = rig_ready();

	ck_assert_uint_eq(r->out.mode_sel, CTL_MODE_AUTO);
	ck_assert(r->out.reason & CTL_REASON_AUTO);
	uint32_t sw = r->out.mode_switches;

	request_mode(r, 1);
	uint64_t t_sw = r->t;
	ck_assert_uint_eq(r->out.mode, 1);
	ck_assert_uint_eq(r->out.mode_sel, 1);
	ck_assert(r->out.send_now);
	ck_assert_uint_eq(r->out.mode_switches, sw + 1);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 10.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 11.0);
	/* a new request inside the dwell is held */
	request_mode(r, 2);
	ck_assert_uint_eq(r->out.mode, 1);
	ck_assert(r->out.reason & CTL_REASON_MODE_HELD);
	ck_assert_uint_le(ctl_next_deadline_us(&r->st), t_sw + r->p.mode_dwell_us);
	rig_run_to(r, t_sw + r->p.mode_dwell_us - STROKE_US);
	ck_assert_uint_eq(r->out.mode, 1);
	ck_assert(r->out.reason & CTL_REASON_MODE_HELD);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->t, t_sw + r->p.mode_dwell_us);
	ck_assert_uint_eq(r->out.mode, 2);
	ck_assert(r->out.send_now);
	ck_assert(!(r->out.reason & CTL_REASON_MODE_HELD));
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 15.0);
	/* an unknown mode is refused with a fault bit */
	request_mode(r, 7);
	ck_assert_uint_eq(r->out.mode, 2);
	ck_assert(r->out.fault & CTL_FAULT_MODE_REQ);
	rig_run(r, r->p.mode_dwell_us);
	request_mode(r, CTL_MODE_AUTO);
	ck_assert(!(r->out.fault & CTL_FAULT_MODE_REQ));
	ck_assert_uint_eq(r->out.mode_sel, CTL_MODE_AUTO);
	ck_assert_uint_eq(r->out.mode, r->p.auto_base_mode);
	free(r);
}
END_TEST

START_TEST(test_speed_map_enter_leave_interp)
{
	struct rig *r = rig_new();

	r->p.overlays_auto &= ~CTL_REASON_ANTI_DIVE; /* the rig slows down at 11 m/s^2 */
	rig_init(r);
	rig_step(r);

	/* 4.9 km/h: below sm_on 5 */
	set_speed(r, 4.9);
	rig_run(r, 100000);
	ck_assert(!(r->out.reason & CTL_REASON_SPEED_MAP));
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0);
	set_speed(r, 5.0);
	rig_run(r, 40000);
	ck_assert(r->out.reason & CTL_REASON_SPEED_MAP);
	/* 22.5 km/h: halfway 15 (+1) .. 30 (+3) = +2 on comp_ls; +1.5 on hs and rebound */
	set_speed(r, 22.5);
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 7.0);
	set_speed(r, 30.0); /* the 30 km/h point: +3, +2, +2 */
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 8.0);
	ck_assert_double_eq(r->out.axle[0].eff.comp_hs, 6.0);
	ck_assert_double_eq(r->out.axle[1].eff.rebound, 8.0);
	/* beyond the table: the last point */
	set_speed(r, 55.0);
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 10.0);
	/* hysteresis: 4 km/h keeps it, 2.9 drops it */
	set_speed(r, 4.0);
	rig_run(r, 40000);
	ck_assert(r->out.reason & CTL_REASON_SPEED_MAP);
	set_speed(r, 2.9);
	rig_run(r, 40000);
	ck_assert(!(r->out.reason & CTL_REASON_SPEED_MAP));
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 5.0);
	/* not in a manual mode; and a setting beyond the damper's range is clipped */
	set_speed(r, 45.0);
	ck_assert(r->out.reason & CTL_REASON_SPEED_MAP);
	request_mode(r, 2); /* firm 15/14/15 */
	ck_assert(!(r->out.reason & CTL_REASON_SPEED_MAP));
	ck_assert(!(r->out.reason & CTL_REASON_CLIPPED));
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 15.0);
	rig_run(r, r->p.mode_dwell_us);
	request_mode(r, CTL_MODE_AUTO);
	free(r);

	/* firm as the automatic base at 45 km/h: 15 + 5 = 20, 14 + 4 = 18, 15 + 3 = 18 */
	r = rig_new();
	r->p.auto_base_mode = 2;
	r->p.modes[2].axle[0].comp_ls = 17.0;
	r->p.overlays_auto &= ~CTL_REASON_ANTI_DIVE;
	rig_init(r);
	rig_step(r);
	set_speed(r, 45.0);
	ck_assert(r->out.reason & CTL_REASON_CLIPPED); /* 17 + 5 = 22 */
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 20.0);
	ck_assert_double_eq(r->out.axle[0].eff.comp_hs, 18.0);
	free(r);
}
END_TEST

START_TEST(test_quantisation_hysteresis)
{
	struct rig *r = rig_new();

	r->p.overlays_auto &= ~CTL_REASON_ANTI_DIVE;
	rig_init(r);
	rig_step(r);

	/* comp_ls = 5 + offset; offset 0..1 over 0..15 km/h. 7.5 km/h -> 5.5 */
	set_speed(r, 6.0); /* 5.4 -> 5 */
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 5.0);
	set_speed(r, 10.5); /* 5.7: within 0.5 + 0.25 of 5: held */
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 5.0);
	set_speed(r, 11.4); /* 5.76 > 5.75: moves to round(5.76) = 6 */
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 6.0);
	set_speed(r, 6.5); /* 5.43: within 0.75 of 6: held at 6 */
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 6.0);
	set_speed(r, 3.0 + 0.5); /* keeps the map on; 5.23 < 5.25: moves to 5 */
	rig_run(r, 40000);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 5.0);
	free(r);
}
END_TEST

/* ---- bottom-out ---- */

START_TEST(test_bottom_out_enter_leave)
{
	struct rig *r = rig_ready();
	double t90 = 0.9 * 70.0;

	/* 89.9 % at standstill, slow: nothing */
	while (r->travel_mm[0] < t90 - 0.07) {
		r->travel_mm[0] = fmin(r->travel_mm[0] + 0.4, t90 - 0.07);
		rig_run(r, STROKE_US);
	}
	rig_run(r, 200000);
	ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	r->travel_mm[0] = t90;
	rig_run(r, STROKE_US);
	uint64_t t_trig = r->t;
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	ck_assert(r->out.axle[0].bottom_out);
	ck_assert(!r->out.axle[1].bottom_out);
	ck_assert(r->out.send_now);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 20.0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_hs, 20.0);
	ck_assert_double_eq(r->out.axle[0].cmd.rebound, 6.0); /* rebound untouched */
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	/* back to 50 %: held until exactly the hold time after the last trigger */
	r->travel_mm[0] = 35.0;
	rig_run_to(r, t_trig + r->p.bo_hold_us - STROKE_US);
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	ck_assert_uint_le(ctl_next_deadline_us(&r->st), t_trig + r->p.bo_hold_us);
	r->t = t_trig + r->p.bo_hold_us - 1;
	rig_step(r);
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	r->t = t_trig + r->p.bo_hold_us;
	rig_step(r);
	ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	ck_assert(r->out.send_now);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0);
	free(r);
}
END_TEST

START_TEST(test_bottom_out_stays_above_exit)
{
	struct rig *r = rig_ready();

	r->travel_mm[0] = 63.0;
	rig_run(r, STROKE_US);
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	/* 85 %: below the entry, above the 80 % exit: stays after the hold */
	r->travel_mm[0] = 0.85 * 70.0;
	rig_run(r, 400000);
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	r->travel_mm[0] = 0.80 * 70.0 - 0.01;
	rig_run(r, STROKE_US * 2);
	ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	free(r);
}
END_TEST

/* A ramp of the front travel at rate_mm_s from `from` for dur_us. */
static void ramp(struct rig *r, int axle, double from, double rate_mm_s, uint64_t dur_us)
{
	r->travel_mm[axle] = from;
	for (uint64_t t = 0; t < dur_us; t += STROKE_US) {
		r->travel_mm[axle] += rate_mm_s * STROKE_US * 1e-6;
		rig_run(r, STROKE_US);
	}
}

START_TEST(test_bottom_out_fast_compression)
{
	struct rig *r = rig_ready();

	/* 1100 mm/s from 40 % up to 74 %: fast but not deep enough */
	r->travel_mm[0] = 28.0;
	rig_run(r, 10000);
	ramp(r, 0, 28.0, 1100.0, 20000); /* to 50 mm = 71 % */
	ck_assert_double_gt(r->out.axle[0].wheel_vel_mm_s, 1000.0);
	ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	/* on past 75 % (52.5 mm) while still fast */
	while (r->travel_mm[0] < 52.5 - 1e-9) {
		r->travel_mm[0] += 1100.0 * STROKE_US * 1e-6;
		rig_run(r, STROKE_US);
		if (r->travel_mm[0] < 52.5 - 1e-9)
			ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	}
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	free(r);

	/* the same depth slowly: no guard */
	r = rig_ready();
	ramp(r, 0, 28.0, 300.0, 100000); /* to 58 mm = 83 % */
	ck_assert(!(r->out.reason & CTL_REASON_BOTTOM_OUT));
	free(r);
}
END_TEST

/* ---- top-out ---- */

START_TEST(test_top_out_enter_leave)
{
	struct rig *r = rig_ready();

	r->travel_mm[0] = 54.0;
	rig_run(r, 400000); /* the jump's bottom-out is over: 54 mm = 77 % < 80 */
	ck_assert(!(r->out.reason & (CTL_REASON_TOP_OUT | CTL_REASON_BOTTOM_OUT)));
	/* extension at 1100 mm/s: below the 1200 threshold */
	ramp(r, 0, 54.0, -1100.0, 30000);
	ck_assert_double_lt(r->out.axle[0].wheel_vel_mm_s, -1000.0);
	ck_assert(!(r->out.reason & CTL_REASON_TOP_OUT));
	rig_run(r, 300000);
	/* 1300 mm/s: enters at the sample where the filtered velocity passes -1200 */
	r->travel_mm[0] = 54.0;
	double v_before = 0.0;
	bool entered = false;
	for (int k = 0; k < 15 && !entered; k++) {
		v_before = r->out.axle[0].wheel_vel_mm_s;
		r->travel_mm[0] -= 1300.0 * STROKE_US * 1e-6;
		rig_run(r, STROKE_US);
		entered = r->out.reason & CTL_REASON_TOP_OUT;
	}
	ck_assert(entered);
	ck_assert_double_gt(v_before, -1200.0);
	ck_assert_double_le(r->out.axle[0].wheel_vel_mm_s, -1200.0);
	ramp(r, 0, r->travel_mm[0], -1300.0, 10000);
	ck_assert(r->out.reason & CTL_REASON_TOP_OUT);
	ck_assert(r->out.axle[0].top_out);
	ck_assert_double_eq(r->out.axle[0].cmd.rebound, 6.0 + 4.0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0);
	/* stop: velocity decays below 600, then the hold from the last trigger ends it */
	rig_run(r, r->p.to_hold_us - 2 * STROKE_US);
	ck_assert(r->out.reason & CTL_REASON_TOP_OUT);
	rig_run(r, 20000);
	ck_assert(!(r->out.reason & CTL_REASON_TOP_OUT));
	free(r);
}
END_TEST

/* ---- anti-dive ---- */

START_TEST(test_anti_dive_load_transfer)
{
	/* brake at 4.9 m/s^2 with the brake switch: physics.md's worked case */
	struct rig *r = rig_braking(4.9);

	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	ck_assert_double_eq_tol(-r->out.accel_m_s2, 4.9, 1e-4);
	ck_assert_double_eq_tol(r->out.load_transfer_n, 367.5, 0.01);
	/* k = 367.5 / 735 = 0.5: front comp +3, rear rebound +2 */
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0 + 3.0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_hs, 4.0 + 3.0);
	ck_assert_double_eq(r->out.axle[0].cmd.rebound, 6.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 6.0 + 2.0);
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	free(r);
}
END_TEST

START_TEST(test_anti_dive_decel_thresholds_and_dwell)
{
	struct rig *r = rig_manual(no_brake);

	set_speed(r, 45.0);
	rig_run(r, 200000);
	/* 1.9 m/s^2: below the 2.0 entry */
	r->decel_m_s2 = 1.9;
	rig_run(r, 1500000);
	ck_assert_double_eq_tol(-r->out.accel_m_s2, 1.9, 1e-4);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	/* 2.1: enters; the load transfer follows the measured deceleration */
	r->decel_m_s2 = 2.1;
	uint64_t t_on = 0;
	double before = 0.0;
	for (int k = 0; k < 1000 && !t_on; k++) {
		before = -r->out.accel_m_s2;
		rig_run(r, STROKE_US);
		if (r->out.reason & CTL_REASON_ANTI_DIVE)
			t_on = r->t;
	}
	ck_assert_uint_ne(t_on, 0);
	ck_assert(r->out.send_now);
	/* it entered at the step where the deceleration crossed 2.0, not before, not after */
	ck_assert_double_lt(before, 2.0);
	ck_assert_double_ge(-r->out.accel_m_s2, 2.0);
	rig_run(r, 1000000);
	ck_assert_double_eq_tol(r->out.load_transfer_n, 100 * 2.1 * 0.9 / 1.2, 0.01);
	/* 1.3: above the 1.2 exit, stays */
	r->decel_m_s2 = 1.3;
	rig_run(r, 1500000);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	/* coast: leaves once below 1.2 */
	r->decel_m_s2 = 0.0;
	uint64_t t_off = 0;
	for (int k = 0; k < 1000 && !t_off; k++) {
		before = -r->out.accel_m_s2;
		rig_run(r, STROKE_US);
		if (!(r->out.reason & CTL_REASON_ANTI_DIVE))
			t_off = r->t;
	}
	ck_assert_uint_ne(t_off, 0);
	ck_assert_double_gt(before, 1.2);
	ck_assert_double_le(-r->out.accel_m_s2, 1.2);
	/* min-off dwell: braking hard at once does not re-enter before 50 ms */
	r->decel_m_s2 = 8.0;
	rig_run(r, 200000);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	free(r);
}
END_TEST

START_TEST(test_anti_dive_min_on_dwell)
{
	struct rig *r = rig_manual(NULL);

	set_speed(r, 30.0);
	rig_run(r, 200000);
	/* a 40 ms tap of the brake switch (no deceleration yet) */
	r->brake = 1.0;
	uint64_t t_on = 0;
	for (int k = 0; k < 20 && !t_on; k++) {
		rig_run(r, STROKE_US);
		if (r->out.reason & CTL_REASON_ANTI_DIVE)
			t_on = r->t;
	}
	ck_assert_uint_ne(t_on, 0);
	rig_run(r, 40000);
	r->brake = 0.0;
	/* released, but held on until 100 ms after entering */
	rig_run_to(r, t_on + r->p.ad_min_on_us - STROKE_US);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	rig_run_to(r, t_on + r->p.ad_min_on_us);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	/* below ad_min_kph no anti-dive */
	set_speed(r, 4.0);
	rig_run(r, 200000);
	r->brake = 1.0;
	rig_run(r, 200000);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	free(r);
}
END_TEST

static void pressure_brake(struct ctl_params *p)
{
	p->brake_kind = CTL_BRAKE_PRESSURE;
	p->sig[CTL_SIG_BRAKE].max = 100.0;
}

START_TEST(test_anti_dive_pressure)
{
	struct rig *r = rig_manual(pressure_brake);

	set_speed(r, 30.0);
	r->brake = 2.9; /* below the 3 bar entry */
	rig_run(r, 200000);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	r->brake = 3.0;
	rig_run(r, 40000);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	/* 10 bar predicts 5 m/s^2 (0.5 per bar), more than measured (0): dF = 375 N */
	r->brake = 10.0;
	rig_run(r, 40000);
	ck_assert_double_eq_tol(r->out.load_transfer_n, 100.0 * 5.0 * 0.9 / 1.2, 1e-9);
	/* k = 375/735: front +3.06 -> 8, rear rebound +2.04 -> 8 */
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 8.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 8.0);
	/* 1.6 bar keeps it (leave at 1.5), 1.5 drops it */
	r->brake = 1.6;
	rig_run(r, 200000);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	r->brake = 1.5;
	rig_run(r, 40000);
	ck_assert(!(r->out.reason & CTL_REASON_ANTI_DIVE));
	ck_assert_double_eq(r->out.load_transfer_n, 0.0);
	free(r);
}
END_TEST

START_TEST(test_anti_dive_without_speed)
{
	struct rig *r = rig_manual(NULL);

	set_speed(r, 30.0);
	r->feed_speed = false;
	rig_run(r, 100000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	/* the switch alone, with the assumed 3 m/s^2: dF = 225 N, k = 0.306: +1.84, +1.22 */
	r->brake = 1.0;
	rig_run(r, 40000);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	ck_assert_double_eq_tol(r->out.load_transfer_n, 225.0, 1e-9);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 7.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 7.0);
	free(r);
}
END_TEST

START_TEST(test_fs_speed_implausible)
{
	struct rig *r = rig_ready();

	set_speed(r, 20.0);
	/* the speed sensor jumps to 80 km/h (outside 0..60 + 5) */
	r->speed_kph = r->speed_cur = 80.0;
	uint64_t t_bad = 0;
	while (!t_bad) {
		rig_run(r, STROKE_US);
		if (r->out.sig_state[CTL_SIG_SPEED] == CTL_SIG_PENDING)
			t_bad = r->t;
	}
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_double_eq(r->out.speed_kph, 20.0); /* last good value */
	rig_run_to(r, t_bad + 40000 - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert(r->out.fault & CTL_FAULT_SPEED);
	ck_assert(r->out.fault & CTL_FAULT_RANGE);
	ck_assert(r->out.reason & CTL_REASON_NO_SPEED);
	free(r);
}
END_TEST

START_TEST(test_fs_accel_loss_drops_law)
{
	struct rig *r = rig_law(CTL_LAW_ADD, false);

	ck_assert(r->out.reason & CTL_REASON_LAW);
	r->p.sig[CTL_SIG_ACCEL0].present = false; /* the rig stops sending it */
	rig_run(r, 3 * STROKE_US);
	ck_assert(!(r->out.reason & CTL_REASON_LAW));
	ck_assert(r->out.fault & CTL_FAULT_ACCEL);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert_double_eq(r->out.axle[0].body_vel_m_s, 0.0);
	free(r);
}
END_TEST

START_TEST(test_mode_request_timeout)
{
	struct rig *r = rig_new();

	r->p.sig[CTL_SIG_MODE_REQ].cycle_us = 100000;
	rig_init(r);
	rig_step(r);
	request_mode(r, 2);
	uint64_t t_req = r->t;
	ck_assert_uint_eq(r->out.mode, 2);
	rig_run_to(r, t_req + 300000 - STROKE_US);
	ck_assert(!(r->out.fault & CTL_FAULT_MODE_REQ));
	rig_run(r, STROKE_US);
	ck_assert(r->out.fault & CTL_FAULT_MODE_REQ);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert_uint_eq(r->out.mode, 2); /* the last request stays */
	free(r);
}
END_TEST

START_TEST(test_priority_brake_during_bottom_out)
{
	struct rig *r = rig_braking(4.9);

	r->travel_mm[0] = 65.0; /* 93 %: bottom-out while braking */
	rig_run(r, STROKE_US);
	ck_assert(r->out.reason & CTL_REASON_ANTI_DIVE);
	ck_assert(r->out.reason & CTL_REASON_BOTTOM_OUT);
	/* bottom-out wins on the front compression; anti-dive keeps the rear rebound */
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 20.0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_hs, 20.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 8.0);
	/* and the fail-safe wins over both */
	r->bus = CTL_BUS_OFF;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert_uint_eq(r->out.reason & (CTL_REASON_ANTI_DIVE | CTL_REASON_BOTTOM_OUT), 0);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 12.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 12.0);
	free(r);
}
END_TEST

START_TEST(test_top_out_with_anti_dive_adds)
{
	struct rig *r = rig_braking(4.9);

	/* rear wheel extends fast while braking: rebound gets both offsets */
	ramp(r, 1, 40.0, -1500.0, 20000);
	ck_assert(r->out.reason & CTL_REASON_TOP_OUT);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 6.0 + 4.0 + 2.0);
	free(r);
}
END_TEST

/* ---- temperature ---- */

START_TEST(test_temp_compensation)
{
	struct rig *r = rig_manual(continuous_front);

	rig_run(r, 200000);
	ck_assert(!(r->out.reason & CTL_REASON_TEMP_COMP));
	/* 70 degC, ref 30: viscosity 0.985^40 */
	r->temp_c[0] = 70.0;
	rig_run(r, 200000);
	ck_assert(r->out.reason & CTL_REASON_TEMP_COMP);
	double f = pow(0.985, 40.0);
	double c = 300.0 + 5.0 / 20.0 * 2200.0;
	double s = (c / f - 300.0) / 2200.0 * 20.0;
	ck_assert_double_eq_tol(f, 0.5463, 1e-4);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, s, 1e-9);
	ck_assert_double_gt(r->out.axle[0].cmd.comp_ls, 11.0);
	/* the rear is still at 30 degC */
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	/* cold oil: softer */
	r->temp_c[0] = 10.0;
	rig_run(r, 3000000); /* rate limit 10 degC/s: step in 0.1 s samples is 60/0.1 */
	ck_assert_double_lt(r->out.axle[0].cmd.comp_ls, 5.0);
	free(r);
}
END_TEST

START_TEST(test_temp_deadband_hysteresis)
{
	struct rig *r = rig_manual(NULL);

	rig_run(r, 200000);
	r->temp_c[0] = 32.9;
	rig_run(r, 300000);
	ck_assert(!(r->out.reason & CTL_REASON_TEMP_COMP));
	r->temp_c[0] = 33.0;
	rig_run(r, 300000);
	ck_assert(r->out.reason & CTL_REASON_TEMP_COMP);
	r->temp_c[0] = 31.6;
	rig_run(r, 300000);
	ck_assert(r->out.reason & CTL_REASON_TEMP_COMP);
	r->temp_c[0] = 31.4;
	rig_run(r, 300000);
	ck_assert(!(r->out.reason & CTL_REASON_TEMP_COMP));
	free(r);
}
END_TEST

/* ---- semi-active laws ---- */

START_TEST(test_law_skyhook)
{
	struct rig *r = rig_law(CTL_LAW_SKYHOOK, true);

	ck_assert(r->out.reason & CTL_REASON_LAW);
	ck_assert(r->out.axle[0].law);
	ck_assert(!r->out.axle[1].law);
	/* body still, wheel still: c_min on the (compression) channel */
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	/* body moving up (accel pulse), wheel compressing: same sign -> c_min */
	r->accel[0] = 5.0;
	rig_run(r, 50000);
	r->accel[0] = 0.0;
	rig_run(r, 2000);
	double vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_gt(vb, 0.2);
	/* now extend the wheel (v_rel < 0) while the body moves up: skyhook wants damping */
	ramp(r, 0, 30.0, -200.0, 30000);
	double v_rel = r->out.axle[0].wheel_vel_mm_s * 1e-3;
	vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_lt(v_rel, -0.1);
	double cd = -1500.0 * vb / v_rel;
	double s = (cd - 300.0) / 2200.0 * 20.0;
	if (s > 20.0)
		s = 20.0;
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, s, 1e-6);
	ck_assert_double_gt(r->out.axle[0].cmd.rebound, 6.0);
	free(r);
}
END_TEST

/* Setting of the default damper (300..2500 N s/m over 0..20) for c, clipped. */
static double sky_setting(double c)
{
	double v = (c - 300.0) / 2200.0 * 20.0;

	return v < 0.0 ? 0.0 : v > 20.0 ? 20.0 : v;
}

START_TEST(test_law_skyhook_split)
{
	struct rig *r = rig_law(CTL_LAW_SKYHOOK_SPLIT, true);
	const struct ctl_axle_params *ap = &r->p.axle[0];
	double vb, vr;

	ck_assert_double_eq(ap->c_sky_ns_m, 1500.0);
	ck_assert_double_eq(ap->sky_soft, 0.0);
	ck_assert_double_eq(ap->sky_vrel_floor_m_s, 0.1);
	ck_assert(r->out.reason & CTL_REASON_LAW);
	ck_assert(r->out.axle[0].law);
	/* body still: no demand, both channels soft (the base mode's 5/4/6 is replaced) */
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 0.0, 1e-9);
	/* body moving up, stroke still: the rebound takes c_sky * v_b / floor, compression soft */
	r->accel[0] = 8.0;
	rig_run(r, 10000);
	r->accel[0] = 0.0;
	rig_run(r, 2000);
	vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_gt(vb, 0.0);
	ck_assert_double_lt(fabs(r->out.axle[0].wheel_vel_mm_s), 1.0);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, sky_setting(1500.0 * vb / 0.1), 1e-6);
	ck_assert_double_gt(r->out.axle[0].cmd.rebound, 3.0);
	ck_assert_double_lt(r->out.axle[0].cmd.rebound, 19.0); /* proportional, not clipped */
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, 0.0, 1e-9);
	/* compressing at 0.3 m/s: the same channels, the demand divided by |v_rel| */
	ramp(r, 0, 30.0, 300.0, 20000);
	vb = r->out.axle[0].body_vel_m_s;
	vr = r->out.axle[0].wheel_vel_mm_s * 1e-3;
	ck_assert_double_gt(vr, 0.2);
	ck_assert_double_gt(vb, 0.0);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, sky_setting(1500.0 * vb / vr), 1e-6);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	/* body moving down fast, stroke still: compression firm (clipped at 20), rebound soft */
	r->accel[0] = -20.0;
	rig_run(r, 30000);
	ck_assert_double_lt(r->out.axle[0].body_vel_m_s, -0.2);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 20.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, 20.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 0.0, 1e-9);
	/* the rear has no law: its base mode */
	ck_assert(!r->out.axle[1].law);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 6.0);
	free(r);
}
END_TEST

/*
 * sky_vrel_rms_ratio: after a second of travel swinging +-10 mm at 5 Hz (RMS travel velocity
 * 0.22 m/s) the stroke stops and the body moves up; with the ratio 1 the rebound demand is
 * divided by about that RMS, not by the 0.1 m/s floor.
 */
START_TEST(test_law_split_rms_floor)
{
	double reb[2], vb[2];

	for (int k = 0; k < 2; k++) {
		struct rig *r = rig_new();

		rig_law_params(r, CTL_LAW_SKYHOOK_SPLIT, true, false);
		r->p.axle[0].sky_vrel_rms_ratio = k ? 1.0 : 0.0;
		rig_init(r);
		rig_step(r);
		rig_run(r, 200000);
		for (uint64_t t = 0; t < 1000000; t += STROKE_US) {
			r->travel_mm[0] = 30.0 + 10.0 * sin(2.0 * M_PI * 5.0 * (double)t * 1e-6);
			rig_run(r, STROKE_US);
		}
		r->travel_mm[0] = 30.0;
		rig_run(r, 20000);
		r->accel[0] = 8.0;
		rig_run(r, 10000);
		r->accel[0] = 0.0;
		rig_run(r, 2000);
		ck_assert_double_lt(fabs(r->out.axle[0].wheel_vel_mm_s), 1.0);
		vb[k] = r->out.axle[0].body_vel_m_s;
		ck_assert_double_gt(vb[k], 0.0);
		reb[k] = r->out.axle[0].cmd.rebound;
		free(r);
	}
	ck_assert_double_eq_tol(reb[0], sky_setting(1500.0 * vb[0] / 0.1), 1e-6);
	ck_assert_double_lt(reb[1], reb[0] - 1.0);
	ck_assert_double_ge(reb[1], sky_setting(1500.0 * vb[1] / 0.25));
	ck_assert_double_le(reb[1], sky_setting(1500.0 * vb[1] / 0.15));
}
END_TEST

/*
 * preview_window_s (the rear-wheel preview): at 18 km/h (5 m/s) the front travel rises by 30 mm
 * at 0.3 m/s and stays there (the body still), as over the edge of a step; the rear's body sinks
 * on its wheel (the travel takes it up), so its split skyhook holds the compression at
 * c_sky |v_b| / |v_rel|. A wheelbase later
 * (1.2 m: 240 ms) the rear meets what the front met: with the preview its compression demand is
 * divided by the previewed travel velocity from just before the edge arrives, and is far softer;
 * before and well after, the two are the same (within what the travel's derivative filter lags
 * behind the body's sinking).
 */
/* The front law through the pitch for preview_ride: the front's law and pitch keys. */
struct pitch_keys {
	uint8_t front_law;
	double inertia_kgm2, ratio;
};

static void preview_rig(struct rig *r, bool on, uint32_t span_us, const struct pitch_keys *pk)
{
	rig_law_params(r, pk ? pk->front_law : CTL_LAW_SKYHOOK_SPLIT, true, false);
	r->p.sig[CTL_SIG_ACCEL1].present = true;
	r->p.axle[1].law = CTL_LAW_SKYHOOK_SPLIT;
	r->p.axle[1].sky_damping_ratio = 0.0;
	r->p.axle[1].ground_damping_ratio = 0.0;
	r->p.axle[1].mix_cross_frac = -1.0;
	r->p.axle[1].c_sky_ns_m = 1500.0;
	r->p.axle[1].damper.act_step = 0.0;
	r->p.preview_lead_us = 12000;
	r->p.preview_window_us = on ? 10000 : 0;
	r->p.preview_span_us = span_us;
	if (pk) {
		r->p.pitch_inertia_kgm2 = pk->inertia_kgm2;
		r->p.preview_pitch_ratio = pk->ratio;
	}
	rig_init(r);
	rig_step(r);
	set_speed(r, 18.0);
	rig_run(r, 300000);
}

/*
 * The ride above without (k 0) and with (k 1) the preview, every 2 ms for 400 ms from the edge
 * at the front: the rear's compression in comp; with pk (the front law through the pitch, in
 * both rides, k 0 with its ratio 0), the front's compression in front[0][k] and its rebound in
 * front[1][k] instead. With reload, a reload (ctl_carry) 200 ms in, its reset bits of the
 * preview rig in *ret_reset.
 */
static void preview_ride_pitch(uint32_t span_us, const struct pitch_keys *pk, double comp[2][200],
			       double (*front)[2][200], void (*reload)(struct ctl_params *p),
			       uint32_t *ret_reset)
{
	for (int k = 0; k < 2; k++) {
		struct rig *r = rig_new();
		struct pitch_keys off;
		double vb = 0.0;

		if (pk) {
			off = *pk;
			off.ratio = 0.0;
		}
		ck_assert_double_eq(r->p.ad_wheelbase_m, 1.2);
		preview_rig(r, pk || k == 1, span_us, pk ? (k == 1 ? pk : &off) : NULL);
		uint64_t t_edge = r->t;

		for (int n = 0; n < 200; n++) {
			uint64_t dt = r->t - t_edge;

			if (dt < 100000)
				r->travel_mm[0] = 20.0 + 0.3 * (double)dt * 1e-3;
			/* the rear body sinks from 150 ms on at about 0.1 m/s */
			r->accel[1] = dt >= 150000 && dt < 175000 ? -4.0 : 0.0;
			r->travel_mm[1] -= r->out.axle[1].body_vel_m_s * STROKE_US * 1e-3;
			if (reload && n == 100) {
				uint32_t reset = rig_reload(r, reload);

				if (k)
					*ret_reset = reset;
			}
			rig_run(r, STROKE_US);
			if (pk) {
				front[0][k][n] = r->out.axle[0].cmd.comp_ls;
				front[1][k][n] = r->out.axle[0].cmd.rebound;
			} else {
				comp[k][n] = r->out.axle[1].cmd.comp_ls;
			}
			if (n == 120)
				vb = r->out.axle[1].body_vel_m_s;
		}
		ck_assert_double_lt(vb, -0.06);
		ck_assert(r->out.axle[1].law);
		free(r);
	}
}

static void preview_ride(uint32_t span_us, double comp[2][200],
			 void (*reload)(struct ctl_params *p), uint32_t *ret_reset)
{
	preview_ride_pitch(span_us, NULL, comp, NULL, reload, ret_reset);
}

/* Samples n0..n1-1 of the ride: with the preview within 0.2 of without (the derivative filter's
 * lag behind the body's sinking), or softer than half of it. */
static void preview_expect_same(double comp[2][200], int n0, int n1)
{
	for (int n = n0; n < n1; n++)
		ck_assert_msg(fabs(comp[1][n] - comp[0][n]) < 0.2, "%d ms: %g != %g", 2 * (n + 1),
			      comp[1][n], comp[0][n]);
}

static void preview_expect_softer(double comp[2][200], int n0, int n1)
{
	for (int n = n0; n < n1; n++)
		ck_assert_msg(comp[1][n] < 0.5 * comp[0][n], "%d ms: %g, without %g", 2 * (n + 1),
			      comp[1][n], comp[0][n]);
}

START_TEST(test_law_preview_rear)
{
	double comp[2][200];

	preview_ride(0, comp, NULL, NULL);
	/* until the edge is near the rear (240 ms less lead and window: from 218 ms) the same */
	preview_expect_same(comp, 0, 105);
	ck_assert_double_gt(comp[0][104], 3.0); /* firm by skyhook */
	/* as the edge passes under the rear (240..340 ms) the preview softens the compression */
	preview_expect_softer(comp, 116, 155);
	/* once the edge has passed the rear (340 ms), the same again */
	preview_expect_same(comp, 171, 200);
	ck_assert_double_gt(comp[0][199], 2.0);
}
END_TEST

/*
 * preview_span_us: the same edge, with the road's rise over the next 0.1 s looked at. The
 * inverted front quarter car (its 50 N/mm spring on a 25 N/mm tyre, the body held) says the
 * road rises 90 mm, far more than the 15-20 mm the rear's 70 mm of travel has left below the
 * bottom-out guard's 75 %: the compression is not softened until so little of the rise is
 * left ahead that it fits (the edge's last 20 ms or so, from about 320 ms).
 */
START_TEST(test_law_preview_travel_gate)
{
	double comp[2][200];

	preview_ride(100000, comp, NULL, NULL);
	preview_expect_same(comp, 0, 150);
}
END_TEST

/*
 * preview_pitch_ratio (the front law through the pitch), the ride above with the mixed
 * skyhook-ADD law on a still front: as the rear meets the edge (from 218 ms, the lead and the
 * window before 240 ms, until its 90 mm of road have passed, 340 ms), the rear's previewed
 * compression (0.9 m/s) raises its force by a few hundred newtons. With a pitch inertia below
 * m a b (20 against 32.9 kg m^2 for the rig's 42.5 and 49.5 kg on 1.2 m) that pitches the
 * nose down, and the front's ADD branch sets the compression firm before its accelerometer
 * can see it; above m a b (60) the heave wins and lifts the front point: the rebound is set
 * firm; at m a b the axles are decoupled and nothing changes. Before the rear's edge and
 * after it the front is set as without the pitch.
 */
START_TEST(test_law_preview_pitch_front)
{
	struct ctl_params d;
	double front[2][2][200];

	ctl_params_default(&d);
	double mf = d.sprung_mass_kg[0], mr = d.sprung_mass_kg[1], L = d.ad_wheelbase_m;
	const struct pitch_keys nose_down = { CTL_LAW_SH_ADD_SPLIT, 20.0, 1.0 },
				lift = { CTL_LAW_SH_ADD_SPLIT, 60.0, 1.0 },
				decoupled = { CTL_LAW_SH_ADD_SPLIT, L * L * mf * mr / (mf + mr),
					      1.0 };

	preview_ride_pitch(0, &nose_down, NULL, front, NULL, NULL);
	for (int ch = 0; ch < 2; ch++) {
		preview_expect_same(front[ch], 0, 105);
		preview_expect_same(front[ch], 175, 200);
	}
	for (int n = 112; n < 156; n++) {
		ck_assert_msg(front[0][1][n] > front[0][0][n] + 3.0, "%d ms: comp %g, without %g",
			      2 * (n + 1), front[0][1][n], front[0][0][n]);
		ck_assert_double_lt(fabs(front[1][1][n] - front[1][0][n]), 0.2);
	}
	preview_ride_pitch(0, &lift, NULL, front, NULL, NULL);
	for (int n = 112; n < 156; n++) {
		ck_assert_msg(front[1][1][n] > front[1][0][n] + 3.0,
			      "%d ms: rebound %g, without %g", 2 * (n + 1), front[1][1][n],
			      front[1][0][n]);
		ck_assert_double_lt(fabs(front[0][1][n] - front[0][0][n]), 0.2);
	}
	preview_ride_pitch(0, &decoupled, NULL, front, NULL, NULL);
	for (int ch = 0; ch < 2; ch++)
		preview_expect_same(front[ch], 0, 200);
}
END_TEST

static void same_params(struct ctl_params *p)
{
	(void)p;
}

static void softer_front_tyre(struct ctl_params *p)
{
	p->tyre_rate_n_per_mm[0] = 20.0;
}

/*
 * A reload between the front's edge and the rear's keeps the record (the same front quarter car
 * and wheelbase): the rear still meets the edge softened. One that changes the front tyre
 * restarts it (CTL_CARRY_PREVIEW): the edge is not in the new record.
 */
START_TEST(test_law_preview_reload)
{
	double comp[2][200];
	uint32_t reset = 0xffffffffu;

	preview_ride(0, comp, same_params, &reset);
	ck_assert_uint_eq(reset & CTL_CARRY_PREVIEW, 0);
	preview_expect_softer(comp, 116, 155);
	preview_ride(0, comp, softer_front_tyre, &reset);
	ck_assert_uint_ne(reset & CTL_CARRY_PREVIEW, 0);
	preview_expect_same(comp, 116, 155);
}
END_TEST

/*
 * One 2 ms step with the accelerometer at a_m_s2; returns the bias-removed acceleration the law
 * saw, recovered from two published body velocities by the integrator's own update
 * (v1 = v0 + (a_hp - w v0) dt, w = 2 pi body_hp_hz).
 */
static double accel_step(struct rig *r, double a_m_s2)
{
	double w = 2.0 * M_PI * r->p.body_hp_hz, dt = STROKE_US * 1e-6;
	double v0 = r->out.axle[0].body_vel_m_s;

	r->accel[0] = a_m_s2;
	rig_run(r, STROKE_US);
	return (r->out.axle[0].body_vel_m_s - v0) / dt + w * v0;
}

START_TEST(test_law_sh_add_split)
{
	struct rig *r = rig_law_gain(CTL_LAW_SH_ADD_SPLIT, true, true);
	const struct ctl_axle_params *ap = &r->p.axle[0];
	double alpha = 2.0 * M_PI * 5.0, a, vb;

	ck_assert_double_eq(ap->c_sky_ns_m, 3000.0);
	ck_assert_double_eq(ap->mix_cross_hz, 5.0);
	ck_assert_double_eq(ap->sky_vrel_floor_m_s, 0.1);
	ck_assert(r->out.axle[0].law);
	/* body still: no demand, both channels soft */
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 0.0, 1e-9);
	/*
	 * Acceleration dominates (a 1 m/s^2 step from rest: |a| ~ 1 > alpha |v_b| ~ 0.06), upward:
	 * the rebound opposes it with c_sky |a| / alpha / floor (3000 * 1 / 31.4 / 0.1 = 955 N s/m,
	 * about 6 clicks), compression soft.
	 */
	a = accel_step(r, 1.0);
	vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_gt(a, 0.99);
	ck_assert_double_gt(fabs(a), alpha * fabs(vb));
	ck_assert_double_lt(fabs(r->out.axle[0].wheel_vel_mm_s), 1.0);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, sky_setting(3000.0 * a / alpha / 0.1),
				1e-6);
	ck_assert_double_gt(r->out.axle[0].cmd.rebound, 5.5);
	ck_assert_double_lt(r->out.axle[0].cmd.rebound, 6.5);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, 0.0, 1e-9);
	/*
	 * Body still moving up (v_b > 0) but now accelerating down: skyhook would firm the
	 * rebound; the acceleration dominates, so the compression takes the demand instead.
	 */
	accel_step(r, 3.0);
	a = accel_step(r, -1.5);
	vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_gt(vb, 0.0);
	ck_assert_double_lt(a, -1.4);
	ck_assert_double_gt(fabs(a), alpha * fabs(vb));
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls,
				sky_setting(3000.0 * fabs(a) / alpha / 0.1), 1e-6);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, r->out.axle[0].cmd.comp_ls, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 0.0, 1e-9);
	/* a hard upward kick: the demand clips at act_max */
	a = accel_step(r, 20.0);
	ck_assert_double_gt(3000.0 * a / alpha / 0.1, 2500.0);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 20.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	/*
	 * Let the body coast up (input 0): the velocity dominates (|a_hp| = the small bias left,
	 * alpha v_b well above it) and the law is the split skyhook, c_sky v_b / floor.
	 */
	accel_step(r, 0.0);
	a = accel_step(r, 0.0);
	vb = r->out.axle[0].body_vel_m_s;
	ck_assert_double_gt(vb, 0.03);
	ck_assert_double_lt(fabs(a), alpha * vb);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, sky_setting(3000.0 * vb / 0.1), 1e-6);
	ck_assert_double_lt(r->out.axle[0].cmd.rebound, 19.0); /* proportional, not clipped */
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	free(r);
}
END_TEST

START_TEST(test_params_sky)
{
	struct ctl_params p;
	char msg[160];

	ctl_params_default(&p);
	p.axle[0].sky_vrel_floor_m_s = 0.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.sky_vrel_floor_m_s[0] = 0"), "'%s'", msg);
	ctl_params_default(&p);
	p.axle[1].sky_vrel_rms_ratio = -0.5;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.sky_vrel_rms_ratio[1] = -0.5"), "'%s'", msg);
	ctl_params_default(&p);
	p.axle[1].sky_soft = 21.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.sky_soft[1] = 21"), "'%s'", msg);
	ctl_params_default(&p);
	p.axle[0].law = 6;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "unknown law (0..5)"), "'%s'", msg);
	/* the crossover is checked where the mixed law uses it, ignored by the others */
	ctl_params_default(&p);
	p.axle[1].mix_cross_frac = -1.0; /* the absolute crossover */
	ck_assert_int_eq(p.axle[0].law, CTL_LAW_SH_ADD_SPLIT);
	p.axle[1].mix_cross_hz = 0.4;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.mix_cross_hz[1] = 0.4"), "'%s'", msg);
	p.axle[1].mix_cross_hz = 20.5;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	p.axle[1].mix_cross_hz = 20.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), 0);
	p.axle[1].mix_cross_hz = 0.4;
	p.axle[1].law = CTL_LAW_SKYHOOK_SPLIT;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), 0);
}
END_TEST

/*
 * The gains in the vehicle's own terms. Hand-computed vector: k_wheel 40 N/mm, m_sprung 40 kg:
 * critical damping 2 sqrt(40000 x 40) = 2529.8 N s/m; k_tyre 40 N/mm in series gives a ride
 * rate of 20 N/mm, f_body = sqrt(20000 / 40) / 2 pi = 3.559 Hz; m_unsprung 5 kg: f_hop =
 * sqrt(80000 / 5) / 2 pi = 20.13 Hz, its critical damping 2 sqrt(80000 x 5) = 1264.9 N s/m.
 * Then the scaling a tuning must survive: the same vehicle with every mass and rate x 4 keeps
 * its frequencies (the crossover) and takes 4 x the damping.
 */
START_TEST(test_params_relative)
{
	struct ctl_params p;
	struct ctl_axle_modes m;
	char msg[160];

	ctl_params_default(&p);
	p.wheel_rate_n_per_mm[0] = 40.0;
	p.tyre_rate_n_per_mm[0] = 40.0;
	p.sprung_mass_kg[0] = 40.0;
	p.unsprung_mass_kg[0] = 5.0;
	ctl_axle_modes(&p, 0, &m);
	ck_assert_double_eq_tol(m.body_crit_ns_m, 2529.8, 0.05);
	ck_assert_double_eq_tol(m.body_hz, 3.559, 0.001);
	ck_assert_double_eq_tol(m.hop_hz, 20.13, 0.01);
	ck_assert_double_eq_tol(m.hop_crit_ns_m, 1264.9, 0.05);
	p.axle[0].sky_damping_ratio = 1.0;
	p.axle[0].ground_damping_ratio = 0.5;
	p.axle[0].mix_cross_frac = 0.0;
	ctl_params_resolve(&p);
	ck_assert_double_eq_tol(p.axle[0].c_sky_ns_m, 2529.8, 0.05);
	ck_assert_double_eq_tol(p.axle[0].c_ground_ns_m, 632.5, 0.05);
	ck_assert_double_eq_tol(p.axle[0].mix_cross_hz, m.body_hz, 1e-9);
	p.axle[0].mix_cross_frac = 1.0;
	ctl_params_resolve(&p);
	ck_assert_double_eq_tol(p.axle[0].mix_cross_hz, m.hop_hz, 1e-9);
	p.axle[0].mix_cross_frac = 0.5; /* the geometric mean */
	ctl_params_resolve(&p);
	ck_assert_double_eq_tol(p.axle[0].mix_cross_hz, sqrt(3.559 * 20.13), 0.01);

	struct ctl_params q = p;

	q.wheel_rate_n_per_mm[0] *= 4.0;
	q.tyre_rate_n_per_mm[0] *= 4.0;
	q.sprung_mass_kg[0] *= 4.0;
	q.unsprung_mass_kg[0] *= 4.0;
	ctl_params_resolve(&q);
	ck_assert_double_eq_tol(q.axle[0].c_sky_ns_m, 4.0 * p.axle[0].c_sky_ns_m, 1e-6);
	ck_assert_double_eq_tol(q.axle[0].c_ground_ns_m, 4.0 * p.axle[0].c_ground_ns_m, 1e-6);
	ck_assert_double_eq_tol(q.axle[0].mix_cross_hz, p.axle[0].mix_cross_hz, 1e-9);
	/* an absolute gain stays as set; resolving twice changes nothing */
	q.axle[0].sky_damping_ratio = 0.0;
	q.axle[0].c_sky_ns_m = 1234.0;
	ctl_params_resolve(&q);
	ctl_params_resolve(&q);
	ck_assert_double_eq(q.axle[0].c_sky_ns_m, 1234.0);
	/* the shipped default: the tuned gains on its own vehicle */
	ctl_params_default(&p);
	ctl_params_resolve(&p);
	for (int i = 0; i < 2; i++) {
		ck_assert_double_eq_tol(p.axle[i].c_sky_ns_m, 3000.0, 1.0);
		ck_assert_double_eq_tol(p.axle[i].c_ground_ns_m, 800.0, 1.0);
		ck_assert_double_eq_tol(p.axle[i].mix_cross_hz, 5.0, 0.005);
	}
	/* a relative gain needs its vehicle quantities; the derived gain its range */
	ctl_params_default(&p);
	p.unsprung_mass_kg[1] = 0.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.ground_damping_ratio[1]"), "'%s'", msg);
	ctl_params_default(&p);
	p.axle[0].mix_cross_frac = 1.0; /* 27.6 Hz: above the law's 20 Hz */
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.mix_cross_hz[0] = 27.5"), "'%s'", msg);
}
END_TEST

/* ctl_init uses the resolved gains: a heavier body takes a firmer skyhook demand. */
START_TEST(test_law_relative_gain_acts)
{
	double reb[2];

	for (int k = 0; k < 2; k++) {
		struct rig *r = rig_new();

		r->p.sig[CTL_SIG_ACCEL0].present = true;
		r->p.axle[0].law = CTL_LAW_SKYHOOK_SPLIT;
		r->p.axle[0].damper.act_step = 0.0;
		r->p.sprung_mass_kg[0] = k ? 4.0 * 42.5 : 42.5;
		rig_init(r);
		rig_step(r);
		rig_run(r, 200000);
		r->accel[0] = 1.0;
		rig_run(r, 20000);
		ck_assert_double_gt(r->out.axle[0].body_vel_m_s, 0.0);
		reb[k] = r->out.axle[0].cmd.rebound;
		free(r);
	}
	/* c_sky x 2 (sqrt of 4): the demand in N s/m doubles, the setting rises */
	ck_assert_double_gt(reb[1], reb[0] + 1.0);
}
END_TEST

/* The body kicked by a m/s^2 for 10 ms, then 2 ms coasting: a body velocity, a still stroke. */
static void body_kick(struct rig *r, double a)
{
	r->accel[0] = a;
	rig_run(r, 10000);
	r->accel[0] = 0.0;
	rig_run(r, 2000);
}

/* (Re)start the rig's core with its params as they are now, 200 ms settled. */
static void rig_restart(struct rig *r)
{
	rig_init(r);
	rig_step(r);
	rig_run(r, 200000);
}

/* A three-point damper map, compression and rebound apart (settings 0, 10, 20 clicks). */
static void map3(struct ctl_params *p)
{
	struct ctl_damper_params *d = &p->axle[0].damper;
	static const double set[] = { 0.0, 10.0, 20.0 }, comp[] = { 200.0, 600.0, 3000.0 },
			    reb[] = { 400.0, 1000.0, 4000.0 };

	d->n_map = 3;
	for (int k = 0; k < 3; k++) {
		d->map_setting[k] = set[k];
		d->map_comp_ns_m[k] = comp[k];
		d->map_reb_ns_m[k] = reb[k];
	}
}

/* The rebound map of map3 by hand: setting -> N s/m. */
static double map3_reb(double s)
{
	return s <= 10.0 ? 400.0 + 60.0 * s : 1000.0 + 300.0 * (s - 10.0);
}

static double map3_comp(double s)
{
	return s <= 10.0 ? 200.0 + 40.0 * s : 600.0 + 240.0 * (s - 10.0);
}

/*
 * The damper map (issue 13): the split skyhook's demand in N s/m becomes the setting of each
 * valve through that valve's own map; the same demand gives different clicks on the two.
 */
START_TEST(test_law_damper_map)
{
	struct rig *r = rig_new();

	r->p.sig[CTL_SIG_ACCEL0].present = true;
	r->p.axle[0].law = CTL_LAW_SKYHOOK_SPLIT;
	r->p.axle[0].sky_damping_ratio = 0.0;
	r->p.axle[0].c_sky_ns_m = 1500.0;
	r->p.axle[0].damper.act_step = 0.0;
	map3(&r->p);
	rig_restart(r);
	/* body up, stroke still: rebound = the rebound map's setting for 1500 v_b / 0.1 */
	body_kick(r, 8.0);
	double vb = r->out.axle[0].body_vel_m_s, s = r->out.axle[0].cmd.rebound;

	ck_assert_double_gt(s, 0.5);
	ck_assert_double_lt(s, 19.5);
	ck_assert_double_eq_tol(map3_reb(s), 1500.0 * vb / 0.1, 1e-6);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 0.0, 1e-9);
	/* body down as fast: the compression valve, through its map, gives more clicks */
	body_kick(r, -16.0);
	vb = r->out.axle[0].body_vel_m_s;
	double sc = r->out.axle[0].cmd.comp_ls;

	ck_assert_double_lt(vb, 0.0);
	ck_assert_double_gt(sc, 0.5);
	ck_assert_double_lt(sc, 19.5);
	ck_assert_double_eq_tol(map3_comp(sc), 1500.0 * -vb / 0.1, 1e-6);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 0.0, 1e-9);
	free(r);
}
END_TEST

/* The front skyhook-split rig through three moves (as test_law_skyhook_split): the outputs
 * after each. */
static void map_run(bool two_point, struct ctl_output ret[3])
{
	struct rig *r = rig_law(CTL_LAW_SKYHOOK_SPLIT, true);
	struct ctl_damper_params *d = &r->p.axle[0].damper;

	if (two_point) {
		d->n_map = 2;
		d->map_setting[0] = d->act_min;
		d->map_setting[1] = d->act_max;
		d->map_comp_ns_m[0] = d->map_reb_ns_m[0] = d->c_min_ns_m;
		d->map_comp_ns_m[1] = d->map_reb_ns_m[1] = d->c_max_ns_m;
		rig_restart(r);
	}
	body_kick(r, 8.0);
	ret[0] = r->out;
	ramp(r, 0, 30.0, 300.0, 20000);
	ret[1] = r->out;
	r->accel[0] = -20.0;
	rig_run(r, 30000);
	ret[2] = r->out;
	free(r);
}

/* The linear map is the two-point special case: the same commands, to the last bit. */
START_TEST(test_damper_map_two_point)
{
	struct ctl_output a[3], b[3];

	map_run(false, a);
	map_run(true, b);
	for (int k = 0; k < 3; k++) {
		ck_assert_double_eq(a[k].axle[0].cmd.rebound, b[k].axle[0].cmd.rebound);
		ck_assert_double_eq(a[k].axle[0].cmd.comp_ls, b[k].axle[0].cmd.comp_ls);
	}
	/* and the law did act: a proportional rebound, then the compression clipped firm */
	ck_assert_double_gt(a[0].axle[0].cmd.rebound, 3.0);
	ck_assert_double_eq(a[2].axle[0].cmd.comp_ls, 20.0);
}
END_TEST

START_TEST(test_params_damper_map)
{
	struct ctl_params p;
	char msg[160];

	ctl_params_default(&p);
	map3(&p);
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), 0);
	p.axle[0].damper.map_reb_ns_m[2] = 900.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "axle.damper.map_reb_ns_m[0] = 900"), "'%s'", msg);
	map3(&p);
	p.axle[0].damper.map_setting[2] = 19.0;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
	ck_assert_msg(strstr(msg, "at act_max"), "'%s'", msg);
	map3(&p);
	p.axle[0].damper.n_map = 1;
	ck_assert_int_eq(ctl_params_check(&p, msg, sizeof(msg)), -EINVAL);
}
END_TEST

START_TEST(test_law_add_and_clip)
{
	struct rig *r = rig_law(CTL_LAW_ADD, false);

	/* body accelerating down (after bias removal) while compressing: c_max */
	rig_run(r, 1000000);
	r->accel[0] = -3.0;
	ramp(r, 0, 20.0, 300.0, 20000);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 20.0);
	/* accelerating up while compressing: c_min */
	r->accel[0] = 3.0;
	ramp(r, 0, r->travel_mm[0], 300.0, 20000);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 0.0);
	/* priority: the top-out guard acts on the law's result. Extending fast while the body
	 * accelerates down: ADD gives c_min (0) on the rebound, the guard adds its 4 on top */
	rig_run(r, 1000000);
	r->accel[0] = -3.0;
	ramp(r, 0, 50.0, -1500.0, 20000);
	ck_assert(r->out.reason & CTL_REASON_TOP_OUT);
	ck_assert(r->out.reason & CTL_REASON_LAW);
	ck_assert_double_eq(r->out.axle[0].cmd.rebound, 0.0 + 4.0);
	/* the law is off in a manual mode */
	rig_run(r, 400000);
	request_mode(r, 1);
	ck_assert(!(r->out.reason & CTL_REASON_LAW));
	free(r);
}
END_TEST

START_TEST(test_law_groundhook)
{
	struct rig *r = rig_law(CTL_LAW_GROUNDHOOK, true);

	/* body still, wheel compressing at 0.3 m/s: v_wheel = v_rel, c = c_ground = 800 */
	ramp(r, 0, 20.0, 300.0, 40000);
	double s = (800.0 - 300.0) / 2200.0 * 20.0;
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, s, 0.05);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, s, 0.05);
	free(r);
}
END_TEST

/* ---- fail-safe ---- */

START_TEST(test_fs_stroke_timeout_boundary)
{
	struct rig *r = rig_ready();
	uint64_t last = r->t, to = 3 * STROKE_US;

	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_le(ctl_next_deadline_us(&r->st), last + to);
	r->feed_stroke[0] = false;
	rig_run_to(r, last + to - STROKE_US);
	r->t = last + to - 1;
	rig_step(r);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	r->t = last + to;
	rig_step(r);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.send_now && r->out.cmd_due);
	ck_assert(r->out.reason & CTL_REASON_FAILSAFE);
	ck_assert(r->out.fault & CTL_FAULT_STROKE0);
	ck_assert(r->out.fault & CTL_FAULT_TIMEOUT);
	ck_assert(!(r->out.fault & CTL_FAULT_STROKE1));
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 12.0);
	ck_assert_double_eq(r->out.axle[1].cmd.rebound, 12.0);
	ck_assert(!r->out.axle[0].valid);
	/* detection plus reaction inside the fault-tolerant time */
	ck_assert_uint_le(to + r->p.reaction_us, r->p.ftt_us);
	free(r);
}
END_TEST

/* Implausible stroke values: SAFE exactly ftt - reaction after the first bad sample; _i = 1: a
 * reload while the fault is pending (ctl_carry) does not move that time. */
START_TEST(test_fs_implausible_boundary)
{
	struct rig *r = rig_ready();
	uint64_t confirm = r->p.ftt_us - r->p.reaction_us;

	ck_assert_uint_eq(confirm, 40000);
	r->travel_mm[0] = 80.0; /* > 70 + 5 tolerance */
	rig_run(r, STROKE_US);
	uint64_t t_bad = r->t;
	if (_i)
		ck_assert_uint_eq(rig_reload(r, NULL), 0);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_PENDING);
	ck_assert(r->out.fault & CTL_FAULT_PENDING);
	ck_assert(r->out.fault & CTL_FAULT_RANGE);
	/* the last good value is used meanwhile */
	ck_assert_double_eq_tol(r->out.axle[0].travel_mm, 20.0, 1e-9);
	rig_run_to(r, t_bad + confirm - STROKE_US);
	step_empty(r, t_bad + confirm - 1);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(ctl_next_deadline_us(&r->st), t_bad + confirm);
	step_empty(r, t_bad + confirm);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.send_now && r->out.cmd_due); /* the safe command goes out now */
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 12.0);
	ck_assert(r->out.fault & CTL_FAULT_STROKE0);
	ck_assert(r->out.fault & CTL_FAULT_RANGE);
	/* which leaves reaction_us of the fault-tolerant time for the shell and the damper */
	ck_assert_uint_eq(confirm + r->p.reaction_us, r->p.ftt_us);
	step_empty(r, t_bad + r->p.ftt_us - 1);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	step_empty(r, t_bad + r->p.ftt_us);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	free(r);
}
END_TEST

/* Driving only by the deadlines reaches SAFE at exactly the confirmation time. */
START_TEST(test_fs_deadline_driven)
{
	struct rig *r = rig_ready();
	uint64_t t_bad = r->t + STROKE_US;

	ctl_inputs_clear(&r->in);
	add(r->in.sample[CTL_SIG_STROKE0], &r->in.n_sample[CTL_SIG_STROKE0], t_bad, 200.0, 0);
	add(r->in.sample[CTL_SIG_STROKE1], &r->in.n_sample[CTL_SIG_STROKE1], t_bad, 10.0, 0);
	ck_assert_int_eq(ctl_step(&r->st, &r->in, t_bad, &r->out), 0);
	/* the stroke stops altogether: the timeout (6 ms after the last sample) comes first */
	uint64_t t = t_bad;
	int n = 0;
	while (r->out.fs_state != CTL_FS_SAFE && n++ < 100) {
		t = ctl_next_deadline_us(&r->st);
		step_empty(r, t);
	}
	ck_assert_uint_eq(t, t_bad + 3 * STROKE_US);
	free(r);
}
END_TEST

START_TEST(test_fs_glitch_recovers_without_safe)
{
	struct rig *r = rig_new();

	r->p.sig[CTL_SIG_STROKE0].max_rate_per_s = 10000.0;
	rig_init(r);
	rig_step(r);
	rig_run(r, 100000);

	/* one sample jumping 30 mm in 2 ms (15 m/s > 10 m/s limit) */
	r->travel_mm[0] = 50.0;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_PENDING);
	ck_assert(r->out.fault & CTL_FAULT_RANGE);
	r->travel_mm[0] = 20.0;
	rig_run(r, STROKE_US * (r->p.recover_n - 1));
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_PENDING);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.fault, 0);
	ck_assert_uint_eq(r->out.n_rejected, 1);
	rig_run(r, 100000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);
}
END_TEST

START_TEST(test_fs_e2e_errors)
{
	struct rig *r = rig_ready();
	uint64_t last = r->t;

	/* a frame failing E2E counts as missing: the 6 ms timeout runs from the last good one */
	r->stroke_e2e[0] = E2E_STATUS_CRC_ERROR;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_PENDING);
	ck_assert(r->out.fault & CTL_FAULT_E2E);
	r->stroke_e2e[0] = E2E_STATUS_WRONG_SEQUENCE;
	rig_run_to(r, last + 3 * STROKE_US - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.fault & CTL_FAULT_E2E);
	ck_assert(r->out.fault & CTL_FAULT_TIMEOUT);
	free(r);

	/* one bad frame among good ones: pending, cleared after N good ones */
	r = rig_ready();
	r->stroke_e2e[0] = E2E_STATUS_CRC_ERROR;
	rig_run(r, STROKE_US);
	r->stroke_e2e[0] = E2E_STATUS_OK;
	rig_run(r, STROKE_US * r->p.recover_n);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);

	/* LOST: used, counted as missing */
	r = rig_ready();
	r->stroke_e2e[0] = E2E_STATUS_LOST;
	uint32_t miss = r->out.n_missing;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.n_missing, miss + 1);
	/* REPEATED: dropped as a duplicate, so the timeout runs */
	r->stroke_e2e[0] = E2E_STATUS_REPEATED;
	last = r->t;
	rig_run(r, 3 * STROKE_US - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->t, last + 3 * STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert_uint_ge(r->out.n_dup, 3);
	free(r);
}
END_TEST

/*
 * Stuck-at needs excitation (issue 13): a rough road for the stuck-at tests, both axles'
 * travel and body acceleration swinging in the body mode (1.7 Hz) and a wheel-hop-band
 * component (11 Hz), far above every excite_* threshold. A frozen axle's stroke (or
 * acceleration) holds the value it had when it froze.
 */
struct rough {
	bool on;
	bool stroke_frozen[2], accel_frozen[2];
	double stroke_hold[2], accel_hold[2];
};

static double rough_travel(double t_s, int i)
{
	return 20.0 + 4.0 * sin(2.0 * M_PI * 1.7 * t_s + i) + 1.5 * sin(2.0 * M_PI * 11.0 * t_s);
}

static double rough_accel(double t_s, int i)
{
	return 2.0 * sin(2.0 * M_PI * 1.7 * t_s + i + 0.5) + 0.8 * sin(2.0 * M_PI * 11.0 * t_s);
}

static struct rough rough_road;

static double rough_stroke_fn(struct rig *r, int i)
{
	double t_s = (double)r->t * 1e-6;

	if (rough_road.stroke_frozen[i])
		return rough_road.stroke_hold[i];
	return rough_road.on ? rough_travel(t_s, i) : r->travel_mm[i];
}

/* Step to t_end with the rough road (or the rig's constant inputs when it is off). */
static void rough_run_to(struct rig *r, uint64_t t_end)
{
	while (r->t + STROKE_US <= t_end) {
		double t_s = (double)(r->t + STROKE_US) * 1e-6;

		for (int i = 0; i < 2; i++)
			r->accel[i] = rough_road.accel_frozen[i] ? rough_road.accel_hold[i]
				      : rough_road.on		 ? rough_accel(t_s, i)
								 : 0.0;
		r->t += STROKE_US;
		rig_step(r);
	}
}

/* Both body accelerometers present (unless no_accel), the strokes from rough_stroke_fn, the
 * road off, at 20 km/h. */
static struct rig *rig_stuck_with(bool no_accel, void (*mutate)(struct ctl_params *p))
{
	struct rig *r = rig_new();

	rough_road = (struct rough){ 0 };
	r->p.sig[CTL_SIG_ACCEL0].present = !no_accel;
	r->p.sig[CTL_SIG_ACCEL1].present = !no_accel;
	if (mutate)
		mutate(&r->p);
	r->road = rough_stroke_fn;
	rig_init(r);
	rig_step(r);
	rig_run(r, 100000);
	set_speed(r, 20.0);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	return r;
}

static struct rig *rig_stuck(void)
{
	return rig_stuck_with(false, NULL);
}

/* Freeze axle i's stroke at its next sample, one that moves by more than 0.05 mm from the one
 * before (so that it opens the stuck window), and return that sample's time. */
static uint64_t freeze_stroke(struct rig *r, int i)
{
	for (;;) {
		double t1 = (double)(r->t + STROKE_US) * 1e-6, t0 = (double)r->t * 1e-6;

		if (fabs(rough_travel(t1, i) - rough_travel(t0, i)) > 0.05)
			break;
		rough_run_to(r, r->t + STROKE_US);
	}
	rough_road.stroke_frozen[i] = true;
	rough_road.stroke_hold[i] = rough_travel((double)(r->t + STROKE_US) * 1e-6, i);
	return r->t + STROKE_US;
}

/* Signal sig, frozen from t_freeze on, is OK one sample before stuck_us and stuck at it. */
static void expect_stuck_at(struct rig *r, int sig, uint64_t t_freeze)
{
	uint64_t t_stuck = t_freeze + r->p.sig[sig].stuck_us;

	rough_run_to(r, t_stuck - STROKE_US);
	ck_assert_uint_eq(r->out.sig_state[sig], CTL_SIG_OK);
	rough_run_to(r, t_stuck);
	ck_assert_uint_eq(r->out.sig_state[sig], CTL_SIG_FAULT);
	ck_assert_uint_eq(r->out.sig_cause[sig], CTL_CAUSE_STUCK);
	ck_assert(r->out.fault & CTL_FAULT_STUCK);
}

/* Standing: a constant stroke is fine, whatever the body does. */
START_TEST(test_fs_stuck_standing)
{
	struct rig *r = rig_new();

	rough_road = (struct rough){ .on = true };
	r->p.sig[CTL_SIG_ACCEL0].present = true;
	r->p.sig[CTL_SIG_ACCEL1].present = true;
	r->road = rough_stroke_fn;
	rig_init(r);
	rig_step(r);
	rough_road.stroke_frozen[0] = true;
	rough_road.stroke_hold[0] = 20.0;
	rough_run_to(r, r->t + 3000000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert(!(r->out.fault & CTL_FAULT_STUCK));
	free(r);
}
END_TEST

/*
 * The false positive of issue 13: 10 s at a constant 20 km/h on a smooth road with noiseless
 * sensors (every stroke and acceleration sample the same value): no fault. Before, both strokes
 * and both accelerometers were stuck after stuck_us.
 */
START_TEST(test_fs_stuck_smooth_noiseless)
{
	struct rig *r = rig_stuck();

	rough_run_to(r, r->t + 10000000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.fault, 0);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_ACCEL1], CTL_SIG_OK);
	free(r);
}
END_TEST

/* A reading: v plus a repeatable noise of about sigma (a small LCG), quantised to q. */
static double quantised(uint32_t *seed, double v, double sigma, double q)
{
	double u = 0.0;

	for (int k = 0; k < 4; k++) {
		*seed = *seed * 1664525u + 1013904223u;
		u += (double)(*seed >> 8) / (double)(1u << 24) - 0.5;
	}
	/* the sum of 4 uniforms has sigma sqrt(4 / 12) */
	return nearbyint((v + u * sigma / sqrt(4.0 / 12.0)) / q) * q;
}

/*
 * The same with real sensors on a smooth road: 0.1 mm stroke sensors whose noise (0.01 mm)
 * stays inside one step, so they read a constant, and accelerometers with 0.05 m/s^2 of noise
 * on gravity, quantised to 0.01 m/s^2. 10 s at 20 km/h: no fault.
 */
START_TEST(test_fs_stuck_smooth_quantised)
{
	struct rig *r = rig_stuck();
	uint32_t seed = 13;
	int constant = 0, n = 0;
	double last = NAN, amin = INFINITY, amax = -INFINITY;

	for (uint64_t t_end = r->t + 10000000; r->t + STROKE_US <= t_end;) {
		for (int i = 0; i < 2; i++) {
			r->travel_mm[i] = quantised(&seed, 20.0, 0.01, 0.1);
			r->accel[i] = quantised(&seed, 9.81, 0.05, 0.01);
		}
		amin = fmin(amin, r->accel[0]);
		amax = fmax(amax, r->accel[0]);
		constant += r->travel_mm[0] == last;
		last = r->travel_mm[0];
		n++;
		r->t += STROKE_US;
		rig_step(r);
	}
	/* the quantised stroke reads one value all the time, the accelerometers do not */
	ck_assert_int_eq(constant, n - 1);
	ck_assert_double_ge(amax - amin, 0.1);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.fault, 0);
	free(r);
}
END_TEST

/*
 * The true case: on a rough road (both accelerometers and the rear stroke swing) the front
 * stroke freezes: stuck exactly stuck_us after its first frozen sample, the safe setting at
 * once (a stroke is a required role).
 */
START_TEST(test_fs_stuck_rough_road)
{
	struct rig *r = rig_stuck();

	rough_road.on = true;
	rough_run_to(r, r->t + 2000000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.fault, 0);
	expect_stuck_at(r, CTL_SIG_STROKE0, freeze_stroke(r, 0));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.fault & CTL_FAULT_STROKE0);
	ck_assert(!(r->out.fault & CTL_FAULT_STROKE1));
	free(r);
}
END_TEST

/* Only the body accelerometers are evidence (travel off, road class H). */
static void accel_witness_only(struct ctl_params *p)
{
	p->excite_travel_mm = 0.0;
	p->excite_road_class = 7;
}

/*
 * Each kind of evidence alone is enough: the stroke's own accelerometer (the rear one frozen,
 * the travel no evidence), the other axle's travel (no accelerometers).
 */
START_TEST(test_fs_stuck_one_witness)
{
	for (int k = 0; k < 2; k++) {
		struct rig *r = rig_stuck_with(k == 1, k == 0 ? accel_witness_only : NULL);

		rough_road.on = true;
		rough_run_to(r, r->t + 1500000);
		if (k == 0) {
			rough_road.accel_frozen[1] = true;
			rough_road.accel_hold[1] = 0.3;
		}
		expect_stuck_at(r, CTL_SIG_STROKE0, freeze_stroke(r, 0));
		free(r);
	}
}
END_TEST

/* A frozen body accelerometer on the rough road: stuck after stuck_us, the strokes witness. */
START_TEST(test_fs_stuck_accel)
{
	struct rig *r = rig_stuck();

	rough_road.on = true;
	rough_run_to(r, r->t + 1000000);
	rough_road.accel_frozen[1] = true;
	rough_road.accel_hold[1] = 1.234;
	expect_stuck_at(r, CTL_SIG_ACCEL1, r->t + STROKE_US);
	ck_assert(r->out.fault & CTL_FAULT_ACCEL);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_ACCEL0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	free(r);
}
END_TEST

/*
 * The window restarts whenever the excitation ends: a frozen stroke on a road that is rough
 * for short stretches (the excitation, with the swing's tail, lasting less than stuck_us),
 * smooth in between, is never stuck; once the road stays rough it is, stuck_us after the
 * excitation was seen (within half a swing window of the road turning rough).
 */
START_TEST(test_fs_stuck_needs_continuous_excitation)
{
	struct rig *r = rig_stuck();
	uint64_t stuck = r->p.sig[CTL_SIG_STROKE0].stuck_us;

	rough_road.on = true;
	rough_run_to(r, r->t + 1000000);
	freeze_stroke(r, 0);
	for (int k = 0; k < 5; k++) {
		/* rough for 0.4 stuck_us; the swing lasts at most 1.5 excite_window_us longer */
		rough_road.on = true;
		rough_run_to(r, r->t + stuck * 4 / 10);
		rough_road.on = false;
		rough_run_to(r, r->t + 1500000);
	}
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_OK);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	rough_road.on = true;
	uint64_t t_rough = r->t + STROKE_US;

	rough_run_to(r, t_rough + stuck - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	while (r->out.fs_state != CTL_FS_SAFE && r->t < t_rough + 3 * stuck)
		rough_run_to(r, r->t + STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert_uint_le(r->t, t_rough + stuck + r->p.excite_window_us / 2);
	ck_assert_uint_eq(r->out.sig_cause[CTL_SIG_STROKE0], CTL_CAUSE_STUCK);
	free(r);
}
END_TEST

/* _i = 1: a reload while recovering (ctl_carry) neither ends nor lengthens the recovery. */
START_TEST(test_fs_recovery_n_and_hold)
{
	struct rig *r = rig_ready();

	r->feed_stroke[0] = false;
	rig_run(r, 20000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	r->feed_stroke[0] = true;
	rig_run(r, STROKE_US);
	uint64_t t_good = r->t;
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	if (_i) {
		ck_assert_uint_eq(rig_reload(r, NULL), 0);
		rig_run(r, STROKE_US);
		ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	}
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE0], CTL_SIG_RECOVERING);
	ck_assert(r->out.reason & CTL_REASON_FAILSAFE);
	ck_assert(r->out.fault & CTL_FAULT_STROKE0);
	/* N good samples are there long before the hold: the hold decides */
	rig_run_to(r, t_good + r->p.recover_hold_us - STROKE_US);
	step_empty(r, t_good + r->p.recover_hold_us - 1);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	ck_assert_uint_eq(ctl_next_deadline_us(&r->st), t_good + r->p.recover_hold_us);
	step_empty(r, t_good + r->p.recover_hold_us);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert(r->out.send_now);
	ck_assert_uint_eq(r->out.fault, 0);
	free(r);
}
END_TEST

START_TEST(test_fs_recovery_needs_n_samples)
{
	struct rig *r = rig_new();

	r->p.recover_hold_us = 1000;
	rig_init(r);
	rig_step(r);
	rig_run(r, 100000);
	r->feed_stroke[0] = false;
	rig_run(r, 20000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	r->feed_stroke[0] = true;
	/* the hold (1 ms) is short: N = 10 good samples decide */
	rig_run(r, STROKE_US * (r->p.recover_n - 1));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);
}
END_TEST

START_TEST(test_fs_bad_sample_during_recovery)
{
	struct rig *r = rig_ready();

	r->feed_stroke[0] = false;
	rig_run(r, 20000);
	r->feed_stroke[0] = true;
	rig_run(r, 500000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	r->travel_mm[0] = 90.0;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	r->travel_mm[0] = 20.0;
	rig_run(r, STROKE_US);
	uint64_t t_good = r->t;
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	rig_run_to(r, t_good + r->p.recover_hold_us - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);
}
END_TEST

START_TEST(test_fs_speed_loss_speed_independent)
{
	struct rig *r = rig_ready();

	set_speed(r, 30.0);
	rig_run(r, 100000);
	ck_assert(r->out.reason & CTL_REASON_SPEED_MAP);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 8.0);
	r->feed_speed = false;
	uint64_t last = r->t - r->t % 20000;
	rig_run_to(r, last + 60000 - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	rig_run_to(r, last + 60000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert(r->out.fault & CTL_FAULT_SPEED);
	ck_assert(r->out.fault & CTL_FAULT_TIMEOUT);
	ck_assert(r->out.reason & CTL_REASON_NO_SPEED);
	ck_assert(!(r->out.reason & (CTL_REASON_SPEED_MAP | CTL_REASON_FAILSAFE)));
	ck_assert(!r->out.speed_valid);
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 5.0); /* base mode: speed-independent */
	/* back: recovers after N good samples and the hold */
	r->feed_speed = true;
	rig_run(r, 200000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	rig_run(r, r->p.recover_hold_us);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert(r->out.reason & CTL_REASON_SPEED_MAP);
	free(r);
}
END_TEST

/*
 * Command not achieved (issue 16): the rear damper's valve sticks at 12 while the command goes
 * to comfort (5). The core sees the fault after the old command has left the envelope and the
 * actual setting stayed away for response_us, goes degraded (the damper still damps, the front
 * keeps its control) and keeps commanding; the valve moving again ends the fault.
 */
START_TEST(test_fs_damper_cmd_not_achieved)
{
	struct rig *r = rig_manual(NULL);
	uint32_t resp = r->p.axle[1].damper.response_us;
	uint64_t t0;

	rig_run(r, 500000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	ck_assert(r->out.xcheck_tested & CTL_FAULT_CMD_NA1);
	ck_assert(!(r->out.fault & (CTL_FAULT_CMD_NA0 | CTL_FAULT_CMD_NA1)));
	/* stuck at 12: 7 clicks off, the command stays 5 */
	r->damper_stuck[1] = true;
	r->damper_stuck_at[1] = 12.0;
	t0 = r->t;
	rig_run(r, resp - 20000);
	ck_assert(!(r->out.fault & CTL_FAULT_CMD_NA1));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	/* the command was 5 for long before: the envelope is 5 already, away for response_us */
	rig_run_to(r, t0 + resp + 40000);
	ck_assert(r->out.fault & CTL_FAULT_CMD_NA1);
	ck_assert(!(r->out.fault & CTL_FAULT_CMD_NA0));
	rig_run(r, 10000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert(!(r->out.reason & CTL_REASON_FAILSAFE));
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	/* stuck within the tolerance of the command is achieved */
	r->damper_stuck_at[1] = 5.0 + r->p.axle[1].damper.achieve_tol;
	rig_run(r, resp + 40000);
	ck_assert(!(r->out.fault & CTL_FAULT_CMD_NA1));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	/* the status lost: no verdict, not a command fault */
	r->damper_stuck_at[1] = 12.0;
	r->feed_other = false;
	rig_run(r, 2 * resp);
	ck_assert(!(r->out.fault & CTL_FAULT_CMD_NA1));
	ck_assert(!(r->out.xcheck_tested & CTL_FAULT_CMD_NA1));
	free(r);
}
END_TEST

/* A changing command is not a fault while the actuator follows it within its response time. */
START_TEST(test_fs_damper_cmd_changes_no_fault)
{
	struct rig *r = rig_manual(NULL);

	rig_run(r, 500000);
	for (int k = 0; k < 10; k++) {
		/* comfort, firm, comfort ...: the damper follows one status period late */
		request_mode(r, (k % 2) ? 0 : 2);
		rig_run(r, 300000);
		ck_assert(!(r->out.fault & (CTL_FAULT_CMD_NA0 | CTL_FAULT_CMD_NA1)));
		ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	}
	free(r);
}
END_TEST

/* Both wheels ride a rough road (10 mm at 2 Hz, 3 mm at 11 Hz) for the speed's cross-check. */
static double riding_travel(struct rig *r, int i)
{
	double t_s = (double)r->t * 1e-6;

	return 25.0 + 10.0 * sin(2.0 * M_PI * 2.0 * t_s + i) + 3.0 * sin(2.0 * M_PI * 11.0 * t_s);
}

/* One wheel only, a mechanic pumping the front at a standstill. */
static double pumping_front(struct rig *r, int i)
{
	double t_s = (double)r->t * 1e-6;

	return i ? 20.0 : 25.0 + 15.0 * sin(2.0 * M_PI * 1.5 * t_s);
}

/*
 * Speed against strokes (issue 16): the speed reads 0 while both strokes ride. Implausible
 * after speed_xcheck_us: the speed is not used (no-speed settings, degraded), so a DTC clear or
 * a sag procedure is refused as while moving; it ends when the speed reads moving again.
 */
START_TEST(test_fs_speed_xcheck_standstill)
{
	struct rig *r = rig_ready();
	uint64_t t0;

	r->road = riding_travel;
	t0 = r->t;
	rig_run(r, r->p.speed_xcheck_us - 100000);
	ck_assert(!(r->out.fault & CTL_FAULT_SPEED_XCHECK));
	ck_assert(r->out.speed_valid);
	rig_run_to(r, t0 + r->p.speed_xcheck_us + 600000);
	ck_assert(r->out.fault & CTL_FAULT_SPEED_XCHECK);
	ck_assert(r->out.fault & CTL_FAULT_SPEED);
	ck_assert(!r->out.speed_valid);
	ck_assert(r->out.reason & CTL_REASON_NO_SPEED);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	/* latched through a calm moment */
	r->road = NULL;
	rig_run(r, 2000000);
	ck_assert(r->out.fault & CTL_FAULT_SPEED_XCHECK);
	/* the speed comes alive */
	r->road = riding_travel;
	set_speed(r, 20.0);
	ck_assert(!(r->out.fault & CTL_FAULT_SPEED_XCHECK));
	ck_assert(r->out.speed_valid);
	free(r);
}
END_TEST

/* No false positive: one end pumped at a standstill for 30 s; the check switched off. */
START_TEST(test_fs_speed_xcheck_no_false_positive)
{
	struct rig *r = rig_ready();

	r->road = pumping_front;
	rig_run(r, 30000000);
	ck_assert(!(r->out.fault & CTL_FAULT_SPEED_XCHECK));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);

	r = rig_new();
	r->p.speed_xcheck_us = 0;
	rig_init(r);
	r->road = riding_travel;
	rig_run(r, 30000000);
	ck_assert(!(r->out.fault & CTL_FAULT_SPEED_XCHECK));
	free(r);
}
END_TEST

START_TEST(test_fs_damper_fault_keeps_commanding)
{
	struct rig *r = rig_ready();

	r->damper_fault[1] = true;
	rig_run(r, 40000);
	ck_assert(r->out.fault & CTL_FAULT_DAMPER1);
	ck_assert(!(r->out.fault & CTL_FAULT_DAMPER0));
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	ck_assert(!(r->out.reason & CTL_REASON_FAILSAFE));
	ck_assert_double_eq(r->out.axle[1].cmd.comp_ls, 5.0);
	r->damper_fault[1] = false;
	rig_run(r, 40000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	/* the damper status frame lost (and temperature, brake) */
	r->feed_other = false;
	rig_run(r, 400000);
	ck_assert(r->out.fault & CTL_FAULT_DAMPER_STATUS);
	ck_assert(r->out.fault & CTL_FAULT_TEMP);
	ck_assert(r->out.fault & CTL_FAULT_BRAKE);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_DEGRADED);
	free(r);
}
END_TEST

START_TEST(test_fs_bus_states)
{
	struct rig *r = rig_ready();

	r->bus = CTL_BUS_ERROR_PASSIVE;
	rig_run(r, STROKE_US);
	ck_assert(r->out.fault & CTL_FAULT_BUS_PASSIVE);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	r->bus = CTL_BUS_OFF;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.fault & CTL_FAULT_BUS_OFF);
	ck_assert(r->out.send_now);
	r->bus = CTL_BUS_OK;
	rig_run(r, STROKE_US);
	uint64_t t_up = r->t;
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	ck_assert_uint_eq(r->out.fault & (CTL_FAULT_BUS_OFF | CTL_FAULT_BUS_PASSIVE), 0);
	rig_run_to(r, t_up + r->p.recover_hold_us - STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_RECOVERING);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	r->bus = CTL_BUS_DOWN;
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.fault & CTL_FAULT_BUS_DOWN);
	free(r);
}
END_TEST

START_TEST(test_fs_startup_no_stroke)
{
	struct rig *r = rig_new();

	rig_init(r);
	r->feed_stroke[0] = r->feed_stroke[1] = false;
	rig_step(r);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_INIT);
	step_empty(r, T0 + 6000 - 1);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_INIT);
	ck_assert_uint_eq(r->out.fault & CTL_FAULT_STROKE0, 0);
	step_empty(r, T0 + 6000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_SAFE);
	ck_assert(r->out.fault & CTL_FAULT_STROKE0);
	free(r);
}
END_TEST

/* ---- samples: order, duplicates, missing ---- */

START_TEST(test_samples_order_dup_missing)
{
	struct rig *a = rig_ready(), *b = rig_ready();
	uint64_t t = a->t;
	double v[5] = { 20.0, 20.5, 21.5, 23.0, 25.0 };

	/* a: in order; b: the same batch shuffled */
	ctl_inputs_clear(&a->in);
	ctl_inputs_clear(&b->in);
	for (int k = 0; k < 5; k++)
		add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0],
		    t + (k + 1) * STROKE_US, v[k], 0);
	static const int order[5] = { 3, 0, 4, 2, 1 };
	for (int k = 0; k < 5; k++)
		add(b->in.sample[CTL_SIG_STROKE0], &b->in.n_sample[CTL_SIG_STROKE0],
		    t + (order[k] + 1) * STROKE_US, v[order[k]], 0);
	add(a->in.sample[CTL_SIG_STROKE1], &a->in.n_sample[CTL_SIG_STROKE1], t + 5 * STROKE_US,
	    10.0, 0);
	add(b->in.sample[CTL_SIG_STROKE1], &b->in.n_sample[CTL_SIG_STROKE1], t + 5 * STROKE_US,
	    10.0, 0);
	ck_assert_int_eq(ctl_step(&a->st, &a->in, t + 5 * STROKE_US, &a->out), 0);
	ck_assert_int_eq(ctl_step(&b->st, &b->in, t + 5 * STROKE_US, &b->out), 0);
	ck_assert_double_eq(a->out.axle[0].travel_mm, 25.0);
	ck_assert_double_eq(a->out.axle[0].wheel_vel_mm_s, b->out.axle[0].wheel_vel_mm_s);
	ck_assert_double_gt(a->out.axle[0].wheel_vel_mm_s, 100.0);
	ck_assert_uint_eq(b->out.n_old, 0);

	/* an old sample (before the last taken) and a duplicate: dropped and counted */
	t += 5 * STROKE_US;
	ctl_inputs_clear(&a->in);
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0], t - STROKE_US, 99.0,
	    0);
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0], t, 99.0, 0);
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0], t + STROKE_US, 25.0,
	    0);
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0], t + STROKE_US, 25.0,
	    0);
	/* a sample from the future is dropped */
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0], t + 10 * STROKE_US,
	    30.0, 0);
	add(a->in.sample[CTL_SIG_STROKE1], &a->in.n_sample[CTL_SIG_STROKE1], t + STROKE_US, 10.0,
	    0);
	uint32_t old = a->out.n_old, dup = a->out.n_dup;
	ck_assert_int_eq(ctl_step(&a->st, &a->in, t + STROKE_US, &a->out), 0);
	ck_assert_uint_eq(a->out.n_old, old + 2);
	ck_assert_uint_eq(a->out.n_dup, dup + 2);
	ck_assert_double_eq(a->out.axle[0].travel_mm, 25.0);
	ck_assert_uint_eq(a->out.fs_state, CTL_FS_OK);

	/* missing: a 4-cycle gap means 3 lost samples */
	t += STROKE_US;
	uint32_t miss = a->out.n_missing;
	ctl_inputs_clear(&a->in);
	add(a->in.sample[CTL_SIG_STROKE0], &a->in.n_sample[CTL_SIG_STROKE0],
	    t + 4 * STROKE_US - 100, 25.0, 0);
	for (int k = 1; k <= 4; k++)
		add(a->in.sample[CTL_SIG_STROKE1], &a->in.n_sample[CTL_SIG_STROKE1],
		    t + k * STROKE_US, 10.0, 0);
	ck_assert_int_eq(ctl_step(&a->st, &a->in, t + 4 * STROKE_US, &a->out), 0);
	ck_assert_uint_eq(a->out.n_missing, miss + 3);
	ck_assert_uint_eq(a->out.fs_state, CTL_FS_OK);
	free(a);
	free(b);
}
END_TEST

START_TEST(test_batch_many_samples)
{
	struct rig *r = rig_ready();
	uint64_t t = r->t;

	/*
	 * 40 stroke samples in one step (a late shell, or a sender catching up after a stall):
	 * all taken, the velocity right on the sender's sample clock
	 */
	ctl_inputs_clear(&r->in);
	for (int k = 1; k <= 40; k++) {
		add(r->in.sample[CTL_SIG_STROKE0], &r->in.n_sample[CTL_SIG_STROKE0], t + k * 250,
		    20.0 + k * 0.1, 0);
		add(r->in.sample[CTL_SIG_STROKE1], &r->in.n_sample[CTL_SIG_STROKE1], t + k * 250,
		    10.0, 0);
	}
	ck_assert_int_eq(ctl_step(&r->st, &r->in, t + 40 * 250, &r->out), 0);
	ck_assert_double_eq_tol(r->out.axle[0].travel_mm, 24.0, 1e-9);
	/*
	 * 0.1 mm per sample of the 2 ms stroke cycle = 50 mm/s however close together they came
	 * (over the 250 us receive intervals it would read 400 mm/s); the filter settles near it
	 */
	ck_assert_double_eq_tol(r->out.axle[0].wheel_vel_mm_s, 50.0, 5.0);
	free(r);
}
END_TEST

/* ---- road roughness ---- */

/* A deterministic ISO 8608 profile: sum of sinusoids, amplitudes from the PSD. */
#define ROAD_N 300
struct road {
	double n[ROAD_N], amp[ROAD_N], phase[ROAD_N];
	double v_m_s;
};
static struct road road_g;

static uint32_t lcg(uint32_t *s)
{
	*s = *s * 1664525u + 1013904223u;
	return *s;
}

static void road_make(struct road *rd, double gd_n0, double v_m_s, uint32_t seed)
{
	double lo = 0.3, hi = 30.0; /* cycles/m; below lo the high-pass removes it anyway */
	double r = pow(hi / lo, 1.0 / ROAD_N);

	for (int i = 0; i < ROAD_N; i++) {
		double n1 = lo * pow(r, i), n2 = n1 * r, n = sqrt(n1 * n2);
		double g = gd_n0 * pow(n / 0.1, -2.0);

		rd->n[i] = n;
		rd->amp[i] = sqrt(2.0 * g * (n2 - n1));
		rd->phase[i] = 2.0 * M_PI * (lcg(&seed) / 4294967296.0);
	}
	rd->v_m_s = v_m_s;
}

static double road_travel(struct rig *r, int axle)
{
	double x = road_g.v_m_s * (double)(r->t - T0) * 1e-6 - axle * 1.0;
	double z = 0.0;

	for (int i = 0; i < ROAD_N; i++)
		z += road_g.amp[i] * sin(2.0 * M_PI * road_g.n[i] * x + road_g.phase[i]);
	/* the tyre and the suspension in series: the travel is that share of the road */
	double kt = r->p.tyre_rate_n_per_mm[axle], kw = r->p.wheel_rate_n_per_mm[axle];

	return 35.0 + z * 1000.0 * kt / (kt + kw);
}

/* Automatic mode at 20 km/h on a road of G_d(n0) = gd; mutate adjusts the params. */
static struct rig *rig_road(double gd, uint32_t seed, void (*mutate)(struct ctl_params *p))
{
	struct rig *r = rig_new();

	r->p.bo_travel_pct = 100.0; /* rough roads reach the ends; not the point here */
	r->p.sig[CTL_SIG_STROKE0].tolerance = 200.0;
	r->p.sig[CTL_SIG_STROKE1].tolerance = 100.0;
	if (mutate)
		mutate(&r->p);
	rig_init(r);
	road_make(&road_g, gd, 20.0 / 3.6, seed);
	r->road = road_travel; /* from the first sample: no step into the road */
	rig_step(r);
	set_speed(r, 20.0);
	return r;
}

START_TEST(test_road_class_estimate)
{
	static const double gd[] = { 16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6 };
	int cls = _i;
	struct rig *r = rig_road(gd[cls], 12345u + (uint32_t)cls, NULL);

	rig_run(r, 8000000);
	ck_assert_uint_eq(r->out.road_class, cls);
	ck_assert_msg(r->out.road_gd_m3 > gd[cls] / 1.6 && r->out.road_gd_m3 < gd[cls] * 1.6,
		      "class %d: estimate %g for %g", cls, r->out.road_gd_m3, gd[cls]);
	bool rough = r->out.reason & CTL_REASON_ROUGH;
	ck_assert_int_eq(rough, cls >= r->p.rough_class_on);
	free(r);
}
END_TEST

/*
 * Samples handed in in batches of 100 ms (a late shell, a stalled guest: the step takes every
 * speed sample before the strokes): the road estimate is the one of the same ride step by
 * step, within a tenth of a class. Referring every stroke to the batch's newest speed left the
 * older strokes of each batch out (beyond the speed's timeout from it) and read -0.18 class.
 */
START_TEST(test_road_batches)
{
	struct rig *a = rig_road(256e-6, 777u, NULL);

	a->feed_other = false;
	rig_run(a, 8000000);

	struct rig *b = rig_road(256e-6, 777u, NULL);

	b->feed_other = false;
	for (uint64_t end = b->t + 8000000; b->t + 50 * STROKE_US <= end;) {
		ctl_inputs_clear(&b->in);
		b->in.bus_state = b->bus;
		for (int k = 0; k < 50; k++) {
			b->t += STROKE_US;
			rig_collect(b);
		}
		ck_assert_int_eq(ctl_step(&b->st, &b->in, b->t, &b->out), 0);
	}
	ck_assert_uint_eq(b->out.road_class, a->out.road_class);
	double d = 0.5 * log2(b->out.road_gd_m3 / a->out.road_gd_m3);

	ck_assert_msg(fabs(d) < 0.1, "batches %g, steps %g: %+.2f classes", b->out.road_gd_m3,
		      a->out.road_gd_m3, d);
	free(a);
	free(b);
}
END_TEST

/* The rear on a flat road (its sensor still dithers): only the front sees the profile. */
static double road_front_only(struct rig *r, int axle)
{
	return axle == 0 ? road_travel(r, 0) : 35.0 + 0.01 * (double)((r->t / 2000) % 3);
}

/*
 * Each axle has its own estimator: the front's estimate is the same sample for sample
 * whether the rear carries the same road or none, the reported class is the front's, and the
 * rear's own estimate follows its own input and is reported once the front stroke is lost.
 */
START_TEST(test_road_axles_independent)
{
	struct rig *a = rig_road(1024e-6, 4242u, NULL);
	struct rig *b = rig_road(1024e-6, 4242u, NULL);

	b->road = road_front_only;
	for (int k = 0; k < 400; k++) {
		rig_run(a, 20000);
		rig_run(b, 20000);
		ck_assert_double_eq(a->out.axle[0].road_gd_m3, b->out.axle[0].road_gd_m3);
		ck_assert_double_eq(a->out.road_gd_m3, a->out.axle[0].road_gd_m3);
		ck_assert_uint_eq(a->out.road_class, b->out.road_class);
	}
	ck_assert_uint_eq(a->out.road_class, 3);
	/* the rear on the same road reads about the same; on a flat one, class A */
	ck_assert_double_gt(a->out.axle[1].road_gd_m3, 1024e-6 / 2.0);
	ck_assert_double_lt(b->out.axle[1].road_gd_m3, roadclass_upper_m3(0));
	/* the front stroke lost: the rear's estimate is reported */
	a->feed_stroke[0] = false;
	rig_run(a, 200000);
	ck_assert(!a->out.axle[0].valid);
	ck_assert_double_eq(a->out.road_gd_m3, a->out.axle[1].road_gd_m3);
	ck_assert_double_ne(a->out.road_gd_m3, a->out.axle[0].road_gd_m3);
	free(a);
	free(b);
}
END_TEST

static void rough_only(struct ctl_params *p)
{
	p->axle[0].damper.act_step = 0.0;
	p->overlays_auto &= ~(CTL_REASON_SPEED_MAP | CTL_REASON_TOP_OUT);
}

START_TEST(test_road_rough_overlay_enter_leave)
{
	struct rig *r = rig_road(1024e-6, 99u, rough_only);

	rig_run(r, 6000000);
	ck_assert_uint_eq(r->out.road_class, 3);
	ck_assert(r->out.reason & CTL_REASON_ROUGH);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 5.0 - 2.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_hs, 4.0 - 3.0, 1e-9);
	ck_assert_double_eq_tol(r->out.axle[0].cmd.rebound, 6.0 + 1.0, 1e-9);
	/* onto a class B road: the estimate falls to B, the overlay leaves */
	road_make(&road_g, 64e-6, 20.0 / 3.6, 7u);
	rig_run(r, 12000000);
	ck_assert_uint_le(r->out.road_class, 2);
	ck_assert(!(r->out.reason & CTL_REASON_ROUGH));
	ck_assert_double_eq_tol(r->out.axle[0].cmd.comp_ls, 5.0, 1e-9);
	/* counted switches: in, out */
	ck_assert_uint_ge(r->out.mode_switches, 2);
	ck_assert_double_gt(r->out.distance_m, 90.0);
	ck_assert_double_eq_tol(r->out.mode_switches_per_km,
				r->out.distance_m >= 100.0
					? r->out.mode_switches / (r->out.distance_m / 1000.0)
					: 0.0,
				1e-9);
	free(r);
}
END_TEST

START_TEST(test_distance_and_switch_rate)
{
	struct rig *r = rig_ready();

	set_speed(r, 36.0); /* 10 m/s */
	rig_run(r, 40000);
	double d0 = r->out.distance_m;
	rig_run(r, 10000000);
	ck_assert_double_eq_tol(r->out.distance_m - d0, 100.0, 0.01);
	ck_assert_double_eq(r->out.mode_switches_per_km,
			    r->out.mode_switches / (r->out.distance_m / 1000.0));
	free(r);
}
END_TEST

START_TEST(test_cmd_period_and_deadline)
{
	struct rig *r = rig_ready();
	int due = 0;

	for (int k = 0; k < 50; k++) {
		rig_run(r, STROKE_US);
		due += r->out.cmd_due;
		ck_assert_uint_le(r->out.next_deadline_us, r->t + r->p.cmd_period_us);
		ck_assert_uint_gt(r->out.next_deadline_us, r->t);
		ck_assert_uint_eq(r->out.next_deadline_us, ctl_next_deadline_us(&r->st));
	}
	ck_assert_int_eq(due, 10); /* 100 ms at a 10 ms period */
	free(r);
}
END_TEST

START_TEST(test_invert_and_single_axle)
{
	struct rig *r = rig_new();

	r->p.n_axles = 1;
	r->p.default_mode = 1;
	r->p.axle[0].damper.invert = true;
	r->p.axle[0].damper.has_hs = false;
	rig_init(r);
	rig_step(r);
	rig_run(r, 100000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	ck_assert_uint_eq(r->out.n_axles, 1);
	ck_assert_uint_eq(r->out.sig_state[CTL_SIG_STROKE1], CTL_SIG_ABSENT);
	ck_assert_double_eq(r->out.axle[0].eff.comp_ls, 10.0);
	ck_assert_double_eq(r->out.axle[0].eff.comp_hs, 10.0); /* no HS adjuster */
	ck_assert_double_eq(r->out.axle[0].cmd.comp_ls, 10.0);
	ck_assert_double_eq(r->out.axle[0].cmd.rebound, 20.0 - 11.0);
	free(r);
}
END_TEST

/*
 * A reload: r's core is initialised again on r->p as mutate leaves it (NULL: unchanged) and the
 * running core's state carried over (ctl_carry). Returns the CTL_CARRY_* bits it reset.
 */
static uint32_t rig_reload(struct rig *r, void (*mutate)(struct ctl_params *p))
{
	struct ctl_state *old = malloc(sizeof(*old));
	uint32_t reset = 0xffffffffu;

	ck_assert_ptr_nonnull(old);
	*old = r->st;
	if (mutate)
		mutate(&r->p);
	rig_init(r);
	ck_assert_int_eq(ctl_carry(&r->st, old, &reset), 0);
	free(old);
	return reset;
}

/* A copy of a running rig, to go on without the reload. */
static struct rig *rig_twin(const struct rig *r)
{
	struct rig *t = malloc(sizeof(*t));

	ck_assert_ptr_nonnull(t);
	*t = *r;
	return t;
}

/* Step both rigs n times, 2 ms apart: never safe, and the conditioning the same in both. */
static void rig_lockstep(struct rig *r, struct rig *twin, int n, bool same_cmd)
{
	for (int k = 0; k < n; k++) {
		r->t += STROKE_US;
		twin->t += STROKE_US;
		rig_step(r);
		rig_step(twin);
		ck_assert_uint_eq(r->out.fs_state, twin->out.fs_state);
		ck_assert(!(r->out.reason & CTL_REASON_FAILSAFE));
		ck_assert_uint_eq(r->out.cmd_due, twin->out.cmd_due);
		ck_assert_uint_eq(r->out.reason, twin->out.reason);
		for (int i = 0; i < r->p.n_axles; i++) {
			ck_assert_double_eq(r->out.axle[i].wheel_vel_mm_s,
					    twin->out.axle[i].wheel_vel_mm_s);
			ck_assert_double_eq(r->out.axle[i].road_gd_m3,
					    twin->out.axle[i].road_gd_m3);
			if (same_cmd)
				ck_assert_mem_eq(&r->out.axle[i].cmd, &twin->out.axle[i].cmd,
						 sizeof(r->out.axle[i].cmd));
		}
		ck_assert_double_eq(r->out.accel_m_s2, twin->out.accel_m_s2);
	}
}

/* A running rig at 30 km/h, long enough for the filters and the road estimate to have state. */
static struct rig *rig_riding(void)
{
	struct rig *r = rig_ready();

	set_speed(r, 30.0);
	rig_run(r, 500000);
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	return r;
}

/* The same parameters again: nothing is reset and the core goes on exactly as without the
 * reload, where a core started afresh commands the safe setting. */
START_TEST(test_carry_same_params)
{
	struct rig *r = rig_riding();
	struct rig *twin = rig_twin(r);
	struct rig *fresh = rig_twin(r);

	ck_assert_uint_eq(rig_reload(r, NULL), 0);
	rig_lockstep(r, twin, 300, true);
	ck_assert_uint_eq(r->out.fault, twin->out.fault);
	/* the reload's counts start from 0: the twin's went on */
	ck_assert_double_lt(r->out.distance_m, twin->out.distance_m);
	/* without the carry: INIT and the safe setting, the filters from nothing */
	rig_init(fresh);
	ck_assert_uint_eq(ctl_next_deadline_us(&fresh->st), 0);
	fresh->t = twin->t;
	ctl_inputs_clear(&fresh->in);
	ck_assert_int_eq(ctl_step(&fresh->st, &fresh->in, fresh->t, &fresh->out), 0);
	ck_assert_uint_eq(fresh->out.fs_state, CTL_FS_INIT);
	ck_assert(fresh->out.reason & CTL_REASON_FAILSAFE);
	free(fresh);
	free(twin);
	free(r);
}
END_TEST

static void carry_new_table(struct ctl_params *p)
{
	for (int m = 0; m < p->n_modes; m++)
		p->modes[m].axle[0].rebound += 1.0;
	p->bo_travel_pct += 1.0;
	p->ftt_us += 10000;
}

/* New settings and thresholds: everything carries; the commands follow the new table. */
START_TEST(test_carry_new_table)
{
	struct rig *r = rig_riding();
	struct rig *twin = rig_twin(r);

	ck_assert_uint_eq(rig_reload(r, carry_new_table), 0);
	rig_lockstep(r, twin, 100, false);
	ck_assert_double_eq(r->out.axle[0].eff.rebound, twin->out.axle[0].eff.rebound + 1.0);
	ck_assert_double_eq(r->out.axle[1].eff.rebound, twin->out.axle[1].eff.rebound);
	free(twin);
	free(r);
}
END_TEST

static void carry_new_cutoff(struct ctl_params *p)
{
	p->deriv_cutoff_hz *= 0.8;
}

static void carry_new_accel_cutoff(struct ctl_params *p)
{
	p->accel_cutoff_hz *= 0.5;
}

static void carry_new_body_hp(struct ctl_params *p)
{
	p->body_hp_hz *= 2.0;
}

static void carry_new_damper(struct ctl_params *p)
{
	p->axle[1].damper.act_max += 2.0;
}

static void carry_new_rough(struct ctl_params *p)
{
	p->rough_tau_s *= 2.0;
}

static void carry_one_axle(struct ctl_params *p)
{
	p->n_axles = 1;
}

static void carry_no_temp(struct ctl_params *p)
{
	p->sig[CTL_SIG_TEMP0].present = false;
}

static void carry_wheel_stroke(struct ctl_params *p)
{
	p->axle[1].stroke_kind = CTL_STROKE_WHEEL;
}

static void carry_body_accel(struct ctl_params *p)
{
	p->sig[CTL_SIG_ACCEL0].present = true;
	p->sig[CTL_SIG_ACCEL1].present = true;
}

/* Each incompatible change resets its part, and only that part; none restarts the fail-safe
 * machine but a change of the axles, and none commands the safe setting. */
static const struct {
	void (*mutate)(struct ctl_params *p);
	uint32_t reset;
} carry_resets[] = {
	{ carry_new_cutoff, CTL_CARRY_STROKE_FILTER | CTL_CARRY_ROAD },
	{ carry_new_accel_cutoff, CTL_CARRY_SPEED_FILTER },
	{ carry_new_damper, CTL_CARRY_QUANT },
	{ carry_new_rough, CTL_CARRY_ROAD },
	{ carry_one_axle,
	  CTL_CARRY_FAILSAFE | CTL_CARRY_SIGNALS | CTL_CARRY_STROKE_FILTER | CTL_CARRY_ROAD },
	{ carry_no_temp, CTL_CARRY_SIGNALS },
	{ carry_wheel_stroke, CTL_CARRY_VALUES | CTL_CARRY_STROKE_FILTER | CTL_CARRY_ROAD },
	{ carry_body_accel, CTL_CARRY_SIGNALS },
	{ carry_new_body_hp, 0 }, /* no accelerometer ran: nothing to lose */
};

START_TEST(test_carry_resets)
{
	struct rig *r = rig_riding();
	uint32_t reset = rig_reload(r, carry_resets[_i].mutate);

	ck_assert_msg(reset == carry_resets[_i].reset, "case %d: reset 0x%x, want 0x%x", _i, reset,
		      carry_resets[_i].reset);
	if (carry_resets[_i].mutate == carry_wheel_stroke)
		r->p.axle[1].leverage_ratio = 1.0; /* what the rig feeds: wheel travel now */
	for (int k = 0; k < 200; k++) {
		rig_run(r, STROKE_US);
		ck_assert_msg(!(r->out.reason & CTL_REASON_FAILSAFE), "case %d: safe at step %d",
			      _i, k);
	}
	ck_assert_uint_eq(r->out.fs_state, CTL_FS_OK);
	free(r);
}
END_TEST

/* A body filter that ran is reset by a new corner, and kept otherwise. */
START_TEST(test_carry_body_filter)
{
	struct rig *r = rig_new();

	r->p.sig[CTL_SIG_ACCEL0].present = true;
	r->p.sig[CTL_SIG_ACCEL1].present = true;
	r->accel[0] = r->accel[1] = 0.5;
	rig_init(r);
	rig_step(r);
	rig_run(r, 200000);
	ck_assert_uint_eq(rig_reload(r, NULL), 0);
	rig_run(r, 20000);
	ck_assert_uint_eq(rig_reload(r, carry_new_body_hp), CTL_CARRY_BODY_FILTER);
	free(r);
}
END_TEST

/* The mode's dwell runs on: a request right after a reload waits for the rest of it. */
START_TEST(test_carry_mode_dwell)
{
	struct rig *r = rig_ready();

	request_mode(r, 1);
	uint64_t t_sw = r->t;
	ck_assert_uint_eq(r->out.mode, 1);
	ck_assert_uint_eq(rig_reload(r, NULL), 0);
	ck_assert_int_eq(ctl_set_mode_sel(&r->st, 1), 0); /* the caller's rule keeps it */
	request_mode(r, 2);
	ck_assert_uint_eq(r->out.mode, 1);
	ck_assert(r->out.reason & CTL_REASON_MODE_HELD);
	ck_assert(!r->out.send_now);
	rig_run_to(r, t_sw + r->p.mode_dwell_us - STROKE_US);
	ck_assert_uint_eq(r->out.mode, 1);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->out.mode, 2);
	free(r);
}
END_TEST

static void carry_period_4ms(struct ctl_params *p)
{
	p->cmd_period_us = 4000;
}

static void carry_period_8ms(struct ctl_params *p)
{
	p->cmd_period_us = 8000;
}

/* The command period goes on from the last command: a new one counts from it. */
START_TEST(test_carry_cmd_period)
{
	struct rig *r = rig_riding();

	while (!r->out.cmd_due)
		rig_run(r, STROKE_US);
	uint64_t t_cmd = r->t;
	rig_run(r, STROKE_US);
	ck_assert(!r->out.cmd_due);
	ck_assert_uint_eq(rig_reload(r, carry_period_4ms), 0);
	rig_run(r, STROKE_US);
	ck_assert_uint_eq(r->t, t_cmd + 4000);
	ck_assert(r->out.cmd_due);
	ck_assert_uint_eq(rig_reload(r, carry_period_8ms), 0);
	rig_run_to(r, t_cmd + 10000);
	ck_assert(!r->out.cmd_due);
	rig_run(r, STROKE_US);
	ck_assert(r->out.cmd_due);
	free(r);
}
END_TEST

/* One mapping of roles and causes to the status frame's fault bits: every role has its bit,
 * the paired inputs share one, nothing outside the roles maps. */
START_TEST(test_fault_of_role_and_causes)
{
	for (unsigned int r = 0; r < CTL_SIG_COUNT; r++)
		ck_assert_msg(ctl_fault_of_role(r) != 0, "role %u has no fault bit", r);
	ck_assert_uint_eq(ctl_fault_of_role(CTL_SIG_COUNT), 0);
	ck_assert_uint_ne(ctl_fault_of_role(CTL_SIG_STROKE0), ctl_fault_of_role(CTL_SIG_STROKE1));
	ck_assert_uint_eq(ctl_fault_of_role(CTL_SIG_ACCEL0), CTL_FAULT_ACCEL);
	ck_assert_uint_eq(ctl_fault_of_role(CTL_SIG_ACCEL1), CTL_FAULT_ACCEL);
	ck_assert_uint_eq(ctl_fault_of_role(CTL_SIG_DAMPER1), CTL_FAULT_DAMPER_STATUS);
	ck_assert_uint_eq(ctl_fault_of_causes(0), 0);
	ck_assert_uint_eq(ctl_fault_of_causes(CTL_CAUSE_RATE), CTL_FAULT_RANGE);
	ck_assert_uint_eq(ctl_fault_of_causes(CTL_CAUSE_TIMEOUT | CTL_CAUSE_STUCK | CTL_CAUSE_E2E),
			  CTL_FAULT_TIMEOUT | CTL_FAULT_STUCK | CTL_FAULT_E2E);
}
END_TEST

START_TEST(test_carry_api)
{
	struct rig *r = rig_new();
	struct ctl_state *old = calloc(1, sizeof(*old));
	uint32_t reset = 7;

	ck_assert_ptr_nonnull(old);
	rig_init(r);
	/* an uninitialised old core */
	ck_assert_int_eq(ctl_carry(&r->st, old, &reset), -EINVAL);
	ck_assert_uint_eq(reset, 7);
	/* an old core that never stepped: nothing to carry, st still starts at its first step */
	ck_assert_int_eq(ctl_init(old, &r->p), 0);
	ck_assert_int_eq(ctl_carry(&r->st, old, &reset), 0);
	ck_assert_uint_eq(reset, 0);
	ck_assert_uint_eq(ctl_next_deadline_us(&r->st), 0);
	/* st has stepped: refused */
	rig_step(r);
	ck_assert_int_eq(ctl_carry(&r->st, old, NULL), -EINVAL);
	for (unsigned int b = 0; b < CTL_CARRY_COUNT; b++) {
		ck_assert_str_ne(ctl_carry_name(b), "?");
		for (unsigned int k = 0; k < b; k++)
			ck_assert_str_ne(ctl_carry_name(b), ctl_carry_name(k));
	}
	ck_assert_str_eq(ctl_carry_name(CTL_CARRY_COUNT), "?");
	free(old);
	free(r);
}
END_TEST

static Suite *ctl_suite(void)
{
	Suite *s = suite_create("ctl");
	TCase *tc;

	tc = tcase_create("params");
	tcase_add_test(tc, test_params_default_valid);
	tcase_add_loop_test(tc, test_params_invalid, 0, sizeof(bad_vec) / sizeof(bad_vec[0]));
	tcase_add_test(tc, test_step_api);
	suite_add_tcase(s, tc);

	tc = tcase_create("modes");
	tcase_add_test(tc, test_start_to_ok_and_base_mode);
	tcase_add_test(tc, test_modes_and_dwell);
	tcase_add_test(tc, test_speed_map_enter_leave_interp);
	tcase_add_test(tc, test_quantisation_hysteresis);
	tcase_add_test(tc, test_invert_and_single_axle);
	tcase_add_test(tc, test_cmd_period_and_deadline);
	suite_add_tcase(s, tc);

	tc = tcase_create("overlays");
	tcase_add_test(tc, test_bottom_out_enter_leave);
	tcase_add_test(tc, test_bottom_out_stays_above_exit);
	tcase_add_test(tc, test_bottom_out_fast_compression);
	tcase_add_test(tc, test_top_out_enter_leave);
	tcase_add_test(tc, test_anti_dive_load_transfer);
	tcase_add_test(tc, test_anti_dive_decel_thresholds_and_dwell);
	tcase_add_test(tc, test_anti_dive_min_on_dwell);
	tcase_add_test(tc, test_anti_dive_pressure);
	tcase_add_test(tc, test_anti_dive_without_speed);
	tcase_add_test(tc, test_priority_brake_during_bottom_out);
	tcase_add_test(tc, test_top_out_with_anti_dive_adds);
	tcase_add_test(tc, test_temp_compensation);
	tcase_add_test(tc, test_temp_deadband_hysteresis);
	tcase_add_test(tc, test_law_skyhook);
	tcase_add_test(tc, test_law_skyhook_split);
	tcase_add_test(tc, test_law_split_rms_floor);
	tcase_add_test(tc, test_law_preview_rear);
	tcase_add_test(tc, test_law_preview_travel_gate);
	tcase_add_test(tc, test_law_preview_reload);
	tcase_add_test(tc, test_law_preview_pitch_front);
	tcase_add_test(tc, test_law_sh_add_split);
	tcase_add_test(tc, test_params_sky);
	tcase_add_test(tc, test_law_add_and_clip);
	tcase_add_test(tc, test_law_groundhook);
	tcase_add_test(tc, test_params_relative);
	tcase_add_test(tc, test_law_relative_gain_acts);
	tcase_add_test(tc, test_law_damper_map);
	tcase_add_test(tc, test_damper_map_two_point);
	tcase_add_test(tc, test_params_damper_map);
	suite_add_tcase(s, tc);

	tc = tcase_create("failsafe");
	tcase_add_test(tc, test_fs_stroke_timeout_boundary);
	tcase_add_loop_test(tc, test_fs_implausible_boundary, 0, 2);
	tcase_add_test(tc, test_fs_deadline_driven);
	tcase_add_test(tc, test_fs_glitch_recovers_without_safe);
	tcase_add_test(tc, test_fs_e2e_errors);
	tcase_add_test(tc, test_fs_stuck_standing);
	tcase_add_test(tc, test_fs_stuck_smooth_noiseless);
	tcase_add_test(tc, test_fs_stuck_smooth_quantised);
	tcase_add_test(tc, test_fs_stuck_rough_road);
	tcase_add_test(tc, test_fs_stuck_one_witness);
	tcase_add_test(tc, test_fs_stuck_accel);
	tcase_add_test(tc, test_fs_stuck_needs_continuous_excitation);
	tcase_add_loop_test(tc, test_fs_recovery_n_and_hold, 0, 2);
	tcase_add_test(tc, test_fs_recovery_needs_n_samples);
	tcase_add_test(tc, test_fs_bad_sample_during_recovery);
	tcase_add_test(tc, test_fs_speed_loss_speed_independent);
	tcase_add_test(tc, test_fs_speed_implausible);
	tcase_add_test(tc, test_fs_accel_loss_drops_law);
	tcase_add_test(tc, test_mode_request_timeout);
	tcase_add_test(tc, test_fs_damper_fault_keeps_commanding);
	tcase_add_test(tc, test_fs_damper_cmd_not_achieved);
	tcase_add_test(tc, test_fs_damper_cmd_changes_no_fault);
	tcase_add_test(tc, test_fs_speed_xcheck_standstill);
	tcase_add_test(tc, test_fs_speed_xcheck_no_false_positive);
	tcase_add_test(tc, test_fs_bus_states);
	tcase_add_test(tc, test_fs_startup_no_stroke);
	tcase_add_test(tc, test_fault_of_role_and_causes);
	suite_add_tcase(s, tc);

	tc = tcase_create("carry");
	tcase_add_test(tc, test_carry_same_params);
	tcase_add_test(tc, test_carry_new_table);
	tcase_add_loop_test(tc, test_carry_resets, 0,
			    (int)(sizeof(carry_resets) / sizeof(carry_resets[0])));
	tcase_add_test(tc, test_carry_body_filter);
	tcase_add_test(tc, test_carry_mode_dwell);
	tcase_add_test(tc, test_carry_cmd_period);
	tcase_add_test(tc, test_carry_api);
	suite_add_tcase(s, tc);

	tc = tcase_create("samples");
	tcase_add_test(tc, test_samples_order_dup_missing);
	tcase_add_test(tc, test_batch_many_samples);
	suite_add_tcase(s, tc);

	tc = tcase_create("road");
	tcase_set_timeout(tc, 60);
	tcase_add_loop_test(tc, test_road_class_estimate, 0, 5);
	tcase_add_test(tc, test_road_rough_overlay_enter_leave);
	tcase_add_test(tc, test_road_axles_independent);
	tcase_add_test(tc, test_road_batches);
	tcase_add_test(tc, test_distance_and_switch_rate);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(ctl_suite)
