"""Keeping runs apart: a free ROS domain per run on this host (no rclpy here).

The run id of the plan, on every readiness announcement, guards the rest: a plant never takes an
announcement of another run in the same domain for one of its own.
"""

from __future__ import annotations

import contextlib
import random


@contextlib.contextmanager
def free_domain():
    """A ROS_DOMAIN_ID (1-100) that no other run or test on this host holds, for the ``with`` block.

    domain_coordinator's own selector always tries 1 first, so consecutive runs would share a domain;
    we start at a random id, so they mostly do not (and the plan's run id guards the rest).
    """
    import domain_coordinator

    start = random.SystemRandom().randrange(100)
    counter = iter(range(start, start + 1000))
    with domain_coordinator.domain_id(selector=lambda: next(counter) % 100 + 1) as domain_id:
        yield domain_id
