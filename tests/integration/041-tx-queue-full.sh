#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A full transmit queue on command send (#15 item 4): the interface's queue for suspd's frames
# (ids 0x200-0x2FF, a prio band of their own selected by the canid ematch) is a plug qdisc
# that holds at most 4 frames; blocking it for 1.5 s makes every send of suspd fail with ENOBUFS
# while the feeder's inputs (another band) go on arriving. Asserts: suspd logs the full queue once
# (not per frame) and does not take it for a lost interface, keeps running with its inputs (no
# safe entry in the status frames after the release that the guest's own stalls do not
# explain), and once the queue drains it logs that, its commands
# resume at once (no gap over 60 ms in the 1.5 s after the release beyond the guest's own
# stall, measured by the feeder's 0x100 stream), and its counters frame reports the drops (at
# least two thirds of the commands the block kept from the bus while the guest ran).
. "$(dirname "$0")/lib.sh"

vcan_up
modprobe -d /run/modroot -q -a sch_prio sch_plug cls_basic em_canid 2>/dev/null ||
	modprobe -q -a sch_prio sch_plug cls_basic em_canid 2>/dev/null
tc qdisc add dev "$IFACE" root handle 1: prio bands 2 priomap 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 ||
	skip "no prio qdisc in this kernel"
tc qdisc add dev "$IFACE" parent 1:1 handle 10: plug limit 64 || skip "no plug qdisc in this kernel"
tc filter add dev "$IFACE" parent 1: basic match 'canid(sff 0x200:0x700)' flowid 1:1 ||
	skip "no canid ematch in this kernel"
tc qdisc change dev "$IFACE" handle 10: plug release_indefinite || fail "cannot release the plug"

conf_for_bus_test
ride_ready
sleep 0.5

tc qdisc change dev "$IFACE" handle 10: plug block || fail "cannot block the queue"
tb=$(now_s)
sleep 1.5
kill -0 "$DAEMON_PID" || fail "suspd died with a full transmit queue"
wait_for_file_line "$T/daemon.log" "transmit queue on '$IFACE' full: dropping frames" 5 ||
	fail "the full queue was not logged"
tr=$(now_s)
tc qdisc change dev "$IFACE" handle 10: plug release_indefinite || fail "cannot release the plug"
wait_for_file_line "$T/daemon.log" "transmit queue on '$IFACE' accepts frames again" 5 ||
	fail "the drained queue was not logged"
sleep 1.5
candump_stop
# The command stream from the release on: its largest gap against the feeder's (25 Hz: 40 ms
# apart) over the same second and a half, so that a stall of the guest counts for both.
t_end=$(echo "$tr + 1.5" | bc)
[ -n "$(frame_after '200#' "$tr")" ] || fail "no command after the release"
gap=$(max_gap_ms 200 "$tr" "$t_end")
stall=$(($(max_gap_ms 100 "$tr" "$t_end") - 40))
[ "$stall" -lt 0 ] && stall=0
echo "figure: after the release the largest command gap is $gap ms (the guest's own stall $stall ms)"
[ "$gap" -le $((60 + stall)) ] || fail "commands after the release: a gap of $gap ms > 60 + $stall ms"

n_full=$(count_lines "$T/daemon.log" 'transmit queue .* full')
[ "$n_full" -eq 1 ] || fail "the full queue was logged $n_full times (once per transition)"
if grep -q "interface '$IFACE' lost" "$T/daemon.log"; then
	fail "a full queue was taken for a lost interface"
fi
# The core went on with its inputs: no safe entry after the release but where the guest itself
# stalled the feeder (tests/integration/safe-entries.py; the stroke timeout here is 150 ms).
"$PY" "$TOP/tests/integration/safe-entries.py" "$T/dump.log" "$IFACE" 150 "$tr" "$t_end" \
	>"$T/entries.txt" || fail "cannot analyse the dump"
grep ' unexplained$' "$T/entries.txt" >&2
read -r _ n_all bad _ <<<"$(tail -n 1 "$T/entries.txt")"
echo "figure: after the release $n_all safe entries, $bad not explained by a guest stall"
[ "$bad" -eq 0 ] || fail "$bad safe entries after the full queue that no stall of the guest explains"
# The counters frames after the release count the drops: two thirds of the block's 10 ms
# commands (100 for 1.5 s, as before; the status and counters frames, and the 4 frames the
# plug held, aside), over the block's measured length (1.5 s or more) less the time the guest
# stalled in it (the feeder's stream: suspd steps once after a stall and sends nothing for the
# ticks it missed). A fixed 100 failed when the guest stalled through half of the 1.5 s. The
# largest count after the release: the 4 frames the plug held may hold an old counters frame.
drops=$("$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" decode "$T/dump.log" |
	awk -v after="$tr" '/name=counters/ { for (i = 1; i <= NF; i++) { split($i, kv, "=")
		v[kv[1]] = kv[2] }
		if (v["t"] + 0 > after) { n++; if (v["tx_drops"] + 0 > m) m = v["tx_drops"] + 0 } }
		END { if (n) print m }')
[ -n "$drops" ] || fail "no counters frame after the release"
blocked=$(ms "$tb" "$tr")
stalled=$(stalled_ms 100 "$tb" "$tr" 40)
want=$(((blocked - stalled) / 15))
echo "figure: $blocked ms of a blocked queue (the guest stalled $stalled ms): $drops frames" \
	"dropped and counted (want $want)"
[ "$drops" -ge "$want" ] ||
	fail "only $drops drops counted for $blocked ms of a blocked queue ($stalled ms stalled)"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
