"""What several test modules use: random states, shortened scenarios, step 0 of three-node, event waits, ROS runs
with patient timeouts and the checks made before comparing their trajectories, and stopping child processes.

Importable without ROS (the ROS parts import it where they are used). Fixtures live in conftest.py; tests import
from here, never from conftest.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import re
import signal
import struct
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from qsdc_ros.quantum.states import qubit_state

from timing import deadline

#: Lockstep timeouts of the ROS runs whose trajectories a test compares with the in-process engine's (s), scaled
#: by the host speed (timing.py). A DER the plant waits for in vain (``timeout``), or a neighbour a DER steps
#: without (``neighbour_timeout``), changes the trajectories; on a loaded machine a step can take over a second, so
#: these are far beyond any step and a run only ever reaches them when something is broken (which
#: :func:`assert_nobody_silent` then names). The start-up limit leaves room for several runs starting at once
#: (:func:`ros_runs`) on a busy machine.
PATIENT = {"timeout": deadline(30.0), "neighbour_timeout": deadline(15.0), "startup_timeout": deadline(300.0)}


def random_qubit(rng: np.random.Generator, mixed: bool) -> np.ndarray:
    """A random pure (or, with ``mixed``, randomly depolarized) qubit density matrix."""
    purity = rng.uniform(0.05, 1.0) if mixed else 1.0
    return qubit_state(rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), purity)


def compressed_scenario(path, name: str, times: tuple[float, ...], t_end: str):
    """Write scenario ``name`` with its events moved to ``times`` (s) and ``t_end`` to ``path``; built from the
    loaded file's data, so a renamed key fails here instead of leaving the events where they were."""
    import yaml

    from qsdc_ros.scenario import load_scenario

    data = yaml.safe_load(Path(load_scenario(name).source).read_text())
    events = data["events"]
    assert len(events) == len(times), f"{name} has {len(events)} events, not {len(times)}"
    for event, at in zip(events, times, strict=True):
        event["at"] = f"{at} s"
    data["name"], data["settings"]["t_end"] = f"{name}-short", t_end
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert sorted({e.at for e in load_scenario(str(path)).spec.events}) == sorted(set(times))
    return path


class StepZero:
    """Step 0 of three-node's QSDC run as the in-process engine ran it (the per-DER path, as over ROS)."""

    def __init__(self):
        from qsdc_ros.engine import run_inproc
        from qsdc_ros.engine.factory import build_plant
        from qsdc_ros.engine.result import TelemetryLog
        from qsdc_ros.scenario import load_scenario

        scenario = load_scenario("three-node", {"t_end": "0.01"})  # one step
        self.sent = {}  # (source, destination) -> the TwinPair the engine delivered on that link

        def channel(step, source, destination, pair):
            assert step == 0
            self.sent[source, destination] = pair
            return pair

        self.result = run_inproc(scenario, "qsdc", channel=channel)
        self.measurements = build_plant(scenario, "qsdc").measurements(0)  # the plant's readings: inputs only
        row = list(self.result.telemetry["step"]).index(0)
        #: DER id -> {field: value} of its telemetry after step 0 (phase and pinner in rad, own-qubit Bloch vector)
        self.telemetry = {i: {f: float(self.result.telemetry[f"{f}_{i}"][row]) for f in TelemetryLog.FIELDS}
                          for i in scenario.spec.ids}

    def pairs_to(self, receiver: int) -> dict:
        """Sender -> the pair it sent ``receiver`` at step 0."""
        return {s: pair for (s, r), pair in self.sent.items() if r == receiver}


def wait_for(what: str, predicate, limit_s: float, detail=lambda: ""):
    """Until ``predicate()`` returns something true (returned), at most ``limit_s`` s of wall time on the reference
    host (:func:`timing.deadline` of it here); then a failure naming ``what`` (and ``detail()``)."""
    limit = deadline(limit_s)
    end = time.monotonic() + limit
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    pytest.fail(f"not seen within {limit:.0f} s: {what}{detail()}")


# --- ROS runs compared with the in-process engine -------------------------------------------------------------
def ros_run(scenario: str, controller: str | None, settings: dict, out: Path, **options) -> Path:
    """:func:`qsdc_ros.ros.launch.launcher.run_scenario` with the :data:`PATIENT` timeouts (unless ``options`` name
    their own); returns ``out``."""
    from qsdc_ros.ros.launch.launcher import run_scenario

    run_scenario(scenario, controller, settings, out, **{**PATIENT, **options})
    return out


def ros_runs(runs: list[tuple], return_errors: bool = False) -> list:
    """Several ROS runs at once, each as :func:`ros_run` would run it: ``runs`` holds ``(scenario, controller,
    settings, out, options)`` tuples; returns the ``out`` folders. Each run has a free ROS domain of its own; the
    processes are started one run after the other from this thread (their parent-death signal is bound to it),
    then every run is awaited and stopped on a thread of its own, so that the runs' start-up and shutdown waits
    overlap. Raises the first run's error, after stopping every run (with ``return_errors``: a failed run's
    exception takes the place of its folder in the list)."""
    import contextlib

    from qsdc_ros.plan import build_plan
    from qsdc_ros.ros.launch.isolation import free_domain
    from qsdc_ros.ros.launch.launcher import RosRun

    launched = [RosRun(build_plan(scenario, controller, settings, **{**PATIENT, **options}), out)
                for scenario, controller, settings, out, options in runs]
    errors: list[BaseException | None] = [None] * len(launched)

    def finish(k: int) -> None:
        try:
            launched[k].wait()
        except BaseException as exc:
            errors[k] = exc
        finally:
            launched[k].stop()

    with contextlib.ExitStack() as domains:
        started = []
        try:
            for run in launched:
                run.start(domains.enter_context(free_domain()))
                started.append(run)
            threads = [threading.Thread(target=finish, args=(k,), daemon=True) for k in range(len(launched))]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join()
        finally:
            for run in started:  # after a failure or a timeout here; a no-op for runs already stopped
                run.stop()
                run.close()
    outs = [out for *_, out, _options in runs]
    if return_errors:
        return [error if error is not None else out for error, out in zip(errors, outs, strict=True)]
    for error in errors:
        if error is not None:
            raise error
    return outs


def silences(out: Path) -> list[str]:
    """What a ROS run's outputs say of DERs left out: the plant's "did not answer" / "not answering" notes
    (summary.json) and the DERs' "stepping without them" lines (logs/*.log)."""
    found = [w for w in json.loads((out / "summary.json").read_text())["warnings"]
             if "did not answer" in w or "not answering" in w]
    for log in sorted((out / "logs").glob("*.log")):
        found += [f"{log.name}: {line.strip()}" for line in log.read_text(errors="replace").splitlines()
                  if "stepping without them" in line]
    return found


def assert_nobody_silent(out: Path) -> None:
    """No DER was counted silent in the run of ``out``: a trajectory comparison that fails after this one passed
    is a real difference, not a starved DER."""
    found = silences(out)
    assert not found, (f"{len(found)} time(s) a DER went unheard in {out}, so its trajectories cannot be the "
                       f"in-process ones:\n" + "\n".join(found[:20]))


def assert_same_columns(got: dict, expected: dict, what: str = "") -> None:
    """The same columns, in order, with the same values bit for bit (NaN equals NaN, nothing else differs)."""
    assert list(got) == list(expected), what
    for name, values in expected.items():
        np.testing.assert_array_equal(got[name], values, err_msg=f"{what} {name}".strip())


def assert_bit_identical(out: Path, inproc) -> dict:
    """The ROS run of ``out`` gave ``inproc``'s trajectories bit for bit, after :func:`assert_nobody_silent`
    (so that a difference says why); returns the ROS columns."""
    from qsdc_ros.engine.result import read_columns_csv

    assert_nobody_silent(out)
    ros = read_columns_csv(out / "trajectories.csv")
    assert_same_columns(ros, inproc.columns, str(out))
    return ros


# --- the session's three-node run served live (tests/conftest.py: three_node_live_run) ---------------------------
#: its simulated time (s), paced: the lockstep takes that long in wall time; and its steps
LIVE_T_END, LIVE_STEPS = 3.0, 300
FOXGLOVE_SUBPROTOCOL = "foxglove.sdk.v1"


@dataclass
class LiveRun:
    """A run served live while a WebSocket client watched it."""

    out: Path  #: the run's output folder
    port: int  #: the live view's TCP port
    stderr: str  #: what `qsdc run` wrote on stderr
    seen: dict | None  #: what the client saw (:func:`watch_live_view`), None if it failed
    watch_error: str | None  #: why the client failed, or None


def run_live(root: Path, plan) -> LiveRun:
    """`qsdc run --plan` of ``plan`` (whose recorder serves the live view) in ``root``, watched by
    :func:`watch_live_view` until the run ends. A client that fails is recorded, not raised, so the tests of the
    run itself still have it; a run that fails fails here."""
    import asyncio
    import sys

    plan_path = plan.save(root / "plan.yaml")
    out, port = root / "run", int(plan.node("recorder").foxglove.rsplit(":", 1)[1])
    with open(root / "stdout.txt", "w") as stdout, open(root / "stderr.txt", "w") as stderr:
        proc = subprocess.Popen([sys.executable, "-m", "qsdc_ros.cli", "run", "--plan", str(plan_path), "--out",
                                 str(out), "-q"], stdout=stdout, stderr=stderr, text=True)
        try:
            seen, error = None, None
            try:
                seen = asyncio.run(watch_live_view(f"ws://127.0.0.1:{port}", proc, time.monotonic() + deadline(240)))
            except Exception as exc:
                error = f"{type(exc).__name__}: {exc}"
            proc.wait(timeout=deadline(120))
        finally:
            stop_process(proc)
            kill_listed(out / "logs" / "pids.txt")
    text = (root / "stderr.txt").read_text()
    assert proc.returncode == 0, f"qsdc run exited with status {proc.returncode}:\n{text[-3000:]}"
    return LiveRun(out, port, text, seen, error)


async def watch_live_view(url: str, proc: subprocess.Popen, until: float) -> dict:
    """Connect to the live view (retrying while the run starts), subscribe to every channel it advertises and
    collect what it sends until the server closes the connection (the ``websockets`` package, offering
    Foxglove's subprotocol)."""
    import asyncio

    import websockets

    while True:
        try:
            ws = await websockets.connect(url, subprotocols=[FOXGLOVE_SUBPROTOCOL], open_timeout=2)
            break
        except (OSError, asyncio.TimeoutError, websockets.exceptions.InvalidHandshake):
            if time.monotonic() > until or proc.poll() is not None:
                raise AssertionError(f"no live view at {url} (run exit status {proc.poll()})") from None
            await asyncio.sleep(0.2)
    seen = {"server_info": None, "channels": {}, "messages": {}, "subprotocol": ws.subprotocol}
    by_subscription = {}
    async with ws:
        while time.monotonic() < until:
            try:
                frame = await asyncio.wait_for(ws.recv(), 1.0)
            except asyncio.TimeoutError:
                continue
            except websockets.exceptions.ConnectionClosed:
                break  # the recorder stopped serving: the run is over
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] == "serverInfo":
                    seen["server_info"] = op
                elif op["op"] == "advertise":
                    subscriptions = []
                    for channel in op["channels"]:
                        seen["channels"][channel["topic"]] = channel
                        by_subscription[channel["id"]] = channel["topic"]
                        subscriptions.append({"id": channel["id"], "channelId": channel["id"]})
                    await ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
            else:
                opcode, subscription, log_time = struct.unpack_from("<BIQ", frame)
                assert opcode == 0x01, f"unexpected binary opcode {opcode}"
                seen["messages"].setdefault(by_subscription[subscription], []).append((log_time, frame[13:]))
    return seen



# --- child processes ---------------------------------------------------------------------------------------------
def stop_process(proc: subprocess.Popen, sig: int = signal.SIGINT, grace_s: float = 20.0, group: bool = False) -> int:
    """``sig`` to ``proc``, SIGKILL after ``grace_s`` (on the reference host: :func:`timing.deadline`), and with
    ``group`` (a child started with ``start_new_session=True``) SIGKILL to what is left of its process group; its
    exit status. For a test's ``finally``: whatever state the child is in, it is gone afterwards."""
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            proc.send_signal(sig)
        try:
            proc.wait(timeout=deadline(grace_s))
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if group:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode


def kill_listed(pids_file: Path) -> list[int]:
    """SIGKILL the processes a run listed in ``pids_file`` (``NAME PID`` lines) that still run that run's
    command line (so a PID the kernel has since given to another process is left alone); the PIDs killed."""
    killed = []
    if not pids_file.exists():
        return killed
    plan = str(pids_file.parent.parent)
    for line in pids_file.read_text().splitlines():
        pid = int(line.split()[1])
        try:
            if plan in Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace"):
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
        except (OSError, ProcessLookupError):
            pass
    return killed


class LineReader:
    """The lines of a child's text stream, read on a thread, so a test can wait for one with a deadline
    (a plain ``readline()`` blocks past any deadline while the child prints nothing)."""

    def __init__(self, stream):
        self.lines: list[str] = []
        self._queue: queue.Queue = queue.Queue()
        self._thread = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._thread.start()

    def _read(self, stream) -> None:
        for line in stream:
            self._queue.put(line)
        self._queue.put(None)  # end of stream

    def wait_for(self, pattern: str, limit_s: float) -> re.Match | None:
        """The first line matching ``pattern`` (a regular expression) within ``limit_s`` s on the reference host
        (:func:`timing.deadline` of it here), or None (at the deadline, or when the stream ended without one)."""
        end = time.monotonic() + deadline(limit_s)
        while True:
            try:
                line = self._queue.get(timeout=max(0.0, end - time.monotonic()))
            except queue.Empty:
                return None
            if line is None:
                return None
            self.lines.append(line)
            if found := re.search(pattern, line):
                return found
