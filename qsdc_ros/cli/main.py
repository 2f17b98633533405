"""``main``: the ``qsdc`` command line from arguments to exit status."""

from __future__ import annotations

import sys
import warnings

from ..engine.factory import UnsupportedController
from ..quantum.register import StepTooLargeError
from ..scenario import ScenarioError
from ..schema.errors import one_line
from .errors import EXIT_USAGE, CommandError, UsageError
from .parser import build_parser, command_of

_python_show_warning = warnings.showwarning


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """qsdc's own warnings (what of a recording could not be read, say) as one line ``qsdc: warning: ...``;
    every other warning as Python shows it."""
    if category.__module__.startswith("qsdc_ros."):
        print(f"qsdc: warning: {one_line(message)}", file=sys.stderr if file is None else file)
    else:
        _python_show_warning(message, category, filename, lineno, file, line)


def _run(args) -> int:
    """The command's function, with the errors of files, settings and output paths as usage errors."""
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return args.func(args)
    except (ScenarioError, UnsupportedController, StepTooLargeError) as exc:
        raise UsageError(exc) from None
    except OSError as exc:  # an output path that cannot be written (a file where a folder goes, say)
        if exc.filename is None:
            raise
        raise UsageError(f"{exc.filename}: {exc.strerror}") from None


def main(argv: list[str] | None = None) -> int:
    """Run the ``qsdc`` command line ``argv`` (default ``sys.argv[1:]``); the exit status.

    Anything from ``--ros-args`` on goes to ROS (the node commands). A command that fails says so in one line
    on stderr: exit status 2 for a command line, file or setting it refuses (:class:`UsageError`), 1 for a run
    that failed, 130 when interrupted.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = []
    if "--ros-args" in argv:
        cut = argv.index("--ros-args")
        argv, ros_args = argv[:cut], argv[cut:]
    parser = build_parser(command_of(argv) or "")  # the command's arguments only (none for no command)
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return EXIT_USAGE
        args.ros_args = ros_args
        return _run(args)
    except CommandError as exc:
        print(exc, file=sys.stderr)
        return exc.status
    except KeyboardInterrupt:
        print("qsdc: interrupted", file=sys.stderr)
        return 130
