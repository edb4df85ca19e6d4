/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/statefile: the CRC-32 check value, a round trip with and without an
 * advisory blob, the exact layout of the header, and the rejection of every kind of damage
 * (truncation, trailing bytes, any flipped bit, another version, a wrong magic, impossible
 * values), with nothing written on failure; version 2's records (round trip, unknown tags
 * skipped, a torn record rejected) and a version 1 file of the first release
 * (tests/data/statefile-v1.bin) still loading.
 */
#include "tests/unit/check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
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

START_TEST(test_records_roundtrip)
{
	static const uint8_t adv[3] = { 9, 8, 7 }, dtc[5] = { 1, 2, 3, 4, 5 }, other[2] = { 6, 6 };
	uint8_t buf[512];
	struct statefile_data in = sample, out;
	const struct statefile_record *r;
	int n;

	in.adv = adv;
	in.adv_len = sizeof(adv);
	in.rec[0] = (struct statefile_record){ 77, other, sizeof(other) }; /* a later release's */
	in.rec[1] = (struct statefile_record){ STATEFILE_TAG_DTC, dtc, sizeof(dtc) };
	in.n_rec = 2;
	n = statefile_encode(&in, buf, sizeof(buf));
	ck_assert_int_eq(
		n, (int)(statefile_size(3) + statefile_record_size(2) + statefile_record_size(5)));
	ck_assert_int_eq(statefile_encode(&in, buf, (size_t)n - 1), -ENOSPC);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), 0);
	ck_assert_uint_eq(out.adv_len, 3);
	ck_assert_int_eq(memcmp(out.adv, adv, 3), 0);
	ck_assert_uint_eq(out.n_rec, 2);
	r = statefile_find(&out, STATEFILE_TAG_DTC);
	ck_assert_ptr_nonnull(r);
	ck_assert_uint_eq(r->len, 5);
	ck_assert_int_eq(memcmp(r->data, dtc, 5), 0);
	ck_assert_ptr_null(statefile_find(&out, 3));
	/* a record without data, or too many records, does not encode */
	in.rec[1].data = NULL;
	ck_assert_int_eq(statefile_encode(&in, buf, sizeof(buf)), -EINVAL);
	in.rec[1].data = dtc;
	in.n_rec = STATEFILE_REC_MAX + 1;
	ck_assert_int_eq(statefile_encode(&in, buf, sizeof(buf)), -EINVAL);
}
END_TEST

START_TEST(test_record_torn)
{
	static const uint8_t dtc[5] = { 1, 2, 3, 4, 5 };
	uint8_t buf[512];
	struct statefile_data in = sample, out = { .starts = 42 };
	int n;
	size_t rec_off = statefile_size(0) - 4;

	in.rec[0] = (struct statefile_record){ STATEFILE_TAG_DTC, dtc, sizeof(dtc) };
	in.n_rec = 1;
	n = statefile_encode(&in, buf, sizeof(buf));
	buf[rec_off + 4] = 6; /* the record claims one byte more than the payload has */
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EINVAL);
	n = statefile_encode(&in, buf, sizeof(buf));
	buf[rec_off + 2] = 1; /* reserved bytes not 0 */
	reseal(buf, n);
	ck_assert_int_eq(statefile_decode(buf, (size_t)n, &out), -EINVAL);
	ck_assert_uint_eq(out.starts, 42);
}
END_TEST

/* A file the first release wrote (version 1, no records; the same values as `sample` but
 * with a 5-byte advisory blob 1..5) still loads. */
START_TEST(test_version1_file)
{
	const char *dir = getenv("SUSPD_TEST_DATA");
	char path[512];
	uint8_t buf[512];
	struct statefile_data out;
	size_t n;
	FILE *f;

	snprintf(path, sizeof(path), "%s/statefile-v1.bin", dir ? dir : "tests/data");
	f = fopen(path, "rb");
	ck_assert_ptr_nonnull(f);
	n = fread(buf, 1, sizeof(buf), f);
	fclose(f);
	ck_assert_uint_eq(buf[8], 1);
	ck_assert_int_eq(statefile_decode(buf, n, &out), 0);
	ck_assert_double_eq(out.odometer_m, 12345.5);
	ck_assert_uint_eq(out.mode_switches, 7);
	ck_assert_uint_eq(out.starts, 3);
	ck_assert_uint_eq(out.run_time_s, 3600);
	ck_assert_uint_eq(out.rx_frames, 1000);
	ck_assert_uint_eq(out.rx_ignored, 4);
	ck_assert_uint_eq(out.adv_len, 5);
	ck_assert_uint_eq(out.adv[4], 5);
	ck_assert_uint_eq(out.n_rec, 0);
	/* version 1 has no records: bytes after the advisory blob are damage */
	buf[STATEFILE_HEADER + STATEFILE_FIXED - 4] = 4;
	reseal(buf, (int)n);
	ck_assert_int_eq(statefile_decode(buf, n, &out), -EINVAL);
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
	tcase_add_test(tc_ok, test_records_roundtrip);
	tcase_add_test(tc_ok, test_version1_file);
	tcase_add_test(tc_bad, test_record_torn);
	tcase_add_test(tc_bad, test_encode_rejects);
	tcase_add_test(tc_bad, test_every_bit_flip);
	tcase_add_test(tc_bad, test_truncated_and_trailing);
	tcase_add_test(tc_bad, test_version_and_values);
	suite_add_tcase(s, tc_ok);
	suite_add_tcase(s, tc_bad);
	return s;
}

CHECK_MAIN(statefile_suite)
