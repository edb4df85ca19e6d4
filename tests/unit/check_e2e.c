/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of core/e2e: the CRC check values, the profile-1 vectors of issue 3 and every
 * receiver state. Time is passed as numbers.
 */
#include "core/e2e.h"

#include "tests/unit/check_main.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>

static const uint8_t check_str[] = "123456789";

START_TEST(test_crc_check_values)
{
	ck_assert_uint_eq(e2e_crc8_j1850(check_str, 9), 0x4B);
	ck_assert_uint_eq(e2e_crc8_h2f(check_str, 9), 0xDF);
	/* chaining the raw update gives the same as one call */
	uint8_t c = e2e_crc8_j1850_update(0xFF, check_str, 4);
	c = e2e_crc8_j1850_update(c, check_str + 4, 5);
	ck_assert_uint_eq(c ^ 0xFF, 0x4B);
	/* empty input: init xor out */
	ck_assert_uint_eq(e2e_crc8_j1850(check_str, 0), 0x00);
}
END_TEST

static struct e2e_p1_config p1_cfg(void)
{
	return (struct e2e_p1_config){
		.data_id = 0x123,
		.id_mode = E2E_P1_ID_BOTH,
		.max_delta_counter = 3,
		.len_bytes = 8,
		.crc_offset_bits = 0,
		.counter_offset_bits = 8,
		.timeout_us = 30000,
	};
}

START_TEST(test_p1_vectors)
{
	static const struct {
		uint8_t counter, crc;
	} vec[] = { { 0, 0xCC }, { 1, 0x91 } };
	struct e2e_p1_config cfg = p1_cfg();

	ck_assert_int_eq(e2e_p1_config_check(&cfg), 0);
	for (size_t i = 0; i < sizeof(vec) / sizeof(vec[0]); i++) {
		uint8_t frame[8] = { 0 };
		uint8_t ctr = vec[i].counter;

		ck_assert_int_eq(e2e_p1_protect(&cfg, frame, sizeof(frame), &ctr), 0);
		ck_assert_uint_eq(frame[0], vec[i].crc);
		ck_assert_uint_eq(frame[1], vec[i].counter);
		ck_assert_uint_eq(ctr, vec[i].counter + 1);
		for (int b = 2; b < 8; b++)
			ck_assert_uint_eq(frame[b], 0);
	}
}
END_TEST

START_TEST(test_p1_counter_wrap_and_modes)
{
	struct e2e_p1_config cfg = p1_cfg();
	uint8_t frame[8] = { 0 };
	uint8_t ctr = 14;

	ck_assert_int_eq(e2e_p1_protect(&cfg, frame, 8, &ctr), 0);
	ck_assert_uint_eq(ctr, 0);
	ctr = 15;
	ck_assert_int_eq(e2e_p1_protect(&cfg, frame, 8, &ctr), -EINVAL);
	ctr = 0;
	ck_assert_int_eq(e2e_p1_protect(&cfg, frame, 7, &ctr), -EINVAL);

	/* the alternating mode uses the low byte on even counters, high byte on odd */
	struct e2e_p1_config alt = cfg, low = cfg;
	alt.id_mode = E2E_P1_ID_ALT;
	low.id_mode = E2E_P1_ID_LOW;
	memset(frame, 0, sizeof(frame));
	uint8_t even = e2e_p1_crc(&alt, frame);
	ck_assert_uint_eq(even, e2e_p1_crc(&low, frame));
	frame[1] = 1;
	uint8_t odd = e2e_p1_crc(&alt, frame);
	uint8_t expect = e2e_crc8_j1850_update(0x00, (const uint8_t[]){ 0x01 }, 1);
	expect = e2e_crc8_j1850_update(expect, frame + 1, 7);
	ck_assert_uint_eq(odd, expect);

	/* counter in the high nibble */
	struct e2e_p1_config hi = cfg;
	hi.counter_offset_bits = 12;
	memset(frame, 0, sizeof(frame));
	ctr = 5;
	ck_assert_int_eq(e2e_p1_protect(&hi, frame, 8, &ctr), 0);
	ck_assert_uint_eq(frame[1], 0x50);
}
END_TEST

START_TEST(test_p1_config_check)
{
	struct e2e_p1_config c = p1_cfg();

	c.crc_offset_bits = 8; /* same byte as the counter */
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
	c = p1_cfg();
	c.crc_offset_bits = 64;
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
	c = p1_cfg();
	c.counter_offset_bits = 6;
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
	c = p1_cfg();
	c.max_delta_counter = 0;
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
	c = p1_cfg();
	c.id_mode = 7;
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
	c = p1_cfg();
	c.len_bytes = 1;
	ck_assert_int_eq(e2e_p1_config_check(&c), -EINVAL);
}
END_TEST

static void make(const struct e2e_p1_config *cfg, uint8_t *frame, uint8_t counter, uint8_t v)
{
	memset(frame, 0, 8);
	frame[2] = v;
	ck_assert_int_eq(e2e_p1_protect(cfg, frame, 8, &counter), 0);
}

START_TEST(test_p1_receiver_states)
{
	struct e2e_p1_config cfg = p1_cfg();
	struct e2e_p1_rx rx;
	uint8_t f[8];
	uint64_t t = 1000;

	e2e_p1_rx_init(&rx);
	/* nothing received yet: no timeout to report */
	ck_assert_int_eq(e2e_p1_poll(&cfg, &rx, 1000000), E2E_STATUS_NONE);

	make(&cfg, f, 7, 1);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t), E2E_STATUS_OK); /* first: sync */
	make(&cfg, f, 8, 2);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_OK);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_REPEATED);
	make(&cfg, f, 10, 3); /* 9 lost */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_LOST);
	make(&cfg, f, 13, 3); /* 11, 12 lost: delta 3 = max_delta */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_LOST);
	make(&cfg, f, 14, 3);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_OK);
	make(&cfg, f, 0, 3); /* wrap 14 -> 0 */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_OK);
	make(&cfg, f, 4, 3); /* delta 4 > max_delta 3 */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_WRONG_SEQUENCE);
	make(&cfg, f, 5, 3); /* resynchronised on 4 */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_OK);
	/* corrupt one data bit */
	make(&cfg, f, 6, 3);
	f[5] ^= 0x10;
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_CRC_ERROR);
	/* a different data id gives a CRC error */
	struct e2e_p1_config other = cfg;
	other.data_id = 0x124;
	make(&other, f, 6, 3);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t += 10000), E2E_STATUS_CRC_ERROR);
	/* a short frame */
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 7, t), E2E_STATUS_CRC_ERROR);
	/* counter 15 with a matching CRC */
	memset(f, 0, 8);
	f[1] = 15;
	f[0] = e2e_p1_crc(&cfg, f);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, t), E2E_STATUS_WRONG_SEQUENCE);

	/* timeout: exactly at last_ok + timeout, not one microsecond before */
	uint64_t last_ok = rx.last_ok_us;
	ck_assert_int_eq(e2e_p1_poll(&cfg, &rx, last_ok + cfg.timeout_us - 1), E2E_STATUS_NONE);
	ck_assert_int_eq(e2e_p1_poll(&cfg, &rx, last_ok + cfg.timeout_us), E2E_STATUS_TIMEOUT);
	ck_assert_int_eq(e2e_p1_poll(&cfg, &rx, last_ok + cfg.timeout_us + 1), E2E_STATUS_NONE);
	/* after a timeout any counter resynchronises */
	make(&cfg, f, 11, 3);
	ck_assert_int_eq(e2e_p1_check(&cfg, &rx, f, 8, last_ok + 40000), E2E_STATUS_OK);

	ck_assert_uint_eq(rx.n_ok, 6);
	ck_assert_uint_eq(rx.n_repeated, 1);
	ck_assert_uint_eq(rx.n_lost, 2);
	ck_assert_uint_eq(rx.n_wrong_seq, 2);
	ck_assert_uint_eq(rx.n_crc, 3);
	ck_assert_uint_eq(rx.n_timeout, 1);
	ck_assert_str_eq(e2e_status_name(E2E_STATUS_LOST), "lost");
	ck_assert_str_eq(e2e_status_name(99), "unknown");
}
END_TEST

/* Every single-bit error in a protected 8-byte frame is detected. */
START_TEST(test_p1_single_bit_errors)
{
	struct e2e_p1_config cfg = p1_cfg();
	uint8_t f[8] = { 0, 0, 0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC };
	uint8_t ctr = 3;

	ck_assert_int_eq(e2e_p1_protect(&cfg, f, 8, &ctr), 0);
	for (int bit = 0; bit < 64; bit++) {
		struct e2e_p1_rx rx;
		uint8_t g[8];

		e2e_p1_rx_init(&rx);
		memcpy(g, f, 8);
		g[bit / 8] ^= (uint8_t)(1u << (bit % 8));
		enum e2e_status s = e2e_p1_check(&cfg, &rx, g, 8, 0);
		/* a flipped counter bit may still leave a valid CRC only if the CRC misses it */
		ck_assert_int_eq(s, E2E_STATUS_CRC_ERROR);
	}
}
END_TEST

static Suite *e2e_suite(void)
{
	Suite *s = suite_create("e2e");
	TCase *tc = tcase_create("crc");

	tcase_add_test(tc, test_crc_check_values);
	suite_add_tcase(s, tc);
	tc = tcase_create("profile1");
	tcase_add_test(tc, test_p1_vectors);
	tcase_add_test(tc, test_p1_counter_wrap_and_modes);
	tcase_add_test(tc, test_p1_config_check);
	tcase_add_test(tc, test_p1_receiver_states);
	tcase_add_test(tc, test_p1_single_bit_errors);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(e2e_suite)
