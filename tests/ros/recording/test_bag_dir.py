"""Recordings as rosbag2 bag directories: what the writer lays out, what survives a killed writer, what reads them."""

from __future__ import annotations

import shutil

import pytest
import yaml
from rclpy.serialization import serialize_message

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.recording.audit import Held, StepRanges, step_readers
from qsdc_ros.ros.recording.bag_dir import BagWriter, bag_files, bag_root, sibling
from qsdc_ros.ros.recording.errors import IncompleteRecording, NotARecording
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.recording.mcap_writer import RosbagMcapWriter
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.transport.qos import LOCKSTEP, qos_yaml

pytestmark = pytest.mark.ros

LINKS = ["/qsdc/channel/der1_to_der2", "/qsdc/channel/der2_to_der1"]
TYPE = "qsdc_msgs/msg/ChannelPacket"


def packet(step: int) -> bytes:
    rho = qubit_state(1.0, 0.1 * step)
    return serialize_message(codec.encode_channel_packet(TwinPair(rho, rho), 1, 2, step, 0.01 * step))


def write(bag, steps: int, start_ns: int = 1_000_000_000, close: bool = True, held=None, skip=()) -> BagWriter:
    """A bag of ``steps`` steps of both links (but the (topic, step) pairs of ``skip``), telling ``held``."""
    writer = BagWriter(bag, [(t, TYPE) for t in LINKS], qos_yaml(LOCKSTEP), {"role": "test"}, held=held)
    for step in range(steps):
        for k, topic in enumerate(LINKS):
            if (topic, step) not in skip:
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
    with pytest.raises(FileNotFoundError, match=r"no recording at .*nowhere"):
        Recording(tmp_path / "nowhere")
    for command in (["plot", str(empty)], ["attack", str(empty)], ["replay", str(empty)], ["health", str(empty)]):
        assert main(command) == 2, command
        err = capsys.readouterr().err
        assert err.startswith("qsdc: error: ") and "is a directory but not a recording" in err and \
            err.count("\n") == 1, err
    assert main(["plot", str(tmp_path / "nowhere")]) == 2
    assert "no recording at" in capsys.readouterr().err


def test_a_recording_that_lacks_packets_its_writers_published_is_not_complete(tmp_path):
    """A recorder audits its bag (the steps it holds against those its writers' final statuses list) into the
    bag's ``qsdc_audit`` record: a recording short of what they sent says so (``missing``, and which steps and
    why), and rosbags still opens it; a writer that never sent its final status leaves its topic unverified, not
    missing."""
    from rosbags.rosbag2 import Reader

    from qsdc_ros.ros.recording.audit import Reports, audit, steps_key

    def audited(bag, skip=()):
        held = Held(step_readers({t: "link" for t in LINKS}, 0.01))
        writer = write(bag, 5, close=False, held=held, skip=skip)
        reports = Reports()
        reports.take("der1", {"life": "7", "final": "true", steps_key(LINKS[0]): "0-4"})
        reports.take("der2", {"life": "8", steps_key(LINKS[1]): "0-4"})  # killed: its last status is not final
        held.end_life(closed=True)
        result = audit(held, reports, {LINKS[0]: ("der1",), LINKS[1]: ("der2",)})
        writer.close(result.record())
        return result

    bag = tmp_path / "eve"
    result = audited(bag, skip={(LINKS[0], 3)})  # der1's packet of step 3 never reached her, while she listened
    assert result.missing() == {LINKS[0]: 1} and result.unverified() == [LINKS[1]]
    with pytest.warns(IncompleteRecording, match=f"{LINKS[0]} lacks 1 messages its writers published "
                                                 r"\(steps 3: dropped\)"):
        rec = Recording(bag)
    assert not rec.complete and rec.missing == {LINKS[0]: 1}
    assert rec.missing_steps == {LINKS[0]: {"dropped": StepRanges.parse("3")}} and rec.unverified == [LINKS[1]]
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"] == result.record()
    with Reader(bag) as reader:
        assert reader.message_count == 9
    clean = tmp_path / "clean"
    assert audited(clean).summary().endswith("; 1 topic not checked in full: no final status listing the steps of "
                                             "der2 (a killed process, or a recording from before writers listed "
                                             "them)")
    assert Recording(clean).complete and Recording(clean).unverified == [LINKS[1]]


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
    readers = step_readers({t: "link" for t in LINKS}, 0.01)
    held = Held(readers)
    resumed = BagWriter(killed, [(t, TYPE) for t in LINKS], qos_yaml(LOCKSTEP), {"role": "test"}, resume=True,
                        held=held)
    for step in range(40, 46):
        for k, topic in enumerate(LINKS):
            resumed.add(topic, packet(step), 3_000_000_000 + 10_000_000 * step + k)
    assert resumed.counts == {t: 16 for t in LINKS}  # the bag's counts: both files
    resumed.close()
    held.end_life(closed=True)
    # what the restarted recorder's audit knows of its bag: the killed file's steps, up to its last flush, and its own
    assert [life.closed for life in held.lives] == [False, True]
    assert held.held(LINKS[0]) == StepRanges.parse("0-9,40-45") and held.lives[1].start_ns == 3_400_000_000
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
    # the bag read back holds what the recorder held as it wrote
    again = rec.held(readers)
    assert [(life.closed, life.start_ns, life.end_ns) for life in again.lives] == \
        [(life.closed, life.start_ns, life.end_ns) for life in held.lives]
    assert all(again.held(t) == held.held(t) for t in LINKS)
    # a writer that is not resumed replaces the bag, as before
    write(killed, 3)
    assert sorted(p.name for p in killed.glob("*.mcap")) == ["run_0.mcap"] and Recording(killed).count(LINKS[1]) == 3
    writer.close()
