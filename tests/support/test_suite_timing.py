"""The suite's timing model (timing.py): deadlines scale with the host speed, heavy runs share the slots."""

from __future__ import annotations

import os
import select
import subprocess
import sys
import time
from pathlib import Path

import timing

HOLDER = """
import sys, time
sys.path.insert(0, {tests!r})
import timing
with timing.heavy_slot({count}):
    print("held", flush=True)
    sys.stdin.readline()
"""


def hold(count: int, env: dict) -> subprocess.Popen:
    """A process that holds ``count`` heavy-run slots from its "held" line until its stdin gets a line."""
    return subprocess.Popen([sys.executable, "-c", HOLDER.format(tests=str(Path(__file__).parent), count=count)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)


def test_deadlines_scale_with_a_slower_host_and_never_shrink(monkeypatch):
    monkeypatch.setenv(timing.SPEED_VARIABLE, str(2 * timing.REFERENCE_S))
    assert timing.deadline(30.0) == 60.0
    monkeypatch.setenv(timing.SPEED_VARIABLE, str(timing.REFERENCE_S / 4))
    assert timing.deadline(30.0) == 30.0


def test_the_host_speed_is_measured_once_and_passed_on(monkeypatch):
    monkeypatch.delenv(timing.SPEED_VARIABLE, raising=False)
    first = timing.host_speed_s()
    assert 0.01 < first < 60 and os.environ[timing.SPEED_VARIABLE] == f"{first:.3f}"
    out = subprocess.run([sys.executable, "-c", "import os; print(os.environ['QSDC_TEST_HOST_SPEED_S'])"],
                         capture_output=True, text=True, check=True)
    assert float(out.stdout) == float(f"{first:.3f}")


def test_a_heavy_run_waits_while_every_slot_is_held_elsewhere(tmp_path, monkeypatch):
    monkeypatch.setenv(timing.SLOTS_VARIABLE, str(tmp_path))
    env = dict(os.environ)
    holder = hold(timing.HEAVY_SLOTS, env)
    waiter = None
    try:
        assert holder.stdout.readline() == "held\n"
        waiter = hold(1, env)
        time.sleep(1.0)  # a waiter that got a slot says so at once; this one must not
        assert waiter.poll() is None
        assert not select.select([waiter.stdout], [], [], 0)[0], "a slot was handed out while all were held"
        holder.stdin.write("\n")
        holder.stdin.flush()
        assert holder.wait(timeout=30) == 0
        ready, _, _ = select.select([waiter.stdout], [], [], timing.deadline(30))
        assert ready and waiter.stdout.readline() == "held\n"
    finally:
        for proc in (holder, waiter):
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait()


def test_slots_a_process_holds_are_held_again_and_released_with_the_last_hold(tmp_path, monkeypatch):
    monkeypatch.setenv(timing.SLOTS_VARIABLE, str(tmp_path))
    with timing.heavy_slot(1):
        with timing.heavy_slot(1):  # a heavy test whose fixture holds its slot: no second slot, no wait
            assert len(timing._held) == 1 and sum(timing._held.values()) == 2
        assert sum(timing._held.values()) == 1
    assert timing._held == {}
    with timing.heavy_slot(0) as held:
        assert held == 0 and timing._held == {}
