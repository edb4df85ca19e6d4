# SPDX-License-Identifier: MIT
# Shared library of the integration tests (sourced). Each test gets its own interface name, its
# own temporary directory and its own NOTIFY_SOCKET listener; a trap removes all of them.
# Tests run on a real vcan bus: natively or inside User-Mode Linux (see run-integration).
#
# Variables for tests: $TOP (repo root), $B (build dir), $BIN, $T (temp dir), $IFACE.
# SUSPD_IT_KEEP=DIR copies each test's temporary directory (dumps, logs, configuration) into DIR
# before it is removed, as DIR/TEST_NAME.XXXXXX; inside User-Mode Linux DIR must be writable in
# the guest (under the working tree, or listed in UML_RW).
set -u

TOP=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
B=${B:-build/host}
case "$B" in /*) ;; *) B="$TOP/$B" ;; esac
BIN="$B/bin"
PY=/usr/bin/python3
T=$(mktemp -d "${TMPDIR:-/tmp}/suspd-it.XXXXXX")
IFACE="vt$$"
DAEMON_PID=""
NOTIFY_PID=""
BG_PIDS=()
TEST_NAME=$(basename "$0" .sh)

fail()
{
	echo "FAIL: $TEST_NAME: $*" >&2
	if [ -s "$T/daemon.log" ]; then
		echo "--- daemon log (last 30 lines) ---" >&2
		tail -n 30 "$T/daemon.log" >&2
	fi
	exit 1
}

skip()
{
	echo "SKIP: $TEST_NAME: $*" >&2
	exit 77
}

it_cleanup()
{
	local p
	for p in "${BG_PIDS[@]}"; do
		kill "$p" 2>/dev/null
	done
	[ -n "$DAEMON_PID" ] && kill -9 "$DAEMON_PID" 2>/dev/null
	[ -n "$NOTIFY_PID" ] && kill "$NOTIFY_PID" 2>/dev/null
	wait 2>/dev/null
	"$TOP/vcan-scripts/vcan-down" "$IFACE" >/dev/null 2>&1
	if [ -n "${SUSPD_IT_KEEP:-}" ]; then
		local k

		if k=$(mktemp -d "$SUSPD_IT_KEEP/$TEST_NAME.XXXXXX") && cp -a "$T/." "$k/"; then
			echo "$TEST_NAME: kept $T as $k" >&2
		else
			echo "$TEST_NAME: SUSPD_IT_KEEP: cannot copy $T into $SUSPD_IT_KEEP" >&2
		fi
	fi
	rm -rf "$T"
}
trap it_cleanup EXIT

# vcan_up [--fd]: creates this test's interface $IFACE.
vcan_up()
{
	"$TOP/vcan-scripts/vcan-up" "$@" "$IFACE" || fail "cannot create $IFACE"
}

# bg CMD...: runs CMD in the background; it is killed at the end of the test.
bg()
{
	"$@" &
	BG_PIDS+=($!)
}

# notify_start: starts a NOTIFY_SOCKET listener; messages land in $T/notify.log, and each
# datagram's send time (the kernel's stamp, candump's clock) in $T/notify.times. The wait is
# long: a python start takes about 10 s in a guest on a loaded host.
notify_start()
{
	export NOTIFY_SOCKET="$T/notify.sock"
	: >"$T/notify.log"
	"$PY" "$TOP/tests/integration/notify-listen.py" "$NOTIFY_SOCKET" "$T/notify.log" \
		"$T/notify.times" &
	NOTIFY_PID=$!
	wait_for_file_line "$T/notify.log" '^0 LISTENING=1$' 60 || fail "notify listener did not start"
}

# wait_for_file_line FILE REGEX TIMEOUT_S: waits until a line of FILE matches REGEX.
wait_for_file_line()
{
	local file=$1 re=$2 timeout=$3 i
	for ((i = 0; i < timeout * 20; i++)); do
		grep -qE -- "$re" "$file" 2>/dev/null && return 0
		sleep 0.05
	done
	return 1
}

# count_lines FILE REGEX: how many lines of FILE match.
count_lines()
{
	grep -cE -- "$2" "$1" 2>/dev/null || true
}

# flip_byte FILE OFFSET: inverts every bit of the byte at OFFSET, so the file is changed
# whatever the byte held (writing a fixed value leaves it alone when the byte already had it).
flip_byte()
{
	local b
	b=$(od -An -tu1 -j "$2" -N 1 "$1" | tr -d ' ')
	[ -n "$b" ] || fail "flip_byte: '$1' has no byte at offset $2"
	printf "\\$(printf %03o $((b ^ 255)))" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null
}

# daemon_start ARGS...: starts suspd with ARGS (and $SUSPD_WRAP, e.g. valgrind), logging to
# $T/daemon.log, with this test's notify socket. With $WATCHDOG_USEC set, WATCHDOG_PID is the
# daemon's own pid (as systemd sets it).
daemon_start()
{
	[ -n "${NOTIFY_SOCKET:-}" ] || notify_start
	if [ -n "${WATCHDOG_USEC:-}" ]; then
		# shellcheck disable=SC2086,SC2016
		sh -c 'WATCHDOG_PID=$$; export WATCHDOG_PID; exec "$@"' suspd \
			${SUSPD_WRAP_CMD:-} "$BIN/suspd" "$@" >>"$T/daemon.log" 2>&1 &
	else
		# shellcheck disable=SC2086
		${SUSPD_WRAP_CMD:-} "$BIN/suspd" "$@" >>"$T/daemon.log" 2>&1 &
	fi
	DAEMON_PID=$!
}

# wait_ready [TIMEOUT_S [COUNT]]: waits for the COUNT-th READY=1 (default 1) on the notify
# socket (never a sleep).
wait_ready()
{
	local timeout=${1:-20} count=${2:-1} i
	for ((i = 0; i < timeout * 20; i++)); do
		[ "$(count_lines "$T/notify.log" ' READY=1$')" -ge "$count" ] && return 0
		sleep 0.05
	done
	kill -0 "$DAEMON_PID" 2>/dev/null || fail "daemon exited before READY=1"
	fail "no READY=1 within ${timeout}s"
}

# daemon_stop [SIGNAL]: sends SIGNAL (default TERM) and returns the daemon's exit status.
daemon_stop()
{
	local sig=${1:-TERM} rc
	kill -"$sig" "$DAEMON_PID" || fail "daemon not running"
	wait "$DAEMON_PID"
	rc=$?
	DAEMON_PID=""
	return $rc
}

# candump_start FILE [FILTER]: records this interface's traffic as candump -L into FILE, all of
# it or what FILTER ("200:700": ids 0x200-0x2FF, the daemon's outputs) lets through.
candump_start()
{
	local file=$1
	candump -L "$IFACE${2:+,$2}" >"$file" 2>/dev/null &
	CANDUMP_PID=$!
	BG_PIDS+=($!)
	# candump binds before its first read; a short settle avoids losing the first frames.
	sleep 0.2
}

# candump_stop: stops the candump_start recorder, so that its file holds every frame it saw
# (candump writes a file in blocks: the last ones arrive only when it exits).
candump_stop()
{
	[ -n "${CANDUMP_PID:-}" ] || return 0
	kill "$CANDUMP_PID" 2>/dev/null
	wait "$CANDUMP_PID" 2>/dev/null
	CANDUMP_PID=""
}

# conf_for_test: writes $T/suspd.conf from the shipped configuration for $IFACE, with the DBC
# line rewritten to an absolute path (as the install script does) and the state in $T/state.
conf_for_test()
{
	mkdir -p "$T/state"
	# The shipped file names no interface (docs/configuration.md): the test's goes first.
	{
		echo "interface = \"$IFACE\";"
		sed -e "s|^dbc = .*|dbc = \"$TOP/dbc/suspension.dbc\";|" \
			-e "s|^state_dir = .*|state_dir = \"$T/state\";|" \
			"$TOP/config/suspd.conf"
	} >"$T/suspd.conf"
}

# conf_set KEY=VALUE...: edits $T/suspd.conf (dotted paths; strings quoted, e.g. 'node="X"').
conf_set()
{
	"$PY" "$TOP/tests/integration/conf-edit.py" "$T/suspd.conf" "$@" || fail "conf-edit $*"
}

# conf_for_bus_test: the shipped configuration with timing a User-Mode Linux guest on a busy
# host can keep: the whole guest stalls now and then for tens of milliseconds, so strokes at
# 25 Hz (the feeder's default rate: it shares the guest's CPU) get a 150 ms timeout and the fault-tolerant time is 250 ms (50 ms reaction), with a
# short recovery hold and a state save every second. At 25 Hz the road-class band (7-14 Hz in
# the shipped file) cannot be seen: it moves to 3-6 Hz, below the derivative cut-off.
conf_for_bus_test()
{
	conf_for_test
	conf_set inputs.stroke_front.cycle_ms=40 inputs.stroke_front.timeout_ms=150 \
		inputs.stroke_rear.cycle_ms=40 inputs.stroke_rear.timeout_ms=150 \
		inputs.accel_front.cycle_ms=40 inputs.accel_front.timeout_ms=300 \
		inputs.accel_rear.cycle_ms=40 inputs.accel_rear.timeout_ms=300 \
		inputs.speed.cycle_ms=80 inputs.speed.timeout_ms=400 inputs.brake.timeout_ms=400 \
		inputs.damper_front.timeout_ms=400 inputs.damper_rear.timeout_ms=400 \
		inputs.mode_request.cycle_ms=100 inputs.mode_request.timeout_ms=600 \
		failsafe.ftt_ms=250 failsafe.reaction_ms=50 failsafe.recover_hold_ms=200 \
		conditioning.deriv_cutoff_hz=10 conditioning.accel_cutoff_hz=2 roughness.hp_hz=3 roughness.lp_hz=6 \
		state_save_period_s=1
	"$BIN/suspd" -n -c "$T/suspd.conf" >"$T/check.out" 2>&1 || fail "test configuration: $(cat "$T/check.out")"
}

# feed_start: starts the input feeder (canio.py feed) steered by $T/ctrl (ctrl KEY=VALUE...),
# its frames built from the DBC and the bindings of this test's configuration $T/suspd.conf;
# returns once it is about to send (its "started=1" event). A python start takes about 10 s in
# a guest on a loaded host: a test's next wait (fs ok in 15 s, 8 s of played strokes, a ride of
# 3 s) must not include it.
feed_start()
{
	local n c i pid
	: >>"$T/ctrl"
	n=$(count_lines "$T/ctrl.events" '^started=')
	bg "$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" feed "$IFACE" "$T/ctrl"
	pid=${BG_PIDS[${#BG_PIDS[@]} - 1]}
	for ((i = 0; i < 1200; i++)); do
		c=$(count_lines "$T/ctrl.events" '^started=')
		[ "${c:-0}" -gt "${n:-0}" ] && return 0
		kill -0 "$pid" 2>/dev/null || fail "the feeder exited before it sent"
		sleep 0.05
	done
	fail "the feeder did not start within 60 s"
}

# ride_ready: a ride on the configuration $T/suspd.conf (conf_for_bus_test): candump of the
# strokes (0x100, 0x101) and suspd's frames into $T/dump.log, the feeder at 20 km/h, suspd
# started; returns once a status frame says OK or DEGRADED.
ride_ready()
{
	candump_start "$T/dump.log" 100:7FE,200:700
	ctrl stroke_f=20 stroke_r=8 speed=20
	feed_start
	daemon_start -c "$T/suspd.conf"
	wait_ready 30
	bus_wait 'name == "status" and fs in (1, 2)' 20 >/dev/null || fail "suspd never left the safe state"
}

# oom_walk LOG TOTAL OURS LIB: from the trace of a run of the allocation-failure seam (LOG,
# tests/integration/failalloc.c with SUSPD_FAILALLOC_TRACE) writes $T/walk.txt, the allocations
# to fail one at a time: about OURS of suspd's own allocations, evenly spread, and all of the
# last 10 of them (the start-up or swap after the DBC); about LIB of libconfig's; then TOTAL + 1
# (no failure: the run must be as usual). SUSPD_IT_OOM_STRIDE=1 walks every allocation (in the
# guest that takes long: about 2 s a run on a loaded host). Prints "N_OURS N_LIBCONFIG".
oom_walk()
{
	local n_lib n_ours so sl
	n_lib=$(awk '$1 == "alloc" && $4 == "libconfig"' "$1" | wc -l)
	n_ours=$(awk '$1 == "alloc" && $4 == "other"' "$1" | wc -l)
	so=${SUSPD_IT_OOM_STRIDE:-$(((n_ours + $3 - 1) / $3))}
	sl=${SUSPD_IT_OOM_STRIDE:-$(((n_lib + $4 - 1) / $4))}
	awk -v so="$so" -v sl="$sl" -v last="$((n_ours - 10))" '$1 != "alloc" { next }
		$4 == "other" && (o++ % so == 0 || o > last) { print $2; next }
		$4 == "libconfig" && l++ % sl == 0 { print $2 }' "$1" >"$T/walk.txt"
	echo $(($2 + 1)) >>"$T/walk.txt"
	echo "$n_ours $n_lib"
}

# ctrl KEY=VALUE...: changes the feeder's inputs (merged into $T/ctrl).
ctrl()
{
	local kv
	for kv in "$@"; do
		grep -v "^${kv%%=*}=" "$T/ctrl" >"$T/ctrl.new" 2>/dev/null
		echo "$kv" >>"$T/ctrl.new"
		mv "$T/ctrl.new" "$T/ctrl"
	done
}

# bus_wait EXPR SECS [AFTER]: waits for a frame of suspd in $T/dump.log satisfying EXPR (see
# canio.py); prints its candump time.
bus_wait()
{
	"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" wait "$T/dump.log" "$@"
}

# now_s: the time candump stamps frames with (seconds, wall clock).
now_s()
{
	date +%s.%N
}

# wait_frame REGEX [TIMEOUT_S]: waits for a frame "ID#HEX" of this interface in $T/dump.log
# matching REGEX (anchored after the interface name), e.g. '200#....181818'.
wait_frame()
{
	wait_for_file_line "$T/dump.log" " $IFACE $1" "${2:-5}"
}

# event_time KEY=VALUE [AFTER]: when the feeder applied that change (wall clock seconds); with
# AFTER, the first time after it (a value the test set before would be found at once, before the
# feeder had applied the new change).
event_time()
{
	local i
	for ((i = 0; i < 100; i++)); do
		awk -v kv="$1" -v after="${2:-0}" '$1 == kv && $2 > after { t = $2; if (after) exit }
			END { if (t) print t; else exit 1 }' "$T/ctrl.events" 2>/dev/null && return 0
		sleep 0.05
	done
	fail "the feeder never applied $1"
}

# frame_after REGEX TIME: candump time of the first frame of this interface matching REGEX
# after TIME (empty when none).
frame_after()
{
	awk -v id="$IFACE" -v re="^$1" -v after="$2" '$2 == id && $3 ~ re {
		t = substr($1, 2, length($1) - 2) + 0; if (t > after) { printf "%.6f\n", t; exit } }' \
		"$T/dump.log"
}

# wait_frame_after REGEX TIME TIMEOUT_S: waits for frame_after; prints its time. Streams the
# dump (tail -F) instead of rescanning it, from its first line: on a loaded host the wait may
# start seconds after TIME, and a window of the last lines would miss a frame that came at once.
wait_frame_after()
{
	local t
	t=$(timeout "$3" tail -n +1 -F "$T/dump.log" 2>/dev/null | awk -v id="$IFACE" \
		-v re="^$1" -v after="$2" '$2 == id && $3 ~ re {
		t = substr($1, 2, length($1) - 2) + 0; if (t > after) { printf "%.6f\n", t; exit } }')
	[ -n "$t" ] && echo "$t"
}

# select_mode N: one rider mode request for mode N (no more follow), then waits until suspd's
# status frame says mode N is selected.
select_mode()
{
	local t
	t=$(now_s)
	"$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" send "$IFACE" mode "$1" ||
		fail "cannot send the mode request"
	bus_wait "name == \"status\" and mode_sel == $1" 5 "$t" >/dev/null || fail "mode $1 not selected"
}

# mode_held_since N TIME SECS WHAT: after TIME (WHAT: a reload, a restart) a status frame comes,
# and SECS later still no status frame after TIME says a selected mode other than N.
mode_held_since()
{
	bus_wait 'name == "status"' 5 "$2" >/dev/null || fail "no status frame after $4"
	sleep "$3"
	if bus_wait "name == \"status\" and mode_sel != $1" 0.1 "$2" >/dev/null; then
		fail "the selected mode $1 did not survive $4"
	fi
}

# ms A B: (B - A) in whole milliseconds.
ms()
{
	echo "($2 - $1) * 1000 / 1" | bc
}

# bytes_prog COND: the awk program of bytes_after and wait_bytes_after.
bytes_prog()
{
	echo '
		function hex(s,   i, v) { v = 0; s = toupper(s)
			for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789ABCDEF", substr(s, i, 1)) - 1
			return v }
		function bit(v, k) { return int(v / 2 ^ k) % 2 }
		$2 == id { split($3, a, "#"); if (a[1] != want) next
			t = substr($1, 2, length($1) - 2) + 0; if (t <= after) next
			n = length(a[2]) / 2; for (i = 0; i < n; i++) b[i] = hex(substr(a[2], 2 * i + 1, 2))
			if ('"$1"') { printf "%.6f\n", t; exit } }'
}

# wait_bytes_after ID COND TIME TIMEOUT_S: waits (streaming) for a frame ID of this interface
# after TIME whose payload bytes b[0]..b[n-1] (numbers) satisfy the awk expression COND, e.g.
# wait_bytes_after 210 'and(b[3], 4)' ... ; prints its time. No python: cheap in the guest.
wait_bytes_after()
{
	local t
	t=$(timeout "$4" tail -n +1 -F "$T/dump.log" 2>/dev/null |
		awk -v id="$IFACE" -v want="$1" -v after="$3" "$(bytes_prog "$2")")
	[ -n "$t" ] && echo "$t"
}

# bytes_after ID COND TIME: as wait_bytes_after, in the dump as it is now (no wait, however
# long the dump takes to read: for "did the daemon send it by then"); returns 1 when none.
bytes_after()
{
	local t
	t=$(awk -v id="$IFACE" -v want="$1" -v after="$3" "$(bytes_prog "$2")" "$T/dump.log")
	[ -n "$t" ] && echo "$t"
}

# max_gap_ms ID A B: the largest gap (ms) between frames ID of this interface within [A, B].
max_gap_ms()
{
	awk -v id="$IFACE" -v want="$1" -v a="$2" -v b="$3" '$2 == id { split($3, f, "#")
		if (f[1] != want) next; t = substr($1, 2, length($1) - 2) + 0
		if (t < a || t > b) next; if (p && t - p > m) m = t - p; p = t }
		END { printf "%d\n", m * 1000 }' "$T/dump.log"
}

# stalled_ms ID A B PERIOD_MS: how long the frames ID of this interface stopped within [A, B]:
# the sum over their gaps longer than twice PERIOD_MS of what exceeds PERIOD_MS (a stall of the
# guest, or of that sender, as a sum; max_gap_ms gives only the largest).
stalled_ms()
{
	awk -v id="$IFACE" -v want="$1" -v a="$2" -v b="$3" -v per="$4" '$2 == id { split($3, f, "#")
		if (f[1] != want) next; t = substr($1, 2, length($1) - 2) + 0
		if (t < a || t > b) next; if (p && (t - p) * 1000 > 2 * per) s += (t - p) * 1000 - per
		p = t }
		END { printf "%d\n", s }' "$T/dump.log"
}

# check_ftt WHAT T TS FTT_MS SLACK_MS: the safe setting at TS for a fault at T must come
# within FTT + SLACK. A loaded host stalls the whole guest now and then: a stall shows as a gap
# in the daemon's 10 ms command stream, and its excess over the period is credited (reported).
check_ftt()
{
	local what=$1 t=$2 ts=$3 ftt=$4 slack=$5 d stall
	d=$(ms "$t" "$ts")
	stall=$(($(max_gap_ms 200 "$t" "$ts") - 10))
	[ "$stall" -lt 0 ] && stall=0
	echo "figure: $what: safe setting after $d ms (ftt $ftt ms; guest stall in between $stall ms)"
	[ "$d" -le $((ftt + slack + stall)) ] || fail "$what: safe after $d ms > $ftt + $slack (+ $stall)"
}
