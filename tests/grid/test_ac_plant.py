"""The AC plant: power balance, the analytic droop solution, disconnection, event timing."""

from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.control.signals import Command
from qsdc_ros.engine import run_inproc
from qsdc_ros.grid.ac_plant import AcPlant
from qsdc_ros.scenario import load_scenario


@pytest.fixture(scope="module")
def step_load():
    return load_scenario("ac-step-load")


def idle(plant, step):
    return {i: Command(step, i, float(plant.u[plant.index[i]]), 0.0) for i in plant.ids}


def test_power_balance_closes(step_load):
    plant = AcPlant(step_load.spec, 0.01, 1)
    for step in range(1200):  # through the 40 kW step at 10 s
        plant.measurements(step)
        plant.advance(step, idle(plant, step))
    b = plant.power_balance()
    assert b["injected_w"] == pytest.approx(b["loads_w"] + b["losses_w"], rel=1e-10)
    # 340 kW rated at nominal voltage; constant-impedance loads draw (|V|/V_n)^2 of that,
    # and the buses sit a few per cent below the inverters' fixed 380 V
    assert 0.85 * 340e3 < b["loads_w"] < 340e3


def test_droop_only_steady_state_is_the_analytic_droop_solution(step_load):
    plant = AcPlant(step_load.spec, 0.01, 1, secondary=False)
    total = plant.power_balance()["injected_w"] / 1e3  # kW
    n = plant.droop
    c = total / np.sum(1.0 / n)              # n_i P_i = c for all i, sum P_i = total
    np.testing.assert_allclose(plant.sharing(), c, rtol=1e-9)
    np.testing.assert_allclose(plant.frequency(), 60.0 - c, rtol=1e-12)
    np.testing.assert_allclose(plant.pf / 1e3, c / n, rtol=1e-9)
    # and the dynamics keep it there
    for step in range(200):
        plant.measurements(step)
        plant.advance(step, idle(plant, step))
    np.testing.assert_allclose(plant.frequency(), 60.0 - c, atol=1e-9)


def test_disconnected_der_injects_nothing():
    scenario = load_scenario("ac-plug-and-play", {"t_end": "25"})
    plant = AcPlant(scenario.spec, 0.01, 1)
    for step in range(2100):
        plant.measurements(step)
        plant.advance(step, idle(plant, step))
    k = plant.index[8]
    assert not plant.connected[k]
    assert plant.active_power(plant.delta)[k] == 0.0 and plant.pf[k] == 0.0
    assert not np.any(plant.network().y_red[k])
    meas = plant.measurements(2100)
    assert not meas[8].connected and meas[8].neighbors == ()
    assert all(8 not in m.neighbors for m in meas.values())
    b = plant.power_balance()
    assert b["injected_w"] == pytest.approx(b["loads_w"] + b["losses_w"], rel=1e-10)


def test_events_happen_at_their_times():
    result = run_inproc(load_scenario("ac-plug-and-play", {"t_end": "21"}), "none")
    t, conn = result.t, result.columns["connected_8"]
    assert conn[t < 20.0 - 1e-9].min() == 1.0 and conn[t > 20.0 + 1e-9].max() == 0.0
    assert result.events[0][0] == pytest.approx(20.0)
    step = load_scenario("ac-step-load", {"t_end": "10.05"})
    r = run_inproc(step, "none")
    f = r.columns["f_5"]
    k = int(np.argmin(np.abs(r.t - 10.0)))
    assert f[k] == pytest.approx(f[k - 1], abs=1e-12)  # nothing changes until the step at 10 s
    assert f[k + 1] < f[k] - 1e-3                      # then the load bites


def test_pinner_outside_range_warns_once(step_load, tmp_path):
    import shutil

    params = tmp_path / "p.yaml"
    shutil.copy(step_load.spec.params.source, params)
    params.write_text(params.read_text().replace("pinner_gain: 3 rad/Hz", "pinner_gain: 5.5 rad/Hz"))
    scen = tmp_path / "s.yaml"
    scen.write_text(Path(step_load.source).read_text()
                    .replace("parameters: ac-networked-microgrid", "parameters: p.yaml"))
    scenario = load_scenario(str(scen), {"t_end": "11"})  # through the step at 10 s
    assert scenario.spec.params.pinner_gain == 5.5
    result = run_inproc(scenario, "qsdc")
    assert result.warnings, "k = 5.5 rad/Hz puts k n_i P_i above pi/2 after the step: a warning is due"
    assert len({w.split(":")[0] for w in result.warnings}) == len(result.warnings)  # once per DER
    assert "left (0, pi/2)" in result.warnings[0] and "t = 10." in result.warnings[0]
