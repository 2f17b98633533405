"""The shipped Foxglove layout: derived from the scenario, reading only topics and fields the recorder records."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from qsdc_ros.plan import build_plan
from qsdc_ros.ros.live.foxglove_layout import layout, layout_text, message_paths
from qsdc_ros.scenario import load_scenario

SHIPPED = Path(__file__).resolve().parents[3] / "foxglove" / "qsdc-layout.json"


def panels_of(tree) -> list[str]:
    return [tree] if isinstance(tree, str) else panels_of(tree["first"]) + panels_of(tree["second"])


def test_the_shipped_layout_is_the_one_made_for_ac_step_load():
    assert SHIPPED.read_text() == layout_text(load_scenario("ac-step-load").der_ids)


@pytest.mark.ros  # the message classes need the ROS wheels
def test_every_panel_is_placed_and_every_path_is_a_recorded_field():
    from qsdc_ros.ros.transport.message_types import message_class

    data = json.loads(SHIPPED.read_text())
    assert sorted(panels_of(data["layout"])) == sorted(data["configById"])
    plan = build_plan("ac-step-load", "qsdc")
    recorded = {t.name: t.type for t in plan.records("recorder")}
    paths = message_paths(data)
    assert len(paths) == 3 * 15 + 3
    for path in paths:
        topic, field = path.split(".")
        assert topic in recorded, path
        assert field in message_class(recorded[topic]).get_fields_and_field_types(), path
    diagnostics = [c for pid, c in data["configById"].items() if pid.startswith("Diagnostic")]
    assert len(diagnostics) == 2 and all(c["topicToRender"] == "/diagnostics" for c in diagnostics)


def test_qsdc_layout_writes_one_for_any_scenario_and_refuses_an_unknown_der(tmp_path, capsys):
    from qsdc_ros.cli import main

    out = tmp_path / "dc.json"
    assert main(["layout", "dc-microgrid", "--bloch-der", "5", "--out", str(out)]) == 0
    assert json.loads(out.read_text()) == layout(list(range(1, 10)), 5)
    assert "/qsdc/der5/command.bloch_z" in message_paths(json.loads(out.read_text()))
    assert main(["layout", "three-node", "--bloch-der", "7"]) == 2
    assert capsys.readouterr().err.strip() == "qsdc: error: --bloch-der: no DER 7; the DERs are 1-3"
    assert main(["layout", "eve-single-qubit"]) == 2
    assert capsys.readouterr().err.strip() == "qsdc: error: eve-single-qubit has no DERs and no ROS run to show"
