/* SPDX-License-Identifier: MIT */
/*
 * cond: signal conditioning filters of the control core: a 2nd-order Butterworth low-pass
 * biquad, the filtered derivative (backward difference over the real sample interval, then the
 * low-pass), a one-pole high-pass, the body-velocity integrator with drift removal and the swing
 * (peak-to-peak range over a window) that tells whether a signal shows motion. Every
 * filter is a caller-owned struct; no I/O, no clock, no allocation. docs/control.md gives the
 * delay and noise-rejection figures.
 */
#ifndef SUSPD_COND_H
#define SUSPD_COND_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Biquad in transposed direct form II (a0 = 1). */
struct cond_biquad {
	double b0, b1, b2, a1, a2;
	double z1, z2;
};

/*
 * 2nd-order Butterworth low-pass, bilinear transform with pre-warping, for cutoff_hz at
 * rate_hz (0 < cutoff_hz < rate_hz / 2). DC gain 1; state cleared.
 */
void cond_biquad_lowpass(struct cond_biquad *bq, double cutoff_hz, double rate_hz);
/* Set the state to the steady state of a constant input u (output u). */
void cond_biquad_settle(struct cond_biquad *bq, double u);
double cond_biquad_run(struct cond_biquad *bq, double x);
/* |H| at f_hz for a filter running at rate_hz. */
double cond_biquad_mag(const struct cond_biquad *bq, double f_hz, double rate_hz);
/* Phase of H in radians at f_hz (in (-pi, pi]). */
double cond_biquad_phase(const struct cond_biquad *bq, double f_hz, double rate_hz);

/* Filtered derivative: d/dt by backward difference over the actual interval, then low-pass. */
struct cond_deriv {
	struct cond_biquad lp;
	uint64_t last_us;
	uint64_t reset_gap_us;
	double last_x;
	double rate; /* filtered derivative, units of x per second */
	bool have;
	uint32_t n_resets; /* gaps >= reset_gap_us that restarted the filter */
};

/* Nominal sample rate rate_hz; a gap of reset_gap_us or more restarts the filter (rate 0). */
void cond_deriv_init(struct cond_deriv *d, double cutoff_hz, double rate_hz, uint64_t reset_gap_us);
/* Feed x sampled at t_us (t_us > the previous one); returns the filtered derivative. */
double cond_deriv_push(struct cond_deriv *d, double x, uint64_t t_us);
/*
 * Magnitude of the whole derivative filter relative to the ideal derivative (2*pi*f) at f_hz,
 * for samples at rate_hz: |backward difference| / (2*pi*f) * |low-pass|.
 */
double cond_deriv_rel_mag(const struct cond_deriv *d, double f_hz, double rate_hz);

/*
 * The sender's sample clock of a periodic signal, for the derivatives: a sample counts one
 * nominal period after the one before however it arrived, so that a sender that stalls and
 * catches up (a burst of frames microseconds apart, as inside User-Mode Linux) still gives
 * consecutive samples one period apart; a derivative over the receive intervals reads such a
 * burst as a rate hundreds of times too large. When the sender says samples were lost (an E2E
 * counter jump) the interval counts the periods the receive interval holds, two at least. The
 * first sample, and one after a receive interval of gap_us or more, advance the clock by the
 * receive interval itself, so that a derivative with a reset gap of gap_us restarts there.
 */
struct cond_clock {
	uint64_t period_us;  /* nominal sample period, > 0 */
	uint64_t gap_us;     /* a receive interval this long is a gap (0: none is) */
	uint64_t last_rx_us; /* receive time of the last sample; 0 = none yet */
	uint64_t t_us;	     /* the last sample's time on the clock */
	uint32_t n_gaps;     /* gaps seen (after the first sample) */
};

void cond_clock_init(struct cond_clock *k, uint64_t period_us, uint64_t gap_us);
/*
 * A sample received at rx_us; lost: the sender's sequence says samples before it were lost.
 * Returns its time on the clock (> 0), or 0 for a sample at or before the last rx_us (ignore
 * it; the clock is unchanged). *ret_gap (may be NULL) is set when it is the first sample or
 * follows a gap.
 */
uint64_t cond_clock_tick(struct cond_clock *k, uint64_t rx_us, bool lost, bool *ret_gap);

/* One-pole high-pass y[n] = a*(y[n-1] + x[n] - x[n-1]), a = 1/(1 + 2*pi*fc/rate). */
struct cond_hp1 {
	double a;
	double x1, y1;
	bool have;
};

void cond_hp1_init(struct cond_hp1 *h, double corner_hz, double rate_hz);
double cond_hp1_run(struct cond_hp1 *h, double x);
double cond_hp1_mag(const struct cond_hp1 *h, double f_hz, double rate_hz);

/*
 * Body velocity from vertical acceleration: the bias (gravity, offset, drift) is tracked by a
 * first-order low-pass at corner_hz and removed, the rest is integrated by a leaky integrator
 * with the same corner: H(s) = s / ((s + w)^2), so a constant bias gives no velocity.
 */
struct cond_bodyvel {
	double w; /* corner, rad/s */
	double bias;
	double vel;	 /* m/s, positive up */
	double accel_hp; /* acceleration with the bias removed, m/s^2 */
	uint64_t last_us;
	uint64_t reset_gap_us;
	bool have;
};

void cond_bodyvel_init(struct cond_bodyvel *b, double corner_hz, uint64_t reset_gap_us);
/* Feed a_m_s2 sampled at t_us; returns the body velocity in m/s. */
double cond_bodyvel_push(struct cond_bodyvel *b, double a_m_s2, uint64_t t_us);

/*
 * Swing: the peak-to-peak range of a signal over about the last window_us, kept as two blocks
 * of window_us / 2 (the current one, from its first sample, and the one just before it), so
 * that it needs no sample history. The range reported at now_us is that of the current block
 * and the one just before it: the samples of the last window_us / 2 at least and of the last
 * 1.5 x window_us at most. A signal whose current block began window_us or more before now_us
 * (it stopped) swings 0.
 */
struct cond_swing {
	uint64_t block_us;	 /* window_us / 2, > 0 */
	uint64_t start_us;	 /* first sample of the current block */
	double lo, hi;		 /* range of the current block */
	double prev_lo, prev_hi; /* range of the block before (when have_prev) */
	bool have, have_prev;	 /* have_prev false when a gap came between */
};

/* window_us > 1 (below 2 it is taken as 2). */
void cond_swing_init(struct cond_swing *s, uint64_t window_us);
/* Feed x sampled at t_us (not earlier than the previous sample). */
void cond_swing_push(struct cond_swing *s, double x, uint64_t t_us);
/* The peak-to-peak range at now_us (>= 0, in the units of x); 0 before the first sample. */
double cond_swing_pp(const struct cond_swing *s, uint64_t now_us);

#endif /* SUSPD_COND_H */
