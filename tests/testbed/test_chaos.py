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
        assert LENGTH_S[f.kind][0] <= f.length_s <= LENGTH_S[f.kind][1] and f.start_s >= 30.0 and f.end_s <= 450.0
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


def test_memory_measures_each_life_from_the_end_of_its_warm_up(tmp_path, monkeypatch):
    """A life that grows during its warm-up and then stays (DDS histories filling) passes; one that keeps growing
    fails; a life that died before its warm-up ended is not measured; a process restarted during the run is
    measured from the end of its own warm-up."""
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "pids-A.txt").write_text("plant 11\nrecorder 12\n")
    (logs / "pids-B.txt").write_text("ders1-3 13\n")
    plant_output = tmp_path / "host-A.txt"
    plant_output.write_text("step 10/100 (10%)\n")
    clock = {"now": 0.0}
    monkeypatch.setattr(chaos.time, "monotonic", lambda: clock["now"])

    def rss(pid):  # MB at clock["now"]
        t = clock["now"]
        return {11: 100.0 + min(t, 100.0) * 0.3,  # grows 30 MB in its first 100 s, then stays
                12: 50.0 + 0.3 * t,  # grows 0.3 MB/s throughout
                13: 60.0 + 0.3 * t if t < 120 else None,  # killed at 120 s
                14: 80.0 + min(t - 150.0, 100.0) * 0.2}[pid]  # its restart at 150 s: 20 MB in its first 100 s

    monkeypatch.setattr(chaos, "_rss_mb", rss)
    memory = chaos.Memory(logs, plant_output)
    for t in range(0, 401, 5):
        clock["now"] = float(t)
        if t == 150:
            (logs / "pids-B.txt").write_text("ders1-3 13\nders1-3 14\n")
        memory.sample()
    plant_output.write_text("step 100/100 (100%)\n")
    clock["now"] = 500.0
    memory.sample()  # after the plant's last step: not counted
    assert memory.window_changes() == {"plant": [0.0], "recorder": [84.0], "ders1-3": [0.0]}
    assert memory.changes() == {"plant": [21.0], "recorder": [111.0], "ders1-3": [25.5, 14.0]}
    lives = memory.lives()
    assert [(life["pid"], life["born_s"], life["warm"]) for life in lives] == [
        (11, 0.0, (120.0, 130.0)), (12, 0.0, (120.0, 86.0)), (13, 0.0, None), (14, 150.0, (270.0, 100.0))]
    assert [len(life["series"]) for life in lives] == [41, 41, 12, 26]  # every 10 s of each life
    ok, text, figures = chaos.memory_verdict(memory)
    assert not ok and figures["rss_growth_mb"] == memory.window_changes()
    assert text.startswith("3 process lives measured, largest RSS growth 84.0 MB (recorder) from the end of each "
                           "life's warm-up (120 s after its own start) to its end (limit 5 MB)")
    monkeypatch.setattr(chaos, "_rss_mb", lambda pid: 100.0)
    short = chaos.Memory(logs, tmp_path / "host-B.txt")
    for t in (0.0, 100.0, 170.0):  # warmed up at 120 s, but 50 s after it is too short to judge
        clock["now"] = t
        short.sample()
    ok, text, _ = chaos.memory_verdict(short)
    assert ok and text.startswith("not judged: no process life ran 120 s of warm-up and 60 s after it")


def test_the_soak_figures_of_a_process_come_from_its_lives():
    """Per process: RSS near 60 s and 600 s from whichever life was alive then, at its last sample, and the largest
    growth of its measured lives (None when none was measured)."""
    from testbed.bench import soak_figures

    lives = [{"process": "plant", "series": [[10.0, 100.0], [60.0, 110.0], [600.0, 120.0]], "last": [640.0, 121.0],
              "growth_mb": 1.5},
             {"process": "der9", "series": [[10.0, 100.0], [60.0, 101.0]], "last": [65.0, 101.0], "growth_mb": None},
             {"process": "der9", "series": [[300.0, 90.0], [600.0, 104.0]], "last": [640.0, 104.5], "growth_mb": 6.0}]
    figures = soak_figures(lives)
    assert figures["plant"] == {"rss_60_s_mb": 110.0, "rss_600_s_mb": 120.0, "rss_end_mb": 121.0, "end_s": 640.0,
                                "growth_mb": 1.5, "lives": 1, "lives_measured": 1, "ok": True}
    assert figures["der9"]["rss_60_s_mb"] == 101.0 and figures["der9"]["rss_600_s_mb"] == 104.0
    assert figures["der9"]["growth_mb"] == 6.0 and not figures["der9"]["ok"] and figures["der9"]["lives"] == 2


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
