/* SPDX-License-Identifier: MIT */
/*
 * One benchmark cell: a scenario ridden with every fixed damper setting of a grid (all
 * adjusters of both axles at the same fraction) and with the control core, offline. Gives the
 * metrics of each run, the best fixed setting for comfort (lowest rider RMS acceleration) and
 * for grip (least time with a tyre below 33 % of static), and the core's gains against them:
 * gain = (best fixed - core) / best fixed, positive when the core is better.
 *
 * The building block of the ride-quality benchmark. Owns nothing after the call; no I/O.
 */
#ifndef SUSPD_SIM_SWEEP_H
#define SUSPD_SIM_SWEEP_H

#include <stddef.h>

#include "core/ctl.h"
#include "sim/sim_metrics.h"
#include "sim/sim_scenario.h"
#include "sim/sim_vehicle.h"

#define SIM_SWEEP_MAX 21

struct sim_sweep {
	size_t n;		 /* fixed settings run */
	double u[SIM_SWEEP_MAX]; /* their fractions, 0..1 evenly */
	struct sim_metrics fixed[SIM_SWEEP_MAX];
	struct sim_metrics core;
	size_t best_comfort, best_grip; /* indices into fixed[] */
	double comfort_gain, grip_gain; /* core against those, fractions */
};

/*
 * Run sc (profiles built) with vp at n_settings fractions (2..SIM_SWEEP_MAX) and with the core
 * initialised from p (NULL: no core run, core is zeroed and the gains are 0). Returns 0,
 * -EINVAL, -ENOMEM or a run's error.
 */
int sim_sweep_run(const struct sim_scenario *sc, const struct sim_vehicle_params *vp,
		  size_t n_settings, const struct ctl_params *p, struct sim_sweep *ret);

/* (best - x) / best, 0 when best is 0 and x is 0, -1 when only best is 0. */
double sim_sweep_gain(double best, double x);

#endif /* SUSPD_SIM_SWEEP_H */
