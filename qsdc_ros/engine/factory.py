"""Building the plant and the controllers of a scenario, and checking that a controller applies to it.

Both engines call these, so a ROS run and an in-process run start from
identical objects for the same seed. Controllers come from the registry
(:mod:`qsdc_ros.control.registry`), per DER or batched.
"""

from __future__ import annotations

from ..control.registry import build_batch, build_controller, controller_kind
from ..grid.ac_plant import AcPlant
from ..grid.base import Plant
from ..grid.dc_plant import DcPlant
from ..grid.phase_target import PhaseTargetPlant
from ..scenario.loader import Scenario
from ..schema.settings import RunSettings


class UnsupportedController(ValueError):
    """The controller does not apply to this scenario."""


def check_controller(scenario: Scenario, controller: str) -> None:
    """Raise UnsupportedController, naming the ones that apply, when ``scenario`` does not list ``controller``,
    or when the security settings need a keyed controller and it is not one."""
    try:
        kind = controller_kind(controller)
    except ValueError as exc:
        raise UnsupportedController(str(exc)) from None
    if kind.benchmark_only:
        return
    if controller not in scenario.controllers:
        raise UnsupportedController(
            f"controller {controller!r} does not apply to {scenario.name}; "
            f"it runs with: {', '.join(scenario.controllers)}")
    s = scenario.settings
    if not isinstance(s, RunSettings):
        raise UnsupportedController(f"{scenario.name} is not time-stepped; run it with `qsdc run {scenario.name}`")
    keyed = [n for n in scenario.controllers if controller_kind(n).keyed] or ["a keyed controller"]
    if s.check_fraction and not kind.keyed:
        raise UnsupportedController(
            f"check pairs (check_fraction = {s.check_fraction:g}) need --controller {keyed[0]}: without a phase "
            f"key on the link an eavesdropper could tell a check state from data")
    if s.link_keys == "bb84" and not kind.keyed:
        raise UnsupportedController(f"BB84 link keys (link_keys = bb84) feed the per-link keys of {keyed[0]}, "
                                    f"not {controller}")
    if s.key_mode != "stream" and not kind.keyed:
        raise UnsupportedController(f"key_mode = {s.key_mode} sets how {keyed[0]} spends its per-link keys; "
                                    f"{controller} has none")


def build_plant(scenario: Scenario, controller: str) -> Plant:
    """The scenario's plant, in its initial steady state for ``controller``."""
    s = scenario.settings
    if not isinstance(s, RunSettings):
        raise ValueError(f"scenario kind {scenario.kind!r} has no time-stepped plant")
    secondary = controller_kind(controller).secondary
    if scenario.model == "phase":
        return PhaseTargetPlant(scenario.spec, s.dt, s.seed)
    if scenario.model == "ac":
        return AcPlant(scenario.spec, s.dt, s.seed, secondary=secondary)
    if scenario.model == "dc":
        return DcPlant(scenario.spec, s.dt, s.seed, secondary=secondary)
    raise ValueError(f"scenario kind {scenario.kind!r} has no time-stepped plant")


__all__ = ["UnsupportedController", "build_batch", "build_controller", "build_plant", "check_controller"]
