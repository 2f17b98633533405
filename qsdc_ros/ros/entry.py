"""``main()`` of each qsdc_ros process: ``qsdc der``, ``qsdc plant``, ``qsdc eavesdropper``, ``qsdc recorder``.

Each follows ros2/demos: init a context, build the node, spin, and tear down
in ``finally``. Options given as flags become ROS parameter overrides; the
rest of the command line after ``--ros-args`` goes to rclpy, so
``--ros-args -p der_id:=3`` and ``--ros-args --params-file der.yaml`` work.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rclpy.parameter import Parameter

from ..engine.factory import UnsupportedController, communication_edges
from ..scenario.graph import parse_links
from ..scenario import ScenarioError
from .node_main import StopFlag, init_context, make_executor, shutdown

EXIT_CONFIG = 2
EXIT_TIMEOUT = 3


def _overrides(**values) -> list[Parameter]:
    out = []
    for name, value in values.items():
        if value is None or value == [] or value == "":
            continue
        out.append(Parameter(name, value=value))
    return out


def _fail(what: str, exc: Exception) -> int:
    print(f"qsdc {what}: error: {exc}", file=sys.stderr, flush=True)
    return EXIT_CONFIG


def _serve(what: str, args, ros_args: list[str], build) -> int:
    """init, build the node, spin until SIGINT/SIGTERM, report, tear down (the ros2/demos shape)."""
    ctx = init_context(ros_args)
    stop = StopFlag()
    node = executor = None
    try:
        node = build(ctx)
        executor = make_executor(ctx, args.executor)
        executor.add_node(node)
        while not stop.stopped:
            executor.spin_once(timeout_sec=0.1)
        if hasattr(node, "finish"):  # deliver what is in flight (DER) / record what is queued (recorders)
            node.finish(executor)
        if hasattr(node, "report"):
            node.report()
        return 0
    except (ScenarioError, UnsupportedController, ValueError) as exc:
        return _fail(what, exc)
    finally:
        if hasattr(node, "close"):
            node.close()
        shutdown(ctx, executor, node)


def der_main(args, ros_args: list[str]) -> int:
    from .der_node import DerNode

    return _serve("der", args, ros_args, lambda ctx: DerNode(
        ctx, _overrides(scenario=args.scenario, der_id=args.der_id, controller=args.controller, settings=args.set,
                        neighbour_timeout=args.neighbour_timeout, skeleton=args.skeleton or None,
                        keystore=args.keystore, listen_prefix=args.listen_prefix,
                        recorded=args.recorded or None, tapped_links=args.tapped_links,
                        attacked_links=args.attacked_links),
        name=f"qsdc_der{args.der_id}" if args.der_id else None))


def plant_main(args, ros_args: list[str]) -> int:
    from .plant_node import PlantNode, print_progress

    ctx = init_context(ros_args)
    stop = StopFlag()
    node = executor = None
    try:
        node = PlantNode(ctx, _overrides(scenario=args.scenario, controller=args.controller, settings=args.set,
                                         timeout=args.timeout, realtime=args.realtime or None, expect=args.expect,
                                         out=args.out, skeleton=args.skeleton or None,
                                         recorded=args.recorded or None))
        executor = make_executor(ctx, args.executor)
        executor.add_node(node)
        result = node.run(executor, stop, print_progress)
        if result is None:
            return 130
        if node.out and not node.skeleton:
            outdir = Path(node.out)
            result.write(outdir)
            result.plot(outdir)
            print(f"wrote {outdir}/summary.json", flush=True)
        return 0
    except (ScenarioError, UnsupportedController, ValueError) as exc:
        return _fail("plant", exc)
    except TimeoutError as exc:
        print(f"qsdc plant: error: {exc}", file=sys.stderr, flush=True)
        return EXIT_TIMEOUT
    finally:
        shutdown(ctx, executor, node)


def recorder_main(args, ros_args: list[str], eavesdropper: bool) -> int:
    from ..engine.factory import der_ids
    from ..scenario.loader import load_scenario
    from . import topics
    from ..scenario.loader import parse_assignments as parse_settings
    from .recorder_node import RecorderNode

    what = "eavesdropper" if eavesdropper else "recorder"

    def build(ctx):
        scenario = load_scenario(args.scenario, parse_settings(args.set))
        controller = args.controller or scenario.controllers[0]
        edges = communication_edges(scenario)
        if not eavesdropper:
            wanted = topics.run_topics(der_ids(scenario))
        elif controller == "none":
            wanted = []
        else:
            classical = controller == "dapi"
            chosen = parse_links(args.links, edges)
            make = topics.classical_topic if classical else topics.channel_topic
            kind = "qsdc_msgs/msg/ClassicalPacket" if classical else "qsdc_msgs/msg/ChannelPacket"
            wanted = topics.link_topics(edges, classical) if chosen is None else \
                sorted((make(i, j), kind) for i, j in chosen)
        intercept = bool(eavesdropper and args.intercept_resend)
        metadata = {"scenario": scenario.name, "scenario_yaml": Path(scenario.source).read_text(),
                    "controller": controller, "seed": scenario.settings["seed"], "dt": scenario.settings["dt"],
                    "t_end": scenario.settings["t_end"], "settings": json.dumps(parse_settings(args.set)),
                    "role": what, "intercept_resend": str(intercept)}
        attacked = parse_links(getattr(args, "attacked_links", None), edges) or []
        writers = {topics.channel_topic(i, j): 2 for i, j in attacked}  # the DER and the forger
        node = RecorderNode(ctx, f"qsdc_{what}", args.out, wanted, metadata, what, expected_writers=writers)
        if intercept:
            if controller not in ("qsdc", "qdc", "qsdc-keyed"):
                raise ValueError("intercept-resend needs quantum links")
            node.enable_intercept_resend(scenario.settings["seed"])
        return node

    return _serve(what, args, ros_args, build)


def forger_main(args, ros_args: list[str]) -> int:
    from ..scenario.loader import load_scenario
    from ..scenario.loader import parse_assignments as parse_settings
    from .forger_node import ForgerNode

    def build(ctx):
        edges = communication_edges(load_scenario(args.scenario, parse_settings(args.set)))
        (source, destination), = parse_links(args.link.replace("-", ">"), edges)
        return ForgerNode(ctx, args.kind, source, destination, phase=args.phase, lead=args.lead, lag=args.lag)

    return _serve("forger", args, ros_args, build)
