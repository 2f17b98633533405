"""The plot of ``qsdc detect``: detection delay and false alarms against the check fraction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.ticker import NullFormatter

from ..security.sequential_test import FALSE_ALARMS_PER_LINK_HOUR
from .style import new_figure, save


def _fraction_axis(ax, f) -> None:
    ax.set_xscale("log")
    ax.set_xticks(f)
    ax.set_xticklabels([f"{x:g}" for x in f])
    ax.xaxis.set_minor_formatter(NullFormatter())


def plot_detection(report, outdir: Path) -> list[Path]:
    """``detect.png``: (a) time to the alarm (s) against f for both attackers, measured median with the
    5-95 % range and the exact expectation; (b) exact false alarms per link-hour against f, with the target."""
    f = np.array([r["check_fraction"] for r in report.rows])
    fig, axes = new_figure(1, 2, width=11.0, height=4.0)
    ax = axes[0][0]
    for k, attacker in enumerate(("measure", "estimate")):
        times = [np.asarray(r["delay_s"][attacker]["times"]) for r in report.rows]
        median = np.array([np.median(t) for t in times])
        low = np.array([np.percentile(t, 5) for t in times])
        high = np.array([np.percentile(t, 95) for t in times])
        ax.errorbar(f, median, yerr=[median - low, high - median], fmt="o", color=f"C{k}", capsize=3,
                    label=f"{attacker}: measured median, 5-95 %")
        ax.plot(f, [r["delay_s"][attacker]["expected"] for r in report.rows], "-", color=f"C{k}", lw=1,
                label=f"{attacker}: expected (exact CUSUM)")
    _fraction_axis(ax, f)
    ax.set(yscale="log", xlabel="check fraction f", ylabel="time to the alarm (s)",
           title=f"(a) detection delay, p = {report.channel_noise:g}")
    ax.legend(fontsize=7)
    ax = axes[0][1]
    rates = np.array([r["false_alarms_per_hour"] for r in report.rows])
    ax.plot(f, np.where(rates > 0, rates, np.nan), "ks-", label="exact (Markov chain of the CUSUM)")
    ax.axhline(FALSE_ALARMS_PER_LINK_HOUR, color="C3", ls="--", label="target")
    measured = sum(r["measured_alarms"] for r in report.rows)
    hours = sum(r["link_hours"] for r in report.rows)
    ax.text(0.03, 0.05, f"measured: {measured} alarms in {hours:g} honest link-hours", transform=ax.transAxes,
            fontsize=8)
    _fraction_axis(ax, f)
    ax.set(yscale="log", ylim=(FALSE_ALARMS_PER_LINK_HOUR / 100, FALSE_ALARMS_PER_LINK_HOUR * 10),
           xlabel="check fraction f", ylabel="false alarms per link-hour",
           title="(b) false alarms without an attacker (exact)")
    ax.legend(fontsize=7)
    path = Path(outdir) / "detect.png"
    save(fig, path)
    return [path]
