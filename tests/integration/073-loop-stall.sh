#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# suspd's own loop held up while its inputs keep coming (#15 item 6: the daemon's lateness is
# not an input fault). The feeder rides at 20 km/h; suspd is stopped (SIGSTOP) four times, for
# 0.3 s and 0.6 s, longer than the 150 ms stroke timeout, and continued: every frame waits in
# its receive queue (the kernel drops none: Cnt_RxDrops stays) and carries the kernel's
# receive time. At 0.6 s the queue holds more than one wake's rx_budget (64 frames). Asserts:
#   - each stop did hold the loop up: a gap in suspd's 10 ms command stream of at least the
#     stroke timeout (else the test proves nothing);
#   - no input timed out: no safe command and no status frame in a safe state from the first
#     stop to 2 s after the last, except where the feeder itself paused for a stroke timeout
#     (tests/integration/safe-entries.py: the stroke frames' own gaps as candump saw them), and
#     no "fault confirmed" in the log unless a stroke frame gap of the feeder itself (as candump
#     saw it) reached the timeout less 30 ms, the rule of safe-entries.py (a degraded state,
#     one axle's stroke, is not a safe frame, so the log is the check for it);
#   - the daemon runs on and exits 0 on SIGTERM.
# Before the change every stop was a fail-safe episode with every input "timed out" (and its
# DTCs): the core stepped at the clock on the first stroke frame read, before the frames
# behind it were, and a wake that had only seen the timer stepped without reading the queue.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
# The largest queue SO_RCVBUF gives without privilege (the kernel's rmem_max, doubled): about
# 2 s of the feeder's frames, so that a stop the loaded host stretches still loses none.
conf_set can.rcvbuf_bytes=212992
ride_ready
sleep 2
l0=$(wc -l <"$T/dump.log")
c0=$(grep -c 'fault confirmed' "$T/daemon.log")
stops=()
for s in 0.3 0.6 0.3 0.6; do
	a=$(now_s)
	kill -STOP "$DAEMON_PID"
	sleep "$s"
	kill -CONT "$DAEMON_PID"
	b=$(now_s)
	sleep 2
	stops+=("$a:$b:$s")
done
kill -0 "$DAEMON_PID" || fail "suspd died after a stop"
candump_stop
l1=$(wc -l <"$T/dump.log")

# The gap's first command can come before the clock read ahead of the stop (the stop may
# follow it within a command period) and its last one late after the continue (on a loaded
# guest): the window reaches 0.2 s before the one and 1.5 s after the other.
for st in "${stops[@]}"; do
	IFS=: read -r a b s <<<"$st"
	g=$(max_gap_ms 200 "$(echo "$a - 0.2" | bc)" "$(echo "$b + 1.5" | bc)")
	echo "figure: stopped $s s: the largest command gap after it ${g} ms"
	[ "$g" -ge 150 ] || fail "a stop of $s s left a command gap of only $g ms: not held up"
done

"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" decode "$T/dump.log" >"$T/decoded" ||
	fail "cannot decode the dump"
drops=$(awk '/ name=counters / { for (k = 1; k <= NF; k++) if ($k ~ /^rx_drops=/) { split($k, kv, "=")
	if (first == "") first = kv[2]; last = kv[2] } } END { print first + 0, last + 0 }' "$T/decoded")
read -r d0 d1 <<<"$drops"
[ "$d1" -eq "$d0" ] || fail "the kernel dropped $((d1 - d0)) frames: the test is about lateness, not loss"

"$PY" "$TOP/tests/integration/safe-entries.py" "$T/dump.log" "$IFACE" 150 "$((l0 + 1))" "$l1" \
	--lines >"$T/entries.txt" || fail "cannot analyse the dump"
grep ' unexplained$' "$T/entries.txt" | head -n 5 >&2
read -r _ n_all bad n_cmd <<<"$(tail -n 1 "$T/entries.txt")"
echo "figure: four stops: $n_cmd commands, $n_all safe frames, $bad not explained by a pause of the feeder"
[ "$bad" -eq 0 ] || fail "$bad safe frames after the loop was held up with its inputs in time"
c1=$(grep -c 'fault confirmed' "$T/daemon.log")
if [ "$c1" -ne "$c0" ]; then
	w0=$(echo "${stops[0]%%:*} - 0.2" | bc)
	w1=$(tail -n 1 "$T/dump.log" | sed -E 's/^\(([0-9.]+)\).*/\1/')
	gf=$(max_gap_ms 100 "$w0" "$w1") gr=$(max_gap_ms 101 "$w0" "$w1")
	echo "figure: $((c1 - c0)) input faults confirmed; the feeder's largest stroke gaps ${gf} ms (front), ${gr} ms (rear)"
	[ "$gf" -ge 120 ] || [ "$gr" -ge 120 ] ||
		fail "input faults confirmed after the stops with the feeder's strokes in time: $(grep 'fault confirmed' "$T/daemon.log" | tail -n 3)"
fi
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
