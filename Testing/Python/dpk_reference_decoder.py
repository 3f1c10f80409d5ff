#!/usr/bin/env python3
"""A second decoder of Dynapack (.dpk) files, written from docs/FORMAT.md alone.

It exists to show that the specification stands alone: it decodes a file to
the integers the codec stores (the quantized positions of every frame, or
the lossless positions' codes; every coded attribute's integers), the
triangles, the cells and the loose arrays, without any of the C++ code.
Pure Python 3 (numpy only to round doubles to float32), slow, and meant for
small files: the golden files of Testing/Data.

    python3 dpk_reference_decoder.py FILE --dump-integers OUT.json

The JSON holds, per frame, "positions" (3 per vertex, input order: the
quantized q, or with lossless positions the order-preserving integer of each
coordinate's bits) and "attributes" (per attribute, tuples x components
integers in input order), plus the cells and loose arrays.
"""

import argparse
import json
import math
import struct
import sys
import zlib

try:
    import numpy
except ImportError:  # only needed for float32 rounding of quantized attributes
    numpy = None


class FormatError(Exception):
    """The file breaks a rule of FORMAT.md."""


def check(condition, why):
    if not condition:
        raise FormatError(why)


def as_signed(value, bits):
    """value mod 2^bits, taken into [-2^(bits-1), 2^(bits-1))."""
    value &= (1 << bits) - 1
    return value - (1 << bits) if value >> (bits - 1) else value


def wrap32(v):
    return as_signed(v, 32)


def wrap64(v):
    return as_signed(v, 64)


# ---------------------------------------------------------------------------
# Conventions: little-endian integers, varints, zigzag.

class Bytes:
    def __init__(self, data, pos=0, end=None):
        self.data = data
        self.pos = pos
        self.end = len(data) if end is None else end

    def remaining(self):
        return self.end - self.pos

    def take(self, n):
        check(0 <= n <= self.remaining(), "truncated")
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def u8(self):
        return self.take(1)[0]

    def u16(self):
        return int.from_bytes(self.take(2), "little")

    def u32(self):
        return int.from_bytes(self.take(4), "little")

    def u64(self):
        return int.from_bytes(self.take(8), "little")

    def f32(self):
        return struct.unpack("<f", self.take(4))[0]

    def f64(self):
        return struct.unpack("<d", self.take(8))[0]

    def varint(self):
        result = 0
        for i in range(10):
            byte = self.u8()
            result |= (byte & 0x7F) << (7 * i)
            if not byte & 0x80:
                check(result < 1 << 64, "varint too long")
                return result
        raise FormatError("varint too long")

    def zigzag(self):
        v = self.varint()
        return (v >> 1) ^ -(v & 1)

    def string(self):
        n = self.varint()
        return bytes(self.take(n))


# ---------------------------------------------------------------------------
# Entropy coding: adaptive models, the range coder with its raw bits, rANS.

RATES = [2] + [3] * 3 + [4] * 12 + [5] * 48 + [6] * 191 + [7]  # 256 entries


class Model:
    """An N-ary adaptive model: cumulative table L[0..N], L[N] = 32768, and
    the count its rate cap holds it at (63 for cap 5; 2.7's attribute models
    take their frame's cap)."""

    __slots__ = ("n", "low", "count", "limit")

    def __init__(self, n):
        self.n = n
        self.low = [((32768 - n) * i) // n + i for i in range(n + 1)]
        self.count = 0
        self.limit = 63

    def find(self, t):
        low = self.low
        s = 0
        while s < self.n - 1 and low[s + 1] <= t:
            s += 1
        return s

    def update(self, s):
        r = RATES[self.count]
        low = self.low
        top = 32768 - self.n
        for i in range(1, self.n):
            target = i if i <= s else top + i
            low[i] += (target - low[i]) >> r
        if self.count < self.limit:
            self.count += 1

    def set_cap(self, cap):
        self.limit = {5: 63, 6: 254, 7: 255}[cap]
        self.count = min(self.count, self.limit)


class RangeDecoder:
    def __init__(self, data):
        self.data = data
        self.pos = 0
        self.over = 0
        code = 0
        for _ in range(5):
            code = ((code << 8) | self.next_byte()) & 0xFFFFFFFF
        self.code = code
        self.range = 0xFFFFFFFF

    def next_byte(self):
        if self.pos < len(self.data):
            b = self.data[self.pos]
            self.pos += 1
            return b
        self.over += 1
        return 0

    def decode(self, model):
        r = self.range >> 15
        t = min(self.code // r, 32767)
        s = model.find(t)
        lo = model.low[s]
        self.code -= r * lo
        self.range = r * (model.low[s + 1] - lo)
        while self.range < 1 << 24:
            self.range <<= 8
            self.code = ((self.code << 8) | self.next_byte()) & 0xFFFFFFFF
        model.update(s)
        return s

    def overran(self):
        return self.over > 4


class RawBits:
    """Least significant bit of each byte first; bits past the end read 0."""

    def __init__(self, data):
        self.data = data
        self.bit = 0

    def get(self, n):
        v = 0
        for i in range(n):
            byte = self.bit >> 3
            if byte < len(self.data) and (self.data[byte] >> (self.bit & 7)) & 1:
                v |= 1 << i
            self.bit += 1
        return v

    def overran(self):
        return self.bit > 8 * len(self.data)


class ClassModel:
    """The 8-ary "low" and 9-ary "high" models of a magnitude on the range coder."""

    def __init__(self):
        self.low = Model(8)
        self.high = Model(9)

    def magnitude(self, rc, bits):
        c = rc.decode(self.low)
        if c == 7:
            c = 7 + rc.decode(self.high)
        if c <= 2:
            return c
        if c <= 14:
            return (1 << (c - 2)) + 1 + bits.get(c - 2)
        n = 1 + bits.get(6)
        x = (1 << (n - 1)) + bits.get(n - 1)
        return 8192 + x

    def signed(self, rc, bits):
        m = self.magnitude(rc, bits)
        if m and bits.get(1):
            return -m
        return m


class Rans:
    def __init__(self, data):
        check(len(data) >= 8, "rANS stream shorter than its state")
        self.data = data
        self.x = int.from_bytes(data[:8], "little")
        check(1 << 31 <= self.x < 1 << 63, "rANS initial state out of range")
        self.pos = 8

    def symbol(self, model):
        slot = self.x & 0x7FFF
        s = model.find(slot)
        start = model.low[s]
        freq = model.low[s + 1] - start
        self.x = freq * (self.x >> 15) + slot - start
        model.update(s)
        return s

    def end(self, n):
        """The step's n raw bits, then the renormalization."""
        raw = self.x & ((1 << n) - 1)
        x = self.x >> n
        if x < 1 << 31:
            check(self.pos + 4 <= len(self.data), "rANS stream ends early")
            x = (x << 32) | int.from_bytes(self.data[self.pos:self.pos + 4], "little")
            self.pos += 4
        self.x = x
        return raw

    def decode(self, model):  # a symbol said alone: 0 raw bits
        s = self.symbol(model)
        self.end(0)
        return s

    def finished(self):
        return self.x == 1 << 31 and self.pos == len(self.data)


# ---------------------------------------------------------------------------
# Residuals: positions (2.x), attributes, 1.0 frames. Each returns r and the
# (class, negative) the context memory keeps, as class | negative << 4.

SMALL = {0: (0, 0), 1: (1, 1), 2: (-1, 1 | 16), 3: (2, 2), 4: (-2, 2 | 16)}


def residual_rans(st, low, high):
    s = st.symbol(low)
    if s < 5:
        st.end(0)
        return SMALL[s]
    if s < 7:
        w = st.end(1)
        return (3 + w, 3) if s == 5 else (-(3 + w), 3 | 16)
    st.end(0)
    h = st.symbol(high)
    c = 4 + h
    if c <= 14:
        w = st.end(c - 1)
        m = (1 << (c - 2)) + 1 + (w & ((1 << (c - 2)) - 1))
        negative = w >> (c - 2)
    else:
        check(c == 15, "unused high symbol")
        st.end(0)
        n = 1 + st.end(6)
        low_bits, done = 0, 0
        while done < n - 1:
            k = min(16, n - 1 - done)
            low_bits |= st.end(k) << done
            done += k
        negative = st.end(1)
        m = 8192 + (1 << (n - 1)) + low_bits
        check(m <= 1 << 42, "residual too large")
    return (-m if negative else m), c | (negative << 4)


def residual_range(rc, bits, low, high):
    """1.0: symbols on the range coder, raw bits apart."""
    s = rc.decode(low)
    if s < 5:
        return SMALL[s]
    if s < 7:
        w = bits.get(1)
        return (3 + w, 3) if s == 5 else (-(3 + w), 3 | 16)
    c = 4 + rc.decode(high)
    if c <= 14:
        m = (1 << (c - 2)) + 1 + bits.get(c - 2)
    else:
        check(c == 15, "unused high symbol")
        n = 1 + bits.get(6)
        m = 8192 + (1 << (n - 1)) + bits.get(n - 1)
    negative = bits.get(1)
    check(m <= 1 << 42, "residual too large")
    return (-m if negative else m), c | (negative << 4)


def length_context(neighbour_contexts, own, a, b):
    """The length model of an escape (FORMAT.md, attribute residuals): by its
    own last length; in 2.5 also by the longer of its neighbours'."""
    if not neighbour_contexts:
        return own
    near = max(a, b)
    if own == 0:
        return near
    if near == 0:
        return 65 + own
    d = max(-6, min(6, near - own))
    return (2 + d + 6) * 65 + own


def float_of_code(float_bits, code):
    """The float an ordered code stands for (value_mapping.h), or None when
    it is not a normal number (the ratio rule reads normal floats only)."""
    if float_bits == 32:
        s = as_signed(code, 32)
        bits = (s if s >= 0 else s ^ 0x7FFFFFFF) & 0xFFFFFFFF
        if not 0 < (bits >> 23) & 0xFF < 0xFF:
            return None
        return struct.unpack("<f", struct.pack("<I", bits))[0]
    s = as_signed(code, 64)
    bits = (s if s >= 0 else s ^ 0x7FFFFFFFFFFFFFFF) & 0xFFFFFFFFFFFFFFFF
    if not 0 < (bits >> 52) & 0x7FF < 0x7FF:
        return None
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


def is_normal_double(x):
    return x != 0 and math.isfinite(x) and abs(x) >= 2.2250738585072014e-308


def ratio_rule(float_bits, a, b, o, fallback):
    """Attribute predictor 5 (FORMAT.md, the ratio rule): a * b / o on the
    floats, in double, rounded once to the value's type; else fallback."""
    x, y, z = (float_of_code(float_bits, c) for c in (a, b, o))
    if x is None or y is None or z is None or (x < 0) != (z < 0) or (y < 0) != (z < 0):
        return fallback
    product = x * y
    if not is_normal_double(product):
        return fallback
    ratio = product / z
    if not is_normal_double(ratio):
        return fallback
    if float_bits == 32:
        try:
            bits = struct.unpack("<I", struct.pack("<f", ratio))[0]
        except OverflowError:
            return fallback
        if not 0 < (bits >> 23) & 0xFF < 0xFF:
            return fallback
        s = as_signed(bits, 32)
        return s if s >= 0 else as_signed(bits ^ 0x7FFFFFFF, 32)
    bits = struct.unpack("<Q", struct.pack("<d", ratio))[0]
    s = as_signed(bits, 64)
    return s if s >= 0 else as_signed(bits ^ 0x7FFFFFFFFFFFFFFF, 64)


def replica_local_frame(A, B, D, A2, B2):
    """Replica's local frame (FORMAT.md): (alpha, beta, gamma, N2, scale) of
    the element's offset D along the reference frame's edges A, B and their
    normal, and the normal N2 of this frame's edges A2, B2 with its scale;
    None when a triangle is degenerate."""
    def cross(x, y):
        return [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]

    def dot(x, y):
        return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]

    N, N2 = cross(A, B), cross(A2, B2)
    nn, nn2 = dot(N, N), dot(N2, N2)
    aa, bb, ab, ad, bd = dot(A, A), dot(B, B), dot(A, B), dot(A, D), dot(B, D)
    den = aa * bb - ab * ab
    if not (nn > 0 and nn2 > 0 and den > 0):
        return None
    alpha = (ad * bb - bd * ab) / den
    beta = (bd * aa - ad * ab) / den
    length = math.sqrt(nn)
    gamma = dot(D, N) / (length * math.sqrt(length))
    return alpha, beta, gamma, N2, 1.0 / math.sqrt(math.sqrt(nn2))


def replica_input(value_floats, code):
    """A code as the Replica rule reads it (2.6): a float by its bits, zero for
    a denormal; an integer code as its value; None for an infinity or NaN."""
    if value_floats is None:
        return float(code)
    width, exp_bits = (32, 8) if value_floats == 32 else (64, 11)
    s = as_signed(code, width)
    bits = (s if s >= 0 else s ^ ((1 << (width - 1)) - 1)) & ((1 << width) - 1)
    e = (bits >> (width - 1 - exp_bits)) & ((1 << exp_bits) - 1)
    if e == (1 << exp_bits) - 1:
        return None
    if e == 0:
        return 0.0
    return struct.unpack("<f" if width == 32 else "<d", bits.to_bytes(width // 8, "little"))[0]


def replica_rule(value_floats, cur, prev, a, b, o, i):
    """Attribute predictor 6 (FORMAT.md, the Replica rule): three codes, or
    None where ELP applies instead."""
    def diff(x, y):
        d = x - y
        if not abs(d) <= 2.0 ** 100:
            return None
        return 0.0 if abs(d) < 2.0 ** -100 else d

    A, B, D, A2, B2, O2 = [], [], [], [], [], []
    for k in range(3):
        vals = [replica_input(value_floats, v[3 * x + k])
                for v, x in ((prev, a), (prev, b), (prev, o), (prev, i), (cur, a), (cur, b), (cur, o))]
        if any(v is None for v in vals):
            return None
        pa, pb, po, pi, ca, cb, co = vals
        ds = [diff(pa, po), diff(pb, po), diff(pi, po), diff(ca, co), diff(cb, co)]
        if any(d is None for d in ds):
            return None
        for lst, d in zip((A, B, D, A2, B2), ds):
            lst.append(d)
        O2.append(co)

    frame = replica_local_frame(A, B, D, A2, B2)
    if frame is None:
        return None
    alpha, beta, gamma, N2, scale2 = frame
    coords = []
    for x in (alpha, beta, gamma):
        if not abs(x) <= 2.0 ** 60:
            return None
        coords.append(0.0 if abs(x) < 2.0 ** -60 else x)
    alpha, beta, gamma = coords
    out = []
    for k in range(3):
        p = O2[k] + (alpha * A2[k] + beta * B2[k] + gamma * (N2[k] * scale2))
        if value_floats is None:
            if not abs(p) < 2.0 ** 62:
                return None
            out.append(math.floor(p + 0.5))
        elif value_floats == 32:
            if not abs(p) <= 3.4028234663852886e38:
                return None
            f = 0.0 if abs(p) < 2.0 ** -126 else p
            out.append(ordered_float_code(struct.unpack("<I", struct.pack("<f", f))[0], 32))
        else:
            if not math.isfinite(p):
                return None
            d = 0.0 if abs(p) < 2.0 ** -1022 else p
            out.append(ordered_float_code(struct.unpack("<Q", struct.pack("<d", d))[0], 64))
    return out


def lossless_floats(value_type, step):
    """32 or 64 for a lossless float attribute, else None (integers)."""
    if step > 0 or value_type not in (8, 9):
        return None
    return 32 if value_type == 8 else 64


# Every attribute predictor a decode met (the tests check their coverage),
# and the values the Replica rule applied to (32, 64: floats; None: integers).
ATTRIBUTE_PREDICTORS_SEEN = set()
REPLICA_VALUES_SEEN = set()
# Every rate cap a decode met (2.7; the tests check that 5 and 7 both are).
RATE_CAPS_SEEN = set()
# The targets the velocity rule predicted: None (steps), 32 or 64 (floats).
VELOCITY_TARGETS_SEEN = set()
# The same of the trend rule (2.11).
TRENDS_SEEN = set()
VALUE_TABLES_SEEN = set()  # 2.12: (attribute type, table length) of frames on value tables
SHARED_STREAMS_SEEN = [0]  # 2.13: attributes decoded from a frame's shared stream
KINEMATIC_SEEN = [0]  # 2.14: attributes decoded by the kinematic rule
# Still blocks (2.9) decoded: how many said still and how many did not.
STILL_BLOCKS_SEEN = {0: 0, 1: 0}


def sign_context(side, own, a, b):
    """The sign model of a large residual (2.5): the side of the prediction
    its alternative lies on (0, 1 above, 2 below), and the way the element,
    a and b went at their last residuals (0 still, 1 up, 2 down)."""
    way = lambda m: 0 if m & 15 == 0 else 1 + (m >> 4)
    return side * 27 + way(own) * 9 + way(a) * 3 + way(b)


def residual_attribute(st, low, high, group_models, last_length, at, large):
    """group_models: (length models, top by length, top by class) of the group;
    large: a function giving (length context, sign model or None) of a
    residual past the low model."""
    s = st.symbol(low)
    if s < 7:
        last_length[at] = 0
        if s < 5:
            st.end(0)
            return SMALL[s]
        w = st.end(1)
        return (3 + w, 3) if s == 5 else (-(3 + w), 3 | 16)
    st.end(0)
    lengths, top_length, top_class = group_models
    length_ctx, sign = large()
    c = 4 + st.symbol(high)
    if c <= 14:
        if sign is None:
            w = st.end(c - 2)
            t = st.decode(top_class[c])
            negative = w >> (c - 3)
        else:
            w = st.end(c - 3)
            t = st.decode(top_class[c])
            negative = st.decode(sign)
        m = (1 << (c - 2)) + 1 + t * (1 << (c - 3)) + (w & ((1 << (c - 3)) - 1))
        last_length[at] = 0
        return (-m if negative else m), c | (negative << 4)
    check(c == 15, "unused high symbol")
    st.end(0)
    quarter, within = lengths[length_ctx]
    g = st.decode(quarter)
    n = 16 * g + st.decode(within[g]) + 1
    rest = 0
    if n >= 2:
        rest = st.decode(top_length[n]) << (n - 2)
    done = 0
    while done < n - 2:
        k = min(16, n - 2 - done)
        rest |= st.end(k) << done
        done += k
    negative = st.end(1) if sign is None else st.decode(sign)
    check(n != 64, "escape length 64")
    m = 8192 + (1 << (n - 1)) + rest
    check(m <= 1 << 63, "attribute residual too large")
    last_length[at] = n
    return (-m if negative else m), 15 | (negative << 4)


def memory_neighbours(record, sentinel):
    """The two elements whose class memory a context reads (FORMAT.md,
    contexts): the sentinel without neighbours, a twice with one."""
    level, a, b, _ = record
    if level == 0:
        return sentinel, sentinel
    if level == 1:
        return a, a
    return a, b


def within_context(own, a, b):
    hint = a if a & 15 else own
    direction = 0 if not hint & 15 else 1 + (hint >> 4)
    return 15 * min(own & 15, 5) + 3 * min(max(a & 15, b & 15), 4) + direction


# ---------------------------------------------------------------------------
# Container

MAGIC = b"\x89DPK\r\n\x1a\n"


def tag_of(name):
    return int.from_bytes(name.encode(), "little")


def read_chunk(data, offset):
    r = Bytes(data, offset)
    tag = r.u32()
    size = r.u32()
    check(size <= 0x7FFFFFFF and offset + 12 + size <= len(data), "chunk past the end")
    payload = data[offset + 8:offset + 8 + size]
    crc = int.from_bytes(data[offset + 8 + size:offset + 12 + size], "little")
    check(zlib.crc32(data[offset:offset + 8 + size]) & 0xFFFFFFFF == crc,
          "chunk %r fails its CRC" % tag.to_bytes(4, "little"))
    return tag.to_bytes(4, "little").decode("latin-1"), payload, offset + 12 + size


def parse_head(payload):
    r = Bytes(payload)
    h = {}
    h["vertices"] = r.u32()
    h["triangles"] = r.u32()
    h["predictor"] = r.u8()
    h["point_type"] = r.u8()
    h["bits"] = r.u8()
    r.u8()
    h["step"] = r.f64()
    h["origin"] = [r.f64(), r.f64(), r.f64()]
    h["keyframe_interval"] = r.u32()
    h["features"] = r.u32()
    h["components"] = r.u32()
    h["window"] = r.u32() if h["features"] & 1 else 1
    f = h["features"]
    check(not f & ~0x1FFFFF, "unknown required feature")
    check(1 <= h["window"] <= 255, "reference window out of range")
    p = h["predictor"]
    check(p <= 4, "unknown predictor")
    check(p != 4 or f & (64 | 8), "predictor 4 without auto or lossless positions")
    check(not f & 64 or (p == 4 and f & 4 and not f & 8), "auto positions malformed")
    check(not f & 8 or f & 4, "lossless positions need attributes")
    check(not f & (1024 | 2048 | 4096 | 8192 | 16384 | 32768 | 65536 | 131072 | 262144 | 524288 | 1048576) or
          f & (4 | 128),
          "attribute coding features without attributes")
    check(h["point_type"] <= 1, "unknown point type")
    check(h["bits"] <= 30, "bits out of range")
    return h


def is_keyframe(h, f):
    k = h["keyframe_interval"]
    return f == 0 or (k > 0 and f % k == 0)


def read_times(r, n):
    """n frame times as INDX and PIDX hold them: a mode byte, then t0 and dt
    (mode 1) or every time (mode 0)."""
    mode = r.u8()
    check(mode <= 1, "index time mode")
    if mode == 1:
        t0, dt = r.f64(), r.f64()
        return [t0 + float(i) * dt for i in range(n)]
    return [r.f64() for _ in range(n)]


def parse_index(payload, first_frame):
    r = Bytes(payload)
    n = r.u32()
    times = read_times(r, n)
    offsets = []
    at = first_frame
    for _ in range(n):
        offsets.append(at)
        at += r.varint()
    copies = {}
    for _ in range(r.u32()):
        frame, source = r.varint(), r.varint()
        check(source < frame < n, "index copy malformed")
        copies[frame] = source
    check(r.remaining() == 0, "index size mismatch")
    return times, offsets, copies, at


def parse_frame(payload, sectioned, compact=False):
    """compact (2.10, feature bit 16): the head's numbers and the streams' sizes are varints."""
    r = Bytes(payload)
    number = r.varint if compact else r.u32  # 2.10: index, reference and E as varints
    f = {"index": number()}
    f["time"] = r.f64()
    f["flags"] = r.u8()
    f["reference"] = f["index"] - 1
    if f["flags"] & 4:
        f["reference"] = number()
    e = number()
    f["extra"] = r.take(e)
    streams = []
    for _ in range(r.u8()):
        streams.append(r.take(r.varint() if compact else r.u32()))
    f["streams"] = streams
    f["section"] = r.take(r.remaining()) if sectioned else b""
    check(r.remaining() == 0, "frame chunk sizes do not add up")
    f["copy_of"] = None
    if f["flags"] & 2:
        check(len(streams) == 1 and len(streams[0]) == 4, "copy frame malformed")
        f["copy_of"] = int.from_bytes(streams[0], "little")
        check(f["copy_of"] < f["index"], "copy of a later frame")
    if f["flags"] & 4:
        check(not f["flags"] & 3 and f["index"] >= 2 and f["reference"] < f["index"] - 1,
              "frame reference malformed")
    return f


# ---------------------------------------------------------------------------
# CONN

C, L, E, R, S = 0, 1, 2, 3, 4


def edgebreaker_walk(symbols, s_values, num_faces):
    """Returns the walk faces [(tip, b, a, parent or None)] and the vertex count."""
    vert, nxt, prv, opp, gen, live = [], [], [], [], [], []

    def new(v):
        vert.append(v)
        nxt.append(None)
        prv.append(None)
        opp.append(None)
        gen.append(0)
        live.append(True)
        return len(vert) - 1

    def link(x, y, o):
        nxt[x] = y
        opp[x] = o
        prv[y] = x
        gen[x] += 1

    def kill(x):
        live[x] = False
        gen[x] += 1

    faces = []
    V = 0
    si = 0
    ki = 0
    while len(faces) < num_faces:
        v0, v1, v2 = V, V + 1, V + 2
        V += 3
        faces.append((v0, v1, v2, None))
        n0, n1, n2 = new(v0), new(v1), new(v2)
        link(n0, n1, v2)
        link(n1, n2, v0)
        link(n2, n0, v1)
        stack = [(n1, gen[n1])]
        while stack:
            u, g = stack.pop()
            if not live[u] or gen[u] != g:
                continue
            while True:
                a = u
                b = nxt[a]
                va, vb, parent = vert[a], vert[b], opp[a]
                check(si < len(symbols), "symbols end early")
                sym = symbols[si]
                si += 1
                check(len(faces) < num_faces, "more faces than the header says")

                def distinct(n):
                    return n not in (a, b) and vert[n] not in (va, vb)

                if sym == C:
                    m = new(V)
                    V += 1
                    link(a, m, vb)
                    link(m, b, va)
                    tip = m
                elif sym == L:
                    tip = nxt[b]
                    check(distinct(tip), "L without a loop to close")
                    link(a, tip, vb)
                    kill(b)
                elif sym == R:
                    tip = prv[a]
                    check(distinct(tip), "R without a loop to close")
                    link(tip, b, va)
                    kill(a)
                    u = tip
                elif sym == E:
                    tip = nxt[b]
                    check(distinct(tip) and prv[a] == tip, "E on a loop longer than 3")
                    kill(a)
                    kill(b)
                    kill(tip)
                else:
                    check(ki < len(s_values), "S values end early")
                    n = len(vert) - 1 - s_values[ki]
                    ki += 1
                    check(0 <= n < len(vert) and live[n] and distinct(n), "S tip is not a third vertex")
                    m = new(vert[n])
                    link(m, nxt[n], opp[n])
                    link(a, m, vb)
                    link(n, b, va)
                    stack.append((n, gen[n]))
                    tip = n
                faces.append((vert[tip], vb, va, parent))
                if sym == E:
                    break
    check(si == len(symbols) and ki == len(s_values), "unused symbols")
    return faces, V


class ConnModels:
    def __init__(self):
        self.clers = [Model(5) for _ in range(5)]
        self.s = ClassModel()
        self.vertex = ClassModel()
        self.face = ClassModel()
        self.count = ClassModel()
        self.dummy = Model(2)
        self.rotation = Model(3)
        self.next_vertex = Model(2)
        self.run = [Model(5) for _ in range(5)]  # feature bit 8, by the symbol before
        self.run_next = [Model(2) for _ in range(4)]
        self.new_run = ClassModel()
        self.rank = [Model(16), Model(16)]
        self.rank_more = Model(16)
        # feature bit 9, order contexts: by the two rank states before, by
        # the one before, and the rotation by the one before and the
        # corners without a number
        self.rank_after = [Model(16) for _ in range(17 * 17)]
        self.rank_more_after = [Model(16) for _ in range(17)]
        self.ring = ClassModel()
        self.rotation_after = [Model(3) for _ in range(9)]


def rank_state(rank):
    return rank if rank < 15 else (15 if rank < 30 else 16)


class Rings:
    """Feature bit 9: an escaped triangle's place in the rings around the
    recent faces, breadth first over the faces across each face's edges. A
    search looks across at most `reach` edges (halved after a miss, doubled
    after a find), and all of a chunk's at most 256 edges a walk face."""

    def __init__(self, faces):
        self.reach = 1 << 14
        self.budget = 256 * faces
        self.across = None

    def find_across(self, faces, around):
        listed = set(j for fs in around for j in fs)
        self.across = {}
        for j in listed:
            c = faces[j][:3]
            row = []
            for e in range(3):
                u, v = c[e], c[(e + 1) % 3]
                row.append(next((g for g in around[u] if g != j and v in faces[g][:3]), None))
            self.across[j] = row

    def nth(self, faces, around, placed, recent, cands, n):
        if self.across is None:
            self.find_across(faces, around)
        seen = set(recent)
        queue = list(recent)
        limit = min(self.reach, self.budget)
        looked = 0
        found = None
        head = 0
        while head < len(queue) and found is None and looked < limit:
            f = queue[head]
            head += 1
            for g in self.across[f]:
                if found is not None or looked >= limit:
                    break
                looked += 1
                if g is None or g in seen:
                    continue
                seen.add(g)
                queue.append(g)
                if not placed[g] and g not in cands:
                    n -= 1
                    if n == 0:
                        found = g
        self.budget -= looked
        return found

    def found(self, yes):
        self.reach = min(1 << 14, 2 * self.reach) if yes else max(64, self.reach // 2)


def decode_conn(payload, num_vertices, num_triangles, layout, runs=False, contexts=False):
    """layout: 'walk', 'input' (bit 1) or 'adjacent' (bit 5)."""
    r = Bytes(payload)
    F, W, nsym, ns, A = (r.varint() for _ in range(5))
    arithmetic = r.take(A)
    raw = r.take(r.remaining())
    rc = RangeDecoder(arithmetic)
    bits = RawBits(raw)
    m = ConnModels()
    symbols = []
    prev = C
    for _ in range(nsym):
        prev = rc.decode(m.clers[prev])
        symbols.append(prev)
    s_values = [m.s.magnitude(rc, bits) for _ in range(ns)]
    faces, V = edgebreaker_walk(symbols, s_values, F)
    check(V == W, "walk vertex count mismatch")

    dummy = [False] * V
    number = [None] * V  # walk vertex -> input vertex
    last = -1
    for w in range(V):
        if rc.decode(m.dummy):
            dummy[w] = True
            continue
        if layout == "walk":
            v = last + 1 + m.vertex.signed(rc, bits)
            check(0 <= v < num_vertices, "vertex map out of range")
            number[w] = v
            last = v
    real = [not (dummy[f[0]] or dummy[f[1]] or dummy[f[2]]) for f in faces]

    degenerate = {}  # triangle -> its three vertices

    def read_degenerates():
        count = m.count.magnitude(rc, bits)
        check(count <= num_triangles, "degenerate count out of range")
        before = -1
        for _ in range(count):
            t = before + 1 + m.face.magnitude(rc, bits)
            vs = [m.count.magnitude(rc, bits) for _ in range(3)]
            check(t < num_triangles and t not in degenerate, "degenerate out of place")
            check(all(v < num_vertices for v in vs), "degenerate vertex out of range")
            degenerate[t] = vs
            before = t

    walk_face = [None] * num_triangles  # triangle -> walk face
    rotation = [None] * len(faces)
    if layout == "adjacent":
        read_degenerates()
        around = [[] for _ in range(V)]
        for j, f in enumerate(faces):
            if real[j]:
                for v in f[:3]:
                    around[v].append(j)
        placed = [False] * len(faces)
        recent = []
        previous = -1
        escaped = 1
        before = before_that = 16
        rings = Rings(len(faces))
        for t in range(num_triangles):
            if t in degenerate:
                continue
            if contexts:
                rank = rc.decode(m.rank_after[before * 17 + before_that])
                if rank >= 15:
                    rank = 15 + rc.decode(m.rank_more_after[before])
                before_that, before = before, rank_state(rank)
            else:
                rank = rc.decode(m.rank[escaped])
                if rank >= 15:
                    rank = 15 + rc.decode(m.rank_more)
            place = m.ring.magnitude(rc, bits) if contexts and rank == 30 else 0
            check(place <= 1 << 14, "triangle order out of range")
            if rank == 30 and place == 0:
                if contexts:
                    rings.found(False)
                j = previous + 1 + m.face.signed(rc, bits)
            else:
                cands = []

                def add(k):
                    if len(cands) < 30 and not placed[k] and k not in cands:
                        cands.append(k)

                for p in recent:
                    corner = faces[p][:3]
                    for e in range(3):
                        u, v = corner[e], corner[(e + 1) % 3]
                        for k in around[u]:
                            if v in faces[k][:3]:
                                add(k)
                    for u in corner:
                        for k in around[u]:
                            add(k)
                if rank == 30:
                    j = rings.nth(faces, around, placed, recent, cands, place)
                    rings.found(j is not None)
                    check(j is not None, "triangle order out of range")
                else:
                    check(rank < len(cands), "triangle order out of range")
                    j = cands[rank]
            check(0 <= j < len(faces) and real[j] and not placed[j], "triangle order out of range")
            placed[j] = True
            walk_face[t] = j
            previous = j
            escaped = 1 if rank == 30 else 0
            recent = [j] + recent[:3]
        check(all(placed[j] or not real[j] for j in range(len(faces))), "faces left without a triangle")
    else:
        last = -1
        for j in range(len(faces)):
            if not real[j]:
                continue
            t = last + 1 + m.face.signed(rc, bits)
            check(0 <= t < num_triangles and walk_face[t] is None, "triangle order out of range")
            walk_face[t] = j
            last = t
            if layout == "walk":
                rotation[j] = rc.decode(m.rotation)
    if layout != "walk":
        last = -1
        run_last, previous = [], 4
        rotation_before = 0
        for t in range(num_triangles):
            j = walk_face[t]
            if j is None:
                continue
            corner = faces[j][:3]
            key = [number[corner[k]] if number[corner[k]] is not None else (1 << 32) + k for k in range(3)]
            ranked = sorted(range(3), key=lambda k: key[k])
            if contexts:
                unnumbered = sum(number[corner[k]] is None for k in range(3))
                rank = rc.decode(m.rotation_after[rotation_before * 3 + min(unnumbered, 2)])
            else:
                rank = rc.decode(m.rotation)
            check(rank <= 2, "rotation out of range")
            rotation_before = rank
            first = ranked[rank]
            rotation[j] = (3 - first) % 3
            for c in range(3):
                w = corner[(first + c) % 3]
                if number[w] is not None:
                    continue
                if runs:  # feature bit 8: runs, most recent first
                    r = rc.decode(m.run[previous])
                    check(r == 4 or r < len(run_last), "vertex run out of range")
                    if r == 4:
                        v = (run_last[0] if run_last else -1) + 1 + m.new_run.signed(rc, bits)
                        run_last.insert(0, v)
                        del run_last[4:]
                    else:
                        v = run_last[r] + 1
                        if not rc.decode(m.run_next[r]):
                            v += m.vertex.signed(rc, bits)
                        del run_last[r]
                        run_last.insert(0, v)
                    previous = r
                else:
                    v = last + 1
                    if not rc.decode(m.next_vertex):
                        v += m.vertex.signed(rc, bits)
                check(0 <= v < num_vertices, "vertex map out of range")
                number[w] = v
                last = v
        check(all(number[w] is not None for w in range(V) if not dummy[w]), "vertex map incomplete")
    if layout != "adjacent":
        read_degenerates()
    check(not rc.overran() and not bits.overran(), "connectivity stream damaged")

    triangles = [None] * num_triangles
    face_triangle = [None] * len(faces)
    for t in range(num_triangles):
        j = walk_face[t]
        if j is None:
            continue
        check(t not in degenerate, "triangle given twice")
        face_triangle[j] = t
        tri = [None] * 3
        for k in range(3):
            tri[(rotation[j] + k) % 3] = number[faces[j][k]]
        triangles[t] = tri
    for t, vs in degenerate.items():
        check(triangles[t] is None, "triangle given twice")
        triangles[t] = vs
    check(all(t is not None for t in triangles), "triangles missing")
    return {"faces": faces, "dummy": dummy, "number": number, "triangles": triangles,
            "face_triangle": face_triangle, "walk_vertices": V}


def coding_order(conn, num_vertices):
    """Coding index -> input vertex, and per coding index (level, a, b, o)."""
    number = conn["number"]
    index = {}
    order, records = [], []

    def ref(w):
        if w is None or number[w] is None:
            return None
        return index.get(number[w])

    def add(w, A, B, O):
        if number[w] is None or number[w] in index:
            return
        A, B, O = ref(A), ref(B), ref(O)
        if A is None:
            A, B = B, None
        if A is not None and B is not None and O is not None:
            rec = (3, A, B, O)
        elif A is not None and B is not None:
            rec = (2, A, B, None)
        elif A is not None:
            rec = (1, A, None, None)
        else:
            rec = (0, None, None, None)
        index[number[w]] = len(order)
        order.append(number[w])
        records.append(rec)

    next_new = 0
    for tip, b, a, parent in conn["faces"]:
        if parent is None:
            add(tip, None, None, None)
            add(b, tip, None, None)
            add(a, tip, b, None)
            next_new += 3
        elif tip == next_new:
            add(tip, a, b, parent)
            next_new += 1
    for v in range(num_vertices):
        if v not in index:
            index[v] = len(order)
            order.append(v)
            records.append((0, None, None, None))
    return order, records


# ---------------------------------------------------------------------------
# Cells

def read_cell_list(r, num_points, legacy):
    cells = []
    last = 0
    for _ in range(r.varint()):
        size = r.varint()
        cell = []
        for _ in range(size):
            v = r.varint() if legacy else last + r.zigzag()
            check(0 <= v < num_points, "cell point out of range")
            cell.append(v)
            last = v
        cells.append(cell)
    return cells


def strip_triangle(s, i):
    return [s[i], s[i + 1], s[i + 2]] if i % 2 == 0 else [s[i + 1], s[i], s[i + 2]]


def restore_cells(payload, triangles, num_points, legacy):
    r = Bytes(payload)
    if legacy:
        check(r.u8() == 1, "unsupported CELL version")
    runs = [(r.varint(), r.varint()) for _ in range(r.varint())]
    small = read_cell_list(r, num_points, legacy)
    cells = {"verts": read_cell_list(r, num_points, legacy),
             "lines": read_cell_list(r, num_points, legacy),
             "strips": read_cell_list(r, num_points, legacy)}
    check(legacy or r.remaining() == 0, "bytes after the cell lists")
    polys = []
    t = 0
    next_small = 0
    for size, count in runs:
        for _ in range(count):
            if size < 3:
                check(next_small < len(small) and len(small[next_small]) == size, "small polygon")
                polys.append(small[next_small])
                next_small += 1
                continue
            check(t + size - 2 <= len(triangles), "more polygons than triangles")
            fan = triangles[t:t + size - 2]
            for i in range(1, size - 2):
                check(fan[i][0] == fan[0][0] and fan[i][1] == fan[i - 1][2], "not a fan")
            polys.append([fan[0][0], fan[0][1]] + [tri[2] for tri in fan])
            t += size - 2
    check(next_small == len(small), "small polygons left over")
    for s in cells["strips"]:
        for i in range(len(s) - 2):
            check(t < len(triangles) and triangles[t] == strip_triangle(s, i), "strip does not match")
            t += 1
    check(t == len(triangles), "cells do not match the triangles")
    cells["polys"] = polys
    return cells


def triangle_cells(cells):
    out = []
    cell = len(cells["verts"]) + len(cells["lines"])
    for kind in ("polys", "strips"):
        for c in cells[kind]:
            out += [cell] * max(len(c) - 2, 0)
            cell += 1
    return out


def num_cells(cells):
    return sum(len(cells[k]) for k in ("verts", "lines", "polys", "strips"))


def cell_order(conn, tri_cell, ncells):
    faces = conn["faces"]
    index = {}
    order, records = [], []
    edge_face = {}
    nearest = [None] * len(faces)
    for j, (tip, b, a, parent) in enumerate(faces):
        up = None
        if parent is not None and (a, b) in edge_face:
            up = nearest[edge_face[(a, b)]]
        edge_face[(tip, b)] = j
        edge_face[(b, a)] = j
        edge_face[(a, tip)] = j
        t = conn["face_triangle"][j]
        if t is None or t >= len(tri_cell):
            nearest[j] = up
            continue
        c = tri_cell[t]
        if c not in index:
            if up is None:
                rec = (0, None, None, None)
            elif records[up][0] != 0:
                rec = (2, up, records[up][1], None)
            else:
                rec = (1, up, None, None)
            index[c] = len(order)
            order.append(c)
            records.append(rec)
        nearest[j] = index[c]
    for c in range(ncells):
        if c in index:
            continue
        rec = (1, len(order) - 1, None, None) if order else (0, None, None, None)
        index[c] = len(order)
        order.append(c)
        records.append(rec)
    return order, records


# ---------------------------------------------------------------------------
# ATTR, the attribute section, legacy arrays

TYPE_SIZES = [1, 1, 2, 2, 4, 4, 8, 8, 4, 8, 0]
TYPE_NAMES = ["int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
              "float32", "float64", "string"]
TYPE_FORMATS = "bBhHiIqQfd"


def read_description(r, coded):
    d = {"name": r.string().decode("utf-8", "replace"), "association": r.u8(), "type": r.u8(),
         "components": r.varint(), "role": r.varint() - 1, "app_type": r.varint()}
    check(d["association"] <= (1 if coded else 2), "association out of range")
    check(d["type"] <= (9 if coded else 10), "type out of range")
    check(1 <= d["components"] <= 4096, "components out of range")
    return d


def parse_attr(payload):
    r = Bytes(payload)
    out = []
    for _ in range(r.varint()):
        a = read_description(r, True)
        a["mode"] = r.u8()
        a["tolerance"] = r.f64()
        a["step"] = r.f64()
        a["max_error"] = r.f64()
        check(a["mode"] <= 1 and (a["step"] > 0) == (a["mode"] == 1), "impossible tolerance")
        check(a["step"] == 0 or a["type"] >= 8, "quantized integer attribute")
        out.append(a)
    check(r.remaining() == 0, "attribute table damaged")
    return out


def parse_section(section, frame, features):
    rate_caps = bool(features & 8192)
    velocity_rule = bool(features & 16384)
    trend_rule = bool(features & 131072)  # 2.11: predictor 7 on any attribute, a varint source, an f32 weight
    compact = bool(features & 65536)  # 2.10: varint stream sizes; loose arrays named by frame and entry
    lean = bool(features & 524288)  # 2.13: a shared stream; storage, predictor and rate cap in one byte
    kinematic = bool(features & 1048576)  # 2.14: head bit 7, predictor 7 reads its source's frame too
    r = Bytes(section)
    coded = []
    count = r.varint()
    shared = None
    if lean and count:
        size = r.varint()
        check(size == 0 or size >= 8, "shared attribute stream too short")
        shared = r.take(size)
    for index in range(count):
        storage = r.u8()
        value_tables = bool(features & 262144)  # 2.12: storage 2, ranks on a value table
        head = storage
        now = False
        if lean:
            storage, predictor, cap, now = head & 3, (head >> 2) & 7, 5 + ((head >> 5) & 3), bool(head & 0x80)
            check((not now or (kinematic and trend_rule and predictor == 7)) and cap <= 7 and (cap == 5 or rate_caps),
                  "attribute head out of range")
            check(storage != 1 or head == 1, "attribute head out of range")
        check(storage <= (2 if value_tables else 1), "storage out of range")
        entry = {"storage": storage, "shared": shared}  # 2.13: the frame's shared stream (None before)
        if storage in (0, 2):
            entry["predictor"] = predictor if lean else r.u8()
            entry["weights"] = (r.u8(), r.u8()) if entry["predictor"] == 4 else (0, 0)
            if entry["predictor"] == 7 and (velocity_rule or trend_rule):  # 2.8: the velocity rule's source and weight
                entry["source"] = r.varint() if trend_rule else r.u32()
                entry["weight"] = r.f32() if trend_rule else r.f64()
                check(entry["source"] < count and math.isfinite(entry["weight"]), "velocity rule damaged")
                if now:  # 2.14: the weight of the source's values in this frame (an f32: bit 17 is set)
                    entry["now_weight"] = r.f32()
                    check(entry["source"] != index and math.isfinite(entry["now_weight"]), "velocity rule damaged")
            entry["now"] = now
            entry["rate_cap"] = cap if lean else r.u8() if rate_caps else 5
            check(5 <= entry["rate_cap"] <= 7, "rate cap out of range")
            streams = []
            for _ in range(r.varint()):
                size = r.varint() if compact else r.u32()
                check(size >= 8, "attribute stream too short")
                streams.append(r.take(size))
            entry["streams"] = streams
            if storage == 2:
                # The table's length, then its streams: one below 4096 values (compact frames), else two.
                entry["table_values"] = r.varint()
                check(entry["table_values"] >= 1, "value table damaged")
                table_streams = []
                for _ in range(1 if compact and entry["table_values"] < 4096 else 2):
                    size = r.varint() if compact else r.u32()
                    check(size >= 8, "attribute stream too short")
                    table_streams.append(r.take(size))
                entry["table_streams"] = table_streams
        coded.append(entry)
    loose = []
    for _ in range(r.varint()):
        if compact:
            stored = r.u8()
            check(stored <= 1, "loose storage out of range")
            if stored == 1:
                a = {"frame": r.varint(), "entry": r.varint()}
                check(a["frame"] < frame, "loose array refers to a later frame")
                loose.append(a)
                continue
        a = read_description(r, False)
        a["tuples"] = r.varint()
        if not compact:
            stored = r.u8()
            check(stored <= 1, "loose storage out of range")
        if stored == 1:
            a["frame"] = r.varint()
            check(a["frame"] < frame, "loose array refers to a later frame")
        elif a["type"] == 10:
            a["strings"] = [r.string().decode("utf-8", "replace")
                            for _ in range(a["tuples"] * a["components"])]
        else:
            a["values"] = bytes(r.take(a["tuples"] * a["components"] * TYPE_SIZES[a["type"]]))
        loose.append(a)
    check(r.remaining() == 0, "attribute section damaged")
    return coded, loose


LEGACY_TYPES = {2: 0, 15: 0, 3: 1, 4: 2, 5: 3, 6: 4, 7: 5, 8: 6, 12: 6, 16: 6, 9: 7, 17: 7, 10: 8, 11: 9}


def parse_legacy_arrays(extra, frame_zero):
    out = []
    if not extra:
        return out
    r = Bytes(extra)
    check(r.u8() == 1, "unsupported legacy array version")
    for _ in range(r.varint()):
        association, storage = r.u8(), r.u8()
        name = r.string().decode("utf-8", "replace")
        role = r.u8() - 1
        code = r.varint()
        components = r.varint()
        tuples = r.varint()
        check(association <= 2 and storage <= 1 and 1 <= components <= 4096, "legacy array header")
        if storage == 1:
            match = [z for z in (frame_zero or []) if z["name"] == name and z["association"] == association]
            check(match, "legacy array missing from frame 0")
            out.append(match[-1])
            continue
        check(code in LEGACY_TYPES, "legacy array type")
        t = LEGACY_TYPES[code]
        out.append({"name": name, "association": association, "type": t, "components": components,
                    "role": role, "app_type": code, "tuples": tuples,
                    "values": bytes(r.take(tuples * components * TYPE_SIZES[t]))})
    return out


# ---------------------------------------------------------------------------
# Coders of the frames

class PositionCoder:
    """The frame codec: 540 contexts of an 8-ary and a 16-ary model."""

    def __init__(self, records):
        self.records = records
        self.reset()

    def reset(self):
        self.low = [Model(8) for _ in range(540)]
        self.high = [Model(16) for _ in range(540)]
        self.memory = [0] * (3 * (len(self.records) + 1))

    def predict(self, predictor, i, rec, cur, prev):
        level, a, b, o = rec
        out = []
        for k in range(3):
            if predictor == 0:  # space
                if level == 3:
                    p = cur[3 * a + k] + cur[3 * b + k] - cur[3 * o + k]
                elif level == 2:
                    p = (cur[3 * a + k] + cur[3 * b + k]) >> 1
                elif level == 1:
                    p = cur[3 * a + k]
                else:
                    p = cur[3 * (i - 1) + k] if i else 0
            elif predictor == 1:  # time
                p = prev[3 * i + k]
            else:  # ELP (Replica falls back to it)
                d = lambda x: cur[3 * x + k] - prev[3 * x + k]
                if level == 3:
                    p = prev[3 * i + k] + d(a) + d(b) - d(o)
                elif level == 2:
                    p = prev[3 * i + k] + ((d(a) + d(b)) >> 1)
                elif level == 1:
                    p = prev[3 * i + k] + d(a)
                else:
                    p = prev[3 * i + k]
            out.append(wrap32(p))
        if predictor == 3 and level == 3:
            rep = replica(i, a, b, o, cur, prev)
            if rep is not None:
                out = [wrap32(p) for p in rep]
        return out

    def decode(self, coders, predictor, cur, prev, range_coded=False):
        n = len(self.records)
        sentinel = n
        mem = self.memory
        for i, rec in enumerate(self.records):
            level, a, b, o = rec
            p = self.predict(predictor, i, rec, cur, prev)
            ma, mb = memory_neighbours(rec, sentinel)
            group = 0 if level == 3 else 270
            for k in range(3):
                ctx = group + 90 * k + within_context(mem[3 * i + k], mem[3 * ma + k], mem[3 * mb + k])
                if range_coded:
                    rc, bits = coders[k]
                    r, cs = residual_range(rc, bits, self.low[ctx], self.high[ctx])
                else:
                    r, cs = residual_rans(coders[k], self.low[ctx], self.high[ctx])
                cur[3 * i + k] = wrap32(p[k] + r)
                mem[3 * i + k] = cs


def replica(i, a, b, o, cur, prev):
    """The Replica rule of FORMAT.md; None when the ELP rule applies."""
    def vec(vals, x, y):
        return [float(vals[3 * x + k] - vals[3 * y + k]) for k in range(3)]

    A, B, D = vec(prev, a, o), vec(prev, b, o), vec(prev, i, o)
    A2, B2 = vec(cur, a, o), vec(cur, b, o)

    frame = replica_local_frame(A, B, D, A2, B2)
    if frame is None:
        return None
    alpha, beta, gamma, N2, scale = frame
    limit = 1099511627776.0
    out = []
    for k in range(3):
        p = float(cur[3 * o + k]) + alpha * A2[k] + beta * B2[k] + gamma * (N2[k] * scale) + 0.5
        if not p > -limit:
            p = -limit
        if not p < limit:
            p = limit
        out.append(math.floor(p))
    return out


def mean64(x, y):
    return (x >> 1) + (y >> 1) + (x & y & 1)


class AttributeCoder:
    """The attribute codec: 720 contexts, length and top-bit models per group;
    with neighbour_contexts (2.5), 15 rows of 65 length models per group and
    81 sign models per group and neighbourhood kind; with rate_caps (2.7),
    1800 low models (the previous component's class too) and 896 high ones
    (the element's whole class and its neighbours' against it), and a rate
    cap a frame; with still_blocks (2.9), a still symbol per block of 16
    elements and component, from 16 models."""

    def __init__(self, records, components, features, value_type, step):
        self.records = records
        self.C = components
        self.neighbour_contexts = bool(features & 1024)
        self.value_floats = lossless_floats(value_type, step)  # what the Replica rule reads
        self.float_bits = self.value_floats if features & 2048 else None  # when predictor 5 may code it
        self.replica = bool(features & 4096) and components == 3  # predictor 6
        self.rate_caps = bool(features & 8192)
        # predictor 7: three components (2.8), any with the trend rule (2.11)
        self.velocity = (bool(features & 16384) and components == 3) or bool(features & 131072)
        self.still_blocks = bool(features & 32768)
        self.compact = bool(features & 65536)
        self.reset()

    def reset(self):
        self.low = [Model(8) for _ in range(1800 if self.rate_caps else 720)]
        self.high = [Model(16) for _ in range(896 if self.rate_caps else 720)]
        self.cap = 5
        self.memory = [0] * (self.C * (len(self.records) + 1))
        self.last_length = [0] * (self.C * (len(self.records) + 1))  # and the sentinel's
        self.groups = []
        for _ in range(4):
            lengths = [(Model(4), [Model(16) for _ in range(4)]) for _ in range(15 * 65)]
            self.groups.append((lengths, [Model(2) for _ in range(65)], [Model(2) for _ in range(15)]))
        self.signs = [Model(2) for _ in range(4 * 2 * 81)]
        self.still = [Model(2) for _ in range(16)]
        self.still_memory = [0] * (self.C * ((len(self.records) + 15) // 16))  # S of each block, last time

    def set_cap(self, cap):
        if cap == self.cap:
            return
        self.cap = cap
        models = self.low + self.high + self.signs + self.still
        for lengths, by_length, by_class in self.groups:
            models += by_length + by_class
            for quarter, within in lengths:
                models += [quarter] + within
        for m in models:
            m.set_cap(cap)

    def contexts(self, level, bucket, own, a, b, previous):
        """(low, high) model indices (FORMAT.md, attribute residuals)."""
        within = within_context(own, a, b)
        if not self.rate_caps:
            ctx = (0 if level == 3 else 360) + 90 * bucket + within
            return ctx, ctx
        low = (0 if level == 3 else 900) + within
        if bucket > 0:
            c = previous & 15
            low += 90 * (1 + 3 * (bucket - 1) + (0 if c == 0 else 1 if c <= 2 else 2))
        near = max(-3, min(3, max(a & 15, b & 15) - (own & 15)))
        high = (0 if level == 3 else 448) + 112 * bucket + 7 * (own & 15) + 3 + near
        return low, high

    def space(self, level, a, b, o, vals, i, k):
        C = self.C
        if level == 3:
            return wrap64(vals[a * C + k] + vals[b * C + k] - vals[o * C + k])
        if level == 2:
            return mean64(vals[a * C + k], vals[b * C + k])
        if level == 1:
            return vals[a * C + k]
        return vals[(i - 1) * C + k] if i else 0

    def predict(self, predictor, weights, rec, cur, prev, i, k):
        level, a, b, o = rec
        C = self.C
        if predictor == 0:
            return self.space(level, a, b, o, cur, i, k)
        if predictor == 5:
            space = self.space(level, a, b, o, cur, i, k)
            if level != 3:
                return space
            return ratio_rule(self.float_bits, cur[a * C + k], cur[b * C + k], cur[o * C + k], space)
        before = prev[i * C + k]
        if predictor == 1:
            return before
        if predictor == 4:
            s = self.space(level, a, b, o, cur, i, k)
            s0 = self.space(level, a, b, o, prev, i, k)
            A, B = weights
            return wrap64(before + ((A * (s - s0) + B * (s - before)) >> 4))
        d = lambda x: wrap64(cur[x * C + k] - prev[x * C + k])
        if level == 3:
            if predictor == 2:
                return wrap64(before + d(a) + d(b) - d(o))
            return wrap64(before + mean64(d(a), d(b)))
        if level == 2:
            return wrap64(before + mean64(d(a), d(b)))
        if level == 1:
            return wrap64(before + d(a))
        return before

    def on_one_stream(self):
        """2.10 (compact frames): fewer than 4096 values a frame are coded on one stream."""
        return self.compact and self.C * len(self.records) < 4096

    def decode(self, entry, prev, out, offsets=None, shared=None):
        """shared (2.13): the frame's shared stream (a Rans), which goes on to
        the next attribute; its caller checks that it ends with the last."""
        C = self.C
        n = len(self.records)
        nstreams = 2 if C == 1 else C
        single = self.on_one_stream()
        if shared is not None:
            check(single and not entry["streams"], "wrong number of attribute streams")
        else:
            check(len(entry["streams"]) == (1 if single else nstreams), "wrong number of attribute streams")
        predictor, weights = entry["predictor"], entry["weights"]
        ATTRIBUTE_PREDICTORS_SEEN.add(predictor)
        check((predictor <= 4 or (predictor == 5 and self.float_bits) or (predictor == 6 and self.replica) or
               (predictor == 7 and self.velocity and prev is not None and offsets is not None))
              and max(weights) <= 32, "unknown attribute predictor")
        check(entry["rate_cap"] == 5 or self.rate_caps, "rate cap without its feature")
        RATE_CAPS_SEEN.add(entry["rate_cap"])
        self.set_cap(entry["rate_cap"])
        if prev is None:
            prev = [0] * (C * n)
        coders = [shared] if shared is not None else [Rans(s) for s in entry["streams"]]
        mem = self.memory
        sentinel = n
        still = [0] * C  # the S of the block, per component
        for i, rec in enumerate(self.records):
            level, a, b, o = rec
            if self.still_blocks and i % 16 == 0:
                for k in range(C):
                    j = (i // 16) * C + k
                    model = self.still[4 * min(k, 3) + 2 * still[k] + self.still_memory[j]]
                    still[k] = (coders[0] if C == 1 or single else coders[k]).decode(model)
                    self.still_memory[j] = still[k]
                    STILL_BLOCKS_SEEN[still[k]] += 1
            ma, mb = memory_neighbours(rec, sentinel)
            group = 0 if level == 3 else 360
            if predictor == 6:
                rep = replica_rule(self.value_floats, out, prev, a, b, o, i) if level == 3 else None
                if rep is not None:  # the rule applied (it reads floats or integers)
                    REPLICA_VALUES_SEEN.add(self.value_floats)
                if rep is None:
                    rep = [self.predict(2, weights, rec, out, prev, i, k) for k in range(3)]
            for k in range(C):
                if predictor == 7:
                    p = wrap64(prev[i * C + k] + offsets[i * C + k])
                else:
                    p = rep[k] if predictor == 6 else self.predict(predictor, weights, rec, out, prev, i, k)
                bucket = min(k, 3)
                at = i * C + k
                if self.still_blocks and still[k]:  # the residual 0, not coded
                    out[at] = p
                    mem[at] = 0
                    self.last_length[at] = 0
                    continue
                low, high = self.contexts(level, bucket, mem[at], mem[ma * C + k], mem[mb * C + k],
                                          mem[at - 1] if k else 0)
                st = coders[0] if single else coders[i % 2] if C == 1 else coders[k]
                def large():
                    ll = self.last_length
                    lctx = length_context(self.neighbour_contexts, ll[at], ll[ma * C + k], ll[mb * C + k])
                    if not self.neighbour_contexts:
                        return lctx, None
                    side = 0
                    if level != 0:
                        alt = prev[at] if predictor == 0 else self.space(level, a, b, o, out, i, k)
                        d = wrap64(alt - p)
                        side = 0 if d == 0 else 1 if d > 0 else 2
                    sctx = sign_context(side, mem[at], mem[ma * C + k], mem[mb * C + k])
                    return lctx, self.signs[(bucket * 2 + (1 if group else 0)) * 81 + sctx]
                r, cs = residual_attribute(st, self.low[low], self.high[high], self.groups[bucket],
                                           self.last_length, at, large)
                out[at] = wrap64(p + r)
                mem[at] = cs
        if shared is None:
            check(all(c.finished() for c in coders), "attribute stream not read whole")


def decode_on_value_table(entry, coder, features, value_type, shared=None):
    """2.12: the frame's distinct values, sorted, coded as a one-component
    attribute of their own (fresh models, each predicted by the one before,
    rate cap 5); then the values' ranks in it, coded by the space rule
    without a reference."""
    count = entry["table_values"]
    check(count <= coder.C * len(coder.records), "value table damaged")
    check(entry["predictor"] == 0, "value table damaged")
    table = [0] * count
    table_coder = AttributeCoder([(0, 0, 0, 0)] * count, 1, features, 4, 0.0)
    table_coder.decode({"streams": entry["table_streams"], "predictor": 0, "weights": (0, 0), "rate_cap": 5},
                       None, table)
    check(all(x < y for x, y in zip(table, table[1:])), "value table out of order")
    ranks = [0] * (coder.C * len(coder.records))
    coder.decode(entry, None, ranks, shared=shared)
    out = []
    for rank in ranks:
        check(0 <= rank < count, "a rank past its value table")
        out.append(table[rank])
    VALUE_TABLES_SEEN.add((value_type, count))
    return out


# ---------------------------------------------------------------------------
# Values from integers (for comparison with a decoder that gives values)

def ordered_float_code(bits, width):
    s = as_signed(bits, width)
    return s if s >= 0 else s ^ ((1 << (width - 1)) - 1)


def attribute_number(code, attribute):
    """What a decoder gives back for an integer, as a float (the velocity
    rule's source)."""
    t = attribute["type"]
    if attribute.get("step", 0) > 0 or t >= 8:
        bits = value_bits(code, attribute)
        if t == 8:
            return struct.unpack("<f", struct.pack("<I", bits))[0]
        return struct.unpack("<d", struct.pack("<Q", bits))[0]
    return float(code & ((1 << 64) - 1)) if t == 7 else float(code)


def plain(v):
    """Zero or normal (a double)."""
    return v == 0 or (math.isfinite(v) and abs(v) >= 2.0 ** -1022)


def trend_numbers(floats, before, earlier):
    """The trend rule's source (2.11): the change from `earlier` to `before`,
    on steps (floats None) the codes' difference, on floats (32 or 64) the
    floats' difference, 0 where either float (of its own type) or the
    difference (a double) is neither zero nor normal."""
    if floats is None:
        return [float(wrap64(b - e)) for b, e in zip(before, earlier)]
    mask = (1 << floats) - 1
    exponent_bits, mantissa_bits = (8, 23) if floats == 32 else (11, 52)
    fmt = ("<I", "<f") if floats == 32 else ("<Q", "<d")

    def value(code):
        """The float, or None when it is neither zero nor normal."""
        bits = ordered_float_code(code, floats) & mask
        exponent = (bits >> mantissa_bits) & ((1 << exponent_bits) - 1)
        if exponent == (1 << exponent_bits) - 1 or (exponent == 0 and bits & ((1 << mantissa_bits) - 1)):
            return None
        return struct.unpack(fmt[1], struct.pack(fmt[0], bits))[0]
    out = []
    for b, e in zip(before, earlier):
        vb, ve = value(b), value(e)
        d = 0.0 if vb is None or ve is None else vb - ve
        out.append(d if plain(d) else 0.0)
    return out


def kinematic_numbers(before, now, weight, now_weight):
    """The kinematic rule's numbers (2.14): W u' + W_now u, each product 0
    where its input or it is neither zero nor normal."""
    def product(w, u):
        if not plain(u):
            return 0.0
        p = w * u
        return p if plain(p) else 0.0
    return [product(weight, b) + product(now_weight, n) for b, n in zip(before, now)]


def velocity_offsets(floats, prev, numbers, weight):
    """The velocity rule's offsets p - v' (mod 2^64): on steps (floats None)
    round(W u), 0 where not finite or not below 2^62; on floats (32 or 64)
    the ordered bits of v' + W u, 0 where v', W u, the sum or its float is
    neither zero nor normal."""
    out = []
    for code, u in zip(prev, numbers):
        d = weight * u
        if floats is None:
            out.append(int(math.floor(d + 0.5)) if abs(d) < 2.0 ** 62 else 0)
            continue
        width = floats
        bits = ordered_float_code(code, width) & ((1 << width) - 1)
        before = struct.unpack("<f", struct.pack("<I", bits))[0] if width == 32 else \
            struct.unpack("<d", struct.pack("<Q", bits))[0]
        offset = 0
        x = before + d
        before_plain = before == 0 or abs(before) >= (2.0 ** -126 if width == 32 else 2.0 ** -1022)
        if before_plain and plain(d) and plain(x):
            if width == 32:
                try:
                    f = struct.unpack("<f", struct.pack("<f", x))[0]  # to nearest, ties to even
                except OverflowError:
                    f = None
                if f is not None and (f == 0 or abs(f) >= 2.0 ** -126):
                    fb = struct.unpack("<I", struct.pack("<f", f))[0]
                    offset = wrap64(ordered_float_code(fb, 32) - code)
            else:
                xb = struct.unpack("<Q", struct.pack("<d", x))[0]
                offset = wrap64(ordered_float_code(xb, 64) - code)
        out.append(offset)
    return out


def value_bits(code, attribute):
    """The value's bit pattern (an unsigned integer of the type's width)."""
    t = attribute["type"]
    width = 8 * TYPE_SIZES[t]
    if attribute.get("step", 0) > 0:
        v = float(code) * attribute["step"]
        if t == 8:
            f = numpy.float32(v) if numpy is not None else struct.unpack("<f", struct.pack("<f", v))[0]
            return struct.unpack("<I", struct.pack("<f", f))[0]
        return struct.unpack("<Q", struct.pack("<d", v))[0]
    if t >= 8:
        return ordered_float_code(code, width) & ((1 << width) - 1)
    return code & ((1 << width) - 1)


# ---------------------------------------------------------------------------
# The file

def decode(data):
    data = bytes(data)
    check(data[:8] == MAGIC, "bad magic")
    major = int.from_bytes(data[8:10], "little")
    minor = int.from_bytes(data[10:12], "little")
    check(major in (1, 2), "unknown major version")
    offset = 16
    head = conn_payload = cels = attr = piece_table = None
    piece_headers = []
    extra_chunks = {}
    first_frame = None
    while offset < len(data):
        tag = data[offset:offset + 4].decode("latin-1")
        if tag in ("FRAM", "INDX", "TAIL"):
            first_frame = offset
            break
        tag, payload, offset = read_chunk(data, offset)
        if tag == "HEAD":
            head = parse_head(payload)
        elif tag == "CONN":
            check(head is not None, "CONN before HEAD")
            conn_payload = payload
        elif tag == "CELS":
            cels = payload
        elif tag == "ATTR":
            attr = payload
        elif tag == "PIEC":
            piece_table = payload
        elif tag == "PHDR":
            piece_headers.append(payload)
        else:
            extra_chunks[tag] = payload
    if first_frame is None:
        first_frame = offset
    if head is not None and head["features"] & 128:
        check(piece_table is not None, "PIEC missing")
        return decode_pieces(data, head, piece_table, piece_headers, first_frame)
    check(head is not None and conn_payload is not None, "HEAD or CONN missing")
    features = head["features"]
    check(major == 2 or features == 0, "1.0 file with feature bits")

    # Frames: through the index when the file has its trailer, else a scan.
    frames = []
    times = copies = None
    if len(data) >= 16 + 28 and data[-28:-24] == b"TAIL":
        tag, payload, _ = read_chunk(data, len(data) - 28)
        check(len(payload) == 16 and payload[8:] == b"DPKINDEX", "trailer damaged")
        index_at = int.from_bytes(payload[:8], "little")
        tag, payload, _ = read_chunk(data, index_at)
        check(tag == "INDX", "trailer does not point at the index")
        times, offsets, copies, end = parse_index(payload, first_frame)
        check(end == index_at, "the index does not follow the last frame")
        for at in offsets:
            tag, payload, _ = read_chunk(data, at)
            check(tag == "FRAM", "index names a chunk that is not a frame")
            frames.append(parse_frame(payload, bool(features & 4), bool(features & 65536)))
    else:
        at = first_frame
        while at < len(data) and data[at:at + 4] == b"FRAM":
            try:
                tag, payload, nxt = read_chunk(data, at)
                frames.append(parse_frame(payload, bool(features & 4), bool(features & 65536)))
            except FormatError:
                break
            at = nxt
    for g, f in enumerate(frames):
        check(f["index"] == g, "frame out of place")
        check(bool(f["flags"] & 1) == is_keyframe(head, g), "keyframe flag does not match HEAD")
        check(g == 0 or f["time"] > frames[g - 1]["time"], "times do not increase")
        if times is not None:
            check(f["time"] == times[g] and f["copy_of"] == copies.get(g), "frame does not match the index")
        if f["copy_of"] is not None:
            src = f["copy_of"]
            check(not is_keyframe(head, g) and frames[src]["copy_of"] is None, "copy malformed")

    layout = "adjacent" if features & 32 else "input" if features & 2 else "walk"
    check(not features & (256 | 512) or features & (2 | 32), "number runs or order contexts without an input-order layout")
    conn = decode_conn(conn_payload, head["vertices"], head["triangles"], layout, bool(features & 256),
                       bool(features & 512))
    order, records = coding_order(conn, head["vertices"])
    triangles = conn["triangles"]

    if features & 16:
        check(cels is not None, "CELS missing")
        cells = restore_cells(cels, triangles, head["vertices"], False)
    elif "CELL" in extra_chunks:
        cells = restore_cells(extra_chunks["CELL"], triangles, head["vertices"], True)
    else:
        cells = {"verts": [], "lines": [], "polys": [list(t) for t in triangles], "strips": []}

    lossless = bool(features & 8)
    auto = bool(features & 64)
    in_section = lossless or auto
    attributes = parse_attr(attr) if features & 4 else []
    check(not features & 4 or attr is not None, "ATTR missing")
    coders = []  # (attribute description, coder, input order)
    if in_section:
        ptype = 4 if auto else (9 if head["point_type"] == 1 else 8)
        coders.append(({"name": "points", "type": ptype, "components": 3, "step": 0.0, "association": 0},
                       AttributeCoder(records, 3, features, ptype, 0.0),
                       order))
    cell_coding = None
    if any(a["association"] == 1 for a in attributes):
        cell_coding = cell_order(conn, triangle_cells(cells), num_cells(cells))
    for a in attributes:
        o, rec = (order, records) if a["association"] == 0 else cell_coding
        coders.append((a, AttributeCoder(rec, a["components"], features, a["type"], a["step"]), o))

    positions = PositionCoder(records)
    predictor = head["predictor"]
    n = len(order)
    held = []  # per frame: (positions in coding order, [attribute integers in coding order])
    out_frames = []
    legacy_zero = None
    for g, f in enumerate(frames):
        if f["copy_of"] is not None:
            held.append(held[f["copy_of"]])
        else:
            keyframe = is_keyframe(head, g)
            fresh = keyframe or (g > 0 and frames[g - 1]["copy_of"] is not None)
            r = f["reference"]
            if fresh:
                run_start = g
            if f["flags"] & 4:
                check(features & 1 and not fresh and g - r <= head["window"], "reference out of reach")
                restart = g
                while not (is_keyframe(head, restart) or frames[restart - 1]["copy_of"] is not None):
                    restart -= 1
                check(r >= restart, "reference before the run's fresh start")
            streams = f["streams"]
            if in_section:
                check(len(streams) == 0, "wrong number of streams")
                cur = None
            else:
                if fresh:
                    positions.reset()
                prev = None if keyframe else held[r][0]
                cur = [0] * (3 * n)
                if major == 1:
                    check(len(streams) == 6, "wrong number of streams")
                    axes = [(RangeDecoder(streams[k]), RawBits(streams[3 + k])) for k in range(3)]
                    positions.decode(axes, 0 if keyframe else predictor, cur, prev, range_coded=True)
                    check(all(not rc.overran() and not b.overran() for rc, b in axes), "frame data damaged")
                else:
                    check(len(streams) == 3, "wrong number of streams")
                    axes = [Rans(s) for s in streams]
                    positions.decode(axes, 0 if keyframe else (2 if predictor == 4 else predictor), cur, prev)
                    check(all(a.finished() for a in axes), "frame data damaged")
            values = []
            if features & 4:
                coded, _ = parse_section(f["section"], g, features)
                check(len(coded) == len(coders), "frame holds the wrong number of attributes")
                # 2.13: the attributes on one stream each share the frame's, in order.
                lean = bool(features & 524288)
                shared = Rans(coded[0]["shared"]) if lean and coded and coded[0]["shared"] else None
                shared_used = False
                # 2.14: the kinematic rule's targets decode after the others.
                values = [None] * len(coders)
                targets = [i for i, e in enumerate(coded) if e["storage"] != 1 and e.get("now")]
                for index in [i for i in range(len(coders)) if i not in targets] + targets:
                    (a, coder, _), entry = coders[index], coded[index]
                    member = lean and coder.on_one_stream() and entry["storage"] != 1
                    if member:
                        check(shared is not None, "shared attribute stream missing")
                        shared_used = True
                        SHARED_STREAMS_SEEN[0] += 1
                    if fresh:
                        coder.reset()
                    prev = None if keyframe else held[r][1][index]
                    if entry["storage"] == 1:
                        check(prev is not None, "a keyframe's attribute refers to an earlier frame")
                        values[index] = prev
                        continue
                    vals = [0] * (a["components"] * len(coder.records))
                    offsets = None
                    if (entry["storage"] == 0 and entry["predictor"] == 7 and "source" in entry and prev is not None
                            and entry["source"] == index and features & 131072):
                        # 2.11, the trend rule: the change from the frame before the reference, in this run.
                        check(r - 1 >= run_start, "the trend rule reaches before the run's fresh start")
                        TRENDS_SEEN.add(coder.value_floats)
                        offsets = velocity_offsets(coder.value_floats, prev,
                                                   trend_numbers(coder.value_floats, prev, held[r - 1][1][index]),
                                                   entry["weight"])
                    elif entry["storage"] == 0 and entry["predictor"] == 7 and "source" in entry and prev is not None:
                        source = coders[entry["source"]][0]
                        check(entry["source"] != index and source["components"] == 3 and source["association"] == 0
                              and a["association"] == 0, "the velocity rule names a source it cannot read")
                        driving = held[r][1][entry["source"]]
                        VELOCITY_TARGETS_SEEN.add(coder.value_floats)
                        numbers = [attribute_number(c, source) for c in driving]
                        weight = entry["weight"]
                        if entry["now"]:
                            # 2.14: the source decoded in this frame too, on the same kind of stream.
                            source_coder = coders[entry["source"]][1]
                            check(entry["source"] not in targets and source_coder.on_one_stream() ==
                                  coder.on_one_stream(), "the kinematic rule names a source it cannot read")
                            KINEMATIC_SEEN[0] += 1
                            numbers = kinematic_numbers(numbers, [attribute_number(c, source) for c in
                                                                  values[entry["source"]]],
                                                        weight, entry["now_weight"])
                            weight = 1.0
                        offsets = velocity_offsets(coder.value_floats, prev, numbers, weight)
                    if entry["storage"] == 2:
                        vals = decode_on_value_table(entry, coder, features, a["type"], shared if member else None)
                    else:
                        coder.decode(entry, prev, vals, offsets, shared if member else None)
                    values[index] = vals
                if lean and coded:
                    check(shared.finished() if shared_used else not coded[0]["shared"],
                          "shared attribute stream damaged")
            if in_section:
                cur = values[0]
                if auto:
                    cur = [wrap32(v) for v in cur]
            held.append((cur, values))
        cur, values = held[g]
        # Output in input order.
        pos = [0] * (3 * head["vertices"])
        for i, v in enumerate(order):
            pos[3 * v:3 * v + 3] = cur[3 * i:3 * i + 3]
        frame_out = {"positions": pos, "attributes": [], "attribute_bits": []}
        for (a, coder, o), vals in zip(coders[1 if in_section else 0:], values[1 if in_section else 0:]):
            C = a["components"]
            codes = [0] * (C * len(o))
            for i, e in enumerate(o):
                codes[C * e:C * e + C] = vals[C * i:C * i + C]
            frame_out["attributes"].append(codes)
            frame_out["attribute_bits"].append([value_bits(c, a) for c in codes])
        # Loose arrays: the section's, or format 2.0's VTK arrays in E.
        if features & 4:
            _, loose = parse_section(f["section"], g, features)
            arrays = []
            for e in loose:
                if "frame" in e:
                    _, there = parse_section(frames[e["frame"]]["section"], e["frame"], features)
                    if "entry" in e:  # 2.10: the entry of that frame's list, stored there
                        match = [t for j, t in enumerate(there) if j == e["entry"] and "frame" not in t]
                    else:
                        match = [t for t in there if "frame" not in t and t["name"] == e["name"]
                                 and t["association"] == e["association"]]
                    check(match, "loose array refers to a frame that lacks it")
                    e = match[0]
                arrays.append(e)
        else:
            if legacy_zero is None:
                legacy_zero = parse_legacy_arrays(frames[0]["extra"], None)
            arrays = legacy_zero if g == 0 else parse_legacy_arrays(f["extra"], legacy_zero)
        frame_out["loose"] = [loose_json(e) for e in arrays]
        out_frames.append(frame_out)

    return {
        "version": [major, minor],
        "header": head,
        "lossless": lossless,
        "auto_positions": auto,
        "triangles": [v for t in triangles for v in t],
        "times": [f["time"] for f in frames],
        "copies": {str(g): f["copy_of"] for g, f in enumerate(frames) if f["copy_of"] is not None},
        "references": {str(g): f["reference"] for g, f in enumerate(frames) if f["flags"] & 4},
        "cells": cells,
        "attributes": [{"name": a["name"], "association": a["association"], "type": TYPE_NAMES[a["type"]],
                        "components": a["components"], "step": a["step"]} for a in attributes],
        "frames": out_frames,
    }


def read_runs(r, limit):
    """Ascending numbers written as runs (PIEC)."""
    out = []
    end = 0
    for _ in range(r.varint()):
        start = end + r.varint()
        length = r.varint() + 1
        check(start + length <= limit, "piece numbers out of range")
        out.extend(range(start, start + length))
        end = start + length
    return out


def chunk_bytes(tag, payload):
    head = tag_of(tag).to_bytes(4, "little") + len(payload).to_bytes(4, "little") + payload
    return head + (zlib.crc32(head) & 0xFFFFFFFF).to_bytes(4, "little")


def varint_bytes(v):
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


def fan(cells):
    """The codec's triangles of a set of cells (CELS: polygons fanned, strips split)."""
    out = []
    for p in cells["polys"]:
        for i in range(1, len(p) - 1):
            out.append((p[0], p[i], p[i + 1]))
    for s in cells["strips"]:
        for i in range(len(s) - 2):
            out.append(strip_triangle(s, i))
    return out


def read_piece_index(data, P, first_frame, compact):
    """PIDX through the trailer; for a writer that stopped early, the frames
    whose P chunks are whole, in order. Gives times, per frame the P
    (offset, length), and the copies by (frame, piece)."""
    chunks, copies = [], {}
    if len(data) >= 16 + 28 and data[-28:-24] == b"TAIL":
        _, payload, _ = read_chunk(data, len(data) - 28)
        index_at = int.from_bytes(payload[:8], "little")
        tag, payload, _ = read_chunk(data, index_at)
        check(tag == "PIDX", "trailer does not point at the piece index")
        x = Bytes(payload)
        check(x.u32() == P, "piece index: pieces")
        F = x.u32()
        times = read_times(x, F)
        at = first_frame
        for _ in range(F):
            frame = []
            for _ in range(P):
                n = x.varint()
                frame.append((at, n))
                at += n
            chunks.append(frame)
        for _ in range(x.varint()):
            i, source = x.varint(), x.varint()
            check(source < i // P, "piece index copy malformed")
            copies[(i // P, i % P)] = source
        check(x.remaining() == 0 and at == index_at, "piece index size mismatch")
        return times, chunks, copies
    times = []
    at = first_frame
    while True:
        frame, found = [], {}
        try:
            for k in range(P):
                tag, payload, nxt = read_chunk(data, at)
                check(tag == "FRAM", "not a frame")
                f = parse_frame(payload, True, compact)
                check(f["index"] == len(times) and (k == 0 or f["time"] == time_of), "frame out of place")
                time_of = f["time"]
                if f["copy_of"] is not None:
                    found[(len(times), k)] = f["copy_of"]
                frame.append((at, nxt - at))
                at = nxt
        except FormatError:
            return times, chunks, copies
        if times and not time_of > times[-1]:
            return times, chunks, copies
        copies.update(found)
        times.append(time_of)
        chunks.append(frame)


def piece_file(data, header, times, chunks, copies, k):
    """Piece k as an ordinary file: preamble, its PHDR's chunks, its frames,
    an INDX and a TAIL."""
    check(int.from_bytes(header[:4], "little") == k, "piece headers out of order")
    body = bytearray(MAGIC + (2).to_bytes(2, "little") + (1).to_bytes(2, "little") + bytes(4) + header[4:])
    lengths = []
    for frame in chunks:
        offset, n = frame[k]
        body += data[offset:offset + n]
        lengths.append(n)
    index = bytearray(len(times).to_bytes(4, "little") + b"\x00")
    for t in times:
        index += struct.pack("<d", t)
    for n in lengths:
        index += varint_bytes(n)
    own = sorted((f, s) for (f, j), s in copies.items() if j == k)
    index += len(own).to_bytes(4, "little")
    for f, src in own:
        index += varint_bytes(f) + varint_bytes(src)
    index_at = len(body)
    body += chunk_bytes("INDX", bytes(index))
    body += chunk_bytes("TAIL", index_at.to_bytes(8, "little") + b"DPKINDEX")
    return bytes(body)


def decode_pieces(data, head, piece_table, piece_headers, first_frame):
    """A file of pieces (feature bit 7): each piece decoded as an ordinary
    file, the results put together."""
    r = Bytes(piece_table)
    P, N = r.u32(), r.u32()
    counts = [r.u64() for _ in range(4)]
    check(1 <= P <= 4096 and N == head["vertices"], "piece table malformed")
    layouts = [(read_runs(r, N), read_runs(r, sum(counts))) for _ in range(P)]
    check(r.remaining() == 0, "piece table size mismatch")
    check(len(piece_headers) == P, "piece headers missing")
    times, chunks, copies = read_piece_index(data, P, first_frame, bool(head["features"] & 65536))
    results = [decode(piece_file(data, piece_headers[k], times, chunks, copies, k)) for k in range(P)]
    # The whole: each point from the first piece that holds it, each cell
    # from its piece.
    owner = [None] * N
    for k, (points, _) in enumerate(layouts):
        for i, g in enumerate(points):
            if owner[g] is None:
                owner[g] = (k, i)
    check(all(o is not None for o in owner), "a point is in no piece")
    ncells = sum(counts)
    cell_of = [None] * ncells
    for k, (_, cells) in enumerate(layouts):
        for i, c in enumerate(cells):
            check(cell_of[c] is None, "a cell is in two pieces")
            cell_of[c] = (k, i)
    check(all(c is not None for c in cell_of), "a cell is in no piece")
    kinds = ("verts", "lines", "polys", "strips")
    piece_cells = []
    for res in results:
        flat = []
        for kind in kinds:
            flat.extend((kind, c) for c in res["cells"][kind])
        piece_cells.append(flat)
    cells = {kind: [] for kind in kinds}
    c = 0
    for kind, count in zip(kinds, counts):
        for _ in range(count):
            k, i = cell_of[c]
            own_kind, points = piece_cells[k][i]
            check(own_kind == kind, "a piece's cell is of another kind")
            cells[kind].append([layouts[k][0][p] for p in points])
            c += 1
    frames = []
    F = min(len(res["frames"]) for res in results)
    first = results[0]
    for g in range(F):
        pos = [0] * (3 * N)
        for v, (k, i) in enumerate(owner):
            pos[3 * v:3 * v + 3] = results[k]["frames"][g]["positions"][3 * i:3 * i + 3]
        out = {"positions": pos, "attributes": [], "attribute_bits": [], "loose": first["frames"][g]["loose"]}
        for a_index, a in enumerate(first["attributes"]):
            C = a["components"]
            for key in ("attributes", "attribute_bits"):
                if a["association"] == 0:
                    vals = [0] * (C * N)
                    for v, (k, i) in enumerate(owner):
                        vals[C * v:C * v + C] = results[k]["frames"][g][key][a_index][C * i:C * i + C]
                else:
                    vals = [0] * (C * ncells)
                    for cell, (k, i) in enumerate(cell_of):
                        vals[C * cell:C * cell + C] = results[k]["frames"][g][key][a_index][C * i:C * i + C]
                out[key].append(vals)
        frames.append(out)
    return {
        "version": [int.from_bytes(data[8:10], "little"), int.from_bytes(data[10:12], "little")],
        "header": head,
        "lossless": first["lossless"],
        "auto_positions": first["auto_positions"],
        "triangles": [v for t in fan(cells) for v in t],
        "times": times[:F],
        "copies": {}, "references": {},
        "cells": cells,
        "attributes": first["attributes"],
        "frames": frames,
    }


def loose_json(e):
    out = {"name": e["name"], "association": e["association"], "type": TYPE_NAMES[e["type"]],
           "components": e["components"], "role": e["role"], "app_type": e["app_type"],
           "tuples": e["tuples"]}
    if e["type"] == 10:
        out["strings"] = e["strings"]
    else:
        out["values"] = e["values"].hex()
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file")
    parser.add_argument("--dump-integers", metavar="OUT.json", help="write the decoded integers as JSON ('-': stdout)")
    args = parser.parse_args(argv)
    with open(args.file, "rb") as f:
        data = f.read()
    try:
        result = decode(data)
    except FormatError as e:
        print("%s: %s" % (args.file, e), file=sys.stderr)
        return 1
    if args.dump_integers:
        text = json.dumps(result)
        if args.dump_integers == "-":
            print(text)
        else:
            with open(args.dump_integers, "w") as f:
                f.write(text)
    else:
        h = result["header"]
        print("%s: format %d.%d, %d vertices, %d triangles, %d frames, copies %s" % (
            args.file, result["version"][0], result["version"][1], h["vertices"], h["triangles"],
            len(result["frames"]), result["copies"] or "none"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
