#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Command achieved needs the damper's status (issue 16, docs/dtc.md): without DAMPER_STATUS
# there is no verdict, not a command fault. The rear valve is stuck and the rider selects
# another mode while the feeder sends no damper status at all: the status timeouts of both
# dampers (C1180-87, C1190-87) fail, the command-not-achieved DTCs do not, and the status
# frame never shows CMD_NA0/CMD_NA1. The status back with the valve still stuck: now the
# command is not achieved (C1203-77).
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/dtc-lib.sh"

dtc_test_start stroke_f=20 stroke_r=8 speed=20 brake=0 mode=0
# tested, passed: polled (a fixed second before one read failed when the guest stalled in it)
wait_record_status C1203-77 0x41 0 30

t=$(now_s)
ctrl stop_damper=1 freeze_damper_r=1
event_time stop_damper=1 >/dev/null
# DAMPER_STATUS lost: CTL_FAULT_DAMPER_STATUS (bit 6) is bit 6 of byte 6.
wait_bytes_after 210 'bit(b[6], 6)' "$t" 10 >/dev/null || fail "no damper status fault"
ctrl mode=2
sleep 3
# CMD_NA0/1 (bits 18, 19) are bits 2 and 3 of byte 4.
if wait_bytes_after 210 'bit(b[4], 2) || bit(b[4], 3)' "$t" 0.5 >/dev/null; then
	fail "a command fault without a damper status"
fi
expect_record_status C1180-87 0x01 0x01
expect_record_status C1190-87 0x01 0x01
expect_record_status C1203-77 0x21 0 # not failed (and never since the clear)
expect_record_status C1202-77 0x21 0

t=$(now_s)
ctrl stop_damper=0
event_time stop_damper=0 >/dev/null
wait_bytes_after 210 'bit(b[4], 3)' "$t" 10 >/dev/null ||
	fail "no CMD_NA1 once the status is back with the valve stuck"
expect_record_status C1203-77 0x01 0x01
ctrl freeze_damper_r=0
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
