"""False data injection against QSDC, with and without per-link authentication (multi-process ROS runs)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.security.keystore import Keystore

from helpers import assert_nobody_silent, assert_same_columns, ros_runs

pytestmark = [pytest.mark.ros, pytest.mark.slow]
SETTINGS = {"t_end": "3"}
#: plant and DERs in one process, the forger apart; no recorders (these tests read the trajectories and the logs;
#: without a run recorder a run also stops ~3 s sooner: no node's last /diagnostics waits for its acknowledgement)
COMPOSED = "network=plant,der1-3"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The attacked runs, with and without authentication, and authentication alone; the clean run they are
    measured against is the in-process one (:func:`clean`), which a clean ROS run equals bit for bit."""
    root = tmp_path_factory.mktemp("fdi")
    keys = root / "keys.yaml"
    Keystore.generate([(1, 2), (2, 3), (1, 3)]).save(keys)
    plan = {"clean-auth": {"keystore": keys}, "forge": {"attack": "forge:1>2:0.3"},
            "forge-auth": {"attack": "forge:1>2:0.3", "keystore": keys},
            "replay": {"attack": "replay:1>2:50"}, "replay-auth": {"attack": "replay:1>2:50", "keystore": keys}}
    # the attacked network in one process (half the time), the forger apart. The runs with authentication at once;
    # those without one at a time: what a forged or replayed packet does there depends on its reaching DER 2
    # before DER 1's own (the forger sends it ahead, on hearing DER 1's previous one), a race that runs competing
    # for the cores can make the forger lose (measured: five runs at once left phi_2 within 0.03 rad of pi/3)
    runs = [("three-node", "qsdc", SETTINGS, root / name,
             dict(eavesdropper=False, recorder=False, compose=[COMPOSED], **{k: str(v) for k, v in options.items()}))
            for name, options in plan.items()]
    for run in [r for r in runs if not r[3].name.endswith("-auth")]:
        ros_runs([run])
    ros_runs([r for r in runs if r[3].name.endswith("-auth")])
    return root


@pytest.fixture
def clean(inproc_run):
    """The columns of the clean in-process run."""
    return inproc_run("three-node", "qsdc", traffic=False, **SETTINGS)[0].columns


def trajectories(root, name):
    """The columns of run ``name``, once no DER of it was counted silent (a silent DER, not the attack, would
    make the run differ)."""
    assert_nobody_silent(root / name)
    return read_columns_csv(root / name / "trajectories.csv")


def max_difference(a, b):
    return max(float(np.max(np.abs(a[k] - b[k]))) for k in a)


def counts(log: str, pattern: str) -> int:
    return sum(int(m.group(1)) for m in re.finditer(pattern, log))


def test_authentication_alone_changes_nothing(runs, clean):
    assert_same_columns(trajectories(runs, "clean-auth"), clean, "clean-auth")


def test_forged_packets_pull_the_target_off_consensus_without_authentication(runs, clean):
    forged = trajectories(runs, "forge")
    assert abs(forged["phi_2"][-1] - np.pi / 3) > 0.1 and abs(clean["phi_2"][-1] - np.pi / 3) < 0.05
    assert max_difference(clean, forged) > 0.1


def test_replayed_packets_perturb_unprotected_qsdc(runs, clean):
    assert max_difference(clean, trajectories(runs, "replay")) > 1e-3


@pytest.mark.parametrize("attack", ["forge", "replay"])
def test_authentication_rejects_every_injected_packet_and_the_run_is_clean(runs, clean, attack):
    assert_same_columns(trajectories(runs, f"{attack}-auth"), clean, f"{attack}-auth")
    forger = (runs / f"{attack}-auth" / "logs" / "forger.log").read_text()
    network = (runs / f"{attack}-auth" / "logs" / "network.log").read_text()
    published = counts(forger, r"published (\d+) packets")
    rejected = re.search(r"\[qsdc_der2\]: rejected (\d+) packets: (\{.*\})", network)
    assert published > 100 and int(rejected.group(1)) == published
    reasons = set(re.findall(r"'(\w+)'", rejected.group(2)))
    assert reasons <= {"missing_tag", "bad_tag", "stale_step"}
