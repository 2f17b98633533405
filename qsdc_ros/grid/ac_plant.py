"""The AC networked microgrid: droop-controlled inverters behind coupling inductors.

Per connected DER i (per-phase phasors, three-phase powers):

    f_i      = f* - n_i Pf_i + u_i                   (Hz; n_i in Hz/kW, Pf_i in kW)
    ddelta_i = 2 pi (f_i - f*) dt                     (rad, in the frame rotating at f*)
    dPf_i    = omega_c (P_i - Pf_i) dt                (first-order power filter)
    P_i      = 3 Re(E_i conj(I_i)),  I = Y_red E,  E_i = (V_LL/sqrt3) e^{j delta_i}

with Y_red the Kron-reduced admittance of coupling branches, lines and
constant-impedance loads at the nominal frequency: formed densely for networks
of up to ``DENSE_BUSES`` buses, kept sparse and LU-factorized once per
configuration beyond (:mod:`qsdc_ros.grid.network`). u_i is the secondary
command, held over each step; RK4 integrates the step.

Runs start in steady state at the initial load: the droop equilibrium (every
DER at one frequency, so n_i P_i is equal for all i) and, under a secondary
controller, u_i = n_i P_i, which puts that equilibrium at f*.
"""

from __future__ import annotations

import numpy as np

from ..schema.ac import AcParameters, AcSpec
from ..schema.errors import ScenarioError
from ..schema.events import LoadStep
from .ac_equilibrium import droop_equilibrium
from .microgrid import MicrogridPlant
from .network import FactorizedNetwork, ReducedNetwork, factorize_network, kron_reduce

SUBSTEPS = 1  # RK4 steps per control step: the fastest modes (power filter omega_c = 31 1/s,
              # synchronizing ~30 1/s) give |lambda dt| ~ 0.3 at dt = 10 ms, well inside RK4's region
DENSE_BUSES = 60  # up to here a dense Y_red @ E is as fast as a sparse solve (active_power, measured: 15 buses
                  # 12 us dense vs 46 us factorized, 60 buses 19 vs 25 us, 240 buses 126 vs 79 us)


class AcPlant(MicrogridPlant):
    """The AC plant of an :class:`AcSpec` (the paper's 15 DERs, or an ``ac-ring`` of any size).

    Parameters
    ----------
    spec : AcSpec
    dt : float
        Control step (s).
    seed : int
        Run seed (mixing faults).
    secondary : bool
        Whether a secondary controller runs: then u_i(0) = n_i P_i(0), else u = 0.
    dense : bool, optional
        Force the dense (True) or the factorized (False) network solver; by size when omitted.
    """

    VALUE_COLUMN, SHARE_COLUMN = "f", "nP"
    spec: AcSpec
    params: AcParameters

    def __init__(self, spec: AcSpec, dt: float, seed: int, secondary: bool = True, dense: bool | None = None):
        super().__init__(spec, dt, seed)  # droop in Hz/kW, loads bus -> (W, var)
        self.dense = dense  # None: by network size (DENSE_BUSES); True/False forces a solver (checks)
        p = self.params
        self.e_mag = p.voltage_ll / np.sqrt(3.0)
        self.omega_nominal = 2 * np.pi * p.frequency
        self._network_cache: dict = {}
        self._network: ReducedNetwork | None = None
        self.delta, self.pf = self._droop_equilibrium()
        if secondary:
            self.u = self.sharing()
        self._record(0.0)

    # --- network -------------------------------------------------------------
    def _network_inputs(self) -> tuple:
        """(bus ids, source buses, source admittances, lines, shunts) of the present configuration (S)."""
        p = self.params
        y_src = np.where(self.connected, 1.0 / self.coupling_impedance(), 0.0).astype(complex)
        lines = [(ln.a, ln.b, 1.0 / (ln.resistance + 1j * self.omega_nominal * ln.inductance)) for ln in p.lines]
        shunts = {bus: (pw - 1j * q) / p.voltage_ll ** 2 for bus, (pw, q) in self.loads.items()}
        return p.bus_ids, [p.der_bus[i] for i in self.ids], y_src, lines, shunts

    def coupling_impedance(self) -> complex | np.ndarray:
        """Impedance (Ohm) of the DERs' coupling branches at the nominal frequency: one value when every DER
        has the file's common coupling, else one per DER (in id order)."""
        p = self.params
        common = p.coupling_resistance + 1j * self.omega_nominal * p.coupling_inductance
        if not p.der_coupling:
            return common
        return np.array([p.der_coupling[i][0] + 1j * self.omega_nominal * p.der_coupling[i][1]
                         if i in p.der_coupling else common for i in self.ids])

    def network(self) -> ReducedNetwork | FactorizedNetwork:
        """The network of the present configuration, dense (Kron-reduced) up to ``DENSE_BUSES`` buses and
        sparse-factorized beyond (cached per configuration; events invalidate it)."""
        if self._network is not None:
            return self._network
        key = (self.connected.tobytes(), tuple(sorted(self.loads.items())))
        if key not in self._network_cache:
            inputs = self._network_inputs()
            dense = len(self.params.bus_ids) <= DENSE_BUSES if self.dense is None else self.dense
            self._network_cache[key] = kron_reduce(*inputs) if dense else factorize_network(*inputs)
        self._network = self._network_cache[key]
        return self._network

    def emf(self, delta: np.ndarray) -> np.ndarray:
        """Phasors E_i (V, line-to-neutral) of the DER sources at angles ``delta`` (rad), magnitudes fixed."""
        return self.e_mag * np.exp(1j * delta)

    def active_power(self, delta: np.ndarray) -> np.ndarray:
        """Three-phase active power injected by each DER (W) at angles ``delta`` (rad)."""
        e = self.emf(delta)
        return 3.0 * np.real(e * np.conj(self.network().source_currents(e)))

    def power_balance(self) -> dict:
        """Injections, load consumption and losses at the present state (W), for checks."""
        p = self.params
        e = self.emf(self.delta)
        net = self.network()
        v_bus = net.bus_voltages(e)
        bus_index = {b: k for k, b in enumerate(p.bus_ids)}
        injected = float(np.sum(3.0 * np.real(e * np.conj(net.source_currents(e)))))
        loads = sum(3.0 * abs(v_bus[bus_index[b]]) ** 2 * pw / p.voltage_ll ** 2 for b, (pw, _q) in self.loads.items())
        losses = 0.0
        for ln in p.lines:
            y = 1.0 / (ln.resistance + 1j * self.omega_nominal * ln.inductance)
            losses += 3.0 * abs(v_bus[bus_index[ln.a]] - v_bus[bus_index[ln.b]]) ** 2 * np.real(y)
        z_c = np.broadcast_to(self.coupling_impedance(), len(self.ids))
        for k, der in enumerate(self.ids):
            if self.connected[k]:
                losses += 3.0 * abs(e[k] - v_bus[bus_index[p.der_bus[der]]]) ** 2 * np.real(1.0 / z_c[k])
        return {"injected_w": injected, "loads_w": float(loads), "losses_w": float(losses)}

    def _droop_equilibrium(self) -> tuple[np.ndarray, np.ndarray]:
        """Angles (rad) and powers (W) where every connected DER runs at one frequency."""
        try:
            delta = droop_equilibrium(factorize_network(*self._network_inputs()), self.e_mag, self.droop / 1e3,
                                      self.connected)
        except RuntimeError as exc:  # a bad parameter file, e.g. loads beyond what the droops can share
            raise ScenarioError(self.params.source, "", str(exc)) from None
        return delta, self.active_power(delta)

    # --- MicrogridPlant physics --------------------------------------------------
    def local_values(self) -> np.ndarray:
        """Frequency of each DER (Hz): f* - n_i Pf_i + u_i."""
        return self.params.frequency - self.droop * self.pf / 1e3 + self.u

    frequency = local_values

    def sharing(self) -> np.ndarray:
        """n_i Pf_i of each DER (Hz)."""
        return self.droop * self.pf / 1e3

    def outputs(self) -> np.ndarray:
        """Filtered active power of each DER (W)."""
        return self.pf

    def _add_load(self, event: LoadStep) -> None:
        pw, q = self.loads.get(event.bus, (0.0, 0.0))
        self.loads[event.bus] = (pw + event.power, q + event.reactive)

    def _set_connection(self, k: int, connected: bool) -> None:
        if connected:
            # synchronized closing: the inverter matches its bus voltage angle
            v_bus = self.network().bus_voltages(self.emf(self.delta))
            bus = self.params.bus_ids.index(self.params.der_bus[self.ids[k]])
            self.delta[k] = np.angle(v_bus[bus])
        self.connected[k] = connected
        self.pf[k] = 0.0

    def _configuration_changed(self) -> None:
        self._network = None

    def _derivative(self, delta: np.ndarray, pf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        live = self.connected
        ddelta = np.where(live, 2 * np.pi * (self.u - self.droop * pf / 1e3), 0.0)
        dpf = np.where(live, self.params.filter_cutoff * (self.active_power(delta) - pf), 0.0)
        return ddelta, dpf

    def _integrate(self) -> None:
        h = self.dt / SUBSTEPS
        d, p = self.delta, self.pf
        for _ in range(SUBSTEPS):
            k1 = self._derivative(d, p)
            k2 = self._derivative(d + 0.5 * h * k1[0], p + 0.5 * h * k1[1])
            k3 = self._derivative(d + 0.5 * h * k2[0], p + 0.5 * h * k2[1])
            k4 = self._derivative(d + h * k3[0], p + h * k3[1])
            d = d + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            p = p + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        self.delta, self.pf = d, p
