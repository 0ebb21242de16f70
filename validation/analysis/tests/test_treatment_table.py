"""validation/analysis/treatment_table.py on synthetic run directories."""

import io
import json
import os
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

from validation.analysis import treatment_table

HEADER = ("time_s,kinetic_bodies_j,plastic_dissipated_j,viscous_dissipated_j,elastic_j,"
          "energy_balance_error_j\n")


def make_run(folder, name, peak=1000.0, residual=-1.2, settled=False, parts=None):
    d = os.path.join(folder, name)
    os.makedirs(d)
    summary = {"stop_reason": "free_flight", "bodies": [{
        "name": "footpad", "peak_axial_force_n": peak, "peak_axial_force_time_s": 0.003,
        "peak_axial_force_average_0.5ms_n": peak - 5, "peak_axial_force_average_1ms_n": peak - 15,
        "max_penetration_depth_m": 0.0148, "max_penetration_depth_time_s": 0.0134,
        "final_velocity_z_m_s": 0.61}]}
    if parts is not None:
        summary["bodies"][0]["peak_axial_force_parts_n"] = parts
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(d, "timeseries.csv"), "w") as f:
        f.write("# time_s [s]: impact time\n" + HEADER)
        if settled:  # held body, the settling's own dissipation before the release
            f.write("-0.05,0,0,0,0.5,0\n-0.01,0,1.0,0.5,0.4,0.1\n")
            f.write("0,12,1.0,0.5,0.4,0.1\n")
        else:
            f.write("0,12,0,0,0,0\n")
        base = (1.0, 0.5, 0.4, 0.1) if settled else (0, 0, 0, 0)
        f.write(f"0.0365,0.28,{8.74 + base[0]},{0.74 + base[1]},{0.13 + base[2]},{residual + base[3]}\n")
    return d


class TreatmentTable(unittest.TestCase):
    def test_row_reads_summary_and_the_energy_fractions_of_ke0(self):
        with tempfile.TemporaryDirectory() as tmp:
            row = treatment_table.row_of(make_run(tmp, "case2--adami"))
        self.assertEqual(row["run"], "case2--adami")
        self.assertAlmostEqual(row["peak_force_time_ms"], 3.0)
        self.assertAlmostEqual(row["max_depth_mm"], 14.8)
        self.assertAlmostEqual(row["plastic_dissipated_fraction"], 8.74 / 12)
        self.assertAlmostEqual(row["energy_balance_error_fraction"], -0.1)
        self.assertAlmostEqual(row["end_time_ms"], 36.5)

    def test_the_peaks_split_by_term_is_a_share_of_the_peak_and_absent_in_older_runs(self):
        with tempfile.TemporaryDirectory() as tmp:
            parts = {"stress": 975.0, "viscosity": 30.0, "artificial_stress": -5.0, "repulsion": 0.0}
            new = treatment_table.row_of(make_run(tmp, "new", parts=parts))
            old = treatment_table.row_of(make_run(tmp, "old"))
            text = treatment_table.markdown([new, old])
        self.assertAlmostEqual(new["peak_viscosity_share"], 0.03)
        self.assertAlmostEqual(new["peak_artificial_stress_share"], -0.005)
        self.assertIsNone(old["peak_viscosity_share"])
        self.assertIn("+3.0% / -0.5% |", text)
        self.assertIn("| – / – |", text)

    def test_a_settled_run_counts_from_its_release(self):
        with tempfile.TemporaryDirectory() as tmp:
            row = treatment_table.row_of(make_run(tmp, "settled", settled=True))
        self.assertAlmostEqual(row["ke0_j"], 12.0)
        self.assertAlmostEqual(row["plastic_dissipated_fraction"], 8.74 / 12)
        self.assertAlmostEqual(row["energy_balance_error_fraction"], -0.1)

    def test_table_sorts_runs_and_skips_folders_without_a_summary(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run(tmp, "b", peak=900.0)
            make_run(tmp, "a", peak=1200.0)
            os.makedirs(os.path.join(tmp, "logs"))
            rows = treatment_table.table(tmp)
            text = treatment_table.markdown(rows)
        self.assertEqual([r["run"] for r in rows], ["a", "b"])
        self.assertIn("| `a` | 1200 |", text)
        self.assertIn("-10.0%", text)

    def test_a_folder_without_runs_or_a_broken_timeseries_exits_2_naming_the_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            err = io.StringIO()
            with redirect_stderr(err):
                self.assertEqual(treatment_table.main([tmp]), 2)
            self.assertIn("no run directory", err.getvalue())
            d = make_run(tmp, "x")
            with open(os.path.join(d, "timeseries.csv"), "w") as f:
                f.write(HEADER)
            err = io.StringIO()
            with redirect_stderr(err), redirect_stdout(io.StringIO()):
                self.assertEqual(treatment_table.main([tmp]), 2)
            self.assertIn("timeseries.csv: no data rows", err.getvalue())


if __name__ == "__main__":
    unittest.main()
