"""``qsdc scenarios``, ``qsdc run``, ``qsdc compare``, ``qsdc sweep`` and ``qsdc demo``: running scenarios."""

from __future__ import annotations

import sys
from pathlib import Path

from .. import demo
from ..engine import run_inproc
from ..engine.compare import compare
from ..engine.result import RunResult
from ..engine.sweep import size_setting, sweep
from ..eve.single_qubit import EveResult, run_eve_experiment
from ..ros.launch.launcher import LaunchError
from ..scenario import ScenarioError, available_scenarios, load_scenario
from . import plans
from .arguments import add_quiet, add_settings, add_settings_help, controller_choices, numbers, scenario_of, settings_of
from .errors import RunFailed, UsageError
from .output import (
    RUNS,
    Progress,
    output_dir,
    print_alarms,
    print_attempts,
    print_metrics,
    print_refusals,
    print_security,
    progress,
)


def cmd_scenarios(args) -> int:
    """``qsdc scenarios``: one line per built-in scenario."""
    names = available_scenarios()
    width = max(len(n) for n in names)
    for name, title in names.items():
        print(f"{name:<{width}}  {title}")
    return 0


def cmd_run(args) -> int:
    """``qsdc run``: a scenario in process, or as a ROS run (``--engine ros``, ``--plan``); the files, metrics."""
    if args.plan:
        if args.scenario:
            raise UsageError("give a SCENARIO or --plan, not both (the plan names its scenario)")
        plans.refuse_reshaping(args)
        return plans.run_plan(args, plans.checked_plan(args.plan))
    if not args.scenario:
        raise UsageError("which scenario? (qsdc run SCENARIO, or qsdc run --plan plan.yaml)")
    scenario = scenario_of(args)
    result: EveResult | RunResult
    if scenario.kind == "eve":
        s = scenario.eve_settings
        result = run_eve_experiment(s.phase, s.shots, s.trials, s.seed)
        controller = "qsdc+qdc"
    elif args.engine == "ros":
        return plans.run_plan(args, plans.plan_from_args(args))
    else:
        controller = args.controller or scenario.controllers[0]
        result = run_inproc(scenario, controller, progress(args, f"{scenario.name} {controller}"))
    outdir = output_dir(args.out, scenario.name, controller)
    files = result.write(outdir) + result.plot(outdir)
    print(f"{scenario.name} ({controller}): wrote {len(files)} files to {outdir}/")
    for path in files:
        print(f"  {path}")
    summary = result.summary()
    print_refusals(getattr(result, "warnings", []))
    print_attempts(summary)
    print_alarms(getattr(result, "alarms", []))
    print_security(summary)
    print_metrics(summary["metrics"])
    return 0


def _controllers(text: str | None, default: list[str]) -> list[str]:
    """``--controllers qsdc,dapi`` as a list; ``default`` without it."""
    return [c.strip() for c in text.split(",") if c.strip()] if text else default


def cmd_compare(args) -> int:
    """``qsdc compare``: several controllers on one scenario; the table, and where the files are."""
    scenario = scenario_of(args)
    controllers = _controllers(args.controllers, list(scenario.controllers))
    comparison = compare(scenario, controllers, None if args.quiet else (lambda c: Progress(f"{scenario.name} {c}")))
    outdir = output_dir(args.out, scenario.name, "compare")
    comparison.write(outdir)
    comparison.plot(outdir)
    print(comparison.markdown())
    print(f"wrote {outdir}/comparison.md, comparison.json, comparison.png and one folder per controller")
    return 0


def cmd_sweep(args) -> int:
    """``qsdc sweep``: a family at each size (every size checked before the first run); the table."""
    overrides = settings_of(args)
    base = load_scenario(args.scenario, overrides)
    try:
        setting = size_setting(base)
    except ValueError as exc:
        raise UsageError(exc) from None
    for size in args.sizes:  # every size before the first run: a bad one is named, not met after hours
        try:
            load_scenario(args.scenario, {**overrides, setting: str(size)})
        except ScenarioError as exc:
            if exc.source == "--set" and exc.key == setting:
                raise UsageError(f"--sizes: {size}: {exc.problem}") from None
            raise
    controllers = _controllers(args.controllers, [base.controllers[0]])
    report = None if args.quiet else (lambda c, n: print(f"{base.name}: {c}, {setting} = {n}", file=sys.stderr))
    result = sweep(args.scenario, args.sizes, controllers, overrides, report)
    outdir = output_dir(args.out, base.name, "sweep")
    files = result.write(outdir) + result.plot(outdir)
    print(result.markdown())
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def cmd_demo(args) -> int:
    """``qsdc demo``: the ROS demo, or ``--paper`` every paper scenario in process."""
    outdir = Path(args.out)
    if args.paper:
        return demo.paper_demo(outdir)
    try:
        return demo.ros_demo(outdir, lambda label: progress(args, label))
    except LaunchError as exc:
        raise RunFailed(exc) from None


def _scenarios_arguments(p) -> None:
    p.description = "List the built-in scenarios with their paper figure."
    p.set_defaults(func=cmd_scenarios)


def _run_arguments(p) -> None:
    p.description = ("Run SCENARIO (a name from `qsdc scenarios` or a .yaml path) in process and write "
                     "DIR/summary.json, DIR/trajectories.csv (t, then phi_<id> ...), DIR/telemetry.csv and PNG "
                     "plots.")
    add_settings_help(p)
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", help="a name from `qsdc scenarios` or a .yaml path")
    p.add_argument("--plan", help="run this plan (qsdc plan writes one) as a ROS run on this host")
    p.add_argument("--controller", choices=controller_choices(),
                   help="secondary controller (default: the scenario's first); see `qsdc scenarios` for which apply")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-CONTROLLER[-ros])")
    add_settings(p)
    add_quiet(p)
    p.add_argument("--engine", choices=["inproc", "ros"], default="inproc",
                   help="inproc (default): one process; ros: a ROS 2 network of processes (see --ders-per-process)")
    plans.add_plan_options(p)
    p.set_defaults(func=cmd_run)


def _compare_arguments(p) -> None:
    p.description = ("Run SCENARIO with each controller (same seed) and write DIR/comparison.md, "
                     "DIR/comparison.json, DIR/comparison.png and each run in DIR/CONTROLLER/.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--controllers", help="comma-separated, e.g. qsdc,dapi,qdc,none "
                                         "(default: every controller the scenario lists)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-compare)")
    add_settings(p)
    add_quiet(p)
    p.set_defaults(func=cmd_compare)


def _sweep_arguments(p) -> None:
    p.description = ("Run the family SCENARIO in process at each size of --sizes (phase-ring: nodes N; ac-ring: "
                     "microgrids M) and write DIR/sweep.json, DIR/sweep.md and DIR/sweep.png: for phase-ring the "
                     "measured convergence rate against N next to the paper's Appendix B bound, for ac-ring the "
                     "final frequency deviation and the restore time after the load step against M.")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--sizes", type=numbers(whole=True), required=True,
                   help="comma-separated sizes, e.g. 3,10,30,100,300,1000,1500")
    p.add_argument("--controllers", help="comma-separated (default: the scenario's first)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENARIO-sweep)")
    add_settings(p)
    add_quiet(p)
    p.set_defaults(func=cmd_sweep)


def _demo_arguments(p) -> None:
    demo_out = RUNS / "demo"
    p.description = ("Run ac-step-load with QSDC as a multi-process ROS run with the eavesdropper, the same run "
                     "in process, and print a results table and where the plots and MCAP files are. --paper: "
                     "every paper scenario in process instead.")
    p.add_argument("--paper", action="store_true", help="all paper scenarios in process, with the baselines")
    p.add_argument("--out", default=str(demo_out), metavar="DIR", help=f"output folder (default {demo_out})")
    add_quiet(p)
    p.set_defaults(func=cmd_demo)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"scenarios": _scenarios_arguments, "run": _run_arguments, "compare": _compare_arguments,
             "sweep": _sweep_arguments, "demo": _demo_arguments}
