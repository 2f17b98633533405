"""AC networked-microgrid scenarios and their parameter file."""

from __future__ import annotations

from dataclasses import dataclass, field

from .graph import check_connected, check_electrically_connected, parse_edges
from .params import der_sections, parse_grid_spec
from .reader import Section
from .settings import RunSettings


@dataclass(frozen=True)
class AcLine:
    """A line between two buses: resistance (Ohm) and inductance (H) per phase."""

    a: int
    b: int
    resistance: float
    inductance: float


@dataclass(frozen=True)
class AcParameters:
    """Every value of an AC parameter file, in canonical units (Hz, V, W, var, Ohm, H, rad/s, s)."""

    source: str
    frequency: float
    voltage_ll: float
    filter_cutoff: float
    coupling_resistance: float
    coupling_inductance: float
    pinner_gain: float
    dapi_gain: float
    der_bus: dict
    der_microgrid: dict
    droop: dict
    lines: tuple
    loads: dict
    communication: tuple
    #: DER id -> (resistance in Ohm, inductance in H) of its own coupling branch, for the DERs whose entry
    #: names one (a benchmark grid's units differ in rating); the others use the common coupling
    der_coupling: dict = field(default_factory=dict)

    @property
    def ids(self) -> list[int]:
        """DER ids, sorted."""
        return sorted(self.der_bus)

    @property
    def bus_ids(self) -> list[int]:
        """Every bus named by a DER, a line or a load, sorted."""
        buses = set(self.der_bus.values()) | {b for line in self.lines for b in (line.a, line.b)} | set(self.loads)
        return sorted(buses)


@dataclass(frozen=True)
class AcSpec:
    """An AC microgrid scenario: its parameters and its events (load steps, droop changes, connections, mixing)."""
    params: AcParameters
    events: tuple

    ids = property(lambda self: self.params.ids, doc="DER ids, sorted")


def _impedance(section: Section) -> tuple[float, float]:
    """(resistance in Ohm, inductance in H) of a line or coupling: neither negative, not both zero (a short)."""
    r = section.quantity("resistance", "resistance", at_least=0.0)
    inductance = section.quantity("inductance", "inductance", at_least=0.0)
    if r == 0.0 and inductance == 0.0:
        raise section.error("inductance", "resistance and inductance are both 0: a short circuit")
    return r, inductance


def parse_ac_parameters(p: Section) -> AcParameters:
    """Read an AC parameter file (nominal V and Hz, filter cut-off, coupling impedance, gains, DERs with droops
    in Hz/kW, lines in Ohm and H, loads in W and var); ScenarioError naming the key for any defect.
    """
    p.unknown_keys({"name", "nominal", "filter_cutoff", "coupling", "pinner_gain", "dapi_gain", "ders", "lines",
                    "loads", "communication"})
    nominal, coupling = p.section("nominal"), p.section("coupling")
    coupling.unknown_keys({"resistance", "inductance"})
    nominal.unknown_keys({"frequency", "voltage_ll"})
    coupling_z = _impedance(coupling)
    der_bus, der_mg, droop, der_coupling = {}, {}, {}, {}
    for der_id, d in der_sections(p):
        d.unknown_keys({"microgrid", "bus", "droop", "coupling"})
        if "coupling" in d.data:
            own = d.section("coupling")
            own.unknown_keys({"resistance", "inductance"})
            der_coupling[der_id] = _impedance(own)
        der_bus[der_id] = d.integer("bus")
        der_mg[der_id] = d.integer("microgrid")
        droop[der_id] = d.quantity("droop", "droop_ac", above=0.0)
    lines = []
    for line in p.sections("lines"):
        line.unknown_keys({"from", "to", "resistance", "inductance"})
        lines.append(AcLine(line.integer("from"), line.integer("to"), *_impedance(line)))
    loads: dict[int, tuple[float, float]] = {}
    for load in p.sections("loads"):
        load.unknown_keys({"bus", "power", "reactive"})
        bus = load.integer("bus")
        prev = loads.get(bus, (0.0, 0.0))
        loads[bus] = (prev[0] + load.quantity("power", "power"), prev[1] + load.quantity("reactive", "reactive_power"))
    ids = sorted(der_bus)
    comm = parse_edges(p, "communication", ids)
    check_connected(p, "communication", ids, comm)
    params = AcParameters(
        source=p.source, frequency=nominal.quantity("frequency", "frequency", above=0.0),
        voltage_ll=nominal.quantity("voltage_ll", "voltage", above=0.0),
        filter_cutoff=p.quantity("filter_cutoff", "angular_frequency", above=0.0),
        coupling_resistance=coupling_z[0], coupling_inductance=coupling_z[1],
        pinner_gain=p.quantity("pinner_gain", "gain_ac", above=0.0),
        dapi_gain=p.quantity("dapi_gain", "time", above=0.0),
        der_bus=der_bus, der_microgrid=der_mg, droop=droop, lines=tuple(lines), loads=loads, communication=comm,
        der_coupling=der_coupling)
    check_electrically_connected(p, params.bus_ids, [(ln.a, ln.b) for ln in params.lines])
    return params


def parse_ac_spec(top: Section, settings: RunSettings | None = None) -> AcSpec:
    """Read the AC part of a scenario file: its parameter file and its events."""
    return parse_grid_spec(top, parse_ac_parameters, AcSpec, "droop_ac", ac=True)
