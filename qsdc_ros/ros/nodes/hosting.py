"""Plan nodes hosted by one OS process: one context and executor for all, the lockstep, the way out in order.

:func:`host` is the body of every node process's ``main()`` (``qsdc_process``
and ``qsdc_der|plant|eavesdropper|recorder|forger``), in the shape of
ros2/demos: init a context, build the nodes, spin, and tear down in
``finally``. A process that hosts the plant runs the lockstep and writes the
run's outputs; every other process spins until SIGINT/SIGTERM. On the way out
each node finishes in the run's stop order (attackers, then DERs and the plant,
recorders last): a DER handles the packets already queued, a recorder records
its backlog, then files are closed. Every node is a lifecycle node
(:mod:`.plan_node`): the process configures and activates it once built, and
deactivates and shuts it down once its stage is done.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from functools import partial
from pathlib import Path

from ...engine.factory import UnsupportedController
from ...plan.model import STOP_STAGE
from ...scenario import ScenarioError
from ..transport.discovery import discovery_environment
from .command import NodeCommand
from .plan_node import PlanNode
from .runtime import (
    StopFlag,
    init_context,
    make_executor,
    shutdown,
    spin_until_quiet,
    start_releasing_memory,
    wait_for_acks,
)
from .stdout_lines import PLANT_GONE, PLANT_HEARD, RUN_END_PREFIX, print_progress

EXIT_CONFIG = 2
EXIT_TIMEOUT = 3
EXIT_INTERRUPTED = 130
#: how long (s) a stage of a process waits for its readers' acknowledgements on the way out once none came, and
#: at most in all (the launcher sends SIGKILL STOP_GRACE_S after SIGINT): a recorder that fell behind and dropped
#: datagrams is sent them again while the writers wait, and leaving earlier loses them from its bag for good
ACK_IDLE_S, ACK_LIMIT_S = 6.0, 40.0


def host(command: NodeCommand, classes: Mapping[str, type[PlanNode]]) -> int:
    """Host the nodes of ``command`` in this process until the run is done or a signal stops it; exit status.

    Parameters
    ----------
    command : NodeCommand
        The plan, the nodes to build (one executor for all of them), the output folder and the ROS arguments.
    classes : mapping of str to type
        The node class of each role hosted (a :class:`~.plan_node.PlanNode`; its ``from_plan`` builds it).

    Returns
    -------
    int
        0 on success, 2 for a broken plan or scenario, 3 when the plant's start-up timed out, 130 if stopped
        before the plant finished.
    """
    plan, names, out_dir = command.plan, command.names, command.out
    os.environ.update(discovery_environment(plan))
    me = f"qsdc {names[0] if len(names) == 1 else 'process'}"
    try:
        ctx = init_context(list(command.ros_args), domain_id=plan.ros.domain_id)
    except ValueError as exc:
        print(f"{me}: error: {exc}", file=sys.stderr, flush=True)
        return EXIT_CONFIG
    stop = StopFlag()
    releasing = start_releasing_memory()  # memory flat through faults (see runtime.py)
    nodes, executor, status = [], None, 0
    try:
        scenario = plan.load_scenario()
        for name in names:
            nodes.append(classes[plan.node(name).role].from_plan(ctx, plan, name, out_dir, scenario,
                                                                resume=command.resume))
        executor = make_executor(ctx, plan.ros.executor)
        for node in nodes:
            node.trigger_configure()
            node.trigger_activate()
            executor.add_node(node)
        plant = next((n for n in nodes if n.spec.role == "plant"), None)
        if plant is not None:
            status = run_lockstep(plant, executor, stop, out_dir)
        if plant is None or len(nodes) > 1:
            spin_and_listen(executor, nodes, stop, tell=plant is None)
        finish(executor, nodes)
        return status
    except (ScenarioError, UnsupportedController, ValueError) as exc:
        print(f"{me}: error: {exc}", file=sys.stderr, flush=True)
        return EXIT_CONFIG
    except TimeoutError as exc:
        print(f"qsdc plant: error: {exc}", file=sys.stderr, flush=True)
        return EXIT_TIMEOUT
    finally:
        for node in nodes:
            node.close()
        shutdown(ctx, executor, nodes)
        if releasing is not None:
            releasing.set()


def run_lockstep(plant, executor, stop: StopFlag, out_dir) -> int:
    """Run the plant's lockstep and write the run's outputs into ``out_dir`` (if given); then print the run's
    end for the launcher. 0, or 130 when a signal stopped it."""
    try:
        result = plant.run(executor, stop, print_progress)
        status = EXIT_INTERRUPTED if stop.stopped else 0
        if result is not None and out_dir is not None:
            result.write(Path(out_dir))
            result.plot(Path(out_dir))
            print(f"wrote {out_dir}/summary.json", flush=True)
        return status
    finally:
        if plant.end is not None:  # after the outputs: the launcher stops the run when it reads this
            print(RUN_END_PREFIX + plant.end.dumps(), flush=True)


def spin_and_listen(executor, nodes, stop: StopFlag, tell: bool) -> None:
    """Spin until a stop signal; with ``tell``, say on stdout what the nodes hear of the plant, for this host's
    launcher: ``qsdc: plant heard`` once a node matched its run-end writer, ``qsdc: plant gone`` if it lost it
    with no end announced, and the run's end (:data:`RUN_END_PREFIX`) once a node heard it."""
    listeners = [n for n in nodes if n.hears_the_plant() is not None]
    heard = told = False
    while not stop.stopped:
        executor.spin_once(timeout_sec=0.1)
        if not tell or not listeners or told:
            continue
        end = next((n.run_end for n in listeners if n.run_end is not None), None)
        if end is not None:
            print(RUN_END_PREFIX + end.dumps(), flush=True)
            told = True
            continue
        now = any(n.hears_the_plant() for n in listeners)
        if now != heard:
            print(PLANT_HEARD if now else PLANT_GONE, flush=True)
            heard = now


def _last_activity(group: list[PlanNode]) -> float:
    return max(n.last_activity() for n in group)


def _busy(group: list[PlanNode]) -> bool:
    return any(n.busy() for n in group)


def finish(executor, nodes) -> None:
    """Take the nodes out in the run's stop order: each stage handles what already reached it (a DER its
    queued packets, a recorder its backlog) until its input falls quiet, then finishes (waits for the
    acknowledgements of what it sent) and reports."""
    for node in nodes:
        node.leaving = True
        node.stopping()
    for stage in sorted({STOP_STAGE[n.spec.role] for n in nodes}):
        group = [n for n in nodes if STOP_STAGE[n.spec.role] == stage]
        quiet, limit = max(n.QUIET_S for n in group), max(n.DRAIN_LIMIT_S for n in group)
        if not spin_until_quiet(executor, partial(_last_activity, group), quiet, limit, busy=partial(_busy, group)):
            for n in group:
                n.get_logger().warning(f"still receiving after {limit:g} s of shutdown; going anyway")
        # every node's complete counts first: a final status may wait a writer's heartbeat period (3 s) for its
        # acknowledgement, and so those waits overlap instead of adding up node after node
        for n in group:
            n.publish_diagnostics(final=True)
        for n in group:
            n.finish(executor)
        # one wait for the whole stage, every node's publishers at once: a reader that is behind holds up only
        # its own writers, and the last node of fifty waits as long as the first
        late = {id(pub) for pub in wait_for_acks([p for n in group for p in n.acked_publishers()], ACK_IDLE_S,
                                                 limit_s=ACK_LIMIT_S)}
        for n in group:
            for pub in n.acked_publishers():
                if id(pub) in late:
                    n.get_logger().warning(f"not every reader acknowledged {pub.topic_name} before shutdown")
            n.report()
            n.take_down()
