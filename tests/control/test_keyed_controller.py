"""Per-link keys: one pair per link, control equal to plain QSDC, and attackers that learn nothing."""

from __future__ import annotations

import numpy as np
import pytest

from qsdc_ros.control.quantum_controller import QuantumController
from qsdc_ros.control.signals import Measurement, TwinPair
from qsdc_ros.eve.attacks import run_attacks
from qsdc_ros.quantum.register import LocalRegister
from qsdc_ros.quantum.states import bloch_vector, depolarize, qubit_state
from qsdc_ros.security.link_keys import LinkKeys


def keyed(der_id, keys, **kw):
    return QuantumController(der_id, "qsdc-keyed", 0.4, seed=3, theta0=1.2, link_keys=keys, **kw)


def test_keyed_mode_prepares_one_pair_per_link_and_needs_the_destination():
    keys = LinkKeys.pre_shared(1, [(1, 2), (1, 3)])
    ctrl = keyed(1, keys)
    to2, to3 = ctrl.outgoing(0, 2), ctrl.outgoing(0, 3)
    assert ctrl.outgoing(0, 2) is to2  # one preparation per step and link
    for pair, dst in ((to2, 2), (to3, 3)):
        expected = qubit_state(1.2, 0.4 + keys.stream(1, dst).draw(0).phase_key)
        np.testing.assert_allclose(pair.first, expected, atol=1e-15)
        assert pair.second is pair.first
    assert not np.allclose(to2.first, to3.first)
    with pytest.raises(ValueError, match="outgoing\\(step, destination\\)"):
        ctrl.outgoing(0)
    plain = QuantumController(1, "qsdc", 0.4, seed=3)
    assert plain.outgoing(0, 2) is plain.outgoing(0, 3) is plain.outgoing(0)
    with pytest.raises(ValueError, match="link_keys"):
        QuantumController(1, "qsdc-keyed", 0.4, seed=3)
    with pytest.raises(ValueError, match="check pairs need the keyed mode"):
        QuantumController(1, "qsdc", 0.4, seed=3, check_fraction=0.1)


def test_a_link_without_a_key_is_neither_sent_on_nor_waited_for():
    keys = LinkKeys({(1, 2): b"a" * 32, (2, 1): b"b" * 32}, refused={(3, 1): "BB84 aborted", (1, 3): "BB84 aborted"})
    ctrl = keyed(1, keys)
    assert ctrl.outgoing(0, 3) is None and not ctrl.listens_to(3) and ctrl.listens_to(2)
    pair2 = keyed(2, keys).outgoing(0, 1)
    cmd = ctrl.update(Measurement(0, 0.0, 1, True, (2, 3), 0.8), {2: pair2}, 0.01)  # nothing from 3: fine
    own = qubit_state(1.2, 0.4)
    b = bloch_vector(LocalRegister(own, [qubit_state(1.2, 0.4)]).evolve(0.8 - 0.4, 0.01))
    assert cmd.phase == pytest.approx(np.arctan2(b[1], b[0]), abs=1e-14)
    with pytest.raises(KeyError, match="no pair from neighbours \\[2\\]"):
        ctrl.update(Measurement(1, 0.01, 1, True, (2, 3), 0.8), {}, 0.01)


def test_the_receiver_applies_the_channel_noise():
    ctrl = QuantumController(2, "qsdc", 0.4, seed=3, theta0=1.2, channel_noise=0.2)
    nb = qubit_state(0.9, 1.0)
    cmd = ctrl.update(Measurement(0, 0.0, 2, True, (1,), 0.8), {1: TwinPair(nb, nb)}, 0.01)
    b = bloch_vector(LocalRegister(qubit_state(1.2, 0.4), [depolarize(nb, 0.8)]).evolve(0.4, 0.01))
    assert cmd.phase == pytest.approx(np.arctan2(b[1], b[0]), abs=1e-14)


def test_per_link_keys_control_like_qsdc_on_three_node(inproc_run):
    a, b = (inproc_run("three-node", controller, traffic=False)[0] for controller in ("qsdc", "qsdc-keyed"))
    for name in a.columns:
        np.testing.assert_allclose(b.columns[name], a.columns[name], atol=1e-12, rtol=0, err_msg=name)


@pytest.mark.slow
def test_per_link_keys_control_like_qsdc_on_ac_step_load(inproc_run):
    plain, _ = inproc_run("ac-step-load", "qsdc")
    keyed_run, _ = inproc_run("ac-step-load", "qsdc-keyed")
    assert keyed_run.metrics["final_freq_dev_hz"] < 0.01 and keyed_run.metrics["final_sharing_spread"] < 0.01
    worst = max(np.nanmax(np.abs(keyed_run.columns[k] - plain.columns[k])) for k in plain.columns)
    assert worst < 1e-12
    assert keyed_run.alarms == [] and keyed_run.summary()["alarms"] == []


@pytest.mark.slow
def test_every_attacker_falls_to_guessing_on_per_link_keyed_traffic(inproc_run):
    """Tomographic, tracking and difference attackers on captured ac-step-load traffic: >= 1 rad keyed, not plain."""
    out = {}
    for mode in ("qsdc", "qsdc-keyed"):
        result, capture = inproc_run("ac-step-load", mode)
        links = capture.traffic(result.telemetry)[:12]  # a dozen of the 40 links, from six senders
        out[mode] = run_attacks(mode, links, 2000, 200, seed=0).results[mode]
    for attacker in ("tomographic", "tracking", "difference"):
        assert out["qsdc-keyed"][attacker]["mae_rad"] >= 1.0, attacker
        assert out["qsdc"][attacker]["mae_rad"] < 0.2, attacker
    assert out["qsdc-keyed"]["tomographic"]["copies"] == 2000 and out["qsdc-keyed"]["difference"]["copies"] > 5000


def test_on_a_check_step_every_pair_of_the_sender_has_the_check_theta():
    """An eavesdropper on several links of one DER sees one theta per step, check pair or not."""
    from qsdc_ros.security.sequential_test import design_cusum

    keys = LinkKeys.pre_shared(4, [(1, 2), (1, 3), (1, 4)])
    ctrl = QuantumController(1, "qsdc-keyed", 0.4, seed=3, link_keys=keys, check_fraction=0.2,
                             cusum=design_cusum(0.0, 0.2, 0.01), neighbours=(4, 3, 2))
    streams = {j: keys.stream(1, j, 0.2) for j in (2, 3, 4)}
    single = 0
    for step in range(300):
        checks = [j for j in (2, 3, 4) if streams[j].draw(step).check]
        thetas = {j: np.arccos(np.clip(bloch_vector(ctrl.outgoing(step, j).first)[2], -1, 1)) for j in (2, 3, 4)}
        own = np.arccos(np.clip(bloch_vector(ctrl._own(step)[2].first)[2], -1, 1))
        if len(checks) == 1:
            single += 1
            assert np.allclose(list(thetas.values()), own, atol=1e-7)
            assert own == pytest.approx(streams[checks[0]].draw(step).theta_c, abs=1e-7)
        elif not checks:
            assert np.allclose(list(thetas.values()), own, atol=1e-7)
    assert single > 50
