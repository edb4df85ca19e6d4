#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Command not achieved (issue 16, docs/dtc.md): the feeder's dampers echo suspd's DAMPER_CMD with
# a first-order lag (a working actuator); one axle's valve is then frozen (stuck) while the
# rider selects another mode. Checked from the bus: the status frame's CMD_NA1 fault bit and the
# degraded state (not safe: the rear command stays the mode's setting), DTC C1203-77 failed with
# its freeze frame read with `suspctl dtc`, the front's C1202-77 tested and passed; the valve
# freed, the fault ends (testFailed clears, failed this cycle and since the clear stay); a
# restart keeps it pending, a second failing cycle confirms it with the warning indicator.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/dtc-lib.sh"

dtc_test_start stroke_f=20 stroke_r=8 speed=20 brake=0 mode=0
resp_ms=$(effective response_ms)
[ -n "$resp_ms" ] || fail "no response_ms in suspd -n --print"

# Working dampers in comfort: both checks ran (not "not completed this cycle") and passed;
# polled (a fixed second before one read failed when the guest stalled through it).
wait_record_status C1202-77 0x41 0 30
wait_record_status C1203-77 0x41 0 30

# The rear valve sticks at comfort (5 clicks), the rider selects firm (15).
ctrl freeze_damper_r=1
event_time freeze_damper_r=1 >/dev/null
t=$(now_s)
ctrl mode=2
# Status_Fault is bytes 4-6, big-endian: CMD_NA1 (bit 19) is bit 3 of byte 4; Status_FsState
# the top 3 bits of byte 1 (2 = degraded).
ts=$(wait_bytes_after 210 'bit(b[4], 3) && int(b[1] / 32) == 2' "$t" 10) ||
	fail "no CMD_NA1 fault bit with the degraded state"
echo "figure: command not achieved seen $(ms "$t" "$ts") ms after the mode request (response ${resp_ms} ms)"
# Degraded, not safe: the rear is still commanded firm (DamperCmd_R_CompLS, byte 5, 0.5 click).
wait_bytes_after 200 'b[5] == 30' "$ts" 10 >/dev/null || fail "the rear command left firm (15)"
if wait_bytes_after 210 'bit(b[4], 2)' "$t" 0.5 >/dev/null; then
	fail "the front (CMD_NA0) is reported too"
fi
expect_record_status C1203-77 0x27 0x27 # TF | TFTOC | PDTC | TFSLC
expect_record_status C1202-77 0x21 0
dtc show C1203-77 --json >"$T/show.json" || fail "dtc show failed"
cat "$T/show.json"
# (at least one: a loaded host can stall the feeder past the damper status timeout, and the
# fault then starts again)
[ "$(field "$T/show.json" occurrences)" -ge 1 ] || fail "no occurrence"
[ "$(field "$T/show.json" freeze_frame.mode_name)" = firm ] || fail "freeze frame mode not firm"
speed=$(field "$T/show.json" freeze_frame.speed_kph)
echo "$speed" | awk '{ exit !($1 > 19 && $1 < 21) }' || fail "freeze frame speed $speed, not 20"
dtc show C1203-77 | sed 's/^/  /'
dtc read | grep -q "C1203-77" || fail "C1203-77 not in the text list"

# The valve moves again: the fault ends after the response time inside.
t=$(now_s)
ctrl freeze_damper_r=0
wait_bytes_after 210 '!bit(b[4], 3) && int(b[1] / 32) == 1' "$t" 10 >/dev/null ||
	fail "the fault did not end with the valve free"
expect_record_status C1203-77 0x23 0x22 # TFTOC | TFSLC, no longer failed

# A clean stop ends cycle 1; cycle 2 keeps it pending; failing again confirms it (a warning DTC).
daemon_stop TERM || fail "exit status $? after SIGTERM"
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame_after "$OK_ST" "$(now_s)" 15 >/dev/null || fail "not ok after the restart"
wait_record_status C1203-77 0xFF 0x24 30 # PDTC | TFSLC (tested, passed this cycle)
# Back to comfort before the valve sticks: the feeder's request applied, suspd's rear command at
# comfort (5 clicks), then a second for the feeder's valve to follow it (a fixed second alone
# let a stalled guest freeze the valve at firm, and firm then was no fault).
ctrl mode=0
t=$(event_time mode=0)
wait_bytes_after 200 'b[5] == 10' "$t" 10 >/dev/null || fail "the rear command is not comfort (5)"
sleep 1
t=$(now_s)
ctrl freeze_damper_r=1 mode=2
wait_bytes_after 210 'bit(b[4], 3)' "$t" 10 >/dev/null || fail "no CMD_NA1 in cycle 2"
expect_record_status C1203-77 0xFF 0xAF # TF | TFTOC | PDTC | CDTC | TFSLC | WIR
dtc show C1203-77 --json >"$T/show.json" || fail "dtc show failed"
[ "$(field "$T/show.json" occurrences)" -ge 2 ] || fail "fewer than 2 occurrences"
[ "$(field "$T/show.json" last_cycle)" -eq 2 ] || fail "last failure not in cycle 2"
ctrl freeze_damper_r=0
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
