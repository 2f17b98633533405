"""Shared fixtures: seeded random states, an isolated ROS domain per test, in-process and ROS runs computed once per
session; the skips of the markers (``ros``, ``netns``); and the check that no test leaves a run's process behind.

Helpers the tests call are in support/helpers.py (tests import them from there, never from this file; tests/support/
is on pytest's pythonpath, so ``from helpers import ...`` works from every folder).
"""

from __future__ import annotations

import ast
import contextlib
import os
import shutil
import signal
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import LIVE_T_END, PATIENT, LiveRun, StepZero, compressed_scenario, ros_runs, run_live
from timing import HEAVY_SLOTS, SLOTS_VARIABLE, deadline, heavy_slot, host_speed_s, slots_dir, slowdown


def pytest_configure(config):
    """The suite's host speed and heavy-run slots (tests/support/timing.py), once, in the controlling process: its xdist
    workers inherit both through the environment."""
    if not hasattr(config, "workerinput"):
        host_speed_s()
        slots_dir()


def pytest_unconfigure(config):
    if not hasattr(config, "workerinput") and SLOTS_VARIABLE in os.environ:
        shutil.rmtree(os.environ[SLOTS_VARIABLE], ignore_errors=True)


def pytest_report_header(config):
    return (f"host speed {host_speed_s():.2f} s (10^7-step Python loop, measured at the start): deadlines x"
            f"{slowdown():.2f}; heavy ROS runs at once: {HEAVY_SLOTS}")


@pytest.fixture(autouse=True)
def _heavy_slot(request):
    """A test marked ``heavy`` holds a heavy-run slot while it runs (tests/support/timing.py)."""
    if request.node.get_closest_marker("heavy") is None:
        yield
        return
    with heavy_slot():
        yield


def _ros_missing() -> str | None:
    """Why the ROS tests cannot run here (rclpy, the ROS 2 wheels, or the qsdc_msgs interfaces built by
    ./scripts/setup do not import), or None."""
    for name in ("rclpy", "qsdc_msgs.msg"):
        try:
            __import__(name)
        except ImportError as exc:
            return f"no {name.split('.')[0]} ({exc}; ./scripts/setup installs it)"
    return None


ROS_MISSING = _ros_missing()


def _netns_missing() -> str | None:
    """Why the network-namespace tests cannot run here (testbed.netns.skip_reason), or None."""
    from testbed.netns import skip_reason

    return skip_reason()


#: marker -> why its tests are skipped here (None: they run); the one place a test is skipped for what the
#: machine lacks. Each is asked once, when a collected test first carries the marker.
SKIPS = {"ros": lambda: ROS_MISSING, "netns": _netns_missing}


def pytest_collection_modifyitems(config, items):
    """Tests carrying a marker of :data:`SKIPS` are skipped, one by one, where the machine lacks what it names;
    the other tests of their module still run."""
    reasons = {}
    for item in items:
        for marker in SKIPS:
            if item.get_closest_marker(marker) is None:
                continue
            if marker not in reasons:
                reasons[marker] = SKIPS[marker]()
            if reasons[marker] is not None:
                item.add_marker(pytest.mark.skip(reason=f"{marker}: {reasons[marker]}"))


def _module_marked_ros(path: Path) -> bool:
    """The module at ``path`` says ``pytestmark = ... pytest.mark.ros ...`` (read from its source: it did not
    import)."""
    try:
        tree = ast.parse(path.read_text())
    except (OSError, SyntaxError):
        return False
    return any(isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "pytestmark" for t in node.targets)
               and "mark.ros" in ast.unparse(node.value) for node in tree.body)


@pytest.hookimpl(wrapper=True)
def pytest_make_collect_report(collector):
    """Where ROS is missing, a module marked ``ros`` that imports ROS at its top cannot be imported: its
    collection error becomes a skip with the reason of the marker (any other failure stays an error)."""
    report = yield
    if (ROS_MISSING is not None and report.failed and isinstance(collector, pytest.Module)
            and _module_marked_ros(collector.path)
            and any(f"No module named '{m}" in str(report.longrepr) for m in ("rclpy", "qsdc_msgs"))):
        report.outcome, report.longrepr = "skipped", (str(collector.path), 0, f"Skipped: ros: {ROS_MISSING}")
    return report


# --- no process left behind --------------------------------------------------------------------------------------
#: what the processes of a run (qsdc run, qsdc process, qsdc host) and the tests' own child scripts run
RUN_PROCESS_WORDS = ("qsdc_ros", "ros_channel_publisher.py", "ros_state_watcher.py", "burst_peers.py")
LEFT_GRACE_S = deadline(15.0)


def _boot_ticks() -> int:
    """Now, in the clock ticks since boot that /proc/PID/stat gives a process's start time in."""
    return int(float(Path("/proc/uptime").read_text().split()[0]) * os.sysconf("SC_CLK_TCK"))


def _run_processes(basetemp: str, since: int) -> dict[int, str]:
    """PID -> command line of the live processes of this session's runs that started at ``since`` (boot ticks) or
    later: the descendants of this pytest process that run one of RUN_PROCESS_WORDS, and any process (an orphan
    too) whose command line names a path in this session's ``basetemp`` (a run's plan or output folder)."""
    parent, new = {}, []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as fh:
                stat = fh.read().rsplit(b")", 1)[1].split()
        except OSError:
            continue
        parent[int(name)] = int(stat[1])
        if stat[0] != b"Z" and int(stat[19]) >= since - 1:
            new.append(int(name))
    me, found = os.getpid(), {}
    for pid in new:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                line = fh.read().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:
            continue
        ancestor, hops = parent[pid], 0
        while ancestor not in (0, 1, me) and ancestor in parent and hops < 64:
            ancestor, hops = parent[ancestor], hops + 1
        if pid != me and (basetemp in line or (ancestor == me and any(w in line for w in RUN_PROCESS_WORDS))):
            found[pid] = line
    return found


@pytest.fixture(autouse=True)
def no_process_left(tmp_path_factory):
    """Every run process a test started is gone when it ends: the test's ``finally`` stopped it. One still there
    (after a grace period for those on their way out) is killed, and the test errors naming it."""
    basetemp, since = str(tmp_path_factory.getbasetemp()), _boot_ticks()
    yield
    left = {}
    deadline = time.monotonic() + LEFT_GRACE_S
    while time.monotonic() < deadline:
        left = _run_processes(basetemp, since)
        if not left:
            return
        time.sleep(0.2)
    for pid in left:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    pytest.fail(f"{len(left)} process(es) this test started were still running {LEFT_GRACE_S:g} s after it "
                f"(now killed):\n" + "\n".join(f"  {pid}: {c[:200]}" for pid, c in left.items()), pytrace=False)


# --- fixtures ------------------------------------------------------------------------------------------------------
@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def scratch(tmp_path):
    """A folder for the files of the fuzz cases (tests/test_fuzz_*.py): in memory (/dev/shm) where there is one,
    since writing a file on a busy disk costs ~2 ms, thousands of times; else ``tmp_path``."""
    shm = Path("/dev/shm")
    if not shm.is_dir():
        yield tmp_path
        return
    folder = Path(tempfile.mkdtemp(prefix="qsdc-fuzz-", dir=shm))
    try:
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@pytest.fixture
def ros_domain():
    """A ROS_DOMAIN_ID no other test or run holds, and the environment for child processes."""
    from qsdc_ros.ros.launch.isolation import free_domain

    with free_domain() as domain_id:
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
        yield domain_id, env


@pytest.fixture(scope="session")
def short_ac_step_load(tmp_path_factory):
    """ac-step-load with its three events at 0.3, 0.6 and 0.8 s and t_end 1 s (a short ROS run sees them all)."""
    return compressed_scenario(tmp_path_factory.mktemp("scenarios") / "ac-step-load-short.yaml", "ac-step-load",
                               (0.3, 0.6, 0.8), "1 s")


@pytest.fixture(scope="session")
def short_ac_step_load_inproc(short_ac_step_load, inproc_run):
    """The in-process QSDC run of :func:`short_ac_step_load`: what every ROS run of it must reproduce."""
    return inproc_run(str(short_ac_step_load), "qsdc", traffic=False)[0]


@pytest.fixture(scope="session")
def three_node_live_run(tmp_path_factory) -> LiveRun:
    """three-node QSDC, a process per node (plant, three DERs, eavesdropper, recorder), paced to the wall clock for
    helpers.LIVE_T_END s and served live (the plan's --foxglove) while a WebSocket client subscribes to everything:
    `qsdc run --plan` of a plan with the patient timeouts. Its bags, /diagnostics and live view are checked in
    tests/ros/test_ros_native.py, its trajectories, recordings and pacing in tests/ros/launch/test_ros_run.py."""
    from qsdc_ros.plan import build_plan
    from qsdc_ros.ros.live.live_view import free_port

    plan = build_plan("three-node", "qsdc", {"t_end": str(LIVE_T_END)}, realtime=True, foxglove=str(free_port()),
                      **PATIENT)
    return run_live(tmp_path_factory.mktemp("three-node-live"), plan)


#: how the session's ROS run of the short ac-step-load lays out its 15 DERs: four to a process, so that some links
#: stay inside a process and others cross between processes (one DER per process: the three-node live run;
#: everything in one process: the three-node run of tests/ros/nodes/test_ros_composition.py)
SHORT_AC_DERS_PER_PROCESS = 4


@pytest.fixture(scope="session")
def ring_scenario(tmp_path_factory):
    """ac-ring with its load step at 0.2 s and t_end 0.3 s (the step inside a short run)."""
    return compressed_scenario(tmp_path_factory.mktemp("scenarios") / "ac-ring-short.yaml", "ac-ring", (0.2,),
                               "0.3 s")


@pytest.fixture(scope="session")
def short_mv_oberrhein(tmp_path_factory):
    """mv-oberrhein (153 DERs) with its load step at 0.2 s, its DER loss at 0.3 s and t_end 0.4 s."""
    return compressed_scenario(tmp_path_factory.mktemp("scenarios") / "mv-oberrhein-short.yaml", "mv-oberrhein",
                               (0.2, 0.3), "0.4 s")


@pytest.fixture(scope="session")
def composed_ros_runs(request, tmp_path_factory, short_ac_step_load, ring_scenario, short_mv_oberrhein):
    """Fixture name -> output folder (or the exception it failed with) of the session's composed ROS runs, those
    that a collected test asks for, run at once (helpers.ros_runs: their start-up and shutdown waits overlap).
    Each with the patient timeouts; the nodes whose layout the tests do not check share a process."""
    root = tmp_path_factory.mktemp("composed-ros")
    runs = {
        # 15 DERs, four to a process; plant, eavesdropper and recorder in one more
        "short_ac_step_load_ros": (str(short_ac_step_load), "qsdc", {}, root / "short-ac",
                                   dict(ders_per_process=SHORT_AC_DERS_PER_PROCESS,
                                        compose=["core=plant,eavesdropper,recorder"])),
        # three-node, plant, DERs and both recorders in one process
        "three_node_all_in_one": ("three-node", "qsdc", {"t_end": "1"}, root / "all-in-one",
                                  dict(compose=["everything=plant,der1-3,eavesdropper,recorder"])),
        # ac-ring of 50 microgrids: 150 DERs, 50 to a process; plant and eavesdropper in one more; no run recorder
        "ring_150_ros": (str(ring_scenario), "qsdc", {"microgrids": "50"}, root / "ring",
                         dict(ders_per_process=50, compose=["core=plant,eavesdropper"], recorder=False)),
        # mv-oberrhein: 153 DERs, 51 to a process; the plant in one more; no eavesdropper (418 taps), no recorder
        "mv_oberrhein_ros": (str(short_mv_oberrhein), "qsdc", {}, root / "mv-oberrhein",
                             dict(ders_per_process=51, eavesdropper=False, recorder=False)),
    }
    asked = {name for item in request.session.items for name in getattr(item, "fixturenames", ())}
    chosen = [name for name in runs if name in asked] or list(runs)
    with heavy_slot(sum(name in HEAVY_COMPOSED for name in chosen)):  # the others are light beside them
        return dict(zip(chosen, ros_runs([runs[name] for name in chosen], return_errors=True), strict=True))


#: the composed runs of the session that are heavy runs (tests/support/timing.py): 150 and 153 DERs
HEAVY_COMPOSED = ("ring_150_ros", "mv_oberrhein_ros")


@pytest.fixture(scope="session")
def mv_oberrhein_ros(composed_ros_runs) -> Path:
    """The output folder of :func:`short_mv_oberrhein` over ROS (QSDC, 51 DERs to a process, the plant apart; no
    eavesdropper or run recorder)."""
    return _composed(composed_ros_runs, "mv_oberrhein_ros")


def _composed(runs: dict, name: str) -> Path:
    out = runs[name]
    if isinstance(out, BaseException):
        raise out
    return out


@pytest.fixture(scope="session")
def short_ac_step_load_ros(composed_ros_runs) -> Path:
    """The output folder of the session's ROS run of :func:`short_ac_step_load` (QSDC, eavesdropper and recorder,
    :data:`SHORT_AC_DERS_PER_PROCESS` DERs to a process). Checked by tests/ros/launch/test_ros_run.py (trajectories) and
    tests/ros/nodes/test_ros_composition.py (layout, recordings)."""
    return _composed(composed_ros_runs, "short_ac_step_load_ros")


@pytest.fixture(scope="session")
def three_node_all_in_one(composed_ros_runs) -> Path:
    """The output folder of three-node (QSDC, t_end 1 s) with every node in one process."""
    return _composed(composed_ros_runs, "three_node_all_in_one")


@pytest.fixture(scope="session")
def ring_150_ros(composed_ros_runs) -> Path:
    """The output folder of :func:`ring_scenario` at 50 microgrids (150 DERs) over ROS (no run recorder)."""
    return _composed(composed_ros_runs, "ring_150_ros")


@pytest.fixture(scope="session")
def inproc_run():
    """``inproc_run(scenario, controller, traffic=True, path=None, **settings)``: ``(RunResult, TrafficCapture)`` of
    an in-process run, computed once per session for each scenario (its file and the settings it loads with, so
    that ``microgrids=5`` and ac-ring's default are one run), controller and path.

    With ``traffic`` (the default) the channel traffic is captured (the per-DER path, as over ROS); with
    ``traffic=False`` the capture is None and the run takes the engine's default path, unless the captured run is
    already at hand (the two give the same trajectories bit for bit: tests/engine/test_batched_engine.py). ``path``
    (``"batched"`` or ``"per-der"``, with ``traffic=False``) asks for that path of the engine. A run that several
    modules need (the 30 s ac-step-load QSDC run) is asked for with the default, so whichever test comes first
    computes it for all."""
    from qsdc_ros.engine import run_inproc
    from qsdc_ros.eve.capture import TrafficCapture
    from qsdc_ros.scenario import load_scenario

    captured, plain = {}, {}

    def run(scenario: str, controller: str, traffic: bool = True, path: str | None = None, **settings):
        loaded = load_scenario(scenario, {k: str(v) for k, v in settings.items()})
        key = (loaded.source, controller, loaded.settings)
        if path is not None:
            assert not traffic, "a traffic capture takes the per-DER path"
            if (key, path) not in plain:
                plain[key, path] = (run_inproc(loaded, controller, path=path), None)
            return plain[key, path]
        if key in captured:
            return captured[key]
        if traffic:
            capture = TrafficCapture()
            captured[key] = (run_inproc(loaded, controller, channel=capture), capture)
            return captured[key]
        if key not in plain:
            plain[key] = (run_inproc(loaded, controller), None)
        return plain[key]

    return run


@pytest.fixture(scope="session")
def three_node_step_zero() -> StepZero:
    """:class:`helpers.StepZero`: what a DER node fed three-node's step 0 must answer, from the in-process engine's
    own output (its channel hook and telemetry), not from a second copy of its loop."""
    return StepZero()
