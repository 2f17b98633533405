"""Shared matplotlib setup: a non-interactive backend and one figure style."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt


def new_figure(rows: int = 1, cols: int = 1, width: float = 7.0, height: float = 3.6, **kwargs):
    """A figure and a 2-D array of axes, ``rows`` x ``cols``, ``width`` x ``height`` inches."""
    kwargs.setdefault("squeeze", False)
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), **kwargs)
    return fig, axes


def save(fig, path) -> None:
    """Lay out ``fig``, write it to ``path`` (PNG, 110 dpi) and close it."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def mark_alarms(ax, result) -> None:
    """A red dashed line at each eavesdropper alarm of ``result`` (t in s), labelled with its link."""
    for alarm in getattr(result, "alarms", []):
        ax.axvline(alarm["t"], color="C3", lw=1.0, ls="--")
        ax.annotate(f"alarm {alarm['link']}", (alarm["t"], 1.0), xycoords=("data", "axes fraction"),
                    xytext=(3, -10), textcoords="offset points", color="C3", fontsize=7)
