"""The scene-reference generator (tools/flexdie_scene_docs.py) on tiny inline schemas:

- a field without a doc comment, or with a comment that lacks its Unit/Default/Range parts, is
  rejected with an error naming the field and its line;
- a message, enum or enum value without a doc comment is rejected likewise;
- a nested message, an enum and a oneof come out in the tables, sections in the order the root
  message reaches them, with the required fields marked and trailing comments read;
- --check on a stale file exits 1 with a diff and the refresh command, on a fresh one 0;
- several files: a type of another file resolves through the package scopes, an extension
  (`extend`) and an extension range need their doc comments, the extensions come out with their
  numbers in their file's section and in the extended message's, a message name declared in two
  files is an error.
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import flexdie_scene_docs as docs  # noqa: E402

GOOD = """\
// Header, not a doc comment of anything.
syntax = "proto3";
package demo;

// A leaf message.
message Leaf {
  // Length of the leaf. Unit: mm. Default: 2.5. Range: [0, 10].
  optional double length = 1;
}

// The root.
message Scene {
  // Name of the scene. Unit: none. Required. Range: any.
  optional string name = 1;
  // A nested block.
  message Inner {
    // How many. Unit: none. Default: 3. Range: [1, 6].
    optional int32 count = 1;
  }
  // The kinds.
  enum Kind {
    // Not set.
    KIND_UNSPECIFIED = 0;
    RED = 1;  // The red kind.
  }
  Inner inner = 2;  // The inner block. Unit: none. Default: absent. Range: an Inner block.
  // Which kind. Unit: none. Default: RED. Range: any value.
  optional Kind kind = 3;
  // One of two.
  oneof choice {
    // A leaf. Unit: none. Default: absent. Range: a Leaf block.
    Leaf leaf = 4;
    // A number. Unit: N. Default: 0. Range: (0, inf).
    double force = 5;
  }
}
"""


def schema_error(text):
    """The message of the SchemaError that parsing text raises."""
    try:
        docs.parse_schema(text, "demo.proto")
    except docs.SchemaError as e:
        return str(e)
    raise AssertionError("no SchemaError raised")


class RejectsIncompleteDocs(unittest.TestCase):
    def test_field_without_comment_is_named_with_its_line(self):
        text = GOOD.replace("    // How many. Unit: none. Default: 3. Range: [1, 6].\n", "")
        self.assertNotEqual(text, GOOD)
        message = schema_error(text)
        line = text.splitlines().index("    optional int32 count = 1;") + 1
        self.assertIn(f"demo.proto:{line}: field Scene.Inner.count has no doc comment", message)

    def test_comment_without_range_is_named(self):
        text = GOOD.replace("Default: 2.5. Range: [0, 10].", "Default: 2.5.")
        message = schema_error(text)
        self.assertIn("field Leaf.length doc comment lacks 'Range: ...'", message)
        line = GOOD.splitlines().index("  optional double length = 1;") + 1
        self.assertIn(f"demo.proto:{line}: ", message)

    def test_comment_without_unit_and_default_is_named(self):
        message = schema_error(GOOD.replace("How many. Unit: none. Default: 3.", "How many."))
        self.assertIn("field Scene.Inner.count doc comment lacks 'Unit: ...' and 'Default: ...' or 'Required.'",
                      message)

    def test_parts_out_of_order_are_rejected(self):
        message = schema_error(GOOD.replace("Unit: mm. Default: 2.5. Range: [0, 10].",
                                            "Range: [0, 10]. Unit: mm. Default: 2.5."))
        self.assertIn("field Leaf.length doc comment does not end in", message)

    def test_message_enum_and_value_without_comment_are_named(self):
        text = (GOOD.replace("// A leaf message.\n", "")
                .replace("  // The kinds.\n", "")
                .replace("RED = 1;  // The red kind.", "RED = 1;"))
        message = schema_error(text)
        self.assertIn("message Leaf has no doc comment", message)
        self.assertIn("enum Scene.Kind has no doc comment", message)
        self.assertIn("enum value Scene.Kind.RED has no doc comment", message)

    def test_a_blank_line_detaches_a_comment(self):
        message = schema_error(GOOD.replace("Range: [0, 10].\n  optional double length",
                                            "Range: [0, 10].\n\n  optional double length"))
        self.assertIn("field Leaf.length has no doc comment", message)


class RendersTheTables(unittest.TestCase):
    def setUp(self):
        self.schema = docs.parse_schema(GOOD, "demo.proto")
        self.text = docs.render(self.schema)

    def test_fields_are_parsed_with_their_parts(self):
        scene = next(m for m in self.schema.messages if m.name == "Scene")
        fields = {f.name: f for f in scene.fields}
        self.assertTrue(fields["name"].required)
        self.assertEqual(fields["inner"].meaning, "The inner block.")   # trailing comment
        self.assertEqual(fields["inner"].resolved, "Scene.Inner")
        self.assertEqual(fields["kind"].resolved, "Scene.Kind")
        self.assertEqual(fields["force"].oneof, "choice")
        self.assertEqual((fields["force"].unit, fields["force"].default, fields["force"].range),
                         ("N", "0", "(0, inf)"))

    def test_nested_message_and_enum_come_out_in_the_tables(self):
        self.assertIn("## Scene.Inner\n", self.text)
        self.assertIn("| `count` | int32 | How many. | none | 3 | [1, 6] |", self.text)
        self.assertIn("| `inner` | [Scene.Inner](#sceneinner) | The inner block. | none | absent |", self.text)
        self.assertIn("### Enum Scene.Kind\n", self.text)
        self.assertIn("| `kind` | [Scene.Kind](#enum-scenekind) | Which kind. | none | RED | any value |", self.text)
        self.assertIn("| `RED` | 1 | The red kind. |", self.text)
        self.assertIn("| `KIND_UNSPECIFIED` | 0 | Not set. |", self.text)

    def test_required_oneof_and_order(self):
        self.assertIn("| `name` | string | Name of the scene. | none | **required** | any |", self.text)
        self.assertIn("| `force` (oneof `choice`) | double | A number. | N | 0 | (0, inf) |", self.text)
        self.assertIn("Oneof `choice` (`leaf`, `force`): One of two.", self.text)
        # From the root: Scene, then Inner (field 2), then Leaf (field 4), though Leaf comes first
        # in the file.
        order = [self.text.index(h) for h in ("## Scene\n", "## Scene.Inner\n", "## Leaf\n")]
        self.assertEqual(order, sorted(order))
        self.assertIn("Used as: `Scene.leaf`.", self.text)


ROOT = GOOD.replace("  Inner inner = 2;", "  // The bodies. Extension numbers 100 and above.\n  extensions 100 to max;\n  Inner inner = 2;")

BODY = """\
syntax = "proto2";
package demo.body;
import "demo.proto";

// A body of the scene.
message Body {
  // Mass of the body. Unit: kg. Default: 1. Range: (0, inf).
  optional double mass = 1;
  // Its leaf. Unit: none. Default: absent. Range: a Leaf block.
  optional Leaf leaf = 2;
}

extend demo.Scene {
  // The scene's body. Unit: none. Required. Range: a Body block.
  optional Body body = 100;
}
"""


class SeveralFiles(unittest.TestCase):
    def setUp(self):
        self.schemas = [docs.parse_schema(ROOT, "demo.proto"), docs.parse_schema(BODY, "body.proto")]
        self.text = docs.render(self.schemas)

    def test_types_resolve_across_the_files(self):
        body = self.schemas[1].messages[0]
        self.assertEqual({f.name: f.resolved for f in body.fields}["leaf"], "Leaf")
        self.assertEqual(self.schemas[1].extensions[0].resolved_extendee, "Scene")
        self.assertIn("| `leaf` | [Leaf](#leaf) | Its leaf. | none | absent | a Leaf block |", self.text)

    def test_extensions_come_out_with_their_numbers(self):
        self.assertIn("## File body.proto\n", self.text)
        self.assertIn("| `[demo.body.body]` | 100 | [Scene](#scene) | [Body](#body) | The scene's body. "
                      "| none | **required** | a Body block |", self.text)
        self.assertIn("Extensions `100 to max`: The bodies. Extension numbers 100 and above.", self.text)
        self.assertIn("| `[demo.body.body]` | 100 | [Body](#body) | [body.proto](#file-bodyproto) |",
                      self.text)
        self.assertIn("Used as: `[demo.body.body]` (extension 100 of Scene).", self.text)
        order = [self.text.index(h) for h in ("## File demo.proto\n", "## Scene\n",
                                              "## File body.proto\n", "## Body\n")]
        self.assertEqual(order, sorted(order))

    def test_an_extension_without_doc_is_named(self):
        message = schema_error(BODY.replace("  // The scene's body. Unit: none. Required. Range: a Body block.\n", ""))
        line = BODY.splitlines().index("  optional Body body = 100;")
        self.assertIn(f"demo.proto:{line}: extension demo.body.body of demo.Scene has no doc comment", message)

    def test_an_extension_range_without_doc_is_named(self):
        message = schema_error(ROOT.replace("  // The bodies. Extension numbers 100 and above.\n", ""))
        self.assertIn("extensions 100 to max of Scene has no doc comment", message)

    def test_a_name_in_two_files_and_an_unknown_type_are_errors(self):
        again = docs.parse_schema('syntax = "proto2";\npackage demo.other;\n'
                                  '// Another leaf.\nmessage Leaf {\n}\n', "other.proto")
        with self.assertRaises(docs.SchemaError) as caught:
            docs.link([docs.parse_schema(ROOT, "demo.proto"), again])
        self.assertIn("other.proto:4: Leaf is also declared in demo.proto", str(caught.exception))
        with self.assertRaises(docs.SchemaError) as caught:
            docs.link([docs.parse_schema(BODY, "body.proto")])
        self.assertIn("field Body.leaf: type Leaf is declared in none of the files", str(caught.exception))


class CheckOption(unittest.TestCase):
    def run_main(self, *args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = docs.main(list(args))
        return code, out.getvalue(), err.getvalue()

    def test_stale_then_fresh(self):
        with tempfile.TemporaryDirectory() as d:
            proto, md = os.path.join(d, "demo.proto"), os.path.join(d, "demo.md")
            with open(proto, "w") as f:
                f.write(GOOD)
            with open(md, "w") as f:
                f.write("# old\n")
            code, out, err = self.run_main("--check", "--proto", proto, "--output", md)
            self.assertEqual(code, 1)
            self.assertIn("-# old", out)
            self.assertIn("is stale", err)
            self.assertIn(docs.REFRESH, err)
            self.assertEqual(self.run_main("--proto", proto, "--output", md)[0], 0)
            self.assertEqual(self.run_main("--check", "--proto", proto, "--output", md)[0], 0)

    def test_incomplete_schema_writes_nothing(self):
        with tempfile.TemporaryDirectory() as d:
            proto, md = os.path.join(d, "demo.proto"), os.path.join(d, "demo.md")
            with open(proto, "w") as f:
                f.write(GOOD.replace("  // Which kind. Unit: none. Default: RED. Range: any value.\n", ""))
            code, _, err = self.run_main("--proto", proto, "--output", md)
            self.assertEqual(code, 1)
            self.assertIn("field Scene.kind has no doc comment", err)
            self.assertFalse(os.path.exists(md))


if __name__ == "__main__":
    unittest.main()
