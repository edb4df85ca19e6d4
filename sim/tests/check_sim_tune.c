/* SPDX-License-Identifier: MIT */
/*
 * sim_tune: the set (every class and event in both halves, at two different speeds, the same
 * for a seed), the knobs each law has, the derived gains the knobs give, the configured vehicle
 * in the simulator, and the objective, reference and figures on cells with known figures.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/sim_tune.h"
#include "sim/sim_tune_cli.h"

static struct sim_tune_cell a[SIM_TUNE_MAX_CELLS], b[SIM_TUNE_MAX_CELLS];

static bool listed_speed(double kph)
{
	for (size_t i = 0; i < SIM_TUNE_N_SPEEDS; i++)
		if (sim_tune_speeds_kph[i] == kph)
			return true;
	return false;
}

START_TEST(test_design)
{
	int n = sim_tune_design(1, 0x1f, a);

	ck_assert_int_eq(n, SIM_TUNE_MAX_CELLS);
	ck_assert_int_eq(a[n - 1].cls, -1);
	ck_assert(a[n - 1].constraint && a[n - 1].train);
	ck_assert_double_eq(a[n - 1].speed_kph, 25.0);
	ck_assert_int_eq(a[n - 1].scenario, 3);
	for (int cls = 0; cls < 5; cls++) {
		for (int sc = 0; sc < SIM_TUNE_SCEN; sc++) {
			int n_train = 0, n_held = 0;
			double kph[2];
			int m = 0;

			for (int k = 0; k < n - 1; k++) {
				if (a[k].cls != cls || a[k].scenario != sc)
					continue;
				ck_assert(!a[k].constraint);
				ck_assert(listed_speed(a[k].speed_kph));
				n_train += a[k].train;
				n_held += !a[k].train;
				ck_assert_int_lt(m, 2);
				kph[m++] = a[k].speed_kph;
			}
			ck_assert_int_eq(n_train, 1);
			ck_assert_int_eq(n_held, 1);
			ck_assert(kph[0] != kph[1]);
		}
	}
	/* the same seed: the same set; another: another */
	ck_assert_int_eq(sim_tune_design(1, 0x1f, b), n);
	ck_assert_mem_eq(a, b, (size_t)n * sizeof(a[0]));
	ck_assert_int_eq(sim_tune_design(2, 0x1f, b), n);
	ck_assert(memcmp(a, b, (size_t)n * sizeof(a[0])) != 0);
}
END_TEST

START_TEST(test_design_mask)
{
	int n = sim_tune_design(7, 1u << 3, a);

	ck_assert_int_eq(n, 2 * SIM_TUNE_SCEN + 1);
	for (int k = 0; k < n - 1; k++)
		ck_assert_int_eq(a[k].cls, 3);
	ck_assert_int_eq(sim_tune_design(7, 1u << 5, a), -EINVAL); /* F only */
	ck_assert_int_eq(sim_tune_design(7, 0, a), -EINVAL);
}
END_TEST

START_TEST(test_knobs)
{
	struct sim_tune_knob k[SIM_OPT_MAX];
	struct ctl_params p;
	char msg[200] = "";

	ctl_params_default(&p);
	p.axle[0].law = CTL_LAW_SH_ADD_SPLIT;
	p.axle[1].law = CTL_LAW_SH_ADD_SPLIT;
	p.axle[1].sky_vrel_rms_ratio = 0.8;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 6);
	ck_assert_int_eq(k[0].axle, 0);
	ck_assert_int_eq(k[0].gain, SIM_TUNE_SKY);
	ck_assert_double_eq(k[0].x0, p.axle[0].sky_damping_ratio);
	ck_assert_int_eq(k[1].gain, SIM_TUNE_CROSS);
	ck_assert_double_eq(k[1].x0, p.axle[0].mix_cross_frac);
	/* the RMS floor is off by default: 0 is a valid start, not an absolute gain */
	ck_assert_int_eq(k[2].gain, SIM_TUNE_VREL_RMS);
	ck_assert_double_eq(k[2].x0, 0.0);
	ck_assert_str_eq(sim_tune_gain_key(k[2].gain), "sky_vrel_rms_ratio");
	ck_assert_int_eq(k[3].axle, 1);
	ck_assert_int_eq(k[5].gain, SIM_TUNE_VREL_RMS);
	ck_assert_double_eq(k[5].x0, 0.8);
	for (int i = 0; i < 6; i++)
		ck_assert(k[i].lo < k[i].hi && k[i].x0 >= k[i].lo && k[i].x0 <= k[i].hi);

	/* the front law through the pitch: a knob of the front once the core can take it */
	p.preview_window_us = 10000;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 6); /* no pitch inertia */
	p.pitch_inertia_kgm2 = 18.0;
	p.preview_pitch_ratio = 0.5;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 7);
	ck_assert_int_eq(k[3].axle, 0);
	ck_assert_int_eq(k[3].gain, SIM_TUNE_PITCH);
	ck_assert_str_eq(sim_tune_gain_key(k[3].gain), "preview_pitch_ratio");
	ck_assert_double_eq(k[3].x0, 0.5);
	ck_assert_double_eq(k[3].lo, 0.0);
	ck_assert_double_eq(k[3].hi, 2.0);
	ck_assert_int_eq(k[4].axle, 1);
	ck_assert_int_ne(k[6].gain, SIM_TUNE_PITCH); /* the rear has none */
	p.preview_window_us = 0;

	p.axle[0].law = CTL_LAW_GROUNDHOOK;
	p.axle[1].law = CTL_LAW_ADD;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 1);
	ck_assert_int_eq(k[0].gain, SIM_TUNE_GROUND);
	ck_assert_str_eq(sim_tune_gain_key(k[0].gain), "ground_damping_ratio");
	p.axle[0].law = CTL_LAW_NONE;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 0);

	/* a start outside the bounds is clamped in; the split skyhook has no crossover */
	p.axle[0].law = CTL_LAW_SKYHOOK_SPLIT;
	p.axle[0].sky_damping_ratio = 9.0;
	p.axle[0].sky_vrel_rms_ratio = 7.0;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 2);
	ck_assert_double_eq(k[0].x0, k[0].hi);
	ck_assert_int_eq(k[1].gain, SIM_TUNE_VREL_RMS);
	ck_assert_double_eq(k[1].x0, k[1].hi);
	p.axle[0].law = CTL_LAW_SKYHOOK;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), 1);
	p.axle[0].law = CTL_LAW_SKYHOOK_SPLIT;

	/* the absolute gain configured: refused, naming both keys */
	p.axle[0].sky_damping_ratio = 0.0;
	ck_assert_int_eq(sim_tune_knobs(&p, k, msg, sizeof(msg)), -EINVAL);
	ck_assert_ptr_nonnull(strstr(msg, "vehicle.front.sky_damping_ratio"));
	ck_assert_ptr_nonnull(strstr(msg, "c_sky_ns_m"));
}
END_TEST

START_TEST(test_apply)
{
	struct sim_tune_knob k[SIM_OPT_MAX];
	struct ctl_params p, q1, q2, r;
	char msg[200];
	double x[SIM_OPT_MAX];
	int n;

	ctl_params_default(&p);
	n = sim_tune_knobs(&p, k, msg, sizeof(msg));
	ck_assert_int_ge(n, 2);
	for (int i = 0; i < n; i++)
		x[i] = k[i].x0;
	/* the start point gives the configured gains, as the configuration derives them */
	sim_tune_apply(&p, k, (size_t)n, x, &q1);
	r = p;
	ctl_params_resolve(&r);
	ck_assert_double_eq_tol(q1.axle[0].c_sky_ns_m, r.axle[0].c_sky_ns_m, 1e-9);
	ck_assert_double_eq_tol(q1.axle[1].mix_cross_hz, r.axle[1].mix_cross_hz, 1e-12);
	/* twice the damping ratio is twice the gain; the crossover rises with its fraction */
	for (int i = 0; i < n; i++) {
		if (k[i].gain == SIM_TUNE_SKY)
			x[i] = 2.0 * k[i].x0;
		if (k[i].gain == SIM_TUNE_CROSS)
			x[i] = fmin(1.0, k[i].x0 + 0.2);
		if (k[i].gain == SIM_TUNE_VREL_RMS)
			x[i] = 1.25 + k[i].axle;
	}
	sim_tune_apply(&p, k, (size_t)n, x, &q2);
	ck_assert_double_eq(q2.preview_pitch_ratio, 0.0); /* not a knob here */
	ck_assert_double_eq(q2.axle[0].sky_vrel_rms_ratio, 1.25);
	ck_assert_double_eq(q2.axle[1].sky_vrel_rms_ratio, 2.25);
	ck_assert_double_eq_tol(q2.axle[0].c_sky_ns_m, 2.0 * q1.axle[0].c_sky_ns_m, 1e-6);
	ck_assert_double_eq_tol(q2.axle[0].sky_damping_ratio, 2.0 * p.axle[0].sky_damping_ratio,
				1e-12);
	ck_assert(q2.axle[0].mix_cross_hz > q1.axle[0].mix_cross_hz);
	/* the pitch ratio, a key of the core */
	p.preview_window_us = 10000;
	p.pitch_inertia_kgm2 = 18.0;
	n = sim_tune_knobs(&p, k, msg, sizeof(msg));
	for (int i = 0; i < n; i++)
		x[i] = k[i].gain == SIM_TUNE_PITCH ? 1.5 : k[i].x0;
	sim_tune_apply(&p, k, (size_t)n, x, &q2);
	ck_assert_double_eq(q2.preview_pitch_ratio, 1.5);
	ck_assert_double_eq(p.preview_pitch_ratio, 0.0);
	/* the base is untouched */
	ck_assert_double_eq(p.axle[0].sky_damping_ratio, k[0].x0);
}
END_TEST

static void set_figs(struct sim_bench_figs *f, double wk, double grip, uint32_t bo)
{
	*f = (struct sim_bench_figs){ .acc_rms_m_per_s2 = 2.0 * wk,
				      .acc_wk_rms_m_per_s2 = wk,
				      .grip_low_frac = grip,
				      .bottom_outs = bo };
}

/* Two training rides, one held-out, the curb; a grid of 3: setting 1 is best overall, setting
 * 0 best for comfort in ride 0, setting 2 best for grip in ride 1. */
static size_t known_cells(struct sim_tune_cell *c)
{
	memset(c, 0, 4 * sizeof(*c));
	for (int k = 0; k < 4; k++) {
		c[k].n_fixed = 3;
		c[k].train = k != 2;
		c[k].cls = k == 3 ? -1 : 2;
	}
	c[3].constraint = true;
	set_figs(&c[0].fixed[0], 1.0, 0.10, 0);
	set_figs(&c[0].fixed[1], 1.1, 0.05, 0);
	set_figs(&c[0].fixed[2], 1.6, 0.08, 1);
	set_figs(&c[1].fixed[0], 2.4, 0.20, 0);
	set_figs(&c[1].fixed[1], 1.9, 0.10, 0);
	set_figs(&c[1].fixed[2], 2.0, 0.05, 0);
	set_figs(&c[2].fixed[0], 3.0, 0.30, 0);
	set_figs(&c[2].fixed[1], 2.0, 0.20, 0);
	set_figs(&c[2].fixed[2], 2.5, 0.10, 2);
	for (int j = 0; j < 3; j++)
		set_figs(&c[3].fixed[j], 5.0, 0.5, (uint32_t)(2 - j));
	return 4;
}

START_TEST(test_objective)
{
	struct sim_tune_cell c[4];
	size_t n = known_cells(c), j;
	double e = SIM_BENCH_GRIP_EPS * 2.0;
	/* per-ride best on the training rides: wk 1.0 + 1.9, grip 0.05 + 0.05 */
	double best_wk = 2.9, best_grip = 0.10;

	j = sim_tune_best_single(c, n);
	ck_assert_uint_eq(j, 1);
	/* the core at the per-ride bests everywhere: J = 1 */
	set_figs(&c[0].core, 1.0, 0.05, 0);
	set_figs(&c[1].core, 1.9, 0.05, 0);
	set_figs(&c[3].core, 5.0, 0.5, 0);
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j), 1.0, 1e-12);
	/* the core as the single setting: its score */
	c[0].core = c[0].fixed[1];
	c[1].core = c[1].fixed[1];
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j),
				0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e), 1e-12);
	/* training bottom-outs cost by their depth beyond the single setting's (0), per ride:
	 * 2 mm over 2 rides = P_DEPTH; a count without depth costs nothing */
	c[0].core.bottom_outs = 2;
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j),
				0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e), 1e-12);
	c[0].core.bo_depth_mm = 2.0;
	ck_assert_double_eq_tol(
		sim_tune_objective(c, n, j),
		0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e) + SIM_TUNE_P_DEPTH, 1e-12);
	/* the single setting's own depth is allowed */
	c[1].fixed[1].bo_depth_mm = 0.5;
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j),
				0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e) +
					SIM_TUNE_P_DEPTH * 1.5 / 2.0,
				1e-12);
	/* a curb bottom-out costs P_BOTTOM, whatever its depth */
	c[3].core.bottom_outs = 1;
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j),
				0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e) +
					SIM_TUNE_P_DEPTH * 1.5 / 2.0 + SIM_TUNE_P_BOTTOM,
				1e-12);
	/* the held-out ride does not count in the objective */
	set_figs(&c[2].core, 100.0, 1.0, 50);
	c[2].core.bo_depth_mm = 40.0;
	ck_assert_double_eq_tol(sim_tune_objective(c, n, j),
				0.5 * 3.0 / best_wk + 0.5 * (0.15 + e) / (best_grip + e) +
					SIM_TUNE_P_DEPTH * 1.5 / 2.0 + SIM_TUNE_P_BOTTOM,
				1e-12);
}
END_TEST

START_TEST(test_figures)
{
	struct sim_tune_cell c[4];
	struct sim_tune_figs f;
	size_t n = known_cells(c);

	set_figs(&c[0].core, 0.9, 0.04, 0);
	set_figs(&c[1].core, 1.5, 0.06, 0);
	set_figs(&c[2].core, 1.5, 0.15, 1);
	set_figs(&c[3].core, 5.0, 0.5, 0);
	sim_tune_figures(c, n, true, 1, &f);
	ck_assert_uint_eq(f.n_cells, 2);
	ck_assert_double_eq_tol(f.wk_gain_single, 1.0 - 2.4 / 3.0, 1e-12);
	ck_assert_double_eq_tol(f.acc_gain_single, 1.0 - 4.8 / 6.0, 1e-12);
	ck_assert_double_eq_tol(f.grip_gain_single, 1.0 - 0.10 / 0.15, 1e-12);
	ck_assert_double_eq_tol(f.wk_gain_cell, 1.0 - 2.4 / 2.9, 1e-12);
	ck_assert_double_eq_tol(f.grip_gain_cell, 1.0 - 0.10 / 0.10, 1e-12);
	ck_assert_uint_eq(f.bottom_outs, 0);
	sim_tune_figures(c, n, false, 1, &f);
	ck_assert_uint_eq(f.n_cells, 1);
	ck_assert_double_eq_tol(f.wk_gain_single, 1.0 - 1.5 / 2.0, 1e-12);
	ck_assert_double_eq_tol(f.grip_gain_cell, 1.0 - 0.15 / 0.10, 1e-12);
	ck_assert_uint_eq(f.bottom_outs, 1);
	ck_assert_uint_eq(f.bottom_outs_single, 0);
}
END_TEST

START_TEST(test_vehicle_of_conf)
{
	static struct conf c;
	struct sim_vehicle_params base, v;
	char msg[256] = "";

	sim_vehicle_params_escooter(&base);
	memset(&c, 0, sizeof(c));
	ctl_params_default(&c.ctl);
	c.ctl.ad_mass_kg = 2.0 * sim_vehicle_total_mass_kg(&base);
	c.ctl.ad_wheelbase_m = 2.0 * base.wheelbase_m;
	c.ctl.ad_cg_height_m = 0.8;
	c.front_load_pct = 40.0;
	for (int i = 0; i < SIM_AXLES; i++) {
		struct ctl_damper_params *d = &c.ctl.axle[i].damper;

		c.adv.setup[i].model = base.axle[i].spring;
		c.ctl.axle[i].travel_mm = 90.0;
		c.ctl.unsprung_mass_kg[i] = 4.0 + i;
		c.ctl.tyre_rate_n_per_mm[i] = i == 0 ? 40.0 : 0.0; /* rear: the base's */
		d->n_map = 3;
		d->map_comp_ns_m[0] = 100.0;
		d->map_comp_ns_m[1] = 500.0;
		d->map_comp_ns_m[2] = 2000.0;
		d->map_reb_ns_m[0] = 150.0;
		d->map_reb_ns_m[1] = 700.0;
		d->map_reb_ns_m[2] = 3000.0;
	}
	ck_assert_int_eq(sim_tune_vehicle_of_conf(&c, &base, &v, msg, sizeof(msg)), 0);
	ck_assert_double_eq_tol(sim_vehicle_total_mass_kg(&v), c.ctl.ad_mass_kg, 1e-9);
	ck_assert_double_eq_tol(v.rear_load_share, 0.6, 1e-12);
	ck_assert_double_eq_tol(v.wheelbase_m, 2.0 * base.wheelbase_m, 1e-12);
	ck_assert_double_eq_tol(v.cg_height_m, 0.8, 1e-12);
	ck_assert_double_eq_tol(v.pitch_inertia_kgm2, base.pitch_inertia_kgm2 * 2.0 * 4.0, 1e-9);
	ck_assert_double_eq_tol(v.rider_point_m, 2.0 * base.rider_point_m, 1e-12);
	ck_assert_double_eq_tol(v.axle[0].tyre_rate_n_per_m, 40e3, 1e-9);
	ck_assert_double_eq(v.axle[1].tyre_rate_n_per_m, base.axle[1].tyre_rate_n_per_m);
	for (int i = 0; i < SIM_AXLES; i++) {
		double lr = base.axle[i].spring.lr.ratio, lr2 = lr * lr;

		ck_assert_double_eq_tol(v.axle[i].spring.wheel_travel_m, 0.090, 1e-12);
		ck_assert_double_eq(v.axle[i].unsprung_mass_kg, 4.0 + i);
		/* the map's ends at the shaft; the inner point is not ridden */
		ck_assert_double_eq_tol(v.axle[i].damper.comp_low_min_ns_per_m, 100.0 * lr2, 1e-9);
		ck_assert_double_eq_tol(v.axle[i].damper.comp_low_max_ns_per_m, 2000.0 * lr2, 1e-9);
		ck_assert_double_eq_tol(v.axle[i].damper.reb_max_ns_per_m, 3000.0 * lr2, 1e-9);
		ck_assert_double_eq_tol(v.axle[i].damper.comp_high_max_ns_per_m /
						v.axle[i].damper.comp_low_max_ns_per_m,
					base.axle[i].damper.comp_high_max_ns_per_m /
						base.axle[i].damper.comp_low_max_ns_per_m,
					1e-12);
	}
	/* a configured pitch inertia is the vehicle's own */
	c.ctl.pitch_inertia_kgm2 = 31.5;
	ck_assert_int_eq(sim_tune_vehicle_of_conf(&c, &base, &v, msg, sizeof(msg)), 0);
	ck_assert_double_eq(v.pitch_inertia_kgm2, 31.5);
	/* a vehicle the simulator cannot ride: named, nothing written */
	memset(&v, 0, sizeof(v));
	c.ctl.ad_mass_kg = 5.0; /* less than the wheels */
	ck_assert_int_eq(sim_tune_vehicle_of_conf(&c, &base, &v, msg, sizeof(msg)), -EINVAL);
	ck_assert_ptr_nonnull(strstr(msg, "does not fit the simulator"));
	ck_assert_double_eq(v.sprung_mass_kg, 0.0);
}
END_TEST

/* A drop-in as text in a temporary file; its path in buf. */
static void write_tmp(char *buf, size_t size, const char *text)
{
	FILE *f;
	int fd;

	snprintf(buf, size, "/tmp/check_sim_tune.XXXXXX");
	fd = mkstemp(buf);
	ck_assert_int_ge(fd, 0);
	f = fdopen(fd, "w");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	ck_assert_int_eq(fclose(f), 0);
}

START_TEST(test_read_dropin)
{
	static const struct {
		const char *text, *msg; /* msg NULL: accepted */
	} v[] = {
		{ "# tuned\nvehicle = {\n front = { sky_damping_ratio = 2.0; mix_cross_frac = 0.5; "
		  "};\n"
		  " rear = { sky_damping_ratio = 1; };\n};\n",
		  NULL },
		{ "vehicle = { front = { mix_cross_frac = 1.5; }; };\n",
		  ":1: mix_cross_frac = 1.5 is outside 0..1" },
		{ "vehicle = { rear = { sky_vrel_rms_ratio = 1.5; }; };\n", NULL },
		{ "vehicle = { rear = { sky_vrel_rms_ratio = 11; }; };\n",
		  ":1: sky_vrel_rms_ratio = 11 is outside 0..10" },
		{ "vehicle = { front = { c_sky_ns_m = 3000.0; }; };\n",
		  ":1: 'c_sky_ns_m' is not a tuned gain" },
		{ "vehicle = { front = { preview_window_ms = 10; }; };\n",
		  ":1: 'preview_window_ms' is not a tuned gain" },
		{ "vehicle = { rear = { preview_pitch_ratio = 1; }; };\n",
		  ":1: 'preview_pitch_ratio' is not a tuned gain" },
		{ "vehicle = { front = { preview_pitch_ratio = 2.5; }; };\n",
		  ":1: preview_pitch_ratio = 2.5 is outside 0..2" },
		{ "vehicle = { rear = { preview_lead_ms = 201; }; };\n",
		  ":1: preview_lead_ms = 201 is outside 0..200" },
		{ "vehicle = { middle = { sky_damping_ratio = 1.0; }; };\n",
		  "front and rear only" },
		{ "\ninterface = \"can0\";\n",
		  ":2: 'interface': a tuning holds the vehicle group alone" },
		{ "vehicle = { front = { sky_damping_ratio = \"x\"; }; };\n", "must be a number" },
		{ "vehicle = { front = { sky_damping_ratio = ; }; };\n", ":1: syntax error" },
	};
	struct ctl_params p, q, r;
	char path[64], msg[256];

	ctl_params_default(&p);
	for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); i++) {
		q = p;
		write_tmp(path, sizeof(path), v[i].text);
		msg[0] = '\0';
		int rc = sim_tune_read_dropin(path, &q, msg, sizeof(msg));

		unlink(path);
		if (!v[i].msg) {
			ck_assert_msg(rc == 0, "case %zu: %s", i, msg);
			continue;
		}
		ck_assert_msg(rc == -EINVAL, "case %zu: %d", i, rc);
		ck_assert_msg(strstr(msg, v[i].msg) && strstr(msg, path), "case %zu: '%s'", i, msg);
		ck_assert_mem_eq(&q, &p, sizeof(p)); /* untouched */
	}
	/* the accepted one: its ratios and the gains they give */
	write_tmp(path, sizeof(path), v[0].text);
	q = p;
	ck_assert_int_eq(sim_tune_read_dropin(path, &q, msg, sizeof(msg)), 0);
	unlink(path);
	r = p;
	r.axle[0].sky_damping_ratio = 2.0;
	r.axle[0].mix_cross_frac = 0.5;
	r.axle[1].sky_damping_ratio = 1.0;
	ctl_params_resolve(&r);
	ck_assert_double_eq(q.axle[0].sky_damping_ratio, 2.0);
	ck_assert_double_eq(q.axle[1].mix_cross_frac, p.axle[1].mix_cross_frac);
	ck_assert_double_eq_tol(q.axle[0].c_sky_ns_m, r.axle[0].c_sky_ns_m, 1e-9);
	ck_assert_double_eq_tol(q.axle[0].mix_cross_hz, r.axle[0].mix_cross_hz, 1e-12);
	ck_assert(q.axle[0].c_sky_ns_m > p.axle[0].c_sky_ns_m * 1.5);
	/* the preview's keys: ms in the file, µs in the core */
	write_tmp(path, sizeof(path),
		  "vehicle = { rear = { preview_window_ms = 10; preview_lead_ms = 8.5;"
		  " preview_span_ms = 60; }; front = { preview_pitch_ratio = 0.75; }; };\n");
	q = p;
	ck_assert_int_eq(sim_tune_read_dropin(path, &q, msg, sizeof(msg)), 0);
	unlink(path);
	ck_assert_uint_eq(q.preview_window_us, 10000);
	ck_assert_uint_eq(q.preview_lead_us, 8500);
	ck_assert_uint_eq(q.preview_span_us, 60000);
	ck_assert_double_eq(q.preview_pitch_ratio, 0.75);
	ck_assert_int_eq(sim_tune_read_dropin("/nonexistent/t.conf", &q, msg, sizeof(msg)),
			 -EINVAL);
	ck_assert_ptr_nonnull(strstr(msg, "cannot read"));
}
END_TEST

static Suite *sim_tune_suite(void)
{
	Suite *s = suite_create("sim_tune");
	TCase *tc = tcase_create("tune");

	tcase_add_test(tc, test_design);
	tcase_add_test(tc, test_design_mask);
	tcase_add_test(tc, test_knobs);
	tcase_add_test(tc, test_apply);
	tcase_add_test(tc, test_objective);
	tcase_add_test(tc, test_figures);
	tcase_add_test(tc, test_vehicle_of_conf);
	tcase_add_test(tc, test_read_dropin);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_tune_suite)
