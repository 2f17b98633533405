"""What a node process tells the launcher that started it, one line at a time on stdout. No rclpy here.

The process hosting the plant prints its progress (``progress DONE TOTAL``) and,
once its outputs are written, the run's end (:data:`RUN_END_PREFIX`, then the
:class:`~qsdc_ros.plan.run_end.RunEnd` as JSON). A process on a host without the
plant says when its nodes hear the plant's run-end writer (:data:`PLANT_HEARD`)
or lose it (:data:`PLANT_GONE`), and the run's end once one of them heard it.
:class:`~qsdc_ros.ros.launch.launcher.RosRun` reads these lines.
"""

from __future__ import annotations

import sys

#: printed by the process hosting the plant, then the run's end as JSON (plan/run_end.py)
RUN_END_PREFIX = "qsdc: run end: "
#: printed by a process on a host without the plant when its nodes matched / lost the plant's run-end writer
PLANT_HEARD, PLANT_GONE = "qsdc: plant heard", "qsdc: plant gone"
#: the first word of a progress line: ``progress DONE TOTAL`` (steps)
PROGRESS = "progress"


def print_progress(done: int, total: int) -> None:
    """Progress lines on stdout for the launcher (``progress DONE TOTAL``), about fifty a run."""
    if done == total or done % max(1, total // 50) == 0:
        print(f"{PROGRESS} {done} {total}", flush=True)
        sys.stdout.flush()


def read_progress(line: str) -> tuple[int, int] | None:
    """(steps done, steps in all) of a progress line; None for any other line."""
    if not line.startswith(PROGRESS + " "):
        return None
    done, total = (int(x) for x in line.split()[1:3])
    return done, total
