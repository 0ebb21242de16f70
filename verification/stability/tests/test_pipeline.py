"""stability.py end to end with tests/fake_sph.py (outputs from known laws): the sweep finds
the fake's stability limit, reads exit 5 + FAILED as unstable, loops over every integrator
the loader allows, applies the energy and disorder criteria; the settled bed, impact and
tension studies pass and fail where the fake says; reuse of runs, results files with
provenance, figures, exit statuses (0, 1, 2, 77)."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from . import _paths

TOOL = os.path.join(_paths.PACKAGE_DIR, "stability.py")

IMPACT = """name: fake-impact
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.08, 0.08, 0.05]
bodies:
  - name: footpad
    diameter_m: 0.02
    velocity_m_s: [0, 0, -4]
run:
  end_time_s: 0.002
  timeseries_every_steps: 1
"""
BED = """name: fake-bed
numerics:
  particle_spacing_m: 0.02
initial_state:
  settling: {duration_s: 0.05, damping_per_s: 200.0}
domain:
  bed_size_m: [0.1, 0.1, 0.1]
bodies: []
run:
  end_time_s: 1.0
  timeseries_every_steps: 50
  snapshot_every_steps: 2000
"""
TENSION = """name: fake-tension
material:
  cohesion_pa: 20000
numerics:
  particle_spacing_m: 0.01
  artificial_stress: {epsilon: 0.3, exponent: 2.25}
domain:
  bed_size_m: [0.08, 0.08, 0.05]
bodies:
  - name: pad
    diameter_m: 0.03
    initial_gap_m: 0.0
    velocity_m_s: [0, 0, 0.5]
    motion: prescribed
run:
  end_time_s: 0.002
  snapshot_every_steps: 20
"""


class Pipeline(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="stability-pipeline-")
        self.scenes = {}
        for name, text in (("impact", IMPACT), ("bed", BED), ("tension", TENSION)):
            p = os.path.join(self.tmp, f"{name}.yaml")
            with open(p, "w") as f:
                f.write(text)
            self.scenes[name] = p
        self.out = os.path.join(self.tmp, "out")
        self.log = os.path.join(self.tmp, "fake.log")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def tool(self, *args, env=None, sph=_paths.FAKE_SPH):
        e = dict(os.environ)
        for k in list(e):
            if k.startswith("FAKE_SPH_"):
                del e[k]
        e["FAKE_SPH_LOG"] = self.log
        e["MPLBACKEND"] = "Agg"
        e.update(env or {})
        cmd = [sys.executable, "-B", TOOL] + list(args) + ["--output-root", self.out]
        if sph is not None:
            cmd += ["--sph", sph]
        return subprocess.run(cmd, capture_output=True, text=True, env=e, cwd=self.tmp,
                              timeout=600)

    def results(self, study):
        with open(os.path.join(self.out, study, "results.json")) as f:
            return json.load(f)

    def runs_started(self):
        if not os.path.exists(self.log):
            return 0
        with open(self.log) as f:
            return sum(1 for ln in f if ln.startswith("run "))

    # ------------------------------------------------------------------------------ cfl
    def test_cfl_finds_the_watchdog_limit(self):
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--tolerance", "0.02",
                      env={"FAKE_SPH_CFL_LIMIT": "0.7"})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = self.results("cfl")
        (case,) = r["cases"]
        self.assertEqual(case["integrator"], "kick_drift_kick")
        self.assertEqual(case["loader_limit"], 1.0)
        self.assertEqual(case["reference_cfl"], 0.1)
        self.assertGreater(case["largest_stable"], 0.68)
        self.assertLessEqual(case["largest_stable"], 0.7)
        self.assertGreater(case["first_unstable"], 0.7)
        self.assertLessEqual(case["first_unstable"], 0.72)
        by_c = {run["cfl_number"]: run for run in case["runs"]}
        self.assertEqual(by_c[0.8]["outcome"], "watchdog")
        self.assertFalse(by_c[0.8]["stable"])
        self.assertEqual(by_c[1.0]["outcome"], "watchdog")
        self.assertTrue(by_c[0.6]["stable"])
        self.assertGreater(by_c[0.6]["step_disorder_far_rms"], 0)
        # the time-step disorder grows with C (the fake's jitter does)
        self.assertLess(by_c[0.2]["step_disorder_far_rms"], by_c[0.6]["step_disorder_far_rms"])
        self.assertTrue(r["checks"][0]["pass"])
        # results files with provenance, figure
        for f in ("results.md", "results.csv", "cfl_sweep.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, "cfl", f)), f)
        self.assertIn("repository_commit", r["provenance"])
        self.assertEqual(r["run_provenance"]["engine"], ["fake"])
        self.assertEqual(r["run_provenance"]["commit"], ["fake000"])
        with open(os.path.join(self.out, "cfl", "results.csv")) as f:
            rows = f.read().splitlines()
        self.assertEqual(len(rows), 1 + 1 + len(case["runs"]))     # header, reference, runs
        # the runs relative to the output root (outside the repository), the command's tool
        # relative to the repository (result_paths); the scene, outside both, as given
        for f in ("results.json", "results.csv", "results.md"):
            with open(os.path.join(self.out, "cfl", f)) as fh:
                self.assertNotIn(self.out + os.sep, fh.read(), f)
        self.assertEqual(by_c[0.6]["run_dir"], os.path.join(
            "cfl", "runs", "fake-impact_kick_drift_kick_cfl-0.6"))
        self.assertIn("verification/stability/stability.py cfl", r["provenance"]["command"])
        self.assertNotIn(_paths.REPO_ROOT, r["provenance"]["command"])
        # scenes beside their runs, with the header comment
        scene = os.path.join(self.out, "cfl", "runs", "fake-impact_kick_drift_kick_cfl-0.6.yaml")
        with open(scene) as f:
            text = f.read()
        self.assertTrue(text.startswith("# verification/stability CFL sweep"))
        self.assertIn("cfl_number: 0.6", text)
        # a second call reuses every run
        n = self.runs_started()
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--tolerance", "0.02",
                      env={"FAKE_SPH_CFL_LIMIT": "0.7"})
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(self.runs_started(), n)
        self.assertIn("reused", p.stdout)
        # --fresh runs them again
        self.tool("cfl", "--scene", self.scenes["impact"], "--tolerance", "0.02", "--fresh",
                  "--no-plots", env={"FAKE_SPH_CFL_LIMIT": "0.7"})
        self.assertEqual(self.runs_started(), 2 * n)

    def test_cfl_every_allowed_integrator(self):
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--no-plots", "--ladder", "0.4,1",
                      env={"FAKE_SPH_INTEGRATORS": "kick_drift_kick,predictor_corrector"})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = self.results("cfl")
        self.assertEqual([c["integrator"] for c in r["cases"]],
                         ["kick_drift_kick", "predictor_corrector"])
        self.assertEqual(len(r["checks"]), 2)
        scene = os.path.join(self.out, "cfl", "runs",
                             "fake-impact_predictor_corrector_cfl-0.4.yaml")
        with open(scene) as f:
            self.assertIn("integrator: predictor_corrector", f.read())

    def test_cfl_disorder_criterion(self):
        # no watchdog stop, but jitter 0.2 dp per unit C: D = sqrt(5.5) 0.2 (C - 0.1) in the
        # bulk reaches 0.15 near C = 0.42 (less in the surface layers)
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--no-plots",
                      env={"FAKE_SPH_CFL_LIMIT": "2", "FAKE_SPH_JITTER_PER_CFL": "0.2"})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        (case,) = self.results("cfl")["cases"]
        self.assertGreater(case["largest_stable"], 0.3)
        self.assertLess(case["largest_stable"], 0.5)
        bad = [run for run in case["runs"] if not run["stable"]]
        self.assertTrue(bad)
        self.assertTrue(all(run["outcome"] == "complete" for run in bad))
        self.assertTrue(all("step_disorder_far_rms" in run["unstable_because"][0] for run in bad))

    def test_cfl_check_fails_below_the_default(self):
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--no-plots", "--ladder", "0.2,1",
                      "--tolerance", "0.1", env={"FAKE_SPH_CFL_LIMIT": "0.15"})
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("[FAIL] largest stable CFL", p.stdout)
        (case,) = self.results("cfl")["cases"]
        self.assertLess(case["largest_stable"], 0.15 + 1e-9)

    def test_cfl_energy_criterion(self):
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--no-plots", "--ladder", "0.2,1",
                      env={"FAKE_SPH_ENERGY": "0.2"})
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        (case,) = self.results("cfl")["cases"]
        self.assertIsNone(case["largest_stable"])
        self.assertFalse(case["reference"]["stable"])

    def test_unknown_integrator_is_bad_usage(self):
        p = self.tool("cfl", "--scene", self.scenes["impact"], "--integrator", "bogus")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("not allowed by the loader", p.stderr)

    # ----------------------------------------------------------------------------- other
    def test_bed(self):
        p = self.tool("bed", "--scene", self.scenes["bed"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = self.results("bed")
        self.assertAlmostEqual(r["drift_max_abs_m"], 1e-6 * 1.05, delta=1e-7)
        self.assertLess(r["drift_since_release_max_abs_m"], r["drift_max_abs_m"])
        self.assertAlmostEqual(r["max_speed_after_release_m_s"], 1e-6)
        self.assertEqual(r["top_layer_particles"], 25)
        self.assertTrue(all(c["pass"] for c in r["checks"]))
        self.assertTrue(os.path.isfile(os.path.join(self.out, "bed", "settled_bed.png")))
        # 2 mm/s sinks the top layer by 2.1 mm > dp/10 = 2 mm: drift checks fail
        p = self.tool("bed", "--scene", self.scenes["bed"], "--no-plots", "--fresh",
                      env={"FAKE_SPH_DRIFT_M": "0.002"})
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        failed = [c["name"] for c in self.results("bed")["checks"] if not c["pass"]]
        self.assertEqual(len(failed), 1, failed)       # since generation; since release 2.0 mm
        # a speed above (dp/10)/T = 2 mm/s fails
        p = self.tool("bed", "--scene", self.scenes["bed"], "--no-plots", "--fresh",
                      env={"FAKE_SPH_SPEED": "0.003"})
        self.assertEqual(p.returncode, 1)
        failed = [c["name"] for c in self.results("bed")["checks"] if not c["pass"]]
        self.assertTrue(any("speed" in n for n in failed), failed)

    def test_impact(self):
        p = self.tool("impact", "--scene", self.scenes["impact"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        (case,) = self.results("impact")["cases"]
        self.assertTrue(case["stable"])
        self.assertEqual(case["mass_kg"], None)          # not in the scene: the default
        p = self.tool("impact", "--scene", self.scenes["impact"], "--no-plots",
                      env={"FAKE_SPH_CFL_LIMIT": "0.1"})
        self.assertEqual(p.returncode, 0)                 # the complete run is reused
        self.assertIn("reused", p.stdout)
        p = self.tool("impact", "--scene", self.scenes["impact"], "--no-plots", "--fresh",
                      env={"FAKE_SPH_CFL_LIMIT": "0.1"})
        self.assertEqual(p.returncode, 1)
        self.assertEqual(self.results("impact")["cases"][0]["outcome"], "watchdog")

    def test_tension(self):
        p = self.tool("tension", "--scene", self.scenes["tension"])
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        r = self.results("tension")
        on, off = r["cases"]
        self.assertEqual((on["epsilon"], off["epsilon"]), (0.3, 0.0))
        self.assertEqual((on["final_clumped_count"], off["final_clumped_count"]), (8, 20))
        self.assertAlmostEqual(on["final_min_pair_distance_dp"], 0.3)
        # the fake clumps a bottom-layer particle (layer 5 of 5) onto the one above it
        self.assertEqual(on["final_clumped_where"], {"layers": {"4": 4, "5": 4},
                                                     "under_a_body": 0, "count": 8})
        self.assertEqual(on["max_tensile_principal_fraction"], 1.0)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "tension", "tension.png")))
        with open(os.path.join(self.out, "tension", "runs", "fake-tension_as-0.yaml")) as f:
            self.assertIn("epsilon: 0.0", f.read())
        p = self.tool("tension", "--scene", self.scenes["tension"], "--no-plots", "--fresh",
                      env={"FAKE_SPH_AS_HELPS": "0"})
        self.assertEqual(p.returncode, 1)
        failed = [c["name"] for c in self.results("tension")["checks"] if not c["pass"]]
        self.assertTrue(any("fewer clumped" in n for n in failed), failed)

    def test_no_sph(self):
        missing = os.path.join(self.tmp, "no-such-sph")
        p = self.tool("cfl", "--skip-if-no-sph", sph=missing)
        self.assertEqual(p.returncode, 77, p.stderr)
        p = self.tool("cfl", sph=missing)
        self.assertEqual(p.returncode, 2)
        self.assertIn("no sph executable", p.stderr)


if __name__ == "__main__":
    unittest.main()
