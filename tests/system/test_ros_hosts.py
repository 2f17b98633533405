"""One run plan over three "hosts" (network namespaces on a bridge): `qsdc host` per host, the run's end as data.

Plant and recorder on A, DERs split over B and C (composed and not), the eavesdropper on C. Every test
builds its own namespaces with :class:`testbed.netns.TestNetwork` (addresses in 198.18.0.0/15 only),
which removes them, and every process it started, when the test ends, also when it fails.
"""

from __future__ import annotations

import itertools
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.engine import run_inproc
from qsdc_ros.engine.result import read_columns_csv
from qsdc_ros.plan import build_plan
from qsdc_ros.ros.recording.mcap_reader import Recording
from qsdc_ros.scenario import load_scenario
from testbed.netns import LinkShape, TestNetwork, ros_env

from helpers import compressed_scenario, wait_for
from process_stacks import stack_report
from timing import deadline

pytestmark = [pytest.mark.ros, pytest.mark.netns, pytest.mark.slow, pytest.mark.heavy]
HOSTS = ["A", "B", "C"]
#: wall-time limits: generous, for a loaded 2-core machine; a test waits for the event, not for the limit
RUN_LIMIT_S, EVENT_LIMIT_S = 300.0, 180.0
#: at most this many lockstep steps from a link's return to its DERs' answers (see the partition test)
REJOIN_STEPS = 500


class Hosts:
    """`qsdc host` started in each namespace of ``net`` for one plan; their exit statuses and output."""

    def __init__(self, net: TestNetwork, plan_path: Path, out: Path, hosts=HOSTS):
        self.out, self.procs, self.logs = out, {}, {}
        env = ros_env(load_plan_domain(plan_path))
        for host in hosts:
            self.logs[host] = out.parent / f"{out.name}-{host}.txt"
            log = open(self.logs[host], "w")  # noqa: SIM115 - the host's output, open while it runs
            self.procs[host] = net.popen(host, [sys.executable, "-m", "qsdc_ros.cli", "host", "--plan", str(plan_path),
                                                "--name", host, "--out", str(out)], env=env, stdout=log,
                                         stderr=subprocess.STDOUT)

    def wait(self, limit_s: float = RUN_LIMIT_S) -> dict[str, int]:
        """Until every host's `qsdc host` has exited by itself (a failure after ``limit_s``)."""
        limit = deadline(limit_s)
        end = time.monotonic() + limit
        for host, proc in self.procs.items():
            try:
                proc.wait(timeout=max(1.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                pytest.fail(f"qsdc host {host} did not stop by itself within {limit:.0f} s:\n{self.text(host)}"
                            + stack_report(self.out / "logs", self.out.parent / "stacks"))
        return {h: p.returncode for h, p in self.procs.items()}

    def text(self, host: str) -> str:
        return self.logs[host].read_text()


def load_plan_domain(path: Path) -> int:
    from qsdc_ros.plan import load_plan

    return load_plan(path).ros.domain_id


def make_plan(tmp_path, scenario, settings, **options) -> Path:
    plan = build_plan(scenario, "qsdc", settings, **options)
    return plan.save(tmp_path / "plan.yaml")


#: lockstep timeouts for the runs compared bit for bit: a DER starved of CPU on a loaded host answers late
#: instead of being left out (which would change the trajectories and hide why)
PATIENT = dict(timeout=deadline(30.0), neighbour_timeout=deadline(15.0))


def assert_nobody_left_out(out: Path):
    """No DER was counted silent and no neighbour stepped without: what a bit-for-bit comparison presumes."""
    silent = re.findall(r".*(?:did not answer|stepping without).*", "\n".join(
        p.read_text() for p in (out / "logs").glob("*.log")))
    assert not silent, "left out of a step:\n" + "\n".join(silent[:10])


def assert_bit_identical(out: Path, scenario, settings):
    inproc = run_inproc(load_scenario(scenario, settings), "qsdc")
    ros = read_columns_csv(out / "trajectories.csv")
    assert list(ros) == list(inproc.columns)
    for name, values in inproc.columns.items():
        np.testing.assert_array_equal(ros[name], values, err_msg=name)
    return inproc


def assert_recordings_complete(out: Path, steps: int, links: int):
    eve, run = Recording(out / "eve"), Recording(out / "run")
    assert eve.complete and run.complete
    assert len(eve.topics()) == links and all(eve.count(t) == steps for t in eve.topics())
    assert run.count("/qsdc/plant/state") == steps + 1 and run.count("/clock") == steps


def plant_log(out: Path) -> str:
    return (out / "logs" / "plant.log").read_text()


@pytest.mark.parametrize("scenario, settings, options", [
    ("three-node", {"t_end": "1"}, dict(hosts=["A=plant,recorder", "B=der1-2", "C=der3,eavesdropper"],
                                        ders_per_process=2)),
    ("short-ac", {}, dict(hosts=["A=plant,recorder", "B=der1-8", "C=der9-15,eavesdropper"], ders_per_process=4,
                          compose=["c1=der9-11", "c2=der12"])),
], ids=["three-node", "ac-step-load-short"])
def test_three_hosts_give_the_inproc_trajectories_bit_for_bit(tmp_path, scenario, settings, options,
                                                              short_ac_step_load):
    scenario = str(short_ac_step_load) if scenario == "short-ac" else scenario
    plan = make_plan(tmp_path, scenario, settings, **options, **PATIENT)
    out = tmp_path / "run"
    with TestNetwork(HOSTS) as net:
        hosts = Hosts(net, plan, out)
        codes = hosts.wait()
    assert codes == {"A": 0, "B": 0, "C": 0}, {h: hosts.text(h)[-2000:] for h in HOSTS}
    sc = load_scenario(scenario, settings)
    assert_nobody_left_out(out)
    assert_bit_identical(out, scenario, settings)
    links = 2 * len(sc.spec.params.communication if hasattr(sc.spec, "params") else sc.spec.edges)
    assert_recordings_complete(out, sc.n_steps, links)
    assert {p.name for p in (out / "logs").glob("pids-*.txt")} == {"pids-A.txt", "pids-B.txt", "pids-C.txt"}


@pytest.mark.parametrize("delay_ms, loss, exact, t_end", [(5, 0.01, True, 2), (20, 0.05, False, 1)])
def test_delay_and_loss_between_the_hosts(tmp_path, delay_ms, loss, exact, t_end):
    settings = {"t_end": str(t_end)}
    plan = make_plan(tmp_path, "three-node", settings, hosts=["A=plant,recorder", "B=der1-2", "C=der3,eavesdropper"],
                     **PATIENT)
    out = tmp_path / "run"
    # every pair of hosts crosses two host links: half the delay and loss on each gives delay_ms and loss between
    shape = LinkShape(delay_ms=delay_ms / 2, loss=1 - (1 - loss) ** 0.5, seed=7)
    with TestNetwork(HOSTS, links={h: shape for h in HOSTS}) as net:
        started = time.monotonic()
        codes = Hosts(net, plan, out).wait()
        wall = time.monotonic() - started
        dropped = sum(net.shape(h).to_switch.dropped + net.shape(h).to_host.dropped for h in HOSTS)
    assert codes == {"A": 0, "B": 0, "C": 0}
    assert dropped > 0, "the relays dropped nothing: the loss was not exercised"
    print(f"three hosts, {delay_ms} ms and {loss:.0%} loss between every two: {wall:.1f} s wall "
          f"(start-up included), {dropped} frames dropped")
    if exact:  # the retransmissions of reliable QoS hide the loss completely
        assert_nobody_left_out(out)
        # and promptly: a lost datagram is resent at the profile's 20 ms heartbeat, not Fast DDS's default 3 s
        # (which is what stalled steps for seconds before the profile; a step here takes ~10-50 ms, loaded or not)
        # (~20 datagrams lost in a run: at the default heartbeat as many steps would take 3 s; a loaded host may
        # stall a step or two for its own reasons)
        stamps = sorted(m.log_time for _, m in Recording(out / "run").iter(["/qsdc/plant/state"]))
        long = [(b - a) / 1e9 for a, b in itertools.pairwise(stamps) if b - a > 2.5e9]
        assert len(long) <= 2, f"{len(long)} steps took over 2.5 s ({long}): lost samples waited for a slow heartbeat"
        assert_bit_identical(out, "three-node", settings)
        assert_recordings_complete(out, 100 * t_end, 6)
    else:  # the run completes; what it cost is in docs/benchmarks.md
        assert len(read_columns_csv(out / "trajectories.csv")["t"]) == 100 * t_end + 1


def udp_buffers(net: TestNetwork, host: str, pids) -> list[tuple[int, int]]:
    """(receive, send) buffer sizes in bytes, as the kernel reports them (twice what was asked), of every UDP
    socket that the processes ``pids`` hold in ``host``'s namespace."""
    out = subprocess.run(["ip", "netns", "exec", net._hosts[host].ns, "ss", "-u", "-a", "-n", "-m", "-p"],
                         capture_output=True, text=True, check=True).stdout
    found = re.findall(r"pid=(\d+),.*?\n?\s*skmem:\(r\d+,rb(\d+),t\d+,tb(\d+)", out)
    return [(int(rb), int(tb)) for pid, rb, tb in found if int(pid) in pids]


class StateLines:
    """The plant state rows a watcher process in one host prints (every 10th step), read as they come."""

    def __init__(self, net: TestNetwork, host: str, domain_id: int, limit_s: float = 600.0):
        import json
        import threading

        self.rows: list[dict] = []
        script = Path(__file__).resolve().parents[1] / "support" / "ros_state_watcher.py"
        self.proc = net.popen(host, [sys.executable, str(script), str(domain_id), str(limit_s)],
                              env=ros_env(domain_id), stdout=subprocess.PIPE, text=True)
        self._thread = threading.Thread(target=lambda: [self.rows.append(json.loads(line)) for line in
                                                        self.proc.stdout], daemon=True)
        self._thread.start()

    def latest(self) -> dict:
        return self.rows[-1] if self.rows else {}


def test_a_partition_of_host_c_is_ridden_through_and_its_ders_rejoin(tmp_path):

    # ac-step-load with its events out of the way: the only disturbance is the partition
    scenario = compressed_scenario(tmp_path / "quiet.yaml", "ac-step-load", (1000.0, 1001.0, 1002.0), "600 s")
    plan = make_plan(tmp_path, str(scenario), {}, hosts=["A=plant,recorder", "B=der1-8", "C=der9-15,eavesdropper"],
                     ders_per_process=4)
    out = tmp_path / "run"
    c_ders, others = range(9, 16), range(1, 9)
    log = lambda: (out / "logs" / "plant.log").read_text() if (out / "logs" / "plant.log").exists() else ""  # noqa
    cut_off = lambda r: r and all(r[f"connected_{i}"] == 0.0 for i in c_ders)  # noqa: E731
    stacks = lambda: stack_report(out / "logs", tmp_path / "stacks")  # noqa: E731  (where a stuck process is)
    holding = lambda r: cut_off(r) and all(abs(r[f"f_{i}"] - 60.0) < 0.01 for i in others)  # noqa: E731
    with TestNetwork(HOSTS) as net:
        hosts = Hosts(net, plan, out)
        state = StateLines(net, "A", load_plan_domain(plan))
        wait_for("the lockstep under way", lambda: state.latest().get("step", 0) >= 300, RUN_LIMIT_S, stacks)
        # B's DER processes got the profile's 4 MiB UDP buffers: each socket Fast DDS receives on has the
        # receive buffer, each it sends from the send buffer (the kernel reports twice the size asked for)
        b_pids = {int(line.split()[1]) for line in (out / "logs" / "pids-B.txt").read_text().splitlines()}
        big, buffers = 2 * 4 * 2 ** 20, udp_buffers(net, "B", b_pids)
        assert all(max(rb, tb) >= big for rb, tb in buffers) and {rb >= big for rb, _ in buffers} == {True, False}, \
            buffers
        # A and B forget C's MAC address at once (as after a partition longer than their ARP cache): their
        # datagrams for C wait in the neighbour queue from the start, charged to the sockets they share with
        # the traffic between A and B (what the profile's 4 MiB send buffers are for)
        net.set_link("C", up=False, forget=True)
        down = time.monotonic()
        wait_for("C's DERs counted as disconnected", lambda: cut_off(state.latest()), EVENT_LIMIT_S, stacks)
        # the link stays down 3 s at least, and until the others have restored 60 Hz without C (losing seven
        # of fifteen DERs dips the frequency by ~0.1 Hz first, and the lockstep waits 2 s per silent DER)
        held = wait_for("the others holding 60 Hz within 0.01 Hz", lambda: holding(state.latest()) and state.latest(),
                        EVENT_LIMIT_S, stacks)
        time.sleep(max(0.0, 3.0 - (time.monotonic() - down)))
        net.set_link("C", up=True)
        up_step = int(state.latest()["step"])  # the plant's step when the link came back (rows come every 10th)
        wait_for("C's DERs answering again", lambda: all(f"DER {i} answers again" in log() for i in c_ders),
                 EVENT_LIMIT_S, stacks)
        rejoined = [int(m.group(1)) for i in c_ders
                    for m in [re.search(rf"DER {i} answers again at step (\d+)", log())]]
        hosts.procs["A"].terminate()  # stop the run: the plant writes the steps done so far, every host stops
        codes = hosts.wait()
        state.proc.terminate()
    # counted in lockstep steps, not seconds: a loaded host steps slower, so the bound only gets easier. DDS finds
    # C again within a few of its heartbeats and announcements (~1 s here, ~50-100 steps); a rejoin that waited
    # for a participant's lease (20 s) would take > 1000 steps at this host's pace
    assert max(rejoined) - up_step <= REJOIN_STEPS, \
        f"C's DERs answered {max(rejoined) - up_step} steps after the link returned (steps {rejoined}, up {up_step})"
    assert codes["B"] == codes["C"] == 130, (hosts.text("B"), hosts.text("C"))  # a stopped run, nobody lost
    cols = read_columns_csv(out / "trajectories.csv")
    assert all(np.all(cols[f"connected_{i}"] == 1.0) for i in others)
    row = int(held["step"])
    assert all(cols[f"connected_{i}"][row] == 0.0 for i in c_ders)
    assert all(abs(cols[f"f_{i}"][row] - 60.0) < 0.01 for i in others)  # the recorded run agrees with what we saw
    for name in ("run", "eve"):  # nothing that reached a recorder is lost: every file closed, every count written
        assert Recording(out / name).complete
        log_file = out / "logs" / f"{'recorder' if name == 'run' else 'eavesdropper'}.log"
        written = int(re.search(r"recorded (\d+) messages", log_file.read_text()).group(1))
        assert written == len(Recording(out / name).messages)


def test_a_host_lost_for_good_is_reported_and_leaves_no_process(tmp_path):
    plan = make_plan(tmp_path, "ac-step-load", {"t_end": "5"},
                     hosts=["A=plant,recorder", "B=der1-8", "C=der9-15,eavesdropper"], ders_per_process=8)
    out = tmp_path / "run"
    log = lambda: (out / "logs" / "plant.log").read_text() if (out / "logs" / "plant.log").exists() else ""  # noqa
    with TestNetwork(HOSTS) as net:
        hosts = Hosts(net, plan, out)
        wait_for("the lockstep under way", lambda: re.search(r"progress \d+", log()), RUN_LIMIT_S)
        killed = net.kill_host("B")  # `qsdc host B` and everything it started
        assert hosts.procs["B"].pid in killed
        codes = hosts.wait()  # the run completes without B
        pids = [int(line.split()[1]) for f in (out / "logs").glob("pids-*.txt") for line in f.read_text().splitlines()]
        assert pids and all(not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text()
                            for pid in pids)
    assert codes["A"] == codes["C"] == 1
    assert all(f"DER {i} did not answer" in log() for i in range(1, 9))
    assert len(read_columns_csv(out / "trajectories.csv")["t"]) == 501  # the run completed
    for host in ("A", "C"):
        assert "host B: der1, der2, der3, der4, der5, der6, der7, der8" in hosts.text(host), hosts.text(host)


def test_a_host_that_never_comes_is_named(tmp_path):
    plan = make_plan(tmp_path, "three-node", {"t_end": "1"}, hosts=["A=plant,recorder", "B=der1-2",
                                                                      "C=der3,eavesdropper"], startup_timeout=8.0)
    out = tmp_path / "run"
    with TestNetwork(HOSTS) as net:
        hosts = Hosts(net, plan, out, hosts=["A", "C"])  # B never starts
        codes = hosts.wait()
    assert codes == {"A": 1, "C": 1}
    for host in ("A", "C"):
        assert "never ready: host B: der1, der2" in hosts.text(host), hosts.text(host)
