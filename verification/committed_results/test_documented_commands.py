"""The documented commands that work on committed results, run on temporary copies of them:
each must exit with its documented status and print no traceback. Run from the repository
root, as the READMEs write them, with the interpreter running this test.

Covered (README that documents it; outputs redirected into a temporary folder):
  - make_report.py validation/results/footpad-table3-coarse --out DIR
      (validation/results/footpad-table3-coarse/README.md): exit 0; the tables of the redrawn
      page equal the committed report's (they come from results.json alone); the figures that
      need the runs' time series are gaps, each with a warning on stderr
  - converge.py analyze data/studies/convergence-{spacing-paper,hdp,kernel,bed-size-paper}.yaml
      --output-root <copy of verification/convergence/results/convergence-paper-case2>
      (that folder's README.md): exit 0; results.json equal to the committed one but for the
      run directories' and scene files' recorded form (relative to another output root)
  - converge.py pareto (the same four, same README) with --results-dir DIR instead of
      benchmarks/results/<study>: exit 0; the bed-size study exit 1 (no extrapolated reference:
      benchmarks/results/README.md says so)
  - converge.py cheapest data/studies/convergence-spacing-paper.yaml --tolerance 0.05
      --quantity peak_axial_force_n --output-root <copy> (benchmarks/results/README.md): exit 0,
      names dp-2.82843mm as that README does
  - converge.py cheapest ... --tolerance 0.05 and pareto.py cheapest ... --quantity
      peak_axial_force_n (verification/convergence/README.md), with --output-root <copy>: that
      README's commands use the default output root runs/convergence-paper-case2, which is not
      committed; exit 1 (no run within 5 % on both quantities) and 0
  - converge.py plan (verification/convergence/README.md, commands table) for the four
      studies with --output-root <copy>: exit 0, every run complete
  - recheck.py <copy> --pareto benchmarks/results/convergence-{spacing-paper,hdp,kernel,
      bed-size-paper} (verification/convergence/README.md): exit 0
  - contact_onset.py <copy>/runs (verification/convergence/README.md and the results README):
      exit 0, its table equal to the committed analysis/contact-onset.md
  - run_study.py data/studies/smoke.yaml --dry-run (validation/study/README.md), with
      --output-root DIR: exit 0, nothing run
  - scripts/normalize-summary-paths.py --check on the committed run folders (read-only):
      exit 0 (their summary.json scene.file is relative to the run directory)
  - python3 -m validation.analysis.treatment_table validation/results/model-form-cpu-dp10/treatments
      (validation/MODEL-FORM.md §3, read-only): exit 0, and every row it prints is in that
      section's table, so the document's table is the committed runs'
  - python3 -m validation.study.bearing validation/results/bearing-cpu-dp10/runs/v0.05 ... v0.1
      ... v0.025-partial (validation/MODEL-FORM.md §1, read-only): exit 0, and the pressure at
      0.1 B and the Vesic and Terzaghi ratios MODEL-FORM quotes (131 kPa, 0.93, 1.23) are its own

Not covered, and why:
  - run_study.py STUDY.yaml without --dry-run, make_report.py STUDY.yaml (data/studies/README.md,
    validation/study/README.md, validation/report/README.md), and the footpad results README's
    `run_study.py ... --no-runs --no-analysis` and `make_report.py STUDY.yaml --no-analyze`:
    they run simulations, or need the runs' full outputs (time series, snapshots) under
    runs/<study>/, which are not committed
  - converge.py all|run|check (verification/convergence/README.md; check on convergence-ci.yaml
    is the slow ctest convergence_ci_ladder): simulations; the CI ladder's raw outputs are
    not committed
  - stability.py (verification/stability/README.md): every command runs sph; the committed
    results/ hold no raw outputs to recompute from
  - analyze_run.py RUN_DIR (validation/analysis/README.md), distributed/tools/merge_snapshots.py,
    verification/tools/check_snapshot_h5py.py: need snapshots, none committed
  - scripts/gpu-*.sh, scripts/main-job.sh, scripts/test.sh, sph, sph-mpi, the benchmarks:
    a GPU, a build or fresh simulations
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

from verification.common import REPO_ROOT as REPO, result_paths

CONVERGENCE = os.path.join("verification", "convergence", "results", "convergence-paper-case2")
FOOTPAD = os.path.join("validation", "results", "footpad-table3-coarse")
PAPER_STUDIES = ("spacing-paper", "hdp", "kernel", "bed-size-paper")
RUN_PATH_KEYS = ("run_dir", "scene_file")


def tool(*parts):
    return os.path.join(REPO, *parts)


class DocumentedCommands(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="committed-results-")
        cls.convergence = os.path.join(cls.tmp, "convergence-paper-case2")
        shutil.copytree(os.path.join(REPO, CONVERGENCE), cls.convergence)
        cls.footpad = os.path.join(cls.tmp, "footpad-table3-coarse")
        shutil.copytree(os.path.join(REPO, FOOTPAD), cls.footpad)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_command(self, args, status=0):
        """Runs a documented command from the repository root; checks its exit status and
        that it printed no traceback; returns the finished process."""
        p = subprocess.run([sys.executable, "-B"] + list(args), cwd=REPO, capture_output=True,
                           text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))
        shown = " ".join(os.path.relpath(a, REPO) if os.path.isabs(a) else a for a in args)
        self.assertEqual(p.returncode, status, f"{shown}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
        self.assertNotIn("Traceback", p.stdout + p.stderr, shown)
        return p

    def converge(self, command, study, *options, status=0):
        return self.run_command([tool("verification", "convergence", "converge.py"), command,
                                 os.path.join("data", "studies", f"convergence-{study}.yaml"),
                                 "--output-root", self.convergence, *options], status)

    # ------------------------------------------------------------------- the footpad study
    def test_footpad_report_from_committed_files(self):
        out = os.path.join(self.tmp, "footpad-report")
        p = self.run_command([tool("validation", "report", "make_report.py"), self.footpad,
                              "--out", out])
        with open(os.path.join(out, "figures.json"), encoding="utf-8") as f:
            figures = json.load(f)
        gaps = sorted(k for k, v in figures.items() if v["gap"])
        warned = sorted(re.findall(r"^make_report\.py: warning: gap: ([^:]+): ", p.stderr,
                                   re.M))
        self.assertTrue(gaps)          # the committed folder has no time series
        self.assertTrue(set(gaps) <= set(warned), (gaps, warned))
        self.assertIn("hemisphere_hemisphere-drop", gaps)
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            redrawn = f.read()
        with open(os.path.join(REPO, FOOTPAD, "report", "report.html"), encoding="utf-8") as f:
            committed = f.read()
        for table in ("cases", "case-table", "theory-apollo", "theory-fitted", "brackets",
                      "fit", "stages", "energy-partition", "craters", "health", "provenance"):
            pattern = rf'<table id="{table}">.*?</table>'
            self.assertEqual(re.search(pattern, redrawn, re.S).group(0),
                             re.search(pattern, committed, re.S).group(0), table)

    def test_study_dry_run(self):
        out = os.path.join(self.tmp, "smoke-dry-run")
        self.run_command([tool("validation", "study", "run_study.py"),
                          os.path.join("data", "studies", "smoke.yaml"), "--dry-run",
                          "--output-root", out])
        self.assertFalse(os.path.exists(os.path.join(out, "study", "results.json")))

    # ---------------------------------------------------------------- the convergence studies
    def test_converge_analyze_reproduces_the_committed_results(self):
        for study in PAPER_STUDIES:
            with self.subTest(study=study):
                self.converge("analyze", study)
                name = f"convergence-{study}"
                regenerated = self.analysis(self.convergence, ".", name)
                committed = self.analysis(os.path.join(REPO, CONVERGENCE), CONVERGENCE, name)
                self.assertEqual(regenerated, committed)

    def analysis(self, output_root, recorded_root, name):
        """results.json of a study, its run paths relative to its output root."""
        with open(os.path.join(output_root, "analysis", name, "results.json")) as f:
            doc = json.load(f)
        for row in doc["runs"].values():
            for key in RUN_PATH_KEYS:
                path = result_paths.resolved(row[key], recorded_root, output_root)
                row[key] = os.path.relpath(path, output_root)
        return doc

    def test_converge_pareto(self):
        for study in PAPER_STUDIES:
            with self.subTest(study=study):
                # the bed-size study has no extrapolated reference: no front, exit 1
                self.converge("pareto", study, "--results-dir",
                              os.path.join(self.tmp, "pareto", study),
                              status=1 if study == "bed-size-paper" else 0)

    def test_converge_cheapest(self):
        p = self.converge("cheapest", "spacing-paper", "--tolerance", "0.05", "--quantity",
                          "peak_axial_force_n")
        self.assertIn("cheapest run with error <= 0.05: dp-2.82843mm", p.stdout)
        p = self.converge("cheapest", "spacing-paper", "--tolerance", "0.05", status=1)
        self.assertIn("no run meets the tolerance", p.stdout)
        self.run_command([tool("verification", "convergence", "pareto.py"), "cheapest",
                          os.path.join("data", "studies", "convergence-spacing-paper.yaml"),
                          "--tolerance", "0.05", "--quantity", "peak_axial_force_n",
                          "--output-root", self.convergence])

    def test_converge_plan(self):
        for study in PAPER_STUDIES:
            with self.subTest(study=study):
                p = self.converge("plan", study)
                runs = [ln.split() for ln in p.stdout.splitlines()[1:] if ln.strip()]
                self.assertTrue(runs)
                self.assertEqual({r[1] for r in runs}, {"complete"}, p.stdout)

    def test_recheck(self):
        pareto = []
        for study in PAPER_STUDIES:
            pareto += ["--pareto", os.path.join("benchmarks", "results", f"convergence-{study}")]
        p = self.run_command([tool("verification", "convergence", "recheck.py"),
                              self.convergence] + pareto)
        self.assertIn(", 0 differ", p.stdout)

    def test_contact_onset(self):
        p = self.run_command([tool("verification", "convergence", "contact_onset.py"),
                              os.path.join(self.convergence, "runs")])
        with open(os.path.join(REPO, CONVERGENCE, "analysis", "contact-onset.md")) as f:
            self.assertEqual(p.stdout, f.read())

    # ------------------------------------------------------------ the model-form study (issue 17)
    def test_treatment_table_is_the_documents_table(self):
        p = self.run_command(["-m", "validation.analysis.treatment_table",
                              os.path.join("validation", "results", "model-form-cpu-dp10", "treatments")])
        with open(os.path.join(REPO, "validation", "MODEL-FORM.md"), encoding="utf-8") as f:
            document = f.read()
        rows = [line for line in p.stdout.splitlines() if line.startswith("| `")]
        self.assertGreaterEqual(len(rows), 21)  # seven cases under three treatments at least
        for row in rows:
            self.assertIn(row, document)

    def test_bearing_from_committed_outputs(self):
        runs = os.path.join("validation", "results", "bearing-cpu-dp10", "runs")
        p = self.run_command(["-m", "validation.study.bearing", os.path.join(runs, "v0.05"),
                              os.path.join(runs, "v0.1"), os.path.join(runs, "v0.025-partial")])
        first = p.stdout.split("### ")[1]  # the 0.05 m/s plate
        self.assertIn("bearing-quasistatic-dp10-v0.05", first)
        def number(pattern):
            m = re.search(pattern, first)
            self.assertIsNotNone(m, pattern)
            return float(m.group(1))

        self.assertEqual(round(number(r"measured p at s = 0\.1 B [^|]*\| ([0-9.]+) \|")), 131)
        self.assertEqual(round(number(r"\| Vesic, embedded D = [0-9.]+ mm \| [0-9.]+ \| ([0-9.]+)"), 2), 0.93)
        self.assertEqual(round(number(r"\| Terzaghi, embedded D = [0-9.]+ mm \| [0-9.]+ \| ([0-9.]+)"), 2), 1.23)
        with open(os.path.join(REPO, "validation", "MODEL-FORM.md"), encoding="utf-8") as f:
            document = f.read()
        for quoted in ("131 kPa", "0.93", "1.23"):
            self.assertIn(quoted, document)

    def test_committed_summaries_name_their_scene_relative_to_the_run(self):
        # on the committed folders themselves (--check changes nothing): the relative paths
        # name scenes of this tree, which a copy elsewhere would not reach
        self.run_command([tool("scripts", "normalize-summary-paths.py"), "--check",
                          os.path.join(CONVERGENCE, "runs"), os.path.join(FOOTPAD, "runs")])


if __name__ == "__main__":
    unittest.main()
