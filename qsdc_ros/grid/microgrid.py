"""What the AC and DC microgrid plants share: DERs, events, measurements, recording."""

from __future__ import annotations

from abc import abstractmethod
from typing import Mapping

import numpy as np

from ..control.signals import Command, Measurement
from ..scenario.events import Connection, DroopChange, LoadStep
from ..scenario.graph import neighbours
from .base import Plant
from .events import EventQueue, MixingSchedule, plant_rng


class MicrogridPlant(Plant):
    """Droop-controlled DERs with a secondary command u_i, events and mixing faults.

    Subclasses give the physics: :meth:`local_values` (f_i or V_i), :meth:`sharing`
    (n_i P_i or m_i I_i), :meth:`outputs` (P_i or I_i), :meth:`_integrate` (one
    step of dt with u held), and how a load step and a (re)connection change the state.

    Parameters
    ----------
    spec : AcSpec or DcSpec
    dt : float
        Control step (s).
    seed : int
        Run seed (mixing faults).
    """

    #: trajectory column prefixes of the local value and the sharing term
    VALUE_COLUMN = "f"
    SHARE_COLUMN = "nP"

    def __init__(self, spec, dt: float, seed: int):
        super().__init__()
        p = self.params = spec.params
        self.spec, self.dt = spec, dt
        self.ids = p.ids
        self.n = len(self.ids)
        self.index = {der: k for k, der in enumerate(self.ids)}
        self.droop = np.array([p.droop[i] for i in self.ids])
        self.connected = np.ones(self.n, dtype=bool)   # electrically in the network now
        self.scheduled = np.ones(self.n, dtype=bool)   # connected as far as the scenario's events go
        self.available = np.ones(self.n, dtype=bool)   # answering (the ROS plant's liveness view)
        self.loads = dict(p.loads)
        self.events = EventQueue(spec.events, dt)
        self.mixing = MixingSchedule(spec.events, self.ids, plant_rng(seed))
        self._neighbours = {i: tuple(neighbours(p.communication, i)) for i in self.ids}
        self.u = np.zeros(self.n)
        self.phase = np.full(self.n, np.nan)

    # --- physics, by subclass -----------------------------------------------
    @abstractmethod
    def local_values(self) -> np.ndarray:
        """What each DER regulates: frequency (Hz) or output voltage (V)."""

    @abstractmethod
    def sharing(self) -> np.ndarray:
        """Sharing term of each DER: n_i P_i (Hz) or m_i I_i (V)."""

    @abstractmethod
    def outputs(self) -> np.ndarray:
        """Filtered output of each DER: P_i (W) or I_i (A)."""

    @abstractmethod
    def _integrate(self) -> None:
        """Advance the state by dt with the commands in :attr:`u`."""

    @abstractmethod
    def _add_load(self, event: LoadStep) -> None:
        """Apply a load step."""

    @abstractmethod
    def _set_connection(self, k: int, connected: bool) -> None:
        """Disconnect or reconnect DER index ``k``."""

    def _configuration_changed(self) -> None:
        """Drop what depends on loads, droops or connections (after an event)."""

    def extra_columns(self) -> list[str]:
        """Names of the plant-specific columns recorded after the common ones (none here)."""
        return []

    def extra_values(self) -> list[float]:
        """Values of ``extra_columns()`` at the present state."""
        return []

    # --- shared machinery -------------------------------------------------------
    def column_names(self) -> list[str]:
        """``t`` (s), then per DER ``phi`` (rad), the local value (Hz or V), the sharing signal, ``connected`` (0/1) and
        the secondary input ``u``; then ``extra_columns()``.
        """
        names = ["t"]
        for prefix in ("phi", self.VALUE_COLUMN, self.SHARE_COLUMN, "connected", "u"):
            names += [f"{prefix}_{i}" for i in self.ids]
        return names + self.extra_columns()

    def _record(self, t: float) -> None:
        live = self.connected
        value = np.where(live, self.local_values(), np.nan)
        share = np.where(live, self.sharing(), np.nan)
        self.rows.append([t, *self.phase, *value, *share, *live.astype(float), *self.u, *self.extra_values()])

    def _apply(self, event) -> None:
        if isinstance(event, LoadStep):
            self._add_load(event)
        elif isinstance(event, DroopChange):
            self.droop[self.index[event.der]] = event.droop
        elif isinstance(event, Connection):
            self.scheduled[self.index[event.der]] = event.connected
            self._sync_connections()
        self._configuration_changed()

    def _sync_connections(self) -> None:
        want = self.scheduled & self.available
        for k in np.flatnonzero(want != self.connected):
            self._set_connection(int(k), bool(want[k]))

    def set_available(self, der: int, available: bool) -> None:
        """Mark DER ``der`` as answering or silent (plug-and-play on a timeout, never a deadlock).

        A silent DER leaves the electrical network and the communication graph as on a
        scenario disconnect; it rejoins, by synchronized closing, once it answers again.
        """
        self.available[self.index[der]] = available
        self._sync_connections()
        self._configuration_changed()

    def connected_neighbours(self, der: int) -> tuple[int, ...]:
        """Ids of the communication neighbours of DER ``der`` that are connected now."""
        return tuple(j for j in self._neighbours[der] if self.connected[self.index[j]])

    def measurements(self, step: int) -> dict[int, Measurement]:
        t = step * self.dt
        for event in self.events.due(t):
            self._apply(event)
        purity = self.mixing.purities(t)
        value, share, output = self.local_values(), self.sharing(), self.outputs()
        out = {}
        for k, der in enumerate(self.ids):
            live = bool(self.connected[k])
            out[der] = Measurement(step, t, der, live, self.connected_neighbours(der) if live else (),
                                   float(share[k]), float(self.droop[k]), float(output[k]), float(value[k]),
                                   purity[der])
        return out

    def advance(self, step: int, commands: Mapping[int, Command]) -> None:
        for der, cmd in commands.items():
            k = self.index[der]
            self.u[k] = cmd.secondary
            self.phase[k] = cmd.phase
        self._integrate()
        self._record((step + 1) * self.dt)
