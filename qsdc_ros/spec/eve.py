"""The single-qubit eavesdropping experiment (paper Figs. M1 and M222)."""

from __future__ import annotations

from dataclasses import dataclass

from .reader import Section

EVE_SETTINGS = {
    "phase": ("angle", "phase phi encoded in the qubit (rad)"),
    # every shot is a few numbers in memory; every trial measures shots copies thrice per family
    "shots": ("count", "shots per measurement circuit (X, Y and Z each)", (1, 10 ** 7)),
    "trials": ("count", "independent repetitions for the error statistics", (1, 10 ** 5)),
    "seed": ("integer", "seed of the sampled outcomes", (0, None)),
}


@dataclass(frozen=True)
class EveSpec:
    """Nothing beyond the settings: the experiment is fixed by the paper."""


def parse_eve_spec(top: Section, settings: dict | None = None) -> EveSpec:
    """The eve-single-qubit scenario has no section of its own; its settings say everything."""
    top.unknown_keys({"name", "title", "paper", "kind", "controllers", "settings"})
    return EveSpec()
