"""pipeline.postprocess on synthetic run directories (docs/OUTPUTS.md layout, oscillator
histories): the case table equals summary.json's numbers, provenance is carried through, the
groups by velocity and by mass, gaps for missing and failed runs, the plate-sinkage fit from a
synthetic plate with a known law (with sph-theory), the theory per case and set with relative
differences recomputed from sph-theory's own JSON, the curves passing through the cases'
theory values, and the cache used when sph-theory is absent."""
import json
import math
import os
import tempfile
import textwrap
import unittest

import numpy as np

from . import _paths
from . import synthetic
from .test_sinkage import plate_ts, K, N, B
from validation.study import pipeline, studyfile, tools
from verification.common import result_paths


def make_study(d):
    os.makedirs(os.path.join(d, "scenes"))
    cases = {"v2-m1.5": (2.0, 1.5), "v4-m1.5": (4.0, 1.5), "v2-m3.0": (2.0, 3.0),
             "v2-m6.0": (2.0, 6.0)}
    for n, (v, m) in cases.items():
        with open(os.path.join(d, "scenes", f"{n}.yaml"), "w") as f:
            f.write(synthetic.scene_yaml(n, mass=m, v=v))
    with open(os.path.join(d, "scenes", "plate.yaml"), "w") as f:
        f.write(synthetic.scene_yaml("plate", motion="prescribed", v=0.25, end=0.2,
                                     gap=0.001, bed=(0.25, 0.25, 0.12)))
    with open(os.path.join(d, "study.yaml"), "w") as f:
        f.write(textwrap.dedent(f"""\
            name: pp
            root: .
            output_root: out
            cases:
            """) + "".join(f"  - name: {n}\n    scene: scenes/{n}.yaml\n" for n in cases) +
            "  - name: plate\n    scene: scenes/plate.yaml\n" + textwrap.dedent(f"""\
            theory:
              bekker_sets:
                - name: apollo
                  file: {os.path.join(_paths.REPO_ROOT, 'data', 'theory', 'bekker-lunar-apollo.yaml')}
              fit:
                case: plate
                min_depth_m: 0.01
              curves:
                velocity_m_s: [1.0, 5.0]
                mass_kg: [1.0, 7.0]
                samples: 5
            """))
    study = studyfile.load_study(os.path.join(d, "study.yaml"))
    # complete runs: v2-m1.5, v4-m1.5, v2-m3.0 and the plate; v2-m6.0 failed
    for i, (n, (v, m)) in enumerate(cases.items()):
        osc = synthetic.Oscillator(m=m, k=2e5, c=300.0, v0=v)
        cols, _ = synthetic.oscillator_columns(osc, t_end=0.04)
        run = os.path.join(study.output_root, n)
        if n == "v2-m6.0":
            synthetic.write_run(run, synthetic.scene_yaml(n, mass=m, v=v), failed="test failure")
            continue
        synthetic.write_run(run, synthetic.scene_yaml(n, mass=m, v=v),
                            synthetic.summary(n, commit=f"c0ffee{i}", peak=(100.0 * (i + 1), 0.004),
                                              depth=(0.01 * (i + 1), 0.006)),
                            synthetic.timeseries_text(cols))
    ts, cols = plate_ts()
    synthetic.write_run(os.path.join(study.output_root, "plate"),
                        synthetic.scene_yaml("plate", motion="prescribed", v=0.25, end=0.2,
                                             gap=0.001, bed=(0.25, 0.25, 0.12)),
                        synthetic.summary("plate"), synthetic.timeseries_text(cols))
    return study


class PostprocessNoTheory(unittest.TestCase):
    def test_table_groups_gaps(self):
        with tempfile.TemporaryDirectory() as d:
            study = make_study(d)
            res = pipeline.postprocess(study, tools.Tools(None, None, d), log=lambda m: None)
            c = res["cases"]["v4-m1.5"]
            self.assertEqual(c["status"]["state"], "complete")
            self.assertEqual(c["row"]["peak_axial_force_n"], 200.0)
            self.assertEqual(c["row"]["max_penetration_depth_m"], 0.02)
            self.assertAlmostEqual(c["row"]["max_displacement_from_start_m"], 0.022)
            self.assertEqual(c["provenance"]["commit"], "c0ffee1")
            self.assertEqual(c["provenance"]["dp_m"], 0.005)
            self.assertEqual(c["provenance"]["engine"], "cpu-reference")
            self.assertAlmostEqual(c["stages"]["contact_velocity_m_s"], 4.0, delta=1e-2)
            self.assertEqual(res["cases"]["v2-m6.0"]["status"]["state"], "failed")
            self.assertNotIn("row", res["cases"]["v2-m6.0"])
            self.assertEqual(res["groups"]["by_velocity"], ["v2-m1.5", "v4-m1.5"])
            self.assertEqual(res["groups"]["by_mass"], ["v2-m1.5", "v2-m3.0", "v2-m6.0"])
            self.assertEqual(res["fit"]["status"], "no-tool")     # samples but no fit
            self.assertEqual(res["fit"]["window_m"][0], 0.01)
            self.assertNotIn("theory", c)
            with open(os.path.join(study.study_dir, "results.json")) as f:
                text = f.read()
            self.assertEqual(json.loads(text)["cases"]["v4-m1.5"]["row"]["peak_axial_force_n"],
                             200.0)
            # paths relative to the study's root (result_paths): none of this machine's
            self.assertNotIn(d + os.sep, text)
            self.assertEqual(res["study"]["output_root"], "out")
            self.assertEqual(c["run_dir"], os.path.join("out", "v4-m1.5"))
            self.assertEqual(res["fit"]["all_csv"],
                             os.path.join("out", "study", "pressure_sinkage_all.csv"))
            # summary.json's scene.file is relative to the run directory
            self.assertEqual(c["provenance"]["scene_file"], os.path.join("out", "v4-m1.5", "x.yaml"))


@unittest.skipUnless(_paths.have(_paths.SPH_THEORY), "no sph-theory (SPH_THEORY_EXECUTABLE)")
class PostprocessWithTheory(unittest.TestCase):
    def test_fit_theory_comparisons_curves_cache(self):
        with tempfile.TemporaryDirectory() as d:
            study = make_study(d)
            res = pipeline.postprocess(study, tools.Tools(None, _paths.SPH_THEORY, d),
                                       log=lambda m: None)
            fit = res["fit"]
            self.assertEqual(fit["status"], "ok", fit)
            # the synthetic plate has a transient A exp(-t/2 ms) after contact: negligible by
            # 10 mm (40 ms); the fit recovers the law to 1e-4
            self.assertAlmostEqual(fit["fit"]["k_eq_n_per_m_pow_n_plus_2"] / K, 1.0, delta=1e-4)
            self.assertAlmostEqual(fit["fit"]["exponent_n"], N, delta=1e-4)
            self.assertEqual([s["name"] for s in res["bekker_sets"]], ["apollo", "fitted"])
            c = res["cases"]["v4-m1.5"]
            for sname in ("apollo", "fitted"):
                with open(os.path.join(study.study_dir, "theory", f"v4-m1.5--{sname}.json")) as f:
                    th = json.load(f)
                self.assertEqual(th["inputs"]["mass_kg"], 1.5)
                self.assertEqual(th["inputs"]["landing_velocity_m_s"], 4.0)
                cm = c["comparison"][sname]
                self.assertAlmostEqual(cm["rel_diff_peak_force"],
                                       (200.0 - th["stage1_loading"]["max_force_n"]) /
                                       th["stage1_loading"]["max_force_n"], delta=1e-12)
                self.assertAlmostEqual(cm["rel_diff_max_depth"],
                                       (0.02 - th["stage1_loading"]["max_depth_m"]) /
                                       th["stage1_loading"]["max_depth_m"], delta=1e-12)
                self.assertTrue(os.path.isfile(result_paths.resolved(
                    c["theory"][sname]["histories_csv"], res["study"]["output_root"],
                    study.output_root)))
            keq = res["cases"]["v4-m1.5"]["theory"]["fitted"]["bekker"]["k_eq_n_per_m_pow_n_plus_2"]
            self.assertAlmostEqual(keq / fit["fit"]["k_eq_n_per_m_pow_n_plus_2"], 1.0, delta=1e-10)
            # the v-curve at v = 4 m/s (mass 1.5) equals case v4-m1.5's theory
            rows = res["curves"]["apollo"]["velocity"]["rows"]
            at4 = [r for r in rows if abs(r["x"] - 4.0) < 1e-12][0]
            self.assertAlmostEqual(at4["max_force_n"],
                                   c["theory"]["apollo"]["stage1_loading"]["max_force_n"],
                                   delta=1e-9)
            rows = res["curves"]["fitted"]["mass"]["rows"]
            at = [r for r in rows if abs(r["x"] - 2.5) < 1e-12][0]
            self.assertGreater(at["max_depth_m"], 0)
            # without the tool: the theory of the previous results.json is kept
            res2 = pipeline.postprocess(study, tools.Tools(None, None, d), log=lambda m: None)
            self.assertTrue(res2["study"].get("theory_from_cache"))
            self.assertEqual(res2["cases"]["v4-m1.5"]["comparison"]["fitted"]["rel_diff_peak_force"],
                             c["comparison"]["fitted"]["rel_diff_peak_force"])
            self.assertEqual(res2["fit"]["status"], "ok")


if __name__ == "__main__":
    unittest.main()


@unittest.skipUnless(_paths.have(_paths.SPH_THEORY), "no sph-theory (SPH_THEORY_EXECUTABLE)")
class TheoryArguments(unittest.TestCase):
    """theory.impact_args for each role against values stated independently: the paper's case 2
    through --scene gives validation/theory/README.md's example (z_max = 75.34 mm, F_max =
    348.0 N, t_max = 29.10 ms with the Apollo set); the hemisphere through explicit options gets
    b = 20 mm, m = 2 kg, v0 = 4 m/s, and with the scene's gap the free-fall contact velocity
    sqrt(v0^2 + 2 g gap); the curve option overrides the scene's mass."""

    def case(self, rel, role):
        from validation.study import scenes
        path = os.path.join(_paths.REPO_ROOT, rel)
        return studyfile.Case(name="x", scene_path=path, scene_ref=rel, role=role,
                              scene=scenes.load_scene(path), run_dir="/nonexistent")

    def test_paper_case2_and_hemisphere(self):
        from validation.study import theory
        apollo = os.path.join(_paths.REPO_ROOT, "data", "theory", "bekker-lunar-apollo.yaml")
        c2 = self.case("data/scenes/paper/footpad-case2-v4-m1.5.yaml", "impact")
        r = theory.impact(_paths.SPH_THEORY, c2, apollo)
        self.assertAlmostEqual(r["stage1_loading"]["max_depth_m"], 0.07534, delta=5e-6)
        self.assertAlmostEqual(r["stage1_loading"]["max_force_n"], 348.0, delta=0.05)
        self.assertAlmostEqual(r["stage1_loading"]["time_of_max_depth_s"], 0.02910, delta=5e-6)
        hemi = self.case("data/scenes/paper/hemisphere-drop.yaml", "hemisphere")
        r = theory.impact(_paths.SPH_THEORY, hemi, apollo)
        self.assertEqual(r["inputs"]["footpad_radius_m"], 0.02)
        self.assertEqual(r["inputs"]["mass_kg"], 2.0)
        self.assertEqual(r["inputs"]["contact_velocity_m_s"], 4.0)
        r = theory.impact(_paths.SPH_THEORY, hemi, apollo, use_scene_gap=True)
        self.assertAlmostEqual(r["inputs"]["contact_velocity_m_s"],
                               math.sqrt(16 + 2 * 9.81 * 0.010), delta=1e-12)
        rows = theory.curve(_paths.SPH_THEORY, c2, apollo, "mass", [1.5, 3.0], 4.0)
        self.assertAlmostEqual(rows[0]["max_force_n"], 348.0, delta=0.05)
        self.assertGreater(rows[1]["max_depth_m"], rows[0]["max_depth_m"])
