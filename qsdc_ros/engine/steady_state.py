"""A one-time-pad link once its pre-shared pool is spent: what it spends, what its BB84 makes, and ε per hour.

A run of 30 s lives on its pre-shared pool, so its own certificate (:mod:`.certificate`) says nothing of the
blocks an hour would spend. This module extrapolates analytically, at the expected counts, for one directed link
of profile ``profile`` over ``km`` km in ``key_mode = otp`` with ``copy_attempts = auto``:

* spending: b bits a step (:class:`~qsdc_ros.otp.layout.OtpLayout` of the check fraction and the copies of
  ``shots`` x the auto attempts), b / dt bit/s;
* supply: a block of l bits every T s (the finite-key length at the profile's block size), each block first paying
  the w bits of its post-processing messages' tags; the net rate (l - w) / T (:func:`~qsdc_ros.otp.consumption
  .net_key_rate`); the link is *sustainable* when the net rate is at least the spending;
* per hour, B_made = 3600 / T blocks made (each pays its messages' tags), B_spent = min(B_made, (3600 b / dt +
  B_made w) / l) blocks whose bits the pool spends (a run's pools: ``continuous`` supply; with ``on-demand`` supply
  the link makes only what it spends, B_made = B_spent = min(3600 / T, 3600 b / dt / (l - w))), and
  P = (3600 / dt) min(1, net / spending) packet tags (a starved step sends no packet);
* ε per hour of the link, by the union bound of the run's certificate:

      ε/h = B_spent (ε_sec + ε_cor) + P (l_p + 1)/p + B_made Σ_m (l_m + 1)/p,

  l_p the words of a channel packet's tag, l_m those of message m of a block (Wegman and Carter 1981).

:func:`choose_epsilon` takes the largest ε_sec of :data:`EPS_LADDER` whose ε per hour over the scenario's links
meets a target; a smaller ε_sec shortens every block (the finite-key bound at that ε), so the net rate is the one
at the chosen ε.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

from ..link.attempts import ATTEMPTS_CAP, model_attempts
from ..link.block_messages import block_messages
from ..link.profiles import LinkProfile
from ..otp.layout import OtpLayout, copies_per_step
from ..otp.supply import tag_cost
from ..otp.wegman_carter import forgery_bound
from .certificate import CHANNEL_PACKET_BYTES, HOUR_S

#: the ε_sec a secure-reach search tries, largest first (dimensionless)
EPS_LADDER: tuple[float, ...] = tuple(10.0 ** -k for k in range(9, 16))
#: how a link's BB84 runs in steady state (:class:`LinkUse`)
SUPPLIES = ("continuous", "on-demand")
#: the default target of ε per hour over a scenario's links (dimensionless per hour)
EPSILON_PER_HOUR = 1e-9


@dataclass(frozen=True)
class LinkUse:
    """How a scenario uses every one of its links: the step, shots, check fraction, auto attempts' target.

    Attributes
    ----------
    dt : float
        Control step (s).
    shots : int
        Shots per twin and step (0: exact expectations, one copy per twin).
    check_fraction : float
        Share of the steps sent as check pairs (dimensionless).
    miss_target : float
        ``copy_miss_target`` of ``copy_attempts = auto`` (dimensionless).
    eps_cor : float
        ε_cor of every block (dimensionless).
    links : int
        Directed links of the scenario.
    supply : str
        ``continuous``: each link's BB84 makes block after block, as a run's pools take them, and every block made
        pays (and is charged) its messages' tags; ``on-demand``: a link makes only the blocks its pool spends.
    """

    dt: float
    shots: int
    check_fraction: float
    miss_target: float
    eps_cor: float
    links: int
    supply: str = "continuous"

    def __post_init__(self):
        if self.supply not in SUPPLIES:
            raise ValueError(f"unknown supply {self.supply!r}; the supplies are {', '.join(SUPPLIES)}")

    @classmethod
    def of(cls, scenario, supply: str = "continuous") -> LinkUse:
        """The use of ``scenario`` (a loaded Scenario): its settings and its communication links, both ways."""
        s = scenario.settings
        return cls(s.dt, s.shots, s.check_fraction, s.copy_miss_target, s.eps_cor,
                   2 * len(scenario.communication_edges), supply)


@dataclass(frozen=True)
class LinkSteadyState:
    """One directed link in steady state (the pre-shared pool spent), per :mod:`.steady_state`.

    Attributes
    ----------
    km : float
        Fiber length (km).
    eps_sec, eps_cor : float
        The blocks' finite-key parameters (dimensionless).
    attempts : int
        Auto attempts per copy and step.
    bits_per_step : int
        Pool bits a step takes (bits).
    spend_bps, key_bps : float
        Spending and net key rate (bit/s).
    block_bits, tag_bits : int
        A block's final key l and what its messages' tags take w (bits).
    block_s : float
        Time between blocks (s; inf when the link detects nothing).
    blocks_made_h, blocks_spent_h, packet_tags_h : float
        Per hour: blocks made, blocks whose bits are spent, packet tags checked.
    eps_blocks_h, eps_packets_h, eps_messages_h : float
        The three terms of ε per hour (dimensionless per hour).
    """

    km: float
    eps_sec: float
    eps_cor: float
    attempts: int
    bits_per_step: int
    spend_bps: float
    key_bps: float
    block_bits: int
    tag_bits: int
    block_s: float
    blocks_made_h: float
    blocks_spent_h: float
    packet_tags_h: float
    eps_blocks_h: float
    eps_packets_h: float
    eps_messages_h: float

    @property
    def eps_per_hour(self) -> float:
        """ε per hour of the link: the sum of its three terms."""
        return self.eps_blocks_h + self.eps_packets_h + self.eps_messages_h

    @property
    def sustainable(self) -> bool:
        """The net key rate covers the spending."""
        return self.key_bps >= self.spend_bps

    @property
    def load(self) -> float:
        """Spending over net key rate (<= 1: sustainable; inf without key)."""
        return self.spend_bps / self.key_bps if self.key_bps > 0 else math.inf

    def as_dict(self) -> dict:
        """The fields, with ``eps_per_hour`` and ``sustainable``; inf as None."""
        out = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()}
        return {**out, "eps_per_hour": self.eps_per_hour, "sustainable": self.sustainable}


def link_steady_state(profile: LinkProfile, km: float, use: LinkUse, eps_sec: float) -> LinkSteadyState:
    """One directed link of ``profile`` (its finite-key bound at ``eps_sec`` and ``use.eps_cor``) over ``km`` km
    used as ``use`` says, in steady state (:mod:`.steady_state`)."""
    profile = profile.with_epsilon(eps_sec, use.eps_cor)
    attempts = model_attempts(profile.at(km), use.miss_target, ATTEMPTS_CAP)
    bits = OtpLayout(use.check_fraction, copies_per_step(use.shots, attempts)).bits
    spend = bits / use.dt
    rate = profile.finite_key(km)
    f = rate.result
    messages = [m.bytes for m in block_messages(f.counts, rate.params, f.leaked_ec, f.length)]
    tags_all = tag_cost(messages)[1]
    completes = f.length > tags_all  # as the supply does: a block whose key would not pay its tags aborts
    if not completes:
        messages = [m.bytes for m in block_messages(f.counts, rate.params, f.leaked_ec, f.length, completes=False)]
    _n, tag_bits, forgery = tag_cost(messages)
    block_s = rate.block_time_s if math.isfinite(rate.block_time_s) and rate.block_time_s > 0 else math.inf
    made = HOUR_S / block_s
    l_bits = int(f.length) if completes else 0
    key = (l_bits - tag_bits) / block_s if completes else 0.0
    if use.supply == "on-demand":  # the blocks the pool needs, each paying its own tags: B = 3600 b/dt / (l - w)
        made = spent = min(made, HOUR_S * spend / (l_bits - tag_bits)) if l_bits else made
    else:
        spent = min(made, (HOUR_S * spend + made * tag_bits) / l_bits) if l_bits else 0.0
    packets = HOUR_S / use.dt * min(1.0, key / spend)
    return LinkSteadyState(float(km), eps_sec, use.eps_cor, attempts, bits, spend, key, l_bits, tag_bits, block_s,
                           made, spent, packets, spent * (eps_sec + use.eps_cor),
                           packets * forgery_bound(CHANNEL_PACKET_BYTES), made * forgery)


@dataclass(frozen=True)
class SecurePoint:
    """A scenario's links at one length: the ε_sec chosen (None when none of the ladder meets the target; the link
    is then shown at the ladder's smallest), one link's steady state, the links' ε per hour against the target.

    Attributes
    ----------
    km : float
        Fiber length of every link (km).
    eps_sec : float or None
        The largest ε_sec of the ladder that meets the target.
    link : LinkSteadyState
        One directed link (every link alike: one profile, one length).
    links : int
        Directed links.
    target : float
        ε per hour at most (dimensionless per hour).
    """

    km: float
    eps_sec: float | None
    link: LinkSteadyState
    links: int
    target: float

    @property
    def eps_per_hour(self) -> float:
        """ε per hour over every link (dimensionless per hour)."""
        return self.links * self.link.eps_per_hour

    @property
    def secure(self) -> bool:
        """ε per hour meets the target."""
        return self.eps_sec is not None

    @property
    def sustainable(self) -> bool:
        """Every link's net key rate covers its spending."""
        return self.link.sustainable

    def terms(self) -> dict[str, float]:
        """ε per hour over the links by term: BB84 blocks spent, packet tags, BB84 message tags."""
        n, s = self.links, self.link
        return {"blocks_spent": n * s.eps_blocks_h, "packet_tags": n * s.eps_packets_h,
                "message_tags": n * s.eps_messages_h}


def choose_epsilon(profile: LinkProfile, km: float, use: LinkUse, target: float = EPSILON_PER_HOUR,
                   ladder: Sequence[float] = EPS_LADDER) -> SecurePoint:
    """The largest ε_sec of ``ladder`` at which ε per hour over the ``use.links`` links of ``profile`` at ``km`` is
    at most ``target``, with the link's steady state at it."""
    state = None
    for eps in sorted(ladder, reverse=True):
        state = link_steady_state(profile, km, use, eps)
        if use.links * state.eps_per_hour <= target:
            return SecurePoint(float(km), eps, state, use.links, target)
    if state is None:
        raise ValueError("the ladder of eps_sec is empty")
    return SecurePoint(float(km), None, state, use.links, target)
