"""What one step of a link takes from its pool in the one-time-pad mode: the fields, and so the bits per step.

Per directed link i>j and step t, both ends take the same bits from the link's
:class:`~qsdc_ros.otp.pool.KeyPool` (fields in this order, lowest bit first):

* ``check_bits`` = 10 bits (only when ``check_fraction`` > 0): the step is a check
  step when their value is below round(f 2^10), so the check fraction is f rounded
  to a multiple of 2^-10;
* ``theta_bits`` = 8 bits (idem): the check state's theta_c = pi (m + 1/2) / 2^8
  (unused on a data step; taken anyway, so that how many bits a step takes does not
  depend on whether it is a check step);
* ``phase_bits`` = b bits: the phase key k = 2 pi m / 2^b on a data step, the check
  state's phase phi_c = 2 pi m / 2^b on a check step;
* 61 bits: the pad of the step's Wegman-Carter packet tag (:mod:`.wegman_carter`),
  taken again when they spell p.

:attr:`OtpLayout.bits` is the one count of the bits a step takes: the streams
take it, the summaries report it and ``qsdc link --consumption``
(:mod:`.consumption`) turns it into bit/s.

The phase alphabet. All n copies a link carries in one step (two twins, times the
shots, times the attempts per copy) carry the same key k. In the symmetric
subspace, |psi(theta, phi + k)>^(x n) = sum_w c_w(theta) e^(i w (phi + k)) |D_w>
(|D_w> the Dicke state of weight w), so element (w, w') of its density matrix goes
as e^(i (w - w') (phi + k)). Averaged over k uniform on the 2^b phases 2 pi m / 2^b,
it is multiplied by (1/2^b) sum_m e^(2 pi i m d / 2^b), d = w - w' in [-n, n],
which is 1 when 2^b divides d and 0 otherwise. For 2^b > n only d = 0 survives,
which carries no phi: the key-averaged state of the step's copies is the same for
every phi, exactly. So b = n.bit_length() bits (the least b with 2^b > n): 2 bits
for two copies, ceil(log2(2N + 1)) for N shots. A check state's phi_c is uniform on
the same phases, so its key-averaged state is a data state's with theta = theta_c;
the DER's own theta is drawn on the same grid of 2^8 values in this mode
(:func:`grid_theta`), so a check step and a data step send the same average state.
"""

from __future__ import annotations

import math

import numpy as np

from .wegman_carter import KEY_BITS

CHECK_BITS = 10
THETA_BITS = 8


def copies_per_step(shots: int, copy_attempts: int = 1) -> int:
    """Copies of the own state a link carries per step: two twins, times max(shots, 1), times the attempts."""
    return 2 * max(int(shots), 1) * max(int(copy_attempts), 1)


def phase_bits(copies: int) -> int:
    """The least b with 2^b > ``copies``: key bits that make the key average of ``copies`` copies phase-free."""
    if copies < 1:
        raise ValueError(f"a step carries at least one copy, got {copies}")
    return int(copies).bit_length()


def check_threshold(check_fraction: float) -> int:
    """round(f 2^10): a step is a check step when its 10 check bits read below it (0: no check step)."""
    return round(check_fraction * (1 << CHECK_BITS))


def theta_on_grid(m: int) -> float:
    """The polar angle pi (m + 1/2) / 2^8 (rad) of grid point ``m`` in [0, 256)."""
    return math.pi * (m + 0.5) / (1 << THETA_BITS)


def grid_theta(rng: np.random.Generator) -> float:
    """A DER's own polar angle in this mode (rad): a uniform point of the check states' grid, drawn from ``rng``."""
    return theta_on_grid(int(rng.integers(1 << THETA_BITS)))


class OtpLayout:
    """How many bits a link's step takes, and what each field is for.

    Parameters
    ----------
    check_fraction : float
        f in [0, 1); rounded to a multiple of 2^-10 (0 only when f = 0).
    copies : int
        Copies per step on the link (:func:`copies_per_step`).
    """

    __slots__ = ("bits", "check_bits", "check_threshold", "pad_bits", "phase_bits", "theta_bits")

    def __init__(self, check_fraction: float, copies: int):
        if not 0.0 <= check_fraction < 1.0:
            raise ValueError(f"check_fraction must lie in [0, 1), got {check_fraction}")
        self.check_threshold = check_threshold(check_fraction)
        if check_fraction and self.check_threshold == 0:
            raise ValueError(f"check_fraction {check_fraction:g} is below 2^-{CHECK_BITS}, the least the "
                             "one-time-pad mode draws")
        checks = check_fraction > 0.0
        self.check_bits = CHECK_BITS if checks else 0
        self.theta_bits = THETA_BITS if checks else 0
        self.phase_bits = phase_bits(copies)
        self.pad_bits = KEY_BITS
        self.bits = self.check_bits + self.theta_bits + self.phase_bits + self.pad_bits

    @property
    def check_fraction(self) -> float:
        """The check fraction this layout draws (dimensionless)."""
        return self.check_threshold / (1 << CHECK_BITS)

    def fields(self, value: int) -> tuple[bool, float, float, int]:
        """(check, theta_c (rad), phase (rad), pad) of a step's ``bits`` bits read as ``value``."""
        check = theta_c = 0.0
        if self.check_bits:
            check = (value & ((1 << CHECK_BITS) - 1)) < self.check_threshold
            value >>= CHECK_BITS
            theta_c = theta_on_grid(value & ((1 << THETA_BITS) - 1))
            value >>= THETA_BITS
        phase = 2.0 * math.pi * (value & ((1 << self.phase_bits) - 1)) / (1 << self.phase_bits)
        return bool(check), theta_c, phase, value >> self.phase_bits
