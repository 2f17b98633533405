"""The options of a run plan beyond its scenario, controller and settings, with their defaults: one place for
what ``qsdc plan`` / ``qsdc run --engine ros`` offer, what :func:`~qsdc_ros.plan.build_plan` takes and what a plan
file leaves out. No ROS."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import Any


@dataclass(frozen=True)
class PlanOptions:
    """How a ROS run of a scenario is laid out, attacked and timed.

    The fields are in the order of the command line's options; the ones without an option of
    ``qsdc run`` come last. :func:`~qsdc_ros.plan.build_plan` checks the values against the scenario.

    Attributes
    ----------
    ders_per_process : int
        DER nodes composed into one process (1: a process per DER), per host in DER id order.
    compose : sequence of str, optional
        ``NAME=NODES`` per process that composes the nodes named (e.g. ``lockstep=plant,der1-15``); the DERs not
        named are grouped by ``ders_per_process``, every other node not named gets a process of its own.
    executor : {"events", "single"}
        The rclpy executor of every process.
    lifecycle : bool
        The nodes offer the standard lifecycle_msgs services (``ros2 lifecycle``, ``qsdc lifecycle``), and the
        DERs a plug topic to the plant: a DER deactivated mid-run leaves the grid and rejoins on activate.
        Without, the nodes are managed as well, by their process only (no services: fewer endpoints to discover).
    eavesdropper : bool
        Tap the links (all, or ``links``) and record what passes to the bag ``eve``.
    recorder : bool
        Record measurements, commands, plant state, /clock and /diagnostics to the bag ``run``.
    links : str, optional
        The links the eavesdropper taps, e.g. ``"1-2,3>4"`` (default all).
    realtime : bool
        Pace the lockstep to the wall clock.
    timeout : float
        How long the plant waits for a DER's answer to a step before it counts as disconnected (s).
    startup_timeout : float
        How long the plant waits for every node to be ready before it gives up (s).
    keystore : str, optional
        Path of the per-link HMAC keys; every DER signs and checks its packets.
    attack : str, optional
        ``forge:I>J[:PHASE]`` (phase in rad) or ``replay:I>J[:LAG]`` (lag in steps): a forger node on that link.
    intercept_resend : bool
        The eavesdropper taps every link and forwards each packet on the topic its receiver reads: measured and
        resent by ``attacker`` on ``intercept_links`` for a ``fraction`` of the packets, untouched otherwise.
    attacker : {"measure", "estimate"}
        With ``intercept_resend``: one measurement per twin, or the optimal two-copy estimate resent as
        identical twins.
    intercept_links : str, optional
        With ``intercept_resend``: the attacked links, e.g. ``"1>2"`` (default all).
    fraction : float
        With ``intercept_resend``: the share of those links' packets she takes, in (0, 1].
    foxglove : str, optional
        ``[HOST:]PORT``: the recorder also serves what it records live to Foxglove (a WebSocket server there).
    neighbour_timeout : float
        How long a DER waits for a neighbour's packet before it steps without it (s).
    hosts : sequence of str, optional
        ``NAME[@ADDRESS]=NODES`` per host (nodes not named go to the first host); one host ``local`` by default.
    discovery : str, optional
        ``localhost``, ``subnet`` or ``peers:ADDR;ADDR``; default ``localhost`` for one host, ``subnet`` for more.
    domain_id : int, optional
        ROS domain; None lets ``qsdc run`` pick a free one on this host. A plan for several hosts gets one
        (a random id 1-100), since every host must use the same.
    output : str, optional
        The run's output folder every host writes to by default.
    run_id : str, optional
        Default: fresh random hex.
    """

    ders_per_process: int = 1
    compose: Sequence[str] | None = None
    executor: str = "events"
    lifecycle: bool = True
    eavesdropper: bool = True
    recorder: bool = True
    links: str | None = None
    realtime: bool = False
    timeout: float = 2.0
    startup_timeout: float = 120.0
    keystore: str | None = None
    attack: str | None = None
    intercept_resend: bool = False
    attacker: str = "measure"
    intercept_links: str | None = None
    fraction: float = 1.0
    foxglove: str | None = None
    neighbour_timeout: float = 1.0
    hosts: Sequence[str] | None = None
    discovery: str | None = None
    domain_id: int | None = None
    output: str | None = None
    run_id: str | None = None

    def with_changes(self, **changes: Any) -> PlanOptions:
        """A copy with ``changes`` (field name -> value); TypeError naming an unknown field."""
        unknown = sorted(set(changes) - {f.name for f in fields(self)})
        if unknown:
            raise TypeError(f"unknown plan option {', '.join(unknown)}; the options are those of PlanOptions")
        return replace(self, **changes)

    def changed(self) -> list[str]:
        """The fields that differ from their defaults, in field order."""
        return [f.name for f in fields(self) if getattr(self, f.name) != getattr(DEFAULTS, f.name)]


#: every option at its default
DEFAULTS = PlanOptions()
