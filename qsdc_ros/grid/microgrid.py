"""What the AC and DC microgrid plants share: DERs, events, measurements, recording."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from ..schema.ac import AcSpec
from ..schema.dc import DcSpec
from ..schema.events import Connection, DroopChange, LoadStep
from ..schema.graph import neighbour_lists
from .base import Plant, Readings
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

    def __init__(self, spec: AcSpec | DcSpec, dt: float, seed: int):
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
        self._neighbours = neighbour_lists(p.communication, self.ids)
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
        self._record_row(np.concatenate(([t], self.phase, value, share, live, self.u, self.extra_values())))

    def _apply(self, event: LoadStep | DroopChange | Connection) -> None:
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

    def read(self, step: int) -> Readings:
        t = step * self.dt
        for event in self.events.due(t):
            self._apply(event)
        return Readings(step, t, self.connected.copy(), self.sharing(), self.droop.copy(), self.outputs().copy(),
                        self.local_values(), self.mixing.purity_array(t))

    def apply(self, step: int, secondary: np.ndarray, phase: np.ndarray, answered: np.ndarray) -> None:
        self.u[answered] = secondary[answered]
        self.phase[answered] = phase[answered]
        self._integrate()
        self._record((step + 1) * self.dt)
