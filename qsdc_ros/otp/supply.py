"""What a link's BB84 adds to its key pool (:mod:`.pool`), in simulated time: one block after another.

The source of link i>j sends block after block of N pulses (the profile's block
size at the link's length) at its clock, without pause: block b completes at
b N / clock (classical post-processing is taken as instantaneous) and adds its
final key length (:func:`~qsdc_ros.link.block.simulate_block`, drawn from
:func:`~qsdc_ros.link.block.block_rng` (seed, i, j, b)), or nothing when its
bound is not positive -- at a QBER an intercept-resend eavesdropper raised,
say -- the reason kept with the block. The ideal channel (``link = ideal``)
makes no blocks: the pre-shared pool is all its links have.

Authentication is charged: every classical message of a block's post-processing
(:mod:`qsdc_ros.link.block_messages`: nine for a block that completes, the first
five for one that aborts at the decision) takes a Wegman-Carter tag, a fresh 61-bit
pad from the link's pool (the hash key is the link's, drawn once and reused, as for
the packets' tags: :func:`tag_cost`); the pool pays them when the block completes,
before the block's key comes in (:meth:`~qsdc_ros.otp.pool.KeyPool.advance`). A block
whose key would not pay for its tags is aborted at the decision.

With ``key_blocks = per-pulse`` each block is instead the project's per-pulse BB84
on ``key_block_pulses`` pulses (one intensity, no decoys: :mod:`qsdc_ros.link.perpulse`), and
adds the exchange's real final key; it costs about a second of CPU per 10^6
pulses, so it suits slow clocks (gys: 10^6 pulses are 0.5 s of source time). Its
messages are the exchange's own (:mod:`qsdc_ros.security.bb84`: sifting, estimate,
every Cascade pass and bisection round in both directions, verification,
amplification), each charged a tag at the length of what its tag covers; Cascade's
~100 messages (6 kbit of pads) outweigh the key of a block of 10^5-10^6 pulses.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import replace
from functools import lru_cache

import numpy as np

from ..link.block import block_rng, simulate_block
from ..link.block_messages import UNTIL_DECISION, block_messages
from ..link.model import LinkModel
from ..link.perpulse import lossy_exchange
from ..link.profiles import LinkProfile
from ..link.scenario_links import link_model, link_profile
from ..schema.settings import RunSettings
from .pool import Refill
from .wegman_carter import message_forgery_bound, message_tag_bits

#: tag of the per-pulse blocks' seeds
PERPULSE_BLOCKS = 0x9B10


def tag_cost(message_bytes) -> tuple[int, int, float]:
    """(tags, pool bits, the sum of their forgery bounds) of authenticating messages of ``message_bytes`` bytes
    each: one Wegman-Carter tag a message, a fresh pad per tag of its field's bits (61, or 127 for a message
    longer than :data:`~.wegman_carter.SHORT_MESSAGE_BYTES`: :func:`~.wegman_carter.message_tag_bits`; the hash
    keys are the link's, reused), forgery bound :func:`~.wegman_carter.message_forgery_bound` of each length."""
    lengths = tuple(message_bytes)
    return len(lengths), sum(message_tag_bits(n) for n in lengths), sum(message_forgery_bound(n) for n in lengths)


def charged(refill: Refill, message_bytes) -> Refill:
    """``refill`` with its messages' lengths (bytes) and what their tags take (:func:`tag_cost`)."""
    tags, bits, forgery = tag_cost(message_bytes)
    return replace(refill, messages=tuple(message_bytes), auth_tags=tags, auth_bits=bits, auth_forgery=forgery)


def unpaid(block: int, final_bits: int, message_bytes) -> str:
    """The reason of a block whose ``final_bits`` would not pay the tags of its messages."""
    tags, bits, _ = tag_cost(message_bytes)
    return f"block {block} aborted: its {final_bits}-bit key would not pay the {bits} bits of its {tags} tags"


def block_refills(profile: LinkProfile, model: LinkModel, seed: int, source: int, destination: int,
                  intercept: float = 0.0) -> Iterator[Refill]:
    """The blocks of link ``source``>``destination`` in order of completion (an endless iterator; none when the
    link detects nothing).

    Parameters
    ----------
    profile : LinkProfile
        Block size and protocol parameters.
    model : LinkModel
        The link's hardware at its length.
    seed : int
        Run seed.
    intercept : float
        Share of the pulses an intercept-resend eavesdropper takes on this link (dimensionless).
    """
    pulses = profile.pulses(model)
    if not math.isfinite(pulses) or pulses < 1.0:
        return
    pulses = int(pulses)
    block_s = pulses / model.clock_hz
    block = 1
    while True:
        yield replace(block_outcome(profile, model, pulses, seed, source, destination, block, intercept),
                      time_s=block * block_s)
        block += 1


@lru_cache(maxsize=65536)
def block_outcome(profile: LinkProfile, model: LinkModel, pulses: int, seed: int, source: int, destination: int,
                  block: int, intercept: float) -> Refill:
    """Block ``block`` of link ``source``>``destination`` (its time left at 0): kept, since both ends of the link
    (DERs that share a process) draw the same block."""
    result = simulate_block(model, profile.finite, pulses, block_rng(seed, source, destination, block),
                            intercept=intercept)
    qber, final, f = result.counts.qber_x, result.final_bits, result.finite
    messages = tuple(m.bytes for m in block_messages(f.counts, profile.finite, f.leaked_ec, final))
    if final > tag_cost(messages)[1]:
        return charged(Refill(block, 0.0, final, "", qber), messages)
    reason = unpaid(block, final, messages) if final > 0 else \
        f"block {block} aborted: key-basis QBER {qber:.4f}, the finite-key bound leaves no secret bits"
    return charged(Refill(block, 0.0, 0, reason, qber), messages[:UNTIL_DECISION])


def perpulse_refills(model: LinkModel, pulses: int, seed: int, source: int, destination: int) -> Iterator[Refill]:
    """The blocks of link ``source``>``destination`` as the project's per-pulse BB84 runs them
    (:func:`~qsdc_ros.link.perpulse.lossy_exchange`: every pulse, density matrices, sifting, Cascade, Toeplitz
    hashing), ``pulses`` pulses each, back to back at the clock; each adds the exchange's real final key, or
    nothing when it aborted (with its reason). An endless iterator."""
    block_s = pulses / model.clock_hz
    block = 1
    while True:
        yield replace(perpulse_outcome(model, int(pulses), seed, source, destination, block), time_s=block * block_s)
        block += 1


@lru_cache(maxsize=4096)
def perpulse_outcome(model: LinkModel, pulses: int, seed: int, source: int, destination: int, block: int) -> Refill:
    """Per-pulse block ``block`` of the link (its time left at 0), kept for the other end."""
    block_seed = int(np.random.SeedSequence([seed, PERPULSE_BLOCKS, source, destination, block]).generate_state(1)[0])
    exchange = lossy_exchange(model, pulses, block_seed, link=(source, destination))
    r, messages = exchange.result, tuple(n for _, _, n in exchange.messages)
    if r.status != "ok" or not r.key:
        return charged(Refill(block, 0.0, 0, f"block {block} aborted: {r.reason or r.status}", r.qber), messages)
    final = min(int(r.final_bits), 8 * len(r.key))
    if final <= tag_cost(messages)[1]:
        return charged(Refill(block, 0.0, 0, unpaid(block, final, messages), r.qber), messages)
    return charged(Refill(block, 0.0, final, "", r.qber, bytes(r.key)), messages)


def scenario_refills(settings: RunSettings, source: int, destination: int,
                     lengths: Mapping[tuple[int, int], float] | None = None) -> Iterator[Refill]:
    """The blocks of link ``source``>``destination`` of a scenario (its ``link``, fiber length, ``seed`` and
    ``key_pool_intercept``); none over the ideal channel, which has no BB84 hardware to model (its error-free
    counts leave the finite-key bound undefined): the pre-shared pool is all there is."""
    model = link_model(settings, source, destination, lengths)
    if model.ideal:
        return iter(())
    if settings.key_blocks == "per-pulse":
        return perpulse_refills(model, settings.key_block_pulses, settings.seed, source, destination)
    return block_refills(link_profile(settings), model, settings.seed, source, destination,
                         settings.key_pool_intercept)

