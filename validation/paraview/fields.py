"""The fields a mid-plane section is coloured by.

sigma_zz: the vertical normal stress, the 9th component (index 8) of the snapshot's `stress`
dataset, the row-major 3x3 Cauchy stress (xx xy xz yx yy yz zx zy zz, Pa, tension positive;
docs/OUTPUTS.md), drawn in kPa. Compression is negative: the colour range runs from the
strongest compression drawn (1st percentile) up to zero or the strongest tension drawn (99th
percentile), whichever is larger.

plastic_strain: the accumulated equivalent plastic strain eps_p (dimensionless), from zero to
its 99.5th percentile over the soil drawn (at least MIN_PLASTIC_STRAIN_TOP, so that a snapshot
without any plastic flow still has a range).

Percentiles rather than extremes: one particle thrown off or crushed at the pad's rim would
otherwise set the whole scale. One range for every snapshot of a run, so that the images of
one run compare.
"""

import dataclasses

MIN_PLASTIC_STRAIN_TOP = 0.01


@dataclasses.dataclass(frozen=True)
class Field:
    name: str           # in file names and renders.json
    array: str          # the point array ParaView colours by
    title: str          # colour bar title
    preset: str         # ParaView colour map preset
    invert: bool        # preset inverted (the strongest compression red)
    low_percentile: float
    high_percentile: float
    low_cap: float      # the range's low end is at most this (None: no cap)
    high_floor: float   # the range's high end is at least this


SIGMA_ZZ = Field(name="sigma_zz", array="sigma_zz_kPa", title="sigma_zz (kPa, tension +)",
                 preset="Turbo", invert=True, low_percentile=1.0, high_percentile=99.0,
                 low_cap=None, high_floor=0.0)
PLASTIC_STRAIN = Field(name="plastic_strain", array="plastic_strain",
                       title="plastic strain eps_p (-)", preset="Inferno (matplotlib)",
                       invert=False, low_percentile=0.0, high_percentile=99.5, low_cap=0.0,
                       high_floor=MIN_PLASTIC_STRAIN_TOP)

FIELDS = {f.name: f for f in (SIGMA_ZZ, PLASTIC_STRAIN)}
STRESS_ZZ_COMPONENT = 8      # row-major 3x3: xx xy xz yx yy yz zx zy zz
