"""The security certificate of a run: what its control traffic's secrecy and authenticity rest on, and with
``key_mode = otp`` the probability ε that they fail.

Three regimes, by controller and key mode (docs/keys.md, "The certificate of a run"):

* ``information-theoretic``: ``qsdc-keyed`` with ``key_mode = otp``. Every key bit is taken once from a
  link's pool and every packet carries a one-time-padded Wegman-Carter tag. By the union bound over
  the run's independent failure events (composable security: Portmann and Renner 2014),

      ε ≤ Σ_links [ B_spent (ε_sec + ε_cor) + T · (l + 1)/p ],

  with B_spent the BB84 blocks whose bits the link spent (each block ε_sec + ε_cor secure, Lim et al.
  2014; blocks taken in but never drawn from, and aborted blocks, add no key and no ε) and T the tags
  checked on the link, each forged with probability at most (l + 1)/p (Wegman and Carter 1981;
  :func:`~qsdc_ros.otp.wegman_carter.forgery_bound` of a channel packet's bytes). The pre-shared pool is an
  assumption (perfectly secret and authentic), stated with its size, not a term.
  A *starved* step leaves this regime as it is: the controller sends nothing on a starved link-step (no key
  is reused or expanded, nothing goes in the clear: :func:`~qsdc_ros.control.links.link_pair`), so
  starvation costs the control loop a neighbour for that step, not secrecy; the line says how many.
* ``computational``: ``qsdc-keyed`` with ``key_mode = stream``: the phase keys are keyed BLAKE2b-256 of the
  step under HMAC-SHA256 of the link's secret, the tags HMAC-SHA256 (:mod:`qsdc_ros.security.link_keys`):
  secure against an attacker who cannot tell those functions from random. No ε.
* ``none``: ``qsdc``, ``qdc`` (φ readable from the copies, docs/security.md), ``dapi`` (its values travel in
  the clear), ``none`` and the benchmark floor.

The terms of a link are a tuple of :class:`Term` (name, count, ε), so a new kind of charge is one more term
(:func:`link_part`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ..control.registry import controller_kind
from ..otp.summary import scenario_pools
from ..otp.wegman_carter import forgery_bound
from ..security.bb84 import VERIFY_BITS, Bb84Config

REGIMES = ("information-theoretic", "computational", "none")
#: bytes a channel packet's Wegman-Carter tag covers: "channel", the step, stamp and link ids (20 bytes), and per
#: twin its dimension and lengths (12 bytes) with the 2x2 density matrix's real and imaginary parts (64 bytes);
#: ``qsdc_ros.ros.transport.codec._signed_bytes`` (tests/ros checks the two agree)
CHANNEL_PACKET_BYTES = 7 + 20 + 2 * (12 + 64)
#: a second of simulated time per hour
HOUR_S = 3600.0
#: the stream mode's primitives (qsdc_ros/security/link_keys.py)
STREAM_PRIMITIVE = "BLAKE2b-256 keyed by HMAC-SHA256 of each link's secret (phase keys, check draws), HMAC-SHA256 tags"


@dataclass(frozen=True)
class Term:
    """One charge of a link's ε: what it counts, how many, and their ε (dimensionless, the sum of theirs)."""

    name: str
    count: int
    epsilon: float

    def as_dict(self) -> dict:
        """``{"name", "count", "epsilon"}``."""
        return {"name": self.name, "count": self.count, "epsilon": self.epsilon}


@dataclass(frozen=True)
class LinkPart:
    """What one directed link adds to a run's ε, and what it did besides.

    Attributes
    ----------
    link : str
        ``"i>j"``.
    terms : tuple of Term
        The charges; :attr:`epsilon` is their sum.
    blocks_aborted : int
        BB84 blocks that added no key (no ε: no bit of theirs is used).
    starved_steps : int
        Steps the pool could not cover (nothing was sent on the link then).
    pre_shared_bits : int
        The pre-shared pool the link started with (bits): an assumption, not a term.
    """

    link: str
    terms: tuple[Term, ...]
    blocks_aborted: int = 0
    starved_steps: int = 0
    pre_shared_bits: int = 0

    @property
    def epsilon(self) -> float:
        """Σ of the terms' ε (dimensionless)."""
        return sum(t.epsilon for t in self.terms)

    def count(self, name: str) -> int:
        """The count of term ``name`` (0 when the link has no such term)."""
        return sum(t.count for t in self.terms if t.name == name)

    def as_dict(self) -> dict:
        """The link's ``security.links`` entry of ``summary.json``."""
        return {"epsilon": self.epsilon, "terms": [t.as_dict() for t in self.terms],
                "blocks_aborted": self.blocks_aborted, "starved_steps": self.starved_steps,
                "pre_shared_bits": self.pre_shared_bits}


BLOCKS, TAGS, BB84_TAGS = "BB84 blocks spent", "packet tags checked", "BB84 message tags"


@dataclass(frozen=True)
class SecurityCertificate:
    """What a run proves about its control traffic (:mod:`.certificate`).

    Attributes
    ----------
    regime : str
        One of :data:`REGIMES`.
    primitive : str
        What the regime rests on: the computational primitives, or why there is no security.
    t_end : float
        Simulated time of the run (s).
    links : tuple of LinkPart
        Per directed link (information-theoretic only).
    assumptions : tuple of str
        What ε does not cover.
    trusted : tuple of int
        DERs trusted with key (a key relay's); named in the assumptions when there are any.
    key_origin : str
        Where the keys came from (one-time pads: :func:`key_origin`); "" otherwise.
    """

    regime: str
    primitive: str = ""
    t_end: float = 0.0
    links: tuple[LinkPart, ...] = ()
    assumptions: tuple[str, ...] = ()
    trusted: tuple[int, ...] = field(default=())
    key_origin: str = ""

    def __post_init__(self):
        if self.regime not in REGIMES:
            raise ValueError(f"unknown regime {self.regime!r}; the regimes are {', '.join(REGIMES)}")

    @property
    def epsilon(self) -> float | None:
        """ε of the run, the union bound over every link's terms (dimensionless); None outside the
        information-theoretic regime."""
        return sum(p.epsilon for p in self.links) if self.regime == REGIMES[0] else None

    @property
    def epsilon_per_hour(self) -> float | None:
        """ε scaled to an hour of simulated time, ε 3600 s / t_end: the rate of the same run going on."""
        eps = self.epsilon
        return None if eps is None or self.t_end <= 0 else eps * HOUR_S / self.t_end

    def total(self, name: str) -> int:
        """The count of term ``name`` over the links."""
        return sum(p.count(name) for p in self.links)

    @property
    def all_assumptions(self) -> tuple[str, ...]:
        """:attr:`assumptions`, and the trusted DERs when there are any."""
        if not self.trusted:
            return self.assumptions
        ders = ", ".join(str(d) for d in self.trusted)
        return (*self.assumptions, f"DER(s) {ders} relay key and are trusted with it")

    def line(self) -> str:
        """One line for the run's printout: ``security: information-theoretic, ε ≤ ...``."""
        if self.regime != REGIMES[0]:
            return f"security: {self.regime} ({self.primitive})"
        out = (f"security: {self.regime}, ε ≤ {self.epsilon:.2g} ({self.epsilon_per_hour:.2g} per hour): "
               f"{len(self.links)} links, {self.total(BLOCKS)} BB84 blocks spent, {self.total(TAGS)} tags"
               + (f" and {self.total(BB84_TAGS)} on BB84's messages" if self.total(BB84_TAGS) else ""))
        aborted = sum(p.blocks_aborted for p in self.links)
        starved = sum(p.starved_steps for p in self.links)
        if aborted:
            out += f", {aborted} blocks aborted (no key)"
        if starved:
            out += f", {starved} link-steps starved (nothing sent)"
        bits = sorted({p.pre_shared_bits for p in self.links})
        if bits:
            out += f"; assumes {'/'.join(str(b) for b in bits)} pre-shared bits per link"
        if self.trusted:
            out += f", trusts DER(s) {', '.join(str(d) for d in self.trusted)}"
        if "ETSI" in self.key_origin:
            out += f"; keys from {self.key_origin}"
        return out

    def as_dict(self) -> dict:
        """``summary.json``'s ``security``: regime, primitive, ε and ε per hour (null outside the
        information-theoretic regime), the links' parts, the assumptions, the trusted DERs, the line."""
        return {"regime": self.regime, "primitive": self.primitive, "epsilon": self.epsilon,
                "epsilon_per_hour": self.epsilon_per_hour,
                "links": {p.link: p.as_dict() for p in self.links}, "assumptions": list(self.all_assumptions),
                "trusted": list(self.trusted), "key_origin": self.key_origin, "line": self.line()}


def block_epsilon(settings) -> float:
    """ε of one BB84 block of a run's pools (dimensionless): eps_sec + eps_cor of its block-level blocks (Lim et al.
    2014), or for per-pulse blocks the project's exchange's: its estimate's and privacy amplification's ε each
    (:class:`~qsdc_ros.security.bb84.Bb84Config`) and its 64-bit verification hash's 2^-64."""
    if settings.key_blocks == "per-pulse":
        return 2.0 * Bb84Config.epsilon + 2.0 ** -VERIFY_BITS
    return settings.eps_sec + settings.eps_cor


def link_part(name: str, pool: Mapping, per_block: float, checked: int = 0) -> LinkPart:
    """Link ``name``'s part from its ``key_pools`` entry: its blocks spent x ``per_block``, and its tags x the
    forgery bound of a channel packet, and the tags of its BB84 blocks' messages (the pool's ``auth_tags``, their bounds
    summed in ``auth_forgery``). Packet tags: one per step the pool padded (``steps_drawn - starved_steps``, the
    packets a run's receivers check), or ``checked`` (the tags' verified count) when an engine counted more, as
    forgeries make it."""
    tags = max(int(pool["steps_drawn"]) - int(pool["starved_steps"]), int(checked))
    blocks = int(pool["blocks_spent"])
    terms = [Term(BLOCKS, blocks, blocks * per_block),
             Term(TAGS, tags, tags * forgery_bound(CHANNEL_PACKET_BYTES)),
             # every tag of the blocks' post-processing messages the pool paid (aborted blocks' too): a forgery's
             # chance each, their bounds summed by the pool
             Term(BB84_TAGS, int(pool.get("auth_tags", 0)), float(pool.get("auth_forgery", 0.0)))]
    return LinkPart(name, tuple(terms), int(pool["blocks_aborted"]), int(pool["starved_steps"]),
                    int(pool["pre_shared_bits"]))


def key_origin(settings) -> str:
    """Where a one-time-pad run's keys came from, in a phrase: the DERs' own model of the links, the run's own key
    manager serving that model (ETSI GS QKD 014), or an external key manager."""
    if settings.key_source != "etsi014":
        return "the simulated links (each DER's model)"
    if not settings.kme:
        return "the run's own ETSI GS QKD 014 KME, serving the simulated links"
    return f"the ETSI GS QKD 014 KME of {settings.kme}"


def _otp(scenario, key_pools: Mapping[str, Mapping], tags_checked: Mapping[str, int], trusted) -> SecurityCertificate:
    s = scenario.settings
    external = s.key_source == "etsi014" and bool(s.kme)
    # an external KME's keys come with its own epsilon, which this project does not know: an assumption, not a term
    per_block = 0.0 if external else block_epsilon(s)
    links = tuple(link_part(name, pool, per_block, tags_checked.get(name, 0)) for name, pool in key_pools.items())
    bits = sorted({p.pre_shared_bits for p in links}) or [s.key_pool_bits]
    blocks = ("per-pulse BB84 blocks: 2 x 1e-10 + 2^-64 each" if s.key_blocks == "per-pulse"
              else f"block-level BB84 blocks: eps_sec {s.eps_sec:g} + eps_cor {s.eps_cor:g} each")
    assumptions: tuple[str, ...] = (
        f"the pre-shared pool of {'/'.join(str(b) for b in bits)} bits per link is perfectly secret and authentic",
        "the eavesdropper's devices and the DERs' own are outside the model: the block bound assumes the "
        "hardware model of the link profile",
        "a block's bits stand in for its distilled key" if s.key_blocks == "block-level"
        else "per-pulse blocks follow the project's BB84 bound, without decoys",
    )
    if s.key_source == "etsi014":
        assumptions += ("the KME and the DERs' TLS channel to it are trusted (ETSI GS QKD 014 hands keys to the "
                        "SAEs in the clear of TLS)",)
    if external:
        blocks = f"keys from {key_origin(s)}"
        assumptions += (f"the keys of the KME of {s.kme} are secret and authentic except with a probability it "
                        "states; not known to this project, and not in ε",)
    return SecurityCertificate(REGIMES[0], f"one-time pads and Wegman-Carter tags; {blocks}", s.t_end, links,
                               assumptions, tuple(trusted), key_origin(s))


def certify(scenario, controller: str, key_pools: Mapping[str, Mapping] | None = None,
            tags_checked: Mapping[str, int] | None = None, trusted=()) -> SecurityCertificate:
    """The certificate of a run of ``scenario`` with ``controller``.

    Parameters
    ----------
    scenario : Scenario
        Its settings: key mode, link keys, eps_sec and eps_cor, t_end (s).
    controller : str
        A registered controller name.
    key_pools : mapping, optional
        ``key_mode = otp``: the run's ``key_pools`` (:func:`~qsdc_ros.otp.summary.pool_summaries`); computed from
        the scenario when omitted (they depend on it alone: a run rebuilt from its recording).
    tags_checked : mapping of str to int, optional
        ``"i>j"`` -> tags an engine verified on the link (:attr:`~qsdc_ros.otp.wegman_carter.WegmanCarterTags
        .verified`), where it counted them.
    trusted : iterable of int
        DERs trusted with key (a key relay's).
    """
    kind, s = controller_kind(controller), scenario.settings
    if kind.keyed and s.key_mode == "otp":
        pools = key_pools or scenario_pools(scenario).get("key_pools", {})
        return _otp(scenario, pools, tags_checked or {}, trusted)
    if kind.keyed:
        source = ("the final keys of a BB84 exchange before the run" if s.link_keys == "bb84"
                  else "key_seed (a simulation's stand-in for a pre-shared secret)")
        return SecurityCertificate(REGIMES[1], STREAM_PRIMITIVE, s.t_end, (), (
            f"the link secrets S_ij come from {source} and stay secret",
            "BLAKE2b and HMAC-SHA256 are pseudo-random functions to the eavesdropper",
            "the packets carry HMAC tags: over ROS only with a keystore (--keystore); without one they are not "
            "authenticated"), tuple(trusted))
    why = {"quantum": "φ readable from the twin copies, nothing keys the links: docs/security.md",
           "classical": "every value travels in the clear"}.get(kind.link or "", "no control traffic (droop alone)")
    return SecurityCertificate(REGIMES[2], why, s.t_end)
