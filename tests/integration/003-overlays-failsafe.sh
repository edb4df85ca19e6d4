#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Inputs -> commands, on the bus, with the shipped configuration (timing relaxed for UML):
# a stroke near the end of travel -> bottom-out reason bit and the firmest front compression;
# braking while moving -> anti-dive reason bit, front compression and rear rebound up; the
# stroke frames stop -> the safe setting within the fault-tolerant time (250 ms in the guest) plus
# the guest's slack; frames with a bad CRC and frames with a frozen counter are treated as
# missing (same result); recovery after each.
. "$(dirname "$0")/lib.sh"

FTT_MS=250
SLACK_MS=100 # UML: 10 ms timer granularity, a loaded host
SAFE='200#....181818181818$'

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 200:700
# Manual mode 1 ("sport": 10/9/11 clicks on both axles) with the manual overlays only
# (bottom-out, anti-dive, top-out, temperature), so each setting is known exactly.
ctrl stroke_f=20 stroke_r=8 speed=20 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
# fs ok: status byte 1 = fs << 5 | road class, fs 1 -> 0x2X or 0x3X.
wait_frame '210#..[23]' 15 || fail "never reached fs ok"
# Command: CRC, counter | mode << 4, then F ls/hs/reb, R ls/hs/reb in half clicks.
wait_frame '200#..1.141216141216$' 10 || fail "no sport command: $(grep 200# "$T/dump.log" | tail -n 1)"

# Bottom-out: 67 of 70 mm is past 90 % of travel.
ctrl stroke_f=67
t=$(event_time stroke_f=67)
tb=$(wait_frame_after '200#....2828' "$t" 10) || fail "no firmest front compression on bottom-out"
echo "figure: bottom-out: firmest compression $(ms "$t" "$tb") ms after the stroke"
# Status reason bits are bytes 2-3, big-endian: bottom-out is bit 1 of byte 3.
wait_bytes_after 210 'bit(b[3], 1)' "$t" 10 >/dev/null || fail "no bottom-out reason bit"
ctrl stroke_f=20
t=$(event_time stroke_f=20)
wait_frame_after '200#....[01][0-9A-F]' "$t" 10 >/dev/null || fail "bottom-out never released"

# Anti-dive: the brake applied at 30 km/h and the speed falling at 3.8 m/s^2 (the core scales with
# the measured deceleration while the speed is valid): a load transfer of 100 kg x 3.8 x 0.95 m /
# 1.0 m = 361 N of the 932 N (1 g) that give the full offsets (+6 front compression, +4 rear
# rebound).
fb=$((16#14))
rb=$((16#16))
ctrl speed=30
event_time speed=30 >/dev/null
wait_frame_after '200#..1.141216141216$' "$(now_s)" 10 >/dev/null || fail "not back to sport"
ctrl brake=1 decel=3.8
t=$(event_time brake=1)
wait_bytes_after 210 'bit(b[3], 2)' "$t" 10 >/dev/null || fail "no anti-dive reason bit"
wait_bytes_after 200 "b[2] >= $fb + 2 && b[7] >= $rb + 2" "$t" 10 >/dev/null ||
	fail "anti-dive did not raise front compression ($fb) and rear rebound ($rb): $(grep -E " 200#" "$T/dump.log" | tail -n 3 | tr "\n" " ")"
ctrl brake=0 decel=0 speed=20

# Stroke timeout, bad CRC, frozen counter: each -> safe within the fault-tolerant time.
for fault in stop_stroke bad_crc freeze_counter; do
	wait_frame_after '210#..[23]' "$(now_s)" 10 >/dev/null || fail "not ok before $fault"
	ctrl "$fault=1"
	t=$(event_time "$fault=1")
	ts=$(wait_frame_after "$SAFE" "$t" 10) || fail "$fault: never the safe setting"
	check_ftt "$fault" "$t" "$ts" $FTT_MS $SLACK_MS
	ctrl "$fault=0"
	t=$(event_time "$fault=0")
	wait_frame_after '210#..[23]' "$t" 10 >/dev/null || fail "$fault: no recovery"
done

daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
