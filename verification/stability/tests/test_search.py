"""The ladder + bisection of verification/stability/search.py with synthetic stability predicates."""
import unittest

from verification.stability import search

LADDER = (0.2, 0.4, 0.6, 0.8, 1.0)


class Counter:
    def __init__(self, fn):
        self.fn = fn
        self.calls = []

    def __call__(self, v):
        self.calls.append(v)
        return self.fn(v)


class Search(unittest.TestCase):
    def test_threshold_found_within_tolerance(self):
        for threshold in (0.23, 0.537, 0.61, 0.999):
            pred = Counter(lambda c, t=threshold: c <= t)
            r = search.find_largest_stable(LADDER, pred, tolerance=0.01)
            self.assertLessEqual(r["largest_stable"], threshold)
            self.assertGreater(r["first_unstable"], threshold)
            self.assertLessEqual(r["first_unstable"] - r["largest_stable"], 0.01)
            self.assertFalse(r["limited_by_range"])
            self.assertEqual(len(pred.calls), len(set(pred.calls)))    # no value run twice
            # the whole ladder plus log2(0.2/0.01) = 5 bisections at most
            self.assertLessEqual(len(pred.calls), 5 + 5)
            self.assertEqual(pred.calls[:5], list(LADDER))
            self.assertEqual([v for v, _ in r["trials"]], pred.calls)

    def test_all_stable_is_limited_by_range(self):
        r = search.find_largest_stable(LADDER, lambda c: True, tolerance=0.05)
        self.assertEqual(r["largest_stable"], 1.0)
        self.assertIsNone(r["first_unstable"])
        self.assertTrue(r["limited_by_range"])
        self.assertEqual(len(r["trials"]), 5)

    def test_first_value_unstable_goes_down(self):
        r = search.find_largest_stable(LADDER, lambda c: c <= 0.07, tolerance=0.01)
        self.assertLessEqual(r["largest_stable"], 0.07)
        self.assertGreater(r["first_unstable"], 0.07)
        self.assertEqual([v for v, _ in r["trials"]][:7], list(LADDER) + [0.1, 0.05])

    def test_nothing_stable(self):
        r = search.find_largest_stable(LADDER, lambda c: False, tolerance=0.01, max_down=3)
        self.assertIsNone(r["largest_stable"])
        self.assertEqual(len(r["trials"]), 5 + 3)
        self.assertTrue(r["notes"])

    def test_not_monotone_is_noted_not_taken(self):
        # unstable near 0.6 only: C* is below 0.6 although 0.8 and 1.0 are stable (noted)
        r = search.find_largest_stable(LADDER, lambda c: not (0.55 < c < 0.65), tolerance=0.01)
        self.assertLessEqual(r["largest_stable"], 0.55)
        self.assertGreater(r["first_unstable"], 0.55)
        self.assertTrue(any("not monotone" in n and "0.8" in n for n in r["notes"]))
        # stopping at the first failure: 0.8 and 1.0 are not run
        r = search.find_largest_stable(LADDER, lambda c: not (0.55 < c < 0.65), tolerance=0.01,
                                       full_ladder=False)
        self.assertNotIn(0.8, [v for v, _ in r["trials"]])
        self.assertEqual(r["notes"], [])
        # C* is defined by the values tested: a gap that no test falls into is not seen
        r = search.find_largest_stable((0.2, 1.0), lambda c: c < 0.3 or 0.55 < c < 0.65,
                                       tolerance=0.01)
        self.assertTrue(all(ok for v, ok in r["trials"] if v <= r["largest_stable"]))

    def test_bad_arguments(self):
        with self.assertRaises(ValueError):
            search.find_largest_stable((), lambda c: True, 0.1)
        with self.assertRaises(ValueError):
            search.find_largest_stable(LADDER, lambda c: True, 0)


if __name__ == "__main__":
    unittest.main()
