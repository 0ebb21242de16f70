"""analyze_run.py end to end on a synthetic run directory with known answers, and its refusals.

The synthetic run (tests/synthetic.py, exact docs/OUTPUTS.md format): a lattice bed (dp = 4 mm,
0.24 x 0.24 x 0.08 m) with a spherical-cap crater (depth 12.5 mm, radius 40 mm) and a rim
(Gaussian annulus, 6 mm high at r = 56 mm); eps_p = 1 in the hemisphere of radius 52 mm below
the surface (up to the free surface, the rim included), 0 elsewhere; two detached clusters (27 and 4 particles) above the surface; a
footpad's particles hovering 5 mm above the surface. Expected in crater.json (tolerances as in
test_crater.py / test_failure_surface.py): crater depth 12.5 mm +- dp/2, rim-to-rim width
112 mm +- dp, bowl, opening width 2 R + 2 x 0.715 h +- dp, failure depth R + 0.715 h +- dp,
2 detached clusters of 27 and 4 particles, 1 block.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
from . import synthetic as sy
from validation.analysis import failure_surface as fs

CLI = os.path.join(os.path.dirname(HERE), "analyze_run.py")
DP = 0.004
BED = (0.24, 0.24, 0.08)
AXIS = (0.12, 0.12)
ZS = BED[2]
DEPTH, CAP_R = 0.0125, 0.04
RIM_H, RIM_R, RIM_W = 0.006, 0.056, 0.006
R = 0.052  # midway between lattice x positions (axis at a cell corner): see test_failure_surface
OFF = fs.STEP_LEVEL_OFFSET_OVER_H[0.10] * DP


def make_run(run_dir):
    def surface(x, y):
        r = np.hypot(x - AXIS[0], y - AXIS[1])
        return (ZS - sy.spherical_cap_depression(r, DEPTH, CAP_R)
                + sy.gaussian_rim(r, RIM_H, RIM_R, RIM_W))
    bed = sy.bed_below(DP, BED, surface)
    a = sy.lattice(DP, (0.06, 0.12, ZS + 0.025), (0.06 + 3 * DP, 0.12 + 3 * DP, ZS + 0.025 + 3 * DP))
    b = sy.lattice(DP, (0.17, 0.10, ZS + 0.02), (0.17 + 2 * DP, 0.10 + 2 * DP, ZS + 0.02 + DP))
    soil = np.concatenate([bed, a, b])
    pad = sy.lattice(DP, (0, 0, ZS + 0.005), (BED[0], BED[1], ZS + 0.005 + 3 * DP))
    pad = pad[np.hypot(pad[:, 0] - AXIS[0], pad[:, 1] - AXIS[1]) < 0.02]
    pos = np.concatenate([soil, pad])
    kind = np.concatenate([np.zeros(len(soil)), np.full(len(pad), 2)]).astype(np.uint8)
    eps = np.zeros(len(pos))
    d = np.linalg.norm(bed - [AXIS[0], AXIS[1], ZS], axis=1)
    eps[: len(bed)] = (d < R).astype(float)  # up to the free surface, the rim included
    stress = np.zeros((len(pos), 9))
    stress[:, 8] = -1202 * 9.81 * np.maximum(ZS - pos[:, 2], 0.0)
    first = dict(position=pos, kind=kind, time_s=0.0, step=0)
    last = dict(position=pos, kind=kind, plastic_strain=eps, stress=stress, time_s=0.004,
                step=95)
    sy.write_run(run_dir, DP, BED, [first, last], name="synthetic-crater", body_xy=AXIS,
                 lowest_z=ZS + 0.005)
    return len(bed), len(a), len(b)


def _load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def cli(*args):
    return subprocess.run([sys.executable, "-B", CLI, *args], capture_output=True, text=True,
                          timeout=300)


class SyntheticRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sph-analysis-cli-")
        cls.run_dir = os.path.join(cls.tmp, "run")
        cls.sizes = make_run(cls.run_dir)
        cls.out = os.path.join(cls.tmp, "out")
        cls.proc = cli(cls.run_dir, "--out", cls.out)
        path = os.path.join(cls.out, "crater.json")
        cls.data = _load(path) if os.path.exists(path) else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_status_and_files(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        for name in ("crater.json", "crater_profile.png", "plastic_strain_midplane.png",
                     "stress_midplane.png", "blocks.png"):
            path = os.path.join(self.out, name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertGreater(os.path.getsize(path), 1000, name)
        with open(os.path.join(self.out, "crater_profile.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_snapshot_is_the_last(self):
        s = self.data["snapshot"]
        self.assertEqual((s["step"], s["is_last"]), (95, True))
        self.assertEqual(s["file"], os.path.join("snapshots", "snapshot_000001.h5"))
        self.assertEqual(self.data["axis_xy_m"], list(AXIS))
        self.assertEqual(self.data["bed_surface_z_m"], ZS)

    def test_no_absolute_path(self):
        # a run outside the repository is recorded as itself, "." (result_paths' rule)
        self.assertEqual(self.data["run_dir"], ".")
        self.assertNotIn(self.tmp, json.dumps(self.data))

    def test_crater(self):
        c = self.data["crater"]
        self.assertLessEqual(abs(c["depth_m"] - DEPTH), DP / 2, c)
        self.assertLessEqual(abs(c["rim_to_rim_width_m"] - 2 * RIM_R), DP, c)
        prof = self.data["profile"]
        self.assertEqual(len(prof["r_m"]), len(prof["z_m"]))
        self.assertAlmostEqual(prof["bin_width_m"], DP)

    def test_failure_surface(self):
        f = self.data["failure_surface"]
        self.assertEqual(f["classification"], "bowl", f["reason"])
        self.assertLessEqual(abs(f["opening_width_m"] - (2 * R + 2 * OFF)), DP, f["reason"])
        self.assertLessEqual(abs(f["failure_depth_m"] - (R + OFF)), DP)
        self.assertGreater(len(f["contours"]), 0)
        self.assertEqual(len(f["width_profile"]["depth_m"]), len(f["width_profile"]["width_m"]))

    def test_blocks(self):
        b = self.data["blocks"]
        self.assertEqual(b["n_detached"], 2)
        self.assertEqual(b["sizes"], [self.sizes[1], self.sizes[2]])
        self.assertEqual((self.sizes[1], self.sizes[2]), (27, 4))
        self.assertEqual(b["n_blocks"], 1)
        heights = [c["height_above_surface_m"] for c in b["clusters"]]
        self.assertTrue(all(h is not None and h > 0.01 for h in heights), heights)

    def test_body_and_stress(self):
        body = self.data["body"]
        self.assertEqual(body["name"], "footpad")
        self.assertAlmostEqual(body["lowest_z_m"], ZS + 0.005, places=9)
        self.assertAlmostEqual(body["timeseries_final"]["lowest_z_m"], ZS + 0.005)
        szz = self.data["stress_midplane"]["sigma_zz"]
        self.assertLess(szz["min_pa"], -0.9 * 1202 * 9.81 * ZS)

    def test_json_has_no_nan(self):
        with open(os.path.join(self.out, "crater.json")) as f:
            text = f.read()
        self.assertNotIn("NaN", text)
        self.assertNotIn("Infinity", text)


class Refusals(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sph-analysis-cli-")
        self.run_dir = os.path.join(self.tmp, "run")
        pts = sy.lattice(DP, (0, 0, 0), (0.04, 0.04, 0.02))
        sy.write_run(self.run_dir, DP, (0.04, 0.04, 0.02),
                     [dict(position=pts, kind=np.zeros(len(pts)), step=3)])

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check(self, fragment):
        p = cli(self.run_dir, "--out", os.path.join(self.tmp, "out"), "--no-plots")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn(fragment, p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "out", "crater.json")))

    def test_failed_run(self):
        with open(os.path.join(self.run_dir, "FAILED"), "w") as f:
            f.write("interrupted by SIGINT\n")
        os.rename(os.path.join(self.run_dir, "summary.json"),
                  os.path.join(self.run_dir, "summary.json.incomplete"))
        self.check("FAILED")

    def test_incomplete_file(self):
        os.rename(os.path.join(self.run_dir, "snapshots.xdmf"),
                  os.path.join(self.run_dir, "snapshots.xdmf.incomplete"))
        self.check("snapshots.xdmf.incomplete")

    def test_missing_summary(self):
        os.remove(os.path.join(self.run_dir, "summary.json"))
        self.check("summary.json")

    def test_missing_directory(self):
        shutil.rmtree(self.run_dir)
        self.check("no such run directory")

    def test_bad_snapshot_index(self):
        p = cli(self.run_dir, "--snapshot", "5", "--no-plots")
        self.assertEqual(p.returncode, 2)
        self.assertIn("1 snapshots", p.stderr)

    def test_soil_only_scene_is_analysed(self):
        out = os.path.join(self.tmp, "out")
        p = cli(self.run_dir, "--out", out, "--no-plots")
        self.assertEqual(p.returncode, 0, p.stderr)
        data = _load(os.path.join(out, "crater.json"))
        self.assertIsNone(data["body"])
        self.assertEqual(data["axis_xy_m"], [0.02, 0.02])
        self.assertAlmostEqual(data["crater"]["depth_m"], 0.0, places=12)
        self.assertIsNone(data["failure_surface"]["classification"])


class AxisChoice(unittest.TestCase):
    """The impact axis: position_xy_m for vertical motion, the time series' centre of mass at
    first contact for free motion."""

    def make(self, motion):
        tmp = tempfile.mkdtemp(prefix="sph-analysis-axis-")
        self.addCleanup(shutil.rmtree, tmp, True)
        pts = sy.lattice(DP, (0, 0, 0), (0.16, 0.16, 0.04))
        sy.write_run(os.path.join(tmp, "run"), DP, (0.16, 0.16, 0.04),
                     [dict(position=pts, kind=np.zeros(len(pts)), step=3)], body_xy=(0.08, 0.08),
                     lowest_z=0.035, motion=motion, contact_xy=(0.083, 0.078))
        from validation.analysis import report, snapshots
        return report.analyze_snapshot(snapshots.open_run(os.path.join(tmp, "run")))

    def test_vertical_uses_the_scene_position(self):
        a = self.make("vertical")
        self.assertEqual(a.data["axis_xy_m"], [0.08, 0.08])
        self.assertIn("position_xy_m", a.data["axis_source"])

    def test_free_uses_the_contact_position(self):
        a = self.make("free")
        self.assertEqual(a.data["axis_xy_m"], [0.083, 0.078])
        self.assertIn("first contact", a.data["axis_source"])
        self.assertAlmostEqual(a.plane.y_plane, 0.078)


if __name__ == "__main__":
    unittest.main()
