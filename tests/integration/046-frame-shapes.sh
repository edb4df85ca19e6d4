#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Frames of every wrong shape (#15 item 4), for every message suspd receives (the DBC and the
# bindings of the configuration, read by canio.py): each length from 0 to 8 but the message's
# own, a remote frame, a CAN FD frame of the right length, and the same id as an extended id
# (a different frame: the kernel filter keeps it out). Asserts that every frame of a bound id
# is counted in the counters frame's rx_ignored, exactly, that none is counted as received
# (rx_frames stays 0) and none is used (the core never leaves INIT: no input is OK), and that
# the extended ids never reach suspd. 005 covers a few of these shapes and floods.
. "$(dirname "$0")/lib.sh"

vcan_up --fd
conf_for_bus_test
candump_start "$T/dump.log" 200:700
daemon_start -c "$T/suspd.conf"
wait_ready 30
wait_frame '211#' 5 || fail "no counters frame"

t0=$(now_s)
"$PY" - "$T/suspd.conf" "$IFACE" "$TOP/tests/integration" >"$T/sent.txt" <<'EOF' ||
import socket, struct, sys, time
sys.path.insert(0, sys.argv[3])
import canio
mx = canio.Matrix(sys.argv[1])
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FD_FRAMES, 1)
s.bind((sys.argv[2],))
ids = sorted({msg.can_id: msg for msg, _, _ in mx.inputs.values()}.items())
bound = ext = 0
def send(can_id, data, fd=False, remote=False):
    if remote:
        can_id |= socket.CAN_RTR_FLAG
    if fd:
        s.send(struct.pack("=IBB2x64s", can_id, len(data), 0, bytes(data)))
    else:
        s.send(struct.pack("=IB3x8s", can_id, len(data), bytes(data)))
    time.sleep(0.002)
for can_id, msg in ids:
    for n in range(9):
        if n != msg.length:
            send(can_id, [0x55] * n)
            bound += 1
    send(can_id, [], remote=True)
    send(can_id, [0x55] * msg.length, fd=True)
    bound += 2
    if not can_id & canio.CAN_EFF_FLAG:
        send(can_id | canio.CAN_EFF_FLAG, [0x55] * msg.length)
        ext += 1
print(bound, ext, len(ids))
EOF
	fail "cannot send the frames"
read -r n_bound n_ext n_ids <"$T/sent.txt"
echo "figure: $n_ids bound messages: $n_bound frames of a wrong shape, $n_ext extended twins"
# The counters frame (one a second) that counts them all (rx_ignored, bits 40..51: byte 5 and the
# low nibble of byte 6), and one more after it, so that a frame counted twice would show: waited
# for (a fixed second could end, in a stalled guest, before either had come; a count that never
# gets there is the last one, judged below).
tc=$(wait_bytes_after 211 "b[5] + (b[6] % 16) * 256 >= $n_bound" "$t0" 20) || tc=$t0
wait_frame_after '211#' "$tc" 10 >/dev/null || fail "no counters frame after the frames were sent"
candump_stop
"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" decode "$T/dump.log" |
	awk '/name=counters/ { l = $0 } END { print l }' >"$T/last.txt"
ign=$(sed -n 's/.* rx_ignored=\([0-9]*\).*/\1/p' "$T/last.txt")
rx=$(sed -n 's/.* rx_frames=\([0-9]*\).*/\1/p' "$T/last.txt")
echo "figure: counters: rx_ignored $ign, rx_frames $rx"
[ "$ign" = "$n_bound" ] || fail "rx_ignored $ign, want $n_bound (every wrong-shape frame of a bound id)"
[ "$rx" = 0 ] || fail "rx_frames $rx: a wrong-shape frame was taken as received"
if grep -qE 'fail-safe state (ok|degraded)' "$T/daemon.log"; then
	fail "a wrong-shape frame was used"
fi
kill -0 "$DAEMON_PID" || fail "the daemon died"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
