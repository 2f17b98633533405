"""``qsdc attack``: the attackers of :mod:`qsdc_ros.eve.attacks` on recorded channel traffic.

Reads the eavesdropper's recording (the bag directory ``eve``, or an ``.mcap`` file) and, for scoring, the
true phases from the run recorder's recording ``run`` beside it (the commands' telemetry: the phase each DER
prepared its step-k pair from is its phase after step k-1).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ...control.registry import controller_kind
from ...engine.factory import build_controller, build_plant
from ...eve.attacks import AttackReport, LinkTraffic, run_attacks
from ...metrics import wrap_angle
from ...schema.graph import parse_links
from ...security.link_keys import LinkKeys
from ..recording.bag_dir import sibling
from ..recording.mcap_reader import Recording
from .gaps import gap_lines
from .replot import scenario_of


class NotAnEavesdropperRecording(ValueError):
    """The file holds no channel links."""


def _truth_tables(run_path: Path, scenario, controller: str):
    """{der: {step: phase after that step}} and the initial phases, from the commands in the run recording."""
    plant = build_plant(scenario, controller)
    first = plant.measurements(0)
    keys = None
    if controller_kind(controller).keyed:  # the initial phases do not depend on the keys (BB84 ones included)
        keys = LinkKeys.pre_shared(scenario.settings.key_seed, scenario.communication_edges)
    initial = {i: getattr(build_controller(scenario, controller, i, first[i], keys), "phase", None)
               for i in plant.ids}
    phases: dict[int, dict[int, float]] = {i: {} for i in plant.ids}  # DER -> step -> value
    secondaries: dict[int, dict[int, float]] = {i: {} for i in plant.ids}
    if run_path.exists():
        for topic, msg in Recording(run_path).decoded():
            if topic.endswith("/command"):
                secondaries[int(msg.der_id)][int(msg.step)] = msg.secondary
                if not math.isnan(msg.pinner):  # quantum telemetry: the phase after the step
                    phases[int(msg.der_id)][int(msg.step)] = msg.phase
    return initial, phases, secondaries


def load_traffic(eve_path, links_text: str | None = None):
    """(mode, [LinkTraffic] or classical {link: (values, truths)}, notes) of one eavesdropper recording."""
    eve_path = Path(eve_path)
    recording = Recording(eve_path)
    types = recording.topics()
    link_topics = [t for t in types if t.startswith(("/qsdc/channel/", "/qsdc/classical/"))]
    # besides the links, an eavesdropper's recording holds at most what she saw of BB84 exchanges
    if not link_topics or not all(t in link_topics or t.startswith("/qsdc/bb84/") for t in types):
        raise NotAnEavesdropperRecording(f"{eve_path} is not an eavesdropper's recording (no channel links); "
                                         f"it has {', '.join(sorted(types)) or 'no topics'}")
    meta = recording.metadata
    mode = meta.get("controller", "unknown")
    scenario = scenario_of(meta, eve_path)
    run_path = sibling(eve_path, "run")
    notes = [] if run_path.exists() else [f"no {run_path.name} beside {eve_path.name}: true phases taken from "
                                           f"the packets themselves (wrong for the keyed mode)"]
    initial, phases, secondaries = _truth_tables(run_path, scenario, mode)
    chosen = None
    if links_text:
        chosen = {f"{i}>{j}" for i, j in parse_links(links_text, scenario.communication_edges) or []}
    per_link: dict[str, dict] = {}
    logged: dict[str, dict[int, int]] = {t: {} for t in link_topics}
    for topic, msg, log_time in recording.decoded(link_topics, log_time=True):
        logged[topic][int(msg.step)] = log_time
        link = f"{msg.source_der}>{msg.destination_der}"
        if chosen is not None and link not in chosen:
            continue
        per_link.setdefault(link, {"steps": [], "payload": [], "truth": []})
        entry = per_link[link]
        step, src = int(msg.step), int(msg.source_der)
        entry["steps"].append(step)
        if topic.startswith("/qsdc/classical/"):
            entry["payload"].append(msg.value)
            entry["truth"].append(secondaries[src].get(step - 1, np.nan) if step else np.nan)
            continue
        twins = [(np.asarray(t.real) + 1j * np.asarray(t.imag)).reshape(2, 2)
                 for t in (msg.first_twin, msg.second_twin)]
        entry["payload"].append(np.stack(twins))
        truth = phases[src].get(step - 1) if step else initial[src]
        if truth is None:  # no telemetry: the phase the packet itself carries
            truth = float(np.angle(twins[0][1, 0]))
        entry["truth"].append(truth)
    notes += [f"missing: {line}" for line in gap_lines(recording, {t: s for t, s in logged.items() if s}, "link")]
    if controller_kind(mode).link == "classical":
        return mode, {k: (np.array(v["payload"]), np.array(v["truth"])) for k, v in per_link.items()}, notes
    links = [LinkTraffic(k, np.array(v["steps"]), np.array(v["payload"]), np.array(v["truth"]))
             for k, v in sorted(per_link.items())]
    return mode, links, notes


def attack_recordings(paths, links_text=None, n_copies=2000, window=200, seed=0) -> tuple[AttackReport, list[str]]:
    """Run every attacker on the channel traffic of each eavesdropper recording in ``paths``.

    Parameters
    ----------
    paths : list of path-like
        Eavesdropper recordings (bag directories ``eve`` or ``.mcap`` files); the true phases come from the
        run recording beside each.
    links_text : str, optional
        Links to attack ("1-2,3>4"); all recorded links by default.
    n_copies : int
        Copies per link the attackers may measure.
    window : int
        Copies in the tracking attacker's sliding window.
    seed : int
        Seed of the sampled measurement outcomes.

    Returns
    -------
    (AttackReport, list of str)
        The report and notes on what was skipped.
    """
    report, notes = AttackReport(), []
    for path in paths:
        mode, traffic, more = load_traffic(path, links_text)
        notes += more
        if controller_kind(mode).link == "classical":
            errors = [np.nanmean(np.abs(values - truth)) for values, truth in traffic.values()]
            packets = min(len(v) for v, _ in traffic.values())
            report.classical[mode] = {"packets": int(packets), "mae": float(np.nanmax(errors))}
        else:
            run_attacks(mode, traffic, n_copies, window, seed, report)
    return report, notes


def write_report(report: AttackReport, outdir: Path, notes) -> list[Path]:
    """Write ``attack.json``, ``attack.md`` and the attack plots into ``outdir``; the paths."""
    from ...plots.attack import plot_attack

    outdir.mkdir(parents=True, exist_ok=True)
    js, md = outdir / "attack.json", outdir / "attack.md"
    js.write_text(json.dumps({**report.summary(), "notes": notes,
                              "per_link": {m: {a: r["per_link"] for a, r in att.items()}
                                           for m, att in report.results.items()}}, indent=2) + "\n")
    md.write_text(report.markdown() + ("\n" + "\n".join(f"- {n}" for n in notes) + "\n" if notes else ""))
    return [js, md, *plot_attack(report, outdir)]


__all__ = ["attack_recordings", "load_traffic", "wrap_angle", "write_report"]
