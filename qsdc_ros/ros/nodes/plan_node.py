"""A node whose topics, and what it waits for before it is ready, come from the run plan.

Readiness is counted on both sides of every topic: a publisher is matched once
it has every reader node the plan lists, a subscription once it has every
writer node. A DDS reader drops data from a writer it has not discovered yet,
and the writer resends only after its next heartbeat, seconds later, so a node
that announced ready too early could miss a step. Topics of the kinds
``UNGATED_KINDS`` (the latched announcements, the periodic ``/diagnostics``)
are left out of readiness: a late reader still gets what matters.

A node the plan lists as a writer of the diagnostics topic publishes its
:meth:`PlanNode.status` there once a second (:mod:`.diagnostics`).

Every plan node is a managed (lifecycle) node. Built from its plan, it holds
its endpoints: configuring it has nothing more to do, and its process
configures and activates it at once (:func:`.hosting.host`), and deactivates
and shuts it down on the way out. With the plan's ``ros.lifecycle`` it offers
the standard ``lifecycle_msgs`` services (``/qsdc_<name>/change_state``, ...),
so an operator can deactivate a node of a running network: a DER then leaves
the grid as a plug-and-play unplug and rejoins when activated again
(:meth:`PlanNode.leave`, :meth:`PlanNode.rejoin`); the plant pauses its
lockstep; a recorder refuses (it records the whole run). Cleanup is refused:
a plan node's endpoints are its plan's.
"""

from __future__ import annotations

from typing import Any

from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from std_msgs.msg import String

from ...plan.model import UNGATED_KINDS, RunPlan, TopicSpec
from ...plan.run_end import RunEnd
from ..transport.message_types import message_class
from ..transport.qos import NEWEST, PROFILES, READER_PROFILES, RECORDING
from .diagnostics import Diagnostics, Status
from .runtime import LIGHT_NODE, unmatched


class PlanNode(LifecycleNode):
    """Base of every qsdc_ros node: its endpoints from ``plan``, its readiness from their matches, its lifecycle.

    Parameters
    ----------
    context : rclpy.context.Context
    plan : RunPlan
    name : str
        The node's name in the plan (its ROS name is ``qsdc_<name>``).
    """

    def __init__(self, context, plan: RunPlan, name: str, **node_options):
        super().__init__(f"qsdc_{name}", context=context, enable_communication_interface=plan.ros.lifecycle,
                         **{**LIGHT_NODE, **node_options})
        self.plan, self.plan_name = plan, name
        #: the node does its job (lifecycle state ``active``); ``activations`` counts how often it became so, and
        #: ``leaving`` is set when its run ends (a deactivation then is the way out, not a leave)
        self.active, self.activations, self.leaving = False, 0, False
        self.spec = plan.node(name)
        self._expected_readers: list = []
        self._expected_writers: list = []
        self.ready = False
        ready = [t for t in plan.writes(name) if t.kind == "ready"]
        self._ready_pub = self.publisher(ready[0]) if ready else None
        #: the run's end (a RunEnd) once the plant announced it, for a node the plan lists as its reader
        # gated at the plant's end only: its publisher must have matched this reader before the first step (then
        # the latched end reaches it, and the plant waits for its acknowledgement on the way out); a node alone
        # (a test's stand-ins around it) does not wait for a plant
        self.run_end: RunEnd | None = None
        self._run_end_sub: Any = None
        for topic in plan.reads(name):
            if topic.kind == "run_end":
                self._run_end_sub = self.subscription(topic, self._on_run_end, gated=False)
        self.diagnostics = None
        diagnostics = [t for t in plan.writes(name) if t.kind == "diagnostics"]
        if diagnostics:
            self.diagnostics = Diagnostics(self, self.publisher(diagnostics[0]))

    @classmethod
    def from_plan(cls, context, plan: RunPlan, name: str, out_dir, scenario, resume: bool = False) -> PlanNode:
        """The node ``name`` of ``plan`` as a process hosts it: ``out_dir`` is the run's output folder (or None),
        ``scenario`` the plan's, already loaded; ``resume`` when its process is restarted in a run (recorders
        then add to their bags)."""
        return cls(context, plan, name, scenario=scenario)  # the subclasses' scenario parameter

    def publisher(self, topic: TopicSpec):
        """A publisher of ``topic`` with the type and QoS the plan gives it (from the topic catalogue,
        :mod:`qsdc_ros.plan.topics`); readiness waits for every reader node the plan lists."""
        pub = self.create_publisher(message_class(topic.type), topic.name, PROFILES[topic.qos])
        if topic.kind not in UNGATED_KINDS:
            self._expected_readers.append((pub, len(topic.readers)))
        return pub

    def subscription(self, topic: TopicSpec, callback, raw: bool = False, keep_all: bool = False,
                     gated: bool = True, newest: bool = False):
        """A subscription to ``topic`` with the type and QoS the plan gives it; readiness waits for every writer
        node the plan lists (unless not ``gated``, or of a kind in ``UNGATED_KINDS``).

        ``raw`` hands the callback the CDR bytes; ``keep_all`` subscribes with keep-all history (recorders: a
        reader that falls behind queues); ``newest`` keeps only the newest unread sample (a DER's measurements).
        """
        qos = RECORDING if keep_all else NEWEST if newest else READER_PROFILES[topic.qos]
        sub = self.create_subscription(message_class(topic.type), topic.name, callback, qos, raw=raw)
        if gated and topic.kind not in UNGATED_KINDS:
            self._expected_writers.append((sub, len(topic.writers)))
        return sub

    def unmatched(self) -> list[str]:
        """Topics still short of the endpoints the plan gives them (``[]`` when all are matched)."""
        return unmatched(self._expected_readers, self._expected_writers)

    def lockstep_publishers(self) -> list:
        """Every publisher that must have been acknowledged before the node goes."""
        return [pub for pub, _ in self._expected_readers]

    def check_ready(self) -> bool:
        """Announce ready on /qsdc/ready once every endpoint is matched and :meth:`prepared` says so; True once
        announced."""
        if not self.ready and not self.unmatched() and self.prepared():
            self.ready = True
            if self._ready_pub is not None:
                self._ready_pub.publish(String(data=self.plan.ready_token(self.plan_name)))
            self.on_ready()
        return self.ready

    def hears_the_plant(self) -> bool | None:
        """Whether the plant's run-end writer is matched (DDS drops it once the plant's process ends or its
        lease expires); None for a node that does not listen for the run's end."""
        return None if self._run_end_sub is None else self._run_end_sub.get_publisher_count() > 0

    def _on_run_end(self, msg: String) -> None:
        try:
            end = RunEnd.loads(msg.data)
        except ValueError as exc:
            self.get_logger().warning(f"unreadable run end ignored: {exc}")
            return
        if end.run_id == self.plan.run_id and self.run_end is None:
            self.run_end = end

    def prepared(self) -> bool:
        """Called (now and then) once every endpoint is matched, until it returns True: what the node must do
        before it announces ready (a DER's BB84 exchanges); True when there is nothing left to do."""
        return True

    def on_ready(self) -> None:
        """Called once, right after the node announced ready."""

    #: on the way out, spin until no input came for ``QUIET_S`` s (at most ``DRAIN_LIMIT_S`` s)
    QUIET_S, DRAIN_LIMIT_S = 0.2, 2.0

    def last_activity(self) -> float:
        """``time.monotonic()`` of the node's latest input (what draining on shutdown waits to fall quiet)."""
        return 0.0

    def busy(self) -> bool:
        """True while draining on shutdown should go on although the input fell quiet (a recorder whose
        writers on other hosts have not finished yet)."""
        return False

    def finish(self, executor) -> None:
        """After draining, before the node's stage waits for its acknowledgements (:meth:`acked_publishers`):
        what the node still has to do (a recorder: record its own final status)."""

    def acked_publishers(self) -> list:
        """What must be acknowledged by every reader before the node goes: a reader still behind (a recorder
        on a loaded host) would lose the samples of a writer that left. The /diagnostics publisher too: the
        final status goes out just before, and a node that left without its acknowledgement lost it on a
        loaded machine."""
        publishers = self.lockstep_publishers()
        if self.diagnostics is not None:
            publishers = [*publishers, self.diagnostics.publisher]
        return publishers

    def report(self) -> None:
        """Log what the node did (counts tests and users read)."""

    def stopping(self) -> None:
        """The stop signal came: what the node handles from now on was queued before it."""

    def close(self) -> None:
        """After the stop order, before the node is destroyed: close its files."""

    # --- lifecycle ------------------------------------------------------------------------
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Built from its plan, the node is configured: nothing more to do."""
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Refused: the node's endpoints are its plan's; shut it down instead."""
        self.get_logger().warning("cleanup refused: a plan node keeps its plan's endpoints (shut it down instead)")
        return TransitionCallbackReturn.FAILURE

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Active: the first time, as its process starts it; later, :meth:`rejoin`."""
        if self.activations and not self.leaving:
            refusal = self.rejoin()
            if refusal:
                self.get_logger().warning(f"activation refused: {refusal}")
                return TransitionCallbackReturn.FAILURE
        self.active, self.activations = True, self.activations + 1
        return super().on_activate(state)

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Inactive: on the way out of the run, or mid-run by an operator (:meth:`leave`, which may refuse)."""
        if not self.leaving:
            refusal = self.leave()
            if refusal:
                self.get_logger().warning(f"deactivation refused: {refusal}")
                return TransitionCallbackReturn.FAILURE
        self.active = False
        return super().on_deactivate(state)

    def leave(self) -> str | None:
        """Deactivated mid-run: stop doing the node's job; why it cannot (the transition fails), or None."""
        return f"a {self.spec.role} works from its run's start to its end"

    def rejoin(self) -> str | None:
        """Activated again after :meth:`leave`: resume; why it cannot, or None."""
        return None

    def take_down(self) -> None:
        """The way out of the run (its process ends): deactivate, then shut down, whatever the state."""
        self.leaving = True
        state = self._state_machine.current_state[1]
        if state == "active":
            self.trigger_deactivate()
        if self._state_machine.current_state[1] in ("unconfigured", "inactive", "active"):
            self.trigger_shutdown()

    # --- /diagnostics ---------------------------------------------------------------------
    def status(self) -> Status:
        """The node's health over the last period (see :mod:`.diagnostics` for what the levels mean)."""
        return Status(message="running")

    def final_values(self) -> dict[str, str]:
        """What only the node's final status says (its values, as text): a writer of topics with steps lists the
        steps it published on each (:func:`~qsdc_ros.ros.recording.audit.steps_key`), what the recorders check
        their bags against."""
        return {}

    def starting(self) -> str | None:
        """What the node still waits for before it can work, as a phrase (None once it works)."""
        if self.ready:
            return None
        return "waiting for " + ("; ".join(self.unmatched()) or "its readiness check")

    def publish_diagnostics(self, final: bool = False) -> None:
        """Publish the node's status now (``final``: its last, once its work is done)."""
        if self.diagnostics is not None:
            self.diagnostics.publish(final)
