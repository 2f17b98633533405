"""``qsdc plot``: rebuild a run's result (trajectories, telemetry, metrics, plots) from its recording."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from ...engine.result import RunResult, TelemetryLog
from ...plan import topics as topic_names
from ...scenario.loader import SCENARIO_DIR, load_scenario
from ...schema.errors import one_line
from ..recording.audit import Reports
from ..recording.errors import NotARecording
from ..recording.mcap_reader import Recording
from ..transport.codec import decode_telemetry
from .bag_audit import audit_recording, run_recordings, take_statuses
from .gaps import gap_lines


class NotARunRecording(ValueError):
    """The file lacks the plant's state topic (an eavesdropper's file, say)."""


def scenario_of(meta: dict, source="the recording"):
    """The scenario a recording was made with: its stored YAML text, with the run's settings applied.

    A built-in scenario whose text is unchanged loads by name; otherwise the stored
    text is loaded from a temporary file (so recordings are self-contained).

    Raises
    ------
    NotARecording
        Naming ``source`` (the recording), when its ``qsdc_run`` metadata names no scenario and controller or
        holds settings that are not JSON.
    ScenarioError
        When the stored scenario does not load.
    """
    try:
        settings = json.loads(meta.get("settings", "{}"))
    except ValueError:
        settings = None
    name, text = meta.get("scenario"), meta.get("scenario_yaml")
    if not isinstance(settings, dict) or not name or "controller" not in meta or "/" in name:
        raise NotARecording(one_line(f"{source} has no qsdc_run metadata naming its scenario, controller and "
                                     f"settings (it was not written by a qsdc run)"))
    builtin = SCENARIO_DIR / f"{name}.yaml"
    if text is None or (builtin.is_file() and builtin.read_text() == text):
        return load_scenario(name, settings)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.yaml"
        path.write_text(text)
        return load_scenario(str(path), settings)


def result_from_recording(path, notes: list | None = None, audits: list | None = None) -> RunResult:
    """The RunResult of the run a run recorder's recording holds (the bag directory ``run`` or its MCAP).

    ``notes``, if given, gets one line per run of plant states the recording lacks (its recorder's down times,
    :func:`~.gaps.gap_lines`): those steps are not in the result. ``audits``, if given, gets what the recording
    lacks of what its writers published (an :class:`~qsdc_ros.ros.recording.audit.Audit`, from its files and
    the writers' final statuses on its /diagnostics)."""
    recording = Recording(path)
    if topic_names.PLANT_STATE not in recording.topics():
        raise NotARunRecording(f"{path} has no {topic_names.PLANT_STATE}; give the run recorder's file "
                               f"(run), not the eavesdropper's")
    meta = recording.metadata
    scenario = scenario_of(meta, path)

    rows: dict[int, list[float]] = {}
    names: list[str] = []
    telemetry = TelemetryLog(scenario.der_ids)
    logged: dict[int, int] = {}
    reports = Reports()
    for topic, msg, log_time in recording.decoded(log_time=True):
        if topic == topic_names.DIAGNOSTICS:
            take_statuses(reports, msg)
        elif topic == topic_names.PLANT_STATE:
            names = list(msg.names)
            rows[int(msg.step)] = list(msg.values)
            logged[int(msg.step)] = log_time
        elif topic.endswith("/command"):
            telemetry.add(decode_telemetry(msg))
    if not rows:
        raise NotARunRecording(one_line(f"{path}: not one {topic_names.PLANT_STATE} message could be read"))
    if notes is not None:
        notes += gap_lines(recording, {topic_names.PLANT_STATE: logged}, "plant state")
    if audits is not None:
        audits.append(audit_recording(recording, reports, run_recordings(path)[1]))
    data = np.array([rows[k] for k in sorted(rows)])
    columns = {n: data[:, k] for k, n in enumerate(names)}
    return RunResult(scenario, "ros", meta["controller"], columns, telemetry.columns())
