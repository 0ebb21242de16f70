"""The search for the largest stable factor: a ladder, then a bisection.

``is_stable(value)`` runs one configuration and says whether it was stable. The whole ladder
is run (a larger factor means fewer steps, so the values above a failure cost less than the
ones below it, and they show whether stability is monotone in the factor); with
``full_ladder=False`` it stops at the first unstable value. The largest stable factor is then
bracketed between the last stable ladder value below the first unstable one and that one, and
bisected until the bracket is narrower than ``tolerance``. Definition (what the result means):

    C* = the largest tested value such that every tested value at or below it was stable.

A stable value above an unstable one (stability not monotone in the value) is reported as a
note, never as C*. When every ladder value is stable, C* is the last ladder value (normally
the scene loader's upper limit) and the result says that the limit was reached
(``limited_by_range``): the real threshold is then above the allowed range. When the first
ladder value is already unstable, the ladder is continued downward by halving (at most
``max_down`` times) so that C* is bracketed from below too.
"""


def find_largest_stable(ladder, is_stable, tolerance, max_down=4, max_bisections=12,
                        full_ladder=True):
    """Returns a dict: largest_stable (None if nothing stable was found), first_unstable
    (None if none), limited_by_range, trials (list of (value, stable) in the order run),
    notes."""
    values = sorted(float(v) for v in ladder)
    if not values:
        raise ValueError("empty ladder")
    if not tolerance > 0:
        raise ValueError("tolerance must be positive")
    trials = []
    cache = {}

    def test(v):
        key = round(v, 12)
        if key not in cache:
            cache[key] = bool(is_stable(v))
            trials.append((v, cache[key]))
        return cache[key]

    notes = []
    lo, hi = None, None                       # lo: largest stable below hi; hi: first unstable
    for v in values:
        if test(v):
            if hi is None:
                lo = v
        elif hi is None:
            hi = v
            if not full_ladder:
                break
    if lo is None:                             # the first ladder value failed: go down
        v = values[0]
        for _ in range(max_down):
            v = v / 2.0
            if test(v):
                lo = v
                break
            hi = v
        if lo is None:
            return {"largest_stable": None, "first_unstable": hi, "limited_by_range": False,
                    "trials": trials,
                    "notes": [f"unstable down to {v:g} ({max_down} halvings of the ladder's "
                              "first value)"]}
    if hi is None:
        return {"largest_stable": lo, "first_unstable": None, "limited_by_range": True,
                "trials": trials,
                "notes": [f"every ladder value up to {lo:g} was stable: the threshold is above "
                          "the range tested"]}
    n = 0
    while hi - lo > tolerance and n < max_bisections:
        mid = 0.5 * (lo + hi)
        if test(mid):
            lo = mid
        else:
            hi = mid
        n += 1
    above = [v for v, ok in trials if ok and v > hi]
    if above:
        notes.append("stable above the first unstable value at " +
                     ", ".join(f"{v:g}" for v in sorted(above)) +
                     ": stability is not monotone here; C* is the value below the first "
                     "unstable one")
    return {"largest_stable": lo, "first_unstable": hi, "limited_by_range": False,
            "trials": trials, "notes": notes}
