"""The single-qubit eavesdropping experiment (paper Figs. M1 and M222)."""

from __future__ import annotations

from dataclasses import dataclass, field

from .reader import Section
from .settings import Settings, about, documented


@documented
@dataclass(frozen=True, kw_only=True)
class EveSettings(Settings):
    """The settings of the single-qubit experiment (kind ``eve``), in place of a run's
    :class:`~qsdc_ros.schema.settings.RunSettings`: it is not time-stepped."""

    phase: float = field(metadata=about("angle", "phase phi encoded in the qubit"))
    # every shot is a few numbers in memory; every trial measures shots copies thrice per family
    shots: int = field(metadata=about("count", "shots per measurement circuit (X, Y and Z each)", bounds=(1, 10 ** 7)))
    trials: int = field(metadata=about("count", "independent repetitions for the error statistics",
                                       bounds=(1, 10 ** 5)))
    seed: int = field(metadata=about("integer", "seed of the sampled outcomes", bounds=(0, None)))


@dataclass(frozen=True)
class EveSpec:
    """Nothing beyond the settings: the experiment is fixed by the paper."""


def parse_eve_spec(top: Section, settings: EveSettings | None = None) -> EveSpec:
    """The eve-single-qubit scenario has no section of its own; its settings say everything."""
    top.unknown_keys({"name", "title", "paper", "kind", "controllers", "settings"})
    return EveSpec()
