#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Speed against strokes (issue 16, docs/dtc.md): the feeder's speed reads 0 while both strokes
# swing as on a road (the ride control: 36 mm peak to peak at 2 Hz on both wheels). After
# failsafe.speed_xcheck_ms the speed is implausible: the status frame's SPEED_XCHECK and SPEED
# fault bits, degraded, DTC C1125-62 failed (its freeze frame without a speed: the speed is not
# trusted) read with `suspctl dtc`, and a DTC clear is refused (the clear must not be allowed
# by a dead speed sensor while the vehicle rides). The speed coming alive ends the fault; at a
# real standstill the clear is accepted. Before that, standing still with the strokes calm, and
# riding with a live speed, give no fault.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/dtc-lib.sh"

dtc_test_start stroke_f=25 stroke_r=10 speed=20 brake=0 mode=0
win_ms=$(effective speed_xcheck_ms)
[ -n "$win_ms" ] || fail "no speed_xcheck_ms in suspd -n --print"

# SPEED_XCHECK (bit 20) is bit 4 of Status_Fault's first byte (byte 4).
no_xcheck_since()
{
	if wait_bytes_after 210 'bit(b[4], 4)' "$1" 0.2 >/dev/null; then
		fail "speed cross-check fault $2"
	fi
}

# Riding with a live speed (it changes, and varies by 0.5 km/h while the test waits: a reading
# that stays within speed_xcheck_frozen_kph for speed_xcheck_ms is frozen): the check passes.
t=$(now_s)
ctrl ride=36 speed_wobble=0.5
for v in 20.5 21 21.5 22; do
	sleep 1
	ctrl speed=$v
done
sleep 1
no_xcheck_since "$t" "while riding with a live speed"
# tested this cycle, not failed: polled, riding on (after 5 s of sleeps one read failed when the
# guest had stalled through the check's window)
wait_record_status C1125-62 0x41 0 $((win_ms / 1000 + 30))

# Standing still (the speed's jump to 0 settles first), strokes calm: no fault.
ctrl ride=0 speed=0 speed_wobble=0
sleep 3
t=$(now_s)
sleep $((win_ms / 1000 + 2))
no_xcheck_since "$t" "at a calm standstill"

# The speed stays 0 while both wheels ride.
t=$(now_s)
ctrl ride=36
t=$(event_time ride=36 "$t")
# The fault is judged against the check's own rule on the inputs as the bus carried them
# (canio.py xcheck-due, whatever the phase of the swing's blocks): a guest stall that leaves a
# hole in the strokes, or times an input out, restarts the window, as it should. Once the rule
# made it due, the daemon's status frames must carry it within 1 s of the guest's time.
want='bit(b[4], 4) && bit(b[6], 2) && int(b[1] / 32) == 2'
block_ms=$(($(effective excite_window_ms) / 2))
thr_mm=$(effective speed_xcheck_travel_mm)
# due UNTIL: the time the fault was due by the inputs up to UNTIL (returns 1 when not yet)
due()
{
	"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" xcheck-due "$T/inputs.log" \
		"$T/dump.log" "$t" "$1" "$win_ms" "$block_ms" "$thr_mm"
}
# not_late DUE: fails when a status frame more than 1 s after DUE lacks the fault
not_late()
{
	local late

	late=$(bytes_after 210 '!bit(b[4], 4)' "$(echo "$1 + 1" | bc)") || return 0
	fail "a status frame without the speed cross-check fault $(ms "$1" "$late") ms after it was due ($(ms "$t" "$1") ms after the riding began)"
}
limit=$(($(date +%s) + 180))
while ! ts=$(wait_bytes_after 210 "$want" "$t" 2); do
	d=$(due "$(now_s)") && not_late "$d"
	[ "$(date +%s)" -lt "$limit" ] ||
		fail "no speed cross-check fault in 180 s, nor was it due by the inputs ($d)"
done
lat=$(ms "$t" "$ts")
d=$(due "$ts") && not_late "$d" && d="$(ms "$t" "$d") ms" || d="no time yet (the rule for any block phase did not hold for a whole window)"
echo "figure: speed cross-check failed $lat ms after the riding began (window $win_ms ms; by the inputs due at $d)"
[ "$lat" -ge $((win_ms - 100)) ] || fail "failed before the window of $win_ms ms"
expect_record_status C1125-62 0x27 0x27 # TF | TFTOC | PDTC | TFSLC
dtc show C1125-62 --json >"$T/show.json" || fail "dtc show failed"
cat "$T/show.json"
[ "$(field "$T/show.json" freeze_frame.speed_kph)" = None ] ||
	fail "the freeze frame trusts the implausible speed"
dtc show C1125-62 | sed 's/^/  /'
# A clear is refused: the speed cannot say the vehicle stands.
if dtc clear >"$T/clear.txt" 2>&1; then
	fail "clear accepted with an implausible speed: $(cat "$T/clear.txt")"
fi
grep -q "refused" "$T/clear.txt" || fail "clear: $(cat "$T/clear.txt")"
# Latched while the wheels calm down, at the standstill reading.
ctrl ride=0
sleep 2
wait_bytes_after 210 'bit(b[4], 4)' "$(now_s)" 10 >/dev/null || fail "the fault did not latch"

# The speed comes alive: the fault ends.
ctrl speed=8
t=$(event_time speed=8)
wait_bytes_after 210 '!bit(b[4], 4)' "$t" 10 >/dev/null || fail "the fault did not end"
expect_record_status C1125-62 0x23 0x22 # TFTOC | TFSLC, no longer failed

# A real standstill: the clear is accepted (after the speed's own recovery from the jump).
took=$(dtc_clear_at_standstill) || exit 1
echo "figure: clear accepted $took ms after the speed went to 0"
expect_record_status C1125-62 0x20 0
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
