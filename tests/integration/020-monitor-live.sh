#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# suspctl monitor -i IFACE on a real vcan bus against a running suspd (issue 17, item 3): with
# the feeder's strokes, speed and mode request on the bus, --json updates come about 5 times a
# second (their spacing measured on the monitor's clock, the guest's stalls told apart by the
# monitor's own frame count: an update that saw no new frame is a stall, not lateness) and
# show what the bus carries: fail-safe ok, the travel and speed the feeder sends, the mode
# suspd reports, frames and no E2E error per input. Then the stroke frames get a bad CRC: the
# monitor counts E2E errors on both stroke messages and shows suspd's fail-safe state safe
# with the stroke faults by name; after the fault is gone, ok again. The text screen (no
# terminal: plain rows) fits 80 columns. A run in which suspd itself left ok because the guest
# stalled (its status frames say so, after a gap of the stroke timeout in the feeder's strokes
# or its own commands) is run again, up to three times: the monitor then showed the truth.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 100:7FE,200:700
ctrl stroke_f=20 stroke_r=8 speed=20 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '210#..[23]' 15 || fail "suspd never reached fs ok"

# judged WHAT CMD...: runs CMD, a monitor run and its check, whose status 2 means that the only
# fault found is a fail-safe state other than ok. Then suspd's status frames over the run must
# show that state too (fs not ok or degraded), after a gap of at least the stroke timeout less
# 30 ms (120 ms) in the feeder's strokes or suspd's commands from 3 s before the run on: the
# guest stalled, suspd went safe as it must, and the run is repeated (three runs in all).
# Anything else fails.
judged()
{
	local what=$1 k a b rc n_safe gap g id
	shift
	for ((k = 1; k <= 3; k++)); do
		a=$(now_s)
		"$@"
		rc=$?
		b=$(now_s)
		[ "$rc" -eq 0 ] && return 0
		[ "$rc" -eq 2 ] || fail "$what (above)"
		# the dump holds every frame up to the run's end
		wait_frame_after '210#' "$b" 10 >/dev/null || fail "$what: no status frame after the run"
		n_safe=$(awk -v id="$IFACE" -v a="$a" -v b="$b" '$2 == id && $3 ~ /^210#/ {
			t = substr($1, 2, length($1) - 2) + 0; if (t < a || t > b) next
			fs = int((index("0123456789ABCDEF", toupper(substr($3, 7, 1))) - 1) / 2)
			if (fs != 1 && fs != 2) n++ } END { print n + 0 }' "$T/dump.log")
		gap=0
		for id in 100 101 200; do
			g=$(max_gap_ms "$id" "$(echo "$a - 3" | bc)" "$b")
			[ "$g" -gt "$gap" ] && gap=$g
		done
		if [ "$n_safe" -eq 0 ] || [ "$gap" -lt 120 ]; then
			fail "$what: not ok in the monitor; $n_safe status frames of suspd's not ok in" \
				"the run, largest gap of the strokes or commands $gap ms"
		fi
		echo "figure: $what: suspd not ok in a guest stall ($gap ms, $n_safe status frames): again"
	done
	fail "$what: suspd left ok in a guest stall in each of 3 runs"
}

# monitor N FILE: N --json updates of the monitor into FILE
monitor()
{
	timeout 60 "$BIN/suspctl" monitor -i "$IFACE" --config "$T/suspd.conf" --json --updates "$1" \
		>"$2" 2>"$T/monitor.err" || fail "suspctl monitor: exit $?: $(head -n 3 "$T/monitor.err")"
}

# healthy: 15 updates and their check (status 2: only the fail-safe state is wrong)
healthy()
{
	monitor 15 "$T/ok.jsonl"
	"$PY" - "$T/ok.jsonl" <<'EOF'
import json, sys
objs = [json.loads(l) for l in open(sys.argv[1])]
bad = []
fs_bad = []
if len(objs) != 15:
    bad.append("%d updates, want 15" % len(objs))
last = objs[-1]
# spacing: the updates that saw frames (a stalled guest delivers none) are 0.2 s apart
gaps = sorted(b["t_s"] - a["t_s"] for a, b in zip(objs, objs[1:]) if b["frames"] > a["frames"])
med = gaps[len(gaps) // 2] if gaps else 0
print("figure: monitor updates: median %.3f s apart (%d of %d with new frames)"
      % (med, len(gaps), len(objs) - 1))
if not 0.15 <= med <= 0.25:
    bad.append("median update spacing %.3f s, want 0.2" % med)
if last.get("fail_safe") != "ok":
    fs_bad.append("fail-safe %s, want ok" % last.get("fail_safe"))
if last.get("mode_selected") != "sport" or last.get("mode") != "sport":
    bad.append("mode %s (selected %s), want sport" % (last.get("mode"), last.get("mode_selected")))
front, rear = last["axles"]
if front["travel_mm"] is None or abs(front["travel_mm"] - 20) > 0.5:
    bad.append("front travel %s mm, want 20" % front["travel_mm"])
if last["speed_kph"] is None or abs(last["speed_kph"] - 20) > 0.5:
    bad.append("speed %s km/h, want 20" % last["speed_kph"])
if front["cmd_comp_ls"] is None:
    bad.append("no damper command seen")
ins = {i["message"]: i for i in last["inputs"]}
for m in ("SUSP_STROKE_F", "SUSP_STROKE_R", "VEH_SPEED"):
    if ins[m]["frames"] == 0 or ins[m]["e2e_errors"] != 0:
        bad.append("%s: %d frames, %d E2E errors" % (m, ins[m]["frames"], ins[m]["e2e_errors"]))
# a stall of the guest just before the last update (its spacing beyond 0.2 s) ages the status
# by as much: credited
stall = max(0.0, last["t_s"] - objs[-2]["t_s"] - 0.2) if len(objs) > 1 else 0.0
if last["status_age_s"] is None or last["status_age_s"] > 1.0 + stall:
    bad.append("status %s s old (guest stall before the update %.3f s)"
               % (last["status_age_s"], stall))
for b in bad + fs_bad:
    print("monitor: " + b)
sys.exit(1 if bad else 2 if fs_bad else 0)
EOF
}
judged "the monitor's view of a healthy bus" healthy

ctrl bad_crc=1
t=$(event_time bad_crc=1)
wait_frame_after '210#..[6-9]' "$t" 10 >/dev/null || fail "suspd did not go safe on bad CRCs"
monitor 3 "$T/bad.jsonl"
"$PY" - "$T/bad.jsonl" <<'EOF' || fail "the monitor's view of the bad CRCs is wrong (above)"
import json, sys
last = [json.loads(l) for l in open(sys.argv[1])][-1]
bad = []
if last.get("fail_safe") not in ("safe", "recovering"):
    bad.append("fail-safe %s, want safe" % last.get("fail_safe"))
if "stroke0" not in last.get("faults", []) or "e2e" not in last.get("faults", []):
    bad.append("faults %s, want stroke0 and e2e among them" % last.get("faults"))
ins = {i["message"]: i for i in last["inputs"]}
for m in ("SUSP_STROKE_F", "SUSP_STROKE_R"):
    if ins[m]["e2e_errors"] == 0 or ins[m]["last_e2e"] != "crc error":
        bad.append("%s: %d E2E errors, last %s" % (m, ins[m]["e2e_errors"], ins[m]["last_e2e"]))
print("figure: monitor in the fault: %s, faults %s, E2E errors %d front, %d rear" % (
    last.get("fail_safe"), ",".join(last.get("faults", [])), ins["SUSP_STROKE_F"]["e2e_errors"],
    ins["SUSP_STROKE_R"]["e2e_errors"]))
for b in bad:
    print("monitor: " + b)
sys.exit(1 if bad else 0)
EOF

ctrl bad_crc=0
t=$(event_time bad_crc=0)
wait_frame_after '210#..[23]' "$t" 10 >/dev/null || fail "no recovery after the bad CRCs"
# text_screen: two updates of the text screen and their check (status 2: not ok)
text_screen()
{
	timeout 30 "$BIN/suspctl" monitor -i "$IFACE" --config "$T/suspd.conf" --updates 2 \
		>"$T/screen.txt" 2>"$T/monitor.err" ||
		fail "suspctl monitor (text): $(head -n 3 "$T/monitor.err")"
	grep -q "^suspctl monitor  $IFACE  " "$T/screen.txt" ||
		fail "no header: $(head -n 2 "$T/screen.txt")"
	[ "$(awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }' "$T/screen.txt")" -le 80 ] ||
		fail "a row is wider than 80 columns"
	grep -Eq '^fail-safe ok for' "$T/screen.txt" && return 0
	echo "monitor: not ok again: $(grep fail-safe "$T/screen.txt")"
	return 2
}
judged "the monitor's text screen" text_screen

daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
