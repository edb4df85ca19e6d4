/* SPDX-License-Identifier: MIT */
/*
 * sim_rng: splitmix64 and xoshiro256** against known answers (splitmix64 from 0 is the
 * published sequence; the xoshiro256** vector is from an independent implementation of the
 * reference algorithm), reproducibility, and the moments of the uniform and normal outputs.
 */
#include "tests/unit/check_main.h"
#include <math.h>
#include <stdlib.h>

#include "sim/sim_rng.h"

START_TEST(test_splitmix64_known)
{
	static const uint64_t want[] = { UINT64_C(0xe220a8397b1dcdaf), UINT64_C(0x6e789e6aa1b965f4),
					 UINT64_C(0x06c45d188009454f) };
	uint64_t st = 0;

	for (size_t i = 0; i < 3; i++)
		ck_assert_uint_eq(sim_rng_splitmix64(&st), want[i]);
}
END_TEST

START_TEST(test_xoshiro_known)
{
	static const uint64_t want[] = { UINT64_C(0x15780b2e0c2ec716), UINT64_C(0x6104d9866d113a7e),
					 UINT64_C(0xae17533239e499a1), UINT64_C(0xecb8ad4703b360a1),
					 UINT64_C(0xfde6dc7fe2ec5e64) };
	struct sim_rng r;

	sim_rng_seed(&r, 42);
	for (size_t i = 0; i < 5; i++)
		ck_assert_uint_eq(sim_rng_next(&r), want[i]);
}
END_TEST

START_TEST(test_reproducible)
{
	struct sim_rng a, b, c;
	int same = 0;

	sim_rng_seed(&a, 7);
	sim_rng_seed(&b, 7);
	sim_rng_seed(&c, 8);
	for (int i = 0; i < 1000; i++) {
		uint64_t x = sim_rng_next(&a);

		ck_assert_uint_eq(x, sim_rng_next(&b));
		same += x == sim_rng_next(&c);
	}
	ck_assert_int_eq(same, 0);
}
END_TEST

START_TEST(test_moments)
{
	struct sim_rng r;
	double su = 0.0, sg = 0.0, sg2 = 0.0, n = 200000.0, lo = 1.0, hi = 0.0;
	int bad = 0;

	sim_rng_seed(&r, 0);
	/* No ck_assert inside the loop: under CK_FORK each one writes to a pipe. */
	for (int i = 0; i < (int)n; i++) {
		double u = sim_rng_uniform(&r), g = sim_rng_gauss(&r);

		bad += !(u >= 0.0 && u < 1.0) || !isfinite(g);
		lo = fmin(lo, u);
		hi = fmax(hi, u);
		su += u;
		sg += g;
		sg2 += g * g;
	}
	ck_assert_int_eq(bad, 0);
	ck_assert_double_eq_tol(su / n, 0.5, 0.005);
	ck_assert_double_lt(lo, 1e-4);
	ck_assert_double_gt(hi, 1.0 - 1e-4);
	ck_assert_double_eq_tol(sg / n, 0.0, 0.01);
	ck_assert_double_eq_tol(sg2 / n, 1.0, 0.02);
}
END_TEST

static Suite *sim_rng_suite(void)
{
	Suite *s = suite_create("sim_rng");
	TCase *tc = tcase_create("rng");

	tcase_add_test(tc, test_splitmix64_known);
	tcase_add_test(tc, test_xoshiro_known);
	tcase_add_test(tc, test_reproducible);
	tcase_add_test(tc, test_moments);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(sim_rng_suite)
