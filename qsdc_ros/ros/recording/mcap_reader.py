"""Recordings read back tolerantly: a bag directory of :mod:`.bag_dir` or a bare MCAP file, as far as it is intact."""

from __future__ import annotations

import datetime
import io
import itertools
import json
import os
import struct
import warnings
import zlib
from collections.abc import Iterator
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.exceptions import RecordLengthLimitExceeded
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, ChunkIndex, Footer, Message, Metadata, MetadataIndex, Schema, Statistics
from mcap.stream_reader import StreamReader, breakup_chunk

from ...schema.errors import one_line
from ..transport.message_types import message_class
from .audit import Held, StepRanges
from .bag_dir import bag_contents
from .errors import IncompleteRecording, NotAnMcapFile, NotARecording
from .mcap_writer import AUDIT_RECORD, INCOMPLETE_RECORD, MCAP_MAGIC

#: the end of every finished MCAP file: the footer record (opcode, length 20, summary start, summary offset start,
#: summary CRC) and the magic again (MCAP specification, "Footer")
_FOOTER = struct.Struct("<BQQQI")


def clock(ns: int) -> str:
    """A time (ns since the epoch) as UTC wall-clock time to the millisecond, ``15:20:01.234``."""
    return datetime.datetime.fromtimestamp(ns / 1e9, datetime.timezone.utc).strftime("%H:%M:%S.%f")[:-3]


class _Records:
    """What one MCAP file holds, as far as it is intact: schemas, channels, messages (in file order), the
    ``qsdc_run`` metadata and one line per loss."""

    def __init__(self):
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.messages: list[Message] = []
        self.loose: list[Message] = []  # messages outside any chunk
        self.metadata: dict[str, str] = {}
        self.audit: dict[str, str] = {}
        self.problems: list[str] = []
        self.chunks = 0  # chunks met, damaged ones included

    def take(self, record, in_chunk: bool = False) -> None:
        # the first of each id wins: a later one may be what damage made of other bytes
        if isinstance(record, Schema):
            self.schemas.setdefault(record.id, record)
        elif isinstance(record, Channel):
            self.channels.setdefault(record.id, record)
        elif isinstance(record, Message):
            (self.messages if in_chunk else self.loose).append(record)
        elif isinstance(record, Metadata) and record.name == "qsdc_run" and not self.metadata:
            self.metadata = dict(record.metadata)
        elif isinstance(record, Metadata) and record.name == AUDIT_RECORD and not self.audit:
            self.audit = dict(record.metadata)
        elif isinstance(record, Metadata) and record.name == INCOMPLETE_RECORD:
            self.problems.append(f"incomplete: {record.metadata.get('reason', 'its writer did not finish it')}")

    def take_chunk(self, chunk: Chunk, offset: int) -> bool:
        """The records of ``chunk`` (at byte ``offset``), if its checksum holds; False (and a problem) if not."""
        self.chunks += 1
        try:
            inner = breakup_chunk(chunk, validate_crc=True)
        except Exception as exc:
            self.problems.append(f"the chunk at byte {offset} is damaged ({exc.__class__.__name__}); its messages "
                                 f"are left out")
            return False
        for record in inner:
            self.take(record, in_chunk=True)
        return True


def _summary(fh, size: int) -> list | None:
    """The records of the summary section of a finished MCAP file when its footer and summary are intact (their
    checksum holds); None otherwise (cut off, damaged at the end, or no checksummed summary)."""
    if size < 2 * len(MCAP_MAGIC) + _FOOTER.size:
        return None
    fh.seek(size - len(MCAP_MAGIC) - _FOOTER.size)
    tail = fh.read(_FOOTER.size + len(MCAP_MAGIC))
    opcode, length, start, _offsets, crc = _FOOTER.unpack(tail[:_FOOTER.size])
    if tail[_FOOTER.size:] != MCAP_MAGIC or opcode != Opcode.FOOTER or length != 20 or crc == 0 \
            or not len(MCAP_MAGIC) <= start < size - len(MCAP_MAGIC) - _FOOTER.size:
        return None
    fh.seek(start)
    covered = fh.read(size - len(MCAP_MAGIC) - 4 - start)  # the CRC covers the summary and the footer up to it
    if zlib.crc32(covered) != crc:
        return None
    records = []
    for record in StreamReader(io.BytesIO(covered + tail[-len(MCAP_MAGIC) - 4:]), skip_magic=True).records:
        records.append(record)
        if isinstance(record, Footer):
            return records
    return None


def _read_indexed(fh, size: int, summary: list) -> _Records:
    """A finished file through its summary: every chunk its index lists, a damaged one left out."""
    out = _Records()
    for record in summary:
        out.take(record)
    for record in summary:
        if isinstance(record, MetadataIndex) and record.name in ("qsdc_run", AUDIT_RECORD):
            fh.seek(record.offset)
            try:
                out.take(next(StreamReader(io.BytesIO(fh.read(record.length)), skip_magic=True).records))
            except Exception as exc:
                out.problems.append(f"its {record.name} metadata at byte {record.offset} is damaged "
                                    f"({exc.__class__.__name__})")
    for index in sorted((r for r in summary if isinstance(r, ChunkIndex)), key=lambda r: r.chunk_start_offset):
        fh.seek(index.chunk_start_offset)
        data = fh.read(index.chunk_length)
        try:
            if data[0] != Opcode.CHUNK or len(data) != index.chunk_length:
                raise ValueError("not a chunk")
            chunk = Chunk.read(ReadDataStream(io.BytesIO(data[9:])))
        except Exception as exc:
            out.chunks += 1
            out.problems.append(f"the chunk at byte {index.chunk_start_offset} is damaged "
                                f"({exc.__class__.__name__}); its messages are left out")
            continue
        out.take_chunk(chunk, index.chunk_start_offset)
    # a chunk whose checksum holds may still give fewer messages than were written (damage in its header, which
    # the checksum does not cover): the summary's statistics, checksummed with it, say how many there are
    counted = next((r.message_count for r in summary if isinstance(r, Statistics)), None)
    if counted is not None and len(out.messages) < counted:
        out.problems.append(f"its summary counts {counted} messages, {len(out.messages)} could be read")
    return out


def _read_stream(fh, size: int) -> _Records:
    """A file without an intact summary, record after record: up to the first damage, or the end of a cut-off
    file."""
    out = _Records()
    # no record can be longer than the file: a damaged length is refused, not allocated
    records = StreamReader(fh, emit_chunks=True, record_size_limit=size).records
    offset = 0
    while True:
        offset = fh.tell()
        try:
            record = next(records)
        # the parser of arbitrary bytes fails in many ways (struct, EOF, UTF-8, MCAP errors): each is damage here
        except Exception as exc:
            n = len(out.messages) + len(out.loose)
            if offset >= size:
                out.problems.append(f"ends at byte {size} without a footer (its writer did not finish it); read the "
                                    f"{n} messages of its complete chunks")
            elif fh.tell() >= size or isinstance(exc, RecordLengthLimitExceeded):  # the record is longer than
                # what is left of the file: cut off there (or its length is damaged)
                out.problems.append(f"cut off at byte {size} inside the record at byte {offset}; read the {n} "
                                    f"messages before it")
            else:
                out.problems.append(f"damaged at byte {offset} ({exc.__class__.__name__}: {exc}); read the {n} "
                                    f"messages before it")
            break
        if isinstance(record, Chunk):
            if not out.take_chunk(record, offset):
                out.problems[-1] += "; nothing after it is read"  # its length may be what is damaged
                break
        else:
            out.take(record)
        if isinstance(record, Footer):
            if fh.tell() != size - len(MCAP_MAGIC):  # not the file's end: damage made a footer of other bytes
                out.problems.append(f"damaged at byte {offset} (a footer record before the end of the file); read "
                                    f"the {len(out.messages) + len(out.loose)} messages before it")
            break  # else every chunk was read intact: only the summary was damaged, or absent
    return out


def _read_records(fh, size: int) -> _Records:
    """What the MCAP file ``fh`` of ``size`` bytes holds, as far as it is intact (see :class:`Recording`)."""
    summary = _summary(fh, size)
    fh.seek(0)
    indexed = summary is not None and any(isinstance(r, ChunkIndex) for r in summary)  # else no chunks to index
    out = _read_indexed(fh, size, summary) if summary is not None and indexed else _read_stream(fh, size)
    if out.loose and out.chunks:
        # a chunked file has no messages outside its chunks: these are what damage made of other bytes
        out.problems.append(f"{len(out.loose)} messages outside its chunks are left out")
    elif out.loose:
        out.messages = out.loose  # a file written without chunks
    return out


class Recording:
    """The messages of a recording (a rosbag2 bag directory or an MCAP file), read as far as they are intact.

    A file cut off anywhere (its writer killed, a copy broken off) gives the messages of every chunk before the
    cut; a damaged chunk (its checksum fails) is left out and the chunks after it are read; damage to the
    records between chunks ends the file there. Each such loss is a line of :attr:`problems` and an
    :class:`IncompleteRecording` warning.

    Attributes
    ----------
    path : pathlib.Path
        What was given: the bag directory or the file.
    files : list of pathlib.Path
        The MCAP files read, in order.
    complete : bool
        True when every file was read to its footer, intact, and holds every message its bag's metadata counts,
        and its recorder found nothing missing of what the writers said they published.
    problems : list of str
        What could not be read, or was never recorded, one line each, naming the file.
    metadata : dict
        The ``qsdc_run`` metadata record, if any.
    missing : dict
        Topic -> messages its writers published that the recording lacks (from the ``qsdc_audit`` record).
    missing_steps : dict
        Topic -> reason -> the steps (:class:`~.audit.StepRanges`) of those messages (from the same record;
        the reasons of :data:`~.audit.REASONS`).
    unverified : list of str
        Topics with a writer that never reported its final status (a killed process): not checked in full.
    audit_record : dict
        The last ``qsdc_audit`` record read as it is (str -> str; ``udp_drops`` among its keys, where the
        kernel said), empty without one.
    lives : list of (int, int, bool)
        Per file read, the messages it gave (from, to: indices into :attr:`messages`) and whether it was closed
        cleanly (read to its footer, intact, not finished by a restarted recorder).
    gaps : list of (int, int)
        In a bag of several files (a recorder killed and restarted), the times (ns since the epoch) of the last
        message of each file and the first of the next: nothing was recorded in between.

    Raises
    ------
    NotARecording
        Naming the path, on one line: nothing there (:class:`NoRecording`), not a recording, a file that is not
        MCAP (:class:`NotAnMcapFile`) or cannot be read.
    """

    def __init__(self, path):
        self.path = Path(path)
        self.files, self.problems, counted = bag_contents(self.path)
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.metadata: dict[str, str] = {}
        self.messages: list[tuple[Channel, Message]] = []
        self.missing: dict[str, int] = {}
        self.missing_steps: dict[str, dict[str, StepRanges]] = {}
        self.audit_record: dict[str, str] = {}
        self.unverified: list[str] = []
        self.gaps: list[tuple[int, int]] = []
        self.lives: list[tuple[int, int, bool]] = []
        spans = []
        for file in self.files:
            before = len(self.messages)
            clean = self._read(file)
            self.lives.append((before, len(self.messages), clean))
            times = [m.log_time for _, m in self.messages[before:]]
            if times:
                spans.append((file, min(times), max(times)))
        for (a, _, end), (b, start, _) in itertools.pairwise(spans):
            self.gaps.append((end, start))
            self.problems.append(one_line(f"{self.path}: nothing recorded from {clock(end)} to {clock(start)} "
                                          f"({(start - end) / 1e9:.3f} s, between {a.name} and {b.name}: its "
                                          f"recorder was down)"))
        if counted is not None and len(self.messages) < counted:
            self.problems.append(f"{self.path}: its metadata counts {counted} messages, the files hold "
                                 f"{len(self.messages)}")
        self.complete = not self.problems
        for problem in self.problems:
            warnings.warn(problem, IncompleteRecording, stacklevel=2)

    def _read(self, file: Path) -> bool:
        """Read one file into the recording; whether it was closed cleanly."""
        try:
            fh = open(file, "rb")  # noqa: SIM115 (the with below; open's own OSError is the one refused here)
        except OSError as exc:
            raise NotARecording(one_line(f"{file}: cannot read the recording: {exc.strerror or exc}")) from None
        with fh:
            if fh.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
                raise NotAnMcapFile(one_line(f"{file} is not an MCAP file (it does not start with the MCAP magic "
                                             f"bytes)"))
            fh.seek(0)
            size = os.fstat(fh.fileno()).st_size
            found = _read_records(fh, size)
        # ids are per file; a bag of several files keeps the first file's (rosbag2 writes one schema set per file)
        self.schemas.update({k: v for k, v in found.schemas.items() if k not in self.schemas})
        self.channels.update({k: v for k, v in found.channels.items()
                              if k not in self.channels and v.schema_id in self.schemas})
        known = [(self.channels[m.channel_id], m) for m in found.messages if m.channel_id in self.channels]
        if len(known) < len(found.messages):
            found.problems.append(f"{len(found.messages) - len(known)} messages of channels it does not describe, "
                                  f"or whose types it does not, are left out")
        self.messages += known
        self.metadata = self.metadata or found.metadata
        self.audit_record = dict(found.audit) or self.audit_record
        clean = not found.problems
        self.problems += [one_line(f"{file}: {p}") for p in found.problems + self._audit(found.audit)]
        return clean

    def _audit(self, audit: dict) -> list[str]:
        """The recorder's audit of one file: what it lacks, as problems (and :attr:`missing`, :attr:`unverified`)."""
        if not audit:
            return []
        try:
            missing = {str(k): int(v) for k, v in json.loads(audit.get("missing", "{}")).items()}
            unverified = [str(t) for t in json.loads(audit.get("unverified", "[]"))]
            why = {str(t): {str(r): StepRanges.parse(s) for r, s in reasons.items()}
                   for t, reasons in json.loads(audit.get("missing_steps", "{}")).items()}
            steps = json.loads(audit.get("recorded_steps", "{}"))  # what bags before the step audit said
        except (ValueError, TypeError, AttributeError) as exc:
            return [f"its {AUDIT_RECORD} record is unreadable ({exc.__class__.__name__}): not known to be whole"]
        self.missing.update(missing)
        self.missing_steps.update(why)
        self.unverified += unverified

        def said(topic: str) -> str:
            if topic in why:
                return " (" + "; ".join(f"steps {r.text(', ', 4)}: {reason}" for reason, r in why[topic].items()) + ")"
            if topic in steps:
                return f" (it holds steps {steps[topic][0]}-{steps[topic][1]})"
            return ""

        return [f"{topic} lacks {n} messages its writers published{said(topic)}"
                for topic, n in sorted(missing.items())]

    def held(self, readers: dict, also=None) -> Held:
        """What the recording holds of its topics with steps, file by file (:class:`~.audit.Held`: ``readers``
        read each topic's step, ``also`` sees every message)."""
        held = Held(readers, also)
        for first, end, clean in self.lives:
            held.new_life()
            for channel, message in self.messages[first:end]:
                held.message(channel.topic, message.data, message.log_time)
            held.end_life(clean)
        return held

    def topics(self) -> dict[str, str]:
        """topic -> type name."""
        return {c.topic: self.schemas[c.schema_id].name for c in self.channels.values()}

    def iter(self, topics=None) -> Iterator[tuple[str, Message]]:
        """(topic, message) in recorded order, optionally only ``topics``."""
        wanted = set(topics) if topics else None
        for channel, message in self.messages:
            if wanted is None or channel.topic in wanted:
                yield channel.topic, message

    def count(self, topic: str) -> int:
        """Number of messages of ``topic`` in the file."""
        return sum(1 for c, _ in self.messages if c.topic == topic)

    def decoded(self, topics=None, log_time: bool = False) -> Iterator[tuple]:
        """(topic, deserialized message) with the installed message classes (and its log time, ns since the epoch,
        with ``log_time``); a message that does not decode (or whose type is not installed) is left out, and a
        line of :attr:`problems` and a warning per topic say so."""
        from rclpy.serialization import deserialize_message

        types = self.topics()
        classes = {}
        for topic, type_name in types.items():
            try:
                classes[topic] = message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                classes[topic] = None
        failed: dict[str, int] = {}
        for topic, message in self.iter(topics):
            try:
                if classes[topic] is None:
                    raise RuntimeError("type not installed")
                decoded = deserialize_message(message.data, classes[topic])
            except RuntimeError:  # rclpy's RMWError: CDR bytes that are not a message of the type
                failed[topic] = failed.get(topic, 0) + 1
                continue
            yield (topic, decoded, message.log_time) if log_time else (topic, decoded)
        for topic, n in failed.items():
            problem = one_line(f"{self.path}: {n} messages of {topic} do not decode as {types[topic]}; left out")
            self.problems.append(problem)
            self.complete = False
            warnings.warn(problem, IncompleteRecording, stacklevel=2)
