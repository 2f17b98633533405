"""The ``ac-ring`` family: M microgrids in a ring, each a copy of one microgrid of a template file.

The template is an AC parameter file whose microgrids already form a ring (the
15-DER ``ac-networked-microgrid``: five microgrids of three DERs, tie lines and
communication links only between consecutive microgrids, the last back to the
first). Microgrid m of the ring (1-based) copies template microgrid
((m - 1) mod T) + 1: its DERs with their droop gains, its lines and loads, its
communication links, and the tie lines and communication links it has to the
next microgrid. With M = T the ring is the template itself.

Numbering: DER ``p`` of ring microgrid m (p = 1..D in the template's id order)
gets id (m - 1) D + p; bus ``b`` (the template microgrid's b-th bus in id order)
gets id (m - 1) B + b.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..schema.ac import AcLine, AcParameters, AcSpec, parse_ac_parameters
from ..schema.errors import ScenarioError
from ..schema.events import LoadStep, parse_grid_event, sort_events
from ..schema.params import GRID_SCENARIO_KEYS, read_yaml, resolve_params
from ..schema.reader import Section
from ..schema.settings import RunSettings, about, documented
from .loader import MAX_DERS


@documented
@dataclass(frozen=True, kw_only=True)
class AcRingSettings(RunSettings):
    """The settings of an ``ac-ring`` run: a run's, and the ring's size."""

    # at most MAX_DERS microgrids: the DER count, checked after, is the real bound
    microgrids: int = field(metadata=about("ring_size", "microgrids M in the ring (M = 5 is the paper's network)",
                                           bounds=(3, MAX_DERS)))


@dataclass(frozen=True)
class MicrogridBlock:
    """One template microgrid in local numbering (0-based DER positions and bus positions).

    Attributes
    ----------
    n_buses : int
        Buses of the microgrid.
    droop : tuple of float
        Droop gain of each DER (Hz/kW), by position.
    der_bus : tuple of int
        Local bus of each DER, by position.
    lines : tuple of (int, int, float, float)
        Lines inside the microgrid: local bus a, local bus b, resistance (Ohm), inductance (H).
    loads : tuple of (int, float, float)
        Local bus, power (W), reactive power (var) of each load.
    communication : tuple of (int, int)
        Communication links inside the microgrid, by DER position.
    ties : tuple of (int, int, float, float)
        Tie lines to the next microgrid: local bus here, local bus there, resistance (Ohm), inductance (H).
    links : tuple of (int, int)
        Communication links to the next microgrid: DER position here, DER position there.
    """

    n_buses: int
    droop: tuple
    der_bus: tuple
    lines: tuple
    loads: tuple
    communication: tuple
    ties: tuple
    links: tuple


def _error(params: AcParameters, key: str, problem: str) -> ScenarioError:
    return ScenarioError(params.source, key, f"{problem} (needed to use this file as the template of a ring)")


def ring_blocks(params: AcParameters) -> list[MicrogridBlock]:
    """Split a parameter file into its microgrids, checking that they form a ring of equal microgrids.

    Raises
    ------
    ScenarioError
        Naming the parameter file and the key: microgrids not numbered 1..T, a bus without a DER,
        microgrids of different sizes, or a tie line or communication link that does not join
        consecutive microgrids.
    """
    groups = sorted(set(params.der_microgrid.values()))
    if groups != list(range(1, len(groups) + 1)) or len(groups) < 3:
        raise _error(params, "ders", f"microgrids must be numbered 1..T with T >= 3, got {groups}")
    ders = {g: sorted(i for i in params.ids if params.der_microgrid[i] == g) for g in groups}
    bus_group: dict[int, int] = {}  # bus -> its microgrid
    for i in params.ids:
        bus = params.der_bus[i]
        if bus_group.setdefault(bus, params.der_microgrid[i]) != params.der_microgrid[i]:
            raise _error(params, f"ders.{i}.bus", f"bus {bus} holds DERs of two microgrids")
    for bus in params.bus_ids:
        if bus not in bus_group:
            raise _error(params, "lines", f"bus {bus} has no DER, so it belongs to no microgrid")
    buses = {g: sorted(b for b, h in bus_group.items() if h == g) for g in groups}
    sizes = {(len(ders[g]), len(buses[g])) for g in groups}
    if len(sizes) != 1:
        raise _error(params, "ders", "every microgrid must have the same number of DERs and of buses")
    bus_pos = {b: buses[g].index(b) for g in groups for b in buses[g]}
    der_pos = {i: ders[g].index(i) for g in groups for i in ders[g]}
    following = {g: g % len(groups) + 1 for g in groups}
    # by microgrid: (bus, bus, resistance, inductance) of its lines and of its ties to the next
    lines: dict[int, list[tuple[int, int, float, float]]] = {g: [] for g in groups}
    ties: dict[int, list[tuple[int, int, float, float]]] = {g: [] for g in groups}
    for k, line in enumerate(params.lines):
        ga, gb = bus_group[line.a], bus_group[line.b]
        values = (line.resistance, line.inductance)
        if ga == gb:
            lines[ga].append((bus_pos[line.a], bus_pos[line.b], *values))
        elif following[ga] == gb:
            ties[ga].append((bus_pos[line.a], bus_pos[line.b], *values))
        elif following[gb] == ga:
            ties[gb].append((bus_pos[line.b], bus_pos[line.a], *values))
        else:
            raise _error(params, f"lines[{k}]", f"line {line.a}-{line.b} joins microgrids {ga} and {gb}, "
                                                "which are not neighbours on the ring")
    comm: dict[int, list[tuple[int, int]]] = {g: [] for g in groups}
    links: dict[int, list[tuple[int, int]]] = {g: [] for g in groups}
    for i, j in params.communication:
        gi, gj = params.der_microgrid[i], params.der_microgrid[j]
        if gi == gj:
            comm[gi].append((der_pos[i], der_pos[j]))
        elif following[gi] == gj:
            links[gi].append((der_pos[i], der_pos[j]))
        elif following[gj] == gi:
            links[gj].append((der_pos[j], der_pos[i]))
        else:
            raise _error(params, "communication", f"link {i}-{j} joins microgrids {gi} and {gj}, "
                                                  "which are not neighbours on the ring")
    loads: dict[int, list[tuple[int, float, float]]] = {g: [] for g in groups}
    for bus, (power, reactive) in params.loads.items():
        loads[bus_group[bus]].append((bus_pos[bus], power, reactive))
    return [MicrogridBlock(len(buses[g]), tuple(params.droop[i] for i in ders[g]),
                           tuple(bus_pos[params.der_bus[i]] for i in ders[g]),
                           tuple(lines[g]), tuple(loads[g]), tuple(comm[g]), tuple(ties[g]), tuple(links[g]))
            for g in groups]


def ring_parameters(template: AcParameters, microgrids: int) -> AcParameters:
    """The parameters of a ring of ``microgrids`` copies of the template's microgrids (see the module text).

    Parameters
    ----------
    template : AcParameters
        A parameter file whose microgrids form a ring (:func:`ring_blocks`).
    microgrids : int
        M >= 3, the number of microgrids of the ring.
    """
    blocks = ring_blocks(template)
    n_der, n_bus = len(blocks[0].droop), blocks[0].n_buses
    block_of = [blocks[m % len(blocks)] for m in range(microgrids)]
    der_id = lambda m, p: m * n_der + p + 1  # noqa: E731  (m 0-based microgrid, p 0-based position)
    bus_id = lambda m, b: m * n_bus + b + 1  # noqa: E731
    der_bus, der_mg, droop, lines, loads, comm = {}, {}, {}, [], {}, []
    for m, blk in enumerate(block_of):
        for p in range(n_der):
            der_bus[der_id(m, p)] = bus_id(m, blk.der_bus[p])
            der_mg[der_id(m, p)] = m + 1
            droop[der_id(m, p)] = blk.droop[p]
        lines += [AcLine(bus_id(m, a), bus_id(m, b), r, ind) for a, b, r, ind in blk.lines]
        for b, power, reactive in blk.loads:
            loads[bus_id(m, b)] = (power, reactive)
        comm += [(der_id(m, a), der_id(m, b)) for a, b in blk.communication]
    for m, blk in enumerate(block_of):
        nxt = (m + 1) % microgrids
        lines += [AcLine(bus_id(m, a), bus_id(nxt, b), r, ind) for a, b, r, ind in blk.ties]
        comm += [(der_id(m, a), der_id(nxt, b)) for a, b in blk.links]
    communication = tuple(sorted({(min(i, j), max(i, j)) for i, j in comm}))
    return AcParameters(
        source=template.source, frequency=template.frequency, voltage_ll=template.voltage_ll,
        filter_cutoff=template.filter_cutoff, coupling_resistance=template.coupling_resistance,
        coupling_inductance=template.coupling_inductance, pinner_gain=template.pinner_gain,
        dapi_gain=template.dapi_gain, der_bus=der_bus, der_microgrid=der_mg, droop=droop, lines=tuple(lines),
        loads=loads, communication=communication)


def _microgrid_load_step(event: Section, params: AcParameters, microgrids: int) -> list[LoadStep]:
    """``{type: load_step, at, microgrid, fraction}``: every load of one microgrid grows by ``fraction``."""
    event.unknown_keys({"type", "at", "microgrid", "fraction"})
    m = event.integer("microgrid", minimum=1)
    if m > microgrids:
        raise event.error("microgrid", f"the ring has microgrids 1..{microgrids}, got {m}")
    fraction = event.quantity("fraction", "fraction")
    if fraction <= -1.0:
        raise event.error("fraction", "a load cannot fall by 100 % or more")
    at = event.quantity("at", "time", at_least=0.0)
    buses = {params.der_bus[i] for i in params.ids if params.der_microgrid[i] == m}
    return [LoadStep(at, bus, fraction * power, fraction * reactive)
            for bus, (power, reactive) in params.loads.items() if bus in buses]


def parse_ac_ring_spec(top: Section, settings: AcRingSettings) -> AcSpec:
    """An ``ac-ring`` scenario: the template parameter file, M = ``settings.microgrids``, and its events.

    Events are those of an AC scenario (ids and buses of the ring), plus a load step on a whole
    microgrid: ``{type: load_step, at: 5 s, microgrid: 2, fraction: 10 %}`` scales every load of
    microgrid 2 (power and reactive power) by 1.1 at 5 s.
    """
    top.unknown_keys(GRID_SCENARIO_KEYS)
    params = ring_parameters(parse_ac_parameters(read_yaml(resolve_params(top))), settings.microgrids)
    events = []
    for event in top.sections("events"):
        if event.raw("type", None) == "load_step" and event.has("microgrid"):
            events += _microgrid_load_step(event, params, settings.microgrids)
        else:
            events.append(parse_grid_event(event, params.ids, params.bus_ids, "droop_ac", ac=True))
    return AcSpec(params, sort_events(events))
