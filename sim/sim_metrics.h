/* SPDX-License-Identifier: MIT */
/*
 * Ground-truth ride metrics of one run, accumulated step by step from the simulated vehicle:
 * comfort (rider-point vertical acceleration RMS, unweighted and ISO 2631-1 Wk-weighted;
 * rider-point vertical velocity RMS normalised by the road input's; its kurtosis), grip
 * (fraction of time each tyre is below 33 % of its static force, and at zero force), bottom-
 * outs, travel used, the true sag, the true road class and mode switches per km.
 *
 * Streaming: constant memory, no allocation, no I/O. sim_metrics_print is the only output
 * routine and writes to the stream it is given.
 */
#ifndef SUSPD_SIM_METRICS_H
#define SUSPD_SIM_METRICS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "sim/sim_road.h"
#include "sim/sim_vehicle.h"
#include "sim/sim_wk.h"

#define SIM_METRICS_GRIP_FRAC 0.33
/* A bottom-out ends when the travel is this far back inside full travel. */
#define SIM_METRICS_BO_HYST_M 0.002

struct sim_metrics {
	double duration_s, distance_m;
	double acc_rms_m_per_s2;     /* rider point, vertical, gravity excluded */
	double acc_wk_rms_m_per_s2;  /* the same, Wk-weighted */
	double vel_rms_m_per_s;	     /* rider point vertical velocity */
	double road_vel_rms_m_per_s; /* road input under the front wheel */
	double vel_rms_norm;	     /* vel_rms / road_vel_rms (0 when the road is flat) */
	double vel_kurtosis; /* 4th standardised moment of the rider velocity (3 = normal) */
	double grip_low_frac[SIM_AXLES]; /* time with tyre force < 33 % of static */
	double liftoff_frac[SIM_AXLES];	 /* time with tyre force 0 */
	double grip_low_any_frac;	 /* either tyre below 33 % */
	uint32_t bottom_outs[SIM_AXLES];
	/* the bottom-outs' depth: per bottom-out, its deepest travel beyond full travel (into
	 * the bump stop), added up; a touch counts little, a slam much */
	double bo_depth_mm[SIM_AXLES];
	double max_travel_mm[SIM_AXLES];
	double max_travel_pct[SIM_AXLES];
	double sag_mm[SIM_AXLES]; /* true static travel with the rider */
	double sag_pct[SIM_AXLES];
	int road_class; /* class with the most distance, -1 if no random road */
	uint32_t mode_switches;
	double mode_switches_per_km;
};

struct sim_metrics_acc {
	double n, t_s, dist_m;
	double s_acc2, s_wk2, s_rv2;
	double s_v1, s_v2, s_v3, s_v4;
	double t_low[SIM_AXLES], t_lift[SIM_AXLES], t_low_any;
	uint32_t bo[SIM_AXLES];
	bool in_bo[SIM_AXLES];
	double bo_depth_m[SIM_AXLES], bo_peak_m[SIM_AXLES]; /* ended ones; the one going on */
	double max_travel_m[SIM_AXLES];
	double class_dist_m[SIM_ROAD_CLASSES];
	int last_mode;
	uint32_t switches;
	double static_tyre_n[SIM_AXLES], travel_m[SIM_AXLES], sag_m[SIM_AXLES];
	struct sim_wk wk;
};

/* Start for vehicle v (static forces, travel and sag are taken from it), sample rate fs_hz. */
int sim_metrics_init(struct sim_metrics_acc *a, const struct sim_vehicle *v, double fs_hz);

/*
 * Add one step of dt_s after sim_vehicle_step: reads v->obs; dist_m travelled in the step;
 * road r for the true class; mode = the controller's mode number (any change counts as a
 * switch; pass a constant for a fixed setting).
 */
void sim_metrics_add(struct sim_metrics_acc *a, const struct sim_vehicle *v,
		     const struct sim_road *r, double dt_s, double dist_m, int mode);

void sim_metrics_finish(const struct sim_metrics_acc *a, struct sim_metrics *ret);

/* Human-readable report, one "key value unit" per line, to f. */
void sim_metrics_print(FILE *f, const struct sim_metrics *m);

#endif /* SUSPD_SIM_METRICS_H */
