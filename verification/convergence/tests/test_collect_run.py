"""results.collect_run's warnings on synthetic run directories: a maximum reached within the
last 2 % of the run, and a body still in contact at the end of the run (the last row of
timeseries.csv: |F| > 1e-3 of the peak axial force); a missing time series or column gives no
contact warning and no error."""
import json
import os
import shutil
import tempfile
import types
import unittest

from verification.convergence import plan as planmod
from verification.convergence import results, runner

PEAK = 1000.0


class CollectRun(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="conv-collect-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        self.run_dir = os.path.join(self.tmp, "dp-8mm")
        os.makedirs(self.run_dir)
        self.run = planmod.Run(label="dp-8mm", settings={}, engine="cpu", scene_doc={"name": "s"},
                               scene_path=self.run_dir + ".yaml", run_dir=self.run_dir,
                               log_path=self.run_dir + ".log", bed_requested=[0.16, 0.16, 0.08],
                               bed_snapped=[0.16, 0.16, 0.08], dp=0.008, precision="float64")
        self.study = types.SimpleNamespace(body=None, quantities=["peak_axial_force_n",
                                                                  "max_penetration_depth_m"])
        self.summary(depth_time=0.02)

    def summary(self, depth_time, end=0.05):
        with open(os.path.join(self.run_dir, "summary.json"), "w") as f:
            json.dump({"bodies": [{"name": "footpad", "peak_axial_force_n": PEAK,
                                   "peak_axial_force_time_s": 0.004,
                                   "max_penetration_depth_m": 0.01,
                                   "max_penetration_depth_time_s": depth_time}],
                       "time": {"end_time_s": end},
                       "engine": {"name": "cpu-reference", "precision": "float64"}}, f)
        with open(os.path.join(self.run_dir, "scene.resolved.yaml"), "w") as f:
            f.write("name: s\n")

    def timeseries(self, last_force, column="footpad_axial_force_n"):
        with open(os.path.join(self.run_dir, "timeseries.csv"), "w") as f:
            f.write("# time_s [s]: impact time\n# footpad_axial_force_n [N]: axial force\n")
            f.write(f"time_s,footpad_penetration_depth_m,{column}\n")
            f.write(f"0,0,0\n0.004,0.005,{PEAK}\n0.02,0.01,300\n0.05,0.009,{last_force}\n")

    def warnings(self):
        return results.collect_run(self.run, self.study, (runner.COMPLETE, "test"))["warnings"]

    def contact(self):
        return [w for w in self.warnings() if w.startswith("still in contact")]

    def test_still_in_contact_at_the_end(self):
        self.timeseries(last_force=42.5)
        w = self.contact()
        self.assertEqual(w, ["still in contact at the end of the run (F = 42.5 N at t = 0.05 s): "
                             "a later maximum of the penetration is possible (extend "
                             "run.end_time_s)"])
        self.timeseries(last_force=-2.0)            # a pull counts as contact too: |F|
        self.assertEqual(len(self.contact()), 1)

    def test_out_of_contact_at_the_end(self):
        self.timeseries(last_force=0.0)
        self.assertEqual(self.contact(), [])
        self.timeseries(last_force=0.999e-3 * PEAK)  # at most 1e-3 of the peak: out of contact
        self.assertEqual(self.contact(), [])
        self.timeseries(last_force=1.001e-3 * PEAK)
        self.assertEqual(len(self.contact()), 1)

    def test_missing_timeseries_or_column_is_no_warning(self):
        self.assertEqual(self.contact(), [])        # no timeseries.csv at all
        self.timeseries(last_force=42.5, column="pad_axial_force_n")   # another body's column
        self.assertEqual(self.contact(), [])
        with open(os.path.join(self.run_dir, "timeseries.csv"), "w") as f:
            f.write("# only comments\n")            # no header, no rows
        self.assertEqual(self.contact(), [])
        with open(os.path.join(self.run_dir, "timeseries.csv"), "w") as f:
            f.write("time_s,footpad_axial_force_n\n")   # a header, no rows
        self.assertEqual(self.contact(), [])

    def test_the_two_percent_rule_beside_it(self):
        self.timeseries(last_force=0.0)
        self.assertEqual(self.warnings(), [])
        self.summary(depth_time=0.0495)             # within the last 2 % of 0.05 s
        w = self.warnings()
        self.assertEqual(len(w), 1, w)
        self.assertIn("max_penetration_depth_m: reached at t = 0.0495 s, at the end of the run", w[0])


if __name__ == "__main__":
    unittest.main()
