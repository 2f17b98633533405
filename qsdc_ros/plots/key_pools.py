"""The plot of a one-time-pad run's key pools (``key_mode = otp``): each link's pool over time, starved steps."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import new_figure, save


def plot_key_pools(sizes: dict, dt: float, step_bits: dict, outdir: Path, title: str = "") -> Path:
    """``key_pools.png``: (a) each directed link's pool (bits) against time (s), with the bits one step takes;
    (b) the starved steps of each link (a step whose pool held fewer bits than a step takes), cumulated.

    Parameters
    ----------
    sizes : dict of str to sequence of int
        ``"i>j"`` -> pool size (bits) at each step, its blocks taken in, before its draw: the step starves when
        it holds fewer bits than a step takes.
    dt : float
        Control step (s).
    step_bits : dict of str to int
        ``"i>j"`` -> bits one step takes on the link.
    """
    fig, axes = new_figure(1, 2, width=11.0, height=4.0)
    ax, bx = axes[0][0], axes[0][1]
    for k, (name, series) in enumerate(sorted(sizes.items())):
        v = np.asarray(series, dtype=float)
        t = np.arange(len(v)) * dt
        ax.plot(t, v, color=f"C{k % 10}", lw=1, label=name)
        starved = np.cumsum(v < step_bits.get(name, 0))
        bx.plot(t, starved, color=f"C{k % 10}", lw=1, label=name)
    need = max(step_bits.values(), default=0)
    ax.axhline(need, color="k", lw=0.8, ls=":", label=f"one step: {need} bits")
    ax.set(xlabel="t (s)", ylabel="pool (bits)", title="(a) key pool per directed link", yscale="symlog")
    ax.set_ylim(bottom=0.0)
    bx.set(xlabel="t (s)", ylabel="starved steps so far", title="(b) steps left out for want of key")
    if len(sizes) <= 12:  # more links than that: the lines, without a legend
        ax.legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    path = Path(outdir) / "key_pools.png"
    save(fig, path)
    return path
