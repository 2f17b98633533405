"""The one error a broken scenario or parameter file raises, and how its messages name where a value is."""

from __future__ import annotations


def one_line(text) -> str:
    """``text`` with every character that would break or hide a line of output escaped (a newline as ``\\n``):
    a message built from what a file holds stays one line, whatever the file holds."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def located(source: str, key: str, problem: str) -> str:
    """``SOURCE: key 'KEY': PROBLEM`` (``SOURCE: file: PROBLEM`` without a key) on one line: how a message about a
    value of a file or a ``--set`` option says where the value is."""
    where = f"key '{one_line(key)}'" if key else "file"
    return f"{one_line(source)}: {where}: {one_line(problem)}"


class ScenarioError(ValueError):
    """A scenario or parameter file is broken; the message names the file and the key, on one line.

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
        self.source, self.key, self.problem = one_line(source), one_line(key), one_line(problem)
        super().__init__(located(source, key, problem))
