"""MCAP files in rosbag2's layout: schemas, channel metadata, and what survives a killed writer."""

from __future__ import annotations

import shutil

import pytest

from rclpy.serialization import serialize_message

from qsdc_ros.control.signals import TwinPair
from qsdc_ros.quantum.states import qubit_state
from qsdc_ros.ros.transport import codec
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.ros.recording.mcap_writer import RosbagMcapWriter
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
    with pytest.raises(NotAnMcapFile, match="notes.mcap is not an MCAP file"):
        Recording(bogus)
    for command in (["plot", str(bogus)], ["attack", str(bogus)], ["replay", str(bogus)]):
        assert main(command) == 2, command
        assert "is not an MCAP file" in capsys.readouterr().err
