# SPDX-License-Identifier: MIT
# Helpers of the fault memory's integration tests (sourced after lib.sh): suspctl dtc on this
# test's bus and configuration, and reading its --json answers.

# dtc ARGS...: suspctl dtc ARGS on $IFACE with $T/suspd.conf. The timeout is for each answer,
# which comes in milliseconds: 10 s, since a guest on a loaded host stalls for 1-2 s now and
# then, and suspctl's timer can run out first when both go on after the stall.
dtc()
{
	"$BIN/suspctl" dtc "$@" -i "$IFACE" -c "$T/suspd.conf" --timeout-ms 10000
}

# field FILE PATH: a dotted path of a JSON file (None when null)
field()
{
	"$PY" -c 'import json,sys
v = json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."):
    v = v[k]
print(v)' "$1" "$2"
}

# expect_record_status CODE MASK VALUE: (status & MASK) == VALUE in `dtc show CODE --json`
# (left in $T/show.json)
expect_record_status()
{
	local st
	dtc show "$1" --json >"$T/show.json" || fail "dtc show $1 failed: $(cat "$T/show.json")"
	st=$(field "$T/show.json" status)
	[ $((st & $2)) -eq $(($3)) ] || fail "$1: status $st, (status & $2) != $3"
	echo "figure: $1 status $(printf 0x%02X "$st")"
}

# wait_record_status CODE MASK VALUE TIMEOUT_S: as expect_record_status, once (status & MASK) ==
# VALUE (polled, no python: slow in a loaded guest) or TIMEOUT_S has passed: for a check that
# must have run first ("tested this cycle"), where a fixed sleep fails when the guest stalled.
wait_record_status()
{
	local i st
	for ((i = 0; i < $4 * 2; i++)); do
		if dtc show "$1" --json >"$T/show.json" 2>/dev/null; then
			st=$(sed -n 's/.*"status":\([0-9]*\),.*/\1/p' "$T/show.json")
			[ -n "$st" ] && [ $((st & $2)) -eq $(($3)) ] && break
		fi
		sleep 0.5
	done
	expect_record_status "$1" "$2" "$3"
}

OK_ST='210#..[23]' # a status frame in fs ok

# dtc_test_start CTRL...: the bus test's configuration with the stroke timeouts given room for
# the guest's stalls on a loaded host (these tests count faults and measure no reaction time,
# so that only the faults they cause are recorded), candump of suspd's frames into $T/dump.log
# and of the inputs into $T/inputs.log, the feeder with the inputs CTRL (ctrl KEY=VALUE...),
# suspd started (at DTC_T0); returns once a status frame says fs ok.
dtc_test_start()
{
	vcan_up
	conf_for_bus_test
	conf_set inputs.stroke_front.timeout_ms=400 inputs.stroke_rear.timeout_ms=400 \
		failsafe.ftt_ms=600 failsafe.reaction_ms=100
	"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 ||
		fail "configuration: $(cat "$T/check.out")"
	# the inputs apart (for expect_no_dtc_but_stalls): the waits stream $T/dump.log from its
	# first line, and five times the frames would slow each of them in a loaded guest
	candump_start "$T/inputs.log" 100:700
	candump_start "$T/dump.log" 200:700
	ctrl "$@"
	feed_start
	DTC_T0=$(now_s)
	daemon_start -c "$T/suspd.conf"
	wait_ready
	wait_frame "$OK_ST" 15 || fail "never reached fs ok"
}

# expect_no_dtc_but_stalls FILE WHAT [FROM]: FILE (a `dtc read --json`) lists no DTC, or only
# timeouts of inputs whose frames did stop for that long since FROM (default DTC_T0: the
# daemon's start; after a clear, the clear's time) (a loaded host stalls the guest,
# and with it the feeder, for a second now and then: the timeout is then recorded as it should
# be, and is no fault of the test's); each is named as a figure. Fails with WHAT otherwise.
expect_no_dtc_but_stalls()
{
	[ "$(field "$1" count)" -eq 0 ] && return 0
	"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" explain-dtcs "$T/inputs.log" \
		"${3:-$DTC_T0}" "$(now_s)" "$1" >"$T/explained.txt"
	local rc=$?
	sed 's/^/figure: /' "$T/explained.txt"
	[ "$rc" -eq 0 ] || fail "$2: $(cat "$1")"
}

# effective KEY: the value of KEY (its last name) in `suspd -n --print` of $T/suspd.conf
effective()
{
	"$BIN/suspd" -n --print -c "$T/suspd.conf" 2>/dev/null |
		awk -v k="$1" '$1 == k { sub(/;/, "", $3); print $3; exit }'
}

# dtc_clear_at_standstill: the feeder's speed to 0, then `dtc clear` until accepted (the jump to
# 0 km/h is too fast a change for the speed signal: it is invalid, and a clear refused, the
# safe side, until it has recovered); fails after 10 s. Prints the time it took (ms).
dtc_clear_at_standstill()
{
	local i
	ctrl speed=0
	event_time speed=0 >/dev/null
	for ((i = 0; i < 20; i++)); do
		sleep 0.5
		dtc clear --json >"$T/clear.json" && break
	done
	[ "$(field "$T/clear.json" ok)" = True ] || fail "clear at standstill: $(cat "$T/clear.json")"
	echo $(((i + 1) * 500))
}
