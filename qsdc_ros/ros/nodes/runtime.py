"""What every qsdc_ros process does around its nodes: context, executor, signals, spin, acknowledgements."""

from __future__ import annotations

import ctypes
import ctypes.util
import signal
import threading
import time
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from ...plan.model import EXECUTORS
from ...schema.errors import one_line

#: node options that keep discovery light: no parameter services, no /rosout publisher, no type description
#: service (Jazzy's ``~/get_type_description``: two endpoints a node that every participant discovers; the types
#: of a run are in its bags' schemas)
LIGHT_NODE: dict[str, Any] = {"start_parameter_services": False, "enable_rosout": False,
              "parameter_overrides": [Parameter("start_type_description_service", Parameter.Type.BOOL, False)]}


#: how often (s) a node process gives the memory malloc holds free back to the system
RELEASE_PERIOD_S = 5.0


def _malloc_trim():
    """glibc's ``malloc_trim``, or None (another C library: nothing to call)."""
    try:
        return ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").malloc_trim
    except (OSError, AttributeError):
        return None


_MALLOC_TRIM = _malloc_trim()


def release_free_memory() -> bool:
    """Give the memory malloc holds free back to the system (glibc ``malloc_trim(0)``: every arena's free pages, not
    only the top of the heap); False where the C library has no such call."""
    if _MALLOC_TRIM is None:
        return False
    _MALLOC_TRIM(0)
    return True


def start_releasing_memory(period_s: float = RELEASE_PERIOD_S) -> threading.Event | None:
    """Call :func:`release_free_memory` every ``period_s`` in a thread of its own until the returned event is set
    (None where there is nothing to call).

    Fast DDS's histories free a sample's memory when it leaves (the profiles' DYNAMIC memory policy), but glibc keeps
    what is freed for reuse, in an arena per thread that allocated it, and gives back by itself only what lies at the
    top of a heap: without this, what the histories took while a reader was dead stayed with the process (measured:
    12 writers whose reader was killed every 25 s grew 15 MB and kept it; released every 5 s, they came back to
    within 2.5 MB). A call took up to 21 ms on a loaded 2-core host: in its own thread (ctypes lets the GIL go), not
    the executor's, it holds up no callback."""
    if _MALLOC_TRIM is None:
        return None
    stop = threading.Event()

    def loop() -> None:
        while not stop.wait(period_s):
            release_free_memory()

    threading.Thread(target=loop, name="qsdc-release-memory", daemon=True).start()
    return stop


class StopFlag:
    """Set by SIGINT or SIGTERM, so a node can finish cleanly (close files) instead of dying."""

    def __init__(self):
        self.stopped = False
        self.signal = None
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._handle)

    def _handle(self, signum, frame) -> None:
        self.stopped, self.signal = True, signum


def init_context(args: list[str] | None = None, domain_id: int | None = None) -> Context:
    """A fresh rclpy Context; our own signal handling, not rclpy's.

    Raises
    ------
    ValueError
        One line, when rclpy refuses ``args`` (``--ros-args ...``: an unknown argument, a parameter file it
        cannot read or parse).
    """
    ctx = Context()
    try:
        rclpy.init(args=args, context=ctx, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as exc:  # rclpy's RCLError and UnknownROSArgsError; their text goes on to C file names
        what = "unknown arguments " if type(exc).__name__ == "UnknownROSArgsError" else ""
        raise ValueError(one_line(f"--ros-args: {what}{str(exc).splitlines()[0]}")) from None
    return ctx


def make_executor(ctx: Context, kind: str = "events"):
    """The EventsExecutor (about 2.5x cheaper per callback here) or the default SingleThreadedExecutor."""
    if kind == "events":
        return EventsExecutor(context=ctx)
    if kind == "single":
        return SingleThreadedExecutor(context=ctx)
    raise ValueError(f"unknown executor {kind!r}; choose one of {EXECUTORS}")


def spin_until(executor, done: Callable[[], bool], timeout: float | None = None, stop: StopFlag | None = None,
               slice_s: float = 0.05) -> bool:
    """Spin ``executor`` until ``done()`` is true; False on timeout (s) or a stop signal."""
    deadline = None if timeout is None else time.monotonic() + timeout
    while not done():
        if stop is not None and stop.stopped:
            return False
        remaining = slice_s if deadline is None else min(slice_s, deadline - time.monotonic())
        if remaining <= 0:
            return False
        executor.spin_once(timeout_sec=remaining)
    return True


#: how long (s) a node on its way out waits for a matched writer that sends nothing more
BUSY_IDLE_S = 8.0


def spin_until_quiet(executor, last_activity: Callable[[], float], quiet_s: float = 0.3,
                     limit_s: float = 8.0, busy: Callable[[], bool] = lambda: False,
                     busy_idle_s: float = BUSY_IDLE_S) -> bool:
    """Spin until no callback ran for ``quiet_s`` s and ``busy()`` is false, at most ``limit_s`` s; False if
    still receiving then.

    ``last_activity()`` is the ``time.monotonic()`` of the node's latest callback. Nodes call this while
    shutting down, so what already arrived is handled (recorded, counted) before they report and close.
    ``busy()`` (a writer still matched, which may still deliver) holds the node at most ``busy_idle_s`` s
    after its latest callback: a writer killed without leaving stays matched until its lease expires.
    """
    start = time.monotonic()
    while True:
        idle = time.monotonic() - max(start, last_activity())
        if idle >= quiet_s and (idle >= busy_idle_s or not busy()):
            return True
        if time.monotonic() - start > limit_s:
            return False
        executor.spin_once(timeout_sec=0.05)


def unmatched(readers=(), writers=()) -> list[str]:
    """Topics still short of the endpoints they need, e.g. ``"/clock (0 of 1 readers)"``; [] when all are matched.

    ``readers``: (publisher, readers it must have matched); ``writers``: (subscription, writers it must have).
    """
    return [f"{pub.topic_name} ({pub.get_subscription_count()} of {n} readers)"
            for pub, n in readers if pub.get_subscription_count() < n] + [
            f"{sub.topic_name} ({sub.get_publisher_count()} of {n} writers)"
            for sub, n in writers if sub.get_publisher_count() < n]


def wait_for_acks(publishers, timeout_s: float, poll_s: float = 0.02, limit_s: float | None = None) -> list:
    """Wait until every reader acknowledged what ``publishers`` sent; returns the publishers still
    unacknowledged.

    All publishers are waited for at once (checked in turn every ``poll_s`` s), not one after the other: a
    reader that is behind holds up only its own writers, and the last publishers of a long list (the last DERs
    of a process of fifty) get the same time as the first ones. The wait ends ``timeout_s`` s after it began,
    or with ``limit_s`` (s, at least ``timeout_s``) once no publisher was newly acknowledged for ``timeout_s``
    s, at most ``limit_s`` s in all: a reader catching up (a recorder that fell behind and is sent again what
    its full socket dropped) gets the time it needs, a reader that acknowledges nothing more (killed, cut off)
    holds the writers ``timeout_s`` s as before."""
    now = Duration(nanoseconds=0)
    started = last_progress = time.monotonic()
    limit_s = timeout_s if limit_s is None else max(limit_s, timeout_s)
    pending = list(publishers)
    while True:
        still = [pub for pub in pending if not pub.wait_for_all_acked(now)]
        clock = time.monotonic()
        if len(still) < len(pending):
            last_progress = clock
        pending = still
        if not pending or clock - last_progress >= timeout_s or clock - started >= limit_s:
            return pending
        time.sleep(poll_s)


def shutdown(ctx: Context, executor=None, nodes=()) -> None:
    """Tear down in order; every step tolerant of a half-built process. ``nodes``: a node or a list of them."""
    try:
        if executor is not None:
            executor.shutdown()
    finally:
        try:
            for node in ([nodes] if hasattr(nodes, "destroy_node") else nodes or []):
                node.destroy_node()
        finally:
            if ctx.ok():
                rclpy.shutdown(context=ctx)
