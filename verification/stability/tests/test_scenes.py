"""Derived scenes (dotted keys, header comments) and what the loader allows, with the fake
and, when $SPH_EXECUTABLE names the real program (ctest does), with the real loader: every
shipped stability scene and every scene the studies derive from them is valid."""
import glob
import os
import shutil
import tempfile
import unittest

import yaml

from . import _paths
from verification.stability import scenes, studies

SCENE_DIR = os.path.join(_paths.REPO_ROOT, "data", "scenes", "stability")
REAL_SPH = os.environ.get("SPH_EXECUTABLE")


class Derive(unittest.TestCase):
    def test_dotted_keys(self):
        base = {"name": "a", "numerics": {"particle_spacing_m": 0.01},
                "bodies": [{"name": "p", "mass_kg": 1.5}]}
        d = scenes.derive(base, {"numerics.cfl_number": 0.4, "bodies[0].mass_kg": 10,
                                 "numerics.artificial_stress": {"epsilon": 0.0, "exponent": 2.25},
                                 "initial_state.settling.duration_s": 0.05}, name="b")
        self.assertEqual(d["name"], "b")
        self.assertEqual(scenes.get(d, "numerics.cfl_number"), 0.4)
        self.assertEqual(scenes.get(d, "bodies[0].mass_kg"), 10)
        self.assertEqual(scenes.get(d, "initial_state.settling.duration_s"), 0.05)
        self.assertEqual(scenes.get(d, "numerics.artificial_stress.epsilon"), 0.0)
        self.assertIsNone(scenes.get(d, "run.end_time_s"))
        self.assertEqual(scenes.get(d, "no.such.key", 7), 7)
        self.assertEqual(base["bodies"][0]["mass_kg"], 1.5)       # the base is not changed
        self.assertNotIn("cfl_number", base["numerics"])

    def test_scene_text_round_trip_with_header(self):
        base = scenes.load(os.path.join(SCENE_DIR, "cfl-impact.yaml"))
        text = scenes.scene_text(base, ["line one", "", "line two"])
        self.assertTrue(text.startswith("# line one\n#\n# line two\n"))
        self.assertEqual(yaml.safe_load(text), base)


class Shipped(unittest.TestCase):
    def test_every_scene_has_its_sources(self):
        files = sorted(glob.glob(os.path.join(SCENE_DIR, "*.yaml")))
        self.assertEqual(len(files), 6)
        for f in files:
            with open(f) as fh:
                text = fh.read()
            self.assertTrue(text.startswith("#"), f)
            self.assertIn("Sources of the values", text, f)
        for study, paths in studies.DEFAULT_SCENES.items():
            for p in paths:
                self.assertTrue(os.path.isfile(os.path.join(_paths.REPO_ROOT, p)), p)

    def test_settled_bed_has_no_body_and_lasts_a_second(self):
        doc = scenes.load(os.path.join(SCENE_DIR, "settled-bed.yaml"))
        self.assertEqual(doc["bodies"], [])
        self.assertGreaterEqual(doc["run"]["end_time_s"], 1.0)

    def test_impacts_reach_16_m_s_and_10_kg(self):
        pts = set()
        for p in studies.DEFAULT_SCENES["impact"]:
            b = scenes.load(os.path.join(_paths.REPO_ROOT, p))["bodies"][0]
            pts.add((abs(b["velocity_m_s"][2]), b["mass_kg"]))
        self.assertIn((16, 10), pts)
        self.assertEqual(max(v for v, _ in pts), 16)
        self.assertEqual(max(m for _, m in pts), 10)


class LoaderProbesWithFake(unittest.TestCase):
    def test_allowed_values_and_limit(self):
        base = scenes.load(os.path.join(SCENE_DIR, "cfl-impact.yaml"))
        old = os.environ.get("FAKE_SPH_INTEGRATORS")
        os.environ["FAKE_SPH_INTEGRATORS"] = "kick_drift_kick,other_scheme"
        try:
            self.assertEqual(scenes.allowed_values(_paths.FAKE_SPH, base, "numerics.integrator"),
                             ["kick_drift_kick", "other_scheme"])
        finally:
            if old is None:
                del os.environ["FAKE_SPH_INTEGRATORS"]
            else:
                os.environ["FAKE_SPH_INTEGRATORS"] = old
        self.assertEqual(scenes.upper_limit(_paths.FAKE_SPH, base, "numerics.cfl_number"),
                         (1.0, True))
        with self.assertRaises(scenes.SceneError):
            scenes.allowed_values(_paths.FAKE_SPH, base, "numerics.kernel")   # fake accepts it


@unittest.skipUnless(REAL_SPH and os.path.isfile(REAL_SPH), "SPH_EXECUTABLE not given")
class RealLoader(unittest.TestCase):
    def test_probes(self):
        base = scenes.load(os.path.join(SCENE_DIR, "cfl-impact.yaml"))
        self.assertIn("kick_drift_kick", scenes.allowed_values(REAL_SPH, base, "numerics.integrator"))
        self.assertEqual(scenes.upper_limit(REAL_SPH, base, "numerics.cfl_number"), (1.0, True))
        kernels = scenes.allowed_values(REAL_SPH, base, "numerics.kernel")
        self.assertEqual(set(kernels), {"hyperbolic", "cubic_spline", "wendland_c2"})

    def test_shipped_and_derived_scenes_validate(self):
        tmp = tempfile.mkdtemp(prefix="stability-scenes-")
        try:
            docs = []
            for p in sorted(glob.glob(os.path.join(SCENE_DIR, "*.yaml"))):
                ok, msg = scenes.validate(REAL_SPH, p)
                self.assertTrue(ok, msg)
                docs.append(scenes.load(p))
            base = scenes.load(os.path.join(SCENE_DIR, "cfl-impact.yaml"))
            for c in (0.1,) + studies.DEFAULT_CFL_LADDER:
                docs.append(scenes.derive(base, {"numerics.cfl_number": c,
                                                 "numerics.integrator": "kick_drift_kick"}))
            base = scenes.load(os.path.join(SCENE_DIR, "tension-pullout.yaml"))
            docs.append(scenes.derive(base, {"numerics.artificial_stress":
                                             {"epsilon": 0.0, "exponent": 2.25}}))
            for k, d in enumerate(docs):
                p = os.path.join(tmp, f"s{k}.yaml")
                scenes.write(p, d, ["derived"])
                ok, msg = scenes.validate(REAL_SPH, p)
                self.assertTrue(ok, msg)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
