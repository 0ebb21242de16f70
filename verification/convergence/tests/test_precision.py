"""The `precision` ladder kind: parsing, labels, the `sph run` command line (--precision for GPU
runs, never for CPU runs), the stale check on summary.json engine.precision, float32 on the CPU
engine rejected (study file, and converge.py --engine cpu), and a precision ladder's runs in the
report tables and the Pareto files, end to end with tests/fake_sph.py."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from . import _paths
from . import fake_sph
from verification.convergence import plan as planmod
from verification.convergence import runner, studyfile

CONVERGE = os.path.join(_paths.PACKAGE_DIR, "converge.py")
BASE = os.path.join(_paths.REPO_ROOT, "data", "scenes", "tiny", "footpad-impact.yaml")

# A spacing ladder and a precision ladder at its coarsest level on the GPU, and the engine
# ladder of the shipped paper study (GPU float32 against the CPU's float64).
STUDY = """\
name: prec
root: .
base_scene: {base}
engine: {engine}
{extra}output_root: out
results_dir: results
ladders:
  - name: spacing
    kind: particle_spacing
    values: [0.008, 0.004, 0.002]
  - name: precision
    kind: precision
    values: [float32, float64]
    overrides:
      numerics.particle_spacing_m: 0.008
  - name: engine
    kind: engine
    values: [gpu, cpu]
    overrides:
      numerics.particle_spacing_m: 0.008
"""


class Base(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="conv-precision-")
        self.addCleanup(shutil.rmtree, self.tmp, True)

    def write(self, engine="gpu", extra="", text=None, name="study.yaml"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text if text is not None else STUDY.format(base=BASE, engine=engine, extra=extra))
        return path

    def problems(self, path):
        with self.assertRaises(studyfile.StudyError) as cm:
            studyfile.load_study(path)
        return cm.exception.problems


class Parsing(Base):
    def test_precision_ladder(self):
        s = studyfile.load_study(self.write())
        ld = s.ladder("precision")
        self.assertEqual((ld.kind, ld.key, ld.values), ("precision", None, ["float32", "float64"]))
        self.assertFalse(ld.refines)
        self.assertIsNone(s.precision)            # not given: float32 for the GPU runs
        s = studyfile.load_study(self.write(extra="precision: float64\n"))
        self.assertEqual(s.precision, "float64")

    def test_bad_values(self):
        path = self.write(extra="precision: float16\n")
        with open(path) as f:
            text = f.read().replace("values: [float32, float64]", "values: [float32, double]")
        p = self.problems(self.write(text=text))
        self.assertTrue(any("precision: value 'float16' is not allowed; allowed: float32, float64"
                            in x for x in p), p)
        self.assertTrue(any("ladders[1].values[1]: value 'double' is not allowed; allowed: "
                            "float32, float64" in x for x in p), p)

    def test_float32_on_the_cpu_engine_is_a_study_file_error(self):
        path = self.write(engine="cpu")
        p = self.problems(path)
        self.assertEqual(len([x for x in p if "float32 on the cpu engine" in x]), 1, p)
        msg = next(x for x in p if "float32 on the cpu engine" in x)
        self.assertTrue(msg.startswith(f"{path}: ladders[1].values[0]: ladder 'precision': "
                                       "precision float32 on the cpu engine"), msg)
        self.assertIn("float64 only", msg)
        # the same through the ladder's own engine
        with open(self.write()) as f:
            text = f.read().replace("    kind: precision\n", "    kind: precision\n    engine: cpu\n")
        p = self.problems(self.write(text=text, name="ladder-engine.yaml"))
        self.assertTrue(any("ladders[1].values[0]: ladder 'precision': precision float32 on the "
                            "cpu engine" in x for x in p), p)

    def test_cli_engine_cpu_makes_it_a_plan_error(self):
        path = self.write()
        s = studyfile.load_study(path)
        s.engine = "cpu"                          # what converge.py --engine cpu does
        with self.assertRaises(planmod.PlanError) as cm:
            planmod.make_plan(s)
        self.assertIn(f"{path}: ladder 'precision': value float32: precision float32 on the cpu "
                      "engine", str(cm.exception))
        r = subprocess.run([sys.executable, CONVERGE, "plan", path, "--engine", "cpu"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("ladder 'precision': value float32", r.stderr)


class Labels(Base):
    def test_labels_and_shared_runs(self):
        p = planmod.make_plan(studyfile.load_study(self.write()))
        self.assertEqual(list(p.runs), ["dp-8mm", "dp-4mm", "dp-2mm", "dp-8mm_precision-float64",
                                        "dp-8mm_engine-cpu"])
        # float32 is the GPU default: that level is the spacing ladder's dp-8mm run
        self.assertIs(p.levels["precision"][0].run, p.runs["dp-8mm"])
        self.assertIs(p.levels["engine"][0].run, p.runs["dp-8mm"])
        want = {"dp-8mm": ("gpu", "float32"), "dp-8mm_precision-float64": ("gpu", "float64"),
                "dp-8mm_engine-cpu": ("cpu", "float64")}
        for label, (engine, precision) in want.items():
            self.assertEqual((p.runs[label].engine, p.runs[label].precision), (engine, precision))
        # the scene is the same: precision is an option of sph run, not a scene key
        self.assertEqual(p.runs["dp-8mm_precision-float64"].scene_doc["numerics"],
                         p.runs["dp-8mm"].scene_doc["numerics"])
        self.assertIn("Engine: gpu, precision float64",
                      planmod.scene_text(p, p.runs["dp-8mm_precision-float64"]))

    def test_study_precision_float64_labels_every_gpu_run(self):
        path = self.write(extra="precision: float64\n")
        with open(path) as f:
            text = f.read().replace("values: [float32, float64]", "values: [float64, float32]")
        p = planmod.make_plan(studyfile.load_study(self.write(text=text)))
        # a float64 run never takes a float32 run's label (studies may share output_root)
        self.assertEqual(list(p.runs), ["dp-8mm_precision-float64", "dp-4mm_precision-float64",
                                        "dp-2mm_precision-float64", "dp-8mm",
                                        "dp-8mm_engine-cpu"])
        self.assertEqual(p.runs["dp-8mm"].precision, "float32")
        self.assertEqual(p.runs["dp-8mm_engine-cpu"].precision, "float64")

    def test_auto_asks_only_what_the_study_asks(self):
        text = STUDY.format(base=BASE, engine="auto", extra="").split("  - name: engine")[0]
        p = planmod.make_plan(studyfile.load_study(self.write(text=text)))
        # the spacing ladder asks nothing: sph picks (GPU float32, CPU float64); a level that
        # asks float32 is another configuration on auto (sph refuses it where auto is the CPU)
        self.assertEqual(list(p.runs), ["dp-8mm", "dp-4mm", "dp-2mm", "dp-8mm_precision-float32",
                                        "dp-8mm_precision-float64"])
        self.assertIsNone(p.runs["dp-8mm"].precision)
        self.assertEqual(p.runs["dp-8mm_precision-float32"].precision, "float32")
        self.assertEqual(runner.run_command("sph", p.runs["dp-8mm_precision-float32"])[5:],
                         ["--engine", "auto", "--precision", "float32", "-q"])


class CommandLine(Base):
    def test_precision_for_gpu_runs_never_for_cpu_runs(self):
        p = planmod.make_plan(studyfile.load_study(self.write()))

        def cmd(label, **kw):
            return runner.run_command("sph", p.runs[label], **kw)
        r = p.runs["dp-8mm_precision-float64"]
        self.assertEqual(cmd("dp-8mm_precision-float64"),
                         ["sph", "run", r.scene_path, "-o", r.run_dir, "--engine", "gpu",
                          "--precision", "float64", "-q"])
        self.assertEqual(cmd("dp-4mm")[5:], ["--engine", "gpu", "--precision", "float32", "-q"])
        c = cmd("dp-8mm_engine-cpu", threads=2)
        self.assertNotIn("--precision", c)
        self.assertEqual(c[5:], ["--engine", "cpu", "-q", "--threads", "2"])
        # a restart continues in the checkpoint's engine and precision
        self.assertEqual(cmd("dp-8mm_precision-float64", restart=True),
                         ["sph", "run", "--restart", r.run_dir, "-q"])

    def test_auto_without_a_precision_passes_none(self):
        text = STUDY.format(base=BASE, engine="auto", extra="").split("  - name: precision")[0]
        p = planmod.make_plan(studyfile.load_study(self.write(text=text)))
        self.assertNotIn("--precision", runner.run_command("sph", p.runs["dp-4mm"]))


class Stale(Base):
    def fake_complete(self, run, precision):
        """A complete run directory of `run` whose summary.json says `precision`."""
        os.makedirs(run.run_dir)
        resolved = dict(run.scene_doc)        # with the defaults sph fills in, as fake_sph.py
        resolved["numerics"] = dict(resolved["numerics"], smoothing_length_ratio=1.7,
                                    kernel="hyperbolic", cfl_number=0.2)
        with open(os.path.join(run.run_dir, "scene.resolved.yaml"), "w") as f:
            f.write(planmod.yaml_io.dumps(resolved))
        with open(os.path.join(run.run_dir, "summary.json"), "w") as f:
            json.dump({"scene": {"name": run.scene_doc["name"]},
                       "engine": {"name": "gpu", "precision": precision}}, f)

    def test_summary_precision_other_than_asked_is_stale(self):
        p = planmod.make_plan(studyfile.load_study(self.write()))
        r64, r32 = p.runs["dp-8mm_precision-float64"], p.runs["dp-8mm"]
        self.fake_complete(r64, "float32")
        self.fake_complete(r32, "float32")
        state, reason = runner.run_state(r64)
        self.assertEqual(state, runner.STALE)
        self.assertIn("summary.json engine.precision is float32, the study asks for float64", reason)
        self.assertEqual(runner.run_state(r32)[0], runner.COMPLETE)
        cpu = p.runs["dp-8mm_engine-cpu"]
        self.fake_complete(cpu, "float64")
        self.assertEqual(runner.run_state(cpu)[0], runner.COMPLETE)


class Pipeline(Base):
    def test_precision_ladder_end_to_end(self):
        sph = fake_sph.write_executable(self.tmp)
        study = self.write()
        r = subprocess.run([sys.executable, CONVERGE, study, "--sph", sph, "--no-plots"],
                           capture_output=True, text=True, cwd=self.tmp,
                           env=dict(os.environ, MPLBACKEND="Agg"))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        adir = os.path.join(self.tmp, "out", "analysis", "prec")
        with open(os.path.join(adir, "results.json")) as f:
            a = json.load(f)
        self.assertEqual(a["runs"]["dp-8mm_precision-float64"]["precision"], "float64")
        self.assertEqual(a["runs"]["dp-8mm"]["precision"], "float32")
        sens = a["ladders"]["precision"]["quantities"]["peak_axial_force_n"]["sensitivity"]
        self.assertEqual(sens["reference_value"], "float64")     # the default reference
        f32 = sens["levels"][0]["relative_change"]
        self.assertAlmostEqual(f32, 1.0 / (1.0 - 1e-4) - 1.0, places=12)   # the fake's law
        with open(os.path.join(adir, "results.md")) as f:
            md = f.read()
        self.assertIn("## Ladder `precision` (precision)", md)
        self.assertRegex(md, r"\| `dp-8mm_precision-float64` \| complete \| 8 \| [^|]+ \| gpu \| "
                             r"float64 \|")
        with open(os.path.join(self.tmp, "results", "runs.csv")) as f:
            rows = {row["label"]: row for row in csv.DictReader(f)}
        self.assertEqual((rows["dp-8mm_precision-float64"]["engine"],
                          rows["dp-8mm_precision-float64"]["precision"]), ("gpu", "float64"))
        self.assertEqual(rows["dp-8mm_engine-cpu"]["precision"], "float64")
        self.assertEqual(rows["dp-8mm"]["precision"], "float32")
        with open(os.path.join(self.tmp, "results", "provenance.json")) as f:
            self.assertEqual(json.load(f)["precisions"], ["float32", "float64"])
        with open(os.path.join(self.tmp, "results", "pareto.md")) as f:
            self.assertIn("| dp-8mm_precision-float64 | 8 |", f.read())


if __name__ == "__main__":
    unittest.main()
