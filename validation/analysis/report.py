"""The whole crater / failure-surface analysis of one snapshot, as written to crater.json.

Steps (each module's docstring holds its definitions):
  1. impact axis: for `motion: vertical` the body's position_xy_m from scene.resolved.yaml
     (the axis of its whole path); for other motions its centre of mass (x, y) from
     timeseries.csv at first contact (first row with penetration depth >= 0), else
     position_xy_m; for a soil-only scene the bed centre. The mid-plane is y = y_axis.
  2. blocks.py on the soil inside the cylinder r <= min(r_max, 1.5 body diameters) around the
     axis (r_max: the largest full circle inside the bed) and z >= z_s - (max(penetration, 0)
     + body diameter + 2 dp) (soil-only scene: r <= r_max, z >= z_s - Lz/4 - 2 dp);
  3. crater.py on the soil without the detached clusters' particles (the bulk's surface), the
     body's particles marking the columns under it;
  4. midplane.py: eps_p and the stress measures interpolated onto the mid-plane grid;
  5. failure_surface.py on eps_p; stress_slice.py's min/max of each measure.
"""

import dataclasses
import os

import numpy as np

from . import blocks as blocks_mod
from . import crater as crater_mod
from . import failure_surface as fs_mod
from . import stress_slice
from .snapshots import BODY, SOIL

SCHEMA = "sph-analysis/crater 1"
BLOCK_REGION_OVER_DIAMETER = 1.5


@dataclasses.dataclass
class Analysis:
    """Everything computed for one snapshot (kept for the plots) and its JSON form."""
    data: dict
    profile: object
    crater: object
    plane: object
    failure: object
    blocks: object
    soil_pos: np.ndarray
    body_pos: np.ndarray
    axis_xy: tuple
    z_surface: float
    dp: float


def _body_particles(snap, body):
    kind = snap["kind"]
    if body is None:
        return np.empty((0, 3))
    sel = (kind == BODY) & (snap["body_id"] == body.index)
    return snap["position"][sel]


def analyze_snapshot(run, snapshot=-1, body_name=None, level=fs_mod.DEFAULT_LEVEL,
                     grid_spacing=None, kernel_h=None, rim_min_height=None, urn_margin=None,
                     link=None, block_min_size=blocks_mod.DEFAULT_BLOCK_MIN_SIZE):
    """Runs steps 1-5 of the module docstring on run.snapshot(snapshot) (default: the last)."""
    scene = run.scene
    snap = run.snapshot(snapshot)
    dp = scene.dp_m
    z_s = scene.bed_surface_z_m
    body = scene.body(body_name)
    kind = snap["kind"]
    pos = snap["position"]
    soil_pos = pos[kind == SOIL]
    if len(soil_pos) == 0:
        raise ValueError(f"{snap.path}: no soil particles")
    body_pos = _body_particles(snap, body)
    contact = (run.timeseries.body_at_contact(body.name)
               if body is not None and run.timeseries is not None else None)
    if body is not None and (body.motion == "vertical" or contact is None):
        axis = tuple(body.position_xy_m)
        axis_source = (f"scene.resolved.yaml bodies[{body.index}].position_xy_m "
                       f"('{body.name}', motion {body.motion})")
    elif body is not None:
        axis = contact["xy_m"]
        axis_source = (f"timeseries.csv {body.name}_com_x_m/_com_y_m at first contact "
                       f"(t = {contact['time_s']:.6g} s; motion {body.motion})")
    else:
        axis = (scene.bed_size_m[0] / 2, scene.bed_size_m[1] / 2)
        axis_source = "bed centre (soil-only scene)"

    body_info = None
    penetration = 0.0
    if body is not None:
        ts = run.timeseries.body_final(body.name) if run.timeseries is not None else None
        body_info = {"name": body.name, "shape": body.shape, "diameter_m": body.diameter_m,
                     "timeseries_final": ts}
        if len(body_pos):
            lowest = float(body_pos[:, 2].min() - 0.5 * dp)
            penetration = z_s - lowest
            body_info.update({
                "particles_in_snapshot": int(len(body_pos)),
                "lowest_z_m": lowest,
                "lowest_z_definition": "lowest body particle z - dp/2 (particles sit dp/2 "
                                       "inside the body surface)",
                "penetration_depth_m": penetration,
                "centroid_m": [float(v) for v in body_pos.mean(axis=0)]})

    r_max = crater_mod.full_circle_radius(axis, scene.bed_size_m)
    region_r = min(r_max, BLOCK_REGION_OVER_DIAMETER * body.diameter_m) if body else r_max
    depth_reach = max(penetration, 0.0) + (body.diameter_m if body else 0.25 * scene.bed_size_m[2])
    region_z_min = z_s - depth_reach - 2.0 * dp
    blk = blocks_mod.find_blocks(soil_pos, dp, axis, body_pos=body_pos, link=link,
                                 block_min_size=block_min_size, region_radius=region_r,
                                 region_z_min=region_z_min)
    bulk_soil = soil_pos[~blk.detached_mask(len(soil_pos))]
    _, prof, met = crater_mod.analyze_crater(bulk_soil, dp, axis, scene.bed_size_m, z_s,
                                             body_pos=body_pos, r_max=r_max,
                                             rim_min_height=rim_min_height)
    blocks_mod.annotate_with_profile(blk, prof, dp)

    plane = stress_slice.stress_plane(snap, scene, axis[1], spacing=grid_spacing, h=kernel_h)
    fail = fs_mod.analyze_failure_surface(plane, axis[0], z_s, dp, level=level,
                                          urn_margin=urn_margin)

    data = {
        "schema": SCHEMA,
        "run_dir": os.path.abspath(run.run_dir),
        "scene": scene.name,
        "snapshot": {"file": os.path.relpath(snap.path, run.run_dir), "time_s": snap.time_s,
                     "step": snap.step,
                     "is_last": os.path.abspath(snap.path) == os.path.abspath(
                         run.snapshots[-1].path)},
        "particle_spacing_m": dp,
        "bed_size_m": list(scene.bed_size_m),
        "bed_surface_z_m": z_s,
        "bed_surface_source": scene.bed_surface_source,
        "axis_xy_m": [float(axis[0]), float(axis[1])],
        "axis_source": axis_source,
        "body": body_info,
        "profile": prof.to_dict(),
        "crater": met.to_dict(),
        "failure_surface": fail.to_dict(),
        "blocks": blk.to_dict(),
        "stress_midplane": stress_slice.summarize(plane),
        "midplane_grid": {"y_plane_m": plane.y_plane, "spacing_m": plane.spacing,
                          "kernel": "cubic spline (M4), Shepard-normalised, soil only",
                          "h_m": plane.h, "nx": int(len(plane.x)), "nz": int(len(plane.z))},
        "definitions": DEFINITIONS,
    }
    return Analysis(data=data, profile=prof, crater=met, plane=plane, failure=fail, blocks=blk,
                    soil_pos=soil_pos, body_pos=body_pos, axis_xy=axis, z_surface=z_s, dp=dp)


DEFINITIONS = {
    "depths": "positive downward from the undisturbed bed surface z_s "
              "(summary.json derived.bed_surface_z_m)",
    "column_surface": "per dp x dp column aligned with the initial lattice: highest soil "
                      "particle + dp/2; in columns holding body particles only soil below the "
                      "body's bottom counts; particles of detached clusters are left out",
    "profile": "z(r): mean column surface in radial bins of width dp around the impact axis, "
               "out to the largest full circle inside the bed",
    "crater_depth": "z_s - lowest point of z(r); has_crater false when not more than dp/4",
    "rim_to_rim_width": "2 x radius of the maximum of z(r) outward of the lowest point, if it "
                        "stands more than dp/4 above z_s and z(r) comes down again by more "
                        "than dp/4 before r_max; else None",
    "failure_surface": "eps_p = level contour of the SPH-interpolated (cubic spline, h = dp, "
                       "grid dp/2) plastic strain in the plane y = y_axis; zone = eps_p >= "
                       "level, small components dropped",
    "opening": "top of the zone = highest grid row where it has nodes on both sides of the "
               "axis; opening width = largest outer extent of the zone from that row down to "
               "dp below it",
    "classification": "urn if (max width at or below the opening) - (opening width) > 2 dp, "
                      "else bowl",
    "failure_depth": "z_s - lowest level crossing of the zone",
    "blocks": "connected clusters of soil particles linked at <= 1.5 dp; the largest is the "
              "bulk, every other cluster is detached; blocks = detached clusters of >= 8 "
              "particles",
    "stress": "sigma_zz, mean stress tr(sigma)/3 (tension +), von Mises sqrt(3 J2), "
              "interpolated like eps_p",
}
