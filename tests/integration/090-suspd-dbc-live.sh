#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# suspd-dbc decode FILE -i IFACE on a real (FD-MTU) vcan bus: frames made by 'suspd-dbc encode'
# and sent with cansend (classic and FD, 11- and 29-bit ids) come out as JSON lines with the
# right id, ext flag, message and values; SIGINT and SIGTERM end it with status 0. With
# --format text, --message and --filter the live decoder keeps only what they let through and
# writes readable lines with value names and units (issue 18).
. "$(dirname "$0")/lib.sh"

command -v cansend >/dev/null 2>&1 || skip "no cansend (can-utils)"
vcan_up --fd

cat >"$T/live.dbc" <<'EOF'
VERSION ""

BU_: ECU

BO_ 291 Std: 8 ECU
 SG_ Speed : 0|16@1+ (0.01,0) [0|655.35] "km/h" Vector__XXX
 SG_ Temp : 23|8@0- (0.5,-10) [-74|53.5] "C" Vector__XXX

BO_ 2566844672 Ext: 8 ECU
 SG_ Count : 0|4@1+ (1,0) [0|15] "" Vector__XXX
 SG_ Level : 8|32@1- (0.001,0) [0|0] "" Vector__XXX

BO_ 1110 FdStd: 16 ECU
 SG_ Small : 0|8@1+ (1,0) [0|0] "" Vector__XXX
 SG_ Wide : 64|64@1+ (1,0) [0|0] "" Vector__XXX

BO_ 2147485000 FdExt: 64 ECU
 SG_ First : 7|12@0+ (1,0) [0|0] "" Vector__XXX
 SG_ Last : 504|8@1+ (1,0) [0|0] "" Vector__XXX

BO_ 7 Probe: 1 ECU
 SG_ P : 0|8@1+ (1,0) [0|0] "" Vector__XXX
EOF

# enc MESSAGE SIG=VAL...: the cansend form of the frame suspd-dbc encode makes.
enc()
{
	local line
	line=$("$BIN/suspd-dbc" encode "$T/live.dbc" "$@") || fail "encode $*: $line"
	echo "${line##* }"
}

# start_decoder [OPTIONS...]: a live decoder writing to $T/out.N; sets DEC_PID and DEC_OUT once
# it receives (the options must let the Probe message through).
n_dec=0
start_decoder()
{
	n_dec=$((n_dec + 1))
	DEC_OUT="$T/out.$n_dec"
	: >"$DEC_OUT"
	bg "$BIN/suspd-dbc" decode "$@" "$T/live.dbc" -i "$IFACE" >"$DEC_OUT" 2>"$T/err.$n_dec"
	DEC_PID=${BG_PIDS[${#BG_PIDS[@]} - 1]}
	# The socket is bound once a probe frame comes out.
	local probe i
	probe=$(enc Probe P=1)
	for ((i = 0; i < 100; i++)); do
		kill -0 "$DEC_PID" 2>/dev/null || fail "decoder exited: $(cat "$T/err.$n_dec")"
		cansend "$IFACE" "$probe" || fail "cansend $probe"
		grep -q 'Probe' "$DEC_OUT" && return 0
		sleep 0.1
	done
	fail "the live decoder printed nothing for 10 s: $(cat "$T/err.$n_dec")"
}

# stop_decoder SIGNAL: the decoder ends with status 0 within 5 s.
stop_decoder()
{
	local sig=$1 i rc
	kill -"$sig" "$DEC_PID" || fail "kill -$sig"
	for ((i = 0; i < 50; i++)); do
		kill -0 "$DEC_PID" 2>/dev/null || break
		sleep 0.1
	done
	kill -0 "$DEC_PID" 2>/dev/null && fail "decoder still running 5 s after SIG$sig"
	wait "$DEC_PID"
	rc=$?
	[ "$rc" -eq 0 ] || fail "decoder exit status $rc after SIG$sig, expected 0: $(cat "$T/err.$n_dec")"
}

# wait_lines FILE N: waits up to 5 s for N non-probe lines.
wait_lines()
{
	local i
	for ((i = 0; i < 50; i++)); do
		[ "$(grep -vc 'Probe' "$1")" -ge "$2" ] && return 0
		sleep 0.1
	done
	fail "expected $2 decoded lines, got: $(cat "$1")"
}

start_decoder
frames=(
	"$(enc Std Speed=123.45 Temp=-3.5)"
	"$(enc Ext Count=9 Level=-1234.567)"
	"$(enc FdStd Small=77 Wide=123456789012)"
	"$(enc FdExt First=4095 Last=200)"
)
case ${frames[2]} in *"##"*) ;; *) fail "FdStd not encoded as an FD frame: ${frames[2]}" ;; esac
for f in "${frames[@]}"; do
	cansend "$IFACE" "$f" || fail "cansend $f"
done
wait_lines "$DEC_OUT" 4
stop_decoder INT

"$PY" - "$DEC_OUT" <<'EOF' || fail "wrong decode: $(cat "$DEC_OUT")"
import json, sys

want = [
    (291, False, "Std", {"Speed": 123.45, "Temp": -3.5}),
    (0x18FEF100, True, "Ext", {"Count": 9, "Level": -1234.567}),
    (1110, False, "FdStd", {"Small": 77, "Wide": 123456789012}),
    (0x548, True, "FdExt", {"First": 4095, "Last": 200}),
]
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
got = [l for l in lines if l["msg"] != "Probe"]
if len(got) != len(want):
    sys.exit(f"{len(got)} lines, expected {len(want)}")
for g, (i, ext, msg, sigs) in zip(got, want):
    if list(g)[:4] != ["t", "id", "ext", "msg"]:
        sys.exit(f"keys {list(g)}")
    if g["id"] != i or g["ext"] is not ext or g["msg"] != msg:
        sys.exit(f"header of {g}, expected id {i} ext {ext} msg {msg}")
    if not isinstance(g["t"], float) or g["t"] < 1e9:
        sys.exit(f"timestamp of {g}")
    if set(g["signals"]) != set(sigs):
        sys.exit(f"signals of {g}, expected {sigs}")
    for k, v in sigs.items():
        if abs(g["signals"][k] - v) > 1e-9 * max(1, abs(v)):
            sys.exit(f"{msg}.{k} = {g['signals'][k]}, expected {v}")
EOF

# SIGTERM ends it as cleanly, and a frame of an unknown id on the way changes nothing.
start_decoder
cansend "$IFACE" "7FF#00" || fail "cansend 7FF#00"
cansend "$IFACE" "$(enc Std Speed=1 Temp=0)" || fail "cansend Std"
wait_lines "$DEC_OUT" 2
stop_decoder TERM
grep -q '"msg": "Std", "signals": {"Speed": 1, "Temp": 0}' "$DEC_OUT" ||
	fail "second decoder: $(cat "$DEC_OUT")"
# Text lines of the frames that a filter lets through and that are of a message named: Std
# passes both; Ext is named but its id (0x18FEF100 & 0x7FF) passes no filter; FdStd passes
# neither; FdExt is not named. The Std frame is sent last, so when it is out the rest was
# dropped.
start_decoder --format text --message Std --message Probe --message Ext --filter 123:7FF \
	--filter 007:7FF
for f in "${frames[1]}" "${frames[2]}" "${frames[3]}" "${frames[0]}"; do
	cansend "$IFACE" "$f" || fail "cansend $f"
done
wait_lines "$DEC_OUT" 1
stop_decoder INT
got=$(grep -v Probe "$DEC_OUT")
want="$IFACE 123 [8] Std: Speed=123.45 km/h, Temp=-3.5 C"
[ "$(grep -c . <<<"$got")" -eq 1 ] && [[ $got == "("*") $want" ]] ||
	fail "text decode with filters: '$got', expected one line '(TIME) $want'"
echo "ok: $TEST_NAME"
