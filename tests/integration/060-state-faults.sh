#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The state file's faults, each on a running suspd on vcan:
#  1. a slow disk (every fsync 1.5 s longer, injected by strace into the daemon's own syscalls)
#     does not delay a command: the saves run on a writer thread, so the largest gap in the
#     10 ms command stream stays within the guest's own stall (an independent 10 ms cangen
#     sender on the same bus) plus half an fsync's delay, and the saves still complete;
#  2. a full file system (a 64 KiB tmpfs, filled; ENOSPC): logged once however many saves fail,
#     DTC C1401-44 failed, commands go on; space freed: "saved again", C1401-44 passes; a stop
#     while it is full is exit status 1 with the reason;
#  3. an I/O error on every fsync (EIO, injected by strace): logged once, C1401-44, exit 1;
#  4. a directory in place of the state file: named at start ("not a file but a directory"),
#     C1401-46 and C1401-44, one log line for the failing saves, exit 1;
#  5. 5000 random bytes: corrupt (its CRC), C1401-46, fresh start; 100000 random bytes: corrupt
#     (larger than any state file), not "File too large".
. "$(dirname "$0")/lib.sh"

[ "$(id -u)" -eq 0 ] || skip "needs root for the tmpfs mount (run in User-Mode Linux)"
command -v strace >/dev/null || fail "strace is not installed (apt-get install strace)"
trap 'umount "$T/state" 2>/dev/null; it_cleanup' EXIT

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 200:700,7F0:7FF
ctrl stroke_f=20 stroke_r=8 speed=0
feed_start
cangen -g 10 -I 7F0 -L 8 -D 0011223344556677 "$IFACE" &
BG_PIDS+=($!)

# (10 s for each answer, as dtc-lib.sh: one that comes in milliseconds, in a guest that stalls)
dtc()
{
	"$BIN/suspctl" dtc "$@" -i "$IFACE" -c "$T/suspd.conf" --timeout-ms 10000
}

# first_failure REGEX: waits (30 s) for the first failing save's log line, then 2.5 s more, in
# which two or three more saves fail: "logged once" is then judged over several failures. (A
# fixed 3.5 s from READY could end, when the guest stalled, before any save had failed.)
first_failure()
{
	wait_for_file_line "$T/daemon.log" "$1" 30 || fail "no failing save logged: $1"
	sleep 2.5
}

# dtc_status CODE: the status byte of CODE in a fresh `dtc read` (empty when not listed)
dtc_status()
{
	dtc read --json >"$T/read.json" || fail "dtc read failed: $(cat "$T/read.json")"
	"$PY" -c 'import json,sys
for e in json.load(open(sys.argv[1]))["dtcs"]:
    if e["code"] == sys.argv[2]:
        print(e["status"])' "$T/read.json" "$1"
}

# expect_failed CODE: testFailed set; expect_passed CODE: listed, testFailed clear
expect_failed()
{
	local st
	st=$(dtc_status "$1")
	[ -n "$st" ] && [ $((st & 1)) -eq 1 ] || fail "$1 not failed (status '${st}'): $(cat "$T/read.json")"
}
expect_passed()
{
	local st
	st=$(dtc_status "$1")
	[ -n "$st" ] && [ $((st & 1)) -eq 0 ] || fail "$1 not passed (status '${st}'): $(cat "$T/read.json")"
}

# wrapped_start WRAP...: suspd under WRAP (strace); DAEMON_PID stays the wrapper's, whose exit
# status is the daemon's; SUSPD_PID is the daemon's own.
wrapped_start()
{
	SUSPD_WRAP_CMD="$*" daemon_start -c "$T/suspd.conf"
	for ((i = 0; i < 200; i++)); do
		SUSPD_PID=$(pgrep -P "$DAEMON_PID" -x suspd) && break
		sleep 0.05
	done
	[ -n "${SUSPD_PID:-}" ] || fail "no suspd under '$*'"
}
wrapped_stop()
{
	local rc
	kill -TERM "$SUSPD_PID"
	wait "$DAEMON_PID"
	rc=$?
	DAEMON_PID=""
	return $rc
}
fresh()
{
	: >"$T/notify.log"
	: >"$T/daemon.log"
}
strace_fsync=(strace -f -qq -o /dev/null --seccomp-bpf -e trace=fsync)

# 1. A slow disk: each fsync 1.5 s longer, two per save, a save asked for every second.
fresh
wrapped_start "${strace_fsync[@]}" -e inject=fsync:delay_exit=1500000
wait_ready 30
t0=$(now_s)
sleep 7
t1=$(now_s)
gap=$(max_gap_ms 200 "$t0" "$t1")
stall=$(max_gap_ms 7F0 "$t0" "$t1")
echo "figure: slow disk (fsync +1.5 s): largest command gap $gap ms, witness gap $stall ms over 7 s"
# A save on the loop would hold the commands for a whole fsync, 1500 ms beyond the witness's
# stall. A loaded host also runs suspd late behind the feeder, strace and candump in the guest's
# one CPU while cangen, which needs far less of it, keeps its period (measured: a 365 ms command
# gap against a 110 ms witness gap): the bound is half the injected delay.
[ "$gap" -le $((stall + 750)) ] || fail "slow disk: command gap $gap ms > witness $stall ms + 750 ms"
[ "$gap" -le $((stall + 50)) ] ||
	echo "figure: slow disk: the command gap exceeds the witness's by $((gap - stall)) ms (the guest's scheduling, not a blocked loop: less than the 1500 ms of an fsync)"
# the saves still complete: the first one (two fsyncs of 1.5 s, under strace in a loaded guest)
# is waited for, not required within the 7 s
for ((i = 0; i < 300; i++)); do
	[ -s "$T/state/suspd.state" ] && break
	sleep 0.1
done
[ -s "$T/state/suspd.state" ] || fail "slow disk: no save completed"
wrapped_stop || fail "slow disk: exit status $? after SIGTERM"

# 2. A full file system.
rm -rf "$T/state" && mkdir "$T/state" && mount -t tmpfs -o size=64k tmpfs "$T/state" ||
	fail "cannot mount a tmpfs on $T/state"
dd if=/dev/zero of="$T/state/fill" bs=4k 2>/dev/null
fresh
daemon_start -c "$T/suspd.conf"
wait_ready
first_failure 'cannot save the state.*the file system is full'
n=$(count_lines "$T/daemon.log" 'cannot save the state.*the file system is full')
[ "$n" -eq 1 ] || fail "full: $n log lines for the failing saves, not 1"
expect_failed C1401-44
t=$(now_s)
wait_frame_after 200 "$t" 10 >/dev/null || fail "full: no command frame while the saves fail"
rm -f "$T/state/fill"
wait_for_file_line "$T/daemon.log" 'state saved again.*after [0-9]+ failed save' 5 ||
	fail "full: no good save after the space was freed"
expect_passed C1401-44
daemon_stop TERM || fail "full, then freed: exit status $? after SIGTERM"
dd if=/dev/zero of="$T/state/fill" bs=4k 2>/dev/null
rm -f "$T/state/suspd.state" "$T/state/.suspd.state.tmp"
dd if=/dev/zero of="$T/state/fill2" bs=1k 2>/dev/null
fresh
daemon_start -c "$T/suspd.conf"
wait_ready
daemon_stop TERM
rc=$?
[ "$rc" -eq 1 ] || fail "full at stop: exit status $rc, not 1"
grep -q 'could not be saved at stop.*the file system is full' "$T/daemon.log" ||
	fail "full at stop: the reason is not logged"
umount "$T/state" || fail "cannot unmount the tmpfs"

# 3. An I/O error on every fsync.
fresh
wrapped_start "${strace_fsync[@]}" -e inject=fsync:error=EIO
wait_ready 30
first_failure 'cannot save the state.*input/output error'
n=$(count_lines "$T/daemon.log" 'cannot save the state.*input/output error')
[ "$n" -eq 1 ] || fail "EIO: $n log lines for the failing saves, not 1"
expect_failed C1401-44
wrapped_stop
rc=$?
[ "$rc" -eq 1 ] || fail "EIO at stop: exit status $rc, not 1"

# 4. A directory in place of the state file.
rm -f "$T/state/suspd.state" && mkdir "$T/state/suspd.state" || fail "cannot make the directory"
fresh
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "suspd.state' is not a file but a directory" "$T/daemon.log" ||
	fail "directory: not named at start: $(grep -i state "$T/daemon.log" | head -n 3)"
first_failure 'cannot save the state.*it is a directory, not a file'
n=$(count_lines "$T/daemon.log" 'cannot save the state.*it is a directory, not a file')
[ "$n" -eq 1 ] || fail "directory: $n log lines for the failing saves, not 1"
expect_failed C1401-46
expect_failed C1401-44
daemon_stop TERM
rc=$?
[ "$rc" -eq 1 ] || fail "directory at stop: exit status $rc, not 1"
rmdir "$T/state/suspd.state"

# 5. Random bytes, 5000 and 100000 of them.
for size in 5000 100000; do
	head -c $size /dev/urandom >"$T/state/suspd.state"
	fresh
	daemon_start -c "$T/suspd.conf"
	wait_ready
	want="suspd.state' is corrupt; fresh start"
	[ $size -gt 5000 ] && want="suspd.state' is corrupt (larger than any state file); fresh start"
	grep -qF "$want" "$T/daemon.log" ||
		fail "$size random bytes: not reported as corrupt: $(grep -i state "$T/daemon.log" | head -n 3)"
	expect_failed C1401-46
	daemon_stop TERM || fail "after $size random bytes: exit status $? after SIGTERM"
done
echo "ok: $TEST_NAME"
