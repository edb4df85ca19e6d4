#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# An interface that is absent or down at start is waited for (can.wait_at_start, the default):
# READY=1 with STATUS= "waiting for IFACE", fail-safe, reopened every can.reopen_ms, and the safe
# setting on the bus as soon as it is up. With can.wait_at_start = false the daemon exits 1 with
# one clear line instead. An invalid interface name or a bad option gives 2.
. "$(dirname "$0")/lib.sh"

conf_for_test
conf_set can.reopen_ms=100

# Absent at start: waits, then comes up when the interface is created.
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "CAN interface '$IFACE' does not exist at start: fail-safe, waiting for it" \
	"$T/daemon.log" || fail "no waiting message: $(cat "$T/daemon.log")"
wait_for_file_line "$T/notify.log" "STATUS=.*waiting for $IFACE" 5 ||
	fail "STATUS= does not say it waits: $(grep STATUS= "$T/notify.log" | tail -n 1)"
sleep 0.5
kill -0 "$DAEMON_PID" || fail "daemon exited while waiting"
vcan_up
candump_start "$T/dump.log" 200:700
wait_for_file_line "$T/daemon.log" "interface '$IFACE' is back" 5 || fail "not opened once created"
wait_frame '200#....181818181818$' 5 || fail "no safe setting once the interface is there"
wait_for_file_line "$T/notify.log" "STATUS=.*, $IFACE up " 5 ||
	fail "STATUS= does not say up: $(grep STATUS= "$T/notify.log" | tail -n 1)"
daemon_stop TERM || fail "exit status $? after SIGTERM"

# Down at start: waits, then comes up when the interface is set up.
ip link set dev "$IFACE" down || fail "cannot set $IFACE down"
: >"$T/notify.log"
: >"$T/daemon.log"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "CAN interface '$IFACE' is down at start: fail-safe, waiting for it" "$T/daemon.log" ||
	fail "no waiting message for a down interface: $(cat "$T/daemon.log")"
ip link set dev "$IFACE" up || fail "cannot set $IFACE up"
candump_start "$T/dump.log" 200:700 # the first candump ended when the interface went down
wait_for_file_line "$T/daemon.log" "interface '$IFACE' is back" 5 || fail "not opened once up"
wait_frame '200#....181818181818$' 5 || fail "no safe setting once up"
daemon_stop TERM || fail "exit status $? after SIGTERM"

# can.wait_at_start = false: exit 1 and one line, for an absent and for a down interface.
conf_set can.wait_at_start=false
"$BIN/suspd" -c "$T/suspd.conf" -i nosuchcan0 >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "exit status $rc for a missing interface, expected 1"
grep -q "CAN interface 'nosuchcan0' does not exist (can.wait_at_start = false)" "$T/out" ||
	fail "unclear message: $(cat "$T/out")"
[ "$(wc -l <"$T/out")" -eq 1 ] || fail "expected one line, got: $(cat "$T/out")"
ip link set dev "$IFACE" down || fail "cannot set $IFACE down"
"$BIN/suspd" -c "$T/suspd.conf" >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "exit status $rc for a down interface, expected 1"
grep -q "CAN interface '$IFACE' is down (can.wait_at_start = false)" "$T/out" ||
	fail "unclear message: $(cat "$T/out")"

"$BIN/suspd" -c "$T/suspd.conf" -i "much-too-long-interface-name" >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "exit status $rc for an invalid interface name, expected 2"

"$BIN/suspd" -q >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "exit status $rc for a bad option, expected 2"
echo "ok: $TEST_NAME"
