"""The KME's HTTPS server: the REST API of ETSI GS QKD 014 V1.1.1 over a :class:`~.store.KeyStore`, mutual TLS.

Routes (every body JSON, ``Content-Type: application/json``)::

    GET  /api/v1/keys/{slave_SAE_ID}/status                 Status of the link caller>slave (the master asks)
    GET  /api/v1/keys/{slave_SAE_ID}/enc_keys?number=N&size=S   N new keys of S bits (Key container)
    POST /api/v1/keys/{slave_SAE_ID}/enc_keys               {"number", "size", "additional_slave_SAE_IDs",
                                                             "extension_mandatory", "extension_optional"}
    GET  /api/v1/keys/{master_SAE_ID}/dec_keys?key_ID=ID    the key ID of the link master>caller (the slave asks)
    POST /api/v1/keys/{master_SAE_ID}/dec_keys              {"key_IDs": [{"key_ID": ID}, ...]}

A refusal is ``{"message": ..., "details": [...]}`` with the standard's code: 400 a request the KME cannot
serve as written, 401 a caller that is no party of the link, 503 not enough key now; each is logged as one
WARNING line naming the caller and the reason. The caller is the subject common name of its client
certificate, which the TLS handshake verified against the test CA; without TLS (``insecure``, tests only) it
is the ``X-SAE-ID`` header. :class:`KmeServer` runs the app on a thread of its own with its own event loop.
"""

from __future__ import annotations

import asyncio
import base64
import json
import logging
import re
import ssl
import threading
from collections.abc import Awaitable, Callable, Mapping
from pathlib import Path
from typing import Any

from aiohttp import web

from ..schema.errors import one_line
from .store import KeyStore, KmeRefusal

log = logging.getLogger(__name__)

PREFIX = "/api/v1/keys"
#: the header that names the caller when the server runs without TLS (tests only)
SAE_HEADER = "X-SAE-ID"
#: the fields of an enc_keys request body (ETSI GS QKD 014, Key request)
KEY_REQUEST = ("number", "size", "additional_slave_SAE_IDs", "extension_mandatory", "extension_optional")
#: the fields of a dec_keys request body (Key IDs)
KEY_IDS = ("key_IDs", "key_IDs_extension_mandatory", "key_IDs_extension_optional")
_CALLER = web.AppKey("caller_from_header", bool)
_STORE = web.AppKey("store", KeyStore)
_WHO = web.RequestKey("caller", str)


def _caller(request: web.Request) -> str:
    """The caller's SAE ID: its certificate's subject common name (or, without TLS, the X-SAE-ID header)."""
    transport = request.transport
    peer = transport.get_extra_info("peercert") if transport is not None else None
    if peer:
        for rdn in peer.get("subject", ()):
            for name, value in rdn:
                if name == "commonName":
                    return str(value)
        raise KmeRefusal(401, "the client certificate's subject has no common name (the SAE ID)")
    if request.app[_CALLER]:
        sae = request.headers.get(SAE_HEADER, "").strip()
        if sae:
            return sae
        raise KmeRefusal(401, f"no {SAE_HEADER} header: who is asking?")
    raise KmeRefusal(401, "no client certificate: the KME serves SAEs over mutual TLS")


def _whole(name: str, text: str) -> int:
    if not re.fullmatch(r"[0-9]{1,9}", text.strip()):
        raise KmeRefusal(400, f"parameter {name} must be a whole number, got {text!r}")
    return int(text)


def _query(request: web.Request, allowed: tuple[str, ...]) -> dict[str, str]:
    """The query parameters, each at most once and one of ``allowed``; 400 otherwise."""
    out: dict[str, str] = {}
    for name, value in request.query.items():
        if name not in allowed:
            raise KmeRefusal(400, f"unknown parameter {name!r}; this call takes {', '.join(allowed)}")
        if name in out:
            raise KmeRefusal(400, f"parameter {name} given twice")
        out[name] = value
    return out


async def _body(request: web.Request, allowed: tuple[str, ...]) -> dict[str, Any]:
    """The JSON object of a POST body, its fields among ``allowed``; 400 otherwise."""
    raw = await request.read()
    try:
        data = json.loads(raw) if raw.strip() else {}
    except (ValueError, UnicodeDecodeError) as exc:
        raise KmeRefusal(400, f"the body is not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise KmeRefusal(400, f"the body must be a JSON object, got {type(data).__name__}")
    unknown = [k for k in data if k not in allowed]
    if unknown:
        raise KmeRefusal(400, f"unknown field {unknown[0]!r}; this call takes {', '.join(allowed)}")
    return data


def _count(data: Mapping[str, Any], name: str, default: int) -> int:
    value = data.get(name, default)
    if isinstance(value, bool) or not isinstance(value, int):
        raise KmeRefusal(400, f"{name} must be a whole number, got {value!r}")
    return value


def _no_extensions(data: Mapping[str, Any], mandatory: str, others: tuple[str, ...]) -> None:
    """400 for a field of ``others`` or ``mandatory`` that is not a list, or a mandatory extension (this KME
    supports none)."""
    for name in (*others, mandatory):
        value = data.get(name, [])
        if not isinstance(value, list):
            raise KmeRefusal(400, f"{name} must be a list, got {type(value).__name__}")
    if data.get(mandatory):
        names = sorted({str(k) for item in data[mandatory] for k in (item if isinstance(item, dict) else [item])})
        raise KmeRefusal(400, f"unknown mandatory extension {', '.join(names)}: this KME supports none",
                         [{"extension_mandatory": names}])


def _keys(keys: list[tuple[str, bytes]]) -> web.Response:
    """A Key container."""
    return web.json_response({"keys": [{"key_ID": kid, "key": base64.b64encode(key).decode()} for kid, key in keys]})


async def _status(request: web.Request) -> web.Response:
    caller = request[_WHO] = _caller(request)
    _query(request, ())
    return web.json_response(request.app[_STORE].status(caller, request.match_info["sae"]))


async def _enc_keys(request: web.Request) -> web.Response:
    caller = request[_WHO] = _caller(request)
    store = request.app[_STORE]
    if request.method == "GET":
        query = _query(request, ("number", "size"))
        number = _whole("number", query["number"]) if "number" in query else 1
        size = _whole("size", query["size"]) if "size" in query else store.key_size
    else:
        data = await _body(request, KEY_REQUEST)
        number, size = _count(data, "number", 1), _count(data, "size", store.key_size)
        _no_extensions(data, "extension_mandatory", ("additional_slave_SAE_IDs", "extension_optional"))
        if data.get("additional_slave_SAE_IDs"):
            raise KmeRefusal(400, "additional_slave_SAE_IDs is not supported: max_SAE_ID_count is 0")
    return _keys(store.enc_keys(caller, request.match_info["sae"], number, size))


async def _dec_keys(request: web.Request) -> web.Response:
    caller = request[_WHO] = _caller(request)
    if request.method == "GET":
        query = _query(request, ("key_ID",))
        if "key_ID" not in query:
            raise KmeRefusal(400, "parameter key_ID missing")
        ids = [query["key_ID"]]
    else:
        data = await _body(request, KEY_IDS)
        items = data.get("key_IDs")
        if not isinstance(items, list) or not items:
            raise KmeRefusal(400, "key_IDs must be a list of {\"key_ID\": ID} objects, at least one")
        ids = []
        for item in items:
            if not isinstance(item, dict) or not isinstance(item.get("key_ID"), str):
                raise KmeRefusal(400, f"each of key_IDs is an object {{\"key_ID\": ID}}, got {item!r}")
            ids.append(item["key_ID"])
        _no_extensions(data, "key_IDs_extension_mandatory", ("key_IDs_extension_optional",))
    return _keys(request.app[_STORE].dec_keys(caller, request.match_info["sae"], ids))


def _error(status: int, message: str, details: list[dict[str, Any]] | None = None) -> web.Response:
    body: dict[str, Any] = {"message": one_line(message)}
    if details:
        body["details"] = details
    return web.json_response(body, status=status)


@web.middleware
async def _refusals(request: web.Request, handler: Callable[[web.Request], Awaitable[web.StreamResponse]]
                    ) -> web.StreamResponse:
    """Every refusal as the standard's error body, logged in one line; aiohttp's own (404, 405) too."""
    store = request.app[_STORE]
    try:
        return await handler(request)
    except KmeRefusal as exc:
        if not exc.counted:  # the server's own: a request it could not read
            store.count_refusal(exc.status)
        log.warning(f"KME refused {request.get(_WHO, 'an unknown SAE')}: {request.method} {request.path}: "
                    f"{exc.status} {one_line(exc.message)}")
        return _error(exc.status, exc.message, exc.details)
    except web.HTTPException as exc:
        if exc.status < 400:
            raise
        store.count_refusal(exc.status)
        log.warning(f"KME refused {request.get(_WHO, 'an unknown SAE')}: {request.method} {request.path}: "
                    f"{exc.status} {exc.reason}")
        return _error(exc.status, f"{exc.reason}: {request.method} {request.path}")


def make_app(store: KeyStore, insecure: bool = False) -> web.Application:
    """The KME's aiohttp application over ``store``; ``insecure``: take the caller from the ``X-SAE-ID`` header
    when the connection has no client certificate (a server without TLS, tests only)."""
    app = web.Application(middlewares=[_refusals])
    app[_STORE], app[_CALLER] = store, insecure
    app.router.add_get(PREFIX + "/{sae}/status", _status)
    for path, handler in (("/{sae}/enc_keys", _enc_keys), ("/{sae}/dec_keys", _dec_keys)):
        app.router.add_get(PREFIX + path, handler)
        app.router.add_post(PREFIX + path, handler)
    return app


def server_context(certs: Path) -> ssl.SSLContext:
    """The server's TLS context: ``certs/kme.crt`` and ``kme.key``, client certificates required and verified
    against ``certs/ca.crt``; FileNotFoundError naming a missing file."""
    certs = Path(certs)
    for name in ("ca.crt", "kme.crt", "kme.key"):
        if not (certs / name).is_file():
            raise FileNotFoundError(2, f"no {name} in the KME's certificate folder {certs} (qsdc kme certs "
                                       "writes them)", str(certs / name))
    context = ssl.create_default_context(ssl.Purpose.CLIENT_AUTH, cafile=str(certs / "ca.crt"))
    context.load_cert_chain(str(certs / "kme.crt"), str(certs / "kme.key"))
    context.verify_mode = ssl.CERT_REQUIRED
    return context


class KmeServer:
    """The KME's HTTPS server on a thread of its own (with its own event loop).

    Parameters
    ----------
    store : KeyStore
        What it serves.
    host : str
        Address to listen on.
    port : int
        Port; 0: a free one (:attr:`port` says which, once started).
    certs : Path, optional
        Folder of ``ca.crt``, ``kme.crt``, ``kme.key`` (:func:`~.certs.write_certs`): mutual TLS.
    insecure : bool
        Plain HTTP, the caller named by the ``X-SAE-ID`` header: tests only. One of ``certs`` and ``insecure``
        must be given.
    """

    def __init__(self, store: KeyStore, host: str = "127.0.0.1", port: int = 0, certs: Path | None = None,
                 insecure: bool = False):
        if (certs is None) == (not insecure):
            raise ValueError("give the KME its certificate folder (certs), or insecure=True (tests only), not both")
        self.store, self.host, self.port, self.certs, self.insecure = store, host, port, certs, insecure
        self._context = server_context(certs) if certs is not None else None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._runner: web.AppRunner | None = None
        self._error: BaseException | None = None

    @property
    def url(self) -> str:
        """``https://host:port`` (``http://`` when insecure)."""
        scheme = "http" if self.insecure else "https"
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{scheme}://{host}:{self.port}"

    def start(self, timeout_s: float = 10.0) -> KmeServer:
        """Start serving; returns once the server listens (OSError when it cannot, e.g. the port is taken)."""
        if self._thread is not None:
            raise RuntimeError("the KME server is running already")
        ready = threading.Event()
        self._thread = threading.Thread(target=self._serve, args=(ready,), name="kme-server", daemon=True)
        self._thread.start()
        if not ready.wait(timeout_s):
            raise TimeoutError(f"the KME server did not start listening on {self.host}:{self.port} in {timeout_s} s")
        if self._error is not None:
            self._thread.join()
            self._thread = None
            raise self._error
        return self

    def _serve(self, ready: threading.Event) -> None:
        loop = self._loop = asyncio.new_event_loop()
        try:
            loop.run_until_complete(self._open())
        except BaseException as exc:  # handed to start(), which raises it
            self._error = exc
            loop.close()
            ready.set()
            return
        ready.set()
        try:
            loop.run_forever()
        finally:
            if self._runner is not None:
                loop.run_until_complete(self._runner.cleanup())
            loop.close()

    async def _open(self) -> None:
        runner = web.AppRunner(make_app(self.store, insecure=self.insecure), access_log=None,
                               handle_signals=False)
        await runner.setup()
        site = web.TCPSite(runner, self.host, self.port, ssl_context=self._context)
        try:
            await site.start()
        except BaseException:
            await runner.cleanup()
            raise
        self._runner = runner
        self.port = int(runner.addresses[0][1])

    def stop(self, timeout_s: float = 10.0) -> None:
        """Stop serving and wait for the thread to end."""
        if self._thread is None or self._loop is None:
            return
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join(timeout_s)
        self._thread = None

    def __enter__(self) -> KmeServer:
        return self.start() if self._thread is None else self

    def __exit__(self, *exc: object) -> None:
        self.stop()
