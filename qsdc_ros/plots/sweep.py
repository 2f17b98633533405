"""The plot of a family sweep: metrics against network size."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .style import new_figure, save


def plot_sweep(sweep, path: Path) -> Path:
    """Phase family: measured mean and slowest one-step convergence rates (1/s) against N, with the Appendix B
    bound; AC family: final frequency deviation (Hz) and restore time after the load step (s) against DERs."""
    model = sweep.scenario.model
    if model == "phase":
        fig, axes = new_figure(1, 1, width=7.0, height=4.5)
        ax = axes[0][0]
        for k, (controller, rows) in enumerate(sweep.rows.items()):
            n = [r["ders"] for r in rows]
            ax.plot(n, [r["mean_rate"] for r in rows], "o-", color=f"C{k}", label=f"{controller.upper()} mean rate")
            ax.plot(n, [r["slowest_step_rate"] for r in rows], "s:", color=f"C{k}", ms=4,
                    label=f"{controller.upper()} slowest one-step rate")
        rows = next(iter(sweep.rows.values()))
        ax.plot([r["ders"] for r in rows], [r["bound_rate"] for r in rows], "k--",
                label="Appendix B bound $\\mu = \\lambda_{min}(\\mathrm{sinc}(\\varepsilon) I + "
                      "\\mathrm{sinc}(2\\varepsilon) L)$")
        ax.set(xscale="log", xlabel="nodes N on the ring", ylabel="convergence rate of $\\|\\zeta\\|$ (1/s)",
               title=f"{sweep.scenario.name}: rate against N")
        ax.axhline(0.0, color="0.7", lw=0.8)
        ax.legend(fontsize=7, loc="lower left")
    else:
        fig, axes = new_figure(1, 2, width=11.0, height=4.2)
        ax_d, ax_r = axes[0]
        for k, (controller, rows) in enumerate(sweep.rows.items()):
            n = [r["ders"] for r in rows]
            ax_d.plot(n, [r["final_freq_dev_hz"] for r in rows], "o-", color=f"C{k}", label=controller.upper())
            ax_r.plot(n, [np.nan if r["restore_s"] is None else r["restore_s"] for r in rows], "o-", color=f"C{k}",
                      label=controller.upper())
        ax_d.set(xscale="log", yscale="log", xlabel="DERs (3 per microgrid)", ylabel="final frequency deviation (Hz)",
                 title=f"{sweep.scenario.name}: largest |f_i - 60 Hz| at the end")
        ax_r.set(xscale="log", xlabel="DERs (3 per microgrid)", ylabel="restore time (s)",
                 title="back within 0.01 Hz after the load step (never: not drawn)")
        ax_r.set_ylim(bottom=0)
        for ax in (ax_d, ax_r):
            ax.legend(fontsize=8)
    save(fig, path)
    return path
