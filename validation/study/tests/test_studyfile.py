"""studyfile.py: a good study file (defaults, roles from the scenes, paths from `root`), the
shipped data/studies/*.yaml, and one bad file per kind of problem, each refused with a message
`<file>: <key>: <message>` naming the file and the key; several problems reported at once; the
command-line tools exit with status 2 and print the message."""
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

from . import _paths
from . import synthetic
from validation.study import studyfile

GOOD = """\
name: t-study
description: a test
root: .
engine: cpu
output_root: out
cases:
  - name: imp-v2-m1.5
    scene: scenes/imp.yaml
  - name: hemi
    scene: scenes/hemi.yaml
  - name: plate
    scene: scenes/plate.yaml
theory:
  bekker_sets:
    - name: apollo
      file: bekker.yaml
  fit:
    case: plate
    min_depth_m: 0.012
"""


class StudyFiles(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name
        os.makedirs(os.path.join(self.d, "scenes"))
        for name, kw in (("imp", {}), ("hemi", {"shape": "hemisphere_nosed", "diameter": 0.04,
                                                "body": "hemisphere", "mass": 2.0}),
                         ("plate", {"motion": "prescribed", "v": 0.25})):
            with open(os.path.join(self.d, "scenes", f"{name}.yaml"), "w") as f:
                f.write(synthetic.scene_yaml(name, **kw))
        with open(os.path.join(self.d, "bekker.yaml"), "w") as f:
            f.write("source: test\nexponent_n: 1.0\nk_c_n_per_m_pow_n_plus_1: 0.0\n"
                    "k_phi_n_per_m_pow_n_plus_2: 1.0e6\n")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, text, name="study.yaml"):
        p = os.path.join(self.d, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def problems(self, text):
        p = self.write(text)
        with self.assertRaises(studyfile.StudyError) as cm:
            studyfile.load_study(p)
        for line in cm.exception.problems:
            self.assertTrue(line.startswith(p + ": "), line)
        return cm.exception.problems

    def test_good_file_and_defaults(self):
        s = studyfile.load_study(self.write(GOOD))
        self.assertEqual(s.name, "t-study")
        self.assertEqual(s.engine, "cpu")
        self.assertEqual(s.output_root, os.path.join(self.d, "out"))
        self.assertEqual([c.role for c in s.cases], ["impact", "hemisphere", "plate_sinkage"])
        self.assertEqual(s.case("imp-v2-m1.5").run_dir, os.path.join(self.d, "out", "imp-v2-m1.5"))
        self.assertEqual(s.case("plate").scene.body.speed_down_m_s, 0.25)
        self.assertEqual(s.fit.case, "plate")
        self.assertEqual(s.fit.min_depth_m, 0.012)
        self.assertEqual(s.fit.min_depth_dp, 2.0)          # defaults
        self.assertIsNone(s.fit.max_depth_m)
        self.assertEqual(s.fit.transient_wave_transits, 4.0)
        self.assertEqual(s.curves.reference_mass_kg, 1.5)
        self.assertEqual(s.curves.velocity_m_s, (1.0, 9.0))
        self.assertFalse(s.use_scene_gap)
        self.assertEqual([b.name for b in s.bekker_sets], ["apollo"])
        # output_root override (the CLIs' --output-root)
        s2 = studyfile.load_study(self.write(GOOD), "/tmp/elsewhere")
        self.assertEqual(s2.output_root, "/tmp/elsewhere")
        # the default root is ../.. of the study file: a file two levels down sees self.d
        os.makedirs(os.path.join(self.d, "a", "b"))
        p = self.write(GOOD.replace("root: .\n", ""), os.path.join("a", "b", "s.yaml"))
        self.assertEqual(studyfile.load_study(p).root, os.path.normpath(self.d))

    def test_shipped_studies_load(self):
        root = _paths.REPO_ROOT
        # convergence-*.yaml are verification/convergence's study files (another format).
        shipped = sorted(f for f in os.listdir(os.path.join(root, "data", "studies"))
                         if f.endswith(".yaml") and not f.startswith("convergence-"))
        self.assertIn("plate-rate-check-medium.yaml", shipped)
        for name in shipped:
            studyfile.load_study(os.path.join(root, "data", "studies", name))
        for name in ("footpad-table3.yaml", "footpad-table3-small.yaml", "smoke.yaml"):
            s = studyfile.load_study(os.path.join(root, "data", "studies", name))
            roles = [c.role for c in s.cases]
            self.assertIn("plate_sinkage", roles, name)
            self.assertIsNotNone(s.fit, name)
            self.assertEqual(s.case(s.fit.case).role, "plate_sinkage")
            if name != "smoke.yaml":
                self.assertEqual(roles.count("impact"), 7, name)
                self.assertEqual(roles.count("hemisphere"), 1, name)
                vm = sorted((c.scene.body.speed_down_m_s, c.scene.body.mass_kg)
                            for c in s.cases if c.role == "impact")
                self.assertEqual(vm, sorted([(2, 1.5), (4, 1.5), (6, 1.5), (8, 1.5), (2, 3.0),
                                             (2, 4.5), (2, 6.0)]), name)

    def test_each_bad_key(self):
        cases = [
            (GOOD.replace("engine: cpu", "enigne: cpu"), "enigne: unknown key; allowed keys"),
            (GOOD.replace("engine: cpu", "engine: fast"), "engine: 'fast' is not an engine"),
            (GOOD.replace("output_root: out\n", ""), "output_root: required key is missing"),
            (GOOD.replace("name: t-study", "name: t study"), "name: 't study' must be"),
            (GOOD.replace("scenes/hemi.yaml", "scenes/nothere.yaml"),
             "cases[1].scene: 'scenes/nothere.yaml' not found"),
            (GOOD.replace("name: hemi", "name: imp-v2-m1.5"),
             "cases[1].name: 'imp-v2-m1.5' appears more than once"),
            (GOOD.replace("    scene: scenes/hemi.yaml\n", "    scene: scenes/hemi.yaml\n    rol: x\n"),
             "cases[1].rol: unknown key"),
            (GOOD.replace("    case: plate\n", "    case: hemi\n"),
             "theory.fit.case: 'hemi' is a hemisphere case; the fit needs a plate_sinkage case"),
            (GOOD.replace("    case: plate\n", "    case: nope\n"),
             "theory.fit.case: 'nope' is not one of the cases"),
            (GOOD + "    max_depth_m: 0.005\n", "theory.fit.max_depth_m: 0.005 must exceed min_depth_m"),
            (GOOD.replace("min_depth_m: 0.012", "min_depth_m: true"),
             "theory.fit.min_depth_m: must be a number"),
            (GOOD.replace("min_depth_m: 0.012", "min_depth_m: -1.0"),
             "theory.fit.min_depth_m: value -1.0 is out of range; allowed: 0 < min_depth_m"),
            (GOOD + "  curves:\n    velocity_m_s: [3.0, 1.0]\n",
             "theory.curves.velocity_m_s: [3.0, 1.0] is out of range"),
            (GOOD + "  curves:\n    samples: 2.5\n", "theory.curves.samples: must be an integer"),
            (GOOD.replace("file: bekker.yaml", "file: nob.yaml"),
             "theory.bekker_sets[0].file: 'nob.yaml' not found"),
            (GOOD.replace("name: apollo", "name: fitted"),
             "theory.bekker_sets[0].name: 'fitted' is used twice or reserved"),
            (GOOD.replace("    scene: scenes/hemi.yaml\n", "    scene: scenes/hemi.yaml\n"
                          "    role: plate_sinkage\n"),
             "cases[1].role: plate_sinkage needs a scene whose body has motion: prescribed"),
            (GOOD + "  use_scene_gap: 1\n", "theory.use_scene_gap: must be true or false"),
            ("name: x\noutput_root: o\ncases: []\n", "cases: must be a non-empty list"),
            ("name: x\noutput_root: o\n", "cases: required key is missing"),
            ("- a\n- b\n", "(top level): must be a YAML mapping"),
            ("name: [unclosed\n", "(file): not valid YAML"),
        ]
        for text, expected in cases:
            with self.subTest(expected=expected):
                msgs = self.problems(text)
                self.assertTrue(any(expected in m for m in msgs), msgs)

    def test_several_problems_at_once(self):
        text = (GOOD.replace("engine: cpu", "engine: fast").replace("output_root: out\n", "")
                .replace("scenes/hemi.yaml", "scenes/nothere.yaml"))
        msgs = self.problems(text)
        self.assertEqual(len(msgs), 3, msgs)
        self.assertIn("engine", msgs[0])
        self.assertIn("output_root", msgs[1])
        self.assertIn("cases[1].scene", msgs[2])

    def test_missing_file(self):
        with self.assertRaisesRegex(studyfile.StudyError, "nothere.yaml: \\(file\\): cannot be read"):
            studyfile.load_study(os.path.join(self.d, "nothere.yaml"))

    def test_clis_exit_2_naming_file_and_key(self):
        p = self.write(GOOD.replace("engine: cpu", "engine: fast"))
        report = os.path.join(_paths.REPO_ROOT, "validation", "report", "make_report.py")
        for cli in (_paths.RUN_STUDY, report):
            r = subprocess.run([sys.executable, "-B", cli, p], capture_output=True, text=True,
                               timeout=120)
            self.assertEqual(r.returncode, 2, (cli, r.stdout, r.stderr))
            self.assertIn(f"{p}: engine: 'fast' is not an engine", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.d, "out")))


if __name__ == "__main__":
    unittest.main()
