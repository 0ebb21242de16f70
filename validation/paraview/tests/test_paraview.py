"""ParaView, the real client (issue 15, item 8): a tiny run of the real sph, then ParaView.

    python3 -m validation.paraview.tests.test_paraview --sph PATH [--source-dir DIR] [--keep DIR]

(from the repository root; ctest `paraview_xdmf`, label paraview, passes $<TARGET_FILE:sph>.) Exit status 77 (ctest's
SKIP_RETURN_CODE), with the reason, when pvpython (or xvfb-run for the renders) or the sph
executable is missing; with SPH_REQUIRE_PARAVIEW=1 a missing pvpython fails instead.

The run: data/scenes/tiny/footpad-impact.yaml with a snapshot every 40 steps (0, 40, 80 and the
final 95: four snapshots), on the CPU engine. Checked:
  - every XDMF reader of this ParaView (Xdmf3ReaderS, Xdmf3ReaderT, XDMFReader) opens
    snapshots.xdmf and, at the first and the last time, reads as many points and polyvertex
    cells as the HDF5 files hold particles and summary.json counts, and every array with the
    shape (tuples x components), dtype, min, max and sum of its dataset (h5py);
  - the check fails, naming the reader, on a damaged index: truncated (pvpython aborts), an
    attribute pointing at a dataset of another shape, an attribute left out, a wrong particle
    count in summary.json;
  - render_sections.py writes one PNG per snapshot and field (sigma_zz, plastic_strain) of the
    requested size, the soil in colour, the walls and body grey, and a body outline that
    follows the body's particles (bounds within 0.2 dp of theirs +- dp/2, at each time);
  - render_sections.py run by Debian's python3 without DISPLAY runs itself under pvpython and
    xvfb-run; it refuses a run without snapshots.xdmf (exit 2, naming the file).
"""

import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

from validation.paraview import launcher, xdmf_check
from verification.common import REPO_ROOT, modules

SPH = None
SOURCE_DIR = REPO_ROOT
RENDER = "validation.paraview.render_sections"
KEEP = None
SKIP = 77
SNAPSHOT_EVERY = 40
RENDER_SIZE = (800, 450)


def _exe(p):
    return bool(p) and os.path.isfile(p) and os.access(p, os.X_OK)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


class ParaViewReadsTheRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = KEEP or tempfile.mkdtemp(prefix="sph-paraview-")
        os.makedirs(cls.tmp, exist_ok=True)
        with open(os.path.join(SOURCE_DIR, "data", "scenes", "tiny", "footpad-impact.yaml"),
                  encoding="utf-8") as f:
            text = f.read()
        derived, n = re.subn(r"snapshot_every_steps: 0\b",
                             f"snapshot_every_steps: {SNAPSHOT_EVERY}", text)
        assert n == 1, "the tiny scene no longer has snapshot_every_steps: 0"
        cls.scene = os.path.join(cls.tmp, "footpad-impact-snapshots.yaml")
        with open(cls.scene, "w", encoding="utf-8") as f:
            f.write(derived)
        cls.run_dir = os.path.join(cls.tmp, "run")
        if not os.path.isfile(os.path.join(cls.run_dir, "summary.json")):
            shutil.rmtree(cls.run_dir, ignore_errors=True)
            t0 = time.time()
            proc = subprocess.run([SPH, "run", cls.scene, "-o", cls.run_dir, "--engine", "cpu",
                                   "-q"], capture_output=True, text=True, timeout=600)
            print(f"paraview: sph run {time.time() - t0:.1f} s", file=sys.stderr)
            assert proc.returncode == 0, proc.stdout + proc.stderr
        cls.reader = launcher.find_launcher(display=False)
        cls.want = xdmf_check.expected(cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        if not KEEP and hasattr(cls, "tmp"):
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def check(self, run_dir, want=None):
        work = tempfile.mkdtemp(dir=self.tmp)
        read = xdmf_check.read_with_paraview(self.reader, os.path.join(run_dir, "snapshots.xdmf"),
                                             work)
        return read, xdmf_check.compare(read, want or xdmf_check.expected(run_dir))

    def damaged_copy(self, name, edit_xdmf=None, edit_summary=None):
        """A copy of the run (snapshots linked) with its index or summary edited."""
        d = os.path.join(self.tmp, name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        os.symlink(os.path.join(self.run_dir, "snapshots"), os.path.join(d, "snapshots"))
        for f in ("snapshots.xdmf", "summary.json", "scene.resolved.yaml"):
            with open(os.path.join(self.run_dir, f), encoding="utf-8") as src:
                text = src.read()
            if f == "snapshots.xdmf" and edit_xdmf:
                text = edit_xdmf(text)
            if f == "summary.json" and edit_summary:
                text = edit_summary(text)
            with open(os.path.join(d, f), "w", encoding="utf-8") as dst:
                dst.write(text)
        return d

    # ---------------------------------------------------------------- reading
    def test_run_has_the_snapshots(self):
        self.assertEqual(self.want["snapshot_count"], 4)
        self.assertEqual(self.want["first"]["step"], 0)
        self.assertGreater(self.want["last"]["time_s"], self.want["first"]["time_s"])
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            self.assertEqual(self.want["last"]["particles"], json.load(f)["particles"]["total"])

    def test_every_reader_reads_what_the_files_hold(self):
        read, problems = self.check(self.run_dir)
        self.assertEqual(problems, [], "\n".join(problems))
        ran = [r for r, e in read["readers"].items() if not e.get("unavailable")]
        self.assertIn("Xdmf3ReaderS", ran)
        self.assertIn("Xdmf3ReaderT", ran)
        n = self.want["summary_particles"]
        names = sorted(set(self.want["last"]["arrays"]) - {"position", "connectivity"})
        self.assertEqual(names, ["body_id", "density", "kind", "particle_id", "plastic_strain",
                                 "stress", "velocity"])
        for r in ran:
            at = read["readers"][r]["at"]
            self.assertEqual(len(at), 2, r)                  # the first and the last time
            self.assertEqual([a["points"] for a in at], [n, n], r)
            stress = at[-1]["arrays"]["stress"]
            self.assertEqual((stress["tuples"], stress["components"]), (n, 9), r)
            self.assertEqual(at[-1]["arrays"]["velocity"]["components"], 3, r)
            self.assertEqual(sorted(at[-1]["arrays"]), names, r)

    def test_truncated_index_fails(self):
        d = self.damaged_copy("truncated", edit_xdmf=lambda t: t[: len(t) // 2])
        _, problems = self.check(d, self.want)
        self.assertTrue(problems)
        for r in ("Xdmf3ReaderS", "Xdmf3ReaderT"):
            self.assertTrue(any(p.startswith(r + ":") for p in problems), (r, problems))

    def _last_grid(self, text, edit):
        start = text.rindex('<Grid Name="snapshot_')
        return text[:start] + edit(text[start:])

    def test_attribute_of_another_shape_fails(self):
        def stress_is_velocity(grid):
            return re.sub(r'(<Attribute Name="stress" AttributeType=")Tensor(" Center="Node">\s*'
                          r'<DataItem Dimensions="\d+) 9(".*?):/stress<',
                          r"\1Vector\2 3\3:/velocity<", grid, count=1, flags=re.S)
        d = self.damaged_copy("stress-as-velocity",
                              edit_xdmf=lambda t: self._last_grid(t, stress_is_velocity))
        with open(os.path.join(d, "snapshots.xdmf")) as f:
            self.assertIn(":/velocity</DataItem>\n        </Attribute>\n        <Attribute "
                          'Name="plastic_strain"', f.read())
        _, problems = self.check(d, self.want)
        self.assertTrue(any("array stress of shape" in p for p in problems), problems)

    def test_attribute_left_out_fails(self):
        def drop_plastic_strain(grid):
            return re.sub(r'\s*<Attribute Name="plastic_strain".*?</Attribute>', "", grid,
                          count=1, flags=re.S)
        d = self.damaged_copy("no-plastic-strain",
                              edit_xdmf=lambda t: self._last_grid(t, drop_plastic_strain))
        _, problems = self.check(d, self.want)
        self.assertTrue(any("['plastic_strain'] of the files not read" in p for p in problems),
                        problems)

    def test_wrong_particle_count_fails(self):
        n = self.want["summary_particles"]
        d = self.damaged_copy("summary-count", edit_summary=lambda t: t.replace(
            f'"total": {n}', f'"total": {n + 1}'))
        _, problems = self.check(d)
        self.assertTrue(any("summary.json particles.total" in p for p in problems), problems)

    # ---------------------------------------------------------------- rendering
    def test_render_sections(self):
        try:
            pv = launcher.find_launcher(display=True)
        except launcher.ParaViewMissing as err:
            self.skipTest(str(err))
        out = os.path.join(self.tmp, "renders")
        t0 = time.time()
        proc = pv.run(RENDER, [self.run_dir, "--out", out, "--size", *map(str, RENDER_SIZE)])
        print(f"paraview: render_sections.py {time.time() - t0:.1f} s", file=sys.stderr)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        with open(os.path.join(out, "renders.json")) as f:
            index = json.load(f)
        renders = index["renders"]
        self.assertEqual(len(renders), 2 * self.want["snapshot_count"])
        self.assertEqual(sorted({r["field"] for r in renders}), ["plastic_strain", "sigma_zz"])
        dp = index["dp_m"]
        import matplotlib.image as mpimg
        for r in renders:
            path = os.path.join(out, r["file"])
            self.assertEqual(png_size(path), RENDER_SIZE, r["file"])
            rgb = mpimg.imread(path)[..., :3]
            saturation = rgb.max(axis=2) - rgb.min(axis=2)
            self.assertGreater(np.mean(saturation > 0.25), 0.01, f"{r['file']}: no colour")
            grey = (saturation < 0.02) & (rgb.mean(axis=2) < 0.9) & (rgb.mean(axis=2) > 0.3)
            self.assertGreater(np.mean(grey), 0.01, f"{r['file']}: no grey walls or body")
            # the outline follows the body's particles at this time
            snap = [s for s in os.listdir(os.path.join(self.run_dir, "snapshots"))
                    if s.startswith(r["snapshot"])]
            with h5py.File(os.path.join(self.run_dir, "snapshots", snap[0]), "r") as f:
                body = f["position"][...][f["kind"][...] == 2]
            behind = body[body[:, 1] >= index["plane_y_m"]]
            bounds = r["body_outline"]["bounds_m"]
            self.assertGreaterEqual(r["body_outline"]["loops"], 1)
            for axis, (lo, hi) in ((0, (0, 1)), (2, (4, 5))):
                self.assertAlmostEqual(bounds[lo], behind[:, axis].min() - dp / 2, delta=0.2 * dp)
                self.assertAlmostEqual(bounds[hi], behind[:, axis].max() + dp / 2, delta=0.2 * dp)
        first, last = renders[0]["body_outline"]["bounds_m"], renders[-1]["body_outline"]["bounds_m"]
        self.assertLess(last[4], first[4] - dp / 2)       # the footpad went down

    def test_render_from_debian_python(self):
        # without DISPLAY, run by Debian's python3: it runs itself under pvpython and xvfb-run
        try:
            launcher.find_launcher(display=True)
        except launcher.ParaViewMissing as err:
            self.skipTest(str(err))
        out = os.path.join(self.tmp, "renders-python3")
        env = {k: v for k, v in modules.environ_with_root().items() if k != "DISPLAY"}
        proc = subprocess.run([sys.executable, "-m", RENDER, self.run_dir, "--snapshot", "-1",
                               "--field", "sigma_zz", "--out", out, "--size", "320", "200"],
                              capture_output=True, text=True, timeout=600, env=env)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn("1 PNG files", proc.stdout)
        last = self.want["last"]["name"]
        self.assertEqual(png_size(os.path.join(out, f"{last}_sigma_zz.png")), (320, 200))

    def test_render_refuses_a_run_without_index(self):
        try:
            pv = launcher.find_launcher(display=True)
        except launcher.ParaViewMissing as err:
            self.skipTest(str(err))
        d = self.damaged_copy("no-index")
        os.remove(os.path.join(d, "snapshots.xdmf"))
        proc = pv.run(RENDER, [d])
        self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
        self.assertIn(os.path.join(d, "snapshots.xdmf") + ": no such file", proc.stderr)


def main():
    global SPH, SOURCE_DIR, KEEP
    ap = argparse.ArgumentParser()
    ap.add_argument("--sph", default=os.environ.get("SPH_EXECUTABLE"))
    ap.add_argument("--source-dir", default=SOURCE_DIR)
    ap.add_argument("--keep", help="work in this directory and keep it")
    args, rest = ap.parse_known_args()
    SPH, SOURCE_DIR, KEEP = args.sph, os.path.abspath(args.source_dir), args.keep
    try:
        launcher.find_launcher(display=False)
    except launcher.ParaViewMissing as err:
        if os.environ.get("SPH_REQUIRE_PARAVIEW") == "1":
            print(f"FAILED: SPH_REQUIRE_PARAVIEW=1 but {err}", file=sys.stderr)
            return 1
        print(f"skipped: {err}", file=sys.stderr)
        return SKIP
    if not _exe(SPH):
        print(f"skipped: needs the sph executable ({SPH})", file=sys.stderr)
        return SKIP
    prog = unittest.main(argv=[sys.argv[0]] + rest, exit=False, verbosity=2)
    return 0 if prog.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
