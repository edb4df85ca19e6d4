# SPDX-License-Identifier: MIT
# Shared library of the integration tests (sourced). Each test gets its own interface name, its
# own temporary directory and its own NOTIFY_SOCKET listener; a trap removes all of them.
# Tests run on a real vcan bus: natively or inside User-Mode Linux (see run-integration).
#
# Variables for tests: $TOP (repo root), $B (build dir), $BIN, $T (temp dir), $IFACE.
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

# notify_start: starts a NOTIFY_SOCKET listener; messages land in $T/notify.log.
notify_start()
{
	export NOTIFY_SOCKET="$T/notify.sock"
	: >"$T/notify.log"
	"$PY" "$TOP/tests/integration/notify-listen.py" "$NOTIFY_SOCKET" "$T/notify.log" &
	NOTIFY_PID=$!
	wait_for_file_line "$T/notify.log" '^0 LISTENING=1$' 10 || fail "notify listener did not start"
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

# daemon_start ARGS...: starts suspd with ARGS (and $SUSPD_WRAP, e.g. valgrind), logging to
# $T/daemon.log, with this test's notify socket.
daemon_start()
{
	[ -n "${NOTIFY_SOCKET:-}" ] || notify_start
	# shellcheck disable=SC2086
	${SUSPD_WRAP_CMD:-} "$BIN/suspd" "$@" >>"$T/daemon.log" 2>&1 &
	DAEMON_PID=$!
}

# wait_ready [TIMEOUT_S]: waits for READY=1 on the notify socket (never a sleep).
wait_ready()
{
	local timeout=${1:-20}
	wait_for_file_line "$T/notify.log" ' READY=1$' "$timeout" && return 0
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

# candump_start FILE [ARGS...]: records this interface's traffic as candump -L into FILE.
candump_start()
{
	local file=$1
	shift
	candump -L "$@" "$IFACE" >"$file" 2>/dev/null &
	BG_PIDS+=($!)
	# candump binds before its first read; a short settle avoids losing the first frames.
	sleep 0.2
}

# conf_for_test: writes $T/suspd.conf from the shipped configuration for $IFACE, with the DBC
# line rewritten to an absolute path (as the install script does) and the state in $T/state.
conf_for_test()
{
	mkdir -p "$T/state"
	sed -e "s/^interface = .*/interface = \"$IFACE\";/" \
		-e "s|^dbc = .*|dbc = \"$TOP/dbc/suspension.dbc\";|" \
		-e "s|^state_dir = .*|state_dir = \"$T/state\";|" \
		"$TOP/config/suspd.conf" >"$T/suspd.conf"
}
