"""The ``phase-ring`` family: N quantum nodes on a ring, every node pinned to one target.

The nodes repeat the initial states of a template phase scenario (``three-node``:
phi(0) = 0, pi/8, pi/2 and the paper's first-step theta = 1.96, 1.49, 2.07 rad)
around the ring, node k taking template node ((k - 1) mod P) + 1, and share its
target phase. With N = 3 the ring is the complete graph, so the ring is the
template itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..schema.errors import ScenarioError
from ..schema.events import parse_mixing_event
from ..schema.phase import PhaseNode, PhaseSpec
from ..schema.reader import Section, load_yaml
from ..schema.settings import RunSettings, about, documented
from .loader import MAX_DERS, load_scenario, resolve_scenario_path


@documented
@dataclass(frozen=True, kw_only=True)
class PhaseRingSettings(RunSettings):
    """The settings of a ``phase-ring`` run: a run's, and the ring's size."""

    nodes: int = field(metadata=about("ring_size", "quantum nodes N on the ring", bounds=(3, MAX_DERS)))


def ring_edges(n: int) -> tuple[tuple[int, int], ...]:
    """The undirected edges (i, i+1) and (1, n) of a ring of nodes 1..n, sorted."""
    return tuple(sorted({(min(k, k % n + 1), max(k, k % n + 1)) for k in range(1, n + 1)}))


def parse_phase_ring_spec(top: Section, settings: PhaseRingSettings) -> PhaseSpec:
    """A ``phase-ring`` scenario: ``template`` (a phase scenario), N = ``settings.nodes``, mixing ``events``."""
    top.unknown_keys({"name", "title", "paper", "kind", "controllers", "settings", "template", "events", "fiber_km"})
    try:
        path = resolve_scenario_path(top.text("template"))
    except ScenarioError as exc:
        raise top.error("template", exc.problem) from None
    # its kind before it loads: a family as the template would load itself, or its own template, for ever
    kind = Section(load_yaml(path, "scenario file") or {}, str(path)).raw("kind", None)
    if kind != "phase":
        raise top.error("template", f"{path} is a {kind!r} scenario; the template must be a phase one")
    template = load_scenario(str(path))
    pattern = template.spec.nodes
    n = settings.nodes
    nodes = tuple(PhaseNode(k, pattern[(k - 1) % len(pattern)].phase0, pattern[(k - 1) % len(pattern)].theta0)
                  for k in range(1, n + 1))
    ids = list(range(1, n + 1))
    events = []
    for event in top.sections("events"):
        event.text("type", ("mixing",))
        events.append(parse_mixing_event(event, ids))
    return PhaseSpec(nodes, ring_edges(n), template.spec.target_phase, tuple(events))
