"""The droop equilibrium of the AC plant, by Newton's method on the sparse (unreduced) network.

At the equilibrium every connected DER runs at one frequency, so n_i P_i = x for
a common x (Hz). Unknowns: the source angles delta_i (rad; the first connected
DER is the reference, delta = 0), the bus voltages V_b = Vr_b + j Vi_b (V) and x.
Equations: Kirchhoff's current law at every bus, Y_BB V - A^T D E(delta) = 0
(complex), and n_i P_i(delta, V) - x = 0 for every connected DER, with
P_i = 3 Re(E_i conj(y_i (E_i - V_bus(i)))). The Jacobian is as sparse as the
network, so each Newton step is one sparse solve: milliseconds at 1500 DERs,
where a dense root finder on the Kron-reduced angles took tens of seconds.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from .network import FactorizedNetwork

MAX_ITERATIONS = 50
ANGLE_TOLERANCE = 1e-9  # rad: once an angle update is this small, one more (quadratic) step reaches the
                        # rounding floor (~1e-16 rad at 15 DERs, ~1e-12 rad on a ring of 1500)


def droop_equilibrium(network: FactorizedNetwork, e_mag: float, droop_per_w: np.ndarray,
                      connected: np.ndarray) -> np.ndarray:
    """Source angles (rad) of the droop equilibrium; 0 for disconnected sources and the reference.

    Parameters
    ----------
    network : FactorizedNetwork
        The network (its Y_BB, source admittances and buses) in the present configuration.
    e_mag : float
        Magnitude |E_i| of every source voltage (V, per phase).
    droop_per_w : numpy.ndarray
        n_i in Hz per W of three-phase power.
    connected : numpy.ndarray of bool
        The connected sources.

    Raises
    ------
    RuntimeError
        If Newton's method does not converge.
    """
    live = np.flatnonzero(connected)
    free = live[1:]
    n, m = len(connected), network.ybb.shape[0]
    y, bus = network.source_admittance, network.source_bus_index
    ybb = network.ybb.tocsr()
    dv = sp.bmat([[ybb.real, -ybb.imag], [ybb.imag, ybb.real]], format="csr")   # d KCL / d (Vr, Vi)
    delta = np.zeros(n)
    e = e_mag * np.exp(1j * delta)
    v = network.bus_voltages(e)
    x = float(np.mean(droop_per_w[live] * power(e, v, y, bus)[live]))
    nf, nl = len(free), len(live)
    converged = False
    for _ in range(MAX_ITERATIONS):
        e = e_mag * np.exp(1j * delta)
        inj = np.zeros(m, dtype=complex)
        np.add.at(inj, bus, y * e)
        kcl = ybb @ v - inj
        mismatch = droop_per_w[live] * power(e, v, y, bus)[live] - x
        # d KCL_b / d delta_i = -j y_i E_i at b = bus(i)
        g = -1j * y[free] * e[free]
        d_kcl_delta = sp.csr_matrix((np.concatenate([g.real, g.imag]),
                                     (np.concatenate([bus[free], m + bus[free]]), np.tile(np.arange(nf), 2))),
                                    shape=(2 * m, nf))
        # droop rows: d(n_i P_i)/d delta_i, d/dVr_b, d/dVi_b at b = bus(i)
        c = 3.0 * droop_per_w[live] * np.conj(y[live])
        el, vl, rows = e[live], v[bus[live]], np.arange(nl)
        d_delta = np.real(c * (-1j * el * np.conj(vl)))
        d_vr, d_vi = np.real(-c * el), np.real(1j * c * el)
        fr = rows[1:]  # live DER r >= 1 is free unknown r - 1 (live[0] is the reference)
        d_droop = sp.csr_matrix((np.concatenate([d_delta[fr], d_vr, d_vi, -np.ones(nl)]),
                                 (np.concatenate([fr, rows, rows, rows]),
                                  np.concatenate([fr - 1, nf + bus[live], nf + m + bus[live],
                                                  np.full(nl, nf + 2 * m)]))),
                                shape=(nl, nf + 2 * m + 1))
        jac = sp.vstack([sp.hstack([d_kcl_delta, dv, sp.csr_matrix((2 * m, 1))]), d_droop], format="csc")
        step = spsolve(jac, -np.concatenate([kcl.real, kcl.imag, mismatch]))
        delta[free] += step[:nf]
        v = v + step[nf:nf + m] + 1j * step[nf + m:nf + 2 * m]
        x += step[-1]
        if converged:
            return delta
        converged = np.max(np.abs(step[:nf]), initial=0.0) < ANGLE_TOLERANCE
    raise RuntimeError(f"no droop equilibrium: Newton did not converge in {MAX_ITERATIONS} steps")


def power(e: np.ndarray, v_bus: np.ndarray, y: np.ndarray, bus: np.ndarray) -> np.ndarray:
    """Three-phase active power (W) of each source: 3 Re(E_i conj(y_i (E_i - V_bus(i))))."""
    return 3.0 * np.real(e * np.conj(y * (e - v_bus[bus])))
