#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Learned state survives kill -9: the odometer (from the speed signal) is saved every second
# (temporary file, fsync, rename) and loaded at the next start. A corrupt state file is a
# warning and a fresh start, not a crash. The rider's selected mode is kept too.
. "$(dirname "$0")/lib.sh"

# wait_saves N: waits (60 s) until suspd has saved the state N times from now on; each save
# writes a temporary file and renames it over the state file (a new inode and modification
# time). Counted, not slept: a sleep that the loaded guest stalled through left no save, or
# only one from before the speed was valid.
wait_saves()
{
	local i k=0 cur prev
	prev=$(stat -c '%i %y' "$T/state/suspd.state" 2>/dev/null)
	for ((i = 0; i < 600 && k < $1; i++)); do
		sleep 0.1
		cur=$(stat -c '%i %y' "$T/state/suspd.state" 2>/dev/null)
		[ -n "$cur" ] && [ "$cur" != "$prev" ] && k=$((k + 1))
		prev=$cur
	done
	[ "$k" -ge "$1" ] || fail "only $k state saves in 60 s (one a second)"
}

vcan_up
conf_for_bus_test
ctrl stroke_f=20 stroke_r=8 speed=36
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "no saved state" "$T/daemon.log" || fail "first start did not report a fresh start"
# five saves (the first tick's and one a second): 4 s of riding at 10 m/s (the feeder already
# sends: feed_start waited for it)
wait_saves 5
[ -s "$T/state/suspd.state" ] || fail "no periodic save"
daemon_stop KILL
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
line=$(grep "state loaded: odometer" "$T/daemon.log") || fail "state not loaded after kill -9"
odo=$(echo "$line" | sed 's/.*odometer \([0-9]*\) m.*/\1/')
echo "figure: after kill -9: $line"
[ "$odo" -ge 5 ] || fail "odometer $odo m after five saves (4 s) at 10 m/s"
echo "$line" | grep -q 'start 2$' || fail "start count not kept"
daemon_stop TERM || fail "exit status $? after SIGTERM"

# Corrupt one byte in the middle (flipped): CRC mismatch -> warning, fresh start, still running.
flip_byte "$T/state/suspd.state" 20
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "suspd.state' is corrupt; fresh start" "$T/daemon.log" || fail "corruption not reported"
kill -0 "$DAEMON_PID" || fail "daemon died on a corrupt state file"

# The rider's mode survives a restart: with the feeder silent (no more requests), one request
# for firm, a periodic save, kill -9, and the new process reports firm from its first status.
ctrl stop_all=1
event_time stop_all=1 >/dev/null
candump_start "$T/dump.log" 200:700
select_mode 2
# two saves after the status frame said firm (the first may have begun before it); a fixed
# 1.5 s (state_save_period_s = 1) failed when the guest stalled through it
wait_saves 2
daemon_stop KILL
: >"$T/notify.log"
t=$(now_s)
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "the rider's mode from the saved state: firm" "$T/daemon.log" ||
	fail "the mode was not restored: $(grep -i 'mode' "$T/daemon.log" | tail -n 2)"
mode_held_since 2 "$t" 0.5 "the restart"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
