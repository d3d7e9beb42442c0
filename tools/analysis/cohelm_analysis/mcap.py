"""Reads cohelm's recording.mcap in Python: every message of every topic decoded from its CDR
bytes with the IDL text the file carries as schema (encoding omgidl). No third-party package:
it understands the MCAP records cohelm writes (uncompressed chunks) and the IDL subset cohelm
uses (modules, enums, @final/@appendable structs, primitives, bounded strings, sequences),
in XCDR1 and XCDR2 (DHEADERs of appendable structs and of sequences of non-primitives).

    from cohelm_analysis.mcap import read_mcap
    topics = read_mcap("runs/latest/recording/recording.mcap")
    topics["vehicle/state"][0]  # {"log_time_ns": ..., "publish_time_ns": ..., "msg": {...}}

python3 -m cohelm_analysis.mcap FILE [--check EXPECTED.json]: prints per-topic counts; with
--check compares every field with the expected samples ({"topic": [sample, ...]}), exit 1 on
any difference. A file cut by a crash is read up to its last complete chunk.
"""
from __future__ import annotations

import json
import math
import re
import struct
import sys

MAGIC = b"\x89MCAP0\r\n"
PRIMS = {  # IDL type -> (struct code, size)
    "boolean": ("?", 1), "octet": ("B", 1), "char": ("b", 1), "int8": ("b", 1), "uint8": ("B", 1),
    "int16": ("h", 2), "uint16": ("H", 2), "short": ("h", 2), "int32": ("i", 4), "uint32": ("I", 4),
    "long": ("i", 4), "int64": ("q", 8), "uint64": ("Q", 8), "float": ("f", 4), "double": ("d", 8),
}
TOKEN = re.compile(r"@\w+|<|>|,|;|\{|\}|[A-Za-z_]\w*|\d+")


class McapError(ValueError):
    pass


def parse_idl(text: str) -> dict:
    """{scoped name: ("enum", [names]) | ("struct", appendable, [(kind, type, name)])}."""
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    toks = TOKEN.findall(re.sub(r"//[^\n]*", "", text))
    types, mods, i, ext = {}, [], 0, "final"
    while i < len(toks):
        t = toks[i]
        if t == "module":
            mods.append(toks[i + 1]); i += 3
        elif t == "}":
            mods.pop(); i += 2
        elif t.startswith("@"):
            ext = t[1:]; i += 1
        elif t == "enum":
            name, j, vals = toks[i + 1], i + 3, []
            while toks[j] != "}":
                if toks[j] != ",":
                    vals.append(toks[j])
                j += 1
            types["::".join(mods + [name])] = ("enum", vals)
            i = j + 2
        elif t == "struct":
            name, j, members = toks[i + 1], i + 3, []
            while toks[j] != "}":
                if toks[j] == "sequence":
                    el, j = toks[j + 2], j + 3
                    while toks[j] != ">":
                        j += 1
                    members.append(("seq", el, toks[j + 1])); j += 3
                elif toks[j] == "string":
                    j += 1
                    if toks[j] == "<":
                        j += 3
                    members.append(("string", "string", toks[j])); j += 2
                else:
                    members.append(("one", toks[j], toks[j + 1])); j += 3
            types["::".join(mods + [name])] = ("struct", ext == "appendable", members, "::".join(mods))
            ext, i = "final", j + 2
        else:
            raise McapError(f"IDL: unsupported construct {t!r}")
    return types


class Cdr:
    def __init__(self, data: bytes, types: dict):
        if len(data) < 4 or data[0] != 0 or data[1] not in (0, 1, 6, 7, 8, 9, 10, 11):
            raise McapError("not a CDR sample (encapsulation header)")
        self.le = data[1] % 2 == 1
        self.v2 = data[1] >= 6
        self.d, self.p, self.types = data, 4, types

    def align(self, n):
        n = min(n, 4 if self.v2 else 8)
        self.p += (-(self.p - 4)) % n

    def prim(self, t):
        code, size = PRIMS[t]
        self.align(size)
        if self.p + size > len(self.d):
            raise McapError("CDR: sample shorter than its type")
        v = struct.unpack_from(("<" if self.le else ">") + code, self.d, self.p)[0]
        self.p += size
        return v

    def string(self):
        n = self.prim("uint32")
        if n == 0 or self.p + n > len(self.d):
            raise McapError("CDR: bad string length")
        s = self.d[self.p:self.p + n - 1].decode("utf-8", "replace")
        self.p += n
        return s

    def resolve(self, name, scope):
        for cand in (f"{scope}::{name}", name):
            if cand in self.types:
                return cand
        raise McapError(f"IDL: unknown type {name}")

    def value(self, t, scope):
        if t in PRIMS:
            return self.prim(t)
        q = self.resolve(t, scope)
        d = self.types[q]
        if d[0] == "enum":
            i = self.prim("uint32")
            return d[1][i] if i < len(d[1]) else i
        return self.struct(q)

    def struct(self, q):
        _, appendable, members, scope = self.types[q]
        end = None
        if appendable and self.v2:
            n = self.prim("uint32")
            end = self.p + n
        out = {}
        for kind, t, name in members:
            if kind == "string":
                out[name] = self.string()
            elif kind == "seq":
                if self.v2 and t not in PRIMS:
                    self.prim("uint32")  # DHEADER of a sequence of non-primitives
                n = self.prim("uint32")
                if n > len(self.d):
                    raise McapError("CDR: bad sequence length")
                if t == "octet":
                    out[name] = list(self.d[self.p:self.p + n]); self.p += n
                else:
                    out[name] = [self.value(t, scope) for _ in range(n)]
            else:
                out[name] = self.value(t, scope)
        if end is not None:
            self.p = end  # skip members appended by a newer writer
        return out


def _records(buf: bytes, pos: int, end: int):
    while pos + 9 <= end:
        op = buf[pos]
        (n,) = struct.unpack_from("<Q", buf, pos + 1)
        if pos + 9 + n > end:
            return  # cut by a crash: stop at the last complete record
        yield op, buf[pos + 9:pos + 9 + n]
        pos += 9 + n


def _str(b, p):
    (n,) = struct.unpack_from("<I", b, p)
    return b[p + 4:p + 4 + n].decode(), p + 4 + n


def read_mcap(path) -> dict[str, list[dict]]:
    with open(path, "rb") as fh:
        buf = fh.read()
    if not buf.startswith(MAGIC):
        raise McapError(f"{path}: not an MCAP file")
    schemas, channels, topics = {}, {}, {}

    def handle(op, c):
        if op == 0x03:
            (sid,) = struct.unpack_from("<H", c, 0)
            name, p = _str(c, 2)
            enc, p = _str(c, p)
            (n,) = struct.unpack_from("<I", c, p)
            schemas[sid] = (name, enc, parse_idl(c[p + 4:p + 4 + n].decode()) if enc == "omgidl" else None)
        elif op == 0x04:
            cid, sid = struct.unpack_from("<HH", c, 0)
            topic, p = _str(c, 4)
            channels[cid] = (topic, sid)
            topics.setdefault(topic, [])
        elif op == 0x05:
            cid, _, log, pub = struct.unpack_from("<HIQQ", c, 0)
            topic, sid = channels[cid]
            name, _, types = schemas[sid]
            msg = Cdr(bytes(c[22:]), types).struct(name)
            topics[topic].append({"log_time_ns": log, "publish_time_ns": pub, "msg": msg})
        elif op == 0x06:
            (size,) = struct.unpack_from("<Q", c, 16)
            comp, p = _str(c, 28)
            if comp:
                raise McapError(f"chunk compression {comp!r} not supported")
            for op2, c2 in _records(c, p + 8, p + 8 + size):
                handle(op2, c2)

    for op, c in _records(buf, 8, len(buf)):
        handle(op, c)
    return topics


def _same(got, want, at, errors):
    if isinstance(want, dict):
        for k, w in want.items():
            _same(got.get(k), w, f"{at}.{k}", errors)
    elif isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            errors.append(f"{at}: length differs")
        else:
            for i, (g, w) in enumerate(zip(got, want)):
                _same(g, w, f"{at}[{i}]", errors)
    elif isinstance(want, str) and want in ("nan", "inf", "-inf") and isinstance(got, float):
        if not (math.isnan(got) if want == "nan" else got == float(want)):
            errors.append(f"{at}: {got} vs {want}")
    elif got != want:
        errors.append(f"{at}: {got!r} vs {want!r}")


def main(argv):
    topics = read_mcap(argv[0])
    print(json.dumps({t: len(m) for t, m in topics.items() if m}))
    if len(argv) >= 3 and argv[1] == "--check":
        with open(argv[2]) as fh:
            expected = json.load(fh)
        errors = []
        for topic, samples in expected.items():
            got = topics.get(topic, [])
            if len(got) != len(samples):
                errors.append(f"{topic}: {len(got)} of {len(samples)} messages")
            for i, (g, w) in enumerate(zip(got, samples)):
                _same(g["msg"], w, f"{topic}[{i}]", errors)
        for e in errors[:20]:
            print("MISMATCH " + e, file=sys.stderr)
        return 1 if errors else 0
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
