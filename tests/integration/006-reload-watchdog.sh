#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Watchdog pings (WATCHDOG=1) on the test's NOTIFY_SOCKET with WATCHDOG_USEC/WATCHDOG_PID set,
# their median interval (by their send times) within half of WATCHDOG_USEC.
# SIGHUP with a good configuration (a new safe setting) -> RELOADING=1, READY=1 and the new
# setting on the bus; SIGHUP with a bad one -> refused with the reason in the log and STATUS=,
# the previous configuration keeps running, READY=1 again. A service request is answered. The
# rider's selected mode survives a reload.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 200:700
export WATCHDOG_USEC=400000
daemon_start -c "$T/suspd.conf"
wait_ready
# suspd pings every quarter of WATCHDOG_USEC (100 ms). Ten pings, waited for, then their
# intervals by the kernel's send stamps ($T/notify.times): the median within half of
# WATCHDOG_USEC. (A count in a fixed second failed when the guest stalled in that second; a
# stall lengthens an interval or two, not the median.)
for ((i = 0; i < 400; i++)); do
	[ "$(count_lines "$T/notify.log" ' WATCHDOG=1$')" -ge 10 ] && break
	sleep 0.05
done
n=$(count_lines "$T/notify.log" ' WATCHDOG=1$')
[ "$n" -ge 10 ] || fail "only $n watchdog pings (WATCHDOG_USEC 400 ms)"
med=$(awk 'FILENAME == ARGV[1] { t[$1] = $2; next }
	$2 == "WATCHDOG=1" && ($1 in t) { print t[$1] }' "$T/notify.times" "$T/notify.log" | sort -n |
	awk 'NR > 1 { printf "%d\n", ($1 - p) * 1000 } { p = $1 }' | sort -n |
	awk '{ v[NR] = $1 } END { print NR ? v[int((NR + 1) / 2)] : -1 }')
echo "figure: watchdog: $n pings, median interval $med ms (WATCHDOG_USEC 400 ms)"
[ "$med" -ge 0 ] || fail "no send times of the watchdog pings in $T/notify.times"
[ "$med" -le 200 ] || fail "watchdog pings $med ms apart (median), WATCHDOG_USEC 400 ms"
unset WATCHDOG_USEC

# No inputs: the core is in init and commands the safe setting.
wait_frame '200#....181818181818$' 5 || fail "no safe setting before the reload"
sed -i '0,/safe = { comp_ls = 12.0;/s//safe = { comp_ls = 8.0;/' "$T/suspd.conf"
t=$(now_s)
kill -HUP "$DAEMON_PID"
wait_for_file_line "$T/notify.log" ' RELOADING=1$' 5 || fail "no RELOADING=1"
wait_ready 10 2
wait_frame_after '200#....101818181818$' "$t" 10 >/dev/null || fail "new safe setting not sent"
grep -q 'configuration reloaded' "$T/daemon.log" || fail "reload not logged"

echo 'bogus_key = 1;' >>"$T/suspd.conf"
t=$(now_s)
kill -HUP "$DAEMON_PID"
wait_ready 10 3
grep -q "reload refused: .*unknown setting 'bogus_key'" "$T/daemon.log" ||
	fail "refusal not logged with its reason"
grep -q "STATUS=reload refused (1 error, the previous configuration runs): .*bogus_key" \
	"$T/notify.log" || fail "refusal not in STATUS="
wait_frame_after '200#....101818181818$' "$(now_s)" 10 >/dev/null ||
	fail "the previous configuration does not run on"
kill -0 "$DAEMON_PID" || fail "daemon died on a bad reload"

# A service request (guided sag procedure, start, seq 7) gets its response frame: with no ride
# data yet the vehicle counts as moving, so the start is refused (code 8), seq echoed.
cansend "$IFACE" 170#0100070000000000 || fail "cansend"
wait_frame '230#0807' 5 || fail "no service response: $(grep 230# "$T/dump.log" | tail -n 1)"
# The rider's selected mode survives a reload: one request for sport (the shipped default is
# auto) and no more requests; after SIGHUP every status frame still says sport.
select_mode 1
r=$(count_lines "$T/notify.log" ' READY=1$')
t=$(now_s)
kill -HUP "$DAEMON_PID"
wait_ready 10 $((r + 1))
mode_held_since 1 "$t" 1 "the reload"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
