"""timeseries.py: the docs/OUTPUTS.md timeseries.csv layout read back column by column, the
per-body short names, units and descriptions from the # header, and every refusal naming the
file (and line)."""
import os
import tempfile
import unittest

import numpy as np

from . import synthetic
from validation.study import timeseries as T

REAL_HEAD = """# time_s [s]: impact time (0 at release of the bodies; negative during settling)
# footpad_axial_force_n [N]: footpad: vertical force of the soil on the body, Eqs. (30)-(31)
# footpad_penetration_depth_m [m]: footpad: depth of the lowest point below the undisturbed bed surface
time_s,footpad_axial_force_n,footpad_penetration_depth_m
0,44.168664533860337,-0.0020000000000000018
4.1968332144710141e-05,144.89543576842766,-0.0018321439640691939
"""


class Parse(unittest.TestCase):
    def test_header_units_and_values(self):
        ts = T.parse(REAL_HEAD.splitlines(True), "x.csv")
        self.assertEqual(len(ts), 2)
        self.assertEqual(ts.units["footpad_axial_force_n"], "N")
        self.assertEqual(ts.units["time_s"], "s")
        self.assertIn("Eqs. (30)-(31)", ts.descriptions["footpad_axial_force_n"])
        self.assertEqual(ts.columns["footpad_axial_force_n"][1], 144.89543576842766)
        self.assertEqual(ts.columns["footpad_penetration_depth_m"][0], -0.0020000000000000018)
        self.assertEqual(ts.bodies(), ["footpad"])

    def test_full_layout_body_short_names(self):
        osc = synthetic.Oscillator()
        cols, _ = synthetic.oscillator_columns(osc, t_end=0.002, body="pad")
        ts = T.parse(synthetic.timeseries_text(cols, body="pad").splitlines(True))
        b = ts.body("pad")
        np.testing.assert_array_equal(b["time"], cols["time_s"])
        np.testing.assert_array_equal(b["depth"], cols["pad_penetration_depth_m"])
        np.testing.assert_array_equal(b["velocity_z"], cols["pad_velocity_z_m_s"])
        np.testing.assert_array_equal(b["axial_force"], cols["pad_axial_force_n"])
        np.testing.assert_array_equal(b["displacement"], cols["pad_displacement_from_start_m"])
        self.assertEqual(ts.units["pad_velocity_z_m_s"], "m/s")
        self.assertIn("energy_balance_error_j", ts.energy())
        with self.assertRaisesRegex(T.TimeSeriesError, "no column 'other_com_z_m'.*bodies in "
                                    "the file: pad"):
            ts.body("other")

    def test_refusals_name_file_and_line(self):
        bad_row = REAL_HEAD + "1.0,2.0\n"
        with self.assertRaisesRegex(T.TimeSeriesError, r"^f\.csv: line 7: 2 fields, the header "
                                    r"\(line 4\) names 3 columns"):
            T.parse(bad_row.splitlines(True), "f.csv")
        with self.assertRaisesRegex(T.TimeSeriesError, r"f\.csv: line 7: not a number"):
            T.parse((REAL_HEAD + "1.0,abc,3\n").splitlines(True), "f.csv")
        with self.assertRaisesRegex(T.TimeSeriesError, "f.csv: no column header line"):
            T.parse(["# only [s]: comments\n"], "f.csv")
        with self.assertRaisesRegex(T.TimeSeriesError, "f.csv: no 'time_s' column"):
            T.parse(["a,b\n", "1,2\n"], "f.csv")
        with self.assertRaisesRegex(T.TimeSeriesError, "f.csv: time_s decreases after row 1"):
            T.parse(["time_s,a\n", "0.2,1\n", "0.1,2\n"], "f.csv")

    def test_read_run_and_missing_file(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertIsNone(T.read_run(d))
            with open(os.path.join(d, "timeseries.csv"), "w") as f:
                f.write(REAL_HEAD)
            self.assertEqual(len(T.read_run(d)), 2)
            with self.assertRaisesRegex(T.TimeSeriesError, "nothere.csv: cannot be read"):
                T.read(os.path.join(d, "nothere.csv"))

    def test_interp(self):
        t = np.array([0.0, 1.0, 2.0])
        y = np.array([0.0, 10.0, 30.0])
        self.assertEqual(T.interp(t, y, 1.5), 20.0)
        self.assertTrue(np.isnan(T.interp(t, y, 2.5)))


if __name__ == "__main__":
    unittest.main()
