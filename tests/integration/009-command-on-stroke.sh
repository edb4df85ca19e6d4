#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The control step runs on each stroke frame: with failsafe.command_on_stroke = true every
# stroke frame (front and rear, 25 Hz each from the feeder) is followed by a DAMPER_CMD frame,
# on top of the command period (50 ms here, so the period alone gives far fewer commands than
# there are stroke frames); the delay from a stroke frame to the next command frame is printed.
# After a SIGHUP with the key false, commands come only at the period and on changes. Each
# window lasts until it holds 200 stroke frames (4 s of the feeder's).
. "$(dirname "$0")/lib.sh"

STROKES=200 # a window's stroke frames: 4 s of the feeder's (front and rear, 25 Hz each)

vcan_up
conf_for_bus_test
conf_set failsafe.command_period_ms=50 failsafe.command_on_stroke=true
"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 || fail "configuration: $(cat "$T/check.out")"
candump_start "$T/dump.log" 100:7FE,200:7FF,210:7FF
ctrl stroke_f=20 stroke_r=8 speed=20 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '210#..[23]' 15 || fail "never reached fs ok"

# window FROM TO: "strokes commands p50_us" of the dump between the two times; the delay is
# from each stroke frame to the first command frame after it.
window()
{
	: >"$T/delays"
	awk -v id="$IFACE" -v from="$1" -v to="$2" -v dl="$T/delays" '$2 == id {
		t = substr($1, 2, length($1) - 2) + 0
		if (t < from || t > to) next
		split($3, f, "#")
		if (f[1] == "100" || f[1] == "101") { s++; pend[++np] = t }
		else if (f[1] == "200") {
			c++
			for (i = 1; i <= np; i++) printf "%d\n", (t - pend[i]) * 1e6 >dl
			np = 0
		}
	} END { printf "%d %d ", s, c }' "$T/dump.log"
	sort -n "$T/delays" | awk '{ d[NR] = $1 } END { print NR ? d[int((NR + 1) / 2)] : -1 }'
	rm -f "$T/delays"
}

# strokes_window: sets T1 to now and T2 to when the dump holds STROKES stroke frames after T1
# (60 s at most). Counted, not slept: a fixed 4 s held too few of them when the guest stalled
# in it (the feeder does not catch up on more than 0.5 s), and the test failed on that.
strokes_window()
{
	local i n=0
	T1=$(now_s)
	for ((i = 0; i < 300; i++)); do
		sleep 0.2
		n=$(awk -v id="$IFACE" -v from="$T1" '$2 == id && $3 ~ /^10[01]#/ &&
			substr($1, 2, length($1) - 2) + 0 > from { n++ } END { print n + 0 }' "$T/dump.log")
		[ "$n" -ge "$STROKES" ] && break
	done
	T2=$(now_s)
	[ "$n" -ge "$STROKES" ] || fail "only $n stroke frames in 60 s"
}

strokes_window
read -r s_on c_on p50_on <<<"$(window "$T1" "$T2")"
# Every stroke frame steps and sends; the ticks add a few (when the period is due).
[ "$c_on" -ge "$s_on" ] || fail "command_on_stroke: $c_on commands for $s_on stroke frames"
echo "figure: command_on_stroke: $c_on commands for $s_on stroke frames in $(ms "$T1" "$T2") ms," \
	"stroke to next command p50 ${p50_on} us"

conf_set failsafe.command_on_stroke=false
kill -HUP "$DAEMON_PID"
wait_ready 20 2
wait_frame_after '210#..[23]' "$(now_s)" 15 >/dev/null || fail "not ok after the reload"
strokes_window
read -r s_off c_off _ <<<"$(window "$T1" "$T2")"
# At the 50 ms period: about 20 a second against the feeder's 50 stroke frames.
[ $((c_off * 10)) -lt $((s_off * 7)) ] ||
	fail "command_on_stroke off: $c_off commands for $s_off stroke frames (the period is 50 ms)"
echo "figure: command_on_stroke off: $c_off commands for $s_off stroke frames in" \
	"$(ms "$T1" "$T2") ms"

daemon_stop TERM || fail "exit status $? after SIGTERM"
