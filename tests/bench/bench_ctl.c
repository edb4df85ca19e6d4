/* SPDX-License-Identifier: MIT */
/*
 * bench_ctl: the cost of one ctl_step() with every overlay active (speed map, road roughness,
 * semi-active laws on both axles, top-out, anti-dive, bottom-out, temperature compensation), in
 * ns per step, for one stroke sample per axle per step (the shell steps on each stroke frame) and
 * for five (a 10 ms tick at 500 Hz). Counts heap use across the timed loops with glibc's
 * mallinfo2(): the core is caller-owned state and must not allocate at all. Prints figures; does
 * not pass or fail on speed (exit 1 only if the set-up fails or the overlays are not all active).
 */
#include "core/ctl.h"

#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define STROKE_US 2000u
#define ALL_OVERLAYS                                                                               \
	(CTL_REASON_SPEED_MAP | CTL_REASON_ROUGH | CTL_REASON_LAW | CTL_REASON_TOP_OUT |           \
	 CTL_REASON_ANTI_DIVE | CTL_REASON_BOTTOM_OUT | CTL_REASON_TEMP_COMP | CTL_REASON_AUTO)

struct bench {
	struct ctl_params p;
	struct ctl_state st;
	struct ctl_inputs in;
	struct ctl_output out;
	uint64_t t;
};

static uint64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void sample(struct ctl_sample *s, uint8_t *n, uint64_t t, double v)
{
	s[*n] = (struct ctl_sample){ .rx_us = t, .value = v };
	(*n)++;
}

/* Inputs for the stroke samples at t - (k-1)*2 ms .. t and whatever else is due. */
static void fill(struct bench *b, unsigned int k)
{
	uint64_t t0 = b->t - (uint64_t)(k - 1) * STROKE_US;

	ctl_inputs_clear(&b->in);
	for (uint64_t t = t0; t <= b->t; t += STROKE_US) {
		double s = (double)t * 1e-6;

		/* front deep in the stroke (bottom-out), rear extending fast (top-out) */
		sample(b->in.sample[CTL_SIG_STROKE0], &b->in.n_sample[CTL_SIG_STROKE0], t,
		       64.0 + sin(2 * M_PI * 9.0 * s));
		sample(b->in.sample[CTL_SIG_STROKE1], &b->in.n_sample[CTL_SIG_STROKE1], t,
		       (35.0 + 20.0 * sin(2 * M_PI * 15.0 * s)) / 2.0);
		sample(b->in.sample[CTL_SIG_ACCEL0], &b->in.n_sample[CTL_SIG_ACCEL0], t,
		       9.81 + 2.0 * sin(2 * M_PI * 3.0 * s));
		sample(b->in.sample[CTL_SIG_ACCEL1], &b->in.n_sample[CTL_SIG_ACCEL1], t,
		       9.81 + 2.0 * sin(2 * M_PI * 3.3 * s));
		if (t % 10000 == 0) {
			sample(b->in.sample[CTL_SIG_DAMPER0], &b->in.n_sample[CTL_SIG_DAMPER0], t,
			       10.0);
			sample(b->in.sample[CTL_SIG_DAMPER1], &b->in.n_sample[CTL_SIG_DAMPER1], t,
			       10.0);
		}
		if (t % 20000 == 0) {
			sample(b->in.sample[CTL_SIG_SPEED], &b->in.n_sample[CTL_SIG_SPEED], t,
			       30.0);
			sample(b->in.sample[CTL_SIG_BRAKE], &b->in.n_sample[CTL_SIG_BRAKE], t, 1.0);
		}
		if (t % 100000 == 0) {
			sample(b->in.sample[CTL_SIG_MODE_REQ], &b->in.n_sample[CTL_SIG_MODE_REQ], t,
			       CTL_MODE_AUTO);
			sample(b->in.sample[CTL_SIG_TEMP0], &b->in.n_sample[CTL_SIG_TEMP0], t,
			       60.0);
			sample(b->in.sample[CTL_SIG_TEMP1], &b->in.n_sample[CTL_SIG_TEMP1], t,
			       62.0);
		}
	}
}

/*
 * Step `steps` times with k stroke samples per axle, timing only ctl_step() itself. The
 * result is the mean per step over the whole run and the lowest mean over batches of 1000
 * (the machine is shared: the best batch is the least disturbed one).
 */
static int run(struct bench *b, unsigned int k, unsigned long steps, double *ret_mean_ns,
	       double *ret_best_ns)
{
	uint64_t ns = 0, batch = 0;
	double best = 1e30;

	for (unsigned long i = 0; i < steps; i++) {
		b->t += (uint64_t)k * STROKE_US;
		fill(b, k);
		uint64_t t1 = now_ns();
		int rc = ctl_step(&b->st, &b->in, b->t, &b->out);
		uint64_t t2 = now_ns();

		if (rc)
			return rc;
		ns += t2 - t1;
		batch += t2 - t1;
		if ((i + 1) % 1000 == 0) {
			if ((double)batch / 1000.0 < best)
				best = (double)batch / 1000.0;
			batch = 0;
		}
	}
	*ret_mean_ns = (double)ns / (double)steps;
	*ret_best_ns = best;
	return 0;
}

static int bench_main(void)
{
	struct bench *b = calloc(1, sizeof(*b));
	char msg[160];
	double ns1, ns5, best1, best5;
	int rc;

	if (!b)
		return 1;
	ctl_params_default(&b->p);
	b->p.sig[CTL_SIG_ACCEL0].present = true;
	b->p.sig[CTL_SIG_ACCEL1].present = true;
	b->p.axle[0].law = CTL_LAW_SKYHOOK;
	b->p.axle[1].law = CTL_LAW_GROUNDHOOK;
	b->p.rough_class_on = 1; /* make the rig's road count as rough */
	b->p.rough_class_off = 0;
	b->p.sig[CTL_SIG_STROKE0].stuck_us = 0;
	if (ctl_params_check(&b->p, msg, sizeof(msg)) || ctl_init(&b->st, &b->p)) {
		fprintf(stderr, "bench_ctl: params: %s\n", msg);
		free(b);
		return 1;
	}
	b->t = 1000000;
	/* warm up: road estimate, recovery holds, temperatures */
	rc = run(b, 1, 5000, &ns1, &best1);
	if (rc || (b->out.reason & ALL_OVERLAYS) != ALL_OVERLAYS || b->out.fs_state != CTL_FS_OK) {
		fprintf(stderr, "bench_ctl: overlays not all active: reason 0x%x fs %s\n",
			(unsigned)b->out.reason, ctl_fs_state_name(b->out.fs_state));
		free(b);
		return 1;
	}

	struct mallinfo2 m0 = mallinfo2();
	rc = run(b, 1, 400000, &ns1, &best1);
	rc = rc ? rc : run(b, 5, 100000, &ns5, &best5);
	struct mallinfo2 m1 = mallinfo2();

	if (rc || (b->out.reason & ALL_OVERLAYS) != ALL_OVERLAYS) {
		fprintf(stderr, "bench_ctl: overlays dropped during the run: reason 0x%x\n",
			(unsigned)b->out.reason);
		free(b);
		return 1;
	}
	long d_bytes = (long)m1.uordblks - (long)m0.uordblks;
	long d_mmap = (long)m1.hblks - (long)m0.hblks;

	printf("ctl_step, all overlays active (reason 0x%03x), 1 stroke sample/axle: %.0f ns "
	       "(mean of 400000), %.0f ns (best batch of 1000)\n",
	       (unsigned)b->out.reason, ns1, best1);
	printf("ctl_step, all overlays active, 5 stroke samples/axle (10 ms tick): %.0f ns "
	       "(mean of 100000), %.0f ns (best batch of 1000)\n",
	       ns5, best5);
	printf("ctl_state size: %zu bytes (caller-owned)\n", sizeof(struct ctl_state));
	printf("heap across the timed loops (mallinfo2): in-use delta %ld bytes, mmap blocks delta "
	       "%ld, allocations %s\n",
	       d_bytes, d_mmap, d_bytes == 0 && d_mmap == 0 ? "0" : "DETECTED");
	free(b);
	return d_bytes == 0 && d_mmap == 0 ? 0 : 1;
}

int main(void)
{
	return bench_main();
}
