#!/usr/bin/python3
"""Scene-file reference: docs/scenes.md from the doc comments of proto/scene.proto.

    /usr/bin/python3 tools/flexdie_scene_docs.py            write docs/scenes.md
    /usr/bin/python3 tools/flexdie_scene_docs.py --check    compare; exit 1 with a diff if stale

Reads the schema's messages (nested ones too), enums, oneofs and fields with their doc comments
(the comment lines directly above an element, and a trailing comment on its line). A field's
comment is its meaning followed by `Unit: U. Default: D. Range: R.`, with `Required.` in place
of the Default part for a field the loader demands (proto/scene.proto's header states the
convention). An element without a doc comment, or a field comment without these parts, is an
error naming the element and its line: the generator writes nothing and exits 1, so the
reference cannot go incomplete. Standard library only.
"""
import argparse
import difflib
import os
import re
import sys
import textwrap
from dataclasses import dataclass, field as dataclass_field
from typing import List, Optional

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROTO = os.path.join("proto", "scene.proto")
DOCS = os.path.join("docs", "scenes.md")
REFRESH = "/usr/bin/python3 tools/flexdie_scene_docs.py"
CONVENTION = "`<meaning>. Unit: <unit>. Default: <value>. Range: <range>.` (or `Required.` for the Default part)"


class SchemaError(Exception):
    """One or more problems of the schema or its doc comments, one per line of the message."""


# ---- the model ---------------------------------------------------------------------------------

@dataclass
class Field:
    name: str
    label: str            # "", "optional" or "repeated"
    type: str             # as written in the schema, e.g. "double", "Sheet.PressureControl"
    number: int
    line: int
    doc: str
    oneof: Optional[str] = None
    meaning: str = ""
    unit: str = ""
    default: Optional[str] = None   # None when required
    required: bool = False
    range: str = ""
    resolved: Optional[str] = None  # full name of the message or enum type, if any


@dataclass
class EnumValue:
    name: str
    number: int
    line: int
    doc: str


@dataclass
class Enum:
    name: str
    full_name: str        # without the package, e.g. "Sheet.PressureControl"
    line: int
    doc: str
    values: List[EnumValue] = dataclass_field(default_factory=list)


@dataclass
class Oneof:
    name: str
    line: int
    doc: str
    fields: List[str] = dataclass_field(default_factory=list)


@dataclass
class Message:
    name: str
    full_name: str        # without the package, e.g. "RigidTool.Piece"
    line: int
    doc: str
    fields: List[Field] = dataclass_field(default_factory=list)
    messages: List["Message"] = dataclass_field(default_factory=list)
    enums: List[Enum] = dataclass_field(default_factory=list)
    oneofs: List[Oneof] = dataclass_field(default_factory=list)


@dataclass
class Schema:
    package: str
    messages: List[Message]   # top level, in file order
    enums: List[Enum]         # top level, in file order

    def all_messages(self):
        def walk(ms):
            for m in ms:
                yield m
                yield from walk(m.messages)
        return list(walk(self.messages))

    def all_enums(self):
        out = list(self.enums)
        for m in self.all_messages():
            out.extend(m.enums)
        return out


# ---- tokenizer -----------------------------------------------------------------------------------

_TOKEN = re.compile(r"""
    (?P<line_comment>//[^\n]*)
  | (?P<block_comment>/\*.*?\*/)
  | (?P<string>"(?:[^"\\\n]|\\.)*"|'(?:[^'\\\n]|\\.)*')
  | (?P<number>-?(?:0[xX][0-9a-fA-F]+|\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?))
  | (?P<ident>\.?[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)
  | (?P<symbol>[{}\[\]()<>;=,:.-])
  | (?P<space>\s+)
""", re.VERBOSE | re.DOTALL)


@dataclass
class Token:
    text: str
    line: int


def _tokenize(text, path):
    """Code tokens, and the comment text of each line (1-based) that holds a comment."""
    tokens, comments = [], {}
    pos, line = 0, 1
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise SchemaError(f"{path}:{line}: unexpected character {text[pos]!r}")
        kind, s = m.lastgroup, m.group()
        if kind == "line_comment":
            comments.setdefault(line, []).append(s[2:].strip())
        elif kind == "block_comment":
            for i, part in enumerate(s[2:-2].split("\n")):
                part = part.strip().lstrip("*").strip()
                if part:
                    comments.setdefault(line + i, []).append(part)
        elif kind != "space":
            tokens.append(Token(s, line))
        line += s.count("\n")
        pos = m.end()
    return tokens, {k: " ".join(v) for k, v in comments.items()}


# ---- parser --------------------------------------------------------------------------------------

class _Parser:
    def __init__(self, text, path):
        self.path = path
        self.tokens, self.comments = _tokenize(text, path)
        self.code_lines = {t.line for t in self.tokens}
        self.used_comment_lines = set()
        self.i = 0

    # token access
    def peek(self, k=0):
        j = self.i + k
        return self.tokens[j] if j < len(self.tokens) else Token("", self.tokens[-1].line if self.tokens else 1)

    def next(self):
        t = self.peek()
        if not t.text:
            raise SchemaError(f"{self.path}:{t.line}: unexpected end of file")
        self.i += 1
        return t

    def expect(self, text):
        t = self.next()
        if t.text != text:
            raise SchemaError(f"{self.path}:{t.line}: expected '{text}', found '{t.text}'")
        return t

    def ident(self):
        t = self.next()
        if not re.fullmatch(r"\.?[A-Za-z_][\w.]*", t.text):
            raise SchemaError(f"{self.path}:{t.line}: expected a name, found '{t.text}'")
        return t

    def skip_statement(self):
        """Up to and including the next ';' at this nesting depth (options, reserved, ...)."""
        depth = 0
        while True:
            t = self.next()
            if t.text in ("{", "[", "("):
                depth += 1
            elif t.text in ("}", "]", ")"):
                depth -= 1
            elif t.text == ";" and depth == 0:
                return t

    def skip_block(self):
        """A '{ ... }' block (a service), braces balanced."""
        self.expect("{")
        depth = 1
        while depth:
            t = self.next()
            depth += {"{": 1, "}": -1}.get(t.text, 0)

    # comments
    def doc(self, first_line, last_line):
        """The leading comment block above first_line and the trailing comments of the element's
        lines, joined into one paragraph."""
        lead = []
        ln = first_line - 1
        while ln in self.comments and ln not in self.code_lines and ln not in self.used_comment_lines:
            lead.append(self.comments[ln])
            ln -= 1
        lead.reverse()
        for k in range(ln + 1, first_line):
            self.used_comment_lines.add(k)
        trail = []
        for k in range(first_line, last_line + 1):
            if k in self.comments and k in self.code_lines:
                trail.append(self.comments[k])
                self.used_comment_lines.add(k)
        return " ".join(" ".join(lead + trail).split())

    # grammar
    def parse(self):
        package = ""
        messages, enums = [], []
        while self.i < len(self.tokens):
            t = self.peek()
            if t.text in ("syntax", "edition"):
                self.skip_statement()
            elif t.text == "package":
                self.next()
                package = self.ident().text
                self.expect(";")
            elif t.text in ("import", "option"):
                self.skip_statement()
            elif t.text == "message":
                messages.append(self.message(""))
            elif t.text == "enum":
                enums.append(self.enum(""))
            elif t.text in ("service", "extend"):
                self.next()
                self.ident()
                self.skip_block()
            elif t.text == ";":
                self.next()
            else:
                raise SchemaError(f"{self.path}:{t.line}: unexpected '{t.text}' at top level")
        return Schema(package, messages, enums)

    def message(self, scope):
        start = self.expect("message")
        name = self.ident().text
        brace = self.expect("{")
        full = f"{scope}.{name}" if scope else name
        msg = Message(name, full, start.line, self.doc(start.line, brace.line))
        while self.peek().text != "}":
            t = self.peek()
            if t.text == "message":
                msg.messages.append(self.message(full))
            elif t.text == "enum":
                msg.enums.append(self.enum(full))
            elif t.text == "oneof":
                self.oneof(msg)
            elif t.text in ("option", "reserved", "extensions"):
                self.skip_statement()
            elif t.text == ";":
                self.next()
            else:
                msg.fields.append(self.field(None))
        self.expect("}")
        return msg

    def oneof(self, msg):
        start = self.expect("oneof")
        name = self.ident().text
        brace = self.expect("{")
        group = Oneof(name, start.line, self.doc(start.line, brace.line))
        while self.peek().text != "}":
            if self.peek().text == "option":
                self.skip_statement()
                continue
            f = self.field(name)
            group.fields.append(f.name)
            msg.fields.append(f)
        self.expect("}")
        msg.oneofs.append(group)

    def field(self, oneof):
        start = self.peek()
        label = ""
        if start.text in ("optional", "repeated", "required"):
            label = self.next().text
        if self.peek().text == "map":
            self.next()
            self.expect("<")
            key = self.ident().text
            self.expect(",")
            value = self.ident().text
            self.expect(">")
            type_ = f"map<{key}, {value}>"
        else:
            type_ = self.ident().text
        name = self.ident().text
        self.expect("=")
        number_tok = self.next()
        if not re.fullmatch(r"\d+", number_tok.text):
            raise SchemaError(f"{self.path}:{number_tok.line}: field {name}: expected a field number, found '{number_tok.text}'")
        if self.peek().text == "[":
            end = self.skip_statement()
        else:
            end = self.expect(";")
        return Field(name, label, type_, int(number_tok.text), start.line,
                     self.doc(start.line, end.line), oneof)

    def enum(self, scope):
        start = self.expect("enum")
        name = self.ident().text
        brace = self.expect("{")
        full = f"{scope}.{name}" if scope else name
        e = Enum(name, full, start.line, self.doc(start.line, brace.line))
        while self.peek().text != "}":
            t = self.peek()
            if t.text in ("option", "reserved"):
                self.skip_statement()
                continue
            if t.text == ";":
                self.next()
                continue
            vname = self.ident().text
            self.expect("=")
            num = self.next()
            if not re.fullmatch(r"-?(\d+|0[xX][0-9a-fA-F]+)", num.text):
                raise SchemaError(f"{self.path}:{num.line}: enum value {vname}: expected a number, found '{num.text}'")
            end = self.skip_statement() if self.peek().text == "[" else self.expect(";")
            e.values.append(EnumValue(vname, int(num.text, 0), t.line, self.doc(t.line, end.line)))
        self.expect("}")
        return e


# ---- doc comments ----------------------------------------------------------------------------------

_PARTS = re.compile(
    r"^(?P<meaning>.*?)\s*"
    r"Unit: (?P<unit>.+?)\.\s+"
    r"(?:Default: (?P<default>.+?)\.|(?P<required>Required)\.)\s+"
    r"Range: (?P<range>.+?)\.$")


def _field_problem(doc):
    """Why a field's doc comment breaks the convention, or None."""
    if not doc:
        return "has no doc comment"
    m = _PARTS.match(doc)
    if m and m.group("meaning"):
        return None
    if m:
        return "doc comment has no meaning sentence before 'Unit:'"
    missing = [part for part, present in (
        ("'Unit: ...'", "Unit: " in doc),
        ("'Default: ...' or 'Required.'", "Default: " in doc or "Required." in doc),
        ("'Range: ...'", "Range: " in doc)) if not present]
    if missing:
        return "doc comment lacks " + " and ".join(missing)
    return "doc comment does not end in 'Unit: U. Default: D. Range: R.' (or 'Required.'), in this order"


def _resolve(type_, scope, names, package):
    """Full name (without the package) of a message or enum type seen from scope, or None."""
    t = type_
    if t.startswith("."):
        t = t[1:]
        if package and t.startswith(package + "."):
            t = t[len(package) + 1:]
        return t if t in names else None
    parts = scope.split(".") if scope else []
    for k in range(len(parts), -1, -1):
        candidate = ".".join(parts[:k] + [t])
        if candidate in names:
            return candidate
    if package and t.startswith(package + "."):
        rest = t[len(package) + 1:]
        return rest if rest in names else None
    return None


def parse_schema(text, path="scene.proto"):
    """The schema of a .proto text, every doc comment checked; raises SchemaError naming each
    element without its doc comment (or parts of it) and its line."""
    schema = _Parser(text, path).parse()
    problems = []
    type_names = {m.full_name for m in schema.all_messages()} | {e.full_name for e in schema.all_enums()}
    for msg in schema.all_messages():
        if not msg.doc:
            problems.append(f"{path}:{msg.line}: message {msg.full_name} has no doc comment")
        for group in msg.oneofs:
            if not group.doc:
                problems.append(f"{path}:{group.line}: oneof {msg.full_name}.{group.name} has no doc comment")
        for f in msg.fields:
            why = _field_problem(f.doc)
            if why:
                problems.append(f"{path}:{f.line}: field {msg.full_name}.{f.name} {why}")
                continue
            m = _PARTS.match(f.doc)
            f.meaning, f.unit, f.range = m.group("meaning"), m.group("unit"), m.group("range")
            f.required = m.group("required") is not None
            f.default = None if f.required else m.group("default")
            if not f.type.startswith("map<"):
                f.resolved = _resolve(f.type, msg.full_name, type_names, schema.package)
    for e in schema.all_enums():
        if not e.doc:
            problems.append(f"{path}:{e.line}: enum {e.full_name} has no doc comment")
        for v in e.values:
            if not v.doc:
                problems.append(f"{path}:{v.line}: enum value {e.full_name}.{v.name} has no doc comment")
    if problems:
        problems.sort(key=lambda p: int(p.split(":")[1]))
        raise SchemaError("\n".join(problems))
    return schema


# ---- markdown --------------------------------------------------------------------------------------

def _slug(heading):
    """GitHub's anchor of a heading."""
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def _inline(text):
    """Markdown of comment text: outside code spans, a '<' that would open an HTML tag becomes
    '&lt;' ('0 <= r' stays as it is)."""
    parts = re.split(r"(`[^`]*`)", text)
    return "".join(p if k % 2 else re.sub(r"<(?=[A-Za-z/!?])", "&lt;", p) for k, p in enumerate(parts))


def _cell(text):
    """Markdown of comment text in a table cell: as _inline, and '|' escaped."""
    return _inline(text).replace("|", "\\|")


def _paragraph(text):
    """Markdown of comment text as a paragraph, wrapped at 100 columns."""
    return textwrap.fill(_inline(text), width=100, break_long_words=False, break_on_hyphens=False)


def _message_heading(m):
    return m.full_name


def _enum_heading(e):
    return f"Enum {e.full_name}"


INTRO = """\
# Scene files

<!-- Generated from the doc comments of proto/scene.proto by tools/flexdie_scene_docs.py; do
     not edit. After changing a comment there, refresh this file with
       {refresh}
     (the test tools.scene_docs fails while it is stale). -->

A scene file describes one run: the bodies (the sheet, the flexible die, or stand-in spring
chains), the rigid tools, the contact pairs between their surfaces, the load, when the run stops
and what it writes. It is a protocol-buffer text-format message of type `flexdie.scene.Scene`
(schema `proto/scene.proto`); the scenes of this repository are `cases/*.textproto`. Fields are
`name: value` pairs, messages are blocks `name {{ ... }}`, enum values are written by name,
repeated fields are given once per entry (or as a list `[a, b]`), and `#` starts a comment.
A few lines of `cases/al1060_hydraulic_bulge.textproto`:

```
name: "al1060_hydraulic_bulge"
sheet {{
  blank_radius: 50.0
  thickness: 1.0
  mid_surface_z: 40.5
  elements: 33
  material {{
    young_modulus: 69800.0
    poisson_ratio: 0.3
    swift {{ k: 163.0 n: 0.27 eps0: 0.0055 }}
  }}
  fluid_pressure: POLE_RISE
}}
loading {{ control: POLE_RISE trial_increment: 0.5 }}   # mm of pole rise per increment
end {{ bulge_height: 36.0 }}
```

The scene loader (`protocol/SceneLoader.cpp`) reads the file before anything starts, fills the
defaults of `base/SceneParameters.hpp` and checks every range; the first error stops it with
`file:line:column: message`. To validate a scene, give it to the coupler:

```
build/bin/flexdie-coupler --scene FILE
```

An invalid scene ends at once with, for example,
`flexdie-coupler: error bad.textproto:2:26: spring_chain[0].nodes = 2 lies outside [3, 10000]`;
a valid one goes on to wait for its participants (`--launch` starts them; without them it stops
after `numerics.handshake_timeout_s`, or `--handshake-timeout SECONDS`). `./flexdie run FILE`
builds and runs everything.

## How to read the tables

One section per message, in the order the schema reaches them from `Scene` (each message where
a field first refers to it), with the enums declared in it. The columns:

- **Unit**: `none` for dimensionless numbers, flags, names, enums and blocks.
- **Default**: what the loader uses when the field is absent; **required**: the loader rejects
  a scene without it. `absent` for a block means the block is not given, with the effect the
  meaning states. An enum field set to its value 0 (`*_UNSPECIFIED`, or `QUADRATIC` of
  `MooneyRivlinMaterial.Volumetric`) counts as absent.
- **Range**: `[a, b]` includes the end, `(a, b)` excludes it, `inf` is infinity; `any` means
  the loader checks no range (a number must still be finite). A value outside is an error at
  its `file:line:column`.
"""


def render(schema, root="Scene"):
    """docs/scenes.md as text."""
    by_name = {m.full_name: m for m in schema.all_messages()}
    enum_by_name = {e.full_name: e for e in schema.all_enums()}
    order, seen = [], set()
    used_at = {}   # message full name -> ["Scene.sheet", ...]

    def visit(m):
        seen.add(m.full_name)
        order.append(m)
        for f in m.fields:
            if f.resolved in by_name:
                used_at.setdefault(f.resolved, []).append(f"{m.full_name}.{f.name}")
        for f in m.fields:
            if f.resolved in by_name and f.resolved not in seen:
                visit(by_name[f.resolved])

    if root in by_name:
        visit(by_name[root])
    for m in schema.all_messages():   # messages the root does not reach, in file order
        if m.full_name not in seen:
            visit(m)

    def type_text(f):
        if f.resolved in by_name:
            t = f"[{f.resolved}](#{_slug(_message_heading(by_name[f.resolved]))})"
        elif f.resolved in enum_by_name:
            t = f"[{f.resolved}](#{_slug(_enum_heading(enum_by_name[f.resolved]))})"
        else:
            t = f.type
        return f"repeated {t}" if f.label == "repeated" else t

    out = [INTRO.format(refresh=REFRESH)]
    for m in order:
        out.append(f"## {_message_heading(m)}\n")
        out.append(_paragraph(m.doc) + "\n")
        if m.full_name in used_at:
            places = ", ".join(f"`{p}`" for p in used_at[m.full_name])
            out.append(_paragraph(f"Used as: {places}.") + "\n")
        elif m.full_name == root:
            out.append("The top level of a scene file.\n")
        if m.fields:
            out.append("| Field | Type | Meaning | Unit | Default | Range |")
            out.append("|---|---|---|---|---|---|")
            for f in m.fields:
                name = f"`{f.name}`" + (f" (oneof `{f.oneof}`)" if f.oneof else "")
                default = "**required**" if f.required else _cell(f.default)
                out.append(f"| {name} | {type_text(f)} | {_cell(f.meaning)} | {_cell(f.unit)} | "
                           f"{default} | {_cell(f.range)} |")
            out.append("")
        for group in m.oneofs:
            members = ", ".join(f"`{n}`" for n in group.fields)
            out.append(_paragraph(f"Oneof `{group.name}` ({members}): {group.doc}") + "\n")
        for e in m.enums:
            out.append(_render_enum(e))
    for e in schema.enums:
        out.append(_render_enum(e, level="##"))
    return "\n".join(out).rstrip("\n") + "\n"


def _render_enum(e, level="###"):
    lines = [f"{level} {_enum_heading(e)}\n", _paragraph(e.doc) + "\n",
             "| Value | Number | Meaning |", "|---|---|---|"]
    for v in e.values:
        lines.append(f"| `{v.name}` | {v.number} | {_cell(v.doc)} |")
    return "\n".join(lines) + "\n"


# ---- command line ----------------------------------------------------------------------------------

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="compare the generated text with the docs file; exit 1 with a diff if it differs")
    ap.add_argument("--proto", default=os.path.join(ROOT, PROTO), help="the schema (default: %(default)s)")
    ap.add_argument("--output", default=os.path.join(ROOT, DOCS), help="the docs file (default: %(default)s)")
    args = ap.parse_args(argv)

    shown = os.path.relpath(args.proto, ROOT) if args.proto.startswith(ROOT + os.sep) else args.proto
    try:
        with open(args.proto, encoding="utf-8") as f:
            text = render(parse_schema(f.read(), shown))
    except SchemaError as e:
        print(f"flexdie_scene_docs: {e}", file=sys.stderr)
        print(f"flexdie_scene_docs: every message, enum, enum value and oneof needs a doc comment, every "
              f"field one of the form {CONVENTION}; nothing written", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"flexdie_scene_docs: {e}", file=sys.stderr)
        return 1

    if args.check:
        try:
            with open(args.output, encoding="utf-8") as f:
                current = f.read()
        except FileNotFoundError:
            current = ""
        if current == text:
            print(f"flexdie_scene_docs: {args.output} is up to date")
            return 0
        sys.stdout.writelines(difflib.unified_diff(
            current.splitlines(keepends=True), text.splitlines(keepends=True),
            fromfile=f"{args.output} (on disk)", tofile=f"{args.output} (from {shown})"))
        print(f"flexdie_scene_docs: {args.output} is stale (diff above); refresh it with: {REFRESH}",
              file=sys.stderr)
        return 1

    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"flexdie_scene_docs: wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
