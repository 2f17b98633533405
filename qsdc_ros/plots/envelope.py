"""Many DERs in one panel: percentile envelopes across DERs instead of one line per DER."""

from __future__ import annotations

import warnings

import numpy as np

#: up to this many DERs a panel draws one line each; beyond, percentile envelopes
LINES_UP_TO = 30
#: the percentiles across DERs drawn: min, 5 %, median, 95 %, max
PERCENTILES = (0.0, 5.0, 50.0, 95.0, 100.0)


def envelope(columns, names) -> np.ndarray:
    """Percentiles (:data:`PERCENTILES`) across the columns ``names`` at every row, shape (rows, 5); NaN
    entries (disconnected DERs) are left out. Computed chunk by chunk from a Trajectory."""
    def percentiles(block):
        with warnings.catch_warnings():  # rows where every DER is NaN give NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            return np.nanpercentile(block, PERCENTILES, axis=1).T

    return columns.reduce(list(names), percentiles)


def draw_envelope(ax, t, env: np.ndarray, color: str, label: str) -> None:
    """Median line, 5-95 % band and min-max band of ``env`` (from :func:`envelope`) against ``t``."""
    ax.fill_between(t, env[:, 0], env[:, 4], color=color, alpha=0.15, lw=0, label=f"{label} min-max")
    ax.fill_between(t, env[:, 1], env[:, 3], color=color, alpha=0.35, lw=0, label=f"{label} 5-95 %")
    ax.plot(t, env[:, 2], color=color, lw=1.0, label=f"{label} median")
