#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The log stays readable under a flapping input (issue 17, "Must show"): for 30 s the stroke
# frames stop for 0.6 s and run for 1.2 s in turn, so the fail-safe state goes ok -> safe ->
# recovering -> ok again and again. The daemon (with journal priority markers, as under systemd)
# must log at most its bound of 60 lines a minute, each fail-safe kind at most 2 transition lines
# per 10 s window, and its summary lines must carry the true count: the transitions the lines
# and the summaries account for add up to the transitions of the fail-safe state the daemon's
# own status frames showed on the bus (every state lasts several status periods; each flap cycle
# the guest did not stall through shows its three transitions). Priorities by
# meaning: an entry into safe (and a summary that stands for one) is an error (<3>), recovering a
# notice (<5>).
. "$(dirname "$0")/lib.sh"

BOUND=60     # LOG_MAX_LINES of daemon/shell/log.h, per minute
FLAP_S=30
STOP_S=1.2   # stroke frames off: safe after the 400 ms timeout
RUN_S=1.6    # and on: recovering (10 samples at 25 Hz + 200 ms hold), then ok

vcan_up
conf_for_bus_test
# Stroke timeouts beyond the guest's stalls (of a few 100 ms on a loaded host), so that only the
# flapping makes transitions, each state lasting several status periods.
conf_set inputs.stroke_front.timeout_ms=400 inputs.stroke_rear.timeout_ms=400 failsafe.ftt_ms=500
"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 || fail "test configuration: $(cat "$T/check.out")"
candump_start "$T/dump.log" 200:700
ctrl stroke_f=20 stroke_r=8 speed=20
feed_start
export JOURNAL_STREAM=8:1 # priority markers on every line
ts=$(now_s)
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '210#..[23]' 15 || fail "never reached fs ok"

t0=$(now_s)
# The flapping from one process (a shell loop's commands are slow in a loaded guest): the
# feeder reads $T/ctrl every 20 ms.
cycles=$("$PY" - "$T/ctrl" "$FLAP_S" "$STOP_S" "$RUN_S" <<'PY'
import os, sys, time
path, dur, stop, run = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])

def put(v):
    with open(path) as f:
        keep = [l for l in f if not l.startswith("stop_stroke=")]
    with open(path + ".flap", "w") as f:
        f.writelines(keep + ["stop_stroke=%d\n" % v])
    os.replace(path + ".flap", path)

end, n = time.monotonic() + dur, 0
while time.monotonic() < end:
    put(1)
    time.sleep(stop)
    put(0)
    time.sleep(run)
    n += 1
print(n)
PY
) || fail "the flapper failed"
t1=$(now_s)
wait_frame_after '210#..[23]' "$t1" 10 >/dev/null || fail "not ok after the flapping"
sleep 0.5
daemon_stop || fail "daemon exit status $?"
run_s=$(echo "($(now_s) - $ts) / 1" | bc)

# The truth from the bus: the fail-safe state of every status frame (byte 1, bits 7..5), its
# changes counted; the daemon's log starts from init, so a first state other than init counts.
# ok -> recovering is two transitions (recovering is entered from safe only): a safe shorter than
# a status period (a stroke gap just over the timeout) shows that way.
truth=$(awk -v id="$IFACE" '$2 == id && $3 ~ /^210#/ { split($3, f, "#")
	fs = int((index("0123456789ABCDEF", toupper(substr(f[2], 3, 1))) - 1) / 2)
	if (n++ == 0) { if (fs != 0) c++ } else if (fs != p) { c++; if (p == 1 && fs == 4) c++ }
	p = fs } END { print c + 0 }' "$T/dump.log")
# What the log accounts for: each transition line, plus what each summary says it suppressed.
lines=$(grep -cE '^<[0-9]>fail-safe [a-z]+ -> ' "$T/daemon.log")
suppressed=$(sed -nE 's/^<[0-9]>fail-safe: [0-9]+ transitions in [0-9.]+ s .*\), ([0-9]+) suppressed.*/\1/p' \
	"$T/daemon.log" | awk '{ s += $1 } END { print s + 0 }')
summaries=$(grep -cE '^<[0-9]>fail-safe: [0-9]+ transitions in ' "$T/daemon.log")
total_lines=$(wc -l <"$T/daemon.log")
# The flap cycles as the feeder applied them (its stop_stroke events) and how many of them the
# guest ran through: 0.7 s of the stop phase (the 400 ms timeout, the reaction, a status frame)
# and 0.8 s of the run phase (10 samples at 25 Hz and the 200 ms hold, a status frame), each
# phase's length less the gaps of suspd's 10 ms command stream in it (the guest stalled). A
# cycle the guest stalled through may show fewer than its three transitions; each clean one
# shows them (an entry into safe of its own, then recovering and ok).
read -r applied clean <<<"$(awk -v id="$IFACE" -v a="$t0" -v b="$t1" '
	FILENAME == ARGV[1] { split($1, kv, "=")
		if (kv[1] == "stop_stroke" && $2 + 0 >= a && $2 + 0 <= b) {
			et[++ne] = $2 + 0; ev[ne] = kv[2] + 0 }
		next }
	$2 == id && $3 ~ /^200#/ { t = substr($1, 2, length($1) - 2) + 0
		if (p && t - p > 0.05) { g0[++ng] = p + 0.01; g1[ng] = t }
		p = t }
	END { et[ne + 1] = b
		for (i = 1; i <= ne; i++) { st = 0
			for (j = 1; j <= ng; j++) {
				lo = g0[j] > et[i] ? g0[j] : et[i]; hi = g1[j] < et[i + 1] ? g1[j] : et[i + 1]
				if (hi > lo) st += hi - lo }
			ran[i] = et[i + 1] - et[i] - st }
		for (i = 1; i <= ne; i++) if (ev[i] == 1) { n++
			if (i < ne && ev[i + 1] == 0 && ran[i] >= 0.7 && ran[i + 1] >= 0.8) ok++ }
		printf "%d %d\n", n, ok }' "$T/ctrl.events" "$T/dump.log")"
echo "figure: log: $applied flap cycles applied by the feeder, $clean of them not stalled"
echo "figure: log: $cycles flap cycles, $truth fail-safe transitions on the bus; $lines transition lines + $suppressed suppressed in $summaries summaries; $total_lines log lines in all"

[ "$cycles" -ge 8 ] || fail "only $cycles flap cycles in ${FLAP_S}s"
[ "$clean" -ge 8 ] ||
	skip "the guest stalled through $((applied - clean)) of $applied flap cycles: too few to judge"
[ "$truth" -ge $((3 * clean)) ] ||
	fail "the bus shows $truth transitions for $clean flap cycles the guest ran through" \
		"($cycles in all)"
[ "$summaries" -ge 2 ] || fail "no summary lines: $(grep -c 'fail-safe' "$T/daemon.log") fail-safe lines"
if [ $((lines + suppressed)) -ne "$truth" ]; then
	gap=$(max_gap_ms 210 "$t0" "$t1")
	[ "$gap" -gt 300 ] && skip "the guest stalled ${gap} ms: a state may have hidden between two status frames ($((lines + suppressed)) logged, $truth seen)"
	fail "the log accounts for $((lines + suppressed)) transitions ($lines lines, $suppressed suppressed), the bus showed $truth"
fi
# Each summary's own count: its suppressed ones plus the lines of its window (2 at most).
checked=0
while read -r n s; do
	[ "$n" -ge "$s" ] && [ "$((n - s))" -le 2 ] || fail "summary of $n transitions with $s suppressed"
	checked=$((checked + 1))
done <<<"$(sed -nE 's/^<[0-9]>fail-safe: ([0-9]+) transitions in .*\), ([0-9]+) suppressed.*/\1 \2/p' \
	"$T/daemon.log")"
[ "$checked" -eq "$summaries" ] || fail "read $checked of $summaries summaries"

# The bound: no more than BOUND lines a minute in the whole run (about a minute), and the
# fail-safe kind at most 2 transition lines per 10 s window (+ the start and the first window).
minutes=$(((run_s + 59) / 60))
[ "$total_lines" -le $((BOUND * minutes)) ] ||
	fail "$total_lines log lines in $run_s s, the bound is $BOUND a minute"
[ "$lines" -le $((2 * (FLAP_S / 10 + 2))) ] || fail "$lines fail-safe transition lines in ${FLAP_S}s"
grep -q 'log: .* lines suppressed' "$T/daemon.log" && fail "the per-kind limit let the global bound bite"

# Priorities and wording.
grep -qE '^<3>fail-safe ok -> safe( after [0-9.]+ s)?: inputs stroke_front (fault|pending)' "$T/daemon.log" ||
	fail "no error line for an entry into safe naming stroke_front: $(grep -m1 'fail-safe ok -> safe' "$T/daemon.log")"
grep -qE '^<3>fail-safe: [0-9]+ transitions in 10 s \(stroke_front,stroke_rear' "$T/daemon.log" ||
	fail "no error summary naming the strokes: $(grep -m1 'fail-safe: ' "$T/daemon.log")"
grep -qE '^<5>fail-safe safe -> recovering after [0-9.]+ s: inputs stroke_front recovering' \
	"$T/daemon.log" || fail "no notice line for recovering"
grep -qE '^<3>input stroke_front: fault confirmed' "$T/daemon.log" || fail "no input fault line"
echo "figure: log sample: $(grep -m1 -E '^<3>fail-safe: ' "$T/daemon.log")"
exit 0
