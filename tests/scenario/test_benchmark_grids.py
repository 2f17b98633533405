"""The pandapower benchmark grids (cigre-mv, mv-oberrhein): the importer's files, its refusals, the imported
network's steady state against pandapower's own power flow, and the shipped scenarios' runs."""

from __future__ import annotations

import copy
import logging
import math
import warnings

import numpy as np
import pytest

from qsdc_ros.cli import main
from qsdc_ros.grid.ac_plant import AcPlant
from qsdc_ros.metrics import AC_RESTORE_BAND_HZ
from qsdc_ros.scenario import load_scenario
from qsdc_ros.scenario import pandapower_import as importer
from qsdc_ros.schema.events import Connection, LoadStep
from qsdc_ros.schema.params import PARAMS_DIR

pp = pytest.importorskip("pandapower")  # a dev dependency (pyproject.toml); the import alone needs it
logging.getLogger("pandapower").setLevel(logging.ERROR)

#: the 153-DER grid's runs and power flow are the slow half (the full suite runs them; -m "not slow" the CIGRE half)
NETWORKS = [pytest.param(name, marks=[pytest.mark.slow] if name == "mv-oberrhein" else [])
            for name in importer.NETWORKS]
#: the sharing bound docs/benchmark-grids.md states: (max - min) / mean of n_i P_i at the end of each event's
#: interval, under QSDC
SHARING_BOUND = 0.01


@pytest.fixture(scope="module")
def nets():
    """``nets(name)``: a fresh copy of pandapower's own network ``name`` (each built once, when first asked for)."""
    built = {}

    def net(name):
        if name not in built:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                built[name] = importer.load_network(name)
        return copy.deepcopy(built[name])

    return net


@pytest.mark.parametrize("name", NETWORKS)
def test_the_shipped_files_are_what_the_importer_writes(name, nets, tmp_path):
    grid = importer.island(nets(name), name, importer.NETWORKS[name][2])
    importer.write(grid, tmp_path / "scenario.yaml", tmp_path / "params.yaml", name)
    assert (tmp_path / "params.yaml").read_text() == (PARAMS_DIR / f"{name}.yaml").read_text()
    assert (tmp_path / "scenario.yaml").read_text() == (PARAMS_DIR.parent / "scenarios" / f"{name}.yaml").read_text()


def test_qsdc_import_writes_the_same_files_twice_and_says_what_it_removed_and_scaled(tmp_path, capsys):
    outputs = []
    for run in ("a", "b"):
        assert main(["import", "pandapower", "cigre-mv", "--out", str(tmp_path / run)]) == 0
        outputs.append({p.name: p.read_bytes() for p in sorted((tmp_path / run).iterdir())})
    assert list(outputs[0]) == ["cigre-mv.params.yaml", "cigre-mv.yaml"] and outputs[0] == outputs[1]
    printed = capsys.readouterr().out
    assert "removed: 2 trafo" in printed and "HV side" in printed and "scaled the loads by" in printed
    # the count of the parts with the tie switches open, and closing them joins the two
    assert "falls into 2 parts (11 buses with 15 DERs; 3 buses with 0 DERs); with every switch closed, 1" in printed
    scenario = load_scenario(str(tmp_path / "a" / "cigre-mv.yaml"))  # runs without the package's copy
    assert scenario.spec.params.source.endswith("cigre-mv.params.yaml") and len(scenario.spec.ids) == 15


def _small_net(generator: bool = True, rating: float = 0.5, islanded_load: bool = False, empty_part=False):
    """Two 20 kV buses on a line with two units and a load; optionally a loaded bus on no line, a bus with
    nothing."""
    net = pp.create_empty_network()
    a, b = pp.create_bus(net, 20.0), pp.create_bus(net, 20.0)
    pp.create_line_from_parameters(net, a, b, 1.0, 0.2, 0.3, 0.0, 1.0)
    pp.create_load(net, b, p_mw=0.2, q_mvar=0.05)
    if generator:
        pp.create_sgen(net, a, p_mw=0.3, sn_mva=rating)
        pp.create_sgen(net, b, p_mw=0.1, sn_mva=0.5)
    if islanded_load:
        pp.create_load(net, pp.create_bus(net, 20.0), p_mw=0.1)
    if empty_part:
        pp.create_bus(net, 20.0)
    return net


@pytest.mark.parametrize("net_args, problem", [
    (dict(generator=False), "no generator"),
    (dict(islanded_load=True), "carries 0.1 MW of load and no generation"),
    (dict(rating=float("nan")), "has no rating"),
])
def test_qsdc_import_refuses_with_one_line(net_args, problem, tmp_path, capsys):
    path = tmp_path / "net.json"
    pp.to_json(_small_net(**net_args), str(path))
    assert main(["import", "pandapower", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc import: error: net: ") and problem in err and err.count("\n") == 1
    assert not (tmp_path / "out" / "net.yaml").exists()


def test_a_part_with_neither_generation_nor_load_is_dropped_and_named(tmp_path, capsys):
    path = tmp_path / "net.json"
    pp.to_json(_small_net(empty_part=True), str(path))
    assert main(["import", "pandapower", str(path), "--out", str(tmp_path)]) == 0
    assert "dropped: a part of 1 buses with neither generation nor load: 2" in capsys.readouterr().out
    assert load_scenario(str(tmp_path / "net.yaml")).spec.params.bus_ids == [1, 2]


def _islanded_as_pandapower(net):
    """pandapower's own network islanded as docs/benchmark-grids.md says, with the plant's physics: the 20 kV
    buses only (the HV side, its transformers and external grids gone), every switch closed, no line shunts,
    constant-impedance loads scaled to half the DERs' total rating; the units removed (the caller adds the
    DERs' sources)."""
    import pandapower.toolbox as tb

    tb.drop_buses(net, net.bus.index[net.bus.vn_kv != 20.0])
    net.switch["closed"] = True
    net.line["c_nf_per_km"] = 0.0
    net.line["g_us_per_km"] = 0.0
    units = [row for table in ("sgen", "gen", "storage") for _, row in net[table].sort_index().iterrows()]
    for table in ("sgen", "gen", "storage"):
        net[table] = net[table].iloc[0:0]
    capacity = sum(row.sn_mva for row in units)
    net.load["scaling"] *= 0.5 * capacity / float((net.load.p_mw * net.load.scaling).sum())
    net.load["const_z_p_percent"] = net.load["const_z_q_percent"] = 100.0
    return net, units


@pytest.mark.parametrize("name", NETWORKS)
def test_the_steady_state_agrees_with_pandapowers_power_flow(name, nets):
    """The plant's droop equilibrium (its DER angles) given to pandapower as slack buses behind each DER's
    coupling branch (0.015 + j0.15 pu on its rating): bus voltages and line flows agree within 1e-6."""
    scenario = load_scenario(name)
    plant = AcPlant(scenario.spec, scenario.settings.dt, 1, secondary=True)
    net, units = _islanded_as_pandapower(nets(name))
    buses = sorted(int(b) for b in net.bus.index)  # the scenario's bus k is the k-th 20 kV bus by index
    lines = sorted(int(i) for i in net.line.index)
    for k, unit in enumerate(units):
        inner, z_base = pp.create_bus(net, 20.0), 20.0 ** 2 / unit.sn_mva
        pp.create_line_from_parameters(net, inner, int(unit.bus), 1.0, 0.015 * z_base, 0.15 * z_base, 0.0, 1.0)
        pp.create_ext_grid(net, inner, vm_pu=1.0, va_degree=math.degrees(plant.delta[k]))
    pp.runpp(net, tolerance_mva=1e-10, max_iteration=30, init="dc")

    v_plant = plant.network().bus_voltages(plant.emf(plant.delta))  # V per phase, buses 1.. in order
    res = net.res_bus.loc[buses]
    v_pp = res.vm_pu.to_numpy() * 20e3 / math.sqrt(3) * np.exp(1j * np.radians(res.va_degree.to_numpy()))
    assert len(v_plant) == len(buses)
    np.testing.assert_array_less(np.abs(v_plant - v_pp) / np.abs(v_pp), 1e-6)
    omega = 2 * math.pi * scenario.spec.params.frequency
    s_plant = np.array([3 * v_plant[ln.a - 1] * np.conj((v_plant[ln.a - 1] - v_plant[ln.b - 1])
                                                        / (ln.resistance + 1j * omega * ln.inductance))
                        for ln in scenario.spec.params.lines]) / 1e6
    flows = net.res_line.loc[lines]
    s_pp = flows.p_from_mw.to_numpy() + 1j * flows.q_from_mvar.to_numpy()
    assert len(s_plant) == len(lines) and np.min(np.abs(s_pp)) > 0
    np.testing.assert_array_less(np.abs(s_plant - s_pp) / np.abs(s_pp), 1e-6)


@pytest.mark.parametrize("name", NETWORKS)
def test_qsdc_restores_the_frequency_and_shares_after_the_load_step_and_the_der_loss(name, inproc_run):
    result = inproc_run(name, "qsdc", traffic=False)[0]
    events = result.scenario.spec.events
    assert [type(e) for e in events] == [LoadStep, Connection]
    m = result.metrics
    assert m["restore_band"] == AC_RESTORE_BAND_HZ == 0.01
    assert all(s is not None for s in m["restore_time_s"])  # within 0.01 Hz after each event, before the next
    assert m["events"][0]["restore_s"] > 0  # the step did take the frequency out of the band
    assert m["final_freq_dev_hz"] < AC_RESTORE_BAND_HZ
    assert all(s["sharing_spread_at_end"] < SHARING_BOUND for s in m["events"])
    lost = events[1].der
    assert result.columns[f"connected_{lost}"][-1] == 0.0
