#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Start on a real vcan bus with the shipped configuration -> READY=1 (after the socket is bound
# and the tick armed) -> status frames at their DBC cycle (100 ms) and the damper command at
# its period (10 ms), E2E-protected -> received frames counted in the counters frame ->
# SIGTERM -> the safe-state command is the last command on the bus, STOPPING=1, exit 0.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_test
candump_start "$T/dump.log"
daemon_start -c "$T/suspd.conf"
wait_ready

# Nothing received yet: the core is in init (status byte 1 top bits 000) and commands the safe
# setting (12 clicks = raw 0x18 in all six settings).
wait_frame '210#..[01]' || fail "no status frame reporting init"
wait_frame '200#....181818181818$' || fail "init does not command the safe setting"

cansend "$IFACE" 121#010000 || fail "cansend failed"
cansend "$IFACE" 121#000000 || fail "cansend failed"
# Counters frame: bytes 0-1 are the received data frames, little-endian.
wait_frame '211#0200' 5 || fail "counters frame never showed 2 received frames"

# Periods: the median gap between command frames is the command period (10 ms) and between
# status frames the DBC cycle (100 ms), from candump's timestamps. The median, because a
# loaded host stalls the whole guest now and then (the tick counts an overrun and catches up).
sleep 1.5
median_gap()
{
	awk -v id="$IFACE" -v want="$1" '$2 == id { split($3, a, "#"); if (a[1] != want) next
		t = substr($1, 2, length($1) - 2) + 0; if (p) printf "%.1f\n", (t - p) * 1000; p = t }' \
		"$T/dump.log" | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'
}
gc=$(median_gap 200)
gs=$(median_gap 210)
echo "figure: median gaps: command $gc ms, status $gs ms"
[ "$(echo "$gc >= 8 && $gc <= 12" | bc)" = 1 ] || fail "command period $gc ms, not 10"
[ "$(echo "$gs >= 90 && $gs <= 110" | bc)" = 1 ] || fail "status period $gs ms, not 100"
grep -q 'STATUS=mode comfort (auto), init' "$T/notify.log" || fail "STATUS= without mode and state"

# Every command frame carries a good E2E CRC and a counter that advances.
"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" decode "$T/dump.log" |
	grep '^t=.* name=cmd ' >"$T/cmds"
grep -q 'crc_ok=False' "$T/cmds" && fail "a command frame with a bad CRC"
[ "$(awk '{print $5}' "$T/cmds" | sort -u | wc -l)" -eq 15 ] || fail "counter does not run 0..14"

daemon_stop TERM
rc=$?
[ "$rc" -eq 0 ] || fail "exit status $rc after SIGTERM"
grep -q 'STOPPING=1' "$T/notify.log" || fail "no STOPPING=1"
sleep 0.2
grep " $IFACE 200#" "$T/dump.log" | tail -n 1 | grep -q '200#....181818181818$' ||
	fail "last command is not the safe setting: $(grep " $IFACE 200#" "$T/dump.log" | tail -n 1)"
[ -s "$T/state/suspd.state" ] || fail "no state file after SIGTERM"
echo "ok: $TEST_NAME"
