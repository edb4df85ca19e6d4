#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# dtc-crash.py SUSPD SUSPCTL CONF STATE_FILE KILLS: the kill -9 loop of 013-dtc-crash.sh in one
# process (every process costs a User-Mode Linux guest on a loaded host a few hundred ms). Starts
# suspd, kills it with SIGKILL (every tenth inside its state write, with the temporary file
# written and not yet renamed; the others in turn at a random moment of the start-up and at a
# random moment around the first write, calibrated on the first run), and after each kill
# checks the state file: byte for byte the previous generation, or a new one that
# `suspctl dtc read --state` accepts with the next operation cycle and the same number of
# stored DTCs. Prints a summary line
# "figure: ..." and exits 1 with the reason on the first violation.
import os
import random
import re
import signal
import subprocess
import sys
import time


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return b""


def dtc_read(suspctl, state):
    p = subprocess.run([suspctl, "dtc", "read", "--state", state], capture_output=True, text=True)
    if p.returncode != 0:
        return None, None, p.stderr.strip()
    m = re.match(r"(\d+) DTCs? with status mask 0x[0-9A-F]+ \(state file, operation cycle (\d+)\)",
                 p.stdout)
    if not m:
        return None, None, "unexpected output: " + p.stdout[:200]
    return int(m.group(1)), int(m.group(2)), p.stdout


def start(suspd, conf, log):
    return subprocess.Popen([suspd, "-c", conf], stdout=log, stderr=log)


# The write's first fsync (the temporary file's, before the rename) held for 2 s by strace:
# a write takes milliseconds, less than one poll of this loop on a loaded host, so a kill
# timed from outside would find it in flight only by luck.
HOLD = ["strace", "-f", "-qq", "-o", "/dev/null", "--seccomp-bpf", "-e", "trace=fsync",
        "-e", "inject=fsync:delay_exit=2000000:when=1"]


def start_held(suspd, conf, log):
    return subprocess.Popen(HOLD + [suspd, "-c", conf], stdout=log, stderr=log)


def child_of(pid):
    """The pid of pid's one child process (suspd under strace), or None."""
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                st = f.read()
        except OSError:
            continue
        # the command may hold spaces: the fields after it follow the last ')'
        if int(st[st.rindex(")") + 2:].split()[1]) == pid:
            return int(d)
    return None


def main():
    suspd, suspctl, conf, state, kills = sys.argv[1:6]
    kills = int(kills)
    tmp = os.path.join(os.path.dirname(state), ".suspd.state.tmp")
    log = open(os.path.join(os.path.dirname(state), "..", "crash-daemon.log"), "ab")
    n0, cycle, text = dtc_read(suspctl, state)
    if n0 is None:
        print("FAIL: no valid state before the loop: " + text)
        return 1
    prev = read(state)

    # Calibration: how long from the start to the first write of the state file.
    t0 = time.monotonic()
    p = start(suspd, conf, log)
    while read(state) == prev and time.monotonic() - t0 < 20:
        time.sleep(0.005)
    first_write_s = time.monotonic() - t0
    p.send_signal(signal.SIGKILL)
    p.wait()
    n, cycle2, text = dtc_read(suspctl, state)
    if n is None or cycle2 != cycle + 1 or n != n0:
        print("FAIL: calibration run: %s" % text)
        return 1
    cycle, prev = cycle2, read(state)
    # the write itself takes milliseconds, its moment jitters by tens
    lo, hi = 0.8 * first_write_s, 1.2 * first_write_s
    print("calibration: first write %.0f ms after the start; kills at the write, at 0..%.0f ms "
          "and at %.0f..%.0f ms" % (first_write_s * 1e3, hi * 1.1e3, lo * 1e3, hi * 1e3))

    written = inflight = 0
    t_loop = time.monotonic()
    for k in range(1, kills + 1):
        if k % 50 == 0:
            print("progress: %d kills, cycle %d, %.0f s" % (k, cycle, time.monotonic() - t_loop),
                  flush=True)
        if os.path.exists(tmp):
            os.unlink(tmp)
        # every tenth held: a start under strace cost the guest 2.7 s more than a plain one on a
        # loaded host (200 kills: 265 s with 66 held, 141 s with 20); the others in turn
        mode = 0 if k % 10 == 0 else k % 2 + 1
        if mode == 0:
            # inside the write: the temporary file is there and its fsync is held
            p = start_held(suspd, conf, log)
            end = time.monotonic() + 20
            while not os.path.exists(tmp) and time.monotonic() < end:
                time.sleep(0.001)
            victim = child_of(p.pid)
            if victim is None:
                print("FAIL: kill %d: no suspd under strace" % k)
                p.kill()
                p.wait()
                return 1
            os.kill(victim, signal.SIGKILL)
        else:
            p = start(suspd, conf, log)
            time.sleep(random.uniform(0, 1.1 * hi) if mode == 1 else random.uniform(lo, hi))
            p.send_signal(signal.SIGKILL)
        p.wait()
        if os.path.exists(tmp):
            inflight += 1
        cur = read(state)
        if cur == prev:
            continue  # the old generation, byte for byte (it was checked when it was new)
        n, c, text = dtc_read(suspctl, state)
        if n is None:
            print("FAIL: kill %d: the state file is not valid: %s" % (k, text))
            return 1
        if c != cycle + 1 or n != n0:
            print("FAIL: kill %d: neither the old nor the new generation: cycle %d after %d, "
                  "%d DTCs (%d before)" % (k, c, cycle, n, n0))
            return 1
        written += 1
        cycle, prev = c, cur
    print("figure: %d kills in %.0f s: %d runs wrote a new generation, %d kills found a write "
          "in flight (temporary file left), every file valid and old or new"
          % (kills, time.monotonic() - t_loop, written, inflight))
    if written == 0 or written == kills or inflight == 0:
        print("FAIL: the kills did not spread over the write (%d of %d wrote, %d in flight)"
              % (written, kills, inflight))
        return 1
    print("last cycle %d" % cycle)
    return 0


if __name__ == "__main__":
    sys.exit(main())
