# SPDX-License-Identifier: MIT
# e2e-faults.sh (sourced by 030..034 after lib.sh): one E2E scheme on both stroke messages, and a
# real suspd on this test's vcan bus that must accept the scheme's good frames and refuse its
# faults. The stroke frames come from suspd-dbc encode --config (the scheme of the test's
# configuration), played by canplayer; the feeder sends every other input (speed 0, so the
# stuck-at check of the constant strokes stays quiet). The daemon's verdict is read from its
# status frame (0x210): Status_FsState (byte 1 bits 7..5, 1 = ok) and Status_Fault (Motorola
# 39|24: CTL_FAULT_E2E, bit 16, is byte 4 bit 0; CTL_FAULT_TIMEOUT, bit 13, byte 5 bit 5).
#
# e2e_faults_run ENTRY_F ENTRY_R MAX_DELTA LO HI HAS_CHECKSUM:
#   ENTRY_F, ENTRY_R: the e2e entries (libconfig groups) of SUSP_STROKE_F and SUSP_STROKE_R;
#   MAX_DELTA: their max_delta_counter; LO..HI: their counter range; HAS_CHECKSUM: 1 when the
#   scheme has a CRC or checksum (in byte 0 of both messages), 0 for a counter alone.
# Phases, each after the daemon is back at fs ok with neither fault bit (the checks can fail;
# 100 good frames, played again when the guest stalled in them):
#   good:      frames in sequence, across the counter's wrap: fs ok, no E2E fault while they play;
#   crc:       the checksum byte changed: CTL_FAULT_E2E (HAS_CHECKSUM=1 only);
#   repeated:  one frame sent again and again (same counter): dropped as duplicates, so the
#              stroke times out: CTL_FAULT_TIMEOUT, and never CTL_FAULT_E2E;
#   jump:      the counter advancing by MAX_DELTA + 1 each frame: CTL_FAULT_E2E.

PERIOD=0.04

# e2e_conf ENTRY_F ENTRY_R: the test configuration with these two stroke entries (speed and
# command keep the shipped profile 1), checked with suspd -n.
e2e_conf()
{
	awk -v f="$1" -v r="$2" '
		/^e2e = \(/ { skip = 1; done++
			print "e2e = (\n\t" f ",\n\t" r ","
			print "\t{ message = \"VEH_SPEED\"; crc = \"VehSpeed_CRC\";" \
				" counter = \"VehSpeed_Counter\"; data_id = 0x0120; },"
			print "\t{ message = \"DAMPER_CMD\"; crc = \"DamperCmd_CRC\";" \
				" counter = \"DamperCmd_Counter\"; data_id = 0x0200;" \
				" max_delta_counter = 1; }"
			print ");"; next }
		skip && /^\);/ { skip = 0; next }
		!skip { print }
		END { exit done != 1 }' "$T/suspd.conf" >"$T/suspd.conf.new" ||
		fail "no e2e list in the test configuration"
	mv "$T/suspd.conf.new" "$T/suspd.conf"
	"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 ||
		fail "scheme configuration: $(cat "$T/check.out")"
}

# The frames of every phase are slices of one sequence per stroke message, made once by
# suspd-dbc encode --config (two runs of the tool, not one per phase): SEQ_N frames from the
# counter 5 below the top of the range, so the first ones cross the wrap. IDX is the next
# frame of the sequence the daemon has not seen: the phases continue one counter sequence.
# (About 660 frames, and 100 more for each recovery played again.)
SEQ_N=1400

# sequences: $T/seq_f.log and $T/seq_r.log.
sequences()
{
	"$BIN/suspd-dbc" encode --config "$T/suspd.conf" SUSP_STROKE_F StrokeF_Travel=20 \
		--counter "$1" --frames "$SEQ_N" --iface "$IFACE" >"$T/seq_f.log" &&
		"$BIN/suspd-dbc" encode --config "$T/suspd.conf" SUSP_STROKE_R StrokeR_Stroke=8 \
			--counter "$1" --frames "$SEQ_N" --iface "$IFACE" >"$T/seq_r.log" ||
		fail "suspd-dbc encode of the scheme's frames failed"
	IDX=0
}

# slice N STEP OFFSET FILE: frames IDX + OFFSET, then every STEP-th, N of them, of both
# sequences, PERIOD apart from time 0, in time order, into FILE; IDX moves past them.
slice()
{
	[ $((IDX + $3 + ($1 - 1) * $2)) -lt "$SEQ_N" ] || fail "the frame sequence is too short"
	awk -v a=$((IDX + $3)) -v n="$1" -v s="$2" -v p="$PERIOD" 'FNR == 1 { k = 0 }
		{ i = FNR - 1; if (i >= a && (i - a) % s == 0 && k < n) {
			printf "(%.6f) %s %s\n", k * p, $2, $3; k++ } }' "$T/seq_f.log" "$T/seq_r.log" |
		sort -s -t ')' -k1,1 >"$4"
	IDX=$((IDX + $3 + ($1 - 1) * $2 + 1))
}

# both N FILE: the next N frames of both strokes.
both()
{
	slice "$1" 1 0 "$2"
}

# status_clean AFTER: waits for a status frame after AFTER with fs ok and neither fault bit.
status_clean()
{
	wait_bytes_after 210 'int(b[1] / 32) == 1 && b[4] % 2 == 0 && int(b[5] / 32) % 2 == 0' "$1" 15
}

# play FILE: plays FILE in the background from PLAY_T (now); PLAY_PID is canplayer's.
play()
{
	PLAY_T=$(now_s)
	bg canplayer -I "$1"
	PLAY_PID=$!
}

# recover: 100 good frames in sequence (4 s); the daemon must be clean again before they end.
# A guest that stalls near their end leaves too little of them for the recovery (10 samples and
# the hold; canplayer sends what it owes in one burst): a play in which the strokes had a gap of
# the stroke timeout (150 ms) less 30 ms, in candump's stamps, is played again (three in all),
# the counter sequence going on; without such a gap it fails.
recover()
{
	local k gap
	for ((k = 1; k <= 3; k++)); do
		both 100 "$T/good.log"
		play "$T/good.log"
		if status_clean "$PLAY_T" >/dev/null; then
			wait "$PLAY_PID" 2>/dev/null
			return 0
		fi
		wait "$PLAY_PID" 2>/dev/null
		gap=$(max_gap_ms 100 "$PLAY_T" "$(now_s)")
		[ "$gap" -ge 120 ] || fail "did not return to fs ok without faults on good frames"
		echo "figure: good frames stalled by the guest ($gap ms without a stroke): played again"
	done
	fail "did not return to fs ok without faults on good frames: the guest stalled 3 plays"
}

# e2e_bit_after T: 0 when a status frame after T carries CTL_FAULT_E2E.
e2e_bit_after()
{
	awk -v id="$IFACE" -v from="$1" '$2 == id { t = substr($1, 2, length($1) - 2) + 0
		split($3, f, "#"); if (f[1] == "210" && t > from &&
		(index("0123456789ABCDEF", toupper(substr(f[2], 10, 1))) - 1) % 2) bad++ }
		END { exit bad > 0 ? 0 : 1 }' "$T/dump.log"
}

e2e_faults_run()
{
	local entry_f=$1 entry_r=$2 maxd=$3 lo=$4 hi=$5 has_sum=$6 t t_ok n_status
	vcan_up
	conf_for_bus_test
	e2e_conf "$entry_f" "$entry_r"
	sequences $((hi - 5))
	candump_start "$T/dump.log" 100:7FE,210:7FF
	ctrl stop_stroke=1 speed=0 brake=0 mode=1
	feed_start
	daemon_start -c "$T/suspd.conf"
	wait_ready

	# good: fs ok without faults, and no status frame with the E2E fault while they play.
	both 200 "$T/first.log" # 8 s, as 092: room for a slow start on a loaded host
	play "$T/first.log"
	t_ok=$(status_clean "$PLAY_T") ||
		fail "never reached fs ok without faults on the scheme's good frames"
	wait "$PLAY_PID" 2>/dev/null
	n_status=$(awk -v id="$IFACE" -v from="$t_ok" '$2 == id && index($3, "210#") == 1 &&
		substr($1, 2, length($1) - 2) + 0 >= from { n++ } END { print n + 0 }' "$T/dump.log")
	[ "$n_status" -ge 10 ] || fail "only $n_status status frames while the good frames played"
	! e2e_bit_after "$t_ok" || fail "a status frame reports an E2E fault on the scheme's good frames"
	echo "figure: good frames (counter $lo..$hi, across its wrap): fs ok after" \
		"$(ms "$PLAY_T" "$t_ok") ms, $n_status status frames without an E2E fault"

	if [ "$has_sum" = 1 ]; then
		recover
		both 40 "$T/g.log"
		# the first hex digit of byte 0 (the checksum byte of both layouts) changed: 0-7 <-> 8-F
		awk '{ split($3, f, "#"); d = index("0123456789ABCDEF", toupper(substr(f[2], 1, 1))) - 1
			print $1, $2, f[1] "#" substr("89ABCDEF01234567", d + 1, 1) substr(f[2], 2) }' \
			"$T/g.log" >"$T/bad.log"
		play "$T/bad.log"
		wait_bytes_after 210 'b[4] % 2 == 1' "$PLAY_T" 10 >/dev/null ||
			fail "frames with a wrong checksum (counter in sequence) did not raise the E2E fault"
		wait "$PLAY_PID" 2>/dev/null
		echo "figure: wrong checksum: E2E fault raised"
	fi

	recover
	# one frame in sequence, then the same frame 49 times more: dropped as repeated, so the
	# stroke times out; 1.5 s in (past any start-up gap plus recover_hold) it still has.
	both 1 "$T/one.log"
	awk -v p="$PERIOD" '{ for (k = 0; k < 50; k++) printf "(%.6f) %s %s\n", k * p, $2, $3 }' \
		"$T/one.log" | sort -s -t ')' -k1,1 >"$T/rep.log"
	play "$T/rep.log"
	t=$(awk -v a="$PLAY_T" 'BEGIN { printf "%.6f", a + 1.5 }')
	wait_bytes_after 210 'int(b[5] / 32) % 2 == 1' "$t" 10 >/dev/null ||
		fail "a repeated counter was not dropped: the stroke did not time out"
	wait "$PLAY_PID" 2>/dev/null
	! e2e_bit_after "$PLAY_T" ||
		fail "repeated frames (good checksum) raised the E2E fault instead of being dropped"
	echo "figure: repeated counter: dropped, the stroke timed out, no E2E fault"

	recover
	# the counter advancing by max_delta_counter + 1 from the last good frame on: frames
	# IDX + maxd, IDX + 2 * maxd + 1, ... of the sequence, one period apart
	slice 30 $((maxd + 1)) "$maxd" "$T/jump.log"
	[ "$(wc -l <"$T/jump.log")" -eq 60 ] || fail "jump frames: $(wc -l <"$T/jump.log") lines, not 60"
	play "$T/jump.log"
	wait_bytes_after 210 'b[4] % 2 == 1' "$PLAY_T" 10 >/dev/null ||
		fail "a counter jump of max_delta_counter + 1 = $((maxd + 1)) did not raise the E2E fault"
	wait "$PLAY_PID" 2>/dev/null
	echo "figure: counter jump of $((maxd + 1)): E2E fault raised"

	daemon_stop TERM || fail "exit status $? after SIGTERM"
}
