"""Plots of the phase scenarios: phi_i(t) against the target, and a Bloch sphere."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..metrics import wrap_angle
from .envelope import LINES_UP_TO, draw_envelope, envelope
from .style import mark_alarms, new_figure, plt, save

#: nodes drawn on the Bloch sphere at most (evenly spread over the ids)
BLOCH_NODES = 12


def plot_phase_run(result, outdir: Path) -> list[Path]:
    """``phases.png`` (phi_i in rad against t in s, with the target; beyond ``LINES_UP_TO`` nodes, percentile
    envelopes and the largest and RMS errors with the Appendix B bound) and the Bloch-sphere figure; the paths."""
    ids = result.scenario.spec.ids
    target = result.scenario.spec.target_phase
    t = result.t
    fig, axes = new_figure(1, 2, width=10.0)
    ax, ax_err = axes[0]
    names = [f"phi_{i}" for i in ids]
    if len(ids) <= LINES_UP_TO:
        for i, name in zip(ids, names, strict=True):
            ax.plot(t, result.columns[name], label=f"$\\phi_{i}$")
        for i, name in zip(ids, names, strict=True):
            err = np.abs(result.columns[name] - target)
            ax_err.semilogy(t, np.maximum(err, 1e-16), label=f"node {i}")
    else:
        draw_envelope(ax, t, envelope(result.columns, names), "C0", f"{len(ids)} nodes")
        err = result.columns.reduce(names, lambda b: np.abs(wrap_angle(b - target)))
        ax_err.semilogy(t, np.maximum(err.max(axis=1), 1e-16), color="C3", label="largest $|\\zeta_i|$")
        ax_err.semilogy(t, np.maximum(np.sqrt(np.mean(err ** 2, axis=1)), 1e-16), color="C0",
                        label="RMS $\\|\\zeta\\|/\\sqrt{N}$")
    ax.axhline(target, color="k", ls="--", lw=1, label="target")
    ax.set(xlabel="t (s)", ylabel="phase (rad)",
           title=f"{result.scenario.name}: {result.controller.upper()}")
    ax.legend(loc="best", fontsize=8)
    mark_alarms(ax, result)
    first = abs(float(wrap_angle(result.columns.row(0)[result.columns.index(names[:1])][0] - target)))
    ax_err.semilogy(t, first * np.exp(-t) + 1e-16, "k:", lw=1, label="$e^{-t}$")
    bound = result.metrics.get("convergence", {}).get("bound_rate")
    if bound:
        ax_err.semilogy(t, first * np.exp(-bound * t) + 1e-16, "k--", lw=1,
                        label=f"Appendix B bound $e^{{-\\mu t}}$, $\\mu$ = {bound:.3f}/s")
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
    ids = [ids[k] for k in np.unique(np.linspace(0, len(ids) - 1, min(len(ids), BLOCH_NODES)).astype(int))]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    stride = max(1, len(result.telemetry["step"]) // 200)
    names = [f"bloch_{a}_{i}" for i in ids for a in "xyz"]
    bloch = result.telemetry.reduce(names, lambda block: block)[::stride]  # one pass over a long run
    for k, _i in enumerate(ids):
        sphere.add_points([bloch[:, 3 * k + a] for a in range(3)], colors=colors[k % len(colors)])
    sphere.render()
    ax.set_title(f"{result.scenario.name} ({result.controller}): qubit states")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
