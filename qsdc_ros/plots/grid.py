"""Plots of the microgrid runs, like the paper's panels, and the communication graph."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection

from ..control.registry import controller_kind
from ..metrics import event_time
from .envelope import LINES_UP_TO, draw_envelope, envelope
from .style import mark_alarms, new_figure, save

LABELS = {
    "ac": {"value": ("f", "frequency (Hz)"), "share": ("nP", "$n_i P_i$ (Hz)"), "u": "secondary $u_2$ (Hz)"},
    "dc": {"value": ("v", "DER output voltage (V)"), "share": ("mI", "$m_i I_i$ (V)"), "u": "secondary $u_2$ (V)"},
}


def _event_lines(ax, result) -> None:
    for event in result.scenario.spec.events:
        ax.axvline(event_time(event), color="0.6", lw=0.8, ls=":")


def plot_grid_run(result, outdir: Path) -> list[Path]:
    """``run.png`` (local value in Hz or V, sharing signal and phases in rad, against time in s, events marked)
    and ``communication_graph.png``; the paths written. Beyond ``LINES_UP_TO`` DERs, panels (a) and (b)
    show percentile envelopes across the DERs instead of one line each.
    """
    kind = result.scenario.model
    ids = result.scenario.spec.params.ids
    lab = LABELS[kind]
    t = result.t
    quantum = controller_kind(result.controller).link == "quantum"
    fig, axes = new_figure(2, 2, width=12.0, height=7.0)
    (ax_v, ax_s), (ax_u, ax_b) = axes
    value_names = [f"{lab['value'][0]}_{i}" for i in ids]
    share_names = [f"{lab['share'][0]}_{i}" for i in ids]
    if len(ids) <= LINES_UP_TO:
        for i, value, share in zip(ids, value_names, share_names, strict=True):
            ax_v.plot(t, result.columns[value], lw=1)
            ax_s.plot(t, result.columns[share], lw=1, label=f"DER {i}")
        ax_s.legend(fontsize=6, ncol=3, loc="best")
    else:
        draw_envelope(ax_v, t, envelope(result.columns, value_names), "C0", f"{len(ids)} DERs")
        draw_envelope(ax_s, t, envelope(result.columns, share_names), "C1", f"{len(ids)} DERs")
        ax_v.legend(fontsize=7, loc="best")
        ax_s.legend(fontsize=7, loc="best")
    ax_v.set(xlabel="t (s)", ylabel=lab["value"][1], title=f"(a) {result.scenario.name}: {result.controller.upper()}")
    ax_s.set(xlabel="t (s)", ylabel=lab["share"][1], title="(b) sharing")
    der = ids[1]
    u_phi = result.columns.reduce([f"u_{der}", f"phi_{der}"], lambda block: block)  # one pass over long runs
    ax_u.plot(t, u_phi[:, 0], color="C3", label=f"$u_{der}$")
    if quantum:
        ax_phi = ax_u.twinx()
        ax_phi.plot(t, u_phi[:, 1], color="C0", lw=0.8, alpha=0.7, label=f"$\\phi_{der}$")
        ax_phi.set_ylabel(f"$\\phi_{der}$ (rad)", color="C0")
    ax_u.set(xlabel="t (s)", ylabel=lab["u"], title=f"(c) controller output at DER {der}")
    for ax in (ax_v, ax_s, ax_u):
        _event_lines(ax, result)
        mark_alarms(ax, result)
    if quantum and len(result.telemetry["step"]):
        dt = result.scenario.settings.dt
        tt = result.telemetry["step"] * dt
        centre = event_time(result.scenario.spec.events[0]) if result.scenario.spec.events else tt[len(tt) // 2]
        window = (tt >= centre - 0.3) & (tt <= centre + 0.3)
        bloch = result.telemetry.reduce([f"bloch_{a}_{der}" for a in "xyz"], lambda block: block)
        for k, (axis, color) in enumerate(zip("xyz", ("C0", "C1", "C2"), strict=True)):
            ax_b.plot(tt[window], bloch[window, k], ".-", ms=3, lw=0.6,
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
    """The communication graph on a circle, coloured by microgrid (AC) or bus (DC); numbered nodes up to
    ``LINES_UP_TO`` DERs, small unnumbered ones beyond."""
    ids = params.ids
    group = getattr(params, "der_microgrid", None) or params.der_bus
    angle = {i: 2 * np.pi * k / len(ids) for k, i in enumerate(ids)}
    pos = {i: (np.cos(angle[i]), np.sin(angle[i])) for i in ids}
    fig, axes = new_figure(1, 1, width=5.0, height=5.0)
    ax = axes[0][0]
    small = len(ids) <= LINES_UP_TO
    ax.add_collection(LineCollection([(pos[a], pos[b]) for a, b in params.communication], colors="0.5",
                                     linewidths=1 if small else 0.4, zorder=1))
    xy = np.array([pos[i] for i in ids])
    colors = [f"C{(group[i] - 1) % 10}" for i in ids]
    ax.scatter(xy[:, 0], xy[:, 1], s=380 if small else max(2.0, 4000.0 / len(ids)), c=colors, zorder=2,
               edgecolors="k" if small else "none")
    if small:
        for i in ids:
            ax.text(*pos[i], str(i), ha="center", va="center", fontsize=9, color="w", zorder=3)
    kind = "microgrid" if getattr(params, "der_microgrid", None) else "bus"
    ax.set_title(f"communication graph ({len(ids)} DERs, {len(params.communication)} links;\ncolour = {kind})",
                 fontsize=10)
    ax.set_aspect("equal")
    ax.axis("off")
    save(fig, path)
    return path


def plot_comparison(results: dict, path: Path) -> Path:
    """Overlay of several controllers on one scenario: value and sharing of every DER (percentile envelopes
    beyond ``LINES_UP_TO`` DERs)."""
    first = next(iter(results.values()))
    kind = first.scenario.model
    ids = first.scenario.spec.params.ids
    lab = LABELS[kind]
    fig, axes = new_figure(2, 1, width=10.0, height=7.0, sharex=True)
    ax_v, ax_s = axes[0][0], axes[1][0]
    for name, result in results.items():
        color, ls = controller_kind(name).style
        if len(ids) > LINES_UP_TO:
            for ax, prefix in ((ax_v, lab["value"][0]), (ax_s, lab["share"][0])):
                draw_envelope(ax, result.t, envelope(result.columns, [f"{prefix}_{i}" for i in ids]),
                              color, name.upper())
            continue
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
