"""What flows between the plant, the DERs and the channel, as plain data.

These mirror the ``qsdc_msgs`` interfaces field by field; the ROS shell converts
between the two and nothing else. They are slotted dataclasses (treated as
immutable; not frozen, because frozen dataclasses cost several microseconds
per construction in the per-step loop).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(slots=True)
class TwinPair:
    """Two identical qubits a DER prepared for one neighbour at one step.

    ``first`` goes into the receiver's sigma_x register, ``second`` into its sigma_y register.
    """

    first: np.ndarray
    second: np.ndarray


def identical_twins(state: np.ndarray) -> TwinPair:
    """Two twins sharing one density matrix (made read-only), as a DER prepares them."""
    state.flags.writeable = False
    return TwinPair(state, state)


@dataclass(slots=True)
class Measurement:
    """Plant -> DER at step ``step`` (time ``t`` = step * dt, s); see ``qsdc_msgs/Measurement``."""

    step: int
    t: float
    der_id: int
    connected: bool
    neighbors: tuple[int, ...]
    sharing_signal: float
    droop_gain: float = 0.0
    output: float = 0.0
    local_value: float = 0.0
    mixing_purity: float = 1.0


@dataclass(slots=True)
class Command:
    """DER -> plant for step ``step``: secondary correction (plant units) and controller phase (rad)."""

    step: int
    der_id: int
    secondary: float
    phase: float


@dataclass(slots=True)
class Telemetry:
    """A DER's local quantities after a step: phase and pinner (rad), own-qubit Bloch vector."""

    step: int
    der_id: int
    phase: float
    pinner: float
    bloch: tuple[float, float, float]


@dataclass(slots=True)
class Alarm:
    """A receiver's sequential test fired on link ``source``>``der``: it stops using that link.

    ``step`` and ``t`` (s) are of the check that raised it; ``checks`` and ``failures``
    count the checked copies of the link so far.
    """

    source: int
    der: int
    step: int
    t: float
    checks: int
    failures: int

    @property
    def link(self) -> str:
        """The directed link as ``"i>j"``."""
        return f"{self.source}>{self.der}"

    def as_dict(self) -> dict:
        """The ``summary.json`` entry: link, t (s), der (the receiver), step, checks, failures."""
        return {"link": self.link, "t": self.t, "der": self.der, "step": self.step, "checks": self.checks,
                "failures": self.failures}
