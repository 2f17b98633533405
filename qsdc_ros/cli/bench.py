"""``qsdc bench``: the benchmarks of the source tree's ``testbed/``, imported when the command runs (they are not
installed with the package)."""

from __future__ import annotations

import argparse

from ..plan import load_plan
from ..plan.options import DEFAULTS
from .arguments import real, whole
from .errors import RunFailed, UsageError
from .output import Progress

#: the simulated seconds of the benchmarks without --t-end: the ROS and scale runs, the long memory runs, the soak
T_END, LONG_T_END, SOAK_T_END = 10.0, 300.0, 600.0


def testbed_module(load, name: str, what: str):
    """``load()`` (a function importing a module of testbed/, for ``qsdc <name>``); a usage error saying where it
    is when this installation lacks it (``what``: what the command runs of the source tree's testbed/)."""
    try:
        return load()
    except ModuleNotFoundError as exc:
        if exc.name != "testbed":
            raise
        raise UsageError(f"qsdc {name} runs {what} of the source tree's testbed/, which is not installed with the "
                         f"package; run it from a checkout (./qsdc {name} ...)") from None


def _bench():
    from testbed import bench

    return bench


def testbed_bench():
    """:mod:`testbed.bench` (see :func:`testbed_module`)."""
    return testbed_module(_bench, "bench", "the benchmarks")


def cmd_bench(args) -> int:
    """``qsdc bench``: one benchmark of ``testbed/``; its table, and its figures as JSON with ``--json``."""
    bench = testbed_bench()
    t_end = T_END if args.t_end is None else args.t_end
    long_t_end = LONG_T_END if args.t_end is None else args.t_end
    try:
        if args.what == "quantum":
            result = bench.bench_quantum()
        elif args.what == "grid":
            result = bench.bench_grid(scenario_name=args.scenario,
                                      **({} if args.t_end is None else {"t_end": args.t_end}))
        elif args.what == "ros" and args.plan and len(load_plan(args.plan).hosts) > 1:
            result = bench.bench_hosts(args.plan, t_end, args.delay, args.loss)
        elif args.what == "ros":
            result = bench.bench_ros(ders_per_process=args.ders_per_process, scenario=args.scenario,
                                     plan_path=args.plan, t_end=t_end, executor=args.executor, compose=args.compose)
        elif args.what == "scale":
            result = bench.bench_scale(t_end=t_end)
        elif args.what == "memory" and args.ros:
            scenario = args.scenario if args.scenario != "ac-step-load" else "ac-plug-and-play"
            result = bench.bench_memory_ros(scenario, long_t_end, max(args.ders_per_process, 1),
                                            progress=Progress("bench memory --ros"))
        elif args.what == "soak":
            modes = {"none": ("quiet",), "chaos": ("chaos",), "both": ("quiet", "chaos")}[args.faults]
            result = bench.bench_soak(args.plan, SOAK_T_END if args.t_end is None else args.t_end, args.seed, modes,
                                      args.out, say=lambda s: print(s, flush=True))
        elif args.what == "netns":
            result = bench.bench_netns()
        elif args.what == "link":
            result = bench.bench_link()
        elif args.what == "keys":
            result = bench.bench_keys(t_end=10.0 if args.t_end is None else args.t_end)
        else:
            result = bench.bench_memory(args.microgrids, long_t_end)
    except bench.NetnsError as exc:  # no namespaces here (not root, say)
        raise RunFailed(exc) from None
    print(result.table())
    if args.json:
        result.write_json(args.json)
        print(f"wrote {args.json}")
    return 0


def _bench_arguments(p) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.description = ("quantum: one step of a 4-qubit local register, fast path vs qutip.mesolve.\n"
                     "grid: 60 s of ac-step-load (or --scenario) with QSDC in process; wall time and real-time\n"
                     "     factor.\n"
                     "ros: a ROS run (default 15-DER ac-step-load, QSDC, eavesdropper and recorder,\n"
                     "     --ders-per-process N) against its floor: the same plan with the registry's\n"
                     "     'floor' controller (same nodes and messages, no DER computation).\n"
                     "scale: ac-ring in process at M = 5, 50, 500 (15, 150, 1500 DERs), each in a fresh\n"
                     "     process: step time, real-time factor, set-up time, peak RSS, cost exponent.\n"
                     "memory: a long in-process ac-ring run (default M = 500, 300 s simulated) in a\n"
                     "     fresh process: resident memory sampled during the steps, and its peak.\n"
                     "netns: the hosts tests' emulated network (root): round trips over a plain link\n"
                     "     and a 5 ms relay, and the frames per second one relay forwards.\n"
                     "link: the quantum links' simulation: CPU time of one block-level block of 1e10\n"
                     "     pulses, the per-pulse path's pulses per CPU second, 40 GHz links for 30 s.\n"
                     "soak: resident memory of every process of a 600 s ROS run across three hosts\n"
                     "     (network namespaces, root), sampled every 10 s, without faults and under\n"
                     "     chaos (qsdc chaos's schedule, --seed): RSS at 60 s and 600 s, growth after\n"
                     "     the warm-up (120 s after each process's start) against 5 MB; samples (CSV,\n"
                     "     JSON) and a plot into --out.\n"
                     "keys: ac-step-load with qsdc-keyed in process, 10 s: CPU per step with the stream\n"
                     "     keys and with one-time pads (key_mode=otp), with and without check pairs; one\n"
                     "     Wegman-Carter tag against one HMAC.\n"
                     "The benchmarks are testbed/bench.py of the source tree: run them from a checkout.")
    p.add_argument("what", choices=["quantum", "grid", "ros", "scale", "memory", "soak", "netns", "link", "keys"])
    p.add_argument("--t-end", type=real(above=0), help=f"grid: simulated seconds (default 60); ros: simulated "
                                                      f"seconds per run (default {T_END:g}); scale: "
                                                      f"per size (default {T_END:g}); keys: default 10; memory: "
                                                      f"simulated seconds (default {LONG_T_END:g}); soak: seconds "
                                                      f"of each run (real time, default {SOAK_T_END:g})")
    p.add_argument("--microgrids", type=whole(3), default=500, help="memory: M of the ac-ring run (default 500)")
    p.add_argument("--ros", action="store_true",
                   help="memory: a long ROS run instead (default ac-plug-and-play, 300 s, all DERs in one process "
                        "unless --ders-per-process): every process's resident memory")
    p.add_argument("--executor", choices=["events", "single"], default=DEFAULTS.executor,
                   help="ros: executor of the nodes")
    p.add_argument("--ders-per-process", type=whole(1), default=DEFAULTS.ders_per_process, metavar="N",
                   help=f"ros: DER nodes composed into one process (default {DEFAULTS.ders_per_process}; 15 puts all "
                        f"of ac-step-load's in one)")
    p.add_argument("--compose", action="append", metavar="NAME=NODES",
                   help="ros: one process for NODES, e.g. lockstep=plant,der1-15 (as qsdc plan --compose)")
    p.add_argument("--scenario", default="ac-step-load", help="grid, ros: the scenario (default ac-step-load)")
    p.add_argument("--plan", help="ros, soak: measure this plan file instead (its t_end is replaced by --t-end); a "
                                  "plan over several hosts runs them in network namespaces on this machine (root)")
    p.add_argument("--delay", type=real(low=0), default=0.0, metavar="MS",
                   help="ros, several hosts: one-way delay between every two hosts (ms)")
    p.add_argument("--loss", type=real(low=0, high=1), default=0.0, metavar="P",
                   help="ros, several hosts: probability that a frame between two hosts is lost")
    p.add_argument("--faults", choices=["none", "chaos", "both"], default="both",
                   help="soak: the run without faults, the run under chaos, or both one after the other (default)")
    p.add_argument("--seed", type=whole(0), default=5, metavar="S", help="soak: seed of the chaos schedule (default 5)")
    p.add_argument("--out", default="soak", metavar="DIR",
                   help="soak: where the runs, soak.csv, soak.json and soak.png go (default ./soak)")
    p.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    p.set_defaults(func=cmd_bench)


#: per command of this module, what gives its parser its description, arguments and function
ARGUMENTS = {"bench": _bench_arguments}
