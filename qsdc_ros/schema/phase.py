"""The phase scenarios: N quantum nodes on a graph pinned to one target phase."""

from __future__ import annotations

from dataclasses import dataclass

from .events import MixingEvent, parse_mixing_event
from .graph import check_connected, parse_edges
from .reader import Section
from .settings import RunSettings


@dataclass(frozen=True)
class PhaseNode:
    """Initial state of one quantum node: phase0 and optional first-step theta (rad)."""

    der_id: int
    phase0: float
    theta0: float | None = None


@dataclass(frozen=True)
class PhaseSpec:
    """Nodes, communication graph, target phase (rad) and mixing events of a phase scenario."""

    nodes: tuple[PhaseNode, ...]
    edges: tuple[tuple[int, int], ...]
    target_phase: float
    mixing: tuple[MixingEvent, ...]

    @property
    def ids(self) -> list[int]:
        """Node ids, in file order."""
        return [n.der_id for n in self.nodes]


def parse_phase_spec(top: Section, settings: RunSettings | None = None) -> PhaseSpec:
    """Read the nodes (initial phases, rad), the communication graph, the target phase (rad) and mixing events."""
    top.unknown_keys({"name", "title", "paper", "kind", "controllers", "settings", "target_phase", "nodes", "edges",
                      "events", "fiber_km"})
    nodes_section = top.section("nodes")
    nodes = []
    for der_id in nodes_section.data:
        if isinstance(der_id, bool) or not isinstance(der_id, int) or der_id < 1:
            raise nodes_section.error(der_id, "node ids are whole numbers from 1")
        node = nodes_section.section(der_id)
        node.unknown_keys({"phase0", "theta0"})
        nodes.append(PhaseNode(der_id, node.quantity("phase0", "angle"), node.quantity("theta0", "angle", None)))
    if not nodes:
        raise top.error("nodes", "a phase scenario needs at least one node")
    ids = [n.der_id for n in nodes]
    edges = parse_edges(top, "edges", ids)
    check_connected(top, "edges", ids, edges)
    events = []
    for event in top.sections("events"):
        kind = event.text("type", ("mixing",))
        if kind == "mixing":
            events.append(parse_mixing_event(event, ids))
    return PhaseSpec(tuple(nodes), edges, top.quantity("target_phase", "angle"), tuple(events))
