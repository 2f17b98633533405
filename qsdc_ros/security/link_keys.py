"""Per-link secrets and the key stream each directed link derives from its secret.

Every directed link i>j has a secret S_ij (bytes) that only DERs i and j hold.
It comes from one of three places: derived from the run's ``key_seed`` (a
stand-in for a pre-shared secret, so in-process and ROS runs agree without a
file), a keystore file (:mod:`qsdc_ros.security.keystore`), or the final key
of a BB84 exchange on the link (:mod:`qsdc_ros.security.key_exchange`).

From S_ij both ends compute, per step t, without communicating, keyed
BLAKE2b-256(t) under the stream key K_ij = HMAC-SHA256(S_ij, "qsdc link
stream") (a pseudo-random function, twice as fast as HMAC here), and cut the
32 bytes into four uniforms: whether t is a
check step (probability ``check_fraction``), the check state's theta and phi
(theta uniform in (0, pi), phi uniform in [0, 2 pi): the data states'
distribution), and the phase key k_ij(t) uniform in [0, 2 pi). The packet
tags use a third key, HMAC-SHA256(S_ij, "qsdc tag").

This expands a short secret with a pseudo-random function: secure against an
attacker who cannot break BLAKE2b and HMAC-SHA256, not information-theoretically
(a one-time key would need 256 bits per link and step).
"""

from __future__ import annotations

import hashlib
import hmac
import math
import struct
from collections.abc import Iterable, Mapping
from typing import NamedTuple, Protocol

from .keystore import Keystore

_TWO_64 = 2.0 ** 64
_STEP, _FOUR_WORDS = struct.Struct("<q"), struct.Struct("<4Q")


class LinkDraw(NamedTuple):
    """What one directed link's key stream says about one step.

    Attributes
    ----------
    check : bool
        The sender sends a check pair instead of its state.
    theta_c, phi_c : float
        The check state's polar angle in (0, pi) and phase in [0, 2 pi) (rad).
    phase_key : float
        k_ij(t) in [0, 2 pi) (rad), added to the data phase by the sender and taken off by the receiver.
    """

    check: bool
    theta_c: float
    phi_c: float
    phase_key: float


class LinkKeyStream:
    """The key stream of one directed link: a :class:`LinkDraw` per step, the same at both ends.

    Parameters
    ----------
    secret : bytes
        The link's secret S_ij.
    check_fraction : float
        Probability f in [0, 1) that a step is a check step (dimensionless).
    """

    __slots__ = ("_key", "_last", "check_fraction")

    def __init__(self, secret: bytes, check_fraction: float = 0.0):
        if not 0.0 <= check_fraction < 1.0:
            raise ValueError(f"check_fraction must lie in [0, 1), got {check_fraction}")
        self._key = hmac.digest(secret, b"qsdc link stream", "sha256")
        self.check_fraction = float(check_fraction)
        self._last: tuple[int, LinkDraw] | None = None

    def draw(self, step: int) -> LinkDraw:
        """The draw of ``step`` (cached for the latest step: sender and receiver each ask once or twice)."""
        if self._last is not None and self._last[0] == step:
            return self._last[1]
        u = _FOUR_WORDS.unpack(hashlib.blake2b(_STEP.pack(step), key=self._key, digest_size=32).digest())
        draw = LinkDraw(check=u[0] / _TWO_64 < self.check_fraction,
                        theta_c=math.pi * (u[1] + 0.5) / _TWO_64,  # open interval (0, pi)
                        phi_c=2.0 * math.pi * u[2] / _TWO_64,
                        phase_key=2.0 * math.pi * u[3] / _TWO_64)
        self._last = (step, draw)
        return draw


class DrawStream(Protocol):
    """What a keyed controller draws from a directed link's stream: a :class:`LinkKeyStream`, or the one-time-pad
    mode's stream (:class:`~qsdc_ros.otp.stream.OtpStream`), whose draw is None on a step its pool cannot cover."""

    def draw(self, step: int) -> LinkDraw | None:
        """The draw of ``step``, or None when the step is starved."""


class KeySource(Protocol):
    """What a keyed controller asks of its link keys: :class:`LinkKeys`, or the one-time-pad mode's
    :class:`~qsdc_ros.otp.keyring.OtpLinkKeys`."""

    @property
    def refused(self) -> Mapping[tuple[int, int], str]:
        """Links without a key, with the reason."""

    def usable(self, source: int, destination: int) -> bool:
        """True when link ``source``>``destination`` has a key."""

    def stream(self, source: int, destination: int, check_fraction: float = ...) -> DrawStream:
        """The stream of link ``source``>``destination`` with check fraction f (dimensionless)."""


class LinkKeys:
    """Secrets by directed link; a link without one is *refused* (its reason kept).

    Parameters
    ----------
    secrets : mapping of (int, int) to bytes
        S_ij of each usable directed link (source, destination).
    refused : mapping of (int, int) to str, optional
        Links that have no key, with the reason (e.g. a BB84 exchange that aborted).
    origin : str
        Where the secrets came from, for messages (``key_seed``, a keystore path, ``bb84``).
    """

    def __init__(self, secrets: Mapping[tuple[int, int], bytes], refused: Mapping[tuple[int, int], str] | None = None,
                 origin: str = "<memory>"):
        self.secrets = dict(secrets)
        self.refused = dict(refused or {})
        self.origin = origin

    @classmethod
    def pre_shared(cls, key_seed: int, edges: Iterable[tuple[int, int]]) -> LinkKeys:
        """Secrets SHA-256("qsdc link secret", key_seed, i, j) for both directions of every edge (simulation only)."""
        secrets = {}
        for i, j in edges:
            for link in ((i, j), (j, i)):
                secrets[link] = hashlib.sha256(b"qsdc link secret" + struct.pack("<qqq", key_seed, *link)).digest()
        return cls(secrets, origin=f"key_seed {key_seed}")

    @classmethod
    def from_keystore(cls, keystore: Keystore) -> LinkKeys:
        """The keystore's per-link keys as link secrets (streams and tags then derive from them)."""
        return cls(keystore.keys, origin=keystore.source)

    def secret(self, source: int, destination: int) -> bytes:
        """S_ij of link ``source``>``destination``.

        Raises
        ------
        KeyError
            Naming the link and why it has no key (refused, or unknown to this key set).
        """
        link = (source, destination)
        if link in self.secrets:
            return self.secrets[link]
        why = self.refused.get(link, f"no key for it in {self.origin}")
        raise KeyError(f"link {source}>{destination} has no key: {why}")

    def usable(self, source: int, destination: int) -> bool:
        """True when link ``source``>``destination`` has a secret."""
        return (source, destination) in self.secrets

    def stream(self, source: int, destination: int, check_fraction: float = 0.0) -> LinkKeyStream:
        """A fresh key stream of link ``source``>``destination``."""
        return LinkKeyStream(self.secret(source, destination), check_fraction)

    def auth_key(self, source: int, destination: int) -> bytes:
        """HMAC(S_ij, "qsdc bb84 auth"): the key that authenticates a BB84 exchange's classical messages on i>j."""
        return hmac.digest(self.secret(source, destination), b"qsdc bb84 auth", "sha256")

    def tag_keystore(self) -> Keystore:
        """A :class:`Keystore` of the packet-tag keys HMAC(S_ij, "qsdc tag"), for the codec's sign and check."""
        return Keystore({link: hmac.digest(s, b"qsdc tag", "sha256") for link, s in self.secrets.items()},
                        f"tag keys of {self.origin}")
