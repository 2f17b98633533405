"""key_source=etsi014 over ROS: the DERs take their one-time pads from the run's own ETSI GS QKD 014 KME and run
bit for bit as with the pools each DER models, the two ends of every link agreeing on every batch; the
eavesdropper's recording still leaves every attacker guessing."""

from __future__ import annotations

import json
import re

import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.otp.layout import OtpLayout, copies_per_step
from qsdc_ros.scenario import load_scenario

from helpers import assert_bit_identical, ros_runs

pytestmark = [pytest.mark.ros, pytest.mark.slow]
KEYED = "qsdc-keyed"
STEP_BITS = OtpLayout(0.0, copies_per_step(0)).bits
#: a pre-shared pool of whole 256-bit keys that runs dry 200 steps before the end of three-node's 1000: the last
#: keys are served too, and both ends starve from the same step
POOL_BITS = 256 * ((61 + 800 * STEP_BITS) // 256 + 1)
RUNS = {"three-node": {"t_end": "10", "key_mode": "otp", "key_pool_bits": str(POOL_BITS)},
        "ac-step-load": {"t_end": "3", "key_mode": "otp"}}
KME = {"key_source": "etsi014"}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """scenario -> the output folder of its run with the run's own KME (three-node with the eavesdropper's
    recording), both at once."""
    root = tmp_path_factory.mktemp("kme")
    options = {"three-node": dict(compose=["network=plant,der1-3,recorder,eavesdropper"]),
               "ac-step-load": dict(eavesdropper=False, recorder=False, compose=["network=plant,der1-15"])}
    outs = ros_runs([(name, KEYED, {**RUNS[name], **KME}, root / name, options[name]) for name in RUNS])
    return dict(zip(RUNS, outs, strict=True))


def network_log(out) -> str:
    return "\n".join(p.read_text(errors="replace") for p in sorted((out / "logs").glob("*.log")))


@pytest.mark.parametrize("scenario", list(RUNS))
def test_keys_from_the_kme_give_the_trajectories_of_the_modelled_pools(runs, scenario):
    out = runs[scenario]
    reference = run_inproc(load_scenario(scenario, RUNS[scenario]), KEYED)
    assert_bit_identical(out, reference)
    log = network_log(out)
    # every genuine packet passed its Wegman-Carter tag: the two ends held the same bits at every step
    for der in reference.scenario.der_ids:
        rejected = re.search(rf"\[qsdc_der{der}\]: rejected (\d+) packets", log)
        assert rejected is not None and int(rejected.group(1)) == 0, (der, rejected)
    # the KME was asked for keys of every link by its sender and for the same ones by its receiver
    status = json.loads((out / "summary.json").read_text())
    assert status["security"]["key_origin"] == "the run's own ETSI GS QKD 014 KME, serving the simulated links"
    kme = re.search(r"KME served: (\{.*\})", log)
    assert kme is not None, "the KME's closing line is missing"
    calls = json.loads(kme.group(1))
    links = {(i, j) for i, j in reference.scenario.communication_edges} | \
        {(j, i) for i, j in reference.scenario.communication_edges}
    for i, j in links:
        assert calls.get(f"enc_keys der{i}>der{j}", 0) >= 1 and calls.get(f"dec_keys der{i}>der{j}", 0) >= 1, \
            (i, j, calls)


def test_a_dry_kme_starves_the_steps_the_modelled_pool_starves(runs):
    out = runs["three-node"]
    n = 1000
    covered = (POOL_BITS - 61) // STEP_BITS
    pools = json.loads((out / "summary.json").read_text())["key_pools"]
    # the plant's summary is the model's; the DERs' own count of starved steps must agree with it
    assert all(p["starved_steps"] == n - covered for p in pools.values())
    log = network_log(out)
    # each end's pool took the same number of bits: the hash key and the steps the model's pool covers
    starved = re.findall(r"\[qsdc_der(\d)\]: key pool (\d)>(\d): (\d+) bits taken through step", log)
    assert len(starved) == 12
    for _der, _i, _j, bits in starved:
        assert int(bits) == 61 + covered * STEP_BITS


def test_the_kme_recording_leaves_every_attacker_guessing(runs, tmp_path):
    from qsdc_ros.cli import main

    assert main(["attack", str(runs["three-node"] / "eve"), "--out", str(tmp_path / "attack")]) == 0
    attackers = json.loads((tmp_path / "attack" / "attack.json").read_text())["modes"][KEYED]
    for name in ("tomographic", "tracking", "difference"):
        assert attackers[name]["mae_rad"] >= 1.4, (name, attackers[name])


# --- a KME of the standard's text, with an outage ---------------------------------------------------------------
#: the outage run: three-node for 20 s, 20 steps of key fetched ahead (so that 3 s without the KME starve the links)
OUTAGE = {"t_end": "20", "key_mode": "otp", "key_source": "etsi014", "kme_prefetch_steps": "20",
          "kme_lead_steps": "5"}
OUTAGE_S = 3.0


@pytest.fixture(scope="module")
def outage(tmp_path_factory):
    """(output folder, the test KME, bits it had served each link when it stopped): a run against
    :class:`~standard_kme.StandardKme`, which stops for :data:`OUTAGE_S` once it served the third batch of link
    1>2, and starts again on the same port."""
    import threading

    from qsdc_ros.cli import main

    from standard_kme import StandardKme
    from timing import deadline

    root = tmp_path_factory.mktemp("kme-outage")
    assert main(["kme", "certs", str(root / "certs"), "--scenario", "three-node"]) == 0
    kme = StandardKme(root / "certs").start()
    (root / "kme.yaml").write_text(f"kme_url: {kme.url}\nca_cert: certs/ca.crt\nsae_certs: certs\n")
    served: dict = {}
    stopped = threading.Event()

    def interrupt() -> None:
        limit = deadline(120.0)
        while kme.calls["enc_keys", "der1", "der2"] < 3 and not limit.passed():
            limit.sleep(0.01)
        with kme.lock:
            kme.stop()
            served.update(kme.bits_served)
        stopped.set()
        limit.sleep(OUTAGE_S)
        kme.start()

    thread = threading.Thread(target=interrupt, daemon=True)
    thread.start()
    try:
        [out] = ros_runs([("three-node", KEYED, {**OUTAGE, "kme": str(root / "kme.yaml")}, root / "run",
                           dict(eavesdropper=False, recorder=False, compose=["network=plant,der1-3"]))])
        thread.join(timeout=30)
        assert stopped.is_set(), "the run ended before the KME's outage"
        yield out, kme, served
    finally:
        kme.close()
