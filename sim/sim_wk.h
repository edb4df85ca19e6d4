/* SPDX-License-Identifier: MIT */
/*
 * ISO 2631-1 frequency weighting Wk (whole body, vertical) from its definition: band limits
 * (2nd-order Butterworth high-pass 0.4 Hz and low-pass 100 Hz), the acceleration-velocity
 * transition (f3 = f4 = 12.5 Hz, Q4 = 0.63) and the upward step (f5 = 2.37 Hz, Q5 = 0.91,
 * f6 = 3.35 Hz, Q6 = 0.91):
 *   H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)              Q1 = 1/sqrt 2
 *   H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)             Q2 = 1/sqrt 2
 *   H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
 *   H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
 * sim_wk_gain evaluates |H| exactly; sim_wk_filter is its discrete form, each section turned
 * into a biquad by the bilinear transform pre-warped at the section's own frequency.
 *
 * Owns only the caller's filter struct; no I/O, no allocation.
 */
#ifndef SUSPD_SIM_WK_H
#define SUSPD_SIM_WK_H

struct sim_biquad {
	double b0, b1, b2, a1, a2; /* a0 = 1 */
	double z1, z2;		   /* transposed direct form II state */
};

#define SIM_WK_SECTIONS 4

struct sim_wk {
	struct sim_biquad sec[SIM_WK_SECTIONS];
};

/* |Wk(f)|, dimensionless (0.482 at 1 Hz, 1.054 at 6.3 Hz). f > 0. */
double sim_wk_gain(double f_hz);

/*
 * Set up the discrete filter for sample rate fs_hz (must be above 2 x 100 Hz; 1 kHz or more
 * recommended) with zero state. Returns 0 or -EINVAL.
 */
int sim_wk_init(struct sim_wk *w, double fs_hz);

/* Filter one sample (acceleration in m/s^2), returning the weighted value. */
double sim_wk_filter(struct sim_wk *w, double x);

/*
 * One biquad from the analog section (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0) by the
 * bilinear transform pre-warped at f0_hz, sample rate fs_hz; zero state.
 */
void sim_biquad_from_analog(struct sim_biquad *q, double n2, double n1, double n0, double d2,
			    double d1, double d0, double f0_hz, double fs_hz);

double sim_biquad_run(struct sim_biquad *q, double x);

#endif /* SUSPD_SIM_WK_H */
