#!/usr/bin/python3
"""Scene-file reference: docs/scenes.md from the doc comments of the scene schema, the files
proto/scene.proto (the coupler's part), proto/participant.proto (the participant block) and the
bodies' proto/sheet.proto, proto/die.proto and proto/spring_chain.proto.

    /usr/bin/python3 tools/flexdie_scene_docs.py            write docs/scenes.md
    /usr/bin/python3 tools/flexdie_scene_docs.py --check    compare; exit 1 with a diff if stale

Reads each file's messages (nested ones too), enums, oneofs, fields, extension ranges and
extensions (`extend X { ... }`) with their doc comments (the comment lines directly above an
element, and a trailing comment on its line). A field's or an extension's comment is its
meaning followed by `Unit: U. Default: D. Range: R.`, with `Required.` in place of the Default
part for a field the reader demands (proto/scene.proto's header states the convention). An
element without a doc comment, or a field comment without these parts, is an error naming the
element, its file and line: the generator writes nothing and exits 1, so the reference cannot go
incomplete. Types resolve across the files as protoc resolves them (package scopes). The
reference has a section per file (its package, its extensions with their numbers) and a section
per message. Standard library only.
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
PROTOS = [os.path.join("proto", name + ".proto")
          for name in ("scene", "participant", "sheet", "die", "spring_chain")]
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
class ExtensionRange:
    text: str             # e.g. "100 to max"
    line: int
    doc: str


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
    extension_ranges: List[ExtensionRange] = dataclass_field(default_factory=list)
    schema: Optional["Schema"] = None


@dataclass
class Extension:
    """A field of an `extend` block: `field` declared in `schema` for the message `extendee`
    (as written, e.g. "flexdie.scene.Participant")."""
    field: Field
    extendee: str
    resolved_extendee: Optional[str] = None   # the extended message's full name, if known
    schema: Optional["Schema"] = None

    @property
    def printable(self):
        """The name a text-format file writes in brackets, e.g. "flexdie.sheet.sheet"."""
        package = self.schema.package if self.schema else ""
        return f"{package}.{self.field.name}" if package else self.field.name


@dataclass
class Schema:
    package: str
    messages: List[Message]   # top level, in file order
    enums: List[Enum]         # top level, in file order
    extensions: List[Extension] = dataclass_field(default_factory=list)
    path: str = ""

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
        messages, enums, extensions = [], [], []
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
            elif t.text == "extend":
                extensions.extend(self.extend())
            elif t.text == "service":
                self.next()
                self.ident()
                self.skip_block()
            elif t.text == ";":
                self.next()
            else:
                raise SchemaError(f"{self.path}:{t.line}: unexpected '{t.text}' at top level")
        return Schema(package, messages, enums, extensions, self.path)

    def extend(self):
        self.expect("extend")
        extendee = self.ident().text
        self.expect("{")
        out = []
        while self.peek().text != "}":
            if self.peek().text in ("option", ";"):
                self.skip_statement() if self.peek().text == "option" else self.next()
                continue
            out.append(Extension(self.field(None), extendee))
        self.expect("}")
        return out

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
            elif t.text == "extensions":
                start = self.next()
                words = []
                while self.peek().text != ";":
                    words.append(self.next().text)
                end = self.expect(";")
                msg.extension_ranges.append(
                    ExtensionRange(" ".join(words).replace(" ,", ","), start.line,
                                   self.doc(start.line, end.line)))
            elif t.text in ("option", "reserved"):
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


def _check_field(f, where, problems):
    """Fills the parts of a field's doc comment; a problem naming `where` when it breaks the
    convention."""
    why = _field_problem(f.doc)
    if why:
        problems.append(f"{where} {why}")
        return False
    m = _PARTS.match(f.doc)
    f.meaning, f.unit, f.range = m.group("meaning"), m.group("unit"), m.group("range")
    f.required = m.group("required") is not None
    f.default = None if f.required else m.group("default")
    return True


def parse_schema(text, path="scene.proto"):
    """The schema of a .proto text, every doc comment checked; raises SchemaError naming each
    element without its doc comment (or parts of it) and its line. Types declared in the file
    are resolved; link() resolves the others across files."""
    schema = _Parser(text, path).parse()
    problems = []
    type_names = {m.full_name for m in schema.all_messages()} | {e.full_name for e in schema.all_enums()}
    for msg in schema.all_messages():
        msg.schema = schema
        if not msg.doc:
            problems.append(f"{path}:{msg.line}: message {msg.full_name} has no doc comment")
        for group in msg.oneofs:
            if not group.doc:
                problems.append(f"{path}:{group.line}: oneof {msg.full_name}.{group.name} has no doc comment")
        for r in msg.extension_ranges:
            if not r.doc:
                problems.append(f"{path}:{r.line}: extensions {r.text} of {msg.full_name} has no doc comment")
        for f in msg.fields:
            if (_check_field(f, f"{path}:{f.line}: field {msg.full_name}.{f.name}", problems)
                    and not f.type.startswith("map<")):
                f.resolved = _resolve(f.type, msg.full_name, type_names, schema.package)
    for x in schema.extensions:
        x.schema = schema
        f = x.field
        if _check_field(f, f"{path}:{f.line}: extension {x.printable} of {x.extendee}", problems):
            f.resolved = _resolve(f.type, "", type_names, schema.package)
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


_SCALARS = {"double", "float", "int32", "int64", "uint32", "uint64", "sint32", "sint64",
            "fixed32", "fixed64", "sfixed32", "sfixed64", "bool", "string", "bytes"}


def _resolve_across(type_, package, qualified):
    """The full name with package of `type_` written in `package`, among `qualified`."""
    if type_.startswith("."):
        return type_[1:] if type_[1:] in qualified else None
    parts = package.split(".") if package else []
    for k in range(len(parts), -1, -1):
        candidate = ".".join(parts[:k] + [type_])
        if candidate in qualified:
            return candidate
    return None


def link(schemas):
    """Resolves the types that refer to another file (a field of type Participant, an extend
    of flexdie.scene.Participant) across `schemas`. Message and enum names (without their
    package) must be unique across the files, as the reference's headings are; a SchemaError
    otherwise, or when a type is nowhere declared."""
    qualified, short = {}, {}
    problems = []
    for s in schemas:
        for item in s.all_messages() + s.all_enums():
            full = f"{s.package}.{item.full_name}" if s.package else item.full_name
            if item.full_name in short and short[item.full_name] is not s:
                problems.append(f"{s.path}:{item.line}: {item.full_name} is also declared in "
                                f"{short[item.full_name].path}")
            qualified[full] = item.full_name
            short[item.full_name] = s
    for s in schemas:
        for m in s.all_messages():
            for f in m.fields:
                if f.resolved is None and f.type not in _SCALARS and not f.type.startswith("map<"):
                    full = _resolve_across(f.type, s.package, qualified)
                    if full is None:
                        problems.append(f"{s.path}:{f.line}: field {m.full_name}.{f.name}: "
                                        f"type {f.type} is declared in none of the files")
                    else:
                        f.resolved = qualified[full]
        for x in s.extensions:
            full = _resolve_across(x.extendee, s.package, qualified)
            if full is None:
                problems.append(f"{s.path}:{x.field.line}: extend {x.extendee}: declared in none "
                                f"of the files")
            else:
                x.resolved_extendee = qualified[full]
            if x.field.resolved is None and x.field.type not in _SCALARS:
                full = _resolve_across(x.field.type, s.package, qualified)
                x.field.resolved = qualified[full] if full else None
    if problems:
        raise SchemaError("\n".join(problems))
    return schemas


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

<!-- Generated from the doc comments of proto/scene.proto, proto/participant.proto,
     proto/sheet.proto, proto/die.proto and proto/spring_chain.proto by
     tools/flexdie_scene_docs.py; do not edit. After changing a comment there, refresh this file
     with
       {refresh}
     (the test tools.scene_docs fails while it is stale). -->

A scene file describes one run: its participants (the sheet, the flexible die, stand-in spring
chains, or any other body with a participant program), the rigid tools, the contact pairs
between their surfaces, the load, when the run stops and what it writes. It is a protocol-buffer
text-format message of type `flexdie.scene.Scene` (schema `proto/scene.proto`); the scenes of
this repository are `cases/*.textproto`. Fields are `name: value` pairs, messages are blocks
`name {{ ... }}`, enum values are written by name, repeated fields are given once per entry (or
as a list `[a, b]`), and `#` starts a comment. A few lines of
`cases/al1060_hydraulic_bulge.textproto`:

```
name: "al1060_hydraulic_bulge"
participant {{
  role: "sheet"
  [flexdie.sheet.sheet] {{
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
}}
loading {{ control: POLE_RISE trial_increment: 0.5 }}   # mm of pole rise per increment
end {{ bulge_height: 36.0 }}
```

## Participants and their bodies

Each `participant {{ ... }}` block is one process: its `role`, the `command` the launcher starts
(default `{{bin}}/flexdie-<role>`) and its body, a block `[package.name] {{ ... }}` of the body's
own type. The body types are extensions of `flexdie.scene.Participant`, each declared in its own
`.proto` file: `[flexdie.sheet.sheet]` (`proto/sheet.proto`, the program `flexdie-sheet`),
`[flexdie.die.die]` (`proto/die.proto`, `flexdie-die`) and `[flexdie.stand_in.spring_chain]`
(`proto/spring_chain.proto`, the stand-ins `flexdie-spring-chain` and
`tests/fixtures/spring_chain.py`):

```
participant {{ role: "die" [flexdie.die.die] {{ radius: 50.0 height: 40.0 ... }} }}
participant {{
  role: "right"
  command: ["{{python}}", "{{scene}}/../tests/fixtures/spring_chain.py"]
  [flexdie.stand_in.spring_chain] {{ nodes: 6 x0: 12.0 spacing: -1.0 }}
}}
```

A new body type needs no change to flexdie: its own `.proto` file (proto2) declares the body's
message and `extend flexdie.scene.Participant {{ optional MyBody my_body = N; }}` with a number
N from the registry of `Participant` below, and its participant program reads its own block (in
C++ with `protocol/SceneReader.hpp`, `SceneReader::body`, as `protocol/SheetBlock.cpp` does; in
Python with `flexdie.participant.body(scene, role, my_pb2.my_body)`). The coupler reads the roles
and commands and skips every body of a type it does not link.

## Checking a scene

The coupler's scene loader (`protocol/SceneLoader.cpp`) reads the coupler's part before anything
starts, fills the defaults of `base/SceneParameters.hpp` and checks every range; each
participant reads its own body when it starts (`protocol/SheetBlock.cpp`, `DieBlock.cpp`,
`SpringChainBlock.cpp`, with the defaults of `base/SheetParameters.hpp`, `DieParameters.hpp`,
`SpringChainParameters.hpp`). The first error stops the process with `file:line:column:
message`, the path of a body's field starting with its participant's role. To validate a scene,
give it to the coupler and let it start the participants:

```
build/bin/flexdie-coupler --scene FILE --launch
```

An invalid coupler part ends at once with, for example,
`flexdie-coupler: error bad.textproto:11:12: numerics.normal_penalty_factor = 0 lies outside
[0.001, 1e+08]`; an invalid body stops its participant, for example `flexdie-spring-chain
(left): error: bad.textproto:6:5: left.nodes = 2 lies outside [3, 10000]`, and with it the
coupler (`participant 'left' stopped before connecting`). Without `--launch` a valid scene waits
for its participants (until `numerics.handshake_timeout_s`, or `--handshake-timeout SECONDS`).
`./flexdie run FILE` builds and runs everything.

## How to read the tables

One section per schema file, with its package and the extensions it declares (with their
numbers), then one section per message of the file, in the order the file's root (`Scene`, or
the body an extension declares) reaches them (each message where a field first refers to it),
with the enums declared in it. The columns:

- **Unit**: `none` for dimensionless numbers, flags, names, enums and blocks.
- **Default**: what the reader uses when the field is absent; **required**: the reader rejects
  a scene without it. `absent` for a block means the block is not given, with the effect the
  meaning states. An enum field set to its value 0 (`*_UNSPECIFIED`, or `QUADRATIC` of
  `MooneyRivlinMaterial.Volumetric`) counts as absent.
- **Range**: `[a, b]` includes the end, `(a, b)` excludes it, `inf` is infinity; `any` means
  the reader checks no range (a number must still be finite). A value outside is an error at
  its `file:line:column`.
"""


def _file_heading(s):
    return f"File {s.path}"


def render(schemas, root="Scene"):
    """docs/scenes.md as text, from one schema or a list of them (one per file, linked)."""
    if isinstance(schemas, Schema):
        schemas = [schemas]
    link(schemas)
    by_name = {m.full_name: m for s in schemas for m in s.all_messages()}
    enum_by_name = {e.full_name: e for s in schemas for e in s.all_enums()}
    extensions_of = {}   # message full name -> [Extension, ...]
    used_at = {}         # message full name -> ["Scene.participant", ...]
    for s in schemas:
        for m in s.all_messages():
            for f in m.fields:
                if f.resolved in by_name:
                    used_at.setdefault(f.resolved, []).append(f"`{m.full_name}.{f.name}`")
        for x in s.extensions:
            extensions_of.setdefault(x.resolved_extendee, []).append(x)
            if x.field.resolved in by_name:
                used_at.setdefault(x.field.resolved, []).append(
                    f"`[{x.printable}]` (extension {x.field.number} of {x.resolved_extendee})")

    def file_order(s):
        """The file's messages: from the root (or the file's extension types) through the fields
        that refer to them within the file, each where a field first refers to it; the others
        in file order."""
        own = {m.full_name for m in s.all_messages()}
        order, seen = [], set()

        def visit(m):
            seen.add(m.full_name)
            order.append(m)
            for f in m.fields:
                if f.resolved in own and f.resolved not in seen:
                    visit(by_name[f.resolved])

        starts = ([root] if root in own else []) + [x.field.resolved for x in s.extensions]
        for name in starts:
            if name in own and name not in seen:
                visit(by_name[name])
        for m in s.all_messages():
            if m.full_name not in seen:
                visit(m)
        return order

    def type_text(f):
        if f.resolved in by_name:
            t = f"[{f.resolved}](#{_slug(_message_heading(by_name[f.resolved]))})"
        elif f.resolved in enum_by_name:
            t = f"[{f.resolved}](#{_slug(_enum_heading(enum_by_name[f.resolved]))})"
        else:
            t = f.type
        return f"repeated {t}" if f.label == "repeated" else t

    def message_link(name):
        return f"[{name}](#{_slug(_message_heading(by_name[name]))})" if name in by_name else f"`{name}`"

    out = [INTRO.format(refresh=REFRESH)]
    for s in schemas:
        order = file_order(s)
        out.append(f"## {_file_heading(s)}\n")
        about = f"Package `{s.package}`." if s.package else "No package."
        if order:
            about += " Messages: " + ", ".join(message_link(m.full_name) for m in order) + "."
        out.append(_paragraph(about) + "\n")
        if s.extensions:
            out.append("Extensions declared here, written `[name] { ... }` in the extended message's block:\n")
            out.append("| Extension | Number | Extends | Type | Meaning | Unit | Default | Range |")
            out.append("|---|---|---|---|---|---|---|---|")
            for x in s.extensions:
                f = x.field
                default = "**required**" if f.required else _cell(f.default)
                out.append(f"| `[{x.printable}]` | {f.number} | {message_link(x.resolved_extendee)} | "
                           f"{type_text(f)} | {_cell(f.meaning)} | {_cell(f.unit)} | {default} | "
                           f"{_cell(f.range)} |")
            out.append("")
        for m in order:
            out.append(f"## {_message_heading(m)}\n")
            out.append(_paragraph(m.doc) + "\n")
            if m.full_name in used_at:
                out.append(_paragraph(f"Used as: {', '.join(used_at[m.full_name])}.") + "\n")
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
            for r in m.extension_ranges:
                out.append(_paragraph(f"Extensions `{r.text}`: {r.doc}") + "\n")
            if m.extension_ranges and m.full_name in extensions_of:
                out.append("| Extension | Number | Type | Declared in |")
                out.append("|---|---|---|---|")
                for x in sorted(extensions_of[m.full_name], key=lambda x: x.field.number):
                    out.append(f"| `[{x.printable}]` | {x.field.number} | {type_text(x.field)} | "
                               f"[{x.schema.path}](#{_slug(_file_heading(x.schema))}) |")
                out.append("")
            for e in m.enums:
                out.append(_render_enum(e))
        for e in s.enums:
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
    ap.add_argument("--proto", action="append",
                    help="a schema file, once per file in the reference's order (default: %s)"
                         % ", ".join(PROTOS))
    ap.add_argument("--output", default=os.path.join(ROOT, DOCS), help="the docs file (default: %(default)s)")
    args = ap.parse_args(argv)
    protos = args.proto or [os.path.join(ROOT, p) for p in PROTOS]

    def shown(path):
        return os.path.relpath(path, ROOT) if os.path.abspath(path).startswith(ROOT + os.sep) else path

    try:
        schemas, problems = [], []
        for path in protos:
            with open(path, encoding="utf-8") as f:
                try:
                    schemas.append(parse_schema(f.read(), shown(path)))
                except SchemaError as e:
                    problems.append(str(e))
        if problems:
            raise SchemaError("\n".join(problems))
        text = render(schemas)
    except SchemaError as e:
        print(f"flexdie_scene_docs: {e}", file=sys.stderr)
        print(f"flexdie_scene_docs: every message, enum, enum value, oneof and extension range needs a doc "
              f"comment, every field and extension one of the form {CONVENTION}; nothing written",
              file=sys.stderr)
        return 1
    except OSError as e:
        print(f"flexdie_scene_docs: {e}", file=sys.stderr)
        return 1

    sources = ", ".join(shown(p) for p in protos)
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
            fromfile=f"{args.output} (on disk)", tofile=f"{args.output} (from {sources})"))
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
