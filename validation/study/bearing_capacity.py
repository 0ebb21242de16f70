"""Ultimate bearing pressure of a rigid circular footing on (or at a depth D in) a c-phi soil:
the theory the quasi-static bearing test (issue 17 item 3; validation/MODEL-FORM.md section 1)
holds the SPH plate against. SI units, angles in degrees; compression positive, as the
geotechnical sources write them.

Bearing-capacity factors (the closed forms now standard; `factors`):
    N_q     = e^{pi tan phi} tan^2(45 deg + phi/2)     Reissner (1924), Prandtl (1921)
    N_c     = (N_q - 1) cot phi  (pi + 2 at phi = 0)   Prandtl (1921)
    N_gamma = 2 (N_q + 1) tan phi                      Vesic (1973), "Analysis of ultimate
                                                       loads of shallow foundations", J. Soil
                                                       Mech. Found. Div. ASCE 99(SM1) 45-73
  phi = 30 deg: N_q = 18.40, N_c = 30.14, N_gamma = 22.40; phi = 40 deg: 64.20, 75.31, 109.41
  (e.g. Das, Principles of Foundation Engineering, Table "Vesic's bearing capacity factors").
  These are the factors validation/theory's C++ bracket uses too (bearing_capacity.hpp).

Terzaghi's own factors (Terzaghi 1943, Theoretical Soil Mechanics, ch. 8; `terzaghi_own_factors`):
    N_q = a^2 / (2 cos^2(45 deg + phi/2)),  a = e^{(3 pi/4 - phi/2) tan phi},
    N_c = (N_q - 1) cot phi  (1.5 pi + 1 = 5.71 at phi = 0);
  phi = 30 deg: 22.46, 37.16; 40 deg: 81.27, 95.66 (Das, Table "Terzaghi's bearing capacity
  factors"). His N_gamma is a chart, with no closed form; it is not computed here.

Terzaghi's circular footing (Terzaghi 1943; `terzaghi_circular`), B = the diameter:
    q_ult = 1.3 c N_c + q N_q + 0.3 gamma B N_gamma,   q = gamma D.

Vesic's general formula with De Beer's shape factors as Vesic adopted them (Vesic 1973 and
1975, "Bearing capacity of shallow foundations", ch. 3 of Winterkorn & Fang, Foundation
Engineering Handbook; `vesic_circular`), for a circle B/L = 1:
    q_ult = c N_c s_c d_c + q N_q s_q d_q + 0.5 gamma B N_gamma s_gamma d_gamma,
    s_c = 1 + (B/L) N_q/N_c,  s_q = 1 + (B/L) tan phi,  s_gamma = 1 - 0.4 B/L;
  depth factors (Hansen 1970, used by Vesic 1975), only when asked for (D/B <= 1):
    d_q = 1 + 2 tan phi (1 - sin phi)^2 D/B,  d_c = d_q - (1 - d_q)/(N_c tan phi),  d_gamma = 1.

Non-associated flow (`davis_reduced_strength`): the classical factors assume associated flow
(psi = phi). Davis (1968, "A comparison of the stability of soils under ...", in Soil
Mechanics: Selected Topics, Butterworths) replaces the strength by
    tan phi* = sin phi cos psi / (1 - sin phi sin psi),  c* = c cos phi cos psi / (1 - sin phi sin psi),
a context value for the model's psi = 0 (phi* = 32.7 deg, c* = 536 Pa for TJ-1), not a
prediction of it.

Prandtl's mechanism (plane strain, weightless; `prandtl_mechanism_extent`): the wedge under the
footing (base angle 45 + phi/2), the log spiral r = r0 e^{theta tan phi} from its edge
(r0 = (B/2)/cos(45 + phi/2), 90 degrees of turn) and the passive Rankine wedge. Deepest point
r0 e^{(pi/4 + phi/2) tan phi} cos phi below the base; surface extent 2 r0 e^{(pi/2) tan phi}
cos(45 - phi/2) beyond the footing edge. For the circle it is an estimate of how far the
failure zone reaches, to compare with the bed's walls and floor.
"""

import math


class BearingError(ValueError):
    """A bearing-capacity input out of range."""


def _check(name, value, lo, hi, lo_open=False):
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BearingError(f"{name}: must be a finite number, got {value!r}")
    if value < lo or value > hi or (lo_open and value == lo):
        bracket = "(" if lo_open else "["
        raise BearingError(f"{name}: value {value!r} is out of range; allowed {bracket}{lo}, {hi}]")


def factors(phi_deg):
    """(N_c, N_q, N_gamma) of Reissner/Prandtl and Vesic (1973) for 0 <= phi < 90 degrees."""
    _check("friction_angle_deg", phi_deg, 0.0, 89.9)
    phi = math.radians(phi_deg)
    t = math.tan(phi)
    n_q = math.exp(math.pi * t) * math.tan(math.pi / 4 + phi / 2) ** 2
    n_c = (n_q - 1.0) / t if phi > 1e-6 else math.pi + 2.0
    n_gamma = 2.0 * (n_q + 1.0) * t
    return {"n_c": n_c, "n_q": n_q, "n_gamma": n_gamma}


def terzaghi_own_factors(phi_deg):
    """(N_c, N_q) of Terzaghi (1943) in closed form (his N_gamma is a chart only)."""
    _check("friction_angle_deg", phi_deg, 0.0, 89.9)
    phi = math.radians(phi_deg)
    t = math.tan(phi)
    a = math.exp((0.75 * math.pi - phi / 2) * t)
    n_q = a * a / (2.0 * math.cos(math.pi / 4 + phi / 2) ** 2)
    n_c = (n_q - 1.0) / t if phi > 1e-6 else 1.5 * math.pi + 1.0
    return {"n_c": n_c, "n_q": n_q}


def _soil(c_pa, phi_deg, gamma_n_m3, diameter_m, depth_m):
    _check("cohesion_pa", c_pa, 0.0, 1e9)
    _check("unit_weight_n_m3", gamma_n_m3, 0.0, 1e6)
    _check("diameter_m", diameter_m, 0.0, 100.0, lo_open=True)
    _check("depth_m", depth_m, 0.0, 100.0)
    return factors(phi_deg)


def terzaghi_circular(c_pa, phi_deg, gamma_n_m3, diameter_m, depth_m=0.0):
    """Terzaghi's q_ult (Pa) of a circular footing of diameter B at depth D (q = gamma D),
    with the factors of `factors`; the three terms and the factors as well."""
    f = _soil(c_pa, phi_deg, gamma_n_m3, diameter_m, depth_m)
    q = gamma_n_m3 * depth_m
    terms = {"cohesion": 1.3 * c_pa * f["n_c"], "surcharge": q * f["n_q"],
             "self_weight": 0.3 * gamma_n_m3 * diameter_m * f["n_gamma"]}
    return {"q_ult_pa": sum(terms.values()), "terms_pa": terms, "factors": f,
            "surcharge_pa": q, "method": "terzaghi_1943_circular"}


def vesic_circular(c_pa, phi_deg, gamma_n_m3, diameter_m, depth_m=0.0, depth_factors=False):
    """Vesic's q_ult (Pa) of a circular footing (B/L = 1) at depth D, shape factors of De Beer
    as Vesic adopted them; Hansen's depth factors with depth_factors=True (D/B <= 1)."""
    f = _soil(c_pa, phi_deg, gamma_n_m3, diameter_m, depth_m)
    phi = math.radians(phi_deg)
    t = math.tan(phi)
    shape = {"s_c": 1.0 + f["n_q"] / f["n_c"], "s_q": 1.0 + t, "s_gamma": 0.6}
    depth = {"d_c": 1.0, "d_q": 1.0, "d_gamma": 1.0}
    if depth_factors:
        ratio = depth_m / diameter_m
        if ratio > 1.0:
            raise BearingError(f"depth_m: D/B = {ratio:g} > 1: Hansen's depth factors for D/B <= 1 only")
        d_q = 1.0 + 2.0 * t * (1.0 - math.sin(phi)) ** 2 * ratio
        d_c = d_q - (1.0 - d_q) / (f["n_c"] * t) if phi > 1e-6 else 1.0 + 0.4 * ratio
        depth = {"d_c": d_c, "d_q": d_q, "d_gamma": 1.0}
    q = gamma_n_m3 * depth_m
    terms = {"cohesion": c_pa * f["n_c"] * shape["s_c"] * depth["d_c"],
             "surcharge": q * f["n_q"] * shape["s_q"] * depth["d_q"],
             "self_weight": 0.5 * gamma_n_m3 * diameter_m * f["n_gamma"] * shape["s_gamma"] * depth["d_gamma"]}
    return {"q_ult_pa": sum(terms.values()), "terms_pa": terms, "factors": f, "shape": shape,
            "depth": depth, "surcharge_pa": q,
            "method": "vesic_1975_circular" + ("_hansen_depth" if depth_factors else "")}


def davis_reduced_strength(c_pa, phi_deg, psi_deg):
    """Davis's (1968) equivalent associated strength (c*, phi*) of a non-associated soil."""
    _check("friction_angle_deg", phi_deg, 0.0, 89.9)
    _check("dilatancy_angle_deg", psi_deg, 0.0, phi_deg)
    phi, psi = math.radians(phi_deg), math.radians(psi_deg)
    denom = 1.0 - math.sin(phi) * math.sin(psi)
    tan_star = math.sin(phi) * math.cos(psi) / denom
    return {"cohesion_pa": c_pa * math.cos(phi) * math.cos(psi) / denom,
            "friction_angle_deg": math.degrees(math.atan(tan_star))}


def prandtl_mechanism_extent(phi_deg, diameter_m):
    """Plane-strain Prandtl mechanism under a footing of width B: its deepest point below the
    base and how far it reaches at the surface from the footing's axis (m)."""
    _check("friction_angle_deg", phi_deg, 0.0, 89.9)
    _check("diameter_m", diameter_m, 0.0, 100.0, lo_open=True)
    phi = math.radians(phi_deg)
    t = math.tan(phi)
    r0 = 0.5 * diameter_m / math.cos(math.pi / 4 + phi / 2)
    depth = r0 * math.exp((math.pi / 4 + phi / 2) * t) * math.cos(phi)
    r1 = r0 * math.exp(0.5 * math.pi * t)
    reach = 0.5 * diameter_m + 2.0 * r1 * math.cos(math.pi / 4 - phi / 2)
    return {"depth_m": depth, "surface_reach_from_axis_m": reach, "r0_m": r0, "r1_m": r1}
