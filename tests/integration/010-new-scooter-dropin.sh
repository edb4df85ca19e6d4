#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A different scooter as one drop-in (issue 14): the shipped configuration plus
# config/examples/new-scooter.conf in suspd.conf.d/ (masses, geometry, 90 mm of fork travel, a
# longer rear at leverage 2.5, firmer springs, 24-click dampers). suspd -n --print shows every
# derived value following, with its origin; the daemon runs with it on the bus and a fork stroke
# of 85 mm (beyond the shipped 70 mm and its 5 mm tolerance, inside the new 90 mm) is plausible:
# the fail-safe state reaches ok. After removing the drop-in and a SIGHUP the same stroke is out
# of the shipped range again: the state leaves ok. The shipped file alone names no interface:
# suspd refuses to start on it with one clear message, and a reload to files without one is
# refused while the running bus is kept.
. "$(dirname "$0")/lib.sh"

# The shipped file names no bus: no start without -i, a drop-in or the unit instance.
"$BIN/suspd" -c "$TOP/config/suspd.conf" >"$T/noif.out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "the shipped file without an interface: exit $rc, not 1"
grep -q "no CAN interface: set 'interface = \"can0\";' in a drop-in" "$T/noif.out" ||
	fail "no clear message for the missing interface: $(cat "$T/noif.out")"

vcan_up
conf_for_bus_test
mkdir -p "$T/suspd.conf.d"
cp "$TOP/config/examples/new-scooter.conf" "$T/suspd.conf.d/50-new-scooter.conf"
"$BIN/suspd" -n --print -c "$T/suspd.conf" >"$T/print.conf" 2>"$T/print.err" ||
	fail "suspd -n --print: $(cat "$T/print.err")"
want()
{
	grep -qF -- "$1" "$T/print.conf" || fail "--print lacks: $1"
}
want "$(printf '\t\tmax = 90.0;  # mm, derived from vehicle.front.travel_mm')"
want "$(printf '\t\tmax = 32.0;  # mm, derived from vehicle.rear.travel_mm')"
want "$(printf '\t\tmax = 24.0;  # clicks, derived from vehicle.front.damper.act_min')"
want "$(printf '\tfull_n = 1159.3636363636363;  # N, derived from vehicle.mass_kg')"
want "$(printf '\t\tsprung_mass_kg = 51.6;  # kg, derived from vehicle.mass_kg')"
want "$(printf '\t\twheel_rate_n_per_mm = 24.0;  # N/mm, derived from advisory.rear.spring')"
want "$(printf '\tmass_kg = 130.0;  # kg, %s:8' "$T/suspd.conf.d/50-new-scooter.conf")"
# The printed configuration is complete: it loads again on its own.
"$BIN/suspd" -n -c "$T/print.conf" >"$T/again.out" 2>&1 || fail "the printed file: $(cat "$T/again.out")"

candump_start "$T/dump.log" 210:7FF
ctrl stroke_f=85 stroke_r=8 speed=20 brake=0 mode=1
feed_start
daemon_start -c "$T/suspd.conf"
wait_ready
wait_frame '210#..[23]' 15 || fail "85 mm of fork stroke is not plausible with the new scooter's 90 mm"

rm "$T/suspd.conf.d/50-new-scooter.conf"
t=$(now_s)
kill -HUP "$DAEMON_PID"
wait_ready 20 2
wait_frame_after '210#..[^23]' "$t" 15 >/dev/null ||
	fail "85 mm of fork stroke still plausible after going back to the shipped 70 mm"
# Files that name no interface (the daemon was started without -i): the reload is refused.
sed -i '/^interface = /d' "$T/suspd.conf"
kill -HUP "$DAEMON_PID"
wait_ready 20 3
grep -q "reload refused: .*no CAN interface" "$T/daemon.log" || fail "a reload without an interface was not refused"
# a status frame is due every 100 ms; 10 s, since timeout(1) counts a stall of the guest
wait_frame_after '210#' "$(now_s)" 10 >/dev/null || fail "no status frame after the refused reload"
daemon_stop TERM
rc=$?
[ "$rc" -eq 0 ] || fail "exit status $rc after SIGTERM"
echo "ok: $TEST_NAME"
