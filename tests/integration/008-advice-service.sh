#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The guided L1/L2/L3 sag procedure over CAN and the advice pages, on a real vcan bus with the
# shipped configuration: SERVICE_REQ frames (cansend) start it and confirm each step at
# standstill while the feeder holds the strokes where the rider would put them; every
# SERVICE_RESP (candump -L decoded by suspd-dbc with the project DBC) asks for the next step,
# then the result comes as one frame per axle with sag mm and % and the L2 - L3 hysteresis.
# A second procedure is aborted when the vehicle moves, and a start while moving is refused.
# SUSP_ADVICE cycles its pages, one per period: the summary and each axle's diagnostics.
# SIGHUP applies new advisory parameters, keeping what was learned unless a travel changed.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
# A guest on a busy host delivers the 25 Hz strokes in bursts: the velocity of a held stroke
# is noisy, so "still" is 30 mm/s here (5 mm/s by default).
conf_set advisory.procedure.settle_speed_mm_s=30 advisory.procedure.settle_ms=400
"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 || fail "configuration: $(cat "$T/check.out")"
# L1: rider off, wheels at full extension (front 2 mm of travel, rear 1 mm of shock stroke).
ctrl stroke_f=2 stroke_r=1 speed=0
candump_start "$T/dump.log" 220:7EF # 0x220 SUSP_ADVICE and 0x230 SERVICE_RESP
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready

DBC="$TOP/dbc/suspension.dbc"
SEQ=0

# svc_req CMD: one SERVICE_REQ (SvcReq_Cmd CMD, style 0, SvcReq_Seq the next $SEQ).
svc_req()
{
	SEQ=$((SEQ + 1))
	cansend "$IFACE" "$(printf '170#%02X00%02X0000000000' "$1" "$SEQ")" || fail "cansend"
}

# frame_wait MSG REGEX SECS: waits for a frame of MSG in the dump, decoded by suspd-dbc, whose
# JSON line matches REGEX (grep -E, after the message name); prints that line. No python in the
# loop: a guest on a loaded host starts it slowly.
frame_wait()
{
	local i line
	for ((i = 0; i < $3 * 10; i++)); do
		line=$("$BIN/suspd-dbc" decode "$DBC" "$T/dump.log" 2>/dev/null |
			grep -m1 -E "\"msg\": \"$1\".*$2")
		[ -n "$line" ] && { echo "$line"; return 0; }
		sleep 0.1
	done
	return 1
}

# sig LINE NAME: a signal's value in a decoded JSON line (bash only: forks are slow in a guest).
sig()
{
	local re="\"$2\": ([-0-9.e+]+)"
	[[ $1 =~ $re ]] && echo "${BASH_REMATCH[1]}"
}

# s NAME VALUE: the regex of a signal with that (integer) value, for frame_wait.
s()
{
	echo "\"$1\": $2[,}]"
}

# resp_to_last [AXLE]: the response to the request just sent (for the result: that axle's).
resp_to_last()
{
	local e
	e="$(s SvcResp_Seq "$SEQ")"
	[ $# -gt 0 ] && e="$e.*$(s SvcResp_Axle "$1")"
	frame_wait SERVICE_RESP "$e" 5 || fail "no SERVICE_RESP to request $SEQ${1:+ for axle $1}"
}

# confirm WANT: confirms the step once the strokes have settled (a "not settled" response, 9,
# repeats the step: try again, for up to 60 s: the bursts of a loaded guest keep the strokes
# unsettled for longer than 20 tries took); the response must then be WANT.
confirm()
{
	local end=$((SECONDS + 60)) line code
	while :; do
		svc_req 2
		line=$(resp_to_last)
		code=$(sig "$line" SvcResp_Code)
		[ "$code" != 9 ] || [ "$SECONDS" -ge "$end" ] && break
		sleep 0.3
	done
	[ "$code" = "$1" ] || fail "confirm $SEQ: response $code, expected $1"
}

# strokes F R: the feeder sends front F and rear R mm from now on (its events: a value the
# script overwrote before the feeder read it would be a movement the daemon never saw, or a
# settled stroke it never had).
strokes()
{
	ctrl "stroke_f=$1" "stroke_r=$2"
	event_time "stroke_f=$1" >/dev/null
	event_time "stroke_r=$2" >/dev/null
}

# close A B TOL [A B TOL...]: |A - B| <= TOL for each triple (one awk for all of them).
close()
{
	awk 'BEGIN { for (i = 1; i + 2 < ARGC; i += 3) { d = ARGV[i] - ARGV[i + 1]
		if (d > ARGV[i + 2] || -d > ARGV[i + 2]) exit 1 } }' "$@"
}

# The start is refused (8, not at standstill) until suspd has a speed: READY comes before the
# first speed frame, and a loaded guest can hold the feeder back for seconds. A refusal that
# lasts 30 s with the feeder at 0 km/h is a failure.
end=$((SECONDS + 30))
while :; do
	svc_req 1
	line=$(resp_to_last)
	[ "$(sig "$line" SvcResp_Code)" = 8 ] && [ "$SECONDS" -lt "$end" ] || break
	sleep 0.3
done
[ "$(sig "$line" SvcResp_Code)" = 1 ] || fail "start: $line (expected code 1, do L1)"
[ "$(sig "$line" SvcResp_Axle)" = 3 ] || fail "a prompt carries axle 3: $line"
sleep 0.6
confirm 2 # L1 taken: do L2
# The figures are those of the shipped configuration's scooter (the simulated one of "make
# demo": front fork 50 N/mm, rear shock 100 N/mm at LR 2, both without preload).
# L2: rider on, pushed down and released: it settles at front 11 mm, rear 11 mm of stroke (22
# of wheel). The push is a real movement (the procedure only averages from the last one): a
# held stroke in a guest is noisy enough that a 2 mm step alone might pass for "still".
strokes 40 16
sleep 0.3
strokes 11 11
sleep 0.8
confirm 3 # L2 taken: do L3
# L3: lifted and released: it settles at front 9 mm, rear 10 mm of stroke (20 of wheel).
strokes 5 3
sleep 0.3
strokes 9 10
sleep 0.8
confirm 4 # L3 taken: the result
# Sag = (L2 + L3) / 2 - L1: front 10 - 2 = 8 mm of 70 = 11.4 %, hysteresis 2 mm; rear
# 21 - 2 = 19 mm (wheel travel, LR 2) = 27.1 %, hysteresis 2 mm. The feeder's 0.3 mm wobble
# and the settle averaging leave some tenths.
front=$(resp_to_last 0)
rear=$(resp_to_last 1)
f_mm=$(sig "$front" SvcResp_Sag_mm) f_pct=$(sig "$front" SvcResp_Sag_pct)
f_hyst=$(sig "$front" SvcResp_Hyst_mm) f_verdict=$(sig "$front" SvcResp_Verdict)
r_mm=$(sig "$rear" SvcResp_Sag_mm) r_pct=$(sig "$rear" SvcResp_Sag_pct)
r_hyst=$(sig "$rear" SvcResp_Hyst_mm) r_verdict=$(sig "$rear" SvcResp_Verdict)
printf 'figure: guided procedure: front sag %.2f mm = %.1f %% (verdict %s, hysteresis %.2f mm); rear %.2f mm = %.1f %% (verdict %s, hysteresis %.2f mm)\n' \
	"$f_mm" "$f_pct" "$f_verdict" "$f_hyst" "$r_mm" "$r_pct" "$r_verdict" "$r_hyst"
close "$f_mm" 8 0.6 "$f_pct" 11.4 1.0 "$f_hyst" 2 0.6 "$r_mm" 19 0.8 "$r_pct" 27.1 1.2 "$r_hyst" 2 0.8 ||
	fail "result out of tolerance: $front / $rear"
# 11.4 % is below the 20 % swap limit: the front spring is too stiff (verdict 4; 50 N/mm x 8 mm
# = 400 N wants 400 / 19.25 = 20.8 N/mm for 27.5 %). 27.1 % is inside the street band (0).
[ "$f_verdict" = 4 ] || fail "front verdict: $front"
[ "$r_verdict" = 0 ] || fail "rear verdict: $rear"

# A second procedure, aborted when the vehicle moves: the daemon sends the abort by itself.
ctrl stroke_f=2 stroke_r=1
svc_req 1
[ "$(sig "$(resp_to_last)" SvcResp_Code)" = 1 ] || fail "second start refused"
ctrl speed=10
t_move=$(event_time speed=10)
line=$(frame_wait SERVICE_RESP "$(s SvcResp_Code 5)" 5) || fail "no abort when the vehicle moved"
t_abort=$(echo "$line" | grep -oE '"t": [0-9.]+' | awk '{ print $2 }')
echo "figure: abort (code 5) $(ms "$t_move" "$t_abort") ms after the first moving speed frame"
sleep 0.3
svc_req 1
[ "$(sig "$(resp_to_last)" SvcResp_Code)" = 8 ] || fail "a start while moving was not refused"

# The advice pages: the summary (page 0) and the diagnostics of both axles (page 3) in turn.
frame_wait SUSP_ADVICE "$(s Adv_Page 0).*$(s Adv_SagConfidence '[0-9]+')" 10 >/dev/null ||
	fail "no advice summary page"
frame_wait SUSP_ADVICE "$(s Adv_Page 3).*$(s Adv_DiagAxle 0)" 10 >/dev/null ||
	fail "no front diagnostics page"
frame_wait SUSP_ADVICE "$(s Adv_Page 3).*$(s Adv_DiagAxle 1)" 10 >/dev/null ||
	fail "no rear diagnostics page"
pages=$("$BIN/suspd-dbc" decode "$DBC" "$T/dump.log" | grep -oE '"Adv_Page": [0-9]+' |
	awk '{ n[$2]++ } END { for (p = 0; p < 16; p++) if (n[p]) printf "page %d: %d  ", p, n[p] }')
echo "figure: advice frames seen: $pages"

# SIGHUP with another front spring on the same travel: applied, what was learned kept; with
# another front travel (vehicle and advisory agree): the advisory starts afresh and says so.
conf_set advisory.front.spring.rate_n_per_mm=25.0
kill -HUP "$DAEMON_PID"
wait_ready 20 2
grep -q "configuration reloaded" "$T/daemon.log" || fail "reload not applied"
grep -q "learned sag and diagnostics reset" "$T/daemon.log" && fail "same travels, yet reset"
conf_set vehicle.front.travel_mm=75.0 advisory.front.travel_mm=75.0
kill -HUP "$DAEMON_PID"
wait_ready 20 3
wait_for_file_line "$T/daemon.log" "a wheel travel changed, learned sag and diagnostics reset" 5 ||
	fail "a new travel did not restart the advisory"
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
