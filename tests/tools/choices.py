#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# choices.py LIST.json EXPECTED.jsonl ACTUAL.jsonl: checks 'suspd-dbc decode --choices'
# (ACTUAL) against the reference decode (EXPECTED, cantools 42.0.3 with decode_choices off, as
# tests/data/dbc-corpus/dbc-expected/README.md describes). The reference is turned into the
# decode with names the way cantools' decode_choices does it: the value of a signal that has a
# value table is looked up by its raw value, (value - offset) / factor, and written as the
# name when the table has that raw value. LIST.json ('suspd-dbc list --json' of the DBC)
# supplies the tables, factors and offsets. Lines must match one for one: errors with errors,
# the same message, the same signals, each name equal or each number within the corpus
# test's tolerance (1e-9 relative or absolute). Prints the first mismatch; exit 1 on one.
import json
import math
import sys


def num_eq(a, b):
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return abs(a - b) <= max(1e-9 * max(abs(a), abs(b)), 1e-9)


def main():
    db = json.load(open(sys.argv[1], encoding="utf-8"))
    sigs = {}
    for m in db["messages"]:
        for s in m["signals"]:
            sigs[(m["name"], s["name"])] = s
    exp = [json.loads(l) for l in open(sys.argv[2], encoding="utf-8") if l.strip()]
    act = [json.loads(l) for l in open(sys.argv[3], encoding="utf-8") if l.strip()]
    if len(exp) != len(act):
        print(f"{len(act)} lines, {len(exp)} expected")
        return 1
    names = 0
    for k, (e, a) in enumerate(zip(exp, act), 1):
        if "error" in e:
            if "error" not in a and a.get("msg") is not None:
                print(f"line {k}: decoded, the reference has the error {e['error']!r}")
                return 1
            continue
        if "error" in a or a["msg"] != e["msg"]:
            print(f"line {k}: {a.get('error') or a['msg']!r}, expected {e['msg']!r}")
            return 1
        if set(a["signals"]) != set(e["signals"]):
            print(f"line {k}: signals {sorted(a['signals'])}, expected {sorted(e['signals'])}")
            return 1
        for name, v in e["signals"].items():
            s = sigs[(e["msg"], name)]
            want = v
            if s["values"] and s["type"] == "int" and not isinstance(v, str):
                raw = (v - s["offset"]) / s["factor"] if s["factor"] else 0
                r = round(raw)
                if math.isfinite(raw) and abs(raw - r) < 1e-6 and str(r) in s["values"]:
                    want = s["values"][str(r)]
                    names += 1
            got = a["signals"][name]
            if isinstance(want, str) != isinstance(got, str) or not num_eq(want, got):
                print(f"line {k}: {e['msg']}.{name} = {got!r}, expected {want!r}")
                return 1
    return 0


sys.exit(main())
