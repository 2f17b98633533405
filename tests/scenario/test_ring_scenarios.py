"""The scale families: ac-ring built from the paper's network, phase-ring from three-node, and their errors."""

import textwrap

import pytest

from qsdc_ros.cli import main
from qsdc_ros.scenario import ScenarioError, load_scenario
from qsdc_ros.schema.graph import is_connected
from qsdc_ros.schema.params import PARAMS_DIR
from qsdc_ros.schema.quantities import parse_quantity


def test_ac_ring_of_five_is_the_papers_network():
    ring, paper = load_scenario("ac-ring").spec.params, load_scenario("ac-step-load").spec.params
    assert ring == paper  # every field: DERs, buses, droops, lines (in order), loads, communication


@pytest.mark.parametrize("m", [3, 7, 12])
def test_ac_ring_repeats_the_template_microgrids(m):
    template = load_scenario("ac-step-load").spec.params
    p = load_scenario("ac-ring", {"microgrids": str(m)}).spec.params
    assert p.ids == list(range(1, 3 * m + 1)) and sorted(set(p.der_microgrid.values())) == list(range(1, m + 1))
    for der in p.ids:  # DER p of microgrid g copies DER p of template microgrid ((g-1) mod 5)+1
        g, pos = (der - 1) // 3, (der - 1) % 3
        assert p.droop[der] == template.droop[3 * (g % 5) + pos + 1]
    ties = [ln for ln in p.lines if p.der_microgrid[ln.a] != p.der_microgrid[ln.b]]
    assert len(ties) == m and len(p.lines) == 3 * m  # two lines inside each microgrid, one tie to the next
    assert {frozenset((p.der_microgrid[ln.a], p.der_microgrid[ln.b])) for ln in ties} == \
        {frozenset((g, g % m + 1)) for g in range(1, m + 1)}
    assert len(p.communication) == 4 * m and is_connected(p.ids, p.communication)
    assert sum(w for w, _ in p.loads.values()) == pytest.approx(m * 60e3)


def test_ten_percent_step_on_one_microgrid():
    s = load_scenario("ac-ring", {"microgrids": "50"})
    loads = s.spec.params.loads
    steps = s.spec.events
    assert {e.bus for e in steps} == {4, 6}  # the loaded buses of microgrid 2
    for e in steps:
        assert e.at == 5.0 and e.power == pytest.approx(0.1 * loads[e.bus][0])
        assert e.reactive == pytest.approx(0.1 * loads[e.bus][1])
    assert parse_quantity("10 %", "fraction") == pytest.approx(0.1)


def test_phase_ring_of_three_is_three_node():
    assert load_scenario("phase-ring").spec == load_scenario("three-node").spec


def test_phase_ring_repeats_three_node_around_the_ring():
    spec, three = load_scenario("phase-ring", {"nodes": "8"}).spec, load_scenario("three-node").spec
    assert spec.ids == list(range(1, 9)) and spec.target_phase == three.target_phase
    assert [n.phase0 for n in spec.nodes] == [three.nodes[k % 3].phase0 for k in range(8)]
    assert spec.edges == tuple(sorted([(k, k + 1) for k in range(1, 8)] + [(1, 8)]))


def _family(tmp_path, text):
    path = tmp_path / "family.yaml"
    path.write_text(textwrap.dedent(text))
    return str(path)


RING = """
name: r
title: r
kind: ac-ring
parameters: ac-networked-microgrid
controllers: [qsdc]
settings: {dt: 10 ms, t_end: 1 s, shots: 0, seed: 1, integrator: first-order, microgrids: 5}
events: [{type: load_step, at: 0.5 s, microgrid: 2, fraction: 10 %}]
"""


@pytest.mark.parametrize("edit,overrides,where", [
    (lambda s: s, {"microgrids": "2"}, ("--set", "microgrids", "at least 3")),
    (lambda s: s, {"microgrids": "many"}, ("--set", "microgrids", "whole number")),
    (lambda s: s.replace("microgrids: 5}", "microgrids: 1}"), None,
     ("family.yaml", "settings.microgrids", "at least 3")),
    (lambda s: s.replace("microgrid: 2,", "microgrid: 9,"), None, ("family.yaml", "events[0].microgrid", "1..5")),
    (lambda s: s.replace("fraction: 10 %", "fraction: 10"), None, ("family.yaml", "events[0].fraction", "no unit")),
    (lambda s: s.replace("fraction: 10 %", "fraction: 10 kW"), None,
     ("family.yaml", "events[0].fraction", "wrong unit")),
    (lambda s: s.replace("fraction: 10 %", "fraction: -150 %"), None, ("family.yaml", "events[0].fraction", "100 %")),
])
def test_broken_ring_scenario_names_file_and_key(tmp_path, edit, overrides, where):
    with pytest.raises(ScenarioError) as info:
        load_scenario(_family(tmp_path, edit(RING)), overrides)
    source, key, words = where
    assert source in info.value.source and info.value.key == key and words in info.value.problem
    assert "\n" not in str(info.value)


def test_template_that_is_not_a_ring_is_refused(tmp_path):
    params = (PARAMS_DIR / "ac-networked-microgrid.yaml").read_text()
    bad = tmp_path / "p.yaml"
    bad.write_text(params.replace("{from: 5,  to: 8,  resistance: 0.5 Ohm", "{from: 5,  to: 11,  resistance: 0.5 Ohm"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(_family(tmp_path, RING.replace("parameters: ac-networked-microgrid", "parameters: p.yaml")))
    assert info.value.key == "lines[11]" and "not neighbours on the ring" in info.value.problem


def test_phase_ring_template_must_be_a_phase_scenario(tmp_path):
    text = (PARAMS_DIR.parent / "scenarios" / "phase-ring.yaml").read_text().replace("template: three-node",
                                                                                     "template: ac-step-load")
    with pytest.raises(ScenarioError) as info:
        load_scenario(_family(tmp_path, text))
    assert info.value.key == "template" and "phase" in info.value.problem


def test_cli_refuses_a_ring_of_two_with_one_line(capsys):
    assert main(["run", "ac-ring", "--set", "microgrids=2"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "microgrids" in err and "at least 3" in err


def test_unknown_id_in_a_large_ring_is_named_in_a_short_line(tmp_path):
    text = RING.replace("events: [{type: load_step, at: 0.5 s, microgrid: 2, fraction: 10 %}]",
                        "events: [{type: droop_change, at: 0.5 s, der: 2000, droop: 10e-3 Hz/kW}]")
    with pytest.raises(ScenarioError) as info:
        load_scenario(_family(tmp_path, text), {"microgrids": "500"})
    assert info.value.key == "events[0].der" and info.value.problem == "unknown DER id 2000; the DERs are 1-1500"
