"""key_mode=otp over ROS: the in-process run's bits and trajectories, a recording that leaves every attacker of
``qsdc attack`` guessing, and Wegman-Carter tags that reject forged and replayed packets."""

from __future__ import annotations

import json
import re

import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.otp.pool import ledger_digest
from qsdc_ros.scenario import load_scenario

from helpers import assert_bit_identical, ros_runs

pytestmark = [pytest.mark.ros, pytest.mark.slow]
KEYED = "qsdc-keyed"
#: the clean run: three-node for 10 s with a pre-shared pool of 800 steps, every link silent for the last 200 (the
#: attackers get 1600 copies a link: enough windows that their mean error settles near pi/2)
STEP_BITS = OtpLayout(0.0, copies_per_step(0)).bits
#: run -> (settings, steps its pre-shared pool covers); the attacked runs are shorter (4 s, dry after 300 steps)
RUNS = {"clean": ({"t_end": "10", "key_mode": "otp", "key_pool_bits": str(61 + 800 * STEP_BITS)}, 800),
        "forge": ({"t_end": "4", "key_mode": "otp", "key_pool_bits": str(61 + 300 * STEP_BITS)}, 300)}
RUNS["replay"] = RUNS["forge"]
COMPOSED = "network=plant,der1-3"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """name -> output folder: the clean run recorded (with the eavesdropper's capture), and a forger's and a
    replayer's run on link 1>2 (the forger apart, the rest in one process), all at once."""
    root = tmp_path_factory.mktemp("otp")
    plan = {"clean": dict(compose=[f"{COMPOSED},eavesdropper,recorder"]),
            "forge": dict(attack="forge:1>2:0.3", eavesdropper=False, recorder=False, compose=[COMPOSED]),
            "replay": dict(attack="replay:1>2:50", eavesdropper=False, recorder=False, compose=[COMPOSED])}
    outs = ros_runs([("three-node", KEYED, RUNS[name][0], root / name, options) for name, options in plan.items()])
    return dict(zip(plan, outs, strict=True))


@pytest.fixture(scope="module")
def inproc():
    """name -> the in-process run of its settings."""
    cache = {}
    return lambda name: cache.setdefault(str(RUNS[name][0]), run_inproc(load_scenario("three-node", RUNS[name][0]),
                                                                        KEYED))


def network_log(out) -> str:
    return "\n".join(p.read_text(errors="replace") for p in sorted((out / "logs").glob("*.log")))


@pytest.mark.parametrize("name", ["clean", "forge", "replay"])
def test_ros_takes_the_in_process_bits_and_trajectories(runs, inproc, name):
    out, reference = runs[name], inproc(name)
    assert_bit_identical(out, reference)
    summary = json.loads((out / "summary.json").read_text())
    n = reference.scenario.n_steps
    assert summary["key_pools"] == reference.key_pools
    # the plant's certificate is the in-process run's (both from the scenario's pools): ε, every term, the line
    assert summary["security"] == json.loads(json.dumps(reference.summary()["security"]))
    assert summary["security"]["line"].startswith("security: information-theoretic, ε ≤ ")
    assert all(p["starved_steps"] == n - RUNS[name][1] for p in summary["key_pools"].values())
    log = network_log(out)
    # each DER's pools took, step for step, the bits the in-process run's took (both ends of every link)
    pools = re.findall(r"\[qsdc_der(\d+)\]: key pool (\d+)>(\d+): (\d+) bits taken through step (\d+), ledger (\w+)",
                       log)
    assert len(pools) == 12, pools
    for der, i, j, bits, step, digest in pools:
        assert int(step) == n - 1
        assert (int(bits), digest) == ledger_digest(reference.key_ledgers[int(der), (int(i), int(j))], n - 1)
    # every genuine packet passed its Wegman-Carter tag: both ends padded each step with the same pool bits
    for der in (1, 2, 3):
        rejected = re.search(rf"\[qsdc_der{der}\]: rejected (\d+) packets: (\{{.*\}})", log)
        reasons = set(re.findall(r"'(\w+)'", rejected.group(2)))
        assert "bad_tag" not in reasons or (name != "clean" and der == 2), (name, der, rejected.group(0))
        if name == "clean" or der != 2:
            assert int(rejected.group(1)) == 0, (name, der, rejected.group(0))


@pytest.mark.parametrize("name", ["forge", "replay"])
def test_the_wegman_carter_tag_rejects_every_injected_packet(runs, name):
    out = runs[name]
    forger = (out / "logs" / "forger.log").read_text()
    published = sum(int(m.group(1)) for m in re.finditer(r"published (\d+) packets", forger))
    rejected = re.search(r"\[qsdc_der2\]: rejected (\d+) packets: (\{.*\})", network_log(out))
    assert published > 100 and int(rejected.group(1)) == published
    assert set(re.findall(r"'(\w+)'", rejected.group(2))) <= {"missing_tag", "bad_tag", "stale_step", "no_key"}


def test_the_otp_recording_leaves_every_attacker_guessing(runs, tmp_path):
    from qsdc_ros.cli import main

    assert main(["attack", str(runs["clean"] / "eve"), "--out", str(tmp_path / "attack")]) == 0
    attackers = json.loads((tmp_path / "attack" / "attack.json").read_text())["modes"][KEYED]
    for name in ("tomographic", "tracking", "difference"):
        assert attackers[name]["mae_rad"] >= 1.4, (name, attackers[name])


def test_a_starved_link_is_a_warning_on_diagnostics(runs):
    from qsdc_ros.ros.nodes.diagnostics import WARN
    from qsdc_ros.ros.tools.health import read_health

    nodes, _missing = read_health(runs["clean"])
    for der in ("der1", "der2", "der3"):
        assert nodes[der].worst_level == WARN and "key pool short" in nodes[der].first_problem[2], nodes[der]
