"""The command line of every program (issue 18, item 4; docs/package.md, "Options").

--help and -h print the usage to stdout and exit 0, with a line of meaning for every option of
the synopsis, and docs/package.md shows that text; an unknown option exits non-zero with the
error on stderr and nothing on stdout.
"""
import os
import re
import subprocess
import unittest

BIN = os.environ["FLEXDIE_BIN"]
SOURCE = os.environ["FLEXDIE_SOURCE"]
PROGRAMS = ["flexdie-coupler", "flexdie-sheet", "flexdie-die", "flexdie-spring-chain"]


def run(program, *args):
    return subprocess.run([os.path.join(BIN, program), *args], capture_output=True, text=True,
                          timeout=30)


class Usage(unittest.TestCase):
    def test_help_prints_the_usage_and_exits_0(self):
        for program in PROGRAMS:
            for flag in ["--help", "-h"]:
                with self.subTest(program=program, flag=flag):
                    done = run(program, flag)
                    self.assertEqual(done.returncode, 0, done.stderr)
                    self.assertTrue(done.stdout.startswith(f"usage: {program} "), done.stdout)
                    self.assertEqual(done.stderr, "")

    def test_every_option_of_the_synopsis_has_a_line_of_meaning(self):
        for program in PROGRAMS:
            with self.subTest(program=program):
                text = run(program, "--help").stdout
                synopsis, _, details = text.partition("\n  -")
                options = set(re.findall(r"--[a-z-]+", synopsis))
                self.assertGreaterEqual(len(options), 5, synopsis)
                described = set(re.findall(r"^  (?:-h, )?(--[a-z-]+)\s+\S", "  -" + details,
                                           re.MULTILINE))
                self.assertEqual(options | {"--help"}, described, text)

    def test_docs_show_the_usage_as_printed(self):
        with open(os.path.join(SOURCE, "docs", "package.md")) as f:
            docs = f.read()
        for program in PROGRAMS:
            with self.subTest(program=program):
                self.assertIn(f"```\n{run(program, '--help').stdout}```", docs)

    def test_an_unknown_option_is_an_error(self):
        for program in PROGRAMS:
            with self.subTest(program=program):
                done = run(program, "--no-such-option", "1")
                self.assertNotEqual(done.returncode, 0)
                self.assertIn("--no-such-option", done.stderr)
                self.assertIn(f"{program} --help", done.stderr)
                self.assertEqual(done.stdout, "")


if __name__ == "__main__":
    unittest.main()
