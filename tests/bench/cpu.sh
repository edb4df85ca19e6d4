#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# cpu.sh: what the daemon costs. Two parts:
#  1. On the host, repeatable: build/host/bench/bench_frames --count N (the daemon's per-frame
#     work in one process: map_rx_apply, ctl_step on stroke frames and the 10 ms tick,
#     map_build_command; see tests/bench/bench_frames.c) under valgrind --tool=callgrind for
#     two N; the difference of the totals over the difference of N is the instruction count per
#     received frame (set-up cancels out), and the inclusive counts of ctl_step, map_rx_apply
#     and map_build_command over their call counts give the cost per control step, per decode
#     and per encode. System calls are not in these counts (the event loop's epoll_wait, recvmsg
#     and sendmsg cost about 41 us each inside User-Mode Linux, far more than the code).
#  2. Inside one User-Mode Linux guest, the real daemon with the shipped configuration
#     (STATE_DIRECTORY on the guest's tmpfs): the time from exec to READY=1 on a NOTIFY_SOCKET
#     this script owns (best and median of 5 starts), then one run under traffic
#     (tests/bench/tools/stroke_drive, 15 s) with tests/bench/tools/preload/alloc_count.so
#     preloaded, which counts heap calls before READY=1, between READY=1 and STOPPING=1 (must
#     be zero) and after; VmRSS and VmHWM from /proc/PID/status at the end of the traffic.
# Owns only its output directory (build/host/bench/out/cpu). Prints figures; exit 1 when a
# step fails to run. The UML part is skipped (said so) when User-Mode Linux is missing.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 1
B=${B:-build/host}
out=$top/$B/bench/out/cpu

guest()
{
	export STATE_DIRECTORY=/tmp/suspd-state
	mkdir -p "$STATE_DIRECTORY"
	/usr/bin/python3 "$out/guest.py" "$B/bin/suspd" config/suspd.conf "$out" \
		"$B/bench/tools/stroke_drive"
}

if [ "${1:-}" = --guest ]; then
	guest
	exit $?
fi

for p in "$B/bin/suspd" "$B/bench/bench_frames" "$B/bench/tools/stroke_drive"; do
	if [ ! -x "$p" ]; then
		echo "cpu.sh: $p is missing (make bench builds it)" >&2
		exit 1
	fi
done
rm -rf "$out"
mkdir -p "$out"
status=0

# ---- 1. instructions, host ---------------------------------------------------------------
n1=20000
n2=120000
if command -v valgrind >/dev/null; then
	for n in $n1 $n2; do
		echo "\$ valgrind --tool=callgrind --callgrind-out-file=$out/cg.$n $B/bench/bench_frames --count $n"
		valgrind --tool=callgrind --callgrind-out-file="$out/cg.$n" \
			"$B/bench/bench_frames" --count "$n" >"$out/count.$n" 2>"$out/vg.$n" || status=1
		cat "$out/count.$n"
		callgrind_annotate --inclusive=yes --threshold=100 "$out/cg.$n" >"$out/annot.$n" 2>&1
	done
	/usr/bin/python3 - "$out" $n1 $n2 <<'PY' || status=1
import re, sys

out, n1, n2 = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])

def load(n):
    counts = dict(re.findall(r"(\w+) (\d+)", open(f"{out}/count.{n}").read()))
    incl = {}
    for line in open(f"{out}/annot.{n}"):
        m = re.match(r"\s*([\d,]+) .*:(\w+) ", line)
        if m:
            incl.setdefault(m.group(2), int(m.group(1).replace(",", "")))
        m = re.match(r"\s*([\d,]+) .*PROGRAM TOTALS", line)
        if m:
            incl["TOTAL"] = int(m.group(1).replace(",", ""))
    return {k: int(v) for k, v in counts.items() if v.isdigit()}, incl

c1, i1 = load(n1)
c2, i2 = load(n2)
d = lambda k: i2.get(k, 0) - i1.get(k, 0)
frames = c2["frames"] - c1["frames"]
steps = c2["steps"] - c1["steps"]
cmds = c2["commands"] - c1["commands"]
print(f"instructions per received frame (whole pipeline, incl. its share of steps and "
      f"encodes): {d('TOTAL') / frames:.0f}")
print(f"  per map_rx_apply (decode + E2E check): {d('map_rx_apply') / frames:.0f}")
print(f"  per ctl_step (control step, {steps / frames:.2f} steps per frame): "
      f"{d('ctl_step') / steps:.0f}")
print(f"  per map_build_command (encode + E2E, {cmds} commands): "
      f"{d('map_build_command') / cmds:.0f}")
print(f"  (differences of two callgrind runs of {n1} and {n2} frames; set-up cancels out)")
PY
else
	echo "cpu.sh: valgrind is not installed: no instruction counts" >&2
	status=1
fi

# ---- 2. the running daemon, UML ------------------------------------------------------------
if ! command -v linux.uml >/dev/null && ! command -v linux >/dev/null; then
	echo "cpu.sh: User-Mode Linux is not installed: no start-up time, memory or allocation figures" >&2
	exit $status
fi
cc=${CC:-cc}
if ! $cc -std=c17 -O2 -Wall -Wextra -Werror -shared -fPIC -o "$out/alloc_count.so" \
	tests/bench/tools/preload/alloc_count.c; then
	echo "cpu.sh: cannot build alloc_count.so" >&2
	exit 1
fi
cat >"$out/guest.py" <<'PY'
# Guest side of cpu.sh: start-up time to READY=1, then one run under traffic.
import os, signal, socket, subprocess, sys, time

suspd, conf, out, drive = sys.argv[1:5]

import threading

def drain(s):
    while True:
        s.recv(4096)

# The notify sockets stay open and are read after READY=1 as systemd reads them: the daemon's
# later sd_notify calls (STATUS=, WATCHDOG=) succeed and never block on a full queue.
def start(extra_env):
    path = f"/tmp/notify.{time.monotonic_ns()}"
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    s.bind(path)
    env = dict(os.environ, NOTIFY_SOCKET=path, **extra_env)
    t0 = time.monotonic()
    p = subprocess.Popen([suspd, "-c", conf, "-i", "vcan0"], env=env,
                         stderr=open(f"{out}/suspd.err", "a"))
    s.settimeout(30)
    while True:
        msg = s.recv(4096).decode()
        if "READY=1" in msg.split("\n"):
            dt = time.monotonic() - t0
            s.settimeout(None)
            threading.Thread(target=drain, args=(s,), daemon=True).start()
            return p, dt

def mem(pid):
    st = dict(l.split(":", 1) for l in open(f"/proc/{pid}/status") if ":" in l)
    return ", ".join(f"{k} {st[k].strip()}" for k in ("VmRSS", "VmHWM", "RssAnon", "RssFile"))

def rollup(pid):
    r = {}
    for l in open(f"/proc/{pid}/smaps_rollup"):
        f = l.split()
        if len(f) == 3 and f[2] == "kB":
            r[f[0].rstrip(":")] = int(f[1])
    return (f"Pss {r.get('Pss', 0)} kB, Private_Clean {r.get('Private_Clean', 0)} kB, "
            f"Private_Dirty {r.get('Private_Dirty', 0)} kB, Shared_Clean "
            f"{r.get('Shared_Clean', 0)} kB, AnonHugePages {r.get('AnonHugePages', 0)} kB")

# Who the resident pages belong to: the daemon's own (its binary, heap, stack, anonymous
# mappings), the C library (libc, ld.so), libm, libsystemd with what it pulls in, the rest.
GROUPS = [("suspd's own (binary, heap, stack, anonymous)", ("suspd", "[anon]", "[heap]", "[stack]")),
          ("libc + ld.so", ("libc.so", "ld-linux")), ("libm", ("libm.so",)),
          ("libsystemd + libgcrypt, libgpg-error, libzstd, liblzma, liblz4, libcap",
           ("libsystemd", "libgcrypt", "libgpg-error", "libzstd", "liblzma", "liblz4", "libcap")),
          ("libconfig + libsocketcan", ("libconfig", "libsocketcan"))]

def groups(by_file):
    tot = {}
    for k, v in by_file.items():
        g = next((n for n, keys in GROUPS if any(k.startswith(x) for x in keys)), "other")
        tot[g] = tot.get(g, 0) + v
    return "; ".join(f"{n} {tot[n]}" for n, _ in GROUPS + [("other", ())] if n in tot)

times = []
for _ in range(5):
    p, dt = start({})
    times.append(dt * 1000)
    time.sleep(0.5)
    idle = mem(p.pid)
    idle_roll = rollup(p.pid)
    p.send_signal(signal.SIGTERM)
    p.wait()
times.sort()
print(f"start to READY=1: best {times[0]:.1f} ms, median {times[2]:.1f} ms of 5 starts "
      f"(exec of suspd to READY=1 on NOTIFY_SOCKET, inside User-Mode Linux)")

drv = subprocess.Popen([drive, "vcan0", "dbc/suspension.dbc", "15", "2"],
                       stderr=open(f"{out}/drive.err", "w"))
time.sleep(0.3)
p, dt = start({"LD_PRELOAD": f"{out}/alloc_count.so", "ALLOC_COUNT_OUT": f"{out}/alloc.txt"})
drv.wait()
busy = mem(p.pid)
busy_roll = rollup(p.pid)
by_file, cur = {}, None
for l in open(f"/proc/{p.pid}/smaps"):
    f = l.split()
    if len(f) >= 5 and "-" in f[0] and not f[0].endswith(":"):
        cur = os.path.basename(f[5]) if len(f) > 5 else "[anon]"
    elif f and f[0] == "Rss:":
        by_file[cur] = by_file.get(cur, 0) + int(f[1])
p.send_signal(signal.SIGTERM)
p.wait()
print(f"resident memory 0.5 s after READY=1, no traffic: {idle}; {idle_roll}")
print(f"resident memory after 15 s of traffic (alloc_count.so preloaded): {busy}; {busy_roll} "
      "(aim: under 3 MB; RssFile is the mapped binary and shared libraries)")
print("  Rss by owner (kB): " + groups(by_file))
print("  Rss by mapping (kB): " + ", ".join(
    f"{k} {v}" for k, v in sorted(by_file.items(), key=lambda kv: -kv[1]) if v >= 16))
print("heap calls (LD_PRELOAD alloc_count.so, phases split at the daemon's sd_notify): "
      + open(f"{out}/alloc.txt").read().strip())
print(open(f"{out}/drive.err").read().strip())
for l in open(f"{out}/suspd.err"):
    if "stopped:" in l:
        last = l.strip()
print(last)

PY
echo "\$ vcan-scripts/uml-run tests/bench/cpu.sh --guest    (runs $out/guest.py)"
UML_TIMEOUT=300 vcan-scripts/uml-run tests/bench/cpu.sh --guest || status=1
exit $status
