/* SPDX-License-Identifier: MIT */
/*
 * The automatic calibration of issue 13 item 2 (`scooter-sim tune`, `suspctl tune`): the set
 * of rides, the configured vehicle built in the simulator, the law's relative gains as the
 * variables of the search, the objective and the figures the drop-in reports.
 *
 * The set (sim_tune_design): every ISO 8608 class of the mask (A-E by default) with every
 * scenario (random road, bump, pothole, curb, braking, each on a random road of the class),
 * each pair at two different speeds of SIM_TUNE_SPEEDS; one of the two rides goes to the
 * training half, the other to the held-out half, so both halves hold every class and every
 * event. Which speeds, which half and every road's seed follow from the seed alone. One more
 * ride, the 100 mm curb on a flat road at 25 km/h, is a constraint of the training half (no
 * bottom-out) and counts in no figure.
 *
 * Figures of a half (sums over its rides, as the ride-bench sums its cells):
 * - comfort: rider-point RMS vertical acceleration, ISO 2631 Wk-weighted (wk) and unweighted
 *   (acc); grip: the fraction of time with either tyre below 33 % of its static force;
 * - the references: the best single fixed setting (one setting of the grid for every ride of
 *   the set, chosen on the training half by the objective below: what a tuner would pick) and
 *   each ride's best fixed setting in hindsight (comfort and grip apart);
 * - a gain: 1 - sum(core) / sum(reference), positive = better.
 *
 * Objective (minimised on the training half; docs/tuning.md):
 *   J = W_COMFORT sum(wk) / sum(wk of each ride's best)
 *     + W_GRIP (sum(grip) + e n) / (sum(grip of each ride's best) + e n)
 *     + P_DEPTH max(0, depth - allowance) / n
 *     + P_BOTTOM (bottom-outs on the curb ride)
 * with e = SIM_BENCH_GRIP_EPS per ride, n rides, depth the bottom-outs' depth on the training
 * rides (sim_metrics.bo_depth_mm: per bottom-out its deepest travel into the bump stop, in mm,
 * added up), the allowance that of the best single fixed setting on the same rides. 1 is the
 * hindsight bound of a passive damper in both. The depth term is a continuous price (on 15
 * rides, 1 mm more on one ride costs as much as 0.33 % of the set's Wk comfort; docs/tuning.md),
 * so that the search can trade a touch for comfort but not a slam; P_BOTTOM is large enough
 * that a point that bottoms out on the curb never beats one that does not.
 *
 * Pure: no I/O, no clock; the runs are the caller's (sim_tune_cli.c).
 */
#ifndef SUSPD_SIM_TUNE_H
#define SUSPD_SIM_TUNE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/ctl.h"
#include "map/conf.h"
#include "sim/sim_bench.h"
#include "sim/sim_opt.h"
#include "sim/sim_vehicle.h"

#define SIM_TUNE_W_COMFORT 0.5
#define SIM_TUNE_W_GRIP	   0.5
#define SIM_TUNE_P_BOTTOM  1.0
#define SIM_TUNE_P_DEPTH   0.025 /* per mm of bump stop per ride */
#define SIM_TUNE_SCEN	   5	 /* random, bump, pothole, curb, braking */
#define SIM_TUNE_N_SPEEDS  5
#define SIM_TUNE_CURB_KPH  25.0
#define SIM_TUNE_FIXED_MAX 11
/* every class A-E, every scenario, two speeds, and the curb ride */
#define SIM_TUNE_MAX_CELLS (5 * SIM_TUNE_SCEN * 2 + 1)

extern const double sim_tune_speeds_kph[SIM_TUNE_N_SPEEDS]; /* 10, 17, 25, 35, 45 */
extern const char *const sim_tune_scen_names[SIM_TUNE_SCEN];

/* One ride of the set and what was measured on it. */
struct sim_tune_cell {
	int cls; /* 0 = A; -1: the curb ride on its own flat road */
	double speed_kph;
	int scenario;	 /* index of sim_tune_scen_names */
	uint64_t seed;	 /* the roads' seed */
	bool train;	 /* training half (else held-out) */
	bool constraint; /* the curb ride: bottom-outs only */
	size_t n_fixed;
	struct sim_bench_figs fixed[SIM_TUNE_FIXED_MAX]; /* the grid, settings j / (n_fixed - 1) */
	struct sim_bench_figs core;			 /* the point evaluated last */
};

/*
 * The set for seed over the classes of class_mask (bit 1 << cls, classes A..E only) into
 * cells (room for SIM_TUNE_MAX_CELLS). Returns the number of cells, or -EINVAL (no class of
 * A-E in the mask). The curb ride is the last cell.
 */
int sim_tune_design(uint64_t seed, uint32_t class_mask, struct sim_tune_cell *cells);

/*
 * The vehicle of a configuration in the simulator: *base (for what a configuration does not
 * state: pitch inertia scaled by the mass and the wheelbase squared, the rider point as a share
 * of the wheelbase, stops, tyre damping and contact, the dampers' high-speed coefficients as the
 * base's share of the low-speed ones, knee, lag, oil) with the configuration's mass, front load,
 * CG height, wheelbase, and per axle the unsprung mass, tyre rate (the base's when 0), the
 * advisory spring with its leverage and travel, and the damper map's end points (wheel N s/m
 * per channel, taken to the shaft through the leverage squared; the simulated damper is linear
 * between its ends, so a map's inner points are not ridden). Returns 0, or -EINVAL with msg
 * naming what the simulator refuses.
 */
int sim_tune_vehicle_of_conf(const struct conf *c, const struct sim_vehicle_params *base,
			     struct sim_vehicle_params *ret, char *msg, size_t msg_len);

/* One variable of the search: a relative gain of one axle. */
enum sim_tune_gain {
	SIM_TUNE_SKY = 0,  /* sky_damping_ratio */
	SIM_TUNE_GROUND,   /* ground_damping_ratio */
	SIM_TUNE_CROSS,	   /* mix_cross_frac */
	SIM_TUNE_VREL_RMS, /* sky_vrel_rms_ratio */
	SIM_TUNE_PITCH, /* preview_pitch_ratio (the front's; a key of the core, not the axle's) */
};

struct sim_tune_knob {
	int axle;
	enum sim_tune_gain gain;
	double lo, hi, x0;
};

/* "sky_damping_ratio", ... */
const char *sim_tune_gain_key(enum sim_tune_gain g);

/*
 * The knobs the axles' laws use (skyhook: sky; skyhook_split: sky and the demand's RMS floor;
 * groundhook: ground; sh_add_split: sky, the crossover and the RMS floor; none and ADD:
 * nothing), per axle in that order, with their bounds (sky 0.2..3, ground 0.1..3, cross 0..1,
 * RMS floor 0..3) and the configured ratio as the start (clamped into the bounds); and on the
 * front, when its law is a split one and the core can take the front law through the pitch
 * (the preview on, a pitch inertia and both sprung masses), its ratio 0..2. Returns how
 * many (up to SIM_OPT_MAX), or -EINVAL when a sky or ground ratio is 0 (the gain is given in
 * absolute terms) and msg names it.
 */
int sim_tune_knobs(const struct ctl_params *p, struct sim_tune_knob *ret, char *msg,
		   size_t msg_len);

/* *ret = *base with the knobs at x, the absolute gains derived (ctl_params_resolve()). */
void sim_tune_apply(const struct ctl_params *base, const struct sim_tune_knob *k, size_t n,
		    const double *x, struct ctl_params *ret);

/* The figures of one half (train or held-out) against both references. */
struct sim_tune_figs {
	size_t n_cells;
	double wk_gain_single, acc_gain_single, grip_gain_single;
	double wk_gain_cell, acc_gain_cell, grip_gain_cell;
	uint32_t bottom_outs, bottom_outs_single;
};

/*
 * The best single fixed setting: the index j of the grid whose objective (with its figures as
 * the core's) is the lowest on the training rides; ties go to the lower index. The cells must
 * share one grid size.
 */
size_t sim_tune_best_single(const struct sim_tune_cell *cells, size_t n);

/* J of the core figures on the training rides (see above), with j_single for the allowance. */
double sim_tune_objective(const struct sim_tune_cell *cells, size_t n, size_t j_single);

/* The figures of the core on one half (train true: the training rides, else the held-out). */
void sim_tune_figures(const struct sim_tune_cell *cells, size_t n, bool train, size_t j_single,
		      struct sim_tune_figs *ret);

#endif /* SUSPD_SIM_TUNE_H */
