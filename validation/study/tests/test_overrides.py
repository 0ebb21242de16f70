"""overrides.py and the study file's scene overrides: dotted keys applied to a scene document
(nested keys, list entries, keys the base leaves out, whole mappings, null), their refusals; the
study file's scene_overrides (top level, per case) and matrix (generated names, variants
restricted to some cases, empty suffixes, conflicts between axes), each bad key reported as
`<file>: <where>.<key>: <message>`; the derived scene written to OUTPUT_ROOT/scenes/CASE.yaml
(atomic, a header naming the base and the overrides) and run; the staleness check on the
overridden keys; `sph validate`'s refusal reported as a study-file problem naming the override,
with a stand-in sph and, where one is given (SPH_EXECUTABLE), the real one."""
import os
import stat
import subprocess
import sys
import tempfile
import unittest

from validation.study import overrides, pipeline, rundirs, studyfile, tools
from verification.common import yaml_io

from . import _paths
from . import synthetic

BASE = {"name": "b", "numerics": {"particle_spacing_m": 0.005},
        "domain": {"bed_size_m": [0.2, 0.2, 0.1]},
        "bodies": [{"name": "footpad", "mass_kg": 1.5}],
        "run": {"end_time_s": 0.03, "stop_when": {"at_rest": True, "rest_window_s": 0.01}}}


class Apply(unittest.TestCase):
    def test_keys(self):
        self.assertEqual(overrides.parse_key("bodies[0].mass_kg"), ["bodies", 0, "mass_kg"])
        self.assertEqual(overrides.key_text(["bodies", 0, "mass_kg"]), "bodies[0].mass_kg")
        for bad in ("", "a..b", "a.b-c", "a[x]", "a.[0]", 3):
            with self.assertRaises(overrides.OverrideError):
                overrides.parse_key(bad)

    def test_apply(self):
        out = overrides.apply(BASE, [
            ("numerics.boundary_treatment", "adami"),          # a key the base leaves out
            ("numerics.particle_spacing_m", 0.01),
            ("bodies[0].mass_kg", 3.0),
            ("domain.bed_size_m[2]", 0.2),
            ("initial_state.settling.duration_s", 0.05),       # a block the base leaves out
            ("run.stop_when", {"free_flight": True}),          # a mapping replaces the mapping
            ("run.end_time_s", None)])                         # null: removed (the default)
        self.assertEqual(out["numerics"], {"particle_spacing_m": 0.01,
                                           "boundary_treatment": "adami"})
        self.assertEqual(out["bodies"][0]["mass_kg"], 3.0)
        self.assertEqual(out["domain"]["bed_size_m"], [0.2, 0.2, 0.2])
        self.assertEqual(out["initial_state"], {"settling": {"duration_s": 0.05}})
        self.assertEqual(out["run"], {"stop_when": {"free_flight": True}})
        self.assertEqual(BASE["numerics"], {"particle_spacing_m": 0.005})   # base unchanged
        self.assertEqual(BASE["run"]["end_time_s"], 0.03)

    def test_refusals(self):
        for key, msg in (("numerics.particle_spacing_m.x", "numerics.particle_spacing_m is the "
                          "value 0.005 in the base scene, not a mapping"),
                         ("bodies[3].mass_kg", "bodies has 1 entries in the base scene; [3]"),
                         ("numerics[0]", "numerics is a mapping in the base scene, not a list"),
                         ("walls[0].x", "walls is not in the base scene")):
            with self.assertRaises(overrides.OverrideError) as cm:
                overrides.apply(BASE, [(key, 1)])
            self.assertIn(msg, str(cm.exception))

    def test_same_and_overlap(self):
        self.assertTrue(overrides.same(0.01, 0.010000000000001))
        self.assertFalse(overrides.same(0.01, 0.0100001))
        self.assertFalse(overrides.same(True, 1))
        self.assertTrue(overrides.same({"at_rest": True}, {"at_rest": True, "x": 1}))
        self.assertFalse(overrides.same({"at_rest": True}, {"x": 1}))
        self.assertTrue(overrides.same([1, 2], [1.0, 2.0]))
        self.assertTrue(overrides.overlap("run.stop_when", "run.stop_when.at_rest"))
        self.assertFalse(overrides.overlap("run.stop_when", "run.end_time_s"))
        self.assertEqual(overrides.describe([("a.b", "zero"), ("c", {"x": True}), ("d", None)]),
                         "a.b=zero, c={x: true}, d=null")


STUDY = """\
name: ov
root: .
engine: cpu
output_root: out
scene_overrides:
  numerics.particle_spacing_m: 0.01
cases:
  - name: a
    scene: scenes/a.yaml
    scene_overrides: {run.end_time_s: 0.02}
  - name: b
    scene: scenes/b.yaml
matrix:
  axes:
    bt:
      - name: cp
        scene_overrides: {numerics.boundary_treatment: constitutive_points}
      - name: adami
        scene_overrides: {numerics.boundary_treatment: adami}
    init:
      - {name: geostatic, suffix: ""}
      - name: zero
        cases: [b]
        scene_overrides: {initial_state.stress: zero, initial_state.settling.duration_s: 0.05}
"""

FAKE_SPH = """#!/bin/sh
# stand-in sph: `validate` refuses the treatment 'adam' and dp 0.007; `run` records its
# arguments and writes a complete run directory
if [ "$1" = validate ]; then
  if grep -q 'boundary_treatment: adam$' "$2"; then
    echo "$2: numerics.boundary_treatment: 'adam' is not a boundary treatment" >&2; exit 2; fi
  if grep -q 'particle_spacing_m: 0.007' "$2"; then
    echo "$2: domain.bed_size_m[0]: value 0.2 is 28.57 particle spacings" >&2; exit 2; fi
  echo "$2: valid scene"; exit 0
fi
echo "$@" >> "{calls}"
out=""; prev=""
for a in "$@"; do [ "$prev" = "-o" ] && out="$a"; prev="$a"; done
mkdir -p "$out"
cp "$2" "$out/scene.resolved.yaml"
name=$(sed -n 's/^name: //p' "$2")
printf '{{"scene": {{"name": "%s"}}, "bodies": []}}' "$name" > "$out/summary.json"
"""


class StudyOverrides(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name
        os.makedirs(os.path.join(self.d, "scenes"))
        for n in ("a", "b"):
            with open(os.path.join(self.d, "scenes", f"{n}.yaml"), "w") as f:
                f.write(synthetic.scene_yaml(n, bed=(0.2, 0.2, 0.1)))
        self.calls = os.path.join(self.d, "calls.txt")
        self.sph = os.path.join(self.d, "fake-sph")
        with open(self.sph, "w") as f:
            f.write(FAKE_SPH.format(calls=self.calls))
        os.chmod(self.sph, os.stat(self.sph).st_mode | stat.S_IEXEC)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, text):
        p = os.path.join(self.d, "study.yaml")
        with open(p, "w") as f:
            f.write(text)
        return p

    def problems(self, text):
        p = self.write(text)
        with self.assertRaises(studyfile.StudyError) as cm:
            studyfile.load_study(p)
        for line in cm.exception.problems:
            self.assertTrue(line.startswith(p + ": "), line)
        return "\n".join(cm.exception.problems)

    def test_expansion(self):
        s = studyfile.load_study(self.write(STUDY))
        self.assertEqual([c.name for c in s.cases],
                         ["a--cp", "a--adami", "b--cp", "b--cp--zero", "b--adami",
                          "b--adami--zero"])
        c = s.case("b--adami--zero")
        self.assertEqual(c.scene_path,
                         os.path.join(self.d, "out", "scenes", "b--adami--zero.yaml"))
        self.assertEqual(c.base_scene_path, os.path.join(self.d, "scenes", "b.yaml"))
        self.assertEqual(c.run_dir, os.path.join(self.d, "out", "b--adami--zero"))
        self.assertEqual((c.base_case, c.variant), ("b", {"bt": "adami", "init": "zero"}))
        self.assertEqual(c.scene.name, "b--adami--zero")
        self.assertEqual(c.scene.dp_m, 0.01)
        self.assertEqual(c.scene_doc["numerics"]["boundary_treatment"], "adami")
        self.assertEqual(c.scene_doc["initial_state"],
                         {"stress": "zero", "settling": {"duration_s": 0.05}})
        self.assertEqual(c.scene.checks["numerics.particle_spacing_m"], 0.01)
        self.assertEqual(c.role, "impact")
        a = s.case("a--cp")
        self.assertEqual(a.scene.end_time_s, 0.02)          # the case's own override
        self.assertEqual(s.case("b--cp").scene.end_time_s, 0.03)
        self.assertEqual([o.origin for o in a.overrides],
                         ["scene_overrides", "cases[0].scene_overrides",
                          "matrix.axes.bt[0].scene_overrides"])
        # a case without overrides runs its scene file as before
        plain = studyfile.load_study(self.write(
            "name: p\nroot: .\noutput_root: out\ncases:\n  - {name: a, scene: scenes/a.yaml}\n"))
        self.assertEqual(plain.cases[0].scene_path, os.path.join(self.d, "scenes", "a.yaml"))
        self.assertEqual(plain.cases[0].overrides, [])
        # matrix.cases: only those expanded
        s = studyfile.load_study(self.write(STUDY.replace("matrix:\n", "matrix:\n  cases: [a]\n")
                                            .replace("cases: [b]", "cases: [a]")))
        self.assertEqual([c.name for c in s.cases], ["a--cp", "a--cp--zero", "a--adami",
                                                     "a--adami--zero", "b"])

    def test_bad_overrides(self):
        for text, msg in (
                (STUDY.replace("{run.end_time_s: 0.02}", "{run..end_time_s: 0.02}"),
                 "cases[0].scene_overrides.run..end_time_s: 'run..end_time_s' is not a dotted key"),
                (STUDY.replace("{run.end_time_s: 0.02}", "{run.end_time_s.x: 1}"),
                 "cases[0].scene_overrides.run.end_time_s.x: case 'a--cp': run.end_time_s is "
                 "the value 0.03 in the base scene, not a mapping"),
                (STUDY.replace("{run.end_time_s: 0.02}", "0.02"),
                 "cases[0].scene_overrides: must be a mapping {dotted.key: value}"),
                (STUDY.replace("cases: [b]", "cases: [zz]"),
                 "matrix.axes.init[1].cases: 'zz' is not one of the cases it may name (a, b)"),
                (STUDY.replace('suffix: ""}', 'suffix: "", cases: [b]}'),
                 "matrix.axes.init: no variant applies to case 'a'"),
                (STUDY.replace("{initial_state.stress: zero,", "{numerics.boundary_treatment: x,"),
                 "matrix.axes.init[1].scene_overrides.numerics.boundary_treatment: also set by "
                 "matrix.axes.bt[0].scene_overrides.numerics.boundary_treatment "
                 "(case 'b--cp--zero')"),
                (STUDY.replace("- name: adami", "- name: adami\n        suffix: cp"),
                 "matrix.axes.bt[1].suffix: 'cp' is the case-name suffix of another variant"),
                (STUDY.replace("- name: adami", "- name: adami\n        colour: red"),
                 "matrix.axes.bt[1].colour: unknown key; allowed keys: name, suffix, cases"),
                (STUDY.replace("matrix:\n", "matrix:\n  cases: [a]\n")
                 .replace("cases: [b]", "cases: [a]")
                 .replace("  - name: b\n", "  - name: a--cp\n"),
                 "cases[1].name: 'a--cp' appears more than once"),
                (STUDY.replace("matrix:\n  axes:", "matrix:\n  axis:"),
                 "matrix.axis: unknown key; allowed keys: cases, axes")):
            with self.subTest(msg=msg):
                self.assertIn(msg, self.problems(text))

    def study(self, text=STUDY):
        return studyfile.load_study(self.write(text))

    def test_derived_scene_written_and_run(self):
        s = self.study()
        t = tools.find_tools(self.d, sph=self.sph)
        log = []
        rep = pipeline.run_cases(s, t, only=["b--adami--zero"], dry_run=True, log=log.append)
        self.assertEqual(rep[0][1], "would-run")
        self.assertFalse(os.path.exists(os.path.join(self.d, "out")))   # a dry run writes nothing
        self.assertIn("would write scene " + s.case("b--adami--zero").scene_path, log[0])
        self.assertIn("numerics.boundary_treatment=adami", log[0])
        rep = pipeline.run_cases(s, t, only=["b--adami--zero"], log=log.append)
        self.assertEqual(rep, [("b--adami--zero", "ok", s.case("b--adami--zero").run_dir)])
        path = s.case("b--adami--zero").scene_path
        with open(self.calls) as f:
            self.assertEqual(f.read().split()[:2], ["run", path])
        with open(path) as f:
            text = f.read()
        self.assertTrue(text.replace("\n# ", " ").startswith(
            "# Derived scene of case 'b--adami--zero' of the study study.yaml: the base scene "
            "scenes/b.yaml with the overrides numerics.particle_spacing_m=0.01,"), text)
        self.assertIn("initial_state.settling.duration_s=0.05", text.replace("\n# ", " "))
        self.assertEqual(yaml_io.loads(text), s.case("b--adami--zero").scene_doc)
        self.assertEqual([f for f in os.listdir(os.path.dirname(path)) if f.endswith(".tmp")], [])
        # complete; then the study's treatment changes: the run is stale, naming the key
        self.assertTrue(pipeline.status_of(s.case("b--adami--zero")).complete)
        s2 = self.study(STUDY.replace("{numerics.boundary_treatment: adami}",
                                      "{numerics.boundary_treatment: mirror}"))
        st = pipeline.status_of(s2.case("b--adami--zero"))
        self.assertEqual(st.state, rundirs.STALE)
        self.assertIn("numerics.boundary_treatment", st.reason)
        # a resolved scene writes the keys out in full: still complete
        run = s.case("b--adami--zero").run_dir
        doc = yaml_io.load_file(os.path.join(run, "scene.resolved.yaml"))
        doc["run"]["stop_when"] = {"at_rest": False}
        doc["initial_state"]["settling"]["damping_per_s"] = 200.0
        with open(os.path.join(run, "scene.resolved.yaml"), "w") as f:
            f.write(yaml_io.dumps(doc))
        self.assertTrue(pipeline.status_of(s.case("b--adami--zero")).complete)
        doc["initial_state"]["settling"]["duration_s"] = 0.0
        with open(os.path.join(run, "scene.resolved.yaml"), "w") as f:
            f.write(yaml_io.dumps(doc))
        st = pipeline.status_of(s.case("b--adami--zero"))
        self.assertIn("initial_state.settling.duration_s", st.reason)

    def test_validate_refusals(self):
        s = self.study(STUDY.replace("{numerics.boundary_treatment: adami}",
                                     "{numerics.boundary_treatment: adam}"))
        with tempfile.TemporaryDirectory() as tmp:
            probs = overrides.validate(s, s.cases, self.sph, tmp)
        f = s.file
        self.assertEqual(probs, [
            f"{f}: matrix.axes.bt[1].scene_overrides.numerics.boundary_treatment: case "
            f"'{n}': sph validate: numerics.boundary_treatment: 'adam' is not a boundary "
            "treatment" for n in ("a--adami", "b--adami", "b--adami--zero")])
        # a key no override set: the case's derived scene is named, with its overrides
        s = self.study(STUDY.replace("particle_spacing_m: 0.01", "particle_spacing_m: 0.007"))
        with tempfile.TemporaryDirectory() as tmp:
            probs = overrides.validate(s, [s.case("a--cp")], self.sph, tmp)
        self.assertEqual(len(probs), 1)
        self.assertTrue(probs[0].startswith(f"{f}: cases[0].scene_overrides: case 'a--cp': the "
                                            "derived scene (base scenes/a.yaml; "
                                            "numerics.particle_spacing_m=0.007"), probs[0])
        self.assertIn("refused by sph validate: ", probs[0])
        self.assertIn("domain.bed_size_m[0]: value 0.2", probs[0])

    def test_cli(self):
        p = self.write(STUDY.replace("{numerics.boundary_treatment: adami}",
                                     "{numerics.boundary_treatment: adam}"))
        base = [sys.executable, "-B", _paths.RUN_STUDY, p, "--sph", self.sph, "--no-analysis",
                "--no-theory"]
        r = subprocess.run(base + ["--dry-run"], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(f"{p}: matrix.axes.bt[1].scene_overrides.numerics.boundary_treatment: "
                      "case 'a--adami': sph validate:", r.stderr)
        self.assertFalse(os.path.exists(self.calls))
        self.assertFalse(os.path.exists(os.path.join(self.d, "out")))
        r = subprocess.run(base, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertFalse(os.path.exists(self.calls))               # nothing ran
        self.write(STUDY)
        r = subprocess.run(base + ["--write-scenes"], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("derived scenes: 6 valid", r.stdout)
        self.assertEqual(len(os.listdir(os.path.join(self.d, "out", "scenes"))), 6)
        self.assertFalse(os.path.exists(self.calls))
        r = subprocess.run(base + ["--only", "a--cp"], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(self.calls) as f:
            self.assertEqual(len(f.readlines()), 1)

    def test_shipped_model_form_study(self):
        s = studyfile.load_study(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "model-form-cpu.yaml"))
        self.assertEqual(len(s.cases), 32)
        treatments = ("constitutive_points", "adami", "mirror", "dynamic_pressure")
        for c in s.cases:
            doc = c.scene_doc
            self.assertEqual((c.scene.dp_m, doc["domain"]["symmetry"], c.scene.end_time_s),
                             (0.01, "quarter", 0.15), c.name)
            self.assertEqual(doc["run"]["stop_when"], {"free_flight": True, "at_rest": True})
            self.assertIn(doc["numerics"]["boundary_treatment"], treatments)
            zero = c.name.endswith("--stress-zero")
            self.assertEqual(zero, c.base_case == "case2-v4-m1.5" and
                             c.variant["initial_state"] == "stress-zero")
            if zero:
                self.assertEqual(doc["initial_state"], {"stress": "zero",
                                                        "settling": {"duration_s": 0.05}})
        vm = sorted({(c.scene.body.speed_down_m_s, c.scene.body.mass_kg) for c in s.cases})
        self.assertEqual(vm, sorted([(2, 1.5), (4, 1.5), (6, 1.5), (8, 1.5), (2, 3.0), (2, 4.5),
                                     (2, 6.0)]))
        self.assertEqual(sorted(c.variant["boundary"] for c in s.cases),
                         sorted(treatments * 8))
        self.assertIsNone(s.fit)

    @unittest.skipUnless(_paths.have(_paths.SPH), "no sph executable (SPH_EXECUTABLE)")
    def test_real_sph_validate(self):
        s = self.study()
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(overrides.validate(s, s.cases, _paths.SPH, tmp), [])
        s = self.study(STUDY.replace("{numerics.boundary_treatment: adami}",
                                     "{numerics.boundry_treatment: adami}"))
        with tempfile.TemporaryDirectory() as tmp:
            probs = overrides.validate(s, [s.case("a--adami")], _paths.SPH, tmp)
        self.assertEqual(len(probs), 1, probs)
        self.assertTrue(probs[0].startswith(
            f"{s.file}: matrix.axes.bt[1].scene_overrides.numerics.boundry_treatment: case "
            "'a--adami': sph validate: numerics.boundry_treatment: unknown key"), probs[0])


if __name__ == "__main__":
    unittest.main()
