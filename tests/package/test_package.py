"""The installed package (docs/package.md; issue 18, items 1-3).

`cmake --install` of this build into a temporary prefix; examples/cpp_participant, copied out of
the source tree, configured and built against that prefix alone (-DCMAKE_PREFIX_PATH); the demo
scene with its C++ chain replaced by the example, run through the INSTALLED flexdie-coupler
--launch, against the same scene with the installed flexdie-spring-chain. Nothing the runs use
lies in the source or build tree: the scenes, the Python stand-in (a copy) and the output are in
the temporary folder, and the Python chain finds coupling_pb2 only through the PYTHONPATH the
installed launcher sets (PREFIX/share/flexdie/python). A coarse forming run from the prefix
checks the installed sheet and die and the installed report tool.

Tolerance 1e-10 relative (to the largest value of the compared column): both chains build the
same tangents and solve the same small linear systems (LDL^T of K_II, then the coupler's
interface solve), so the two runs differ by round-off only (observed: none); a wrong partition,
interface map, limit or commit moves these numbers by far more than 1e-10.
"""
import csv
import glob
import os
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ["FLEXDIE_SOURCE"]
BUILD = os.environ["FLEXDIE_BUILD"]
CMAKE = os.environ.get("CMAKE_COMMAND", "cmake")
TOLERANCE = 1e-10

# cases/spring_chains.textproto with the right chain's limit raised from 0.002 to 0.0036, so that
# the step is cut by the left chain (the example) in 29 increments and by the right one in 21.
SCENE = """
name: "{name}"
participant {{
  role: "left"  command: "{left}"
  [flexdie.stand_in.spring_chain] {{
    nodes: 8  x0: 0.0  spacing: 1.0  stiffness: 100.0  cubic: 40.0
    interface_nodes: 2  driven: true  elongation_increment_limit: 0.002
  }}
}}
participant {{
  role: "right"  command: "{{python}}"  command: "{python_chain}"
  [flexdie.stand_in.spring_chain] {{
    nodes: 6  x0: 12.0  spacing: -1.0  stiffness: 60.0  cubic: 10.0
    interface_nodes: 2  driven: false  elongation_increment_limit: 0.0036
  }}
}}
tie {{ first: "left.end"  second: "right.end"  stiffness: 50.0 }}
loading {{ control: STROKE  trial_increment: 0.05 }}
end {{ increments: 50 }}
"""


def run(argv, **kw):
    done = subprocess.run(argv, capture_output=True, text=True, timeout=240, **kw)
    if done.returncode != 0:
        raise AssertionError(f"{' '.join(argv)} exited with {done.returncode}:\n"
                             f"{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    return done


def texts(path, name):
    with open(path) as f:
        return [row[name] for row in csv.DictReader(f)]


def column(path, name):
    return [float(v) for v in texts(path, name)]


class InstalledPackage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="flexdie_pkg_")
        cls.prefix = os.path.join(cls.tmp, "prefix")
        run([CMAKE, "--install", BUILD, "--prefix", cls.prefix])
        # The example as a researcher would have it: a folder of its own, outside both trees.
        example = os.path.join(cls.tmp, "cpp_participant")
        shutil.copytree(os.path.join(SOURCE, "examples", "cpp_participant"), example)
        cls.example_build = os.path.join(cls.tmp, "build-example")
        run([CMAKE, "-S", example, "-B", cls.example_build, f"-DCMAKE_PREFIX_PATH={cls.prefix}"])
        run([CMAKE, "--build", cls.example_build, "-j", "2"])
        cls.example = os.path.join(cls.example_build, "example-spring-chain")
        cls.python_chain = os.path.join(cls.tmp, "spring_chain.py")
        shutil.copy(os.path.join(SOURCE, "tests", "fixtures", "spring_chain.py"), cls.python_chain)
        cls.coupler = os.path.join(cls.prefix, "bin", "flexdie-coupler")
        cls.runs = {name: cls.coupled_run(name, left)
                    for name, left in [("example", cls.example),
                                       ("builtin", "{bin}/flexdie-spring-chain")]}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def coupled_run(cls, name, left):
        scene = os.path.join(cls.tmp, f"{name}.textproto")
        with open(scene, "w") as f:
            f.write(SCENE.format(name=name, left=left, python_chain=cls.python_chain))
        out = os.path.join(cls.tmp, f"out_{name}")
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        run([cls.coupler, "--scene", scene, "--launch", "--output", out], cwd=cls.tmp, env=env)
        return out

    def test_layout(self):
        p = self.prefix
        for path in ["bin/flexdie-coupler", "bin/flexdie-sheet", "bin/flexdie-die",
                     "bin/flexdie-spring-chain",
                     "include/flexdie/base/CoupledParticipant.hpp",
                     "include/flexdie/base/SceneParameters.hpp",
                     "include/flexdie/protocol/ParticipantProcess.hpp",
                     "include/flexdie/coupling.pb.h", "include/flexdie/scene.pb.h",
                     "include/flexdie/run_record.pb.h",
                     "share/flexdie/proto/coupling.proto", "share/flexdie/proto/scene.proto",
                     "share/flexdie/python/coupling_pb2.py", "share/flexdie/python/scene_pb2.py",
                     "share/flexdie/tools/flexdie_report.py"]:
            self.assertTrue(os.path.exists(os.path.join(p, path)), path)
        for lib in ["base", "proto", "protocol"]:
            self.assertEqual(len(glob.glob(f"{p}/lib*/libflexdie_{lib}.*")), 1, lib)
        for name in ["flexdieConfig.cmake", "flexdieConfigVersion.cmake", "flexdieTargets.cmake"]:
            self.assertEqual(len(glob.glob(f"{p}/lib*/cmake/flexdie/{name}")), 1, name)

    def test_example_is_built_from_the_prefix_alone(self):
        # Its compile and link lines name the prefix, never flexdie's source or build tree.
        text = ""
        for path in glob.glob(f"{self.example_build}/CMakeFiles/example-spring-chain.dir/*.*"):
            with open(path, errors="replace") as f:
                text += f.read()
        self.assertIn(self.prefix + "/include/flexdie", text)
        self.assertNotIn(SOURCE + "/", text)
        self.assertNotIn(BUILD + "/", text)
        # It has the options of every participant (runParticipantProcess).
        usage = run([self.example, "--help"]).stdout
        self.assertTrue(usage.startswith("usage: example-spring-chain --scene FILE"), usage)

    def test_example_chain_equals_the_builtin_chain(self):
        example, builtin = self.runs["example"], self.runs["builtin"]
        # Both chains' final displacements (the right one is the Python chain, moved by the left
        # one through the tie) and the stroke and step fraction of every increment.
        checks = [(f"{role}_final.csv", "u") for role in ("left", "right")]
        checks += [("history.csv", "stroke"), ("history.csv", "r_min")]
        for file, name in checks:
            a = column(os.path.join(example, file), name)
            b = column(os.path.join(builtin, file), name)
            self.assertEqual(len(a), len(b), file)
            scale = max(abs(v) for v in b)
            self.assertGreater(scale, 0, f"{file} {name} is all zero")
            for i, (x, y) in enumerate(zip(a, b)):
                self.assertLessEqual(abs(x - y), TOLERANCE * scale, f"{file} {name} row {i}")
        # Which limit cut each step, and where: the same, and the example's own limit among them.
        limits = [texts(os.path.join(run, "history.csv"), "limit") for run in (example, builtin)]
        self.assertEqual(limits[0], limits[1])
        self.assertEqual(len(limits[0]), 50)
        self.assertIn("r2 (left: spring 0)", limits[0])
        self.assertIn("r2 (right: spring 0)", limits[0])
        self.assertGreater(column(os.path.join(example, "history.csv"), "stroke")[-1], 0.0)

    def test_forming_run_from_the_prefix_with_its_report(self):
        # Coarse scene A (tests/integration/scenes) with plots: the installed flexdie-sheet and
        # flexdie-die ({bin}/flexdie-ROLE), and the installed share/flexdie/tools/flexdie_report.py.
        with open(os.path.join(SOURCE, "tests", "integration", "scenes",
                               "coarse_scene_a.textproto")) as f:
            text = f.read()
        self.assertIn("plots: false", text)
        scene = os.path.join(self.tmp, "coarse_scene_a.textproto")
        with open(scene, "w") as f:
            f.write(text.replace("plots: false", "plots: true"))
        out = os.path.join(self.tmp, "out_coarse_a")
        done = run([self.coupler, "--scene", scene, "--launch", "--output", out], cwd=self.tmp)
        self.assertNotIn("warning", done.stderr)
        for name in ["report.md", "history.png", "profile_h8.csv", "die_h8.csv"]:
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        self.assertAlmostEqual(column(os.path.join(out, "history.csv"), "h")[-1], 8.0, delta=1e-9)


if __name__ == "__main__":
    unittest.main()
