#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# latency.sh: delay from a stroke frame on the bus to the damper command frame it causes, from
# kernel receive timestamps (SO_TIMESTAMP of a passive candump -L socket) of both frames,
# inside one User-Mode Linux guest (vcan-scripts/uml-run). Two runs under the same traffic
# (tests/bench/tools/stroke_drive: the vehicle's frames at their DBC cycle, one wake per 2 ms,
# the front stroke frame last in each wake):
#   (a) suspd with the shipped configuration plus failsafe.command_on_stroke = true (a command
#       frame after every stroke frame's step) and bottom_out.hold_ms = 0 (see below), on
#       vcan0; every TOGGLE-th wake the front travel jumps across the bottom-out thresholds,
#       which changes the overlay set; the sample is the first command frame after that stroke
#       frame that carries the new state (DamperCmd_F_CompLS = act_max under bottom-out, below
#       it otherwise), so each sample is a command caused by its stroke frame;
#   (b) tests/bench/tools/can_echo 100 -> 200, the floor: every front stroke frame is a sample;
#   (c) the same floor reading every frame of the bus (can_echo MASK 0), as the daemon reads
#       its whole receive set, still echoing only 0x100;
#   (a2) run (a) again while a workshop tester (tests/bench/tools/dtc_tester.py) reads the
#       fault memory in a loop, LAT_DTC_RATE requests a second (count, list, record pages):
#       its p99 against (a)'s shows what reading DTCs costs the commands.
# Prints p50, p99, max of each and the ratios of the p99s. Settings that differ from the
# shipped configuration, none of them on the path from frame to command (the same decode,
# step and encode run):
#  - bottom_out.hold_ms = 0: the shipped 150 ms hold allows at most ~13 caused commands a
#    second (10,000 samples would take 13 minutes);
#  - every input's timeout_ms = 500 (the 1 s oil temperatures keep theirs), failsafe.ftt_ms =
#    1000 (which must cover it), and the front stroke's max_rate_per_s raised: on this shared,
#    overloaded machine the whole guest is often descheduled for tens of ms, the inputs then
#    time out (or a frame received during a long drain is stamped with the wake's time and
#    reads as too fast a change), and the core would spend the run in fail-safe, where the
#    guard is off and no command follows.
# Owns only its output directory (build/host/bench/out/latency). Prints figures, never fails
# on speed; exit 1 when a run fails or yields no samples, 77 when User-Mode Linux is missing.
#
# Environment: LAT_DTC_RATE (requests a second of run (a2), default 50; 0 leaves it out),
# LAT_SECONDS (each suspd run, default 480), LAT_FLOOR_SECONDS (each floor, default
# 45), LAT_TOGGLE (wakes of 2 ms between jumps, default 15 = 30 ms: far above the floor's p99
# on this machine, so fewer than 1 % of the samples are censored and the p99 is a number; up
# to 33 samples a second, about 21 with the sender's late wakes: 10,000 in 480 s). "latency.sh --report"
# prints the figures of the last run again from its logs.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 1
B=${B:-build/host}
out=$top/$B/bench/out/latency

# suspd_run NAME [TESTER_SECONDS]: one suspd run under the drive into $out/NAME.log; with
# TESTER_SECONDS, a tester reads the fault memory in a loop meanwhile (dtc_tester.py).
suspd_run()
{
	local name=$1 pid_d pid_s pid_v pid_t=
	candump -L vcan0,100:7FF,200:7FF,210:7FF,230:7FF >"$out/$name.log" &
	pid_d=$!
	# The vehicle first, so no input of the daemon times out waiting for its first sample.
	"$B/bench/tools/stroke_drive" vcan0 dbc/suspension.dbc "$LAT_SECONDS" "$LAT_TOGGLE" \
		2>"$out/drive-$name.err" &
	pid_v=$!
	sleep 0.3
	rm -rf "$STATE_DIRECTORY"/*
	"$B/bin/suspd" -c "$out/suspd.conf" -i vcan0 2>"$out/$name.err" &
	pid_s=$!
	if [ -n "${2:-}" ]; then
		sleep 1
		/usr/bin/python3 tests/bench/tools/dtc_tester.py vcan0 "$2" "$LAT_DTC_RATE" \
			2>"$out/$name-tester.err" &
		pid_t=$!
	fi
	wait "$pid_v"
	[ -n "$pid_t" ] && wait "$pid_t"
	kill -TERM "$pid_s"
	wait "$pid_s"
	echo "suspd exit $?" >>"$out/$name.err"
	kill -TERM "$pid_d"
	wait "$pid_d" 2>/dev/null
}

guest()
{
	local pid_d pid_e
	export STATE_DIRECTORY=/tmp/suspd-state
	mkdir -p "$STATE_DIRECTORY"

	suspd_run suspd
	if [ "$LAT_DTC_RATE" != 0 ]; then
		suspd_run suspd-dtc $((LAT_SECONDS - 2))
	fi

	candump -L vcan0,100:7FF,200:7FF >"$out/floor.log" &
	pid_d=$!
	"$B/bench/tools/can_echo" vcan0 100 200 &
	pid_e=$!
	sleep 0.5
	"$B/bench/tools/stroke_drive" vcan0 dbc/suspension.dbc "$LAT_FLOOR_SECONDS" 0 \
		2>"$out/drive-floor.err"
	sleep 0.2
	kill -TERM "$pid_e" "$pid_d"
	wait 2>/dev/null

	candump -L vcan0,100:7FF,200:7FF >"$out/floor-all.log" &
	pid_d=$!
	"$B/bench/tools/can_echo" vcan0 100 200 0 &
	pid_e=$!
	sleep 0.5
	"$B/bench/tools/stroke_drive" vcan0 dbc/suspension.dbc "$LAT_FLOOR_SECONDS" 0 \
		2>"$out/drive-floor-all.err"
	sleep 0.2
	kill -TERM "$pid_e" "$pid_d"
	wait 2>/dev/null
	return 0
}

if [ "${1:-}" = --guest ]; then
	guest
	exit $?
fi

export LAT_SECONDS=${LAT_SECONDS:-480} LAT_FLOOR_SECONDS=${LAT_FLOOR_SECONDS:-45}
export LAT_TOGGLE=${LAT_TOGGLE:-15} LAT_DTC_RATE=${LAT_DTC_RATE:-50}
for p in "$B/bin/suspd" "$B/bench/tools/stroke_drive" "$B/bench/tools/can_echo"; do
	if [ ! -x "$p" ]; then
		echo "latency.sh: $p is missing (make bench builds it)" >&2
		exit 1
	fi
done
if ! command -v linux.uml >/dev/null && ! command -v linux >/dev/null; then
	echo "latency.sh: skipped: User-Mode Linux is not installed" >&2
	exit 77
fi
if [ "${1:-}" != --report ]; then
	rm -rf "$out"
	mkdir -p "$out"
	sed -e "s|^dbc = .*|dbc = \"$top/dbc/suspension.dbc\";|" \
		-e '/^bottom_out = {/,/^};/s/hold_ms = [0-9]*/hold_ms = 0/' \
		-e '/^inputs = {/,/^};/{/DAMPER_TEMP/!s/^\(\t\tsignal = .*\)$/\1\n\t\ttimeout_ms = 500;/}' \
		-e '/^\tstroke_front = {/,/^\t};/s/max_rate_per_s = [0-9.]*/max_rate_per_s = 1000000.0/' \
		-e 's/^\tftt_ms = [0-9]*/\tftt_ms = 1000/' \
		-e 's/^\tcommand_on_stroke = false;/\tcommand_on_stroke = true;/' \
		config/suspd.conf >"$out/suspd.conf"
	tmo=$((2 * LAT_SECONDS + 2 * LAT_FLOOR_SECONDS + 120))
	echo "\$ LAT_SECONDS=$LAT_SECONDS LAT_FLOOR_SECONDS=$LAT_FLOOR_SECONDS" \
		"LAT_TOGGLE=$LAT_TOGGLE LAT_DTC_RATE=$LAT_DTC_RATE UML_TIMEOUT=$tmo vcan-scripts/uml-run tests/bench/latency.sh --guest"
	UML_TIMEOUT=$tmo vcan-scripts/uml-run tests/bench/latency.sh --guest
	rc=$?
	if [ $rc -ne 0 ]; then
		echo "latency.sh: guest run failed ($rc)" >&2
		exit 1
	fi
fi
cat "$out/drive-suspd.err" "$out/drive-floor.err" "$out/drive-floor-all.err"
grep -E "stopped|exit" "$out/suspd.err"
[ -f "$out/suspd-dtc.err" ] && grep -E "stopped|exit" "$out/suspd-dtc.err" &&
	cat "$out/suspd-dtc-tester.err"
/usr/bin/python3 - "$out" <<'PY'
import sys

out = sys.argv[1]

def frames(path):
    for line in open(path):
        p = line.split()
        if len(p) != 3:
            continue
        cid, _, data = p[2].partition("#")
        yield float(p[0].strip("()")), int(cid, 16), bytes.fromhex(data)

def pct(v, q):
    return v[min(len(v) - 1, int(q * len(v)))]

def stats(name, lat, extra):  # the p99 in us; p50 and p90 kept in stats.p50_p90
    lat.sort()
    us = [x * 1e6 for x in lat]
    if not us:
        print(f"{name}: no samples ({extra})")
        return None
    stats.p50_p90[name] = (pct(us, .5), pct(us, .9))
    f = lambda v: f"{v:.0f} us" if v != float("inf") else "> spacing"
    over = sum(1 for v in us if v > 20000) / len(us)
    sp = int(__import__("os").environ.get("LAT_TOGGLE", "15")) * 2
    over_sp = sum(1 for v in us if v > sp * 1000) / len(us)
    print(f"{name}: {len(us)} samples, p50 {f(pct(us, .5))}, p90 {f(pct(us, .9))}, "
          f"p99 {f(pct(us, .99))}, max {f(us[-1])}, {over_sp:.1%} above {sp} ms, "
          f"{over:.1%} above 20 ms ({extra})")
    return pct(us, .99)

# suspd: a trigger is a front stroke frame whose travel crossed the bottom-out thresholds. The
# command frames are read as states (DamperCmd_F_CompLS 20 = bottom-out, 12 = the safe
# setting, anything else = normal); the caused command of a trigger is the first command after
# it whose state differs from the previous command's and is the trigger's state. A trigger
# whose caused command does not come before the next trigger (LAT_TOGGLE wakes later) is
# censored: its latency is at least that spacing (the daemon steps on each stroke frame, so two
# triggers read in one wake still get a command each, but the next trigger's state change hides
# the late one), and it counts in the percentiles as infinite, so a p99 shown as
# "> spacing" means more than 1 % were censored. Triggers while the status frame (SUSP_STATUS,
# 100 ms) reports a state other than ok or degraded (init, safe, recovering: the guard is off)
# are not counted. The first WARMUP seconds are left out: the core starts in its init state
# and needs the recovery hold (1 s) before the guard acts.
stats.p50_p90 = {}
WARMUP = 3.0
spacing = int(__import__("os").environ.get("LAT_TOGGLE", "15")) * 2

def caused(log, name, err):
    lat, trig, censored, prev, pending, t0, last = [], 0, 0, None, None, None, None
    active, skipped = False, 0
    for ts, cid, d in frames(log):
        t0 = ts if t0 is None else t0
        if ts - t0 < WARMUP:
            continue
        if cid == 0x100:
            deep = (d[2] | d[3] << 8) / 100.0 > 60.0
            if prev is not None and deep != prev:
                if pending:
                    censored += 1
                pending = None
                if active:
                    trig += 1
                    pending = (ts, deep)
                else:
                    skipped += 1
            prev = deep
        elif cid == 0x210:
            active = (d[1] >> 5) & 7 in (1, 2)
            if not active and pending:
                pending = None
                trig -= 1
                skipped += 1
        elif cid == 0x200:
            state = "deep" if d[2] == 40 else "safe" if d[2] == 24 else "normal"
            if pending and state != last and state == ("deep" if pending[1] else "normal"):
                lat.append(ts - pending[0])
                pending = None
            last = state
    lat += [float("inf")] * censored
    return stats(name, lat,
                 f"{trig} triggers after {WARMUP:.0f} s with the guard active, {censored} "
                 f"censored (no caused command within the {spacing} ms to the next trigger); "
                 f"{skipped} triggers while the core was not ok/degraded (see {err})")

a = caused(f"{out}/suspd.log", "suspd (stroke frame -> caused DAMPER_CMD)", "suspd.err")
import os
ad = None
if os.path.exists(f"{out}/suspd-dtc.log"):
    ad = caused(f"{out}/suspd-dtc.log",
                "suspd with a tester reading DTCs (stroke frame -> caused DAMPER_CMD)",
                "suspd-dtc.err")

# floor: each echo carries the data of its frame (E2E counter and CRC: unique among the
# frames in flight), so an echo that comes after the next frame is still matched.
def floor(log, name):
    lat, n, pending = [], 0, {}
    for ts, cid, d in frames(log):
        if cid == 0x100:
            n += 1
            pending[d] = ts
        elif cid == 0x200 and d in pending:
            lat.append(ts - pending.pop(d))
    return stats(name, lat, f"{n} frames, {len(pending)} not echoed")

b = floor(f"{out}/floor.log", "floor (can_echo 100 -> 200)")
c = floor(f"{out}/floor-all.log", "floor reading every frame (can_echo 100 -> 200, mask 0)")
if a is None or b is None:
    sys.exit(1)
print(f"ratio of p99 suspd / floor: {a / b:.2f} (aim: within 1.5)")
if ad:
    (p50a, p90a), (p50d, p90d) = list(stats.p50_p90.values())[:2]
    print(f"suspd with the DTC tester / suspd alone: p50 {p50d / p50a:.2f}, p90 "
          f"{p90d / p90a:.2f}, p99 {ad / a:.2f} (aim: 1 within the noise of two runs; nan or inf "
          f"where a p99 is censored)")
if c:
    print(f"ratio of p99 suspd / floor reading every frame: {a / c:.2f}")
PY
