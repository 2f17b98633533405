"""Recordings as rosbag2 bag directories: what the writer lays out, what survives a killed writer, what reads them."""

from __future__ import annotations

import shutil

import pytest
import yaml

from rclpy.serialization import serialize_message

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.recording.errors import IncompleteRecording, NotARecording
from qsdc_ros.ros.recording.bag_dir import BagWriter, bag_files, bag_root, sibling
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.recording.mcap_writer import RosbagMcapWriter
from qsdc_ros.ros.transport.qos import LOCKSTEP, qos_yaml

pytestmark = pytest.mark.ros

LINKS = ["/qsdc/channel/der1_to_der2", "/qsdc/channel/der2_to_der1"]
TYPE = "qsdc_msgs/msg/ChannelPacket"


def packet(step: int) -> bytes:
    rho = qubit_state(1.0, 0.1 * step)
    return serialize_message(codec.encode_channel_packet(TwinPair(rho, rho), 1, 2, step, 0.01 * step))


def write(bag, steps: int, start_ns: int = 1_000_000_000, close: bool = True) -> BagWriter:
    writer = BagWriter(bag, [(t, TYPE) for t in LINKS], qos_yaml(LOCKSTEP), {"role": "test"})
    for step in range(steps):
        for k, topic in enumerate(LINKS):
            writer.add(topic, packet(step), start_ns + 10_000_000 * step + k)
    if close:
        writer.close()
    return writer


def test_a_bag_is_a_directory_of_metadata_and_one_mcap_that_rosbags_counts(tmp_path):
    from rosbags.rosbag2 import Reader

    bag = tmp_path / "eve"
    write(bag, 25)
    assert {p.name for p in bag.iterdir()} == {"metadata.yaml", "eve_0.mcap"}
    text = (bag / "metadata.yaml").read_text()
    assert "&id" not in text  # every topic carries its QoS list, as rosbag2 writes it, no YAML aliases
    info = yaml.safe_load(text)["rosbag2_bagfile_information"]
    assert info["message_count"] == 50 and info["starting_time"]["nanoseconds_since_epoch"] == 1_000_000_000
    assert info["duration"]["nanoseconds"] == 24 * 10_000_000 + 1
    with Reader(bag) as reader:
        assert reader.message_count == 50 == sum(1 for _ in reader.messages())
        assert {c.topic: c.msgcount for c in reader.connections} == {t: 25 for t in LINKS}
        assert {c.msgtype for c in reader.connections} == {TYPE}
        assert all(c.ext.offered_qos_profiles[0].depth == LOCKSTEP.depth for c in reader.connections)
    # the MCAP inside is the file a bare recording was: same channels, same bytes
    assert Recording(bag / "eve_0.mcap").count(LINKS[0]) == 25


def test_a_killed_writer_leaves_a_bag_whose_metadata_counts_what_was_flushed(tmp_path):
    from rosbags.rosbag2 import Reader

    bag = tmp_path / "run"
    writer = write(bag, 10, close=False)
    writer.flush()
    for step in range(10, 15):  # after the last flush: lost with the process
        writer.add(LINKS[0], packet(step), 2_000_000_000 + step)
    killed = tmp_path / "killed"
    shutil.copytree(bag, killed)  # the directory as a SIGKILL would leave it
    (killed / "run_0.mcap").rename(killed / "killed_0.mcap")
    meta = yaml.safe_load((killed / "metadata.yaml").read_text())
    meta["rosbag2_bagfile_information"]["relative_file_paths"] = ["killed_0.mcap"]
    (killed / "metadata.yaml").write_text(yaml.safe_dump(meta))
    recording = Recording(killed)
    assert not recording.complete and recording.count(LINKS[0]) == 10
    assert meta["rosbag2_bagfile_information"]["message_count"] == 20
    writer.close()
    with Reader(bag) as reader:
        assert reader.message_count == 25


def test_writing_a_bag_again_replaces_the_old_one(tmp_path):
    bag = tmp_path / "eve"
    write(bag, 30)
    (bag / "notes.txt").write_text("mine")
    write(bag, 5)
    assert Recording(bag).count(LINKS[0]) == 5
    assert {p.name for p in bag.iterdir()} == {"metadata.yaml", "eve_0.mcap", "notes.txt"}


def test_every_reader_takes_the_directory_a_file_in_it_or_a_bare_file(tmp_path):
    bag = tmp_path / "out" / "eve"
    write(bag, 3)
    bare = tmp_path / "old" / "eve.mcap"  # the layout of older runs
    bare.parent.mkdir()
    writer = RosbagMcapWriter(bare, [(LINKS[0], TYPE)], qos_yaml(LOCKSTEP))
    writer.add(LINKS[0], packet(0), 1)
    writer.close()
    assert bag_files(bag) == [bag / "eve_0.mcap"] and bag_files(bare) == [bare]
    assert bag_root(bag / "eve_0.mcap") == bag and bag_root(bare) == bare
    assert Recording(bag).count(LINKS[1]) == Recording(bag / "eve_0.mcap").count(LINKS[1]) == 3
    (tmp_path / "out" / "run").mkdir()
    assert sibling(bag, "run") == tmp_path / "out" / "run"
    assert sibling(bag / "eve_0.mcap", "run") == tmp_path / "out" / "run"
    (tmp_path / "old" / "run.mcap").write_bytes(b"")
    assert sibling(bare, "run") == tmp_path / "old" / "run.mcap"


def test_what_is_not_a_recording_gets_one_clear_line(tmp_path, capsys):
    from qsdc_ros.cli import main

    empty = tmp_path / "photos"
    empty.mkdir()
    with pytest.raises(NotARecording, match="photos is a directory but not a recording"):
        Recording(empty)
    with pytest.raises(FileNotFoundError, match="no recording at .*nowhere"):
        Recording(tmp_path / "nowhere")
    for command in (["plot", str(empty)], ["attack", str(empty)], ["replay", str(empty)], ["health", str(empty)]):
        assert main(command) == 2, command
        err = capsys.readouterr().err
        assert err.startswith("qsdc: error: ") and "is a directory but not a recording" in err and \
            err.count("\n") == 1, err
    assert main(["plot", str(tmp_path / "nowhere")]) == 2
    assert "no recording at" in capsys.readouterr().err


def test_a_recording_that_lacks_packets_its_writers_published_is_not_complete(tmp_path):
    """The eavesdropper checks her bag against the writers' final counts: a recording short of what they sent
    says so (``missing``), closed cleanly or not, and rosbags still opens it; a writer that never sent its final
    count leaves its topic unverified, not missing."""
    from rosbags.rosbag2 import Reader

    from qsdc_ros.plan import build_plan
    from qsdc_ros.ros.nodes.diagnostics import published_key
    from qsdc_ros.ros.nodes.eavesdropper_node import missing_packets

    plan = build_plan("three-node", "qsdc")
    links = sorted((t for t in plan.reads("eavesdropper") if t.kind == "link"), key=lambda t: t.name)
    counts = {t.name: 100 for t in links}
    reported = {f"der{i}": {"final": "true", **{published_key(j): "100" for j in (1, 2, 3) if j != i}}
                for i in (1, 2, 3)}
    assert missing_packets(links, reported, counts) == ({}, [])
    counts["/qsdc/channel/der3_to_der1"] = 3  # 97 of der3's packets to der1 never reached her
    reported["der2"]["final"] = "false"  # der2 was killed: its last status is not final
    missing, unverified = missing_packets(links, reported, counts)
    assert missing == {"/qsdc/channel/der3_to_der1": 97}
    assert unverified == ["/qsdc/channel/der2_to_der1", "/qsdc/channel/der2_to_der3"]

    bag = tmp_path / "eve"
    writer = write(bag, 5, close=False)
    writer.close({"missing": '{"/qsdc/channel/der1_to_der2": 2}', "unverified": "[]"})
    rec = Recording(bag)
    assert not rec.complete and rec.missing == {"/qsdc/channel/der1_to_der2": 2}
    assert yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["custom_data"] == \
        {"missing": '{"/qsdc/channel/der1_to_der2": 2}', "unverified": "[]"}
    with Reader(bag) as reader:
        assert reader.message_count == 10
    clean = tmp_path / "clean"
    write(bag=clean, steps=5, close=False).close({"missing": "{}", "unverified": '["/qsdc/channel/der2_to_der1"]'})
    assert Recording(clean).complete and Recording(clean).unverified == ["/qsdc/channel/der2_to_der1"]


def test_a_resumed_bag_finishes_the_killed_file_and_adds_the_next(tmp_path):
    """A recorder restarted in its run (``resume``): the killed writer's file is finished after its last flush and
    marked incomplete, the next file goes beside it, the metadata counts both, and the gap between them is what
    the bag lacks; rosbags opens every file."""
    from rosbags.rosbag2 import Reader

    bag = tmp_path / "run"
    writer = write(bag, 10, close=False)
    writer.flush()
    for step in range(10, 15):  # after the last flush: lost with the process
        writer.add(LINKS[0], packet(step), 2_000_000_000 + step)
    killed = tmp_path / "killed" / "run"
    shutil.copytree(bag, killed)  # the directory as a SIGKILL would leave it
    resumed = BagWriter(killed, [(t, TYPE) for t in LINKS], qos_yaml(LOCKSTEP), {"role": "test"}, resume=True)
    for step in range(40, 46):
        for k, topic in enumerate(LINKS):
            resumed.add(topic, packet(step), 3_000_000_000 + 10_000_000 * step + k)
    assert resumed.counts == {t: 16 for t in LINKS}  # the bag's counts: both files
    resumed.close()
    assert sorted(p.name for p in killed.glob("*.mcap")) == ["run_0.mcap", "run_1.mcap"]
    info = yaml.safe_load((killed / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["relative_file_paths"] == ["run_0.mcap", "run_1.mcap"] and info["message_count"] == 32
    assert [f["message_count"] for f in info["files"]] == [20, 12]
    with pytest.warns(IncompleteRecording):
        rec = Recording(killed)
    assert rec.count(LINKS[0]) == 16 and rec.gaps == [(1_000_000_000 + 10_000_000 * 9 + 1,
                                                       3_000_000_000 + 10_000_000 * 40)]
    assert any("run_0.mcap: incomplete: its writer was killed" in p for p in rec.problems), rec.problems
    assert any("nothing recorded from" in p and "between run_0.mcap and run_1.mcap" in p for p in rec.problems)
    with Reader(killed) as reader:
        assert reader.message_count == 32 == sum(1 for _ in reader.messages())
    # a writer that is not resumed replaces the bag, as before
    write(killed, 3)
    assert sorted(p.name for p in killed.glob("*.mcap")) == ["run_0.mcap"] and Recording(killed).count(LINKS[1]) == 3
    writer.close()
