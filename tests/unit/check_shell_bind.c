/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of shell/bind at run time, over the shipped configuration and DBC: received
 * payloads become ctl_inputs samples (both byte orders, flags, E2E results, wrong lengths),
 * and ctl_output becomes the command, status and counters payloads with the layout of
 * dbc/suspension.dbc (E2E counter and CRC on the command, the safe command, wrapping counters).
 */
#include <check.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "core/e2e.h"
#include "shell/bind.h"
#include "shell/conf.h"

static struct conf conf_buf;
static struct bind b;
static struct ctl_inputs in;

static void setup(void)
{
	struct conf_errors e;

	memset(&e, 0, sizeof(e));
	ck_assert_int_eq(conf_load("config/suspd.conf", &conf_buf, &e), 0);
	ck_assert_msg(bind_load(&conf_buf, &b, &e) == 0, "%s", e.text);
	ctl_inputs_clear(&in);
}

static void teardown(void)
{
	bind_free(&b);
}

/* A front stroke frame as the sensor sends it: CRC byte 0, counter nibble, travel LE. */
static void stroke_f(uint8_t *p, double mm, uint8_t counter, bool invalid)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x100, false);
	unsigned int raw = (unsigned int)(mm / 0.01 + 0.5);

	memset(p, 0, 4);
	p[1] = invalid ? 0x10 : 0;
	p[2] = (uint8_t)raw;
	p[3] = (uint8_t)(raw >> 8);
	ck_assert_int_eq(e2e_p1_protect(&rm->e2e, p, 4, &counter), 0);
}

START_TEST(test_rx_stroke_intel_e2e)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x100, false);
	struct bind_svc svc = { .seen = false };
	uint32_t ovf = 0;
	uint8_t p[4];

	ck_assert_ptr_nonnull(rm);
	stroke_f(p, 31.25, 0, false);
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 1000, &in, &svc, &ovf), 0);
	stroke_f(p, 31.5, 1, true);
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 3000, &in, &svc, &ovf), 0);
	stroke_f(p, 32.0, 2, false);
	p[0] ^= 1; /* corrupt the CRC */
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 5000, &in, &svc, &ovf), 0);
	stroke_f(p, 32.0, 2, false);
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 7000, &in, &svc, &ovf), 0);
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 9000, &in, &svc, &ovf), 0); /* repeated */
	ck_assert_uint_eq(in.n_stroke[0], 5);
	ck_assert_double_eq_tol(in.stroke[0][0].value, 31.25, 1e-9);
	ck_assert_uint_eq(in.stroke[0][0].rx_us, 1000);
	ck_assert_uint_eq(in.stroke[0][0].e2e_status, E2E_STATUS_OK);
	ck_assert_uint_eq(in.stroke[0][0].flags, 0);
	ck_assert_uint_eq(in.stroke[0][1].flags, CTL_SAMPLE_INVALID);
	ck_assert_uint_eq(in.stroke[0][2].e2e_status, E2E_STATUS_CRC_ERROR);
	/* Counter 1 -> 2: the frame with the bad CRC did not count. */
	ck_assert_uint_eq(in.stroke[0][3].e2e_status, E2E_STATUS_OK);
	ck_assert_uint_eq(in.stroke[0][4].e2e_status, E2E_STATUS_REPEATED);
	ck_assert_uint_eq(ovf, 0);
	ck_assert(!svc.seen);
}
END_TEST

START_TEST(test_rx_stroke_motorola)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x101, false);
	struct bind_svc svc = { .seen = false };
	uint8_t counter = 0, p[4] = { 0, 0, 0x0B, 0xB8 }; /* 3000 * 0.01 = 30 mm, big-endian */
	uint32_t ovf = 0;

	ck_assert_ptr_nonnull(rm);
	ck_assert(rm->has_stroke);
	ck_assert_int_eq(e2e_p1_protect(&rm->e2e, p, 4, &counter), 0);
	ck_assert_int_eq(bind_rx_apply(rm, p, 4, 10, &in, &svc, &ovf), 0);
	ck_assert_uint_eq(in.n_stroke[1], 1);
	ck_assert_double_eq_tol(in.stroke[1][0].value, 30.0, 1e-9);
	ck_assert_uint_eq(in.stroke[1][0].e2e_status, E2E_STATUS_OK);
}
END_TEST

START_TEST(test_rx_wrong_length)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x100, false);
	struct bind_svc svc = { .seen = false };
	uint8_t p[8] = { 0 };
	uint32_t ovf = 0;

	ck_assert_int_eq(bind_rx_apply(rm, p, 3, 10, &in, &svc, &ovf), -EMSGSIZE);
	ck_assert_int_eq(bind_rx_apply(rm, p, 8, 10, &in, &svc, &ovf), -EMSGSIZE);
	ck_assert_uint_eq(in.n_stroke[0], 0);
}
END_TEST

START_TEST(test_rx_multi_role_message)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x150, false);
	struct bind_svc svc = { .seen = false };
	uint8_t p[8] = { 20, 22, 30, 32, 0x02, 0, 0, 7 }; /* F 10 clicks, R 15, rear fault */
	uint32_t ovf = 0;

	ck_assert_ptr_nonnull(rm);
	ck_assert(!rm->has_stroke);
	ck_assert_int_eq(bind_rx_apply(rm, p, 8, 10, &in, &svc, &ovf), 0);
	ck_assert_uint_eq(in.n_damper[0], 1);
	ck_assert_uint_eq(in.n_damper[1], 1);
	ck_assert_double_eq_tol(in.damper[0][0].value, 10.0, 1e-9);
	ck_assert_double_eq_tol(in.damper[1][0].value, 15.0, 1e-9);
	ck_assert_uint_eq(in.damper[0][0].flags, 0);
	ck_assert_uint_eq(in.damper[1][0].flags, CTL_SAMPLE_FAULT);
	ck_assert_uint_eq(in.damper[0][0].e2e_status, E2E_STATUS_NONE);
}
END_TEST

START_TEST(test_rx_overflow_counted)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x121, false);
	struct bind_svc svc = { .seen = false };
	uint8_t p[3] = { 1, 0, 0 };
	uint32_t ovf = 0;

	for (int i = 0; i < CTL_IN_MAX_OTHER + 3; i++)
		ck_assert_int_eq(bind_rx_apply(rm, p, 3, (uint64_t)i, &in, &svc, &ovf), 0);
	ck_assert_uint_eq(in.n_brake, CTL_IN_MAX_OTHER);
	ck_assert_uint_eq(ovf, 3);
}
END_TEST

START_TEST(test_rx_service_request)
{
	struct bind_rx_msg *rm = bind_rx_find(&b, 0x170, false);
	struct bind_svc svc = { .seen = false };
	uint8_t p[8] = { 1, 0, 42, 0, 0, 0, 0, 0 };
	uint32_t ovf = 0;

	ck_assert_ptr_nonnull(rm);
	ck_assert_int_eq(bind_rx_apply(rm, p, 8, 10, &in, &svc, &ovf), 0);
	ck_assert(svc.seen);
	ck_assert_uint_eq(svc.cmd, 1);
	ck_assert_uint_eq(svc.seq, 42);
}
END_TEST

START_TEST(test_tx_command)
{
	struct ctl_output o;
	struct e2e_p1_rx rx;
	uint8_t p[8];

	memset(&o, 0, sizeof(o));
	o.mode_sel = CTL_MODE_AUTO;
	o.axle[0].cmd = (struct ctl_setting){ 5.0, 4.0, 6.0 };
	o.axle[1].cmd = (struct ctl_setting){ 20.0, 19.5, 0.0 };
	e2e_p1_rx_init(&rx);
	for (int i = 0; i < 20; i++) {
		ck_assert_int_eq(bind_build_command(&b, &o, p), 8);
		ck_assert_uint_eq(p[1] & 0x0F, (unsigned)(i % 15));
		ck_assert_uint_eq(p[1] >> 4, CTL_MODE_AUTO);
		ck_assert_uint_eq(
			e2e_p1_check(&b.tx[CONF_FRAME_COMMAND].e2e, &rx, p, 8, (uint64_t)i * 10000),
			E2E_STATUS_OK);
	}
	ck_assert_uint_eq(p[2], 10);
	ck_assert_uint_eq(p[3], 8);
	ck_assert_uint_eq(p[4], 12);
	ck_assert_uint_eq(p[5], 40);
	ck_assert_uint_eq(p[6], 39);
	ck_assert_uint_eq(p[7], 0);
	ck_assert_int_eq(bind_build_safe_command(&b, 2, p), 8);
	for (int i = 2; i < 8; i++)
		ck_assert_uint_eq(p[i], 24); /* 12 clicks */
	ck_assert_uint_eq(p[1] >> 4, 2);
}
END_TEST

START_TEST(test_tx_status_layout)
{
	struct ctl_output o;
	uint8_t p[8];

	memset(&o, 0, sizeof(o));
	o.mode = 1;
	o.mode_sel = CTL_MODE_AUTO;
	o.fs_state = CTL_FS_SAFE;
	o.road_class = 255;
	o.reason = CTL_REASON_FAILSAFE | CTL_REASON_AUTO;
	o.fault = CTL_FAULT_STROKE0 | CTL_FAULT_E2E;
	ck_assert_int_eq(bind_build_status(&b, &o, p), 8);
	ck_assert_uint_eq(p[0], 0x1F);		     /* mode 1, selected 15 */
	ck_assert_uint_eq(p[1], (3u << 5) | 15u);    /* safe, road class unknown */
	ck_assert_uint_eq(p[2] << 8 | p[3], 0x0101); /* reason, big-endian */
	ck_assert_uint_eq(p[4] << 16 | p[5] << 8 | p[6], 0x010001);
	ck_assert_uint_eq(p[7], 0);
	ck_assert_int_eq(bind_build_status(&b, &o, p), 8);
	ck_assert_uint_eq(p[7], 1); /* alive */
}
END_TEST

START_TEST(test_tx_counters_wrap)
{
	struct bind_counters c = { .rx_frames = 65537,
				   .rx_drops = 4095,
				   .tx_drops = 4096,
				   .rx_ignored = 3,
				   .mode_switches = 4097 };
	uint8_t p[8];
	uint64_t v = 0;

	ck_assert_int_eq(bind_build_counters(&b, &c, p), 8);
	for (int i = 7; i >= 0; i--)
		v = v << 8 | p[i];
	ck_assert_uint_eq(v & 0xFFFF, 1);
	ck_assert_uint_eq((v >> 16) & 0xFFF, 4095);
	ck_assert_uint_eq((v >> 28) & 0xFFF, 0);
	ck_assert_uint_eq((v >> 40) & 0xFFF, 3);
	ck_assert_uint_eq((v >> 52) & 0xFFF, 1);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("shell_bind");
	TCase *rx = tcase_create("rx");
	TCase *tx = tcase_create("tx");
	SRunner *sr;
	int failed;

	tcase_add_checked_fixture(rx, setup, teardown);
	tcase_add_checked_fixture(tx, setup, teardown);
	tcase_add_test(rx, test_rx_stroke_intel_e2e);
	tcase_add_test(rx, test_rx_stroke_motorola);
	tcase_add_test(rx, test_rx_wrong_length);
	tcase_add_test(rx, test_rx_multi_role_message);
	tcase_add_test(rx, test_rx_overflow_counted);
	tcase_add_test(rx, test_rx_service_request);
	tcase_add_test(tx, test_tx_command);
	tcase_add_test(tx, test_tx_status_layout);
	tcase_add_test(tx, test_tx_counters_wrap);
	suite_add_tcase(s, rx);
	suite_add_tcase(s, tx);
	sr = srunner_create(s);
	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
