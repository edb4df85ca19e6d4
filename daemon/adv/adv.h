/* SPDX-License-Identifier: MIT */
/*
 * The advisory facade the daemon calls: feeds conditioned samples to the sag estimators
 * (adv/sag), the ride diagnostics (adv/diag) and the guided L1/L2/L3 procedure; produces the
 * current findings with their figures (adv_report), renders them as text for logs and
 * STATUS=, and saves/loads the learned state to/from a caller-provided byte buffer.
 *
 * Pure: no I/O, no clock (time is in the samples), no logging, no allocation at all (the caller
 * owns struct adv_state; it is large, so do not put it on a small stack). Deterministic: the
 * same samples give the same report and the same saved bytes.
 */
#ifndef SUSPD_ADV_H
#define SUSPD_ADV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adv/adv_code.h"
#include "adv/diag.h"
#include "adv/sag.h"
#include "adv/spring.h"

#define ADV_AXLES	 2 /* 0 front, 1 rear */
#define ADV_FINDINGS_MAX 24

/*
 * One conditioned sample, as the daemon gets it from the control core's conditioned output.
 * Wheel travel from top-out (rear already multiplied by the leverage ratio), velocity positive
 * in compression. oil_c NaN when unknown. A sample with valid[i] false is ignored for that
 * axle, and so is an implausible one (non-finite; travel outside -50..150 % of the wheel
 * travel; |velocity| above 20 m/s). speed_kph NaN when unknown (as is any value outside
 * 0..300): then nothing is learned from the sample, and the guided
 * procedure treats it as moving (refuses to start, aborts); do not pass 0 for an unknown
 * speed. Time must not go backwards; a gap over 1 s restarts the transient tracking.
 */
struct adv_sample {
	uint64_t t_us;
	double travel_mm[ADV_AXLES];
	double velocity_mm_per_s[ADV_AXLES];
	bool valid[ADV_AXLES];
	double speed_kph;
	bool brake;
	double decel_m_per_s2; /* positive when slowing */
	double oil_c[ADV_AXLES];
};

/*
 * Parameters. setup[] per axle (spring model, adjuster, springs available); diag's
 * wheel_travel_m and front_wheel_rate_n_per_m are filled in by adv_init from the models (the
 * front rate at the band middle of the style), whatever the caller put there.
 */
struct adv_params {
	struct sag_setup setup[ADV_AXLES];
	struct sag_targets targets;
	enum sag_style style;
	struct sag_est_params est;
	struct sag_proc_params proc;
	struct diag_params diag;
	double min_confidence;	/* sag advice only from an estimate at least this confident */
	double stiction_max_mm; /* sag hysteresis above this is a stiction finding */
};

/*
 * Defaults: an example e-scooter (replace the setups from the configuration): front coil
 * 20 N/mm, 2 mm preload, LR 1, 80 mm travel, preload 0..10 mm at 1 mm/turn, springs 15-30 N/mm;
 * rear coil 70 N/mm, 2 mm preload, LR 2, 100 mm travel, preload 0..10 mm, springs 50-90 N/mm;
 * street style; the defaults of sag_targets_default, sag_est_params_default,
 * sag_proc_params_default and diag_params_default; confidence 0.5; stiction 5 mm.
 */
struct adv_params adv_params_default(void);

/* 0, or -EINVAL with a message naming the field and value, prefixed by "front."/"rear." for
 * a setup ("front.coil.rate_n_per_m: -5 must be > 0"). */
int adv_params_check(const struct adv_params *p, char *msg, size_t msg_len);

struct adv_state {
	struct adv_params p;
	struct sag_est est[ADV_AXLES];
	struct sag_proc proc;
	struct diag_state diag;
	double last_speed_kph;
	bool have_sample;
	uint64_t last_us;
};

/* Check p and start with nothing learned. Returns 0 or -EINVAL (st untouched). */
int adv_init(struct adv_state *st, const struct adv_params *p);

/* Feed one conditioned sample. Returns true when the guided procedure's response changed
 * (the daemon then sends a service response frame). */
bool adv_feed(struct adv_state *st, const struct adv_sample *s);

/*
 * Apply new parameters (a configuration reload). Returns 0 when p has the same wheel travel on
 * both axles as the running ones: the learned statistics, histograms, counts and a guided
 * procedure in progress are kept (only the transient tracking restarts); 1 when a travel
 * changed: st restarts with nothing learned (histograms in % of another travel would lie);
 * -EINVAL when p does not check (st untouched).
 */
int adv_set_params(struct adv_state *st, const struct adv_params *p);

/*
 * A service request (guided sag procedure) received at t_us; the vehicle speed is that of the
 * last sample (no sample yet counts as moving). Returns the response code to send.
 */
enum sag_proc_resp adv_service_request(struct adv_state *st, uint64_t t_us, enum sag_proc_req req);

/*
 * Change the riding style (the service request frame carries one) for the advice that follows.
 * Returns 0 or -EINVAL for an unknown style (nothing changed). The learned state is kept: sag
 * is measured the same way whatever the target.
 */
int adv_set_style(struct adv_state *st, enum sag_style style);

/*
 * Forget what was learned: adv_reset_sag the sag statistics (after a preload or spring change
 * the old sag no longer applies), adv_reset_diag the histograms, event counters and distance.
 */
void adv_reset_sag(struct adv_state *st);
void adv_reset_diag(struct adv_state *st);

/* The current report. Findings are in display units (see adv_code.h and docs/advisory.md). */
struct adv_report {
	size_t n_findings; /* written to findings[] */
	size_t n_fired;	   /* may exceed n_findings when more fired than fit */
	struct adv_finding findings[ADV_FINDINGS_MAX];
	struct sag_estimate rider[ADV_AXLES];
	struct sag_estimate free[ADV_AXLES];
	bool have_advice[ADV_AXLES]; /* advice[] from a confident rider estimate */
	struct sag_advice advice[ADV_AXLES];
	enum sag_proc_state proc_state;
	enum sag_proc_resp proc_resp;
	struct sag_proc_result proc_result; /* valid when proc_state is SAG_PROC_DONE */
	bool have_proc_advice[ADV_AXLES];
	struct sag_advice proc_advice[ADV_AXLES];
	double distance_km;
	double travel_max_pct[ADV_AXLES];
	double travel_p95_pct[ADV_AXLES];
	uint32_t bottom_outs[ADV_AXLES];
	uint32_t top_outs[ADV_AXLES];
	double wheel_travel_m[ADV_AXLES]; /* the models' full travel: the base of every % */
};

void adv_report(const struct adv_state *st, struct adv_report *ret);

/*
 * How an adjuster setting or change is shown, wherever it is shown (the finding texts, the DBC
 * advice page, suspctl): the adjuster of spring_adjuster_unit() in its display unit. Never
 * NULL; an unknown unit gives empty strings and a NaN scale, so a value shown with it reads
 * as not available.
 */
struct adv_adj_disp {
	const char *unit; /* for text: "mm" of preload, "kPa" of air pressure, "kN" of hydraulic
			   * preload */
	const char *key;  /* the same in JSON keys: "mm", "kpa", "kn" */
	const char *name; /* the adjuster: "preload", "pressure", "hydraulic preload" */
	double scale;	  /* display value = SI value (m, Pa, N) * scale: 1e3, 1e-3, 1e-3 */
};
const struct adv_adj_disp *adv_adj_disp(enum spring_adj_unit u);

/*
 * Text renderings into a caller buffer, always NUL-terminated when len > 0; each returns the
 * length the full text needs (like snprintf; >= len means truncated).
 * adv_finding_text: one finding, e.g. "front bottom-out: 1.5 /km > 0.5 /km (3 in 2.0 km, max
 * 98.8 %) -> rebound +2 clicks; if it persists, a stiffer spring".
 * adv_report_text: the whole report, one line per item, '\n'-terminated lines, for logs.
 * adv_status_text: one line for sd_notify STATUS= (no newline).
 */
size_t adv_finding_text(const struct adv_finding *f, char *buf, size_t len);
size_t adv_report_text(const struct adv_report *r, char *buf, size_t len);
size_t adv_status_text(const struct adv_report *r, char *buf, size_t len);

/*
 * Learned state (sag statistics, histograms, event counts, distance) as bytes: "SUSA", format
 * version (u16), payload length (u32), the payload (little-endian u32 and IEEE-754 binary64),
 * CRC-32 (IEEE) of all before it. Independent of host endianness, alignment and type sizes.
 * adv_state_save writes adv_state_bytes() bytes into buf and returns that count (> 0), or
 * -ENOSPC if len is smaller. adv_state_load accepts only a complete, intact buffer of this version made
 * for the same wheel travels: returns 0, -EINVAL (truncated, wrong magic, bad CRC, values out
 * of range), -EPROTO (other version) or -ESTALE (made for other wheel travels); st is changed
 * only on success, and then only its learned part (transient tracking restarts).
 */
#define ADV_STATE_VERSION 1
int adv_state_save(const struct adv_state *st, uint8_t *buf, size_t len);
int adv_state_load(struct adv_state *st, const uint8_t *buf, size_t len);

/* Bytes adv_state_save writes. */
size_t adv_state_bytes(void);

#endif /* SUSPD_ADV_H */
