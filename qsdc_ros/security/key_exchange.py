"""The in-process driver of BB84: an exchange on every directed link of a scenario, and its report.

Each exchange is the pair of state machines of :mod:`qsdc_ros.security.bb84`;
the driver only carries their messages (qubits through an optional
eavesdropper, classical messages unchanged -- she may read them, the tags stop
her from changing them). Their classical messages are authenticated with the
link's pre-shared key (a keystore file's, or derived from ``key_seed``); the
final keys become the :class:`~qsdc_ros.security.link_keys.LinkKeys` of the
run, and a link whose exchange aborted is refused.
"""

from __future__ import annotations

import json
import os
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..schema.protocols import RunScenario
from .bb84 import Bb84Alice, Bb84Bob, Bb84Config, Bb84Result
from .bb84_messages import ClassicalMessage, QubitBatch
from .der_exchange import refusal
from .keystore import Keystore
from .link_keys import LinkKeys


def exchange_link(link: tuple[int, int], config: Bb84Config, seed: int, auth_key: bytes,
                  eve: Callable[[QubitBatch], QubitBatch] | None = None, transcript: list | None = None) -> Bb84Result:
    """Run BB84 on ``link`` to its end; the result as both ends agree on it.

    Parameters
    ----------
    link : (int, int)
        (sender, receiver).
    config : Bb84Config
    seed : int
        Run seed of both parties' generators.
    auth_key : bytes
        The link's pre-shared authentication key.
    eve : callable, optional
        ``eve(QubitBatch) -> QubitBatch``: what the quantum channel does to the qubits.
    transcript : list, optional
        Gets (sender, kind, bytes) of every classical message carried, in order (bytes: what its tag covers,
        :meth:`~qsdc_ros.security.bb84_messages.ClassicalMessage.signed_bytes`).
    """
    alice, bob = Bb84Alice(link, config, seed, auth_key), Bb84Bob(link, config, seed, auth_key)
    queue: deque[tuple[Bb84Alice | Bb84Bob, QubitBatch | ClassicalMessage]] = deque((bob, m) for m in alice.start())
    while queue:
        party, msg = queue.popleft()
        if isinstance(msg, QubitBatch):
            if eve is not None:
                msg = eve(msg)
        elif transcript is not None:
            transcript.append((msg.sender, msg.kind, len(msg.signed_bytes())))
        if party is bob:
            queue.extend((alice, reply) for reply in bob.receive(msg))
        else:
            assert isinstance(msg, ClassicalMessage)  # the qubits go to Bob only
            queue.extend((bob, reply) for reply in alice.receive(msg))
    a, b = alice.result, bob.result
    if a.status != b.status or a.key != b.key:
        a.reason = disagreement(a.status, b.status, a.reason or b.reason)
        a.status, a.key = "aborted", None
    return a


def disagreement(sender_status: str, receiver_status: str, reason: str) -> str:
    """Why a link whose two ends did not reach the same outcome is refused."""
    return f"the two ends disagree (sender {sender_status}, receiver {receiver_status}: {reason})"


def settle(sender: dict, receiver: dict) -> dict:
    """A link's ``keys.json`` entry from both ends' :meth:`Bb84Result.as_dict` (a transport's reports): the
    sender's, or aborted when the two ends' statuses differ."""
    out = {k: v for k, v in sender.items() if k != "end"}
    if sender["status"] != receiver["status"]:
        out["reason"] = disagreement(sender["status"], receiver["status"],
                                     sender.get("reason") or receiver.get("reason", ""))
        out["status"] = "aborted"
    return out


def refused_line(link: str, reason: str) -> str:
    """The run's note for link ``"i>j"`` whose exchange aborted (a warning in ``summary.json``)."""
    return f"link {link} refused: {reason}"


@dataclass
class KeyExchangeReport:
    """The exchanges of a scenario, by directed link ``"i>j"``."""

    results: dict[str, Bb84Result] = field(default_factory=dict)
    origin: str = "bb84"

    def link_keys(self) -> LinkKeys:
        """The final keys as link secrets; aborted links refused, with their reason."""
        secrets: dict[tuple[int, int], bytes] = {}
        refused: dict[tuple[int, int], str] = {}
        for r in self.results.values():
            if r.status == "ok":
                assert r.key is not None  # an exchange ends ok with its key (Bb84Alice._finish)
                secrets[r.link] = r.key
            else:
                refused[r.link] = refusal(r.reason)
        return LinkKeys(secrets, refused, self.origin)

    def as_json(self) -> dict:
        """``{"links": {"i>j": {"qber", "sifted_bits", "final_bits", "status", ...}}}`` (``keys.json``)."""
        return {"links": {name: r.as_dict() for name, r in self.results.items()}}

    def write(self, outdir: str | os.PathLike[str]) -> Path:
        """``keys.json`` in ``outdir`` (no key material in it); its path."""
        outdir = Path(outdir)
        outdir.mkdir(parents=True, exist_ok=True)
        path = outdir / "keys.json"
        path.write_text(json.dumps(self.as_json(), indent=2) + "\n")
        return path

    def table(self) -> str:
        """A markdown table: link, QBER, sifted, disclosed and final bits, status."""
        lines = ["| link | QBER | sifted bits | sample bits | disclosed bits | final bits | status |",
                 "|---|---|---|---|---|---|---|"]
        for name, r in self.results.items():
            lines.append(f"| {name} | {r.qber:.4f} | {r.sifted_bits} | {r.sample_bits} | {r.leaked_bits} | "
                         f"{r.final_bits} | {r.status} |")
        return "\n".join(lines) + "\n"


def exchange_keys(scenario: RunScenario, eve: Callable[[QubitBatch], QubitBatch] | None = None,
                  keystore: Keystore | None = None, progress: Callable[[int, int], object] | None = None
                  ) -> KeyExchangeReport:
    """BB84 on every directed link of ``scenario``'s communication graph, in process.

    Parameters
    ----------
    scenario : Scenario
        Its settings give the seed, ``bb84_qubits`` and ``channel_noise``.
    eve : callable, optional
        What the quantum channel does to each :class:`QubitBatch` (e.g.
        :class:`~qsdc_ros.eve.intercept_resend.Bb84InterceptResend`).
    keystore : Keystore, optional
        Pre-shared authentication keys; derived from ``key_seed`` when omitted.
    progress : callable, optional
        Called as ``progress(done, total)`` after each link.
    """

    s = scenario.run_settings
    auth = LinkKeys.from_keystore(keystore) if keystore is not None else \
        LinkKeys.pre_shared(s.key_seed, scenario.communication_edges)
    config = Bb84Config(qubits=s.bb84_qubits, channel_noise=s.channel_noise)
    links = sorted({link for i, j in scenario.communication_edges for link in ((i, j), (j, i))})
    report = KeyExchangeReport()
    for k, link in enumerate(links):
        report.results[f"{link[0]}>{link[1]}"] = exchange_link(link, config, s.seed, auth.auth_key(*link), eve)
        if progress:
            progress(k + 1, len(links))
    return report
