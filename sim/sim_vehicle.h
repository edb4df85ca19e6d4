/* SPDX-License-Identifier: MIT */
/*
 * The simulated vehicle: a rigid sprung body with heave and pitch on two axles, each with an
 * unsprung mass, a spring (adv/spring.h model, seen through its leverage), the semi-active
 * damper of sim_damper, stiff bump and top-out stops, and a tyre that is a unilateral
 * spring-damper (it pulls never, so lift-off is real). With pitch_inertia_kgm2 = 0 the inertia
 * is m a b, for which the two axles decouple exactly into two quarter-cars with sprung shares
 * m b / L and m a / L. An axle with unsprung_mass_kg = 0 has a rigid wheel that follows the
 * road (no tyre): the 1-DOF case of the closed-form formulas.
 *
 * Coordinates: z (CG heave) and z_u (wheels) up positive from the geometry where the
 * suspension is at top-out and the tyres just touch a road of height 0; theta nose-up
 * positive. Wheel travel s = z_u - z_axle is positive in compression; tyre deflection
 * d = road - z_u. Braking (accel_m_per_s2 < 0) pitches the body through the moment
 * m_total a_x h_cg about the CG (no anti-dive geometry).
 *
 * Integration: classical RK4 at a fixed step (100 us by default), ample for the stiffest
 * element (bump-stop on the lightest wheel, about 100 Hz). The damper's actuator lag is
 * advanced exactly once per step. Energy dissipated by dampers, tyres and stops is integrated
 * alongside, so mechanical energy + dissipation + road work is checkable.
 *
 * Owns the state in the caller's struct; allocation-free; the parameter-file reader does I/O
 * only in sim_vehicle_params_load.
 */
#ifndef SUSPD_SIM_VEHICLE_H
#define SUSPD_SIM_VEHICLE_H

#include <stdbool.h>
#include <stddef.h>

#include "adv/spring.h"
#include "sim/sim_damper.h"
#include "sim/sim_kv.h"
#include "sim/sim_road.h"

#define SIM_G		 9.80665
#define SIM_AXLES	 2
#define SIM_FRONT	 0
#define SIM_REAR	 1
#define SIM_VEHICLE_DT_S 1e-4

struct sim_axle_params {
	double unsprung_mass_kg;	  /* 0 = rigid wheel on the road */
	struct spring_model spring;	  /* kind, leverage, wheel_travel_m = full travel */
	double bumpstop_rate_n_per_m;	  /* beyond full travel, at the wheel */
	double bumpstop_damping_ns_per_m; /* while in the bump-stop and compressing */
	double topout_rate_n_per_m;	  /* below 0 travel */
	double tyre_rate_n_per_m;
	double tyre_damping_ns_per_m;
	double tyre_contact_m; /* road averaged over this length (enveloping); 0 = point */
	struct sim_damper_params damper; /* at the shock shaft */
};

struct sim_vehicle_params {
	char name[32];
	double sprung_mass_kg;
	double pitch_inertia_kgm2; /* about the sprung CG; 0 = m a b (decoupled axles) */
	double wheelbase_m;
	double cg_height_m;	/* above the road, for braking load transfer */
	double rear_load_share; /* static share of total weight on the rear tyre, (0, 1) */
	double rider_point_m;	/* rider contact (deck / saddle) behind the front axle */
	struct sim_axle_params axle[SIM_AXLES];
};

/* Defaults: an e-scooter with an 80 kg rider (see docs/simulator.md for every value). */
void sim_vehicle_params_escooter(struct sim_vehicle_params *p);

/* The naked motorcycle of seed 001 (Table 1), with the assumptions docs/simulator.md names. */
void sim_vehicle_params_naked(struct sim_vehicle_params *p);

/* Range and consistency checks. Returns 0 or -EINVAL with err->msg naming the field. */
int sim_vehicle_params_check(const struct sim_vehicle_params *p, struct sim_err *err);

/*
 * Apply "key = value" settings from text on top of *p (start from a builtin with
 * "base = escooter" or "base = naked" on the first setting line, or from whatever *p holds).
 * Keys are listed in docs/simulator.md; unknown keys and out-of-range values are errors.
 * Returns 0, or -EINVAL with err filled (line, message); *p is untouched on failure.
 */
int sim_vehicle_params_parse(const char *text, struct sim_vehicle_params *p, struct sim_err *err);

/*
 * Load "escooter" or "naked" (builtins) or a parameter file path. Returns 0, -errno reading
 * the file (err->line 0), or -EINVAL from parsing/checking.
 */
int sim_vehicle_params_load(const char *name_or_path, struct sim_vehicle_params *p,
			    struct sim_err *err);

/* Integrated state. */
struct sim_vehicle_state {
	double z_m, theta_rad, zu_m[SIM_AXLES];
	double vz_m_per_s, vtheta_rad_per_s, vu_m_per_s[SIM_AXLES];
	double e_diss_j; /* energy dissipated since init */
	double e_road_j; /* work done on the vehicle by the road and the pitch moment */
};

/* Everything observable after a step (evaluated at the new state). */
struct sim_vehicle_obs {
	double travel_m[SIM_AXLES]; /* wheel travel, compression positive */
	double travel_vel_m_per_s[SIM_AXLES];
	double stroke_m[SIM_AXLES];	  /* shock stroke (what a shock-side sensor reads) */
	double tyre_force_n[SIM_AXLES];	  /* >= 0 */
	double susp_force_n[SIM_AXLES];	  /* spring + damper + stops, at the wheel */
	double damper_force_n[SIM_AXLES]; /* at the wheel */
	double road_z_m[SIM_AXLES];
	double road_vel_m_per_s[SIM_AXLES];  /* vertical velocity of the road under the wheel */
	double axle_acc_m_per_s2[SIM_AXLES]; /* body vertical acceleration above each axle */
	double axle_vel_m_per_s[SIM_AXLES];
	double rider_acc_m_per_s2; /* vertical, at rider_point_m, gravity excluded */
	double rider_vel_m_per_s;
	double cg_acc_m_per_s2;
	bool in_contact[SIM_AXLES];
	bool bumpstop[SIM_AXLES]; /* beyond full travel */
};

struct sim_vehicle {
	struct sim_vehicle_params p;
	double a_m, b_m;		   /* CG to front and to rear axle */
	double inertia_kgm2;		   /* effective pitch inertia */
	double static_load_n[SIM_AXLES];   /* sprung load on each suspension */
	double static_tyre_n[SIM_AXLES];   /* static tyre force */
	double static_travel_m[SIM_AXLES]; /* true sag (wheel travel at rest) */
	struct sim_damper damper[SIM_AXLES];
	struct sim_vehicle_state st;
	struct sim_vehicle_obs obs;
	double x_m; /* front axle position along the road */
	double t_s;
	double speed_m_per_s;
	double accel_m_per_s2;
};

/*
 * Initialise at static equilibrium on road r at front-axle position x_m, damper settings
 * *set (both axles) and oil at temp_c. Returns 0 or -EINVAL (params fail the check).
 */
int sim_vehicle_init(struct sim_vehicle *v, const struct sim_vehicle_params *p,
		     const struct sim_road *r, double x_m,
		     const struct sim_damper_setting set[SIM_AXLES], double temp_c);

/*
 * Advance by dt_s at forward speed speed_m_per_s (held over the step) and longitudinal
 * acceleration accel_m_per_s2 (braking < 0); updates st, obs, x_m and t_s.
 */
void sim_vehicle_step(struct sim_vehicle *v, const struct sim_road *r, double dt_s,
		      double speed_m_per_s, double accel_m_per_s2);

/*
 * Mechanical energy in J of state st: kinetic + gravity (from the zero of the coordinates)
 * + springs, stops and tyres.
 */
double sim_vehicle_energy_j(const struct sim_vehicle *v, const struct sim_vehicle_state *st,
			    const struct sim_road *r);

/* Total mass (sprung + unsprung), kg. */
double sim_vehicle_total_mass_kg(const struct sim_vehicle_params *p);

/*
 * The steady deceleration at which the braking load transfer m a h / wheelbase takes the
 * whole static rear tyre load: g x rear_load_share x wheelbase_m / cg_height_m, m/s^2
 * (INFINITY with the CG on the road). Beyond it the rear wheel lifts and the vehicle pitches
 * over the front wheel, which the model's small pitch angles do not cover.
 */
double sim_vehicle_lift_decel_m_per_s2(const struct sim_vehicle_params *p);

#endif /* SUSPD_SIM_VEHICLE_H */
