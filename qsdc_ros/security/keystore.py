"""Per-link keys for authenticating channel packets (HMAC-SHA256), kept in a YAML keystore file.

Format::

    # qsdc keystore: one secret per directed link, hex
    links:
      "1>2": "3f9c..."   # 32 bytes
      "2>1": "a01b..."

Every DER needs the keys of its own links: it signs what it sends on i>j with
the key of i>j and checks what arrives on j>i with the key of j>i. Keep the
file secret; ``qsdc keystore`` makes one with fresh random keys.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import re
import secrets
from collections.abc import Iterable
from pathlib import Path

from ..schema.errors import ScenarioError
from ..schema.reader import load_yaml

TAG_BYTES = 32


class Keystore:
    """Keys by directed link (source, destination)."""

    def __init__(self, keys: dict[tuple[int, int], bytes], source: str = "<memory>"):
        self.keys, self.source = keys, source

    def key(self, source: int, destination: int) -> bytes:
        """The secret key of link ``source``>``destination``; KeyError naming the keystore file if it has none."""
        try:
            return self.keys[(source, destination)]
        except KeyError:
            raise KeyError(f"{self.source}: no key for link {source}>{destination}") from None

    def tag(self, source: int, destination: int, data: bytes) -> bytes:
        """HMAC-SHA256 of ``data`` under the key of link source>destination."""
        return hmac.new(self.key(source, destination), data, hashlib.sha256).digest()

    def verify(self, source: int, destination: int, data: bytes, tag: bytes) -> bool:
        """True when ``tag`` is the HMAC of ``data`` for link ``source``>``destination`` (constant-time comparison)."""
        return hmac.compare_digest(self.tag(source, destination, data), bytes(tag))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Keystore:
        """Read a keystore file (``links: {"i>j": hex key}``, keys of at least 16 bytes).

        Raises
        ------
        ScenarioError
            Naming the file and the key when it cannot be read or a link or key is malformed.
        """
        data = load_yaml(path, "keystore")
        links = data.get("links") if isinstance(data, dict) else None
        if not isinstance(links, dict) or not links:
            missing = "missing key; " if not isinstance(data, dict) or "links" not in data else ""
            raise ScenarioError(str(path), "links", f"{missing}a keystore needs a 'links' mapping of \"i>j\": hex key")
        keys = {}
        for name, value in links.items():
            link = re.fullmatch(r"([0-9]+)>([0-9]+)", str(name))
            # the message shows the link, never the key: what it says ends up in logs
            if not link:
                raise ScenarioError(str(path), f"links.{name}", f"a link is written \"i>j\", got {name!r}")
            if not isinstance(value, str) or not re.fullmatch(r"([0-9a-fA-F]{2})+", value):
                raise ScenarioError(str(path), f"links.{name}", "a key is quoted hex text, two digits a byte")
            key = bytes.fromhex(value)
            if len(key) < 16:
                raise ScenarioError(str(path), f"links.{name}", f"a key needs at least 16 bytes, got {len(key)}")
            keys[(int(link[1]), int(link[2]))] = key
        return cls(keys, str(path))

    @classmethod
    def generate(cls, edges: Iterable[tuple[int, int]]) -> Keystore:
        """Fresh random 32-byte keys (``secrets``) for both directions of every edge in ``edges``."""
        keys = {}
        for i, j in edges:
            keys[(i, j)] = secrets.token_bytes(32)
            keys[(j, i)] = secrets.token_bytes(32)
        return cls(keys)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the keys to ``path`` in the format ``load`` reads."""
        lines = ["# qsdc keystore: one secret per directed link (HMAC-SHA256 keys, hex). Keep it secret.",
                 "links:"]
        # quoted: a hex key of decimal digits only would otherwise read back as a number
        lines += [f'  "{i}>{j}": "{key.hex()}"' for (i, j), key in sorted(self.keys.items())]
        Path(path).write_text("\n".join(lines) + "\n")
