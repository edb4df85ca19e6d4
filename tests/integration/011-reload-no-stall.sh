#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A reload does not stall the control loop: the new configuration is parsed on a worker thread
# while the running one goes on stepping, sending commands and pinging the watchdog. The DBC is
# the shipped one plus filler messages, so that one load is long. The largest gap in the 10 ms
# command stream across the reload must stay within the guest's own stall, measured by an
# independent 10 ms sender (cangen) on the same bus, plus 50 ms (five ticks of the guest's
# non-preemptive kernel, shared with the worker) plus a quarter of the load's length (a loaded
# host starves the guest's threads unevenly). A blocking load shows as a gap at least as long as
# the whole load, so a reload tells the two apart only when the load is longer than that bound:
# 3/4 of the load > witness stall + 50 ms. How long a load takes depends on the machine (about
# 50 ms natively for 8,000 fillers, 300 ms in UML, 285 ms in emulated arm64) and a stalled guest
# widens the bound, so the test reloads until two reloads were conclusive, doubling the fillers
# (up to 64,000) after a load too short to be. Every reload must keep within the bound. Then a
# burst of SIGHUPs during a load is coalesced: the load in progress and one more, of the file as
# it is at the end.
. "$(dirname "$0")/lib.sh"

# big_dbc N FILE: the shipped DBC with N filler messages of three signals each.
big_dbc()
{
	awk -v n="$1" '
	/^CM_/ && !done {
		for (i = 0; i < n; i++) {
			printf "BO_ %u FILLER_%d: 8 Vector__XXX\n", 2147483648 + 1048576 + i, i
			printf " SG_ F%d_A : 0|16@1+ (0.1,0) [0|6553.5] \"mm\" Vector__XXX\n", i
			printf " SG_ F%d_B : 16|16@1- (1,0) [-32768|32767] \"\" Vector__XXX\n", i
			printf " SG_ F%d_C : 32|8@1+ (1,0) [0|255] \"\" Vector__XXX\n\n", i
		}
		done = 1
	}
	{ print }' "$TOP/dbc/suspension.dbc" >"$2.tmp" || fail "cannot write the large DBC"
	mv "$2.tmp" "$2" || fail "cannot write the large DBC"
	grep -q "FILLER_$(($1 - 1))" "$2" || fail "the large DBC has no filler messages"
}

# tells_apart TOOK_MS STALL_MS: a load of TOOK_MS ms, blocking the loop, would show as a gap
# beyond the bound of a guest that stalled STALL_MS ms (3/4 of the load > stall + 50 ms).
tells_apart()
{
	[ $(($1 * 3)) -gt $((4 * ($2 + 50))) ]
}

vcan_up
conf_for_bus_test
fillers=8000
big_dbc "$fillers" "$T/big.dbc"
conf_set "dbc=\"$T/big.dbc\""
"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 || fail "large DBC: $(cat "$T/check.out")"

candump_start "$T/dump.log" 200:700,7F0:7FF
ctrl stroke_f=20 stroke_r=8 speed=20
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready 60
# The stall witness: an independent sender every 10 ms, id 0x7F0, fixed payload.
cangen -g 10 -I 7F0 -L 8 -D 0011223344556677 "$IFACE" &
BG_PIDS+=($!)
sleep 1

conclusive=0
for ((k = 1; k <= 8 && conclusive < 2; k++)); do
	n=$(count_lines "$T/daemon.log" 'configuration reloaded')
	t0=$(now_s)
	kill -HUP "$DAEMON_PID"
	wait_ready 60 $((k + 1))
	sleep 0.3
	t1=$(now_s)
	line=$(grep 'configuration reloaded' "$T/daemon.log" | sed -n "$((n + 1))p")
	[ -n "$line" ] || fail "reload $k not logged"
	took=$(echo "$line" | sed -n 's/.* in \([0-9]*\) ms .*/\1/p')
	[ -n "$took" ] || fail "reload $k: no duration in '$line'"
	gap=$(max_gap_ms 200 "$t0" "$t1")
	stall=$(max_gap_ms 7F0 "$t0" "$t1")
	inside=$(echo "$line" | sed -n 's/.*; \(the loop ran at most [0-9]* ms late meanwhile, the swap took [0-9]* ms\).*/\1/p')
	echo "figure: reload $k ($fillers fillers): load took $took ms; largest command gap $gap ms, witness gap $stall ms (suspd: ${inside:-?})"
	[ "$gap" -le $((stall + 50 + took / 4)) ] ||
		fail "reload $k: command gap $gap ms > witness $stall ms + 50 ms + a quarter of the load ($took ms)"
	kill -0 "$DAEMON_PID" || fail "daemon died in reload $k"
	if tells_apart "$took" "$stall"; then
		conclusive=$((conclusive + 1))
	else
		echo "figure: reload $k not conclusive: a blocking load of $took ms would also keep within $((stall + 50 + took / 4)) ms"
		# too short even against a 50 ms stall: a longer load, not another try, is needed
		if ! tells_apart "$took" 50 && [ "$fillers" -lt 64000 ]; then
			fillers=$((fillers * 2))
			big_dbc "$fillers" "$T/big.dbc"
		fi
	fi
done
[ "$conclusive" -ge 2 ] ||
	fail "only $conclusive of $((k - 1)) reloads were long enough against the guest's stalls to show a blocking load"

# A burst during a load, with the file changed under it (the DBC path): the SIGHUP in progress
# loads the old file, the burst becomes one more load, of the file as it is at the end. A busy
# host can hold this script back for longer than a load, so the load is held on purpose until
# the burst has been sent: strace, attached to the running daemon, delays the open of that
# load's DBC (slow.dbc, a slow disk) by up to 60 s, and is stopped after the burst, which lets
# the open return (a stopped strace detaches and resumes the thread it held). The next load's
# DBC (big2.dbc) is not held.
command -v strace >/dev/null || fail "strace is not installed (apt-get install strace)"
cp "$T/big.dbc" "$T/slow.dbc" && cp "$T/big.dbc" "$T/big2.dbc" &&
	cp "$T/suspd.conf" "$T/slow.conf" && cp "$T/suspd.conf" "$T/next.conf" &&
	"$PY" "$TOP/tests/integration/conf-edit.py" "$T/slow.conf" "dbc=\"$T/slow.dbc\"" &&
	"$PY" "$TOP/tests/integration/conf-edit.py" "$T/next.conf" "dbc=\"$T/big2.dbc\"" ||
	fail "cannot prepare the changed configurations"
mv "$T/slow.conf" "$T/suspd.conf"
strace -f -qq -o /dev/null -p "$DAEMON_PID" -P "$T/slow.dbc" -e trace=openat \
	-e inject=openat:delay_exit=60000000 2>"$T/strace.err" &
tracer=$!
BG_PIDS+=($tracer)
# attached when every thread of the daemon names a tracer
for ((i = 0; i < 200; i++)); do
	grep -q '^TracerPid:[[:space:]]*0$' /proc/"$DAEMON_PID"/task/*/status 2>/dev/null || break
	sleep 0.05
done
grep -q '^TracerPid:[[:space:]]*0$' /proc/"$DAEMON_PID"/task/*/status &&
	fail "strace did not attach to the daemon: $(cat "$T/strace.err")"
n=$(count_lines "$T/daemon.log" 'configuration reloaded')
r=$(count_lines "$T/notify.log" ' READY=1$')
q=$(count_lines "$T/notify.log" ' RELOADING=1$')
t0=$(now_s)
kill -HUP "$DAEMON_PID"
for ((i = 0; i < 400; i++)); do
	[ "$(count_lines "$T/notify.log" ' RELOADING=1$')" -gt "$q" ] && break
	sleep 0.01
done
mv "$T/next.conf" "$T/suspd.conf"
for i in $(seq 1 20); do kill -HUP "$DAEMON_PID"; done
t1=$(now_s)
# the first load is still held: release it
[ "$(count_lines "$T/daemon.log" 'configuration reloaded')" -eq "$n" ] ||
	fail "the held load finished before the burst was sent"
kill "$tracer" 2>/dev/null
wait "$tracer" 2>/dev/null
wait_ready 60 $((r + 2))
sleep 1
m=$(($(count_lines "$T/daemon.log" 'configuration reloaded') - n))
last=$(grep 'configuration reloaded' "$T/daemon.log" | tail -n 1)
first=$(grep 'configuration reloaded' "$T/daemon.log" | sed -n "$((n + 1))p")
echo "figure: a SIGHUP, then 20 in a burst $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%d", (b - a) * 1000 }') ms after it, during its load: $m loads"
grep -q 'reload already in progress' "$T/daemon.log" ||
	fail "the burst did not arrive during the load (no coalescing logged)"
[ "$m" -eq 2 ] || fail "a SIGHUP and a burst of 20 during its load gave $m loads (want 2)"
[[ $first == *"$T/slow.dbc"* ]] || fail "the load in progress did not read the file as it was: $first"
[[ $last == *"$T/big2.dbc"* ]] || fail "the last load did not read the changed file: $last"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
