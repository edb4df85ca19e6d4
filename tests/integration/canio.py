#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# canio: the integration tests' bus helper for the project's matrix (dbc/suspension.dbc).
#   canio.py feed IFACE CTRL       send every input of the scooter periodically (raw CAN socket,
#                                  E2E counter and CRC as suspd expects); CTRL is a key=value
#                                  file re-read every 20 ms (keys below), so a test steers the
#                                  ride while it runs. Runs until killed.
#   canio.py decode DUMP           print each frame of a candump -L file that suspd sends,
#                                  decoded: "TIME NAME key=value ..."
#   canio.py wait DUMP EXPR SECS [AFTER]
#                                  wait until a decoded frame (sent after time AFTER, if given)
#                                  satisfies the python expression EXPR over its fields
#                                  (name, t, and each field); print its time; exit 1 on timeout.
#   canio.py send IFACE KIND ...   one frame: "stroke_f MM [counter]" or "mode N [counter]"
# The feeder appends "KEY=VALUE TIME" to CTRL.events (wall clock, as candump stamps) whenever it
# applies a change, so a test can measure from the first frame sent with it.
# CTRL keys: stroke_f, stroke_r (mm), speed (km/h), brake (0/1), mode (0..15), rate (Hz of the
# stroke/accel frames), decel (m/s^2: the speed sent falls at this rate from the moment it is set,
# down to 0; 0 returns to "speed"), stop_stroke (1: no stroke frames), bad_crc (1: stroke frames with a
# wrong CRC), freeze_counter (1: stroke counters stop), stop_all (1: send nothing).
import math
import os
import socket
import struct
import sys
import time

CAN_EFF_FLAG = 0x80000000


def crc8_update(crc, data):
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def e2e_protect(data_id, payload, counter):
    """Profile 1, id mode both, CRC in byte 0, counter in the low nibble of byte 1."""
    payload[1] = (payload[1] & 0xF0) | (counter & 0x0F)
    crc = crc8_update(0, [data_id & 0xFF, data_id >> 8])
    crc = crc8_update(crc, payload[1:])
    payload[0] = crc
    return payload


def stroke_f(mm, counter, bad_crc=False, invalid=False):
    raw = max(0, min(65535, int(round(mm / 0.01))))
    p = bytearray([0, 0x10 if invalid else 0, raw & 0xFF, raw >> 8])
    e2e_protect(0x0100, p, counter)
    if bad_crc:
        p[0] ^= 0x5A
    return 0x100, bytes(p)


def stroke_r(mm, counter, bad_crc=False, invalid=False):
    raw = max(0, min(65535, int(round(mm / 0.01))))
    p = bytearray([0, 0x10 if invalid else 0, raw >> 8, raw & 0xFF])  # Motorola
    e2e_protect(0x0101, p, counter)
    if bad_crc:
        p[0] ^= 0x5A
    return 0x101, bytes(p)


def speed(kph, counter):
    raw = max(0, min(65535, int(round(kph / 0.01))))
    p = bytearray([0, 0, raw & 0xFF, raw >> 8])
    e2e_protect(0x0120, p, counter)
    return 0x120, bytes(p)


def brake(on):
    return 0x121, bytes([1 if on else 0, 0, 0])


def accel(front, rear):
    f = int(round(front / 0.001)) & 0xFFFF
    r = int(round(rear / 0.001)) & 0xFFFF
    return 0x130, struct.pack(">HH", f, r)


def temps(tf, tr):
    return 0x140, bytes([int(tf + 40), int(tr + 40)])


def damper_status(comp_f, comp_r):
    cf, cr = int(round(comp_f / 0.5)), int(round(comp_r / 0.5))
    return 0x150, bytes([cf, cf, cr, cr, 0, 0, 0, 0])


def mode_req(mode, counter):
    return 0x160, bytes([mode & 0x0F, counter & 0x0F])


def open_sock(iface):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((iface,))
    return s


SEND_FAILED = [False]


def send(s, frame):
    can_id, data = frame
    try:
        s.send(struct.pack("=IB3x8s", can_id, len(data), data.ljust(8, b"\0")))
    except OSError:
        SEND_FAILED[0] = True  # interface down, gone or queue full: the test decides


def read_ctrl(path, ctrl):
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if "=" in line:
                    k, v = line.split("=", 1)
                    ctrl[k.strip()] = float(v)
    except FileNotFoundError:
        pass


def feed(iface, ctrl_path):
    s = open_sock(iface)
    ctrl = {"stroke_f": 20.0, "stroke_r": 8.0, "speed": 20.0, "brake": 0, "mode": 15,
            "rate": 25, "decel": 0, "stop_stroke": 0, "bad_crc": 0, "freeze_counter": 0, "stop_all": 0}
    read_ctrl(ctrl_path, ctrl)
    cnt = {"f": 0, "r": 0, "v": 0, "m": 0}
    t0 = time.monotonic()
    n = 0
    next_ctrl = 0.0
    events = open(ctrl_path + ".events", "a", buffering=1)
    decel_t0 = None
    while True:
        now = time.monotonic()
        if now >= next_ctrl:
            old = dict(ctrl)
            read_ctrl(ctrl_path, ctrl)
            for k, v in ctrl.items():
                if old.get(k) != v:
                    events.write(f"{k}={v:g} {time.time():.6f}\n")
            next_ctrl = now + 0.02
            if ctrl["decel"] > 0 and decel_t0 is None:
                decel_t0 = now
            elif ctrl["decel"] <= 0:
                decel_t0 = None
        period = 1.0 / ctrl["rate"]
        t = now - t0
        if not ctrl["stop_all"]:
            # A small oscillation keeps the stuck-at detection quiet.
            wob = 0.3 * math.sin(2 * math.pi * 1.5 * t)
            if not ctrl["stop_stroke"]:
                bad = bool(ctrl["bad_crc"])
                send(s, stroke_f(ctrl["stroke_f"] + wob, cnt["f"], bad))
                send(s, stroke_r(ctrl["stroke_r"] + wob / 2, cnt["r"], bad))
                if not ctrl["freeze_counter"]:
                    cnt["f"] = (cnt["f"] + 1) % 15
                    cnt["r"] = (cnt["r"] + 1) % 15
            send(s, accel(0.2 * math.sin(2 * math.pi * 2 * t), 0.2 * math.cos(2 * math.pi * 2 * t)))
            if n % 2 == 0:
                v = ctrl["speed"]
                if decel_t0 is not None:
                    v = max(0.0, v - ctrl["decel"] * 3.6 * (now - decel_t0))
                send(s, speed(v, cnt["v"]))
                cnt["v"] = (cnt["v"] + 1) % 15
                send(s, brake(ctrl["brake"]))
                send(s, damper_status(10, 10))
            if n % 3 == 0:
                send(s, mode_req(int(ctrl["mode"]), cnt["m"]))
                cnt["m"] = (cnt["m"] + 1) % 15
            if n % 25 == 0:
                send(s, temps(30, 30))
        n += 1
        if SEND_FAILED[0] and n % 25 == 0:
            try:
                s2 = open_sock(iface)  # a re-created interface has a new index: rebind
                s.close()
                s = s2
                SEND_FAILED[0] = False
            except OSError:
                pass
        delay = t0 + n * period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        elif delay < -0.5:
            t0 = time.monotonic() - n * period  # fell far behind: do not burst


def be(data, start, nbytes):
    v = 0
    for i in range(nbytes):
        v = v << 8 | data[start + i]
    return v


def decode_line(line):
    # "(1712345678.123456) vcan0 200#0011223344556677"
    parts = line.split()
    if len(parts) < 3 or "#" not in parts[2]:
        return None
    t = float(parts[0].strip("()"))
    ident, payload = parts[2].split("#", 1)
    if payload.startswith("R") or payload.startswith("#"):
        return None
    can_id = int(ident, 16)
    data = bytes.fromhex(payload)
    f = {"t": t, "id": can_id}
    if can_id == 0x200 and len(data) == 8:
        f.update(name="cmd", crc=data[0], counter=data[1] & 0x0F, mode=data[1] >> 4,
                 f_comp_ls=data[2] * 0.5, f_comp_hs=data[3] * 0.5, f_reb=data[4] * 0.5,
                 r_comp_ls=data[5] * 0.5, r_comp_hs=data[6] * 0.5, r_reb=data[7] * 0.5)
        crc = crc8_update(0, [0x00, 0x02])
        crc = crc8_update(crc, data[1:])
        f["crc_ok"] = crc == data[0]
    elif can_id == 0x210 and len(data) == 8:
        f.update(name="status", mode=data[0] >> 4, mode_sel=data[0] & 0x0F,
                 fs=data[1] >> 5, road=data[1] & 0x0F, reason=be(data, 2, 2),
                 fault=be(data, 4, 3), alive=data[7])
    elif can_id == 0x211 and len(data) == 8:
        v = int.from_bytes(data, "little")
        f.update(name="counters", rx_frames=v & 0xFFFF, rx_drops=(v >> 16) & 0xFFF,
                 tx_drops=(v >> 28) & 0xFFF, rx_ignored=(v >> 40) & 0xFFF,
                 mode_switches=(v >> 52) & 0xFFF)
    elif can_id == 0x220:
        f.update(name="advice", page=data[0] & 0x0F)
    elif can_id == 0x230:
        f.update(name="service", code=data[0], seq=data[1])
    else:
        f.update(name="other")
    return f


def frames(path):
    with open(path) as fh:
        for line in fh:
            d = decode_line(line)
            if d:
                yield d


def main():
    cmd = sys.argv[1]
    if cmd == "feed":
        feed(sys.argv[2], sys.argv[3])
    elif cmd == "decode":
        for f in frames(sys.argv[2]):
            if f["name"] != "other":
                print(" ".join(f"{k}={v}" for k, v in f.items()))
    elif cmd == "wait":
        path, expr, secs = sys.argv[2], sys.argv[3], float(sys.argv[4])
        after = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
        code = compile(expr, "<expr>", "eval")
        deadline = time.monotonic() + secs
        with open(path) as fh:
            # Only the tail can hold frames after AFTER: skip the bulk of a long dump.
            fh.seek(0, os.SEEK_END)
            fh.seek(max(0, fh.tell() - 64 * 1024) if after else 0)
            if fh.tell():
                fh.readline()
            buf = ""
            while True:
                chunk = fh.read()
                buf += chunk
                lines = buf.split("\n")
                buf = lines.pop()
                for line in lines:
                    f = decode_line(line)
                    if not f or f["t"] <= after or f["name"] == "other":
                        continue
                    try:
                        ok = eval(code, {"math": math}, dict(f))
                    except NameError:
                        ok = False
                    if ok:
                        print(f"{f['t']:.6f}")
                        return 0
                if time.monotonic() > deadline:
                    return 1
                if not chunk:
                    time.sleep(0.05)
    elif cmd == "send":
        s = open_sock(sys.argv[2])
        kind, args = sys.argv[3], sys.argv[4:]
        if kind == "stroke_f":
            send(s, stroke_f(float(args[0]), int(args[1]) if len(args) > 1 else 0))
        elif kind == "mode":
            send(s, mode_req(int(args[0]), int(args[1]) if len(args) > 1 else 0))
    return 0


if __name__ == "__main__":
    sys.exit(main() or 0)
