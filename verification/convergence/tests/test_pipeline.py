"""converge.py / pareto.py end to end with a stand-in sph (tests/fake_sph.py) whose outputs
follow known laws: scenes written beside the runs and validated before any run, complete runs
skipped, failed/stale/invalid runs reported, observed orders recovered from the raw outputs,
figures, the Pareto front with provenance, the cheapest-run query, the expectations check."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from . import _paths
from . import fake_sph

CONVERGE = os.path.join(_paths.PACKAGE_DIR, "converge.py")
PARETO = os.path.join(_paths.PACKAGE_DIR, "pareto.py")
BASE = os.path.join(_paths.REPO_ROOT, "data", "scenes", "tiny", "footpad-impact.yaml")

STUDY = """\
name: fake
root: .
base_scene: {base}
engine: gpu
output_root: out
results_dir: results
quantities: [peak_axial_force_n, max_penetration_depth_m]
ladders:
  - name: spacing
    kind: particle_spacing
    values: [0.008, 0.004, 0.002, 0.001]
  - name: hdp
    kind: smoothing_length_ratio
    values: [1.3, 1.7, 2.0]
    reference: 1.7
    spacings: [0.008, 0.004, 0.002]
  - name: kernel
    kind: kernel
    values: [hyperbolic, wendland_c2]
    overrides:
      numerics.particle_spacing_m: 0.004
  - name: cfl
    kind: cfl_number
    values: [0.2, 0.1, 0.05]
    overrides:
      numerics.particle_spacing_m: 0.008
  - name: engine
    kind: engine
    values: [gpu, cpu]
    reference: cpu
    overrides:
      numerics.particle_spacing_m: 0.008
  - name: bed
    kind: bed_size
    values: [[0.16, 0.16, 0.08], [0.32, 0.32, 0.08]]
    overrides:
      numerics.particle_spacing_m: 0.008
expect:
  - ladder: spacing
    quantity: peak_axial_force_n
    observed_order: [{lo}, {hi}]
    convergence: monotone
  - ladder: spacing
    quantity: max_penetration_depth_m
    fit_order: [1.9, 2.1]
    asymptotic_ratio: [0.9, 1.1]
"""

B = 1.0 + 0.01 / 0.16          # the fake's bed factor on the 0.16 m bed
F_EXT = 1000.0 * B + 100.0 * 0.2 ** 2
D_EXT = 0.02 / B


class Pipeline(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="conv-pipeline-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        self.sph = fake_sph.write_executable(self.tmp)
        self.calls = os.path.join(self.tmp, "calls.txt")
        self.study = self.write_study(0.9, 1.1)

    def write_study(self, lo, hi, name="study.yaml"):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(STUDY.format(base=BASE, lo=lo, hi=hi))
        return path

    def run_cli(self, *args, script=CONVERGE, env=None, plots=False):
        e = dict(os.environ, FAKE_SPH_CALLS=self.calls, MPLBACKEND="Agg")
        e.pop("FAKE_SPH_FAIL", None)
        e.pop("FAKE_SPH_INVALID", None)
        e.pop("FAKE_SPH_INTERRUPT", None)
        e.update(env or {})
        extra = [] if plots else ["--no-plots"]
        return subprocess.run([sys.executable, script, *args, "--sph", self.sph, *extra],
                              capture_output=True, text=True, env=e, cwd=self.tmp)

    def ncalls(self):
        if not os.path.exists(self.calls):
            return 0
        with open(self.calls) as f:
            return len(f.read().split())

    def results(self):
        with open(os.path.join(self.tmp, "out", "analysis", "fake", "results.json")) as f:
            return json.load(f)

    def test_all_then_nothing_to_run(self):
        r = self.run_cli(self.study, plots=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        runs_dir = os.path.join(self.tmp, "out", "runs")
        # 4 spacings + 6 more h/dp + 1 kernel + 2 CFL + 1 engine + 1 bed = 15 runs
        self.assertEqual(self.ncalls(), 15)
        for label in ("dp-1mm", "dp-4mm_kernel-wendland_c2", "dp-8mm_engine-cpu",
                      "dp-8mm_bed-0.32x0.32x0.08", "dp-2mm_hdp-1.3", "dp-8mm_cfl-0.05"):
            self.assertTrue(os.path.isfile(os.path.join(runs_dir, label + ".yaml")), label)
            self.assertTrue(os.path.isfile(os.path.join(runs_dir, label, "summary.json")), label)
        a = self.results()
        ref = a["ladders"]["spacing"]["quantities"]["peak_axial_force_n"]["refinement"]
        self.assertEqual(ref["convergence"], "monotone convergence")
        self.assertAlmostEqual(ref["order"], 1.0, places=6)
        self.assertAlmostEqual(ref["extrapolated"], F_EXT, places=6)
        self.assertAlmostEqual(ref["fit"]["order"], 1.0, places=4)
        dref = a["ladders"]["spacing"]["quantities"]["max_penetration_depth_m"]["refinement"]
        self.assertAlmostEqual(dref["order"], 2.0, places=6)
        self.assertAlmostEqual(dref["extrapolated"], D_EXT, places=9)
        # crossed ladder: every h/dp converges at order 1 to its own limit
        per = a["ladders"]["hdp"]["quantities"]["peak_axial_force_n"]["refinement_per_value"]
        self.assertAlmostEqual(per["1.3"]["order"], 1.0, places=6)
        self.assertAlmostEqual(per["1.3"]["extrapolated"], 1000.0 * B * 0.96 + 4.0, places=6)
        sens = a["ladders"]["kernel"]["quantities"]["peak_axial_force_n"]["sensitivity"]
        self.assertAlmostEqual(sens["levels"][1]["relative_change"],
                               (0.98 * (1080 * B) + 4 - (1080 * B + 4)) / (1080 * B + 4),
                               places=9)
        cfl = a["ladders"]["cfl"]["quantities"]["peak_axial_force_n"]["refinement"]
        self.assertAlmostEqual(cfl["order"], 2.0, places=6)
        self.assertTrue(all(c["ok"] for c in a["checks"]), a["checks"])
        self.assertEqual(a["reference"]["peak_axial_force_n"]["value"], ref["extrapolated"])
        # raw values are in results.csv, figures and the Markdown report exist
        adir = os.path.join(self.tmp, "out", "analysis", "fake")
        for name in ("results.md", "results.csv", "spacing_peak_axial_force_n.png",
                     "spacing_histories.png", "hdp_max_penetration_depth_m.png",
                     "bed_peak_axial_force_n.png", "kernel_histories.png"):
            self.assertTrue(os.path.isfile(os.path.join(adir, name)), name)
        # the Pareto front with provenance
        res = os.path.join(self.tmp, "results")
        for name in ("pareto.csv", "pareto.md", "pareto.png", "runs.csv", "provenance.json"):
            self.assertTrue(os.path.isfile(os.path.join(res, name)), name)
        with open(os.path.join(res, "provenance.json")) as f:
            prov = json.load(f)
        self.assertEqual(prov["commits"], ["fakecommit01"])
        self.assertEqual(prov["precisions"], ["float32", "float64"])
        # paths relative to the study's root (result_paths), none of this machine's
        self.assertEqual(a["runs"]["dp-1mm"]["run_dir"], os.path.join("out", "runs", "dp-1mm"))
        self.assertEqual(a["runs"]["dp-1mm"]["scene_file"],
                         os.path.join("out", "runs", "dp-1mm.yaml"))
        for path in [os.path.join(adir, n) for n in ("results.json", "results.csv", "results.md")] + \
                [os.path.join(res, n) for n in ("pareto.csv", "pareto.md", "runs.csv",
                                                "provenance.json")]:
            with open(path) as f:
                self.assertNotIn(self.tmp + os.sep, f.read(), path)
        # a second pass runs nothing
        r = self.run_cli(self.study)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.ncalls(), 15)

    def test_cheapest(self):
        self.assertEqual(self.run_cli("run", self.study).returncode, 0)
        r = self.run_cli("cheapest", self.study, "--tolerance", "0.05")
        self.assertEqual(r.returncode, 0, r.stderr)
        # errors of the force: 2e4 dp / F_EXT (+ h/dp, CFL effects); the depth: 50 dp^2 / D_EXT.
        # dp = 4 mm at h/dp = 1.7 is 7.5 % off in force, but at h/dp = 1.3 the fake's -4 % h/dp
        # effect cancels most of it (3.7 % force, 4.0 % depth): cheaper than dp = 2 mm
        self.assertIn("cheapest run with error <= 0.05: dp-4mm_hdp-1.3", r.stdout)
        self.assertIn("rerun: sph run", r.stdout)
        r = self.run_cli("cheapest", self.study, "--tolerance", "0.05",
                         "--quantity", "max_penetration_depth_m")
        # depth error 50 dp^2 / 0.02: 16 % at 8 mm, 4 % at 4 mm (h/dp does not change it)
        self.assertRegex(r.stdout, r"cheapest run with error <= 0.05: dp-4mm(_hdp-1.3)?\n")
        r = self.run_cli("cheapest", self.study, "--tolerance", "1e-9")
        self.assertEqual(r.returncode, 1)
        self.assertIn("no run meets the tolerance", r.stdout)
        r = self.run_cli("cheapest", self.study, "--tolerance", "0.05", script=PARETO)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = self.run_cli(self.study, "--tolerance", "0.05", "--cost", "particle_steps",
                         script=PARETO)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.tmp, "results", "pareto.md")) as f:
            md = f.read()
        self.assertIn("Cheapest run with error <= 0.05", md)
        with open(os.path.join(self.tmp, "results", "pareto.csv")) as f:
            rows = f.read().splitlines()
        self.assertGreater(len(rows), 2)

    def test_failed_run_is_reported_then_retried(self):
        r = self.run_cli(self.study, env={"FAKE_SPH_FAIL": "_dp-1mm"})
        self.assertEqual(r.returncode, 1)
        self.assertIn("dp-1mm: failed", r.stderr)
        a = self.results()
        self.assertEqual(a["runs"]["dp-1mm"]["state"], "failed")
        ref = a["ladders"]["spacing"]["quantities"]["peak_axial_force_n"]["refinement"]
        self.assertEqual(ref["missing"], ["dp-1mm"])
        self.assertAlmostEqual(ref["order"], 1.0, places=6)   # from the three others
        n = self.ncalls()
        r = self.run_cli(self.study)                  # without --retry: not rerun
        self.assertEqual(r.returncode, 1)
        self.assertIn("rerun with --retry", r.stderr)
        self.assertEqual(self.ncalls(), n)
        r = self.run_cli(self.study, "--retry")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.ncalls(), n + 1)

    def test_interrupted_run_is_continued(self):
        r = self.run_cli("run", self.study, env={"FAKE_SPH_INTERRUPT": "_dp-2mm_hdp-2"})
        self.assertEqual(r.returncode, 1)
        self.assertIn("dp-2mm_hdp-2: interrupted", r.stderr)
        r = self.run_cli("plan", self.study)
        self.assertRegex(r.stdout, r"dp-2mm_hdp-2 +interrupted")
        r = self.run_cli("run", self.study)          # no flag needed: it is continued
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("--restart", r.stdout)
        with open(self.calls) as f:
            calls = f.read().split()
        self.assertEqual(calls.count("restart:footpad-impact-tiny_dp-2mm_hdp-2"), 1)
        self.assertEqual(len(calls), 16)             # 15 runs + 1 continuation

    def test_invalid_scene_runs_nothing(self):
        r = self.run_cli(self.study, env={"FAKE_SPH_INVALID": "kernel-wendland"})
        self.assertEqual(r.returncode, 2)
        self.assertIn("sph validate", r.stderr)
        self.assertIn("fake rejection", r.stderr)
        self.assertEqual(self.ncalls(), 0)

    def test_stale_run(self):
        self.assertEqual(self.run_cli("run", self.study).returncode, 0)
        path = os.path.join(self.tmp, "out", "runs", "dp-2mm", "scene.resolved.yaml")
        with open(path) as f:
            text = f.read()
        with open(path, "w") as f:
            f.write(text.replace("kernel: hyperbolic", "kernel: cubic_spline"))
        r = self.run_cli("plan", self.study)
        self.assertIn("stale", r.stdout)
        r = self.run_cli("run", self.study)
        self.assertEqual(r.returncode, 1)
        self.assertIn("dp-2mm: stale", r.stderr)
        n = self.ncalls()
        r = self.run_cli("run", self.study, "--rerun-stale")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.ncalls(), n + 1)

    def test_check_band(self):
        self.assertEqual(self.run_cli("check", self.study).returncode, 0)
        bad = self.write_study(1.5, 2.5, "bad.yaml")
        r = self.run_cli("check", bad)
        self.assertEqual(r.returncode, 1)
        self.assertIn("FAIL: spacing/peak_axial_force_n: observed order p = 1", r.stdout)

    def test_dry_run(self):
        r = self.run_cli(self.study, "--dry-run")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("would run dp-8mm", r.stdout)
        self.assertEqual(self.ncalls(), 0)


if __name__ == "__main__":
    unittest.main()
