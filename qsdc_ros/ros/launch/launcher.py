"""``qsdc run --plan P`` / ``qsdc run SCENARIO --engine ros``: the processes of a run plan on this host.

The launcher starts every process of the plan (one per DER, or several DER
nodes composed into one, the plant, the eavesdropper, the recorder) in an
isolated ROS domain (the plan's, or a free ROS_DOMAIN_ID held for the run),
shows the plant's progress, and stops everything cleanly when the plant is
done, on Ctrl-C or SIGTERM, and when a process hosting anything but DERs
dies. A process of DERs that dies is reported and left to the plant, which
counts its DERs as disconnected after its timeout (the plug-and-play path).
Every child also gets SIGTERM if the launcher itself dies (Linux parent-death
signal), so no process outlives it. The plan that ran is ``DIR/plan.yaml``;
the PIDs of a run are listed in ``DIR/logs/pids.txt``.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING

from ...plan import build_plan
from ...plan.model import STOP_STAGE, RunPlan
from ...plan.run_end import RunEnd
from ..nodes.stdout_lines import PLANT_GONE, PLANT_HEARD, RUN_END_PREFIX, read_progress
from ..transport.discovery import PROFILE_VARIABLES, discovery_environment
from ..transport.udp_sockets import receive_buffer_shortfall
from .isolation import free_domain

if TYPE_CHECKING:
    from .host_agent import HostAgent  # imported where used: it needs rclpy

#: the other stages: a DER drains its input (2 s at most) and waits for its acknowledgements (hosting.ACK_LIMIT_S)
STOP_GRACE_S = 50.0
#: the recorders' stage: they drain their backlog (at most RecorderNode.DRAIN_LIMIT_S) and close the bag
RECORDER_GRACE_S = 90.0


class LaunchError(RuntimeError):
    """A process of the run failed; the message names it and quotes its log."""


def cpu_seconds_of(pid: int) -> float | None:
    """User + system CPU time (s) of process ``pid`` so far (from /proc); None once it has gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def _die_with_parent() -> None:  # runs in the child between fork and exec
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def _tail(path: Path, lines: int = 15) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    except OSError:
        return "(no log)"


class RosRun:
    """The processes of one run plan on this host, and their orderly start and stop.

    Parameters
    ----------
    plan : RunPlan
    outdir : pathlib.Path
        Output folder: ``plan.yaml``, the plant's results, the MCAP files and ``logs/``.
    host : str, optional
        Start only this host's processes (default: every process of the plan).
    control : path-like, optional
        A file of fault-injection requests, read while the run goes on: lines ``kill PROCESS`` (SIGKILL, see
        :meth:`kill`) and ``restart PROCESS`` (:meth:`restart`), appended by a fault injector (``qsdc chaos``);
        each one done is logged to stderr as ``qsdc: control: ...``.
    """

    def __init__(self, plan: RunPlan, outdir, host: str | None = None, control=None):
        self.plan, self.outdir = plan, Path(outdir)
        self.host = host
        self.control, self._control_at = (Path(control) if control else None), 0
        self.processes = [p.name for p in (plan.processes_on(host) if host else plan.processes.values())]
        self.plant_process = plan.plant.process if plan.plant.process in self.processes else None
        self.children: dict[str, subprocess.Popen] = {}
        self.logs = self.outdir / "logs"
        self._lines: queue.Queue = queue.Queue()
        self._stopping = False
        self.end: RunEnd | None = None
        self.agent: HostAgent | None = None  # on a host without the plant
        self.lost: set[str] = set()
        #: on a host without the plant: this host's processes whose nodes hear the plant now, and since when
        #: (``time.monotonic()``) none has, once one had
        self.hearing: set[str] = set()
        self.plant_gone_since: float | None = None
        self.plant_heard = False  # a process of this host heard the plant at least once
        self.env: dict = {}
        self.pids = self.logs / (f"pids-{host}.txt" if host else "pids.txt")

    # --- processes ------------------------------------------------------------
    def der_only(self, process: str) -> bool:
        """True when ``process`` hosts nothing but DERs (losing it is a plug-and-play event)."""
        return all(n.role == "der" for n in self.plan.nodes_of(process))

    def process_of_der(self, der_id: int) -> str:
        """The process that hosts DER ``der_id``."""
        return self.plan.node(self.plan.ders()[der_id]).process

    def restart(self, process: str) -> None:
        """Start ``process`` again (after it died); its DERs rejoin once they answer the plant, its recorders
        add the next file to their bags (``--resume``)."""
        self._spawn(process, resume=True)

    def kill(self, process: str) -> int:
        """SIGKILL ``process`` (a fault injected on purpose: the run goes on without it until :meth:`restart`,
        whatever it hosts but the plant); its PID."""
        if process == self.plant_process:
            raise LaunchError("the plant is not killed: the run ends with it")
        proc = self.children[process]
        self.lost.add(process)  # before it dies, so that its death is never taken for a failure
        self.hearing.discard(process)
        proc.kill()
        proc.wait()
        return proc.pid

    def restart_der(self, der_id: int) -> None:
        """Start the process of DER ``der_id`` again."""
        self.restart(self.process_of_der(der_id))

    def _spawn(self, process: str, resume: bool = False) -> None:
        log = open(self.logs / f"{process}.log", "a")  # noqa: SIM115 (the child's stderr; its pump thread closes it)
        cmd = [sys.executable, "-m", "qsdc_ros.ros.nodes.process", "--plan", str(self.plan_path), "--name", process,
               "--out", str(self.outdir)] + (["--resume"] if resume else [])
        # every process's stdout is read: the plant's progress and run end, and on a host without the plant the
        # run's end as its nodes heard it
        proc = subprocess.Popen(cmd, env=self.env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=log,
                                start_new_session=True, preexec_fn=_die_with_parent, text=True)
        self.children[process] = proc
        self.lost.discard(process)
        with open(self.pids, "a") as fh:
            fh.write(f"{process} {proc.pid}\n")
        pump = threading.Thread(target=self._pump, args=(process, proc, log), daemon=True)
        pump.start()
        if process == self.plant_process:
            self._pump_thread = pump

    def _pump(self, process: str, proc: subprocess.Popen, log) -> None:
        assert proc.stdout is not None  # spawned with stdout=PIPE
        for line in proc.stdout:
            log.write(line)
            log.flush()
            self._lines.put((process, line.rstrip("\n")))
        log.close()

    def start(self, domain_id: int | None = None) -> None:
        """Write the plan that runs (with its domain id) to ``DIR/plan.yaml`` and spawn every process:
        the recorders first, then the plant, the attackers and the DERs."""
        if domain_id is not None:
            self.plan = self.plan.with_ros(domain_id=domain_id)
        if self.plan.ros.domain_id is None:
            raise LaunchError("the plan has no ROS domain id; give one or let RosRun.run pick a free one")
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.logs.mkdir(exist_ok=True)
        self.plan_path = self.plan.save(self.outdir / "plan.yaml")
        self.env = dict(os.environ, PYTHONUNBUFFERED="1", MPLBACKEND="Agg")
        self.pids.write_text("")
        profile = next((v for k, v in discovery_environment(self.plan).items() if k in PROFILE_VARIABLES), None)
        shortfall = receive_buffer_shortfall(profile) if profile else None
        if shortfall:
            print(f"qsdc: warning: {shortfall}", file=sys.stderr, flush=True)
        if self.plant_process is None:  # the run's end reaches this host as data
            from .host_agent import HostAgent

            if self.host is None:
                raise LaunchError("the plant's process is not among this launch's: give the host it runs on")
            self.agent = HostAgent(self.plan, self.host)
        for proc in sorted(self.processes, key=lambda p: -self.plan.stop_stage(p)):
            self._spawn(proc)

    def cpu_seconds(self) -> dict[str, float]:
        """User + system CPU time (s) of each child still running (from /proc), for profiles."""
        out = {name: cpu_seconds_of(proc.pid) for name, proc in self.children.items()}
        return {name: s for name, s in out.items() if s is not None}

    def stop(self, names=None) -> None:
        """SIGINT, then SIGKILL after a grace period, for ``names`` (default: all still running).

        In stages: the attacker first, then the DERs and the plant, the recorders last, so each stage
        still has its readers while it delivers what it sent, and every count it reports is complete.
        """
        self._stopping = True
        if names is not None:
            self._signal_and_wait(names)
            return
        last = max(STOP_STAGE.values())
        for stage in sorted({self.plan.stop_stage(p) for p in self.children}):
            self._signal_and_wait([p for p in self.children if self.plan.stop_stage(p) == stage],
                                  RECORDER_GRACE_S if stage == last else STOP_GRACE_S)

    def _signal_and_wait(self, names, grace_s: float = STOP_GRACE_S) -> None:
        procs = [(n, p) for n, p in self.children.items() if n in names and p.poll() is None]
        for _, proc in procs:
            with contextlib.suppress(ProcessLookupError):
                proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + grace_s
        for _, proc in procs:
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def run(self, progress=None) -> RunEnd:
        """Start (in the plan's domain, or a free one held for the run), wait for the run's end, and stop
        everything, whatever happens; returns the run's end."""
        if self.plan.ros.domain_id is not None:
            try:
                self.start()
                return self.wait(progress)
            finally:
                self.stop()
                self.close()
        with free_domain() as domain_id:
            try:
                self.start(domain_id)
                return self.wait(progress)
            finally:
                self.stop()
                self.close()

    def close(self) -> None:
        """Tear down the host agent, if any."""
        if self.agent is not None:
            self.agent.close()
            self.agent = None

    def peer_silence_limit(self) -> float:
        """How long (s) the plant may be silent before this host counts its peers as gone: five answer
        timeouts (at least 10 s)."""
        return max(10.0, 5.0 * self.plan.lockstep.timeout)

    def plant_lost(self) -> str | None:
        """Why this host (without the plant) counts the plant as gone, or None while it may still be there.

        Two witnesses: the host agent's /clock, once it heard one, silent for :meth:`peer_silence_limit`; and
        this host's own processes, whose nodes matched the plant's run-end writer and lost it again (DDS drops
        a writer whose process ended or whose lease expired). Before either heard the plant, the start-up
        limit (plus 30 s) from the start. The run's end reaches the host through its processes too, so a host
        agent that never hears the plant costs nothing while they do."""
        agent, now = self.agent, time.monotonic()
        assert agent is not None  # asked only on a host without the plant
        if agent.last_clock is not None and agent.silence() > self.peer_silence_limit():
            return f"no /clock for {agent.silence():.0f} s"
        if self.plant_gone_since is not None and now - self.plant_gone_since > self.peer_silence_limit():
            return f"its nodes lost it {now - self.plant_gone_since:.0f} s ago"
        if (not (agent.last_clock is not None or self.plant_heard)
                and agent.silence() > self.plan.lockstep.startup_timeout + 30.0):
            return f"not heard in {agent.silence():.0f} s"
        return None

    def _heard(self, process: str, line: str) -> None:
        if line == PLANT_HEARD:
            self.hearing.add(process)
            self.plant_gone_since, self.plant_heard = None, True
        elif process in self.hearing:
            self.hearing.discard(process)
            if not self.hearing:
                self.plant_gone_since = time.monotonic()

    def wait(self, progress=None) -> RunEnd:
        """Until the run ends (the plant's process says so, or on another host, the plant's announcement);
        raises LaunchError if the run failed, the plant vanished, or a process other than DERs dies first."""
        plant = self.children.get(self.plant_process) if self.plant_process is not None else None
        while self.end is None:
            try:
                process, line = self._lines.get(timeout=0.2)
                # on the plant's host only the plant's process says the run is over (once its outputs are
                # written); elsewhere any process whose node heard the plant's announcement
                told = self.plant_process is None or process == self.plant_process
                steps = read_progress(line)
                if steps is not None and progress and process == self.plant_process:
                    progress(*steps)
                elif line.startswith(RUN_END_PREFIX) and told:
                    end = RunEnd.loads(line[len(RUN_END_PREFIX):])
                    if end.run_id == self.plan.run_id:
                        self.end = end
                elif line in (PLANT_HEARD, PLANT_GONE) and self.plant_process is None:
                    self._heard(process, line)
            except queue.Empty:
                pass
            if self.agent is not None:
                self.end = self.end or self.agent.end
                why = self.plant_lost() if self.end is None else None
                if why is not None:
                    raise LaunchError(f"no word from the plant (host {self.plan.host_of(self.plan.plant.name)}): "
                                      f"{why}: its host is gone or cut off")
            if plant is not None and plant.poll() is not None and self._lines.empty():
                self._pump_thread.join(timeout=5.0)  # what it printed last may still be in the pipe
                if self._lines.empty():
                    break
            self._check_children()
            if self.control is not None and self.end is None:
                self._obey()
        if self.end is None:
            if self._stopping:
                return RunEnd(self.plan.run_id, "stopped", "stopped by the launcher")
            assert plant is not None  # without the plant here, the loop ends only with the run's end
            plant.wait()
            raise LaunchError(f"the plant's process {self.plant_process} exited with status {plant.returncode}:\n"
                              f"{_tail(self.logs / f'{self.plant_process}.log')}")
        if self.end.status == "failed":
            raise LaunchError(f"the run failed: {self.end.detail}")
        return self.end

    def _obey(self) -> None:
        """Carry out the requests appended to the control file since it was read last."""
        if self.control is None:
            return
        try:
            with open(self.control) as fh:
                fh.seek(self._control_at)
                text = fh.read()
        except OSError:
            return
        done = text[:text.rfind("\n") + 1]  # whole lines only: the writer may be half-way through one
        self._control_at += len(done.encode())
        for line in done.splitlines():
            verb, _, name = line.strip().partition(" ")
            try:
                if verb == "kill" and name in self.children and self.children[name].poll() is None:
                    pid = self.kill(name)
                    print(f"qsdc: control: killed {name} (pid {pid})", file=sys.stderr, flush=True)
                elif verb == "restart" and name in self.processes and (
                        name not in self.children or self.children[name].poll() is not None):
                    self.restart(name)
                    print(f"qsdc: control: restarted {name} (pid {self.children[name].pid})", file=sys.stderr,
                          flush=True)
                elif line.strip():
                    print(f"qsdc: control: ignored {line.strip()!r}", file=sys.stderr, flush=True)
            except LaunchError as exc:
                print(f"qsdc: control: refused {line.strip()!r}: {exc}", file=sys.stderr, flush=True)

    def _check_children(self) -> None:
        for name, proc in list(self.children.items()):
            if name == self.plant_process or proc.poll() is None or self._stopping or name in self.lost:
                continue
            if self.der_only(name):
                # lost DERs are a plug-and-play event the plant rides through, not a failure of the run
                self.lost.add(name)
                self.hearing.discard(name)  # its going says nothing about the plant
                print(f"qsdc: warning: {name} exited with status {proc.returncode}; the plant goes on "
                      f"without its DERs (log: {self.logs / (name + '.log')})", file=sys.stderr)
                continue
            raise LaunchError(f"process {name} exited with status {proc.returncode} during the run:\n"
                              f"{_tail(self.logs / f'{name}.log')}")


def _terminate_as_interrupt(signum, frame):
    """SIGTERM to the launcher stops the run exactly as Ctrl-C does."""
    raise KeyboardInterrupt


def run_ros(plan: RunPlan, outdir, progress=None, host: str | None = None, control=None) -> RunEnd:
    """Run a plan on this host (every process, or with ``host`` only that host's share; ``control``: a file of
    fault-injection requests, see :class:`RosRun`); returns the run's end.

    Raises
    ------
    LaunchError
        When a process fails; everything is stopped first.
    KeyboardInterrupt
        On Ctrl-C or SIGTERM, after stopping everything cleanly.
    """
    run = RosRun(plan, outdir, host, control)
    if threading.current_thread() is not threading.main_thread():  # signal handlers are the main thread's
        return run.run(progress)
    # SIGINT too: a process started in the background by a shell (``qsdc run ... &``, a CI script) inherits
    # SIGINT ignored, and Python then never raises KeyboardInterrupt: the run would go on to its end
    previous = {sig: signal.signal(sig, handler) for sig, handler in
                ((signal.SIGTERM, _terminate_as_interrupt), (signal.SIGINT, signal.default_int_handler))}
    try:
        return run.run(progress)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def run_scenario(scenario: str, controller: str | None, settings: dict, outdir, progress=None,
                 **plan_options) -> RunEnd:
    """Build the plan of ``scenario`` (options as for :func:`qsdc_ros.plan.build_plan`) and run it on this host."""
    return run_ros(build_plan(scenario, controller, settings, **plan_options), outdir, progress)
