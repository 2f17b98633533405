"""``qsdc chaos``: a run plan across its hosts under a seeded schedule of faults, and the invariants checked at
its end (:mod:`testbed.chaos` of the source tree, imported when the command runs: it is not installed)."""

from __future__ import annotations

import os

from ..plan import PlanError, load_plan
from .arguments import real, whole
from .bench import testbed_module
from .errors import RunFailed, UsageError


def _chaos():
    from testbed import chaos

    return chaos


def cmd_chaos(args) -> int:
    """``qsdc chaos``: the schedule, the run, one line per invariant; 0 when every invariant holds."""
    chaos = testbed_module(_chaos, "chaos", "the chaos harness")
    try:
        plan = load_plan(args.plan)
    except (PlanError, OSError) as exc:
        raise UsageError(exc) from None
    if len(plan.hosts) < 2:
        raise UsageError(f"{args.plan} puts everything on one host; chaos needs hosts (qsdc plan ... --host ...)")
    kinds = None if args.kinds is None else [k.strip() for k in args.kinds.split(",") if k.strip()]
    unknown = sorted(set(kinds or ()) - set(chaos.KINDS))
    if unknown:
        raise UsageError(f"--kinds: no fault kind {', '.join(unknown)} (the kinds: {', '.join(chaos.KINDS)})")
    if os.geteuid() != 0:
        raise UsageError("qsdc chaos builds network namespaces: run it as root")
    from testbed.netns import skip_reason

    why = skip_reason()
    if why:
        raise UsageError(f"qsdc chaos cannot build its hosts here: {why}")
    try:
        chaos.make_schedule(plan, args.duration, args.seed, kinds=kinds)
    except ValueError as exc:
        raise UsageError(f"--duration: {exc}") from None
    try:
        report = chaos.run_chaos(plan, args.duration, args.seed, args.out, args.json,
                                 say=lambda s: print(s, flush=True), kinds=kinds)
    except RuntimeError as exc:
        raise RunFailed(exc, "qsdc chaos") from None
    if args.json:
        print(f"wrote {args.json}")
    return 0 if report["ok"] else 1


def _chaos_arguments(p) -> None:
    p.description = ("Run PLAN (a plan with hosts: qsdc plan ... --host ...) across its hosts, each a network "
                     "namespace, for DURATION s of real time under a seeded, printed schedule of overlapping "
                     "faults: DER processes and whole hosts' processes killed and restarted, partitions of one "
                     "host (3-20 s), loss bursts (1-10 %%) and delay steps (5-50 ms) on host links, the "
                     "eavesdropper and the run recorder killed and restarted (each restart adds a file to its "
                     "bag). The plant is never killed. Then each invariant is a line: the run completes, every "
                     "host reports, no channel packet lost but while the eavesdropper was down, every bag opens "
                     "in rosbags (killed files marked incomplete), the frequency restored after the faults, "
                     "nothing left, memory steady. Root only. Exit 0 when every invariant holds.")
    p.add_argument("plan", metavar="PLAN", help="the run plan (with hosts)")
    p.add_argument("--duration", type=real(low=0), default=600.0, metavar="T",
                   help="seconds of the run (real time; default 600)")
    p.add_argument("--seed", type=whole(0), default=1, metavar="S", help="seed of the schedule (default 1)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder of the run")
    p.add_argument("--kinds", metavar="K1,K2",
                   help="only these kinds of faults (der_kill, host_kill, partition, loss, delay, eve_kill, "
                        "recorder_kill; default all)")
    p.add_argument("--json", metavar="REPORT", help="also write the report (faults, invariants) as JSON")
    p.set_defaults(func=cmd_chaos)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"chaos": _chaos_arguments}
