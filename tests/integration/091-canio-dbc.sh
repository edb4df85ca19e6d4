#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# canio.py, the other tests' bus helper, reads the DBC itself: random values of every message
# of dbc/suspension.dbc (each page of a multiplexed one) encoded by canio.py and by
# 'suspd-dbc encode' (the daemon's DBC engine) give the same id and bytes, and canio.py reads
# the values back from suspd-dbc's bytes. No bus needed.
. "$(dirname "$0")/lib.sh"

conf_for_test
out=$("$PY" "$TOP/tests/integration/canio.py" --conf "$T/suspd.conf" check-dbc "$BIN/suspd-dbc" 2>&1) ||
	fail "canio.py and suspd-dbc disagree: $out"
echo "figure: $out"
echo "ok: $TEST_NAME"
