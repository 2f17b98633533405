"""DC microgrid scenarios and their parameter file."""

from __future__ import annotations

from dataclasses import dataclass

from .graph import check_connected, check_electrically_connected, parse_edges
from .params import der_sections, parse_grid_spec
from .reader import Section
from .settings import RunSettings


@dataclass(frozen=True)
class DcParameters:
    """Every value of a DC parameter file, in canonical units (V, Ohm, rad/s, rad/V, s)."""

    source: str
    voltage: float
    filter_cutoff: float
    pinner_gain: float
    dapi_gain: float
    der_bus: dict
    droop: dict
    resistance: dict
    lines: tuple          # (bus a, bus b, resistance in Ohm)
    loads: dict           # bus -> resistance (Ohm) of the parallel loads
    communication: tuple

    ids = property(lambda self: sorted(self.der_bus), doc="DER ids, sorted")

    @property
    def bus_ids(self) -> list[int]:
        """Every bus named by a DER, a line or a load, sorted."""
        return sorted(set(self.der_bus.values()) | {b for a, c, _ in self.lines for b in (a, c)} | set(self.loads))


@dataclass(frozen=True)
class DcSpec:
    """A DC microgrid scenario: its parameters and its events."""
    params: DcParameters
    events: tuple

    ids = property(lambda self: self.params.ids, doc="DER ids, sorted")


def parallel(r1: float, r2: float) -> float:
    """Resistance (Ohm) of ``r1`` and ``r2`` (Ohm) in parallel."""
    return r1 * r2 / (r1 + r2)


def parse_dc_parameters(p: Section) -> DcParameters:
    """Read a DC parameter file (nominal V, gains, DERs with droops in V/A and resistances in Ohm, lines and
    loads in Ohm); ScenarioError naming the key for any defect.
    """
    p.unknown_keys({"name", "nominal", "filter_cutoff", "pinner_gain", "dapi_gain", "ders", "lines", "loads",
                    "communication"})
    der_bus, droop, resistance = {}, {}, {}
    for der_id, d in der_sections(p):
        d.unknown_keys({"bus", "droop", "resistance"})
        der_bus[der_id] = d.integer("bus")
        droop[der_id] = d.quantity("droop", "resistance", above=0.0)
        resistance[der_id] = d.quantity("resistance", "resistance", above=0.0)
    lines = []
    for line in p.sections("lines"):
        line.unknown_keys({"from", "to", "resistance"})
        lines.append((line.integer("from"), line.integer("to"), line.quantity("resistance", "resistance", above=0.0)))
    loads: dict[int, float] = {}
    for load in p.sections("loads"):
        load.unknown_keys({"bus", "resistance"})
        bus, r = load.integer("bus"), load.quantity("resistance", "resistance", above=0.0)
        loads[bus] = parallel(loads[bus], r) if bus in loads else r
    ids = sorted(der_bus)
    comm = parse_edges(p, "communication", ids)
    check_connected(p, "communication", ids, comm)
    nominal = p.section("nominal")
    nominal.unknown_keys({"voltage"})
    params = DcParameters(p.source, nominal.quantity("voltage", "voltage", above=0.0),
                          p.quantity("filter_cutoff", "angular_frequency", above=0.0),
                          p.quantity("pinner_gain", "gain_dc", above=0.0), p.quantity("dapi_gain", "time", above=0.0),
                          der_bus, droop, resistance, tuple(lines), loads, comm)
    check_electrically_connected(p, params.bus_ids, [(a, b) for a, b, _ in lines])
    return params


def parse_dc_spec(top: Section, settings: RunSettings | None = None) -> DcSpec:
    """Read the DC part of a scenario file: its parameter file and its events."""
    return parse_grid_spec(top, parse_dc_parameters, DcSpec, "resistance", ac=False)
