"""The tools' YAML (verification.common.yaml_io, PyYAML read as the program reads scenes): the
shipped scene and study files, YAML 1.2 floats, errors with line numbers, a repeated key, and
writing that reads back the same.

(`a: {x 1}`, once refused by the hand-written parser this module replaced, is valid YAML, a
mapping {"x 1": null}, and no longer among the errors.)"""
import glob
import math
import os
import unittest

from verification.common import yaml_io

from . import _paths


class Reading(unittest.TestCase):
    def test_blocks_lists_flow_and_comments(self):
        doc = yaml_io.loads(
            "# comment\n"
            "name: a-b_c.1   # trailing\n"
            "numerics:\n"
            "  particle_spacing_m: 0.002\n"
            "  artificial_viscosity: {alpha: 0.1, beta: 0.0}\n"
            "  youngs: 3.0e6\n"
            "domain:\n"
            "  bed_size_m: [0.6, 0.6, 0.35]\n"
            "bodies:\n"
            "  - name: footpad\n"
            "    velocity_m_s: [0, 0, -4]\n"
            "  - name: two\n"
            "ladders:\n"
            "- kind: bed_size\n"
            "  values: [[0.4, 0.4, 0.2], [0.5, 0.5, 0.25]]\n"
            "empty:\n"
            "quoted: \"x # not a comment\"\n"
            "single: 'it''s'\n"
            "flags: [true, false, null, .inf]\n")
        self.assertEqual(doc["name"], "a-b_c.1")
        self.assertEqual(doc["numerics"]["particle_spacing_m"], 0.002)
        self.assertEqual(doc["numerics"]["artificial_viscosity"], {"alpha": 0.1, "beta": 0.0})
        self.assertEqual(doc["numerics"]["youngs"], 3.0e6)     # YAML 1.2 / yaml-cpp: a float
        self.assertEqual(doc["domain"]["bed_size_m"], [0.6, 0.6, 0.35])
        self.assertEqual(doc["bodies"], [{"name": "footpad", "velocity_m_s": [0, 0, -4]},
                                         {"name": "two"}])
        self.assertEqual(doc["ladders"][0]["values"], [[0.4, 0.4, 0.2], [0.5, 0.5, 0.25]])
        self.assertIsNone(doc["empty"])
        self.assertEqual(doc["quoted"], "x # not a comment")
        self.assertEqual(doc["single"], "it's")
        self.assertEqual(doc["flags"][:3], [True, False, None])
        self.assertTrue(math.isinf(doc["flags"][3]))

    def test_block_scalars(self):
        doc = yaml_io.loads("description: >-\n  two lines\n  folded\n\nnext: 1\n"
                           "lit: |\n  a\n  b\n")
        self.assertEqual(doc["description"], "two lines folded")
        self.assertEqual(doc["next"], 1)
        self.assertEqual(doc["lit"], "a\nb\n")

    def test_duplicate_key_is_an_error(self):
        with self.assertRaises(yaml_io.YamlError) as cm:
            yaml_io.loads("a: 1\nb: 2\na: 3\n", filename="s.yaml")
        self.assertIn("s.yaml:3", str(cm.exception))
        self.assertIn("'a' given twice", str(cm.exception))

    def test_errors_name_the_line(self):
        for text, line in (("a: [1, 2\n", 1), ("a: 1\n   b: 2\n", 2), ("a:\n\tb: 1\n", 2),
                           ("a: 1\n---\nb: 2\n", 2)):
            with self.assertRaises(yaml_io.YamlError, msg=text) as cm:
                yaml_io.loads(text, filename="f.yaml")
            self.assertIn(f"f.yaml:{line}", str(cm.exception))

    def test_missing_file(self):
        with self.assertRaises(yaml_io.YamlError):
            yaml_io.load_file("/nonexistent/x.yaml")


class ShippedFiles(unittest.TestCase):
    def files(self):
        root = _paths.REPO_ROOT
        return sorted(glob.glob(os.path.join(root, "data", "scenes", "**", "*.yaml"),
                                recursive=True) +
                      glob.glob(os.path.join(root, "data", "studies", "*.yaml")) +
                      glob.glob(os.path.join(_paths.PACKAGE_DIR, "scenes", "*.yaml")))

    def test_round_trip(self):
        n = 0
        for path in self.files():
            if "/broken/" in path:
                continue
            doc = yaml_io.load_file(path)
            self.assertEqual(yaml_io.loads(yaml_io.dumps(doc)), doc, path)
            n += 1
        self.assertGreater(n, 10)

    def test_same_as_pyyaml_where_installed(self):
        try:
            import yaml
        except ImportError:
            self.skipTest("PyYAML not installed")

        def norm(x):   # PyYAML (YAML 1.1) reads 3.0e6 as a string; yaml-cpp as a number
            if isinstance(x, dict):
                return {k: norm(v) for k, v in x.items()}
            if isinstance(x, list):
                return [norm(v) for v in x]
            if isinstance(x, str):
                try:
                    return float(x) if "e" in x.lower() and x[0] in "0123456789.-+" else x
                except ValueError:
                    return x
            return x
        for path in self.files():
            if "/broken/" in path:     # NaN != NaN; the broken scenes are the loader's tests
                continue
            try:
                with open(path) as f:
                    ref = yaml.safe_load(f)
            except yaml.YAMLError:
                continue
            self.assertEqual(norm(yaml_io.load_file(path)), norm(ref), path)


class Writing(unittest.TestCase):
    def test_numbers_round_trip_exactly(self):
        doc = {"a": 0.0023811016, "b": [0.1 + 0.2, 1e-300, 3.0e6], "c": -4, "s": "hyperbolic",
               "t": "true", "n": "0.3", "e": "", "nested": {"x": [{"k": 1}, {"k": 2}]}}
        back = yaml_io.loads(yaml_io.dumps(doc, header="a header\nline two"))
        self.assertEqual(back, doc)


if __name__ == "__main__":
    unittest.main()
