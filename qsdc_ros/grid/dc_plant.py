"""The DC microgrid: droop-controlled voltage sources behind line resistances.

Per connected DER i:

    V_i    = V* - m_i If_i + u_i            (V; output voltage reference, m_i in V/A)
    dIf_i  = omega_c (I_i - If_i) dt        (first-order current filter)
    I      = G_red V                        (A; Kron-reduced conductances of the
                                             DER resistances R_i, cables and loads)

Line inductance is ignored, as in the paper, so the network is algebraic and
the filter dynamics are linear, dIf = A If + b with A = -omega_c (1 + G_red M):
each step is integrated exactly, If(t+dt) = If_ss + e^{A dt} (If - If_ss). (A DER
with m_i/R_i = 800 makes A stiff, about -2.5e4 1/s: explicit RK4 would need
steps of microseconds.) Runs start from the droop equilibrium at the initial load; under a secondary
controller u_i(0) = m_i I_i(0).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from ..schema.dc import DcParameters, DcSpec, parallel
from ..schema.events import LoadStep
from .microgrid import MicrogridPlant
from .network import ReducedNetwork, kron_reduce


class DcPlant(MicrogridPlant):
    """The 9-DER DC plant of a :class:`DcSpec`; parameters as :class:`~qsdc_ros.grid.ac_plant.AcPlant`."""

    VALUE_COLUMN, SHARE_COLUMN = "v", "mI"
    spec: DcSpec
    params: DcParameters

    def __init__(self, spec: DcSpec, dt: float, seed: int, secondary: bool = True):
        super().__init__(spec, dt, seed)  # droop in V/A, loads bus -> Ohm
        self._network_cache: dict = {}
        self._step_cache: dict = {}
        self.current = self._equilibrium_current()
        if secondary:
            self.u = self.sharing()
        self._record(0.0)

    def network(self) -> ReducedNetwork:
        """The Kron-reduced conductance network (S) for the present loads and connections, cached per configuration."""
        key = (tuple(self.connected), tuple(sorted(self.loads.items())))
        if key not in self._network_cache:
            p = self.params
            g_src = np.where(self.connected, [1.0 / p.resistance[i] for i in self.ids], 0.0)
            lines = [(a, b, 1.0 / r) for a, b, r in p.lines]
            shunts = {bus: 1.0 / r for bus, r in self.loads.items()}
            self._network_cache[key] = kron_reduce(p.bus_ids, [p.der_bus[i] for i in self.ids], g_src, lines, shunts)
        return self._network_cache[key]

    def output_voltage(self, current: np.ndarray | None = None) -> np.ndarray:
        """DER output voltages V_i = V* - m_i If_i + u_i (V)."""
        current = self.current if current is None else current
        return np.where(self.connected, self.params.voltage - self.droop * current + self.u, 0.0)

    def _equilibrium_current(self) -> np.ndarray:
        """Filtered currents (A) at the fixed point If = G_red (V* - m If + u)."""
        g = self.network().y_red
        live = self.connected.astype(float)
        lhs = np.eye(self.n) + g @ np.diag(self.droop * live)
        return np.linalg.solve(lhs, g @ (live * (self.params.voltage + self.u)))

    def bus_voltages(self) -> np.ndarray:
        """Bus voltages (V), in the order of ``params.bus_ids``."""
        return self.network().bus_voltages(self.output_voltage())

    def power_balance(self) -> dict:
        """Injections, load consumption and losses at the present state (W), for checks."""
        p = self.params
        v = self.output_voltage()
        i = self.network().source_currents(v)
        vb = dict(zip(p.bus_ids, self.bus_voltages(), strict=True))
        loads = sum(vb[b] ** 2 / r for b, r in self.loads.items())
        losses = sum((vb[a] - vb[b]) ** 2 / r for a, b, r in p.lines)
        losses += sum((v[k] - vb[p.der_bus[d]]) ** 2 / p.resistance[d]
                      for k, d in enumerate(self.ids) if self.connected[k])
        return {"injected_w": float(np.sum(v * i)), "loads_w": float(loads), "losses_w": float(losses)}

    # --- MicrogridPlant physics --------------------------------------------------
    def local_values(self) -> np.ndarray:
        """Output voltage of each DER (V)."""
        return self.output_voltage()

    def sharing(self) -> np.ndarray:
        """m_i If_i of each DER (V)."""
        return self.droop * self.current

    def outputs(self) -> np.ndarray:
        """Filtered output current of each DER (A)."""
        return self.current

    def extra_columns(self) -> list[str]:
        """``vbus_<b>``: the voltage (V) of each bus."""
        return [f"vbus_{b}" for b in self.params.bus_ids]

    def extra_values(self) -> list[float]:
        """Bus voltages (V) at the present state."""
        return list(self.bus_voltages())

    def _add_load(self, event: LoadStep) -> None:
        old = self.loads.get(event.bus)
        self.loads[event.bus] = parallel(old, event.resistance) if old else event.resistance

    def _set_connection(self, k: int, connected: bool) -> None:
        self.connected[k] = connected
        self.current[k] = 0.0

    def _step_map(self) -> np.ndarray:
        """e^{A dt} of the filter dynamics in the present configuration."""
        key = (tuple(self.connected), tuple(sorted(self.loads.items())), tuple(self.droop))
        if key not in self._step_cache:
            g = self.network().y_red
            a = -self.params.filter_cutoff * (np.eye(self.n) + g @ np.diag(self.droop * self.connected))
            self._step_cache[key] = expm(a * self.dt)
        return self._step_cache[key]

    def _integrate(self) -> None:
        steady = self._equilibrium_current()
        self.current = steady + self._step_map() @ (self.current - steady)
