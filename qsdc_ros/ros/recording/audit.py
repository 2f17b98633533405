"""What a recording lacks of what its writers published, step by step, and why: one definition for every check.

Every lockstep message carries its step: a channel packet (its source DER and step), a command and a measurement
(the DER and step), a plant state (the step); ``/clock`` its time, step x dt. Each writer lists, in its final
``/diagnostics`` status, the steps it published on each of its topics (the value :func:`steps_key`, a range
list such as ``0-199,250-399``: :class:`StepRanges`). A recording holds steps of each topic in each life of its
recorder: a file of its bag (a recorder killed and restarted leaves one file per life). A step a writer
published that the recording does not hold is missing, for one of these reasons (:data:`REASONS`):

* ``reader down``: published while the recorder had no life (between two files, or after a killed last file);
* ``reader matched late``: published after a life of the recorder began (its first message) but before its
  first message of the topic in that life: DDS owes a restarted volatile reader nothing of what a writer
  published before it matched the writer, and it meets each writer at its own time;
* ``dropped``: published while the recorder listened to the topic, yet absent: a real loss. It listens to a
  topic in a life from its first message of it (in its first life from the start: readiness matched it before
  step 0) through the last step it holds of it in that life (a reliable reader gets a writer's samples in
  order: a later one was still on its way when it died); in its last life, closed cleanly, to the end (it
  records until its writers have gone).

A writer whose life (a run of its node, the ``life`` status value) sent no final status (a killed process) makes
its topics ``unverified``: what that life published is not known, and not checked. When a missing step was
published is the earliest time the recording logged that step on any topic, at most any later step's (a step it
holds on no topic is placed between its neighbours: :meth:`Held.step_times`).

No ROS here. The recorders use it as they record (their bag's ``qsdc_audit`` record), ``qsdc health``, ``qsdc
plot`` and ``qsdc bench ros`` on the bags read back, and the chaos harness's packet invariant.
"""

from __future__ import annotations

import bisect
import contextlib
import json
import math
import re
from array import array
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ...plan import topics as catalogue
from ..transport.wire import WireError, clock_seconds, step_of

#: the reasons a published step is missing from a recording (see the module's text), in the order they are told
DOWN, LATE, DROPPED = "reader down", "reader matched late", "dropped"
REASONS = (DOWN, LATE, DROPPED)
#: the kinds of topics whose messages carry their step (:mod:`qsdc_ros.plan.topics`)
STEP_KINDS = ("link", "measurement", "command", "state", "clock")
#: how far beyond the latest step timed so far a step is still timed (a forged step of 2**63 allocates nothing)
MAX_STEP_LEAD = 1 << 20
_PREFIX = "published_steps:"


def steps_key(topic: str) -> str:
    """The status value in which a writer lists the steps it published on ``topic`` (its final status)."""
    return _PREFIX + topic


def _start(r: list[int]) -> int:
    return r[0]


def _many(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def _natural(name: str) -> list:
    """A sort key that puts ``/qsdc/der2/command`` before ``/qsdc/der10/command``."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


class StepRanges:
    """A set of steps as ordered, disjoint, inclusive ranges: ``0-199,250-399``.

    Adding the step after the last one is O(1) (a writer adds each step as it publishes it); any other order is
    kept right too, at O(log n) plus an insertion.

    Parameters
    ----------
    ranges : iterable of (int, int), optional
        Inclusive ranges, in any order; overlapping or adjacent ones are merged.
    """

    __slots__ = ("ranges",)

    def __init__(self, ranges: Iterable = ()):
        merged: list[list[int]] = []
        for a, b in sorted((int(a), int(b)) for a, b in ranges):
            if b < a:
                raise ValueError(f"a range of steps from {a} to {b}")
            if merged and a <= merged[-1][1] + 1:
                merged[-1][1] = max(merged[-1][1], b)
            else:
                merged.append([a, b])
        self.ranges = merged

    @classmethod
    def of(cls, steps: Iterable[int]) -> StepRanges:
        """The ranges of the steps in ``steps`` (any order, repeats allowed)."""
        out = cls()
        for k in sorted(set(int(s) for s in steps)):
            out.add(k)
        return out

    @classmethod
    def parse(cls, text: str) -> StepRanges:
        """The ranges :meth:`text` wrote (``""`` is none); ValueError for anything else."""
        pairs = []
        for part in filter(None, (p.strip() for p in str(text).split(","))):
            a, sep, b = part.partition("-")
            if not a.isdigit() or (sep and not b.isdigit()):
                raise ValueError(f"not a range of steps: {part!r}")
            pairs.append((int(a), int(b) if sep else int(a)))
        return cls(pairs)

    def add(self, step: int) -> None:
        """Add one step."""
        ranges = self.ranges
        if ranges:
            last = ranges[-1]
            if step == last[1] + 1:
                last[1] = step
                return
            if step > last[1]:
                ranges.append([step, step])
                return
            self._insert(step)
        else:
            ranges.append([step, step])

    def _insert(self, step: int) -> None:
        ranges = self.ranges
        i = bisect.bisect_right(ranges, step, key=_start)
        left = ranges[i - 1] if i else None
        if left is not None and left[1] >= step:
            return
        joins_right = i < len(ranges) and ranges[i][0] == step + 1
        if left is not None and left[1] == step - 1 and joins_right:
            left[1] = ranges[i][1]
            del ranges[i]
        elif left is not None and left[1] == step - 1:
            left[1] = step
        elif joins_right:
            ranges[i][0] = step
        else:
            ranges.insert(i, [step, step])

    def union(self, other: StepRanges) -> StepRanges:
        return StepRanges(self.ranges + other.ranges)

    def difference(self, other: StepRanges) -> StepRanges:
        """The steps of this set that ``other`` lacks."""
        out, theirs, j = [], other.ranges, 0
        for a, b in self.ranges:
            while j < len(theirs) and theirs[j][1] < a:
                j += 1
            start, k = a, j
            while k < len(theirs) and theirs[k][0] <= b and start <= b:
                if theirs[k][0] > start:
                    out.append((start, theirs[k][0] - 1))
                start = max(start, theirs[k][1] + 1)
                k += 1
            if start <= b:
                out.append((start, b))
        return StepRanges(out)

    def __len__(self) -> int:
        return sum(b - a + 1 for a, b in self.ranges)

    def __bool__(self) -> bool:
        return bool(self.ranges)

    def __contains__(self, step: int) -> bool:
        i = bisect.bisect_right(self.ranges, step, key=_start)
        return bool(i) and self.ranges[i - 1][1] >= step

    def __eq__(self, other) -> bool:
        return isinstance(other, StepRanges) and self.ranges == other.ranges

    def __repr__(self) -> str:
        return f"StepRanges({self.text()!r})"

    @property
    def last(self) -> int | None:
        return self.ranges[-1][1] if self.ranges else None

    def steps(self) -> np.ndarray:
        """Every step, ascending (int64)."""
        if not self.ranges:
            return np.zeros(0, np.int64)
        return np.concatenate([np.arange(a, b + 1, dtype=np.int64) for a, b in self.ranges])

    def text(self, sep: str = ",", most: int | None = None) -> str:
        """``0-199,250-399`` (``sep`` between ranges); with ``most``, that many ranges and ``... (+N more)``."""
        shown = self.ranges if most is None else self.ranges[:most]
        out = sep.join(f"{a}-{b}" if b > a else f"{a}" for a, b in shown)
        more = len(self.ranges) - len(shown)
        return out + (f"{sep}... (+{more} more)" if more else "")


# --- what a recording holds ------------------------------------------------------------------------------
@dataclass
class TopicLife:
    """One topic in one life of a recorder: the steps it holds and when (ns since the epoch) it logged the first."""

    steps: StepRanges
    first_ns: int


@dataclass
class Life:
    """One life of a recorder (one file of its bag): its topics with steps, the log times (ns since the epoch) of
    its first and last message of any topic (None without), and whether it ended cleanly (closed, not killed)."""

    topics: dict[str, TopicLife] = field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int | None = None
    closed: bool = False


class Held:
    """What a recording holds of its topics with steps, life by life, and when it first logged each step.

    Fed message by message (:meth:`message`, in each life in log order) as a recorder writes them or as a bag is
    read back; a new life (:meth:`new_life`) per file. Memory: a few ranges per topic and life, and one log time
    per step (8 bytes).

    Parameters
    ----------
    readers : dict
        Topic -> function of a message's CDR bytes giving its step (:func:`step_readers`); other topics count
        for the lives' times only.
    also : callable, optional
        ``also(topic, data)`` is called with every message (a recorder reads the writers' statuses from it).
    """

    def __init__(self, readers: dict[str, Callable[[bytes], int]], also: Callable[[str, bytes], None] | None = None):
        self.readers, self.also = readers, also
        self.lives: list[Life] = []
        self._first_ns = array("q")  # step -> the earliest log time of it (ns), 0 where none yet

    def new_life(self) -> None:
        self.lives.append(Life())

    def end_life(self, closed: bool) -> None:
        if self.lives:
            self.lives[-1].closed = closed

    def message(self, topic: str, data: bytes, log_ns: int) -> None:
        """One message of ``topic`` logged at ``log_ns`` (ns since the epoch) in the current life."""
        if self.also is not None:
            self.also(topic, data)
        read = self.readers.get(topic)
        step = None
        if read is not None:
            with contextlib.suppress(WireError, ValueError, OverflowError):  # not a message of its type: it proves
                step = read(data)  # nothing
        self.add(topic, step, log_ns)

    def add(self, topic: str, step: int | None, log_ns: int, life: Life | None = None) -> None:
        """Count a message of ``topic`` at ``step`` (None: a message without one) logged at ``log_ns``, in ``life``
        (default the current one)."""
        if life is None:
            if not self.lives:
                self.new_life()
            life = self.lives[-1]
        if life.start_ns is None or log_ns < life.start_ns:
            life.start_ns = log_ns
        if life.end_ns is None or log_ns > life.end_ns:
            life.end_ns = log_ns
        if step is None:
            return
        one = life.topics.get(topic)
        if one is None:
            one = life.topics[topic] = TopicLife(StepRanges(), log_ns)
        elif log_ns < one.first_ns:
            one.first_ns = log_ns
        one.steps.add(step)
        times = self._first_ns
        if step >= len(times):
            if step >= len(times) + MAX_STEP_LEAD:
                return
            times.frombytes(bytes(8 * ((step // 4096 + 1) * 4096 - len(times))))  # 32 kB at a time
        if not times[step] or log_ns < times[step]:
            times[step] = log_ns

    def held(self, topic: str) -> StepRanges:
        """Every step of ``topic`` the recording holds, over all lives."""
        out = StepRanges()
        for life in self.lives:
            if topic in life.topics:
                out = out.union(life.topics[topic].steps)
        return out

    def step_times(self) -> tuple[np.ndarray, np.ndarray]:
        """(steps, when each happened: ns since the epoch), ascending: the earliest log time of each step the
        recording holds on any topic, at most any later step's (step k is published before step k + 1 begins;
        a restarted recorder is handed a writer's unacknowledged samples late, all at once)."""
        times = np.frombuffer(self._first_ns, dtype=np.int64).copy()
        steps = np.flatnonzero(times)
        return steps, np.minimum.accumulate(times[steps][::-1].astype(float))[::-1]

    @classmethod
    def from_times(cls, by_topic: dict[str, dict[int, int]], gaps=()) -> Held:
        """What a recording holds, from topic -> {step: log time (ns)} and its recorder's down times ``gaps``
        (:attr:`~.mcap_reader.Recording.gaps`: the last log time of one file, the first of the next): a message
        belongs to the life its log time falls in. The last life counts as closed cleanly."""
        held = cls({})
        starts = [start for _end, start in gaps]
        held.lives = [Life() for _ in range(len(starts) + 1)]
        for index, (end, start) in enumerate(gaps):
            held.lives[index].end_ns, held.lives[index + 1].start_ns = end, start
        for topic, steps in by_topic.items():
            for k, t in sorted(steps.items(), key=lambda item: item[1]):
                held.add(topic, k, t, held.lives[bisect.bisect_right(starts, t)])
        held.end_life(True)
        return held


def windows(held: Held, topic: str) -> list[tuple[float, float, float]]:
    """When the recorder listened to ``topic``: per life, (since: a log time, exclusive; through: a step,
    inclusive; through: a log time, inclusive), ns since the epoch, ``inf`` where open (see the module's text).

    A life that holds the topic listens from its first message of it (the first life from the start) through the
    last step it holds of it (the last life, closed cleanly, to the end); a first life without the topic listens
    from the start through its last message of any topic."""
    out = []
    last = len(held.lives) - 1
    for index, life in enumerate(held.lives):
        to_the_end = index == last and life.closed
        one = life.topics.get(topic)
        if one is not None:
            last_step = one.steps.last
            assert last_step is not None  # a topic is in a life once a step of it was logged
            out.append((-math.inf if index == 0 else float(one.first_ns),
                        math.inf if to_the_end else float(last_step), math.inf))
        elif index == 0 and life.end_ns is not None:
            out.append((-math.inf, math.inf, math.inf if to_the_end else float(life.end_ns)))
    return out


def _alive(held: Held, topic: str) -> list[tuple[float, float]]:
    """Per life: (its first log time, its first log time of ``topic``, or its last of any if it has none)."""
    out = []
    for life in held.lives:
        if life.start_ns is not None:
            one = life.topics.get(topic)
            last_ns = one.first_ns if one is not None else life.end_ns
            assert last_ns is not None  # a life that started has logged (start_ns is its first log time)
            out.append((float(life.start_ns), float(last_ns)))
    return out


def _first(a: int, b: int, test) -> int:
    """The least k in [a, b] with ``test(k)`` (false then true as k grows), b + 1 if none."""
    lo, hi = a, b + 1
    while lo < hi:
        mid = (lo + hi) // 2
        if test(mid):
            hi = mid
        else:
            lo = mid + 1
    return lo


def classify(missing: StepRanges, held: Held, topic: str, when=None) -> dict[str, StepRanges]:
    """Why each step of ``missing`` (published on ``topic``, not held) is missing: reason -> steps.

    Parameters
    ----------
    missing : StepRanges
    held : Held
        The recording.
    topic : str
    when : (numpy.ndarray, numpy.ndarray), optional
        (steps, times in ns) of when steps happened, ascending in both (default :meth:`Held.step_times`); a
        missing step is placed by :func:`numpy.interp` on them.

    Returns
    -------
    dict
        Of the reasons in :data:`REASONS` that have steps, in that order.
    """
    if not missing:
        return {}
    keys, times = held.step_times() if when is None else when
    if len(keys):
        def at(k: int) -> float:  # non-decreasing in k
            return float(np.interp(k, keys, times))
    else:
        def at(k: int) -> float:
            return -math.inf
    spans = windows(held, topic)
    alive = _alive(held, topic)
    def after(a: int, b: int, t: float) -> int:
        """The first step of [a, b] that happened after ``t`` (b + 1 if none): a, from the start (-inf)."""
        return a if t == -math.inf else _first(a, b, lambda k: at(k) > t)

    def from_(a: int, b: int, t: float) -> int:
        """The first step of [a, b] that happened at ``t`` or after (b + 1 if none)."""
        return _first(a, b, lambda k: at(k) >= t)

    listened, late = [], []
    for a, b in missing.ranges:
        for since, through, through_ns in spans:
            hi = b if through == math.inf else min(b, int(through))
            if through_ns != math.inf:
                hi = min(hi, after(a, b, through_ns) - 1)
            lo = after(a, b, since)
            if lo <= hi:
                listened.append((lo, hi))
        for start, first in alive:  # the step its first message was of, on another topic, came in that life
            lo, hi = from_(a, b, start), after(a, b, first) - 1
            if lo <= hi:
                late.append((lo, hi))
    dropped = StepRanges(listened)
    late_steps = StepRanges(late).difference(dropped)
    down = missing.difference(dropped).difference(late_steps)
    found = {DOWN: down, LATE: late_steps, DROPPED: dropped}
    return {reason: found[reason] for reason in REASONS if found[reason]}


# --- what the writers said -------------------------------------------------------------------------------
class Reports:
    """What the writers said on /diagnostics: per node and life (its ``life`` status value), the values of its final
    status, or None while it sent only others."""

    def __init__(self):
        self.nodes: dict[str, dict[str, dict | None]] = {}

    def take(self, name: str, values: dict[str, str]) -> None:
        """One status of node ``name`` (its values, as text)."""
        lives = self.nodes.setdefault(name, {})
        life = values.get("life", "")
        if lives.get(life) is None:
            lives[life] = dict(values) if values.get("final") == "true" else None

    def published(self, topic: str, writers: Iterable[str]) -> tuple[StepRanges, list[str], bool]:
        """What ``writers`` said they published on ``topic``.

        Returns
        -------
        steps : StepRanges
            The steps their final statuses list, together.
        unverified : list of str
            The writers with a life that sent no final status listing its steps on the topic (a killed process),
            or that never reported at all: what they published is not known.
        checked : bool
            Some writer's final status listed its steps.
        """
        steps, unverified, checked = StepRanges(), [], False
        key = steps_key(topic)
        for writer in writers:
            lives = self.nodes.get(writer, {})
            told = True
            for values in lives.values():
                try:
                    if values is None:  # a life without a final status
                        raise KeyError(key)
                    steps = steps.union(StepRanges.parse(values[key]))
                    checked = True
                except (TypeError, KeyError, ValueError):  # no final status, none of this topic, or unreadable
                    told = False
            if not lives or not told:
                unverified.append(writer)
        return steps, unverified, checked


# --- the audit ------------------------------------------------------------------------------------------
@dataclass
class TopicAudit:
    """One topic: the steps its writers' final statuses list (``published``, a count), those the recording lacks
    by reason (``missing``), the writers whose lives it could not check (``unverified``) and whether any writer's
    steps were checked (``checked``)."""

    published: int = 0
    missing: dict[str, StepRanges] = field(default_factory=dict)
    unverified: tuple[str, ...] = ()
    checked: bool = True

    @property
    def lost(self) -> int:
        return sum(len(r) for r in self.missing.values())


@dataclass
class Audit:
    """What one recording lacks of what its writers published, per topic (:class:`TopicAudit`)."""

    topics: dict[str, TopicAudit] = field(default_factory=dict)

    @property
    def published(self) -> int:
        return sum(t.published for t in self.topics.values())

    @property
    def lost(self) -> int:
        return sum(t.lost for t in self.topics.values())

    def count(self, reason: str) -> int:
        """Missing messages of ``reason``."""
        return sum(len(t.missing.get(reason, ())) for t in self.topics.values())

    def missing(self) -> dict[str, int]:
        """Topic -> messages its writers published that the recording lacks (topics that lack some)."""
        return {name: t.lost for name, t in sorted(self.topics.items()) if t.lost}

    def unverified(self) -> list[str]:
        """The topics with a writer whose life could not be checked (:meth:`Reports.published`)."""
        return sorted(name for name, t in self.topics.items() if t.unverified)

    def record(self) -> dict[str, str]:
        """The bag's ``qsdc_audit`` record (str -> str, JSON): ``missing`` (topic -> messages), ``unverified``
        (topics), ``missing_steps`` (topic -> reason -> steps, as :meth:`StepRanges.text`), ``unverified_writers``
        (topic -> writers) and ``published`` (``messages``, ``topics``: what was checked)."""
        return {"missing": json.dumps(self.missing(), sort_keys=True), "unverified": json.dumps(self.unverified()),
                "missing_steps": json.dumps({name: {r: s.text() for r, s in t.missing.items()}
                                             for name, t in sorted(self.topics.items()) if t.missing}),
                "unverified_writers": json.dumps({name: list(t.unverified) for name, t in sorted(self.topics.items())
                                                  if t.unverified}),
                "published": json.dumps({"messages": self.published,
                                         "topics": sum(1 for t in self.topics.values() if t.checked)})}

    def summary(self) -> str:
        """One line: ``every published message recorded (N on M topics)``, or how many are missing and why, and
        the topics it could not check."""
        n, m = self.published, _many(sum(1 for t in self.topics.values() if t.checked), "topic")
        writers = sorted({w for t in self.topics.values() for w in t.unverified})
        unknown = (f"no final status listing the steps of {', '.join(writers[:8])}{' ...' if len(writers) > 8 else ''}"
                   f" (a killed process, or a recording from before writers listed them)")
        if writers and not any(t.checked for t in self.topics.values()):
            return f"not checked ({_many(len(self.topics), 'topic')}): {unknown}"
        if not self.lost:
            line = f"every published message recorded ({n} on {m})"
        else:
            short = sum(1 for t in self.topics.values() if t.lost)
            line = (f"{self.lost} of {n} published messages not recorded, on {short} of {m} ("
                    + ", ".join(f"{self.count(r)} {r}" for r in REASONS if self.count(r)) + ")")
        if writers:
            line += f"; {_many(len(self.unverified()), 'topic')} not checked in full: {unknown}"
        return line

    def lines(self, most: int = 8, groups: int = 20) -> list[str]:
        """One line per group of topics that lack the same steps for the same reasons (one topic, or all links
        after a recorder's down time): the topics, how many each lacks, which steps (at most ``most`` ranges per
        reason) and why; at most ``groups`` lines, then one line counting the rest."""
        grouped: dict[tuple, list[str]] = {}
        for name, t in sorted(self.topics.items(), key=lambda item: _natural(item[0])):
            if t.lost:
                key = tuple((reason, steps.text(", ", most)) for reason, steps in t.missing.items())
                grouped.setdefault((t.lost, key), []).append(name)
        out = []
        for (lost, key), names in list(grouped.items())[:groups]:
            what = names[0] if len(names) == 1 else (f"{len(names)} topics ({', '.join(names[:3])}"
                                                     + (f" and {len(names) - 3} more" if len(names) > 3 else "")
                                                     + ")")
            out.append(f"{what}: {lost} missing{' each' if len(names) > 1 else ''}: "
                       + "; ".join(f"steps {steps} ({reason})" for reason, steps in key))
        rest = list(grouped.values())[groups:]
        if rest:
            out.append(f"... and {_many(sum(len(n) for n in rest), 'more topic')} lacking messages")
        return out


def audit(held: Held, reports: Reports, writers: Mapping[str, Iterable[str]], when=None) -> Audit:
    """What the recording ``held`` lacks of what ``reports`` say the writers of each of its topics published.

    Parameters
    ----------
    held : Held
    reports : Reports
    writers : dict
        Topic -> its writer nodes: the topics to check (those with steps).
    when : (numpy.ndarray, numpy.ndarray), optional
        When steps happened (:func:`classify`).
    """
    out = Audit()
    when = held.step_times() if when is None else when
    for topic, nodes in sorted(writers.items()):
        published, unverified, checked = reports.published(topic, nodes)
        missing = published.difference(held.held(topic))
        out.topics[topic] = TopicAudit(len(published), classify(missing, held, topic, when), tuple(unverified),
                                       checked)
    return out


# --- topics, from their names ----------------------------------------------------------------------------
def _pattern(entry) -> re.Pattern:
    return re.compile("^" + re.escape(entry.pattern).replace(r"\{i\}", r"(?P<i>\d+)").replace(r"\{j\}", r"(?P<j>\d+)")
                      + "$")


_STEP_ENTRIES = [(e, _pattern(e)) for e in catalogue.ENTRIES if e.kind in STEP_KINDS]
#: who writes each kind of topic with steps, when no plan says: the plant, the DER of the topic (a link's source)
_WRITER = {"plant": "plant", "der": "der{i}", "source": "der{i}", "eavesdropper": "eavesdropper"}


def step_topics(names: Iterable[str]) -> dict[str, tuple[str, tuple[str, ...]]]:
    """Topic -> (its kind, its writers) for each of ``names`` that carries steps, read from the names (the
    catalogue's patterns): what a recording's own topics say when no run plan is at hand (a forger that attacked
    a link is then not known as its writer)."""
    out = {}
    for name in names:
        for entry, pattern in _STEP_ENTRIES:
            found = pattern.match(name)
            if found:
                i = found.groupdict().get("i")
                out[name] = (entry.kind, tuple(_WRITER[w].format(i=i) for w in entry.writers if w in _WRITER))
                break
    return out


def step_readers(kinds: dict[str, str], dt: float) -> dict[str, Callable[[bytes], int]]:
    """Topic -> how to read the step of one of its messages, for the topics of ``kinds`` (topic -> kind) that carry
    steps; ``dt`` (s) turns a clock's time into its step."""
    def clock(data: bytes) -> int:
        return round(clock_seconds(data) / dt)

    return {t: clock if k == "clock" else step_of for t, k in kinds.items() if k in STEP_KINDS}
