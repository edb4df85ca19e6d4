#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# soak (make soak; not in make check): SOAK_SECONDS (default 3600) of a ride on a vcan bus (the
# integration feeder at 20 km/h on the bus-test configuration), with a fault injected every
# SOAK_PERIOD_S (default 60) seconds, in turn from this list (or from SOAK_FAULTS, a
# space-separated subset), each with what suspd must do:
#   stop_stroke     the stroke frames stop for 1 s             a safe entry, then recovery
#   bad_crc         1 s of stroke frames with a wrong CRC        a safe entry, then recovery
#   freeze_counter  1 s of stroke frames with a frozen counter   a safe entry, then recovery
#   bus_off         a bus-off error frame                        a safe entry, then recovery
#   if_down         the interface down for 1 s, then up          a safe entry, then recovery
#   reload          a good SIGHUP                                 no safe entry
#   flood           1 s of 1 kHz 8-byte frames of the 4-byte      no safe entry
#                   front stroke message (wrong length)
#   mode            a rider mode request, then auto again        no safe entry
# A safe entry is a change of the status frame's fail-safe state from OK or DEGRADED to INIT,
# SAFE or RECOVERING; a fault's own is one from its injection to 3 s after the injection ended
# (a missed one is listed with the time to the next entry). Every other entry is
# unexpected unless the guest itself stalled the feeder for a stroke timeout just before (the
# largest stroke gap, tests/integration/safe-entries.py): those are reported apart, and the
# unexpected ones by the status frame's fault bits. Every minute it samples the
# daemon's RSS and open fds. Expected: RSS after the first fault cycle grows by at most 5 % to
# the end, the fd count at the end is the count at the start, every fault as listed, 0
# unexpected entries, the daemon still runs and stops with exit 0. Runs inside
# User-Mode Linux when this kernel has no vcan (vcan-scripts/uml-run, like the integration
# tests). Prints 'soak: N passed, N failed' last.
set -u
cd "$(dirname "$0")/../.." || exit 1
if [ "${1:-}" != --inside ]; then
	export B=${B:-build/host}
	SOAK_SECONDS=${SOAK_SECONDS:-3600}
	export SOAK_SECONDS SOAK_PERIOD_S=${SOAK_PERIOD_S:-60} SOAK_FAULTS=${SOAK_FAULTS:-}
	if [ "$(id -u)" -eq 0 ] && modprobe -q vcan 2>/dev/null && ip link add dev vcsoak$$ type vcan 2>/dev/null; then
		ip link del dev vcsoak$$
		exec "$0" --inside
	fi
	command -v linux.uml >/dev/null || { echo "soak: no vcan and no User-Mode Linux"; echo "soak: 0 passed, 1 failed"; exit 1; }
	UML_TIMEOUT=$((SOAK_SECONDS + 600)) exec vcan-scripts/uml-run "$0" --inside
fi

TEST_NAME=soak
. tests/integration/lib.sh
PERIOD=${SOAK_PERIOD_S:-60}
# The one list of the faults, as the header gives them: those suspd must answer with a safe
# entry, then those it must ride through (the analysis below is given both).
SAFE_FAULTS="stop_stroke bad_crc freeze_counter bus_off if_down"
QUIET_FAULTS="reload flood mode"
ALL_FAULTS="$SAFE_FAULTS $QUIET_FAULTS"
read -r -a FAULTS <<<"${SOAK_FAULTS:-$ALL_FAULTS}"
for f in "${FAULTS[@]}"; do
	[[ " $ALL_FAULTS " == *" $f "* ]] || fail "SOAK_FAULTS: no fault '$f' (the faults: $ALL_FAULTS)"
done
[ ${#FAULTS[@]} -gt 0 ] || fail "SOAK_FAULTS: no fault (the faults: $ALL_FAULTS)"

vcan_up
conf_for_bus_test
ride_ready
# The recorder bound to every CAN interface ("any"), with ride_ready's filter, appending: one
# bound to the interface ends when it goes down (can-utils' candump; the if_down fault), and
# what suspd sends after it would not be seen. The feeder rebinds by itself.
candump_stop
candump -L any,100:7FE,200:700 >>"$T/dump.log" 2>/dev/null &
CANDUMP_PID=$!
BG_PIDS+=($!)

sample()
{
	local rss fds
	rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$DAEMON_PID/status")
	fds=$(ls "/proc/$DAEMON_PID/fd" | wc -l)
	echo "$(now_s) $rss $fds" >>"$T/samples.txt"
}

inject()
{
	case $1 in
	# these three are the feeder's own control keys (canio.py feed)
	stop_stroke | bad_crc | freeze_counter)
		ctrl "$1=1"
		sleep 1
		ctrl "$1=0"
		;;
	bus_off) cansend "$IFACE" 20000040#0000000000000000 ;;
	if_down)
		ip link set "$IFACE" down
		sleep 1
		ip link set "$IFACE" up
		;;
	reload) kill -HUP "$DAEMON_PID" ;;
	flood)
		timeout 1 cangen "$IFACE" -g 1 -I 100 -L 8 >/dev/null 2>&1
		;;
	mode)
		"$PY" tests/integration/canio.py --conf "$T/suspd.conf" send "$IFACE" mode 1
		sleep 1
		"$PY" tests/integration/canio.py --conf "$T/suspd.conf" send "$IFACE" mode 15
		;;
	esac
}

t_start=$(now_s)
sample
k=0
: >"$T/faults.txt"
while :; do
	t=$(now_s)
	[ "$(echo "$t - $t_start + $PERIOD > $SOAK_SECONDS" | bc)" = 1 ] && break
	sleep $((PERIOD / 2))
	f=${FAULTS[$((k % ${#FAULTS[@]}))]}
	t=$(now_s)
	inject "$f"
	echo "$t $f $(now_s)" >>"$T/faults.txt"
	kill -0 "$DAEMON_PID" || fail "the daemon died after the fault $f"
	sleep $((PERIOD - PERIOD / 2 - 1))
	sample
	k=$((k + 1))
done
sleep 2
sample
candump_stop
kill -0 "$DAEMON_PID" || fail "the daemon died"
daemon_stop TERM
rc=$?

# the entries into a safe state, each with the guest's own stall before it
"$PY" tests/integration/safe-entries.py "$T/dump.log" "$IFACE" 150 0 1e12 --transitions \
	>"$T/entries.txt" || fail "cannot analyse the dump"
"$PY" - "$T/entries.txt" "$T/faults.txt" "$T/samples.txt" "$rc" "$SAFE_FAULTS" "${FAULTS[*]}" <<'PY'
import sys
entries_path, faults_path, samples_path, rc, safe, used = sys.argv[1:7]
rc = int(rc)
# 1: a safe entry expected, in the order of injection; a cycle is one pass through the list
expect = {f: int(f in safe.split()) for f in dict.fromkeys(used.split())}
cycle = len(used.split())
faults = [(float(t), f, float(e)) for t, f, e in (l.split() for l in open(faults_path))]
samples = [tuple(float(x) for x in l.split()) for l in open(samples_path)]
entries = [(float(p[1]), p[-1] == "explained", p[3]) for p in
           (l.split() for l in open(entries_path)) if p[0] == "status"]
# A fault's own entries are those from its injection to FAULT_WINDOW_S after the injection
# ended (its fail-safe and recovery; an interface that was down shows its safe entry only once it
# is up again, and a busy host can hold the script's "up" back); every other entry is unexpected
# unless a stall of the guest explains it.
FAULT_WINDOW_S = 3.0
bad = 0
per = {}
unexpected = stalls = 0
causes = {}
missed = []
for i, (t0, f, te) in enumerate(faults):
    t1 = faults[i + 1][0] if i + 1 < len(faults) else float("inf")
    own = [e for e in entries if t0 <= e[0] < min(t1, te + FAULT_WINDOW_S)]
    rest = [e for e in entries if te + FAULT_WINDOW_S <= e[0] < t1]
    if expect[f] and not own:
        after = [e[0] for e in entries if e[0] >= t0]
        missed.append("soak:   missed: %s at %.3f, injected for %.1f s; the next safe entry %s" %
                      (f, t0, te - t0, "%.1f s after the injection ended" % (after[0] - te)
                       if after else "never"))
    if expect[f] == 0:
        rest = own + rest
        own = []
    for e in rest:
        if e[1]:
            stalls += 1
        else:
            unexpected += 1
            causes[e[2]] = causes.get(e[2], 0) + 1
    ok, cnt = per.get(f, (0, 0))
    per[f] = (ok + (len(own) >= 1 if expect[f] else True), cnt + 1)
before = [e for e in entries if faults and e[0] < faults[0][0]]
print("soak: %d faults injected over %.0f s" % (len(faults), samples[-1][0] - samples[0][0]))
for f in expect:
    if f in per:
        ok, cnt = per[f]
        took = [te - t0 for t0, g, te in faults if g == f]
        print("soak:   %-15s expected %s: %d of %d as expected (injected in %.1f..%.1f s)" %
              (f, "a safe entry within %.0f s of its end" % FAULT_WINDOW_S if expect[f]
               else "no safe entry", ok, cnt, min(took), max(took)))
        bad += ok != cnt
for m in missed:
    print(m)
print("soak: unexpected safe entries: %d (and %d after a guest stall of a stroke timeout or more, %d before the first fault)" %
      (unexpected, stalls, len(before)))
for c, n in sorted(causes.items()):
    print("soak:   unexpected with the status fault bits %s: %d" % (c, n))
bad += unexpected > 0
rss = [s[1] for s in samples]
fds = [int(s[2]) for s in samples]
base = rss[min(len(rss) - 1, cycle)]  # after the first cycle of faults (a sample after each)
print("soak: RSS kB start %d, after the first fault cycle %d, max %d, end %d (growth after the first cycle %.1f %%, expected <= 5 %%)" %
      (rss[0], base, max(rss), rss[-1], 100.0 * (rss[-1] - base) / base))
bad += rss[-1] > base * 1.05
print("soak: open fds start %d, max %d, end %d (expected: end = start)" % (fds[0], max(fds), fds[-1]))
bad += fds[-1] != fds[0]
print("soak: exit status after SIGTERM %d (expected 0)" % rc)
bad += rc != 0
print("soak: %d passed, %d failed" % (1 if bad == 0 else 0, 1 if bad else 0))
sys.exit(1 if bad else 0)
PY
