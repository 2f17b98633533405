"""Thread stacks of a run's processes, for the failure message of a wait that timed out.

A node that stops answering and ignores SIGINT is stuck in C code (Fast DDS, the kernel), where Python's
traceback cannot look; gdb can. A test that waited in vain calls :func:`stack_report` before it fails, so
the report says where every process of the run was, not only that the wait ran out.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from timing import deadline

#: gdb's time (s) per process: attaching to a ROS process with many threads and libraries takes a few s
GDB_LIMIT_S = deadline(60.0)


def run_pids(logs: Path) -> dict[str, int]:
    """The processes a run's hosts started, by name, from their ``pids-HOST.txt`` files in ``logs``."""
    pids = {}
    for f in sorted(logs.glob("pids-*.txt")):
        for line in f.read_text().splitlines():
            name, pid = line.split()[:2]
            pids[f"{f.stem[5:]}:{name}"] = int(pid)
    return pids


def thread_stacks(pid: int) -> str:
    """``thread apply all bt`` of a live process (gdb attaches, prints and detaches), or why there is none."""
    if not Path(f"/proc/{pid}").exists():
        return "(gone)"
    if shutil.which("gdb") is None:
        return "(no gdb on this machine)"
    try:
        out = subprocess.run(["gdb", "-p", str(pid), "-batch", "-nx", "-ex", "set pagination off",
                              "-ex", "thread apply all bt 30"], capture_output=True, text=True,
                             timeout=GDB_LIMIT_S).stdout
    except subprocess.TimeoutExpired:
        return f"(gdb did not finish within {GDB_LIMIT_S:g} s)"
    return out[out.find("\nThread "):].strip() if "\nThread " in out else out.strip()


def stack_report(logs: Path, dest: Path) -> str:
    """Stacks of every live process of the run whose logs are in ``logs``, each written to ``dest/stacks-NAME.txt``;
    returned: one line per process with its threads' innermost frames outside libc and the kernel."""
    dest.mkdir(parents=True, exist_ok=True)
    lines = []
    for name, pid in run_pids(logs).items():
        text = thread_stacks(pid)
        (dest / f"stacks-{name.replace(':', '-')}.txt").write_text(text + "\n")
        tops = []
        for thread in re.split(r"\n(?=Thread )", text):
            title = re.match(r"Thread \d+ \(Thread 0x[0-9a-f]+ \(LWP \d+\) \"([^\"]*)\"\)", thread)
            frames = re.findall(r"^#\d+\s+(?:0x[0-9a-f]+ in )?(\S+)", thread, re.M)
            waits = r"(__|epoll|futex|pthread_cond|syscall|recv|poll|clock_nanosleep|std::)"
            inner = next((f for f in frames if not re.match(waits, f)), frames[0] if frames else "?")
            if title:
                tops.append(f"{title.group(1)}: {inner}")
        lines.append(f"{name} (pid {pid}): " + ("; ".join(tops) if tops else text[:200]))
    return f"\nthread stacks (full: {dest}/stacks-*.txt):\n" + "\n".join(lines) if lines else ""
