"""How a ``qsdc`` command fails: an exception that :func:`~qsdc_ros.cli.main.main` prints on stderr and turns
into the exit status."""

from __future__ import annotations

from ..schema.errors import one_line

#: the exit status of a command line, file or setting the command refuses
EXIT_USAGE = 2
#: the exit status of a run that failed
EXIT_FAILED = 1


class CommandError(Exception):
    """A command that cannot go on: ``main`` prints ``str(exc)`` on stderr and returns :attr:`status`."""

    status = EXIT_FAILED


class UsageError(CommandError):
    """A command line, file or setting the command refuses: one line ``PROG: error: PROBLEM``, exit status 2.

    Parameters
    ----------
    problem : str or Exception
        What is wrong; escaped to one line (a file's contents may hold a newline).
    prog : str
        Who refuses: ``qsdc``, or ``qsdc run`` for its own options, ``qsdc host A`` for a host.
    """

    status = EXIT_USAGE

    def __init__(self, problem, prog: str = "qsdc"):
        super().__init__(f"{prog}: error: {one_line(problem)}")


class RunFailed(CommandError):
    """A run that failed (a process that exited, a node lost): ``PROG: error: WHY`` as given (a failed process's
    log tail spans lines), exit status 1."""

    def __init__(self, why, prog: str = "qsdc"):
        super().__init__(f"{prog}: error: {why}")
