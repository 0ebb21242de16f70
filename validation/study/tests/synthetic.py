"""Synthetic histories with known answers and run directories in the docs/OUTPUTS.md layout.

The damped oscillator (the "footpad" of the tests): depth x below first contact obeys
    m x'' = m g - k x - c x',  x(0) = 0, x'(0) = v0 > 0 (downward),
so x(t) = x_eq + exp(-s t)(A cos(wd t) + B sin(wd t)), x_eq = m g / k, s = c / (2 m),
wd = sqrt(k/m - s^2), A = -x_eq, B = (v0 + s A) / wd. Its velocity
    x'(t) = exp(-s t)(P cos(wd t) - Q sin(wd t)),  P = wd B - s A,  Q = s B + wd A,
first vanishes at t* = atan2(P, Q) / wd (taken in (0, pi/wd]): the first stop, closed form.
"""

import json
import math
import os

import numpy as np

from verification.common import run_markers as markers


class Oscillator:
    def __init__(self, m=1.5, k=2.0e5, c=300.0, v0=3.0, g=9.81):
        self.m, self.k, self.c, self.v0, self.g = m, k, c, v0, g
        self.s = c / (2 * m)
        self.wd = math.sqrt(k / m - self.s ** 2)
        self.x_eq = m * g / k
        self.A = -self.x_eq
        self.B = (v0 + self.s * self.A) / self.wd

    def depth(self, t):
        t = np.asarray(t, dtype=float)
        return self.x_eq + np.exp(-self.s * t) * (self.A * np.cos(self.wd * t) +
                                                  self.B * np.sin(self.wd * t))

    def velocity(self, t):
        """dx/dt, positive downward."""
        t = np.asarray(t, dtype=float)
        p = self.wd * self.B - self.s * self.A
        q = self.s * self.B + self.wd * self.A
        return np.exp(-self.s * t) * (p * np.cos(self.wd * t) - q * np.sin(self.wd * t))

    def force(self, t):
        """Soil force on the body (up positive): k x + c x'."""
        return self.k * self.depth(t) + self.c * self.velocity(t)

    def first_stop(self):
        p = self.wd * self.B - self.s * self.A
        q = self.s * self.B + self.wd * self.A
        t = math.atan2(p, q) / self.wd
        while t <= 0:
            t += math.pi / self.wd
        return t


HEADER_COLUMNS = [
    ("time_s", "s", "impact time"), ("run_time_s", "s", "time since the start of the run"),
    ("step", "1", "time step index"), ("dt_s", "s", "last time step"),
]
BODY_COLUMNS = [
    ("com_x_m", "m"), ("com_y_m", "m"), ("com_z_m", "m"), ("lowest_z_m", "m"),
    ("velocity_x_m_s", "m/s"), ("velocity_y_m_s", "m/s"), ("velocity_z_m_s", "m/s"),
    ("acceleration_z_m_s2", "m/s^2"), ("axial_force_n", "N"), ("force_x_n", "N"),
    ("force_y_n", "N"), ("penetration_depth_m", "m"), ("displacement_from_start_m", "m"),
]
ENERGY = ["kinetic_soil_j", "kinetic_bodies_j", "gravitational_j", "elastic_j",
          "plastic_dissipated_j", "viscous_dissipated_j", "artificial_stress_work_j",
          "damping_removed_j", "drive_work_j", "energy_balance_error_j", "momentum_z_kg_m_s",
          "max_speed_m_s"]


def timeseries_text(cols, body="footpad"):
    """A timeseries.csv text from a dict of arrays (missing columns are zeros)."""
    n = len(cols["time_s"])
    names = [c for c, _, _ in HEADER_COLUMNS] + [f"{body}_{c}" for c, _ in BODY_COLUMNS] + ENERGY
    lines = [f"# {c} [{u}]: {d}" for c, u, d in HEADER_COLUMNS]
    lines += [f"# {body}_{c} [{u}]: {body}: {c}" for c, u in BODY_COLUMNS]
    lines += [f"# {c} [J]: {c}" for c in ENERGY]
    lines.append(",".join(names))
    data = np.column_stack([np.asarray(cols.get(c, np.zeros(n)), dtype=float) for c in names])
    lines += [",".join(repr(float(v)) for v in row) for row in data]
    return "\n".join(lines) + "\n"


def oscillator_columns(osc, gap=0.002, surface=0.1, dt=1e-5, t_end=0.03, body="footpad"):
    """Time-series columns of the oscillator released `gap` above the surface at speed v0
    (free flight at constant v0 until contact: the test's stand-in for the air gap)."""
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    t_c = gap / osc.v0
    tau = t - t_c
    before = tau < 0
    depth = np.where(before, -gap + osc.v0 * t, osc.depth(np.maximum(tau, 0)))
    vel_down = np.where(before, osc.v0, osc.velocity(np.maximum(tau, 0)))
    force = np.where(before, 0.0, osc.force(np.maximum(tau, 0)))
    lowest = surface - depth
    cols = {"time_s": t, "run_time_s": t, "step": np.arange(len(t)), "dt_s": np.full(len(t), dt),
            f"{body}_com_z_m": lowest + 0.075, f"{body}_lowest_z_m": lowest,
            f"{body}_velocity_z_m_s": -vel_down, f"{body}_axial_force_n": force,
            f"{body}_penetration_depth_m": depth,
            f"{body}_displacement_from_start_m": depth + gap,
            "kinetic_bodies_j": 0.5 * osc.m * vel_down ** 2,
            "gravitational_j": -osc.m * osc.g * (depth + gap)}
    return cols, t_c


def summary(name, body="footpad", commit="abc123def456", peak=(100.0, 0.004),
            depth=(0.01, 0.006), final=0.009, engine="cpu-reference"):
    return {
        "bodies": [{"name": body, "peak_axial_force_n": peak[0], "peak_axial_force_time_s": peak[1],
                    "max_penetration_depth_m": depth[0], "max_penetration_depth_time_s": depth[1],
                    "max_displacement_from_start_m": depth[0] + 0.002,
                    "final_penetration_depth_m": final, "final_velocity_z_m_s": 0.0}],
        "build": {"git_commit": commit, "version": "0.1.0", "build_type": "Release",
                  "compiler": "gcc", "hostname": "testhost"},
        "derived": {"bed_surface_z_m": 0.1, "smoothing_length_m": 0.0085,
                    "sound_speed_m_s": 60.81},
        "energy": {"balance_error_relative": 0.01, "reference_j": 6.75,
                   "balance_error_definition": "test"},
        "engine": {"name": engine, "precision": "float64", "device": "CPU, 2 OpenMP threads",
                   "selection": "cpu: requested"},
        "particles": {"total": 1000, "soil": 800, "wall": 150, "body": 50},
        "performance": {"wall_seconds": 1.5, "particle_steps_per_second": 1e5},
        "scene": {"name": name, "file": "x.yaml", "resolved": "scene.resolved.yaml"},
        "steps": {"total": 100, "impact": 100, "min_dt_s": 1e-5, "max_dt_s": 1e-5},
        "time": {"end_time_s": 0.03, "settling_s": 0.0},
    }


def scene_yaml(name, mass=1.5, v=3.0, dp=0.005, bed=(0.2, 0.2, 0.1), end=0.03,
               motion="vertical", shape="cylinder", diameter=0.083, gap=0.002, body="footpad",
               height=0.15):
    return (f"name: {name}\nnumerics:\n  particle_spacing_m: {dp}\ndomain:\n  bed_size_m: "
            f"[{bed[0]}, {bed[1]}, {bed[2]}]\nbodies:\n  - name: {body}\n    shape: {shape}\n"
            f"    diameter_m: {diameter}\n    height_m: {height}\n    mass_kg: {mass}\n"
            f"    initial_gap_m: {gap}\n    velocity_m_s: [0, 0, {-v}]\n    motion: {motion}\n"
            f"run:\n  end_time_s: {end}\n")


def write_run(run_dir, scene_text, summary_doc=None, ts_text=None, failed=None, running=False,
              incomplete=False):
    """A run directory in the docs/OUTPUTS.md layout (no snapshots)."""
    os.makedirs(run_dir, exist_ok=True)
    with open(os.path.join(run_dir, "scene.resolved.yaml"), "w") as f:
        f.write(scene_text)
    if ts_text is not None:
        name = "timeseries.csv.incomplete" if incomplete else "timeseries.csv"
        with open(os.path.join(run_dir, name), "w") as f:
            f.write(ts_text)
    if failed:
        with open(markers.path(run_dir, markers.FAILED), "w") as f:
            f.write(failed + "\n")
    if running:
        open(markers.path(run_dir, markers.RUNNING), "w").close()
    if summary_doc is not None:
        with open(os.path.join(run_dir, "summary.json"), "w") as f:
            json.dump(summary_doc, f)
