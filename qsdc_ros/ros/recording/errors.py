"""What goes wrong with a path given as a recording: the errors and the warning of incomplete recordings."""

from __future__ import annotations


class NotARecording(ValueError):
    """A path given as a recording is not one that can be read: not an MCAP file or a bag directory, or nothing
    in it is readable. The message names the path, on one line."""


class NoRecording(NotARecording, FileNotFoundError):
    """Nothing at the path given as a recording."""


class NotAnMcapFile(NotARecording):
    """The file given as a recording is not an MCAP file."""


class IncompleteRecording(UserWarning):
    """What of a recording could not be read (one line, naming the file); the rest was read."""
