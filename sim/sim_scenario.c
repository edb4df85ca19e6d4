/* SPDX-License-Identifier: MIT */
/*
 * Scenario files: parsing, the speed profile with braking events, and road set-up. I/O only
 * in sim_scenario_load (through sim_kv_read_file); never logs.
 */
#include "sim/sim_scenario.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define KPH 3.6

void sim_scenario_init(struct sim_scenario *sc)
{
	memset(sc, 0, sizeof(*sc));
	snprintf(sc->vehicle, sizeof(sc->vehicle), "escooter");
	sc->seed = 1;
	sc->length_m = 100.0;
	sc->temp_c = 20.0;
	sc->n_speed = 1;
	sc->speed[0].at_m = 0.0;
	sc->speed[0].speed_m_per_s = 20.0 / KPH;
	sim_road_init(&sc->road);
}

/* Speed of the profile pts[0..n) at x (v^2 linear between points). */
static double profile_speed(const struct sim_speed_point *pts, size_t n, double x,
			    double *ret_accel)
{
	if (ret_accel)
		*ret_accel = 0.0;
	if (n == 0)
		return 0.0;
	if (x <= pts[0].at_m)
		return pts[0].speed_m_per_s;
	for (size_t i = 0; i + 1 < n; i++) {
		double x0 = pts[i].at_m, x1 = pts[i + 1].at_m;
		double v0 = pts[i].speed_m_per_s, v1 = pts[i + 1].speed_m_per_s, a, v2;

		if (x >= x1)
			continue;
		if (x1 <= x0)
			return v1;
		a = (v1 * v1 - v0 * v0) / (2.0 * (x1 - x0));
		if (ret_accel)
			*ret_accel = a;
		v2 = v0 * v0 + 2.0 * a * (x - x0);
		return v2 > 0.0 ? sqrt(v2) : 0.0;
	}
	return pts[n - 1].speed_m_per_s;
}

double sim_scenario_speed_at(const struct sim_scenario *sc, double x_m, double *ret_accel)
{
	return profile_speed(sc->speed, sc->n_speed, x_m, ret_accel);
}

static int cmp_point(const void *a, const void *b)
{
	const struct sim_speed_point *p = a, *q = b;

	return (p->at_m > q->at_m) - (p->at_m < q->at_m);
}

/* Merge the braking events into the speed points (both in sc); points are sorted. */
static int merge_brakes(struct sim_scenario *sc, int lineno, struct sim_err *err)
{
	qsort(sc->speed, sc->n_speed, sizeof(sc->speed[0]), cmp_point);
	for (size_t b = 0; b < sc->n_brake; b++) {
		const struct sim_brake_event *e = &sc->brake[b];
		double v0 = profile_speed(sc->speed, sc->n_speed, e->start_m, NULL);
		double end, after;
		size_t k = 0;

		if (e->to_m_per_s >= v0)
			return sim_kv_fail(err, lineno,
					   "brake at %g m: target speed is not below "
					   "the %g km/h there",
					   e->start_m, v0 * KPH);
		end = e->start_m +
		      (v0 * v0 - e->to_m_per_s * e->to_m_per_s) / (2.0 * e->decel_m_per_s2);
		after = e->to_m_per_s;
		/*
		 * Drop the points the braking covers; the speed stays down after it until a later
		 * explicit point ramps it up again.
		 */
		for (size_t i = 0; i < sc->n_speed; i++)
			if (sc->speed[i].at_m < e->start_m || sc->speed[i].at_m > end)
				sc->speed[k++] = sc->speed[i];
		sc->n_speed = k;
		if (sc->n_speed + 2 > SIM_SCENARIO_SPEED_MAX)
			return sim_kv_fail(err, lineno, "too many speed points with braking");
		sc->speed[sc->n_speed++] = (struct sim_speed_point){ e->start_m, v0 };
		sc->speed[sc->n_speed++] = (struct sim_speed_point){ end, after };
		qsort(sc->speed, sc->n_speed, sizeof(sc->speed[0]), cmp_point);
	}
	return 0;
}

static int parse_road(struct sim_scenario *sc, const struct sim_kv_line *l, struct sim_err *err)
{
	struct sim_road_seg s = { 0 };
	const char *kind = l->n > 1 ? l->tok[1] : "";
	int ln = l->lineno, rc;
	double v = 0.0;

	s.length_m = SIM_ROAD_FEATURE_M;
	if (strcmp(kind, "iso") == 0) {
		if (l->n != 5 && l->n != 6)
			return sim_kv_fail(err, ln,
					   "usage: road iso <A-H> <start_m> <length_m> "
					   "[seed]");
		s.kind = SIM_ROAD_ISO;
		s.cls = strlen(l->tok[2]) == 1 ? sim_road_class_parse(l->tok[2][0]) : -1;
		if (s.cls < 0)
			return sim_kv_fail(err, ln, "road class '%s' is not A-H", l->tok[2]);
		if ((rc = sim_kv_parse_double(l->tok[3], 0, 1e6, "start_m", ln, err, &s.start_m)) ||
		    (rc = sim_kv_parse_double(l->tok[4], 1, 1e5, "length_m", ln, err, &s.length_m)))
			return rc;
		s.seed = sc->seed + sc->road.n;
		if (l->n == 6) {
			rc = sim_kv_parse_double(l->tok[5], 0, 1e15, "seed", ln, err, &v);
			if (rc)
				return rc;
			s.seed = (uint64_t)v;
		}
	} else if (strcmp(kind, "bump") == 0 || strcmp(kind, "pothole") == 0) {
		if (l->n != 4 && l->n != 5)
			return sim_kv_fail(err, ln,
					   "usage: road %s <start_m> <height_m> [length_m]", kind);
		s.kind = kind[0] == 'b' ? SIM_ROAD_BUMP : SIM_ROAD_POTHOLE;
		if ((rc = sim_kv_parse_double(l->tok[2], 0, 1e6, "start_m", ln, err, &s.start_m)) ||
		    (rc = sim_kv_parse_double(l->tok[3], 0.001, 0.5, "height_m", ln, err,
					      &s.height_m)))
			return rc;
		if (l->n == 5) {
			rc = sim_kv_parse_double(l->tok[4], 0.05, 100, "length_m", ln, err,
						 &s.length_m);
			if (rc)
				return rc;
		}
	} else if (strcmp(kind, "curb_drop") == 0) {
		if (l->n != 4)
			return sim_kv_fail(err, ln, "usage: road curb_drop <start_m> <height_m>");
		s.kind = SIM_ROAD_CURB_DROP;
		s.length_m = 0.0;
		if ((rc = sim_kv_parse_double(l->tok[2], 0, 1e6, "start_m", ln, err, &s.start_m)) ||
		    (rc = sim_kv_parse_double(l->tok[3], 0.001, 0.5, "height_m", ln, err,
					      &s.height_m)))
			return rc;
	} else {
		return sim_kv_fail(err, ln, "road kind '%s' is not iso, bump, pothole or curb_drop",
				   kind);
	}
	rc = sim_road_add(&sc->road, &s);
	if (rc == -ENOSPC)
		return sim_kv_fail(err, ln, "more than %d road segments", SIM_ROAD_SEG_MAX);
	if (rc < 0)
		return sim_kv_fail(err, ln, "invalid road segment");
	return 0;
}

static int parse_dropout(struct sim_scenario *sc, const struct sim_kv_line *l, struct sim_err *err)
{
	static const struct {
		const char *name;
		uint32_t mask;
	} sensors[] = {
		{ "stroke_front", SIM_DROP_STROKE_F },
		{ "stroke_rear", SIM_DROP_STROKE_R },
		{ "speed", SIM_DROP_SPEED },
		{ "accel", SIM_DROP_ACCEL },
		{ "temp", SIM_DROP_TEMP },
		{ "brake", SIM_DROP_BRAKE },
	};
	struct sim_dropout d = { 0 };
	double len;
	int rc;

	if (l->n != 4)
		return sim_kv_fail(err, l->lineno, "usage: dropout <sensor> <start_m> <length_m>");
	for (size_t i = 0; i < sizeof(sensors) / sizeof(sensors[0]); i++)
		if (strcmp(l->tok[1], sensors[i].name) == 0)
			d.mask = sensors[i].mask;
	if (!d.mask)
		return sim_kv_fail(err, l->lineno,
				   "dropout: '%s' is not stroke_front, stroke_rear, speed, accel, "
				   "temp or brake",
				   l->tok[1]);
	if (sc->n_drop == SIM_SCENARIO_DROP_MAX)
		return sim_kv_fail(err, l->lineno, "more than %d dropouts", SIM_SCENARIO_DROP_MAX);
	if ((rc = sim_kv_parse_double(l->tok[2], 0, 1e6, "start_m", l->lineno, err, &d.start_m)) ||
	    (rc = sim_kv_parse_double(l->tok[3], 0.01, 1e6, "length_m", l->lineno, err, &len)))
		return rc;
	d.end_m = d.start_m + len;
	sc->drop[sc->n_drop++] = d;
	return 0;
}

uint32_t sim_scenario_dropped(const struct sim_scenario *sc, double x_m)
{
	uint32_t mask = 0;

	for (size_t i = 0; i < sc->n_drop; i++)
		if (x_m >= sc->drop[i].start_m && x_m < sc->drop[i].end_m)
			mask |= sc->drop[i].mask;
	return mask;
}

static int parse_setting(struct sim_scenario *sc, const struct sim_kv_line *l, const char *dir,
			 struct sim_err *err)
{
	const char *k = l->tok[0], *val = l->tok[2];
	int ln = l->lineno, rc;
	double v;

	if (strcmp(k, "vehicle") == 0) {
		int n;

		if (val[0] == '/' || !dir || !strchr(val, '/'))
			n = snprintf(sc->vehicle, sizeof(sc->vehicle), "%s", val);
		else
			n = snprintf(sc->vehicle, sizeof(sc->vehicle), "%s/%s", dir, val);
		if (n < 0 || (size_t)n >= sizeof(sc->vehicle))
			return sim_kv_fail(err, ln, "vehicle path too long");
		return 0;
	}
	if (strcmp(k, "seed") == 0) {
		rc = sim_kv_parse_double(val, 0, 1e15, k, ln, err, &v);
		if (rc == 0)
			sc->seed = (uint64_t)v;
		return rc;
	}
	if (strcmp(k, "length_m") == 0)
		return sim_kv_parse_double(val, 1, 1e5, k, ln, err, &sc->length_m);
	if (strcmp(k, "temperature_c") == 0)
		return sim_kv_parse_double(val, -40, 150, k, ln, err, &sc->temp_c);
	return sim_kv_fail(err, ln, "unknown key '%s'", k);
}

int sim_scenario_parse(const char *text, const char *dir, struct sim_scenario *sc,
		       struct sim_err *err)
{
	struct sim_kv_iter it;
	struct sim_kv_line l;
	bool have_speed = false;
	int rc, last = 0;

	sim_scenario_init(sc);
	sim_kv_iter_init(&it, text);
	while ((rc = sim_kv_next(&it, &l, err)) > 0) {
		const char *w = l.tok[0];
		double a, b, c;

		last = l.lineno;
		if (sim_kv_is_setting(&l)) {
			rc = parse_setting(sc, &l, dir, err);
		} else if (strcmp(w, "speed") == 0) {
			if (l.n != 3)
				return sim_kv_fail(err, l.lineno, "usage: speed <at_m> <kph>");
			if (!have_speed)
				sc->n_speed = 0;
			have_speed = true;
			if (sc->n_speed == SIM_SCENARIO_SPEED_MAX)
				return sim_kv_fail(err, l.lineno, "too many speed points");
			rc = sim_kv_parse_double(l.tok[1], 0, 1e6, "at_m", l.lineno, err, &a);
			if (!rc)
				rc = sim_kv_parse_double(l.tok[2], 1, 200, "kph", l.lineno, err,
							 &b);
			if (!rc)
				sc->speed[sc->n_speed++] = (struct sim_speed_point){ a, b / KPH };
		} else if (strcmp(w, "brake") == 0) {
			if (l.n != 4)
				return sim_kv_fail(
					err, l.lineno,
					"usage: brake <start_m> <decel_m_per_s2> <to_kph>");
			if (sc->n_brake == SIM_SCENARIO_BRAKE_MAX)
				return sim_kv_fail(err, l.lineno, "too many braking events");
			rc = sim_kv_parse_double(l.tok[1], 0, 1e6, "start_m", l.lineno, err, &a);
			if (!rc)
				rc = sim_kv_parse_double(l.tok[2], 0.1, 15, "decel_m_per_s2",
							 l.lineno, err, &b);
			if (!rc)
				rc = sim_kv_parse_double(l.tok[3], 0, 200, "to_kph", l.lineno, err,
							 &c);
			if (!rc)
				sc->brake[sc->n_brake++] =
					(struct sim_brake_event){ a, b, c / KPH };
		} else if (strcmp(w, "dropout") == 0) {
			rc = parse_dropout(sc, &l, err);
		} else if (strcmp(w, "road") == 0) {
			rc = parse_road(sc, &l, err);
		} else {
			rc = sim_kv_fail(err, l.lineno, "unknown statement '%s'", w);
		}
		if (rc < 0)
			return rc;
	}
	if (rc < 0)
		return rc;
	return merge_brakes(sc, last, err);
}

int sim_scenario_load(const char *path, struct sim_scenario *sc, struct sim_err *err)
{
	char dir[256], *text, *slash;
	int rc;

	rc = sim_kv_read_file(path, &text);
	if (rc < 0) {
		sim_kv_fail(err, 0, "%s", strerror(-rc));
		return rc;
	}
	snprintf(dir, sizeof(dir), "%s", path);
	slash = strrchr(dir, '/');
	if (slash)
		*slash = '\0';
	else
		snprintf(dir, sizeof(dir), ".");
	rc = sim_scenario_parse(text, dir, sc, err);
	free(text);
	return rc;
}

int sim_scenario_set_speed(struct sim_scenario *sc, double kph)
{
	struct sim_err err;

	if (!(kph >= 1.0 && kph <= 200.0))
		return -EINVAL;
	sc->n_speed = 1;
	sc->speed[0] = (struct sim_speed_point){ 0.0, kph / KPH };
	return merge_brakes(sc, 0, &err);
}

void sim_scenario_set_class(struct sim_scenario *sc, int cls)
{
	for (size_t i = 0; i < sc->road.n; i++) {
		struct sim_road_seg *s = &sc->road.seg[i];

		if (s->kind != SIM_ROAD_ISO)
			continue;
		sim_road_profile_free(&s->prof);
		s->cls = cls;
	}
}

int sim_scenario_build(struct sim_scenario *sc)
{
	return sim_road_build(&sc->road);
}

void sim_scenario_free(struct sim_scenario *sc)
{
	sim_road_free(&sc->road);
}
