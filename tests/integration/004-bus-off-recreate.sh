#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Bus-off injected as an error frame from user space (cansend with the CAN_ERR_FLAG id
# 20000040 = CAN_ERR_BUSOFF: vcan delivers it to sockets whose error filter asks for it) ->
# the safe setting within the fault-tolerant time and the BUS_OFF fault bit -> data frames
# flow again -> recovery; with the bus silent the BUS_OFF bit shows in the status frame and the
# configured libsocketcan restart is tried (it fails on vcan: logged, not fatal). Then the interface is deleted and re-created -> the daemon keeps
# running, reopens by name and recovers on the new interface; and again for down and up.
. "$(dirname "$0")/lib.sh"

FTT_MS=250
SLACK_MS=100
SAFE='200#....181818181818$'

vcan_up
conf_for_bus_test
conf_set can.restart_on_bus_off=true # libsocketcan's restart fails on vcan: logged, not fatal
candump_start "$T/dump.log" "200:700,#FFFFFFFF" # outputs and error frames
ctrl stroke_f=20 stroke_r=8 speed=20
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '210#..[23]' 15 || fail "never reached fs ok"

t0=$(now_s)
cansend "$IFACE" 20000040#0000000000000000 || fail "cansend of an error frame failed"
t=$(wait_frame_after '20000040#' "$t0" 10) || fail "the error frame is not on the bus"
ts=$(wait_frame_after "$SAFE" "$t" 10) || fail "bus-off: never the safe setting"
check_ftt bus-off "$t" "$ts" $FTT_MS $SLACK_MS
grep -q "bus-off on '$IFACE'" "$T/daemon.log" || fail "bus-off not logged"
# vcan keeps carrying frames, and a received data frame means the bus is back: recovery.
wait_frame_after '210#..[23]' "$ts" 10 >/dev/null || fail "no recovery after bus-off"
grep -q "receives again after bus-off" "$T/daemon.log" || fail "recovery not logged"
# With the bus silent, bus-off lasts: the status frame carries the BUS_OFF fault bit. Silent
# once the feeder has applied stop_all (its event; a fixed sleep let a held-up feeder send on,
# and its next data frame ended the bus-off before a status frame showed it): its earlier
# frames are queued to suspd before the error frame, and read first.
ctrl stop_all=1
event_time stop_all=1 >/dev/null
t=$(now_s)
cansend "$IFACE" 20000040#0000000000000000 || fail "cansend of an error frame failed"
# Fault bits are bytes 4-6, big-endian: BUS_OFF (bit 10) is bit 2 of byte 5; fs is byte 1 >> 5.
wait_bytes_after 210 'bit(b[5], 2) && int(b[1] / 32) == 3' "$t" 10 >/dev/null ||
	fail "no BUS_OFF fault bit with fs safe"
wait_for_file_line "$T/daemon.log" "bus-off restart of '$IFACE' failed" 5 ||
	fail "no restart attempt (or no report of its failure)"
kill -0 "$DAEMON_PID" || fail "daemon died on a failed restart"
ctrl stop_all=0
wait_frame_after '210#..[23]' "$t" 10 >/dev/null || fail "no recovery after the second bus-off"

# A controller RX-overflow report (CAN_ERR_CRTL, data[1] = CAN_ERR_CRTL_RX_OVERFLOW) is a receive
# loss: logged and counted in the counters frame's Cnt_RxDrops (bits 16..27 of 0x211), no
# fail-safe. Two reports: one line (the second within 10 s is only counted).
t=$(now_s)
cansend "$IFACE" 20000004#0001000000000000 || fail "cansend of an overflow error frame failed"
cansend "$IFACE" 20000004#0001000000000000 || fail "cansend of an overflow error frame failed"
wait_for_file_line "$T/daemon.log" "controller on '$IFACE' reports a receive overflow" 5 ||
	fail "controller RX overflow not logged"
wait_bytes_after 211 'b[2] + (b[3] % 16) * 256 >= 2' "$t" 10 >/dev/null ||
	fail "controller RX overflows not in Cnt_RxDrops: $(grep ' 211#' "$T/dump.log" | tail -n 1)"
[ "$(count_lines "$T/daemon.log" 'reports a receive overflow')" -eq 1 ] ||
	fail "overflow logged more than once within 10 s"

# Delete and re-create the interface: everything bound to the old one goes (candump, feeder).
ip link del dev "$IFACE" || fail "cannot delete $IFACE"
wait_for_file_line "$T/daemon.log" "interface '$IFACE' lost" 5 || fail "loss not noticed"
kill -0 "$DAEMON_PID" || fail "daemon died with the interface"
for p in "${BG_PIDS[@]}"; do kill "$p" 2>/dev/null; done
BG_PIDS=()
vcan_up
: >"$T/dump.log"
candump_start "$T/dump.log" 200:700
feed_start
wait_for_file_line "$T/daemon.log" "interface '$IFACE' is back" 5 || fail "not reopened"
wait_frame '210#..[23]' 15 || fail "no recovery on the re-created interface"

# Interface down and up again: the same, without a new index.
ip link set dev "$IFACE" down || fail "cannot set $IFACE down"
for ((i = 0; i < 100; i++)); do
	[ "$(count_lines "$T/daemon.log" "interface '$IFACE' lost")" -ge 2 ] && break
	sleep 0.05
done
[ "$(count_lines "$T/daemon.log" "interface '$IFACE' lost")" -ge 2 ] || fail "down not noticed"
ip link set dev "$IFACE" up || fail "cannot set $IFACE up"
for p in "${BG_PIDS[@]}"; do kill "$p" 2>/dev/null; done
BG_PIDS=()
: >"$T/dump.log"
candump_start "$T/dump.log" 200:700
feed_start
for ((i = 0; i < 200; i++)); do
	[ "$(count_lines "$T/daemon.log" "interface '$IFACE' is back")" -ge 2 ] && break
	sleep 0.05
done
[ "$(count_lines "$T/daemon.log" "interface '$IFACE' is back")" -ge 2 ] || fail "not reopened after up"
wait_frame '210#..[23]' 15 || fail "no recovery after down/up"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
