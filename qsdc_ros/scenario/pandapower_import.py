"""A pandapower medium-voltage network as an islanded AC scenario of this project, written in its own YAML.

The rules (``docs/benchmark-grids.md`` gives them with the numbers of the two shipped networks):

* **Islanded at the substation.** Transformers (two- and three-winding), external grids and every bus of another
  voltage level than the DERs' (the HV side) are removed; the network's nominal voltage is the DERs' buses' one.
* **Every switch closed.** Bus-bus switches merge their buses; line switches (open tie switches included) leave
  their lines in service, so a network opened into radial feeders becomes one meshed part. After that, a part
  without generation and without load is dropped (named in the report); a part with load and no generation is
  refused.
* **DERs.** Every in-service ``sgen``, ``gen`` and ``storage`` is a droop-controlled DER of rating S_i =
  ``sn_mva``: droop n_i = :data:`DROOP_AT_RATING` / S_i (every DER reaches the same frequency drop at its own
  rating: proportional sharing) and its own coupling branch of :data:`COUPLING_R_PU` + j :data:`COUPLING_X_PU`
  per unit on S_i. A unit without a rating is refused.
* **Lines**: R, X = per-km values x length / parallel; the cables' shunt capacitance and conductance are dropped
  (the plant has none). **Loads**: constant impedance (as the plant models them) of p + jq at the nominal
  voltage, with p, q = ``p_mw``, ``q_mvar`` x ``scaling``, all scaled by one factor so that the loads' active
  power is :data:`LOAD_FRACTION` of the DERs' capacity (reactive power by the same factor).
* **Communication**: electrical distance d(i, j) = the smallest sum of line |Z| (Ohm) on a path between the two
  DERs' buses (0 at one bus). Each DER is linked to its :data:`NEAREST` nearest DERs (ties by id), plus the
  edges of the minimum spanning tree of d, so the graph is connected. ``fiber_km`` of a link = the length of
  the lines on that path (km).
* **Events**: a load step of :data:`STEP_FRACTION` of the total load at the bus of the largest load, then the
  loss of the largest DER whose rating is at most :data:`LOSS_LIMIT` of the capacity.

Pure except :func:`load_network`, which imports pandapower (``LAZY``); the written files need no pandapower.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from pathlib import Path

#: frequency drop (Hz) of every DER at its own rating: n_i = DROOP_AT_RATING / S_i (1 % of 50 Hz)
DROOP_AT_RATING = 0.5
#: coupling branch of each DER, per unit on its own rating and the nominal voltage (an inverter's filter and
#: step-up transformer)
COUPLING_R_PU, COUPLING_X_PU = 0.015, 0.15
#: the loads' active power after scaling, as a fraction of the DERs' total rating
LOAD_FRACTION = 0.5
#: the load step, as a fraction of the total (scaled) load, at the bus of the largest load
STEP_FRACTION = 0.1
#: the lost DER: the largest whose rating is at most this fraction of the total rating
LOSS_LIMIT = 0.1
#: nearest DERs (by electrical distance) each DER talks to
NEAREST = 2
#: QSDC pinner gain k (rad/Hz): k n_i S_i = 3 * 0.5 = 1.5 rad < pi/2 even at full rating (Appendix B)
PINNER_GAIN = 3.0
#: event times (s) and run length (s) of the written scenario
STEP_AT, LOSS_AT, T_END = 5.0, 15.0, 25.0

#: the built-in networks: name -> (pandapower.networks function, its keyword arguments, one-line description)
NETWORKS = {
    "cigre-mv": ("create_cigre_network_mv", {"with_der": "all"},
                 "CIGRE TF C6.04.02 medium-voltage benchmark, 20 kV, with all its DERs"),
    "mv-oberrhein": ("mv_oberrhein", {}, "MV Oberrhein, a real German 20 kV grid (pandapower.networks)"),
}


class ImportRefused(ValueError):
    """A network the importer cannot turn into a scenario; the message is one line saying why."""


@dataclass
class Der:
    """One generating unit: its pandapower table and index, name, bus (pandapower index) and rating (VA)."""

    table: str
    index: int
    name: str
    bus: int
    rating: float
    type: str = ""


@dataclass
class Line:
    """One line: pandapower index, buses (pandapower indices), R and X (Ohm), length (km), per-km values."""

    index: int
    a: int
    b: int
    r: float
    x: float
    length: float
    r_km: float
    x_km: float
    parallel: int


@dataclass
class Island:
    """The islanded network in plain numbers (SI), with what the rules removed, scaled and dropped."""

    name: str
    description: str
    frequency: float
    voltage_ll: float
    buses: list          # pandapower bus indices kept, sorted
    ders: list           # Der
    lines: list          # Line
    loads: dict          # pandapower bus -> (W, var) after scaling
    load_scale: float
    load_before: tuple   # (W, var) before scaling
    removed: list = field(default_factory=list)   # one line each: what islanding removed
    dropped: list = field(default_factory=list)   # one line each: parts and elements dropped
    parts: str = ""                               # the parts with the switches as shipped, and with all closed


def load_network(network: str):
    """The pandapower net of a built-in name (:data:`NETWORKS`) or of a pandapower JSON file."""
    try:
        import pandapower
        import pandapower.networks
    except ImportError:
        raise ImportRefused("pandapower is not installed (pip install pandapower, or the project's dev extra)") \
            from None
    if network in NETWORKS:
        function, kwargs, _ = NETWORKS[network]
        return getattr(pandapower.networks, function)(**kwargs)
    path = Path(network)
    if not path.is_file():
        raise ImportRefused(f"no network {network!r}: give {', '.join(NETWORKS)} or a pandapower JSON file")
    try:
        return pandapower.from_json(str(path))
    except Exception as exc:  # pandapower raises many kinds on a bad file
        raise ImportRefused(f"{network}: not a pandapower JSON network ({type(exc).__name__}: {exc})") from None


def _table(net, name: str):
    """The pandapower element table ``name`` (an empty list where the net has none)."""
    return net[name] if name in net and len(net[name]) else None


def _rows(table):
    """(index, row) of a pandapower table in index order; nothing for None."""
    if table is None:
        return []
    return sorted(table.iterrows(), key=lambda item: int(item[0]))


class _Union:
    """Union-find over bus indices; the smallest index represents its set."""

    def __init__(self, items):
        self.parent = {i: i for i in items}

    def find(self, i):
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def join(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)


def _number(value) -> float:
    """``value`` as a float, NaN for None or what is not a number."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def island(net, name: str, description: str = "") -> Island:
    """Apply the module's rules to a pandapower ``net``; :class:`ImportRefused` where they cannot.

    Parameters
    ----------
    net : pandapowerNet
    name : str
        The scenario's name (file names, messages).
    description : str
        One line for the files' heads.
    """
    units = _units(net, name)
    vn_kv = _der_voltage_level(net.bus, units, name)
    removed = _removed_at_the_substation(net, vn_kv)
    _refuse_unmodelled(net, name)
    kept, dropped = _kept_buses(net.bus, vn_kv)
    union, merged_note = _close_switches(net, kept)
    removed += merged_note
    lines, skipped = _lines(net, union, name)
    if skipped:
        dropped.append(f"{skipped} lines out of service, off the MV level or inside merged buses")
    ders = _ders(units, union, name)
    loads_raw = _loads_at_buses(net, union)
    shipped = _shipped_parts(net, kept, [int(row["bus"]) for _, _, row in units])
    buses, part_drops, parts_note = _the_part_with_generation(kept, union, lines, ders, loads_raw, shipped, name)
    dropped += part_drops
    loads, scale, before = _scaled_loads(loads_raw, buses, ders, name)
    return Island(name, description, float(net.f_hz), vn_kv * 1e3, buses, ders, lines, loads, scale, before,
                  removed, dropped, parts_note)


def _units(net, name: str) -> list[tuple]:
    """(table, index, row) of every in-service ``sgen``, ``gen`` and ``storage``, table by table in index order."""
    units = []
    for table_name in ("sgen", "gen", "storage"):
        for index, row in _rows(_table(net, table_name)):
            if bool(row.get("in_service", True)):
                units.append((table_name, int(index), row))
    if not units:
        raise ImportRefused(f"{name}: no generator: the network has no sgen, gen or storage in service")
    return units


def _der_voltage_level(bus_table, units, name: str) -> float:
    """The one nominal voltage (kV) of the units' buses; refused when they sit at several."""
    level = sorted({float(bus_table.at[int(row["bus"]), "vn_kv"]) for _, _, row in units})
    if len(level) != 1:
        raise ImportRefused(f"{name}: the generators sit at several voltage levels ({level} kV); "
                            "the importer takes one MV level")
    return level[0]


def _removed_at_the_substation(net, vn_kv: float) -> list[str]:
    """What islanding at the substation removes, one line each: transformers, external grids and the buses of
    another voltage level than ``vn_kv`` (kV)."""
    removed = []
    for table_name in ("trafo", "trafo3w", "ext_grid"):
        table = _table(net, table_name)
        if table is not None:
            removed.append(f"{len(table)} {table_name} ({table_name} indices {_ids(table.index)})")
    other = sorted(int(b) for b, v in net.bus.vn_kv.items() if float(v) != vn_kv)
    if other:
        removed.append(f"{len(other)} buses of another voltage level (the HV side): {_ids(other)}")
    return removed


def _refuse_unmodelled(net, name: str) -> None:
    """Refuse a network that holds elements the AC plant does not model (impedances, wards, DC lines, ...)."""
    for table_name in ("impedance", "ward", "xward", "dcline", "shunt", "motor", "asymmetric_load"):
        table = _table(net, table_name)
        if table is not None:
            raise ImportRefused(f"{name}: holds {len(table)} {table_name} element(s), which the AC plant does not "
                                "model")


def _kept_buses(bus_table, vn_kv: float) -> tuple[list[int], list[str]]:
    """The buses islanding keeps: those in service at the DERs' voltage ``vn_kv`` (kV).

    Returns
    -------
    kept : list of int
        Their pandapower indices, sorted.
    dropped : list of str
        The buses of that level out of service, in one line (none when there are none).
    """
    kept = sorted(int(b) for b, row in bus_table.iterrows()
                  if float(row.vn_kv) == vn_kv and bool(row.get("in_service", True)))
    out_of_service = sorted(int(b) for b, row in bus_table.iterrows()
                            if float(row.vn_kv) == vn_kv and not bool(row.get("in_service", True)))
    dropped = [f"{len(out_of_service)} buses out of service: {_ids(out_of_service)}"] if out_of_service else []
    return kept, dropped


def _close_switches(net, kept) -> tuple[_Union, list[str]]:
    """Every switch closed: the bus-bus switches between two ``kept`` buses merge them.

    Returns
    -------
    union : _Union
        The ``kept`` buses, each merged with those its closed switches join.
    removed : list of str
        One line saying how many switches were open and how many merge buses (none without switches).
    """
    union = _Union(kept)
    switches = _table(net, "switch")
    merged = 0
    for _, row in _rows(switches):
        if row.et == "b" and int(row.bus) in union.parent and int(row.element) in union.parent:
            union.join(int(row.bus), int(row.element))
            merged += 1
    if switches is None:
        return union, []
    opened = int((~switches.closed.astype(bool)).sum())
    return union, [f"every switch closed ({opened} of {len(switches)} were open; {merged} bus-bus switches merge "
                   "their buses)"]


def _lines(net, union: _Union, name: str) -> tuple[list[Line], int]:
    """The lines of the island: in service, between two different merged buses of ``union``.

    Returns
    -------
    lines : list of Line
        In index order, R and X (Ohm) = the per-km values x length (km) / parallel.
    skipped : int
        The lines left out: out of service, off the level, or inside a merged bus.

    Raises
    ------
    ImportRefused
        For a line with a negative R or X, or R = X = 0.
    """
    lines, skipped = [], 0
    for index, row in _rows(_table(net, "line")):
        a, b = int(row.from_bus), int(row.to_bus)
        if not bool(row.in_service) or a not in union.parent or b not in union.parent:
            skipped += 1
            continue
        a, b = union.find(a), union.find(b)
        if a == b:
            skipped += 1
            continue
        parallel = int(row.get("parallel", 1))
        length = float(row.length_km)
        r = float(row.r_ohm_per_km) * length / parallel
        x = float(row.x_ohm_per_km) * length / parallel
        if not (r >= 0 and x >= 0 and r + x > 0):
            raise ImportRefused(f"{name}: line {index} has R = {r:g} Ohm, X = {x:g} Ohm (not a line)")
        lines.append(Line(int(index), a, b, r, x, length, float(row.r_ohm_per_km), float(row.x_ohm_per_km),
                          parallel))
    return lines, skipped


def _ders(units, union: _Union, name: str) -> list[Der]:
    """A :class:`Der` of each unit, at its merged bus, rated ``sn_mva`` (VA); refused for a unit without rating."""
    ders = []
    for table_name, index, row in units:
        rating = _number(row.get("sn_mva")) * 1e6
        label = f"{table_name} {index} ({row.get('name')!s})"
        if not rating > 0:
            raise ImportRefused(f"{name}: {label} has no rating (sn_mva is {row.get('sn_mva')!r}); the droop gain "
                                "needs one")
        ders.append(Der(table_name, index, str(row.get("name")), union.find(int(row.bus)), rating,
                        str(row.get("type", "") or "")))
    return ders


def _loads_at_buses(net, union: _Union) -> dict:
    """Merged bus -> (W, var) of the in-service loads on it, ``p_mw`` and ``q_mvar`` times ``scaling``."""
    loads_raw: dict = {}
    for _, row in _rows(_table(net, "load")):
        if not bool(row.in_service) or int(row.bus) not in union.parent:
            continue
        scaling = _number(row.get("scaling", 1.0))
        bus = union.find(int(row.bus))
        p, q = loads_raw.get(bus, (0.0, 0.0))
        loads_raw[bus] = (p + float(row.p_mw) * scaling * 1e6, q + float(row.q_mvar) * scaling * 1e6)
    return loads_raw


def _the_part_with_generation(kept, union: _Union, lines, ders, loads_raw: dict, shipped, name: str):
    """The one part of the network with generation, every switch closed.

    Parameters
    ----------
    kept : list of int
        The buses kept; ``union`` merges them, ``lines`` join the merged ones.
    ders : list of Der
    loads_raw : dict of int to (float, float)
        Merged bus -> load (W, var).
    shipped : list of (int, int)
        (buses, DERs) of each part with the switches as shipped (:func:`_shipped_parts`).
    name : str
        The network's name, for the messages.

    Returns
    -------
    buses : list of int
        The merged buses of the part with generation, sorted.
    dropped : list of str
        One line per part with neither generation nor load.
    parts : str
        The parts as shipped against those with every switch closed, in one line.

    Raises
    ------
    ImportRefused
        For a part with load and no generation, or several parts with generation.
    """
    parts = _Union(sorted({union.find(b) for b in kept}))
    for ln in lines:
        parts.join(ln.a, ln.b)
    part_of: dict = {}
    for bus in parts.parent:
        part_of.setdefault(parts.find(bus), []).append(bus)
    with_der = {parts.find(d.bus) for d in ders}
    dropped = []
    for root, members in sorted(part_of.items()):
        if root in with_der:
            continue
        load = sum(loads_raw.get(b, (0.0, 0.0))[0] for b in members)
        if load != 0.0:
            raise ImportRefused(f"{name}: a part of {len(members)} buses ({_ids(members)}) carries {load / 1e6:.3g} "
                                "MW of load and no generation, even with every switch closed")
        dropped.append(f"a part of {len(members)} buses with neither generation nor load: {_ids(members)}")
    if len(shipped) > 1:
        parts_note = (f"with the switches as shipped the network falls into {len(shipped)} parts ("
                      + "; ".join(f"{n} buses with {d} DERs" for n, d in shipped)
                      + f"); with every switch closed, {len(part_of)}")
    else:
        parts_note = "one part with the switches as shipped"
    if len(with_der) > 1:
        raise ImportRefused(f"{name}: falls into {len(with_der)} parts with generation even with every switch "
                            "closed; the importer makes one microgrid")
    return sorted(b for root in with_der for b in part_of[root]), dropped, parts_note


def _scaled_loads(loads_raw: dict, buses, ders, name: str) -> tuple[dict, float, tuple[float, float]]:
    """The loads on ``buses`` scaled so that their active power is :data:`LOAD_FRACTION` of the DERs' rating.

    Returns
    -------
    loads : dict of int to (float, float)
        Bus -> (W, var) after scaling, in bus order.
    scale : float
        The one factor of every load.
    before : (float, float)
        The loads' total (W, var) before scaling.
    """
    loads_raw = {b: v for b, v in loads_raw.items() if b in set(buses)}
    total_p = sum(p for p, _ in loads_raw.values())
    total_q = sum(q for _, q in loads_raw.values())
    capacity = sum(d.rating for d in ders)
    if not total_p > 0:
        raise ImportRefused(f"{name}: no load left to share")
    scale = LOAD_FRACTION * capacity / total_p
    return {b: (p * scale, q * scale) for b, (p, q) in sorted(loads_raw.items())}, scale, (total_p, total_q)


def _shipped_parts(net, kept, unit_buses) -> list[tuple[int, int]]:
    """(buses, DERs) of each part of the kept buses with the switches as the file has them, largest first."""
    parts = _Union(kept)
    open_lines = set()
    for _, row in _rows(_table(net, "switch")):
        if row.et == "l" and not bool(row.closed):
            open_lines.add(int(row.element))
        elif row.et == "b" and bool(row.closed) and int(row.bus) in parts.parent and int(row.element) in parts.parent:
            parts.join(int(row.bus), int(row.element))
    for index, row in _rows(_table(net, "line")):
        a, b = int(row.from_bus), int(row.to_bus)
        if bool(row.in_service) and int(index) not in open_lines and a in parts.parent and b in parts.parent:
            parts.join(a, b)
    size: dict = {}
    for bus in kept:
        size[parts.find(bus)] = size.get(parts.find(bus), 0) + 1
    ders = {root: 0 for root in size}
    for bus in unit_buses:
        if bus in parts.parent:
            ders[parts.find(bus)] += 1
    return sorted(((size[r], ders[r]) for r in size), reverse=True)


def _ids(values) -> str:
    """Indices as ranges, e.g. ``0, 3-5, 9``."""
    values = sorted(int(v) for v in values)
    out, start = [], None
    for k, v in enumerate(values):
        if start is None:
            start = v
        if k + 1 == len(values) or values[k + 1] != v + 1:
            out.append(f"{start}" if start == v else f"{start}-{v}")
            start = None
    return ", ".join(out)


# --- communication ------------------------------------------------------------------------------------------

def _shortest_paths(grid: Island, sources) -> tuple[dict, dict]:
    """Dijkstra from each bus of ``sources`` over |Z| of the lines: {source: {bus: Ohm}}, {source: {bus: km}}
    (the km along the same path; ties broken by bus index, so deterministic)."""
    adjacency: dict = {b: [] for b in grid.buses}
    for ln in grid.lines:
        z = math.hypot(ln.r, ln.x)
        adjacency[ln.a].append((z, ln.b, ln.length))
        adjacency[ln.b].append((z, ln.a, ln.length))
    dist, km = {}, {}
    for s in sorted(set(sources)):
        d, length, heap = {s: 0.0}, {s: 0.0}, [(0.0, s)]
        done = set()
        while heap:
            du, u = heapq.heappop(heap)
            if u in done:
                continue
            done.add(u)
            for z, v, ell in sorted(adjacency[u]):
                if v not in d or du + z < d[v]:
                    d[v], length[v] = du + z, length[u] + ell
                    heapq.heappush(heap, (d[v], v))
        dist[s], km[s] = d, length
    return dist, km


def communication(grid: Island) -> tuple[list, dict, dict]:
    """The links (DER id pairs, i < j, sorted), their electrical distance (Ohm) and fiber length (km).

    DER ids are 1.. in the order of ``grid.ders``. Each DER links to its :data:`NEAREST` nearest DERs by
    electrical distance (ties by id), and the minimum spanning tree of that distance (Kruskal, ties by ids)
    keeps the graph connected.
    """
    dist, km = _shortest_paths(grid, [d.bus for d in grid.ders])
    n = len(grid.ders)
    ids = range(1, n + 1)

    def d(i, j):
        return dist[grid.ders[i - 1].bus][grid.ders[j - 1].bus]

    edges: set[tuple[int, int]] = set()
    for i in ids:
        nearest = sorted((d(i, j), j) for j in ids if j != i)[:NEAREST]
        edges.update((min(i, j), max(i, j)) for _, j in nearest)
    tree = _Union(list(ids))
    for _, i, j in sorted((d(i, j), i, j) for i in ids for j in ids if i < j):
        if tree.find(i) != tree.find(j):
            tree.join(i, j)
            edges.add((i, j))
    links = sorted(edges)
    distance = {e: d(*e) for e in links}
    fiber = {e: km[grid.ders[e[0] - 1].bus][grid.ders[e[1] - 1].bus] for e in links}
    return links, distance, fiber


# --- writing ------------------------------------------------------------------------------------------------

def _g(value: float) -> str:
    """A float written exactly (the shortest text that reads back to the same double)."""
    return repr(float(value))


def _bus_ids(grid: Island) -> dict:
    """pandapower bus index -> the scenario's bus id (1.. in index order)."""
    return {b: k + 1 for k, b in enumerate(grid.buses)}


def events(grid: Island) -> tuple[dict, dict | None]:
    """(the load step, the lost DER) of the written scenario: {bus (pandapower), power W, reactive var},
    {der id, rating VA} (None where every DER is above :data:`LOSS_LIMIT` of the capacity)."""
    total_p = sum(p for p, _ in grid.loads.values())
    total_q = sum(q for _, q in grid.loads.values())
    bus = max(grid.loads, key=lambda b: (grid.loads[b][0], -b))
    capacity = sum(d.rating for d in grid.ders)
    candidates = [(d.rating, -k) for k, d in enumerate(grid.ders) if d.rating <= LOSS_LIMIT * capacity]
    step = {"bus": bus, "power": STEP_FRACTION * total_p, "reactive": STEP_FRACTION * total_q}
    if not candidates:  # a few large units: losing any would overload the rest, so the scenario has none
        return step, None
    rating, neg_k = max(candidates)
    return step, {"der": -neg_k + 1, "rating": rating}


def parameter_text(grid: Island) -> str:
    """The parameter file (``qsdc_ros/data/params`` format), every value with its unit and source."""
    omega = 2 * math.pi * grid.frequency
    vn = grid.voltage_ll
    ids = _bus_ids(grid)
    capacity = sum(d.rating for d in grid.ders)
    links, distance, fiber = communication(grid)
    base = 1e6  # the common coupling's base (no DER uses it: each names its own)
    out = [
        f"# {grid.name}: {grid.description}, islanded (qsdc import pandapower {grid.name}).",
        f"# {len(grid.ders)} DERs ({capacity / 1e6:.6g} MVA), {len(grid.buses)} buses, {len(grid.lines)} lines at "
        f"{vn / 1e3:g} kV, {grid.frequency:g} Hz.",
        "# Written by qsdc_ros/scenario/pandapower_import.py; its docstring and docs/benchmark-grids.md give",
        "# the rules. Sources: [pp] the pandapower network (table and index named beside each value);",
        "# [rule] the importer's rule, named beside the value; [P07] Pogaku et al., IEEE TPEL 2007.",
        "# Islanding:",
        *[f"#   removed: {line}" for line in grid.removed],
        *[f"#   dropped: {line}" for line in grid.dropped],
        f"#   parts: {grid.parts}",
        f"#   loads scaled by {grid.load_scale:.6g}: {grid.load_before[0] / 1e6:.6g} MW + "
        f"{grid.load_before[1] / 1e6:.6g} Mvar -> {LOAD_FRACTION:.0%} of the DERs' capacity",
        f"name: {grid.name}",
        "nominal:",
        f"  frequency: {_g(grid.frequency)} Hz   # [pp] net.f_hz",
        f"  voltage_ll: {_g(vn)} V   # [pp] vn_kv of the DERs' buses; the inverters hold |E| = V_LL/sqrt3",
        "filter_cutoff: 31.41 rad/s   # [P07] power-measurement low-pass",
        "coupling:   # [rule] the per-unit coupling on a 1 MVA base; every DER below names its own",
        f"  resistance: {_g(COUPLING_R_PU * vn ** 2 / base)} Ohm",
        f"  inductance: {_g(COUPLING_X_PU * vn ** 2 / base / omega)} H",
        f"pinner_gain: {_g(PINNER_GAIN)} rad/Hz   # [rule] k n_i S_i = {PINNER_GAIN * DROOP_AT_RATING:g} rad < pi/2 "
        "at rating",
        "dapi_gain: 0.5 s   # [ours] as the paper's network (params/ac-networked-microgrid.yaml)",
        f"# DERs: droop = {DROOP_AT_RATING:g} Hz / rating [rule]; coupling {COUPLING_R_PU:g} + j{COUPLING_X_PU:g} pu "
        "on the rating [rule]; bus, rating [pp]",
        "ders:",
    ]
    for k, d in enumerate(grid.ders, start=1):
        droop = DROOP_AT_RATING / (d.rating / 1e3)
        r = COUPLING_R_PU * vn ** 2 / d.rating
        inductance = COUPLING_X_PU * vn ** 2 / d.rating / omega
        out.append(f"  {k}: {{microgrid: 1, bus: {ids[d.bus]}, droop: {_g(droop)} Hz/kW, coupling: {{resistance: "
                   f"{_g(r)} Ohm, inductance: {_g(inductance)} H}}}}   # [pp] {d.table} {d.index} {d.name!r} "
                   f"{d.type}, sn {d.rating / 1e6:g} MVA, bus {d.bus}")
    out.append("# Lines: R, X = per-km value x length / parallel [pp]; L = X / (2 pi f); shunt C dropped [rule]")
    out.append("lines:")
    for ln in grid.lines:
        out.append(f"  - {{from: {ids[ln.a]}, to: {ids[ln.b]}, resistance: {_g(ln.r)} Ohm, inductance: "
                   f"{_g(ln.x / omega)} H}}   # [pp] line {ln.index}: {ln.length:g} km x ({ln.r_km:g} + "
                   f"j{ln.x_km:g}) Ohm/km / {ln.parallel}, buses {ln.a}-{ln.b}")
    out.append(f"# Loads: constant impedance at {vn / 1e3:g} kV [plant]; p_mw, q_mvar x scaling [pp] x "
               f"{grid.load_scale:.6g} [rule]")
    out.append("loads:")
    for bus, (p, q) in grid.loads.items():
        out.append(f"  - {{bus: {ids[bus]}, power: {_g(p)} W, reactive: {_g(q)} var}}   # [pp] loads at bus {bus}")
    out.append(f"# Communication [rule]: each DER with its {NEAREST} electrically nearest DERs, plus the minimum "
               "spanning tree of the electrical distance")
    out.append("communication:")
    for i, j in links:
        out.append(f"  - [{i}, {j}]   # {distance[(i, j)]:.6g} Ohm, {fiber[(i, j)]:.6g} km of line")
    return "\n".join(out) + "\n"


def scenario_text(grid: Island, parameters: str) -> str:
    """The scenario file: the parameter file ``parameters`` (a built-in name or a relative path), the events,
    and the fiber length of every link."""
    step, loss = events(grid)
    ids = _bus_ids(grid)
    links, _, fiber = communication(grid)
    capacity = sum(d.rating for d in grid.ders)
    if loss is None:
        loss_text, title_loss = (f"no DER is at most {LOSS_LIMIT:.0%} of the capacity ({capacity / 1e6:.6g} MVA), "
                                 "so none is lost."), ""
    else:
        lost = grid.ders[loss["der"] - 1]
        loss_text = (f"at {LOSS_AT:g} s the largest DER of at most {LOSS_LIMIT:.0%} of the capacity leaves (DER "
                     f"{loss['der']}, {lost.table} {lost.index}, {loss['rating'] / 1e6:g} of {capacity / 1e6:.6g} "
                     "MVA).")
        title_loss = f", DER {loss['der']} lost at {LOSS_AT:g} s"
    out = [
        f"# {grid.description}, islanded: {len(grid.ders)} droop DERs (qsdc import pandapower {grid.name}).",
        f"# A {STEP_FRACTION:.0%} load step at the bus of the largest load at {STEP_AT:g} s;",
        f"# {loss_text}",
        f"name: {grid.name}",
        f"title: {grid.name} islanded ({len(grid.ders)} DERs), {STEP_FRACTION:.0%} load step at {STEP_AT:g} s"
        f"{title_loss}",
        "paper: (ours) benchmark grid",
        "kind: ac",
        f"parameters: {parameters}",
        "controllers: [qsdc, qsdc-keyed, qdc, dapi, none]",
        "settings:",
        "  dt: 10 ms",
        f"  t_end: {T_END:g} s",
        "  shots: 0",
        "  seed: 1",
        "  integrator: first-order",
        "events:",
        f"  - {{type: load_step, at: {STEP_AT:g} s, bus: {ids[step['bus']]}, power: {_g(step['power'])} W, "
        f"reactive: {_g(step['reactive'])} var}}   # pandapower bus {step['bus']}",
    ]
    if loss is not None:
        out.append(f"  - {{type: disconnect, at: {LOSS_AT:g} s, der: {loss['der']}}}")
    if links:
        out += ["# fiber length of each communication link: the length of the line path between the DERs' buses",
                "fiber_km:"]
        out += [f"  \"{i}-{j}\": {_g(round(fiber[(i, j)], 9))} km" for i, j in links]
    return "\n".join(out) + "\n"


def report(grid: Island) -> list[str]:
    """What the import did, one line each (printed by ``qsdc import``)."""
    capacity = sum(d.rating for d in grid.ders)
    links, _, fiber = communication(grid)
    return [f"{grid.name}: {len(grid.ders)} DERs ({capacity / 1e6:.4g} MVA), {len(grid.buses)} buses, "
            f"{len(grid.lines)} lines at {grid.voltage_ll / 1e3:g} kV, islanded",
            *[f"removed: {line}" for line in grid.removed],
            *[f"dropped: {line}" for line in grid.dropped],
            f"parts: {grid.parts}",
            f"scaled the loads by {grid.load_scale:.4g}: {grid.load_before[0] / 1e6:.4g} MW + "
            f"{grid.load_before[1] / 1e6:.4g} Mvar -> {LOAD_FRACTION * capacity / 1e6:.4g} MW + "
            f"{grid.load_before[1] * grid.load_scale / 1e6:.4g} Mvar ({LOAD_FRACTION:.0%} of the DERs' capacity)",
            f"communication: {len(links)} links, fiber {min(fiber.values()):.3g}-{max(fiber.values()):.3g} km"]


def write(grid: Island, scenario_path: Path, params_path: Path, parameters: str) -> None:
    """Write the scenario and parameter files (``parameters``: what the scenario names)."""
    Path(params_path).write_text(parameter_text(grid))
    Path(scenario_path).write_text(scenario_text(grid, parameters))


def import_network(network: str, out: Path) -> tuple[Island, Path, Path]:
    """``qsdc import pandapower``: read ``network``, island it, write ``out/NAME.yaml`` and
    ``out/NAME.params.yaml``; returns the grid and the two paths."""
    net = load_network(network)
    name = network if network in NETWORKS else Path(network).stem
    description = NETWORKS[network][2] if network in NETWORKS else f"pandapower network {Path(network).name}"
    grid = island(net, name, description)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    scenario, params = out / f"{name}.yaml", out / f"{name}.params.yaml"
    write(grid, scenario, params, params.name)
    return grid, scenario, params


__all__ = [
    "NETWORKS",
    "ImportRefused",
    "Island",
    "communication",
    "events",
    "import_network",
    "island",
    "load_network",
    "parameter_text",
    "report",
    "scenario_text",
    "write",
]
