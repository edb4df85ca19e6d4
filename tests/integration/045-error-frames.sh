#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Error frames of every class (#15 item 4), injected from user space while riding (cansend with
# CAN_ERR_FLAG: vcan delivers them to sockets whose error filter asks for them). Asserts, class
# by class, what suspd does with it:
#   TX timeout, lost arbitration, protocol, transceiver, no ACK, bus error, restarted, and a
#   class this kernel does not define (0x400): nothing: no bus fault bit, no safe entry;
#   controller RX/TX warning and RX/TX passive: the BUS_PASSIVE fault bit (0x800) in the status
#   frame, no safe entry, the level logged once, back to active (logged) one hold after;
#   controller RX overflow: a receive loss, logged and counted in the counters frame's rx_drops;
#   bus-off: the safe state (SAFE, or RECOVERING: vcan goes on carrying data frames, and the
#   first one ends the bus-off), logged, and back to OK without the BUS_OFF bit (0x400).
# Safe entries are judged against the guest's own stalls (tests/integration/safe-entries.py).
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
ride_ready

# Each injection's time goes to $T/marks ("WHAT TIME"); the status and counters frames are
# judged after the fact, from the whole dump (candump writes in blocks, and a python start per
# check is slow in a loaded guest). Each window lasts until what it must show is on the bus
# (waited for with awk, no python): fixed sleeps of 2.5 and 1 s could end, when the guest
# stalled, before a level's bit had cleared or the counters frame (one a second) had come.
# mark WHAT: the mark; T_MARK is its time.
mark()
{
	T_MARK=$(now_s)
	echo "$1 $T_MARK" >>"$T/marks"
}
: >"$T/marks"
mark quiet
for cls in 20000001 20000002 20000008 20000010 20000020 20000080 20000100 20000400; do
	cansend "$IFACE" "$cls#0000000000000000" || fail "cansend $cls"
	sleep 0.1
done
sleep 0.5
# the controller's levels, each on its own: its BUS_PASSIVE bit (0x800 of the fault bits, bytes
# 4-6 big-endian: bit 3 of byte 5), then the bit cleared one hold (1 s) later
for byte in 04 08 10 20; do
	mark "ctrl$byte"
	cansend "$IFACE" "20000004#00${byte}000000000000" || fail "cansend controller $byte"
	ton=$(wait_bytes_after 210 'bit(b[5], 3)' "$T_MARK" 10) ||
		fail "controller report 0x$byte: no BUS_PASSIVE fault bit"
	wait_bytes_after 210 '!bit(b[5], 3)' "$ton" 10 >/dev/null ||
		fail "controller report 0x$byte: the BUS_PASSIVE bit did not clear"
done
mark overflow
cansend "$IFACE" 20000004#0001000000000000 || fail "cansend overflow"
# rx_drops: bits 16..27 of the counters frame (byte 2 and the low nibble of byte 3)
wait_bytes_after 211 'b[2] + (b[3] % 16) * 256 >= 1' "$T_MARK" 10 >/dev/null ||
	fail "the overflow is not in the counters frame's rx_drops"
mark busoff
cansend "$IFACE" 20000040#0000000000000000 || fail "cansend bus-off"
wait_for_file_line "$T/daemon.log" "receives again after bus-off" 10 || fail "no recovery after bus-off"
# a safe state (fs, byte 1 >> 5: SAFE 3 or RECOVERING 4), then OK or DEGRADED without BUS_OFF
# (bit 2 of byte 5)
ts=$(wait_bytes_after 210 'int(b[1] / 32) == 3 || int(b[1] / 32) == 4' "$T_MARK" 10) ||
	fail "bus-off: no safe state"
wait_bytes_after 210 '(int(b[1] / 32) == 1 || int(b[1] / 32) == 2) && !bit(b[5], 2)' "$ts" 10 \
	>/dev/null || fail "no recovery to OK after bus-off"
mark end
kill -0 "$DAEMON_PID" || fail "the daemon died"
candump_stop

n_warn=$(count_lines "$T/daemon.log" 'reached the error warning level')
n_passive=$(count_lines "$T/daemon.log" 'is error passive')
n_active=$(count_lines "$T/daemon.log" 'error counters back to active')
[ "$n_warn" -eq 2 ] && [ "$n_passive" -eq 2 ] && [ "$n_active" -eq 4 ] ||
	fail "controller levels logged: $n_warn warning, $n_passive passive, $n_active active (want 2, 2, 4)"
grep -q "reports a receive overflow" "$T/daemon.log" || fail "overflow not logged"
grep -q "bus-off on '$IFACE'" "$T/daemon.log" || fail "bus-off not logged"
"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" decode "$T/dump.log" >"$T/decoded.txt"
"$PY" - "$T/decoded.txt" "$T/marks" <<'EOF' || fail "error frames: see above"
import sys
frames = []
for line in open(sys.argv[1]):
    f = dict(kv.split("=", 1) for kv in line.split())
    if f.get("name") in ("status", "counters"):
        frames.append(f)
marks = {w: float(t) for w, t in (l.split() for l in open(sys.argv[2]))}
order = sorted(marks.items(), key=lambda kv: kv[1])
def window(what):
    t0 = marks[what]
    t1 = min([t for w, t in order if t > t0] + [float("inf")])
    return [f for f in frames if t0 < float(f["t"]) <= t1]
def status(fs):
    return [f for f in fs if f["name"] == "status"]
bad = []
if any(int(f["fault"]) & 0x1C00 for f in status(window("quiet"))):
    bad.append("an error frame without a bus meaning set a bus fault bit")
for byte in ("04", "08", "10", "20"):
    st = status(window("ctrl" + byte))
    on = [i for i, f in enumerate(st) if int(f["fault"]) & 0x800]
    if not on:
        bad.append("controller report 0x%s: no BUS_PASSIVE fault bit" % byte)
    elif not any(not int(f["fault"]) & 0x800 for f in st[on[0]:]):
        bad.append("controller report 0x%s: the BUS_PASSIVE bit did not clear after the hold" % byte)
    # (a safe state here is judged below, by safe-entries.py, against the guest's stalls)
cnt = [f for f in window("overflow") if f["name"] == "counters"]
if not any(int(f["rx_drops"]) >= 1 for f in cnt):
    bad.append("the overflow is not in the counters frame's rx_drops")
st = status(window("busoff"))
# vcan goes on carrying the feeder's frames, and a data frame ends the bus-off: it lasts one
# stroke period or so, shorter than the status period, so the status shows the safe state
# (SAFE, or RECOVERING for the recovery hold), with the BUS_OFF bit only when it comes that soon
off = [i for i, f in enumerate(st) if f["fs"] in ("3", "4")]
if not off:
    bad.append("bus-off: no safe state")
elif not any(f["fs"] in ("1", "2") and not int(f["fault"]) & 0x400 for f in st[off[0]:]):
    bad.append("no recovery to OK after bus-off")
for b in bad:
    print("FAIL:", b)
print("figure: error frames of every class: %d status frames judged" % len(status(frames)))
sys.exit(1 if bad else 0)
EOF
t0=$(awk '$1 == "quiet" { print $2 }' "$T/marks")
t1=$(awk '$1 == "busoff" { print $2 }' "$T/marks")
"$PY" "$TOP/tests/integration/safe-entries.py" "$T/dump.log" "$IFACE" 150 "$t0" "$t1" \
	>"$T/entries.txt" || fail "cannot analyse the dump"
grep ' unexplained$' "$T/entries.txt" >&2
read -r _ n_all bad _ <<<"$(tail -n 1 "$T/entries.txt")"
echo "figure: $n_all safe entries before the bus-off, $bad not explained by a guest stall"
[ "$bad" -eq 0 ] || fail "$bad safe entries from error frames that mean no bus-off"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
