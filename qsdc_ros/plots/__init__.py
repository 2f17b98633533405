"""Plots of runs, drawn with matplotlib (Agg) into PNG files."""

from __future__ import annotations

from pathlib import Path

from . import grid, phase


def plot_run(result, outdir: Path) -> list[Path]:
    """The scenario kind's plots of ``result``; returns the PNG paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    if result.scenario.model == "phase":
        return phase.plot_phase_run(result, outdir)
    if result.scenario.model in ("ac", "dc"):
        return grid.plot_grid_run(result, outdir)
    return []
