"""Every DER's QSDC/QDC step at once, as arrays: the batched form of :class:`QuantumController`.

Same arithmetic as the per-DER path (which the ROS DER nodes run), operation for
operation: a complex number is kept as its real and imaginary parts and every
complex product, sum and conjugate is written out as CPython evaluates it, the
trigonometric functions are numpy's (equal to ``math``'s on every value tried)
and the readouts call ``math.atan2`` / ``math.acos`` per DER (numpy's differ in
the last bit). So a batched run equals a per-DER run bit for bit (tests check).

Per step, for the connected DERs (``Plant.read`` / the neighbour table of
:class:`NeighbourTable`): prepare each own qubit from a fresh theta (QSDC, drawn
from the DER's own stream :func:`der_rng` in the same order as the per-DER
controller), sum the neighbours' qubits over the table, take the first-order
register step of :class:`~qsdc_ros.quantum.register.LocalRegister`, depolarize
where a mixing fault strikes, and read the phase out.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable

import numpy as np

from ..grid.base import Readings
from ..quantum.register import check_first_order_step
from .neighbour_table import NeighbourTable
from .quantum_controller import der_rng

log = logging.getLogger(__name__)

#: the modes this batch steps (qsdc-keyed's per-link keys and check pairs run per DER)
BATCHED_MODES = ("qsdc", "qdc")
THETA_BLOCK = 256  # theta values drawn per DER at once (exact expectations: the stream holds nothing else)


class ThetaStreams:
    """The polar angles theta in (0, pi) (rad) of each DER's twins, from its own stream ``der_rng(seed, id)``.

    Draws come in blocks of ``block`` per DER; ``Generator.uniform`` gives the same numbers one at
    a time or in a block, and a draw of exactly 0 is skipped as the per-DER controller redraws it.
    ``block`` must be 1 when the stream also feeds measurement shots (their draws interleave).
    """

    def __init__(self, seed: int, ids: Iterable[int], block: int = THETA_BLOCK):
        self.rngs = [der_rng(seed, i) for i in ids]
        self.block = block
        self._buffer = np.empty((len(self.rngs), block))
        self._next = np.full(len(self.rngs), block, dtype=np.intp)  # all empty

    def _refill(self, k: int) -> None:
        draws = self.rngs[k].uniform(0.0, np.pi, self.block)
        while np.any(draws == 0.0):  # the open interval: redraw as the per-DER loop does
            kept = draws[draws != 0.0]
            draws = np.concatenate([kept, self.rngs[k].uniform(0.0, np.pi, self.block - len(kept))])
        self._buffer[k] = draws
        self._next[k] = 0

    def draw(self, which: np.ndarray) -> np.ndarray:
        """One theta (rad) for each DER position in ``which`` (an index array), in that order."""
        for k in which[self._next[which] >= self.block]:
            self._refill(int(k))
        out = self._buffer[which, self._next[which]]
        self._next[which] += 1
        return out


class QuantumBatch:
    """The QSDC/QDC controllers of all DERs of a run, stepped together.

    Parameters
    ----------
    ids : list of int
        DER ids, in plant order.
    mode : {"qsdc", "qdc"}
        The per-link keys and check pairs of qsdc-keyed are not batched (that mode runs per DER).
    phase0 : numpy.ndarray
        Initial phase of each DER (rad).
    seed : int
        Run seed; DER i draws from ``der_rng(seed, i)``.
    pinner_gain : float
        k (rad/Hz), c (rad/V) or 1.
    shots : int
        Shots per twin measurement; 0 for exact expectations.
    theta0 : numpy.ndarray, optional
        Polar angle (rad) of each DER's first pair, NaN where it is drawn.
    check_pinner_range : bool
        Warn once per DER when its pinner leaves [0, pi/2).
    """

    def __init__(self, ids: Iterable[int], mode: str, phase0: np.ndarray, seed: int, pinner_gain: float = 1.0,
                 shots: int = 0, theta0: np.ndarray | None = None, check_pinner_range: bool = False):
        if mode not in BATCHED_MODES:
            raise ValueError(f"quantum mode {mode!r} is not batched; batched are {BATCHED_MODES}")
        if pinner_gain <= 0:
            raise ValueError(f"pinner_gain must be > 0, got {pinner_gain}")
        self.ids, self.mode = list(ids), mode
        self.phase = np.array(phase0, dtype=float)
        self.pinner_gain, self.shots = pinner_gain, shots
        n = len(self.ids)
        self.theta0 = np.full(n, np.nan) if theta0 is None else np.array(theta0, dtype=float)
        self.streams = ThetaStreams(seed, self.ids, block=1 if shots else THETA_BLOCK)
        self.check_pinner_range = check_pinner_range
        self._warned = np.zeros(n, dtype=bool)
        self.warnings_by_der: dict[int, str] = {}
        self.telemetry = np.full((5, n), np.nan)

    @property
    def warnings(self) -> list[str]:
        """The pinner-range warnings, one per DER at most, in id order (as the per-DER controllers give them)."""
        return [self.warnings_by_der[i] for i in self.ids if i in self.warnings_by_der]

    def _theta(self, live: np.ndarray) -> np.ndarray:
        theta = np.full(len(self.ids), 0.5 * np.pi)
        if self.mode == "qdc":
            return theta
        given = live[~np.isnan(self.theta0[live])]
        drawn = live[np.isnan(self.theta0[live])]
        theta[given] = self.theta0[given]
        self.theta0[given] = np.nan  # the given theta serves the first pair only
        theta[drawn] = self.streams.draw(drawn)
        return theta

    def step(self, readings: Readings, table: NeighbourTable, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """One control step of every connected DER.

        Parameters
        ----------
        readings : qsdc_ros.grid.base.Readings
            The plant's readings of this step: which DERs are connected (they step), the sharing
            signal (the pinner is ``pinner_gain`` times it), the mixing purity of each qubit.
        table : NeighbourTable
            Updated for ``readings.connected``.
        dt : float
            Step (s).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Secondary command (phase / pinner_gain, plant units) and phase (rad) of every DER; entries of
            DERs not connected are those of their last step.
        """
        t, sharing, purity = readings.t, readings.sharing, readings.purity
        live = np.flatnonzero(readings.connected)
        # own twins: cos(theta/2)|0> + e^{i phi} sin(theta/2)|1>, kept as rho_00, rho_11 and rho_10 = re + i im
        theta = self._theta(live)
        prepared = self.phase
        st, z = np.sin(theta), np.cos(theta)
        half_st = 0.5 * st
        a10r, a10i = half_st * np.cos(prepared), half_st * np.sin(prepared)
        a00, a11 = 0.5 * (1.0 + z), 0.5 * (1.0 - z)
        pinner = self.pinner_gain * sharing
        if self.check_pinner_range:
            self._warn(live, pinner, t)
        rotation = pinner - self.phase
        degree = table.degree
        k = degree + 1.0
        if len(live):
            worst = live[np.argmax(k[live] * dt > 1.0)]
            check_first_order_step(int(k[worst]), dt)
        keep = 1.0 - degree * dt
        w = 1.0 - k * dt
        s00, s11 = table.sum(a00), table.sum(a11)
        s10r, s10i = table.sum(a10r), table.sum(a10i)
        # (w + dt conj(e^{-i rotation})) rho_10 + dt s_10, with e^{-i r} = cos(-r) + i sin(-r)
        fr, fi = w + dt * np.cos(-rotation), -(dt * np.sin(-rotation))
        r10r = (fr * a10r - fi * a10i) + dt * s10r
        r10i = (fr * a10i + fi * a10r) + dt * s10i
        r00 = keep * a00 + dt * s00
        r11 = keep * a11 + dt * s11
        mixed = purity < 1.0
        if np.any(mixed[live]):
            p = np.where(mixed, purity, 1.0)
            c = ((1.0 - p) * 0.5) * (r00 + r11)
            r00 = np.where(mixed, p * r00 + c, r00)
            r11 = np.where(mixed, p * r11 + c, r11)
            r10r, r10i = np.where(mixed, p * r10r, r10r), np.where(mixed, p * r10i, r10i)
        ex = np.minimum(1.0, np.maximum(-1.0, 2.0 * r10r))
        ey = np.minimum(1.0, np.maximum(-1.0, 2.0 * r10i))
        if self.shots:
            ex, ey = self._sample(live, ex, ey)
        self.phase[live] = self._readout(ex[live], ey[live])
        tel = self.telemetry
        tel[:] = np.nan
        tel[0, live], tel[1, live] = self.phase[live], pinner[live]
        tel[2, live], tel[3, live], tel[4, live] = 2.0 * r10r[live], 2.0 * r10i[live], (r00 - r11)[live]
        return self.phase / self.pinner_gain, self.phase.copy()

    def _sample(self, live: np.ndarray, ex: np.ndarray, ey: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shot estimates of <x> then <y> per DER, from its own stream, in the per-DER controller's order."""
        ex, ey = ex.copy(), ey.copy()
        shots = self.shots
        for k in live.tolist():
            rng = self.streams.rngs[k]
            ex[k] = (2.0 * rng.binomial(shots, 0.5 * (1.0 + ex[k])) - shots) / shots
            ey[k] = (2.0 * rng.binomial(shots, 0.5 * (1.0 + ey[k])) - shots) / shots
        return ex, ey

    def _readout(self, ex: np.ndarray, ey: np.ndarray) -> list[float]:
        if self.mode == "qdc":
            return [math.acos(min(1.0, max(-1.0, x))) for x in ex.tolist()]
        return [math.atan2(y, x) for x, y in zip(ex.tolist(), ey.tolist(), strict=True)]

    def _warn(self, live: np.ndarray, pinner: np.ndarray, t: float) -> None:
        bad = live[~self._warned[live] & ~((pinner[live] >= 0.0) & (pinner[live] < 0.5 * np.pi))]
        for k in bad.tolist():
            der = self.ids[k]
            self._warned[k] = True
            self.warnings_by_der[der] = (
                f"DER {der}: pinner {pinner[k]:.3f} rad left (0, pi/2) at t = {t:.3f} s: outside the range the "
                f"gain {self.pinner_gain:g} was chosen for")
            log.warning(self.warnings_by_der[der])
