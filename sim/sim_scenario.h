/* SPDX-License-Identifier: MIT */
/*
 * A ride scenario: the vehicle, a speed profile over distance, braking events, the road
 * segments, the oil temperature and the seed. Read from a small text file (one statement per
 * line, '#' comments):
 *
 *   vehicle = escooter            builtin (escooter, naked) or a file, relative to this one
 *   seed = 7                      seeds the random roads (segment i gets seed + i)
 *   length_m = 200                distance ridden
 *   temperature_c = 25            oil temperature
 *   speed <at_m> <kph>            speed profile point; v^2 is linear between points
 *   brake <start_m> <decel_m_per_s2> <to_kph>   a braking event at constant deceleration
 *   road iso <A-H> <start_m> <length_m> [seed]
 *   road bump <start_m> <height_m> [length_m]   5th-degree bump, 0.6 m long by default
 *   road pothole <start_m> <depth_m> [length_m] *   road curb_drop <start_m> <height_m>
 *   dropout <sensor> <start_m> <length_m>       stroke_front, stroke_rear, speed, accel, temp
 *                                               or brake stops sending over that distance
 *
 * The speed is held before the first point and after the last; a run ends at length_m or when
 * the speed falls below 0.05 m/s. Owns the road profiles once built (sim_scenario_free).
 */
#ifndef SUSPD_SIM_SCENARIO_H
#define SUSPD_SIM_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "sim/sim_kv.h"
#include "sim/sim_road.h"

#define SIM_SCENARIO_SPEED_MAX 64
#define SIM_SCENARIO_BRAKE_MAX 16
#define SIM_SCENARIO_DROP_MAX  8

/* Sensor dropouts (a bit per sensor; the frames or samples of that sensor are not sent). */
#define SIM_DROP_STROKE_F (1u << 0)
#define SIM_DROP_STROKE_R (1u << 1)
#define SIM_DROP_SPEED	  (1u << 2)
#define SIM_DROP_ACCEL	  (1u << 3)
#define SIM_DROP_TEMP	  (1u << 4)
#define SIM_DROP_BRAKE	  (1u << 5)

struct sim_dropout {
	uint32_t mask;
	double start_m, end_m;
};

struct sim_speed_point {
	double at_m;
	double speed_m_per_s;
};

struct sim_brake_event {
	double start_m, decel_m_per_s2, to_m_per_s;
};

struct sim_scenario {
	char vehicle[256];
	uint64_t seed;
	double length_m;
	double temp_c;
	size_t n_speed; /* the profile with braking events already merged, sorted by at_m */
	struct sim_speed_point speed[SIM_SCENARIO_SPEED_MAX];
	size_t n_brake;
	struct sim_brake_event brake[SIM_SCENARIO_BRAKE_MAX];
	size_t n_drop;
	struct sim_dropout drop[SIM_SCENARIO_DROP_MAX];
	struct sim_road road;
};

/* Empty scenario: escooter, seed 1, 100 m, 20 deg C, 20 km/h, flat road. */
void sim_scenario_init(struct sim_scenario *sc);

/*
 * Parse text (dir = directory for a relative vehicle path, may be NULL) into *sc, which is
 * initialised first. Road profiles are not built. Returns 0 or -EINVAL with err filled.
 */
int sim_scenario_parse(const char *text, const char *dir, struct sim_scenario *sc,
		       struct sim_err *err);

/* Read and parse a file. Returns 0, -errno (err->line 0) or -EINVAL. */
int sim_scenario_load(const char *path, struct sim_scenario *sc, struct sim_err *err);

/* Replace the speed profile by a constant speed (braking events are kept). */
int sim_scenario_set_speed(struct sim_scenario *sc, double kph);

/* Give every random segment class cls (0..7). Profiles must be (re)built after. */
void sim_scenario_set_class(struct sim_scenario *sc, int cls);

/* Speed in m/s and longitudinal acceleration in m/s^2 (ret_accel may be NULL) at x_m. */
double sim_scenario_speed_at(const struct sim_scenario *sc, double x_m, double *ret_accel);

/* SIM_DROP_* bits of the sensors silent at x_m. */
uint32_t sim_scenario_dropped(const struct sim_scenario *sc, double x_m);

/* Build the road profiles (sim_road_build). Returns 0 or -ENOMEM / -EINVAL. */
int sim_scenario_build(struct sim_scenario *sc);

void sim_scenario_free(struct sim_scenario *sc);

#endif /* SUSPD_SIM_SCENARIO_H */
