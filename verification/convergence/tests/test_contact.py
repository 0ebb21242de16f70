"""verification.convergence.contact and contact_onset.py on synthetic run directories whose answers are
known: a force that grows linearly with the depth from a known onset, energy columns with known
values at the time of the maximum depth; missing outputs are errors naming the file."""
import io
import json
import os
import shutil
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

from verification.convergence import contact, contact_onset

PEAK = 1000.0
H = 0.004          # smoothing length (m)
ONSET = -0.002     # the force starts at H = -2 mm (above the surface), 1.05e5 N per m


def write_run(root, label, columns=True):
    d = os.path.join(root, label)
    os.makedirs(d)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"bodies": [{"name": "pad", "peak_axial_force_n": PEAK,
                               "max_penetration_depth_m": 0.008,
                               "max_penetration_depth_time_s": 0.010}],
                   "derived": {"smoothing_length_m": H}}, f)
    with open(os.path.join(d, "scene.resolved.yaml"), "w") as f:
        f.write("numerics:\n  particle_spacing_m: 0.002\n")
    names = ["time_s", "pad_axial_force_n", "pad_penetration_depth_m"]
    if columns:
        names += list(contact.ENERGY_COLUMNS)
    rows = []
    for k in range(21):                      # t = 0 .. 20 ms, H = -5 mm + 1 mm per ms
        t, depth = k * 1e-3, -0.005 + k * 1e-3
        force = max(0.0, (depth - ONSET) * 1.05e5)
        row = [t, force, depth]
        if columns:
            row += [t * (j + 1) for j in range(len(contact.ENERGY_COLUMNS))]
        rows.append(row)
    with open(os.path.join(d, "timeseries.csv"), "w") as f:
        f.write("# time_s [s]: time\n" + ",".join(names) + "\n")
        for r in rows:
            f.write(",".join(repr(v) for v in r) + "\n")
    return d


class Contact(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="conv-contact-")
        self.addCleanup(shutil.rmtree, self.tmp, True)

    def test_onset_and_energy(self):
        r = contact.analyse_run(write_run(self.tmp, "dp-2mm"))
        self.assertEqual(r["label"], "dp-2mm")
        self.assertEqual(r["body"], "pad")
        self.assertEqual(r["h_m"], H)
        self.assertEqual(r["dp_m"], 0.002)
        self.assertAlmostEqual(r["initial_depth_m"], -0.005)
        # F = 1.05e5 (H + 0.002): 1 % of the peak (10 N) first at H = -1 mm (sampled every mm:
        # F(-2 mm) = 0, F(-1 mm) = 105 N), 10 % (100 N) at -1 mm, 50 % (500 N) at +3 mm (525 N)
        self.assertAlmostEqual(r["onset_depth_m"][0.01], -0.001)
        self.assertAlmostEqual(r["onset_depth_m"][0.1], -0.001)
        self.assertAlmostEqual(r["onset_depth_m"][0.5], 0.003)
        # the energy row is the one at t = 10 ms: column j holds t (j + 1)
        for j, c in enumerate(contact.ENERGY_COLUMNS):
            self.assertAlmostEqual(r["energy_j"][c], 0.010 * (j + 1))

    def test_never_reached(self):
        r = contact.analyse_run(write_run(self.tmp, "a"), fractions=(2.0,))
        self.assertIsNone(r["onset_depth_m"][2.0])
        self.assertIn("| - |", contact.markdown([r], fractions=(2.0,)).replace("-; -", "-"))

    def test_missing_outputs_name_the_file(self):
        d = write_run(self.tmp, "b")
        os.remove(os.path.join(d, "summary.json"))
        with self.assertRaisesRegex(ValueError, "summary.json"):
            contact.analyse_run(d)
        d = write_run(self.tmp, "c")
        with open(os.path.join(d, "timeseries.csv"), "w") as f:
            f.write("time_s,other\n0,1\n")
        with self.assertRaisesRegex(ValueError, r"timeseries.csv: no column pad_axial_force_n"):
            contact.analyse_run(d)
        with self.assertRaisesRegex(ValueError, "no body nope"):
            contact.analyse_run(write_run(self.tmp, "e"), body="nope")

    def test_energy_columns_optional(self):
        r = contact.analyse_run(write_run(self.tmp, "d", columns=False))
        self.assertTrue(all(v != v for v in r["energy_j"].values()))   # NaN

    def test_command_line(self):
        write_run(self.tmp, "dp-4mm")
        write_run(self.tmp, "dp-2mm")
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(contact_onset.main([self.tmp]), 0)
        text = out.getvalue()
        self.assertEqual(text.count("\n"), 4)            # header, rule, two runs
        self.assertIn("`dp-2mm` | 4.00 | -5.00 | -1.00; -0.25 |", text)
        err = io.StringIO()
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        with redirect_stderr(err):
            self.assertEqual(contact_onset.main([empty]), 2)
        self.assertIn("no complete run", err.getvalue())


if __name__ == "__main__":
    unittest.main()
