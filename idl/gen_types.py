#!/usr/bin/env python3
"""Generates C++ value types, their conversion to idlc's C structs, YAML
conversion and a type registry from exgrasp's .idl files.

idlc (the Cyclone C generator) stays the schema compiler: it makes the C
structs and topic descriptors. This script reads the same IDL files and adds
what idlc does not: C++ structs with std::string / std::vector members, and the
per-type functions `exg topic echo|pub` need. It understands the subset of IDL
that exgrasp uses: modules, enums, structs, strings, sequences, one-dimensional
arrays and the basic types. Anything else is an error that names the file and
line.

usage: gen_types.py OUT_DIR FILE.idl...
"""
import os
import re
import sys

PRIMITIVES = {
    "boolean": "bool", "char": "char", "octet": "uint8_t",
    "int8": "int8_t", "uint8": "uint8_t", "int16": "int16_t", "uint16": "uint16_t",
    "int32": "int32_t", "uint32": "uint32_t", "int64": "int64_t", "uint64": "uint64_t",
    "short": "int16_t", "unsigned short": "uint16_t", "long": "int32_t",
    "unsigned long": "uint32_t", "long long": "int64_t", "unsigned long long": "uint64_t",
    "float": "float", "double": "double",
}
# Types whose C++ vector has the same memory layout as the C sequence buffer,
# so a sequence can be written without copying (std::vector<bool> is packed).
ALIASABLE = {p for p, c in PRIMITIVES.items() if c != "bool"}


class IdlError(Exception):
    pass


class Type:
    def __init__(self, kind, name=None, elem=None, size=None):
        self.kind = kind  # primitive | string | sequence | array | struct | enum
        self.name = name  # primitive name or scoped name
        self.elem = elem
        self.size = size


class Tokens:
    TOKEN = re.compile(r'\s*(?:(//[^\n]*|/\*.*?\*/)|("[^"]*")|(::|[{}();<>\[\],=@])|([A-Za-z_][A-Za-z0-9_]*)|(\d+)|(#[^\n]*))', re.S)

    def __init__(self, text, path):
        self.items = []
        self.path = path
        pos = 0
        while pos < len(text):
            m = self.TOKEN.match(text, pos)
            if not m:
                if text[pos:].strip() == "":
                    break
                raise IdlError(f"{path}:{text.count(chr(10), 0, pos) + 1}: unexpected character {text[pos]!r}")
            line = text.count("\n", 0, m.start(0) + len(m.group(0)) - len(m.group(0).lstrip())) + 1
            pos = m.end()
            if m.group(1) or m.group(6):
                continue  # comments and preprocessor lines (#include, #pragma)
            tok = next(g for g in m.groups()[1:5] if g is not None)
            self.items.append((tok, line))
        self.i = 0

    def peek(self, k=0):
        return self.items[self.i + k][0] if self.i + k < len(self.items) else None

    def line(self):
        return self.items[min(self.i, len(self.items) - 1)][1] if self.items else 0

    def identifier(self):
        """A declared name. A leading underscore escapes it (IDL 4.2, 7.2.3.1): `_header`
        declares `header`, as idlc and fastddsgen read it. idl/ escapes the member names
        fastddsgen 2.3 would refuse (keywords of CORBA's component model, and a member
        named like a type of its module, e.g. `Header header`)."""
        tok = self.take()
        return tok[1:] if tok.startswith("_") else tok

    def take(self, expected=None):
        if self.i >= len(self.items):
            raise IdlError(f"{self.path}: unexpected end of file")
        tok = self.items[self.i][0]
        if expected is not None and tok != expected:
            raise IdlError(f"{self.path}:{self.line()}: expected '{expected}', found '{tok}'")
        self.i += 1
        return tok


class Parser:
    def __init__(self):
        self.decls = []  # (kind, scoped_name, payload) in declaration order
        self.known = {}  # scoped name -> kind
        self.annotations = {}  # scoped name or (scoped name, member) -> ["@final", "@key", ...]

    def parse_file(self, path):
        with open(path) as f:
            self.t = Tokens(f.read(), path)
        while self.t.peek() is not None:
            self.parse_decl([])

    def skip_annotation(self):
        """Reads an annotation; returns its text ("@key"), or None for those with arguments."""
        self.t.take("@")
        name = self.t.take()
        if self.t.peek() == "(":
            while self.t.take() != ")":
                pass
            return None
        return "@" + name

    def parse_decl(self, scope):
        annotations = []
        while self.t.peek() == "@":
            annotations.append(self.skip_annotation())
        annotations = [a for a in annotations if a]
        kw = self.t.take()
        if kw == "module":
            name = self.t.take()
            self.t.take("{")
            while self.t.peek() != "}":
                self.parse_decl(scope + [name])
            self.t.take("}")
            self.t.take(";")
        elif kw == "enum":
            name = self.t.take()
            self.t.take("{")
            values = []
            while self.t.peek() != "}":
                values.append(self.t.identifier())
                if self.t.peek() == ",":
                    self.t.take()
            self.t.take("}")
            self.t.take(";")
            scoped = "::".join(scope + [name])
            self.known[scoped] = "enum"
            self.decls.append(("enum", scoped, values))
        elif kw == "struct":
            name = self.t.take()
            self.t.take("{")
            members = []
            scoped = "::".join(scope + [name])
            while self.t.peek() != "}":
                member_annotations = []
                while self.t.peek() == "@":
                    member_annotations.append(self.skip_annotation())
                typ = self.parse_type(scope)
                mname = self.t.identifier()
                if self.t.peek() == "[":
                    self.t.take("[")
                    size = int(self.t.take())
                    self.t.take("]")
                    if self.t.peek() == "[":
                        raise IdlError(f"{self.t.path}:{self.t.line()}: multi-dimensional arrays are not supported")
                    typ = Type("array", elem=typ, size=size)
                self.t.take(";")
                members.append((mname, typ))
                self.annotations[(scoped, mname)] = [a for a in member_annotations if a]
            self.t.take("}")
            self.t.take(";")
            self.annotations[scoped] = annotations
            self.known[scoped] = "struct"
            self.decls.append(("struct", scoped, members))
        else:
            raise IdlError(f"{self.t.path}:{self.t.line()}: unsupported declaration '{kw}'")

    def parse_type(self, scope):
        tok = self.t.take()
        if tok == "sequence":
            self.t.take("<")
            elem = self.parse_type(scope)
            if self.t.peek() == ",":
                raise IdlError(f"{self.t.path}:{self.t.line()}: bounded sequences are not supported")
            self.t.take(">")
            return Type("sequence", elem=elem)
        if tok == "string":
            if self.t.peek() == "<":
                raise IdlError(f"{self.t.path}:{self.t.line()}: bounded strings are not supported")
            return Type("string")
        if tok == "unsigned":
            tok += " " + self.t.take()
            if tok == "unsigned long" and self.t.peek() == "long":
                tok += " " + self.t.take()
        elif tok == "long" and self.t.peek() == "long":
            tok += " " + self.t.take()
        if tok in PRIMITIVES:
            return Type("primitive", name=tok)
        name = tok
        while self.t.peek() == "::":
            self.t.take()
            name += "::" + self.t.take()
        # resolve relative names from the innermost scope outwards, as IDL does
        for depth in range(len(scope), -1, -1):
            candidate = "::".join(scope[:depth] + [name])
            if candidate in self.known:
                return Type(self.known[candidate], name=candidate)
        raise IdlError(f"{self.t.path}:{self.t.line()}: unknown type '{name}'")


def cname(scoped):
    return scoped.replace("::", "_")


def cpptype(t):
    if t.kind == "primitive":
        return PRIMITIVES[t.name]
    if t.kind == "string":
        return "std::string"
    if t.kind == "sequence":
        return f"std::vector<{cpptype(t.elem)}>"
    if t.kind == "array":
        return f"std::array<{cpptype(t.elem)}, {t.size}>"
    return "::" + t.name


def to_c_expr(t, src, dst):
    """C++ statements that store C++ value `src` into C lvalue `dst`."""
    if t.kind == "primitive":
        return f"{dst} = {src};"
    if t.kind == "enum":
        return f"{dst} = static_cast<::{cname(t.name)}>({src});"
    if t.kind == "string":
        return f"{dst} = const_cast<char*>({src}.c_str());"
    if t.kind == "struct":
        return f"Traits<::{t.name}>::to_c({src}, {dst}, arena);"
    if t.kind == "array":
        if t.elem.kind == "primitive" and t.elem.name in ALIASABLE:  # one copy (a loop of MBs is not one)
            return f"std::memcpy({dst}, {src}.data(), sizeof({dst}));"
        return (f"for (size_t i{len(dst)} = 0; i{len(dst)} < {t.size}; ++i{len(dst)}) {{ "
                + to_c_expr(t.elem, f"{src}[i{len(dst)}]", f"{dst}[i{len(dst)}]") + " }")
    if t.kind == "sequence":
        if t.elem.kind == "primitive" and t.elem.name in ALIASABLE:
            return (f"{dst}._buffer = const_cast<{cpptype(t.elem)}*>({src}.data()); "
                    f"{dst}._length = {dst}._maximum = static_cast<uint32_t>({src}.size()); {dst}._release = false;")
        i = f"i{len(dst)}"
        return (f"{{ using E = std::remove_pointer_t<decltype({dst}._buffer)>; E* buf = arena.alloc<E>({src}.size()); "
                f"for (size_t {i} = 0; {i} < {src}.size(); ++{i}) {{ " + to_c_expr(t.elem, f"{src}[{i}]", f"buf[{i}]") + " } "
                f"{dst}._buffer = buf; {dst}._length = {dst}._maximum = static_cast<uint32_t>({src}.size()); {dst}._release = false; }}")
    raise AssertionError(t.kind)


def from_c_expr(t, src, dst):
    """C++ statements that store C value `src` into C++ lvalue `dst`."""
    if t.kind == "primitive":
        return f"{dst} = {src};"
    if t.kind == "enum":
        return f"{dst} = static_cast<::{t.name}>({src});"
    if t.kind == "string":
        return f"{dst} = {src} ? {src} : \"\";"
    if t.kind == "struct":
        return f"Traits<::{t.name}>::from_c({src}, {dst});"
    if t.kind == "array":
        if t.elem.kind == "primitive" and t.elem.name in ALIASABLE:
            return f"std::memcpy({dst}.data(), {src}, sizeof({src}));"
        i = f"i{len(dst)}"
        return f"for (size_t {i} = 0; {i} < {t.size}; ++{i}) {{ " + from_c_expr(t.elem, f"{src}[{i}]", f"{dst}[{i}]") + " }"
    if t.kind == "sequence":
        if t.elem.kind == "primitive" and t.elem.name in ALIASABLE:
            return f"{dst}.assign({src}._buffer, {src}._buffer + {src}._length); release_outgrown({dst});"
        i = f"i{len(dst)}"
        return (f"{dst}.resize({src}._length); release_outgrown({dst}); for (size_t {i} = 0; {i} < {src}._length; ++{i}) {{ "
                + from_c_expr(t.elem, f"{src}._buffer[{i}]", f"{dst}[{i}]") + " }")
    raise AssertionError(t.kind)


def namespace_of(scoped):
    parts = scoped.split("::")
    return "::".join(parts[:-1]), parts[-1]


def idl_type(t, module):
    """`t` as IDL names it inside `module` ("exg::msg")."""
    if t.kind == "primitive":
        return t.name
    if t.kind == "string":
        return "string"
    if t.kind == "sequence":
        return f"sequence<{idl_type(t.elem, module)}>"
    ns, name = namespace_of(t.name)
    return name if ns == module else t.name


def referenced(t):
    """The struct and enum names `t` uses."""
    if t.kind in ("sequence", "array"):
        return referenced(t.elem)
    return [t.name] if t.kind in ("struct", "enum") else []


def idl_text(root, decls, annotations):
    """Self-contained IDL for `root`: it and every type it uses, each in its modules,
    in declaration order (so each is defined before use). This is the schema an MCAP
    channel (encoding omgidl) and the Foxglove bridge carry."""
    by_name = {scoped: (kind, payload) for kind, scoped, payload in decls}
    needed, todo = set(), [root]
    while todo:
        name = todo.pop()
        if name in needed:
            continue
        needed.add(name)
        kind, payload = by_name[name]
        if kind == "struct":
            for _, t in payload:
                todo.extend(referenced(t))
    out = []
    for kind, scoped, payload in decls:
        if scoped not in needed:
            continue
        ns, name = namespace_of(scoped)
        modules = ns.split("::")
        out.append(" ".join(f"module {m} {{" for m in modules))
        if kind == "enum":
            out.append(f"enum {name} {{ " + ", ".join(payload) + " };")
        else:
            out.append(" ".join(annotations.get(scoped, []) + [f"struct {name} {{"]))
            for mname, t in payload:
                prefix = "".join(a + " " for a in annotations.get((scoped, mname), []))
                if t.kind == "array":
                    out.append(f"  {prefix}{idl_type(t.elem, ns)} {mname}[{t.size}];")
                else:
                    out.append(f"  {prefix}{idl_type(t, ns)} {mname};")
            out.append("};")
        out.append(" ".join("};" for _ in modules))
    return "\n".join(out) + "\n"


def cdr_write_expr(t, src, depth=0):
    """C++ statements that append C++ value `src` to CdrWriter `w`."""
    if t.kind in ("primitive", "string"):
        return f"w.put({src});"
    if t.kind == "enum":
        return f"w.put(static_cast<int32_t>({src}));"
    if t.kind == "struct":
        return f"Traits<::{t.name}>::cdr_write(w, {src});"
    i = f"i{depth}"
    if t.kind == "array":
        if t.elem.kind == "primitive":
            return f"w.put_array({src}.data(), {t.size});"
        return f"for (const auto& e{depth} : {src}) {{ " + cdr_write_expr(t.elem, f"e{depth}", depth + 1) + " }"
    if t.kind == "sequence":
        if t.elem.kind == "primitive" and t.elem.name in ALIASABLE:
            return f"w.put(static_cast<uint32_t>({src}.size())); w.put_array({src}.data(), {src}.size());"
        return (f"w.put(static_cast<uint32_t>({src}.size())); for (const auto& e{depth} : {src}) {{ "
                + cdr_write_expr(t.elem, f"e{depth}", depth + 1) + " }")
    raise AssertionError(t.kind)


def min_cdr_bytes(t):
    """The fewest bytes a value of `t` takes in CDR (a bound for sequence counts)."""
    if t.kind == "primitive":
        return 1 if t.name in ("boolean", "char", "octet", "int8", "uint8") else \
            {"int16": 2, "uint16": 2, "short": 2, "unsigned short": 2}.get(t.name, 4 if t.name in (
                "int32", "uint32", "long", "unsigned long", "float") else 8)
    if t.kind in ("string", "enum", "sequence"):
        return 4 if t.kind != "string" else 5
    if t.kind == "array":
        return t.size * min_cdr_bytes(t.elem)
    return 0  # a struct: its members are checked as they are read


def cdr_read_expr(t, dst, enums, depth=0):
    """C++ statements that read C++ lvalue `dst` from CdrReader `r`, returning false on failure."""
    if t.kind in ("primitive", "string"):
        return f"if (!r.get({dst})) return false;"
    if t.kind == "enum":
        return f"if (!r.get_enum({dst}, {len(enums[t.name])})) return false;"
    if t.kind == "struct":
        return f"if (!Traits<::{t.name}>::cdr_read(r, {dst})) return false;"
    if t.kind == "array":
        if t.elem.kind == "primitive":
            return f"if (!r.get_array({dst}.data(), {t.size})) return false;"
        return f"for (auto& e{depth} : {dst}) {{ " + cdr_read_expr(t.elem, f"e{depth}", enums, depth + 1) + " }"
    if t.kind == "sequence":
        if t.elem.kind == "primitive":
            return f"if (!r.get_sequence({dst})) {{ return false; }} release_outgrown({dst});"
        n = f"n{depth}"
        return (f"{{ uint32_t {n} = 0; if (!r.get_count({n}, {max(1, min_cdr_bytes(t.elem))})) {{ return false; }} "
                f"{dst}.resize({n}); release_outgrown({dst}); for (auto& e{depth} : {dst}) {{ "
                + cdr_read_expr(t.elem, f"e{depth}", enums, depth + 1) + " } }")
    raise AssertionError(t.kind)


def spans(t):
    """A member of this type is a span over the received bytes in the message's View."""
    return t.kind == "sequence" and t.elem.kind == "primitive" and t.elem.name in ALIASABLE


def example_expr(t, dst, enums, depth=0):
    """C++ statements that give `dst` a value made from counter `k` (tests' samples)."""
    if t.kind == "primitive":
        if t.name == "boolean":
            return f"{dst} = k++ % 2 == 1;"
        if t.name in ("float", "double"):
            return f"{dst} = static_cast<{cpptype(t)}>(k++ * 0.5 + 0.25);"
        return f"{dst} = static_cast<{cpptype(t)}>(k++ * 37 + 1);"
    if t.kind == "string":
        return f'{dst} = "s/" + std::to_string(k++);'
    if t.kind == "enum":
        return f"{dst} = static_cast<::{t.name}>(k++ % {len(enums[t.name])});"
    if t.kind == "struct":
        return f"fill_example({dst}, k);"
    if t.kind == "array":
        return f"for (auto& e{depth} : {dst}) {{ " + example_expr(t.elem, f"e{depth}", enums, depth + 1) + " }"
    if t.kind == "sequence":
        return (f"{dst}.resize(1 + k++ % 3); for (auto&& e{depth} : {dst}) {{ "
                + example_expr(t.elem, f"e{depth}", enums, depth + 1) + " }")
    raise AssertionError(t.kind)


def generate(out_dir, idl_files, decls, annotations):
    hpp, cpp, yhpp, ycpp = [], [], [], []
    enums = {scoped: payload for kind, scoped, payload in decls if kind == "enum"}
    hpp.append("// Generated by idl/gen_types.py from the .idl files in idl/. Do not edit.")
    hpp.append("#pragma once\n#include <array>\n#include <cstdint>\n#include <cstring>\n#include <span>\n#include <string>\n#include <type_traits>\n#include <vector>")
    hpp.append('#include "exg/msg/cdr.hpp"')
    hpp.append('#include "exg/msg/traits.hpp"')
    for f in idl_files:
        hpp.append(f'#include "{os.path.splitext(os.path.basename(f))[0]}.h"')
    for kind, scoped, payload in decls:
        ns, name = namespace_of(scoped)
        hpp.append(f"namespace {ns} {{")
        if kind == "enum":
            hpp.append(f"enum class {name} : int32_t {{ " + ", ".join(payload) + " };")
        else:
            hpp.append(f"struct {name} {{")
            for mname, t in payload:
                init = "{}"
                hpp.append(f"  {cpptype(t)} {mname}{init};")
            hpp.append(f"  bool operator==(const {name}&) const = default;")
            hpp.append("};")
        hpp.append("}")
        if kind == "struct":
            hpp.append("namespace exg::msg {")
            hpp.append(f"template <> struct Traits<::{scoped}> {{")
            hpp.append(f"  using C = ::{cname(scoped)};")
            hpp.append(f'  static constexpr const char* type_name = "{scoped}";')
            hpp.append(f"  static const dds_topic_descriptor_t* descriptor() {{ return &::{cname(scoped)}_desc; }}")
            hpp.append(f"  static void to_c(const ::{scoped}& v, C& c, Arena& arena);")
            hpp.append(f"  static void from_c(const C& c, ::{scoped}& v);")
            hpp.append(f"  static void cdr_write(CdrWriter& w, const ::{scoped}& v);")
            hpp.append(f"  static bool cdr_read(CdrReader& r, ::{scoped}& v);")
            viewed = any(spans(t) for _, t in payload)
            if viewed:
                # The message as a view: its sequences of numbers are spans over bytes
                # owned elsewhere (a received sample, or a message), the rest copies.
                hpp.append("  struct View {")
                for mname, t in payload:
                    vt = f"std::span<const {cpptype(t.elem)}>" if spans(t) else cpptype(t)
                    hpp.append(f"    {vt} {mname}{{}};")
                hpp.append("  };")
                hpp.append("  static bool cdr_read_view(CdrReader& r, View& v);")
                hpp.append(f"  static View view(const ::{scoped}& v);")
                hpp.append(f"  static ::{scoped} message(const View& v);  // a copy that owns its sequences")
                hpp.append("  static void to_c(const View& v, C& c, Arena& arena);  // for writing a view as it is")
            hpp.append("};")
            hpp.append("}")
            def to_c(source):  # a message's and a view's conversion: the same statements
                cpp.append(f"void Traits<::{scoped}>::to_c(const {source}& v, C& c, [[maybe_unused]] Arena& arena) {{")
                for mname, t in payload:
                    cpp.append("  " + to_c_expr(t, f"v.{mname}", f"c.{mname}"))
                cpp.append("}")
            to_c(f"::{scoped}")
            cpp.append(f"void Traits<::{scoped}>::from_c(const C& c, ::{scoped}& v) {{")
            for mname, t in payload:
                cpp.append("  " + from_c_expr(t, f"c.{mname}", f"v.{mname}"))
            cpp.append("}")
            cpp.append(f"void Traits<::{scoped}>::cdr_write([[maybe_unused]] CdrWriter& w, [[maybe_unused]] const ::{scoped}& v) {{")
            for mname, t in payload:
                cpp.append("  " + cdr_write_expr(t, f"v.{mname}"))
            cpp.append("}")
            cpp.append(f"bool Traits<::{scoped}>::cdr_read([[maybe_unused]] CdrReader& r, [[maybe_unused]] ::{scoped}& v) {{")
            for mname, t in payload:
                cpp.append("  " + cdr_read_expr(t, f"v.{mname}", enums))
            cpp.append("  return true;\n}")
            if viewed:
                cpp.append(f"bool Traits<::{scoped}>::cdr_read_view(CdrReader& r, View& v) {{")
                for mname, t in payload:
                    cpp.append(f"  if (!r.get_span(v.{mname})) return false;" if spans(t)
                               else "  " + cdr_read_expr(t, f"v.{mname}", enums))
                cpp.append("  return true;\n}")
                cpp.append(f"Traits<::{scoped}>::View Traits<::{scoped}>::view(const ::{scoped}& m) {{")
                cpp.append("  View v;")
                for mname, t in payload:
                    cpp.append(f"  v.{mname} = m.{mname};")
                cpp.append("  return v;\n}")
                to_c("View")
                cpp.append(f"::{scoped} Traits<::{scoped}>::message(const View& v) {{")
                cpp.append(f"  ::{scoped} m;")
                for mname, t in payload:
                    cpp.append(f"  m.{mname}.assign(v.{mname}.begin(), v.{mname}.end());" if spans(t) else f"  m.{mname} = v.{mname};")
                cpp.append("  return m;\n}")
        # YAML conversion
        yhpp.append(f"template <> struct convert<::{scoped}> {{")
        yhpp.append(f"  static Node encode(const ::{scoped}& v);")
        yhpp.append(f"  static bool decode(const Node& n, ::{scoped}& v);")
        yhpp.append("};")
        if kind == "enum":
            names = ", ".join(f'"{p}"' for p in payload)
            ycpp.append(f"static const std::vector<std::string> k_{cname(scoped)}_names{{{names}}};")
            ycpp.append(f"Node convert<::{scoped}>::encode(const ::{scoped}& v) {{ return exg::msg::yaml_detail::encode_enum(static_cast<int32_t>(v), k_{cname(scoped)}_names); }}")
            ycpp.append(f"bool convert<::{scoped}>::decode(const Node& n, ::{scoped}& v) {{ v = static_cast<::{scoped}>(exg::msg::yaml_detail::decode_enum(n, k_{cname(scoped)}_names, \"{scoped}\")); return true; }}")
        else:
            ycpp.append(f"Node convert<::{scoped}>::encode(const ::{scoped}& v) {{")
            ycpp.append("  Node n(NodeType::Map);")
            for mname, _ in payload:
                ycpp.append(f'  n["{mname}"] = exg::msg::yaml_detail::encode_value(v.{mname});')
            ycpp.append("  return n;\n}")
            keys = ", ".join(f'"{m}"' for m, _ in payload)
            ycpp.append(f"bool convert<::{scoped}>::decode(const Node& n, ::{scoped}& v) {{")
            ycpp.append(f'  exg::msg::yaml_detail::check_map(n, {{{keys}}}, "{scoped}");')
            for mname, _ in payload:
                ycpp.append(f'  exg::msg::yaml_detail::decode_field(n, "{mname}", v.{mname});')
            ycpp.append("  return true;\n}")

    # Tests' samples of every type, every field set (exg/msg/examples.hpp), and the list
    # of every struct for tests that go through them all.
    examples = ["// Generated by idl/gen_types.py. Do not edit.",
                "// Samples for tests: every field of every type set from a counter.",
                "#pragma once", "#include <string>", '#include "exg/msg/types.hpp"', "namespace exg::msg {"]
    structs = [scoped for kind, scoped, _ in decls if kind == "struct"]
    for scoped in structs:
        examples.append(f"inline void fill_example(::{scoped}& v, uint32_t& k);")
    for kind, scoped, payload in decls:
        if kind != "struct":
            continue
        examples.append(f"inline void fill_example([[maybe_unused]] ::{scoped}& v, [[maybe_unused]] uint32_t& k) {{")
        for mname, t in payload:
            examples.append("  " + example_expr(t, f"v.{mname}", enums))
        examples.append("}")
    examples.append("}")
    examples.append("#define EXG_MSG_FOR_EACH_STRUCT(X) " + " ".join(f"X(::{s})" for s in structs))

    registry = ["const std::vector<TypeInfo>& all_types() {", "  static const std::vector<TypeInfo> types{"]
    for kind, scoped, _ in decls:
        if kind == "struct":
            registry.append(f'    make_type_info<::{scoped}>(R"IDL({idl_text(scoped, decls, annotations)})IDL"),')
    registry.append("  };\n  return types;\n}")

    def write(name, lines):
        path = os.path.join(out_dir, name)
        text = "\n".join(lines) + "\n"
        if os.path.exists(path) and open(path).read() == text:
            return  # keep the timestamp so dependants do not rebuild
        with open(path, "w") as f:
            f.write(text)

    os.makedirs(os.path.join(out_dir, "exg", "msg"), exist_ok=True)
    write("exg/msg/types.hpp", hpp)
    write("exg/msg/examples.hpp", examples)
    write("types.cpp", ["// Generated by idl/gen_types.py. Do not edit.", '#include "exg/msg/types.hpp"',
                        "namespace exg::msg {"] + cpp + ["}"])
    write("exg/msg/yaml.hpp", ["// Generated by idl/gen_types.py. Do not edit.", "#pragma once",
                               '#include <yaml-cpp/yaml.h>', '#include "exg/msg/types.hpp"', "namespace YAML {"] + yhpp + ["}"])
    write("yaml.cpp", ["// Generated by idl/gen_types.py. Do not edit.", '#include "exg/msg/yaml.hpp"',
                       '#include "exg/msg/yaml_detail.hpp"', "namespace YAML {"] + ycpp + ["}"] +
          ['#include "exg/msg/type_registry.hpp"', "namespace exg::msg {"] + registry + ["}"])


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    parser = Parser()
    try:
        for f in sys.argv[2:]:
            parser.parse_file(f)
    except IdlError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    generate(sys.argv[1], sys.argv[2:], parser.decls, parser.annotations)
    return 0


if __name__ == "__main__":
    sys.exit(main())
