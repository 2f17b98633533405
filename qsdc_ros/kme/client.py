"""An SAE's client of the KME (ETSI GS QKD 014 V1.1.1 over mutual TLS), and the pre-flight check of its
certificate.

:class:`SaeClient` keeps one aiohttp session, made inside the running event loop on the first call; every
failure is a :class:`KmeError` with one line: the HTTP status and the KME's message, or (status None) why no
answer came: the KME refused the client's certificate in the TLS handshake, presented one the CA does not
sign, was unreachable or did not answer in time.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import errno
import json
import os
import ssl
from pathlib import Path
from typing import Any

import aiohttp

from ..schema.errors import one_line
from .certs import certificate_problem, common_name
from .server import PREFIX, SAE_HEADER


class KmeError(Exception):
    """A call the KME did not serve: :attr:`status` its HTTP status (None: no answer: TLS refusal, connection
    refused, timeout), :attr:`message` one line saying why."""

    def __init__(self, status: int | None, message: str):
        super().__init__(one_line(message))
        self.status, self.message = status, one_line(message)


def _causes(exc: BaseException) -> list[BaseException]:
    """``exc`` and what lies behind it: its ``os_error`` (aiohttp's), its cause and context, transitively."""
    seen: dict[int, BaseException] = {}
    todo: list[BaseException | None] = [exc]
    while todo:
        e = todo.pop()
        if e is None or id(e) in seen:
            continue
        seen[id(e)] = e
        todo += [getattr(e, "os_error", None), e.__cause__, e.__context__]
    return list(seen.values())


def _ssl_error(exc: BaseException) -> ssl.SSLError | None:
    """The SSL error behind ``exc``, if any."""
    return next((e for e in _causes(exc) if isinstance(e, ssl.SSLError)), None)


#: how a connection the server closes shows: reset, broken pipe, aborted
_CLOSED = (errno.ECONNRESET, errno.EPIPE, errno.ECONNABORTED)


def _closed(exc: BaseException) -> bool:
    """Whether ``exc`` says the server closed the connection (rather than never accepting one)."""
    return any(isinstance(e, (aiohttp.ServerDisconnectedError, ssl.SSLEOFError, ssl.SSLZeroReturnError))
               or (isinstance(e, OSError) and e.errno in _CLOSED) for e in _causes(exc))


def _reason(exc: BaseException) -> str:
    """What an SSL or connection error says, one line, without Python's class names."""
    verify = getattr(exc, "verify_message", None)
    if isinstance(verify, str) and verify:
        return verify
    reason = getattr(exc, "reason", None)
    if isinstance(exc, ssl.SSLError) and isinstance(reason, str) and reason:
        return reason.lower().replace("_", " ") if reason.isupper() else reason
    if isinstance(exc, OSError) and exc.errno:
        return os.strerror(exc.errno).lower()
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return one_line(str(exc) or type(exc).__name__)


class SaeClient:
    """One SAE's calls to its KME.

    Parameters
    ----------
    url : str
        The KME, ``https://host:port``.
    ca_cert : Path
        The CA that signs the KME's certificate.
    cert, key : Path
        This SAE's client certificate (subject common name: its SAE ID) and private key.
    timeout_s : float
        Longest a call may take (s).
    sae_id : str, optional
        This SAE's ID, for messages and (``insecure``) the ``X-SAE-ID`` header; default: the certificate's
        common name.
    insecure : bool
        Plain HTTP, no certificates (a test server with ``insecure=True``).
    """

    def __init__(self, url: str, ca_cert: Path | None, cert: Path | None, key: Path | None, timeout_s: float = 5.0,
                 sae_id: str | None = None, insecure: bool = False):
        self.url = url.rstrip("/")
        self.ca_cert, self.cert, self.key = ca_cert, cert, key
        self.timeout_s, self.insecure = timeout_s, insecure
        if sae_id is None:
            if insecure or cert is None:
                raise ValueError("an insecure client needs its sae_id (the X-SAE-ID header)")
            try:
                sae_id = common_name(cert)
            except (OSError, ValueError) as exc:
                raise KmeError(None, f"cannot read the client certificate {cert}: {_reason(exc)}") from None
        self.sae_id = sae_id
        self._session: aiohttp.ClientSession | None = None

    def _context(self) -> ssl.SSLContext:
        if self.ca_cert is None or self.cert is None or self.key is None:
            raise KmeError(None, f"{self.sae_id}: the KME at {self.url} needs a CA and a client certificate and key")
        try:
            context = ssl.create_default_context(cafile=str(self.ca_cert))
        except (OSError, ssl.SSLError) as exc:
            raise KmeError(None, f"cannot read the CA certificate {self.ca_cert}: {_reason(exc)}") from None
        try:
            context.load_cert_chain(str(self.cert), str(self.key))
        except (OSError, ssl.SSLError) as exc:
            raise KmeError(None, f"cannot read the client certificate {self.cert} with its key {self.key}: "
                                 f"{_reason(exc)}") from None
        return context

    def _open(self) -> aiohttp.ClientSession:
        """The session, made on first use inside the running loop."""
        if self._session is None or self._session.closed:
            connector = aiohttp.TCPConnector(ssl=False if self.insecure else self._context())
            headers = {SAE_HEADER: self.sae_id} if self.insecure else {}
            self._session = aiohttp.ClientSession(connector=connector, headers=headers,
                                                  timeout=aiohttp.ClientTimeout(total=self.timeout_s))
        return self._session

    async def _call(self, method: str, path: str, body: dict[str, Any] | None = None) -> Any:
        """The JSON answer of one call; KmeError otherwise."""
        url = f"{self.url}{PREFIX}/{path}"
        what = f"{method} {PREFIX}/{path}"
        try:
            async with self._open().request(method, url, json=body) as response:
                raw = await response.read()
                status = response.status
        except aiohttp.ClientConnectorCertificateError as exc:
            raise KmeError(None, f"the KME at {self.url} presented a certificate {self.ca_cert} does not accept: "
                                 f"{_reason(exc.certificate_error)}") from None
        except (aiohttp.ClientError, OSError) as exc:
            raise self._unreachable(exc) from None
        except asyncio.TimeoutError:
            raise KmeError(None, f"the KME at {self.url} did not answer {what} within {self.timeout_s:g} s") from None
        try:
            data = json.loads(raw) if raw else None
        except (ValueError, UnicodeDecodeError):
            data = None
        if status != 200:
            message = data.get("message") if isinstance(data, dict) else None
            raise KmeError(status, f"the KME at {self.url} refused {what} of {self.sae_id}: {status} "
                                   f"{message or raw[:200].decode(errors='replace')}")
        if data is None:
            raise KmeError(status, f"the KME at {self.url} answered {what} with no JSON")
        return data

    def _unreachable(self, exc: BaseException) -> KmeError:
        """No answer: a refusal in the TLS handshake, or no connection at all."""
        if not self.insecure and _closed(exc):
            # TLS 1.3: the server checks the client's certificate once the client's side of the handshake is
            # done, and closes the connection (asyncio sends no alert) when it refuses it
            why = certificate_problem(self.ca_cert, self.cert) if self.ca_cert and self.cert else None
            why = why or "a certificate its CA does not sign?"
            return KmeError(None, f"the KME at {self.url} refused its certificate: it closed the connection in "
                                  f"the TLS handshake ({why})")
        tls = _ssl_error(exc)
        if tls is not None:
            return KmeError(None, f"the KME at {self.url} refused its certificate: {_reason(tls)}")
        cause = _reason(getattr(exc, "os_error", None) or exc)
        return KmeError(None, f"the KME at {self.url} is unreachable: {cause}")

    async def status(self, slave: str) -> dict[str, Any]:
        """The Status of the link from this SAE (the master) to ``slave``."""
        data = await self._call("GET", f"{slave}/status")
        if not isinstance(data, dict):
            raise KmeError(200, f"the KME at {self.url} answered a status that is no JSON object")
        return data

    async def enc_keys(self, slave: str, number: int = 1, size: int | None = None) -> list[tuple[str, bytes]]:
        """``number`` new keys of ``size`` bits (default the KME's) for the link to ``slave``: (key ID, key)."""
        body: dict[str, Any] = {"number": number}
        if size is not None:
            body["size"] = size
        return self._key_container(await self._call("POST", f"{slave}/enc_keys", body), size)

    async def dec_keys(self, master: str, key_ids: list[str]) -> list[tuple[str, bytes]]:
        """The keys ``key_ids`` of the link from ``master`` to this SAE (the slave), in that order."""
        data = await self._call("POST", f"{master}/dec_keys", {"key_IDs": [{"key_ID": k} for k in key_ids]})
        keys = self._key_container(data, None)
        if [k for k, _ in keys] != list(key_ids):
            raise KmeError(200, f"the KME at {self.url} answered other key IDs than {self.sae_id} asked")
        return keys

    def _key_container(self, data: Any, size: int | None) -> list[tuple[str, bytes]]:
        try:
            keys = [(str(item["key_ID"]), base64.b64decode(item["key"], validate=True)) for item in data["keys"]]
        except (KeyError, TypeError, ValueError, binascii.Error):
            raise KmeError(200, f"the KME at {self.url} answered a malformed key container") from None
        if size is not None and any(8 * len(key) != size for _, key in keys):
            raise KmeError(200, f"the KME at {self.url} answered keys of another size than {size} bits")
        return keys

    async def close(self) -> None:
        """Close the session (a later call opens a new one)."""
        if self._session is not None:
            await self._session.close()
            self._session = None

    async def __aenter__(self) -> SaeClient:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()


def check_certificate(url: str, ca_cert: Path, cert: Path, key: Path, slave: str,
                      timeout_s: float = 5.0) -> str | None:
    """One status call of the link to ``slave`` with this certificate, in a fresh event loop: None when the KME
    answers it, else one line saying why not, naming the SAE and the KME (``der3: the KME at https://...
    refused its certificate: ...``)."""

    async def ask() -> None:
        client = SaeClient(url, ca_cert, cert, key, timeout_s)
        try:
            await client.status(slave)
        finally:
            await client.close()

    try:
        asyncio.run(ask())
    except KmeError as exc:
        try:
            who = common_name(cert)
        except (OSError, ValueError):
            who = Path(cert).stem
        return f"{who}: {exc.message}"
    return None
