"""Plots of the single-qubit eavesdropping experiment."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import new_figure, save


def plot_eve(result, outdir: Path) -> list[Path]:
    """``eve.png``: the X-circuit outcome probabilities of equator and random-theta states, and each attacker's
    mean phase error (rad) against the copies per basis (log-log, with 1/sqrt(N)); the paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    fig, axes = new_figure(1, 2, width=10.0)
    ax_hist, ax_scale = axes[0]
    labels = ["equator (QDC)", "random $\\theta$ (QSDC)"]
    for k, family in enumerate(("equator", "random_theta")):
        x = result.experiments[family]["x"]
        p0, p1 = 0.5 * (1 + x), 0.5 * (1 - x)
        ax_hist.bar([k - 0.18, k + 0.18], [p0, p1], width=0.34, color=["C0", "C1"])
        ax_hist.text(k - 0.18, p0 + 0.02, f"{p0:.3f}", ha="center", fontsize=8)
        ax_hist.text(k + 0.18, p1 + 0.02, f"{p1:.3f}", ha="center", fontsize=8)
    ax_hist.set_xticks([0, 1], labels)
    ax_hist.set(ylabel="probability", ylim=(0, 1.1),
                title=f"X circuit, {result.shots} shots: P(0) blue, P(1) orange")
    copies = np.asarray(result.scaling["copies"], dtype=float)
    for family, style in (("equator", "--"), ("random_theta", "-")):
        for attacker, marker in (("paper", "o"), ("two_axis", "s")):
            ax_scale.loglog(copies, result.scaling[family][attacker], style, marker=marker, ms=4,
                            label=f"{attacker.replace('_', '-')} attacker, {family.replace('_', ' ')}")
    ax_scale.loglog(copies, 1.0 / np.sqrt(copies), "k:", label="$1/\\sqrt{N}$")
    ax_scale.set(xlabel="copies per basis N", ylabel="mean |phase error| (rad)",
                 title=f"Eve's error, $\\phi$ = {result.phase:.4f} rad")
    ax_scale.legend(fontsize=7, loc="lower left")
    path = outdir / "eve.png"
    save(fig, path)
    return [path]
