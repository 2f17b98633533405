"""A DER's one-time-pad keys (``key_mode = otp``): a pool and a stream per directed link of the DER.

Every DER builds its own :class:`OtpLinkKeys` from the scenario alone
(:func:`otp_link_keys`: seed, ``key_pool_bits``, the links' hardware and lengths,
which give the BB84 blocks of :mod:`.supply`), so the two ends of a link hold the
same pool in every engine without exchanging a bit. The controller asks it what it
asks the stream mode's :class:`~qsdc_ros.security.link_keys.LinkKeys` (``usable``,
``refused``, ``stream``); the DER node signs and checks its packets with
:meth:`OtpLinkKeys.tag_keystore`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping

from ..link.scenario_links import link_attempts
from ..schema.errors import ScenarioError
from ..schema.graph import neighbours
from ..schema.settings import AUTO
from .delivered import DeliveredPool
from .layout import CHECK_BITS, OtpLayout, check_threshold, copies_per_step
from .pool import KeyPool, Refill, Take
from .relay import RelayPlan, relay_plan
from .stream import OtpStream
from .supply import scenario_refills
from .wegman_carter import WegmanCarterTags


class OtpLinkKeys:
    """The otp keys of one DER's links: a pool and a stream per directed link, built on first use.

    It answers what :class:`~qsdc_ros.security.link_keys.LinkKeys` answers the keyed controller (``usable``,
    ``refused``, ``stream``); every link of the graph is usable (a starved step is left out step by step).

    Parameters
    ----------
    links : iterable of (int, int)
        The directed links (source, destination).
    seed : int
        Run seed of the pools' bits.
    initial_bits : int
        Pre-shared bits per link.
    refills : callable
        ``refills(source, destination)`` -> iterator of :class:`Refill` in completion order.
    copies : int or callable
        Copies per step on every link (:func:`~qsdc_ros.otp.layout.copies_per_step`), or ``copies(source,
        destination)`` -> those of each link (``copy_attempts=auto`` chooses the attempts per link).
    dt : float
        Control step (s).
    check_fraction : float
        f of every link (the controller asks for the same).
    plan : RelayPlan, optional
        With key relay (``key_relay = on``): the plan of the whole graph, whose streams these links share; the
        pools are then the plan's, not built here.
    pools : dict of (int, int) to KeyPool, optional
        The pools of the links, made elsewhere (``key_source = etsi014``: :class:`~.delivered.DeliveredPool`,
        which a key manager fills); ``seed``, ``initial_bits`` and ``refills`` are then not used.
    """

    origin = "the one-time-pad pools"

    def __init__(self, links: Iterable[tuple[int, int]], seed: int, initial_bits: int,
                 refills: Callable[[int, int], Iterator[Refill]], copies: int | Callable[[int, int], int],
                 dt: float, check_fraction: float = 0.0, plan: RelayPlan | None = None,
                 pools: Mapping[tuple[int, int], KeyPool] | None = None):
        self.links = frozenset(links)
        self.plan, self.pools = plan, pools
        self.seed, self.initial_bits, self.refills, self.copies, self.dt = seed, initial_bits, refills, copies, dt
        self.check_fraction = check_fraction
        #: the layout of every link when ``copies`` is one number (None when it is per link: :meth:`layout_of`)
        self.layout = plan.layout if plan is not None else \
            OtpLayout(check_fraction, copies) if isinstance(copies, int) else None
        if self.layout is None:
            OtpLayout(check_fraction, 2)  # refuses a check fraction the mode cannot draw, as one layout does
        self.refused: Mapping[tuple[int, int], str] = {}
        self.streams: dict[tuple[int, int], OtpStream] = {}
        self.tags = WegmanCarterTags(self)

    def usable(self, source: int, destination: int) -> bool:
        """True for a link of the graph."""
        return (source, destination) in self.links

    def layout_of(self, source: int, destination: int) -> OtpLayout:
        """What one step of link ``source``>``destination`` takes (its copies per step decide the phase key)."""
        if self.layout is not None:
            return self.layout
        copies = self.copies
        return OtpLayout(self.check_fraction, copies if isinstance(copies, int) else copies(source, destination))

    def stream(self, source: int, destination: int, check_fraction: float | None = None) -> OtpStream:
        """Link ``source``>``destination``'s stream (one per link: the controller and the tags share it)."""
        if check_fraction is not None and check_threshold(check_fraction) != check_threshold(self.check_fraction):
            raise ValueError(f"these pools draw check_fraction {self.check_fraction:g}, not {check_fraction:g}")
        link = (source, destination)
        if link not in self.streams:
            if link not in self.links:
                raise KeyError(f"link {source}>{destination} has no key pool: not a link of the graph")
            if self.plan is not None:
                self.streams[link] = self.plan.streams[link]
                return self.streams[link]
            pool = self.pools[link] if self.pools is not None else \
                KeyPool(source, destination, self.seed, self.initial_bits, self.refills(source, destination))
            self.streams[link] = OtpStream(pool, self.layout_of(source, destination), self.dt)
        return self.streams[link]

    def tag_keystore(self) -> WegmanCarterTags:
        """What signs and checks the packet tags of these links (one object, which counts the tags it checked)."""
        return self.tags

    def ledgers(self) -> dict[tuple[int, int], list[Take]]:
        """(source, destination) -> every take of that link's pool so far, of the links drawn from."""
        return {link: stream.pool.ledger for link, stream in self.streams.items()}

    def digests(self, through_step: int) -> dict[tuple[int, int], tuple[int, str]]:
        """(source, destination) -> (bits taken, ledger SHA-256) through ``through_step``, links in order: what
        two ends, or two engines, compare (:func:`~qsdc_ros.otp.pool.ledger_digest`)."""
        return {link: self.streams[link].pool.digest(through_step) for link in sorted(self.streams)}


def check_otp(scenario) -> None:
    """Raise ScenarioError for settings the one-time-pad mode cannot run with."""
    s = scenario.settings
    if s.link_keys != "pre-shared":
        source, key = scenario.culprit("link_keys")
        raise ScenarioError(source, key,
                            "key_mode=otp takes its keys from the link's pool (pre-shared bits, then the link's BB84 "
                            "blocks); use link_keys=pre-shared")
    if s.key_blocks == "per-pulse" and s.key_pool_intercept:
        source, key = scenario.culprit("key_pool_intercept")
        raise ScenarioError(source, key,
                            "an intercept-resend eavesdropper on the key exchange is modelled on block-level blocks; "
                            "use key_blocks=block-level (qsdc keys SCENARIO --intercept-resend LINKS attacks the "
                            "project's BB84 exchange)")
    if s.key_relay == "on" and s.copy_attempts == AUTO:
        source, key = scenario.culprit("key_relay")
        raise ScenarioError(source, key,
                            "key_relay=on charges every hop one step size, and copy_attempts=auto gives the links "
                            "steps of different sizes; give copy_attempts a number")
    if s.key_source == "etsi014":
        check_etsi014(scenario)
    if s.check_fraction and check_threshold(s.check_fraction) == 0:
        source, key = scenario.culprit("check_fraction")
        raise ScenarioError(source, key,
                            f"key_mode=otp draws the check step from {CHECK_BITS} key bits: check_fraction must be 0 "
                            f"or at least 2^-{CHECK_BITS}")


def check_etsi014(scenario) -> None:
    """Raise ScenarioError for settings a key manager's keys (``key_source = etsi014``) cannot serve."""
    s = scenario.settings
    if s.kme_key_bits % 8:
        source, key = scenario.culprit("kme_key_bits")
        raise ScenarioError(source, key, f"ETSI GS QKD 014 keys are whole bytes: {s.kme_key_bits} is not a multiple "
                                         "of 8")
    if s.key_relay == "on":
        source, key = scenario.culprit("key_relay")
        raise ScenarioError(source, key, "key_relay=on draws on every link's pool at once; a key manager's keys "
                                         "serve their own link (use key_source=links)")


def otp_link_keys(scenario, der_id: int, modelled: bool = False) -> OtpLinkKeys:
    """The pools of DER ``der_id``'s links of ``scenario``, both directions (its outgoing and incoming links),
    refilled by the links' BB84 blocks (with ``key_relay = on``: the streams of the scenario's
    :func:`~qsdc_ros.otp.relay.relay_plan`; with ``key_source = etsi014``: empty pools a key manager fills,
    :class:`~.delivered.DeliveredPool`, unless ``modelled``: the pools the DERs would model, which the run's own KME
    serves); ScenarioError for settings the mode cannot run with."""
    check_otp(scenario)
    s = scenario.settings
    links = [link for j in neighbours(scenario.communication_edges, der_id) for link in ((der_id, j), (j, der_id))]
    lengths = scenario.link_lengths

    def per_link(i: int, j: int) -> int:
        return copies_per_step(s.shots, link_attempts(s, i, j, lengths))

    # a number of attempts is every link's: one layout, as before auto
    copies = per_link if s.copy_attempts == AUTO else copies_per_step(s.shots, s.copy_attempts)
    pools = {link: DeliveredPool(*link, s.dt) for link in links} if s.key_source == "etsi014" and not modelled \
        else None
    return OtpLinkKeys(links, s.seed, s.key_pool_bits, lambda i, j: scenario_refills(s, i, j, lengths),
                       copies, s.dt, s.check_fraction, relay_plan(scenario) if s.key_relay == "on" else None, pools)
