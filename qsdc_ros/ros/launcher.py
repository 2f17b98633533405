"""``qsdc run SCENARIO --engine ros``: one OS process per DER, the plant, the eavesdropper and the recorder.

All run in an isolated ROS domain (a free ROS_DOMAIN_ID held for the run,
discovery limited to this host). The launcher shows the plant's progress and
stops everything cleanly when the plant is done, on Ctrl-C or SIGTERM, and
when the plant, the eavesdropper or the recorder dies. A DER that dies is
reported and left to the plant, which counts it as disconnected after its
timeout (the plug-and-play path). Every child also gets SIGTERM if the
launcher itself dies (Linux parent-death signal), so no process outlives it.
The PIDs of a run are listed in ``logs/pids.txt``.
"""

from __future__ import annotations

import ctypes
import os
import queue
import secrets
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from .isolation import RUN_ID_ENV, free_domain

STOP_GRACE_S = 10.0


class LaunchError(RuntimeError):
    """A process of the run failed; the message names it and quotes its log."""


def parse_attack(text: str | None):
    """``forge:1>2:0.3`` or ``replay:1>2:50`` -> (kind, link, value or ""); None for no attack."""
    if not text:
        return None
    parts = text.split(":")
    if len(parts) not in (2, 3) or parts[0] not in ("forge", "replay") or ">" not in parts[1]:
        raise ValueError(f"an attack is forge:I>J[:PHASE] or replay:I>J[:LAG], got {text!r}")
    return parts[0], parts[1], parts[2] if len(parts) == 3 else ""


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
    """The processes of one ROS run and their orderly start and stop.

    Parameters
    ----------
    scenario : str
        Scenario name or path (passed to every process).
    controller : str
    settings : dict of str to str
        ``--set`` values, seed included.
    outdir : pathlib.Path
        Output folder: the plant's results, ``eve.mcap``, ``run.mcap`` and ``logs/``.
    ids : list of int
        The scenario's DER ids.
    executor : {"events", "single"}
    eavesdrop, record : bool
        Start the eavesdropper / the run recorder.
    links : str, optional
        Links the eavesdropper taps ("1-2,3>4"); all by default.
    realtime : bool
        Pace the plant to the wall clock.
    timeout : float
        The plant's per-step answer timeout (s).
    """

    def __init__(self, scenario: str, controller: str, settings: dict, outdir: Path, ids, executor="events",
                 eavesdrop=True, record=True, links=None, realtime=False, timeout=2.0, skeleton=False,
                 keystore=None, attack=None, intercept_resend=False):
        self.scenario, self.controller, self.settings = scenario, controller, settings
        self.outdir, self.ids, self.executor = Path(outdir), list(ids), executor
        self.eavesdrop, self.record, self.links = eavesdrop, record, links
        self.realtime, self.timeout, self.skeleton = realtime, timeout, skeleton
        self.keystore, self.attack = keystore, parse_attack(attack)
        self.intercept_resend = intercept_resend
        if intercept_resend and (not eavesdrop or links):
            raise ValueError("intercept-resend needs the eavesdropper on every link")
        self.children: dict[str, subprocess.Popen] = {}
        self.logs = self.outdir / "logs"
        self._lines: queue.Queue = queue.Queue()
        self._stopping = False
        self.lost: set[str] = set()

    # --- processes ------------------------------------------------------------
    def _common(self) -> list[str]:
        args = ["--scenario", self.scenario, "--controller", self.controller, "--executor", self.executor]
        for key, value in self.settings.items():
            args += ["--set", f"{key}={value}"]
        return args

    def restart_der(self, der_id: int) -> None:
        """Start DER ``der_id`` again (after it died); it rejoins once it answers the plant."""
        self._spawn(f"der{der_id}", self._der_args(der_id), self.env)

    def _spawn(self, name: str, args: list[str], env: dict, capture: bool = False) -> None:
        log = open(self.logs / f"{name}.log", "w")
        cmd = [sys.executable, "-m", "qsdc_ros.cli", *args]
        proc = subprocess.Popen(cmd, env=env, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE if capture else log, stderr=log,
                                start_new_session=True, preexec_fn=_die_with_parent, text=True)
        self.children[name] = proc
        self.lost.discard(name)
        with open(self.logs / "pids.txt", "a") as fh:
            fh.write(f"{name} {proc.pid}\n")
        if capture:
            threading.Thread(target=self._pump, args=(proc, log), daemon=True).start()

    def _pump(self, proc: subprocess.Popen, log) -> None:
        for line in proc.stdout:
            log.write(line)
            log.flush()
            self._lines.put(line.rstrip("\n"))

    def expected_ready(self) -> list[str]:
        """Names the plant waits for on /qsdc/ready before the first step."""
        names = [f"der{i}" for i in self.ids] + (["forger"] if self.attack else [])
        if self.eavesdrop and self.controller != "none":
            names.append("eavesdropper")
        if self.record:
            names.append("recorder")
        return names

    def start(self, domain_id: int) -> None:
        """Spawn the plant, the recorders, the forger (if any) and the DERs in ROS domain ``domain_id``."""
        self.outdir.mkdir(parents=True, exist_ok=True)
        self.logs.mkdir(exist_ok=True)
        env = self.env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                              PYTHONUNBUFFERED="1", MPLBACKEND="Agg", **{RUN_ID_ENV: secrets.token_hex(4)})
        (self.logs / "pids.txt").write_text("")
        plant = ["plant", *self._common(), "--out", str(self.outdir), "--timeout", str(self.timeout)]
        for name in self.expected_ready():
            plant += ["--expect", name]
        if self.realtime:
            plant.append("--realtime")
        if self.skeleton:
            plant.append("--skeleton")
        if self.record:
            plant.append("--recorded")
        self._spawn("plant", plant, env, capture=True)
        if self.record:
            self._spawn("recorder", ["recorder", *self._common(), "--out", str(self.outdir / "run.mcap")], env)
        if self.eavesdrop and self.controller != "none":
            eve = ["eavesdropper", *self._common(), "--out", str(self.outdir / "eve.mcap")]
            if self.links:
                eve += ["--links", self.links]
            if self.intercept_resend:
                eve.append("--intercept-resend")
            if self.attack:
                eve += ["--attacked-links", self.attack[1]]
            self._spawn("eavesdropper", eve, env)
        if self.attack:
            kind, link, value = self.attack
            extra = ["--phase", value] if kind == "forge" and value else ["--lag", value] if value else []
            self._spawn("forger", ["forger", *self._common(), "--kind", kind, "--link", link, *extra], env)
        for i in self.ids:
            self._spawn(f"der{i}", self._der_args(i), env)

    def _der_args(self, der_id: int) -> list[str]:
        tapped = self.eavesdrop and self.controller != "none"
        return (["der", *self._common(), "--der-id", str(der_id)] + (["--skeleton"] if self.skeleton else [])
                + (["--recorded"] if self.record else [])
                + (["--tapped-links", self.links or "all"] if tapped else [])
                + (["--attacked-links", self.attack[1]] if self.attack else [])
                + (["--keystore", str(self.keystore)] if self.keystore else [])
                + (["--listen-prefix", "/qsdc/intercepted"] if self.intercept_resend else []))

    def cpu_seconds(self) -> dict[str, float]:
        """User + system CPU time (s) of each child still running (from /proc), for profiles."""
        tick = os.sysconf("SC_CLK_TCK")
        out = {}
        for name, proc in self.children.items():
            try:
                fields = Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
                out[name] = (int(fields[11]) + int(fields[12])) / tick
            except (OSError, IndexError, ValueError):
                pass
        return out

    def stop(self, names=None) -> None:
        """SIGINT, then SIGKILL after a grace period, for ``names`` (default: all still running).

        In stages: the attacker first, then the DERs and the plant, the recorders last, so each stage
        still has its readers while it delivers what it sent, and every count it reports is complete.
        """
        self._stopping = True
        if names is None:
            attackers = [n for n in ("forger",) if n in self.children]
            recorders = [n for n in ("eavesdropper", "recorder") if n in self.children]
            self._signal_and_wait(attackers)
            self._signal_and_wait([n for n in self.children if n not in attackers + recorders])
            self._signal_and_wait(recorders)
        else:
            self._signal_and_wait(names)

    def _signal_and_wait(self, names) -> None:
        procs = [(n, p) for n, p in self.children.items() if n in names and p.poll() is None]
        for _, proc in procs:
            try:
                proc.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + STOP_GRACE_S
        for _, proc in procs:
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def run(self, progress=None) -> None:
        """Start in a free ROS domain, wait for the plant, and stop everything, whatever happens."""
        with free_domain() as domain_id:
            try:
                self.start(domain_id)
                self.wait(progress)
            finally:
                self.stop()

    def wait(self, progress=None) -> None:
        """Until the plant exits; raises LaunchError if it fails or another process dies first."""
        plant = self.children["plant"]
        while True:
            try:
                line = self._lines.get(timeout=0.2)
                if line.startswith("progress ") and progress:
                    done, total = (int(x) for x in line.split()[1:3])
                    progress(done, total)
            except queue.Empty:
                pass
            if plant.poll() is not None and self._lines.empty():
                break
            for name, proc in list(self.children.items()):
                if name == "plant" or proc.poll() is None or self._stopping or name in self.lost:
                    continue
                if name.startswith("der"):
                    # a lost DER is a plug-and-play event the plant rides through, not a failure of the run
                    self.lost.add(name)
                    print(f"qsdc: warning: {name} exited with status {proc.returncode}; the plant goes on "
                          f"without it (log: {self.logs / (name + '.log')})", file=sys.stderr)
                    continue
                raise LaunchError(f"process {name} exited with status {proc.returncode} during the run:\n"
                                  f"{_tail(self.logs / f'{name}.log')}")
        if plant.returncode != 0:
            raise LaunchError(f"the plant exited with status {plant.returncode}:\n{_tail(self.logs / 'plant.log')}")


def _terminate_as_interrupt(signum, frame):
    """SIGTERM to the launcher stops the run exactly as Ctrl-C does."""
    raise KeyboardInterrupt


def run_ros(scenario: str, controller: str, settings: dict, outdir: Path, ids, progress=None, **options) -> Path:
    """Run a scenario as a multi-process ROS network; returns the output folder.

    Raises
    ------
    LaunchError
        When a process fails; everything is stopped first.
    KeyboardInterrupt
        On Ctrl-C or SIGTERM, after stopping everything cleanly.
    """
    run = RosRun(scenario, controller, settings, outdir, ids, **options)
    previous = signal.signal(signal.SIGTERM, _terminate_as_interrupt)
    try:
        run.run(progress)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return Path(outdir)
