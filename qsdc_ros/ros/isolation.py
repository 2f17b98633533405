"""Keeping runs apart: a free ROS domain per run, and a run id on readiness announcements (no rclpy here)."""

from __future__ import annotations

import contextlib
import os
import random

#: environment variable the launcher sets to one fresh id per run; nodes add it to their readiness
#: announcements, so a plant never takes an announcement of an earlier run in the same domain for one of its own
RUN_ID_ENV = "QSDC_RUN_ID"


def ready_token(name: str) -> str:
    """What node ``name`` announces on /qsdc/ready: ``name@RUN_ID`` inside a launched run, else ``name``."""
    run_id = os.environ.get(RUN_ID_ENV, "")
    return f"{name}@{run_id}" if run_id else name


@contextlib.contextmanager
def free_domain():
    """A ROS_DOMAIN_ID (1-100) that no other run or test on this host holds, for the ``with`` block.

    domain_coordinator's own selector always tries 1 first, so consecutive runs would share a domain;
    we start at a random id, so they mostly do not (and ``ready_token`` guards the rest).
    """
    import domain_coordinator

    start = random.SystemRandom().randrange(100)
    counter = iter(range(start, start + 1000))
    with domain_coordinator.domain_id(selector=lambda: next(counter) % 100 + 1) as domain_id:
        yield domain_id
