"""``qsdc health``: what the nodes of a run said on ``/diagnostics``, summarised per node, and what each recording
lacks of what they published.

Reads the run recorder's bag (every node's statuses, once a second) and,
when the run's ``plan.yaml`` is beside it, the plan's node list, so a node
that never reported shows too. A node whose statuses stop well before the end
of the recording without a final one (a killed process) counts as STALE. Each
recording of the run is then checked, from its files, against the steps the
writers' final statuses list (:mod:`.bag_audit`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ...plan import load_plan
from ...plan import topics as names
from ...plan.build import FILES
from ..nodes.diagnostics import ERROR, LEVEL_NAMES, OK, PERIOD_S, STALE, WARN, level_of
from ..recording.audit import DROPPED, Audit, Reports
from ..recording.bag_dir import bag_root
from ..recording.mcap_reader import Recording
from .bag_audit import audit_lines, audit_run, take_statuses

#: a node silent for this many periods before the recording ends, without a final status, is STALE
STALE_PERIODS = 5


class NoDiagnostics(ValueError):
    """The recording holds no /diagnostics (an eavesdropper's bag, or a run from before they existed)."""


@dataclass
class NodeHealth:
    """One node's statuses over a run.

    Attributes
    ----------
    name, hardware_id : str
        The node's plan name and where it ran (``host/process``).
    statuses : int
        How many statuses it published.
    final_level : int
        The level of its last status (STALE if it fell silent, see :data:`STALE_PERIODS`).
    final_message : str
    worst_level : int
        The worst level it reported.
    problems : dict
        Level -> number of statuses at that level (WARN, ERROR).
    first_problem : tuple or None
        (seconds since the recording's first status, level, message) of its first WARN or ERROR.
    last_s : float
        When its last status was stamped (s since the first status of the recording).
    """

    name: str
    hardware_id: str
    statuses: int = 0
    final_level: int = OK
    final_message: str = ""
    worst_level: int = OK
    problems: dict = field(default_factory=dict)
    first_problem: tuple | None = None
    last_s: float = 0.0
    final: bool = False


def recording_of(path) -> tuple[Path, Path | None]:
    """(the run recorder's bag, the run's plan.yaml or None) for a run folder, a bag directory or an MCAP file."""
    path = Path(path)
    if path.is_dir() and (path / "plan.yaml").is_file():
        plan = load_plan(path / "plan.yaml")
        recorders = [n.file for n in plan.by_role("recorder")]
        if not recorders:
            raise NoDiagnostics(f"the run in {path} had no recorder (--no-recorder): nothing recorded /diagnostics")
        return path / recorders[0], path / "plan.yaml"
    if path.is_dir() and not (path / "metadata.yaml").is_file() and (path / FILES["recorder"]).is_dir():
        path = path / FILES["recorder"]  # a run folder without its plan (copied by hand, say)
    plan_path = bag_root(path).parent / "plan.yaml"
    return path, plan_path if plan_path.is_file() else None


def run_summary(path) -> dict | None:
    """The ``summary.json`` of the run whose recording ``path`` is (a run folder, its recorder's bag or MCAP file):
    the one in the run's folder, beside its plan or its recordings; None when there is none (a bag copied alone,
    a run stopped before the plant wrote it) or it cannot be read."""
    bag, plan = recording_of(path)
    folder = plan.parent if plan is not None else bag_root(bag).parent
    try:
        return json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None


def read_health(path) -> tuple[dict[str, NodeHealth], list[str]]:
    """Every node's :class:`NodeHealth` from the run at ``path``, and the plan nodes that never reported.

    Raises
    ------
    NoDiagnostics
        The recording has no /diagnostics topic.
    """
    nodes, missing, _ = read_run(path, audits=False)
    return nodes, missing


def read_run(path, audits: bool = True) -> tuple[dict[str, NodeHealth], list[str], list[tuple[Path, Audit]]]:
    """:func:`read_health`, and with ``audits`` what each recording of the run lacks of what its writers
    published ((bag, :class:`~qsdc_ros.ros.recording.audit.Audit`) each, the run recorder's first:
    :func:`~.bag_audit.audit_run`)."""
    bag, plan_path = recording_of(path)
    recording = Recording(bag)
    if names.DIAGNOSTICS not in recording.topics():
        raise NoDiagnostics(f"{bag} has no {names.DIAGNOSTICS}; give the run recorder's bag (DIR/run) or the run "
                            f"folder")
    nodes: dict[str, NodeHealth] = {}
    reports = Reports()
    start = end = None
    for _topic, msg in recording.decoded([names.DIAGNOSTICS]):
        take_statuses(reports, msg)
        stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        start = stamp if start is None else min(start, stamp)
        end = stamp if end is None else max(end, stamp)
        for status in msg.status:
            level = level_of(status)
            node = nodes.setdefault(status.name, NodeHealth(status.name, status.hardware_id))
            node.statuses += 1
            node.final_level, node.final_message, node.last_s = level, status.message, stamp
            node.final = any(kv.key == "final" for kv in status.values)
            node.worst_level = max(node.worst_level, level)
            if level in (WARN, ERROR):
                node.problems[level] = node.problems.get(level, 0) + 1
                if node.first_problem is None:
                    node.first_problem = (stamp, level, status.message)
    for node in nodes.values():
        assert start is not None and end is not None  # a node is made from a status, which has a stamp
        if not node.final and end - node.last_s > STALE_PERIODS * PERIOD_S:
            node.final_level = STALE
            node.final_message = f"silent for the last {end - node.last_s:.0f} s of the recording; last: " \
                                 f"{node.final_message}"
        node.last_s -= start
        if node.first_problem is not None:
            node.first_problem = (node.first_problem[0] - start, *node.first_problem[1:])
    missing = []
    if plan_path is not None:
        plan = load_plan(plan_path)
        missing = [n for n in plan.nodes if n not in nodes and names.DIAGNOSTICS in
                   {t.name for t in plan.writes(n)}]
        order = {n: k for k, n in enumerate(plan.nodes)}
        nodes = dict(sorted(nodes.items(), key=lambda item: order.get(item[0], len(order))))
    return nodes, missing, audit_run(bag, reports, recording) if audits else []


def report(nodes: dict[str, NodeHealth], missing: list[str]) -> tuple[str, bool]:
    """A table of the nodes' health and a closing summary; True when every node ended OK or WARN."""
    rows = [("node", "runs on", "statuses", "worst", "final", "last status")]
    for node in nodes.values():
        rows.append((node.name, node.hardware_id, str(node.statuses), LEVEL_NAMES[node.worst_level],
                     LEVEL_NAMES[node.final_level], node.final_message))
    widths = [max(len(r[k]) for r in rows) for k in range(5)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r[:5], widths, strict=True)) + "  " + r[5] for r in rows]
    for node in nodes.values():
        if node.first_problem is not None:
            at, level, message = node.first_problem
            counts = ", ".join(f"{n} {LEVEL_NAMES[lvl]}" for lvl, n in sorted(node.problems.items()))
            lines.append(f"{node.name}: first {LEVEL_NAMES[level]} at {at:.1f} s ({counts} statuses in all): "
                         f"{message}")
    for name in missing:
        lines.append(f"{name}: never reported on {names.DIAGNOSTICS}")
    finals = [n.final_level for n in nodes.values()]
    tally = ", ".join(f"{finals.count(lvl)} {LEVEL_NAMES[lvl]}" for lvl in (OK, WARN, ERROR, STALE)
                      if finals.count(lvl))
    healthy = not missing and all(level in (OK, WARN) for level in finals)
    lines.append(f"{len(nodes)} nodes reported on {names.DIAGNOSTICS}; at the end: {tally}"
                 + (f"; {len(missing)} never reported" if missing else ""))
    return "\n".join(lines), healthy


def audit_report(audits: list[tuple[Path, Audit]]) -> tuple[str, bool]:
    """Per recording, what it lacks of what its writers published (:func:`~.bag_audit.audit_lines`); False when
    any recording lacks a message it listened for (``dropped``: a real loss)."""
    return "\n".join(audit_lines(audits)), not any(a.count(DROPPED) for _bag, a in audits)


def summary_line(path) -> str:
    """One line for the demo: how many nodes reported and how they ended."""
    nodes, missing = read_health(path)
    return report(nodes, missing)[0].splitlines()[-1]
