"""Property-based fuzzing of the recordings: an MCAP file cut or damaged anywhere, and a bag directory with its
metadata or files broken, give what is intact and one line per loss, or one line saying why nothing can be read.

Each test runs at least 2 000 seeded cases (fuzz_contract.py) on a recording of 60 messages in 6 chunks. A case
either reads, or raises NotARecording (one line naming the path). What it reads is in the original order, every
message an original one byte for byte; every chunk that ends before the first damaged byte is read whole; a
recording read whole is ``complete``, one that is not says so in ``problems``, each one line naming the file.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from qsdc_msgs.msg import PlantState
from rclpy.serialization import serialize_message

from qsdc_ros.ros.recording.bag_dir import METADATA, BagWriter
from qsdc_ros.ros.recording.errors import IncompleteRecording, NotARecording
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.transport.qos import LOCKSTEP, qos_yaml

from fuzz_contract import BYTES as TEXT_BYTES
from fuzz_contract import CASES, FUZZ, JUNK, Tally, assert_one_line, flow_yaml, mutate
from timing import deadline

pytestmark = pytest.mark.ros
TOPICS = [("/qsdc/plant/state", "qsdc_msgs/msg/PlantState"), ("/qsdc/other/state", "qsdc_msgs/msg/PlantState")]
MESSAGES, PER_CHUNK = 60, 10
BYTES = [b"\x00", b"\xff", b"\x00\x00\x00\x00", b"\xff\xff\xff\xff\xff\xff\xff\xff", b"\x05", b"\x06", b"\x02",
         b"\x01\x00\x00\x00\x00\x00\x00\x00", b"MCAP", b"\x89MCAP0\r\n", b"zstd", b"\x7f", b"\x10\x00"]


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    """A finished bag directory of 60 messages on two topics in 6 chunks; its messages (topic, log time, data)
    in order; and the byte offset where each chunk ends."""
    folder = tmp_path_factory.mktemp("fuzz") / "rec"
    writer = BagWriter(folder, TOPICS, qos_yaml(LOCKSTEP), {"scenario": "three-node", "controller": "qsdc"})
    originals = []
    for k in range(MESSAGES):
        topic = TOPICS[k % 2][0]
        data = serialize_message(PlantState(names=["x"], values=[float(k)], step=k))
        writer.add(topic, data, 1_000 + k)
        originals.append((topic, 1_000 + k, data))
        if k % PER_CHUNK == PER_CHUNK - 1:
            writer.flush()
    writer.close()
    from mcap.reader import make_reader

    with open(writer.path, "rb") as fh:
        ends = sorted(c.chunk_start_offset + c.chunk_length for c in make_reader(fh).get_summary().chunk_indexes)
    assert len(ends) == MESSAGES // PER_CHUNK
    return folder, originals, ends


def read(path):
    """The Recording at ``path`` (its warnings are its ``problems``, checked as such)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IncompleteRecording)
        return Recording(path)


def check_read(recording, originals, ends, first_damage: int | None, whole=(MESSAGES,), decode=True) -> int:
    """The contract of a recording that reads (``whole``: the message counts of a complete one; ``decode``: also
    decode what it read); returns how many messages it gave."""
    got = [(channel.topic, message.log_time, bytes(message.data)) for channel, message in recording.messages]
    positions, k = [], 0
    for message in got:  # every message an original one, byte for byte, in the original order, each once
        while k < len(originals) and originals[k] != message:
            k += 1
        assert k < len(originals), (message, positions)
        positions.append(k)
        k += 1
    if first_damage is not None:  # every chunk that ends before the first damaged byte is read whole
        intact = sum(1 for end in ends if end <= first_damage) * PER_CHUNK
        assert set(range(intact)) <= set(positions), (intact, positions)
    if recording.complete:
        assert len(got) in whole and not recording.problems
    else:
        assert recording.problems
    for problem in recording.problems:
        assert_one_line(problem)
        assert str(recording.path) in problem or any(str(f) in problem for f in recording.files), problem
    if decode:
        assert all(msg.step == int(msg.values[0]) for _t, msg in recording.decoded())
    return len(got)


def test_a_footer_made_of_the_header_with_the_real_footer_damaged_is_not_a_complete_empty_file(bag, scratch):
    # found by the fuzz test below: byte 8 (the header's opcode) read as a footer ended the file there
    folder, originals, ends = bag
    data = bytearray((folder / "rec_0.mcap").read_bytes())
    data[8] = 0x02  # the footer's opcode
    data[-12] ^= 0xFF  # the real footer's checksum, so its summary is not used
    path = scratch / "early-footer.mcap"
    path.write_bytes(bytes(data))
    recording = read(path)
    assert not recording.complete
    assert any("a footer record before the end" in p and str(path) in p for p in recording.problems), \
        recording.problems
    check_read(recording, originals, ends, 8)


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
def test_an_mcap_file_cut_or_damaged_anywhere_gives_what_is_intact(bag, scratch):
    folder, originals, ends = bag
    good = (folder / "rec_0.mcap").read_bytes()
    tally = Tally()
    positions = st.sampled_from(range(len(good)))
    overwrite = st.tuples(positions, st.sampled_from(BYTES))

    @FUZZ
    @given(cut=st.none() | st.sampled_from(range(len(good) + 1)),
           edits=st.tuples(st.none() | overwrite, st.none() | overwrite, st.none() | overwrite))
    def case(cut, edits):
        data = bytearray(good)
        for edit in edits:
            if edit is not None:
                where, new = edit
                data[where:where + len(new)] = new  # at the end, it may grow the file
        if cut is not None:
            data = data[:cut]
        same = min(len(data), len(good))
        first = next((k for k in range(same) if data[k] != good[k]), None if len(data) == len(good) else same)
        path = scratch / "cut.mcap"
        path.write_bytes(bytes(data))
        try:
            recording = read(path)
        except NotARecording as exc:
            assert_one_line(str(exc))
            assert str(path) in str(exc)
            assert first is not None and first < 8, (first, str(exc))  # only a file without its magic is refused
            tally["not a recording"] += 1
            return
        n = check_read(recording, originals, ends, first)
        tally["complete" if recording.complete else "partial" if n else "nothing"] += 1
        if cut is not None and all(e is None for e in edits):  # cut alone: exactly the chunks before the cut
            assert n == sum(1 for end in ends if end <= cut) * PER_CHUNK, (cut, n)
            assert cut == len(good) or any(("cut off at" in p or "without a footer" in p) and str(path) in p
                                           for p in recording.problems), recording.problems  # and says so
            tally["cut exactly"] += 1

    case()
    assert tally.cases >= CASES, tally
    assert min(tally["complete"], tally["partial"], tally["nothing"], tally["cut exactly"]) >= 50, tally


#: what a case does to the bag directory besides its metadata
FILE_DAMAGE = ["none", "none", "none", "delete mcap", "empty mcap", "mcap is a directory", "cut mcap", "cut mcap",
               "cut mcap", "delete metadata", "metadata is a directory", "extra mcap"]


@pytest.mark.slow  # 2 000 cases: the full suite (CI) runs it, --fast leaves it out
def test_a_bag_directory_with_broken_metadata_or_files_gives_one_line(bag, scratch):
    folder, originals, ends = bag
    meta_text, mcap_bytes = (folder / METADATA).read_bytes(), (folder / "rec_0.mcap").read_bytes()
    metadata = yaml.safe_load(meta_text)
    tally = Tally()
    edit = st.tuples(st.sampled_from(range(1000)), st.sampled_from(["replace", "delete", "wrap", "tweak", "add"]),
                     st.sampled_from(JUNK))

    @FUZZ
    @given(how=st.sampled_from(FILE_DAMAGE), edits=st.none() | st.tuples(edit, st.none() | edit),
           text=st.none() | st.tuples(st.sampled_from(range(1000)), st.sampled_from(TEXT_BYTES)))
    def case(how, edits, text):
        target = scratch / "rec"
        if target.exists():
            shutil.rmtree(target)
        target.mkdir()
        mcap, meta = target / "rec_0.mcap", target / METADATA
        data = bytearray(meta_text if edits is None else
                         flow_yaml(mutate(metadata, [e for e in edits if e is not None])))
        if text is not None:
            where = text[0] * len(data) // 1000
            data[where:where + len(text[1])] = text[1]
        if how == "metadata is a directory":
            meta.mkdir()
        elif how != "delete metadata":
            meta.write_bytes(bytes(data))
        if how == "mcap is a directory":
            mcap.mkdir()
        elif how != "delete mcap":
            mcap.write_bytes({"empty mcap": b"", "cut mcap": mcap_bytes[:ends[2] + 5]}.get(how, mcap_bytes))
        if how == "extra mcap":
            (target / "rec_1.mcap").write_bytes(mcap_bytes)
        try:
            recording = read(target)
        except NotARecording as exc:
            assert_one_line(str(exc))
            assert str(target) in str(exc), str(exc)
            tally["not a recording"] += 1
            return
        # the messages are those of the file, or of two (extra mcap); decoding them is the MCAP test's
        check_read(recording, originals + originals, ends, None, whole=(MESSAGES, 2 * MESSAGES), decode=False)
        tally["complete" if recording.complete else "partial"] += 1
        if how == "cut mcap":
            assert not recording.complete and any("cut off" in p for p in recording.problems), recording.problems

    case()
    assert tally.cases >= CASES, tally
    assert min(tally["complete"], tally["partial"], tally["not a recording"]) >= 100, tally


def test_the_cli_says_what_of_a_recording_is_lost_and_still_reads_the_rest(tmp_path):
    """``qsdc plot`` of a cut run recording: one warning line per loss on stderr, and the plot of what is intact."""

    run = tmp_path / "three-node-qsdc"
    shutil.copytree(Path(__file__).resolve().parents[3] / "bags" / "three-node-qsdc", run)
    mcap = run / "run" / "run_0.mcap"
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])
    proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", "plot", str(run / "run"), "--out",
                           str(tmp_path / "plot")], capture_output=True, text=True, timeout=deadline(300))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.splitlines()
    assert lines and all(line.startswith("qsdc: warning: ") for line in lines), proc.stderr
    assert any(f"{mcap}: cut off at byte {len(data) // 2}" in line for line in lines), proc.stderr
    assert "redrew three-node (qsdc)" in proc.stdout
    proc = subprocess.run([sys.executable, "-m", "qsdc_ros.cli", "plot", str(tmp_path)], capture_output=True,
                          text=True, timeout=deadline(300))
    assert proc.returncode == 2 and proc.stderr == f"qsdc: error: {tmp_path} is a directory but not a recording " \
                                                   f"(no metadata.yaml, no .mcap file)\n", proc.stderr


def test_an_mcap_file_written_without_chunks_reads_whole_or_up_to_its_cut(scratch):
    from mcap.writer import Writer

    path = scratch / "flat.mcap"
    with open(path, "wb") as fh:
        writer = Writer(fh, use_chunking=False)
        writer.start(profile="ros2", library="test")
        channel = writer.register_channel("/a", "cdr", writer.register_schema("qsdc_msgs/msg/PlantState", "ros2msg",
                                                                              b""))
        for k in range(5):
            writer.add_message(channel, log_time=k, data=bytes([k]), publish_time=k)
        writer.finish()
    whole = read(path)
    assert whole.complete and [bytes(m.data) for _c, m in whole.messages] == [bytes([k]) for k in range(5)]
    data = path.read_bytes()
    path.write_bytes(data[:-40])  # into the summary: the messages are all before it
    cut = read(path)
    assert not cut.complete and len(cut.messages) == 5 and "cut off" in cut.problems[0]
