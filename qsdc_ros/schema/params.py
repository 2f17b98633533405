"""Parameter files of the microgrid scenarios: finding and reading them."""

from __future__ import annotations

from pathlib import Path

from .events import parse_grid_events
from .reader import Section, load_yaml

PARAMS_DIR = Path(__file__).resolve().parent.parent / "data" / "params"

#: top-level keys of an AC or DC scenario file
GRID_SCENARIO_KEYS = {"name", "title", "paper", "kind", "controllers", "settings", "parameters", "events", "fiber_km"}


def read_yaml(path: Path) -> Section:
    """The top-level mapping of a parameter file as a Section; ScenarioError if it cannot be read or parsed."""
    data = load_yaml(path, "parameter file")
    return Section(data if data is not None else {}, str(path))


def resolve_params(top: Section) -> Path:
    """The parameter file a scenario names: a built-in name, or a path relative to the scenario."""
    name = top.text("parameters")
    candidate = Path(name)
    if candidate.suffix in (".yaml", ".yml"):
        path = candidate if candidate.is_absolute() else Path(top.source).parent / candidate
    else:
        path = PARAMS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise top.error("parameters", f"no parameter file {name!r} (looked for {path})")
    return path


def der_sections(p: Section):
    """(DER id, its Section) for each entry of a parameter file's ``ders`` mapping."""
    ders = p.section("ders")
    if not ders.data:
        raise p.error("ders", "no DERs listed")
    for der_id in ders.data:
        if isinstance(der_id, bool) or not isinstance(der_id, int) or der_id < 1:
            raise ders.error(der_id, "DER ids are whole numbers from 1")
        yield der_id, ders.section(der_id)


def parse_grid_spec(top: Section, parse_parameters, spec_class, droop_dimension: str, ac: bool):
    """An AC or DC scenario: its parameter file (through ``parse_parameters``) and its events."""
    top.unknown_keys(GRID_SCENARIO_KEYS)
    params = parse_parameters(read_yaml(resolve_params(top)))
    return spec_class(params, parse_grid_events(top, params.ids, params.bus_ids, droop_dimension, ac=ac))
