/* SPDX-License-Identifier: MIT */
/*
 * Ride diagnostics: the symptom table of docs/physics.md as rules on measured stroke data.
 *
 * Owns: per-axle travel and compression/rebound velocity histograms, travel used (maximum and
 * any percentile), bottom-out and top-out events and their rate per km, packing over repeated
 * bumps, brake dive against the load-transfer prediction (front), damping fade from the oil
 * temperature, the distance ridden; and the rules that turn these into findings with advisory
 * codes (adv_code.h).
 *
 * Pure: no I/O, no clock (time passed in), no logging, no allocation; the caller owns the
 * state, which is plain data (adv.c serialises it). SI inside; findings carry display units.
 * Travel from top-out, positive in compression; velocity positive in compression.
 */
#ifndef SUSPD_DIAG_H
#define SUSPD_DIAG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adv/adv_code.h"

#define DIAG_AXLES	 2
#define DIAG_TRAVEL_BINS 100 /* 1 % of travel each */
#define DIAG_VEL_BINS	 10  /* edges in diag_vel_edges_m_per_s */

/* Upper edges (m/s) of the velocity bins but the last (open-ended): 0.01 .. 3. */
extern const double diag_vel_edges_m_per_s[DIAG_VEL_BINS - 1];

/* Thresholds and vehicle data. Defaults in docs/advisory.md and diag_params_default(). */
struct diag_params {
	double wheel_travel_m[DIAG_AXLES];
	double moving_kph;		/* samples count only above this speed */
	double min_km;			/* rate and travel rules need this distance */
	uint32_t min_events;		/* bottom- and top-out rules need this many events */
	double bottom_pct;		/* travel at or above this % is a bottom-out */
	double bottom_rearm_pct;	/* ... counted again after returning below this */
	double bottom_max_per_km;	/* rule: more per km fires */
	double unused_max_pct;		/* rule: maximum travel used below this % fires */
	double topout_pct;		/* travel at or below this % ... */
	double topout_speed_m_per_s;	/* ... reached at this rebound speed is a top-out */
	double topout_rearm_pct;	/* counted again after compressing beyond this */
	double topout_max_per_km;	/* rule */
	double hit_speed_m_per_s;	/* compression faster than this is a bump hit */
	uint64_t hit_gap_us;		/* hits closer than this form a series */
	uint32_t packing_min_hits;	/* a series this long is judged for packing */
	double packing_rise_pct;	/* between-hit minimum rising by this % of travel packs */
	uint32_t packing_min_events;	/* rule */
	double dive_min_decel_m_per_s2; /* braking events need this mean deceleration */
	uint64_t dive_min_us;		/* and this duration */
	double mass_kg;			/* vehicle + rider */
	double h_cg_m;			/* centre of gravity height */
	double wheelbase_m;
	double front_wheel_rate_n_per_m; /* front wheel rate near sag (adv sets it from the model) */
	double dive_max_ratio;		 /* rule: mean measured / predicted dive above this fires */
	uint32_t dive_min_events;	 /* rule */
	double fade_ref_c;		 /* temperature the damping was set at */
	double fade_per_c;		 /* viscosity loss per degree, compounded (0.015) */
	double fade_min_ratio;		 /* rule: viscosity fraction below this fires */
	/* bounce test at standstill: a push down (compression faster than bounce_speed) and its
	 * release; the first overshoot past the settled position gives the damping ratio */
	double bounce_speed_m_per_s; /* a push: compression faster than this */
	double bounce_min_m;	     /* judged only if the release started this far from rest */
	double bounce_still_m_per_s; /* |v| below this counts as still */
	uint64_t bounce_still_us;    /* still this long: settled */
	uint64_t bounce_timeout_us;  /* not settled this long after the release: discarded */
	uint32_t bounce_min_events;  /* rules need this many bounces */
	double zeta_lo;		     /* rule: mean damping ratio below this: rebound too fast */
	double zeta_hi;		     /* rule: mean damping ratio above this: rebound too slow */
	/* wallow (too little low-speed compression): the median moving travel above
	 * wallow_p50_pct while at least wallow_ls_share_pct of the compression samples faster
	 * than 0.01 m/s are low-speed (0.01..0.1 m/s): the suspension rides deep and gets there
	 * slowly, from body movement rather than bumps */
	double wallow_p50_pct;
	double wallow_ls_share_pct;
	/* harsh (too much high-speed compression, oil too thick): compression samples at 0.5 m/s
	 * or faster fewer than harsh_max_ratio times the rebound samples at that speed, once
	 * there are harsh_min_samples such rebound samples: the shaft cannot move fast in
	 * compression, so the bumps reach the rider */
	double harsh_max_ratio;
	uint32_t harsh_min_samples;
};

struct diag_params diag_params_default(void);

/* 0, or -EINVAL with a message naming the field and value. */
int diag_params_check(const struct diag_params *p, char *msg, size_t msg_len);

/* Predicted brake dive: m a h / (wheelbase k), m (physics.md: 100 kg, 4.9, 0.9, 1.2, 50 N/mm
 * gives 7.35 mm). */
double diag_brake_dive_m(double mass_kg, double decel_m_per_s2, double h_cg_m, double wheelbase_m,
			 double front_wheel_rate_n_per_m);

/* Oil viscosity fraction left at temp_c against ref_c: (1 - per_c)^(temp - ref), 1 below ref. */
double diag_viscosity_ratio(double temp_c, double ref_c, double per_c);

/* Damping ratio from a step overshoot fraction, the inverse of spring_step_overshoot:
 * -ln(os) / sqrt(pi^2 + ln(os)^2); 1 when os <= 0.001 (no overshoot: at least critical). */
double diag_zeta_from_overshoot(double os);

/* One axle's learned state (saved) and its transient tracking (not worth saving). */
struct diag_axle {
	uint32_t travel_hist[DIAG_TRAVEL_BINS];
	uint32_t comp_hist[DIAG_VEL_BINS];
	uint32_t reb_hist[DIAG_VEL_BINS];
	double travel_max_m;
	uint32_t bottom_outs;
	uint32_t top_outs;
	uint32_t packing_events;
	double packing_max_rise_m;
	uint32_t dive_events;
	double dive_ratio_sum;
	double dive_last_m;
	double dive_last_pred_m;
	uint32_t bounces;
	double bounce_zeta_sum;
	double bounce_os_sum;	    /* first overshoot fractions */
	double bounce_settle_s_sum; /* release to settled */
	/* transient */
	bool bottom_armed;
	bool top_armed;
	bool hit_armed;
	uint32_t series_hits;
	uint64_t last_hit_us;
	double cur_min_m;
	double first_min_m;
	double last_min_m;
	bool braking;
	uint64_t brake_since_us;
	double brake_base_m;
	double brake_max_m;
	double brake_decel_sum;
	uint32_t brake_n;
	double ema_m;
	bool have_ema;
	double oil_c;
	bool have_oil;
	uint8_t bounce_phase; /* 0 idle, 1 pushed, 2 released */
	int8_t bounce_dir;    /* last clear direction after the release: -1 extension, +1 */
	uint64_t bounce_t0_us;
	double bounce_peak_m;
	double bounce_ext_m; /* extreme of the current half-swing */
	double bounce_min_m; /* first minimum after the release */
	bool bounce_have_min;
	uint64_t bounce_still_since_us;
	double bounce_still_sum_m;
	uint32_t bounce_still_n;
};

struct diag_state {
	struct diag_axle axle[DIAG_AXLES];
	double distance_m;
	bool have_time;
	uint64_t last_us;
};

/* One conditioned sample, SI (the facade converts from struct adv_sample). */
struct diag_input {
	uint64_t t_us;
	double travel_m[DIAG_AXLES];
	double velocity_m_per_s[DIAG_AXLES];
	bool valid[DIAG_AXLES]; /* axle's stroke valid this sample */
	double speed_kph;
	bool brake;
	double decel_m_per_s2;	  /* positive when slowing */
	double oil_c[DIAG_AXLES]; /* NaN when unknown */
};

void diag_init(struct diag_state *d);

/* Forget the transient tracking (a gap in the samples); keep what was learned. */
void diag_break(struct diag_state *d);

void diag_feed(struct diag_state *d, const struct diag_params *p, const struct diag_input *in);

/* Travel (m) below which fraction q (0..1) of the moving samples lie, from the 1 % histogram
 * (upper bin edge); 0 when there are no samples. */
double diag_travel_quantile_m(const struct diag_state *d, const struct diag_params *p,
			      unsigned axle, double q);

/*
 * Velocity histogram sums for the rules: compression (comp true) or rebound samples of an
 * axle whose shaft speed lies in [lo, hi) m/s, lo and hi taken as the bin edges at or below
 * them (0 and INFINITY for the open ends).
 */
uint64_t diag_vel_samples(const struct diag_state *d, unsigned axle, bool comp, double lo,
			  double hi);

/* Samples in the travel histogram of an axle. */
uint64_t diag_samples(const struct diag_state *d, unsigned axle);

/*
 * Evaluate every rule; write up to max findings into out and return how many fired (may be
 * more than max: only max are written). Order: axle 0 then 1, codes ascending.
 */
size_t diag_findings(const struct diag_state *d, const struct diag_params *p,
		     struct adv_finding *out, size_t max);

#endif /* SUSPD_DIAG_H */
