"""Observed order of convergence, Richardson extrapolation and the grid convergence index.

Notation (Celik et al. 2008, J. Fluids Eng. 130, 078001, "Procedure for estimation and reporting
of uncertainty due to discretization in CFD applications"; Roache 1994, J. Fluids Eng. 116,
405-413; Roache 1998, "Verification and Validation in Computational Science and Engineering"):

  grid 1 is the finest, grid 3 the coarsest: h1 < h2 < h3 (here h = particle spacing dp);
  r21 = h2/h1, r32 = h3/h2 (the refinement ratios, > 1);
  eps21 = f2 - f1, eps32 = f3 - f2;
  R = eps21/eps32 (the convergence ratio of Stern et al. 2001, J. Fluids Eng. 123, 793-802):
      0 < R < 1   monotone convergence,
      -1 < R < 0  oscillatory convergence (the differences change sign),
      R >= 1      monotone divergence,  R <= -1  oscillatory divergence.

Observed order p, for a constant ratio r = r21 = r32:

    p = ln((f3 - f2)/(f2 - f1)) / ln r = ln(eps32/eps21) / ln r,

and in general (Celik et al. 2008 Eqs. 3a-3c) the root of

    p ln r21 = ln|eps32/eps21| + q(p),   q(p) = ln((r21^p - s)/(r32^p - s)),  s = sign(eps32/eps21),

which is exact for f(h) = f0 + C h^p when s = +1 and reduces to the formula above when r21 = r32
(q = 0). Unlike Celik's fixed-point form p = |...|/ln r21, the sign is kept: a negative p means
that the differences grow under refinement (divergence) and no extrapolation is made.

Richardson extrapolation (Celik Eq. 4, Roache 1998):

    f_ext = (r21^p f1 - f2)/(r21^p - 1) = f1 + (f1 - f2)/(r21^p - 1).

Grid convergence index (Roache 1994; Celik Eq. 5), relative to the fine-grid value:

    e_a21 = |(f1 - f2)/f1|,  GCI_fine21 = Fs e_a21/(r21^p - 1),  Fs = 1.25 (three or more grids);
    e_a32 = |(f2 - f3)/f2|,  GCI_32 = Fs e_a32/(r32^p - 1);
    e_ext21 = |(f_ext - f1)/f_ext| (Celik Eq. 5b).

Asymptotic-range check (Roache 1998): GCI_32 / (r21^p GCI_21) ~ 1 when the three grids are in the
asymptotic range (for an exact power law and r21 = r32 it equals f1/f2).

Oscillatory convergence is reported as such: p is computed from |eps32/eps21| with s = -1 (as
Celik et al. do for their third example), and the oscillation half-range
U_osc = (max f - min f)/2 of the three values (Stern et al. 2001) is given as its uncertainty.
Nothing here returns NaN: a quantity that cannot be computed is None with a reason.
"""

import dataclasses
import math

FS_THREE_GRIDS = 1.25  # Roache's factor of safety with three or more grids
FS_TWO_GRIDS = 3.0     # ... with two grids and an assumed order

MONOTONE = "monotone convergence"
OSCILLATORY = "oscillatory convergence"
MONOTONE_DIVERGENCE = "monotone divergence"
OSCILLATORY_DIVERGENCE = "oscillatory divergence"
CONVERGED = "converged (no change between the grids)"
DEGENERATE = "degenerate (one difference is zero)"


def classify(eps21, eps32):
    """Convergence type from the two differences (Stern et al. 2001)."""
    if eps21 == 0.0 and eps32 == 0.0:
        return CONVERGED
    if eps21 == 0.0 or eps32 == 0.0:
        return DEGENERATE
    ratio = eps21 / eps32
    if 0.0 < ratio < 1.0:
        return MONOTONE
    if -1.0 < ratio < 0.0:
        return OSCILLATORY
    if ratio >= 1.0:
        return MONOTONE_DIVERGENCE
    return OSCILLATORY_DIVERGENCE


def _q(p, r21, r32, s):
    """Celik's q(p) = ln((r21^p - s)/(r32^p - s)), continuous at p = 0 for s = 1."""
    if s > 0 and abs(p) < 1e-12:
        return math.log(math.log(r21) / math.log(r32))
    a = r21 ** p - s
    b = r32 ** p - s
    # For s = 1 and p < 0 both are negative (a diverging ladder): their ratio is still positive.
    if a == 0.0 or b == 0.0 or (a > 0.0) != (b > 0.0):
        return None
    return math.log(a / b)


def observed_order(eps21, eps32, r21, r32=None, p_range=(-20.0, 20.0)):
    """Observed order p from the differences eps21 = f2 - f1, eps32 = f3 - f2 and the ratios.

    Returns (p, method): method 'closed form' (constant ratio) or 'root of Celik Eq. 3' (ratios
    differ). Returns (None, reason) when no p exists (a zero difference, or no root)."""
    if r32 is None:
        r32 = r21
    if not (r21 > 1.0 and r32 > 1.0):
        raise ValueError(f"refinement ratios must be > 1 (got r21 = {r21}, r32 = {r32})")
    if eps21 == 0.0 or eps32 == 0.0:
        return None, "a difference between two grids is zero: no observed order"
    s = 1.0 if eps32 / eps21 > 0 else -1.0
    log_ratio = math.log(abs(eps32 / eps21))
    if abs(r21 - r32) <= 1e-12 * r21:
        return log_ratio / math.log(r21), "closed form"

    def g(p):
        q = _q(p, r21, r32, s)
        return None if q is None else p * math.log(r21) - log_ratio - q

    # Scan for a sign change of g, then bisect; the root nearest to the constant-ratio estimate
    # (log_ratio / ln of the mean ratio) is taken when there are several.
    lo, hi = p_range
    n = 4000
    guess = log_ratio / math.log(math.sqrt(r21 * r32))
    roots = []
    prev_p, prev_g = None, None
    for i in range(n + 1):
        p = lo + (hi - lo) * i / n
        gp = g(p)
        if gp is None:
            prev_p, prev_g = None, None
            continue
        if gp == 0.0:
            roots.append(p)
        elif prev_g is not None and (gp > 0) != (prev_g > 0):
            a, b, ga = prev_p, p, prev_g
            for _ in range(200):
                m = 0.5 * (a + b)
                gm = g(m)
                if gm is None:
                    break
                if (gm > 0) == (ga > 0):
                    a, ga = m, gm
                else:
                    b = m
                if b - a < 1e-15 * max(1.0, abs(m)):
                    break
            roots.append(0.5 * (a + b))
        prev_p, prev_g = p, gp
    if not roots:
        return None, "Celik Eq. 3 has no root for these ratios and differences"
    return min(roots, key=lambda x: abs(x - guess)), "root of Celik Eq. 3"


def extrapolate(f1, f2, r21, p):
    """Richardson extrapolation f_ext = f1 + (f1 - f2)/(r21^p - 1); None when r21^p <= 1."""
    if p is None or p <= 0.0:
        return None
    return f1 + (f1 - f2) / (r21 ** p - 1.0)


def gci(f_fine, f_coarse, r, p, fs=FS_THREE_GRIDS):
    """Grid convergence index of the finer of two grids, relative: Fs |(f_fine - f_coarse)/f_fine|
    /(r^p - 1); None when p <= 0 or f_fine = 0."""
    if p is None or p <= 0.0 or f_fine == 0.0:
        return None
    return fs * abs((f_fine - f_coarse) / f_fine) / (r ** p - 1.0)


@dataclasses.dataclass
class Triplet:
    """The analysis of three grids (1 finest)."""
    h: tuple                  # (h1, h2, h3)
    f: tuple                  # (f1, f2, f3)
    r21: float
    r32: float
    eps21: float
    eps32: float
    convergence_ratio: object  # R = eps21/eps32, or None
    convergence: str
    order: object             # p or None
    order_method: str
    extrapolated: object      # f_ext or None
    e_a21: object             # |(f1 - f2)/f1|
    e_a32: object
    e_ext21: object           # |(f_ext - f1)/f_ext|
    gci_fine21: object        # relative
    gci_32: object
    asymptotic_ratio: object  # GCI_32/(r21^p GCI_21)
    oscillation_half_range: object  # (max f - min f)/2 for oscillatory convergence
    notes: list

    @property
    def constant_ratio(self):
        return abs(self.r21 - self.r32) <= 1e-3 * self.r21

    def as_dict(self):
        d = dataclasses.asdict(self)
        d["constant_ratio"] = self.constant_ratio
        d["h"], d["f"] = list(self.h), list(self.f)
        return d


def analyze_triplet(h, f, fs=FS_THREE_GRIDS):
    """Observed order, extrapolation, GCI and asymptotic check of three grids h = (h1, h2, h3),
    f = (f1, f2, f3), h1 < h2 < h3 (given in any order: they are sorted finest first)."""
    pairs = sorted(zip(h, f), key=lambda t: t[0])
    (h1, f1), (h2, f2), (h3, f3) = pairs
    if not (0.0 < h1 < h2 < h3):
        raise ValueError(f"three distinct positive spacings needed, got {h}")
    for v in (f1, f2, f3):
        if not math.isfinite(v):
            raise ValueError(f"values must be finite, got {f}")
    r21, r32 = h2 / h1, h3 / h2
    eps21, eps32 = f2 - f1, f3 - f2
    conv = classify(eps21, eps32)
    notes = []
    R = eps21 / eps32 if eps32 != 0.0 else None
    e_a21 = abs((f1 - f2) / f1) if f1 != 0.0 else None
    e_a32 = abs((f2 - f3) / f2) if f2 != 0.0 else None
    p, method = (None, "")
    ext = e_ext = g21 = g32 = ratio = osc = None
    if conv == CONVERGED:
        notes.append("the three values are equal: discretization error below what they resolve")
        ext, e_ext, g21, g32 = f1, 0.0, 0.0, 0.0
    elif conv == DEGENERATE:
        notes.append("one difference is zero: no observed order (refine further or use more grids)")
    else:
        p, method = observed_order(eps21, eps32, r21, r32)
        if p is None:
            notes.append(method)
            method = ""
        if conv in (MONOTONE_DIVERGENCE, OSCILLATORY_DIVERGENCE):
            notes.append("the differences do not decrease under refinement: no extrapolation and "
                         "no GCI (the grids are outside the asymptotic range)")
        if conv in (OSCILLATORY, OSCILLATORY_DIVERGENCE):
            osc = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
            notes.append("the differences change sign (oscillatory): p is from |eps32/eps21|; "
                         "the oscillation half-range (max - min)/2 of the three values is its "
                         "uncertainty (Stern et al. 2001)")
        if conv in (MONOTONE, OSCILLATORY) and p is not None and p > 0.0:
            ext = extrapolate(f1, f2, r21, p)
            e_ext = abs((ext - f1) / ext) if ext != 0.0 else None
            g21 = gci(f1, f2, r21, p, fs)
            g32 = gci(f2, f3, r32, p, fs)
            if g21 is not None and g32 is not None and g21 > 0.0:
                ratio = g32 / (r21 ** p * g21)
        elif p is not None and p <= 0.0 and conv in (MONOTONE, OSCILLATORY):
            notes.append("observed order <= 0: no extrapolation")
    return Triplet(h=(h1, h2, h3), f=(f1, f2, f3), r21=r21, r32=r32, eps21=eps21, eps32=eps32,
                   convergence_ratio=R, convergence=conv, order=p, order_method=method,
                   extrapolated=ext, e_a21=e_a21, e_a32=e_a32, e_ext21=e_ext, gci_fine21=g21,
                   gci_32=g32, asymptotic_ratio=ratio, oscillation_half_range=osc, notes=notes)


@dataclasses.dataclass
class PowerLawFit:
    """Least-squares fit f(h) = f0 + C h^p over all levels."""
    f0: object
    C: object
    order: object
    rms_residual: object
    levels: int
    at_bound: bool
    note: str

    def as_dict(self):
        return dataclasses.asdict(self)

    def value(self, h):
        return self.f0 + self.C * h ** self.order


def _linear_fit(x, f):
    """Least squares f = a + b x; returns (a, b, sum of squared residuals)."""
    n = len(x)
    mx = sum(x) / n
    mf = sum(f) / n
    sxx = sum((xi - mx) ** 2 for xi in x)
    if sxx == 0.0:
        return mf, 0.0, sum((fi - mf) ** 2 for fi in f)
    b = sum((xi - mx) * (fi - mf) for xi, fi in zip(x, f)) / sxx
    a = mf - b * mx
    return a, b, sum((fi - a - b * xi) ** 2 for xi, fi in zip(x, f))


def fit_power_law(h, f, p_bounds=(0.05, 8.0)):
    """Least-squares f(h) = f0 + C h^p over all levels (at least 3): for each p the best (f0, C)
    is linear; p minimizes the residual over p_bounds (a scan, then golden-section refinement).
    With exactly three levels in monotone convergence the fit passes through them and p equals
    the observed order of the triplet. at_bound: the best p is at a bound (no interior minimum:
    the data do not follow a convergent power law there)."""
    if len(h) != len(f) or len(h) < 3:
        return PowerLawFit(None, None, None, None, len(h), False, "fewer than three levels")
    if max(f) == min(f):
        return PowerLawFit(f0=f[0], C=0.0, order=None, rms_residual=0.0, levels=len(h),
                           at_bound=False, note="all levels equal: no order")
    hmax = max(h)
    x0 = [hi / hmax for hi in h]   # scaled spacings for conditioning

    def sse(p):
        return _linear_fit([xi ** p for xi in x0], f)[2]

    lo, hi = p_bounds
    n = 400
    grid = [lo * (hi / lo) ** (i / n) for i in range(n + 1)]
    vals = [sse(p) for p in grid]
    k = min(range(len(grid)), key=lambda i: vals[i])
    a = grid[max(k - 1, 0)]
    b = grid[min(k + 1, n)]
    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - gr * (b - a), a + gr * (b - a)
    fc, fd = sse(c), sse(d)
    for _ in range(200):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - gr * (b - a)
            fc = sse(c)
        else:
            a, c, fc = c, d, fd
            d = a + gr * (b - a)
            fd = sse(d)
        if b - a < 1e-13 * max(1.0, b):
            break
    p = 0.5 * (a + b)
    if vals[k] < sse(p):
        p = grid[k]
    f0, c_scaled, res = _linear_fit([xi ** p for xi in x0], f)
    at_bound = k == 0 or k == n
    note = ""
    if at_bound:
        note = (f"best order at the bound {grid[k]:g} of [{lo:g}, {hi:g}]: the levels do not "
                "follow a convergent power law f0 + C h^p")
    C = c_scaled / hmax ** p
    return PowerLawFit(f0=f0, C=C, order=p, rms_residual=math.sqrt(res / len(h)), levels=len(h),
                       at_bound=at_bound, note=note)


def analyze_refinement(h, f, fs=FS_THREE_GRIDS):
    """All consecutive triplets (finest first) and the least-squares fit of a refinement ladder.

    Returns a dict: levels (h, f sorted finest first), ratios, triplets (list of Triplet dicts,
    triplets[0] the finest three), fit (PowerLawFit dict), constant_ratio (all ratios within
    0.1 %)."""
    pairs = sorted(zip(h, f), key=lambda t: t[0])
    hs = [p[0] for p in pairs]
    fs_ = [p[1] for p in pairs]
    ratios = [hs[i + 1] / hs[i] for i in range(len(hs) - 1)]
    triplets = [analyze_triplet(hs[i:i + 3], fs_[i:i + 3], fs) for i in range(len(hs) - 2)]
    fit = fit_power_law(hs, fs_)
    constant = bool(ratios) and max(ratios) - min(ratios) <= 1e-3 * min(ratios)
    tdicts = [t.as_dict() for t in triplets]
    # With a constant ratio and the triplet's own p, Roache's ratio GCI_32/(r^p GCI_21) is
    # f1/f2 by construction (r^p = eps32/eps21): it tests nothing. With four or more levels the
    # least-squares order is an independent estimate; the ratio and the GCI with it are given
    # beside (None when the fit has no interior order).
    pf = fit.order if (fit.order is not None and not fit.at_bound and len(hs) >= 4) else None
    for t in tdicts:
        f1, f2, f3 = t["f"]
        g21 = gci(f1, f2, t["r21"], pf, fs) if pf else None
        g32 = gci(f2, f3, t["r32"], pf, fs) if pf else None
        t["gci_fine21_fit_order"] = g21
        t["asymptotic_ratio_fit_order"] = (g32 / (t["r21"] ** pf * g21)
                                           if g21 and g32 is not None else None)
    return {"h": hs, "f": fs_, "ratios": ratios, "constant_ratio": constant,
            "triplets": tdicts, "fit": fit.as_dict()}


def sensitivity(values, f, reference_index):
    """Value per level and the relative change against the reference level:
    (f_i - f_ref)/|f_ref|; the spread (max - min)/|f_ref|."""
    fref = f[reference_index]
    rows = []
    for v, fi in zip(values, f):
        rel = (fi - fref) / abs(fref) if fref != 0.0 else None
        rows.append({"value": v, "f": fi, "relative_change": rel})
    spread = (max(f) - min(f)) / abs(fref) if fref != 0.0 and f else None
    return {"reference_index": reference_index, "reference_value": values[reference_index],
            "reference_f": fref, "levels": rows, "relative_spread": spread}
