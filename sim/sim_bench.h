/* SPDX-License-Identifier: MIT */
/*
 * The ride-quality benchmark of issue 6: a matrix of cells (ISO 8608 road class x speed x
 * scenario), each ridden with every fixed setting of a grid and with the control core
 * (sim_sweep_run), and its aggregation: the one fixed setting a tuner would pick for the whole
 * matrix, the core's comfort and grip gains against it and against the best fixed setting of
 * every cell (the bound for any passive damper), and the benchmark's summary line.
 *
 * Definitions (docs/simulator.md, "Ride-quality benchmark"):
 * - comfort: rider-point RMS vertical acceleration (acc); grip: fraction of time with either
 *   tyre below 33 % of its static force (grip).
 * - normalised score of fixed setting j in a cell: (acc_j / acc_best + (grip_j + e) /
 *   (grip_best + e)) / 2 with e = SIM_BENCH_GRIP_EPS, best = the cell's lowest of each; 1 is
 *   best at both.
 * - best single setting: the one with the lowest mean score over the cells whose class is in
 *   the summary's class set (C-E in the benchmark); ties go to the lower index.
 * - gain over a set of cells: 1 - sum(core) / sum(reference) for acc and for grip (sums over
 *   the cells, so every cell counts with its figure; sim_sweep_gain's rules when the reference
 *   sum is 0). Positive = the core is better.
 *
 * Pure aggregation and formatting into caller buffers; the runs allocate only through
 * sim_sweep_run. No I/O here: sim_bench_cli prints.
 */
#ifndef SUSPD_SIM_BENCH_H
#define SUSPD_SIM_BENCH_H

#include <stddef.h>
#include <stdint.h>

#include "core/ctl.h"
#include "sim/sim_scenario.h"
#include "sim/sim_sweep.h"
#include "sim/sim_vehicle.h"

#define SIM_BENCH_GRIP_EPS 0.01 /* 1 % of the time: keeps a grip of 0 from dominating */
#define SIM_BENCH_AIM	   0.20 /* the aim: 20 % better in both */
/* the floor: in no cell more than 3 % worse in comfort than that cell's best */
#define SIM_BENCH_CELL_FLOOR (-0.03)

/* The figures the benchmark keeps of one run. */
struct sim_bench_figs {
	double acc_rms_m_per_s2;
	double acc_wk_rms_m_per_s2;
	double grip_low_frac; /* either tyre below 33 % of static */
	uint32_t bottom_outs; /* both axles */
	double bo_depth_mm;   /* both axles: sim_metrics.bo_depth_mm */
};

struct sim_bench_cell {
	int cls;	  /* 0 = A .. 7 = H; -1 = the scenario's own road (the curb cell) */
	double speed_kph; /* constant speed ridden */
	int scenario;	  /* index into the caller's scenario list */
	size_t n;	  /* fixed settings, 2..SIM_SWEEP_MAX */
	double u[SIM_SWEEP_MAX];
	struct sim_bench_figs fixed[SIM_SWEEP_MAX];
	struct sim_bench_figs core;
	size_t best_comfort, best_grip; /* this cell's best fixed settings */
};

struct sim_bench_summary {
	size_t n_cells;		     /* cells counted (class in the set; all with the same grid) */
	size_t n;		     /* settings in the grid */
	double score[SIM_SWEEP_MAX]; /* mean normalised score per setting */
	size_t best_single;
	/* sums over the counted cells */
	double acc_core, acc_single, acc_cell_best;
	double grip_core, grip_single, grip_cell_best;
	/* against the best single setting, and against each cell's best */
	double comfort_gain, grip_gain;
	double comfort_gain_cell, grip_gain_cell;
	/* the best per-cell passive damper against the best single setting (what adapting a
	 * passive setting to each cell alone could gain) */
	double comfort_gain_passive, grip_gain_passive;
};

/* The figures of a sim_metrics. */
void sim_bench_figs_of(const struct sim_metrics *m, struct sim_bench_figs *ret);

/*
 * Fill cell from a finished sweep w (core run included): copies the grid and the figures, and
 * chooses the best indices with sim_bench_cell_best. cls, speed_kph and scenario are the
 * caller's labels.
 */
void sim_bench_cell_from_sweep(const struct sim_sweep *w, int cls, double speed_kph, int scenario,
			       struct sim_bench_cell *ret);

/*
 * Choose c's best fixed settings: best_comfort has the lowest acc_rms_m_per_s2, best_grip the
 * lowest grip_low_frac, ties to the lower index. The benchmark's one rule for a cell's best.
 */
void sim_bench_cell_best(struct sim_bench_cell *c);

/*
 * Make c's comfort figure the ISO 2631 Wk-weighted one: acc_rms_m_per_s2 of every fixed
 * setting and of the core becomes its acc_wk_rms_m_per_s2, and the best settings are chosen
 * again on it (the best for unweighted comfort is not always the best for Wk).
 */
void sim_bench_cell_wk(struct sim_bench_cell *c);

/* A bench braking event is at most this share of the vehicle's lift-off deceleration. */
#define SIM_BENCH_BRAKE_LIFT_FRAC 0.85

/* The hardest braking the bench asks of vehicle vp: SIM_BENCH_BRAKE_LIFT_FRAC of
 * sim_vehicle_lift_decel_m_per_s2(vp), m/s^2. */
double sim_bench_brake_max_m_per_s2(const struct sim_vehicle_params *vp);

/*
 * Prepare one cell's scenario (loaded, not built): constant speed kph, every random segment
 * of class cls, and, when it has none, a random road of class cls under its whole length so
 * every scenario is ridden on the cell's class; reseeded with seed (segment i gets seed + i).
 * cls -1 leaves the road alone. With a vehicle vp (NULL: none), every braking event harder
 * than sim_bench_brake_max_m_per_s2(vp) is eased to it: a stop that lifts the rear wheel is
 * what a rider or a rear lift-off protection holds back, and the same for every setting, so
 * it says nothing about the damping. Returns 0, -EINVAL (speed does not fit the braking
 * events, bad class) or -ENOSPC (no room for the random segment).
 */
int sim_bench_prepare(struct sim_scenario *sc, int cls, double kph, uint64_t seed,
		      const struct sim_vehicle_params *vp);

/* j for sim_bench_sums: each cell's own best setting (comfort and grip separately). */
#define SIM_BENCH_CELL_BEST ((size_t)-1)

/*
 * Sums over the cells whose class is in class_mask and, when scenario >= 0, whose scenario
 * is that one: *ret_acc and *ret_grip of fixed setting j (or each cell's best with
 * SIM_BENCH_CELL_BEST), and of the core (ret_core_* may be NULL). Cells without setting j are
 * skipped. Returns the number of cells summed.
 */
size_t sim_bench_sums(const struct sim_bench_cell *cells, size_t n_cells, uint32_t class_mask,
		      int scenario, size_t j, double *ret_acc, double *ret_grip,
		      double *ret_core_acc, double *ret_core_grip);

/*
 * Aggregate the cells whose class bit (1 << cls) is in class_mask. Every counted cell must
 * have the same grid size. Returns 0, -EINVAL (no cell counted, or grid sizes differ).
 */
int sim_bench_summarise(const struct sim_bench_cell *cells, size_t n_cells, uint32_t class_mask,
			struct sim_bench_summary *ret);

/* The cell where the core does worst in comfort against that cell's own best fixed setting. */
struct sim_bench_worst {
	size_t cell;	      /* index into the caller's cells */
	double comfort_gain;  /* of that cell: 1 - core acc / best fixed acc */
	size_t n_cells;	      /* cells looked at */
	size_t n_below_floor; /* cells with a gain below SIM_BENCH_CELL_FLOOR */
};

/*
 * Every cell of a road class (cls >= 0; class_mask is not applied: the floor holds in any
 * cell) compared with its own best comfort setting, best_comfort (callers that change the
 * comfort figure set it again). Returns 0, or -EINVAL when no cell has a class.
 */
int sim_bench_worst_cell(const struct sim_bench_cell *cells, size_t n_cells,
			 struct sim_bench_worst *ret);

/*
 * The law gains as they were before issue 13 made them relative, for measuring what that
 * gives: every axle of p gets the absolute c_sky_ns_m, c_ground_ns_m and mix_cross_hz that
 * ctl_params_default() derives for the escooter, and its relative gains are cleared so that
 * ctl_params_resolve() keeps them.
 */
void sim_bench_absolute_gains(struct ctl_params *p);

/*
 * The benchmark's last line, without newline, into buf: "ride-bench: comfort +X.X% grip
 * +Y.Y% vs best fixed setting (classes C-E); curb bottom-outs N" with the gains as fractions
 * (printed signed, one decimal, in percent). Returns the length, or -ENOSPC when it does not
 * fit (buf then holds an empty string when size > 0).
 */
int sim_bench_last_line(char *buf, size_t size, double comfort_gain, double grip_gain,
			uint32_t curb_bottom_outs);

#endif /* SUSPD_SIM_BENCH_H */
