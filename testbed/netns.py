"""Several "hosts" on this machine, in Linux network namespaces, for tests of a ROS 2 system split over hosts.

Every host is a network namespace of its own with ``lo`` up and one interface, ``qsdc0``, carrying an
address from the benchmarking range 198.18.0.0/15 (host *i* of the list gets ``198.18.0.<i+1>/24``). All
hosts plug into one Ethernet switch, a Linux bridge living in a namespace of its own, so nothing of the
harness ever appears in the root namespace's network: no bridge, veth or TAP device, no address, no
route. The hosts have no route but their subnet and multicast (``224.0.0.0/4`` on ``qsdc0``), hence cannot
send anything to any address outside 198.18.0.0/24 and loopback. IPv6 is off in the harness's namespaces,
so the only traffic on the switch is what the processes under test send (plus ARP and IGMP).

A host without a :class:`LinkShape` is wired to the switch with a veth pair. A shaped host is wired
through a relay: a helper process (this file, run with ``relay``) owns a TAP device in the host and one on
the switch and forwards Ethernet frames between them, in order, after a delay (ms) per direction and with
a loss probability per frame and direction drawn from a seeded RNG (``tc netem`` is not available in this
kernel). Traffic between two shaped hosts crosses two relays, so its delay adds up.

``set_link(host, up=False)`` partitions a host: its switch port is put into the bridge state *disabled*,
which drops every frame in both directions while the host keeps its carrier (a real cable cut further
away, not an unplugged NIC: no link-down event reaches the processes); ``up=True`` joins it again.
``set_link(host, up=False, forget=True)`` also flushes the other hosts' ARP entries for it, as a partition
longer than their ARP cache would: their datagrams for it then wait in the kernel's neighbour queue at once.

Examples
--------
>>> with TestNetwork(["A", "B", "C"], links={"C": LinkShape(delay_ms=5, loss=0.01, seed=1)}) as net:
...     net.address("B")                                     # '198.18.0.2'
...     proc = net.popen("B", [sys.executable, "-m", "qsdc_ros.cli", ...], env=ros_env(domain_id))
...     net.set_link("C", up=False); net.set_link("C", up=True)   # a partition of C, both directions
...     net.kill_host("B")                                   # SIGKILL every process on B; returns their PIDs
...     net.shape("C")                                       # LinkStatus: shape, up, frame counters
...     sock = net.socket("A")                               # a UDP socket living in A's namespace

Lifetime and cleanup
--------------------
Everything is built in the constructor and removed by :meth:`TestNetwork.close` (``__exit__`` calls it,
also when the body raised; a constructor that fails halfway removes what it made). Names are unique per
instance: ``qsdcnet-<pid>x<random>-<host>`` for the namespaces (the switch is ``..-_switch``), so tests
running concurrently on this machine never meet. ``close()`` ends, by PID, every process started with
:meth:`TestNetwork.popen` (SIGTERM, then SIGKILL after ``grace_s``) and then every process still living in
one of the instance's namespaces (their descendants: a namespace is not freed while a process is in it),
stops the relays, closes the sockets of :meth:`TestNetwork.socket` and deletes the namespaces (their
devices go with them). Processes started by :meth:`popen` also get SIGKILL from the kernel when the
thread that started them dies (``PR_SET_PDEATHSIG``), and so do the relays; a harness killed outright
leaves only empty namespaces, which the next :class:`TestNetwork` removes (:func:`reap_stale`: an instance
holds ``flock`` on ``/run/qsdc-netns/<tag>.lock`` while it lives, so a free lock marks its namespaces
as stale), or by hand: ``python -m testbed.netns reap``.

Caveats for DDS
---------------
* Shaping is per host link, not per pair: between two shaped hosts the delays add up and the losses
  compound (5 ms and 1 % on both B and C: 10 ms and about 2 % from B to C, 5 ms and 1 % from B to A).
* The MTU is 1500 (``mtu=``). Fast DDS sends UDP datagrams of up to 64 KB (several samples packed
  together, e.g. a writer's resends) as IP fragments, and the loss applies per frame: a datagram of *k*
  fragments is lost with probability 1 - (1 - loss)^k (about 36 % for 44 fragments at 1 %).
* Multicast (Fast DDS discovery on 239.255.0.1) reaches every host: the bridge floods multicast
  (snooping off) and each host routes 224.0.0.0/4 to ``qsdc0``. Processes need
  ``ROS_AUTOMATIC_DISCOVERY_RANGE`` other than ``LOCALHOST`` (see :func:`ros_env`).
* Shared memory (``/dev/shm``) is common to all namespaces, but Fast DDS does not use it between hosts:
  its host id hashes the hostname with the IPv4 addresses, which differ per namespace. Measured (the
  rclpy test): data between hosts crosses the relay (DDS ping-pong median 25 ms over 2 x 10 ms), and a
  partitioned host's process never discovers the others.
* A partition drops frames; it does not end DDS participants. Frames already inside a relay when the
  link goes down still arrive (up to the delay later).
* The relay is a Python process: about 2-3 µs of CPU per frame; measured on this 2-core machine it
  forwards about 170 000 small frames/s flooded, and 20 000/s paced without loss also with two busy
  loops. It adds about 0.1-0.2 ms per direction on top of the delay (median; a loaded machine delays its
  wake-ups by milliseconds now and then: ``late`` counts the frames released over 1 ms late). The TAP
  queues hold 10 000 frames, so a relay stalled for 0.3 s at 30 000 frames/s loses nothing.
  ``python -m testbed.netns bench`` measures it again.
* Processes of :meth:`TestNetwork.popen` enter the namespace with ``setns`` and keep the root
  namespace's ``/sys`` (``ip netns exec`` would remount it); tools that read ``/sys/class/net`` see the
  wrong devices there (netlink, ``getifaddrs`` and so Fast DDS see the right ones).
* Start processes from a thread that outlives them (the main thread): the parent-death signal follows the
  thread that forked the child, not the process.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import fcntl
import json
import os
import random
import re
import secrets
import select
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["DirectionCounters", "LinkShape", "LinkStatus", "NetnsError", "TestNetwork", "measure_relay",
           "measure_rtt", "reap_stale", "ros_env", "skip_reason"]

NETNS_DIR = Path("/var/run/netns")
LOCK_DIR = Path("/run/qsdc-netns")
NS_PREFIX = "qsdcnet"
SWITCH = "_switch"
HOST_IF = "qsdc0"
BRIDGE = "qsdcbr"
SUBNET = "198.18.0"  # /24 out of the benchmarking range 198.18.0.0/15
MAX_HOSTS = 250

CLONE_NEWNET = 0x40000000
PR_SET_PDEATHSIG = 1
TUNSETIFF = 0x400454CA
IFF_TAP = 0x0002
IFF_NO_PI = 0x1000
SO_RCVBUFFORCE = getattr(socket, "SO_RCVBUFFORCE", 33)  # Linux values; Python 3.11 lacks these names
SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35)
MAX_FRAME = 65536
# Frames a TAP device holds for the relay to read (the kernel's default is 500): the relay rides out a stall
# of 0.3 s at 30 000 frames/s (measured here: stalls of 100 ms on a loaded machine).
TAP_QUEUE = 10_000  # bytes read per frame; larger than any MTU the harness sets

_HOST_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,31}")
_libc = ctypes.CDLL(None, use_errno=True)


class NetnsError(RuntimeError):
    """The harness could not build, drive or remove its network; the message says which step and why."""


# --------------------------------------------------------------------------------------------------
# configuration
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LinkShape:
    """Delay and loss of one host's link to the switch, emulated by a relay.

    Parameters
    ----------
    delay_ms : float
        One-way delay (ms) added to every frame from the host to the switch, and to the host unless
        ``delay_to_host_ms`` is given. A host talking to an unshaped host sees a round trip of about
        twice this.
    loss : float
        Probability (0-1) that a frame from the host to the switch is dropped, and to the host unless
        ``loss_to_host`` is given; drawn per frame.
    seed : int
        Seed of the loss draws (one RNG per direction, derived from it).
    delay_to_host_ms, loss_to_host : float, optional
        The switch-to-host direction when it differs.
    """

    delay_ms: float = 0.0
    loss: float = 0.0
    seed: int = 0
    delay_to_host_ms: float | None = None
    loss_to_host: float | None = None

    def __post_init__(self):
        for name in ("delay_ms", "delay_to_host_ms"):
            value = getattr(self, name)
            if value is not None and not 0.0 <= value <= 60_000.0:
                raise ValueError(f"LinkShape.{name} = {value!r}: must be 0-60000 ms")
        for name in ("loss", "loss_to_host"):
            value = getattr(self, name)
            if value is not None and not 0.0 <= value <= 1.0:
                raise ValueError(f"LinkShape.{name} = {value!r}: must be a probability, 0-1")

    def direction(self, to_host: bool) -> tuple[float, float]:
        """(delay in ms, loss probability) of one direction: ``to_host`` (switch to host) or host to switch."""
        if to_host:
            return (self.delay_ms if self.delay_to_host_ms is None else self.delay_to_host_ms,
                    self.loss if self.loss_to_host is None else self.loss_to_host)
        return self.delay_ms, self.loss


@dataclass(frozen=True)
class DirectionCounters:
    """Frame counts of one direction of a host's link, since the link was made.

    Attributes
    ----------
    frames : int
        Frames that entered the link (read by the relay; for a veth link, sent through it).
    forwarded : int
        Frames delivered to the other end.
    dropped : int
        Frames dropped by the loss draw (0 for a veth link).
    overflow : int
        Frames the relay lost otherwise: its queue of this direction was full (``max_queue``) or the write
        failed.
    kernel_dropped : int
        Frames the kernel dropped at this direction's devices: mostly the TAP queue in front of the relay
        overflowing (10 000 frames) because the relay fell behind; for a veth link, the veth's drops.
    queued : int
        Frames waiting out their delay now.
    late : int
        Frames released more than 1 ms after their due time (the relay was not scheduled in time).
    late_ms_max : float
        The largest lateness (ms) of a release behind its due time.
    """

    frames: int = 0
    forwarded: int = 0
    dropped: int = 0
    overflow: int = 0
    kernel_dropped: int = 0
    queued: int = 0
    late: int = 0
    late_ms_max: float = 0.0


@dataclass(frozen=True)
class LinkStatus:
    """A host's link now: its shape (``None`` for a plain veth link), whether it is up, and its counters.

    Attributes
    ----------
    host : str
    shape : LinkShape or None
    up : bool
        False while partitioned by :meth:`TestNetwork.set_link`.
    to_switch, to_host : DirectionCounters
        Frames from the host to the switch, and from the switch to the host.
    relay_cpu_s : float or None
        CPU time (s, user + system) the relay process has used; ``None`` for a veth link.
    """

    host: str
    shape: LinkShape | None
    up: bool
    to_switch: DirectionCounters
    to_host: DirectionCounters
    relay_cpu_s: float | None = None


# --------------------------------------------------------------------------------------------------
# small system helpers
# --------------------------------------------------------------------------------------------------
def skip_reason() -> str | None:
    """Why the harness cannot work here, in one line, or ``None`` when it can (root, ``ip``, TUN, netns)."""
    if not sys.platform.startswith("linux"):
        return "network namespaces need Linux"
    if os.geteuid() != 0:
        return "network namespaces need root"
    for tool in ("ip", "bridge"):
        if shutil.which(tool) is None:
            return f"no `{tool}` (iproute2) on PATH"
    if not os.path.exists("/proc/self/ns/net"):
        return "kernel without network namespaces"
    try:
        os.close(os.open("/dev/net/tun", os.O_RDWR))
    except OSError as exc:
        return f"/dev/net/tun unusable: {exc.strerror}"
    return None


def ros_env(domain_id: int, base: dict | None = None, **extra: str) -> dict:
    """The environment for a ROS process on a harness host: ``base`` (default ``os.environ``) with
    ``ROS_DOMAIN_ID`` and ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` (``LOCALHOST`` breaks discovery across
    namespaces), no ``ROS_STATIC_PEERS``, and ``extra``."""
    env = dict(os.environ if base is None else base)
    env.pop("ROS_STATIC_PEERS", None)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET", PYTHONUNBUFFERED="1")
    env.update(extra)
    return env


def _setns(fd: int) -> None:
    if _libc.setns(fd, CLONE_NEWNET) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"setns: {os.strerror(err)}")


def _preexec(ns_fd: int, parent: int):
    """The function run in a child between fork and exec: enter the namespace, die with the parent."""
    def run() -> None:
        _setns(ns_fd)
        _libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
        if os.getppid() != parent:  # the parent died before the signal was armed
            os._exit(111)
    return run


def _in_namespace(ns_path: str, fn, timeout_s: float = 10.0):
    """Run ``fn()`` in a short-lived thread that entered the namespace ``ns_path``; return its result.

    setns changes only the calling thread's namespace, and the thread ends right after, so no other code
    of this process ever runs in the namespace. A socket keeps the namespace it was made in.
    """
    box: dict = {}

    def body():
        try:
            fd = os.open(ns_path, os.O_RDONLY | os.O_CLOEXEC)
            try:
                _setns(fd)
            finally:
                os.close(fd)
            box["value"] = fn()
        except BaseException as exc:  # handed to the caller
            box["error"] = exc

    thread = threading.Thread(target=body, name="netns-enter", daemon=True)
    thread.start()
    thread.join(timeout_s)
    if thread.is_alive():
        raise NetnsError(f"entering {ns_path} did not finish within {timeout_s} s")
    if "error" in box:
        raise box["error"]
    return box.get("value")


def _ip(*args: str, stdin: str | None = None, timeout_s: float = 20.0) -> str:
    """Run ``ip ARGS`` (bounded in time); raise :class:`NetnsError` with its message when it fails."""
    return _run(["ip", *args], stdin, timeout_s)


def _run(cmd: list[str], stdin: str | None = None, timeout_s: float = 20.0) -> str:
    try:
        res = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        raise NetnsError(f"`{' '.join(cmd)}` did not finish within {timeout_s} s") from None
    if res.returncode != 0:
        where = f" (batch: {stdin.strip().splitlines()})" if stdin else ""
        raise NetnsError(f"`{' '.join(cmd)}` failed: {res.stderr.strip() or res.returncode}{where}")
    return res.stdout


def _netns_names() -> list[str]:
    try:
        return sorted(p.name for p in NETNS_DIR.iterdir())
    except FileNotFoundError:
        return []


def _ns_id(path: str) -> tuple[int, int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_dev, st.st_ino


def _pids_in(ns_path: str) -> list[int]:
    """PIDs of the processes whose network namespace is ``ns_path`` (what ``ip netns pids`` lists)."""
    target = _ns_id(ns_path)
    if target is None:
        return []
    me, pids = os.getpid(), []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) != me and _ns_id(f"/proc/{entry}/ns/net") == target:
            pids.append(int(entry))
    return pids


def _kill_in(ns_paths: list[str], sig: int = signal.SIGKILL, wait_s: float = 5.0) -> tuple[list[int], list[int]]:
    """Send ``sig`` to every process in the namespaces ``ns_paths``, by pidfd (no PID reuse race), and wait
    up to ``wait_s`` for them to exit; return (PIDs signalled, PIDs still alive)."""
    targets = {path: _ns_id(path) for path in ns_paths}
    pidfds: dict[int, int] = {}
    for path in ns_paths:
        for pid in _pids_in(path):
            try:
                fd = os.pidfd_open(pid)
            except OSError:
                continue
            if _ns_id(f"/proc/{pid}/ns/net") != targets[path]:  # the PID was reused meanwhile
                os.close(fd)
                continue
            try:
                signal.pidfd_send_signal(fd, sig)
                pidfds[pid] = fd
            except OSError:
                os.close(fd)
    deadline = time.monotonic() + wait_s
    pending = dict(pidfds)
    while pending and time.monotonic() < deadline:
        ready, _, _ = select.select(list(pending.values()), [], [], max(0.0, min(0.2, deadline - time.monotonic())))
        for pid in [p for p, fd in pending.items() if fd in ready]:
            del pending[pid]
    for fd in pidfds.values():
        os.close(fd)
    return sorted(pidfds), sorted(pending)


def _delete_namespaces(names: list[str]) -> list[str]:
    """Kill what lives in the namespaces ``names`` and delete them; return the problems (empty when clean)."""
    problems = []
    paths = [str(NETNS_DIR / n) for n in names if (NETNS_DIR / n).exists()]
    _, alive = _kill_in(paths)
    if alive:
        problems.append(f"processes {alive} did not die")
    for path in paths:
        name = os.path.basename(path)
        try:
            _ip("netns", "delete", name)
        except NetnsError as exc:
            if (NETNS_DIR / name).exists():
                problems.append(str(exc))
    return problems


def reap_stale() -> list[str]:
    """Delete the namespaces of harness instances that no longer live (killed before their ``close()``).

    An instance holds an exclusive ``flock`` on ``/run/qsdc-netns/<tag>.lock`` from before it makes its
    first namespace until after it deleted its last; a tag whose lock is free or gone is stale. Namespaces
    of live instances (of any process, any PID namespace) are never touched. Returns the deleted names.
    """
    by_tag: dict[str, list[str]] = {}
    for name in _netns_names():
        parts = name.split("-", 2)
        if len(parts) == 3 and parts[0] == NS_PREFIX:
            by_tag.setdefault(parts[1], []).append(name)
    reaped = []
    for tag, names in by_tag.items():
        lock = LOCK_DIR / f"{tag}.lock"
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CLOEXEC)
        except FileNotFoundError:
            fd = None
        try:
            if fd is not None:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    continue  # alive
            _delete_namespaces(names)
            reaped += names
            with contextlib.suppress(FileNotFoundError):
                lock.unlink()
        finally:
            if fd is not None:
                os.close(fd)
    return reaped


# --------------------------------------------------------------------------------------------------
# the relay (runs as its own process: python netns.py relay CONFIG_JSON)
# --------------------------------------------------------------------------------------------------
def _open_tap(name: str) -> int:
    fd = os.open("/dev/net/tun", os.O_RDWR | os.O_NONBLOCK | os.O_CLOEXEC)
    try:
        fcntl.ioctl(fd, TUNSETIFF, struct.pack("16sH22x", name.encode(), IFF_TAP | IFF_NO_PI))
    except OSError:
        os.close(fd)
        raise
    return fd


class _Direction:
    """One direction of the relay: delay, loss draws, the FIFO of frames waiting out their delay."""

    def __init__(self, src: int, dst: int, delay_ms: float, loss: float, seed: int, max_queue: int):
        self.src, self.dst = src, dst
        self.rng = random.Random(seed)
        self.max_queue = max_queue
        self.queue: deque = deque()
        self.frames = self.forwarded = self.dropped = self.overflow = self.late = 0
        self.late_max = 0.0
        self.last_due = 0.0
        self.set(delay_ms, loss)

    def set(self, delay_ms: float, loss: float) -> None:
        self.delay, self.loss = delay_ms / 1000.0, loss

    def take(self, frame: bytes, now: float) -> None:
        self.frames += 1
        if self.loss and self.rng.random() < self.loss:
            self.dropped += 1
        elif len(self.queue) >= self.max_queue:
            self.overflow += 1
        else:
            # max(): a delay lowered by set_shape never lets a frame overtake an earlier one
            self.last_due = max(now + self.delay, self.last_due)
            self.queue.append((self.last_due, frame))

    def release(self, now: float) -> None:
        queue, dst = self.queue, self.dst
        while queue and queue[0][0] <= now:
            due, frame = queue.popleft()
            try:
                os.write(dst, frame)
                self.forwarded += 1
            except OSError:  # device going away or not up yet: the frame is lost
                self.overflow += 1
            late = now - due
            if late > 0.001:
                self.late += 1
                if late > self.late_max:
                    self.late_max = late

    def counters(self) -> dict:
        return dict(frames=self.frames, forwarded=self.forwarded, dropped=self.dropped, overflow=self.overflow,
                    queued=len(self.queue), late=self.late, late_ms_max=round(self.late_max * 1000.0, 3))


def _relay_main(cfg: dict) -> int:
    """Create the two TAP devices, say ``ready``, forward frames until stdin closes, ``quit`` or the lifetime.

    Started in the switch's namespace. Commands on stdin, one per line, each answered by one JSON line on
    stdout: ``stats``; ``shape {"to_switch": [ms, loss], "to_host": [ms, loss]}``; ``quit``.
    """
    _libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != cfg["parent"]:
        return 111
    if cfg["realtime"]:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
    switch_ns = os.open("/proc/self/ns/net", os.O_RDONLY | os.O_CLOEXEC)
    host_ns = os.open(cfg["host_ns"], os.O_RDONLY | os.O_CLOEXEC)
    _setns(host_ns)
    host_tap = _open_tap(cfg["host_if"])
    _setns(switch_ns)
    switch_tap = _open_tap(cfg["switch_if"])
    os.close(host_ns)
    os.close(switch_ns)
    seed = cfg["seed"]
    (up_ms, up_loss), (down_ms, down_loss) = cfg["to_switch"], cfg["to_host"]  # [delay ms, loss] each
    to_switch = _Direction(host_tap, switch_tap, up_ms, up_loss, seed=seed * 2 + 1, max_queue=cfg["max_queue"])
    to_host = _Direction(switch_tap, host_tap, down_ms, down_loss, seed=seed * 2 + 2, max_queue=cfg["max_queue"])
    by_src = {host_tap: to_switch, switch_tap: to_host}
    os.set_blocking(0, False)
    out = os.fdopen(1, "w", buffering=1)
    out.write("ready\n")
    end = time.monotonic() + cfg["lifetime_s"]
    pending = b""
    batch = cfg["batch"]
    while True:
        now = time.monotonic()
        if now >= end:
            return 0
        wait = end - now
        for d in (to_switch, to_host):
            if d.queue:
                wait = min(wait, d.queue[0][0] - now)
        ready, _, _ = select.select([host_tap, switch_tap, 0], [], [], max(wait, 0.0))
        now = time.monotonic()
        for fd in ready:
            if fd == 0:
                try:
                    chunk = os.read(0, 4096)
                except BlockingIOError:
                    continue
                if not chunk:
                    return 0  # the harness closed our stdin (or died)
                pending += chunk
                while b"\n" in pending:
                    line, pending = pending.split(b"\n", 1)
                    cmd, _, arg = line.decode().strip().partition(" ")
                    if cmd == "quit":
                        out.write('{"ok": true}\n')
                        return 0
                    if cmd == "shape":
                        spec = json.loads(arg)
                        to_switch.set(*spec["to_switch"])
                        to_host.set(*spec["to_host"])
                        out.write('{"ok": true}\n')
                    elif cmd == "stats":
                        out.write(json.dumps({"to_switch": to_switch.counters(), "to_host": to_host.counters()}) + "\n")
                    else:
                        out.write(json.dumps({"error": f"unknown command {cmd!r}"}) + "\n")
                continue
            d = by_src[fd]
            for _ in range(batch):
                try:
                    frame = os.read(fd, MAX_FRAME)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError as exc:
                    if exc.errno == errno.EIO:  # the device is going away
                        break
                    raise
                d.take(frame, now)
        to_switch.release(now)
        to_host.release(now)


class _Relay:
    """The harness's handle on one relay process: start, commands with a deadline, stop."""

    def __init__(self, host: str, host_ns: str, switch_ns_fd: int, switch_if: str, shape: LinkShape,
                 lifetime_s: float, max_queue: int, realtime: bool):
        self.host, self.shape = host, shape
        self._lock = threading.Lock()
        self._buf = b""
        cfg = dict(host_ns=host_ns, host_if=HOST_IF, switch_if=switch_if, seed=shape.seed,
                   to_switch=list(shape.direction(False)), to_host=list(shape.direction(True)),
                   lifetime_s=lifetime_s, max_queue=max_queue, batch=256, parent=os.getpid(), realtime=realtime)
        self.proc = subprocess.Popen([sys.executable, os.path.abspath(__file__), "relay", json.dumps(cfg)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     preexec_fn=_preexec(switch_ns_fd, os.getpid()), start_new_session=True)
        stdin, stdout, stderr = self.proc.stdin, self.proc.stdout, self.proc.stderr
        assert stdin is not None and stdout is not None and stderr is not None  # opened with PIPE
        self._stdin, self._stdout, self._stderr = stdin, stdout, stderr

    def _readline(self, timeout_s: float) -> str:
        deadline = time.monotonic() + timeout_s
        fd = self._stdout.fileno()
        while b"\n" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                raise NetnsError(f"relay of {self.host} (pid {self.proc.pid}) did not answer within {timeout_s} s")
            chunk = os.read(fd, 65536)
            if not chunk:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    self.proc.wait(2.0)
                dead = self.proc.returncode is not None
                err = self._stderr.read().decode(errors="replace").strip() if dead else ""
                raise NetnsError(f"relay of {self.host} (pid {self.proc.pid}) exited "
                                 f"(status {self.proc.returncode}): {err.splitlines()[-1] if err else 'no message'}")
            self._buf += chunk
        line, self._buf = self._buf.split(b"\n", 1)
        return line.decode()

    def wait_ready(self, timeout_s: float) -> None:
        line = self._readline(timeout_s)
        if line != "ready":
            raise NetnsError(f"relay of {self.host} said {line!r} instead of 'ready'")

    def request(self, line: str, timeout_s: float = 10.0) -> dict:
        with self._lock:
            try:
                self._stdin.write(line.encode() + b"\n")
                self._stdin.flush()
            except BrokenPipeError:
                raise NetnsError(f"relay of {self.host} (pid {self.proc.pid}) is gone "
                                 f"(status {self.proc.poll()})") from None
            answer = json.loads(self._readline(timeout_s))
        if "error" in answer:
            raise NetnsError(f"relay of {self.host}: {answer['error']}")
        return answer

    def cpu_s(self) -> float:
        """CPU time (s) the relay has run, from ``/proc/PID/schedstat`` (ns resolution)."""
        try:
            with open(f"/proc/{self.proc.pid}/schedstat") as fh:
                return int(fh.read().split()[0]) / 1e9
        except (OSError, ValueError, IndexError):
            return float("nan")

    def stop(self, timeout_s: float = 3.0) -> None:
        """Close its stdin (it exits by itself), then SIGKILL it by PID if it has not after ``timeout_s``."""
        if self.proc.poll() is None:
            with contextlib.suppress(OSError):
                self._stdin.close()
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout_s)
        for stream in (self._stdin, self._stdout, self._stderr):
            with contextlib.suppress(OSError):
                stream.close()


# --------------------------------------------------------------------------------------------------
# the network
# --------------------------------------------------------------------------------------------------
@dataclass
class _Host:
    name: str
    index: int
    ns: str
    port: str
    shape: LinkShape | None
    relay: _Relay | None = None
    up: bool = True
    procs: list = field(default_factory=list)

    @property
    def path(self) -> str:
        return str(NETNS_DIR / self.ns)

    @property
    def address(self) -> str:
        return f"{SUBNET}.{self.index + 1}"

    @property
    def mac(self) -> str:
        return f"02:00:c6:12:00:{self.index + 1:02x}"  # locally administered, c6:12 = 198.18


class TestNetwork:
    """Hosts in network namespaces on one switch, some behind a delay/loss relay; see the module docstring.

    Parameters
    ----------
    hosts : list of str
        Host names (letters, digits, ``_ . -``; at most 32 characters, 250 hosts). Host *i* gets the
        address ``198.18.0.<i+1>``.
    links : dict of str to LinkShape, optional
        The hosts whose link is shaped; the others get a plain veth link.
    mtu : int
        MTU (bytes) of every host interface and switch port.
    max_lifetime_s : float
        The relays end by themselves after this long (s), should the harness never close them.
    max_queue : int
        Frames a relay holds per direction at most (waiting out their delay); more are dropped and counted
        as ``overflow``.
    grace_s : float
        Time (s) :meth:`close` gives the processes of :meth:`popen` between SIGTERM and SIGKILL.
    relay_realtime : bool
        Run the relays under ``SCHED_FIFO`` (priority 1), so that busy processes do not delay their wake-ups
        (measured with two busy loops: 90th percentile of a 2 x 5 ms round trip 10.5-10.8 ms instead of
        11-14.6 ms). Off by default: a real-time process is unfair to everything else on a shared machine.

    Raises
    ------
    NetnsError
        When a step of building fails (its command and message); what was made is removed first.
    """

    __test__ = False  # not a pytest test class

    def __init__(self, hosts, links: dict | None = None, *, mtu: int = 1500, max_lifetime_s: float = 3600.0,
                 max_queue: int = 100_000, grace_s: float = 1.0, relay_realtime: bool = False):
        hosts = list(hosts)
        links = dict(links or {})
        if not hosts:
            raise ValueError("TestNetwork needs at least one host")
        if len(hosts) > MAX_HOSTS:
            raise ValueError(f"{len(hosts)} hosts; the harness has addresses for {MAX_HOSTS}")
        for name in hosts:
            if not isinstance(name, str) or not _HOST_NAME.fullmatch(name):
                raise ValueError(f"host name {name!r}: use 1-32 letters, digits, '_', '.', '-', not first")
        if len(set(hosts)) != len(hosts):
            raise ValueError(f"duplicate host names in {hosts}")
        unknown = sorted(set(links) - set(hosts))
        if unknown:
            raise ValueError(f"links for unknown hosts {unknown}; hosts are {hosts}")
        for name, shape in links.items():
            if not isinstance(shape, LinkShape):
                raise TypeError(f"links[{name!r}] is {type(shape).__name__}, not a LinkShape")
        if not 68 <= mtu <= 65000:
            raise ValueError(f"mtu {mtu}: must be 68-65000 bytes")
        reason = skip_reason()
        if reason:
            raise NetnsError(f"cannot build a TestNetwork here: {reason}")
        self.mtu, self.grace_s = mtu, grace_s
        self.tag = f"{os.getpid()}x{secrets.token_hex(3)}"
        self._switch_ns = f"{NS_PREFIX}-{self.tag}-{SWITCH}"
        self._hosts = {name: _Host(name, i, f"{NS_PREFIX}-{self.tag}-{name}", f"qsdcp{i + 1}", links.get(name))
                       for i, name in enumerate(hosts)}
        self._sockets: list[socket.socket] = []
        self._lock_fd: int | None = None
        self._closed = False
        try:
            self._build(max_lifetime_s, max_queue, relay_realtime)
        except BaseException:
            self.close()
            raise

    # --- building ---------------------------------------------------------------------------------
    def _build(self, lifetime_s: float, max_queue: int, relay_realtime: bool) -> None:
        LOCK_DIR.mkdir(mode=0o755, parents=True, exist_ok=True)
        self._lock_fd = os.open(LOCK_DIR / f"{self.tag}.lock", os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        fcntl.flock(self._lock_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        reap_stale()
        names = [self._switch_ns] + [h.ns for h in self._hosts.values()]
        _ip("-batch", "-", stdin="".join(f"netns add {n}\n" for n in names))
        for name in names:
            _in_namespace(str(NETNS_DIR / name), _quiet_sysctls)
        sw = ["link set lo up",
              f"link add {BRIDGE} mtu {self.mtu} type bridge mcast_snooping 0 stp_state 0",
              f"link set {BRIDGE} up"]
        for h in self._hosts.values():
            if h.shape is None:
                sw += [f"link add {h.port} mtu {self.mtu} type veth peer name {HOST_IF} netns {h.ns}",
                       f"link set {h.port} master {BRIDGE} up"]
        _ip("-n", self._switch_ns, "-batch", "-", stdin="\n".join(sw) + "\n")
        shaped = [h for h in self._hosts.values() if h.shape is not None]
        if shaped:
            sw_fd = os.open(NETNS_DIR / self._switch_ns, os.O_RDONLY | os.O_CLOEXEC)
            try:
                for h in shaped:
                    assert h.shape is not None
                    h.relay = _Relay(h.name, h.path, sw_fd, h.port, h.shape, lifetime_s, max_queue, relay_realtime)
            finally:
                os.close(sw_fd)
            for h in shaped:
                assert h.relay is not None
                h.relay.wait_ready(30.0)
            _ip("-n", self._switch_ns, "-batch", "-",
                stdin="".join(f"link set {h.port} mtu {self.mtu} txqueuelen {TAP_QUEUE} master {BRIDGE} up\n"
                              for h in shaped))
        for h in self._hosts.values():
            queue = f" txqueuelen {TAP_QUEUE}" if h.shape is not None else ""
            _ip("-n", h.ns, "-batch", "-", stdin=(
                "link set lo up\n"
                f"link set {HOST_IF} address {h.mac} mtu {self.mtu}{queue} up\n"
                f"addr add {h.address}/24 dev {HOST_IF}\n"
                f"route add 224.0.0.0/4 dev {HOST_IF}\n"))

    # --- queries ----------------------------------------------------------------------------------
    @property
    def hosts(self) -> tuple[str, ...]:
        """The host names, in the order given."""
        return tuple(self._hosts)

    def _host(self, host: str) -> _Host:
        if self._closed:
            raise NetnsError("this TestNetwork is closed")
        try:
            return self._hosts[host]
        except KeyError:
            raise KeyError(f"no host {host!r}; hosts are {list(self._hosts)}") from None

    def address(self, host: str) -> str:
        """The IPv4 address of ``host`` ("198.18.0.x"; prefix length 24)."""
        return self._host(host).address

    def namespace(self, host: str) -> str:
        """The name of ``host``'s network namespace (for ``ip netns exec NAME ...`` or ``ip -n NAME ...``)."""
        return self._host(host).ns

    def processes(self, host: str) -> list[subprocess.Popen]:
        """The processes :meth:`popen` started in ``host`` (running or not)."""
        return list(self._host(host).procs)

    def shape(self, host: str) -> LinkStatus:
        """``host``'s link now: the :class:`LinkShape` in force (``None`` for veth), up or not, counters."""
        h = self._host(host)
        port = self._link_stats(self._switch_ns, h.port)
        if h.relay is None:
            # the switch port receives what the host sends, and transmits what goes to the host
            rx, tx = port["rx"], port["tx"]
            return LinkStatus(host, None, h.up,
                              DirectionCounters(frames=rx["packets"], forwarded=rx["packets"],
                                                kernel_dropped=rx["dropped"]),
                              DirectionCounters(frames=tx["packets"], forwarded=tx["packets"],
                                                kernel_dropped=tx["dropped"]))
        stats = h.relay.request("stats")
        tap = self._link_stats(h.ns, HOST_IF)
        # the relay reads what the host's TAP transmits and writes it into the switch's TAP, and back
        kernel = {"to_switch": tap["tx"]["dropped"] + port["rx"]["dropped"],
                  "to_host": port["tx"]["dropped"] + tap["rx"]["dropped"]}
        counters = {d: DirectionCounters(kernel_dropped=kernel[d], **stats[d]) for d in kernel}
        return LinkStatus(host, h.shape, h.up, counters["to_switch"], counters["to_host"], h.relay.cpu_s())

    @staticmethod
    def _link_stats(ns: str, dev: str) -> dict:
        return json.loads(_ip("-n", ns, "-s", "-j", "link", "show", "dev", dev))[0]["stats64"]

    # --- changing the network ---------------------------------------------------------------------
    def set_link(self, host: str, up: bool, forget: bool = False) -> None:
        """Partition ``host`` from every other host (``up=False``: all frames dropped both ways at its switch
        port, the host keeps its carrier) or join it again (``up=True``). Frames already inside a relay
        still arrive.

        ``forget=True`` (with ``up=False``) also makes every other host forget ``host``'s MAC address, as
        it would after a partition longer than its ARP cache keeps an entry (15-45 s): their next
        datagrams for ``host`` wait in the kernel's neighbour queue while it resolves the address, 3 s per
        attempt, and count against the sending sockets' buffers meanwhile. Without it, when that happens
        depends on how old each entry was at the cut."""
        h = self._host(host)
        _run(["bridge", "-n", self._switch_ns, "link", "set", "dev", h.port, "state", "3" if up else "0"])
        state = json.loads(_run(["bridge", "-n", self._switch_ns, "-j", "link", "show", "dev", h.port]))[0]["state"]
        if state != ("forwarding" if up else "disabled"):  # (`ip link ... bridge_slave state` was ignored silently)
            raise NetnsError(f"switch port of {host!r} is {state!r} after set_link(up={up})")
        h.up = bool(up)
        if forget and not up:
            for other in self._hosts.values():
                if other is not h:
                    _ip("-n", other.ns, "neigh", "flush", "to", h.address)

    def set_shape(self, host: str, shape: LinkShape) -> None:
        """Change the delay and loss of a shaped host's link while it runs (the seed stays the first one;
        frames never overtake earlier ones, even when the delay drops)."""
        h = self._host(host)
        if h.relay is None:
            raise NetnsError(f"host {host!r} has a plain veth link; give it a LinkShape in `links` to shape it")
        h.relay.request("shape " + json.dumps({"to_switch": shape.direction(False), "to_host": shape.direction(True)}))
        h.shape = h.relay.shape = shape

    # --- processes and sockets --------------------------------------------------------------------
    def popen(self, host: str, args, **kwargs) -> subprocess.Popen:
        """Start ``args`` in ``host``'s namespace: :class:`subprocess.Popen` (``env``, ``stdout``, ``cwd``, ...
        as usual), in a new session (so the harness can kill its process group), with SIGKILL as its
        parent-death signal. :meth:`close` and :meth:`kill_host` end it."""
        h = self._host(host)
        for key in ("preexec_fn", "start_new_session", "process_group"):
            if key in kwargs:
                raise TypeError(f"popen sets {key} itself")
        ns_fd = os.open(h.path, os.O_RDONLY | os.O_CLOEXEC)
        try:
            proc = subprocess.Popen(args, preexec_fn=_preexec(ns_fd, os.getpid()), start_new_session=True, **kwargs)
        finally:
            os.close(ns_fd)
        h.procs.append(proc)
        return proc

    def run(self, host: str, args, timeout_s: float = 30.0, **kwargs) -> subprocess.CompletedProcess:
        """Run ``args`` in ``host`` to completion (output captured as text unless ``stdout``/``stderr`` given);
        killed and :class:`subprocess.TimeoutExpired` raised after ``timeout_s``."""
        kwargs.setdefault("stdout", subprocess.PIPE)
        kwargs.setdefault("stderr", subprocess.PIPE)
        kwargs.setdefault("text", True)
        proc = self.popen(host, args, **kwargs)
        try:
            out, err = proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self._end(proc, signal.SIGKILL, 5.0)
            raise
        return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)

    def socket(self, host: str, family: int = socket.AF_INET, type: int = socket.SOCK_DGRAM,
               proto: int = 0) -> socket.socket:
        """A socket of this process living in ``host``'s namespace (for probes from the test itself);
        :meth:`close` closes it, since an open socket keeps its namespace alive."""
        h = self._host(host)
        sock = _in_namespace(h.path, lambda: socket.socket(family, type, proto))
        self._sockets.append(sock)
        return sock

    @staticmethod
    def _end(proc: subprocess.Popen, sig: int | None, wait_s: float) -> bool:
        """Send ``sig`` (None: none) to ``proc``'s process group (its PID: it leads a session of its own)
        unless it is reaped, and wait up to ``wait_s``; True when it has ended."""
        if sig is not None and proc.poll() is None:  # not reaped, so its PID is still its process group's id
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, sig)
        try:
            proc.wait(wait_s)
            return True
        except subprocess.TimeoutExpired:
            return False

    def kill_host(self, host: str) -> list[int]:
        """SIGKILL every process the harness started in ``host`` (their process groups), then every process
        still in its namespace; wait for them (5 s at most). Returns the PIDs killed. The network stays."""
        h = self._host(host)
        pids = [p.pid for p in h.procs if p.poll() is None]
        for proc in h.procs:
            if proc.poll() is None:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
        swept, alive = _kill_in([h.path])
        for proc in h.procs:
            self._end(proc, signal.SIGKILL, 5.0)
        alive = [pid for pid in alive if os.path.exists(f"/proc/{pid}")]
        if alive:
            raise NetnsError(f"processes {alive} on host {host!r} survived SIGKILL for 5 s")
        return sorted(set(pids) | set(swept))

    # --- teardown ---------------------------------------------------------------------------------
    def close(self) -> None:
        """End every process of the harness, close its sockets, stop the relays, delete the namespaces and
        release the lock; idempotent, and safe on a half-built instance. Raises :class:`NetnsError` at the
        end if something could not be removed."""
        if self._closed:
            return
        self._closed = True
        problems = []
        procs = [p for h in self._hosts.values() for p in h.procs]
        for proc in procs:
            self._end(proc, signal.SIGTERM, 0.0)
        deadline = time.monotonic() + self.grace_s
        for proc in procs:
            if not self._end(proc, None, max(0.0, deadline - time.monotonic())) \
                    and not self._end(proc, signal.SIGKILL, 5.0):
                problems.append(f"process {proc.pid} did not end")
        for sock in self._sockets:
            sock.close()
        self._sockets.clear()
        for h in self._hosts.values():
            if h.relay is not None:
                try:
                    h.relay.stop()
                except (OSError, subprocess.SubprocessError) as exc:
                    problems.append(f"relay of {h.name}: {exc}")
        names = [h.ns for h in self._hosts.values()] + [self._switch_ns]
        problems += _delete_namespaces(names)
        if self._lock_fd is not None:
            with contextlib.suppress(FileNotFoundError):
                (LOCK_DIR / f"{self.tag}.lock").unlink()
            os.close(self._lock_fd)
            self._lock_fd = None
        if problems:
            raise NetnsError(f"TestNetwork {self.tag} cleanup: " + "; ".join(problems))

    def __enter__(self) -> TestNetwork:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            self.close()
        except NetnsError:
            if exc_type is None:
                raise
            # the body's own exception is the one to see; the cleanup problem goes to stderr
            print(f"netns: {sys.exc_info()[1]}", file=sys.stderr)

    def __del__(self):
        if not getattr(self, "_closed", True):
            with contextlib.suppress(Exception):
                self.close()


def _quiet_sysctls() -> None:
    """In the current thread's namespace: IPv6 off (no router solicitations, MLD, DAD on the links)."""
    for path in ("/proc/sys/net/ipv6/conf/all/disable_ipv6", "/proc/sys/net/ipv6/conf/default/disable_ipv6"):
        with contextlib.suppress(FileNotFoundError), open(path, "w") as fh:
            fh.write("1")


# --------------------------------------------------------------------------------------------------
# measuring
# --------------------------------------------------------------------------------------------------
def _rx_time_ns(ancillary) -> int | None:
    for level, kind, data in ancillary:
        if level == socket.SOL_SOCKET and kind == SO_TIMESTAMPNS:
            sec, nsec = struct.unpack("qq", data[:16])
            return sec * 1_000_000_000 + nsec
    return None


def measure_rtt(net: TestNetwork, src: str, dst: str, count: int = 200, port: int = 47100,
                timeout_s: float = 1.0) -> list[float | None]:
    """Round-trip times (s) of ``count`` UDP echoes from ``src`` to ``dst`` and back, ``None`` for a lost one.

    Both ends are sockets of this process; the kernel's receive timestamps (``SO_TIMESTAMPNS``) stamp
    each arrival and the echo's turnaround is subtracted, so the times are the network's (links, relays),
    not this process's wake-ups: RTT = (reply received - request sent) - (reply sent - request received).
    """
    client, server = net.socket(src), net.socket(dst)
    try:
        for sock, host in ((client, src), (server, dst)):
            sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
            sock.bind((net.address(host), port))
        to = (net.address(dst), port)
        space = socket.CMSG_SPACE(16)
        rtts: list[float | None] = []
        for k in range(count):
            payload = b"rtt %d" % k
            sent = time.time_ns()  # CLOCK_REALTIME, the clock of the kernel's timestamps
            client.sendto(payload, to)
            rtt = None
            if select.select([server], [], [], timeout_s)[0]:
                data, anc, _, peer = server.recvmsg(2048, space)
                arrived = _rx_time_ns(anc)
                turned = time.time_ns()
                server.sendto(data, peer)
                if select.select([client], [], [], timeout_s)[0]:
                    reply, anc, _, _ = client.recvmsg(2048, space)
                    back = _rx_time_ns(anc)
                    # without the kernel's receive timestamps (no SO_TIMESTAMPNS data) the round trip is unknown
                    if reply == payload and data == payload and arrived is not None and back is not None:
                        rtt = ((back - sent) - (turned - arrived)) / 1e9
            rtts.append(rtt)
            for sock in (client, server):  # a late reply of a "lost" echo must not answer the next one
                while select.select([sock], [], [], 0)[0]:
                    sock.recv(2048)
        return rtts
    finally:
        client.close()
        server.close()


def measure_relay(net: TestNetwork, src: str, dst: str, rate_hz: float, duration_s: float = 1.0,
                  payload: int = 100, port: int = 47000) -> dict:
    """Send ``rate_hz`` x ``duration_s`` UDP datagrams of ``payload`` bytes from ``src`` to the shaped host
    ``dst`` at ``rate_hz`` (from this process, paced in bursts of 1 ms; a sender that falls behind catches up
    in larger bursts, for at most 3 x ``duration_s``), and count what arrives.

    Returns
    -------
    dict
        ``sent``, ``received``, ``offered_hz`` and ``achieved_hz`` (datagrams per second sent and received);
        of the relay's direction to ``dst``: ``lost`` (loss draws, relay and kernel overflow), ``late`` (frames
        released more than 1 ms late), ``late_ms_max``, and ``cpu_us_per_frame`` (relay CPU time per frame
        forwarded, µs: its capacity is about 1e6 / that frames per second of one core).
    """
    if net.shape(dst).shape is None:
        raise NetnsError(f"measure_relay: {dst!r} has no relay")
    tx, rx = net.socket(src), net.socket(dst)
    try:
        rx.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, 64 << 20)
        rx.bind((net.address(dst), port))
        rx.setblocking(False)
        target, data = (net.address(dst), port), bytes(payload)
        before = net.shape(dst)
        sent = received = 0
        total = round(rate_hz * duration_s)
        per_ms = max(1, round(rate_hz / 1000))
        start = next_burst = time.monotonic()
        give_up = start + 3 * duration_s  # a starved sender catches up in larger bursts until then
        while sent < total:
            now = time.monotonic()
            if now >= give_up:
                break
            if now >= next_burst:
                burst = min(per_ms, total - sent)
                for _ in range(burst):
                    tx.sendto(data, target)
                sent += burst
                next_burst += burst / rate_hz
            for _ in range(4 * per_ms):
                try:
                    rx.recv(65536)
                    received += 1
                except BlockingIOError:
                    break
        send_s = time.monotonic() - start
        settle = time.monotonic() + 5.0
        while time.monotonic() < settle:
            if select.select([rx], [], [], 0.1)[0]:
                for _ in range(100_000):
                    try:
                        rx.recv(65536)
                        received += 1
                    except BlockingIOError:
                        break
            elif received >= sent or not net.shape(dst).to_host.queued:
                break
        after = net.shape(dst)
    finally:
        tx.close()
        rx.close()
    b, a = before.to_host, after.to_host
    forwarded = a.forwarded - b.forwarded
    assert after.relay_cpu_s is not None and before.relay_cpu_s is not None  # dst has a relay (checked above)
    return dict(sent=sent, received=received, offered_hz=round(sent / send_s), achieved_hz=round(received / send_s),
                lost=sum(getattr(a, k) - getattr(b, k) for k in ("dropped", "overflow", "kernel_dropped")),
                late=a.late - b.late, late_ms_max=a.late_ms_max,
                cpu_us_per_frame=round(1e6 * (after.relay_cpu_s - before.relay_cpu_s) / max(forwarded, 1), 2))


_FLOOD = """
import socket, sys, time
sock, data, to = socket.socket(socket.AF_INET, socket.SOCK_DGRAM), bytes(100), (sys.argv[1], int(sys.argv[2]))
end, sent = time.monotonic() + float(sys.argv[3]), 0
while time.monotonic() < end:
    for _ in range(100):
        sock.sendto(data, to)
    sent += 100
print(sent)
"""


def _flood(net: TestNetwork, src: str, dst: str, duration_s: float, port: int = 47200) -> dict:
    """The relay's capacity: a process on ``src`` sends 100-byte datagrams to ``dst`` as fast as it can for
    ``duration_s``; the frames/s the relay forwarded to ``dst``, its CPU time per frame (µs), and what it and
    the kernel dropped (the TAP queue in front of a relay that cannot keep up)."""
    start = net.shape(dst)
    before = start.to_host
    sender = net.popen(src, [sys.executable, "-c", _FLOOD, net.address(dst), str(port), str(duration_s)],
                       stdout=subprocess.PIPE, text=True)
    sent = int(sender.communicate(timeout=duration_s + 30)[0])
    after = net.shape(dst)
    forwarded = after.to_host.forwarded - before.forwarded
    assert after.relay_cpu_s is not None and start.relay_cpu_s is not None  # dst has a relay
    return dict(flood_sent_hz=round(sent / duration_s), forwarded_hz=round(forwarded / duration_s),
                cpu_us_per_frame=round(1e6 * (after.relay_cpu_s - start.relay_cpu_s) / max(forwarded, 1), 2),
                kernel_dropped=after.to_host.kernel_dropped - before.kernel_dropped,
                overflow=after.to_host.overflow - before.overflow)


def _main(argv: list[str]) -> int:
    if argv[:1] == ["relay"] and len(argv) == 2:
        return _relay_main(json.loads(argv[1]))
    if argv[:1] == ["reap"]:
        for name in reap_stale():
            print(f"deleted {name}")
        return 0
    if argv[:1] == ["bench"]:
        rates = [float(r) for r in argv[1:]] or [10_000, 20_000, 40_000]
        with TestNetwork(["A", "B"], links={"B": LinkShape(delay_ms=1.0)}) as net:
            for rate in rates:  # late_ms_max is the maximum since the start
                print(json.dumps(dict(rate_hz=rate, **measure_relay(net, "A", "B", rate))))
            print(json.dumps(_flood(net, "A", "B", 2.0)))
        return 0
    print("usage: python netns.py reap | bench [RATE_HZ ...] | relay CONFIG_JSON (internal)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
