"""snapshots.py and verification.common.yaml_io: a run directory written in the exact format of
docs/OUTPUTS.md (tests/synthetic.py) read back; failed, running and incomplete runs refused
with the offending file named."""

import os
import shutil
import tempfile
import unittest

import numpy as np

from . import synthetic as sy
from validation.analysis import snapshots
from verification.common import yaml_io

import h5py

DP = 0.008
BED = (0.16, 0.16, 0.08)


def fields(n, seed):
    rng = np.random.default_rng(seed)
    s = rng.normal(size=(n, 3, 3))
    return {
        "position": rng.random((n, 3)) * BED,
        "kind": rng.integers(0, 3, n).astype(np.uint8),
        "plastic_strain": rng.random(n),
        "stress": (s + s.transpose(0, 2, 1)).reshape(n, 9),
        "velocity": rng.normal(size=(n, 3)),
        "density": 1202 + rng.random(n),
    }


class RunFixture(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sph-analysis-test-")
        self.run_dir = os.path.join(self.tmp, "run")
        self.snaps = []
        for k, (t, step) in enumerate(((0.0, 0), (0.002, 50), (0.004, 95))):
            f = fields(500, k)
            f.update(time_s=t, step=step)
            self.snaps.append(f)
        sy.write_run(self.run_dir, DP, BED, self.snaps, name="synthetic-run",
                     body_xy=(0.07, 0.09), lowest_z=0.0724)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)


class ReadBack(RunFixture):
    def test_snapshot_datasets_and_attributes(self):
        info = snapshots.last_snapshot(self.run_dir)
        self.assertEqual(info.step, 95)
        self.assertAlmostEqual(info.time_s, 0.004)
        snap = snapshots.Snapshot(info.path)
        want = self.snaps[-1]
        self.assertEqual(snap.n, 500)
        self.assertEqual(snap.step, 95)
        self.assertAlmostEqual(snap.time_s, 0.004)
        for name in ("position", "kind", "plastic_strain", "stress", "velocity", "density"):
            np.testing.assert_array_equal(snap[name], want[name], err_msg=name)
        self.assertEqual(snap["kind"].dtype, np.uint8)
        self.assertEqual(snap["body_id"].dtype, np.int32)
        np.testing.assert_array_equal(snap["body_id"], np.where(want["kind"] == 2, 0, -1))
        self.assertEqual(snap.attrs["kind_values"], "0 soil, 1 wall, 2 body")
        np.testing.assert_array_equal(snap.mask(snapshots.SOIL), want["kind"] == 0)

    def test_rows_in_blocks(self):
        snap = snapshots.Snapshot(snapshots.last_snapshot(self.run_dir).path)
        snap.BLOCK_ROWS = 64  # force several blocks
        mask = self.snaps[-1]["kind"] == 1
        np.testing.assert_array_equal(snap.rows("stress", mask), self.snaps[-1]["stress"][mask])
        self.assertEqual(snap.rows("stress", np.zeros(500, bool)).shape, (0, 9))

    def test_list_from_xdmf_and_from_files(self):
        steps = [s.step for s in snapshots.list_snapshots(self.run_dir)]
        self.assertEqual(steps, [0, 50, 95])
        os.remove(os.path.join(self.run_dir, "snapshots.xdmf"))
        listed = snapshots.list_snapshots(self.run_dir)
        self.assertEqual([s.step for s in listed], [0, 50, 95])
        self.assertAlmostEqual(listed[1].time_s, 0.002)

    def test_xdmf_order_is_by_step(self):
        # an xdmf listing the files out of order still gives them sorted by step
        sy.write_xdmf(self.run_dir, [("snapshots/snapshot_000002.h5", 0.004, 95, 500),
                                     ("snapshots/snapshot_000000.h5", 0.0, 0, 500)])
        self.assertEqual([s.step for s in snapshots.list_snapshots(self.run_dir)], [0, 95])

    def test_scene_summary_and_timeseries(self):
        run = snapshots.open_run(self.run_dir)
        sc = run.scene
        self.assertEqual(sc.name, "synthetic-run")
        self.assertEqual(sc.dp_m, DP)
        self.assertEqual(sc.bed_size_m, BED)
        self.assertEqual(sc.bed_surface_z_m, 0.08)
        self.assertIn("summary.json", sc.bed_surface_source)
        self.assertAlmostEqual(sc.particle_mass_kg, 1202.0 * DP**3)
        body = sc.body()
        self.assertEqual((body.name, body.shape, body.index), ("footpad", "cylinder", 0))
        self.assertEqual(body.position_xy_m, (0.07, 0.09))
        self.assertEqual(body.diameter_m, 0.083)
        ts = run.timeseries
        self.assertEqual(len(ts), 2)
        self.assertEqual(ts.units["footpad_com_z_m"], "m")
        self.assertIn("lowest point", ts.descriptions["footpad_lowest_z_m"])
        final = ts.body_final("footpad")
        self.assertAlmostEqual(final["lowest_z_m"], 0.0724)
        self.assertAlmostEqual(final["penetration_depth_m"], 0.08 - 0.0724)
        self.assertIsNone(ts.body_final("nobody"))
        contact = ts.body_at_contact("footpad")  # row 1: penetration 7.6 mm >= 0
        self.assertEqual(contact["xy_m"], (0.07, 0.09))
        self.assertAlmostEqual(contact["time_s"], 0.004)
        with self.assertRaises(KeyError):
            sc.body("nobody")

    def test_bed_surface_from_the_scene_without_summary_value(self):
        sc = snapshots.read_scene(self.run_dir, summary={})
        self.assertEqual(sc.bed_surface_z_m, BED[2])
        self.assertIn("bed_size_m", sc.bed_surface_source)


class YamlLoading(unittest.TestCase):
    TEXT = sy.RESOLVED_SCENE.format(name="x", dp=0.002, bx=0.6, by=0.6, bz=0.35,
                                    bodies=sy.BODY_BLOCK.format(diameter=0.083, px=0.3, py=0.3,
                                                              motion="vertical"))

    def test_resolved_scene_values(self):
        d = yaml_io.loads(self.TEXT)
        self.assertEqual(d["numerics"]["particle_spacing_m"], 0.002)
        self.assertEqual(d["domain"]["bed_size_m"], [0.6, 0.6, 0.35])
        self.assertEqual(d["domain"]["wall_layers"], "auto")  # the comment is dropped
        self.assertEqual(d["numerics"]["artificial_viscosity"], {"alpha": 0.1, "beta": 0.0})
        self.assertEqual(d["material"]["youngs_modulus_pa"], 3.0e6)
        self.assertEqual(d["bodies"][0]["position_xy_m"], [0.3, 0.3])
        self.assertEqual(d["bodies"][0]["motion"], "vertical")
        self.assertEqual(d["run"]["max_steps"], 0)

    def test_syntax_error_is_a_value_error(self):
        with self.assertRaises(ValueError):
            yaml_io.loads("a: [1, 2\n")


class Refused(RunFixture):
    def assert_refused(self, fragment):
        with self.assertRaises(snapshots.RunDirectoryError) as cm:
            snapshots.open_run(self.run_dir)
        self.assertIn(fragment, str(cm.exception))

    def test_missing_directory(self):
        shutil.rmtree(self.run_dir)
        self.assert_refused("no such run directory")

    def test_failed_run(self):
        with open(os.path.join(self.run_dir, "FAILED"), "w") as f:
            f.write("engine: NaN in particle 12\nfailed 2026-01-01T00:00:00Z\n")
        for name in ("summary.json", "timeseries.csv", "snapshots.xdmf"):
            os.rename(os.path.join(self.run_dir, name), os.path.join(self.run_dir,
                                                                     name + ".incomplete"))
        self.assert_refused(os.path.join(self.run_dir, "FAILED"))
        self.assert_refused("NaN in particle 12")

    def test_incomplete_files_without_failed_marker(self):
        os.rename(os.path.join(self.run_dir, "timeseries.csv"),
                  os.path.join(self.run_dir, "timeseries.csv.incomplete"))
        self.assert_refused("timeseries.csv.incomplete")

    def test_running(self):
        open(os.path.join(self.run_dir, "RUNNING"), "w").close()
        self.assert_refused("RUNNING")

    def test_missing_summary(self):
        os.remove(os.path.join(self.run_dir, "summary.json"))
        self.assert_refused("summary.json")

    def test_missing_scene(self):
        os.remove(os.path.join(self.run_dir, "scene.resolved.yaml"))
        self.assert_refused("scene.resolved.yaml")

    def test_xdmf_names_a_missing_file(self):
        os.remove(os.path.join(self.run_dir, "snapshots", "snapshot_000001.h5"))
        self.assert_refused("snapshot_000001.h5")

    def test_no_snapshots(self):
        shutil.rmtree(os.path.join(self.run_dir, "snapshots"))
        os.remove(os.path.join(self.run_dir, "snapshots.xdmf"))
        self.assert_refused("no snapshot files")

    def test_bad_summary_json(self):
        with open(os.path.join(self.run_dir, "summary.json"), "w") as f:
            f.write("{not json")
        self.assert_refused("summary.json")

    def test_wrong_stress_shape(self):
        path = os.path.join(self.run_dir, "snapshots", "snapshot_000002.h5")
        with h5py.File(path, "a") as f:
            del f["stress"]
            f.create_dataset("stress", data=np.zeros((500, 6)))
        with self.assertRaises(snapshots.RunDirectoryError) as cm:
            snapshots.Snapshot(path)
        self.assertIn("stress", str(cm.exception))
        self.assertIn(path, str(cm.exception))

    def test_missing_dataset(self):
        path = os.path.join(self.run_dir, "snapshots", "snapshot_000002.h5")
        with h5py.File(path, "a") as f:
            del f["plastic_strain"]
        with self.assertRaises(snapshots.RunDirectoryError) as cm:
            snapshots.Snapshot(path)
        self.assertIn("plastic_strain", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
