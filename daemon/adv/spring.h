/* SPDX-License-Identifier: MIT */
/*
 * Spring and linkage models: wheel force, wheel rate and stored energy as functions of wheel
 * travel for a linear coil with mechanical preload, a dual-rate coil, a progressive coil given
 * as a force table, an air spring (polytropic, Boyle's law by default) and the hydro-pneumatic
 * series spring (coil in series with a hydraulically preloaded gas spring, regressive above
 * the preload), seen through a leverage ratio that is constant or a table over wheel travel.
 * Also the closed-form suspension formulas of docs/physics.md (wheel rate, ride frequency,
 * static deflection, series/parallel rates, coil geometry, damping ratio, step overshoot).
 *
 * This module owns the physics only. It is pure: no I/O, no clock, no logging, no
 * allocation; a model is plain data with fixed-size tables that the caller owns and may copy.
 * It knows nothing of configuration files, advice or targets (see sag.h and diag.h).
 *
 * Units: SI throughout (m, N, N/m, Pa, m^3, kg, s, J). Wheel travel is measured from full
 * extension (top-out), positive in compression. Shock stroke is likewise measured from
 * top-out. The leverage ratio LR is d(wheel travel)/d(shock stroke), so a constant LR gives
 * wheel travel = LR x stroke and wheel rate = spring rate / LR^2.
 */
#ifndef SUSPD_SPRING_H
#define SUSPD_SPRING_H

#include <stddef.h>
#include <stdint.h>

/* Room in every table of a model (force table, leverage table). */
#define SPRING_TABLE_MAX 16

/* Standard atmosphere, the default outside pressure of an air spring. */
#define SPRING_ATMOS_PA 101325.0

/* Gravity, m/s^2, used by every helper that needs g: 9.81, the value docs/physics.md works its
 * numbers with (39.8 mm of static deflection at 2.5 Hz; 9.80665 would give 39.7). */
#define SPRING_G_M_PER_S2 9.81

enum spring_kind {
	SPRING_KIND_COIL = 1,	   /* linear coil with mechanical preload: .coil */
	SPRING_KIND_DUAL_RATE = 2, /* two rates and a knee, with preload: .dual */
	SPRING_KIND_TABLE = 3,	   /* progressive coil as a force table, with preload: .table */
	SPRING_KIND_AIR = 4,	   /* air spring set by pressure: .air */
	SPRING_KIND_HYDRO = 5,	   /* hydro-pneumatic series spring: .hydro */
};

enum spring_lr_kind {
	SPRING_LR_CONST = 0, /* .lr.ratio everywhere */
	SPRING_LR_TABLE = 1, /* .lr.travel_m[] / .lr.ratio_tab[], linear between points */
};

/*
 * Linear coil. preload_m is the compression of the coil from its free length at top-out
 * (collar turns x thread pitch); it shifts the force curve, it does not change the rate:
 * shock force = rate x (preload_m + stroke).
 */
struct spring_coil {
	double rate_n_per_m;
	double preload_m;
};

/*
 * Dual-rate coil: rate1 up to knee_m of coil compression (measured from free length, so
 * preload counts towards it), rate2 beyond. rate2 > rate1 is progressive, < is regressive.
 */
struct spring_dual {
	double rate1_n_per_m;
	double rate2_n_per_m;
	double knee_m;
	double preload_m;
};

/*
 * Progressive coil as a table of shock force over coil compression from free length:
 * defl_m[0] must be 0 with force_n[0] = 0, defl_m strictly increasing, force_n
 * non-decreasing; linear between points, the last segment extended beyond the table.
 * preload_m is the coil compression at top-out, as for the linear coil.
 */
struct spring_table {
	uint32_t n; /* points used, 2..SPRING_TABLE_MAX */
	double defl_m[SPRING_TABLE_MAX];
	double force_n[SPRING_TABLE_MAX];
	double preload_m;
};

/*
 * Air spring: one positive chamber of volume volume_m3 at top-out, filled to gauge pressure
 * pressure_pa (what a shock pump reads), piston area area_m2, outside pressure atmos_pa on the
 * other side of the piston. Compressing by stroke s gives V = volume_m3 - area_m2 x s and
 * p_abs = p0_abs x (volume_m3 / V)^polytropic_n; shock force = (p_abs - atmos_pa) x area_m2.
 * polytropic_n = 1 is Boyle's law (slow, isothermal); 1.4 is adiabatic air. The chamber must
 * keep a positive volume over the whole stroke (spring_model_check verifies this).
 */
struct spring_air {
	double pressure_pa;
	double volume_m3;
	double area_m2;
	double polytropic_n;
	double atmos_pa;
};

/*
 * Hydro-pneumatic series spring (seed 001): a coil (coil_rate, compressed coil_preload_m at
 * top-out) in series with a gas spring of rate gas_rate whose hydraulic preload hyd_preload_n
 * is higher than the coil's preload force. While the shock force is below hyd_preload_n only
 * the coil deflects (rate coil_rate); above it both do, at the series rate
 * coil_rate x gas_rate / (coil_rate + gas_rate): a regressive curve with its knee at
 * stroke (hyd_preload_n - coil_rate x coil_preload_m) / coil_rate. Oil-circuit friction
 * (hysteresis) is not modelled here.
 */
struct spring_hydro {
	double coil_rate_n_per_m;
	double coil_preload_m;
	double gas_rate_n_per_m;
	double hyd_preload_n;
};

/*
 * Leverage ratio, constant or tabulated over wheel travel (travel_m[0] must be 0, strictly
 * increasing, ratios > 0, linear between points and held flat beyond the last point).
 */
struct spring_leverage {
	enum spring_lr_kind kind;
	double ratio; /* SPRING_LR_CONST */
	uint32_t n;   /* SPRING_LR_TABLE: points used, 2..SPRING_TABLE_MAX */
	double travel_m[SPRING_TABLE_MAX];
	double ratio_tab[SPRING_TABLE_MAX];
};

/*
 * One axle's spring and linkage. Only the member named by kind is read. wheel_travel_m is
 * the full wheel travel (top-out to bottom-out); the functions below evaluate beyond it
 * (the curve is extended) but spring_model_check bounds the models over it.
 */
struct spring_model {
	enum spring_kind kind;
	struct spring_coil coil;
	struct spring_dual dual;
	struct spring_table table;
	struct spring_air air;
	struct spring_hydro hydro;
	struct spring_leverage lr;
	double wheel_travel_m;
};

/*
 * Validate every field the kind and leverage use: finite, in range, tables ordered, the air
 * chamber never reaching zero volume, the hydraulic preload not below the coil preload force.
 * Returns 0, or -EINVAL with a NUL-terminated message in msg (if msg_len > 0) naming the field
 * and the value found, e.g. "coil.rate_n_per_m: -5 must be > 0". The evaluation functions below
 * assume a model that passed this check.
 */
int spring_model_check(const struct spring_model *m, char *msg, size_t msg_len);

/*
 * Wheel force in N (upwards on the wheel, the spring's share of the load it carries) at
 * wheel_travel_m. Travel below 0 is held at 0 (the top-out stop carries the rest), so the
 * force there is the preload force seen at the wheel.
 */
double spring_force_n(const struct spring_model *m, double wheel_travel_m);

/*
 * Wheel rate in N/m (dF_wheel / d wheel travel) at wheel_travel_m, including the term from a
 * varying leverage ratio. At a knee or table point the rate of the segment above is returned.
 * Below 0 travel, the rate at 0.
 */
double spring_rate_n_per_m(const struct spring_model *m, double wheel_travel_m);

/*
 * Energy in J stored by compressing from top-out to wheel_travel_m: the work done on the
 * spring over that travel (energy already stored by preload at top-out is not counted).
 * 0 for travel <= 0.
 */
double spring_energy_j(const struct spring_model *m, double wheel_travel_m);

/* Shock stroke in m at wheel_travel_m (integral of 1/LR); travel below 0 is held at 0. */
double spring_stroke_m(const struct spring_model *m, double wheel_travel_m);

/* Leverage ratio (wheel travel per shock stroke) at wheel_travel_m. */
double spring_leverage_ratio(const struct spring_model *m, double wheel_travel_m);

/*
 * Inverse of spring_force_n: the wheel travel in m, within [0, wheel_travel_m], at which the
 * wheel force equals wheel_force_n (static equilibrium under that load). Returns 0 when the
 * force does not exceed the top-out force, wheel_travel_m when it exceeds the force at full
 * travel (bottomed). Bisection to 0.1 um; assumes the force rises with travel.
 */
double spring_travel_at_force_m(const struct spring_model *m, double wheel_force_n);

/*
 * The adjuster of a model, in SI: the mechanical preload in m (coil, dual-rate, table), the
 * gauge pressure in Pa (air) or the hydraulic preload in N (hydro). Raising it raises the
 * force at every travel.
 */
enum spring_adj_unit {
	SPRING_ADJ_PRELOAD_M = 1,
	SPRING_ADJ_PRESSURE_PA = 2,
	SPRING_ADJ_HYD_PRELOAD_N = 3,
};
enum spring_adj_unit spring_adjuster_unit(const struct spring_model *m);
double spring_adjuster_get(const struct spring_model *m);
void spring_adjuster_set(struct spring_model *m, double value);

/*
 * The rate a spring is sold by, in N/m at the shock: coil rate, first rate of a dual-rate,
 * first segment of a table, the coil of a hydro-pneumatic spring, and for air the rate at
 * top-out.
 */
double spring_nominal_rate_n_per_m(const struct spring_model *m);

/*
 * Swap the spring for one factor times as stiff, keeping the preload: scales the coil
 * rate(s), the table forces, or the hydro coil rate. Returns 0, or -EINVAL for an air
 * spring (it has no rate to swap) or a factor that is not finite and > 0.
 */
int spring_rates_scale(struct spring_model *m, double factor);

/* Closed-form helpers (docs/physics.md). All return NaN-free results for valid inputs. */

/* k_wheel = k_spring / LR^2. */
double spring_wheel_rate_n_per_m(double spring_rate_n_per_m, double leverage_ratio);

/* f_n = sqrt(k / m) / (2 pi), Hz. */
double spring_natural_freq_hz(double rate_n_per_m, double mass_kg);

/* Static deflection that gives ride frequency f: x = g / (2 pi f)^2, m. */
double spring_static_deflection_m(double freq_hz);

/* 1/k = 1/k1 + 1/k2. */
double spring_series_rate_n_per_m(double k1_n_per_m, double k2_n_per_m);

/* k = k1 + k2. */
double spring_parallel_rate_n_per_m(double k1_n_per_m, double k2_n_per_m);

/* Coil rate from geometry: k = G d^4 / (8 D^3 n); G in Pa, wire and mean coil diameter in m. */
double spring_coil_rate_n_per_m(double shear_modulus_pa, double wire_d_m, double coil_d_m,
				double active_coils);

/* zeta = c / (2 sqrt(k m)). */
double spring_damping_ratio(double damping_n_s_per_m, double rate_n_per_m, double mass_kg);

/* Step-response overshoot fraction exp(-pi zeta / sqrt(1 - zeta^2)); 0 for zeta >= 1. */
double spring_step_overshoot(double zeta);

#endif /* SUSPD_SPRING_H */
