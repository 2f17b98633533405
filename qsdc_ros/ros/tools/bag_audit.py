"""What each recording of a run lacks of what its writers published, counted from the bags read back.

The recorders write their own audit into their bags (``qsdc_audit``); this counts again from the files as they
are: the steps every file of a bag holds of each topic with steps, against the steps the writers' final statuses
in the run recorder's ``/diagnostics`` list (:mod:`~qsdc_ros.ros.recording.audit`, the same rules). ``qsdc
health``, ``qsdc plot`` and ``qsdc bench ros`` say what it finds.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from ...plan import load_plan
from ...plan import topics as names
from ..recording.audit import STEP_KINDS, Audit, Reports, audit, step_readers, step_topics
from ..recording.bag_dir import bag_root, sibling
from ..recording.errors import IncompleteRecording
from ..recording.mcap_reader import Recording


def take_statuses(reports: Reports, msg) -> None:
    """The statuses of one decoded ``DiagnosticArray`` into ``reports``."""
    for status in msg.status:
        reports.take(status.name, {kv.key: kv.value for kv in status.values})


def reports_of(recording: Recording) -> Reports:
    """What the writers said on the /diagnostics a recording holds."""
    reports = Reports()
    for _topic, msg in recording.decoded([names.DIAGNOSTICS]):
        take_statuses(reports, msg)
    return reports


def audit_recording(recording: Recording, reports: Reports, plan=None) -> Audit:
    """What ``recording`` lacks of what ``reports`` say its topics' writers published: its topics with steps and
    their writers from ``plan`` (a RunPlan; without one, from the topics' names: :func:`~.audit.step_topics`), the
    steps of each file of it as it holds them, a clock's by the ``dt`` of its ``qsdc_run`` record."""
    recorded = recording.topics()
    if plan is not None:
        found = {t: (plan.topics[t].kind, plan.topics[t].writers) for t in recorded if t in plan.topics}
    else:
        found = step_topics(recorded)
    try:
        dt = float(recording.metadata["dt"])
    except (KeyError, ValueError):  # no qsdc_run record: a clock's steps are not known
        dt, found = None, {t: v for t, v in found.items() if v[0] != "clock"}
    kinds = {t: kind for t, (kind, _w) in found.items() if kind in STEP_KINDS}
    return audit(recording.held(step_readers(kinds, dt or 1.0)), reports, {t: found[t][1] for t in kinds})


def run_recordings(path) -> tuple[list[Path], object]:
    """The recordings of the run at ``path`` (a run folder, a bag directory or an MCAP file of it), the run
    recorder's first, and its plan (None without ``plan.yaml`` beside them)."""
    path = Path(path)
    bag = path.is_file() or (path / "metadata.yaml").is_file() or any(path.glob("*.mcap"))
    folder = bag_root(path).parent if bag else path
    if (folder / "plan.yaml").is_file():
        plan = load_plan(folder / "plan.yaml")
        found = [folder / n.file for role in ("recorder", "eavesdropper") for n in plan.by_role(role)
                 if n.file is not None]
        return [b for b in found if b.exists()], plan
    given = [bag_root(path)] if bag else []
    others = [sibling(folder / "run", name) for name in ("run", "eve")]
    return given + [b for b in others if b.exists() and b not in given], None


def audit_run(path, reports: Reports | None = None, read: Recording | None = None) -> list[tuple[Path, Audit]]:
    """(recording, :class:`~.audit.Audit`) for each recording of the run at ``path`` (:func:`run_recordings`),
    against the writers' final statuses on the /diagnostics of the run recorder's bag (``reports``, if read
    already; ``read``: the recording at ``path``, if read already)."""
    bags, plan = run_recordings(path)
    recordings = []
    for bag in bags:
        if read is not None and bag.resolve() == bag_root(read.path).resolve():
            recordings.append(read)
            continue
        with warnings.catch_warnings():  # what it lacks is what the audit says
            warnings.simplefilter("ignore", IncompleteRecording)
            recordings.append(Recording(bag))
    if reports is None:
        reports = next((reports_of(r) for r in recordings if names.DIAGNOSTICS in r.topics()), Reports())
    return [(bag, audit_recording(r, reports, plan)) for bag, r in zip(bags, recordings, strict=True)]


def audit_lines(audits: list[tuple[Path, Audit]], most: int = 8) -> list[str]:
    """Per recording its summary line (:meth:`~.audit.Audit.summary`), then a line per topic that lacks
    messages."""
    out = []
    for bag, result in audits:
        out.append(f"{bag.name}: {result.summary()}")
        out += [f"  {line}" for line in result.lines(most)]
    return out
