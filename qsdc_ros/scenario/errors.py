"""The one error a broken scenario or parameter file raises."""

from __future__ import annotations


class ScenarioError(ValueError):
    """A scenario or parameter file is broken; the message names the file and the key.

    Parameters
    ----------
    source : str
        The file (or ``--set`` option) the value came from.
    key : str
        Dotted path of the offending key, e.g. ``settings.dt`` or ``ders.7.droop``.
    problem : str
        What is wrong, in words a user can act on.
    """

    def __init__(self, source: str, key: str, problem: str):
        self.source, self.key, self.problem = source, key, problem
        where = f"key '{key}'" if key else "file"
        super().__init__(f"{source}: {where}: {problem}")
