"""What the plant announces when a run ends, as every host reads it (a JSON text on /qsdc/run_end). No ROS."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

STATUSES = ("complete", "failed", "stopped")


@dataclass(frozen=True)
class RunEnd:
    """The end of a run.

    Attributes
    ----------
    run_id : str
        The plan's run id (a host ignores the end of another run).
    status : {"complete", "failed", "stopped"}
        Complete: every step done; failed: the run could not start (``detail`` says why); stopped: a stop
        signal ended it early.
    detail : str
        One line for people.
    lost : tuple of str
        Nodes that were not answering at the end (plug-and-play left them out), e.g. ``("der3",)``.
    """

    run_id: str
    status: str
    detail: str = ""
    lost: tuple[str, ...] = field(default_factory=tuple)

    def dumps(self) -> str:
        """The JSON text published on /qsdc/run_end."""
        return json.dumps({"run_id": self.run_id, "status": self.status, "detail": self.detail,
                           "lost": list(self.lost)})

    @classmethod
    def loads(cls, text: str) -> RunEnd:
        """Read a run end; ValueError for text that is not one."""
        try:
            data = json.loads(text)
            end = cls(str(data["run_id"]), str(data["status"]), str(data.get("detail", "")),
                      tuple(str(n) for n in data.get("lost", [])))
        except (ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"not a run end: {text[:80]!r} ({exc})") from None
        if end.status not in STATUSES:
            raise ValueError(f"unknown run end status {end.status!r}")
        return end
