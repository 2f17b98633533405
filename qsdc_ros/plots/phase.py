"""Plots of the phase scenarios: phi_i(t) against the target, and a Bloch sphere."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import mark_alarms, new_figure, plt, save


def plot_phase_run(result, outdir: Path) -> list[Path]:
    """``phases.png`` (phi_i in rad against t in s, with the target) and the Bloch-sphere figure; the paths."""
    ids = result.scenario.spec.ids
    target = result.scenario.spec.target_phase
    t = result.t
    fig, axes = new_figure(1, 2, width=10.0)
    ax, ax_err = axes[0]
    for i in ids:
        ax.plot(t, result.columns[f"phi_{i}"], label=f"$\\phi_{i}$")
    ax.axhline(target, color="k", ls="--", lw=1, label="target")
    ax.set(xlabel="t (s)", ylabel="phase (rad)",
           title=f"{result.scenario.name}: {result.controller.upper()}")
    ax.legend(loc="best", fontsize=8)
    mark_alarms(ax, result)
    for i in ids:
        err = np.abs(result.columns[f"phi_{i}"] - target)
        ax_err.semilogy(t, np.maximum(err, 1e-16), label=f"node {i}")
    ax_err.semilogy(t, np.abs(result.columns[f"phi_{ids[0]}"][0] - target) * np.exp(-t) + 1e-16, "k:", lw=1,
                    label="$e^{-t}$")
    ax_err.set(xlabel="t (s)", ylabel="|phase - target| (rad)", title="error (log)")
    ax_err.legend(loc="best", fontsize=8)
    paths = [outdir / "phases.png"]
    save(fig, paths[0])
    paths.append(plot_bloch(result, outdir / "bloch.png"))
    return paths


def plot_bloch(result, path: Path) -> Path:
    """Own-qubit Bloch vectors after each step, per node, on a QuTiP Bloch sphere."""
    import qutip

    fig = plt.figure(figsize=(4.5, 4.5))
    ax = fig.add_subplot(projection="3d")
    sphere = qutip.Bloch(fig=fig, axes=ax)
    ids = result.scenario.spec.ids
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    stride = max(1, len(result.telemetry["step"]) // 200)
    for k, i in enumerate(ids):
        pts = [result.telemetry[f"bloch_{a}_{i}"][::stride] for a in "xyz"]
        sphere.add_points(pts, colors=colors[k % len(colors)])
    sphere.render()
    ax.set_title(f"{result.scenario.name} ({result.controller}): qubit states")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
