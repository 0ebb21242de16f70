"""The colour range of a field (fields.Field) from the values drawn in every snapshot of a run.

low  = the field's low percentile of all values, lowered to low_cap when it has one;
high = the field's high percentile, raised to high_floor;
NaN and infinite values are left out. Without any value, or when high <= low (a constant
field above its floor), the range is widened to a width of EMPTY_WIDTH (or |low| / 1000 when
that is larger) above low, so that ParaView's colour map always has a range.
"""

import numpy as np

EMPTY_WIDTH = 1e-6


def colour_range(field, samples):
    """(low, high) for field over the arrays in samples (any shapes, flattened together)."""
    parts = [np.ravel(np.asarray(s, dtype=float)) for s in samples]
    values = np.concatenate(parts) if parts else np.empty(0)
    values = values[np.isfinite(values)]
    if values.size == 0:
        low = field.low_cap if field.low_cap is not None else 0.0
        high = max(field.high_floor, low)
    else:
        low = float(np.percentile(values, field.low_percentile))
        if field.low_cap is not None:
            low = min(low, field.low_cap)
        high = max(float(np.percentile(values, field.high_percentile)), field.high_floor)
    if high <= low:
        high = low + max(EMPTY_WIDTH, abs(low) * 1e-3)
    return low, high
