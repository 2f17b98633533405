"""The quantum secondary controller of one DER: QSDC (random theta) and QDC (equator).

One step, given the plant's measurement and the twin pairs of the connected
neighbours:

1. the pinner is ``pinner_gain * sharing_signal`` (k n_i P_i, c m_i I_i, or the
   target phase itself);
2. each twin register (own twin plus the neighbours' twins) evolves for dt with
   Rz(pinner - phi) and the swaps;
3. the mixing fault, if any, depolarizes the own qubit;
4. sigma_x is measured on one twin, sigma_y on the other; QSDC reads
   phi = atan2(<y>, <x>), QDC phi = arccos(<x>);
5. the command is ``phi / pinner_gain``.

The pair the DER sends at the next step is prepared from that phi with a fresh
theta (QSDC) or theta = pi/2 (QDC).

The keyed mode (qsdc-keyed) prepares one pair per outgoing link i>j, at
phi_i + k_ij(t) or, on the link's check steps, a check pair; the receiving
controller takes the key off, measures check pairs, runs the link's
sequential test and leaves alarmed links out (:mod:`qsdc_ros.control.links`).
Every mode passes what it receives through the channel-noise model first.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from ..link.arrivals import CopyArrival, arrival_rng, sample_pair
from ..otp.layout import grid_theta
from ..quantum.measurement import measure_expectation, readout_qdc, readout_qsdc
from ..quantum.register import LocalRegister
from ..quantum.states import depolarize, qubit_state
from ..security.link_keys import DrawStream, KeySource
from ..security.sequential_test import CusumDesign
from .links import IncomingLink, link_pair
from .lossy_register import lossy_readout
from .signals import Alarm, Command, Measurement, Telemetry, TwinPair, identical_twins

MODES = ("qsdc", "qdc", "qsdc-keyed")

#: the arrival of a copy over the ideal channel: always
CERTAIN = CopyArrival(1.0, 1.0, 0.0)

log = logging.getLogger(__name__)


def der_rng(seed: int, der_id: int) -> np.random.Generator:
    """The random stream of DER ``der_id`` in a run with ``seed``; the same in every engine."""
    return np.random.default_rng([seed, der_id])


class QuantumController:
    """Per-DER QSDC/QDC controller that owns its quantum register and random stream.

    Parameters
    ----------
    der_id : int
        1-based DER id.
    mode : {"qsdc", "qdc", "qsdc-keyed"}
        QSDC draws theta uniformly in (0, pi) each step and reads atan2; QDC uses
        theta = pi/2 and arccos; qsdc-keyed is QSDC with a secret phase key per
        directed link and optional check pairs.
    phase0 : float
        Initial phase phi_i(0) (rad).
    seed : int
        Run seed; the DER's stream is :func:`der_rng` (seed, der_id).
    pinner_gain : float
        Scale from the plant's sharing signal to the pinner: k (rad/Hz), c (rad/V), or 1.
    shots : int
        Shots per twin measurement; 0 for exact expectations.
    integrator : {"first-order", "exact"}
        Lindblad step of the register.
    theta0 : float, optional
        Polar angle (rad) of the first prepared pair (QSDC); random when omitted.
    check_pinner_range : bool
        Warn once (logged, and kept in :attr:`warnings`) when the pinner leaves
        [0, pi/2), the range the gain k or c was chosen for (microgrid scenarios;
        0 is allowed: a DER that just rejoined carries no current yet).
    link_keys : LinkKeys or OtpLinkKeys, optional
        Secrets of this DER's links (keyed mode, required there).
    check_fraction : float
        Fraction f of steps per link that are check steps (keyed mode only).
    channel_noise : float
        Depolarizing probability p per received qubit (dimensionless).
    cusum : CusumDesign, optional
        The sequential test of every incoming link (required when f > 0).
    arrivals : mapping of int to CopyArrival, optional
        How copies from each neighbour cross its physical link (fiber, detectors: see
        :mod:`qsdc_ros.link.arrivals`); a neighbour not in it, and every one when omitted, over the ideal
        channel. A copy that does not arrive is left out of the register (:mod:`.lossy_register`).
    neighbours : sequence of int
        The DER's neighbours in the communication graph (keyed mode with check pairs): on a
        step where one of its outgoing links sends a check pair, the DER prepares its own qubit
        and its data pairs with that check state's theta, so that an eavesdropper on several of
        its links cannot spot the check by a theta that differs from the other links'.
    theta_grid : bool
        Draw theta on the grid of the one-time-pad mode's check states (pi (m + 1/2) / 2^8, m uniform), so that
        data and check states have the same distribution (``key_mode = otp``).

    Attributes
    ----------
    alarms : list of Alarm
        Every alarm this DER raised, in order; it stops using those links.
    silent_steps : collections.Counter
        Neighbour id -> steps in which none of its copies arrived in any repetition (with shots; lossy links).
    starved_steps : dict of int to int
        Neighbour id -> steps its link's key pool could not cover (``key_mode = otp``), left out.
    """

    def __init__(self, der_id: int, mode: str, phase0: float, seed: int, pinner_gain: float = 1.0,
                 shots: int = 0, integrator: str = "first-order", theta0: float | None = None,
                 check_pinner_range: bool = False, link_keys: KeySource | None = None,
                 check_fraction: float = 0.0, channel_noise: float = 0.0, cusum: CusumDesign | None = None,
                 neighbours: Iterable[int] = (), arrivals: Mapping[int, CopyArrival] | None = None,
                 theta_grid: bool = False):
        if mode not in MODES:
            raise ValueError(f"unknown quantum controller mode {mode!r}; choose one of {MODES}")
        if pinner_gain <= 0:
            raise ValueError(f"pinner_gain must be > 0, got {pinner_gain}")
        if mode == "qsdc-keyed" and link_keys is None:
            raise ValueError("the keyed mode needs link_keys (the secrets of this DER's links)")
        if check_fraction and mode != "qsdc-keyed":
            raise ValueError("check pairs need the keyed mode (qsdc-keyed): without a phase key on the link a "
                             "check state could be told from data")
        if check_fraction and cusum is None:
            raise ValueError("check pairs need a sequential test design (cusum)")
        self.der_id, self.mode, self.phase = der_id, mode, float(phase0)
        self.pinner_gain, self.shots, self.integrator = pinner_gain, shots, integrator
        self.seed = seed
        self.rng = der_rng(seed, der_id)
        self._theta0 = theta0
        self.theta_grid = theta_grid
        self._prepared: tuple[int, float, float, TwinPair] | None = None
        self._sent: dict[int, TwinPair | None] = {}
        self.telemetry: Telemetry | None = None
        self.warnings: list[str] = []
        self.check_pinner_range = check_pinner_range
        self.link_keys, self.check_fraction, self.channel_noise, self.cusum = \
            link_keys, check_fraction, channel_noise, cusum
        self.neighbours = tuple(sorted(neighbours))
        self._streams: dict[tuple[int, int], DrawStream] = {}
        self._incoming: dict[int, IncomingLink] = {}
        self.alarms: list[Alarm] = []
        self.arrivals = dict(arrivals or {})
        self.silent_steps: Counter = Counter()

    def _draw_theta(self) -> float:
        if self.mode == "qdc":
            return 0.5 * np.pi
        if self._theta0 is not None:
            theta, self._theta0 = self._theta0, None
            return theta
        if self.theta_grid:
            return grid_theta(self.rng)
        theta = 0.0
        while theta == 0.0:  # open interval (0, pi)
            theta = self.rng.uniform(0.0, np.pi)
        return theta

    def _own(self, step: int) -> tuple[float, float, TwinPair]:
        """(theta, phase, own pair) of ``step``: prepared once per step, from the phase before the step (rad)."""
        if self._prepared is None or self._prepared[0] != step:
            theta = self._draw_theta()
            if self.check_fraction:
                theta = self._check_theta(step, theta)
            self._prepared = (step, theta, self.phase, identical_twins(qubit_state(theta, self.phase)))
            self._sent = {}
        return self._prepared[1:]

    def outgoing(self, step: int, destination: int | None = None) -> TwinPair | None:
        """The twin pair this DER sends to neighbour ``destination`` at ``step``.

        QSDC and QDC send one pair to every neighbour (``destination`` may be
        omitted). The keyed mode prepares one per link and needs ``destination``;
        it returns None for a link without a key (refused): send nothing on it.
        """
        theta, phase, own = self._own(step)
        if self.mode != "qsdc-keyed":
            return own
        if destination is None:
            raise ValueError("the keyed mode prepares one pair per link: call outgoing(step, destination)")
        if destination not in self._sent:
            if not self._keys.usable(self.der_id, destination):
                self._sent[destination] = None
            else:
                self._sent[destination] = link_pair(self._stream(self.der_id, destination), step, theta, phase)
        return self._sent[destination]

    def _check_theta(self, step: int, theta: float) -> float:
        """The theta of the first outgoing check pair of ``step`` (in neighbour order), else ``theta`` (rad)."""
        for j in self.neighbours:
            if self._keys.usable(self.der_id, j):
                draw = self._stream(self.der_id, j).draw(step)
                if draw is not None and draw.check:
                    return draw.theta_c
        return theta

    @property
    def _keys(self) -> KeySource:
        """The link secrets, which the keyed mode (the only reader) always has."""
        if self.link_keys is None:
            raise ValueError(f"DER {self.der_id}: mode {self.mode} has no link keys")
        return self.link_keys

    def _stream(self, source: int, destination: int) -> DrawStream:
        if (source, destination) not in self._streams:
            self._streams[(source, destination)] = self._keys.stream(source, destination, self.check_fraction)
        return self._streams[(source, destination)]

    def incoming(self, source: int) -> IncomingLink:
        """This DER's end of link ``source``>``der_id`` (created on first use)."""
        link = self._incoming.get(source)
        if link is None:
            stream = refused = None
            if self.mode == "qsdc-keyed":
                if self._keys.usable(source, self.der_id):
                    stream = self._stream(source, self.der_id)
                else:
                    refused = self._keys.refused.get((source, self.der_id), "no key")
            link = IncomingLink(source, self.der_id, self.seed, stream, self.channel_noise,
                                self.cusum if self.check_fraction else None, refused, self.arrivals.get(source))
            self._incoming[source] = link
        return link

    def listens_to(self, source: int, step: int | None = None) -> bool:
        """False for a link this DER does not use (refused, or stopped after an alarm), or (given ``step``) whose
        key pool could not cover ``step``: do not wait for it."""
        link = self.incoming(source)
        return link.listening if step is None else link.expects(step)

    @property
    def starved_steps(self) -> dict[int, int]:
        """Neighbour id -> steps its link's pool could not cover (``key_mode = otp``); only links with some."""
        return {j: link.starved for j, link in sorted(self._incoming.items()) if link.starved}

    def update(self, measurement: Measurement, received: Mapping[int, TwinPair], dt: float) -> Command:
        """Run one control step; ``received`` maps neighbour id -> its pair for this step, as it arrived.

        Only the neighbours listed in ``measurement.neighbors`` are used, in that
        order, except links this DER does not listen to, and links whose pair of
        this step is a check pair (measured here, then left out).
        """
        _, _, own = self._own(measurement.step)
        pinner = self.pinner_gain * measurement.sharing_signal
        if self.check_pinner_range and not self.warnings and not 0.0 <= pinner < 0.5 * np.pi:
            self.warnings.append(f"DER {self.der_id}: pinner {pinner:.3f} rad left (0, pi/2) at t = "
                                 f"{measurement.t:.3f} s: outside the range the gain {self.pinner_gain:g} "
                                 "was chosen for")
            log.warning(self.warnings[-1])
        rotation = pinner - self.phase
        links = [self.incoming(j) for j in measurement.neighbors]
        missing = [link.source for link in links if link.source not in received and link.expects(measurement.step)]
        if missing:
            raise KeyError(f"DER {self.der_id} step {measurement.step}: no pair from neighbours {missing}")
        pairs, used = [], []
        for link in links:
            pair = link.accept(measurement.step, received.get(link.source)) if link.listening else None
            if link.raised:
                link.raised = False
                self._alarm(link, measurement)
            if pair is not None:
                pairs.append(pair)
                used.append(link)
        if any(link.lossy for link in used):
            return self._lossy_update(measurement, own, pairs, used, rotation, dt, pinner)
        rho_x = LocalRegister(own.first, [p.first for p in pairs]).evolve(rotation, dt, self.integrator)
        if own.second is own.first and all(p.second is p.first for p in pairs):
            rho_y = rho_x  # identical twin registers evolve identically (in-process: shared arrays)
        else:
            rho_y = LocalRegister(own.second, [p.second for p in pairs]).evolve(rotation, dt, self.integrator)
        if measurement.mixing_purity < 1.0:
            rho_x = depolarize(rho_x, measurement.mixing_purity)
            rho_y = depolarize(rho_y, measurement.mixing_purity)
        ex = measure_expectation(rho_x, 0, self.shots, self.rng)
        ey = measure_expectation(rho_y, 1, self.shots, self.rng)
        return self._readout(measurement, ex, ey, rho_x, pinner)

    def _lossy_update(self, measurement: Measurement, own: TwinPair, pairs: Sequence[TwinPair],
                      used: Sequence[IncomingLink], rotation: float, dt: float,
                      pinner: float) -> Command:
        """The step when some copies may not have arrived (physical links)."""
        probabilities = [link.arrival.probability if link.arrival is not None else 1.0 for link in used]
        arrivals = None
        if self.shots:
            arrivals = [sample_pair(link.arrival or CERTAIN, self.shots,
                                    arrival_rng(self.seed, link.source, self.der_id, measurement.step))
                        for link in used]
        out = lossy_readout(own, pairs, probabilities, arrivals, rotation, dt, self.integrator,
                            measurement.mixing_purity, self.shots, self.rng)
        self.silent_steps.update(used[k].source for k in out.silent)
        return self._readout(measurement, out.ex, out.ey, out.rho_x, pinner)

    def _readout(self, measurement: Measurement, ex: float, ey: float, rho_x: np.ndarray, pinner: float) -> Command:
        """The phase read from the expectations, the telemetry and the command."""
        self.phase = readout_qdc(ex, ey) if self.mode == "qdc" else readout_qsdc(ex, ey)
        (r00, _), (r10, r11) = rho_x.tolist()
        self.telemetry = Telemetry(measurement.step, self.der_id, self.phase, pinner,
                                   (2.0 * r10.real, 2.0 * r10.imag, (r00 - r11).real))
        return Command(measurement.step, self.der_id, self.phase / self.pinner_gain, self.phase)

    def _alarm(self, link: IncomingLink, measurement: Measurement) -> None:
        monitor = link.monitor
        assert monitor is not None  # an alarm is raised by the link's monitor
        alarm = Alarm(link.source, self.der_id, measurement.step, measurement.t, monitor.copies, monitor.failures)
        self.alarms.append(alarm)
        log.warning(f"DER {self.der_id}: eavesdropper alarm on link {alarm.link} at t = {alarm.t:.2f} s "
                    f"({alarm.failures} of {alarm.checks} checked copies failed); no longer using the link")
