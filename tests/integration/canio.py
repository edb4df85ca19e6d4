#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# canio: the integration tests' bus helper. Every frame it builds or reads comes from the
# DBC and the suspd configuration, read once at start: the configuration (--conf FILE, default
# the shipped config/suspd.conf) names the DBC, the signal of each input and output role and
# the E2E protection (data id, id mode, CRC and counter signals); the DBC gives each message's
# id and length and each signal's bits, byte order, sign, factor and offset. A change of ids or
# layout in the DBC (or of the bindings in the configuration) needs no edit here.
#   canio.py [--conf FILE] feed IFACE CTRL
#                                  send every input of the scooter periodically (raw CAN socket,
#                                  E2E counter and CRC as suspd expects); CTRL is a key=value
#                                  file re-read every 20 ms (keys below), so a test steers the
#                                  ride while it runs. Runs until killed.
#   canio.py [--conf FILE] decode DUMP
#                                  print each frame of a candump -L file that suspd sends,
#                                  decoded: "t=TIME id=ID name=NAME key=value ..."
#   canio.py [--conf FILE] wait DUMP EXPR SECS [AFTER]
#                                  wait until a decoded frame (sent after time AFTER, if given)
#                                  satisfies the python expression EXPR over its fields
#                                  (name, t, and each field); print its time; exit 1 on timeout.
#   canio.py [--conf FILE] send IFACE KIND ...
#                                  one frame: "stroke_f MM [counter]" or "mode N"
#   canio.py [--conf FILE] xcheck-due DUMP STATUS_DUMP LO HI WIN_MS BLOCK_MS THR_MM
#                                  when the speed cross-check's fault was due at the latest by
#                                  the inputs in DUMP (see xcheck_due); exit 1 if not by HI
#   canio.py [--conf FILE] check-dbc SUSPD_DBC
#                                  random values of every message of the DBC encoded by this
#                                  file and by SUSPD_DBC encode must give the same bytes, and
#                                  read back here the same values (exit 1 otherwise)
# The feeder appends "KEY=VALUE TIME" to CTRL.events (wall clock, as candump stamps) whenever it
# applies a change, so a test can measure from the first frame sent with it; "started=1 TIME"
# once its sockets are bound, before its first frame.
# CTRL keys: stroke_f, stroke_r (mm), speed (km/h), brake (0/1), mode (0..15), rate (Hz of the
# stroke/accel frames), decel (m/s^2: the speed sent falls at this rate from the moment it is set,
# down to 0; 0 returns to "speed"), stop_stroke (1: no stroke frames), bad_crc (1: stroke frames with a
# wrong CRC), freeze_counter (1: stroke counters stop), stop_all (1: send nothing), wobble (0: the
# strokes without their small oscillation, frozen: stuck while moving), and those in feed() below.
# Signals of a message that no role binds are sent as raw 0.
import bisect
import json
import math
import os
import re
import socket
import struct
import sys
import time

TOP = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CAN_EFF_FLAG = 0x80000000
CAN_ERR_FLAG = 0x20000000

# ---- the configuration: the subset of libconfig that suspd.conf uses ------------------------

_CONF_TOKEN = re.compile(
    r"""\s+|\#[^\n]*|//[^\n]*|/\*.*?\*/
    |(?P<str>"(?:[^"\\]|\\.)*")
    |(?P<num>[-+]?(?:0[xX][0-9a-fA-F]+|(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)L{0,2})
    |(?P<name>[A-Za-z*][-A-Za-z0-9_*]*)
    |(?P<punct>[=:;,{}()\[\]])""",
    re.S | re.X,
)


def _conf_tokens(text):
    pos = 0
    while pos < len(text):
        m = _CONF_TOKEN.match(text, pos)
        if not m:
            raise ValueError(f"configuration: cannot read at offset {pos}: {text[pos:pos + 20]!r}")
        pos = m.end()
        kind = m.lastgroup
        if kind:
            yield kind, m.group(kind)


def _conf_scalar(kind, tok):
    if kind == "str":
        return bytes(tok[1:-1], "utf-8").decode("unicode_escape")
    if kind == "num":
        tok = tok.rstrip("L")
        if re.match(r"^[-+]?0[xX]", tok):
            return int(tok, 16)
        return float(tok) if re.search(r"[.eE]", tok) else int(tok)
    if tok.lower() in ("true", "false"):
        return tok.lower() == "true"
    raise ValueError(f"configuration: unexpected {tok!r}")


def conf_parse(text):
    """The settings of a libconfig text as nested dicts (groups) and lists (lists, arrays)."""
    toks = list(_conf_tokens(text))
    pos = [0]

    def peek():
        return toks[pos[0]] if pos[0] < len(toks) else (None, None)

    def take():
        t = peek()
        pos[0] += 1
        return t

    def value():
        kind, tok = take()
        if tok in ("{", "(", "["):
            close = {"{": "}", "(": ")", "[": "]"}[tok]
            if tok == "{":
                return settings(close)
            items = []
            while peek()[1] != close:
                items.append(value())
                if peek()[1] == ",":
                    take()
            take()
            return items
        v = _conf_scalar(kind, tok)
        while kind == "str" and peek()[0] == "str":  # adjacent strings concatenate
            v += _conf_scalar(*take())
        return v

    def settings(close):
        group = {}
        while peek()[1] != close:
            kind, name = take()
            if kind != "name" or take()[1] not in ("=", ":"):
                raise ValueError(f"configuration: expected a setting, found {name!r}")
            group[name] = value()
            if peek()[1] in (";", ","):
                take()
        take()
        return group

    return settings(None)


# ---- the DBC: messages and signals ---------------------------------------------------------


class Signal:
    def __init__(self, name, mux, start, length, intel, signed, factor, offset, lo, hi):
        self.name, self.mux, self.length, self.intel, self.signed = name, mux, length, intel, signed
        self.factor, self.offset, self.lo, self.hi = factor, offset, lo, hi
        self.mask = (1 << length) - 1
        if intel:
            self.shift = start  # in the frame as a little-endian integer
            self.first_byte = start // 8
        else:
            msb = (start // 8) * 8 + (7 - start % 8)  # big-endian bit index of the MSB
            self.shift_from_end = msb + length  # in the frame as a big-endian integer
            self.first_byte = start // 8
        self.integral = float(factor).is_integer() and float(offset).is_integer()

    def put_raw(self, data, raw):
        raw &= self.mask
        n = len(data)
        if self.intel:
            v = int.from_bytes(data, "little")
            v = (v & ~(self.mask << self.shift)) | (raw << self.shift)
            data[:] = v.to_bytes(n, "little")
        else:
            shift = 8 * n - self.shift_from_end
            v = int.from_bytes(data, "big")
            v = (v & ~(self.mask << shift)) | (raw << shift)
            data[:] = v.to_bytes(n, "big")

    def put(self, data, value):
        raw = round((value - self.offset) / self.factor)
        lo, hi = (-(1 << (self.length - 1)), (1 << (self.length - 1)) - 1) if self.signed \
            else (0, self.mask)
        self.put_raw(data, max(lo, min(hi, raw)))

    def get_raw(self, data):
        n = len(data)
        if self.intel:
            raw = (int.from_bytes(data, "little") >> self.shift) & self.mask
        else:
            raw = (int.from_bytes(data, "big") >> (8 * n - self.shift_from_end)) & self.mask
        if self.signed and raw >> (self.length - 1):
            raw -= 1 << self.length
        return raw

    def get(self, data):
        v = self.get_raw(data) * self.factor + self.offset
        return int(v) if self.integral else v


class Message:
    def __init__(self, dbc_id, name, length):
        self.dbc_id, self.name, self.length = dbc_id, name, length
        self.signals = {}
        self.e2e = None  # an E2E when the configuration protects it

    @property
    def can_id(self):
        """SocketCAN's id: the DBC's bit 31 is CAN_EFF_FLAG."""
        return self.dbc_id


_BO = re.compile(r"^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)")
_SG = re.compile(
    r"^\s*SG_\s+(\w+)\s*(M|m\d+M?)?\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*"
    r"\(\s*([^,\s]+)\s*,\s*([^)\s]+)\s*\)\s*\[\s*([^|\s]+)\s*\|\s*([^\]\s]+)\s*\]"
)


def dbc_parse(text):
    by_name, msg = {}, None
    for line in text.splitlines():
        m = _BO.match(line)
        if m:
            msg = Message(int(m.group(1)), m.group(2), int(m.group(3)))
            by_name[msg.name] = msg
            continue
        m = _SG.match(line)
        if m and msg is not None:
            name, mux, start, length, order, sign, factor, offset, lo, hi = m.groups()
            msg.signals[name] = Signal(name, mux, int(start), int(length), order == "1",
                                       sign == "-", float(factor), float(offset), float(lo),
                                       float(hi))
        elif not line.startswith((" ", "\t")):
            msg = None
    return by_name


# ---- E2E: AUTOSAR profile 1, as daemon/core/e2e.c ------------------------------------


def crc8_update(crc, data):
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


class E2E:
    def __init__(self, msg, entry):
        self.crc = msg.signals[entry["crc"]]
        self.counter = msg.signals[entry["counter"]]
        self.data_id = int(entry["data_id"])
        self.id_mode = entry.get("id_mode", "both")
        self.crc_byte = self.crc.first_byte

    def crc_of(self, data):
        lo, hi = self.data_id & 0xFF, self.data_id >> 8
        if self.id_mode in ("alt", "alternating"):
            ids = [hi if self.counter.get_raw(data) & 1 else lo]
        elif self.id_mode == "low":
            ids = [lo]
        else:
            ids = [lo, hi]
        crc = crc8_update(0, ids)
        return crc8_update(crc, data[:self.crc_byte] + data[self.crc_byte + 1:])

    def protect(self, data, counter, bad_crc=False):
        self.counter.put_raw(data, counter & 0x0F)
        crc = self.crc_of(data)
        self.crc.put_raw(data, crc ^ 0x5A if bad_crc else crc)

    def ok(self, data):
        return self.crc.get_raw(data) == self.crc_of(data)


# ---- the matrix as the tests see it: roles of the configuration -> DBC signals -------------

# The feeder's inputs: (key of the frame builders, configuration path of the role).
INPUTS = {
    "stroke_f": "stroke_front", "stroke_r": "stroke_rear", "speed": "speed", "brake": "brake",
    "accel_f": "accel_front", "accel_r": "accel_rear", "temp_f": "temp_front",
    "temp_r": "temp_rear", "damper_f": "damper_front", "damper_r": "damper_rear",
    "mode": "mode_request",
}
# What decode prints of suspd's frames: name, the outputs group, (field, role key) in order.
OUTPUTS = [
    ("cmd", "command", [("mode", "mode"), ("f_comp_ls", "comp_ls_front"),
                        ("f_comp_hs", "comp_hs_front"), ("f_reb", "rebound_front"),
                        ("r_comp_ls", "comp_ls_rear"), ("r_comp_hs", "comp_hs_rear"),
                        ("r_reb", "rebound_rear")]),
    ("status", "status", [("mode", "mode"), ("mode_sel", "mode_select"), ("fs", "fs_state"),
                          ("road", "road_class"), ("reason", "reason"), ("fault", "fault"),
                          ("alive", "alive")]),
    ("counters", "counters", [("rx_frames", "rx_frames"), ("rx_drops", "rx_drops"),
                              ("tx_drops", "tx_drops"), ("rx_ignored", "rx_ignored"),
                              ("mode_switches", "mode_switches")]),
    ("advice", "advice", [("page", "page")]),
    ("service", "service_response", [("code", "code"), ("seq", "seq")]),
]


class Matrix:
    def __init__(self, conf_path):
        with open(conf_path) as fh:
            conf = conf_parse(fh.read())
        dbc_path = conf["dbc"]
        if not os.path.isabs(dbc_path):  # as suspd: relative to the configuration's folder
            dbc_path = os.path.join(os.path.dirname(os.path.abspath(conf_path)), dbc_path)
        self.dbc_path = dbc_path
        self.conf = conf
        with open(dbc_path) as fh:
            self.msgs = dbc_parse(fh.read())
        for entry in conf.get("e2e", []):
            # Profile 1 only (docs/e2e.md): a test of another scheme has its frames made by
            # suspd-dbc encode --config (tests/integration/e2e-faults.sh), not by the feeder.
            if entry.get("profile", "p01") != "p01" or entry.get("id_mode", "both") == "nibble":
                continue
            msg = self.msgs[entry["message"]]
            msg.e2e = E2E(msg, entry)
        self.inputs = {}  # key -> (message, value signal, invalid or fault signal or None)
        self.timeout_ms = {}  # role -> its timeout_ms where the configuration sets one
        for key, role in INPUTS.items():
            r = conf.get("inputs", {}).get(role)
            if r and r.get("timeout_ms"):
                self.timeout_ms[role] = r["timeout_ms"]
            if r and "signal" in r:
                msg, sig = self.signal(r["signal"])
                flag = r.get("invalid", r.get("fault"))
                self.inputs[key] = (msg, sig, self.signal(flag)[1] if flag else None)
        self.outputs = {}  # can_id -> (name, message, [(field, signal)])
        for name, group, fields in OUTPUTS:
            bound = conf.get("outputs", {}).get(group, {})
            sigs = [(f, self.signal(bound[k])) for f, k in fields if k in bound]
            if sigs:
                msg = sigs[0][1][0]
                self.outputs[msg.can_id] = (name, msg, [(f, s) for f, (_, s) in sigs])

    def signal(self, ref):
        """'MESSAGE.Signal' -> (message, signal)."""
        m, s = ref.split(".", 1)
        return self.msgs[m], self.msgs[m].signals[s]

    def frames(self, values, counter=0, bad_crc=False, invalid=False):
        """The frames that carry the inputs values {key: physical value}: one per message, in the
        order of the keys, E2E-protected with this counter where the configuration says so."""
        out = {}
        for key, v in values.items():
            if key not in self.inputs:
                continue
            msg, sig, flag = self.inputs[key]
            data = out.setdefault(msg.name, (msg, bytearray(msg.length)))[1]
            sig.put(data, v)
            if flag is not None and invalid:
                flag.put_raw(data, 1)
        frames = []
        for msg, data in out.values():
            if msg.e2e:
                msg.e2e.protect(data, counter, bad_crc)
            frames.append((msg.can_id, bytes(data)))
        return frames

    def decode(self, can_id, data):
        f = {"name": "other"}
        o = self.outputs.get(can_id)
        if o and len(data) == o[1].length:
            name, msg, fields = o
            f = {"name": name}
            if msg.e2e:
                f.update(crc=msg.e2e.crc.get(data), counter=msg.e2e.counter.get(data))
            f.update((k, s.get(data)) for k, s in fields)
            if msg.e2e:
                f["crc_ok"] = msg.e2e.ok(data)
        return f


def check_dbc(mx, tool, trials=4):
    """Encodes random values of every message with suspd-dbc encode (the C DBC engine) and with
    this file's reader; prints each disagreement. Returns the number of frames compared, or -1."""
    import random
    import subprocess

    rnd = random.Random(12)
    compared, bad = 0, 0
    for msg in mx.msgs.values():
        pages = sorted({int(s.mux[1:].rstrip("M")) for s in msg.signals.values()
                        if s.mux and s.mux != "M"}) or [None]
        for trial in range(trials):
            page = pages[trial % len(pages)]
            data, assign, want = bytearray(msg.length), [], []
            for sig in msg.signals.values():
                if sig.mux and sig.mux != "M" and sig.mux.rstrip("M") != f"m{page}":
                    continue
                lo, hi = (-(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1) if sig.signed \
                    else (0, sig.mask)
                if sig.lo < sig.hi:  # within the DBC's range, which suspd-dbc clamps to
                    lo = max(lo, math.ceil((min(sig.lo, sig.hi) - sig.offset) / sig.factor))
                    hi = min(hi, math.floor((max(sig.lo, sig.hi) - sig.offset) / sig.factor))
                raw = page if sig.mux == "M" else rnd.randint(lo, hi)
                v = raw * sig.factor + sig.offset
                sig.put(data, v)
                assign.append(f"{sig.name}={v!r}")
                want.append((sig, v))
            out = subprocess.run([tool, "encode", mx.dbc_path, msg.name] + assign,
                                 capture_output=True, text=True)
            m = re.match(r"^\(\S+\) \S+ ([0-9A-F]+)#(?:#[0-9A-F])?([0-9A-F]*)$", out.stdout.strip())
            if out.returncode != 0 or not m:
                print(f"{msg.name}: suspd-dbc encode {' '.join(assign)}: {out.stdout}{out.stderr}")
                return -1
            ident = int(m.group(1), 16) | (CAN_EFF_FLAG if len(m.group(1)) == 8 else 0)
            theirs = bytes.fromhex(m.group(2))
            compared += 1
            if ident != msg.can_id or theirs != bytes(data):
                bad += 1
                print(f"{msg.name} {' '.join(assign)}: suspd-dbc {ident:#x} {theirs.hex()}, "
                      f"canio {msg.can_id:#x} {bytes(data).hex()}")
            for sig, v in want:
                if abs(sig.get(theirs) - v) > abs(sig.factor) / 2:
                    bad += 1
                    print(f"{msg.name}.{sig.name}: canio reads {sig.get(theirs)}, not {v}")
    return -1 if bad else compared


def default_conf():
    return os.path.join(TOP, "config", "suspd.conf")


# ---- the bus ---------------------------------------------------------------------------------


def open_sock(iface):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    try:
        s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FD_FRAMES, 1)  # messages over 8 bytes
    except OSError:
        pass  # a kernel without CAN FD: classic frames still go
    s.bind((iface,))
    return s


SEND_FAILED = [False]


def send(s, frames):
    for can_id, data in frames:
        try:
            if len(data) > 8:
                s.send(struct.pack("=IBB2x64s", can_id, len(data), 0, data.ljust(64, b"\0")))
            else:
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


class DamperEcho:
    """The dampers' actuators: each axle's actual compression setting follows the compression
    (low-speed) setting of the last DAMPER_CMD read on the bus with a first-order lag of tau_s;
    a frozen axle (a stuck valve) keeps the setting it had. Before any command: the initial
    setting (10). A message's counter and CRC are not checked here: suspd's own tests do that."""

    FIELDS = ("f_comp_ls", "r_comp_ls")

    def __init__(self, mx, tau_s=0.02, initial=10.0):
        self.cmd_id = next((i for i, o in mx.outputs.items() if o[0] == "cmd"), None)
        self.mx = mx
        self.tau_s = tau_s
        self.cmd = [None, None]
        self.act = [initial, initial]
        self.t = None

    def take(self, can_id, data):
        if can_id != self.cmd_id:
            return
        f = self.mx.decode(can_id, data)
        for i, k in enumerate(self.FIELDS):
            if k in f:
                self.cmd[i] = f[k]

    def advance(self, now, frozen):
        dt = 0.0 if self.t is None else now - self.t
        self.t = now
        k = 1.0 - math.exp(-dt / self.tau_s) if self.tau_s > 0 else 1.0
        for i in range(2):
            if self.cmd[i] is not None and not frozen[i]:
                self.act[i] += (self.cmd[i] - self.act[i]) * k
        return self.act


def open_cmd_sock(iface, echo):
    """A non-blocking socket that receives suspd's DAMPER_CMD only (None without one)."""
    if echo.cmd_id is None:
        return None
    try:
        r = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        mask = 0x9FFFFFFF if echo.cmd_id & CAN_EFF_FLAG else 0x800007FF
        r.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                     struct.pack("=II", echo.cmd_id, mask))
        r.setblocking(False)
        r.bind((iface,))
        return r
    except OSError:
        return None


def drain_commands(r, echo):
    """Reads every DAMPER_CMD waiting on r into the damper echo."""
    while r is not None:
        try:
            raw = r.recv(16)
        except OSError:  # nothing waiting (EAGAIN), or the interface went away
            return
        if len(raw) == 16:
            can_id, length = struct.unpack_from("=IB", raw)
            echo.take(can_id, raw[8:8 + min(length, 8)])


def feed(mx, iface, ctrl_path):
    s = open_sock(iface)
    # "damper_echo" 1: the dampers follow DAMPER_CMD (a working actuator); 0: they report the
    # constant damper_f/damper_r. "freeze_damper_f"/"_r" 1: that axle's valve is stuck where it
    # is. "stop_damper" 1: no DAMPER_STATUS at all. "ride" > 0: both strokes swing by that
    # many mm at 2 Hz (riding excitation). "speed_wobble" > 0: the speed sent varies by that
    # many km/h either side of "speed", at 0.5 Hz (a live speed while riding at about one speed).
    ctrl = {"stroke_f": 20.0, "stroke_r": 8.0, "speed": 20.0, "brake": 0, "mode": 15,
            "rate": 25, "decel": 0, "stop_stroke": 0, "bad_crc": 0, "freeze_counter": 0, "stop_all": 0,
            "wobble": 1, "damper_echo": 1, "damper_f": 10.0, "damper_r": 10.0,
            "freeze_damper_f": 0, "freeze_damper_r": 0, "stop_damper": 0, "ride": 0,
            "speed_wobble": 0}
    known = set(ctrl)
    echo = DamperEcho(mx)
    rx = open_cmd_sock(iface, echo)
    read_ctrl(ctrl_path, ctrl)
    cnt = {"f": 0, "r": 0, "v": 0, "m": 0}
    t0 = time.monotonic()
    n = 0
    next_ctrl = 0.0
    events = open(ctrl_path + ".events", "a", buffering=1)
    # the sockets are bound: lib.sh's feed_start waits for this line (a python start is slow)
    events.write(f"started=1 {time.time():.6f}\n")
    decel_t0 = None
    while True:
        now = time.monotonic()
        if now >= next_ctrl:
            old = dict(ctrl)
            read_ctrl(ctrl_path, ctrl)
            # a key the feeder does not know would change nothing on the bus while its event
            # said it had (the soak's stroke_stop fault did that): stop loudly
            unknown = sorted(set(ctrl) - known)
            if unknown:
                sys.stderr.write("canio feed: unknown control key(s) %s in %s (known: %s)\n"
                                 % (", ".join(unknown), ctrl_path, ", ".join(sorted(known))))
                events.write(f"unknown={','.join(unknown)} {time.time():.6f}\n")
                sys.exit(2)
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
            wob = 0.3 * math.sin(2 * math.pi * 1.5 * t) if ctrl["wobble"] else 0.0
            ride = ctrl["ride"] / 2 * math.sin(2 * math.pi * 2 * t)
            if not ctrl["stop_stroke"]:
                bad = bool(ctrl["bad_crc"])
                send(s, mx.frames({"stroke_f": ctrl["stroke_f"] + wob + ride}, cnt["f"], bad))
                send(s, mx.frames({"stroke_r": ctrl["stroke_r"] + (wob + ride) / 2}, cnt["r"],
                                  bad))
                if not ctrl["freeze_counter"]:
                    cnt["f"] = (cnt["f"] + 1) % 15
                    cnt["r"] = (cnt["r"] + 1) % 15
            send(s, mx.frames({"accel_f": 0.2 * math.sin(2 * math.pi * 2 * t),
                               "accel_r": 0.2 * math.cos(2 * math.pi * 2 * t)}))
            if n % 2 == 0:
                v = ctrl["speed"]
                if decel_t0 is not None:
                    v = max(0.0, v - ctrl["decel"] * 3.6 * (now - decel_t0))
                if v > 0:
                    v = max(0.0, v + ctrl["speed_wobble"] * math.sin(2 * math.pi * 0.5 * t))
                send(s, mx.frames({"speed": v}, cnt["v"]))
                cnt["v"] = (cnt["v"] + 1) % 15
                send(s, mx.frames({"brake": 1 if ctrl["brake"] else 0}))
                drain_commands(rx, echo)
                if ctrl["damper_echo"]:
                    act = echo.advance(now, (ctrl["freeze_damper_f"], ctrl["freeze_damper_r"]))
                else:
                    act = (ctrl["damper_f"], ctrl["damper_r"])
                if not ctrl["stop_damper"]:
                    send(s, mx.frames({"damper_f": act[0], "damper_r": act[1]}))
            if n % 3 == 0:
                send(s, mx.frames({"mode": int(ctrl["mode"]) & 0x0F}, cnt["m"]))
                cnt["m"] = (cnt["m"] + 1) % 15
            if n % 25 == 0:
                send(s, mx.frames({"temp_f": 30, "temp_r": 30}))
        n += 1
        if SEND_FAILED[0] and n % 25 == 0:
            try:
                s2 = open_sock(iface)  # a re-created interface has a new index: rebind
                s.close()
                s = s2
                if rx is not None:
                    rx.close()
                rx = open_cmd_sock(iface, echo)
                SEND_FAILED[0] = False
            except OSError:
                pass
        delay = t0 + n * period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        elif delay < -0.5:
            t0 = time.monotonic() - n * period  # fell far behind: do not burst


def parse_line(line):
    """A candump -L line "(1712345678.123456) vcan0 200#0011223344556677" as (time, id, payload
    hex), the id with CAN_EFF_FLAG for 8 hex digits; None for another line."""
    parts = line.split()
    if len(parts) < 3 or "#" not in parts[2]:
        return None
    ident, payload = parts[2].split("#", 1)
    can_id = int(ident, 16)
    return float(parts[0].strip("()")), can_id | CAN_EFF_FLAG if len(ident) == 8 else can_id, payload


def decode_line(mx, line):
    p = parse_line(line)
    if not p or p[2].startswith("R") or p[2].startswith("#"):
        return None
    t, key, payload = p
    f = {"t": t, "id": key & ~CAN_EFF_FLAG}
    f.update(mx.decode(None if key & CAN_ERR_FLAG else key, bytes.fromhex(payload)))
    return f


def frames(mx, path):
    with open(path) as fh:
        for line in fh:
            d = decode_line(mx, line)
            if d:
                yield d


# The roles in the order of the timeout DTCs' codes: C11x0-87 for the x-th (docs/dtc.md).
DTC_ROLES = ["stroke_front", "stroke_rear", "speed", "brake", "accel_front", "accel_rear",
             "temp_front", "temp_rear", "damper_front", "damper_rear", "mode_request"]


def explain_dtcs(mx, dump, lo, hi, read_json):
    """For each DTC of a `suspctl dtc read --json` answer: explained when it is a role's timeout
    (C11x0-87) and that role's frames in the candump -L file DUMP stopped, between two frames
    within LO..HI, for its configured timeout less 30 ms or longer (the sender or the whole
    guest stalled: the timeout is the fault memory doing its job). Prints a line per DTC;
    returns how many are not explained."""
    with open(read_json) as fh:
        dtcs = json.load(fh)["dtcs"]
    key_of = {role: key for key, role in INPUTS.items()}
    times = {}
    # the time and id of each line only (decoding every frame of a long dump takes minutes in a
    # loaded guest)
    with open(dump) as fh:
        for p in map(parse_line, fh):
            if p and lo <= p[0] <= hi:
                times.setdefault(p[1], []).append(p[0])
    bad = 0
    for d in dtcs:
        code, n = d["code"], d["dtc"]
        # C11x0-87 is 0x51x087: the role x (0..A), failure type 0x87
        x = (n >> 12) & 0xF
        timeout = n & 0xFF0FFF == 0x510087 and x < len(DTC_ROLES)
        role = DTC_ROLES[x] if timeout else None
        key = key_of.get(role)
        if role is None or key not in mx.inputs or role not in mx.timeout_ms:
            print(f"unexplained {code}: not a timeout of a bound role with a configured timeout")
            bad += 1
            continue
        # between frames only: candump writes in blocks, and the dump's end is not "now"
        t = times.get(mx.inputs[key][0].can_id, [])
        gap = max([b - a for a, b in zip(t, t[1:])] + [0.0]) * 1000.0
        ok = gap >= mx.timeout_ms[role] - 30
        print(f"{'explained' if ok else 'unexplained'} {code}: the {role} frames' longest pause "
              f"{gap:.0f} ms (timeout {mx.timeout_ms[role]} ms)")
        bad += not ok
    return bad


def xcheck_due(mx, dump, status_dump, lo, hi, win_ms, block_ms, thr_mm):
    """When the speed cross-check's failure was due at the latest by the daemon's own rule
    (docs/dtc.md): every stroke usable and swinging by THR_MM (wheel travel) or more, and the
    speed usable, throughout WIN_MS. Judged on the inputs as the bus carried them (the candump
    -L file DUMP) within LO..HI, in a way that holds for any phase of the swing's blocks of
    BLOCK_MS (cond_swing: the range of the samples of the current block and the one before it,
    which hold every sample of the last BLOCK_MS and the last one before them, unless a block
    was skipped after that one): a stroke swings when those samples span THR_MM; a role is
    usable while its last frame is younger than its timeout and the daemon's status frames
    (STATUS_DUMP) do not report it in fault (bits 0, 1: the strokes; 2: the speed, before the
    cross-check's own fault sets it). A guest stall that
    leaves a hole in the strokes restarts the window, as it should; this tells such a restart
    from a daemon that is late. Prints the time the failure was due and returns 0; 1 when it is
    not due by HI (and prints the restarts and the longest stretch)."""
    keys = {"stroke_f": "front", "stroke_r": "rear", "speed": None}
    by_id = {mx.inputs[k][0].can_id: k for k in keys}
    tmo = {k: mx.timeout_ms[INPUTS[k]] / 1000.0 for k in keys}
    lev = {}
    for k, axle in keys.items():
        v = mx.conf.get("vehicle", {}).get(axle, {}) if axle else {}
        lev[k] = v.get("leverage_ratio", 1.0) if v.get("stroke_kind") == "shock" else 1.0
    block, win = block_ms / 1000.0, win_ms / 1000.0
    ts = {k: [] for k in keys}
    xs = {k: [] for k in keys}
    with open(dump) as fh:
        for p in map(parse_line, fh):
            if p and p[1] in by_id and not p[2].startswith("R") and lo - 1.0 <= p[0] <= hi:
                k = by_id[p[1]]
                ts[k].append(p[0])
                xs[k].append(mx.inputs[k][1].get(bytes.fromhex(p[2])) * lev[k] if keys[k] else 0)
    # times of status frames that report a stroke or the speed in fault
    faulted = [f["t"] for f in frames(mx, status_dump) if f["name"] == "status" and
               lo <= f["t"] <= hi and int(f["fault"]) & 0x7 and not int(f["fault"]) >> 20 & 1]

    def holds(now):
        for k in keys:
            i = bisect.bisect_right(ts[k], now)
            if not i or now - ts[k][i - 1] >= tmo[k]:
                return False
            if keys[k]:
                j = bisect.bisect_right(ts[k], now - block)
                # the last sample at least a block old is in the swing too (its block is the
                # one before the current one, or older), unless a block was skipped after it
                if 0 < j < i and ts[k][j] - ts[k][j - 1] < block:
                    j -= 1
                if j >= i or max(xs[k][j:i]) - min(xs[k][j:i]) < thr_mm:
                    return False
        i = bisect.bisect_right(faulted, now)
        return not i or faulted[i - 1] != now

    # the condition changes only when a frame comes, leaves the last block or times out, or at
    # a status frame: constant from each of these moments to the next
    moments = {t for k in keys for t in ts[k] if t >= lo} | set(faulted) | {lo}
    moments |= {t + block for k in keys if keys[k] for t in ts[k] if lo <= t + block <= hi}
    moments |= {t + tmo[k] for k in keys for t in ts[k] if lo <= t + tmo[k] <= hi}
    moments = sorted(m for m in moments if m <= hi) + [hi]
    start, restarts, longest = None, 0, 0.0
    for m, nxt in zip(moments, moments[1:]):
        if holds(m):
            start = m if start is None else start
            if nxt - start >= win:
                print(f"{start + win:.6f}")
                return 0
            longest = max(longest, nxt - start)
        elif start is not None:
            start, restarts = None, restarts + 1
    print(f"not due: {restarts} restart(s), the longest stretch {longest * 1000:.0f} ms")
    return 1


def main():
    args = sys.argv[1:]
    conf = default_conf()
    if args[:1] == ["--conf"]:
        conf, args = args[1], args[2:]
    mx = Matrix(conf)
    cmd = args[0]
    if cmd == "feed":
        feed(mx, args[1], args[2])
    elif cmd == "decode":
        for f in frames(mx, args[1]):
            if f["name"] != "other":
                print(" ".join(f"{k}={v}" for k, v in f.items()))
    elif cmd == "wait":
        path, expr, secs = args[1], args[2], float(args[3])
        after = float(args[4]) if len(args) > 4 else 0.0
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
                    f = decode_line(mx, line)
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
    elif cmd == "xcheck-due":
        return xcheck_due(mx, args[1], args[2], *(float(a) for a in args[3:8]))
    elif cmd == "explain-dtcs":
        return 1 if explain_dtcs(mx, args[1], float(args[2]), float(args[3]), args[4]) else 0
    elif cmd == "check-dbc":
        n = check_dbc(mx, args[1])
        if n < 0:
            return 1
        print(f"canio and suspd-dbc agree on {n} frames of {len(mx.msgs)} messages")
    elif cmd == "send":
        s = open_sock(args[1])
        kind, rest = args[2], args[3:]
        if kind == "stroke_f":
            send(s, mx.frames({"stroke_f": float(rest[0])}, int(rest[1]) if len(rest) > 1 else 0))
        elif kind == "mode":
            send(s, mx.frames({"mode": int(rest[0]) & 0x0F}))
    return 0


if __name__ == "__main__":
    sys.exit(main() or 0)
