"""The security certificate of a run: the regime by controller and key mode, and with one-time pads ε recomputed
from the run's own counts (its pools' ledgers, its starved steps, the eps settings)."""

from __future__ import annotations

import json
import math
import struct

import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.certificate import SecurityCertificate, Term
from qsdc_ros.link.block import block_rng, simulate_block
from qsdc_ros.link.block_messages import block_messages
from qsdc_ros.link.keyrate import binary_entropy
from qsdc_ros.link.scenario_links import link_model, link_profile
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.scenario import load_scenario

KEYED = "qsdc-keyed"
STEP_BITS = OtpLayout(0.0, copies_per_step(0)).bits
#: three-node for 1 s, snspd-ull at 10 km, a pre-shared pool of 20 steps: the first BB84 block (0.098 s) is spent
#: (and what the pool keeps back for the first block's nine message tags and the wide field's hash key)
PRE_SHARED = 61 + 20 * STEP_BITS + 6 * 127 + 3 * 61 + 127
REFILLED = {"t_end": "1", "key_mode": "otp", "link": "snspd-ull", "fiber_km": "10", "key_pool_bits": str(PRE_SHARED)}
#: the bytes a channel packet's tag covers, counted from its layout: "channel", step, stamp and link ids, then per
#: twin its dimension and two lengths and the 4 + 4 doubles of a 2x2 density matrix
PACKET_BYTES = len(b"channel") + struct.calcsize("<QiIHH") + 2 * (struct.calcsize("<III") + 8 * 8)
P = 2 ** 61 - 1


def forgery(data_bytes: int) -> float:
    """A tag's forgery bound over ``data_bytes`` bytes: (ceil(bytes / 7) + 1) / p (7-byte words, p = 2^61 - 1)."""
    return (math.ceil(data_bytes / 7) + 1) / P


def message_forgery(data_bytes: int) -> float:
    """A BB84 message's tag's forgery bound: over GF(2^61 - 1) up to 1024 words, over GF(2^127 - 1) in 15-byte
    words beyond."""
    if data_bytes <= 7 * 1024:
        return forgery(data_bytes)
    return (math.ceil(data_bytes / 15) + 1) / (2 ** 127 - 1)


def message_pads(lengths) -> int:
    """The pad bits of the tags of messages of ``lengths`` bytes: 127 for a long one, 61 for a short one."""
    return sum(127 if n > 7 * 1024 else 61 for n in lengths)


def message_tags(result, link) -> tuple[int, float]:
    """(tags, their summed forgery bounds) of the post-processing messages of the BB84 blocks link ``link``'s
    pool paid tags for (its ledger's "tags of block b" takes), each block simulated again for its counts."""
    i, j = link
    settings = result.scenario.settings
    model, profile = link_model(settings, i, j), link_profile(settings)
    paid = sorted({int(t.purpose.split()[-1]) for t in result.key_ledgers[i, link] if t.purpose.startswith("tags of")})
    tags, total = 0, 0.0
    for block in paid:
        f = simulate_block(model, profile.finite, int(profile.pulses(model)), block_rng(settings.seed, i, j, block),
                           intercept=settings.key_pool_intercept)
        nine = [m.bytes for m in block_messages(f.finite.counts, profile.finite, f.finite.leaked_ec, f.final_bits)]
        completes = f.final_bits > message_pads(nine)  # a key that pays its nine pads; else it stopped at the decision
        lengths = nine if completes else nine[:5]
        tags, total = tags + len(lengths), total + sum(message_forgery(n) for n in lengths)
    return tags, total


def recomputed_epsilon(result, eps_sec: float, eps_cor: float) -> float:
    """ε from the run's counts: per link, the BB84 blocks its sender's ledger took bits from (for the steps' pads or
    for the next blocks' tags: their secrecy is what either rests on), times eps_sec + eps_cor, a tag per padded
    step times its forgery bound, and the tags of the blocks' messages."""
    total = 0.0
    for name, pool in result.key_pools.items():
        i, j = (int(v) for v in name.split(">"))
        spent = {take.block for take in result.key_ledgers[i, (i, j)] if take.block > 0}
        tags = result.scenario.n_steps - pool["starved_steps"]
        total += len(spent) * (eps_sec + eps_cor) + tags * forgery(PACKET_BYTES) + message_tags(result, (i, j))[1]
    return total


@pytest.mark.parametrize("eps_sec", [1e-9, 1e-12])
def test_a_three_node_otp_run_is_information_theoretic_with_the_epsilon_of_its_counts(tmp_path, eps_sec):
    scenario = load_scenario("three-node", {**REFILLED, "eps_sec": repr(eps_sec)})
    result = run_inproc(scenario, KEYED)
    cert = result.certificate
    expected = recomputed_epsilon(result, eps_sec, 1e-15)
    assert cert.regime == "information-theoretic"
    assert math.isclose(cert.epsilon, expected, rel_tol=1e-12)
    assert math.isclose(cert.epsilon_per_hour, expected * 3600.0 / 1.0, rel_tol=1e-12)
    # every link spent its first block (its pre-shared pool covers 20 of 100 steps): the block term is there
    assert all(pool["blocks_spent"] >= 1 for pool in result.key_pools.values())
    assert cert.line().startswith(f"security: information-theoretic, ε ≤ {expected:.2g} ({expected * 3600:.2g} "
                                  "per hour): 6 links, ")
    blocks = sum(len({t.block for t in result.key_ledgers[int(n[0]), (int(n[0]), int(n[2]))] if t.block})
                 for n in result.key_pools)
    bb84_tags = sum(message_tags(result, (int(n[0]), int(n[2])))[0] for n in result.key_pools)
    assert f"{blocks} BB84 blocks spent, 600 tags and {bb84_tags} on BB84's messages; assumes " \
           f"{PRE_SHARED} pre-shared bits per link" in cert.line()
    result.write(tmp_path)
    security = json.loads((tmp_path / "summary.json").read_text())["security"]
    assert security["regime"] == "information-theoretic" and math.isclose(security["epsilon"], expected,
                                                                          rel_tol=1e-12)
    assert security["line"] == cert.line() and security["trusted"] == []
    link = security["links"]["1>2"]
    assert [t["name"] for t in link["terms"]] == ["BB84 blocks spent", "packet tags checked", "BB84 message tags"]
    assert link["terms"][0]["epsilon"] == link["terms"][0]["count"] * (eps_sec + 1e-15)
    assert link["pre_shared_bits"] == PRE_SHARED and link["starved_steps"] == 0
    assert any(f"pre-shared pool of {PRE_SHARED} bits per link" in a for a in security["assumptions"])


def test_a_starved_link_stays_information_theoretic_and_the_line_counts_its_steps():
    """A starved step sends nothing on the link (no key reused, nothing in the clear): the regime holds, and the
    tags are only the padded steps'."""
    scenario = load_scenario("three-node", {"t_end": "1", "key_mode": "otp", "key_pool_bits": str(61 + 40 * STEP_BITS)})
    result = run_inproc(scenario, KEYED)
    cert = result.certificate
    assert cert.regime == "information-theoretic"
    assert all(p.starved_steps == 60 and p.count("packet tags checked") == 40 for p in cert.links)
    assert math.isclose(cert.epsilon, recomputed_epsilon(result, 1e-9, 1e-15), rel_tol=1e-12)
    assert ", 0 BB84 blocks spent, 240 tags, 360 link-steps starved (nothing sent); " in cert.line()


def test_aborted_blocks_are_counted_and_charge_only_the_tags_of_their_messages():
    scenario = load_scenario("three-node", {**REFILLED, "key_pool_intercept": "0.5"})
    result = run_inproc(scenario, KEYED)
    aborted = sum(p["blocks_aborted"] for p in result.key_pools.values())
    assert aborted == sum(p["blocks"] for p in result.key_pools.values()) > 0
    assert result.certificate.total("BB84 blocks spent") == 0
    assert f", {aborted} blocks aborted (no key), " in result.certificate.line()
    assert math.isclose(result.certificate.epsilon, recomputed_epsilon(result, 1e-9, 1e-15), rel_tol=1e-12)


def test_stream_keys_are_computational_and_name_their_primitives():
    result = run_inproc(load_scenario("three-node", {"t_end": "0.2"}), KEYED)
    security = result.summary()["security"]
    assert security["regime"] == "computational" and security["epsilon"] is None
    assert security["epsilon_per_hour"] is None and security["links"] == {}
    assert "BLAKE2b-256" in security["primitive"] and "HMAC-SHA256" in security["primitive"]
    assert security["line"].startswith("security: computational (BLAKE2b-256")
    assert any("key_seed" in a for a in security["assumptions"])


@pytest.mark.parametrize(("scenario", "controller", "why"), [("three-node", "qsdc", "φ readable"),
                                                              ("three-node", "qdc", "φ readable"),
                                                              ("ac-step-load", "dapi", "in the clear")])
def test_plain_quantum_and_classical_control_have_no_security(scenario, controller, why):
    result = run_inproc(load_scenario(scenario, {"t_end": "0.1"}), controller)
    security = json.loads(json.dumps(result.summary()["security"]))
    assert security["regime"] == "none" and security["epsilon"] is None and why in security["primitive"]
    assert security["line"] == f"security: none ({security['primitive']})"


def test_a_smaller_eps_sec_costs_each_block_its_log_term_and_the_bounds_it_loosens():
    """Lim et al.'s Eq. (1) recomputed from the bounds of one block at both eps_sec: the explicit term costs
    exactly 6 log2(1000) bits for eps_sec 1e-9 -> 1e-12, and the statistical bounds loosen too; the run's pools
    take the block's shorter key."""
    settings = load_scenario("three-node", REFILLED).settings
    small = load_scenario("three-node", {**REFILLED, "eps_sec": "1e-12"}).settings
    model, profile = link_model(settings, 1, 2), link_profile(settings)
    assert link_profile(small).finite.eps_sec == 1e-12 and profile.finite.eps_sec == 1e-9
    pulses = int(profile.pulses(model))
    blocks = [simulate_block(model, link_profile(s).finite, pulses, block_rng(s.seed, 1, 2, 1)).finite
              for s in (settings, small)]

    def bound(r, eps_sec):
        return (r.s_x0 + r.s_x1 * (1.0 - binary_entropy(min(r.phase_error, 0.5))) - r.leaked_ec
                - 6.0 * math.log2(21.0 / eps_sec) - math.log2(2.0 / 1e-15))

    for r, eps in zip(blocks, (1e-9, 1e-12), strict=True):
        assert math.isclose(r.bits, bound(r, eps), rel_tol=1e-12) and r.length == math.floor(r.bits)
    explicit = 6.0 * math.log2(1e-9 / 1e-12)
    assert math.isclose(explicit, 59.79, abs_tol=0.01)
    statistical = (bound(blocks[0], 1e-9) + 6.0 * math.log2(21.0 / 1e-9)) - \
                  (bound(blocks[1], 1e-12) + 6.0 * math.log2(21.0 / 1e-12))
    assert statistical > 0.0  # the smaller eps_sec also widens the decoy and phase-error bounds
    assert math.isclose(blocks[0].bits - blocks[1].bits, explicit + statistical, rel_tol=1e-9)
    pools = [run_inproc(load_scenario("three-node", {**REFILLED, "t_end": "0.2"} | extra), KEYED).key_pools["1>2"]
             for extra in ({}, {"eps_sec": "1e-12"})]
    assert [p["blocks"] for p in pools] == [1, 1]
    # each block less its nine tags' pads, and the wide field's hash key
    pads = [message_pads(m.bytes for m in block_messages(b.counts, link_profile(s).finite, b.leaked_ec, b.length))
            for b, s in zip(blocks, (settings, small), strict=True)]
    assert [p["bits_added"] - p["pre_shared_bits"] for p in pools] == \
        [b.length - pad - 127 for b, pad in zip(blocks, pads, strict=True)]


def test_a_bad_eps_setting_is_one_line():
    from qsdc_ros.scenario import ScenarioError

    for value in ("0", "1", "-1e-9", "2"):
        with pytest.raises(ScenarioError, match=r"must lie in \(0, 1\), got"):
            load_scenario("three-node", {"eps_sec": value})


def test_the_trusted_ders_are_an_assumption_and_a_new_term_is_one_line():
    from qsdc_ros.engine.certificate import LinkPart

    part = LinkPart("1>2", (Term("BB84 blocks spent", 2, 2e-9), Term("BB84 message tags", 5, 5e-17)), 0, 0, 64)
    cert = SecurityCertificate("information-theoretic", "", 10.0, (part,), ("a",), trusted=(2, 3))
    assert cert.epsilon == 2e-9 + 5e-17 and cert.epsilon_per_hour == cert.epsilon * 360.0
    assert cert.as_dict()["assumptions"][-1] == "DER(s) 2, 3 relay key and are trusted with it"
    assert cert.line().endswith(", trusts DER(s) 2, 3")
    with pytest.raises(ValueError, match="unknown regime"):
        SecurityCertificate("secure")
