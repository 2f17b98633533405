"""A DER's one-time-pad keys (``key_mode = otp``): the pools of its links, refilled by their BB84 blocks.

Every DER builds its own :class:`~qsdc_ros.security.otp.OtpLinkKeys` from the
scenario alone (seed, ``key_pool_bits``, the links' hardware and lengths), so the two
ends of a link hold the same pool in every engine without exchanging a bit.
"""

from __future__ import annotations

from ..link.key_supply import scenario_refills
from ..security.otp import OtpLinkKeys, copies_per_step
from ..spec.errors import ScenarioError
from ..spec.graph import neighbours


def check_otp(scenario) -> None:
    """Raise ScenarioError for settings the one-time-pad mode cannot run with."""
    s = scenario.settings
    if s["link_keys"] != "pre-shared":
        raise ScenarioError(*scenario.culprit("link_keys"),
                            "key_mode=otp takes its keys from the link's pool (pre-shared bits, then the link's BB84 "
                            "blocks); use link_keys=pre-shared")
    if s["key_blocks"] == "per-pulse" and s["key_pool_intercept"]:
        raise ScenarioError(*scenario.culprit("key_pool_intercept"),
                            "an intercept-resend eavesdropper on the key exchange is modelled on block-level blocks; "
                            "use key_blocks=block-level (qsdc keys SCENARIO --intercept-resend LINKS attacks the "
                            "project's BB84 exchange)")
    if s["check_fraction"] and round(s["check_fraction"] * 1024) == 0:
        raise ScenarioError(*scenario.culprit("check_fraction"),
                            "key_mode=otp draws the check step from 10 key bits: check_fraction must be 0 or at "
                            "least 2^-10")


def otp_link_keys(scenario, der_id: int) -> OtpLinkKeys:
    """The pools of DER ``der_id``'s links, both directions (its outgoing and incoming links)."""
    check_otp(scenario)
    s = scenario.settings
    links = [link for j in neighbours(scenario.communication_edges, der_id) for link in ((der_id, j), (j, der_id))]
    return OtpLinkKeys(links, s["seed"], s["key_pool_bits"],
                       lambda i, j: scenario_refills(s, i, j, scenario.link_lengths),
                       copies_per_step(s["shots"], s["copy_attempts"]), s["dt"], s["check_fraction"])


def pool_summaries(link_keys_by_der) -> dict[str, dict]:
    """``"i>j"`` -> what link i>j's pool did, from the sender's end (``link_keys_by_der``: DER id -> its
    :class:`OtpLinkKeys`): steps starved, bits taken and added, blocks taken in and aborted (with the reasons),
    bits left."""
    out = {}
    for der, keys in sorted(link_keys_by_der.items()):
        for (i, j), stream in sorted(keys.streams.items()):
            if i != der:
                continue
            pool = stream.pool
            out[f"{i}>{j}"] = {"starved_steps": len(stream.starved), "steps_drawn": stream.next_step,
                               "bits_per_step": stream.layout.bits, "bits_taken": pool.taken,
                               "bits_added": pool.added, "pre_shared_bits": keys.initial_bits,
                               "blocks": len(pool.refills), "blocks_aborted": len(pool.aborted),
                               "aborted": [r.reason for r in pool.aborted][:10], "bits_left": pool.size}
    return out


def pool_sizes(link_keys_by_der, steps: int) -> dict[str, list[int]]:
    """``"i>j"`` -> link i>j's pool size (bits) at each of the first ``steps`` steps, before its draw (sender's end)."""
    return {f"{i}>{j}": stream.sizes[:steps] for der, keys in sorted(link_keys_by_der.items())
            for (i, j), stream in sorted(keys.streams.items()) if i == der}


def scenario_pools(scenario, steps: int | None = None) -> dict:
    """``key_pools`` and ``key_pool_sizes`` of ``scenario`` in otp mode through ``steps`` steps (all by default),
    computed from the scenario alone: every pool depends on the step only, so this is what the DERs of any
    engine draw (the ROS plant writes it in ``summary.json``)."""
    steps = scenario.n_steps if steps is None else steps
    keys = {}
    for der in scenario.der_ids:
        keys[der] = otp_link_keys(scenario, der)
        for j in neighbours(scenario.communication_edges, der):
            keys[der].stream(der, j).draw(steps - 1)
    return {"key_pools": pool_summaries(keys), "key_pool_sizes": pool_sizes(keys, steps)}
