"""``qsdc plot``, ``qsdc replay``, ``qsdc health`` and ``qsdc layout``: a run's recordings and their views.

``plot`` reads the recorded messages with the ROS interfaces and ``replay`` publishes them (rclpy): they import
those when they run.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..ros.live.foxglove_layout import layout_text
from ..ros.recording.bag_dir import bag_root
from ..ros.tools.health import NoDiagnostics, audit_report, read_run, report, run_summary
from .arguments import add_quiet, has_links, real, scenario_of, whole
from .errors import UsageError
from .output import print_metrics, print_security, progress


def cmd_plot(args) -> int:
    """``qsdc plot``: a run rebuilt from its recording; where the files are, and the metrics."""
    from ..ros.tools.replot import NotARunRecording, result_from_recording  # the ROS interfaces (qsdc_msgs)

    notes: list[str] = []
    audits: list = []
    try:
        result = result_from_recording(args.bag, notes, audits)
    except (NotARunRecording, ValueError, OSError, KeyError) as exc:  # ValueError: not an MCAP file
        raise UsageError(exc) from None
    root = bag_root(args.bag)
    outdir = Path(args.out) if args.out else root.with_name(f"{root.name.removesuffix('.mcap')}-plot")
    files = result.write(outdir) + result.plot(outdir)
    print(f"redrew {result.scenario.name} ({result.controller}) from {args.bag}: {len(files)} files in {outdir}/")
    for note in notes:
        print(f"missing: {note}")
    print(f"recorded: {audits[0].summary()}" + ("; qsdc health says which steps, and why" if audits[0].lost else ""))
    print_metrics(result.metrics)
    return 0


def cmd_replay(args) -> int:
    """``qsdc replay``: republish a recording; how many messages on how many topics."""
    from ..ros.tools.replay import replay  # rclpy

    topics = [t for item in args.topics or [] for t in item.split(",") if t]
    try:
        counts = replay(args.bag, args.rate, topics or None, progress=progress(args, "replay"))
    except (ValueError, FileNotFoundError) as exc:
        raise UsageError(exc) from None
    print(f"replayed {sum(counts.values())} messages on {len(counts)} topics from {args.bag}")
    return 0


def cmd_health(args) -> int:
    """``qsdc health``: what each node reported and what each recording lacks; 1 when a node ended badly or never
    reported, or a recording lacks a message it listened for."""
    try:
        nodes, missing, audits = read_run(args.run)
    except (NoDiagnostics, ValueError, OSError) as exc:  # ValueError: not an MCAP file or bag
        raise UsageError(exc) from None
    text, healthy = report(nodes, missing)
    said, whole = audit_report(audits)
    print(text)
    if said:
        print(said)
    print_security(run_summary(args.run) or {})  # nothing when the run's summary.json is not beside its recordings
    return 0 if healthy and whole else 1


def cmd_layout(args) -> int:
    """``qsdc layout``: a Foxglove layout for a scenario, written or printed."""
    scenario = scenario_of(args)
    if not has_links(scenario):
        raise UsageError(f"{scenario.name} has no DERs and no ROS run to show")
    try:
        text = layout_text(scenario.der_ids, args.bloch_der)
    except ValueError as exc:
        raise UsageError(f"--bloch-der: {exc}") from None
    if not args.out:
        sys.stdout.write(text)
        return 0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    print(f"wrote {args.out}: Foxglove layout for {scenario.name} (Layouts > Import from file)")
    return 0


def _plot_arguments(p) -> None:
    p.description = ("Rebuild trajectories, telemetry, metrics and plots of a ROS run from the run recorder's "
                     "recording (the bag directory DIR/run, or its .mcap file).")
    p.add_argument("bag", metavar="BAG", help="the run recorder's bag directory (DIR/run) or an .mcap file")
    p.add_argument("--out", metavar="DIR", help="output folder (default: BAG-plot beside BAG)")
    p.set_defaults(func=cmd_plot)


def _replay_arguments(p) -> None:
    p.description = ("Republish the messages of BAG (a bag directory such as DIR/run, or an MCAP file) into the "
                     "current ROS domain (ROS_DOMAIN_ID) with their original relative timing.")
    p.add_argument("bag", metavar="BAG", help="a bag directory or an .mcap file")
    p.add_argument("--rate", type=real(low=0), default=1.0, help="speed factor; 0 = as fast as possible (default 1)")
    p.add_argument("--topics", nargs="+", help="only these topics")
    add_quiet(p)
    p.set_defaults(func=cmd_replay)


def _health_arguments(p) -> None:
    p.description = ("Read the /diagnostics statuses a ROS run recorded (every node publishes one a second: OK, "
                     "WARN or ERROR and why) and print, per node, where it ran, its worst and its final level, its "
                     "last status and its first problem; then, per recording of the run, what it lacks of the "
                     "messages the writers' final statuses say they published (how many, which steps and why: "
                     "reader down, reader matched late, dropped), or that it holds every one; then the run's "
                     "security certificate, when its summary.json is in the run's folder. Exit status 0 when "
                     "every node ended OK or WARN and no recording dropped a message, 1 otherwise (a node ended in "
                     "ERROR, fell silent (STALE) or never reported, or a message was dropped).")
    p.add_argument("run", metavar="RUN", help="a run's output folder, its recorder's bag (DIR/run) or an .mcap file")
    p.set_defaults(func=cmd_health)


def _layout_arguments(p) -> None:
    p.description = ("Write a Foxglove layout (the format the app imports: Layouts > Import from file) with plots "
                     "of every DER's frequency f_i, sharing n_i P_i and phase phi_i, the Bloch vector of one DER, "
                     "and the diagnostics summary and detail panels. It reads the topics of the run recorder, so it "
                     "shows a recording (DIR/run) and a live run (--foxglove) alike. foxglove/qsdc-layout.json is "
                     "this for ac-step-load.")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", default="ac-step-load",
                   help="its DERs are plotted (default ac-step-load)")
    p.add_argument("--bloch-der", type=whole(1), metavar="ID",
                   help="the DER whose Bloch vector is plotted (default the first)")
    p.add_argument("--out", metavar="FILE", help="layout file to write (default: print it)")
    p.set_defaults(func=cmd_layout, set=None, seed=None)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"plot": _plot_arguments, "replay": _replay_arguments, "health": _health_arguments,
             "layout": _layout_arguments}
