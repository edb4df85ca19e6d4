#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The fault memory in suspctl monitor and suspctl report (issue 16, item 4), on a real vcan bus
# against a running suspd: the stroke frames stop and come back (front stroke timeout,
# C1100-87). suspctl monitor -i, under tmux in an 80x24 pane as a person sees it
# (capture-pane), reads the fault memory itself and lists C1100-87 with its occurrences and
# status bits; a --passive monitor sends no request, and lists the DTC only once another tester
# (suspctl dtc read) has asked for it. The bus, recorded meanwhile, goes through suspctl
# report: the DTC read in the log, and C1100-87 among those the status frames' fault bits point
# at.
. "$(dirname "$0")/lib.sh"

OK_ST='210#..[23]'

command -v tmux >/dev/null || skip "tmux is not installed (vcan-scripts/install-deps)"
vcan_up
conf_for_bus_test
# room for the guest's stalls: only the fault caused here is recorded (as 012-dtc-faults)
conf_set inputs.stroke_front.timeout_ms=400 inputs.stroke_rear.timeout_ms=400 \
	failsafe.ftt_ms=600 failsafe.reaction_ms=100
candump_start "$T/dump.log"
ctrl stroke_f=20 stroke_r=8 speed=20 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame "$OK_ST" 15 || fail "never reached fs ok"

# A passive monitor from the start: it must never send a request. (The timeout is a hang guard
# for the whole of what follows, which a loaded guest stretches several times: the test's own.)
timeout 600 "$BIN/suspctl" monitor -i "$IFACE" --config "$T/suspd.conf" --passive --json \
	--rate 2 >"$T/passive.jsonl" 2>"$T/passive.err" &
passive_pid=$!
BG_PIDS+=($passive_pid)

export TMUX_TMPDIR=$T
sess=mon$$
tmux new-session -d -s "$sess" -x 80 -y 24 \
	"$BIN/suspctl monitor -i $IFACE --config $T/suspd.conf 2>$T/tmux-monitor.err" ||
	fail "tmux new-session failed"
trap 'tmux kill-server 2>/dev/null; it_cleanup' EXIT

# The stroke frames stop, then come back.
ctrl stop_stroke=1
t=$(event_time stop_stroke=1)
wait_frame_after '210#..[67]' "$t" 10 >/dev/null || fail "never the safe state"
ctrl stop_stroke=0
t=$(event_time stop_stroke=0)
wait_frame_after "$OK_ST" "$t" 10 >/dev/null || fail "no recovery"

# The monitor reads every 3 s (an answer it misses, 0.5 s late in a stalled guest, is asked for
# again 3 s later): within 30 s its screen lists C1100-87.
found=
for _ in $(seq 1 120); do
	tmux capture-pane -p -t "$sess" >"$T/screen.txt" 2>/dev/null
	if grep -q '^  C1100-87 ' "$T/screen.txt"; then
		found=1
		break
	fi
	sleep 0.25
done
sed 's/^/  | /' "$T/screen.txt"
[ -n "$found" ] || fail "the monitor's screen lists no C1100-87: $(cat "$T/tmux-monitor.err")"
grep -Eq '^dtcs      [1-9][0-9]* stored, read ' "$T/screen.txt" || fail "no DTC panel header"
row=$(grep '^  C1100-87 ' "$T/screen.txt")
echo "$row" | grep -Eq ' x[1-9][0-9]* ' || fail "no occurrence count: $row"
echo "$row" | grep -q 'TFTOC' || fail "not failed this cycle: $row"
echo "$row" | grep -q 'front stroke' || fail "no meaning: $row"
[ "$(wc -l <"$T/screen.txt")" -le 24 ] || fail "more than 24 rows"
[ "$(awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }' "$T/screen.txt")" -le 80 ] ||
	fail "a row is wider than 80 columns"
tmux kill-session -t "$sess"
sleep 0.5

# Another tester reads the fault memory: the passive monitor lists what it was answered.
# (10 s for each answer: one that comes in milliseconds, in a guest that stalls for 1-2 s)
"$BIN/suspctl" dtc read -i "$IFACE" -c "$T/suspd.conf" --timeout-ms 10000 >"$T/read.txt" ||
	fail "suspctl dtc read failed"
grep -q '^C1100-87 ' "$T/read.txt" || fail "suspctl dtc read lists no C1100-87"
# Stopped once an update (two a second) has the answers (a fixed 1.5 s could end before the
# monitor, held up by a stall, had printed one); the check below reads its last update.
for ((i = 0; i < 300; i++)); do
	grep -Eq '"answers":[1-9][0-9]*,.*"C1100-87"' "$T/passive.jsonl" && break
	sleep 0.2
done
kill -INT "$passive_pid"
wait "$passive_pid" 2>/dev/null
candump_stop

"$PY" - "$T/passive.jsonl" "$T/dump.log" <<'PYEOF' || fail "the passive monitor is wrong (above)"
import json, sys
objs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
bad = []
last = objs[-1]["dtcs"]
if last["reading"]:
    bad.append("a --passive monitor reads")
codes = {d["code"]: d for d in last["list"]}
if "C1100-87" not in codes or not codes["C1100-87"]["stored"]:
    bad.append("C1100-87 not listed as stored: %s" % last)
req = sum(1 for l in open(sys.argv[2]) if " 170#" in l)
resp = sum(1 for l in open(sys.argv[2]) if " 230#" in l)
print("figure: %d service requests, %d answers on the bus; passive monitor: %d answers seen, "
      "%d DTCs" % (req, resp, last["answers"], len(last["list"])))
if not last["answers"]:
    bad.append("the passive monitor saw no answer")
for b in bad:
    print("passive: " + b)
sys.exit(1 if bad else 0)
PYEOF

# The recorded bus through suspctl report.
"$BIN/suspctl" report --config "$T/suspd.conf" -o "$T/ride.html" --json "$T/dump.log" \
	>"$T/report.json" 2>"$T/report.err" || fail "suspctl report: $(head -n 3 "$T/report.err")"
"$PY" - "$T/report.json" "$T/ride.html" <<'PYEOF' || fail "the report's DTCs are wrong (above)"
import json, sys
r = json.load(open(sys.argv[1]))
html = open(sys.argv[2]).read()
bad = []
read = {d["code"]: d for d in r["dtcs"]["read"]}
if "C1100-87" not in read:
    bad.append("C1100-87 not among the DTCs read: %s" % list(read))
elif not read["C1100-87"]["occurrences"]:
    bad.append("C1100-87 read without occurrences: %s" % read["C1100-87"])
inf = r["dtcs"]["from_fault_bits"]
if "C1100-87" not in inf["whole_log"]:
    bad.append("C1100-87 not inferred from the fault bits: %s" % inf["whole_log"])
if not any("C1100-87" in e["at_start"] + e["during"] for e in inf["episodes"]):
    bad.append("no fail-safe episode points at C1100-87: %s" % inf["episodes"])
for s in ("<h2>Diagnostic trouble codes</h2>", 'id="dtcs"', 'id="dtc-inferred"', "C1100-87"):
    if s not in html:
        bad.append("the page has no %s" % s)
print("figure: report: %d DTCs read, inferred %s" % (len(read), " ".join(inf["whole_log"])))
for b in bad:
    print("report: " + b)
sys.exit(1 if bad else 0)
PYEOF
# the log, for tests/tools (KEEP_DTC_LOG=DIR copies it there)
[ -n "${KEEP_DTC_LOG:-}" ] && cp "$T/dump.log" "$KEEP_DTC_LOG/dtc-ride.log"

daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
