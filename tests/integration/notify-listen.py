#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# notify-listen SOCKET LOG: a NOTIFY_SOCKET that a test owns. Binds a unix datagram socket at
# SOCKET and appends every message to LOG, one assignment per line, each datagram's lines
# prefixed with a sequence number ("17 READY=1"). Runs until killed.
import os
import socket
import sys

path, log = sys.argv[1], sys.argv[2]
try:
    os.unlink(path)
except FileNotFoundError:
    pass
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(path)
seq = 0
with open(log, "a", buffering=1) as out:
    out.write("0 LISTENING=1\n")
    while True:
        data = s.recv(65536)
        seq += 1
        for line in data.decode("utf-8", "replace").splitlines():
            out.write(f"{seq} {line}\n")
