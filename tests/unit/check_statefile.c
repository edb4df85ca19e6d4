/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/statefile: the CRC-32 check value, a round trip with and without an
 * advisory blob, the exact layout of the header, and the rejection of every kind of damage
 * (truncation, trailing bytes, any flipped bit, another version, a wrong magic, impossible
 * values), with nothing written on failure.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/statefile.h"

static const struct statefile_data sample = {
	.odometer_m = 12345.5,
	.mode_switches = 77,
	.starts = 3,
	.run_time_s = 3600,
	.rx_frames = 1u << 20,
	.rx_drops = 5,
	.tx_drops = 2,
	.rx_ignored = 9,
};

START_TEST(test_crc32_check_value)
{
	ck_assert_uint_eq(statefile_crc32((const uint8_t *)"123456789", 9), 0xCBF43926u);
	ck_assert_uint_eq(statefile_crc32(NULL, 0), 0);
}
END_TEST

START_TEST(test_roundtrip_no_adv)
{
	uint8_t buf[256];
	struct statefile_data out;
	int n = statefile_encode(&sample, buf, sizeof(buf));

	ck_assert_int_eq(n, (int)statefile_size(0));
	ck_assert_int_eq(memcmp(buf, "SUSPDST1", 8), 0);
	ck_assert_uint_eq(buf[8] | buf[9] << 8, STATEFILE_VERSION);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), 0);
	ck_assert_double_eq(out.odometer_m, 12345.5);
	ck_assert_uint_eq(out.mode_switches, 77);
	ck_assert_uint_eq(out.starts, 3);
	ck_assert_uint_eq(out.run_time_s, 3600);
	ck_assert_uint_eq(out.rx_frames, 1u << 20);
	ck_assert_uint_eq(out.rx_drops, 5);
	ck_assert_uint_eq(out.tx_drops, 2);
	ck_assert_uint_eq(out.rx_ignored, 9);
	ck_assert_uint_eq(out.adv_len, 0);
	ck_assert_ptr_null(out.adv);
}
END_TEST

START_TEST(test_roundtrip_adv)
{
	uint8_t adv[300], buf[512];
	struct statefile_data in = sample, out;
	int n;

	for (size_t i = 0; i < sizeof(adv); i++)
		adv[i] = (uint8_t)(i * 7 + 1);
	in.adv = adv;
	in.adv_len = sizeof(adv);
	n = statefile_encode(&in, buf, sizeof(buf));
	ck_assert_int_eq(n, (int)statefile_size(sizeof(adv)));
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), 0);
	ck_assert_uint_eq(out.adv_len, sizeof(adv));
	ck_assert_ptr_eq(out.adv, buf + STATEFILE_HEADER + STATEFILE_FIXED);
	ck_assert_int_eq(memcmp(out.adv, adv, sizeof(adv)), 0);
}
END_TEST

START_TEST(test_no_space)
{
	uint8_t buf[256];

	ck_assert_int_eq(statefile_encode(&sample, buf, statefile_size(0) - 1), -ENOSPC);
}
END_TEST

START_TEST(test_encode_rejects)
{
	uint8_t buf[256];
	struct statefile_data d = sample;

	d.odometer_m = -1.0;
	ck_assert_int_eq(statefile_encode(&d, buf, sizeof(buf)), -EINVAL);
	d.odometer_m = NAN;
	ck_assert_int_eq(statefile_encode(&d, buf, sizeof(buf)), -EINVAL);
	d = sample;
	d.adv_len = 4; /* with no data */
	ck_assert_int_eq(statefile_encode(&d, buf, sizeof(buf)), -EINVAL);
}
END_TEST

/* Every single-bit flip anywhere in the image is caught (CRC-32 detects all 1-bit errors). */
START_TEST(test_every_bit_flip)
{
	uint8_t adv[40], buf[256];
	struct statefile_data in = sample, out;
	int n;

	memset(adv, 0xA5, sizeof(adv));
	in.adv = adv;
	in.adv_len = sizeof(adv);
	n = statefile_encode(&in, buf, sizeof(buf));
	ck_assert_int_gt(n, 0);
	for (int byte = 0; byte < n; byte++) {
		for (int bit = 0; bit < 8; bit++) {
			buf[byte] ^= (uint8_t)(1u << bit);
			memset(&out, 0x5a, sizeof(out));
			ck_assert_msg(statefile_decode(buf, (size_t)n, &out) < 0, "byte %d bit %d",
				      byte, bit);
			ck_assert_uint_eq(out.starts, 0x5a5a5a5a5a5a5a5aull);
			buf[byte] ^= (uint8_t)(1u << bit);
		}
	}
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), 0);
}
END_TEST

START_TEST(test_truncated_and_trailing)
{
	uint8_t buf[256];
	struct statefile_data out;
	int n = statefile_encode(&sample, buf, sizeof(buf));

	for (int len = 0; len < n; len++)
		ck_assert_int_eq(statefile_decode(buf, (size_t)len, &out), -EINVAL);
	buf[n] = 0;
	ck_assert_int_eq(statefile_decode(buf, (size_t)n + 1, &out), -EINVAL);
}
END_TEST

/* Re-seal an image with a valid CRC after changing it, to reach the checks behind the CRC. */
static void reseal(uint8_t *buf, int n)
{
	uint32_t crc = statefile_crc32(buf, (size_t)n - 4);

	for (int i = 0; i < 4; i++)
		buf[n - 4 + i] = (uint8_t)(crc >> (8 * i));
}

START_TEST(test_version_and_values)
{
	uint8_t buf[256];
	struct statefile_data out;
	int n = statefile_encode(&sample, buf, sizeof(buf));
	double neg = -5.0;
	uint64_t bits;

	buf[8] = STATEFILE_VERSION + 1;
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EPROTO);
	buf[8] = STATEFILE_VERSION;
	memcpy(&bits, &neg, sizeof(bits));
	for (int i = 0; i < 8; i++)
		buf[STATEFILE_HEADER + i] = (uint8_t)(bits >> (8 * i));
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EINVAL);
	n = statefile_encode(&sample, buf, sizeof(buf));
	buf[0] = 'X';
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EINVAL);
	n = statefile_encode(&sample, buf, sizeof(buf));
	buf[STATEFILE_HEADER + STATEFILE_FIXED - 4] = 1; /* adv_len 1 in a payload without it */
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EINVAL);
}
END_TEST

static Suite *statefile_suite(void)
{
	Suite *s = suite_create("statefile");
	TCase *tc_ok = tcase_create("roundtrip");
	TCase *tc_bad = tcase_create("damage");

	tcase_add_test(tc_ok, test_crc32_check_value);
	tcase_add_test(tc_ok, test_roundtrip_no_adv);
	tcase_add_test(tc_ok, test_roundtrip_adv);
	tcase_add_test(tc_ok, test_no_space);
	tcase_add_test(tc_bad, test_encode_rejects);
	tcase_add_test(tc_bad, test_every_bit_flip);
	tcase_add_test(tc_bad, test_truncated_and_trailing);
	tcase_add_test(tc_bad, test_version_and_values);
	suite_add_tcase(s, tc_ok);
	suite_add_tcase(s, tc_bad);
	return s;
}

CHECK_MAIN(statefile_suite)
