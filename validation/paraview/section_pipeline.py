"""The vertical mid-plane section of a run's particles as a ParaView pipeline (pvpython only).

  reader (snapshots.xdmf) -> MergeBlocks (a decomposed run's ranks: one grid)
    -> Clip by the plane y = y_plane, normal +y: the particles with y >= y_plane are kept
       (Polyvertex cells: a particle is kept whole or not at all), seen from -y the cut face
       shows the particles next to the plane
    -> Threshold on `kind` (docs/OUTPUTS.md: 0 soil, 1 wall, 2 body): soil, walls, body apart;
       walls and bodies carry a stress too, only the soil is coloured
    -> soil: Calculator sigma_zz_kPa = stress_8 / 1000 (stress is the row-major 3x3 Cauchy
       stress, component 8 = zz, Pa, tension positive; fields.STRESS_ZZ_COMPONENT)

y_plane is the body axis (the scene's body position_xy_m[1]) unless asked otherwise.
"""

import dataclasses

from paraview import simple

from .fields import SIGMA_ZZ, STRESS_ZZ_COMPONENT

SOIL, WALL, BODY = 0, 1, 2


@dataclasses.dataclass
class Section:
    merged: object    # every particle, one grid
    clip: object      # every particle with y >= y_plane
    soil: object      # soil of the clip, with sigma_zz_kPa
    walls: object
    body: object
    y_plane: float


def _kind(source, kind):
    return simple.Threshold(Input=source, Scalars=["POINTS", "kind"], LowerThreshold=kind,
                            UpperThreshold=kind, ThresholdMethod="Between")


def build_section(reader, y_plane):
    """The Section of the reader's particles at the plane y = y_plane."""
    merged = simple.MergeBlocks(Input=reader)
    clip = simple.Clip(Input=merged)
    clip.ClipType = "Plane"
    clip.ClipType.Origin = [0.0, float(y_plane), 0.0]
    clip.ClipType.Normal = [0.0, 1.0, 0.0]
    clip.Invert = 0
    soil = simple.Calculator(Input=_kind(clip, SOIL), ResultArrayName=SIGMA_ZZ.array,
                             Function=f"stress_{STRESS_ZZ_COMPONENT} / 1000")
    return Section(merged=merged, clip=clip, soil=soil, walls=_kind(clip, WALL),
                   body=_kind(clip, BODY), y_plane=float(y_plane))
