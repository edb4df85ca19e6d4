#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# dtc_tester.py IFACE SECONDS [RATE_HZ]: a workshop tester reading suspd's fault memory in a
# loop during a benchmark run (tests/bench/latency.sh): SERVICE_REQ (0x170) at RATE_HZ (default
# 50), in turn "count DTCs by mask 0xFF" (16), "the first DTC by mask" (17) and "record page
# k of C1100-87" (18, pages 0..4), each with a new sequence number; counts the SERVICE_RESP
# (0x230) answers. The layout is dbc/suspension.dbc's (docs/dtc.md); raw bytes, so that the
# tester costs the guest little. Prints "dtc tester: N requests, M answers" on stderr.
import socket
import struct
import sys
import time

REQ, RESP = 0x170, 0x230
FMT = "=IB3x8s"


def main():
    iface, seconds = sys.argv[1], float(sys.argv[2])
    rate = float(sys.argv[3]) if len(sys.argv) > 3 else 50.0
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER, struct.pack("=II", RESP, 0x7FF))
    s.bind((iface,))
    s.setblocking(False)
    sent = answers = seq = 0
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        seq = (seq + 1) & 0xFF
        k = sent % 7
        if k == 0:
            data = bytes([16, 0, seq, 0xFF, 0, 0, 0, 0])
        elif k == 1:
            data = bytes([17, 0, seq, 0xFF, 0, 0, 0, 0])
        else:  # record page k - 2 of 0x510087, little-endian in bytes 5..7
            data = bytes([18, 0, seq, 0, k - 2, 0x87, 0x00, 0x51])
        try:
            s.send(struct.pack(FMT, REQ, 8, data))
            sent += 1
        except OSError:
            pass
        nxt = t0 + sent / rate
        while True:
            try:
                s.recv(16)
                answers += 1
            except BlockingIOError:
                break
        d = nxt - time.monotonic()
        if d > 0:
            time.sleep(d)
    print(f"dtc tester: {sent} requests, {answers} answers", file=sys.stderr)


if __name__ == "__main__":
    main()
