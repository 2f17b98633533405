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
#: the outage runs: three-node for 8 s, 60 steps of key fetched ahead (so that 3 s without the KME dry the pools),
#: once in real time (late keys starve the step) and once in lockstep (a dry step waits for keys on the way up to
#: the neighbour timeout, then starves: with the tests' patient timeout, it only waits)
PREFETCH = 60
STEPS = 800
OUTAGE = {"t_end": str(STEPS // 100), "key_mode": "otp", "key_source": "etsi014",
          "kme_prefetch_steps": str(PREFETCH), "kme_lead_steps": "5"}
OUTAGE_S = 3.0
PACING = {"real time": True, "lockstep": False}
#: the lockstep run's KME also does wrong once each: a key_ID again (2nd enc_keys of link 1>2), keys 8 bits short
#: (4th), keys 8 bits short at dec_keys (5th)
FAULTS = {"real time": {}, "lockstep": {"repeat_id": 2, "short_key": 4, "short_dec": 5}}


class Outage:
    """A :class:`~standard_kme.StandardKme` that stops for :data:`OUTAGE_S` once it served the third batch of link
    1>2, and starts again on the same port; ``served``: the bits it had served each link when it stopped."""

    def __init__(self, root, faults):
        import threading

        from qsdc_ros.cli import main

        from standard_kme import StandardKme

        assert main(["kme", "certs", str(root / "certs"), "--scenario", "three-node"]) == 0
        self.kme = StandardKme(root / "certs", faults=faults).start()
        self.file = root / "kme.yaml"
        self.file.write_text(f"kme_url: {self.kme.url}\nca_cert: certs/ca.crt\nsae_certs: certs\n")
        self.served: dict = {}
        self.stopped = threading.Event()
        self.thread = threading.Thread(target=self.interrupt, daemon=True)
        self.thread.start()

    def interrupt(self) -> None:
        from timing import deadline

        end = time.monotonic() + deadline(120.0)
        while self.kme.calls["enc_keys", "der1", "der2"] < 3 and time.monotonic() < end:
            time.sleep(0.01)
        self.kme.stop()  # what was being served is answered first (a graceful shutdown)
        self.served.update(self.kme.bits_served)
        self.stopped.set()
        time.sleep(OUTAGE_S)
        self.kme.start()


@pytest.fixture(scope="module")
def outages(tmp_path_factory):
    """pacing -> (output folder, its :class:`Outage`): both runs at once."""
    roots = {name: tmp_path_factory.mktemp(f"kme-outage-{name.replace(' ', '-')}") for name in PACING}
    outages = {name: Outage(root, FAULTS[name]) for name, root in roots.items()}
    try:
        outs = ros_runs([("three-node", KEYED, {**OUTAGE, "kme": str(outages[name].file)}, roots[name] / "run",
                          dict(eavesdropper=False, recorder=False, compose=["network=plant,der1-3"],
                               realtime=realtime)) for name, realtime in PACING.items()])
        for outage in outages.values():
            outage.thread.join(timeout=30)
            assert outage.stopped.is_set(), "the run ended before the KME's outage"
        yield {name: (out, outages[name]) for name, out in zip(PACING, outs, strict=True)}
    finally:
        for outage in outages.values():
            outage.kme.close()


def starved_ranges(log: str) -> dict[tuple[int, int, int], list[tuple[int, int]]]:
    """(DER, i, j) -> the starved steps of its pool of link i>j, as (first, last) ranges, from its closing lines."""
    out = {}
    for der, i, j, text in re.findall(r"\[qsdc_der(\d+)\]: key pool (\d+)>(\d+): .*; starved steps: (\S+)", log):
        ranges = [] if text == "none" else [tuple(int(x) for x in (p.split("-") * 2)[:2]) for p in text.split(",")]
        out[int(der), int(i), int(j)] = ranges
    return out


@pytest.mark.parametrize("pacing", list(PACING))
def test_a_kme_of_the_standard_serves_every_link_to_the_end(outages, pacing):
    out, outage = outages[pacing]
    kme = outage.kme
    summary = json.loads((out / "summary.json").read_text())
    rows = (out / "trajectories.csv").read_text().strip().splitlines()
    assert len(rows) - 1 >= STEPS, len(rows)  # every step (and the state before the first)
    assert summary["security"]["key_origin"].startswith("the ETSI GS QKD 014 KME of ")
    links = {(f"der{i}", f"der{j}") for i, j in ((1, 2), (2, 1), (1, 3), (3, 1), (2, 3), (3, 2))}
    assert set(kme.calls_of("enc_keys")) == links and set(kme.calls_of("dec_keys")) == links
    log = network_log(out)
    for der in (1, 2, 3):  # the two ends held the same bits at every step: every packet passed its tag
        rejected = re.search(rf"\[qsdc_der{der}\]: rejected \d+ packets: (\{{.*\}})", log)
        assert rejected is not None and set(re.findall(r"'(\w+)'", rejected.group(1))) <= {"bad_kme_keys"}, rejected
    # a key_ID given again, keys of another size at either end: refused, counted, never used (the tags passed)
    refused = {int(d): int(n) for d, n in re.findall(r"\[qsdc_der(\d)\]: KME batches: .*; keys refused: (\d+)", log)}
    assert set(kme.faults_done) == set(FAULTS[pacing]), kme.faults_done  # each done, once
    assert refused[1] >= (1 if FAULTS[pacing].get("repeat_id") else 0) + (1 if "short_key" in FAULTS[pacing] else 0)
    assert refused[2] >= (1 if "short_dec" in FAULTS[pacing] else 0), refused
    if not FAULTS[pacing]:
        assert not any(refused.values()), refused


def check_outage(ranges, served, longest: float):
    """Every link starved one run of steps, the same at both ends, from where the keys served before the stop run
    out, at most ``longest`` steps long, and had keys again before the end."""
    assert len(ranges) == 12, ranges  # both ends of the six links
    batch = PREFETCH * STEP_BITS + 256  # at most one fetch of kme_prefetch_steps steps, in whole keys
    starved_links = 0
    for (_der, i, j), starved in ranges.items():
        assert starved == ranges[i, i, j] == ranges[j, i, j], (i, j, ranges[i, i, j], ranges[j, i, j])
        if not starved:
            continue
        starved_links += 1
        assert len(starved) == 1, (i, j, starved)
        first, last = starved[0]
        covered = (served[f"der{i}", f"der{j}"] - 61) // STEP_BITS
        assert covered - 2 * batch // STEP_BITS <= first <= covered, (i, j, first, covered)
        assert last - first + 1 <= longest and last < STEPS - 1, (i, j, first, last)
    assert starved_links >= 1


def test_in_real_time_an_outage_of_the_kme_starves_the_steps_it_lasts(outages):
    out, outage = outages["real time"]
    # steps of 10 ms in real time: no more than the outage lasted (a loaded host steps slower, never faster)
    check_outage(starved_ranges(network_log(out)), outage.served, (OUTAGE_S + 1.0) / 0.01)


def test_in_lockstep_an_outage_shorter_than_the_neighbour_timeout_costs_time_not_steps(outages):
    out, _outage = outages["lockstep"]
    log = network_log(out)
    # the steps wait for the keys on the way, as for a neighbour's packet (the tests' neighbour timeout is 15 s or
    # more): nothing starves, and the wait is said
    assert all(not starved for starved in starved_ranges(log).values()), starved_ranges(log)
    waits = re.findall(r"\[qsdc_der\d\]: step \d+ waits (\d+\.\d) s for (.*)", log)
    assert waits and all(float(s) < OUTAGE_S + 10 for s, _ in waits), waits
