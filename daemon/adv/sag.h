/* SPDX-License-Identifier: MIT */
/*
 * Sag measurement and preload/spring advice.
 *
 * Owns: the Race Tech L1/L2/L3 arithmetic; the sag targets by riding style; the automatic
 * sag estimator (rider sag at standstill and in steady riding, free sag unloaded, stiction
 * cancelled by averaging positions settled from compression and from extension, with a
 * confidence figure); the advice (preload change in the adjuster's unit and turns, or a spring
 * swap with the rate needed and the nearest spring of a list; sprung load and ride frequency
 * against its band); and the guided L1/L2/L3 procedure as a pure state machine whose request
 * and response codes the project DBC carries.
 *
 * Pure: no I/O, no clock (time is passed in, microseconds), no logging, no allocation. The
 * caller owns every struct. Units are SI inside (m, m/s, N, N/m, kg, Hz); sag percentages are
 * of full wheel travel. Wheel travel is measured from top-out, positive in compression;
 * velocity is positive in compression.
 */
#ifndef SUSPD_SAG_H
#define SUSPD_SAG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adv/spring.h"

/* Axles measured together: 0 front, 1 rear. */
#define SAG_AXLES 2

/* Springs a configuration may list as available for a swap. */
#define SAG_SPRINGS_MAX 16

enum sag_style {
	SAG_STYLE_STREET = 0, /* 25-30 % */
	SAG_STYLE_RACE = 1,   /* 30-33 % */
	SAG_STYLE_HEAVY = 2,  /* heavy load / off-road 20-25 % */
};
#define SAG_STYLES 3

/* Parse "street", "race", "heavy" (also "offroad"); returns 0 or -EINVAL. */
int sag_style_parse(const char *name, enum sag_style *ret_style);

/* "street", "race", "heavy"; "?" for an unknown value. */
const char *sag_style_name(enum sag_style style);

struct sag_band {
	double lo;
	double hi;
};

/*
 * Targets. rider[] by style and free in % of travel; below swap_lo_pct or above
 * swap_hi_pct of rider sag the spring is wrong and is swapped, not chased with preload;
 * ride_freq_hz is the band the sprung ride frequency should fall in.
 */
struct sag_targets {
	struct sag_band rider_pct[SAG_STYLES];
	struct sag_band free_pct;
	double swap_lo_pct;
	double swap_hi_pct;
	struct sag_band ride_freq_hz;
};

/* Defaults of docs/physics.md: 25-30, 30-33, 20-25, free 5-15, swap <20 / >35, 2.5-4.0 Hz. */
struct sag_targets sag_targets_default(void);

/* 0, or -EINVAL with a message naming the field and value (bands ordered, within 0..100). */
int sag_targets_check(const struct sag_targets *t, char *msg, size_t msg_len);

/*
 * Race Tech sag from lengths (any unit, result in the same unit): L1 - (L2 + L3) / 2, with
 * L1 fully extended, L2 rider on after a push down and release, L3 after a lift and release.
 */
double sag_race_tech(double l1, double l2, double l3);

/* Where a sag percentage lies against a band and the swap limits. */
enum sag_verdict {
	SAG_VERDICT_IN_BAND = 0,
	SAG_VERDICT_ADD_PRELOAD = 1,	  /* too much sag, within what preload may fix */
	SAG_VERDICT_REDUCE_PRELOAD = 2,	  /* too little sag, within what preload may fix */
	SAG_VERDICT_SPRING_TOO_SOFT = 3,  /* sag > swap_hi, or preload out of range: stiffer */
	SAG_VERDICT_SPRING_TOO_STIFF = 4, /* sag < swap_lo, or preload out of range: softer */
	SAG_VERDICT_OUT_OF_RANGE = 5,	  /* air spring: pressure needed beyond the adjuster */
};

/* "in band", "add preload", ...; "?" for an unknown value. */
const char *sag_verdict_name(enum sag_verdict v);

/* Verdict from the percentage alone (no spring model): band, then swap limits. */
enum sag_verdict sag_classify(double sag_pct, struct sag_band band, double swap_lo_pct,
			      double swap_hi_pct);

/*
 * The adjuster's range in the unit of spring_adjuster_unit() (m of preload, Pa, N) and, for
 * a threaded collar, the preload per turn in m (0 if turns mean nothing).
 */
struct sag_adjuster {
	double min;
	double max;
	double per_turn_m;
};

/* What the advice needs for one axle. */
struct sag_setup {
	struct spring_model model; /* must pass spring_model_check */
	struct sag_adjuster adj;
	uint32_t n_springs; /* available spring rates (shock side, N/m), any order */
	double spring_rates_n_per_m[SAG_SPRINGS_MAX];
};

/* 0, or -EINVAL with a message naming the field (model, adjuster, spring list). */
int sag_setup_check(const struct sag_setup *s, char *msg, size_t msg_len);

/*
 * Advice for a measured sag. All SI; percentages of the model's wheel travel.
 * load_n is the wheel force the spring carries at the measured sag (sprung load on that
 * wheel, from the model, so preload and leverage are accounted for) and mass_kg = load / g.
 * ride_freq_hz = sqrt(wheel rate at sag / mass) / 2 pi.
 * adj_* is the adjuster setting that puts the sag at the band middle, in the adjuster's unit;
 * adj_in_range says whether it lies within the adjuster. turns is adj_delta / per_turn_m for a
 * collar (0 otherwise). On a swap, rate_needed_n_per_m is the spring rate (shock side, same
 * preload) that gives the band middle, nearest_rate_n_per_m the closest listed spring (0 when
 * the list is empty), nearest_sag_pct the sag it would give at the present preload and
 * nearest_adj the adjuster setting that then trims it to the band middle (NaN if out of range).
 */
struct sag_advice {
	double sag_m;
	double sag_pct;
	struct sag_band band_pct;
	double target_pct;
	double load_n;
	double mass_kg;
	double wheel_rate_n_per_m;
	double ride_freq_hz;
	bool freq_in_band;
	enum sag_verdict verdict;
	enum spring_adj_unit adj_unit;
	double adj_now;
	double adj_new;
	double adj_delta;
	bool adj_in_range;
	double turns;
	double rate_now_n_per_m;
	double rate_needed_n_per_m;
	double nearest_rate_n_per_m;
	double nearest_sag_pct;
	double nearest_adj;
};

/*
 * Compute the advice for a measured rider sag sag_m on setup s against targets t for style.
 * Returns 0, or -EINVAL when sag_m is not within (0, wheel travel) or style is unknown (then
 * *ret is left untouched).
 */
int sag_advise(const struct sag_setup *s, const struct sag_targets *t, enum sag_style style,
	       double sag_m, struct sag_advice *ret);

/*
 * The building blocks of sag_advise, for one model: the spring rate (shock side, N/m, same
 * preload and leverage) that moves a sag of sag_m to target_m under the same load, and the
 * adjuster setting that does (in the adjuster's unit, not limited to the adjuster's range).
 * Both return NaN if no value within a factor of 64 (rate) or of the span searched (adjuster)
 * does it. The load is spring_force_n(m, sag_m).
 */
double sag_rate_needed_n_per_m(const struct spring_model *m, double sag_m, double target_m);
double sag_adjuster_needed(const struct spring_model *m, double sag_m, double target_m);

/* Automatic estimator. */

/*
 * Running statistics of one kind of settled position: count, mean and population variance,
 * with the count capped at n_cap so that old values fade once it is reached (an exponential
 * moving average with weight 1 / n_cap).
 */
struct sag_stat {
	uint32_t n;
	double mean_m;
	double var_m2;
};

/* Add x to the statistics (count capped at n_cap >= 1). */
void sag_stat_add(struct sag_stat *st, double x, uint32_t n_cap);

/* Estimator parameters, SI. */
struct sag_est_params {
	double standstill_kph;		/* below this the vehicle stands (km/h) */
	double settle_speed_m_per_s;	/* |v| below this counts as still */
	double move_speed_m_per_s;	/* |v| above this is a deliberate movement */
	uint64_t settle_us;		/* still for this long: settled */
	double free_split_pct;		/* settled below this % is free sag, above rider sag */
	double ride_min_kph;		/* steady riding: at least this speed */
	double ride_max_decel_m_per_s2; /* and |deceleration| below this, brake off */
	uint64_t ride_block_us;		/* block length over which the spread is judged */
	double ride_max_std_m;		/* smooth road: travel std within a block below this */
	uint32_t n_cap;			/* statistics count cap (see sag_stat) */
	uint32_t n_full;		/* settled values for full confidence */
	double spread_max_m;		/* spread at which confidence reaches 0 */
};

/* Defaults: 1 km/h, 5 mm/s, 20 mm/s, 0.5 s, 17.5 %, 10 km/h, 1 m/s^2, 2 s, 3 mm, 32, 6, 5 mm. */
struct sag_est_params sag_est_params_default(void);

/* 0, or -EINVAL naming the field and value. */
int sag_est_params_check(const struct sag_est_params *p, char *msg, size_t msg_len);

/* One axle's estimator state. Plain data; the caller may copy or serialise it. */
struct sag_est {
	/* standstill: settled approaching from compression (moving in extension, like L2) and
	 * from extension (moving in compression, like L3), for rider and free sag */
	struct sag_stat rider_from_comp;
	struct sag_stat rider_from_ext;
	struct sag_stat free_from_comp;
	struct sag_stat free_from_ext;
	struct sag_stat ride; /* block means in steady riding */
	/* transient (not worth saving): settle tracking and the current riding block */
	int8_t last_dir; /* +1 compression, -1 extension, 0 none since the last settle */
	bool recorded;	 /* this settle already recorded */
	uint64_t still_since_us;
	double still_sum_m;
	uint32_t still_n;
	uint64_t block_start_us;
	double block_sum_m;
	double block_sum2_m2;
	uint32_t block_n;
	bool have_time;
	uint64_t last_us;
	bool have_vel; /* the smoothed velocity below is started */
	double vel_f1_m_per_s, vel_f2_m_per_s;
	double wheel_travel_m;
};

/* Time constant of each of the two low-passes on the velocity the settle logic judges. */
#define SAG_VEL_SMOOTH_US 40000
/* Once a riding block is under way, it goes on down to ride_min_kph minus this. */
#define SAG_RIDE_HYST_KPH 0.5

/* Start empty, for an axle of wheel_travel_m full travel (used to tell free from rider sag). */
void sag_est_init(struct sag_est *e, double wheel_travel_m);

/* Forget the transient tracking only (after a gap in the samples). */
void sag_est_break(struct sag_est *e);

/*
 * Feed one sample of one axle: time, wheel travel (m), its velocity (m/s), vehicle speed
 * (km/h), brake active and deceleration (m/s^2, positive when slowing). Still and moving
 * (settle_speed, move_speed) are judged on the velocity smoothed by two low-passes of
 * SAG_VEL_SMOOTH_US (sensor noise differentiated is larger than settle_speed); a riding block
 * starts at ride_min_kph and goes on down to ride_min_kph - SAG_RIDE_HYST_KPH.
 */
void sag_est_feed(struct sag_est *e, const struct sag_est_params *p, uint64_t t_us, double travel_m,
		  double velocity_m_per_s, double speed_kph, bool brake, double decel_m_per_s2);

/* An estimate with its quality. */
struct sag_estimate {
	bool valid;	     /* at least one value */
	double sag_m;	     /* best estimate */
	double spread_m;     /* the larger standard deviation of the parts used */
	double hysteresis_m; /* from-compression minus from-extension (stiction), 0 if one side */
	uint32_t n;	     /* values used */
	double confidence;   /* 0..1: min(1, n / n_full) x (1 - spread / spread_max), halved when
				only one approach direction is known at standstill */
};

/* Rider sag: standstill (both directions averaged) blended with riding by confidence. */
struct sag_estimate sag_est_rider(const struct sag_est *e, const struct sag_est_params *p);

/* Rider sag at standstill only, riding only, free sag only. */
struct sag_estimate sag_est_rider_standstill(const struct sag_est *e,
					     const struct sag_est_params *p);
struct sag_estimate sag_est_riding(const struct sag_est *e, const struct sag_est_params *p);
struct sag_estimate sag_est_free(const struct sag_est *e, const struct sag_est_params *p);

/* Guided L1/L2/L3 procedure. */

/* Request codes (service request frame from the dashboard or tool). Stable: on the wire. */
enum sag_proc_req {
	SAG_REQ_NONE = 0,
	SAG_REQ_START = 1,   /* begin at L1 */
	SAG_REQ_CONFIRM = 2, /* the step asked for is done: take the settled position */
	SAG_REQ_CANCEL = 3,
	SAG_REQ_STATUS = 4, /* repeat the current response */
};

/* Response codes (service response frame). Stable: on the wire. */
enum sag_proc_resp {
	SAG_RESP_IDLE = 0,
	SAG_RESP_DO_L1 = 1, /* rider off, wheels lifted or fully extended: confirm */
	SAG_RESP_DO_L2 = 2, /* rider on, push down and release: confirm */
	SAG_RESP_DO_L3 = 3, /* rider on, lift and release: confirm */
	SAG_RESP_DONE = 4,  /* result available */
	SAG_RESP_ABORT_MOVING = 5,
	SAG_RESP_ABORT_CANCELLED = 6,
	SAG_RESP_ABORT_TIMEOUT = 7,
	SAG_RESP_REJECT_MOVING = 8, /* start refused: not at standstill */
	SAG_RESP_NOT_SETTLED = 9,   /* confirm refused: still moving; step repeated */
	SAG_RESP_BAD_REQUEST = 10,  /* unknown or out-of-order request */
	SAG_RESP_BAD_RESULT = 11,   /* L2/L3 not below L1 on some axle: procedure failed */
};

/* "idle", "do L1", ...; "?" for unknown values. */
const char *sag_proc_resp_name(enum sag_proc_resp r);

enum sag_proc_state {
	SAG_PROC_IDLE = 0,
	SAG_PROC_L1 = 1,
	SAG_PROC_L2 = 2,
	SAG_PROC_L3 = 3,
	SAG_PROC_DONE = 4,
	SAG_PROC_ABORTED = 5,
};

/* Per-axle result of a completed procedure: positions as wheel travel (m, from top-out). */
struct sag_proc_result {
	double l1_travel_m[SAG_AXLES];
	double l2_travel_m[SAG_AXLES];
	double l3_travel_m[SAG_AXLES];
	double sag_m[SAG_AXLES];	/* (L2 + L3) / 2 - L1 in travel terms */
	double hysteresis_m[SAG_AXLES]; /* L2 - L3 (stiction band) */
};

struct sag_proc {
	enum sag_proc_state state;
	enum sag_proc_resp resp; /* last response */
	uint64_t step_since_us;
	uint64_t still_since_us;
	bool still;
	double still_sum_m[SAG_AXLES];
	uint32_t still_n;
	struct sag_proc_result result;
};

/* Procedure parameters. */
struct sag_proc_params {
	double standstill_kph;	     /* above this the procedure aborts */
	double settle_speed_m_per_s; /* every axle's |v| below this counts as still */
	uint64_t settle_us;	     /* still this long before a confirm is accepted */
	uint64_t step_timeout_us;    /* a step not confirmed within this aborts */
};

/* Defaults: 1 km/h, 5 mm/s, 0.5 s, 120 s. */
struct sag_proc_params sag_proc_params_default(void);

void sag_proc_init(struct sag_proc *pr);

/*
 * Feed one sample (both axles' travel and velocity, vehicle speed). Aborts a running
 * procedure with SAG_RESP_ABORT_MOVING when the speed exceeds standstill, or
 * SAG_RESP_ABORT_TIMEOUT when a step waited too long. Returns true when the response changed
 * (the caller then sends a response frame).
 */
bool sag_proc_feed(struct sag_proc *pr, const struct sag_proc_params *p, uint64_t t_us,
		   const double travel_m[SAG_AXLES], const double velocity_m_per_s[SAG_AXLES],
		   double speed_kph);

/*
 * Handle one request received at t_us; returns the response to send. START is accepted at
 * standstill in any state (a running procedure restarts at L1); CONFIRM in L1/L2/L3 once
 * every axle has been still for settle_us; CANCEL while running; STATUS and NONE anywhere.
 * pr->resp keeps the state's own response (the prompt, DONE or the abort reason); the
 * transient refusals REJECT_MOVING, NOT_SETTLED and BAD_REQUEST are returned, not kept.
 */
enum sag_proc_resp sag_proc_request(struct sag_proc *pr, const struct sag_proc_params *p,
				    uint64_t t_us, enum sag_proc_req req, double speed_kph);

#endif /* SUSPD_SAG_H */
