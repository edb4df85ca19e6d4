/* SPDX-License-Identifier: MIT */
/*
 * The real control core (core/ctl.h) as a sim_offline controller: turns the simulated
 * sensors into the samples the bus would carry, each role at its cycle time from the core's
 * parameters (stroke and body acceleration 2 ms, speed and brake 20 ms, damper status 20 ms,
 * oil temperature and the dashboard's mode request (mode_req, CTL_MODE_AUTO by default) at
 * sig[].cycle_us), with simulated receive times; steps the core every
 * SIM_CTL_PERIOD_US; and, whenever the core says a command frame is due, hands its settings
 * (actuator units) to the simulated dampers as fractions of [act_min, act_max], where the
 * actuator lag of sim_damper applies. No E2E (status "none") and no bus errors: the offline
 * mode checks the control, not the transport.
 *
 * Owns only the caller's struct sim_ctl (about 20 KB: keep it off small stacks). No I/O.
 */
#ifndef SUSPD_SIM_CTL_H
#define SUSPD_SIM_CTL_H

#include <stdint.h>

#include "core/ctl.h"
#include "sim/sim_offline.h"
#include "sim/sim_rng.h"

#define SIM_CTL_PERIOD_US 2000
/* Longest command delay (sim_ctl_set_cmd_delay): 5 s of steps. */
#define SIM_CTL_DELAY_MAX (5000000 / SIM_CTL_PERIOD_US)
/* Simulated monotonic time at the start of a run (the core never sees time 0). */
#define SIM_CTL_T0_US 1000000

struct sim_ctl_stats {
	uint32_t steps;
	uint32_t cmds;		     /* command frames applied */
	uint64_t fs_us[5];	     /* time in each enum ctl_fs_state */
	uint64_t reason_us[12];	     /* time with each CTL_REASON_* bit set */
	uint32_t last_mode_switches; /* ctl_output.mode_switches at the end */
	uint8_t last_road_class;
	uint32_t fault_union; /* every fault bit seen */
	/* Road class: time on a random road with an estimate, exact, and at most one off. */
	uint64_t class_us, class_exact_us, class_near_us;
};

struct sim_ctl {
	struct ctl_state st;
	struct sim_sensor_noise noise;
	struct sim_rng rng;
	struct ctl_params p;
	struct ctl_inputs in;
	struct ctl_output out;
	uint64_t next_us[CTL_SIG_COUNT]; /* next sample time per role (simulated, absolute) */
	uint64_t last_step_us;
	struct sim_damper_setting cmd[SIM_AXLES]; /* last command, fractions */
	struct sim_ctl_stats stats;
	double mode_req; /* what the dashboard requests: a mode index or CTL_MODE_AUTO */
	bool started;
	/* the settings of the last delay_steps steps: the dampers get the oldest (0: none) */
	uint32_t delay_steps, delay_n;
	struct sim_damper_setting delayed[SIM_CTL_DELAY_MAX][SIM_AXLES];
};

/*
 * Initialise the core from p (copied), default noise seeded with seed. The dampers start at
 * the core's safe setting. Returns 0 or the error of ctl_init (-EINVAL).
 */
int sim_ctl_init(struct sim_ctl *c, const struct ctl_params *p, uint64_t seed);

/*
 * The dampers get every setting delay_us later (rounded to steps), as a bus that delivers the
 * commands late would: a loaded host under User-Mode Linux, to reproduce offline. Until the
 * first delayed setting they keep the one before. Returns 0, or -EINVAL above
 * SIM_CTL_DELAY_MAX steps.
 */
int sim_ctl_set_cmd_delay(struct sim_ctl *c, uint64_t delay_us);

/* Fraction 0..1 of the axle's actuator range for a setting in actuator units. */
double sim_ctl_fraction(const struct ctl_damper_params *d, double act);

/* Actuator units for a fraction (inverse of sim_ctl_fraction). */
double sim_ctl_units(const struct ctl_damper_params *d, double frac);

/*
 * The sim_offline_ctl_fn: ctx is a struct sim_ctl. Call it with ctl_period_us =
 * SIM_CTL_PERIOD_US. The mode number it returns is the core's mode_switches count, so every
 * switch the core makes counts once. Returns 0 or the error of ctl_step.
 */
int sim_ctl_callback(void *ctx, const struct sim_sensors *s,
		     struct sim_damper_setting ret[SIM_AXLES], int *ret_mode);

/* Options for sim_offline_run driven by c (initial setting = the safe setting). */
void sim_ctl_opts(struct sim_ctl *c, struct sim_offline_opts *o);

#endif /* SUSPD_SIM_CTL_H */
