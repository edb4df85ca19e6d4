#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A reload storm under a flood (#15 item 4). The feeder rides at 20 km/h, cangen floods the bus
# with an unbound id at the highest rate the guest gives (niced; the kernel filter keeps it from
# suspd), a second cangen sends every 10 ms as the witness of the guest's own stalls, and first
# a burst of 3000 wrong-shape frames of a bound id (DAMPER_TEMP with 1 byte) overruns suspd's
# receive queue while suspd is stopped (SIGSTOP; the safe state that follows is the fault this
# test causes, before the storm). Then a storm of 200 SIGHUPs in five rounds of 40, 10 ms apart (the first ones of
# a round in its settle window, the later ones, against a DBC of 500 more messages, during
# its load), the configuration file replaced under it in every round and twice within one, one
# version invalid (an unknown setting). Asserts:
#   - the daemon stays up (and exits 0 on SIGTERM), the watchdog is fed throughout: no interval
#     between WATCHDOG=1 reaches WATCHDOG_USEC (the unit's WatchdogSec=2s) beyond the guest's
#     own stall;
#   - no safe command frame and no safe fail-safe state during the storm that the guest's own
#     stalls do not explain (tests/integration/safe-entries.py --own, as 040; an episode of
#     them by its first frame: the core's recovery from a stall outlasts the look-back);
#   - the coalescing rules of daemon/shell/suspd_reload.c, per round (reload-storm.py check):
#     one load at a time, the first of a round no sooner than the 100 ms settle window after
#     its first SIGHUP, at least one load per round and at most one after its last SIGHUP, at
#     most 2 + S / D loads for SIGHUPs over S ms with loads of D ms or more;
#   - what runs after each round is the file as it was at the round's end (the counters frame's
#     period, 400 or 100 ms, set by the DBC the file names), and after the invalid version,
#     refused (STATUS=), the configuration before it;
#   - the receive-queue overflow is reported: the counters frame accounts for every frame of the
#     burst (Cnt_RxIgnored + Cnt_RxDrops grow by at least 3000, Cnt_RxIgnored by at most 3000,
#     Cnt_RxDrops by some), and its counters survive the reloads;
#   - the log keeps to its bound of 60 lines in any 60 s (docs/logging.md), sampled every 0.5 s.
. "$(dirname "$0")/lib.sh"

BOUND=60       # LOG_MAX_LINES of daemon/shell/log.h, per minute
BURST=3000     # wrong-shape frames of a bound id
WD_USEC=2000000 # WatchdogSec=2s of systemd/suspd.service
ROUND_N=40     # SIGHUPs a round
GAP_MS=10

vcan_up
conf_for_bus_test
# Stroke timeouts with room for the stalls of a guest that the flood and a loaded host share
# (as 040), the fault-tolerant time above them.
conf_set inputs.stroke_front.timeout_ms=300 inputs.stroke_rear.timeout_ms=300 \
	failsafe.ftt_ms=400 failsafe.reaction_ms=50
cp "$T/suspd.conf" "$T/base.conf"
# The DBCs the versions name: the counters frame (SUSP_COUNTERS, 529) every 400 or 100 ms
# instead of 1000, and one of 500 more messages (a longer load).
period_dbc()
{
	sed "s/^BA_ \"GenMsgCycleTime\" BO_ 529 1000;/BA_ \"GenMsgCycleTime\" BO_ 529 $1;/" "$2" >"$3" &&
		grep -q "BO_ 529 $1;" "$3" || fail "cannot write $3"
}
period_dbc 400 "$TOP/dbc/suspension.dbc" "$T/p400.dbc"
period_dbc 100 "$TOP/dbc/suspension.dbc" "$T/p100.dbc"
awk -v n=500 '
	/^CM_/ && !done {
		for (i = 0; i < n; i++) {
			printf "BO_ %u FILLER_%d: 8 Vector__XXX\n", 2147483648 + 1048576 + i, i
			printf " SG_ F%d_A : 0|16@1+ (0.1,0) [0|6553.5] \"mm\" Vector__XXX\n\n", i
		}
		done = 1
	}
	{ print }' "$TOP/dbc/suspension.dbc" >"$T/big.dbc" || fail "cannot write the large DBC"
period_dbc 100 "$T/big.dbc" "$T/p100big.dbc"
# The versions: A and B differ in a parameter only, C is the large DBC, D restarts the stroke
# filters (a new derivative cut-off), E is the last one, BAD has an unknown setting. VERSION
# NAME DBC KEY VALUE: a copy of the base with its DBC and one number of a line of its own
# (sed: a python start costs seconds in a loaded guest).
version()
{
	sed -e "s|^dbc = .*|dbc = \"$T/$2\";|" \
		-e "s|^\([[:space:]]*$3 = \)[^;]*;|\1$4;|" "$T/base.conf" >"$T/v$1.conf" &&
		grep -q "^dbc = \"$T/$2\";" "$T/v$1.conf" &&
		grep -qE "^[[:space:]]*$3 = $4;" "$T/v$1.conf" || fail "cannot write version $1"
}
version A p400.dbc travel_pct 88.0
version B p400.dbc travel_pct 90.0
version C p100big.dbc travel_pct 88.0
version D p400.dbc deriv_cutoff_hz 8.0
version E p100.dbc travel_pct 89.0
{ cat "$T/vA.conf"; echo 'bogus_key = 1;'; } >"$T/vBAD.conf"

# The storm: per round its file(s), its SIGHUPs, then until the daemon is idle, then a pause in
# which the counters frame shows what runs: until four more counters frames have come (a fixed
# second held too few of the 400 ms version's when the guest stalled in it, and the check could
# not tell the period). EXPECT: that period, and whether the round's last load is accepted.
: >"$T/plan"
: >"$T/expect"
round()
{
	local k=$1 period=$2 accepted=$3 v
	shift 3
	echo "round $k" >>"$T/plan"
	for v in "$@"; do
		printf 'file %s\nhup %d %d\n' "$T/v$v.conf" $((ROUND_N / $#)) "$GAP_MS" >>"$T/plan"
	done
	printf 'end %s\nidle %s\nframes %s %s 211 4\n' "$k" "$k" "$T/dump.log" "$IFACE" >>"$T/plan"
	echo "$k $period $accepted" >>"$T/expect"
}
round 1 400 1 A
round 2 100 1 B C
round 3 100 0 BAD
round 4 400 1 D
round 5 100 1 C E

# Our own notify listener, with the receive time of every message.
export NOTIFY_SOCKET="$T/notify.sock"
: >"$T/notify.log"
"$PY" "$TOP/tests/integration/notify-listen.py" "$NOTIFY_SOCKET" "$T/notify.log" \
	"$T/notify.times" &
NOTIFY_PID=$!
# (a python start: about 10 s in a guest on a loaded host)
wait_for_file_line "$T/notify.log" '^0 LISTENING=1$' 60 || fail "notify listener did not start"

# The log's size, every 0.5 s from the start.
(while :; do
	echo "$(date +%s.%N) $({ wc -l <"$T/daemon.log"; } 2>/dev/null || echo 0)"
	sleep 0.5
done) >"$T/loglines" &
BG_PIDS+=($!)

candump_start "$T/dump.log" 100:7FE,200:700,7F0:7FF
ctrl stroke_f=20 stroke_r=8 speed=20
feed_start
export WATCHDOG_USEC=$WD_USEC
daemon_start -c "$T/suspd.conf"
unset WATCHDOG_USEC
wait_ready 30
bus_wait 'name == "status" and fs in (1, 2)' 20 >/dev/null || fail "suspd never left the safe state"
cangen -g 10 -I 7F0 -L 8 -D 0011223344556677 "$IFACE" &
BG_PIDS+=($!)
nice -n 19 cangen "$IFACE" -I 555 -L 8 -D i -g 0 2>/dev/null &
FLOOD_PID=$!
BG_PIDS+=($FLOOD_PID)
sleep 1

# The receive-queue overflow: the burst of a bound id, with the flood running, while suspd is
# stopped (SIGSTOP): its queue (the kernel's default SO_RCVBUF, a few hundred frames) fills and
# the kernel drops the rest, whatever pace the guest gives the sender.
tb=$(now_s)
kill -STOP "$DAEMON_PID"
cangen "$IFACE" -I 140 -L 1 -D 00 -g 0 -n "$BURST"
rc=$?
kill -CONT "$DAEMON_PID"
[ "$rc" -eq 0 ] || fail "cangen burst: exit $rc"
te=$(now_s)
kill -0 "$DAEMON_PID" || fail "the daemon died in the burst"
# the strokes were lost with it: riding again, and a counters frame (every 1 s) after it
wait_frame_after '210#..[23]' "$te" 20 >/dev/null || fail "not riding again after the burst"
wait_frame_after '211#' "$(echo "$te + 0.5" | bc)" 10 >/dev/null ||
	fail "no counters frame after the burst"
sleep 1

ts=$(now_s)
kill -0 "$FLOOD_PID" || fail "the flood is not running"
sent=$("$PY" "$TOP/tests/integration/reload-storm.py" send "$DAEMON_PID" "$NOTIFY_SOCKET" \
	"$T/notify.log" "$T/suspd.conf" "$T/plan") || fail "the storm did not run"
tz=$(now_s)
kill "$FLOOD_PID"
sleep 1.5
kill -0 "$DAEMON_PID" || fail "the daemon died in the storm"
candump_stop
echo "figure: the storm: $sent SIGHUPs in $(ms "$ts" "$tz") ms under a flood, $(count_lines \
	"$T/notify.log" ' RELOADING=1$') loads"

# The coalescing rules, what runs after each round, the watchdog.
"$PY" "$TOP/tests/integration/canio.py" --conf "$T/base.conf" decode "$T/dump.log" >"$T/decoded" ||
	fail "cannot decode the dump"
"$PY" "$TOP/tests/integration/reload-storm.py" check "$T/notify.log" "$T/notify.times" \
	"$T/decoded" "$T/dump.log" "$IFACE" "$T/expect" "$WD_USEC" >"$T/storm.txt"
rc=$?
grep '^figure: ' "$T/storm.txt"
grep '^FAIL: ' "$T/storm.txt" >&2
[ "$rc" -eq 0 ] || fail "the storm broke the reload rules ($(grep -c '^FAIL: ' "$T/storm.txt") failures)"
grep -q 'STATUS=reload refused (1 error, the previous configuration runs): .*bogus_key' \
	"$T/notify.log" || fail "the invalid version was not refused with its reason in STATUS="

# Safe entries during the storm, each judged against the guest's own stalls.
"$PY" "$TOP/tests/integration/safe-entries.py" "$T/dump.log" "$IFACE" 300 "$ts" "$tz" --own \
	>"$T/entries.txt" || fail "cannot analyse the dump"
# A safe state the guest's stall caused lasts until the core has recovered (its sample count and
# hold, longer than safe-entries.py's look-back while the starved feeder sends slowly): an
# episode of safe frames is judged by its first one.
"$PY" "$TOP/tests/integration/reload-storm.py" episodes "$T/entries.txt" "$T/dump.log" "$IFACE" \
	>"$T/episodes.txt" || fail "cannot group the safe frames"
grep '^unexplained' "$T/episodes.txt" >&2
read -r _ n_all nsafe ncmd <<<"$(tail -n 1 "$T/entries.txt")"
read -r _ n_ep n_bad <<<"$(tail -n 1 "$T/episodes.txt")"
echo "figure: the storm: $n_all safe frames in $n_ep episodes, $n_bad episodes not begun by a guest" \
	"stall ($nsafe frames on their own), $ncmd commands"
[ "$n_bad" -eq 0 ] || fail "$n_bad safe episodes during the reload storm not begun by a guest stall"
[ "$ncmd" -ge 300 ] || fail "only $ncmd command frames during the storm"

# The receive overflow in the counters frame: before the burst, before the storm, at the end.
counters_at()
{
	awk -v a="$1" -v b="$2" '/ name=counters / { delete f
		for (k = 1; k <= NF; k++) { split($k, kv, "="); f[kv[1]] = kv[2] }
		if (f["t"] + 0 > a && f["t"] + 0 <= b) { d = f["rx_drops"]; i = f["rx_ignored"]; n++ } }
		END { if (n) printf "%d %d\n", d, i; else print "none" }' "$T/decoded"
}
read -r d0 i0 <<<"$(counters_at 0 "$tb")"
read -r d1 i1 <<<"$(counters_at "$te" "$ts")"
read -r d2 i2 <<<"$(counters_at "$ts" 1e12)"
[ "$d0" != none ] && [ "$d1" != none ] && [ "$d2" != none ] ||
	fail "no counters frame before the burst, before the storm or after it"
echo "figure: a burst of $BURST frames of a bound id in $(ms "$tb" "$te") ms under the flood:" \
	"receive-queue drops $((d1 - d0)), ignored $((i1 - i0)) (counters frame); after the storm" \
	"drops $d2, ignored $i2"
[ $((d1 - d0 + i1 - i0)) -ge "$BURST" ] ||
	fail "the burst's $BURST frames: only $((d1 - d0)) drops and $((i1 - i0)) ignored reported"
[ $((i1 - i0)) -le "$BURST" ] || fail "$((i1 - i0)) ignored frames for a burst of $BURST"
[ $((d1 - d0)) -gt 0 ] || fail "no receive-queue drops reported for $BURST frames to a stopped reader"
[ "$d2" -ge "$d1" ] && [ "$i2" -ge "$i1" ] || fail "the reloads reset the counters ($d1/$i1 -> $d2/$i2)"

daemon_stop TERM || fail "exit status $? after SIGTERM"
# The log's bound: no 60 s in which it grew by more than BOUND lines.
worst=$(awk '{ t[NR] = $1; c[NR] = $2 } END { for (i = 1; i <= NR; i++) for (j = i + 1; j <= NR &&
	t[j] - t[i] <= 60; j++) if (c[j] - c[i] > m) m = c[j] - c[i]; print m + 0 }' "$T/loglines")
total=$(wc -l <"$T/daemon.log")
echo "figure: log: $total lines in all, at most $worst in a minute; $(grep -c 'lines\? suppressed' \
	"$T/daemon.log") suppression notes"
[ "$worst" -le "$BOUND" ] || fail "the log grew by $worst lines within a minute (bound $BOUND)"
kill -0 "$NOTIFY_PID" 2>/dev/null || fail "the notify listener died"
echo "ok: $TEST_NAME"
