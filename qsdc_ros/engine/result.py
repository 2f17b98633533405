"""The outcome of a run: trajectories, telemetry, metrics; it writes and plots itself."""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from .. import metrics
from ..grid.trajectory import Trajectory, TrajectorySink
from ..link.scenario_links import scenario_attempts
from ..otp.relay import trusted_ders
from ..scenario.loader import Scenario
from ..schema.settings import RunSettings
from .certificate import SecurityCertificate, certify


class TelemetryLog:
    """Per-step DER telemetry (phase, pinner, own-qubit Bloch vector), streamed to disk as rows.

    One row per step that has any telemetry: ``step``, then ``<field>_<id>`` for each of
    FIELDS and DER. Telemetry may arrive out of step order (the ROS plant node gets it as
    messages): a step's row stays in memory until a step ``window`` steps newer has arrived,
    then goes to a :class:`~qsdc_ros.grid.trajectory.TrajectorySink`, so memory stays bounded
    however long the run. Telemetry for a step already written (later than ``window``) is kept
    aside and merged into :meth:`columns` (see :attr:`late`).

    Parameters
    ----------
    ids : iterable of int
        DER ids, in column order.
    window : int
        Steps a row waits for late telemetry before it is written.
    """

    FIELDS = ("phase", "pinner", "bloch_x", "bloch_y", "bloch_z")

    def __init__(self, ids: Iterable[int], window: int = 100):
        self.ids = list(ids)
        self.window = window
        self._index = {der: k for k, der in enumerate(self.ids)}
        self._pending: dict[int, np.ndarray] = {}
        self._sink: TrajectorySink | None = None
        self._written_through = -1
        self._latest = -1
        #: (step, DER id, phase, pinner, x, y, z) of telemetry that came after its step's row was written
        self.late: list[tuple] = []

    def names(self) -> list[str]:
        """Column names: ``step``, then ``<field>_<id>``."""
        return ["step"] + [f"{name}_{der}" for name in self.FIELDS for der in self.ids]

    def add(self, telemetry) -> None:
        """Keep one DER's Telemetry of one step (phase in rad, pinner in rad, Bloch vector); None is ignored."""
        if telemetry is None:
            return
        values = (telemetry.phase, telemetry.pinner, *tuple(telemetry.bloch))
        step = int(telemetry.step)
        if step <= self._written_through:
            self.late.append((step, telemetry.der_id, *values))
            return
        block = self._pending.get(step)
        if block is None:
            block = self._pending[step] = np.full((len(self.FIELDS), len(self.ids)), np.nan)
        block[:, self._index[telemetry.der_id]] = values
        if step > self._latest:
            self._latest = step
            self._write_through(step - self.window - 1)

    def add_step(self, step: int, values: np.ndarray) -> None:
        """Keep the telemetry of every DER for ``step`` at once: ``values`` of shape (len(FIELDS), n), NaN for
        DERs without telemetry this step (steps must come in order; the batched engine)."""
        self._write_through(step - 1)
        self._write(step, values)

    def _write(self, step: int, block: np.ndarray) -> None:
        if self._sink is None:
            self._sink = TrajectorySink(self.names())
        self._sink.append(np.concatenate(([float(step)], block.ravel())))
        self._written_through = step

    def _write_through(self, last: int) -> None:
        if any(k <= last for k in self._pending):
            for step in sorted(k for k in self._pending if k <= last):
                self._write(step, self._pending.pop(step))

    def columns(self) -> Trajectory:
        """Every row so far as a Trajectory (``step``, then ``<field>_<i>``; phase and pinner in rad), NaN where
        missing."""
        if self._pending:
            self._write_through(max(self._pending))
        if self._sink is None:
            return Trajectory.from_columns({name: np.empty(0) for name in self.names()})
        traj = self._sink.trajectory()
        if not self.late:
            return traj
        table = {name: traj[name] for name in traj}  # late telemetry: rare, merged in memory
        steps = list(table["step"])
        for step, der, *values in self.late:
            if step not in steps:
                k = int(np.searchsorted(np.asarray(steps), step))
                steps.insert(k, step)
                for name in table:
                    table[name] = np.insert(table[name], k, float(step) if name == "step" else np.nan)
            k = steps.index(step)
            for name, value in zip(self.FIELDS, values, strict=True):
                table[f"{name}_{der}"][k] = value
        return Trajectory.from_columns(table)


class RunResult:
    """Trajectories and telemetry of one run, with the scenario's metrics.

    Parameters
    ----------
    scenario : Scenario
        Its notes (the settings given that change nothing) open the run's warnings.
    engine : str
        ``inproc`` or ``ros``.
    controller : str
    columns : Trajectory or dict of str to numpy.ndarray
        Trajectory columns, ``t`` (s) first, one row per step time (kept as a
        :class:`~qsdc_ros.grid.trajectory.Trajectory`: a mapping, file-backed for long runs).
    telemetry : Trajectory or dict of str to numpy.ndarray
        Telemetry columns (``step``, then ``<field>_<id>``).
    wall_s : float
        Wall-clock time of the run (s).
    engine_path : str, optional
        Which in-process path stepped the DERs (``batched``, or ``per-der`` with the reason).
    alarms : list of dict, optional
        Eavesdropper alarms, ``{"link": "i>j", "t": s, "der": receiver, ...}``, in order.
    key_exchange : dict, optional
        The BB84 exchange before the run (``link_keys = bb84``), shaped as ``qsdc keys`` writes ``keys.json``.
    silent_copies : dict of str to int, optional
        Over lossy physical links with shots: ``"i>j"`` -> steps in which none of i's copies reached j.
    key_pools : dict of str to dict, optional
        ``key_mode = otp``: ``"i>j"`` -> what its key pool did (``starved_steps``, bits taken and added, blocks).
    key_pool_sizes : dict of str to list of int, optional
        ``key_mode = otp``: ``"i>j"`` -> the pool's size (bits) at each step, before its draw (``key_pools.csv``).
    key_relay : dict, optional
        ``key_relay = on``: the trusted DERs, the relayed steps and the paths
        (:func:`~qsdc_ros.otp.relay.plan_summary`; :func:`~qsdc_ros.otp.relay.trusted_ders` reads it).
    """

    def __init__(self, scenario: Scenario, engine: str, controller: str, columns, telemetry,
                 wall_s: float = float("nan"), warnings: list | None = None, events: list | None = None,
                 engine_path: str | None = None, setup_s: float = float("nan"), alarms: list | None = None,
                 key_exchange: dict | None = None, silent_copies: dict | None = None,
                 key_pools: dict | None = None, key_pool_sizes: dict | None = None, key_relay: dict | None = None):
        self.scenario, self.engine, self.controller = scenario, engine, controller
        self.columns, self.telemetry = Trajectory.from_columns(columns), Trajectory.from_columns(telemetry)
        self.wall_s, self.engine_path, self.setup_s = wall_s, engine_path, setup_s
        self.warnings, self.events = [*scenario.notes, *(warnings or [])], list(events or [])
        self.alarms = list(alarms or [])
        self.key_exchange = key_exchange
        self.silent_copies = dict(silent_copies or {})
        self.key_pools, self.key_pool_sizes = dict(key_pools or {}), dict(key_pool_sizes or {})
        self.key_relay = dict(key_relay or {})
        #: key_mode = otp, in process: (DER, (i, j)) -> the ledger of that DER's pool of link i>j (not written)
        self.key_ledgers: dict = {}
        self.metrics = metrics.compute(scenario, columns)
        self._certificate: SecurityCertificate | None = None

    @property
    def certificate(self) -> SecurityCertificate:
        """The run's security certificate (:func:`~qsdc_ros.engine.certificate.certify`, from the scenario, the
        controller, the key pools and the DERs a key relay trusted)."""
        if self._certificate is None:
            self._certificate = certify(self.scenario, self.controller, self.key_pools,
                                        trusted=trusted_ders(self.key_relay))
        return self._certificate

    @property
    def t(self) -> np.ndarray:
        """Time of each recorded row (s)."""
        return self.columns["t"]

    def summary(self) -> dict:
        """What ``summary.json`` holds: scenario, engine, controller, settings (dt and t_end in s), wall time of
        the steps and set-up time before them (s), the in-process path, warnings, fired events, eavesdropper
        alarms (t in s), the attempts ``copy_attempts=auto`` chose per link, the steps without any copy of a
        neighbour (lossy links), the key pools, the security certificate (:attr:`certificate`) and metrics."""
        s = self.scenario.run_settings
        return {
            "scenario": self.scenario.name,
            "engine": self.engine,
            "controller": self.controller,
            "seed": s.seed,
            "dt": s.dt,
            "t_end": s.t_end,
            "shots": s.shots,
            "integrator": s.integrator,
            "overrides": self.scenario.overrides,
            "wall_s": self.wall_s,
            "setup_s": self.setup_s,
            "engine_path": self.engine_path,
            "warnings": self.warnings,
            "events": [{"t": t, "event": e} for t, e in self.events],
            "alarms": self.alarms,
            **self._attempts(),
            **({"silent_copies": self.silent_copies} if self.silent_copies else {}),
            **({"key_pools": self.key_pools} if self.key_pools else {}),
            "security": self.certificate.as_dict(),
            **({"key_relay": self.key_relay} if self.key_relay else {}),
            "metrics": self.metrics,
        }

    def _attempts(self) -> dict:
        """With ``copy_attempts=auto``: ``copy_attempts`` (``"i>j"`` -> the attempts chosen per copy and step) and
        ``copy_miss_target``, from the scenario alone, as every engine's DERs choose them; {} otherwise."""
        s = self.scenario.settings
        chosen = scenario_attempts(s, self.scenario.communication_edges, self.scenario.link_lengths) \
            if isinstance(s, RunSettings) else None
        return {} if chosen is None else {"copy_attempts": chosen.as_dict(), "copy_miss_target": chosen.target}

    def write(self, outdir: Path) -> list[Path]:
        """Write ``summary.json``, ``trajectories.csv`` and ``telemetry.csv`` into ``outdir`` (and ``keys.json``
        after a BB84 exchange)."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        paths = [outdir / "summary.json", outdir / "trajectories.csv", outdir / "telemetry.csv"]
        paths[0].write_text(json.dumps(self.summary(), indent=2, default=_json_default) + "\n")
        write_columns_csv(paths[1], self.columns)
        write_columns_csv(paths[2], self.telemetry)
        if self.key_exchange is not None:
            paths.append(outdir / "keys.json")
            paths[-1].write_text(json.dumps(self.key_exchange, indent=2) + "\n")
        if self.key_pool_sizes:
            paths.append(outdir / "key_pools.csv")
            write_columns_csv(paths[-1], pool_columns(self.key_pool_sizes, self.scenario.run_settings.dt))
        return paths

    def plot(self, outdir: Path) -> list[Path]:
        """Draw the scenario's plots as PNG files in ``outdir``."""
        from ..plots import plot_run

        paths = plot_run(self, Path(outdir))
        if self.key_pool_sizes:
            from ..plots.key_pools import plot_key_pools

            paths.append(plot_key_pools(self.key_pool_sizes, self.scenario.run_settings.dt,
                                        {k: v["bits_per_step"] for k, v in self.key_pools.items()}, Path(outdir),
                                        f"{self.scenario.name}, {self.controller}, key_mode=otp"))
        return paths


def pool_columns(sizes: dict, dt: float) -> dict[str, np.ndarray]:
    """``t`` (s) of each step and ``pool_<i>_<j>`` (bits) of every link: the columns of ``key_pools.csv``."""
    n = min((len(v) for v in sizes.values()), default=0)
    out = {"t": np.arange(n) * dt}
    out.update({"pool_" + name.replace(">", "_"): np.asarray(v[:n], dtype=float) for name, v in sizes.items()})
    return out


def write_columns_csv(path: Path, columns) -> None:
    """Write ``columns`` (a Trajectory, or name -> equal-length array) as a CSV file with one header row,
    chunk by chunk (bounded memory for long runs)."""
    traj = Trajectory.from_columns(columns)
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(traj.names)
        for _, block in traj.chunks():
            writer.writerows([repr(v) for v in row] for row in block.tolist())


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
