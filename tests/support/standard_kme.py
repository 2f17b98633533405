"""A key manager for the tests, written from the text of ETSI GS QKD 014 V1.1.1 alone (no code of the project's own
KME): the three calls of section 5 over HTTPS with mutual TLS, random keys, and counts of what it was asked.

It stands for a vendor's KME: the DER nodes must take their keys from it as from the project's. It can be stopped
and started again on the same port (an outage).
"""

from __future__ import annotations

import asyncio
import base64
import random
import ssl
import threading
import uuid
from collections import Counter
from pathlib import Path

from aiohttp import web


class StandardKme:
    """An ETSI GS QKD 014 KME on 127.0.0.1 with keys of ``key_size`` bits drawn from ``seed``.

    Parameters
    ----------
    certs : Path
        A folder with ``ca.crt`` (it signs the SAEs' certificates) and ``kme.crt``/``kme.key``.
    faults : dict of str to int
        What it does wrong once, on link der1>der2, at the n-th call from 1: ``repeat_id`` (enc_keys gives a
        key_ID it gave before), ``short_key`` (enc_keys gives keys 8 bits shorter than asked), ``short_dec``
        (dec_keys gives the keys 8 bits shorter).
    """

    def __init__(self, certs: Path, key_size: int = 256, seed: int = 1, faults: dict[str, int] | None = None):
        self.certs, self.key_size = Path(certs), key_size
        self.faults = dict(faults or {})
        self.faults_done: Counter[str] = Counter()
        self.rng = random.Random(seed)
        self.issued: dict[tuple[str, str], dict[str, bytes]] = {}  # (master, slave) -> key_ID -> key
        self.calls: Counter[tuple[str, str, str]] = Counter()  # (call, master, slave)
        self.bits_served: Counter[tuple[str, str]] = Counter()  # (master, slave) -> bits given to the master
        self.port = 0
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()
        self.runner: web.AppRunner | None = None
        self.lock = threading.Lock()

    @property
    def url(self) -> str:
        return f"https://127.0.0.1:{self.port}"

    # --- the calls (section 5.2-5.4) ----------------------------------------------------------
    @staticmethod
    def caller(request: web.Request) -> str:
        cert = request.transport.get_extra_info("peercert") if request.transport else None
        for rdn in (cert or {}).get("subject", ()):
            for key, value in rdn:
                if key == "commonName":
                    return value
        raise web.HTTPUnauthorized(text='{"message": "no client certificate"}', content_type="application/json")

    async def status(self, request: web.Request) -> web.Response:
        master, slave = self.caller(request), request.match_info["sae"]
        self.calls["status", master, slave] += 1
        return web.json_response({"source_KME_ID": "test-kme", "target_KME_ID": "test-kme", "master_SAE_ID": master,
                                  "slave_SAE_ID": slave, "key_size": self.key_size, "stored_key_count": 100000,
                                  "max_key_count": 100000, "max_key_per_request": 1000, "max_key_size": 1024,
                                  "min_key_size": 64, "max_SAE_ID_count": 0})

    async def enc_keys(self, request: web.Request) -> web.Response:
        master, slave = self.caller(request), request.match_info["sae"]
        body = await request.json() if request.method == "POST" else dict(request.query)
        number, size = int(body.get("number", 1)), int(body.get("size", self.key_size))
        if size % 8 or not 64 <= size <= 1024 or not 1 <= number <= 1000:
            return web.json_response({"message": "size or number out of range"}, status=400)
        with self.lock:
            self.calls["enc_keys", master, slave] += 1
            fault = self._fault("enc_keys", master, slave)
            keys = self.issued.setdefault((master, slave), {})
            out = []
            for _ in range(number):
                key_id = str(uuid.UUID(int=self.rng.getrandbits(128), version=4))
                if fault == "repeat_id" and not out:
                    key_id = self.first_id
                bits = size - 8 if fault == "short_key" else size
                keys[key_id] = self.rng.getrandbits(bits).to_bytes(bits // 8, "little")
                out.append({"key_ID": key_id, "key": base64.b64encode(keys[key_id]).decode()})
            self.first_id = getattr(self, "first_id", out[0]["key_ID"])
            self.bits_served[master, slave] += number * size
        return web.json_response({"keys": out})

    def _fault(self, call: str, master: str, slave: str) -> str | None:
        """The fault to do at this call (link der1>der2 only), once each."""
        if (master, slave) != ("der1", "der2"):
            return None
        for fault, n in self.faults.items():
            if fault.startswith("short_dec") != (call == "dec_keys") or self.faults_done[fault]:
                continue
            if self.calls[call, master, slave] == n:
                self.faults_done[fault] += 1
                return fault
        return None

    async def dec_keys(self, request: web.Request) -> web.Response:
        slave, master = self.caller(request), request.match_info["sae"]
        if request.method == "POST":
            ids = [item["key_ID"] for item in (await request.json())["key_IDs"]]
        else:
            ids = [request.query["key_ID"]]
        with self.lock:
            keys = self.issued.get((master, slave), {})
            if any(k not in keys for k in ids):
                return web.json_response({"message": "unknown key_ID"}, status=400)
            self.calls["dec_keys", master, slave] += 1
            short = self._fault("dec_keys", master, slave) == "short_dec"
            out = [{"key_ID": k, "key": base64.b64encode(keys.pop(k)[:-1] if short else keys.pop(k)).decode()}
                   for k in ids]
        return web.json_response({"keys": out})

    # --- up and down --------------------------------------------------------------------------
    def _context(self) -> ssl.SSLContext:
        context = ssl.create_default_context(ssl.Purpose.CLIENT_AUTH, cafile=str(self.certs / "ca.crt"))
        context.load_cert_chain(self.certs / "kme.crt", self.certs / "kme.key")
        context.verify_mode = ssl.CERT_REQUIRED
        return context

    async def _open(self) -> None:
        app = web.Application()
        app.add_routes([web.get("/api/v1/keys/{sae}/status", self.status),
                        web.route("*", "/api/v1/keys/{sae}/enc_keys", self.enc_keys),
                        web.route("*", "/api/v1/keys/{sae}/dec_keys", self.dec_keys)])
        self.runner = web.AppRunner(app, shutdown_timeout=0.5)
        await self.runner.setup()
        site = web.TCPSite(self.runner, "127.0.0.1", self.port, ssl_context=self._context(), reuse_address=True)
        await site.start()
        self.port = self.runner.addresses[0][1]

    async def _close(self) -> None:
        if self.runner is not None:
            await self.runner.cleanup()
            self.runner = None

    def start(self) -> StandardKme:
        asyncio.run_coroutine_threadsafe(self._open(), self.loop).result(timeout=10)
        return self

    def stop(self) -> None:
        asyncio.run_coroutine_threadsafe(self._close(), self.loop).result(timeout=10)

    def close(self) -> None:
        self.stop()
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(timeout=5)

    def calls_of(self, call: str) -> dict[tuple[str, str], int]:
        """(master, slave) -> the number of ``call`` calls for that link."""
        return {(m, s): n for (c, m, s), n in self.calls.items() if c == call}
