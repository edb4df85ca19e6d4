#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A missing interface gives exit status 1 and one clear message; a bad option gives 2.
. "$(dirname "$0")/lib.sh"

conf_for_test
"$BIN/suspd" -c "$T/suspd.conf" -i nosuchcan0 >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "exit status $rc for a missing interface, expected 1"
grep -q "CAN interface 'nosuchcan0' does not exist" "$T/out" || fail "unclear message: $(cat "$T/out")"
[ "$(wc -l <"$T/out")" -eq 1 ] || fail "expected one line, got: $(cat "$T/out")"

"$BIN/suspd" -c "$T/suspd.conf" -i "much-too-long-interface-name" >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "exit status $rc for an invalid interface name, expected 2"

"$BIN/suspd" -q >"$T/out" 2>&1
rc=$?
[ "$rc" -eq 2 ] || fail "exit status $rc for a bad option, expected 2"
echo "ok: $TEST_NAME"
