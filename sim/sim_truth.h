/* SPDX-License-Identifier: MIT */
/*
 * The advisory checked against the simulator's ground truth (issue #6): a ride with the real
 * control core in the loop (sim_ctl) whose conditioned output feeds the advisory (adv/adv)
 * exactly as suspd_feed_adv() does, preceded by a standstill with the rider on (pushed down
 * and lifted, then released, as a rider would); afterwards the advisory's rider sag per axle
 * is compared with the vehicle's true static sag and the core's road-class estimate with the
 * true class of every random road segment.
 *
 * Criteria (sim_truth_verdict): every run has a sag estimate on both axles within
 * SIM_TRUTH_SAG_TOL_MM of the truth; over all judged segments the class is exact in at least
 * SIM_TRUTH_EXACT_FRAC of them and never more than one class off. The figures are also given per
 * kind of segment (steady, or with a bump, pothole, curb, braking or speed change in it).
 *
 * A segment is judged over the part ridden after SIM_TRUTH_SETTLE_TAU averaging times of the
 * estimator (rough_tau_s of the core's parameters) from its start, up to its end; its estimate
 * is the class the core reported for the longest time there. Segments whose judged part is
 * shorter than SIM_TRUTH_MIN_JUDGE_S are not judged (counted as skipped).
 *
 * Owns the caller's struct sim_truth_run (large: keep it off small stacks). No I/O except
 * sim_truth_print and sim_truth_main, which write to the stream they are given.
 */
#ifndef SUSPD_SIM_TRUTH_H
#define SUSPD_SIM_TRUTH_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "adv/adv.h"
#include "sim/sim_ctl.h"
#include "sim/sim_scenario.h"
#include "sim/sim_vehicle.h"

#define SIM_TRUTH_SAG_TOL_MM  1.0
#define SIM_TRUTH_EXACT_FRAC  0.80
#define SIM_TRUTH_SETTLE_TAU  3.0
#define SIM_TRUTH_MIN_JUDGE_S 1.0
#define SIM_TRUTH_SEGS_MAX    16
/* Standstill: releases from a push down and from a lift, each held this long. */
#define SIM_TRUTH_RELEASES	6
#define SIM_TRUTH_RELEASE_S	2.5
#define SIM_TRUTH_PUSH_MM	12.0
#define SIM_TRUTH_CLASS_UNKNOWN 8 /* index of the "no estimate" bin */

/*
 * What a random road segment holds besides its roughness (sim_truth_kind_of): a bump, a pothole,
 * a curb drop, a braking or a speed change starting in it, or nothing (steady); two or more
 * different ones: mixed.
 */
enum sim_truth_kind {
	SIM_TRUTH_STEADY = 0,
	SIM_TRUTH_BUMP,
	SIM_TRUTH_POTHOLE,
	SIM_TRUTH_CURB,
	SIM_TRUTH_BRAKING,
	SIM_TRUTH_SPEED_CHANGE,
	SIM_TRUTH_MIXED,
	SIM_TRUTH_KINDS
};

/* The kind of the segment [start_m, start_m + length_m) of sc (loaded; built or not). */
enum sim_truth_kind sim_truth_kind_of(const struct sim_scenario *sc, double start_m,
				      double length_m);

/* Its name: "steady", "bump", "pothole", "curb", "braking", "speed change", "mixed". */
const char *sim_truth_kind_name(enum sim_truth_kind k);

/* One random road segment's verdict. */
struct sim_truth_seg {
	double start_m, length_m;
	enum sim_truth_kind kind;
	int true_class;	 /* 0 = A */
	int est_class;	 /* class held longest over the judged part; -1 none / not judged */
	double judged_s; /* time judged */
	double class_s[SIM_TRUTH_CLASS_UNKNOWN + 1]; /* time per reported class, last: unknown */
	double gd_sum_m3_s; /* time integral of the core's G_d(n0) estimate while judged */
};

/* One run's result. */
struct sim_truth_result {
	double true_sag_mm[SIM_AXLES];
	struct sag_estimate rider[SIM_AXLES];	   /* what the advice uses */
	struct sag_estimate standstill[SIM_AXLES]; /* its parts */
	struct sag_estimate riding[SIM_AXLES];
	size_t n_seg;
	struct sim_truth_seg seg[SIM_TRUTH_SEGS_MAX];
};

struct sim_truth_run {
	struct sim_ctl ctl;
	struct adv_state adv;
	const struct sim_scenario *sc;
	uint64_t t_offset_us; /* simulated time of the ride's start after the standstill */
	bool brake_on;
	uint64_t last_us;
	double tau_s;
	struct sim_truth_result res;
};

/*
 * The advisory parameters for vehicle vp: adv_params_default() with each axle's spring model
 * (and so its wheel travel) taken from the vehicle.
 */
struct adv_params sim_truth_adv_params(const struct sim_vehicle_params *vp);

/*
 * The core's parameters for vehicle vp: ctl_params_default() with each axle's quarter car for
 * the roughness estimate (tyre rate, wheel rate at the static travel, sprung share of the
 * static tyre load, unsprung mass) taken from the vehicle, as its configuration would state.
 */
void sim_truth_ctl_params(const struct sim_vehicle_params *vp, struct ctl_params *ret);

/*
 * The core set up for vehicle vp as a configuration for it would be (ride-bench --vehicle):
 * sim_truth_ctl_params() and the wheel travel, leverage and stroke ranges, the anti-dive
 * geometry with its full offsets at a 1 g stop's load transfer (as anti_dive.full_n is
 * derived), and each damper's two-point map from the simulated damper's low-speed compression
 * and rebound ranges at the wheel (shaft coefficients / leverage^2). The gains are the
 * defaults' relative ones, resolved for this vehicle by ctl_init() (docs/tuning.md).
 */
void sim_truth_ctl_params_vehicle(const struct sim_vehicle_params *vp, struct ctl_params *ret);

/*
 * Ride sc (profiles built) with vehicle vp: standstill_s > 0 first stands with the rider on
 * for SIM_TRUTH_RELEASES releases (alternately from a push down and from a lift), then the
 * ride. Fills r->res. Returns 0, -EINVAL (bad parameters) or the error of the run.
 */
int sim_truth_ride(struct sim_truth_run *r, const struct sim_scenario *sc,
		   const struct sim_vehicle_params *vp, bool standstill, uint64_t noise_seed);

/* Pooled verdict over results. */
struct sim_truth_verdict {
	uint32_t runs, sag_checked, sag_ok;
	double sag_worst_mm; /* largest |estimate - truth| over runs and axles; +inf if missing */
	uint32_t segs, exact, near, skipped;
	int worst_class_off; /* largest |est - true| over judged segments */
	/* the same per kind of segment */
	uint32_t kind_segs[SIM_TRUTH_KINDS], kind_exact[SIM_TRUTH_KINDS],
		kind_near[SIM_TRUTH_KINDS];
	bool pass;
};

void sim_truth_verdict_init(struct sim_truth_verdict *v);

/* Add one result (its sag and its judged segments). */
void sim_truth_verdict_add(struct sim_truth_verdict *v, const struct sim_truth_result *res);

/* Apply the criteria to what was added: sets and returns v->pass. No segment judged fails. */
bool sim_truth_verdict_finish(struct sim_truth_verdict *v);

/* A result's rows (sag per axle, one per segment) prefixed by label. */
void sim_truth_print(FILE *f, const char *label, const struct sim_truth_result *res);

/*
 * One line per kind of segment judged ("truth: road class on steady segments: exact N/M (P %),
 * within one N/M"), then the final line: "truth: sag worst ... ; road class exact N/M (P %) ...;
 * PASS|FAIL".
 */
void sim_truth_print_verdict(FILE *f, const struct sim_truth_verdict *v);

/*
 * The scenario ridden at kph instead of its own speeds: with a single speed point, one constant
 * speed (sim_scenario_set_speed); with a profile, every point and every braking's target speed
 * scaled by kph over the first point's speed, each braking's ramp recomputed at its
 * deceleration (the scenario leaves room after it before its next point). Returns 0 or -EINVAL.
 */
int sim_truth_set_speed(struct sim_scenario *sc, double kph);

/*
 * `scooter-sim truth [--dir SCENARIO_DIR] [--quick]`: the shipped truth matrix (truth-*.scn:
 * steady segments and segments with a bump, a pothole, a curb, a braking or a speed change;
 * speeds 10-45 km/h, seeds 1-3; --quick: seed 1 at 10 and 45 km/h) with rows on out and errors
 * on err. `scooter-sim truth --scenario FILE [--no-standstill]`: one ride of FILE as it is
 * (its speeds and seeds), the rows and the advisory's full report (adv_report_text).
 * Returns the exit status: 0 pass, 1 criteria failed or a run failed, 2 usage.
 */
int sim_truth_main(int argc, char **argv, FILE *out, FILE *err);

#endif /* SUSPD_SIM_TRUTH_H */
