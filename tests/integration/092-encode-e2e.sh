#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# suspd-dbc encode --config builds stroke frames whose E2E counter and CRC the running daemon
# accepts (issue 18): the feeder sends every input but the strokes (speed 0, so the stuck-at
# check of the constant strokes stays quiet), the stroke frames come from
#   suspd-dbc encode --config $T/suspd.conf SUSP_STROKE_F StrokeF_Travel=20 --frames N ...
# played by canplayer. The daemon must reach fail-safe state OK on them and no status frame
# while they play may carry CTL_FAULT_E2E (bit 16 of Status_Fault). As the control that the
# check can fail, the same frames with their CRC byte changed must raise that bit.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
candump_start "$T/dump.log" 100:7FE,210:7FF
ctrl stop_stroke=1 speed=0 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready

# 8 s of both strokes at the test configuration's 40 ms, counters advancing as the daemon
# expects them, written as candump -L lines on this interface.
N=200
for m in "SUSP_STROKE_F StrokeF_Travel=20" "SUSP_STROKE_R StrokeR_Stroke=8"; do
	# shellcheck disable=SC2086
	"$BIN/suspd-dbc" encode --config "$T/suspd.conf" $m --frames $N --period 0.04 \
		--iface "$IFACE" >>"$T/strokes.raw" || fail "suspd-dbc encode $m failed"
done
[ "$(wc -l <"$T/strokes.raw")" -eq $((2 * N)) ] || fail "encode wrote $(wc -l <"$T/strokes.raw") lines"
# The two messages' lines by time (canplayer needs them in order).
sort -s -t ')' -k1,1 "$T/strokes.raw" >"$T/strokes.log"

t0=$(now_s)
bg canplayer -I "$T/strokes.log"
play_pid=$!
t_ok=$(wait_frame_after '210#..[23]' "$t0" 15) || fail "never reached fs ok on the encoded strokes"
wait "$play_pid" 2>/dev/null
t_end=$(now_s)

# Status_Fault is Motorola 39|24: bit 16 is the lowest bit of byte 4.
# (mawk: no and() or strtonum(); the last hex digit of byte 4 is odd when the bit is set)
e2e_bad=$(awk -v id="$IFACE" -v from="$t_ok" -v to="$t_end" '$2 == id {
	t = substr($1, 2, length($1) - 2) + 0
	split($3, f, "#")
	if (f[1] != "210" || t < from || t > to) next
	n++
	if ((index("0123456789ABCDEF", toupper(substr(f[2], 10, 1))) - 1) % 2) bad++
} END { printf "%d %d\n", n, bad + 0 }' "$T/dump.log")
read -r n_status n_e2e <<<"$e2e_bad"
[ "$n_status" -ge 20 ] || fail "only $n_status status frames while the encoded strokes played"
[ "$n_e2e" -eq 0 ] || fail "$n_e2e of $n_status status frames report an E2E fault"
echo "figure: encoded strokes: fs ok after $(ms "$t0" "$t_ok") ms, $n_status status frames without an E2E fault"

# The control: the same frames with a wrong CRC (byte 0 of both messages' layouts here) must
# be refused, which the status shows as CTL_FAULT_E2E.
# (the first hex digit of the CRC byte changed: 0-7 <-> 8-F)
awk '{ split($3, f, "#"); d = index("0123456789ABCDEF", toupper(substr(f[2], 1, 1))) - 1
	print $1, $2, f[1] "#" substr("89ABCDEF01234567", d + 1, 1) substr(f[2], 2) }' \
	"$T/strokes.log" | head -n 60 >"$T/bad.log"
t1=$(now_s)
bg canplayer -I "$T/bad.log"
wait_bytes_after 210 'b[4] % 2 == 1' "$t1" 10 >/dev/null ||
	fail "frames with a wrong CRC did not raise the E2E fault: the check above cannot fail"

daemon_stop TERM || fail "exit status $? after SIGTERM"
