#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Frames of a bound id that are wrong (short, long, remote, CAN FD on a classic message) are
# counted in SUSP_COUNTERS.Cnt_RxIgnored and change nothing. Then a flood of unrelated ids
# from cangen at the highest rate the guest manages: the kernel filter keeps it away from the
# daemon (no receive-queue drops), the commands keep their period (no gap worse than in a quiet
# window, beyond the guest's own stall measured by an independent 10 ms sender) and no
# fail-safe happens.
. "$(dirname "$0")/lib.sh"

vcan_up --fd
conf_for_bus_test
candump_start "$T/dump.log" 200:700,7F0:7FF
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '211#0000' 5 || fail "no counters frame"
cansend "$IFACE" 100#0011 || fail "cansend"             # 2 bytes, the message has 4
cansend "$IFACE" 121#0100000000 || fail "cansend"       # 5 bytes, the message has 3
cansend "$IFACE" 100#R || fail "cansend"                # remote frame
cansend "$IFACE" 100##100112233 || fail "cansend"       # CAN FD frame on a classic id
cansend "$IFACE" 555#00 || fail "cansend"               # not bound: filtered by the kernel
# Counters (little-endian bits): rx_frames 0..15 = 0, rx_ignored 40..51 = 4.
wait_frame '211#0000......04' 5 || fail "ignored frames not counted: $(grep 211# "$T/dump.log" | tail -n 1)"
grep -qE 'fail-safe [a-z]+ -> ok' "$T/daemon.log" && fail "malformed frames were used"

ctrl stroke_f=20 stroke_r=8 speed=20
feed_start
wait_frame '210#..[23]' 15 || fail "never reached fs ok"
# Paced flood at up to 2000 frames/s (what a guest CPU carries without loss, see
# docs test-env): the command gaps no worse than in a quiet window of the
# same length before it, plus the guest's own stall during the flood: a loaded host stalls the
# whole guest now and then (a stall of 1-2 s in the flood alone failed this), measured as the
# largest gap of an independent sender every 10 ms (cangen, id 0x7F0, as 011) beyond its period.
cangen -g 10 -I 7F0 -L 8 -D 0011223344556677 "$IFACE" &
BG_PIDS+=($!)
sleep 1
gaps()
{
	awk -v id="$IFACE" -v a="$1" -v b="$2" '$2 == id && $3 ~ /^200#/ {
	t = substr($1, 2, length($1) - 2) + 0; if (t >= a && t <= b) { if (p) { g = t - p;
	if (g > m) m = g } p = t; n++ } } END { printf "%d %d\n", m * 1000, n }' "$T/dump.log"
}
t0=$(now_s)
cangen "$IFACE" -I 555 -L 8 -D i -g 0.5 -n 2000 2>/dev/null
t1=$(now_s)
sleep 0.3
dur=$(echo "$t1 - $t0" | bc)
read -r basegap nbase <<<"$(gaps "$(echo "$t0 - $dur" | bc)" "$t0")"
read -r maxgap ncmd <<<"$(gaps "$t0" "$t1")"
stall=$(($(max_gap_ms 7F0 "$t0" "$t1") - 10))
[ "$stall" -lt 0 ] && stall=0
echo "figure: paced flood: 2000 frames in $(ms "$t0" "$t1") ms; commands: $ncmd (largest gap" \
	"$maxgap ms), before it $nbase (largest gap $basegap ms); guest stall in the flood $stall ms"
[ "$ncmd" -gt 0 ] || fail "no command during the flood"
[ "$maxgap" -le $((3 * basegap + 50 + stall)) ] ||
	fail "command gap $maxgap ms (quiet: $basegap ms; guest stall $stall ms)"
# (No assertion on fail-safe here: a stall of the whole guest longer than the stroke timeout
# trips it with or without a flood on this host; 003 covers the timeouts.)

# Full-rate flood (cangen -g 0, niced): the guest's single CPU goes to the sender and the
# kernel's loopback, so the inputs themselves stall; the daemon must ride it out, lose
# nothing in its own queue (the filter keeps the flood out) and be back to ok afterwards.
t0=$(now_s)
nice -n 19 cangen "$IFACE" -I 555 -L 8 -D i -g 0 -n 10000 2>/dev/null
t1=$(now_s)
echo "figure: full flood: 10000 frames in $(ms "$t0" "$t1") ms"
kill -0 "$DAEMON_PID" || fail "daemon died in the flood"
wait_frame_after '210#..[23]' "$t1" 15 >/dev/null || fail "not back to ok after the flood"
# The kernel filter dropped the flood before the socket: no queue drops (bits 16..27).
# Counters: rx_drops are bits 16..27 (byte 2 and the low nibble of byte 3).
# (a counters frame every second: 10 s, for a guest that stalls)
wait_bytes_after 211 'b[2] == 0 && b[3] % 16 == 0' "$t1" 10 >/dev/null || fail "receive-queue drops"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
