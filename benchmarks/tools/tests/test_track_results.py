"""Tests of benchmarks/tools/track_results.py: the parsing of Google Benchmark JSON shapes
(synthetic files in a temporary folder), the 5 % flag (same card model only, a change of
exactly 5 % not flagged), the command's exit statuses, and a run on the committed results
(benchmarks/results/) that finds the known paper-size numbers of run 8 (H100) and run 9
(H200) and checks that the committed table benchmarks/results/tracking/tracking.md is the one
the documented command writes.

  python3 -m unittest -v benchmarks.tools.tests.test_track_results   (from the repository root)
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from benchmarks.tools import track_results as tr

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TOOL = os.path.join(REPO, "benchmarks", "tools", "track_results.py")
H100 = "NVIDIA H100 80GB HBM3, compute capability 9.0, 132 SMs, 79.1787 GiB"
H200 = "NVIDIA H200, compute capability 9.0, 132 SMs, 139.801 GiB"


def row(name, real_time, label, family=0, instance=0, unit="ms", **counters):
    """One Google Benchmark iteration row as the project's binaries write it."""
    out = {"name": name, "family_index": family, "per_family_instance_index": instance,
           "run_name": name, "run_type": "iteration", "repetitions": 1, "repetition_index": 0,
           "threads": 1, "iterations": 25, "real_time": real_time, "cpu_time": real_time,
           "time_unit": unit, "label": label}
    out.update(counters)
    return out


def gpu_label(gpu, precision="float32", commit="abc1234", what="h/dp=1.7 passA=thread"):
    return f"{gpu} | {precision} {what} commit {commit}"


def document(rows, executable="./build-gpu/benchmarks/bench_gpu_engine", **context):
    ctx = {"date": "2026-12-13T10:00:00+00:00", "host_name": "vm", "executable": executable,
           "num_cpus": 16, "library_build_type": "release"}
    ctx.update(context)
    return {"context": ctx, "benchmarks": rows}


def paper(strategy, ms, gpu=H100, commit="abc1234", rate=None):
    n = 17023396.0
    return row(f"BM_GpuStepFootpadPaperSize/strategy:{strategy}/iterations:25/real_time", ms,
               gpu_label(gpu, commit=commit), particles=n,
               particle_steps_per_s=rate if rate is not None else n / (ms * 1e-3),
               device_bytes_per_particle=160.2)


class Folder(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="track-results-")
        self.out = os.path.join(self.dir, "out")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, value, raw=False):
        path = os.path.join(self.dir, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(value if raw else json.dumps(value, indent=1))
        return path

    def collect(self, threshold=0.05):
        data = tr.collect(self.dir)
        flagged = tr.compute_changes(data["records"], threshold)
        return data, flagged

    def find(self, data, benchmark, run=None, device=None):
        found = [r for r in data["records"] if r["benchmark"] == benchmark
                 and (run is None or r["run"] == run) and (device is None or device in r["device"])]
        self.assertEqual(len(found), 1, [(r["benchmark"], r["run"], r["device"]) for r in found])
        return found[0]


class FileNames(unittest.TestCase):
    def test_names(self):
        i = tr.parse_file_name("2026-12-13-gpu-h100-run8.json")
        self.assertEqual((i["date"], i["kind"], i["machine"], i["run"], i["tag"]),
                         ("2026-12-13", "gpu", "h100", 8, None))
        i = tr.parse_file_name("2026-12-13-gpu-h200-run4-strategies.json")
        self.assertEqual((i["machine"], i["run"], i["tag"]), ("h200", 4, "strategies"))
        i = tr.parse_file_name("2026-12-13-cpu-reference-epyc-2core.json")
        self.assertEqual((i["kind"], i["machine"], i["run"]), ("cpu", "epyc-2core", None))
        i = tr.parse_file_name("2027-01-02-gpu-h100-run11-kernels.json")
        self.assertEqual((i["run"], i["tag"]), (11, "kernels"))
        i = tr.parse_file_name("results.json")
        self.assertEqual((i["date"], i["kind"], i["run"]), (None, None, None))

    def test_normalized_names(self):
        self.assertEqual(tr.normalized_name("BM_GpuStepFootpadPaperSize/strategy:3/iterations:25/real_time"),
                         "BM_GpuStepFootpadPaperSize/strategy:3")
        self.assertEqual(tr.normalized_name("BM_CpuEngineStep/50/min_time:5.000"), "BM_CpuEngineStep/50")
        self.assertEqual(tr.normalized_name("BM_GpuStressUpdate/iterations:50/manual_time"), "BM_GpuStressUpdate")
        self.assertEqual(tr.normalized_name("BM_X/min_time:5.000/real_time"), "BM_X")

    def test_labels(self):
        label = tr.parse_label(gpu_label(H100, "float64", "e4c3845bda30"))
        self.assertEqual((label["device"], label["precision"], label["commit"]),
                         ("NVIDIA H100 80GB HBM3", "float64", "e4c3845bda30"))
        label = tr.parse_label("float64 h/dp=1.7 commit 9d6073cd86bd")   # bench_cpu_engine
        self.assertEqual((label["device"], label["precision"], label["commit"]),
                         (None, "float64", "9d6073cd86bd"))
        label = tr.parse_label(gpu_label(H100, commit="unknown"))
        self.assertIsNone(label["commit"])
        self.assertIsNone(tr.parse_label("none | float32 commit abc1234")["device"])


class Shapes(Folder):
    def test_one_binary_units_and_counters(self):
        self.write("2026-12-13-gpu-h100-run1.json", document([
            paper(3, 80.0),
            row("BM_GpuStepFootpadSmall/32/min_time:2.000/real_time", 966000.0, gpu_label(H100),
                family=1, unit="ns", particles=89424.0, particle_steps_per_s=9.2e7,
                device_bytes_per_particle=187.6)]))
        data, _ = self.collect()
        self.assertEqual(len(data["files"]), 1)
        self.assertEqual(data["files"][0]["shape"], ["one binary (bench_gpu_engine)"])
        small = self.find(data, "BM_GpuStepFootpadSmall/32")
        self.assertAlmostEqual(small["time_ms"], 0.966)
        self.assertEqual((small["rate_counter"], small["rate"]), ("particle_steps_per_s", 9.2e7))
        self.assertEqual((small["bytes_counter"], small["bytes"]), ("device_bytes_per_particle", 187.6))
        self.assertEqual((small["device"], small["device_source"]), ("NVIDIA H100 80GB HBM3", "label"))
        self.assertEqual((small["commit"], small["precision"]), ("abc1234", "float32"))

    def merged_rows(self):
        return [paper(3, 80.0),
                row("BM_GpuStressUpdate/iterations:50/manual_time", 1.54, gpu_label(H100, what="dp"),
                    family=0, particles=16777216.0, updates_per_s=1.09e10),
                row("BM_GpuBodyReduction/iterations:50/manual_time", 0.6, gpu_label(H100, what="r"),
                    family=1, particles=16777216.0, particles_per_s=2.8e10)]

    def test_merged_with_executables(self):
        self.write("2026-12-13-gpu-h100-run8.json", document(
            self.merged_rows(), executables=["bench_gpu_engine", "bench_gpu_kernels"]))
        data, _ = self.collect()
        self.assertIn("context 'executables'", data["files"][0]["shape"][0])
        self.assertEqual(self.find(data, "BM_GpuStressUpdate")["binary"], "bench_gpu_kernels")
        self.assertEqual(self.find(data, "BM_GpuStressUpdate")["rate_counter"], "updates_per_s")
        self.assertEqual(self.find(data, "BM_GpuBodyReduction")["rate_counter"], "particles_per_s")
        self.assertEqual(self.find(data, "BM_GpuStepFootpadPaperSize/strategy:3")["binary"], "bench_gpu_engine")

    def test_merged_with_nested_context(self):
        self.write("2026-12-13-gpu-h200-run6.json", document(
            self.merged_rows(), kernels_context={"executable": "./build-gpu/benchmarks/bench_gpu_kernels",
                                                 "precision": "float64"}))
        data, _ = self.collect()
        self.assertIn("nested 'kernels_context'", data["files"][0]["shape"][0])
        stress = self.find(data, "BM_GpuStressUpdate")
        self.assertEqual(stress["binary"], "bench_gpu_kernels")
        # a context key comes before the label
        self.assertEqual((stress["precision"], stress["precision_source"]), ("float64", "context 'precision'"))
        self.assertEqual(self.find(data, "BM_GpuStepFootpadPaperSize/strategy:3")["precision"], "float32")

    def test_merged_without_note(self):
        self.write("2026-12-13-gpu-h100-run7.json", document(self.merged_rows()))
        data, _ = self.collect()
        self.assertIn("without a note", data["files"][0]["shape"][0])
        self.assertEqual(self.find(data, "BM_GpuBodyReduction")["binary"], "binary 2")
        self.assertEqual(len(data["records"]), 3)

    def test_merged_engine_of_one_benchmark(self):
        # a filtered engine run (one benchmark, place (0, 0)) and the kernels' first (0, 0)
        self.write("2026-12-13-gpu-h100-run7.json", document([paper(3, 80.0)] + self.merged_rows()[1:]))
        data, _ = self.collect()
        self.assertEqual([r["binary"] for r in data["records"]], ["bench_gpu_engine", "binary 2", "binary 2"])

    def test_several_documents(self):
        engine = document([paper(3, 80.0)])
        kernels = document([row("BM_GpuStressUpdate/iterations:50/manual_time", 1.54, gpu_label(H100),
                                updates_per_s=1.09e10)],
                           executable="./build-gpu/benchmarks/bench_gpu_kernels")
        self.write("2026-12-13-gpu-h100-run1.json", json.dumps(engine) + "\n" + json.dumps(kernels), raw=True)
        self.write("2026-12-13-gpu-h100-run2.json", [engine, kernels])
        self.write("2026-12-13-gpu-h100-run3.json", {"bench_gpu_engine": engine, "bench_gpu_kernels": kernels})
        data, _ = self.collect()
        shapes = {f["run"]: f["shape"] for f in data["files"]}
        self.assertIn("2 JSON documents one after the other", shapes["run 1"])
        self.assertIn("2 documents in one JSON list", shapes["run 2"])
        self.assertIn("2 documents in one JSON object", shapes["run 3"])
        for run in ("run 1", "run 2", "run 3"):
            self.assertEqual(self.find(data, "BM_GpuStressUpdate", run)["binary"], "bench_gpu_kernels")

    def test_repetitions_with_aggregates(self):
        label = "float64 h/dp=1.7 commit 9d6073cd86bd"
        name = "BM_CpuEngineStep/50/min_time:5.000"
        rows = []
        for i, t in enumerate((330.0, 340.0, 332.0)):
            r = row(name, t, label, iterations=15, particle_steps_per_s=1e5 / t * 1e3)
            r.update(repetitions=3, repetition_index=i)
            rows.append(r)
        for agg, t in (("mean", 334.0), ("median", 332.0), ("stddev", 5.3), ("cv", 0.0159)):
            r = row(name + "_" + agg, t, label, particle_steps_per_s=3.0e5)
            r.update(run_name=name, run_type="aggregate", aggregate_name=agg, repetitions=3)
            del r["repetition_index"]
            rows.append(r)
        self.write("2026-12-13-cpu-reference-epyc-2core.json",
                   document(rows, executable="./build/benchmarks/bench_cpu_engine", num_cpus=2))
        data, _ = self.collect()
        cpu = self.find(data, "BM_CpuEngineStep/50")
        self.assertEqual(cpu["time_ms"], 332.0)
        self.assertEqual(cpu["statistic"], "median of 3 repetitions")
        self.assertAlmostEqual(cpu["cv"], 0.0159)
        self.assertEqual((cpu["device"], cpu["device_source"]), ("CPU epyc-2core", "file name"))
        self.assertIn("repetitions with aggregates (median used)", data["files"][0]["shape"])

    def test_error_rows_and_non_benchmark_files(self):
        bad = paper(1, 1.0)
        bad.update(error_occurred=True, error_message="no usable GPU: no CUDA device")
        self.write("2026-12-13-gpu-h100-run1.json", document([paper(3, 80.0), bad]))
        self.write("2026-12-13-gpu-h100-run2.json", document([bad]))
        self.write("convergence-ci/provenance.json", {"runs_root": "x", "commits": ["abc"]})
        self.write("broken.json", "{not json", raw=True)
        self.write("tracking/old.json", document([paper(3, 1.0)]))   # the tool's own folder
        data, _ = self.collect()
        self.assertEqual([r["benchmark"] for r in data["records"]], ["BM_GpuStepFootpadPaperSize/strategy:3"])
        self.assertTrue(any("strategy:1" in n and "no usable GPU" in n for n in data["notes"]), data["notes"])
        skipped = "\n".join(data["skipped"])
        self.assertIn("`convergence-ci/provenance.json`: not benchmark output", skipped)
        self.assertIn("`broken.json`: unreadable: not JSON", skipped)
        self.assertIn("`2026-12-13-gpu-h100-run2.json`: Google Benchmark output without a usable", skipped)
        self.assertNotIn("tracking", skipped)

    def test_fallbacks_to_file_name_and_readme(self):
        # an older label: no GPU part, commit unknown
        self.write("2026-12-13-gpu-h100-run1.json",
                   document([row("BM_GpuStepFootpadSmall/32/real_time", 1.2, "float32 commit unknown")]))
        self.write("2026-12-13-gpu-h100-run2.json", document([row(
            "BM_GpuStepFootpadSmall/32/real_time", 1.0, gpu_label(H100, commit="bbbbbbb"))]))
        self.write("2026-12-13-gpu-a6000-run3.json",
                   document([row("BM_GpuStepFootpadSmall/32/real_time", 2.0, "float32 commit unknown")]))
        self.write("README.md", "# Results\n\n## Run 2\n`2026-12-13-gpu-h100-run2.json`; commit bbbbbbb.\n\n"
                   "## Run 1\n`2026-12-13-gpu-h100-run1.json`; `SPH_COMMIT=1234abcd bash x`.\n", raw=True)
        data, flagged = self.collect()
        first = self.find(data, "BM_GpuStepFootpadSmall/32", "run 1")
        self.assertEqual((first["device"], first["device_source"]),
                         ("NVIDIA H100 80GB HBM3", "file name, matched to the labels"))
        self.assertEqual((first["commit"], first["commit_source"]), ("1234abcd", "results README"))
        other = self.find(data, "BM_GpuStepFootpadSmall/32", "run 3")
        self.assertEqual((other["device"], other["device_source"]), ("A6000", "file name"))
        self.assertEqual((other["commit"], other["commit_source"]), ("unknown", "none"))
        # run 1 (named by the file) and run 2 (the label) are one card: compared, -16.7 %
        self.assertEqual([(r["run"], r["flags"]) for r in flagged], [("run 2", ["time"])])
        md = tr.render_markdown(data, flagged, 0.05, "results")
        self.assertIn("commit 1234abcd from the results README", md)
        self.assertIn("device A6000 from the file name", md)


class Flags(Folder):
    def runs(self, *runs, rate=True):
        """runs: (run number, card, time ms[, precision]) each -> one file a run; the rate
        counter particle_steps_per_s = 1e5 particles / time unless rate is False."""
        for number, gpu, ms, *precision in runs:
            counters = {"particle_steps_per_s": 1e5 / (ms * 1e-3)} if rate else {}
            rows = [row("BM_GpuStepFootpadSmall/32/min_time:2.000/real_time", ms,
                        gpu_label(gpu, precision[0] if precision else "float32", commit=f"c{number:06d}"),
                        particles=1e5, **counters)]
            card = "h100" if gpu == H100 else "h200"
            self.write(f"2026-12-13-gpu-{card}-run{number}.json", document(rows))

    def test_threshold_boundary(self):
        self.assertFalse(tr.above_threshold(0.05, 0.05))
        self.assertFalse(tr.above_threshold(-0.05, 0.05))
        self.assertFalse(tr.above_threshold(tr.relative_change(100.0, 105.0), 0.05))
        self.assertFalse(tr.above_threshold(tr.relative_change(80.0, 84.0), 0.05))
        self.assertFalse(tr.above_threshold(tr.relative_change(1.1, 1.155), 0.05))
        self.assertFalse(tr.above_threshold(tr.relative_change(100.0, 95.0), 0.05))
        self.assertTrue(tr.above_threshold(tr.relative_change(100.0, 105.01), 0.05))
        self.assertTrue(tr.above_threshold(tr.relative_change(100.0, 94.99), 0.05))
        self.assertFalse(tr.above_threshold(None, 0.05))

    def test_exactly_five_percent_not_flagged(self):
        # time only: +5 % exactly, -5 % exactly (105 -> 99.75): not above; then +5.05 %
        self.runs((1, H100, 100.0), (2, H100, 105.0), (3, H100, 99.75), (4, H100, 104.79), rate=False)
        data, flagged = self.collect()
        changes = [round(r["change_time"], 6) for r in data["records"] if r["change_time"] is not None]
        self.assertEqual(changes, [0.05, -0.05, round(104.79 / 99.75 - 1, 6)])
        self.assertEqual([r["run"] for r in flagged], ["run 4"])
        self.assertEqual(flagged[0]["flags"], ["time"])
        self.assertEqual(tr.direction(flagged[0]), "slower")

    def test_exactly_five_percent_of_the_rate_not_flagged(self):
        # time +5 % exactly: the rate -4.76 %; time -4.76 % (105 -> 100): the rate +5 % exactly
        self.runs((1, H100, 100.0), (2, H100, 105.0), (3, H100, 100.0))
        data, flagged = self.collect()
        self.assertEqual([round(r["change_rate"], 6) for r in data["records"] if r["change_rate"] is not None],
                         [round(100 / 105 - 1, 6), 0.05])
        self.assertEqual(flagged, [])
        # the same numbers flagged under a threshold just below
        data, flagged = self.collect(threshold=0.0499)
        self.assertEqual([(r["run"], r["flags"]) for r in flagged], [("run 2", ["time"]), ("run 3", ["rate"])])

    def test_rate_alone_can_be_flagged(self):
        # time -4.9 % is not above 5 %; the rate, +5.15 %, is
        self.runs((1, H100, 100.0), (2, H100, 95.1))
        data, flagged = self.collect()
        self.assertEqual([(r["run"], r["flags"]) for r in flagged], [("run 2", ["rate"])])
        self.assertEqual(tr.direction(flagged[0]), "faster")

    def test_same_card_only(self):
        # H100 100 ms, H200 60 ms between, H100 104 ms (+4 % against the H100, not against
        # the H200), H200 66 ms (+10 % against the H200 of run 2), H100 110 ms (+5.8 %)
        self.runs((1, H100, 100.0), (2, H200, 60.0), (3, H100, 104.0), (4, H200, 66.0), (5, H100, 110.0))
        data, flagged = self.collect()
        by_run = {r["run"]: r for r in data["records"]}
        self.assertIsNone(by_run["run 2"]["previous"])
        self.assertEqual(by_run["run 3"]["previous"]["run"], "run 1")
        self.assertAlmostEqual(by_run["run 3"]["change_time"], 0.04)
        self.assertEqual(by_run["run 4"]["previous"]["run"], "run 2")
        self.assertEqual([r["run"] for r in flagged], ["run 4", "run 5"])
        self.assertTrue(all(r["previous"]["device"] == r["device"] for r in flagged))
        md = tr.render_markdown(data, flagged, 0.05, "results")
        self.assertIn("## Changes above 5 % (2)", md)
        self.assertIn("first on this card", md)

    def test_precision_is_its_own_series(self):
        self.runs((1, H100, 1.0, "float32"), (2, H100, 2.0, "float64"))
        data, flagged = self.collect()
        self.assertEqual(flagged, [])
        self.assertTrue(all(r["previous"] is None for r in data["records"]))

    def test_run_order_is_date_then_run_number(self):
        self.runs((10, H100, 100.0), (9, H100, 200.0))
        self.write("2026-12-12-gpu-h100-run11.json", document([row(
            "BM_GpuStepFootpadSmall/32/real_time", 300.0, gpu_label(H100))]))
        data, _ = self.collect()
        self.assertEqual([f["run"] for f in data["files"]], ["run 11", "run 9", "run 10"])
        self.assertEqual(self.find(data, "BM_GpuStepFootpadSmall/32", "run 10")["previous"]["run"], "run 9")

    def test_files_of_one_run(self):
        self.write("2026-12-13-gpu-h100-run11.json", document([paper(3, 80.0)]))
        self.write("2026-12-13-gpu-h100-run11-kernels.json", document([row(
            "BM_GpuStressUpdate/iterations:50/manual_time", 1.5, gpu_label(H100), updates_per_s=1e10)]))
        data, _ = self.collect()
        self.assertEqual(len({f["run_index"] for f in data["files"]}), 1)

    def test_exit_status(self):
        self.runs((1, H100, 100.0), (2, H100, 120.0), (3, H200, 50.0), (4, H100, 121.0))
        common = [TOOL, "--results", self.dir, "--out", self.out, "--quiet", "--no-plot"]
        run = lambda *extra: subprocess.run([sys.executable, "-B"] + common + list(extra),
                                            capture_output=True, text=True, timeout=120)
        p = run()
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("1 changes above 5 %", p.stdout)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "tracking.md")))
        self.assertTrue(os.path.isfile(os.path.join(self.out, "tracking.csv")))
        self.assertEqual(run("--fail-on-change").returncode, 1)
        # the flagged change is run 1 -> 2; the newest H100 run (4) is +0.8 %
        self.assertEqual(run("--fail-on-change=latest").returncode, 0)
        self.assertEqual(run("--fail-on-change", "--threshold", "0.25").returncode, 0)
        self.assertEqual(run("--threshold", "5").returncode, 2)
        empty = os.path.join(self.dir, "empty")
        os.makedirs(empty)
        p = subprocess.run([sys.executable, "-B", TOOL, "--results", empty, "--out", self.out],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 2)
        self.assertNotIn("Traceback", p.stdout + p.stderr)


class CommittedResults(unittest.TestCase):
    """The documented command on the committed results, its output in a temporary folder."""

    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="track-results-committed-")
        cls.process = subprocess.run(
            [sys.executable, "-B", TOOL, "--results", os.path.join("benchmarks", "results"),
             "--out", cls.out], cwd=REPO, capture_output=True, text=True, timeout=300,
            env=dict(os.environ, MPLBACKEND="Agg"))
        with open(os.path.join(cls.out, "tracking.csv"), encoding="utf-8") as f:
            cls.rows = list(csv.DictReader(f))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.out, ignore_errors=True)

    def one(self, benchmark, file_name):
        found = [r for r in self.rows if r["benchmark"] == benchmark and r["file"] == file_name]
        self.assertEqual(len(found), 1, (benchmark, file_name))
        return found[0]

    def test_exit_status_and_outputs(self):
        self.assertEqual(self.process.returncode, 0, self.process.stderr[-3000:])
        self.assertNotIn("Traceback", self.process.stdout + self.process.stderr)
        self.assertIn("# Benchmark results over runs", self.process.stdout)   # printed too
        self.assertGreater(os.path.getsize(os.path.join(self.out, "tracking.png")), 10000)

    def test_paper_size_runs_8_and_9(self):
        h100 = self.one("BM_GpuStepFootpadPaperSize/strategy:3", "2026-12-13-gpu-h100-run8.json")
        self.assertEqual((h100["run"], h100["device"], h100["precision"], h100["commit"]),
                         ("run 8", "NVIDIA H100 80GB HBM3", "float32", "e4c3845bda30"))
        self.assertAlmostEqual(float(h100["time_ms"]), 80.2, delta=0.05)
        self.assertAlmostEqual(float(h100["rate"]) / 1e8, 2.12, delta=0.01)
        h200 = self.one("BM_GpuStepFootpadPaperSize/strategy:3", "2026-12-13-gpu-h200-run9.json")
        self.assertEqual((h200["run"], h200["device"], h200["commit"]), ("run 9", "NVIDIA H200", "33b61ca"))
        self.assertAlmostEqual(float(h200["time_ms"]), 79.7, delta=0.05)
        self.assertAlmostEqual(float(h200["rate"]) / 1e8, 2.14, delta=0.01)
        # run 9 is compared with run 6 (the H200 before it), not with run 8 (an H100)
        self.assertAlmostEqual(float(h200["change_time"]), 79.683 / 79.553 - 1, delta=1e-4)
        self.assertEqual(h200["flagged"], "")

    def test_every_result_file_read_and_provenance_skipped(self):
        files = {r["file"] for r in self.rows}
        committed = {n for n in os.listdir(os.path.join(REPO, "benchmarks", "results")) if n.endswith(".json")}
        self.assertEqual(files, committed)
        with open(os.path.join(self.out, "tracking.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("`convergence-ci/provenance.json`: not benchmark output", md)
        self.assertIn("commit 9d6073cd86bd from the results README", md)    # run 1: 'commit unknown'
        cpu = self.one("BM_CpuEngineStep/50", "2026-12-13-cpu-reference-epyc-2core.json")
        self.assertEqual((cpu["device"], cpu["statistic"]), ("CPU epyc-2core", "median of 3 repetitions"))
        self.assertAlmostEqual(float(cpu["rate"]), 3.0e5, delta=0.01e5)

    def test_committed_table_is_current(self):
        committed = os.path.join(REPO, "benchmarks", "results", "tracking", "tracking.md")
        with open(committed, encoding="utf-8") as f, \
                open(os.path.join(self.out, "tracking.md"), encoding="utf-8") as g:
            self.assertEqual(f.read(), g.read(),
                             "benchmarks/results/tracking/ is stale: regenerate it with "
                             "/usr/bin/python3 benchmarks/tools/track_results.py")


if __name__ == "__main__":
    unittest.main()
