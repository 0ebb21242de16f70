"""Derived configurations: shared runs, labels, overrides, bed snapping, scene files."""
import os
import tempfile
import unittest

from . import _paths
from verification.convergence import plan as planmod
from verification.common import yaml_io
from verification.convergence import studyfile

STUDIES = os.path.join(_paths.REPO_ROOT, "data", "studies")


def load(name):
    s = studyfile.load_study(os.path.join(STUDIES, name))
    return s, planmod.make_plan(s)


class PaperStudies(unittest.TestCase):
    def test_spacing_study_runs(self):
        s, p = load("convergence-spacing-paper.yaml")
        self.assertEqual(list(p.runs), ["dp-8mm", "dp-5.65685mm", "dp-4mm", "dp-2.82843mm",
                                        "dp-2mm", "dp-4mm_cfl-0.1", "dp-4mm_cfl-0.05",
                                        "dp-8mm_engine-cpu", "dp-4mm_precision-float64"])
        # dp = 4 mm at CFL 0.2 in float32 is one run shared by the spacing, CFL and precision
        # ladders
        self.assertIs(p.levels["cfl"][0].run, p.runs["dp-4mm"])
        self.assertIs(p.levels["precision"][0].run, p.runs["dp-4mm"])
        self.assertEqual(p.runs["dp-4mm_precision-float64"].precision, "float64")
        self.assertIs(p.levels["engine"][0].run, p.runs["dp-8mm"])
        self.assertEqual(p.runs["dp-8mm_engine-cpu"].engine, "cpu")
        self.assertEqual(p.runs["dp-8mm"].engine, "gpu")
        doc = p.runs["dp-4mm_cfl-0.1"].scene_doc
        self.assertEqual(doc["numerics"]["cfl_number"], 0.1)
        self.assertNotIn("cfl_number", p.runs["dp-4mm"].scene_doc["numerics"])
        self.assertEqual(doc["run"]["snapshot_every_steps"], 0)       # study override
        self.assertEqual(doc["name"], "footpad-case2-v4-m1.5_dp-4mm_cfl-0.1")

    def test_beds_are_whole_spacings(self):
        s, p = load("convergence-spacing-paper.yaml")
        for run in p.runs.values():
            for side in run.scene_doc["domain"]["bed_size_m"]:
                cells = side / run.dp
                self.assertAlmostEqual(cells, round(cells), delta=1e-6 * cells)
            self.assertLessEqual(run.bed_snap_change, 0.006)
        self.assertEqual(p.runs["dp-8mm"].bed_snapped, [0.6, 0.6, 0.352])
        self.assertEqual(p.runs["dp-2mm"].bed_snapped, [0.6, 0.6, 0.35])

    def test_quarter_domain_beds_are_even_across_the_mirror_planes(self):
        # domain.symmetry quarter: the planes x, y through the bed centre fall between particles,
        # so x and y are an even number of spacings (0.6 m at 8 mm is 75: 76 here), z any number.
        s, p = load("convergence-model-form-case2.yaml")
        for run in p.runs.values():
            nx, ny, nz = (round(side / run.dp) for side in run.scene_doc["domain"]["bed_size_m"])
            self.assertEqual((nx % 2, ny % 2), (0, 0), run.label)
            self.assertLessEqual(run.bed_snap_change, 0.015)
        self.assertEqual(p.runs["dp-8mm_boundary_treatment-adami"].bed_snapped, [0.608, 0.608, 0.352])
        self.assertEqual(planmod.snap_bed([0.6, 0.6, 0.35], 0.008, "half"), [0.608, 0.6, 0.352])
        self.assertEqual(planmod.snap_bed([0.6, 0.6, 0.35], 0.008), [0.6, 0.6, 0.352])

    def test_hdp_and_kernel_share_the_spacing_runs(self):
        _, sp = load("convergence-spacing-paper.yaml")
        _, hp = load("convergence-hdp.yaml")
        _, kp = load("convergence-kernel.yaml")
        self.assertEqual(len(hp.runs), 15)
        self.assertEqual(len(kp.runs), 9)
        for other in (hp, kp):
            shared = set(other.runs) & set(sp.runs)
            self.assertEqual(shared, {"dp-8mm", "dp-5.65685mm", "dp-4mm"})
            for label in shared:
                self.assertEqual(other.runs[label].scene_doc, sp.runs[label].scene_doc)
                self.assertEqual(other.runs[label].run_dir, sp.runs[label].run_dir)
        self.assertIn("dp-4mm_hdp-1.2", hp.runs)
        self.assertEqual(hp.runs["dp-4mm_hdp-1.2"].scene_doc["numerics"]
                         ["smoothing_length_ratio"], 1.2)
        self.assertIn("dp-5.65685mm_kernel-wendland_c2", kp.runs)

    def test_bed_size_study(self):
        s, p = load("convergence-bed-size-paper.yaml")
        self.assertEqual(len(p.runs), 7)   # 0.6 x 0.6 x 0.35 is in both ladders
        self.assertIs(p.levels["width"][2].run, p.levels["depth"][3].run)
        for run in p.runs.values():
            self.assertEqual(run.dp, 0.004)
        self.assertEqual(p.levels["depth"][1].run.bed_snapped, [0.6, 0.6, 0.252])
        # the 0.6 x 0.6 x 0.35 m bed is the spacing study's dp = 4 mm run (one output root)
        _, sp = load("convergence-spacing-paper.yaml")
        shared = p.levels["width"][2].run
        self.assertEqual(shared.label, "dp-4mm")
        self.assertEqual(shared.run_dir, sp.runs["dp-4mm"].run_dir)
        self.assertEqual(shared.scene_doc, sp.runs["dp-4mm"].scene_doc)

    def test_scene_text_reads_back(self):
        for name in ("convergence-spacing-paper.yaml", "convergence-ci.yaml",
                     "convergence-bed-size-paper.yaml"):
            s, p = load(name)
            for run in p.runs.values():
                text = planmod.scene_text(p, run)
                self.assertTrue(text.startswith("# Generated by"))
                self.assertEqual(yaml_io.loads(text), run.scene_doc)


class Custom(unittest.TestCase):
    def study(self, body):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        path = os.path.join(tmp.name, "s.yaml")
        with open(path, "w") as f:
            f.write(f"name: s\nroot: {tmp.name}\nbase_scene: "
                    f"{_paths.REPO_ROOT}/data/scenes/tiny/footpad-impact.yaml\nengine: cpu\n" +
                    body)
        return studyfile.load_study(path)

    def test_scene_key_and_body_override(self):
        s = self.study("ladders:\n  - name: mass\n    kind: scene_key\n    key: bodies[0].mass_kg\n"
                       "    values: [1.0, 2.0]\n    overrides:\n      run.end_time_s: 0.001\n")
        p = planmod.make_plan(s)
        self.assertEqual(list(p.runs), ["dp-8mm_body0.mass_kg-1_end_time_s-0.001",
                                        "dp-8mm_body0.mass_kg-2_end_time_s-0.001"])
        self.assertEqual(p.runs["dp-8mm_body0.mass_kg-2_end_time_s-0.001"].scene_doc["bodies"][0]
                         ["mass_kg"], 2.0)

    def test_snap_tolerance(self):
        s = self.study("bed_snap_tolerance: 0.001\nladders:\n  - name: sp\n"
                       "    kind: particle_spacing\n    values: [0.008, 0.006, 0.005]\n")
        with self.assertRaises(planmod.PlanError) as cm:
            planmod.make_plan(s)
        self.assertIn("bed_snap_tolerance", str(cm.exception))

    def test_no_snap(self):
        s = self.study("bed_snap: none\nladders:\n  - name: sp\n    kind: particle_spacing\n"
                       "    values: [0.008, 0.006, 0.005]\n")
        p = planmod.make_plan(s)
        self.assertEqual(p.runs["dp-6mm"].bed_snapped, [0.16, 0.16, 0.08])

    def test_crossed_ladder(self):
        s = self.study("ladders:\n  - name: k\n    kind: kernel\n"
                       "    values: [hyperbolic, cubic_spline]\n    spacings: [0.008, 0.004]\n")
        p = planmod.make_plan(s)
        self.assertEqual(sorted(p.runs), ["dp-4mm", "dp-4mm_kernel-cubic_spline", "dp-8mm",
                                          "dp-8mm_kernel-cubic_spline"])
        self.assertEqual([(lv.value, lv.spacing) for lv in p.levels["k"]],
                         [("hyperbolic", 0.008), ("hyperbolic", 0.004),
                          ("cubic_spline", 0.008), ("cubic_spline", 0.004)])

    def test_bad_list_index(self):
        s = self.study("overrides:\n  bodies[3].mass_kg: 1\nladders:\n  - name: sp\n"
                       "    kind: particle_spacing\n    values: [0.008, 0.004, 0.002]\n")
        with self.assertRaises(planmod.PlanError) as cm:
            planmod.make_plan(s)
        self.assertIn("overrides.bodies[3].mass_kg", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
