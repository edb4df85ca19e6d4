/* SPDX-License-Identifier: MIT */
/*
 * Wk weighting: exact gain and the bilinear-transform biquad cascade. Pure arithmetic.
 */
#include "sim/sim_wk.h"

#include <complex.h>
#include <errno.h>
#include <math.h>

#define F1_HZ 0.4
#define F2_HZ 100.0
#define F3_HZ 12.5
#define F4_HZ 12.5
#define Q4    0.63
#define F5_HZ 2.37
#define Q5    0.91
#define F6_HZ 3.35
#define Q6    0.91

static double w_of(double f_hz)
{
	return 2.0 * M_PI * f_hz;
}

double sim_wk_gain(double f_hz)
{
	double complex s = I * w_of(f_hz);
	double w1 = w_of(F1_HZ), w2 = w_of(F2_HZ), w3 = w_of(F3_HZ), w4 = w_of(F4_HZ);
	double w5 = w_of(F5_HZ), w6 = w_of(F6_HZ), q1 = M_SQRT1_2;
	double complex hh = s * s / (s * s + w1 * s / q1 + w1 * w1);
	double complex hl = w2 * w2 / (s * s + w2 * s / q1 + w2 * w2);
	double complex ht = (1.0 + s / w3) / (1.0 + s / (Q4 * w4) + s * s / (w4 * w4));
	double complex hs = (s * s + w5 * s / Q5 + w5 * w5) / (s * s + w6 * s / Q6 + w6 * w6);

	return cabs(hh * hl * ht * hs);
}

void sim_biquad_from_analog(struct sim_biquad *q, double n2, double n1, double n0, double d2,
			    double d1, double d0, double f0_hz, double fs_hz)
{
	double w0 = w_of(f0_hz);
	/* s = K (1 - z^-1) / (1 + z^-1), K chosen so that w0 maps exactly. */
	double k = w0 / tan(w0 / (2.0 * fs_hz)), k2 = k * k;
	double a0 = d2 * k2 + d1 * k + d0;

	q->b0 = (n2 * k2 + n1 * k + n0) / a0;
	q->b1 = (2.0 * n0 - 2.0 * n2 * k2) / a0;
	q->b2 = (n2 * k2 - n1 * k + n0) / a0;
	q->a1 = (2.0 * d0 - 2.0 * d2 * k2) / a0;
	q->a2 = (d2 * k2 - d1 * k + d0) / a0;
	q->z1 = 0.0;
	q->z2 = 0.0;
}

double sim_biquad_run(struct sim_biquad *q, double x)
{
	double y = q->b0 * x + q->z1;

	q->z1 = q->b1 * x - q->a1 * y + q->z2;
	q->z2 = q->b2 * x - q->a2 * y;
	return y;
}

int sim_wk_init(struct sim_wk *w, double fs_hz)
{
	double w1 = w_of(F1_HZ), w2 = w_of(F2_HZ), w3 = w_of(F3_HZ), w4 = w_of(F4_HZ);
	double w5 = w_of(F5_HZ), w6 = w_of(F6_HZ), q1 = M_SQRT1_2;

	if (!(fs_hz > 2.0 * F2_HZ) || !isfinite(fs_hz))
		return -EINVAL;
	sim_biquad_from_analog(&w->sec[0], 1.0, 0.0, 0.0, 1.0, w1 / q1, w1 * w1, F1_HZ, fs_hz);
	sim_biquad_from_analog(&w->sec[1], 0.0, 0.0, w2 * w2, 1.0, w2 / q1, w2 * w2, F2_HZ, fs_hz);
	sim_biquad_from_analog(&w->sec[2], 0.0, 1.0 / w3, 1.0, 1.0 / (w4 * w4), 1.0 / (Q4 * w4),
			       1.0, F4_HZ, fs_hz);
	sim_biquad_from_analog(&w->sec[3], 1.0, w5 / Q5, w5 * w5, 1.0, w6 / Q6, w6 * w6, F5_HZ,
			       fs_hz);
	return 0;
}

double sim_wk_filter(struct sim_wk *w, double x)
{
	for (int i = 0; i < SIM_WK_SECTIONS; i++)
		x = sim_biquad_run(&w->sec[i], x);
	return x;
}
