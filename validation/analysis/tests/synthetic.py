"""Synthetic particle sets and run directories with known answers, for the tests.

write_snapshot writes the exact layout of docs/OUTPUTS.md / sph::io::SnapshotWriter (dataset
names, shapes, dtypes and attributes as in a real snapshot: position/velocity float64 N x 3,
density float64, stress float64 N x 9, plastic_strain float64, kind uint8, body_id int32,
particle_id int64, connectivity int64; file attributes time_s, step, particle_count,
kind_values, stress_layout; a `unit` attribute on every dataset). write_run adds
scene.resolved.yaml (in the scene writer's format), summary.json, timeseries.csv and
snapshots.xdmf.
"""

import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

import h5py

RHO0 = 1202.0
G = 9.81


def lattice(dp, lo, hi):
    """Cell-centred cubic lattice of spacing dp filling the box lo..hi (3-vectors): points
    lo + (i + 1/2) dp inside the box."""
    axes = [lo[d] + dp * (np.arange(int(round((hi[d] - lo[d]) / dp))) + 0.5) for d in range(3)]
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([a.ravel() for a in g], axis=1)


def bed_below(dp, bed, surface_fn):
    """Lattice nodes of the bed [0, Lx] x [0, Ly] x [0, 2 Lz] below the surface z = S(x, y):
    every node with z < S(x, y). surface_fn(x, y) -> S (arrays)."""
    pts = lattice(dp, (0.0, 0.0, 0.0), (bed[0], bed[1], 2.0 * bed[2]))
    return pts[pts[:, 2] < surface_fn(pts[:, 0], pts[:, 1])]


def write_snapshot(path, position, kind, body_id=None, plastic_strain=None, stress=None,
                   velocity=None, density=None, time_s=0.0, step=0):
    """One snapshot file in the exact format of docs/OUTPUTS.md."""
    n = len(position)
    kind = np.asarray(kind, dtype=np.uint8)
    if body_id is None:
        body_id = np.where(kind == 2, 0, -1)
    if plastic_strain is None:
        plastic_strain = np.zeros(n)
    if stress is None:
        stress = np.zeros((n, 9))
    if velocity is None:
        velocity = np.zeros((n, 3))
    if density is None:
        density = np.full(n, RHO0)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        def dset(name, data, dtype, unit):
            d = f.create_dataset(name, data=np.asarray(data, dtype=dtype))
            d.attrs["unit"] = unit
        dset("position", position, np.float64, "m")
        dset("velocity", velocity, np.float64, "m/s")
        dset("density", density, np.float64, "kg/m^3")
        dset("stress", stress, np.float64, "Pa")
        dset("plastic_strain", plastic_strain, np.float64, "1")
        dset("kind", kind, np.uint8, "1")
        dset("body_id", body_id, np.int32, "1")
        dset("particle_id", np.arange(n), np.int64, "1")
        dset("connectivity", np.arange(n), np.int64, "1")
        f.attrs["time_s"] = float(time_s)
        f.attrs["step"] = np.int64(step)
        f.attrs["particle_count"] = np.int64(n)
        f.attrs["kind_values"] = "0 soil, 1 wall, 2 body"
        f.attrs["stress_layout"] = ("row-major 3x3: xx xy xz yx yy yz zx zy zz (Pa, tension "
                                    "positive)")


def write_xdmf(run_dir, entries):
    """snapshots.xdmf naming entries = [(relative h5 path, time_s, step, n), ...], in the
    writer's layout (one Uniform grid per snapshot with Time, Information step, DataItems)."""
    grids = []
    for rel, t, step, n in entries:
        items = "".join(
            f'        <Attribute Name="{a}" AttributeType="Scalar" Center="Node">\n'
            f'          <DataItem Dimensions="{n}" NumberType="Float" Precision="8" '
            f'Format="HDF">{rel}:/{a}</DataItem>\n        </Attribute>\n'
            for a in ("density", "plastic_strain"))
        grids.append(
            f'      <Grid Name="{os.path.splitext(os.path.basename(rel))[0]}" '
            f'GridType="Uniform">\n        <Time Value="{t!r}"/>\n'
            f'        <Information Name="step" Value="{step}"/>\n'
            f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" '
            f'NodesPerElement="1">\n          <DataItem Dimensions="{n}" NumberType="Int" '
            f'Precision="8" Format="HDF">{rel}:/connectivity</DataItem>\n'
            f'        </Topology>\n        <Geometry GeometryType="XYZ">\n'
            f'          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" '
            f'Format="HDF">{rel}:/position</DataItem>\n        </Geometry>\n{items}'
            f'      </Grid>\n')
    text = ('<?xml version="1.0" encoding="utf-8"?>\n'
            '<!-- Written by sph::io::SnapshotWriter; rewritten after every snapshot. -->\n'
            '<Xdmf xmlns:xi="http://www.w3.org/2001/XInclude" Version="3.0">\n  <Domain>\n'
            '    <Grid Name="particles" GridType="Collection" CollectionType="Temporal">\n'
            + "".join(grids) + "    </Grid>\n  </Domain>\n</Xdmf>\n")
    with open(os.path.join(run_dir, "snapshots.xdmf"), "w", encoding="utf-8") as f:
        f.write(text)


RESOLVED_SCENE = """\
# Resolved scene: every key, defaults filled (key reference: data/scenes/README.md).
name: {name}
material:
  density_kg_m3: 1202.0
  youngs_modulus_pa: 3.0e+06
  poisson_ratio: 0.33
  friction_angle_deg: 40.0
  cohesion_pa: 700.0
  dilatancy_angle_deg: 0.0
  dp_matching: triaxial_compression
numerics:
  particle_spacing_m: {dp!r}
  smoothing_length_ratio: 1.7
  kernel: hyperbolic
  cfl_number: 0.2
  force_time_step_factor: 1.0
  integrator: kick_drift_kick
  artificial_viscosity: {{alpha: 0.1, beta: 0.0}}
  artificial_stress: {{epsilon: 0.3, exponent: 2.25}}
  gravity_m_s2: 9.81
  neighbour_search: cell_list
initial_state:
  k0: jaky  # K0 = 0.357212
  settling: {{duration_s: 0.0, damping_per_s: 200.0}}
domain:
  bed_size_m: [{bx!r}, {by!r}, {bz!r}]
  wall_layers: auto  # resolves to 4
{bodies}run:
  end_time_s: 0.004
  timeseries_every_steps: 1
  snapshot_every_steps: 0
  max_steps: 0
  progress_every_seconds: 2
"""

BODY_BLOCK = """\
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: {diameter!r}
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.002
    position_xy_m: [{px!r}, {py!r}]
    velocity_m_s: [0.0, 0.0, -4.0]
    angular_velocity_rad_s: [0.0, 0.0, 0.0]
    motion: {motion}
    particle_layers: auto  # resolves to 4
"""

TIMESERIES_HEADER = """\
# time_s [s]: impact time (0 at release of the bodies; negative during settling)
# step [1]: time step index
# footpad_com_x_m [m]: footpad: centre-of-mass x
# footpad_com_y_m [m]: footpad: centre-of-mass y
# footpad_com_z_m [m]: footpad: centre-of-mass z
# footpad_lowest_z_m [m]: footpad: lowest point of the body, z
# footpad_velocity_z_m_s [m/s]: footpad: velocity z
# footpad_penetration_depth_m [m]: footpad: depth of the lowest point below the undisturbed bed surface, z_surface - z_lowest (SPEC 3; negative while above the surface)
time_s,step,footpad_com_x_m,footpad_com_y_m,footpad_com_z_m,footpad_lowest_z_m,footpad_velocity_z_m_s,footpad_penetration_depth_m
"""


def write_run(run_dir, dp, bed, snapshots, name="synthetic", body_xy=None, diameter=0.083,
              lowest_z=None, motion="vertical", contact_xy=None):
    """A finished run directory. snapshots: list of dicts of write_snapshot keyword arguments
    (position, kind, ...; time_s and step too). body_xy None: a soil-only scene. The time
    series has two rows: the release (body 2 mm above the surface, com at body_xy) and the
    end (lowest point lowest_z, com at contact_xy, default body_xy)."""
    os.makedirs(os.path.join(run_dir, "snapshots"), exist_ok=True)
    bodies = "bodies: []\n" if body_xy is None else BODY_BLOCK.format(
        diameter=diameter, px=body_xy[0], py=body_xy[1], motion=motion)
    with open(os.path.join(run_dir, "scene.resolved.yaml"), "w", encoding="utf-8") as f:
        f.write(RESOLVED_SCENE.format(name=name, dp=dp, bx=bed[0], by=bed[1], bz=bed[2],
                                      bodies=bodies))
    entries = []
    for k, s in enumerate(snapshots):
        rel = f"snapshots/snapshot_{k:06d}.h5"
        write_snapshot(os.path.join(run_dir, rel), **s)
        entries.append((rel, s.get("time_s", 0.0), s.get("step", 0), len(s["position"])))
    write_xdmf(run_dir, entries)
    summary = {"derived": {"bed_surface_z_m": bed[2]},
               "steps": {"total": entries[-1][2] if entries else 0},
               "scene": {"name": name, "resolved": "scene.resolved.yaml"}}
    with open(os.path.join(run_dir, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f)
    with open(os.path.join(run_dir, "timeseries.csv"), "w", encoding="utf-8") as f:
        f.write(TIMESERIES_HEADER)
        if body_xy is not None:
            lz = bed[2] if lowest_z is None else lowest_z
            cx, cy = body_xy if contact_xy is None else contact_xy
            f.write(f"0,0,{body_xy[0]},{body_xy[1]},{bed[2] + 0.027},{bed[2] + 0.002},-4,"
                    f"-0.002\n")
            f.write(f"0.004,95,{cx},{cy},{lz + 0.025},{lz},-0.3,{bed[2] - lz}\n")
    return run_dir


def spherical_cap_depression(r, depth, radius):
    """Depth below the surface of a spherical cap of the given depth and radius at the
    surface (0 outside)."""
    rs = (radius**2 + depth**2) / (2.0 * depth)
    d = depth - (rs - np.sqrt(np.maximum(rs**2 - r**2, 0.0)))
    return np.where(r < radius, d, 0.0)


def gaussian_rim(r, height, r_rim, width):
    """A raised annulus: height * exp(-((r - r_rim)/width)^2)."""
    return height * np.exp(-(((r - r_rim) / width) ** 2))
