"""Run plans: what they derive, their YAML form, and clear errors for broken ones (no ROS needed)."""

from __future__ import annotations

import pytest
import yaml

from qsdc_ros.control.registry import CONTROLLERS, controller_kind, names
from qsdc_ros.plan import Link, PlanError, build_plan, load_plan, plan_from_dict
from qsdc_ros.scenario import load_scenario


def directed(scenario: str) -> set[tuple[int, int]]:
    edges = load_scenario(scenario).communication_edges
    return {(i, j) for i, j in edges} | {(j, i) for i, j in edges}


def test_every_link_of_the_graph_is_a_topic_written_by_its_sender_and_read_by_its_receiver_and_eve():
    plan = build_plan("ac-step-load", "qsdc")
    links = {(t.link.source, t.link.destination): t for t in plan.topics.values() if t.kind == "link"}
    assert set(links) == directed("ac-step-load") and len(links) == 40
    for (i, j), topic in links.items():
        assert topic.writers == (f"der{i}",) and set(topic.readers) == {f"der{j}", "eavesdropper"}
        assert topic.type == "qsdc_msgs/msg/ChannelPacket" and topic.name == f"/qsdc/channel/der{i}_to_der{j}"
    # the recorder reads everything but the links; the plant reads every command, the readiness topic and the
    # DERs' lifecycle notes (an AC scenario: a deactivated DER leaves the grid)
    assert {t.kind for t in plan.reads("recorder")} == {"measurement", "command", "clock", "state", "diagnostics",
                                                         "run_end", "plug"}
    assert len(plan.reads("recorder")) == 15 * 2 + 5
    # every node reports its health on /diagnostics, the recorder records it, the eavesdropper checks her
    # recording against the counts in it
    (diagnostics,) = [t for t in plan.topics.values() if t.kind == "diagnostics"]
    assert set(diagnostics.writers) == set(plan.nodes) and diagnostics.readers == ("recorder", "eavesdropper")
    assert sorted(t.kind for t in plan.reads("plant")) == ["command"] * 15 + ["plug", "ready"]
    assert "plug" not in {t.kind for t in build_plan("ac-step-load", "qsdc", lifecycle=False).topics.values()}
    assert "plug" not in {t.kind for t in build_plan("three-node", "qsdc").topics.values()}  # no grid to leave
    assert set(plan.announcers()) == {f"der{i}" for i in range(1, 16)} | {"eavesdropper", "recorder"}


def test_tapped_links_attacks_and_intercept_resend_change_exactly_the_links_they_name():
    plan = build_plan("three-node", "qsdc", links="1-2", attack="forge:1>3:0.3")
    by_link = {(t.link.source, t.link.destination): t for t in plan.topics.values() if t.kind == "link"}
    assert set(by_link[1, 2].readers) == {"der2", "eavesdropper"} and set(by_link[2, 1].readers) == {"der1",
                                                                                                      "eavesdropper"}
    assert by_link[1, 3].writers == ("der1", "forger") and set(by_link[1, 3].readers) == {"der3", "forger"}
    assert by_link[2, 3].readers == ("der3",)
    assert plan.node("forger").link == Link(1, 3) and plan.node("forger").value == 0.3
    ir = build_plan("three-node", "qsdc", intercept_resend=True)
    for i, j in directed("three-node"):
        (tapped,) = [t for t in ir.reads("eavesdropper") if t.link == Link(i, j)]
        (forwarded,) = [t for t in ir.reads(f"der{j}") if t.kind == "link" and t.link == Link(i, j)]
        assert tapped.writers == (f"der{i}",) and forwarded.writers == ("eavesdropper",)
        assert forwarded.name.startswith("/qsdc/intercepted/")


def test_bb84_link_keys_add_the_exchange_topics_of_every_link():
    plan = build_plan("ac-step-load", "qsdc-keyed", {"link_keys": "bb84"})
    for kind, type_name, prefix in (("bb84_qubits", "QubitBatch", "/qsdc/bb84/qubits/"),
                                    ("bb84_classical", "KeyExchangeMessage", "/qsdc/bb84/classical/")):
        by_link = {(t.link.source, t.link.destination): t for t in plan.topics.values() if t.kind == kind}
        assert set(by_link) == directed("ac-step-load") and len(by_link) == 40
        for (i, j), topic in by_link.items():
            assert topic.type == f"qsdc_msgs/msg/{type_name}" and topic.name == f"{prefix}der{i}_to_der{j}"
            assert topic.writers == (f"der{i}",) and set(topic.readers) == {f"der{j}", "eavesdropper", "recorder"}
    (results,) = [t for t in plan.topics.values() if t.kind == "bb84_result"]
    assert len(results.writers) == 15 and results.readers == ("plant", "recorder")
    assert "bb84_result" in {t.kind for t in plan.reads("plant")}
    assert plan_from_dict(yaml.safe_load(plan.dumps())).topics == plan.topics  # the YAML form keeps them
    assert not [t for t in build_plan("ac-step-load", "qsdc-keyed").topics.values() if t.kind.startswith("bb84")]
    ir = build_plan("three-node", "qsdc-keyed", {"link_keys": "bb84"}, intercept_resend=True)
    for i, j in directed("three-node"):
        sent, forwarded = sorted((t for t in ir.topics.values() if t.kind == "bb84_qubits" and t.link == Link(i, j)),
                                 key=lambda t: t.writers != (f"der{i}",))
        assert sent.readers == ("eavesdropper", "recorder") and forwarded.writers == ("eavesdropper",)
        assert forwarded.name == f"/qsdc/intercepted/bb84/der{i}_to_der{j}" and forwarded.readers[0] == f"der{j}"


@pytest.mark.parametrize("controller", [n for n in names() if controller_kind(n).link != "quantum"])
def test_controllers_without_quantum_links(controller):
    plan = build_plan("ac-step-load", controller)
    links = [t for t in plan.topics.values() if t.kind == "link"]
    if CONTROLLERS[controller].link is None:
        assert not links and "eavesdropper" not in plan.nodes  # nothing to tap
    else:
        assert {t.type for t in links} == {"qsdc_msgs/msg/ClassicalPacket"} and len(links) == 40


@pytest.mark.parametrize("per_process", [1, 4, 15, 100])
def test_ders_are_grouped_into_processes_in_id_order(per_process):
    plan = build_plan("ac-step-load", ders_per_process=per_process)
    groups = [p.nodes for p in plan.processes.values() if all(n.startswith("der") for n in p.nodes)]
    assert [n for g in groups for n in g] == [f"der{i}" for i in range(1, 16)]
    assert all(len(g) == min(per_process, 15) for g in groups[:-1]) and 1 <= len(groups[-1]) <= per_process
    assert {plan.node(n).process for g in groups for n in g} == {p for p in plan.processes if p.startswith("der")}
    for name in ("plant", "eavesdropper", "recorder"):
        assert plan.nodes_of(plan.node(name).process) == [plan.node(name)]


def test_compose_puts_the_named_nodes_in_one_process_and_groups_the_rest():
    plan = build_plan("ac-step-load", compose=["lockstep=plant,der1-10", "recorders=eavesdropper,recorder"],
                      ders_per_process=3)
    assert plan.process("lockstep").nodes == ("plant", *(f"der{i}" for i in range(1, 11)))
    assert plan.process("recorders").nodes == ("eavesdropper", "recorder")
    assert [p.nodes for p in plan.processes.values() if p.name.startswith("ders")] == [
        ("der11", "der12", "der13"), ("der14", "der15")]
    assert plan.stop_stage("lockstep") == 1 and plan.stop_stage("recorders") == 2
    with pytest.raises(PlanError, match="would span hosts"):
        build_plan("three-node", compose=["x=der1,der2"], hosts=["A=der1", "B=der2"])
    with pytest.raises(PlanError, match="process name plant is taken"):
        build_plan("three-node", compose=["plant=der1"])


def test_hosts_take_the_nodes_they_name_and_the_first_host_the_rest():
    plan = build_plan("ac-step-load", hosts=["A=plant,recorder", "B@198.18.0.2=der1-8", "C=der9-15,eavesdropper"],
                      ders_per_process=4)
    assert plan.host("B").address == "198.18.0.2"
    assert {n for p in plan.processes_on("B") for n in p.nodes} == {f"der{i}" for i in range(1, 9)}
    assert {n for p in plan.processes_on("C") for n in p.nodes} == {f"der{i}" for i in range(9, 16)} | {
        "eavesdropper"}
    assert {p.name for p in plan.processes_on("A")} == {"plant", "recorder"}
    partial = build_plan("three-node", hosts=["X=der2", "Y=der3"])
    assert partial.host_of("der1") == partial.host_of("plant") == "X" and partial.host_of("der3") == "Y"


def test_the_yaml_form_reads_back_to_the_same_plan(tmp_path):
    plan = build_plan("three-node", "qsdc", {"t_end": "2", "seed": "7"}, links="1>2", attack="replay:2>1:20",
                      ders_per_process=2, hosts=["A=plant", "B=der1-3,eavesdropper"],
                      discovery="peers:198.18.0.1;198.18.0.2",
                      domain_id=42, realtime=True, timeout=3.0)
    path = plan.save(tmp_path / "plan.yaml")
    back = load_plan(path)
    assert back == plan
    assert back.ros.peers == ("198.18.0.1", "198.18.0.2") and back.ros.domain_id == 42 and back.lockstep.realtime
    assert back.ready_token("der1") == f"der1@{plan.run_id}"
    text = path.read_text()
    assert (text.startswith("# qsdc run plan")
            and "/qsdc/channel/der1_to_der2: {type: qsdc_msgs/msg/ChannelPacket" in text)


def test_stop_stages_put_attackers_first_and_recorders_last():
    plan = build_plan("three-node", attack="forge:1>2", ders_per_process=3)
    stages = {p: plan.stop_stage(p) for p in plan.processes}
    assert stages == {"plant": 1, "eavesdropper": 2, "recorder": 2, "forger": 0, "ders1-3": 1}


def _data():
    return build_plan("three-node").to_dict()


@pytest.mark.parametrize("edit, key, words", [
    (lambda d: d["topics"]["/qsdc/der1/command"]["readers"].append("ghost"), "topics./qsdc/der1/command.readers",
     "unknown node ghost"),
    (lambda d: d["processes"]["der2"].update(host="mars"), "processes.der2.host", "unknown host 'mars'"),
    (lambda d: d["processes"].pop("der3"), "nodes.der3.role", "node der3 is in no process"),
    (lambda d: d["processes"]["der2"]["nodes"].append("der1"), "processes.der2.nodes", "already in process der1"),
    (lambda d: d["ros"].update(domain_id=300), "ros.domain_id", "0-101"),
    (lambda d: d["ros"].update(discovery="everywhere"), "ros.discovery", "not one of"),
    (lambda d: d["lockstep"].update(timeout=-1), "lockstep.timeout", "positive number"),
    (lambda d: d["nodes"]["der1"].update(der_id="one"), "nodes.der1.der_id", "whole number"),
    (lambda d: d["nodes"]["der1"].update(colour="red"), "nodes.der1.colour", "unknown key"),
    (lambda d: d.update(version=9), "version", "plan version 1"),
    (lambda d: d["nodes"].pop("plant") and d["processes"].pop("plant"), "nodes", "exactly one plant"),
    (lambda d: d["topics"]["/qsdc/channel/der1_to_der2"].update(link="1-2"), "topics./qsdc/channel/der1_to_der2.link",
     "I>J"),
])
def test_a_broken_plan_file_names_the_key(tmp_path, edit, key, words):
    data = _data()
    edit(data)
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(PlanError) as info:
        load_plan(path)
    assert info.value.key == key and words in str(info.value) and str(path) in str(info.value)


def test_plan_files_that_are_not_plans(tmp_path):
    with pytest.raises(PlanError, match="cannot read the plan"):
        load_plan(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("version: [1\n")
    with pytest.raises(PlanError, match="not valid YAML"):
        load_plan(bad)
    with pytest.raises(PlanError, match="missing key"):
        plan_from_dict({"version": 1}, "x.yaml")


@pytest.mark.parametrize("options, words", [
    ({"links": "1>9"}, "--links: no link 1>9"),
    ({"attack": "forge:1>9"}, "--attack: no link 1>9"),
    ({"attack": "smash:1>2"}, "--attack: an attack is forge"),
    ({"ders_per_process": 0}, "--ders-per-process: must be >= 1"),
    ({"hosts": ["A=der7-9"]}, "--host: no DER in 'der7-9'"),
    ({"hosts": ["A=der7"]}, "--host: no node 'der7'"),
    ({"hosts": ["A=pump"]}, "--host: no node 'pump'"),
    ({"hosts": ["A=der1", "A=der2"]}, "--host: host A is named twice"),
    ({"hosts": ["A=der1", "B=der1"]}, "--host: node der1 is on host A already"),
    ({"discovery": "peers:"}, "--discovery: discovery peers: needs the addresses"),
    ({"intercept_resend": True, "links": "1-2"}, "needs the eavesdropper on every link"),
])
def test_plan_options_that_do_not_fit_the_scenario_are_refused(options, words):
    with pytest.raises(PlanError) as info:
        build_plan("three-node", "qsdc", **options)
    assert words in str(info.value)


def test_the_floor_controller_is_for_benchmarks_only_and_has_the_qsdc_topics():
    assert "floor" not in names() and controller_kind("floor").benchmark_only
    qsdc, floor = build_plan("ac-step-load", "qsdc"), build_plan("ac-step-load", "floor")
    assert qsdc.topics == floor.topics
    with pytest.raises(ValueError, match="unknown controller 'pid'"):
        controller_kind("pid")


def test_one_node_of_every_process_but_the_plants_hears_the_run_end():
    """The run's end reaches every host through its own processes: the first node of each process without the
    plant reads it (so readiness proves the plant's run-end writer has matched every process)."""
    plan = build_plan("ac-step-load", "qsdc", hosts=["A=plant,recorder,der1", "B=der2-8", "C=der9-15,eavesdropper"],
                      ders_per_process=4, compose=["lockstep=plant,der1"])
    (end,) = [t for t in plan.topics.values() if t.kind == "run_end"]
    assert end.writers == ("plant",)
    expected = {p.nodes[0] for p in plan.processes.values() if "plant" not in p.nodes}
    assert set(end.readers) == expected and len(end.readers) == len(plan.processes) - 1
    assert {plan.node(n).process for n in end.readers} == {p for p in plan.processes if p != plan.node("plant").process}
    assert {plan.host_of(n) for n in end.readers} == {"A", "B", "C"}


def test_one_set_of_plan_defaults_for_the_builder_the_model_and_the_command_line():
    """PlanOptions' defaults are what build_plan applies, what a plan file without a lockstep section reads as,
    and the defaults of qsdc run's and qsdc plan's options; build_plan refuses an option it does not know."""
    from dataclasses import asdict

    from qsdc_ros.cli import build_parser
    from qsdc_ros.cli.plans import plan_options
    from qsdc_ros.plan import PlanOptions
    from qsdc_ros.plan.options import DEFAULTS

    plan = build_plan("three-node", "qsdc", run_id="d1")
    assert (plan.lockstep.timeout, plan.lockstep.neighbour_timeout, plan.lockstep.startup_timeout,
            plan.lockstep.realtime, plan.ros.executor) == (DEFAULTS.timeout, DEFAULTS.neighbour_timeout,
                                                          DEFAULTS.startup_timeout, DEFAULTS.realtime,
                                                          DEFAULTS.executor)
    data = plan.to_dict()
    del data["lockstep"], data["ros"]["executor"]
    assert plan_from_dict(data) == plan
    for command in (["run", "three-node"], ["plan", "three-node"]):
        assert plan_options(build_parser().parse_args(command)) == DEFAULTS
    options = PlanOptions(ders_per_process=3, timeout=5.0, startup_timeout=30.0, run_id="d2")
    assert build_plan("three-node", "qsdc", None, options) == build_plan(
        "three-node", "qsdc", **{k: v for k, v in asdict(options).items() if v != getattr(DEFAULTS, k)})
    assert build_plan("three-node", "qsdc", None, options, timeout=7.0).lockstep.timeout == 7.0
    with pytest.raises(TypeError, match="unknown plan option startup"):
        build_plan("three-node", "qsdc", startup=30.0)
