"""BB84 link keys over ROS: the exchange on the channel topics gives the in-process keys, run and refusals; what
arrives malformed on the exchange topics is rejected and counted.

Both runs are three-node with 4096 qubits per link (one batch each), check pairs on a tenth of the steps (so the
check schedule, and with it the trajectories, depend on every bit of the keys) and t_end 1 s. The clean one runs
in one process, plant, DERs and both recorders (every exchange on one executor), the attacked one has a process
per node (and no run recorder).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import rclpy

from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.eve.intercept_resend import ATTACKERS, Bb84InterceptResend
from qsdc_ros.scenario import load_scenario
from qsdc_ros.security.key_exchange import exchange_keys
from qsdc_ros.security.keystore import Keystore

from helpers import assert_bit_identical, ros_runs
from timing import deadline

pytestmark = pytest.mark.ros
KEYED = "qsdc-keyed"
SETTINGS = {"t_end": "1", "link_keys": "bb84", "bb84_qubits": "4096", "check_fraction": "0.1"}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The clean (with packet tags: a keystore authenticates the exchanges) and the attacked (intercept-resend on
    1>2) ROS runs: their output folders."""
    base = tmp_path_factory.mktemp("bb84")
    Keystore.generate([(1, 2), (2, 3), (1, 3)]).save(base / "keys.yaml")
    ros_runs([("three-node", KEYED, SETTINGS, base / "clean",
               dict(compose=["lockstep=plant,der1-3,eavesdropper,recorder"], keystore=str(base / "keys.yaml"))),
              ("three-node", KEYED, SETTINGS, base / "attacked",
               dict(intercept_resend=True, intercept_links="1>2", recorder=False))])  # both at once
    return base / "clean", base / "attacked"


def assert_same_run(out, inproc) -> None:
    assert_bit_identical(out, inproc)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["alarms"] == inproc.alarms
    assert json.loads((out / "keys.json").read_text()) == inproc.key_exchange


@pytest.mark.slow
def test_bb84_keys_over_ros_give_the_in_process_run_bit_for_bit(runs):
    clean, _ = runs
    scenario = load_scenario("three-node", SETTINGS)
    inproc = run_inproc(scenario, KEYED)
    assert_same_run(clean, inproc)
    links = json.loads((clean / "keys.json").read_text())["links"]
    assert links == exchange_keys(scenario).as_json()["links"]  # what `qsdc keys` reports
    assert sorted(links) == ["1>2", "1>3", "2>1", "2>3", "3>1", "3>2"]
    assert all(v["status"] == "ok" and v["qber"] == 0 and v["final_bits"] >= 256 for v in links.values())
    assert not [w for w in json.loads((clean / "summary.json").read_text())["warnings"] if "refused" in w]
    log = (clean / "logs" / "lockstep.log").read_text()
    assert "BB84 on link 1>2: QBER 0.0000" in log and "BB84 on link 2>1: QBER 0.0000" in log


@pytest.mark.slow
def test_with_a_keystore_the_packet_tags_are_keyed_by_the_bb84_keys_not_the_keystore(runs):
    from qsdc_ros.plan.topics import channel_topic
    from qsdc_ros.ros.recording.mcap_reader import Recording
    from qsdc_ros.ros.transport import codec

    clean, _ = runs
    keystore = Keystore.load(clean.parent / "keys.yaml")
    tag_keys = exchange_keys(load_scenario("three-node", SETTINGS), keystore=keystore).link_keys().tag_keystore()
    packets = [m for _, m in Recording(clean / "eve").decoded([channel_topic(1, 2), channel_topic(3, 1)])]
    assert len(packets) > 100
    for msg in packets:
        codec.check_tag(msg, tag_keys, msg.source_der, msg.destination_der)  # PacketRejected if not
        with pytest.raises(codec.PacketRejected, match="does not match"):
            codec.check_tag(msg, keystore, msg.source_der, msg.destination_der)
    assert "rejected packet" not in (clean / "logs" / "lockstep.log").read_text()


@pytest.mark.slow
def test_intercept_resend_on_the_exchange_refuses_that_link_over_ros_as_in_process(runs):
    _, attacked = runs
    scenario = load_scenario("three-node", SETTINGS)
    seed = scenario.settings.seed
    inproc = run_inproc(scenario, KEYED, channel=ATTACKERS["measure"]({(1, 2)}, seed=seed),
                        key_exchange_eve=Bb84InterceptResend({(1, 2)}, seed=seed))
    assert_same_run(attacked, inproc)
    links = json.loads((attacked / "keys.json").read_text())["links"]
    eve = links["1>2"]  # QBER 1/4, within 4 standard errors of its ~510-bit sample
    assert eve["status"] == "aborted" and abs(eve["qber"] - 0.25) <= 4 * (0.1875 / eve["sample_bits"]) ** 0.5
    assert all(v["status"] == "ok" for k, v in links.items() if k != "1>2")
    (line,) = [w for w in json.loads((attacked / "summary.json").read_text())["warnings"] if "refused" in w]
    assert line == inproc.warnings[0] and line.startswith("link 1>2 refused: QBER 0.2")
    assert "above the 11% abort threshold" in line
    for der in ("der1", "der2"):  # both ends say why
        assert "link 1>2 refuses to start: QBER" in (attacked / "logs" / f"{der}.log").read_text()


@pytest.mark.slow
def test_the_eavesdropper_recording_holds_the_exchange_and_still_attacks(runs, tmp_path):
    from qsdc_ros.cli import main
    from qsdc_ros.ros.recording.mcap_reader import Recording

    clean, _ = runs
    topics = Recording(clean / "eve").topics()
    assert topics["/qsdc/bb84/qubits/der1_to_der2"] == "qsdc_msgs/msg/QubitBatch"
    assert topics["/qsdc/bb84/classical/der2_to_der1"] == "qsdc_msgs/msg/KeyExchangeMessage"
    assert "/qsdc/bb84/results" in Recording(clean / "run").topics()
    assert main(["attack", str(clean / "eve"), "--out", str(tmp_path / "attack")]) == 0


@pytest.fixture
def der2(ros_domain):
    """DER 2 of a BB84 run, in this process, with a driver publishing on its incoming exchange topics."""
    from qsdc_msgs.msg import KeyExchangeMessage, QubitBatch
    from rclpy.executors import SingleThreadedExecutor

    from qsdc_ros.plan import build_plan, topics
    from qsdc_ros.ros.nodes.der_node import DerNode
    from qsdc_ros.ros.nodes.runtime import init_context, spin_until
    from qsdc_ros.ros.transport.qos import LOCKSTEP

    domain_id, _env = ros_domain
    ctx = init_context(domain_id=domain_id)
    plan = build_plan("three-node", KEYED, {"link_keys": "bb84", "bb84_qubits": "1024"}, eavesdropper=False,
                      recorder=False)
    der = DerNode(ctx, plan, "der2")
    driver = rclpy.create_node("test_driver", context=ctx)
    pubs = {"qubits": driver.create_publisher(QubitBatch, topics.bb84_qubits_topic(1, 2), LOCKSTEP),
            "classical": driver.create_publisher(KeyExchangeMessage, topics.bb84_classical_topic(1, 2), LOCKSTEP)}
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(der)
    executor.add_node(driver)
    assert spin_until(executor, lambda: all(p.get_subscription_count() >= 1 for p in pubs.values()), deadline(20))
    yield der, pubs, executor
    executor.shutdown()
    der.destroy_node()
    driver.destroy_node()
    rclpy.shutdown(context=ctx)


def test_malformed_exchange_packets_are_rejected_and_counted(der2, capfd):
    from qsdc_ros.ros.nodes.runtime import spin_until
    from qsdc_ros.ros.transport import bb84_codec
    from qsdc_ros.security.bb84 import Bb84Alice, Bb84Config
    from qsdc_ros.security.bb84_messages import ClassicalMessage, QubitBatch

    der, pubs, executor = der2
    good = Bb84Alice((1, 2), Bb84Config(qubits=1024), 1, b"k" * 32).start()[0]
    nan = good.states.copy()
    nan[5, 1, 1] = np.inf
    short = bb84_codec.encode_batch(good)
    short.count = 2
    bad_json = bb84_codec.encode_message(ClassicalMessage((1, 2), "alice", 0, "sift", {}))
    bad_json.payload = "{not json"
    sent = [("qubits", b"\x00\x01garbage", "undecodable"), ("qubits", short, "size"),
            ("qubits", bb84_codec.encode_batch(QubitBatch((3, 2), 0, good.states)), "wrong_link"),
            ("qubits", bb84_codec.encode_batch(QubitBatch((1, 2), 4096, good.states)), "out_of_range"),
            ("qubits", bb84_codec.encode_batch(QubitBatch((1, 2), 0, nan)), "not_finite"),
            ("classical", b"\x00\x01\x00\x00\xff", "undecodable"), ("classical", bad_json, "undecodable"),
            ("classical", bb84_codec.encode_message(ClassicalMessage((1, 2), "alice", 0, "sift", {}, b"x" * 32)),
             "bad_tag"),
            ("classical", bb84_codec.encode_message(ClassicalMessage((3, 2), "alice", 0, "sift", {})), "wrong_link")]
    for topic, msg, _ in sent:
        pubs[topic].publish(msg)
    assert spin_until(executor, lambda: sum(der.rejected.values()) == len(sent), deadline(20)), dict(der.rejected)
    expected = {}
    for _, _, reason in sent:
        expected[reason] = expected.get(reason, 0) + 1
    assert dict(der.rejected) == expected
    assert not any(p.done for p in der.keys.exchange.parties)  # nothing aborted the exchanges
    from qsdc_ros.ros.nodes.diagnostics import ERROR, Changes

    der.new_rejections = Changes()  # a period that holds them all (its once-a-second status may have had some)
    assert der.status().level == ERROR  # a message failed authentication
    err = capfd.readouterr().err
    assert "rejected packet on /qsdc/bb84/qubits/der1_to_der2: not_finite" in err
    assert "rejected packet on /qsdc/bb84/classical/der1_to_der2: bad_tag" in err


@pytest.mark.slow
def test_a_restarted_der_asks_for_its_keys_again_and_rejoins_with_the_ones_in_use(tmp_path):
    from qsdc_ros.plan import build_plan

    from plant_watcher import wait_for, watched_run

    out = tmp_path / "restart"
    # long enough never to end first: the test stops the run once it has seen what it checks
    plan = build_plan("three-node", KEYED, {**SETTINGS, "t_end": "600"}, eavesdropper=False, recorder=False)
    logs = out / "logs"
    plant_log = lambda: (logs / "plant.log").read_text() if (logs / "plant.log").exists() else ""  # noqa: E731
    with watched_run(plan, out) as (run, watcher):
        watcher.wait_for("the lockstep under way", lambda r: r["step"] >= 100, 180)
        run.children[run.process_of_der(3)].kill()  # SIGKILL: its keys are gone with it
        wait_for("DER 3 counted as disconnected", lambda: "DER 3 did not answer" in plant_log(), 120)
        run.restart_der(3)
        wait_for("DER 3 answering again", lambda: "DER 3 answers again" in plant_log(), 180)
        back = watcher.latest["step"]
        watcher.wait_for("300 steps with DER 3 back", lambda r: r["step"] >= back + 300, 180)
    for i in (1, 2):  # each neighbour ran both of its links with DER 3 again, at DER 3's request
        log = (logs / f"der{i}.log").read_text()
        for link in (f"{i}>3", f"3>{i}"):
            assert f"BB84 again on link {link} at a restarted neighbour's request: the same key" in log
        assert "BB84 again on link 1>2" not in log and "BB84 again on link 2>1" not in log
    assert (logs / "der3.log").read_text().count("BB84 on link 3>1: QBER") == 2  # before and after the restart
    cols = read_columns_csv(out / "trajectories.csv")
    # the same keys: DER 3's packets decode (a wrong phase key would scatter its phase) and its checks pass
    assert abs(cols["phi_3"][-1] - cols["phi_1"][-1]) < 0.01 and abs(cols["phi_2"][-1] - cols["phi_1"][-1]) < 0.01
    assert json.loads((out / "summary.json").read_text())["alarms"] == []
