"""timeseries.csv of a run (docs/OUTPUTS.md): a `#` comment block naming every column as
`# name [unit]: description`, one header line, then one row per output step.

`read(path)` returns a TimeSeries: float columns by name, their units and descriptions, and
`body(name)` with the per-body columns under short names. Problems raise TimeSeriesError naming
the file (and the line where one is at fault).
"""

import csv
import dataclasses
import math
import os
import re

import numpy as np

_HEADER_RE = re.compile(r"^#\s*(\S+)\s*\[([^\]]*)\]\s*:?\s*(.*)$")
#: per-body column suffixes (docs/OUTPUTS.md) -> short names in TimeSeries.body()
BODY_COLUMNS = {
    "com_z_m": "com_z", "lowest_z_m": "lowest_z", "velocity_z_m_s": "velocity_z",
    "acceleration_z_m_s2": "acceleration_z", "axial_force_n": "axial_force",
    "penetration_depth_m": "depth", "displacement_from_start_m": "displacement",
}
ENERGY_COLUMNS = ("kinetic_soil_j", "kinetic_bodies_j", "gravitational_j", "elastic_j",
                  "plastic_dissipated_j", "viscous_dissipated_j", "artificial_stress_work_j",
                  "damping_removed_j", "drive_work_j", "energy_balance_error_j")


class TimeSeriesError(ValueError):
    """A time-series file that cannot be used; the message names the file."""


@dataclasses.dataclass
class TimeSeries:
    path: str
    columns: dict          # name -> 1-D float array
    units: dict            # name -> unit text from the # header ('' when not declared)
    descriptions: dict

    def __len__(self):
        return len(self.columns["time_s"])

    @property
    def time(self):
        return self.columns["time_s"]

    def bodies(self):
        """Body names, in column order (each has a `<name>_axial_force_n` column)."""
        suffix = "_axial_force_n"
        return [c[:-len(suffix)] for c in self.columns if c.endswith(suffix)]

    def has(self, name):
        return name in self.columns

    def body(self, name):
        """Dict of the body's columns under short names (com_z, lowest_z, velocity_z,
        acceleration_z, axial_force, depth, displacement) plus 'time'; raises
        TimeSeriesError when a column is missing."""
        out = {"time": self.time}
        for suffix, short in BODY_COLUMNS.items():
            col = f"{name}_{suffix}"
            if col not in self.columns:
                raise TimeSeriesError(f"{self.path}: no column '{col}' (body '{name}'; bodies "
                                      f"in the file: {', '.join(self.bodies()) or 'none'})")
            out[short] = self.columns[col]
        return out

    def energy(self):
        """The energy columns present (J), by name."""
        return {k: self.columns[k] for k in ENERGY_COLUMNS if k in self.columns}


def parse(lines, path="timeseries.csv"):
    """TimeSeries from the lines of a timeseries.csv."""
    units, descriptions = {}, {}
    header, rows, header_line = None, [], 0
    for lineno, line in enumerate(lines, 1):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            m = _HEADER_RE.match(s)
            if m:
                units[m.group(1)] = m.group(2)
                descriptions[m.group(1)] = m.group(3)
            continue
        fields = next(csv.reader([s]))
        if header is None:
            header, header_line = [f.strip() for f in fields], lineno
            if len(set(header)) != len(header):
                raise TimeSeriesError(f"{path}: line {lineno}: repeated column names")
            continue
        if len(fields) != len(header):
            raise TimeSeriesError(f"{path}: line {lineno}: {len(fields)} fields, the header "
                                  f"(line {header_line}) names {len(header)} columns")
        try:
            rows.append([float(x) for x in fields])
        except ValueError as err:
            raise TimeSeriesError(f"{path}: line {lineno}: not a number ({err})") from err
    if header is None:
        raise TimeSeriesError(f"{path}: no column header line")
    if "time_s" not in header:
        raise TimeSeriesError(f"{path}: no 'time_s' column (header line {header_line})")
    values = np.array(rows, dtype=float).reshape(len(rows), len(header))
    for name in header:
        units.setdefault(name, "")
        descriptions.setdefault(name, "")
    t = values[:, header.index("time_s")]
    if len(t) > 1 and np.any(np.diff(t) < 0):
        k = int(np.flatnonzero(np.diff(t) < 0)[0])
        raise TimeSeriesError(f"{path}: time_s decreases after row {k + 1} "
                              f"({t[k]!r} -> {t[k + 1]!r})")
    return TimeSeries(path=path, columns={h: values[:, i] for i, h in enumerate(header)},
                      units=units, descriptions=descriptions)


def read(path):
    """TimeSeries from a file (a run's timeseries.csv)."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
    except OSError as err:
        raise TimeSeriesError(f"{path}: cannot be read ({err.strerror})") from err
    return parse(lines, path)


def read_run(run_dir):
    """TimeSeries of a run directory (its timeseries.csv), or None when there is none."""
    path = os.path.join(run_dir, "timeseries.csv")
    return read(path) if os.path.isfile(path) else None


def interp(t, y, at):
    """y at time `at` by linear interpolation (NaN outside [t0, tN])."""
    if len(t) == 0 or not math.isfinite(at) or at < t[0] or at > t[-1]:
        return float("nan")
    return float(np.interp(at, t, y))
