"""The parts of validation/paraview that need no ParaView (Debian's /usr/bin/python3; ctest
`paraview_units`, label unit, so CI runs them where ParaView is not installed):
  - launcher: pvpython from PATH or SPH_PVPYTHON, xvfb-run or DISPLAY for renders, the reason
    and the Debian packages when either is missing;
  - colour_range: percentiles, caps and floors, NaN left out, a constant field widened;
  - snapshot_times: a decomposed run's pieces as one snapshot, selection by index;
  - body_outline.occupancy: the raster's 0.5 level lies dp/2 outside a lattice block's centres;
  - xdmf_check: the expectation from synthetic HDF5 snapshot files (and a decomposed run's
    rank files), and compare() on a reading equal to it (no problem) and on readings with a
    wrong count, a missing array, a wrong shape, a wrong dtype, changed values, a wrong time,
    a failed reader.
"""

import copy
import json
import os
import stat
import subprocess
import tempfile
import time
import unittest

import h5py
import numpy as np

from validation.paraview import body_outline, colour_range, fields, launcher
from validation.paraview import snapshot_times, xdmf_check
from verification.common import REPO_ROOT


def alive(pid, wait_s=5.0):
    """True while process pid runs (a zombie counts as ended), waiting up to wait_s for it to go."""
    end = time.time() + wait_s
    while True:
        try:
            with open(f"/proc/{pid}/stat") as f:
                running = f.read().split(")")[-1].split()[0] != "Z"
        except OSError:
            running = False
        if not running or time.time() > end:
            return running
        time.sleep(0.05)


def write_snapshot(path, step, time_s, n, offset=0, rng=None):
    rng = rng or np.random.default_rng(step)
    with h5py.File(path, "w") as f:
        f["position"] = rng.random((n, 3))
        f["velocity"] = rng.random((n, 3))
        f["density"] = 1200 + rng.random(n)
        f["stress"] = -rng.random((n, 9))
        f["plastic_strain"] = rng.random(n)
        f["kind"] = (np.arange(n) % 3).astype(np.uint8)
        f["body_id"] = np.full(n, -1, dtype=np.int32)
        f["particle_id"] = np.arange(offset, offset + n, dtype=np.int64)
        f["connectivity"] = np.arange(n, dtype=np.int64)
        f.attrs["step"] = step
        f.attrs["time_s"] = time_s
        f.attrs["particle_count"] = n


def write_run(d, n=50, ranks=None, steps=((0, 0.0), (10, 0.001), (20, 0.002))):
    os.makedirs(os.path.join(d, "snapshots"))
    for step, t in steps:
        if ranks is None:
            write_snapshot(os.path.join(d, "snapshots", f"snapshot_{step:06d}.h5"), step, t, n)
        else:
            offset = 0
            for r, m in enumerate(ranks):
                write_snapshot(os.path.join(d, "snapshots", f"snapshot_{step:06d}_rank{r:04d}.h5"),
                               step, t, m, offset)
                offset += m
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"particles": {"total": n if ranks is None else sum(ranks)}}, f)


def reading_of(want, readers=("Xdmf3ReaderS", "XDMFReader")):
    """What a reader that reads exactly the files would report (read_xdmf.py's JSON)."""
    def at(snap):
        arrays = {}
        for name, a in snap["arrays"].items():
            if name in ("position", "connectivity"):
                continue
            arrays[name] = {"tuples": a["shape"][0],
                            "components": a["shape"][1] if len(a["shape"]) > 1 else 1,
                            "dtype": a["dtype"], "min": a["min"], "max": a["max"],
                            "sum": a["sum"] * (1 + 1e-14)}
        pos = dict(snap["arrays"]["position"])
        return {"time": snap["time_s"], "points": snap["particles"], "cells": snap["particles"],
                "cell_types": [2], "leaf_points": list(snap["pieces"]), "coordinates": pos,
                "arrays": arrays}
    times = [want["first"]["time_s"]] + [0.5 * (want["first"]["time_s"] + want["last"]["time_s"])] \
        * (want["snapshot_count"] - 2) + [want["last"]["time_s"]]
    return {"readers": {r: {"times": times, "at": [at(want["first"]), at(want["last"])]}
                        for r in readers}}


class Launcher(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp()

    def exe(self, name):
        p = os.path.join(self.d, name)
        with open(p, "w") as f:
            f.write("#!/bin/sh\n")
        os.chmod(p, stat.S_IRWXU)
        return p

    def test_missing_pvpython_names_the_packages(self):
        with self.assertRaises(launcher.ParaViewMissing) as cm:
            launcher.find_launcher(environ={"PATH": self.d})
        self.assertIn("pvpython not found", str(cm.exception))
        self.assertIn("python3-paraview", str(cm.exception))
        self.assertIn("install-deps.sh --with-paraview", str(cm.exception))

    def test_named_pvpython(self):
        pv = self.exe("my-pvpython")
        found = launcher.find_launcher(display=False, environ={"PATH": "", "SPH_PVPYTHON": pv})
        self.assertEqual(found.pvpython, pv)
        self.assertEqual(found.command("validation.paraview.m", ["a"]),
                         [pv, "-m", "validation.paraview.m", "a"])
        with self.assertRaises(launcher.ParaViewMissing):
            launcher.find_launcher(environ={"SPH_PVPYTHON": os.path.join(self.d, "none")})

    def test_renders_need_an_x_server(self):
        pv = self.exe("pvpython")
        with self.assertRaises(launcher.ParaViewMissing) as cm:
            launcher.find_launcher(display=True, environ={"PATH": self.d})
        self.assertIn("xvfb-run not found", str(cm.exception))
        self.assertEqual(launcher.find_launcher(display=True, environ={
            "PATH": self.d, "DISPLAY": ":5"}).command("m")[0], pv)
        xvfb = self.exe("xvfb-run")
        line = launcher.find_launcher(display=True, environ={"PATH": self.d}).command("m")
        self.assertEqual(line[:2], [xvfb, "-a"])
        self.assertEqual(line[-3:], [pv, "-m", "m"])

    def test_a_run_leaves_no_process_behind(self):
        # what xvfb-run may leave (its Xvfb, when it stops before its clean-up) is ended with
        # the run's process group, at its end and at its timeout
        pid_file = os.path.join(self.d, "pid")
        leftover = f"sleep 60 >/dev/null 2>&1 & echo $! > {pid_file}"
        launcher._run_group(["sh", "-c", leftover], 30, os.environ)
        with open(pid_file) as f:
            self.assertFalse(alive(int(f.read())))
        with self.assertRaises(subprocess.TimeoutExpired):
            launcher._run_group(["sh", "-c", leftover + "; sleep 60"], 1, os.environ)
        with open(pid_file) as f:
            self.assertFalse(alive(int(f.read())))

    def test_children_find_the_package(self):
        env = launcher.modules.environ_with_root({"PYTHONPATH": "/x"})
        self.assertEqual(env["PYTHONPATH"].split(os.pathsep), [REPO_ROOT, "/x"])


class ColourRange(unittest.TestCase):
    def test_sigma_zz_range(self):
        values = np.concatenate([np.linspace(-100, 0, 1000), [np.nan, -1e9, 1e9]])
        low, high = colour_range.colour_range(fields.SIGMA_ZZ, [values])
        self.assertAlmostEqual(low, np.percentile(values[np.isfinite(values)], 1.0))
        self.assertGreaterEqual(high, 0.0)

    def test_plastic_strain_floor_and_constant_field(self):
        low, high = colour_range.colour_range(fields.PLASTIC_STRAIN, [np.zeros(10)])
        self.assertEqual((low, high), (0.0, fields.MIN_PLASTIC_STRAIN_TOP))
        low, high = colour_range.colour_range(fields.SIGMA_ZZ, [np.full(5, 3.0)])
        self.assertGreater(high, low)
        self.assertEqual(colour_range.colour_range(fields.PLASTIC_STRAIN, []),
                         (0.0, fields.MIN_PLASTIC_STRAIN_TOP))


class SnapshotTimes(unittest.TestCase):
    def test_names_and_selection(self):
        self.assertEqual(snapshot_times.snapshot_name("s/snapshot_000012_rank0003.h5"),
                         "snapshot_000012")
        times = [snapshot_times.SnapshotTime(f"snapshot_{i:06d}", i, i * 0.1, []) for i in range(4)]
        self.assertEqual([s.step for s in snapshot_times.select(times, [-1, 0, 3])], [0, 3])
        self.assertEqual(len(snapshot_times.select(times, [])), 4)
        with self.assertRaises(IndexError):
            snapshot_times.select(times, [4])
        self.assertEqual(snapshot_times.render_file_name(times[1], "sigma_zz"),
                         "snapshot_000001_sigma_zz.png")


class BodyOutline(unittest.TestCase):
    def test_level_half_a_spacing_outside_a_block(self):
        dp = 0.004
        x, z = np.meshgrid(np.arange(8) * dp, np.arange(5) * dp)
        (x0, z0), cell, field = body_outline.occupancy(np.column_stack([x.ravel(), z.ravel()]), dp)
        row = field[int(round((2 * dp - z0) / cell))]           # along z = 2 dp
        xs = x0 + cell * np.arange(len(row))
        inside = xs[row >= body_outline.LEVEL]
        self.assertAlmostEqual(inside.min(), -dp / 2, delta=0.25 * dp)
        self.assertAlmostEqual(inside.max(), 7 * dp + dp / 2, delta=0.25 * dp)
        self.assertTrue(np.all(row[(xs > 0) & (xs < 7 * dp)] > 0.9))   # no hole inside
        self.assertIsNone(body_outline.occupancy(np.empty((0, 2)), dp))


class XdmfCheck(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp()

    def test_expectation_of_one_process_run(self):
        write_run(self.d)
        want = xdmf_check.expected(self.d)
        self.assertEqual((want["snapshot_count"], want["first"]["step"], want["last"]["step"]),
                         (3, 0, 20))
        self.assertEqual(want["last"]["arrays"]["stress"]["shape"], [50, 9])
        self.assertEqual(want["last"]["arrays"]["kind"]["dtype"], "|u1")
        self.assertEqual(xdmf_check.compare(reading_of(want), want), [])

    def test_expectation_of_a_decomposed_run(self):
        write_run(self.d, ranks=(20, 30))
        want = xdmf_check.expected(self.d)
        self.assertEqual(want["last"]["particles"], 50)
        self.assertEqual(want["last"]["pieces"], [20, 30])
        self.assertEqual(want["last"]["arrays"]["particle_id"]["max"], 49)
        read = reading_of(want)
        self.assertEqual(xdmf_check.compare(read, want), [])
        read["readers"]["XDMFReader"]["at"][1]["leaf_points"] = [50]
        self.assertTrue(any("rank files hold [20, 30]" in p
                            for p in xdmf_check.compare(read, want)))

    def test_every_kind_of_difference_is_a_problem(self):
        write_run(self.d)
        want = xdmf_check.expected(self.d)
        good = reading_of(want)

        def problems(edit):
            read = copy.deepcopy(good)
            edit(read["readers"]["Xdmf3ReaderS"])
            return xdmf_check.compare(read, want)

        def last(entry):
            return entry["at"][1]
        cases = {
            "49 points": lambda e: last(e).update(points=49),
            "cells": lambda e: last(e).update(cells=1),
            "cell types": lambda e: last(e).update(cell_types=[1]),
            "['density'] of the files not read": lambda e: last(e)["arrays"].pop("density"),
            "arrays ['extra']": lambda e: last(e)["arrays"].update(extra=last(e)["arrays"]["kind"]),
            "array stress of shape [50, 3]": lambda e: last(e)["arrays"]["stress"].update(
                components=3),
            "dtype <f4": lambda e: last(e)["arrays"]["density"].update(dtype="<f4"),
            "array plastic_strain: max": lambda e: last(e)["arrays"]["plastic_strain"].update(
                max=2.0),
            "array velocity: sum": lambda e: last(e)["arrays"]["velocity"].update(
                sum=last(e)["arrays"]["velocity"]["sum"] * 1.001),
            "points' axis_max": lambda e: last(e)["coordinates"].update(axis_max=[9, 9, 9]),
            "last time": lambda e: e["times"].__setitem__(-1, 0.5),
            "2 time values": lambda e: e.update(times=e["times"][:1] + e["times"][-1:]),
            "failed: pvpython killed": lambda e: e.update(error="pvpython killed by signal 6"),
        }
        for needle, edit in cases.items():
            found = problems(edit)
            self.assertTrue(any(needle in p and p.startswith("Xdmf3ReaderS") for p in found),
                            (needle, found))
        self.assertEqual(xdmf_check.compare({"readers": {}}, want), ["no XDMF reader was run"])

    def test_summary_count_and_unreadable_run(self):
        write_run(self.d)
        with open(os.path.join(self.d, "summary.json"), "w") as f:
            json.dump({"particles": {"total": 51}}, f)
        want = xdmf_check.expected(self.d)
        self.assertTrue(any("summary.json particles.total 51" in p
                            for p in xdmf_check.compare(reading_of(want), want)))
        with self.assertRaises(xdmf_check.CheckError):
            xdmf_check.expected(tempfile.mkdtemp())

    def test_reason_skips_stack_traces(self):
        text = ("\x1b[0m\x1b[31mStack trace:\n62  0x55 pvpython(+0x33b1)\n"
                "xmlReadFile could not read f.xdmf\n   ^\nLoguru caught a signal: SIGABRT\n")
        self.assertEqual(xdmf_check._reason(text), "xmlReadFile could not read f.xdmf")


if __name__ == "__main__":
    unittest.main()
