"""The outcome of a run: trajectories, telemetry, metrics; it writes and plots itself."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Iterable

import numpy as np

from .. import metrics
from ..scenario.loader import Scenario


class TelemetryLog:
    """Per-step DER telemetry (phase, pinner, own-qubit Bloch vector), collected as columns."""

    FIELDS = ("phase", "pinner", "bloch_x", "bloch_y", "bloch_z")

    def __init__(self, ids: Iterable[int]):
        self.ids = list(ids)
        self.rows: dict[int, list[tuple]] = {}

    def add(self, telemetry) -> None:
        """Keep one DER's Telemetry of one step (phase in rad, pinner in rad, Bloch vector); None is ignored."""
        if telemetry is None:
            return
        self.rows.setdefault(telemetry.step, [])
        self.rows[telemetry.step].append(
            (telemetry.der_id, telemetry.phase, telemetry.pinner) + tuple(telemetry.bloch))

    def columns(self) -> dict[str, np.ndarray]:
        """``step``, then ``<field>_<i>`` for each of FIELDS and DER i (phase and pinner in rad), NaN where missing."""
        steps = sorted(self.rows)
        out = {"step": np.asarray(steps, dtype=float)}
        index = {der: k for k, der in enumerate(self.ids)}
        for k, name in enumerate(self.FIELDS):
            table = np.full((len(steps), len(self.ids)), np.nan)
            for r, step in enumerate(steps):
                for row in self.rows[step]:
                    table[r, index[row[0]]] = row[1 + k]
            for der in self.ids:
                out[f"{name}_{der}"] = table[:, index[der]]
        return out


class RunResult:
    """Trajectories and telemetry of one run, with the scenario's metrics.

    Parameters
    ----------
    scenario : Scenario
    engine : str
        ``inproc`` or ``ros``.
    controller : str
    columns : dict of str to numpy.ndarray
        Trajectory columns, ``t`` (s) first, one row per step time.
    telemetry : dict of str to numpy.ndarray
        Telemetry columns (``step``, then ``<field>_<id>``).
    wall_s : float
        Wall-clock time of the run (s).
    alarms : list of dict, optional
        Eavesdropper alarms, ``{"link": "i>j", "t": s, "der": receiver, ...}``, in order.
    """

    def __init__(self, scenario: Scenario, engine: str, controller: str, columns: dict, telemetry: dict,
                 wall_s: float = float("nan"), warnings: list | None = None, events: list | None = None,
                 alarms: list | None = None):
        self.scenario, self.engine, self.controller = scenario, engine, controller
        self.columns, self.telemetry, self.wall_s = columns, telemetry, wall_s
        self.warnings, self.events = list(warnings or []), list(events or [])
        self.alarms = list(alarms or [])
        self.metrics = metrics.compute(scenario, columns)

    @property
    def t(self) -> np.ndarray:
        """Time of each recorded row (s)."""
        return self.columns["t"]

    def summary(self) -> dict:
        """What ``summary.json`` holds: scenario, engine, controller, settings (dt and t_end in s), wall time (s),
        warnings, fired events, eavesdropper alarms (t in s) and metrics."""
        s = self.scenario.settings
        return {
            "scenario": self.scenario.name,
            "engine": self.engine,
            "controller": self.controller,
            "seed": s["seed"],
            "dt": s["dt"],
            "t_end": s["t_end"],
            "shots": s["shots"],
            "integrator": s["integrator"],
            "overrides": self.scenario.overrides,
            "wall_s": self.wall_s,
            "warnings": self.warnings,
            "events": [{"t": t, "event": e} for t, e in self.events],
            "alarms": self.alarms,
            "metrics": self.metrics,
        }

    def write(self, outdir: Path) -> list[Path]:
        """Write ``summary.json``, ``trajectories.csv`` and ``telemetry.csv`` into ``outdir``."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        paths = [outdir / "summary.json", outdir / "trajectories.csv", outdir / "telemetry.csv"]
        paths[0].write_text(json.dumps(self.summary(), indent=2, default=_json_default) + "\n")
        write_columns_csv(paths[1], self.columns)
        write_columns_csv(paths[2], self.telemetry)
        return paths

    def plot(self, outdir: Path) -> list[Path]:
        """Draw the scenario's plots as PNG files in ``outdir``."""
        from ..plots import plot_run

        return plot_run(self, Path(outdir))


def write_columns_csv(path: Path, columns: dict) -> None:
    """Write ``columns`` (name -> equal-length array) as a CSV file with one header row."""
    names = list(columns)
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            writer.writerow([repr(float(v)) for v in row])


def read_columns_csv(path: Path) -> dict[str, np.ndarray]:
    """Read a CSV written by :func:`write_columns_csv` back into named arrays."""
    with open(path) as fh:
        reader = csv.reader(fh)
        names = next(reader)
        data = np.array([[float(v) for v in row] for row in reader])
    return {n: data[:, k] for k, n in enumerate(names)}


def _json_default(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    raise TypeError(f"not JSON serializable: {value!r}")
