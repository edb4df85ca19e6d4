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

# Periods: 10 status and 100 command frames a second, counted over the last second of the
# dump by candump's own timestamps. A loaded User-Mode Linux guest misses ticks (each counted
# as an overrun and caught up), so accept half.
sleep 1.5
rates=$(awk -v id="$IFACE" '$2 == id { t = substr($1, 2, length($1) - 2) + 0; split($3, a, "#");
	n++; ts[n] = t; ids[n] = a[1] } END { e = ts[n]; for (i = 1; i <= n; i++) if (ts[i] > e - 1)
	c[ids[i]]++; print c["210"] + 0, c["200"] + 0 }' "$T/dump.log")
read -r ns nc <<<"$rates"
[ "$ns" -ge 5 ] && [ "$nc" -ge 50 ] || fail "only $ns status and $nc command frames in 1 s"
grep -q 'STATUS=mode comfort (auto), init' "$T/notify.log" || fail "STATUS= without mode and state"

# Every command frame carries a good E2E CRC and a counter that advances.
"$PY" "$TOP/tests/integration/canio.py" decode "$T/dump.log" | grep '^t=.* name=cmd ' >"$T/cmds"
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
