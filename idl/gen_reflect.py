#!/usr/bin/env python3
"""Generates C++ field reflection for the C types idlc makes from cohelm's IDL.

idlc's C output has no field iteration, and cohelm-topic, the recorder and the input
checks all need every field of every type. Writing those lists by hand would drift from
the IDL; this reads the IDL itself. It understands the subset cohelm uses: nested
modules, enums, @final/@appendable structs, primitive members, bounded strings and
(bounded) sequences of primitives or structs. Anything else is an error, so a new IDL
construct cannot be silently skipped.
"""
import re
import sys

PRIMS = {
    "boolean": "bool", "octet": "uint8_t", "char": "char",
    "int8": "int8_t", "uint8": "uint8_t", "int16": "int16_t", "uint16": "uint16_t",
    "int32": "int32_t", "uint32": "uint32_t", "int64": "int64_t", "uint64": "uint64_t",
    "long": "int32_t", "short": "int16_t", "float": "float", "double": "double",
}

TOKEN = re.compile(r"@\w+|<|>|,|;|\{|\}|\[|\]|[A-Za-z_]\w*|\d+")


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


class Parser:
    def __init__(self, text, fname):
        self.toks = TOKEN.findall(strip_comments(text))
        self.i = 0
        self.fname = fname
        self.modules = []
        self.enums = []    # (cname, qualname, [values])
        self.structs = []  # (cname, qualname, [(kind, ctype, name, extra)])
        # The file's IDL text without preprocessor lines: self-contained (cohelm's IDL files
        # include nothing), so it is the MCAP schema (encoding omgidl) of each of its types.
        self.text = "".join(l for l in text.splitlines(True) if not l.lstrip().startswith("#"))

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self, expect=None):
        t = self.peek()
        if t is None or (expect is not None and t != expect):
            sys.exit(f"{self.fname}: expected {expect!r}, got {t!r}")
        self.i += 1
        return t

    def cname(self, name):
        return "_".join(self.modules + [name])

    def resolve(self, name):
        # Names resolve within the current module (all cohelm types are module-local).
        return self.cname(name)

    def parse(self):
        while self.peek() is not None:
            self.definition()
        return self

    def definition(self):
        t = self.peek()
        if t == "module":
            self.take()
            self.modules.append(self.take())
            self.take("{")
            while self.peek() != "}":
                self.definition()
            self.take("}")
            self.take(";")
            self.modules.pop()
        elif t == "enum":
            self.take()
            name = self.take()
            self.take("{")
            values = []
            while self.peek() != "}":
                values.append(self.take())
                if self.peek() == ",":
                    self.take()
            self.take("}")
            self.take(";")
            self.enums.append((self.cname(name), "::".join(self.modules + [name]), values))
        elif t in ("@final", "@appendable", "@mutable"):
            self.take()
        elif t == "struct":
            self.take()
            name = self.take()
            self.take("{")
            members = []
            while self.peek() != "}":
                members.append(self.member())
            self.take("}")
            self.take(";")
            self.structs.append((self.cname(name), "::".join(self.modules + [name]), members))
        else:
            sys.exit(f"{self.fname}: unsupported construct at {t!r}")

    def member(self):
        t = self.take()
        if t in PRIMS:
            kind, ctype = "prim", PRIMS[t]
        elif t == "string":
            kind, ctype = "string", "char"
            if self.peek() == "<":
                self.take("<"); self.take(); self.take(">")
            else:
                sys.exit(f"{self.fname}: unbounded strings are not used in cohelm (bound them)")
        elif t == "sequence":
            self.take("<")
            el = self.take()
            if self.peek() == ",":
                self.take(); self.take()
            self.take(">")
            kind, ctype = "sequence", PRIMS.get(el, self.resolve(el))
        else:
            kind, ctype = "named", self.resolve(t)
        name = self.take()
        if self.peek() == "[":
            sys.exit(f"{self.fname}: arrays are not supported by gen_reflect.py")
        self.take(";")
        return (kind, ctype, name)


def ros2_idl(p):
    """The IDL of a file's types under the names ROS 2 (rmw_cyclonedds) expects on DDS:
    cohelm::<area>::T becomes cohelm::msg::dds_::T_. Structs are @final: ROS 2 messages are
    plain (XCDR1) CDR. Same members in the same order, so the C layout is the same."""
    text = p.text
    areas = sorted({q.split("::")[1] for _, q, _ in p.structs + [(None, e[1], None) for e in p.enums]})
    if len(areas) != 1:
        sys.exit(f"{p.fname}: ROS 2 names need one module per file, got {areas}")
    text = re.sub(r"\bmodule\s+" + areas[0] + r"\s*\{", "module msg { module dds_ {", text, count=1)
    text = text.rstrip() + "\n};\n"
    text = re.sub(r"@(appendable|mutable)\b", "@final", text)
    for _, qual, _ in p.structs:
        name = qual.split("::")[-1]
        text = re.sub(r"\b" + name + r"\b", name + "_", text)
    return "// Generated by idl/gen_reflect.py from " + p.fname.rsplit("/", 1)[-1] + ": ROS 2 names.\n" + text


def base_name(f):
    return f.rsplit("/", 1)[-1].rsplit(".", 1)[0]


def main():
    if sys.argv[1] == "--ros2":
        # gen_reflect.py --ros2 OUTDIR files...: writes OUTDIR/<base>_ros2.idl per file.
        for f in sys.argv[3:]:
            p = Parser(open(f).read(), f).parse()
            with open(f"{sys.argv[2]}/{base_name(f)}_ros2.idl", "w") as fh:
                fh.write(ros2_idl(p))
        return
    out = sys.argv[1]
    idls = sys.argv[2:]
    parsed = [Parser(open(f).read(), f).parse() for f in idls]
    enums = [e for p in parsed for e in p.enums]
    structs = [s for p in parsed for s in p.structs]
    idl_of = {s[0]: p.text for p in parsed for s in p.structs}
    enum_names = {e[0] for e in enums}
    nested = {m[1] for s in structs for m in s[2] if m[0] in ("named", "sequence") and m[1] not in enum_names}
    lines = ["// Generated by idl/gen_reflect.py from the IDL files. Do not edit.", "#pragma once", "",
             "#include <array>", "#include <string_view>", "#include <dds/dds.h>", ""]
    for f in idls:
        lines.append(f'#include "{base_name(f)}.h"')
        lines.append(f'#include "{base_name(f)}_ros2.h"')
    lines += ["", "namespace cohelm::msgs {", "",
              "template <class T> struct Reflect;", "template <class E> struct EnumInfo;", ""]
    for cname, qual, values in enums:
        lines.append(f"template <> struct EnumInfo<{cname}> {{")
        lines.append(f'  static constexpr std::string_view type_name = "{qual}";')
        vals = ", ".join(f'"{v}"' for v in values)
        lines.append(f"  static constexpr std::array<std::string_view, {len(values)}> names{{{vals}}};")
        lines.append("};")
    lines.append("")
    for cname, qual, members in structs:
        lines.append(f"template <> struct Reflect<{cname}> {{")
        lines.append(f'  static constexpr std::string_view type_name = "{qual}";')
        lines.append(f"  static constexpr bool is_topic_type = {'false' if cname in nested else 'true'};")
        lines.append(f"  static const dds_topic_descriptor_t* descriptor() {{ return &{cname}_desc; }}")
        ros = "cohelm_msg_dds__" + qual.split("::")[-1] + "_"
        lines.append("  /// The same type under its ROS 2 name cohelm::msg::dds_::<T>_ (same C layout).")
        lines.append(f"  static const dds_topic_descriptor_t* ros2_descriptor() {{ return &{ros}_desc; }}")
        lines.append(f'  static constexpr std::string_view ros2_type_name = "cohelm::msg::dds_::{qual.split("::")[-1]}_";')
        lines.append(f"  static_assert(sizeof({cname}) == sizeof({ros}));")
        lines.append("  /// The IDL text of the file that defines the type (for self-describing recordings).")
        lines.append(f'  static constexpr std::string_view idl = R"cohelm_idl({idl_of[cname]})cohelm_idl";')
        lines.append("  /// Calls v(name, field) for every member in IDL order; S may be const.")
        lines.append("  template <class S, class V> static void fields(S& s, V&& v) {")
        for kind, ctype, name in members:
            lines.append(f'    v("{name}", s.{name});')
        lines.append("  }")
        lines.append("};")
    lines.append("")
    lines.append("/// X-macro over every type that is published on a topic.")
    tops = [s[0] for s in structs if s[0] not in nested]
    lines.append("#define COHELM_FOR_EACH_TOPIC_TYPE(X) " + " ".join(f"X({c})" for c in tops))
    lines += ["", "}  // namespace cohelm::msgs", ""]
    with open(out, "w") as fh:
        fh.write("\n".join(lines))


if __name__ == "__main__":
    main()
