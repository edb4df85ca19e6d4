/* SPDX-License-Identifier: MIT */
/*
 * The semi-active damper of one axle: force against shaft velocity from three settings
 * (low-speed compression, high-speed compression, rebound), a knee between the low- and
 * high-speed regimes, a first-order actuator lag between the commanded and the acting
 * settings, and the oil-temperature effect on viscosity.
 *
 * Settings are fractions 0..1 of the adjuster range (0 softest, 1 firmest); a coefficient is
 * interpolated linearly between its min and max (the law ctl_damper_params assumes).
 * Force at shaft velocity v (m/s, compression positive), with c_low, c_high the coefficients
 * of the direction of travel and v_k the knee:
 *   |v| <= v_k:  F = c_low v
 *   |v| >  v_k:  F = sign(v) (c_low v_k + c_high (|v| - v_k))
 * times the viscosity factor (1 - visc_per_c)^(T - T_ref), compounded per degree. Rebound's
 * high-speed coefficient is reb_high_ratio times its low-speed one. F > 0 resists
 * compression. SI at the shock shaft; sim_vehicle maps to the wheel through the leverage.
 *
 * Owns nothing but the caller's struct; no I/O.
 */
#ifndef SUSPD_SIM_DAMPER_H
#define SUSPD_SIM_DAMPER_H

struct sim_damper_params {
	double comp_low_min_ns_per_m, comp_low_max_ns_per_m;
	double comp_high_min_ns_per_m, comp_high_max_ns_per_m;
	double reb_min_ns_per_m, reb_max_ns_per_m;
	double reb_high_ratio; /* rebound high-speed / low-speed coefficient, > 0 */
	double knee_m_per_s;   /* > 0 */
	double tau_s;	       /* actuator time constant, >= 0 (0 = instant) */
	double temp_ref_c;     /* temperature at which the coefficients hold */
	double visc_per_c;     /* viscosity loss per degree C, 0..0.1 (0.015 default) */
};

/* Adjuster positions, each a fraction 0..1 (0 softest). */
struct sim_damper_setting {
	double comp_low;
	double comp_high;
	double rebound;
};

struct sim_damper {
	struct sim_damper_params p;
	struct sim_damper_setting cmd; /* last command */
	struct sim_damper_setting act; /* acting positions after the actuator lag */
	double temp_c;
};

/*
 * Check ranges: coefficients finite and > 0 with min <= max, ratio and knee > 0, tau >= 0,
 * visc_per_c in [0, 0.1). Returns 0 or -EINVAL.
 */
int sim_damper_params_check(const struct sim_damper_params *p);

/* Make p a linear damper of c_ns_per_m (at the shaft) at every setting, in both directions and
 * at every velocity, without lag (for the tests' closed forms); the temperature fields stay. */
void sim_damper_params_linear(struct sim_damper_params *p, double c_ns_per_m);

/* Start with both commanded and acting settings at *s (clamped to 0..1), oil at temp_c. */
void sim_damper_init(struct sim_damper *d, const struct sim_damper_params *p,
		     const struct sim_damper_setting *s, double temp_c);

/* New command (each field clamped to 0..1); the acting setting follows through the lag. */
void sim_damper_command(struct sim_damper *d, const struct sim_damper_setting *s);

/* Advance the actuator by dt_s: act += (cmd - act)(1 - exp(-dt/tau)), exact for a step. */
void sim_damper_advance(struct sim_damper *d, double dt_s);

void sim_damper_set_temp(struct sim_damper *d, double temp_c);

/* Viscosity factor (1 - visc_per_c)^(temp_c - temp_ref_c). */
double sim_damper_visc_factor(const struct sim_damper_params *p, double temp_c);

/* Coefficient in N s/m for a fraction u (clamped to 0..1) of [min, max], linear. */
double sim_damper_coef(double min_ns_per_m, double max_ns_per_m, double u);

/* Force in N at shaft velocity v_m_per_s with the acting settings and oil temperature. */
double sim_damper_force_n(const struct sim_damper *d, double v_m_per_s);

#endif /* SUSPD_SIM_DAMPER_H */
