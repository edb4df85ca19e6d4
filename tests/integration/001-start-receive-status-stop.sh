#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Start on a real vcan bus -> READY=1 -> a frame sent with cansend is counted (the count is in
# the status frame) -> the status frame is seen by candump -> SIGTERM -> exit 0.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_test
candump_start "$T/dump.log"
daemon_start -c "$T/suspd.conf"
wait_ready

# Before any frame the status frames carry a count of zero.
wait_for_file_line "$T/dump.log" " $IFACE 3F0#00000000" 5 || fail "no status frame with count 0"
cansend "$IFACE" 123#DEADBEEF || fail "cansend failed"
cansend "$IFACE" 124#01 || fail "cansend failed"
# Bytes 0-3 are the received count, little-endian: two frames.
wait_for_file_line "$T/dump.log" " $IFACE 3F0#02000000" 5 || fail "status frame never showed 2 received frames"
grep -q 'STATUS=running on '"$IFACE"'; rx 2 frames' "$T/notify.log" || fail "STATUS= did not report 2 frames"

# The status frame comes at its period (100 ms): at least 5 in 1 s.
n0=$(count_lines "$T/dump.log" " $IFACE 3F0#")
sleep 1
n1=$(count_lines "$T/dump.log" " $IFACE 3F0#")
[ $((n1 - n0)) -ge 5 ] || fail "only $((n1 - n0)) status frames in 1 s"

daemon_stop TERM
rc=$?
[ "$rc" -eq 0 ] || fail "exit status $rc after SIGTERM"
grep -q 'STOPPING=1' "$T/notify.log" || fail "no STOPPING=1"
echo "ok: $TEST_NAME"
