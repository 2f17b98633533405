"""Recordings as rosbag2 bag directories: ``metadata.yaml`` beside ``<name>_0.mcap``, as rosbag2 (Jazzy) lays them out.

``ros2 bag record -o NAME`` writes a directory NAME holding ``NAME_0.mcap`` and
``metadata.yaml`` (``rosbag2_bagfile_information``, version 9: storage
identifier, start time and duration, message counts per topic with type,
serialization format, offered QoS and type hash, the files, ``custom_data``,
``ros_distro``); ``ros2 bag info|play DIR`` and ``rosbags.rosbag2.Reader(DIR)``
open that layout. :class:`BagWriter` writes it around the unchanged MCAP of
:class:`~qsdc_ros.ros.recording.mcap_writer.RosbagMcapWriter`. rosbag2 writes the metadata
when it closes the bag; we also write it when the bag is opened and at every
flush (atomically), so a recorder that is killed leaves a bag whose metadata
counts what its MCAP holds up to the last flush. A recorder restarted in the
same run resumes its bag (``resume=True``): it adds the next file,
``<name>_1.mcap``, ``<name>_2.mcap``, ..., as rosbag2 does when it splits a bag,
it finishes the killed file up to its last flush, marked incomplete
(:func:`~.mcap_writer.finish_killed`: rosbags opens it then), and the metadata
lists and counts every file; the time between one file's last message and the
next one's first is what the bag lacks (``Recording.gaps``).

The readers (:func:`bag_files`, :func:`bag_root`, :func:`sibling`) take a bag
directory or a bare ``.mcap`` file (the layout of older runs).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import yaml

from ...schema.errors import ScenarioError, one_line
from ...schema.reader import load_yaml
from ..transport.message_types import type_hash
from .audit import Held
from .errors import NoRecording, NotARecording
from .mcap_writer import RosbagMcapWriter, finish_killed

METADATA = "metadata.yaml"
#: rosbag2's metadata version in Jazzy (rosbag2_storage/bag_metadata.hpp)
VERSION = 9
STORAGE = "mcap"
ROS_DISTRO = "jazzy"


# the base is chosen at run time (CSafeDumper where PyYAML has libyaml), which mypy cannot follow
class _PlainDumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # type: ignore[misc]  # libyaml's: 6x faster, once a second
    """Writes a shared QoS list out for every topic, as rosbag2 does, instead of YAML anchors and aliases."""

    def ignore_aliases(self, data) -> bool:
        return True


def file_name(directory, index: int = 0) -> str:
    """The MCAP file number ``index`` of bag ``directory``: ``<name>_<index>.mcap`` (rosbag2 writes ``_0`` first)."""
    return f"{Path(directory).name}_{index}.mcap"


def _clear(directory: Path) -> None:
    """Make ``directory`` an empty place for a new bag: a bag written there before is replaced (its metadata and
    MCAP files only; anything else the user put there stays)."""
    if directory.exists() and not directory.is_dir():
        raise NotARecording(f"{directory} exists and is not a directory; a recording is a bag directory")
    directory.mkdir(parents=True, exist_ok=True)
    for old in [directory / METADATA, *directory.glob("*.mcap")]:
        if old.is_file():
            old.unlink()


class BagWriter:
    """A rosbag2 bag directory: one MCAP file in rosbag2's layout and its ``metadata.yaml``.

    Parameters
    ----------
    directory : path-like
        The bag directory (created; a bag already there is replaced).
    topics : list of (topic, type)
        Channels, e.g. ``("/qsdc/plant/state", "qsdc_msgs/msg/PlantState")``.
    qos_yaml : str
        ``offered_qos_profiles`` of every topic, in rosbag2's YAML form (:func:`qsdc_ros.ros.transport.qos.qos_yaml`).
    metadata : dict of str to str, optional
        The MCAP ``qsdc_run`` metadata record.
    resume : bool
        Add a file to the bag already in ``directory`` (its writer was killed and this one restarted in the
        same run) instead of replacing it; without a readable bag there, start one.
    held : Held, optional
        Told every message the bag holds, a life per file: those of the files before this one (a resumed bag)
        as they are read, then each one written (what a recorder's audit checks against its writers).
    """

    def __init__(self, directory, topics: list[tuple[str, str]], qos_yaml: str, metadata: dict | None = None,
                 resume: bool = False, held: Held | None = None):
        self.directory = Path(directory)
        self.held = held
        #: the files written before this one (a resumed bag), their message counts per topic and first time
        self.earlier: list[dict] = []  # their entries of the metadata's ``files``
        self.earlier_counts: dict[str, int] = {}
        self.first_ns: int | None = None
        self.earlier_last_ns: int | None = None
        if resume and (self.directory / METADATA).is_file():
            self._resume()
        else:
            _clear(self.directory)
        self.path = self.directory / file_name(self.directory, len(self.earlier))
        if held is not None:
            held.new_life()
        self.mcap = RosbagMcapWriter(self.path, topics, qos_yaml, metadata)
        self.types = dict(topics)
        self.qos = yaml.safe_load(qos_yaml)
        self.hashes = {t: type_hash(t) for t in set(self.types.values())}
        self.opened_ns = time.time_ns()
        self.last_ns: int | None = None
        self._own_first_ns: int | None = None
        self.audit: dict | None = None
        self.write_metadata()

    def _resume(self) -> None:
        """Take over the bag in our directory: finish a file its killed writer left open (up to its last intact
        chunk) and count what every file holds (a metadata written at a flush may count less: the MCAP writer
        also writes out a chunk that grew full between flushes)."""
        try:
            info = read_metadata(self.directory)
        except NotARecording:
            _clear(self.directory)
            return
        names = [n for n in (Path(f).name for f in info["relative_file_paths"]) if (self.directory / n).is_file()]
        for name in names:
            if self.held is not None:
                self.held.new_life()
            found = finish_killed(self.directory / name, None if self.held is None else self.held.message)
            if self.held is not None:
                self.held.end_life(found.finished is None)
            first, last = found.first_ns or 0, found.last_ns or 0
            self.earlier.append({"path": name, "starting_time": {"nanoseconds_since_epoch": first},
                                 "duration": {"nanoseconds": last - first}, "message_count": found.total})
            for topic, n in found.counts.items():
                self.earlier_counts[topic] = self.earlier_counts.get(topic, 0) + n
            if found.first_ns is not None:
                self.first_ns = first if self.first_ns is None else min(self.first_ns, first)
                self.earlier_last_ns = last if self.earlier_last_ns is None else max(self.earlier_last_ns, last)

    @property
    def counts(self) -> dict[str, int]:
        """Messages written per topic, into every file of the bag."""
        return {t: n + self.earlier_counts.get(t, 0) for t, n in self.mcap.counts.items()}

    @property
    def closed(self) -> bool:
        return self.mcap.closed

    def add(self, topic: str, data: bytes, log_time_ns: int) -> None:
        """Write one serialized message of ``topic`` received at ``log_time_ns`` (ns since the epoch)."""
        self.mcap.add(topic, data, log_time_ns)
        if self.held is not None:
            self.held.message(topic, data, log_time_ns)
        if self._own_first_ns is None:
            self._own_first_ns = log_time_ns
        if self.first_ns is None or log_time_ns < self.first_ns:
            self.first_ns = log_time_ns
        if self.last_ns is None or log_time_ns > self.last_ns:
            self.last_ns = log_time_ns

    def flush(self) -> None:
        """Write out the MCAP chunk in progress, then metadata that counts it."""
        if not self.closed:
            self.mcap.flush()
            self.write_metadata()

    def close(self, audit: dict | None = None) -> None:
        """Finish the MCAP file and write the final metadata; ``audit`` (str -> str) goes into the MCAP's
        ``qsdc_audit`` record and the metadata's ``custom_data``."""
        if not self.closed:
            self.audit = audit
            self.mcap.close(audit)
            self.write_metadata()

    def information(self) -> dict:
        """``rosbag2_bagfile_information`` as rosbag2 (Jazzy) writes it into ``metadata.yaml``."""
        total = sum(self.counts.values())
        start = self.first_ns if self.first_ns is not None else self.opened_ns
        last = self.last_ns if self.last_ns is not None else self.earlier_last_ns
        duration = (last - self.first_ns) if self.first_ns is not None and last is not None else 0
        own = sum(self.mcap.counts.values())
        own_start = self._own_first_ns if self._own_first_ns is not None else self.opened_ns
        own_duration = (self.last_ns - own_start) if self.last_ns is not None else 0
        topics = [{"topic_metadata": {"name": topic, "type": type_name, "serialization_format": "cdr",
                                      "offered_qos_profiles": self.qos,
                                      "type_description_hash": self.hashes[type_name]},
                   "message_count": self.counts[topic]} for topic, type_name in self.types.items()]
        return {"version": VERSION, "storage_identifier": STORAGE,
                "duration": {"nanoseconds": duration}, "starting_time": {"nanoseconds_since_epoch": start},
                "message_count": total, "topics_with_message_count": topics,
                "compression_format": "", "compression_mode": "",
                "relative_file_paths": [f["path"] for f in self.earlier] + [self.path.name],
                "files": [*self.earlier, {"path": self.path.name,
                                          "starting_time": {"nanoseconds_since_epoch": own_start},
                                          "duration": {"nanoseconds": own_duration}, "message_count": own}],
                "custom_data": dict(self.audit) if self.audit else None, "ros_distro": ROS_DISTRO}

    def write_metadata(self) -> None:
        """(Re)write ``metadata.yaml``; atomically, so a reader never sees half a file."""
        text = yaml.dump({"rosbag2_bagfile_information": self.information()}, Dumper=_PlainDumper, sort_keys=False)
        tmp = self.directory / f".{METADATA}.tmp"
        tmp.write_text(text)
        os.replace(tmp, self.directory / METADATA)


def read_metadata(directory) -> dict:
    """``rosbag2_bagfile_information`` of bag ``directory``; NotARecording when its metadata.yaml is not one."""
    path = Path(directory) / METADATA
    try:
        data = load_yaml(path, "bag metadata file")
    except ScenarioError as exc:
        raise NotARecording(str(exc)) from None
    info = data.get("rosbag2_bagfile_information") if isinstance(data, dict) else None
    files = info.get("relative_file_paths") if isinstance(info, dict) else None
    if not isinstance(files, list) or not all(isinstance(f, str) and f for f in files):
        raise NotARecording(one_line(f"{path} is not rosbag2 bag metadata (no rosbag2_bagfile_information with a "
                                     f"list of relative_file_paths)"))
    assert isinstance(info, dict)  # files came out of it
    return info


def bag_contents(path) -> tuple[list[Path], list[str], int | None]:
    """What a recording holds: its MCAP files that exist, notes on those its metadata lists that do not, and the
    number of messages its metadata counts (None when it has no metadata, or no count).

    Parameters
    ----------
    path : path-like
        A bag directory or an MCAP file.

    Raises
    ------
    NoRecording
        Nothing at ``path`` (a FileNotFoundError too).
    NotARecording
        A directory with neither ``metadata.yaml`` nor an ``.mcap`` file, metadata that is not rosbag2's, or
        metadata none of whose files exists.
    """
    path = Path(path)
    if path.is_file():
        return [path], [], None
    if not path.exists():
        raise NoRecording(one_line(f"no recording at {path} (give a bag directory or an .mcap file)"))
    if (path / METADATA).is_file():
        info = read_metadata(path)
        listed = [path / Path(p).name for p in info["relative_file_paths"]]
        files = [f for f in listed if f.is_file()]
        notes = [one_line(f"{path}/{METADATA} lists {f.name}, which is {'not a file' if f.exists() else 'missing'}")
                 for f in listed if f not in files]
        if not files:
            raise NotARecording(notes[0] if notes else one_line(f"{path}/{METADATA} lists no file"))
        count = info.get("message_count")
        return files, notes, count if isinstance(count, int) and not isinstance(count, bool) else None
    files = sorted(path.glob("*.mcap"), key=lambda f: (len(f.name), f.name))  # no metadata: a writer killed early
    if not files:
        raise NotARecording(one_line(f"{path} is a directory but not a recording (no {METADATA}, no .mcap file)"))
    return files, [], None


def bag_files(path) -> list[Path]:
    """The MCAP files of a recording that exist: ``path`` itself (a file), or those of bag directory ``path``
    (see :func:`bag_contents`)."""
    return bag_contents(path)[0]


def bag_root(path) -> Path:
    """The recording a path names: the bag directory for a directory or an MCAP file inside one, else the file."""
    path = Path(path)
    if path.is_file() and (path.parent / METADATA).is_file():
        return path.parent
    return path


def sibling(path, name: str) -> Path:
    """The recording ``name`` written by the same run as recording ``path`` (``run`` beside ``eve``): the bag
    directory ``name`` beside it, or ``name.mcap`` in the older layout."""
    folder = bag_root(path).parent
    bag = folder / name
    return bag if bag.exists() or not (folder / f"{name}.mcap").exists() else folder / f"{name}.mcap"
