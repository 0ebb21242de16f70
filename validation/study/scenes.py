"""The scene keys the study needs, read from a scene file or a run's scene.resolved.yaml.

Defaults are those of data/scenes/README.md (a resolved scene has every key written out; a
shipped scene may leave keys out). Only what the study uses is read: the loader of the program
(`sph validate`) remains the judge of whether a scene is valid.
"""

import dataclasses
import math

from verification.common import yaml_io

# data/scenes/README.md defaults
_MATERIAL_DEFAULTS = {"density_kg_m3": 1202.0, "youngs_modulus_pa": 3.0e6, "poisson_ratio": 0.33,
                      "friction_angle_deg": 40.0, "cohesion_pa": 700.0}
_BODY_DEFAULTS = {"shape": "cylinder", "diameter_m": 0.083, "height_m": 0.15, "mass_kg": 1.5,
                  "initial_gap_m": 0.010, "velocity_m_s": [0.0, 0.0, -4.0], "motion": "vertical"}


class SceneError(ValueError):
    """A scene file that cannot be read for the study; the message names the file and key."""


@dataclasses.dataclass
class Body:
    name: str
    shape: str
    diameter_m: float
    height_m: float
    mass_kg: float
    initial_gap_m: float
    velocity_m_s: tuple
    motion: str

    @property
    def radius_m(self):
        return 0.5 * self.diameter_m

    @property
    def speed_down_m_s(self):
        """Landing velocity v0 = -v_z (m/s, positive downward)."""
        return -float(self.velocity_m_s[2])


@dataclasses.dataclass
class Scene:
    path: str
    name: str
    dp_m: float
    h_ratio: float
    bed_size_m: tuple
    gravity_m_s2: float
    end_time_s: float
    material: dict
    bodies: list
    doc: dict = None       # the parsed YAML document
    checks: dict = dataclasses.field(default_factory=dict)   # {dotted key: value}: keys a
    #   study overrode (validation/study/overrides.py), compared by differences() as well

    @property
    def body(self):
        """The first body (the study's cases have one), or None for a soil-only scene."""
        return self.bodies[0] if self.bodies else None

    @property
    def sound_speed_m_s(self):
        """c_s = sqrt((K + 4G/3)/rho) (SPEC section 1) from the scene's material."""
        e, nu, rho = (self.material[k] for k in ("youngs_modulus_pa", "poisson_ratio",
                                                  "density_kg_m3"))
        g = e / (2 * (1 + nu))
        k = e / (3 * (1 - 2 * nu))
        return math.sqrt((k + 4 * g / 3) / rho)

    def role(self):
        """impact (a free cylinder), hemisphere (a hemisphere-nosed body) or plate_sinkage (a
        body with motion: prescribed); None for a soil-only scene."""
        b = self.body
        if b is None:
            return None
        if b.motion == "prescribed":
            return "plate_sinkage"
        if b.shape == "hemisphere_nosed":
            return "hemisphere"
        return "impact"


def _num(value, where):
    if isinstance(value, bool):
        raise SceneError(f"{where}: expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError) as err:
        raise SceneError(f"{where}: expected a number, got {value!r}") from err
    if not math.isfinite(x):
        raise SceneError(f"{where}: must be a finite number, got {value!r}")
    return x


def parse_scene(doc, path):
    """Scene from a parsed YAML mapping; path names the file in messages."""
    if not isinstance(doc, dict):
        raise SceneError(f"{path}: not a YAML mapping (a scene file is one)")
    try:
        numerics = doc.get("numerics") or {}
        domain = doc.get("domain") or {}
        run = doc.get("run") or {}
        if "particle_spacing_m" not in numerics:
            raise SceneError(f"{path}: numerics.particle_spacing_m: required key is missing")
        dp = _num(numerics["particle_spacing_m"], f"{path}: numerics.particle_spacing_m")
        h_ratio = _num(numerics.get("smoothing_length_ratio", 1.7),
                       f"{path}: numerics.smoothing_length_ratio")
        gravity = _num(numerics.get("gravity_m_s2", 9.81), f"{path}: numerics.gravity_m_s2")
        if "bed_size_m" not in domain:
            raise SceneError(f"{path}: domain.bed_size_m: required key is missing")
        bed = tuple(_num(v, f"{path}: domain.bed_size_m") for v in domain["bed_size_m"])
        if len(bed) != 3:
            raise SceneError(f"{path}: domain.bed_size_m: expected [x, y, z]")
        end_time = (_num(run["end_time_s"], f"{path}: run.end_time_s") if "end_time_s" in run
                    else float("nan"))
        material = dict(_MATERIAL_DEFAULTS)
        for k, v in (doc.get("material") or {}).items():
            if k in _MATERIAL_DEFAULTS:
                material[k] = _num(v, f"{path}: material.{k}")
        bodies = []
        for i, b in enumerate(doc.get("bodies") or []):
            where = f"{path}: bodies[{i}]"
            if not isinstance(b, dict) or "name" not in b:
                raise SceneError(f"{where}: a body is a mapping with a name")
            v = dict(_BODY_DEFAULTS)
            v.update(b)
            vel = tuple(_num(x, where + ".velocity_m_s") for x in v["velocity_m_s"])
            if len(vel) != 3:
                raise SceneError(f"{where}.velocity_m_s: expected [vx, vy, vz]")
            bodies.append(Body(
                name=str(v["name"]), shape=str(v["shape"]),
                diameter_m=_num(v["diameter_m"], where + ".diameter_m"),
                height_m=_num(v["height_m"], where + ".height_m"),
                mass_kg=_num(v["mass_kg"], where + ".mass_kg"),
                initial_gap_m=_num(v["initial_gap_m"], where + ".initial_gap_m"),
                velocity_m_s=vel, motion=str(v["motion"])))
    except (TypeError, AttributeError) as err:
        raise SceneError(f"{path}: malformed scene ({err})") from err
    return Scene(path=path, name=str(doc.get("name", "")), dp_m=dp, h_ratio=h_ratio,
                 bed_size_m=bed, gravity_m_s2=gravity, end_time_s=end_time,
                 material=material, bodies=bodies, doc=doc)


def load_scene(path):
    """Scene from a YAML file (a scene or a run's scene.resolved.yaml)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as err:
        raise SceneError(f"{path}: cannot be read ({err.strerror})") from err
    try:
        doc = yaml_io.loads(text, path)
    except yaml_io.YamlError as err:
        raise SceneError(f"{path}: not valid YAML ({err.where()})") from err
    return parse_scene(doc, path)


def differences(a, b, rel_tol=1e-9):
    """The study-relevant keys whose values differ between two scenes (e.g. the study's scene
    file and a run's scene.resolved.yaml): name, dp, h/dp, bed, gravity, end time, material,
    the first body's shape, motion, diameter, height, mass, gap and velocity, and every key of
    a.checks (the keys a study file overrides, e.g. numerics.boundary_treatment): b's value
    there must match (overrides.same)."""
    def close(x, y):
        return abs(x - y) <= rel_tol * max(1.0, abs(x), abs(y))
    out = []
    if a.name != b.name:
        out.append("name")
    for key in ("dp_m", "h_ratio", "gravity_m_s2", "end_time_s"):
        x, y = getattr(a, key), getattr(b, key)
        if not (math.isnan(x) and math.isnan(y)) and not close(x, y):
            out.append(key)
    if len(a.bed_size_m) != len(b.bed_size_m) or not all(
            close(x, y) for x, y in zip(a.bed_size_m, b.bed_size_m)):
        out.append("bed_size_m")
    for k in a.material:
        if not close(a.material[k], b.material.get(k, float("nan"))):
            out.append(f"material.{k}")
    if (a.body is None) != (b.body is None):
        out.append("bodies")
    elif a.body is not None:
        for key in ("shape", "motion"):
            if getattr(a.body, key) != getattr(b.body, key):
                out.append(f"bodies[0].{key}")
        for key in ("diameter_m", "height_m", "mass_kg", "initial_gap_m"):
            if not close(getattr(a.body, key), getattr(b.body, key)):
                out.append(f"bodies[0].{key}")
        if not all(close(x, y) for x, y in zip(a.body.velocity_m_s, b.body.velocity_m_s)):
            out.append("bodies[0].velocity_m_s")
    if a.checks:
        from . import overrides
        for key, want in a.checks.items():
            try:
                got = overrides.lookup(b.doc, key)
            except (KeyError, overrides.OverrideError):
                got = KeyError
            if got is KeyError or not overrides.same(want, got):
                if key not in out:
                    out.append(key)
    return out
