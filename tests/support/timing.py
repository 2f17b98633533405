"""The suite's timing model: one host-speed figure per run of the suite, deadlines scaled by it, and the slots that
heavy ROS runs share.

* **Host speed** is the wall time of ``for i in range(10**7): pass`` (the figure every benchmark of the project
  carries), measured once when the suite starts (the median of three, by the controlling pytest process; its
  xdist workers and child processes read it from ``QSDC_TEST_HOST_SPEED_S``). It is measured as the machine is
  then, load included.
* **Deadlines** in the tests are written for a host of :data:`REFERENCE_S` and scaled by :func:`deadline`: a host
  that takes twice as long gets twice the time. A deadline only bounds a wait for an event (a step reached, a
  rejoin seen, a file complete); it is never what a test measures.
* **Heavy runs** (150 DERs, chaos, several emulated hosts: see :func:`heavy_slot`) take a slot of
  :data:`HEAVY_SLOTS`, one per core this process may run on, shared by every worker of the suite through lock
  files, so no more of them run at once than the machine has cores for.

Importable without ROS (``helpers.py`` and ``conftest.py`` import it).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: the host speed (s) the tests' base deadlines are written for: a quiet 2-core host of this project
REFERENCE_S = 0.5
#: environment: the suite's host speed (s), and the folder of its heavy-run slots
SPEED_VARIABLE, SLOTS_VARIABLE = "QSDC_TEST_HOST_SPEED_S", "QSDC_TEST_SLOTS_DIR"


#: the project's host-speed figure: a 10^7-step loop at a module's top level, as ``python3 -c`` runs it (a loop in
#: a function, with a local counter, takes about half as long)
LOOP = "import time\nt = time.perf_counter()\nfor i in range(10**7): pass\nprint(time.perf_counter() - t)"


def measure_host_speed(repeats: int = 3) -> float:
    """The median wall time (s) of ``repeats`` runs of the 10^7-step loop (:data:`LOOP`), each in a fresh Python."""
    return statistics.median(float(subprocess.run([sys.executable, "-c", LOOP], capture_output=True, text=True,
                                                  check=True).stdout) for _ in range(repeats))


def host_speed_s() -> float:
    """This run of the suite's host speed (s): from ``QSDC_TEST_HOST_SPEED_S``, else measured now (once per
    process) and put there."""
    text = os.environ.get(SPEED_VARIABLE)
    if text is None:
        text = os.environ[SPEED_VARIABLE] = f"{measure_host_speed():.3f}"
    return float(text)


def slowdown() -> float:
    """How much longer than on the reference host things take here: host speed / :data:`REFERENCE_S`, at least 1
    (a faster host keeps the written deadlines)."""
    return max(1.0, host_speed_s() / REFERENCE_S)


def deadline(base_s: float) -> float:
    """A deadline of ``base_s`` s on the reference host, on this one (s)."""
    return base_s * slowdown()


def cores() -> int:
    """The cores this process may run on (``taskset`` included)."""
    return len(os.sched_getaffinity(0))


#: heavy runs at once, across every worker of the suite: one per core
HEAVY_SLOTS = cores()


def slots_dir() -> Path:
    """The folder of this run of the suite's slot lock files (made once by the controlling process and passed to
    its workers through ``QSDC_TEST_SLOTS_DIR``; a process alone makes its own)."""
    path = os.environ.get(SLOTS_VARIABLE)
    if path is None:
        path = os.environ[SLOTS_VARIABLE] = tempfile.mkdtemp(prefix="qsdc-test-slots-")
    return Path(path)


_held: dict[int, int] = {}  # slot -> how many holds of this process it carries


def _try_slots(folder: Path, wanted: int) -> list:
    """Lock ``wanted`` free slots at once, or none (all or nothing: two processes each holding part of what they
    want would wait for each other for good); the open lock files."""
    files = []
    for slot in range(HEAVY_SLOTS):
        if len(files) == wanted:
            break
        if slot in _held:
            continue
        fh = open(folder / f"slot-{slot}", "a")  # noqa: SIM115 - held (and locked) until the slot is released
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.close()
            continue
        files.append((slot, fh))
    if len(files) < wanted:
        for _slot, fh in files:
            fh.close()
        return []
    return files


@contextlib.contextmanager
def heavy_slot(count: int = 1):
    """Hold ``count`` of the suite's :data:`HEAVY_SLOTS` (at most all of them; none for 0) for the block, waiting
    for them as long as it takes; slots this process already holds count (a heavy test whose fixture holds one).
    Yields the number of slots held."""
    count = max(0, min(count, HEAVY_SLOTS))
    reused = sorted(_held, key=lambda s: -_held[s])[:count]
    files = []
    while len(reused) + len(files) < count:
        files = _try_slots(slots_dir(), count - len(reused))
        if not files:
            time.sleep(0.2)
    got = reused + [slot for slot, _fh in files]
    for slot in got:
        _held[slot] = _held.get(slot, 0) + 1
    try:
        yield count
    finally:
        for slot in got:
            _held[slot] -= 1
            if _held[slot] == 0:
                del _held[slot]
        for _slot, fh in files:
            fh.close()  # releases its lock
