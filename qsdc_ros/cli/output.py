"""What the commands print and where they write: the default output folder, progress on stderr, and the lines a
run's results give (metrics, alarms, refused links, the security certificate)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from ..link.scenario_links import attempts_line

#: where the commands write by default (relative to the working directory)
RUNS = Path("runs")


def output_dir(out: str | None, *name: str) -> Path:
    """``--out`` when given; otherwise ``runs/`` and the parts of ``name`` joined by ``-``
    (``output_dir(None, "three-node", "qsdc")`` is ``runs/three-node-qsdc``)."""
    return Path(out) if out else RUNS / "-".join(name)


class Progress:
    """Progress on stderr: one rewritten line on a terminal, a few lines otherwise."""

    def __init__(self, label: str):
        self.label, self.tty, self.last = label, sys.stderr.isatty(), -1

    def __call__(self, done: int, total: int) -> None:
        pct = int(100 * done / total)
        if self.tty:
            sys.stderr.write(f"\r{self.label}: step {done}/{total} ({pct}%)")
            if done == total:
                sys.stderr.write("\n")
        elif pct // 25 > self.last // 25 or done == total:
            sys.stderr.write(f"{self.label}: step {done}/{total} ({pct}%)\n")
        self.last = pct
        sys.stderr.flush()


def progress(args, label: str) -> Progress | None:
    """A :class:`Progress` labelled ``label``, or None with ``--quiet``."""
    return None if args.quiet else Progress(label)


def headline(metrics: dict) -> dict:
    """The scalar metrics, for one printed line."""
    out: dict[str, Any] = {}
    for key, value in metrics.items():
        if isinstance(value, float):
            out[key] = float(f"{value:.6g}")
        elif isinstance(value, dict) and all(isinstance(v, float) for v in value.values()) and "x" in value:
            out[key] = {k: float(f"{v:.4g}") for k, v in value.items() if k.endswith(("_error", "_mae"))}
    return out


def print_metrics(metrics: dict) -> None:
    """``metrics: {...}``: the scalar metrics on one line."""
    print("metrics: " + json.dumps(headline(metrics)))


def print_security(summary: dict) -> None:
    """The run's security certificate in one line (``security: information-theoretic, ε ≤ ...``), when its
    ``summary.json`` has one."""
    line = (summary.get("security") or {}).get("line")
    if line:
        print(line)


def print_refusals(warnings) -> None:
    """The run's notes on links refused by their BB84 exchange (``link I>J refused: why``)."""
    for line in warnings:
        if line.startswith("link ") and " refused: " in line:
            print(line)


def print_attempts(summary: dict) -> None:
    """With ``copy_attempts=auto``: the attempts chosen per link, on one line (from ``summary.json``)."""
    if "copy_attempts" in summary:
        print(attempts_line(summary["copy_miss_target"], summary["copy_attempts"].values()))


def print_alarms(alarms) -> None:
    """One line per eavesdropping alarm of a run: which DER stopped using which link, when and why."""
    for a in alarms:
        print(f"alarm: DER {a['der']} stopped using link {a['link']} at t = {a['t']:.2f} s "
              f"({a['failures']} of {a['checks']} checked copies failed)")
