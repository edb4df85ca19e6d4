#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The fault memory's two events of the shell, read over the bus with suspctl dtc: a SIGHUP
# reload refused with errors -> C1400-55 failed, and passed by the next good reload; a corrupt
# state file at start-up -> C1401-46 in the new memory (the corrupt file's DTCs are lost, and
# the record says so), failed until the next start with a good file. A state file of the
# previous format (version 1, tests/data/statefile-v1.bin) loads: odometer and start count.
. "$(dirname "$0")/lib.sh"

vcan_up
conf_for_bus_test
cp "$T/suspd.conf" "$T/good.conf" # suspctl's, also while the daemon's is broken
ctrl stroke_f=20 stroke_r=8 speed=0
feed_start
mkdir -p "$T/state"
cp "$TOP/tests/data/statefile-v1.bin" "$T/state/suspd.state"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "state loaded: odometer 12346 m, 7 mode switches, start 4" "$T/daemon.log" ||
	fail "the version 1 state file did not load: $(grep state "$T/daemon.log")"

# (10 s for each answer, as dtc-lib.sh: one that comes in milliseconds, in a guest that stalls)
dtc()
{
	"$BIN/suspctl" dtc "$@" -i "$IFACE" -c "$T/good.conf" --timeout-ms 10000
}

# status_is CODE VALUE: the status byte of CODE in `dtc show --json`
status_is()
{
	local st
	dtc show "$1" --json >"$T/show.json" || fail "dtc show $1 failed"
	st=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' "$T/show.json")
	echo "figure: $1 status $(printf 0x%02X "$st")"
	[ "$st" -eq $(($2)) ] || fail "$1: status $st, not $2: $(cat "$T/show.json")"
}

status_is C1401-46 0x00 # the version 1 file was good: tested, passed
status_is C1400-55 0x50 # no reload yet: not completed since clear, nor this cycle

echo 'bogus_key = 1;' >>"$T/suspd.conf"
kill -HUP "$DAEMON_PID"
wait_ready 10 2
grep -q "reload refused" "$T/daemon.log" || fail "the bad reload was not refused"
status_is C1400-55 0x27 # TF | TFTOC | PDTC | TFSLC
cp "$T/good.conf" "$T/suspd.conf"
kill -HUP "$DAEMON_PID"
wait_ready 10 3
status_is C1400-55 0x26 # passed: TF cleared
daemon_stop TERM || fail "exit status $? after SIGTERM"

# A corrupt state file: the new memory records it.
flip_byte "$T/state/suspd.state" 20
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
grep -q "is corrupt; fresh start" "$T/daemon.log" || fail "corruption not reported"
status_is C1401-46 0x27
dtc read --mask 0x20 >"$T/read.txt" || fail "dtc read failed"
grep -q "^C1400-55" "$T/read.txt" && fail "the corrupt file's DTCs should be gone: $(cat "$T/read.txt")"
daemon_stop TERM || fail "exit status $? after SIGTERM"
# The next start (cycle 2 of the new memory) reads a good file: passed, and confirmed, since it
# was still failed when cycle 1 ended.
: >"$T/notify.log"
daemon_start -c "$T/suspd.conf"
wait_ready
status_is C1401-46 0x2C # PDTC | CDTC | TFSLC: failed when its cycle ended, passed now
daemon_stop TERM || fail "exit status $? after SIGTERM"
echo "ok: $TEST_NAME"
