"""What a recording lacks, said in steps: the steps of a topic it does not hold, and the recorder's down times.

A recorder killed and restarted in its run leaves a bag of several files
(:mod:`~qsdc_ros.ros.recording.bag_dir`); :attr:`Recording.gaps
<qsdc_ros.ros.recording.mcap_reader.Recording.gaps>` gives the times between
them. ``qsdc plot`` and ``qsdc attack`` say, with these, which steps of which
topics are missing and when their recorder was down.
"""

from __future__ import annotations

from ..recording.mcap_reader import clock


def missing_ranges(steps, last: int | None = None) -> list[tuple[int, int]]:
    """The runs of steps not in ``steps`` from 0 (or the first held) to ``last`` (default the last held).

    Parameters
    ----------
    steps : iterable of int
        The steps a recording holds of one topic.
    last : int, optional
        The last step the run had (e.g. from its plant's trajectories).

    Returns
    -------
    list of (int, int)
        Inclusive (first, last) of each run of missing steps, in order.
    """
    held = sorted(set(int(s) for s in steps))
    if not held:
        return [] if last is None else [(0, last)]
    out, previous = [], held[0] - 1
    for step in held:
        if step > previous + 1:
            out.append((previous + 1, step - 1))
        previous = step
    if last is not None and last > held[-1]:
        out.append((held[-1] + 1, last))
    return out


def steps_text(ranges: list[tuple[int, int]]) -> str:
    """``12-40, 77`` for [(12, 40), (77, 77)]."""
    return ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in ranges)


def gap_lines(recording, steps_by_topic: dict[str, dict[int, int]], what: str) -> list[str]:
    """One line per down time of ``recording``'s recorder (its :attr:`gaps`) naming the steps lost then, and one
    per other run of missing steps.

    Parameters
    ----------
    recording : Recording
    steps_by_topic : dict
        Topic -> {step: log time (ns since the epoch)} of the messages the recording holds of it: the steps of
        a down time are those missing between the messages logged at its two ends.
    what : str
        What the topics are, for the lines (``plant state``, ``channel links``).
    """
    lines: list[str] = []
    explained: dict[str, set[tuple[int, int]]] = {t: set() for t in steps_by_topic}
    for end, start in recording.gaps:
        lost: dict[tuple[int, int], list[str]] = {}
        for topic, ranges in ((t, missing_ranges(s)) for t, s in steps_by_topic.items()):
            times = steps_by_topic[topic]
            for a, b in ranges:
                before, after = times.get(a - 1), times.get(b + 1)
                if before is not None and after is not None and before <= end and after >= start:
                    lost.setdefault((a, b), []).append(topic)
                    explained[topic].add((a, b))
        if lost:  # each topic's writers meet the restarted recorder at their own time: its run ends there
            a, b = min(a for a, _ in lost), max(b for _, b in lost)
            n = sum(len(names) for names in lost.values())
            each = "" if len(lost) == 1 else f" (each lacks one run of them: {steps_text(sorted(lost))})"
            lines.append(f"{recording.path.name}: steps {a}-{b} of {n} {what} topic{'s' if n > 1 else ''} not "
                         f"recorded{each}: its recorder was down from {clock(end)} to {clock(start)} "
                         f"({(start - end) / 1e9:.3f} s)")
    for topic, steps in steps_by_topic.items():
        other = [r for r in missing_ranges(steps) if r not in explained[topic]]
        if other:
            lines.append(f"{recording.path.name}: {topic} lacks steps {steps_text(other)}")
    return lines
