#!/usr/bin/env python3
"""sph-mpi end to end (ctest label verification), on the tiny footpad impact:

- one rank under mpirun is `sph run --engine cpu`, bit for bit (time series, summary, snapshots);
- two ranks agree with one: peak axial force, maximum penetration depth, every time-series
  column (momentum and the energy terms included) and every particle of every snapshot, within
  kRankCountRoundOff (verification/support/tolerances.hpp: the same sums in another order);
  each particle is in exactly one rank's piece; the XDMF index names every piece;
- distributed/tools/merge_snapshots.py turns the pieces into a single-rank run directory that
  verification/tools/check_snapshot_h5py.py accepts, holding the single-rank run's particles;
- the full lander (tiny/lander-four-pads.yaml: four pads on one rigid body) on two ranks agrees
  with one rank in the same way;
- a decomposed run stopped by SIGINT writes a checkpoint and continues with `--restart` (as many
  ranks as wrote it; others, and `sph`, are refused) to the time series, snapshots and summary
  of the uninterrupted run, bit for bit;
- bad input (a broken scene, a missing file, an existing -o, an unknown --engine, --engine gpu
  where no GPU is usable, --precision float32 with the CPU engine, an unknown --precision,
  --restart of a completed run) ends every rank with status 2 and one message, without hanging;
  a restart with another precision than its checkpoint's is refused and leaves it resumable.

Usage: test_sph_mpi.py MPIEXEC SPH SPH_MPI SOURCE_DIR  (exit 77: skipped, e.g. no h5py)
"""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    print(f"skipped: {e} (python3-h5py and python3-numpy are needed)")
    sys.exit(77)

MPIEXEC, SPH, SPH_MPI, SOURCE = sys.argv[1:5]
SCENE = os.path.join(SOURCE, "data", "scenes", "tiny", "footpad-impact.yaml")
LANDER = os.path.join(SOURCE, "data", "scenes", "tiny", "lander-four-pads.yaml")
# verification/support/tolerances.hpp kRankCountRoundOff (the derivation is there).
RANK_COUNT_ROUND_OFF = 1e-10
TIMEOUT = 300
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def gpu_present():
    """True where `sph run --engine gpu` could run (nvidia-smi lists a GPU)."""
    try:
        return subprocess.run(["nvidia-smi", "-L"], capture_output=True, timeout=30).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def mpirun(np_, *args, timeout=TIMEOUT, rank_status_dir=None):
    """mpirun -np np_ sph-mpi args; with rank_status_dir each rank's exit status is written there."""
    command = [MPIEXEC, "-np", str(np_)]
    if rank_status_dir:
        # Each rank runs sph-mpi under sh, which records that rank's status and then waits (up
        # to 10 s) for the other ranks' before exiting: mpirun kills the others as soon as one
        # exits with an error, which could otherwise cut a rank off before it records its status.
        script = ('"$0" "$@"; s=$?; echo $s > "%(d)s/rank.${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-x}}"; '
                  'i=0; while [ $(ls "%(d)s" | wc -l) -lt %(n)d ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i+1)); done; '
                  'exit $s' % {"d": rank_status_dir, "n": np_})
        command += ["sh", "-c", script, SPH_MPI, *args]
    else:
        command += [SPH_MPI, *args]
    return subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=timeout)


def read_csv(path):
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    table = list(csv.reader(rows))
    return table[0], [[float(v) for v in row] for row in table[1:]]


def snapshot_files(run_dir):
    """index -> list of files (one for a single rank's run, the pieces for a decomposed one)."""
    out = {}
    for name in sorted(os.listdir(os.path.join(run_dir, "snapshots"))):
        if not name.endswith(".h5"):
            continue
        index = int(name[len("snapshot_"):len("snapshot_") + 6])
        out.setdefault(index, []).append(os.path.join(run_dir, "snapshots", name))
    return out


FIELDS = ("position", "velocity", "density", "stress", "plastic_strain", "kind", "body_id")


def read_particles(files):
    """particle_id -> {field: value}, over the files of one snapshot; also the ids' multiplicity."""
    ids, fields = [], {f: [] for f in FIELDS}
    for path in files:
        with h5py.File(path, "r") as h:
            ids.append(h["particle_id"][()])
            for f in FIELDS:
                fields[f].append(h[f][()])
    ids = np.concatenate(ids)
    order = np.argsort(ids, kind="stable")
    return ids[order], {f: np.concatenate(v)[order] for f, v in fields.items()}


class SphMpi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sph-mpi-test-")
        cls.one = os.path.join(cls.tmp, "sph")
        cls.np1 = os.path.join(cls.tmp, "np1")
        cls.np2 = os.path.join(cls.tmp, "np2")
        r = subprocess.run([SPH, "run", SCENE, "-o", cls.one, "--engine", "cpu", "-q", "--threads", "1"],
                           capture_output=True, text=True, timeout=TIMEOUT)
        assert r.returncode == 0, r.stderr
        for run_dir, n in ((cls.np1, 1), (cls.np2, 2)):
            r = mpirun(n, "run", SCENE, "-o", run_dir, "-q", "--threads", "1")
            assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def summary(self, run_dir):
        with open(os.path.join(run_dir, "summary.json")) as f:
            return json.load(f)

    def test_one_rank_is_the_cpu_engine_bit_for_bit(self):
        with open(os.path.join(self.one, "timeseries.csv")) as a, open(os.path.join(self.np1, "timeseries.csv")) as b:
            self.assertEqual(a.read(), b.read())
        s, t = self.summary(self.one), self.summary(self.np1)
        self.assertEqual(s["bodies"], t["bodies"])
        self.assertEqual(s["energy"], t["energy"])
        self.assertEqual(s["steps"], t["steps"])
        one, np1 = snapshot_files(self.one), snapshot_files(self.np1)
        self.assertEqual(sorted(one), sorted(np1))
        for index in one:
            ids, a = read_particles(one[index])
            ids1, b = read_particles(np1[index])
            np.testing.assert_array_equal(ids, ids1)
            for f in FIELDS:
                np.testing.assert_array_equal(a[f], b[f], err_msg=f"snapshot {index} {f}")

    def test_two_ranks_agree_with_one_on_peak_force_depth_momentum_and_energy(self):
        s, t = self.summary(self.one), self.summary(self.np2)
        for key in ("peak_axial_force_n", "max_penetration_depth_m", "final_penetration_depth_m"):
            a, b = s["bodies"][0][key], t["bodies"][0][key]
            self.assertLessEqual(abs(a - b), RANK_COUNT_ROUND_OFF * abs(a), f"{key}: 1 rank {a}, 2 ranks {b}")
        for key in ("peak_axial_force_time_s", "max_penetration_depth_time_s"):
            self.assertEqual(s["bodies"][0][key], t["bodies"][0][key], key)  # the same step
        self.assertEqual(s["steps"]["total"], t["steps"]["total"])
        self.assertEqual(s["particles"], t["particles"])
        e1, e2 = s["energy"]["balance_error_relative"], t["energy"]["balance_error_relative"]
        self.assertLessEqual(abs(e1 - e2), RANK_COUNT_ROUND_OFF, f"energy balance {e1} vs {e2}")
        # Every column of every row (the same steps): against the column's largest value.
        h1, rows1 = read_csv(os.path.join(self.one, "timeseries.csv"))
        h2, rows2 = read_csv(os.path.join(self.np2, "timeseries.csv"))
        self.assertEqual(h1, h2)
        self.assertEqual(len(rows1), len(rows2))
        worst = {}
        for j, name in enumerate(h1):
            scale = max(abs(r[j]) for r in rows1)
            diff = max(abs(a[j] - b[j]) for a, b in zip(rows1, rows2))
            # Columns that are zero by symmetry (horizontal forces) are round-off themselves:
            # against the axial force then.
            if name.endswith(("force_x_n", "force_y_n")):
                scale = max(abs(r[h1.index("footpad_axial_force_n")]) for r in rows1)
            worst[name] = diff / scale if scale > 0 else diff
        for name, rel in worst.items():
            self.assertLessEqual(rel, RANK_COUNT_ROUND_OFF, f"time-series column {name}")
        d = t["distributed"]
        self.assertEqual(d["ranks"], 2)
        self.assertEqual(sum(d["owned_particles_per_rank"]), s["particles"]["total"])
        self.assertGreater(min(d["ghosts_per_rank"]), 0)

    def test_each_particle_is_in_one_piece_and_agrees_with_one_rank(self):
        one, np2 = snapshot_files(self.one), snapshot_files(self.np2)
        self.assertEqual(sorted(one), sorted(np2))
        bed = 0.16
        for index in one:
            self.assertEqual(len(np2[index]), 2, "a piece per rank")
            ids, a = read_particles(one[index])
            ids2, b = read_particles(np2[index])
            np.testing.assert_array_equal(ids, ids2, "the pieces hold every particle exactly once")
            for f in ("kind", "body_id"):
                np.testing.assert_array_equal(a[f], b[f])
            diff = np.max(np.abs(a["position"] - b["position"]))
            self.assertLessEqual(diff, RANK_COUNT_ROUND_OFF * bed, f"snapshot {index} positions")
            stress_scale = np.max(np.abs(a["stress"]))
            self.assertLessEqual(np.max(np.abs(a["stress"] - b["stress"])), RANK_COUNT_ROUND_OFF * stress_scale)

    def test_the_xdmf_index_names_every_piece(self):
        root = ET.parse(os.path.join(self.np2, "snapshots.xdmf")).getroot()
        temporal = root.find("Domain/Grid")
        self.assertEqual(temporal.get("CollectionType"), "Temporal")
        steps = temporal.findall("Grid")
        self.assertEqual(len(steps), len(snapshot_files(self.np2)))
        total = self.summary(self.np2)["particles"]["total"]
        for spatial in steps:
            self.assertEqual(spatial.get("CollectionType"), "Spatial")
            count = 0
            for grid in spatial.findall("Grid"):
                n = int(grid.find("Topology").get("NumberOfElements"))
                count += n
                ref = grid.find("Geometry/DataItem").text.strip()
                path, dataset = ref.split(":")
                with h5py.File(os.path.join(self.np2, path), "r") as h:
                    self.assertEqual(h[dataset].shape, (n, 3))
            self.assertEqual(count, total)

    def test_merged_snapshots_are_a_single_rank_run_directory(self):
        merged = os.path.join(self.tmp, "np2-merged")
        tool = os.path.join(SOURCE, "distributed", "tools", "merge_snapshots.py")
        r = subprocess.run([sys.executable, tool, self.np2, merged], capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(r.returncode, 0, r.stderr)
        check = os.path.join(SOURCE, "verification", "tools", "check_snapshot_h5py.py")
        r = subprocess.run([sys.executable, check, merged], capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        one = snapshot_files(self.one)
        for index, files in snapshot_files(merged).items():
            self.assertEqual(len(files), 1)
            ids, a = read_particles(one[index])
            ids_m, b = read_particles(files)
            np.testing.assert_array_equal(ids, ids_m)
            self.assertLessEqual(np.max(np.abs(a["position"] - b["position"])), RANK_COUNT_ROUND_OFF * 0.16)
        r = subprocess.run([sys.executable, tool, self.np2, merged], capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(r.returncode, 2, "an existing, non-empty output is refused")

    def test_an_interrupted_run_continues_bit_for_bit_with_as_many_ranks(self):
        scene = os.path.join(self.tmp, "checkpointed.yaml")
        with open(SCENE) as f, open(scene, "w") as g:
            g.write(f.read().replace("run:\n", "run:\n  checkpoint_every_steps: 20\n"))
        cut = os.path.join(self.tmp, "np2-cut")
        p = subprocess.Popen([MPIEXEC, "-np", "2", SPH_MPI, "run", scene, "-o", cut, "-q", "--threads", "1"], env=ENV,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # The first checkpoint (step 0) is written once the run is set up: interrupt it then.
        first = os.path.join(cut, "checkpoints", "checkpoint_000000000000.h5")
        for _ in range(600):
            if os.path.exists(first) or p.poll() is not None:
                break
            time.sleep(0.05)
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=TIMEOUT)
        if os.path.exists(os.path.join(cut, "summary.json")):
            self.skipTest("the run completed before the signal reached it")
        self.assertTrue(os.path.exists(os.path.join(cut, "INTERRUPTED")), err)
        self.assertIn("mpirun -np 2 sph-mpi run --restart", err)
        # Refused: another rank count, the one-process program; the directory stays resumable.
        status_dir = tempfile.mkdtemp(dir=self.tmp)
        r = mpirun(1, "run", "--restart", cut, rank_status_dir=status_dir)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("written by 2 MPI ranks", r.stderr)
        r = subprocess.run([SPH, "run", "--restart", cut, "-q"], capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("decomposed over 2 MPI ranks", r.stderr)
        r = mpirun(2, "run", "--restart", cut, "--precision", "float32")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("with --precision float32: its checkpoint was written by the cpu-reference engine in float64",
                      r.stderr)
        self.assertTrue(os.path.exists(os.path.join(cut, "INTERRUPTED")))
        r = mpirun(2, "run", "--restart", cut, "-q", "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(self.np2, "timeseries.csv")) as a, open(os.path.join(cut, "timeseries.csv")) as b:
            self.assertEqual(a.read(), b.read(), "the continued time series is the uninterrupted one")
        s, t = self.summary(self.np2), self.summary(cut)
        for key in ("bodies", "energy", "steps", "particles", "distributed"):
            self.assertEqual(s[key], t[key], key)
        self.assertGreaterEqual(t["restarts"]["count"], 1)
        full, continued = snapshot_files(self.np2), snapshot_files(cut)
        self.assertEqual(sorted(full), sorted(continued))
        for index in full:
            for a, b in zip(full[index], continued[index]):
                with h5py.File(a, "r") as f, h5py.File(b, "r") as g:
                    for d in f:
                        np.testing.assert_array_equal(f[d][()], g[d][()], err_msg=f"{b} {d}")
        self.assertFalse(os.path.exists(os.path.join(cut, "checkpoints")), "a completed run keeps no checkpoint")

    def test_the_lander_on_two_ranks_agrees_with_one(self):
        one, two = os.path.join(self.tmp, "lander-sph"), os.path.join(self.tmp, "lander-np2")
        r = subprocess.run([SPH, "run", LANDER, "-o", one, "--engine", "cpu", "-q", "--threads", "1"],
                           capture_output=True, text=True, timeout=TIMEOUT)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = mpirun(2, "run", LANDER, "-o", two, "-q", "--threads", "1")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        s, t = self.summary(one), self.summary(two)
        self.assertEqual(s["particles"]["body"], t["particles"]["body"])
        for key in ("peak_axial_force_n", "max_penetration_depth_m"):
            a, b = s["bodies"][0][key], t["bodies"][0][key]
            self.assertLessEqual(abs(a - b), RANK_COUNT_ROUND_OFF * abs(a), f"lander {key}: 1 rank {a}, 2 ranks {b}")
        # The cut runs between the pads (x = 0.18 m): each rank owns two of them.
        self.assertEqual(len(t["distributed"]["cuts_m"]), 1)
        self.assertAlmostEqual(t["distributed"]["cuts_m"][0], 0.18, delta=1e-12)
        ids, _ = read_particles(snapshot_files(two)[0])
        self.assertEqual(len(ids), s["particles"]["total"])

    def symmetric_scene(self):
        """The test scene with domain.symmetry: quarter (which sph-mpi refuses)."""
        path = os.path.join(self.tmp, "quarter.yaml")
        with open(SCENE) as f:
            text = f.read()
        marker = "  bed_size_m:"
        assert marker in text, "the test scene has a domain.bed_size_m line"
        line_end = text.index("\n", text.index(marker))
        with open(path, "w") as f:
            f.write(text[:line_end + 1] + "  symmetry: quarter\n" + text[line_end + 1:])
        return path

    def test_bad_input_ends_every_rank_with_status_2_and_one_message(self):
        existing = self.np2  # not empty: refused as an output directory
        cases = {
            "broken scene": ["run", os.path.join(SOURCE, "data", "scenes", "broken", "unknown-key.yaml"), "-o",
                             os.path.join(self.tmp, "bad1")],
            "missing file": ["run", os.path.join(self.tmp, "no-such.yaml"), "-o", os.path.join(self.tmp, "bad2")],
            "existing -o": ["run", SCENE, "-o", existing],
            "engine": ["run", SCENE, "-o", os.path.join(self.tmp, "bad3"), "--engine", "tpu"],
            "gpu": ["run", SCENE, "-o", os.path.join(self.tmp, "bad3"), "--engine", "gpu"],
            "cpu float32": ["run", SCENE, "-o", os.path.join(self.tmp, "bad3"), "--precision", "float32"],
            "precision": ["run", SCENE, "-o", os.path.join(self.tmp, "bad3"), "--precision", "float16"],
            "restart": ["run", "--restart", self.np2],
            "restart -o": ["run", "--restart", self.np2, "-o", os.path.join(self.tmp, "bad4")],
            "symmetry": ["run", self.symmetric_scene(), "-o", os.path.join(self.tmp, "bad4")],
        }
        expected = {"broken scene": "did you mean 'poisson_ratio'", "missing file": "no-such.yaml", "existing -o": "not empty",
                    "engine": "allowed: cpu, gpu", "gpu": "has no usable GPU", "restart": "the run has completed",
                    "cpu float32": "computes in float64 only", "precision": "float16",
                    "restart -o": "-o is not allowed", "symmetry": "allowed with sph-mpi: none"}
        if gpu_present():
            del cases["gpu"]  # a GPU machine runs sph-mpi --engine gpu instead (scripts/gpu-check.sh)
        for what, args in cases.items():
            with self.subTest(what):
                status_dir = tempfile.mkdtemp(dir=self.tmp)
                r = mpirun(2, *args, timeout=120, rank_status_dir=status_dir)
                self.assertNotEqual(r.returncode, 0)
                statuses = sorted(os.listdir(status_dir))
                self.assertEqual(statuses, ["rank.0", "rank.1"], "every rank ended")
                for name in statuses:
                    with open(os.path.join(status_dir, name)) as f:
                        self.assertEqual(f.read().strip(), "2", f"{name}: {r.stderr}")
                self.assertEqual(r.stderr.count(expected[what]), 1, r.stderr)
                for d in ("bad1", "bad2", "bad3", "bad4"):
                    self.assertFalse(os.path.exists(os.path.join(self.tmp, d)), "nothing written")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
