"""What the pools of a one-time-pad run did: ``key_pools`` of ``summary.json`` and ``key_pool_sizes``
(``key_pools.csv``), per directed link from its sender's end.

Every pool depends on the step alone, so the in-process engine's DERs
(:func:`run_pools`) and the scenario by itself (:func:`scenario_pools`, what the
ROS plant writes) give the same.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..schema.graph import neighbours
from .keyring import OtpLinkKeys, otp_link_keys
from .relay import plan_summary


def blocks_spent(bits_by_block: Mapping[int, int]) -> int:
    """How many BB84 blocks (1, 2, ...; not the pre-shared block 0) a pool took any bit from: each one's
    eps_sec + eps_cor is part of the run's security certificate (:mod:`qsdc_ros.engine.certificate`)."""
    return sum(1 for block, bits in bits_by_block.items() if block > 0 and bits > 0)


def pool_summaries(link_keys_by_der: Mapping[int, OtpLinkKeys]) -> dict[str, dict]:
    """``"i>j"`` -> what link i>j's pool did, from the sender's end (``link_keys_by_der``: DER id -> its
    :class:`OtpLinkKeys`): steps starved, bits taken (by the steps) and added (the pre-shared ones and every
    block's net bits: its key less its tags), the tags of the blocks' messages and the bits they took, BB84 blocks
    taken in, spent from (:func:`blocks_spent`) and aborted (with the reasons), bits left (added - taken)."""
    out = {}
    for der, keys in sorted(link_keys_by_der.items()):
        for (i, j), stream in sorted(keys.streams.items()):
            if i != der:
                continue
            pool = stream.pool
            out[f"{i}>{j}"] = {"starved_steps": len(stream.starved), "steps_drawn": stream.next_step,
                               "bits_per_step": stream.layout.bits, "bits_taken": pool.taken,
                               "bits_added": pool.added, "pre_shared_bits": keys.initial_bits,
                               "auth_tags": pool.auth_tags, "auth_bits": pool.auth_bits,
                               "message_key_bits": pool.message_key_bits,
                               "auth_forgery": pool.auth_forgery,
                               "blocks": len(pool.refills), "blocks_spent": blocks_spent(pool.bits_by_block),
                               "blocks_aborted": len(pool.aborted),
                               "aborted": [r.reason for r in pool.aborted][:10], "bits_left": pool.size}
    return out


def pool_sizes(link_keys_by_der: Mapping[int, OtpLinkKeys], steps: int) -> dict[str, list[int]]:
    """``"i>j"`` -> link i>j's pool size (bits) at each of the first ``steps`` steps, before its draw (sender's end)."""
    return {f"{i}>{j}": stream.sizes[:steps] for der, keys in sorted(link_keys_by_der.items())
            for (i, j), stream in sorted(keys.streams.items()) if i == der}


def run_pools(link_keys_by_der: Mapping[int, OtpLinkKeys], steps: int) -> dict:
    """``key_pools`` and ``key_pool_sizes`` of a run of ``steps`` steps, every stream the DERs built drawn
    through the last step first (a DER that left early still moves through the steps it missed); {} without
    pools. With key relay also ``key_relay`` (:func:`~qsdc_ros.otp.relay.plan_summary`), and every link's
    ``relayed_steps`` and ``relay_bits_spent`` in ``key_pools``."""
    for keys in link_keys_by_der.values():
        for stream in keys.streams.values():
            stream.draw(steps - 1)
    if not link_keys_by_der:
        return {}
    out: dict[str, Any] = {"key_pools": pool_summaries(link_keys_by_der),
                           "key_pool_sizes": pool_sizes(link_keys_by_der, steps)}
    plan = next((keys.plan for keys in link_keys_by_der.values() if keys.plan is not None), None)
    if plan is not None:
        out["key_relay"], per_link = plan_summary(plan, steps)
        for name, pool in out["key_pools"].items():
            pool.update(per_link[name])
    return out


def scenario_pools(scenario, steps: int | None = None) -> dict:
    """``key_pools`` and ``key_pool_sizes`` of ``scenario`` in otp mode through ``steps`` steps (all by default),
    computed from the scenario alone: what the DERs of any engine draw (the ROS plant writes it in
    ``summary.json``); with ``key_source = etsi014`` the pools the run's own KME serves."""
    steps = scenario.n_steps if steps is None else steps
    keys = {}
    for der in scenario.der_ids:
        keys[der] = otp_link_keys(scenario, der, modelled=True)
        for j in neighbours(scenario.communication_edges, der):
            keys[der].stream(der, j)
    return run_pools(keys, steps)
