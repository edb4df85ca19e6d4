#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Inputs -> commands, on the bus, with the shipped configuration (timing relaxed for UML):
# a stroke near the end of travel -> bottom-out reason bit and the firmest front compression;
# braking while moving -> anti-dive reason bit, front compression and rear rebound up; the
# stroke frames stop -> the safe setting within the fault-tolerant time (100 ms here) plus
# the guest's slack; frames with a bad CRC and frames with a frozen counter are treated as
# missing (same result); recovery after each.
. "$(dirname "$0")/lib.sh"

FTT_MS=100
SLACK_MS=60 # UML: 10 ms timer granularity, a loaded host
SAFE='200#....181818181818$'

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 200:700
ctrl stroke_f=20 stroke_r=8 speed=20 brake=0 mode=15
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
# fs ok: status byte 1 = fs << 5 | road class, fs 1 -> 0x2X or 0x3X.
wait_frame '210#..[23]' 15 || fail "never reached fs ok"

# Bottom-out: 67 of 70 mm is past 90 % of travel.
ctrl stroke_f=67
t=$(event_time stroke_f=67)
tb=$(wait_frame_after '200#....2828' "$t" 3) || fail "no firmest front compression on bottom-out"
echo "bottom-out: firmest compression $(ms "$t" "$tb") ms after the stroke"
bus_wait 'name == "status" and reason & 2' 3 "$t" >/dev/null || fail "no bottom-out reason bit"
ctrl stroke_f=20
t=$(event_time stroke_f=20)
wait_frame_after '200#....[01][0-9A-F]' "$t" 3 >/dev/null || fail "bottom-out never released"

# Anti-dive: brake applied at 20 km/h.
"$PY" "$TOP/tests/integration/canio.py" decode "$T/dump.log" | grep ' name=cmd ' | tail -n 1 >"$T/last"
fb=$(sed -n 's/.* f_comp_ls=\([0-9.]*\).*/\1/p' "$T/last")
rb=$(sed -n 's/.* r_reb=\([0-9.]*\).*/\1/p' "$T/last")
[ -n "$fb" ] && [ -n "$rb" ] || fail "no command to compare with"
ctrl brake=1
t=$(event_time brake=1)
bus_wait "name == 'status' and reason & 4" 3 "$t" >/dev/null || fail "no anti-dive reason bit"
bus_wait "name == 'cmd' and f_comp_ls >= $fb + 1 and r_reb >= $rb + 1" 3 "$t" >/dev/null ||
	fail "anti-dive did not raise front compression ($fb) and rear rebound ($rb)"
ctrl brake=0

# Stroke timeout, bad CRC, frozen counter: each -> safe within the fault-tolerant time.
for fault in stop_stroke bad_crc freeze_counter; do
	wait_frame_after '210#..[23]' "$(now_s)" 10 >/dev/null || fail "not ok before $fault"
	ctrl "$fault=1"
	t=$(event_time "$fault=1")
	ts=$(wait_frame_after "$SAFE" "$t" 3) || fail "$fault: never the safe setting"
	d=$(ms "$t" "$ts")
	echo "$fault: safe setting after $d ms (ftt $FTT_MS ms)"
	[ "$d" -le $((FTT_MS + SLACK_MS)) ] || fail "$fault: safe after $d ms > $FTT_MS + $SLACK_MS"
	ctrl "$fault=0"
	t=$(event_time "$fault=0")
	wait_frame_after '210#..[23]' "$t" 10 >/dev/null || fail "$fault: no recovery"
done

daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
