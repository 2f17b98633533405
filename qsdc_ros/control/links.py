"""The two ends of a directed link i>j as the DERs handle them: keyed pairs, check pairs, noise, the test.

Sender i (:func:`link_pair`): on a data step the twins are prepared at
phi_i + k_ij(t); on a check step (chosen by the link's key stream) they are
two copies of the check state (theta_c, phi_c) instead.

Receiver j (:class:`IncomingLink`): what arrives first crosses the channel
model (depolarizing, probability p per qubit) and, on a physical link, the
link's herald (misalignment and dark counts; whether a copy arrived at all is
the register's business, :mod:`.lossy_register`); on a check step both copies are
measured against the check state, the outcomes go to the link's CUSUM and
the pair is not used; on a data step Rz(-k_ij) takes the key off both copies.
After an alarm, or when the link has no key (refused), the receiver leaves
the link out; so it does, for that step, when the link's key pool could not cover
the step (``key_mode = otp``: the stream draws None, the sender sent nothing).
"""

from __future__ import annotations

from ..link.arrivals import CopyArrival
from ..quantum.channel import depolarizing
from ..quantum.states import qubit_state, rotate_phase
from ..security.check_pairs import measure_check_pair
from ..security.link_keys import DrawStream
from ..security.sequential_test import CusumDesign, CusumMonitor
from .signals import TwinPair, identical_twins


def link_pair(stream: DrawStream, step: int, theta: float, phase: float) -> TwinPair | None:
    """The pair the sender puts on a keyed link at ``step``: its state (theta, phase + k) or the check pair (rad);
    None on a step the link's pool could not cover."""
    draw = stream.draw(step)
    if draw is None:  # a starved step (key_mode = otp): nothing is sent
        return None
    if draw.check:
        return identical_twins(qubit_state(draw.theta_c, draw.phi_c))
    return identical_twins(qubit_state(theta, phase + draw.phase_key))


def received_pair(pair: TwinPair, arrival: CopyArrival) -> TwinPair:
    """Both copies of ``pair`` as held given their heralds (identical twins stay one shared array)."""
    first = arrival.state(pair.first)
    return TwinPair(first, first if pair.second is pair.first else arrival.state(pair.second))


class IncomingLink:
    """Link ``source``>``destination`` at its receiver.

    Parameters
    ----------
    source, destination : int
        DER ids of the sender and of the receiver (this DER).
    seed : int
        Run seed; with (step, source, destination) it decides the check outcomes.
    stream : LinkKeyStream or OtpStream, optional
        The link's key stream (keyed mode); None for the unkeyed modes (noise only).
    channel_noise : float
        Depolarizing probability p per received qubit (dimensionless).
    design : CusumDesign, optional
        The sequential test, when the stream has check steps.
    refused : str, optional
        Why the link has no key; it is then never used.
    arrival : CopyArrival, optional
        How a copy crosses the physical link (fiber, detectors); None for the ideal channel.
    """

    __slots__ = (
        "arrival",
        "destination",
        "monitor",
        "noise",
        "raised",
        "refused",
        "seed",
        "source",
        "starved",
        "stream",
    )

    def __init__(self, source: int, destination: int, seed: int, stream: DrawStream | None = None,
                 channel_noise: float = 0.0, design: CusumDesign | None = None, refused: str | None = None,
                 arrival: CopyArrival | None = None):
        self.source, self.destination, self.seed = source, destination, seed
        self.stream, self.noise, self.refused, self.arrival = stream, channel_noise, refused, arrival
        self.monitor = CusumMonitor(design) if design is not None and stream is not None else None
        self.raised = False  # set by the copy that raised the alarm, cleared by the controller
        self.starved = 0  # steps the link's key pool could not cover (key_mode = otp)

    @property
    def listening(self) -> bool:
        """False once the link is refused or alarmed: its packets are no longer needed nor used."""
        return self.refused is None and not (self.monitor is not None and self.monitor.alarmed)

    def expects(self, step: int) -> bool:
        """True when a packet of ``step`` is needed: the link is listening and (otp) its pool covered the step."""
        return self.listening and (self.stream is None or self.stream.draw(step) is not None)

    def through_channel(self, pair: TwinPair) -> TwinPair:
        """``pair`` as it leaves the channel model (depolarized with probability p per qubit), as held given its
        heralds on a physical link."""
        if self.noise:
            first = depolarizing(pair.first, self.noise)
            pair = TwinPair(first, first if pair.second is pair.first else depolarizing(pair.second, self.noise))
        return pair if self.arrival is None else received_pair(pair, self.arrival)

    @property
    def lossy(self) -> bool:
        """True when a copy may not arrive (a physical link of transmittance below 1)."""
        return self.arrival is not None and not self.arrival.certain

    def check(self, step: int, pair: TwinPair) -> tuple[bool, bool]:
        """(first failed, second failed): both received copies measured against the check state of ``step``."""
        if self.stream is None:
            raise ValueError(f"link {self.source}>{self.destination} has no key stream: it sends no check pairs")
        draw = self.stream.draw(step)
        if draw is None:
            raise ValueError(f"link {self.source}>{self.destination}: no key for step {step}")
        return measure_check_pair(pair.first, pair.second, draw.theta_c, draw.phi_c, self.seed, step,
                                  self.source, self.destination)

    def accept(self, step: int, pair: TwinPair | None) -> TwinPair | None:
        """The copies to evolve with (key taken off), or None on a check step or when not listening; ``pair`` is
        None only for a step the link does not expect (:meth:`expects`)."""
        if not self.listening:
            return None
        draw = None if self.stream is None else self.stream.draw(step)
        if self.stream is not None and draw is None:  # starved: the sender sent nothing
            self.starved += 1
            return None
        if pair is None:
            raise KeyError(f"link {self.source}>{self.destination} step {step}: no pair")
        pair = self.through_channel(pair)
        if self.stream is None or draw is None:  # draw is None only without a stream (see above)
            return pair
        if draw.check:
            for failed in self.check(step, pair):
                if self.monitor is not None and self.monitor.observe(failed):
                    self.raised = True
            return None
        first = rotate_phase(pair.first, -draw.phase_key)
        second = first if pair.second is pair.first else rotate_phase(pair.second, -draw.phase_key)
        return TwinPair(first, second)
