"""One short ROS run, seen as ROS tools see it: its bag directories, its /diagnostics, its live Foxglove server.

The run is the session's three-node QSDC run paced to the wall clock (so that a
live client sees it step) and started as ``qsdc run --plan`` of a plan with
``--foxglove``, while a WebSocket client (the ``websockets`` package, offering
Foxglove's subprotocol) subscribes to every channel the server advertises:
tests/conftest.py ``three_node_live_run``, whose trajectories and recordings
tests/ros/launch/test_ros_run.py checks.
"""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest

from qsdc_ros.plan import load_plan, topics
from qsdc_ros.ros.nodes.diagnostics import ERROR, OK, WARN, level_of
from qsdc_ros.ros.recording.mcap_reader import Recording

from helpers import FOXGLOVE_SUBPROTOCOL
from helpers import LIVE_STEPS as STEPS
from helpers import LIVE_T_END as T_END

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.fixture
def live_run(three_node_live_run):
    """(output folder, what the WebSocket client saw; None if it failed) of the session's paced run."""
    return three_node_live_run.out, three_node_live_run.seen


def logged(out: Path, node: str, pattern: str) -> list[tuple[str, ...]]:
    return re.findall(pattern, (out / "logs" / f"{node}.log").read_text())


def test_every_recording_is_a_bag_directory_rosbags_opens_with_the_counts_written(live_run):
    from rosbags.rosbag2 import Reader

    out, _seen = live_run
    plan = load_plan(out / "plan.yaml")
    for node in ("recorder", "eavesdropper"):
        bag = out / plan.node(node).file
        assert {p.name for p in bag.iterdir()} == {"metadata.yaml", f"{bag.name}_0.mcap"}
        with Reader(bag) as reader:
            counted = Counter(conn.topic for conn, _t, _raw in reader.messages())
            (recorded,) = logged(out, node, r"recorded (\d+) messages on (\d+) topics")
            assert reader.message_count == sum(counted.values()) == int(recorded[0])
            assert {c.topic for c in reader.connections} == {t.name for t in plan.records(node)}
            for conn in reader.connections:
                assert conn.msgcount == counted[conn.topic], conn.topic
                assert conn.msgtype == plan.topics[conn.topic].type and conn.ext.serialization_format == "cdr"
            assert reader.duration > 0
    with Reader(out / "eve") as reader:  # every packet a DER published, once
        counts = {c.topic: c.msgcount for c in reader.connections}
    for der in (1, 2, 3):
        for count, topic in logged(out, f"der{der}", r"published (\d+) packets on (\S+)"):
            assert counts[topic] == int(count) == STEPS


def test_bag_metadata_is_what_rosbag2_jazzy_writes(live_run):
    import yaml

    out, _seen = live_run
    info = yaml.safe_load((out / "run" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert set(info) == {"version", "storage_identifier", "duration", "starting_time", "message_count",
                         "topics_with_message_count", "compression_format", "compression_mode",
                         "relative_file_paths", "files", "custom_data", "ros_distro"}
    assert (info["version"], info["storage_identifier"], info["ros_distro"]) == (9, "mcap", "jazzy")
    times = sorted(m.log_time for _t, m in Recording(out / "run" / "run_0.mcap").iter())
    assert info["starting_time"]["nanoseconds_since_epoch"] == times[0]
    assert info["duration"]["nanoseconds"] == times[-1] - times[0]
    assert info["relative_file_paths"] == ["run_0.mcap"] and info["files"][0]["message_count"] == len(times)
    for entry in info["topics_with_message_count"]:
        meta = entry["topic_metadata"]
        assert meta["type_description_hash"].startswith("RIHS01_")
        (qos,) = meta["offered_qos_profiles"]
        assert (qos["reliability"], qos["durability"]) == ("reliable", "volatile")
        assert qos["deadline"] == {"sec": 9223372036, "nsec": 854775807}


def test_every_node_reports_its_health_on_diagnostics_and_it_is_recorded(live_run):
    out, _seen = live_run
    plan = load_plan(out / "plan.yaml")
    statuses = {}
    for _topic, msg in Recording(out / "run").decoded([topics.DIAGNOSTICS]):
        for status in msg.status:
            statuses.setdefault(status.name, []).append(status)
    assert set(statuses) == set(plan.nodes)
    for name, seen in statuses.items():
        assert all(s.hardware_id == f"local/{plan.node(name).process}" for s in seen)
        final = [s for s in seen if any(kv.key == "final" for kv in s.values)]
        assert final, (name, seen[-1].message)
        # a node's last word is OK, but a recorder's, which is what its backlog says: a loaded host may leave a
        # recorder behind its input at the end (an honest WARN), and that backlog is not this test's to control
        assert level_of(final[-1]) == expected_final_level(plan, name, final[-1]), (name, final[-1].message)
        # about once a second: the lockstep takes T_END s of wall time, start-up and shutdown come on top
        assert len(seen) >= T_END - 1, name
    answered = {kv.key: kv.value for kv in statuses["der2"][-1].values}
    assert answered["steps_answered"] == str(STEPS) and answered["rejected_packets"] == "0"
    plant = {kv.key: kv.value for kv in statuses["plant"][-2].values}
    assert plant["steps_done"] == str(STEPS) and plant["ders_not_answering"] == ""


#: what the writers of each recording publish in the run: the run recorder's three measurement and three command
#: topics, the plant state (one more: the state before the first step) and the clock; the eavesdropper's six links
AUDITED = {"run": (3 * STEPS + 3 * STEPS + (STEPS + 1) + STEPS, 8), "eve": (6 * STEPS, 6)}


def expected_final_level(plan, name: str, status) -> int:
    """What a node's final status must say: OK, for a recorder the level of its own backlog (RecorderNode)."""
    from qsdc_ros.ros.nodes.recorder_node import RecorderNode

    if plan.node(name).role not in ("recorder", "eavesdropper"):
        return OK
    behind = float({kv.key: kv.value for kv in status.values}["backlog_s"])
    return ERROR if behind >= RecorderNode.BEHIND_ERROR_S else WARN if behind >= RecorderNode.BEHIND_S else OK


def test_qsdc_health_summarises_the_run(live_run, capsys):
    """Each node's row says where it ran, how many statuses it sent, and its worst and final levels as the
    recorded statuses give them (counted here from the bag, whatever the load made of them); the exit status
    says whether every node ended OK or WARN (and no recording dropped a message); each recording's line says
    it holds every message the writers published."""
    from qsdc_ros.cli import main

    out, _seen = live_run
    statuses = {}
    for _topic, msg in Recording(out / "run").decoded([topics.DIAGNOSTICS]):
        for status in msg.status:
            statuses.setdefault(status.name, []).append(status)
    names = {OK: "OK", WARN: "WARN", ERROR: "ERROR"}
    finals = Counter()
    status = main(["health", str(out)])
    text = capsys.readouterr().out
    for node in ("plant", "der1", "der2", "der3", "eavesdropper", "recorder"):
        seen = statuses[node]
        worst, final = max(level_of(s) for s in seen), level_of(seen[-1])
        finals[names[final]] += 1
        assert re.search(rf"^{node}\s+local/{node}\s+{len(seen)}\s+{names[worst]}\s+{names[final]}\s", text,
                         re.M), text
        assert bool(re.search(rf"^{node}: first (WARN|ERROR) at ", text, re.M)) == (worst != OK), text
    tally = ", ".join(f"{finals[n]} {n}" for n in ("OK", "WARN", "ERROR") if finals[n])
    assert f"6 nodes reported on /diagnostics; at the end: {tally}" in text, text
    assert status == (1 if finals["ERROR"] else 0)
    # each bag read back against the steps the writers' final statuses list
    for bag, (messages, n) in AUDITED.items():
        assert f"\n{bag}: every published message recorded ({messages} on {n} topics)\n" in text, text


def test_each_recorder_audits_its_bag_against_the_steps_its_writers_published(live_run):
    import json

    import yaml

    out, _seen = live_run
    for bag, (messages, n) in AUDITED.items():
        info = yaml.safe_load((out / bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
        audit = info["custom_data"]
        assert (audit["missing"], audit["missing_steps"], audit["unverified"]) == ("{}", "{}", "[]"), audit
        assert json.loads(audit["published"]) == {"messages": messages, "topics": n}
        node = {"run": "recorder", "eve": "eavesdropper"}[bag]
        assert logged(out, node, rf"audit of \S+/{bag}: (every published message recorded \(\d+ on \d+ topics\))") \
            == [f"every published message recorded ({messages} on {n} topics)"]
    # what each writer listed: every step of its topics (links, command; the plant's measurements, states, clock)
    finals = {}
    for _topic, msg in Recording(out / "run").decoded([topics.DIAGNOSTICS]):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if values.get("final") == "true":
                finals[status.name] = values
    assert finals["der2"]["published_steps:/qsdc/channel/der2_to_der1"] == f"0-{STEPS - 1}"
    assert finals["der2"]["published_steps:/qsdc/der2/command"] == f"0-{STEPS - 1}"
    assert finals["plant"]["published_steps:/qsdc/plant/state"] == f"0-{STEPS}"
    assert finals["plant"]["published_steps:/qsdc/der3/measurement"] == f"0-{STEPS - 1}"


def test_the_live_view_serves_every_recorded_topic_with_its_messages(live_run, three_node_live_run):
    from qsdc_msgs.msg import PlantState
    from rclpy.serialization import deserialize_message

    out, seen = live_run
    assert three_node_live_run.watch_error is None, three_node_live_run.watch_error
    assert f"live view: ws://127.0.0.1:{three_node_live_run.port}" in three_node_live_run.stderr
    plan = load_plan(out / "plan.yaml")
    assert seen["subprotocol"] == FOXGLOVE_SUBPROTOCOL and seen["server_info"]["name"] == "qsdc"
    assert set(seen["channels"]) == {t.name for t in plan.records("recorder")}
    for topic, channel in seen["channels"].items():
        assert (channel["encoding"], channel["schemaEncoding"], channel["schemaName"]) == (
            "cdr", "ros2msg", plan.topics[topic].type)
        assert seen["messages"].get(topic), f"nothing received on {topic}"
    states = [deserialize_message(data, PlantState) for _t, data in seen["messages"][topics.PLANT_STATE]]
    steps = [int(s.step) for s in states]
    assert steps == sorted(steps) and steps[-1] == STEPS and len(steps) >= STEPS // 3
    assert list(states[-1].names[:2]) == ["t", "phi_1"]
    # what the live view sent is what the bag holds
    recorded = {m.data for _t, m in Recording(out / "run").iter([topics.PLANT_STATE])}
    assert all(data in recorded for _t, data in seen["messages"][topics.PLANT_STATE])
