"""The step loop shared by the in-process paths: step numbers, progress calls, set-up and stepping times."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator

ProgressFn = Callable[[int, int], None]


class TimedSteps:
    """Iterate over a run's steps, timing the set-up before them and the steps themselves.

    Create it when set-up begins; iterating starts the step clock.

    Attributes
    ----------
    setup_s : float
        Wall time from creation to the first step (s).
    wall_s : float
        Wall time of all steps (s).
    """

    def __init__(self, n_steps: int, progress: ProgressFn | None = None):
        self.n_steps, self.progress = n_steps, progress
        self._created = time.perf_counter()
        self.setup_s = self.wall_s = float("nan")

    def __iter__(self) -> Iterator[int]:
        n, every = self.n_steps, max(1, self.n_steps // 20)
        started = time.perf_counter()
        self.setup_s = started - self._created
        for step in range(n):
            yield step
            if self.progress and (step % every == 0 or step == n - 1):
                self.progress(step + 1, n)
        self.wall_s = time.perf_counter() - started
