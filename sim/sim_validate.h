/* SPDX-License-Identifier: MIT */
/*
 * Validation of the simulator against closed-form physics and the standards, shared by the
 * unit tests and "scooter-sim validate": the decay of a free response (damped frequency and
 * damping ratio by zero crossings and logarithmic decrement), the linear 1-DOF free response
 * of the vehicle against f_n = sqrt(k/m)/2pi and zeta = c/(2 sqrt(k m)), the energy balance
 * over a bump, the PSD of a synthesised road against its ISO 8608 class, and the Wk gains
 * against ISO 2631-1's table.
 *
 * Allocates only scratch buffers it frees before returning; no I/O except sim_validate_print.
 */
#ifndef SUSPD_SIM_VALIDATE_H
#define SUSPD_SIM_VALIDATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sim/sim_road.h"

/*
 * Damped frequency (Hz) and damping ratio of a decaying oscillation x[0..n) about 0 sampled
 * every dt_s, starting at a maximum: mean period between upward zero crossings, and the
 * logarithmic decrement of the first two later maxima (parabolic peak interpolation).
 * Returns 0, or -EINVAL when fewer than 3 crossings or 2 maxima are found.
 */
int sim_validate_decay(const double *x, size_t n, double dt_s, double *ret_fd_hz, double *ret_zeta);

struct sim_validate_free {
	double mass_kg; /* the front axle's sprung share */
	double fn_formula_hz, zeta_formula;
	double fn_meas_hz, zeta_meas; /* fn from the damped frequency and the measured zeta */
};

/*
 * Free response of the front axle of the escooter made linear (rigid wheel, decoupled axles,
 * coil spring k at leverage 1, linear damper c), released 10 mm compressed from rest.
 * Returns 0 or -EINVAL / -ENOMEM.
 */
int sim_validate_free_response(double k_n_per_m, double c_ns_per_m, struct sim_validate_free *ret);

/*
 * Mean over n_lo..n_hi cycles/m (0.01 steps) of the Hann-windowed periodogram of a profile,
 * sampled through its interpolation from x0_m over win_m at dx_m, divided by the ISO 8608 PSD
 * of its class level (1 = exact). Returns 0 or -ENOMEM / -EINVAL.
 */
int sim_validate_psd_ratio(const struct sim_road_profile *p, double x0_m, double win_m, double dx_m,
			   double n_lo, double n_hi, double *ret_ratio);

/* ISO 2631-1 Table 3: Wk x 1000 at one-third-octave bands 0.5-80 Hz. */
#define SIM_VALIDATE_WK_POINTS 23
extern const double sim_validate_wk_table[SIM_VALIDATE_WK_POINTS][2];

/* The tolerances of the checks (relative, except the PSD ratio's distance from 1). */
#define SIM_VALIDATE_FREE_TOL	0.01 /* f_n and zeta against their formulas */
#define SIM_VALIDATE_ENERGY_TOL 2e-3 /* energy residual / largest road work */
#define SIM_VALIDATE_PSD_TOL	0.15 /* |periodogram / class PSD - 1| */
#define SIM_VALIDATE_WK_TOL	0.01 /* |exact Wk gain / table - 1| at the worst band */

#define SIM_VALIDATE_FREE_CASES 3
#define SIM_VALIDATE_PSD_FIRST	1 /* classes B.. */
#define SIM_VALIDATE_PSD_CASES	5 /* ..F */

/* Every figure of the validation: what sim_validate_print reports and judges. */
struct sim_validate_results {
	struct sim_validate_free_case {
		double k_n_per_m, c_ns_per_m;
		struct sim_validate_free r;
	} free[SIM_VALIDATE_FREE_CASES];
	double energy_rel;    /* residual of the energy balance over the bump / largest work */
	double energy_work_j; /* largest road work over the bump */
	struct sim_validate_psd_case {
		int cls;      /* ISO 8608 class synthesised, 0 = A */
		double ratio; /* periodogram / class PSD, 1 = exact */
		int est_cls;  /* class estimated from the ratio */
	} psd[SIM_VALIDATE_PSD_CASES];
	double wk_worst_rel; /* exact Wk gain / table - 1 at the worst band */
	double wk_worst_hz;  /* that band */
};

/* Run every check into *ret. Returns 0, or -ENOMEM / -EINVAL (a check could not run). */
int sim_validate_run(struct sim_validate_results *ret);

/* Verdicts of each check by the tolerances above; sim_validate_failures counts the bad ones. */
bool sim_validate_free_ok(const struct sim_validate_free *r);
bool sim_validate_energy_ok(const struct sim_validate_results *r);
bool sim_validate_psd_ok(const struct sim_validate_psd_case *c);
bool sim_validate_wk_ok(const struct sim_validate_results *r);
int sim_validate_failures(const struct sim_validate_results *r);

/*
 * Run every check and print the figures (one line each) to f. Returns the number of checks
 * outside their tolerance (0 = all good), or a negative errno.
 */
int sim_validate_print(FILE *f);

#endif /* SUSPD_SIM_VALIDATE_H */
