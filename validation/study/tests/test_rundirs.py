"""rundirs.py and pipeline.run_cases: the completeness of run directories written in the
docs/OUTPUTS.md layout (missing, empty, FAILED, RUNNING, *.incomplete, no or bad summary.json,
stale, complete), the --rerun removal (and its refusal of a directory `sph run` did not write),
and the orchestration with a fake `sph` (a script that records its calls and writes a run
directory): complete runs are not re-run, failed ones are reported and left alone without
--rerun and re-run with it, --dry-run runs nothing."""
import os
import stat
import sys
import tempfile
import textwrap
import unittest

from validation.study import pipeline, rundirs, studyfile, tools
from verification.common import yaml_io

from . import _paths  # noqa: F401
from . import synthetic


class Status(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def run_dir(self, name, **kw):
        p = os.path.join(self.d, name)
        synthetic.write_run(p, synthetic.scene_yaml("s1"), **kw)
        return p

    def test_states(self):
        self.assertEqual(rundirs.run_status(os.path.join(self.d, "none")).state, rundirs.MISSING)
        os.makedirs(os.path.join(self.d, "empty"))
        self.assertEqual(rundirs.run_status(os.path.join(self.d, "empty")).state, rundirs.EMPTY)
        st = rundirs.run_status(self.run_dir("failed", failed="NaN in the stress of particle 7",
                                             summary_doc=None, ts_text="time_s\n0\n"))
        self.assertEqual(st.state, rundirs.FAILED)
        self.assertIn("NaN in the stress of particle 7", st.reason)
        self.assertEqual(rundirs.run_status(self.run_dir("running", running=True)).state,
                         rundirs.RUNNING)
        st = rundirs.run_status(self.run_dir("inc", ts_text="time_s\n0\n", incomplete=True,
                                             summary_doc=synthetic.summary("s1")))
        self.assertEqual(st.state, rundirs.INCOMPLETE)
        self.assertIn("timeseries.csv.incomplete", st.reason)
        st = rundirs.run_status(self.run_dir("nosum", ts_text="time_s\n0\n"))
        self.assertEqual((st.state, st.reason), (rundirs.INCOMPLETE, "no summary.json"))
        p = self.run_dir("badsum")
        with open(os.path.join(p, "summary.json"), "w") as f:
            f.write("{not json")
        self.assertEqual(rundirs.run_status(p).state, rundirs.INCOMPLETE)
        p = self.run_dir("ok", summary_doc=synthetic.summary("s1"))
        self.assertEqual(rundirs.run_status(p).state, rundirs.COMPLETE)
        self.assertTrue(rundirs.run_status(p, "s1").complete)
        st = rundirs.run_status(p, "other-scene")
        self.assertEqual(st.state, rundirs.STALE)
        self.assertIn("'s1'", st.reason)

    def test_stale_by_content(self):
        from validation.study import scenes
        p = self.run_dir("ok", summary_doc=synthetic.summary("s1"))
        same = scenes.parse_scene(yaml_io.loads(
            synthetic.scene_yaml("s1")), "study-scene.yaml")
        self.assertTrue(rundirs.run_status(p, "s1", same).complete)
        other = scenes.parse_scene(yaml_io.loads(
            synthetic.scene_yaml("s1", mass=3.0, end=0.05)), "study-scene.yaml")
        st = rundirs.run_status(p, "s1", other)
        self.assertEqual(st.state, rundirs.STALE)
        self.assertIn("end_time_s", st.reason)
        self.assertIn("bodies[0].mass_kg", st.reason)

    def test_remove(self):
        p = self.run_dir("failed", failed="x")
        rundirs.remove_run_directory(p)
        self.assertFalse(os.path.exists(p))
        q = os.path.join(self.d, "notarun")
        os.makedirs(q)
        with open(os.path.join(q, "precious.txt"), "w") as f:
            f.write("keep")
        with self.assertRaisesRegex(ValueError, "not removed"):
            rundirs.remove_run_directory(q)
        self.assertTrue(os.path.isfile(os.path.join(q, "precious.txt")))


FAKE_SPH = """#!/bin/sh
# fake sph: records its arguments, then writes a complete run directory (or fails)
echo "$@" >> "{calls}"
out=""; prev=""
for a in "$@"; do [ "$prev" = "-o" ] && out="$a"; prev="$a"; done
mkdir -p "$out"
cp "$2" "$out/scene.resolved.yaml"
name=$(sed -n 's/^name: //p' "$2")
case "$name" in
  *fails*) echo "boom" > "$out/FAILED"; exit 1;;
esac
printf '{{"scene": {{"name": "%s"}}, "bodies": []}}' "$name" > "$out/summary.json"
"""


class Orchestration(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name
        self.calls = os.path.join(self.d, "calls.txt")
        self.sph = os.path.join(self.d, "fake-sph")
        with open(self.sph, "w") as f:
            f.write(FAKE_SPH.format(calls=self.calls))
        os.chmod(self.sph, os.stat(self.sph).st_mode | stat.S_IEXEC)
        os.makedirs(os.path.join(self.d, "scenes"))
        for n in ("a", "b", "c-fails"):
            with open(os.path.join(self.d, "scenes", f"{n}.yaml"), "w") as f:
                f.write(synthetic.scene_yaml(n))
        with open(os.path.join(self.d, "study.yaml"), "w") as f:
            f.write(textwrap.dedent("""\
                name: orch
                root: .
                engine: cpu
                output_root: out
                cases:
                  - name: a
                    scene: scenes/a.yaml
                  - name: b
                    scene: scenes/b.yaml
                  - name: c
                    scene: scenes/c-fails.yaml
                """))
        self.study = studyfile.load_study(os.path.join(self.d, "study.yaml"))
        self.tools = tools.find_tools(self.d, sph=self.sph)
        self.log = []

    def tearDown(self):
        self.tmp.cleanup()

    def ncalls(self):
        if not os.path.exists(self.calls):
            return 0
        with open(self.calls) as f:
            return len(f.readlines())

    def run_cases(self, **kw):
        return {n: a for n, a, _ in pipeline.run_cases(self.study, self.tools,
                                                       log=self.log.append, **kw)}

    def test_dry_run_runs_nothing(self):
        acts = self.run_cases(dry_run=True)
        self.assertEqual(acts, {"a": "would-run", "b": "would-run", "c": "would-run"})
        self.assertEqual(self.ncalls(), 0)
        self.assertFalse(os.path.exists(os.path.join(self.d, "out")))
        self.assertTrue(any("--engine cpu -q" in m for m in self.log))

    def test_run_skip_complete_and_failed_then_rerun(self):
        acts = self.run_cases()
        self.assertEqual(acts, {"a": "ok", "b": "ok", "c": "failed"})
        self.assertEqual(self.ncalls(), 3)
        with open(self.calls) as f:
            first = f.readline().split()
        self.assertEqual(first[:2], ["run", os.path.join(self.d, "scenes", "a.yaml")])
        self.assertEqual(first[2:], ["-o", os.path.join(self.d, "out", "a"), "--engine", "cpu", "-q"])
        self.assertTrue(os.path.isfile(os.path.join(self.d, "out", "logs", "a.log")))
        # second pass: a and b complete (not re-run), c failed (reported, left alone)
        acts = self.run_cases()
        self.assertEqual(acts, {"a": "complete", "b": "complete", "c": "skipped"})
        self.assertEqual(self.ncalls(), 3)
        self.assertTrue(any("pass --rerun" in m for m in self.log))
        self.assertTrue(os.path.isfile(os.path.join(self.d, "out", "c", "FAILED")))
        # --rerun: only c runs again (its directory removed first)
        acts = self.run_cases(rerun=True, engine="gpu", only=["c"])
        self.assertEqual(acts, {"c": "failed"})
        self.assertEqual(self.ncalls(), 4)
        with open(self.calls) as f:
            self.assertIn("--engine gpu", f.readlines()[-1])
        with self.assertRaisesRegex(KeyError, "no case named zz"):
            self.run_cases(only=["zz"])

    def test_cli_exit_status(self):
        import subprocess
        r = subprocess.run([sys.executable, "-B", _paths.RUN_STUDY, os.path.join(self.d, "study.yaml"),
                            "--sph", self.sph, "--no-analysis", "--no-theory"],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)   # c failed
        self.assertIn("c: exit 1; failed: FAILED: boom", r.stderr)
        r = subprocess.run([sys.executable, "-B", _paths.RUN_STUDY, os.path.join(self.d, "study.yaml"),
                            "--sph", self.sph, "--no-analysis", "--no-theory", "--only", "a", "b"],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("[a] complete", r.stdout)
        r = subprocess.run([sys.executable, "-B", _paths.RUN_STUDY, os.path.join(self.d, "study.yaml"),
                            "--sph", os.path.join(self.d, "nothere")],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 2)
        self.assertIn("not an executable file", r.stderr)


if __name__ == "__main__":
    unittest.main()
