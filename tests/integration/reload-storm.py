#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# reload-storm: the SIGHUP storm of tests/integration/047-reload-storm-flood.sh and its analysis.
#
#   reload-storm.py send PID NOTIFY_SOCKET NOTIFY_LOG CONF PLAN
# runs PLAN, one step a line:
#   round K        a datagram "MARK=begin K" to NOTIFY_SOCKET (the storm's own marks land in
#                  the notify log in the order of their sending with the daemon's messages)
#   file SRC       CONF becomes a copy of SRC (written beside it and renamed over it, as a
#                  deploy script does)
#   hup N GAP_MS   N SIGHUPs to PID, GAP_MS apart (by this process's own clock, not drifting)
#   end K          "MARK=end K": the round's last SIGHUP has been sent
#   idle K         waits until the daemon has seen the round (three WATCHDOG=1 after its end)
#                  and is idle (as many READY=1 after the start as RELOADING=1, unchanged for
#                  0.3 s: no load and no settle window), then "MARK=idle K"
#   frames DUMP IFACE ID N
#                  waits until N more frames ID of IFACE are in DUMP (candump -L, read as it
#                  grows; 60 s at most): a pause long enough to tell a period by, whatever the
#                  guest stalls
#   sleep MS
# and prints the number of SIGHUPs it sent.
#
#   reload-storm.py check NOTIFY_LOG NOTIFY_TIMES DECODED DUMP IFACE EXPECT WATCHDOG_USEC
# judges the storm from the daemon's notify messages (RELOADING=1 at a load's start, READY=1 at
# its end, STATUS=, WATCHDOG=1, each with its receive time), the marks, and its frames (DECODED:
# canio.py decode of DUMP; DUMP: candump -L with the stall witness, id 7F0, every 10 ms).
# EXPECT has one line per round: "K PERIOD_MS ACCEPTED" (the counters frame's period of the
# configuration that must run after the round; ACCEPTED 0 when the round's last load reads an
# invalid file). What the coalescing rules of daemon/shell/suspd_reload.c promise, checked per
# round:
#   - one load at a time: RELOADING=1 and READY=1 alternate;
#   - the settle window (SUSPD_RELOAD_SETTLE_US, 100 ms): a round finds suspd idle, so its first
#     load begins no sooner than 100 ms after the round's first SIGHUP;
#   - every round is loaded: at least one load starts in it, and at most one load starts after
#     suspd has seen its last SIGHUP (a settle window still open or a load in progress at that
#     moment give that one load; nothing gives two); seen by the second WATCHDOG=1 after the
#     round's end mark (a loaded guest reads signals late: the sender's clock is not suspd's);
#   - a round whose SIGHUPs suspd saw over S ms starts at most 2 + S / D loads, D its shortest load: the
#     loads follow one another (a SIGHUP during a load adds one load after it, however many come)
#     or wait the settle window first;
#   - the configuration running after the round is the file as it was at its end, or, after a
#     refused last load (STATUS= says "reload refused"), the one before: the counters frame's
#     period between the round's last READY=1 and the next round, the median interval nearest
#     (on a log scale) to that version's period of all in EXPECT;
#   - the watchdog: every interval between WATCHDOG=1 within the storm (sent times, the
#     listener's SO_TIMESTAMP) is shorter than WATCHDOG_USEC (where systemd kills; suspd pings
#     every quarter of it), plus the guest's own stall in that interval (the witness's largest
#     gap there, beyond its 10 ms). A loop late by a fraction of a load on a loaded host (011
#     allows a quarter of the load) is reported, not failed.
# Prints "figure: ..." lines and "FAIL: ..." lines; exits 1 on any failure.
#
#   reload-storm.py episodes ENTRIES DUMP IFACE
# groups the entries of safe-entries.py (ENTRIES, of DUMP) into safe episodes and judges each
# by its first entry (see episodes()).
import math
import os
import signal
import socket
import statistics
import sys
import time


def notify_counts(path, after):
    """RELOADING=1 and READY=1 so far, and WATCHDOG=1 since the line AFTER."""
    reloading = ready = pings = 0
    seen = False
    with open(path) as fh:
        for line in fh:
            if line.endswith(" RELOADING=1\n"):
                reloading += 1
            elif line.endswith(" READY=1\n"):
                ready += 1
            elif line.endswith(" WATCHDOG=1\n"):
                pings += seen
            elif line.endswith(" " + after + "\n"):
                seen = True
    return reloading, ready, pings


def send(pid, sock_path, log, conf, plan):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sent = 0

    def mark(text):
        s.sendto(("MARK=" + text).encode(), sock_path)

    with open(plan) as fh:
        steps = [line.split() for line in fh if line.strip()]
    for step in steps:
        kind, args = step[0], step[1:]
        if kind == "round":
            mark("begin " + args[0])
        elif kind == "end":
            mark("end " + args[0])
        elif kind == "file":
            with open(args[0], "rb") as src:
                data = src.read()
            tmp = conf + ".new"
            with open(tmp, "wb") as dst:
                dst.write(data)
            os.replace(tmp, conf)
        elif kind == "hup":
            n, gap = int(args[0]), float(args[1]) / 1000.0
            t0 = time.monotonic()
            for i in range(n):
                delay = t0 + i * gap - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                os.kill(pid, signal.SIGHUP)
                sent += 1
        elif kind == "idle":
            # suspd has read the round's signals once its loop pinged the watchdog twice after
            # the round's end (the second ping's wait began after the first, sent after the
            # last signal); one more ping (a quarter of WATCHDOG_USEC later, beyond the 100 ms
            # settle) gives a settle window time to open its load; then
            # no load in progress, unchanged over 0.3 s
            deadline = time.monotonic() + 60
            prev = None
            while time.monotonic() < deadline:
                c = notify_counts(log, "MARK=end " + args[0])
                if c[2] >= 3 and c[1] == c[0] + 1 and c == prev:
                    break
                prev = c
                time.sleep(0.3)
            else:
                print("reload-storm: the daemon never went idle", file=sys.stderr)
                return 1
            mark("idle " + args[0])
        elif kind == "frames":
            path, iface, ident, want = args[0], args[1], args[2] + "#", int(args[3])
            deadline = time.monotonic() + 60
            seen = 0
            with open(path) as fh:
                fh.seek(0, os.SEEK_END)
                buf = ""
                while seen < want:
                    chunk = fh.read()
                    buf += chunk
                    lines = buf.split("\n")
                    buf = lines.pop()
                    for line in lines:
                        p = line.split()
                        if len(p) >= 3 and p[1] == iface and p[2].startswith(ident):
                            seen += 1
                    if seen >= want:
                        break
                    if time.monotonic() > deadline:
                        print("reload-storm: %d frames %s in 60 s, not %d" % (seen, ident, want),
                              file=sys.stderr)
                        return 1
                    if not chunk:
                        time.sleep(0.1)
        elif kind == "sleep":
            time.sleep(float(args[0]) / 1000.0)
        else:
            print("reload-storm: unknown step " + kind, file=sys.stderr)
            return 2
    print(sent)
    return 0


def check(log, times_path, decoded, dump, iface, expect_path, wd_usec, settle_ms=100):
    bad = []
    events = []  # (seq, time, text), in the order of their sending
    with open(log) as fh:  # first: the listener writes a datagram's time before its lines
        for line in fh:
            seq, text = line.rstrip("\n").split(" ", 1)
            if int(seq):
                events.append((int(seq), None, text))
    times = {}
    with open(times_path) as fh:
        for line in fh:
            seq, t = line.split()
            times[int(seq)] = float(t)
    events = [(seq, times.get(seq), text) for seq, _, text in events]
    untimed = [ev for ev in events if ev[1] is None]
    if untimed:
        bad.append("%d notify messages without a receive time, first %s" % (len(untimed), untimed[0]))
        events = [ev for ev in events if ev[1] is not None]
    expect = {}
    with open(expect_path) as fh:
        for line in fh:
            k, period, accepted = line.split()
            expect[k] = (int(period), accepted == "1")
    periods = sorted({p for p, _ in expect.values()})
    witness = []
    with open(dump) as fh:
        for line in fh:
            p = line.split()
            if len(p) >= 3 and p[1] == iface and p[2].startswith("7F0#"):
                witness.append(float(p[0].strip("()")))
    counters = []
    with open(decoded) as fh:
        for line in fh:
            f = dict(kv.split("=", 1) for kv in line.split())
            if f.get("name") == "counters":
                counters.append(float(f["t"]))

    def stall_ms(a, b):
        """The witness's largest gap within [a, b] beyond its period (the guest's own stall)."""
        w = [t for t in witness if a - 0.05 <= t <= b + 0.05]
        g = max((y - x for x, y in zip(w, w[1:])), default=b - a)
        return max(0, int(g * 1000) - 10)

    # One load at a time, over the whole run.
    state = "idle"
    loads = []  # [start index, end index, refused]
    for i, (_, _, text) in enumerate(events):
        if text == "RELOADING=1":
            if state == "loading":
                bad.append("a load started while one was in progress (event %d)" % i)
            state = "loading"
            loads.append([i, None, False])
        elif text == "READY=1" and state == "loading":
            state = "idle"
            loads[-1][1] = i
        elif text.startswith("STATUS=reload refused") and loads and loads[-1][1] is None:
            loads[-1][2] = True
    marks = {text[5:]: i for i, (_, _, text) in enumerate(events) if text.startswith("MARK=")}
    rounds = sorted(expect, key=lambda k: marks.get("begin " + k, 0))
    first = last = None
    n_loads = n_hup_rounds = 0
    for n, k in enumerate(rounds):
        b, e, idle = (marks.get(w + " " + k) for w in ("begin", "end", "idle"))
        if b is None or e is None or idle is None:
            bad.append("round %s: its marks are missing" % k)
            continue
        nxt = marks.get("begin " + rounds[n + 1]) if n + 1 < len(rounds) else len(events)
        first = b if first is None else first
        last = idle
        # By the second WATCHDOG=1 after the round's last SIGHUP the loop has read it: that
        # ping's epoll_wait began after the first one, itself sent after the signal.
        pings = [i for i in range(e, idle) if events[i][2] == "WATCHDOG=1"]
        seen = pings[1] if len(pings) > 1 else idle
        mine = [ld for ld in loads if b < ld[0] < idle]
        after = [ld for ld in mine if ld[0] > seen]
        span_ms = (events[seen][1] - events[b][1]) * 1000
        durs = [
            (events[ld[1]][1] - events[ld[0]][1]) * 1000 for ld in mine if ld[1] is not None
        ]
        d_min = max(min(durs, default=1.0), 1.0)
        bound = 2 + int(span_ms / d_min)
        n_loads += len(mine)
        n_hup_rounds += 1
        print(
            "figure: round %s: %d loads (%d after suspd saw its last SIGHUP), SIGHUPs seen over"
            " %d ms, loads"
            " %s ms; the rule's bound %d"
            % (k, len(mine), len(after), span_ms, "/".join("%d" % d for d in durs), bound)
        )
        if not mine:
            bad.append("round %s: no load" % k)
        else:
            # the round finds suspd idle: its first load waits the settle window after the
            # first SIGHUP (sent after the begin mark; both times are the kernel's send stamps)
            wait_ms = (events[mine[0][0]][1] - events[b][1]) * 1000
            print("figure: round %s: its first load %d ms after the round began" % (k, wait_ms))
            if wait_ms < settle_ms - 2:
                bad.append(
                    "round %s: its first load began %d ms after the first SIGHUP, before the %d ms"
                    " settle window" % (k, wait_ms, settle_ms)
                )
        if len(after) > 1:
            bad.append("round %s: %d loads after suspd saw its last SIGHUP (at most 1)" % (k, len(after)))
        if len(mine) > bound:
            bad.append(
                "round %s: %d loads for SIGHUPs over %d ms with loads of %d ms or more (at most %d)"
                % (k, len(mine), span_ms, d_min, bound)
            )
        if any(ld[1] is None or ld[1] > idle for ld in mine):
            bad.append("round %s: a load still ran when the storm saw the daemon idle" % k)
        period, accepted = expect[k]
        if mine and mine[-1][2] == accepted:
            bad.append(
                "round %s: its last load was %s (want %s)"
                % (k, "refused" if mine[-1][2] else "accepted", "accepted" if accepted else "refused")
            )
        # what runs after the round: the counters frame's period from its last READY=1 on
        done = mine[-1][1] if mine and mine[-1][1] is not None else idle
        t0 = events[done][1]
        t1 = events[nxt][1] if nxt < len(events) else float("inf")
        c = [t for t in counters if t0 + 0.02 < t <= t1]
        gaps = [(y - x) * 1000 for x, y in zip(c, c[1:])]
        if len(gaps) < 2:
            bad.append("round %s: %d counters frames after it, too few to tell the period" % (k, len(c)))
            continue
        # the versions' periods are far apart: the nearest (on a log scale) to the median
        # interval tells which runs, whatever a loaded guest delays or drops now and then
        med = statistics.median(gaps)
        runs = min(periods, key=lambda p: abs(math.log(med / p)))
        print(
            "figure: round %s: then the counters frame every %d ms (median of %d intervals): the"
            " %d ms version runs (want %d)" % (k, med, len(gaps), runs, period)
        )
        if runs != period:
            bad.append(
                "round %s: the counters frame every %d ms after it: not the configuration that"
                " must run (every %d ms)" % (k, med, period)
            )
    if first is not None:
        ta, tb = events[first][1], events[last][1]
        wd = [t for _, t, text in events if text == "WATCHDOG=1" and ta <= t <= tb]
        worst = (0, 0, 0)
        for x, y in zip(wd, wd[1:]):
            g, st = int((y - x) * 1000), stall_ms(x, y)
            if g - st > worst[0] - worst[1]:
                worst = (g, st, x)
            if g >= wd_usec / 1000 + st:
                bad.append(
                    "watchdog: %d ms without WATCHDOG=1 (ping every %d ms, WATCHDOG_USEC %d ms;"
                    " guest stall %d ms)" % (g, wd_usec / 4000, wd_usec / 1000, st)
                )
        print(
            "figure: watchdog: %d pings in the storm's %d ms, the longest interval %d ms (guest"
            " stall in it %d ms)" % (len(wd), (tb - ta) * 1000, worst[0], worst[1])
        )
        if len(wd) < 2:
            bad.append("watchdog: %d pings during the storm" % len(wd))
    print("figure: %d rounds: %d loads in all" % (n_hup_rounds, n_loads))
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


def episodes(entries_path, dump, iface):
    """Groups safe-entries.py's entries into episodes (no command frame that is not the safe
    setting, and no status frame in OK or DEGRADED, between two of them) and judges each by
    its first entry: a guest stall explains the safe state it caused for as long as the core
    takes to recover from it (its hold and sample count), beyond safe-entries.py's one second
    of look-back. Prints the unexplained episodes and "episodes N UNEXPLAINED"."""
    entries = []
    with open(entries_path) as fh:
        for line in fh:
            p = line.split()
            if len(p) == 5 and p[0] in ("command", "status"):
                entries.append((float(p[1]), p[4] == "explained", line.strip()))
    breaks = []  # frames that end an episode: a normal command, a status in OK or DEGRADED
    with open(dump) as fh:
        for line in fh:
            p = line.split()
            if len(p) < 3 or p[1] != iface or "#" not in p[2]:
                continue
            ident, data = p[2].split("#", 1)
            t = float(p[0].strip("()"))
            if ident == "200" and data[4:] != "18" * 6:
                breaks.append(t)
            elif ident == "210" and len(data) == 16 and (int(data[2:4], 16) >> 5) in (1, 2):
                breaks.append(t)
    breaks.sort()
    n = unexplained = 0
    prev = None
    j = 0
    ok = True
    for t, explained, line in sorted(entries):
        while j < len(breaks) and breaks[j] <= t:
            j += 1
        new = prev is None or (j > 0 and breaks[j - 1] > prev)
        if new:
            n += 1
            ok = explained
            if not ok:
                unexplained += 1
                print("unexplained episode from:", line)
        prev = t
    print("episodes", n, unexplained)
    return 0


def main():
    a = sys.argv[1:]
    if a[:1] == ["send"] and len(a) == 6:
        return send(int(a[1]), a[2], a[3], a[4], a[5])
    if a[:1] == ["episodes"] and len(a) == 4:
        return episodes(a[1], a[2], a[3])
    if a[:1] == ["check"] and len(a) == 8:
        return check(a[1], a[2], a[3], a[4], a[5], a[6], int(a[7]))
    print(__doc__ or "usage: see the header", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
