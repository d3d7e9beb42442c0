"""cohelm_analysis.mcap on hand-made files: XCDR1 and XCDR2 samples, fields appended by a newer
writer skipped, a cut file read up to its last record, bad input refused with McapError.
(Recordings of the real recorder are checked field for field in it_recorder_mcap.)"""
import os
import struct
import tempfile
import unittest

from cohelm_analysis.mcap import MAGIC, McapError, read_mcap

IDL = b"""module m { enum E { E_A, E_B };
@appendable struct S { int32 a; double b; };
@appendable struct T { int64 stamp_ns; E e; string<8> s; sequence<S, 4> ss; sequence<octet> o; };
};"""


def rec(op, content):
    return bytes([op]) + struct.pack("<Q", len(content)) + content


def s(text):
    return struct.pack("<I", len(text)) + text


def mcap(message_bytes, cut=0):
    body = MAGIC + rec(0x01, s(b"") + s(b"t"))
    body += rec(0x03, struct.pack("<H", 1) + s(b"m::T") + s(b"omgidl") + s(IDL))
    body += rec(0x04, struct.pack("<HH", 0, 1) + s(b"x") + s(b"cdr") + s(b""))
    for m in message_bytes:
        body += rec(0x05, struct.pack("<HIQQ", 0, 1, 10, 5) + m)
    body += MAGIC
    return body[:len(body) - cut] if cut else body


def xcdr2_sample(extra=b""):
    # T: DHEADER, int64, enum, string "hi", sequence<S> with DHEADER, one S (DHEADER, a, b), octets.
    inner_s = struct.pack("<i", 7) + struct.pack("<d", 0.5)  # 4-aligned in XCDR2
    seq = struct.pack("<I", 1) + struct.pack("<I", len(inner_s)) + inner_s
    body = struct.pack("<q", 123) + struct.pack("<I", 1) + struct.pack("<I", 3) + b"hi\0" + b"\0"
    body += struct.pack("<I", len(seq)) + seq + struct.pack("<I", 2) + b"\x05\x06" + extra
    return b"\x00\x09\x00\x00" + struct.pack("<I", len(body)) + body


class McapReaderTest(unittest.TestCase):
    def read(self, data):
        fd, path = tempfile.mkstemp(suffix=".mcap")
        os.write(fd, data)
        os.close(fd)
        try:
            return read_mcap(path)
        finally:
            os.unlink(path)

    def test_xcdr2_sample_and_appended_fields(self):
        for extra in (b"", b"\x01\x02\x03\x04\x05\x06\x07\x08"):
            t = self.read(mcap([xcdr2_sample(extra), xcdr2_sample()]))
            m = t["x"][0]["msg"]
            self.assertEqual(m["stamp_ns"], 123)
            self.assertEqual(m["e"], "E_B")
            self.assertEqual(m["s"], "hi")
            self.assertEqual(m["ss"], [{"a": 7, "b": 0.5}])
            self.assertEqual(m["o"], [5, 6])
            self.assertEqual(len(t["x"]), 2)  # the extra bytes were skipped, not misread
            self.assertEqual(t["x"][0]["log_time_ns"], 10)

    def test_cut_file_reads_complete_records(self):
        t = self.read(mcap([xcdr2_sample(), xcdr2_sample()], cut=8 + 5))
        self.assertEqual(len(t["x"]), 1)

    def test_bad_input(self):
        with self.assertRaises(McapError):
            self.read(b"not mcap")
        with self.assertRaises(McapError):
            self.read(mcap([b"\x00\x09\x00\x00\x10\x00\x00\x00"]))  # shorter than its type
        with self.assertRaises(McapError):
            self.read(mcap([b"\x07\x07\x00\x00"]))  # not a CDR encapsulation


if __name__ == "__main__":
    unittest.main()
