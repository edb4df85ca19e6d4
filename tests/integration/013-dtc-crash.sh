#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Crash safety of the fault memory: suspd is killed with SIGKILL 200 times at random moments of
# its start-up, where each run writes its new operation cycle into the state file (the first
# tick after the load); every tenth kill lands inside that write (strace holds the temporary
# file's fsync, before the rename). After every kill the state file must be the old generation
# byte for byte, or a new one that decodes (suspctl dtc read --state) with the next operation
# cycle and the same stored DTCs; never a torn or mixed one. The loop runs in one process
# (dtc-crash.py): each process costs the guest a lot on a loaded host. It counts how many runs
# got their write done and how many kills found a write in flight, and needs runs of both kinds.
. "$(dirname "$0")/lib.sh"

KILLS=200

vcan_up
conf_for_bus_test
STATE="$T/state/suspd.state"

# A first run with faults to remember: no input at all for a second and a half (every signal
# times out), and until the saved state holds three DTCs or more (polled offline: a guest that
# stalled through the sleep let the stop come first), then a clean stop.
daemon_start -c "$T/suspd.conf"
wait_ready
sleep 1.5
for ((i = 0; i < 300; i++)); do
	n=$("$BIN/suspctl" dtc read --state "$STATE" 2>/dev/null | awk 'NR == 1 { print $1 }')
	[ "${n:-0}" -ge 3 ] && break
	sleep 0.1
done
daemon_stop TERM || fail "exit status $? after SIGTERM"
"$BIN/suspctl" dtc read --state "$STATE" >"$T/first.txt" || fail "no valid state after the first run"
head -n 1 "$T/first.txt"
n0=$(head -n 1 "$T/first.txt" | awk '{ print $1 }')
[ "$n0" -ge 3 ] || fail "the first run stored only $n0 DTCs: $(cat "$T/first.txt")"

"$PY" "$TOP/tests/integration/dtc-crash.py" "$BIN/suspd" "$BIN/suspctl" "$T/suspd.conf" \
	"$STATE" $KILLS >"$T/crash.out" 2>&1
rc=$?
cat "$T/crash.out"
[ $rc -eq 0 ] || fail "$(grep FAIL "$T/crash.out" | head -n 1)"
last=$(sed -n 's/^last cycle //p' "$T/crash.out")

# The last generation loads: a normal start and stop on it (a fresh notify log, or the first
# run's READY=1 would end the wait before this process has loaded anything).
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "fault memory: operation cycle $((last + 1))," "$T/daemon.log" ||
	fail "the last generation did not load: $(grep 'fault memory' "$T/daemon.log" | tail -n 1)"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
