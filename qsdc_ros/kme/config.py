"""The KME file (``--set kme=FILE``): where the SAEs find their KME and their certificates.

A YAML mapping::

    kme_url: https://127.0.0.1:8014     # one KME for every SAE; or kme_urls: {der1: https://..., der2: ...}
    ca_cert: ca.crt                      # the CA that signs the KME's certificate
    sae_certs: .                         # the folder of <SAE_ID>.crt and <SAE_ID>.key

Relative paths are relative to the file's folder. ``qsdc kme certs DIR`` writes one beside the certificates.
Every defect is a one-line :class:`~qsdc_ros.schema.errors.ScenarioError` naming the file and the key.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlsplit

import yaml

from ..schema.errors import ScenarioError
from ..schema.reader import Section, load_yaml

#: the keys of a KME file
KEYS = ("kme_url", "kme_urls", "ca_cert", "sae_certs")
WHAT = "KME file"


def check_url(url: object) -> str:
    """``url`` when it is ``https://host:port`` (no path, query or user); ValueError saying what is wrong."""
    if not isinstance(url, str):
        raise ValueError(f"expected a URL https://host:port, got {url!r}")
    parts = urlsplit(url.strip())
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme != "https" or not parts.hostname or port is None or port == 0 or parts.path not in ("", "/") \
            or parts.query or parts.fragment or parts.username or parts.password:
        raise ValueError(f"expected a URL https://host:port (the KME serves HTTPS only), got {url!r}")
    return url.strip().rstrip("/")


@dataclass(frozen=True)
class KmeFile:
    """A loaded KME file.

    Attributes
    ----------
    source : str
        The file, for messages.
    kme_url : str or None
        Every SAE's KME, when one serves all.
    kme_urls : tuple of (str, str)
        (SAE ID, URL) per SAE, when each has its own.
    ca_cert : Path
        The CA certificate.
    sae_certs : Path
        The folder of the SAEs' certificates and keys.
    """

    source: str
    kme_url: str | None
    kme_urls: tuple[tuple[str, str], ...]
    ca_cert: Path
    sae_certs: Path

    def url_of(self, sae_id: str) -> str:
        """The URL of ``sae_id``'s KME; ScenarioError when the file names none for it."""
        if self.kme_url is not None:
            return self.kme_url
        urls = dict(self.kme_urls)
        if sae_id not in urls:
            raise ScenarioError(self.source, "kme_urls", f"no URL for {sae_id}; the file names "
                                                         f"{', '.join(urls) or 'none'}")
        return urls[sae_id]

    def cert_of(self, sae_id: str) -> tuple[Path, Path]:
        """(certificate, private key) of ``sae_id``; ScenarioError naming the SAE and the file when one is
        missing."""
        out = (self.sae_certs / f"{sae_id}.crt", self.sae_certs / f"{sae_id}.key")
        for path in out:
            if not path.is_file():
                raise ScenarioError(self.source, "sae_certs", f"{sae_id}: no such file {path} (qsdc kme certs "
                                                              "writes an SAE's certificate and key)")
        return out

    @classmethod
    def load(cls, path: str | Path, sae_ids: Iterable[str] = ()) -> KmeFile:
        """Read and check the KME file ``path``, and that each SAE of ``sae_ids`` has its URL and certificate.

        Raises
        ------
        ScenarioError
            For a missing or unreadable file, YAML that is none, a missing or unknown key, a URL that is not
            ``https://host:port``, a CA certificate or certificate folder that is not there, a missing SAE
            certificate or key.
        """
        source = str(path)
        data = load_yaml(path, WHAT)
        top = Section({} if data is None else data, source)
        top.unknown_keys(KEYS)
        base = Path(path).parent
        url, urls = _urls(top)
        kme = cls(source, url, urls, _path(top, "ca_cert", base, folder=False), _path(top, "sae_certs", base, True))
        for sae in sae_ids:
            kme.url_of(sae)
            kme.cert_of(sae)
        return kme


def _urls(top: Section) -> tuple[str | None, tuple[tuple[str, str], ...]]:
    if top.has("kme_url") and top.has("kme_urls"):
        raise top.error("kme_urls", "give kme_url (one KME for every SAE) or kme_urls (one per SAE), not both")
    if not top.has("kme_url") and not top.has("kme_urls"):
        raise top.error("kme_url", "missing key: the KME's https://host:port (or kme_urls: one per SAE)")
    if top.has("kme_url"):
        try:
            return check_url(top.raw("kme_url")), ()
        except ValueError as exc:
            raise top.error("kme_url", str(exc)) from None
    section = top.section("kme_urls")
    if not section.data:
        raise top.error("kme_urls", "no SAE: expected SAE_ID: https://host:port lines")
    out = []
    for sae, value in section.data.items():
        try:
            out.append((str(sae), check_url(value)))
        except ValueError as exc:
            raise section.error(sae, str(exc)) from None
    return None, tuple(out)


def _path(top: Section, key: str, base: Path, folder: bool) -> Path:
    """The file or folder ``key`` names, relative to ``base``; ScenarioError when it is not there."""
    text = top.text(key)
    path = Path(text).expanduser()
    path = path if path.is_absolute() else base / path
    if folder and not path.is_dir():
        raise top.error(key, f"no such folder {path}")
    if not folder and not path.is_file():
        raise top.error(key, f"no such file {path}")
    return path


def _relative(path: Path, base: Path) -> str:
    """``path`` relative to ``base`` when it lies inside it, else absolute."""
    path, base = Path(path).absolute(), Path(base).absolute()
    try:
        return Path(os.path.relpath(path, base)).as_posix() if path.is_relative_to(base) else str(path)
    except ValueError:
        return str(path)


def write_kme_file(path: str | Path, url: str | Mapping[str, str], ca_cert: str | Path,
                   sae_certs: str | Path) -> Path:
    """Write a KME file: ``url`` (``https://host:port``, or SAE ID -> URL), the CA certificate and the SAEs'
    certificate folder, as paths relative to the file's folder when they lie inside it; the path written.
    ValueError for a URL that is not ``https://host:port``."""
    path = Path(path)
    base = path.parent
    data: dict[str, object] = {}
    if isinstance(url, str):
        data["kme_url"] = check_url(url)
    else:
        data["kme_urls"] = {str(sae): check_url(u) for sae, u in url.items()}
    data["ca_cert"] = _relative(Path(ca_cert), base)
    data["sae_certs"] = _relative(Path(sae_certs), base)
    path.write_text("# the KME of the SAEs (ETSI GS QKD 014): qsdc kme serve; --set kme=THIS_FILE\n"
                    + yaml.safe_dump(data, sort_keys=False))
    return path
