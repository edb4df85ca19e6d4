/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of map/busstate: every transition of the bus error state at exact times, from
 * error frames as the kernel sends them (<linux/can/error.h>), with a 100 ms restart delay.
 */
#include "map/busstate.h"

#include "tests/unit/check_main.h"
#include <stdint.h>
#include <stdlib.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include "core/ctl.h"

#define DELAY_US 100000u

static struct busstate st;

static void setup(void)
{
	busstate_init(&st, true, DELAY_US);
}

/* An error frame of classes `cls` with the controller byte data[1] = ctrl, at t_us. */
static unsigned int err(uint32_t cls, uint8_t ctrl, uint64_t t_us)
{
	uint8_t data[CAN_ERR_DLC] = { 0, ctrl };

	return busstate_on_error_frame(&st, CAN_ERR_FLAG | cls, data, sizeof(data), t_us);
}

START_TEST(test_init)
{
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
	ck_assert_uint_eq(busstate_next_us(&st), 0);
	ck_assert_uint_eq(busstate_check_hold(&st, 5000000), 0);
	ck_assert(!busstate_restart_due(&st, 5000000));
	ck_assert_uint_eq(busstate_on_data_frame(&st), 0);
	ck_assert_uint_eq(BUSSTATE_HOLD_US, 1000000);
}
END_TEST

/* Error active -> warning -> passive -> bus-off, each reported once. */
START_TEST(test_active_warning_passive_bus_off)
{
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, 1000000), BUSSTATE_EV_WARNING);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_WARNING);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, 1100000), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_WARNING);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 1200000), BUSSTATE_EV_PASSIVE);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, 1300000), 0);
	/* a warning report while passive keeps passive (and renews its hold) */
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, 1400000), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
	ck_assert_uint_eq(busstate_next_us(&st), 0);
	ck_assert_uint_eq(err(CAN_ERR_BUSOFF, 0, 1500000), BUSSTATE_EV_BUS_OFF);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OFF);
	ck_assert_uint_eq(busstate_next_us(&st), 1500000 + DELAY_US);
	/* bus-off lasts: another report neither logs again nor moves the restart */
	ck_assert_uint_eq(err(CAN_ERR_BUSOFF, 0, 1550000), 0);
	ck_assert_uint_eq(busstate_next_us(&st), 1500000 + DELAY_US);
	/* nor does the hold end it */
	ck_assert_uint_eq(busstate_check_hold(&st, 2400000), BUSSTATE_EV_ACTIVE);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OFF);
}
END_TEST

/* Passive (and warning) end exactly BUSSTATE_HOLD_US after the last report. */
START_TEST(test_hold)
{
	err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, 2000000);
	ck_assert_uint_eq(busstate_check_hold(&st, 2999999), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
	/* renewed at 2.5 s: now it ends at 3.5 s */
	err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 2500000);
	ck_assert_uint_eq(busstate_check_hold(&st, 3000000), 0);
	ck_assert_uint_eq(busstate_check_hold(&st, 3499999), 0);
	ck_assert_uint_eq(busstate_check_hold(&st, 3500000), BUSSTATE_EV_ACTIVE);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
	ck_assert_uint_eq(busstate_check_hold(&st, 3500001), 0); /* once */
	/* warning the same way */
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, 4000000), BUSSTATE_EV_WARNING);
	ck_assert_uint_eq(busstate_check_hold(&st, 4999999), 0);
	ck_assert_uint_eq(busstate_check_hold(&st, 5000000), BUSSTATE_EV_ACTIVE);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
}
END_TEST

/* The restart is due once, at bus-off + the delay. */
START_TEST(test_restart_after_delay)
{
	err(CAN_ERR_BUSOFF, 0, 7000000);
	ck_assert_uint_eq(busstate_next_us(&st), 7100000);
	ck_assert(!busstate_restart_due(&st, 7099999));
	ck_assert(busstate_restart_due(&st, 7100000));
	ck_assert_uint_eq(busstate_next_us(&st), 0);
	ck_assert(!busstate_restart_due(&st, 7100001));
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OFF); /* until the controller says so */
	ck_assert_uint_eq(err(CAN_ERR_RESTARTED, 0, 7150000), BUSSTATE_EV_RESTARTED);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
	/* a restart report outside bus-off only clears the error level */
	err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, 7200000);
	ck_assert_uint_eq(err(CAN_ERR_RESTARTED, 0, 7300000), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
}
END_TEST

/* Without restart_on_bus_off nothing is scheduled; a reload's new settings apply to the next
 * bus-off. */
START_TEST(test_no_restart)
{
	busstate_init(&st, false, DELAY_US);
	ck_assert_uint_eq(err(CAN_ERR_BUSOFF, 0, 1000000), BUSSTATE_EV_BUS_OFF);
	ck_assert_uint_eq(busstate_next_us(&st), 0);
	ck_assert(!busstate_restart_due(&st, 9000000));
	busstate_set_restart(&st, true, 50000);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OFF); /* the state is kept */
	busstate_on_data_frame(&st);
	err(CAN_ERR_BUSOFF, 0, 2000000);
	ck_assert_uint_eq(busstate_next_us(&st), 2050000);
}
END_TEST

/* A data frame after bus-off: the bus is back, the restart is cancelled; the error level that
 * was there before bus-off stays until its hold ends. */
START_TEST(test_data_frame_after_bus_off)
{
	err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, 1000000);
	err(CAN_ERR_BUSOFF, 0, 1200000);
	ck_assert_uint_eq(busstate_on_data_frame(&st), BUSSTATE_EV_RECEIVES);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
	ck_assert_uint_eq(busstate_next_us(&st), 0);
	ck_assert(!busstate_restart_due(&st, 1300000));
	ck_assert_uint_eq(busstate_on_data_frame(&st), 0);
	ck_assert_uint_eq(busstate_check_hold(&st, 2000000), BUSSTATE_EV_ACTIVE);
}
END_TEST

/* Classes in one frame are taken in order: bus-off and a passive report together. */
START_TEST(test_bus_off_and_passive_in_one_frame)
{
	ck_assert_uint_eq(err(CAN_ERR_BUSOFF | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 1000000),
			  BUSSTATE_EV_BUS_OFF | BUSSTATE_EV_PASSIVE);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OFF);
	ck_assert_uint_eq(busstate_on_data_frame(&st), BUSSTATE_EV_RECEIVES);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
}
END_TEST

/* An RX overflow is reported (every time: each is a receive loss) but changes no level and does
 * not renew the hold; TX overflow, bus and protocol errors change nothing; a controller report
 * without its data byte is ignored. */
START_TEST(test_rx_overflow_and_others)
{
	static const uint8_t one[1] = { CAN_ERR_CRTL_RX_OVERFLOW };

	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, 1000000),
			  BUSSTATE_EV_RX_OVERFLOW);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, 1000001),
			  BUSSTATE_EV_RX_OVERFLOW);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_OVERFLOW, 1000000), 0);
	ck_assert_uint_eq(err(CAN_ERR_PROT | CAN_ERR_BUSERROR | CAN_ERR_ACK, 0, 1000000), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
	ck_assert_uint_eq(
		err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_RX_PASSIVE, 2000000),
		BUSSTATE_EV_RX_OVERFLOW | BUSSTATE_EV_PASSIVE);
	ck_assert_uint_eq(err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, 2900000),
			  BUSSTATE_EV_RX_OVERFLOW);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_ERROR_PASSIVE);
	ck_assert_uint_eq(busstate_check_hold(&st, 3000000), BUSSTATE_EV_ACTIVE);
	ck_assert_uint_eq(
		busstate_on_error_frame(&st, CAN_ERR_FLAG | CAN_ERR_CRTL, one, 1, 4000000), 0);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
}
END_TEST

/* A reopened interface starts error active, out of bus-off. */
START_TEST(test_reopened)
{
	err(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, 1000000);
	err(CAN_ERR_BUSOFF, 0, 1100000);
	busstate_reopened(&st);
	ck_assert_uint_eq(busstate_level(&st), CTL_BUS_OK);
	ck_assert_uint_eq(busstate_on_data_frame(&st), 0);
}
END_TEST

static Suite *busstate_suite(void)
{
	Suite *s = suite_create("busstate");
	TCase *tc = tcase_create("transitions");

	tcase_add_checked_fixture(tc, setup, NULL);
	tcase_add_test(tc, test_init);
	tcase_add_test(tc, test_active_warning_passive_bus_off);
	tcase_add_test(tc, test_hold);
	tcase_add_test(tc, test_restart_after_delay);
	tcase_add_test(tc, test_no_restart);
	tcase_add_test(tc, test_data_frame_after_bus_off);
	tcase_add_test(tc, test_bus_off_and_passive_in_one_frame);
	tcase_add_test(tc, test_rx_overflow_and_others);
	tcase_add_test(tc, test_reopened);
	suite_add_tcase(s, tc);
	return s;
}

CHECK_MAIN(busstate_suite)
