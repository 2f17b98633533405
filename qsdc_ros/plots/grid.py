"""Plots of the microgrid runs, like the paper's panels, and the communication graph."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..control.quantum_controller import MODES as QUANTUM_MODES
from .style import mark_alarms, new_figure, plt, save

LABELS = {
    "ac": {"value": ("f", "frequency (Hz)"), "share": ("nP", "$n_i P_i$ (Hz)"), "u": "secondary $u_2$ (Hz)"},
    "dc": {"value": ("v", "DER output voltage (V)"), "share": ("mI", "$m_i I_i$ (V)"), "u": "secondary $u_2$ (V)"},
}


def _event_lines(ax, result) -> None:
    from ..metrics import event_time

    for event in result.scenario.spec.events:
        ax.axvline(event_time(event), color="0.6", lw=0.8, ls=":")


def plot_grid_run(result, outdir: Path) -> list[Path]:
    """``run.png`` (local value in Hz or V, sharing signal and phases in rad, against time in s, events marked)
    and ``communication_graph.png``; the paths written.
    """
    kind = result.scenario.kind
    ids = result.scenario.spec.params.ids
    lab = LABELS[kind]
    t = result.t
    quantum = result.controller in QUANTUM_MODES
    fig, axes = new_figure(2, 2, width=12.0, height=7.0)
    (ax_v, ax_s), (ax_u, ax_b) = axes
    for i in ids:
        ax_v.plot(t, result.columns[f"{lab['value'][0]}_{i}"], lw=1)
        ax_s.plot(t, result.columns[f"{lab['share'][0]}_{i}"], lw=1, label=f"DER {i}")
    ax_v.set(xlabel="t (s)", ylabel=lab["value"][1], title=f"(a) {result.scenario.name}: {result.controller.upper()}")
    ax_s.set(xlabel="t (s)", ylabel=lab["share"][1], title="(b) sharing")
    ax_s.legend(fontsize=6, ncol=3, loc="best")
    der = ids[1]
    ax_u.plot(t, result.columns[f"u_{der}"], color="C3", label=f"$u_{der}$")
    if quantum:
        ax_phi = ax_u.twinx()
        ax_phi.plot(t, result.columns[f"phi_{der}"], color="C0", lw=0.8, alpha=0.7, label=f"$\\phi_{der}$")
        ax_phi.set_ylabel(f"$\\phi_{der}$ (rad)", color="C0")
    ax_u.set(xlabel="t (s)", ylabel=lab["u"], title=f"(c) controller output at DER {der}")
    for ax in (ax_v, ax_s, ax_u):
        _event_lines(ax, result)
        mark_alarms(ax, result)
    if quantum and len(result.telemetry["step"]):
        dt = result.scenario.settings["dt"]
        tt = result.telemetry["step"] * dt
        from ..metrics import event_time

        centre = event_time(result.scenario.spec.events[0]) if result.scenario.spec.events else tt[len(tt) // 2]
        window = (tt >= centre - 0.3) & (tt <= centre + 0.3)
        for axis, color in zip("xyz", ("C0", "C1", "C2")):
            ax_b.plot(tt[window], result.telemetry[f"bloch_{axis}_{der}"][window], ".-", ms=3, lw=0.6,
                      color=color, label=f"$\\langle\\sigma_{axis}\\rangle$")
        ax_b.set(xlabel="t (s)", ylabel="Bloch component", ylim=(-1.05, 1.05),
                 title=f"(d) DER {der}'s qubit after each step, around t = {centre:g} s")
        ax_b.legend(fontsize=8)
    else:
        ax_b.axis("off")
        ax_b.text(0.5, 0.5, f"{result.controller}: no qubits", ha="center", va="center")
    path = outdir / "run.png"
    save(fig, path)
    return [path, plot_communication_graph(result.scenario.spec.params, outdir / "communication_graph.png")]


def plot_communication_graph(params, path: Path) -> Path:
    """The communication graph on a circle, coloured by microgrid (AC) or bus (DC)."""
    ids = params.ids
    group = getattr(params, "der_microgrid", None) or params.der_bus
    angle = {i: 2 * np.pi * k / len(ids) for k, i in enumerate(ids)}
    pos = {i: (np.cos(angle[i]), np.sin(angle[i])) for i in ids}
    fig, axes = new_figure(1, 1, width=5.0, height=5.0)
    ax = axes[0][0]
    for a, b in params.communication:
        ax.plot([pos[a][0], pos[b][0]], [pos[a][1], pos[b][1]], color="0.5", lw=1, zorder=1)
    for i in ids:
        ax.scatter(*pos[i], s=380, color=f"C{group[i] - 1}", zorder=2, edgecolor="k")
        ax.text(*pos[i], str(i), ha="center", va="center", fontsize=9, color="w", zorder=3)
    kind = "microgrid" if getattr(params, "der_microgrid", None) else "bus"
    ax.set_title(f"communication graph ({len(params.communication)} links; colour = {kind})")
    ax.set_aspect("equal")
    ax.axis("off")
    save(fig, path)
    return path


def plot_comparison(results: dict, path: Path) -> Path:
    """Overlay of several controllers on one scenario: value and sharing of every DER."""
    first = next(iter(results.values()))
    kind = first.scenario.kind
    ids = first.scenario.spec.params.ids
    lab = LABELS[kind]
    fig, axes = new_figure(2, 1, width=10.0, height=7.0, sharex=True)
    ax_v, ax_s = axes[0][0], axes[1][0]
    styles = {"qsdc": ("0.3", "--"), "dapi": ("C3", "--"), "qdc": ("C2", "-"), "none": ("C0", ":")}
    for name, result in results.items():
        color, ls = styles.get(name, ("k", "-"))
        for k, i in enumerate(ids):
            label = name.upper() if k == 0 else None
            ax_v.plot(result.t, result.columns[f"{lab['value'][0]}_{i}"], color=color, ls=ls, lw=1, label=label)
            ax_s.plot(result.t, result.columns[f"{lab['share'][0]}_{i}"], color=color, ls=ls, lw=1, label=label)
    for ax in (ax_v, ax_s):
        _event_lines(ax, first)
        ax.legend(fontsize=8)
    ax_v.set(ylabel=lab["value"][1], title=f"{first.scenario.name}: {' vs '.join(n.upper() for n in results)}")
    ax_s.set(xlabel="t (s)", ylabel=lab["share"][1])
    save(fig, path)
    return path
