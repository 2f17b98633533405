"""The interface every plant offers to an engine (in-process, batched, or the ROS plant node).

Two views of one step, one implementation: :meth:`Plant.read` and :meth:`Plant.apply`
work on arrays over all DERs (the batched engine); :meth:`Plant.measurements` and
:meth:`Plant.advance` are the per-DER messages (the per-DER engine and the ROS
plant node), built on them.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..control.signals import Command, Measurement
from .trajectory import Trajectory, TrajectorySink


@dataclass(slots=True)
class Readings:
    """What the plant measures at one step, for every DER at once (arrays in ``Plant.ids`` order).

    Attributes
    ----------
    step : int
    t : float
        Step time (s).
    connected : numpy.ndarray of bool
        Whether each DER takes part this step.
    sharing : numpy.ndarray
        Sharing signal (n_i P_i in Hz, m_i I_i in V, or the target phase in rad).
    droop : numpy.ndarray
        Droop gain (Hz/kW or V/A; 0 for phase plants).
    output : numpy.ndarray
        Filtered output (W or A; 0 for phase plants).
    local_value : numpy.ndarray
        Frequency (Hz) or voltage (V) (0 for phase plants).
    purity : numpy.ndarray
        Mixing-fault purity of each DER's qubit this step (1 = no fault).
    """

    step: int
    t: float
    connected: np.ndarray
    sharing: np.ndarray
    droop: np.ndarray
    output: np.ndarray
    local_value: np.ndarray
    purity: np.ndarray


class RecordedRows:
    """Read-only sequence view of a plant's recorded rows (kept for callers of the former ``Plant.rows`` list).

    ``rows[-1]`` is :meth:`Plant.last_row`; any other row is read back from the trajectory file.
    """

    def __init__(self, sink: TrajectorySink):
        self._sink = sink

    def __len__(self) -> int:
        return len(self._sink)

    def __getitem__(self, k: int) -> list[float]:
        if k == -1 or k == len(self._sink) - 1:
            return self._sink.last_row().tolist()
        return self._sink.trajectory().row(k).tolist()


class Plant(ABC):
    """A plant stepped in lockstep: measure, collect commands, advance.

    Subclasses record one trajectory row per step time t_k = k dt, k = 0..n_steps, with
    :meth:`_record_row`; rows stream to a file (:class:`~qsdc_ros.grid.trajectory.TrajectorySink`),
    so a plant holds a bounded amount of its trajectory in memory however long it runs.

    Recording API (what the ROS plant node and the engines use):

    * :meth:`column_names` -- names of the row's values, ``t`` first;
    * :meth:`last_row` -- the row just recorded (publish it as it comes);
    * :meth:`columns` -- every row so far as a :class:`~qsdc_ros.grid.trajectory.Trajectory`,
      a read-only mapping of column name -> array with chunked access for long runs;
    * :attr:`rows` -- a read-only view for older callers: ``rows[-1]`` and ``len(rows)``.
    """

    ids: list[int]
    dt: float
    #: DER id -> its position in ``ids`` (set by each plant)
    index: dict[int, int]

    def __init__(self) -> None:
        self._sink: TrajectorySink | None = None
        self._neighbours: dict[int, tuple[int, ...]] = {}
        self.connected = np.ones(0, dtype=bool)

    # --- per plant ---------------------------------------------------------------
    @abstractmethod
    def column_names(self) -> list[str]:
        """Names of the trajectory columns, ``t`` first."""

    @abstractmethod
    def read(self, step: int) -> Readings:
        """Apply the events due at ``step`` and measure every DER (arrays in ``ids`` order)."""

    @abstractmethod
    def apply(self, step: int, secondary: np.ndarray, phase: np.ndarray, answered: np.ndarray) -> None:
        """Take the commands of the DERs marked in ``answered`` (secondary in plant units, phase in rad;
        arrays in ``ids`` order), move from t_step to t_step+1 and record the row of t_step+1."""

    # --- recording -------------------------------------------------------------
    def _record_row(self, values: ArrayLike) -> None:
        if self._sink is None:
            self._sink = TrajectorySink(self.column_names())
        self._sink.append(values)

    def _recorded(self) -> TrajectorySink:
        if self._sink is None:
            raise ValueError("the plant has recorded no row yet")
        return self._sink

    def last_row(self) -> np.ndarray:
        """The trajectory row recorded last (values in ``column_names()`` order, read-only)."""
        return self._recorded().last_row()

    @property
    def rows(self) -> RecordedRows:
        """The recorded rows as a read-only sequence; prefer :meth:`last_row` and :meth:`columns`."""
        return RecordedRows(self._recorded())

    def columns(self) -> Trajectory:
        """The recorded trajectory: column name (``column_names()``) -> one value per recorded step."""
        return self._recorded().trajectory()

    @property
    def trajectory_memory_bytes(self) -> int:
        """Bytes of trajectory rows held in memory (bounded: the sink's buffer)."""
        return self._sink.memory_bytes if self._sink is not None else 0

    # --- per-DER messages, built on read() and apply() -------------------------------
    def neighbours_of(self, der: int) -> tuple[int, ...]:
        """Ids of the communication neighbours of DER ``der``, sorted (connected or not)."""
        return self._neighbours[der]

    def connected_neighbours(self, der: int) -> tuple[int, ...]:
        """Ids of the communication neighbours of DER ``der`` that are connected now."""
        index = self.index
        return tuple(j for j in self._neighbours[der] if self.connected[index[j]])

    def measurements(self, step: int) -> dict[int, Measurement]:
        """Measurements of every DER at ``step`` (disconnected DERs have ``connected=False``)."""
        r = self.read(step)
        out = {}
        for k, der in enumerate(self.ids):
            live = bool(r.connected[k])
            out[der] = Measurement(step, r.t, der, live, self.connected_neighbours(der) if live else (),
                                   float(r.sharing[k]), float(r.droop[k]), float(r.output[k]),
                                   float(r.local_value[k]), float(r.purity[k]))
        return out

    def advance(self, step: int, commands: Mapping[int, Command]) -> None:
        """Apply the commands of the connected DERs and move from t_step to t_step+1."""
        n = len(self.ids)
        secondary, phase, answered = np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool)
        for der, cmd in commands.items():
            k = self.index[der]
            secondary[k], phase[k], answered[k] = cmd.secondary, cmd.phase, True
        self.apply(step, secondary, phase, answered)

    def fired_events(self) -> list[tuple[float, str]]:
        """(step time in s, description) of every scenario event applied so far."""
        queue = getattr(self, "events", None)
        return [(t, repr(e)) for t, e in queue.fired] if queue is not None else []
