#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The fault memory over the bus (docs/dtc.md): each fault class caused with the feeder or
# cansend (the stroke frames stop, a bad CRC, a repeated counter, an out-of-range value, the
# stroke frozen while moving, a bus-off error frame), read back with `suspctl dtc` on SERVICE_REQ/
# SERVICE_RESP: the DTC, its status bits, occurrence counter and freeze frame. Then suspd
# restarts (a new operation cycle) and the DTCs are still there, a second failing cycle
# confirms one, a clear is refused while moving and done at a standstill, and stays done
# across another restart.
. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/dtc-lib.sh"

dtc_test_start stroke_f=20 stroke_r=8 speed=20 brake=0 mode=1

# status BYTE of CODE in `dtc read --json` output (file $1), empty when not listed
status_of()
{
	"$PY" -c 'import json,sys
d = json.load(open(sys.argv[1]))
for e in d["dtcs"]:
    if e["code"] == sys.argv[2]:
        print(e["status"])' "$1" "$2"
}

# expect_status CODE MASK VALUE: (status & MASK) == VALUE in a fresh read
expect_status()
{
	local st
	dtc read --json >"$T/read.json" || fail "dtc read failed: $(cat "$T/read.json")"
	st=$(status_of "$T/read.json" "$1")
	[ -n "$st" ] || fail "$1 not listed: $(cat "$T/read.json")"
	[ $((st & $2)) -eq $(($3)) ] || fail "$1: status $st, (status & $2) != $3"
	echo "figure: $1 status $(printf 0x%02X "$st")"
}

# fault KEY=VALUE REST=VALUE: applies the fault, waits for the safe state and the recovery
fault()
{
	wait_frame_after "$OK_ST" "$(now_s)" 10 >/dev/null || fail "not ok before $1"
	ctrl "$1"
	t=$(event_time "$1")
	wait_frame_after '210#..[67]' "$t" 10 >/dev/null || fail "$1: never the safe state"
	ctrl "$2"
	t=$(event_time "$2")
	wait_frame_after "$OK_ST" "$t" 10 >/dev/null || fail "$1: no recovery"
}

# Nothing failed yet: no DTC with testFailed or testFailedSinceLastClear (but the timeouts of
# a guest stall, each shown to be one).
dtc read --mask 0x21 --json >"$T/read.json" || fail "dtc read failed"
expect_no_dtc_but_stalls "$T/read.json" "DTCs before any fault"
dtc read >"$T/read.txt" || fail "text read failed"
head -n 1 "$T/read.txt"

# The stroke frames stop: front stroke timeout C1100-87, failed this cycle, pending, not
# confirmed (a single failing cycle, healed).
fault stop_stroke=1 stop_stroke=0
expect_status C1100-87 0xFF 0x26 # TFTOC | PDTC | TFSLC
dtc show C1100-87 --json >"$T/show.json" || fail "dtc show failed"
cat "$T/show.json"
# (a loaded host can stall the guest long enough for one more timeout while recovering: at
# least one occurrence, not exactly one)
[ "$(field "$T/show.json" occurrences)" -ge 1 ] || fail "no occurrence after a timeout"
[ "$(field "$T/show.json" first_cycle)" -eq 1 ] || fail "first cycle"
speed=$(field "$T/show.json" freeze_frame.speed_kph)
echo "$speed" | awk '{ exit !($1 > 19 && $1 < 21) }' || fail "freeze frame speed $speed, not 20"
tf=$(field "$T/show.json" freeze_frame.travel_front_mm)
echo "$tf" | awk '{ exit !($1 > 19 && $1 < 21) }' || fail "freeze frame front travel $tf, not 20"
[ "$(field "$T/show.json" freeze_frame.fs_state)" = safe ] || fail "freeze frame not in safe"
dtc show C1100-87 | sed 's/^/  /'

# A bad CRC: E2E C1101-83 (the frames also count as not arrived: a timeout too). A repeated
# (frozen) counter: the frames count as missing, one more timeout occurrence.
fault bad_crc=1 bad_crc=0
expect_status C1101-83 0x20 0x20
dtc show C1100-87 --json >"$T/show.json" || fail "dtc show failed"
occ=$(field "$T/show.json" occurrences)
fault freeze_counter=1 freeze_counter=0
dtc show C1100-87 --json >"$T/show.json" || fail "dtc show failed"
[ "$(field "$T/show.json" occurrences)" -gt "$occ" ] ||
	fail "a frozen counter is not one more timeout ($occ before)"
occ=$(field "$T/show.json" occurrences)

# Out of range (110 mm on a 70 mm fork): C1102-29.
fault stroke_f=110 stroke_f=20
expect_status C1102-29 0x20 0x20

# Stuck while moving (no oscillation for more than stuck_ms at 20 km/h): C1104-26.
fault wobble=0 wobble=1
expect_status C1104-26 0x20 0x20

# Bus-off from an error frame, with the bus silent (a received data frame ends bus-off on vcan,
# and so would our own request): C1300-88 failed this cycle, its freeze frame in bus-off; passed
# once frames flow again. Silent once the feeder has applied stop_all (its event; a fixed 0.3 s
# let a held-up feeder send on, ending the bus-off before it was seen): what it sent before is
# queued to suspd ahead of the error frame.
ctrl stop_all=1
event_time stop_all=1 >/dev/null
t=$(now_s)
cansend "$IFACE" 20000040#0000000000000000 || fail "cansend of an error frame failed"
# Fault bits are bytes 4-6, big-endian: BUS_OFF (bit 10) is bit 2 of byte 5.
wait_bytes_after 210 'bit(b[5], 2)' "$t" 10 >/dev/null || fail "no BUS_OFF fault bit"
ctrl stop_all=0
wait_frame_after "$OK_ST" "$(now_s)" 10 >/dev/null || fail "no recovery after bus-off"
expect_status C1300-88 0x23 0x22 # TFTOC | TFSLC, no longer failed
dtc show C1300-88 --json >"$T/show.json" || fail "dtc show failed"
[ "$(field "$T/show.json" freeze_frame.bus_state)" = bus-off ] ||
	fail "C1300-88 freeze frame: $(cat "$T/show.json")"

# A clean stop ends operation cycle 1; cycle 2 keeps every DTC. C1100-87 failed in one cycle
# only: pending, not confirmed.
daemon_stop TERM || fail "exit status $? after SIGTERM"
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "fault memory: operation cycle 2" "$T/daemon.log" || fail "no second operation cycle"
wait_frame_after "$OK_ST" "$(now_s)" 15 >/dev/null || fail "not ok after the restart"
expect_status C1100-87 0xFF 0x24 # PDTC | TFSLC
expect_status C1101-83 0x20 0x20
expect_status C1300-88 0x20 0x20
dtc show C1100-87 --json >"$T/show.json" || fail "dtc show failed"
[ "$(field "$T/show.json" occurrences)" -ge "$occ" ] || fail "occurrences lost across the restart"
# A second failing cycle confirms it, with the warning indicator of a stroke DTC.
fault stop_stroke=1 stop_stroke=0
expect_status C1100-87 0xFF 0xAE # TFTOC | PDTC | CDTC | TFSLC | WIR
dtc show C1100-87 --json >"$T/show.json" || fail "dtc show failed"
[ "$(field "$T/show.json" last_cycle)" -eq 2 ] || fail "last failure not in cycle 2"

# Clearing is refused while moving, done at a standstill.
if dtc clear >"$T/clear.txt" 2>&1; then
	fail "clear accepted at 20 km/h: $(cat "$T/clear.txt")"
fi
grep -q "refused" "$T/clear.txt" || fail "clear while moving: $(cat "$T/clear.txt")"
expect_status C1100-87 0x20 0x20
t_clear=$(now_s)
took=$(dtc_clear_at_standstill) || exit 1
echo "figure: clear accepted $took ms after the speed went to 0"
dtc read --mask 0x2C --json >"$T/read.json" || fail "dtc read failed"
expect_no_dtc_but_stalls "$T/read.json" "DTCs left after the clear" "$t_clear"

# The clear is saved: still empty after a kill -9 and a restart. Killed once the state file
# holds it (read offline, polled: a fixed 1.5 s, a save period and a half, failed when the
# guest stalled through it).
for ((i = 0; i < 300; i++)); do
	n=$("$BIN/suspctl" dtc read --state "$T/state/suspd.state" --mask 0x2C 2>/dev/null |
		awk 'NR == 1 { print $1 }')
	[ "$n" = 0 ] && break
	sleep 0.1
done
[ "$n" = 0 ] || fail "the clear did not reach the state file (${n:-no} DTCs in it)"
daemon_stop KILL
: >"$T/notify.log"
t_restart=$(now_s)
daemon_start -c "$T/suspd.conf"
wait_ready
dtc read --mask 0x2C --json >"$T/read.json" || fail "dtc read failed"
expect_no_dtc_but_stalls "$T/read.json" "the clear was lost" "$t_restart"
"$BIN/suspctl" dtc read --state "$T/state/suspd.state" --mask 0x2C >"$T/offline.txt" ||
	fail "offline read of the state file failed"
head -n 1 "$T/offline.txt"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
