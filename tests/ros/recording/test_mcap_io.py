"""MCAP files in rosbag2's layout: schemas, channel metadata, and what survives a killed writer."""

from __future__ import annotations

import shutil

import pytest
from rclpy.serialization import serialize_message

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.recording.mcap_writer import RosbagMcapWriter
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.transport.message_types import message_definition
from qsdc_ros.ros.transport.qos import LOCKSTEP, qos_yaml

pytestmark = pytest.mark.ros

TOPIC = "/qsdc/channel/der1_to_der2"


def packet(step: int) -> bytes:
    rho = qubit_state(1.0, 0.1 * step)
    return serialize_message(codec.encode_channel_packet(TwinPair(rho, rho), 1, 2, step, 0.01 * step))


def test_schema_carries_every_dependency():
    text = message_definition("qsdc_msgs/msg/ChannelPacket")
    assert (text.count("=" * 80) == 2 and "MSG: builtin_interfaces/Time" in text
            and "MSG: qsdc_msgs/DensityMatrix" in text)


def test_a_killed_writer_leaves_everything_up_to_its_last_flush(tmp_path):
    path = tmp_path / "eve.mcap"
    writer = RosbagMcapWriter(path, [(TOPIC, "qsdc_msgs/msg/ChannelPacket")], qos_yaml(LOCKSTEP), {"role": "test"})
    for step in range(50):
        writer.add(TOPIC, packet(step), 1_000 + step)
    writer.flush()
    for step in range(50, 60):  # written after the last flush: lost with the process
        writer.add(TOPIC, packet(step), 1_000 + step)
    snapshot = tmp_path / "killed.mcap"
    shutil.copy(path, snapshot)  # the file as a SIGKILL would leave it: no summary, no footer
    killed = Recording(snapshot)
    assert not killed.complete and killed.count(TOPIC) == 50
    steps = [msg.step for _t, msg in killed.decoded()]
    assert steps == list(range(50))
    writer.close()
    closed = Recording(path)
    assert closed.complete and closed.count(TOPIC) == 60 and closed.metadata == {"role": "test"}
    channel = next(iter(closed.channels.values()))
    assert channel.message_encoding == "cdr" and "reliability: reliable" in channel.metadata["offered_qos_profiles"]
    assert channel.metadata["topic_type_hash"].startswith("RIHS01_")


def test_a_file_that_is_not_mcap_is_named_not_read_as_empty(tmp_path, capsys):
    from qsdc_ros.cli import main
    from qsdc_ros.ros.recording.errors import NotAnMcapFile

    bogus = tmp_path / "notes.mcap"
    bogus.write_text("these are not the bytes of a recording\n")
    with pytest.raises(NotAnMcapFile, match=r"notes\.mcap is not an MCAP file"):
        Recording(bogus)
    for command in (["plot", str(bogus)], ["attack", str(bogus)], ["replay", str(bogus)]):
        assert main(command) == 2, command
        assert "is not an MCAP file" in capsys.readouterr().err


def _write_chunked(path, chunks: int, topics: int = 8) -> RosbagMcapWriter:
    """A file of ``chunks`` flushed chunks, each with one packet on each of ``topics`` topics (not closed)."""
    names = [f"/qsdc/channel/der1_to_der{k}" for k in range(2, 2 + topics)]
    writer = RosbagMcapWriter(path, [(t, "qsdc_msgs/msg/ChannelPacket") for t in names], qos_yaml(LOCKSTEP),
                              {"role": "test"})
    data = packet(3)
    for chunk in range(chunks):
        for k, topic in enumerate(names):
            writer.add(topic, data, 1_000_000 + 100 * chunk + k)
        writer.flush()
    return writer


def test_the_chunk_indexes_wait_on_disk_and_the_file_is_the_same(tmp_path, monkeypatch):
    """The Writer's chunk indexes are spooled to a temporary file, not kept in memory: the recorder's memory stays
    flat however many chunks it writes (one a second), and the file is byte for byte what it was without."""
    import tracemalloc

    from mcap.reader import make_reader

    from qsdc_ros.ros.recording import mcap_writer

    writer = _write_chunked(tmp_path / "warm.mcap", 50)
    assert isinstance(getattr(writer._writer, mcap_writer._CHUNK_INDEXES), mcap_writer.SpooledIndexes)
    tracemalloc.start()
    try:
        for chunk in range(2000):
            for k in range(8):
                writer.add(f"/qsdc/channel/der1_to_der{2 + k}", b"\0\1\0\0" + bytes(200), 2_000_000 + 10 * chunk + k)
            writer.flush()
            if chunk == 199:
                after_200 = tracemalloc.get_traced_memory()[0]
        grown = tracemalloc.get_traced_memory()[0] - after_200
    finally:
        tracemalloc.stop()
    writer.close()
    # 1.6 MB when the Writer kept them
    assert grown < 20_000, f"{grown} bytes more Python memory after 1800 more chunks"
    assert len(Recording(tmp_path / "warm.mcap").messages) == 8 * 2050

    spooled = _write_chunked(tmp_path / "spooled.mcap", 30)
    spooled.close()
    kept_in_memory = type("Kept", (), {"close": lambda self: None})
    monkeypatch.setattr(mcap_writer, "spool_chunk_indexes", lambda writer: kept_in_memory())
    kept = _write_chunked(tmp_path / "kept.mcap", 30)
    assert isinstance(getattr(kept._writer, mcap_writer._CHUNK_INDEXES), list)
    kept.close()
    assert (tmp_path / "spooled.mcap").read_bytes() == (tmp_path / "kept.mcap").read_bytes()
    with open(tmp_path / "spooled.mcap", "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert len(summary.chunk_indexes) == 30 and summary.statistics.message_count == 8 * 30
