#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# load.sh: receive losses of suspd next to candump's under the same traffic, inside one
# User-Mode Linux guest (vcan-scripts/uml-run). For each rate, suspd (shipped configuration,
# STATE_DIRECTORY on the guest's tmpfs) and candump -d (kernel filter 100:7FF, the same frames
# suspd's filter lets through) receive at the same time while cangen sends front stroke
# frames (id 0x100, DLC 4, incrementing payload: the E2E check fails, so the core goes
# fail-safe, but every frame is still decoded and steps the core: the daemon's most expensive
# frame). Paced rates first (cangen -g 2, 1, 0.5, 0.25 ms), then saturation (cangen -g 0).
# Both drop counts come from SO_RXQ_OVFL: candump -d prints them, suspd logs its counters on
# SIGTERM ("stopped: rx N frames, ignored N, kernel drops N, ..."). Prints, per rate, what was
# sent, what each received and lost, and the drop fractions; then the highest paced rate at
# which candump lost nothing and whether suspd lost anything there. Both use the kernel's
# default receive buffer (can.rcvbuf_bytes = 0). Owns only build/host/bench/out/load.
# Prints figures; exit 1 when a run fails, 77 when User-Mode Linux is missing.
#
# What was sent is not taken from cangen: on vcan every frame reaches each socket's queue or
# its SO_RXQ_OVFL count, so each receiver's received + dropped is what was sent (the two must
# agree; the report shows both; candump prints its drop count only with the next frame it
# receives, so drops at the very end may be missing from its figure).
#
# Environment: LOAD_SECONDS of sending per rate (default 8).
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 1
B=${B:-build/host}
out=$top/$B/bench/out/load

# One rate: "one GAP_MS NAME", LOAD_SECONDS of cangen; leaves NAME.suspd.err, NAME.candump.
one()
{
	local gap=$1 name=$2 pid_s pid_d
	"$B/bin/suspd" -c config/suspd.conf -i vcan0 2>"$out/$name.suspd.err" &
	pid_s=$!
	candump -d -L vcan0,100:7FF >"$out/$name.candump" &
	pid_d=$!
	# READY=1 is not observable without a notify socket here; its log line is.
	for _ in $(seq 100); do
		grep -q "running on" "$out/$name.suspd.err" && break
		sleep 0.1
	done
	sleep 0.5
	timeout "$LOAD_SECONDS" cangen vcan0 -I 100 -L 4 -D i -g "$gap" 2>"$out/$name.cangen.err"
	sleep 1
	kill -TERM "$pid_s" "$pid_d"
	wait "$pid_s" "$pid_d" 2>/dev/null
}

guest()
{
	export STATE_DIRECTORY=/tmp/suspd-state
	mkdir -p "$STATE_DIRECTORY"
	one 2 r0500
	one 1 r1000
	one 0.5 r2000
	one 0.25 r4000
	one 0 sat
}

if [ "${1:-}" = --guest ]; then
	guest
	exit $?
fi

export LOAD_SECONDS=${LOAD_SECONDS:-8}
if [ ! -x "$B/bin/suspd" ]; then
	echo "load.sh: $B/bin/suspd is missing (make builds it)" >&2
	exit 1
fi
if ! command -v linux.uml >/dev/null && ! command -v linux >/dev/null; then
	echo "load.sh: skipped: User-Mode Linux is not installed" >&2
	exit 77
fi
if [ "${1:-}" != --report ]; then
	rm -rf "$out"
	mkdir -p "$out"
	echo "\$ LOAD_SECONDS=$LOAD_SECONDS UML_TIMEOUT=400" \
		"vcan-scripts/uml-run tests/bench/load.sh --guest"
	if ! UML_TIMEOUT=400 vcan-scripts/uml-run tests/bench/load.sh --guest; then
		echo "load.sh: guest run failed" >&2
		exit 1
	fi
fi
/usr/bin/python3 - "$out" <<'PY'
import re, sys

out = sys.argv[1]
runs = [("r0500", "cangen -g 2"), ("r1000", "cangen -g 1"), ("r2000", "cangen -g 0.5"),
        ("r4000", "cangen -g 0.25"), ("sat", "cangen -g 0")]
best = None
for name, how in runs:
    got, drops, t = 0, 0, []
    for line in open(f"{out}/{name}.candump"):
        m = re.search(r"total drops (\d+)", line)
        if m:
            drops = int(m.group(1))
        elif " 100#" in line:
            got += 1
            t.append(float(line.split()[0].strip("()")))
    m = None
    for line in open(f"{out}/{name}.suspd.err"):
        m = re.search(r"stopped: rx (\d+) frames, ignored (\d+), kernel drops (\d+)", line) or m
    if not m:
        print(f"{how}: suspd did not report its counters")
        sys.exit(1)
    s_rx, s_ign, s_drop = (int(x) for x in m.groups())
    s_got = s_rx + s_ign
    sent, s_sent = got + drops, s_got + s_drop
    if not sent or not s_sent:
        print(f"{how}: nothing received")
        sys.exit(1)
    rate = sent / float(__import__("os").environ.get("LOAD_SECONDS", "8"))
    print(f"{how}: {sent} frames sent (suspd saw {s_sent}), {rate:.0f} frames/s; candump "
          f"received {got}, dropped {drops} ({drops / sent:.1%}); suspd received {s_got}, "
          f"dropped {s_drop} ({s_drop / s_sent:.1%})")
    if name != "sat" and drops == 0:
        best = (how, rate, s_drop, s_got, s_sent)
if best:
    how, rate, s_drop, s_got, sent = best
    print(f"highest paced rate without candump losses: {how} ({rate:.0f} frames/s): suspd "
          f"{'lost nothing' if s_drop == 0 else f'LOST {s_drop} frames'}")
else:
    print("candump lost frames at every paced rate (machine too loaded?)")
PY
