"""MCAP files written as rosbag2 (Jazzy) writes them.

Conventions (../shared/ROS_WHEELS.md): header profile ``ros2``; one schema per
type, encoding ``ros2msg``, name ``pkg/msg/Type``, data = the type's
definition (:func:`~qsdc_ros.ros.transport.message_types.message_definition`);
channels with message encoding ``cdr`` and metadata ``offered_qos_profiles``
and ``topic_type_hash``; a Statistics record.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap.writer import CompressionType, Writer

from ..transport.message_types import message_definition, type_hash


class SpooledIndexes:
    """The chunk indexes of an MCAP file being written, kept in a temporary file as the bytes of their records
    instead of in memory.

    ``mcap``'s Writer keeps one :class:`~mcap.records.ChunkIndex` per chunk until :meth:`~mcap.writer.Writer.finish`
    writes them into the summary: about 2.8 kB of Python objects per chunk with 40 channels, and a recorder ends
    a chunk at every flush (once a second), so the recorder's memory grew by ~10 MB an hour for as long as it ran.
    This holds what the Writer appends (``append``) as the records' bytes on disk (~0.5 kB a chunk), and hands
    them back to the summary in one piece (iteration), so the file is byte for byte what the Writer writes
    without it.
    """

    def __init__(self):
        self._file = tempfile.TemporaryFile(prefix="qsdc-mcap-index-")  # noqa: SIM115 (the spool's life)
        self._builder = RecordBuilder()
        self._count = 0

    def append(self, record) -> None:
        record.write(self._builder)
        self._file.write(self._builder.end())
        self._count += 1

    def __len__(self) -> int:
        return self._count

    def __iter__(self):
        self._file.seek(0)
        data = self._file.read()
        self._file.seek(0, os.SEEK_END)
        if data:
            yield _RawRecords(data)

    def close(self) -> None:
        self._file.close()


class _RawRecords:
    """Records already serialized, written as they are into a :class:`~mcap.data_stream.RecordBuilder`."""

    def __init__(self, data: bytes):
        self.data = data

    def write(self, builder: RecordBuilder) -> None:
        builder.write(self.data)


#: where mcap's Writer (1.x, pinned in constraints.txt) keeps its chunk indexes until it writes the summary
_CHUNK_INDEXES = "_Writer__chunk_indices"


def spool_chunk_indexes(writer: Writer) -> SpooledIndexes:
    """Make ``writer`` keep its chunk indexes in a :class:`SpooledIndexes` (before its first chunk); the spool.
    A Writer without the list where 1.x keeps them is refused (a newer mcap: check how it keeps them)."""
    if not isinstance(getattr(writer, _CHUNK_INDEXES, None), list) or getattr(writer, _CHUNK_INDEXES):
        raise RuntimeError("this mcap Writer keeps no empty list of chunk indexes where mcap 1.x does "
                           f"({_CHUNK_INDEXES}); qsdc_ros's MCAP writer needs one to spool it")
    spool = SpooledIndexes()
    setattr(writer, _CHUNK_INDEXES, spool)
    return spool


class RosbagMcapWriter:
    """An MCAP file in rosbag2's layout; ``add`` takes CDR bytes as a raw subscription gives them.

    Parameters
    ----------
    path : path-like
        Output file.
    topics : list of (topic, type)
        Channels to register, e.g. ``("/qsdc/channel/der1_to_der2", "qsdc_msgs/msg/ChannelPacket")``.
    qos_yaml : str
        ``offered_qos_profiles`` metadata for every channel.
    metadata : dict of str to str, optional
        Written as one MCAP Metadata record named ``qsdc_run``.
    """

    def __init__(self, path, topics: list[tuple[str, str]], qos_yaml: str, metadata: dict | None = None):
        self.path = Path(path)
        self._file = open(self.path, "wb")  # noqa: SIM115 (open while recording; close() closes it)
        self._writer = Writer(self._file, compression=CompressionType.ZSTD, chunk_size=512 * 1024)
        self._indexes = spool_chunk_indexes(self._writer)  # memory flat however long the recording
        self._writer.start(profile="ros2", library="qsdc_ros")
        self.channels: dict[str, int] = {}
        self.counts: dict[str, int] = {}
        schemas: dict[str, int] = {}
        for topic, type_name in topics:
            if type_name not in schemas:
                schemas[type_name] = self._writer.register_schema(
                    name=type_name, encoding="ros2msg", data=message_definition(type_name).encode())
            self.channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding="cdr", schema_id=schemas[type_name],
                metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": type_hash(type_name)})
            self.counts[topic] = 0
        if metadata:
            self._writer.add_metadata("qsdc_run", {k: str(v) for k, v in metadata.items()})
        self._writer.flush()
        self.closed = False

    def add(self, topic: str, data: bytes, log_time_ns: int) -> None:
        """Write one serialized message of ``topic`` logged at ``log_time_ns`` (ns since the epoch)."""
        sequence = self.counts[topic]
        self._writer.add_message(self.channels[topic], log_time=log_time_ns, data=data,
                                 publish_time=log_time_ns, sequence=sequence)
        self.counts[topic] = sequence + 1

    def flush(self) -> None:
        """End the chunk in progress and write it out: a killed process leaves a file readable up to here."""
        if not self.closed:
            self._writer.flush()

    def close(self, audit: dict | None = None) -> None:
        """Write the summary and footer; the file is closed cleanly. ``audit`` (str -> str), if given, goes into
        a ``qsdc_audit`` metadata record just before: what the recorder checked against its writers' counts
        (:class:`Recording` reads a non-empty ``missing`` as an incomplete recording)."""
        if not self.closed:
            if audit:
                self._writer.add_metadata(AUDIT_RECORD, {k: str(v) for k, v in audit.items()})
            self._writer.finish()
            self._file.close()
            self._indexes.close()
            self.closed = True


#: the MCAP metadata record in which a recorder says what it checked against its writers' own counts
AUDIT_RECORD = "qsdc_audit"

#: the first bytes of every MCAP file (MCAP specification, "Magic")
MCAP_MAGIC = b"\x89MCAP0\r\n"

#: the MCAP metadata record that marks a file finished by someone else than its writer (killed before its end)
INCOMPLETE_RECORD = "qsdc_incomplete"


@dataclass
class FileHeld:
    """What one MCAP file holds: messages per topic, the first and last log times (ns since the epoch; None
    without messages), and what finishing it did (None for a file its writer finished)."""

    counts: dict[str, int] = field(default_factory=dict)
    first_ns: int | None = None
    last_ns: int | None = None
    finished: str | None = None

    @property
    def total(self) -> int:
        return sum(self.counts.values())


def finish_killed(path, each: Callable[[str, bytes, int], None] | None = None) -> FileHeld:
    """Count what an MCAP file holds and, if its writer was killed, finish it as far as it is intact, so every
    reader opens it; ``each(topic, data, log time in ns)`` is called with every message it keeps, in file order.

    A killed writer's file is cut after its last intact record (the writer's last flush: what follows is a chunk
    it was writing) and ended with a ``qsdc_incomplete`` metadata record saying so, a data end and a footer
    without summary (readers then scan the records, as they may). A file that ends with a footer is left as it is.
    """
    path = Path(path)
    size = path.stat().st_size
    held = FileHeld()
    channels: dict[int, str] = {}  # channel id -> topic

    def take(record) -> None:
        if isinstance(record, Channel):
            channels.setdefault(record.id, record.topic)
        elif isinstance(record, Message) and record.channel_id in channels:
            topic = channels[record.channel_id]
            held.counts[topic] = held.counts.get(topic, 0) + 1
            held.first_ns = record.log_time if held.first_ns is None else min(held.first_ns, record.log_time)
            held.last_ns = record.log_time if held.last_ns is None else max(held.last_ns, record.log_time)
            if each is not None:
                each(topic, record.data, record.log_time)

    with open(path, "r+b") as fh:
        fh.seek(max(0, size - len(MCAP_MAGIC) - 29))
        tail = fh.read()
        ended = size >= 2 * len(MCAP_MAGIC) + 29 and tail.endswith(MCAP_MAGIC) and tail[0] == Opcode.FOOTER
        fh.seek(0)
        records = StreamReader(fh, emit_chunks=True, record_size_limit=size).records
        good = len(MCAP_MAGIC)
        while True:
            try:
                record = next(records)
                inner = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
            except Exception:
                break
            if isinstance(record, (DataEnd, Footer)):
                break
            for one in inner:
                take(one)
            good = fh.tell()
        if ended:
            return held
        lost = size - good
        fh.truncate(good)
        fh.seek(good)
        builder = RecordBuilder()
        held.finished = (f"its writer was killed; finished after its last intact record at byte {good} (its last "
                         f"flush), {lost} bytes after it lost")
        Metadata(INCOMPLETE_RECORD, {"reason": held.finished}).write(builder)
        DataEnd(0).write(builder)
        Footer(0, 0, 0).write(builder)
        fh.write(builder.end() + MCAP_MAGIC)
        fh.flush()
        os.fsync(fh.fileno())
    return held
