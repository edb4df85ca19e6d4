/* SPDX-License-Identifier: MIT */
/*
 * ctl_preview: the rear wheel's preview of the road (issue 13 item 3). The front axle's quarter
 * car is inverted at every front stroke sample into an estimate of the road height under the
 * front tyre (body height from the integrated body velocity, plus the travel, plus the tyre's
 * deflection from the wheel's and the suspension's forces), recorded by distance ridden; the
 * rear wheel meets the same road a wheelbase later, so its law can be told the travel velocity
 * the valve will meet after its lag.
 * Pure: no I/O, no clock, no logging, no allocation; the record lives in the caller's state.
 */
#ifndef SUSPD_CTL_PREVIEW_H
#define SUSPD_CTL_PREVIEW_H

#include <stdbool.h>
#include <stdint.h>

#define CTL_PREVIEW_BINS 512

/* The front quarter car as the inversion uses it (SI). */
struct ctl_preview_plant {
	double tyre_n_per_m;  /* 0: the wheel is taken to follow the road */
	double wheel_n_per_m; /* suspension rate at the wheel */
	double unsprung_kg;
	double static_tyre_n; /* the tyre's static load; 0: unknown (no lift-off) */
	double wheelbase_m;   /* > 0 */
};

struct ctl_preview {
	struct ctl_preview_plant pl;
	double bin_m; /* distance per bin */
	float zr_m[CTL_PREVIEW_BINS];
	int64_t first_bin, last_bin; /* the continuous record: absolute bins, first..last */
	bool have;		     /* a record exists (first_bin..last_bin valid) */
	/* the inversion's state */
	bool have_sample;
	uint64_t last_us;
	double zb_m;	      /* front body height, leaky integral of its velocity */
	double travel_mean_m; /* slow mean of the front travel (its static part) */
	double wheel_vel_m_s; /* last travel velocity, for the travel acceleration */
	double zr_last_m;     /* last road height recorded */
	double origin_m;      /* added to every distance given (ctl_preview_rebase) */
};

/* Set up p for plant pl (wheelbase_m > 0); the record is empty. */
void ctl_preview_init(struct ctl_preview *p, const struct ctl_preview_plant *pl);

/* Forget the record (a gap in the front stroke or the speed, a reversal). */
void ctl_preview_reset(struct ctl_preview *p);

/* The distances given from now on are delta_m short of the record's (a reload's new core counts
 * its distance from 0 again). */
void ctl_preview_rebase(struct ctl_preview *p, double delta_m);

/*
 * One front stroke sample at t_us: the front travel travel_m (compression positive) and its
 * velocity v_rel_m_s, the front body velocity v_body_m_s and acceleration a_body_m_s2 (up
 * positive, bias removed), the damping acting c_ns_m (wheel-referred) and the distance ridden
 * at t_us, dist_m. A sample further than half the record past the last, or before it,
 * restarts the record.
 * A tyre pulls on nothing: where the forces give a tyre load below zero (static_tyre_n plus the
 * dynamic part) the front wheel is off the road (over a crest, into a pothole), the road there
 * is somewhere below, and the estimate is the path of the unloaded tyre's lowest point instead:
 * what the rear wheel, a wheelbase later, is likely to do too.
 */
void ctl_preview_push(struct ctl_preview *p, double travel_m, double v_rel_m_s, double v_body_m_s,
		      double a_body_m_s2, double c_ns_m, double dist_m, uint64_t t_us);

/*
 * The road's mean vertical velocity under the rear tyre between lead_s and lead_s + window_s
 * from now, at distance dist_m (the front's; the rear is a wheelbase behind) and speed_m_s:
 * *ret_m_s, up positive. Returns false (and leaves it) when the record does not cover that
 * stretch.
 */
bool ctl_preview_road_vel(const struct ctl_preview *p, double dist_m, double speed_m_s,
			  double lead_s, double window_s, double *ret_m_s);

/*
 * How far the road under the rear tyre rises (*ret_rise_m) and falls (*ret_drop_m), both >= 0,
 * from where it is now to anywhere within the next span_s (or up to the front wheel, when that
 * is nearer), at distance dist_m and speed_m_s. Returns false (and leaves them) when the record
 * does not reach back to the rear wheel.
 */
bool ctl_preview_span(const struct ctl_preview *p, double dist_m, double speed_m_s, double span_s,
		      double *ret_rise_m, double *ret_drop_m);

#endif /* SUSPD_CTL_PREVIEW_H */
