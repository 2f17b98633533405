"""Plots of the attacks on recorded traffic: error against copies, and tracking."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import new_figure, save


def plot_attack(report, outdir: Path) -> list[Path]:
    """``error_vs_copies.png`` (phase error, rad, against copies per link, log-log, with the 1/sqrt(N) line) and
    ``tracking.png`` (the sliding-window estimate against the true phase, rad); the paths written.
    """
    paths = []
    if report.scaling:
        fig, axes = new_figure(1, 1, width=7.0, height=4.5)
        ax = axes[0][0]
        for k, (mode, attackers) in enumerate(report.scaling.items()):
            for attacker, style in (("paper", "--o"), ("tomographic", "-s")):
                copies, mae = attackers[attacker]
                ax.loglog(copies, mae, style, color=f"C{k}", ms=4, label=f"{mode}: {attacker}")
        copies = np.asarray(next(iter(report.scaling.values()))["tomographic"][0], dtype=float)
        ax.loglog(copies, 2.0 / np.sqrt(copies), "k:", label="$\\propto 1/\\sqrt{N}$")
        ax.axhline(np.pi / 2, color="0.5", lw=0.8, ls="-.", label="random guess ($\\pi/2$)")
        ax.set(xlabel="intercepted copies per link N", ylabel="mean |phase error| (rad)",
               title="Eve's phase error against the number of copies")
        ax.legend(fontsize=7)
        paths.append(outdir / "error_vs_copies.png")
        save(fig, paths[-1])
    if report.tracking:
        fig, axes = new_figure(len(report.tracking), 1, width=8.0, height=2.6 * len(report.tracking), squeeze=False)
        for k, (mode, (link, steps, est, truth)) in enumerate(report.tracking.items()):
            ax = axes[k][0]
            ax.plot(steps, truth, "k-", lw=1.2, label="true $\\phi$")
            ax.plot(steps, est, ".", ms=2, color=f"C{k}", label="tracking attacker")
            ax.set(ylabel="phase (rad)", title=f"{mode}, link {link}")
            ax.legend(fontsize=7, loc="best")
        axes[-1][0].set_xlabel("step")
        paths.append(outdir / "tracking.png")
        save(fig, paths[-1])
    return paths
