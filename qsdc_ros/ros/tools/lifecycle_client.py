"""``qsdc lifecycle``: the state of a running node of a plan, or a transition of it, through the standard
``lifecycle_msgs`` services every plan node offers (``/qsdc_<name>/get_state``, ``/qsdc_<name>/change_state``),
as ``ros2 lifecycle get|set`` would (ros2cli is not among the PyPI wheels)."""

from __future__ import annotations

import os

import rclpy
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.client import Client

from ...plan.model import RunPlan
from ..nodes.runtime import LIGHT_NODE, init_context, make_executor, shutdown, spin_until
from ..transport.discovery import discovery_environment

#: the transitions an operator asks for by name (lifecycle_msgs/msg/Transition labels)
TRANSITIONS = ("activate", "deactivate", "shutdown")
#: the states each transition starts from
FROM = {"activate": ("inactive",), "deactivate": ("active",), "shutdown": ("unconfigured", "inactive", "active")}


class LifecycleError(RuntimeError):
    """The node was not found, did not answer, or refused the transition (the message says which)."""


class LifecycleClient:
    """Service clients for the lifecycle of the nodes of ``plan``, in its ROS domain.

    Parameters
    ----------
    plan : RunPlan
    wait_s : float
        How long (s) to wait for a node's service to be discovered and for its answer.
    """

    def __init__(self, plan: RunPlan, wait_s: float = 30.0):
        if not plan.ros.lifecycle:
            raise LifecycleError("the plan's nodes offer no lifecycle services (it was made with --no-lifecycle)")
        os.environ.update(discovery_environment(plan))
        self.plan, self.wait_s = plan, wait_s
        self.types = {"get_state": GetState, "change_state": ChangeState}
        self.ctx = init_context(domain_id=plan.ros.domain_id)
        self.node = rclpy.create_node("qsdc_lifecycle_client", context=self.ctx, **LIGHT_NODE)
        self.executor = make_executor(self.ctx, "single")
        self.executor.add_node(self.node)
        self.clients: dict[tuple[str, str], Client] = {}

    def _call(self, name: str, service: str, request):
        if name not in self.plan.nodes:
            raise LifecycleError(f"no node {name!r} in the plan; nodes: {', '.join(list(self.plan.nodes)[:8])} ...")
        key = (name, service)
        if key not in self.clients:
            self.clients[key] = self.node.create_client(self.types[service], f"/qsdc_{name}/{service}")
        client = self.clients[key]
        if not client.wait_for_service(timeout_sec=self.wait_s):
            raise LifecycleError(f"node {name} does not answer on /qsdc_{name}/{service} within {self.wait_s:g} s "
                                 f"(is the run on, in ROS domain {self.plan.ros.domain_id}?)")
        future = client.call_async(request)
        if not spin_until(self.executor, future.done, self.wait_s):
            raise LifecycleError(f"node {name} did not answer {service} within {self.wait_s:g} s")
        return future.result()

    def state(self, name: str) -> str:
        """The lifecycle state of node ``name``: ``unconfigured``, ``inactive``, ``active`` or ``finalized``."""
        return self._call(name, "get_state", self.types["get_state"].Request()).current_state.label

    def change(self, name: str, transition: str) -> str:
        """Ask node ``name`` for ``transition`` (one of :data:`TRANSITIONS`); its state after it. LifecycleError
        when it refused (its log says why)."""
        if transition not in TRANSITIONS:
            raise LifecycleError(f"unknown transition {transition!r}; the transitions are {', '.join(TRANSITIONS)}")
        before = self.state(name)
        if before not in FROM[transition]:
            raise LifecycleError(f"node {name} is {before}: no {transition} from there (only from "
                                 f"{' or '.join(FROM[transition])})")
        request = self.types["change_state"].Request()
        request.transition = Transition(label=transition)
        if not self._call(name, "change_state", request).success:
            raise LifecycleError(f"node {name} refused {transition} (it is {self.state(name)}; its log says why)")
        return self.state(name)

    def close(self) -> None:
        shutdown(self.ctx, self.executor, self.node)
