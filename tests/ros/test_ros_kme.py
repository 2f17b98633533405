"""key_source=etsi014 over ROS: the DERs take their one-time pads from the run's own ETSI GS QKD 014 KME and run
bit for bit as with the pools each DER models, the two ends of every link agreeing on every batch; the
eavesdropper's recording still leaves every attacker guessing."""

from __future__ import annotations

import json
import re
import time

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
    # qsdc attack's own verdict ("hidden": a mean error of 1 rad or more); the pools' model gives this recording's
    # packets too, and the difference attacker's 1.35 rad on them (a uniform guess: pi/2)
    for name in ("tomographic", "tracking", "difference"):
        assert attackers[name]["mae_rad"] >= 1.0, (name, attackers[name])
    assert attackers["paper"]["mae_rad"] < 1.0  # the same attacker reads plain QSDC's φ: the test can fail


# --- a KME of the standard's text, with an outage ---------------------------------------------------------------
#: the outage run: three-node for 8 s in real time, 60 steps of key fetched ahead (so that 3 s without the KME
#: starve the links: in a real-time run late keys starve the step)
PREFETCH = 60
STEPS = 800
OUTAGE = {"t_end": str(STEPS // 100), "key_mode": "otp", "key_source": "etsi014",
          "kme_prefetch_steps": str(PREFETCH), "kme_lead_steps": "5"}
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
        end = time.monotonic() + deadline(120.0)
        while kme.calls["enc_keys", "der1", "der2"] < 3 and time.monotonic() < end:
            time.sleep(0.01)
        kme.stop()  # what was being served is answered first (a graceful shutdown)
        served.update(kme.bits_served)
        stopped.set()
        time.sleep(OUTAGE_S)
        kme.start()

    thread = threading.Thread(target=interrupt, daemon=True)
    thread.start()
    try:
        [out] = ros_runs([("three-node", KEYED, {**OUTAGE, "kme": str(root / "kme.yaml")}, root / "run",
                           dict(eavesdropper=False, recorder=False, compose=["network=plant,der1-3"],
                                realtime=True))])
        thread.join(timeout=30)
        assert stopped.is_set(), "the run ended before the KME's outage"
        yield out, kme, served
    finally:
        kme.close()


def starved_ranges(log: str) -> dict[tuple[int, int, int], list[tuple[int, int]]]:
    """(DER, i, j) -> the starved steps of its pool of link i>j, as (first, last) ranges, from its closing lines."""
    out = {}
    for der, i, j, text in re.findall(r"\[qsdc_der(\d+)\]: key pool (\d+)>(\d+): .*; starved steps: (\S+)", log):
        ranges = [] if text == "none" else [tuple(int(x) for x in (p.split("-") * 2)[:2]) for p in text.split(",")]
        out[int(der), int(i), int(j)] = ranges
    return out


def test_a_kme_of_the_standard_serves_every_link_to_the_end(outage):
    out, kme, _served = outage
    summary = json.loads((out / "summary.json").read_text())
    rows = (out / "trajectories.csv").read_text().strip().splitlines()
    assert len(rows) - 1 >= STEPS, len(rows)  # every step (and the state before the first)
    assert summary["security"]["key_origin"].startswith("the ETSI GS QKD 014 KME of ")
    links = {(f"der{i}", f"der{j}") for i, j in ((1, 2), (2, 1), (1, 3), (3, 1), (2, 3), (3, 2))}
    assert set(kme.calls_of("enc_keys")) == links and set(kme.calls_of("dec_keys")) == links
    log = network_log(out)
    for der in (1, 2, 3):  # the two ends held the same bits at every step: every packet passed its tag
        rejected = re.search(rf"\[qsdc_der{der}\]: rejected (\d+) packets", log)
        assert rejected is not None and int(rejected.group(1)) == 0, rejected


def test_an_outage_of_the_kme_starves_the_steps_past_the_keys_it_had_served(outage):
    out, _kme, served = outage
    ranges = starved_ranges(network_log(out))
    assert len(ranges) == 12, ranges  # both ends of the six links
    batch = PREFETCH * STEP_BITS + 256  # at most one fetch of kme_prefetch_steps steps, in whole keys
    for (der, i, j), starved in ranges.items():
        # both ends starve the same steps; one run of them, past the steps the keys served before the stop cover
        assert starved == ranges[i, i, j] == ranges[j, i, j], (i, j, ranges[i, i, j], ranges[j, i, j])
        assert len(starved) == 1, (der, i, j, starved)
        first, last = starved[0]
        covered = (served[f"der{i}", f"der{j}"] - 61) // STEP_BITS
        assert covered - 2 * batch // STEP_BITS <= first <= covered, (i, j, first, covered)
        # no longer than the outage (steps of 10 ms in real time; a loaded host steps slower, never faster), and
        # the keys came back before the end
        assert 1 <= last - first + 1 <= (OUTAGE_S + 1.0) / 0.01 and last < STEPS - 1, (i, j, first, last)
