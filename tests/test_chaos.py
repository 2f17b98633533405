"""``qsdc chaos``: the seeded schedule of faults, and a 60 s run across three hosts under it with every invariant."""

from __future__ import annotations

import json

import pytest

from qsdc_ros.plan import build_plan
from testbed import chaos
from testbed.chaos import KINDS, LENGTH_S, LIFE_S, make_schedule, overlapping, processes_hit, run_chaos


HOSTS = ["A=plant,recorder", "B=der1-5", "C=der6-9,eavesdropper"]


@pytest.fixture(scope="module")
def ring_plan():
    """ac-ring of three microgrids (9 DERs, three to a process) over three hosts; the plant's host A is never
    faulted."""
    return build_plan("ac-ring", "qsdc", {"microgrids": "3"}, ders_per_process=3, hosts=HOSTS, domain_id=7)


def test_the_schedule_is_the_seeds_and_keeps_its_bounds(ring_plan):
    one, again, other = (make_schedule(ring_plan, 600, s) for s in (1, 1, 2))
    assert one == again and one != other
    assert len(one) >= 80 and overlapping(one) >= len(one) // 2 and {f.kind for f in one} == set(KINDS)
    for f in one:
        assert LENGTH_S[f.kind][0] <= f.length_s <= LENGTH_S[f.kind][1] and 30.0 <= f.start_s and f.end_s <= 450.0
        assert f.target != "A" and f.target not in ("plant",)
        if f.kind == "loss":
            assert 0.01 <= f.value <= 0.10
        elif f.kind == "delay":
            assert 5.0 <= f.value <= 50.0
        else:
            assert f.value is None
    for f in one:  # no two faults of a kind share a target at once; a restarted process lives before it is killed
        for g in one:
            if g is not f and g.start_s < f.end_s and f.start_s < g.end_s:
                assert (f.kind, f.target) != (g.kind, g.target)
            if g is not f and f.start_s <= g.start_s and processes_hit(ring_plan, f) & processes_hit(ring_plan, g):
                assert g.start_s >= f.end_s + LIFE_S, (f, g)
    with pytest.raises(ValueError, match="give at least"):
        make_schedule(ring_plan, 20, 1)


def test_a_schedule_of_some_kinds_has_only_those(ring_plan):
    full = make_schedule(ring_plan, 600, 1)
    kills = make_schedule(ring_plan, 600, 1, kinds=["der_kill", "host_kill"])
    assert {f.kind for f in kills} == {"der_kill", "host_kill"} and kills != full
    assert make_schedule(ring_plan, 600, 1, kinds=KINDS) == full  # all kinds asked for: the default schedule
    with pytest.raises(ValueError, match="no fault kind"):
        make_schedule(ring_plan, 600, 1, kinds=["der_kill", "meteor"])


def test_memory_counts_growth_from_the_middle_of_the_faults(tmp_path, monkeypatch):
    """A life that grows in the first half of the fault window and then stays (DDS histories filling) passes; one
    that keeps growing fails on its second half; a life that died before the middle is measured from its
    start."""
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "pids-A.txt").write_text("plant 11\nrecorder 12\n")
    (logs / "pids-B.txt").write_text("ders1-3 13\n")
    plant_output = tmp_path / "host-A.txt"
    plant_output.write_text("step 10/100 (10%)\n")
    clock = {"now": 0.0}
    monkeypatch.setattr(chaos.time, "monotonic", lambda: clock["now"])

    def rss(pid):  # MB at clock["now"]: 11 grows 30 MB by t = 100 s and stays, 12 grows 0.3 MB/s throughout
        t = clock["now"]
        return {11: 100.0 + min(t, 100.0) * 0.3, 12: 50.0 + 0.3 * t, 13: 60.0 + 0.3 * t if t < 120 else None}[pid]

    monkeypatch.setattr(chaos, "_rss_mb", rss)
    memory = chaos.Memory(logs, plant_output)
    memory.mark(150.0)
    for t in range(0, 301, 5):
        clock["now"] = float(t)
        memory.sample()
    plant_output.write_text("step 100/100 (100%)\n")
    clock["now"] = 400.0
    memory.sample()  # after the plant's last step: not counted
    assert memory.changes() == {"plant": [21.0], "recorder": [81.0], "ders1-3": [25.5]}
    assert memory.late_changes() == {"plant": [0.0], "recorder": [45.0], "ders1-3": [25.5]}


def test_an_unknown_kind_of_fault_is_one_line(ring_plan, tmp_path, capsys):
    from qsdc_ros.cli import main

    path = ring_plan.save(tmp_path / "plan.yaml")
    assert main(["chaos", str(path), "--kinds", "der_kill,meteor", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc: error: --kinds: no fault kind meteor (the kinds: der_kill,") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_chaos_needs_a_plan_with_hosts(tmp_path, capsys):
    from qsdc_ros.cli import main

    path = build_plan("three-node", "qsdc").save(tmp_path / "plan.yaml")
    assert main(["chaos", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("qsdc: error: ") and "one host" in err and err.count("\n") == 1


@pytest.mark.ros
@pytest.mark.netns
@pytest.mark.slow
@pytest.mark.heavy
def test_sixty_seconds_of_overlapping_faults_keep_every_invariant(ring_plan, tmp_path):
    report = run_chaos(ring_plan, 60.0, 3, tmp_path / "run", tmp_path / "report.json", say=print)
    assert json.loads((tmp_path / "report.json").read_text())["ok"] == report["ok"]
    faults = report["faults"]
    assert len(faults) >= 10 and len({f["kind"] for f in faults}) >= 4 and report["overlapping"] >= 5
    assert len(report["carried_out"]) == 2 * len(faults)
    failed = {k: v["detail"] for k, v in report["invariants"].items() if not v["ok"]}
    assert not failed, "\n".join(report["lines"])
    assert report["lost_otherwise"] == 0
    packets = report["invariants"]["packets"]
    assert packets["published"] > 0 and packets["recorded"] > 0 and packets["lost_while_eve_down"] > 0
    # what the plant's records prove was published covers what the DERs say (their counts lag up to a second)
    assert packets["published_reported"] <= packets["published"] and not packets["reported_exceeds"]
