"""The KME over real HTTPS with mutual TLS on 127.0.0.1: the REST API of ETSI GS QKD 014 through the SAE client and
raw requests, its refusals and their codes, and the TLS refusal of a certificate of another CA
(qsdc_ros/kme/server.py, client.py)."""

from __future__ import annotations

import asyncio
import base64
import json
import logging
import ssl

import aiohttp
import pytest

from qsdc_ros.kme.certs import write_certs
from qsdc_ros.kme.client import KmeError, SaeClient, check_certificate
from qsdc_ros.kme.server import KmeServer
from qsdc_ros.kme.store import KeyStore, scenario_sources
from qsdc_ros.otp.pool import KeyPool, pool_rng
from qsdc_ros.otp.supply import scenario_refills
from qsdc_ros.scenario import load_scenario

POOL_BITS = 1024
SCENARIO = {"key_mode": "otp", "key_pool_bits": str(POOL_BITS)}
#: der9 has a certificate of the CA but no link in three-node
SAES = ("der1", "der2", "der3", "der9")


@pytest.fixture(scope="module")
def certs(tmp_path_factory):
    root = tmp_path_factory.mktemp("kme")
    write_certs(root / "ok", SAES)
    write_certs(root / "foreign", ["der1"])  # another CA: its der1 is not the KME's der1
    return root


@pytest.fixture
def kme(certs):
    """A KME serving three-node's links (1024 pre-shared bits each) over mutual TLS on a free port."""
    scenario = load_scenario("three-node", SCENARIO)
    store = KeyStore(scenario_sources(scenario), seed=scenario.settings.seed)
    with KmeServer(store, certs=certs / "ok") as server:
        server.scenario = scenario
        yield server


def client(kme, certs, sae, folder="ok", **kw):
    return SaeClient(kme.url, certs / "ok" / "ca.crt", certs / folder / f"{sae}.crt", certs / folder / f"{sae}.key",
                     timeout_s=5.0, **kw)


def run(coro):
    return asyncio.run(asyncio.wait_for(coro, 20))


async def raw(kme, certs, sae, method, path, body=None, params=None):
    """(status, JSON body, content type) of one request as ``sae``, ``body`` sent as written."""
    context = ssl.create_default_context(cafile=str(certs / "ok" / "ca.crt"))
    context.load_cert_chain(str(certs / "ok" / f"{sae}.crt"), str(certs / "ok" / f"{sae}.key"))
    async with aiohttp.ClientSession(timeout=aiohttp.ClientTimeout(total=5)) as session, \
            session.request(method, f"{kme.url}/api/v1/keys/{path}", data=body, params=params, ssl=context,
                            headers={"Content-Type": "application/json"}) as response:
        return response.status, json.loads(await response.read()), response.content_type


def test_status_describes_the_link_of_the_calling_master(kme, certs):
    async def go():
        async with client(kme, certs, "der1") as c:
            return await c.status("der3")

    status = run(go())
    store = kme.store
    assert status == {"source_KME_ID": store.kme_id, "target_KME_ID": store.kme_id, "master_SAE_ID": "der1",
                      "slave_SAE_ID": "der3", "key_size": 256, "stored_key_count": POOL_BITS // 256,
                      "max_key_count": store.max_key_count, "max_key_per_request": store.max_key_per_request,
                      "max_key_size": store.max_key_size, "min_key_size": store.min_key_size, "max_SAE_ID_count": 0}


def test_the_slave_gets_the_masters_keys_and_they_are_the_links_pool_bits(kme, certs):
    async def go():
        async with client(kme, certs, "der1") as master, client(kme, certs, "der2") as slave:
            keys = await master.enc_keys("der2", 3, 256)
            return keys, await slave.dec_keys("der1", [keys[2][0], keys[0][0]]), await master.status("der2")

    keys, delivered, status = run(go())
    assert delivered == [keys[2], keys[0]]
    s = kme.scenario.settings
    pool = KeyPool(1, 2, s.seed, s.key_pool_bits, scenario_refills(s, 1, 2, kme.scenario.link_lengths))
    assert b"".join(k for _, k in keys) == pool.take(768, 0, "reference").to_bytes(96, "little")
    assert status["stored_key_count"] == (POOL_BITS - 768) // 256
    assert kme.store.held("der1", "der2") == 1


def test_the_get_forms_of_enc_keys_and_dec_keys(kme, certs):
    async def go():
        enc = await raw(kme, certs, "der3", "GET", "der2/enc_keys", params={"number": "2", "size": "64"})
        kid = enc[1]["keys"][1]["key_ID"]
        return enc, await raw(kme, certs, "der2", "GET", "der3/dec_keys", params={"key_ID": kid})

    (status, body, kind), (dec_status, dec, dec_kind) = run(go())
    assert (status, dec_status, kind, dec_kind) == (200, 200, "application/json", "application/json")
    seed = kme.scenario.settings.seed
    assert [base64.b64decode(k["key"]) for k in body["keys"]] == [pool_rng(seed, 3, 2, 0).bytes(16)[:8],
                                                                   pool_rng(seed, 3, 2, 0).bytes(16)[8:]]
    assert dec == {"keys": [body["keys"][1]]}


@pytest.mark.parametrize("sae, method, path, body, params, words", [
    ("der1", "POST", "der2/enc_keys", '{"number": 1, "size": 12}', None, "multiple of 8"),
    ("der1", "GET", "der2/enc_keys", None, {"size": "100"}, "multiple of 8"),
    ("der1", "POST", "der2/enc_keys", '{"number": 2000}', None, "max_key_per_request"),
    ("der1", "POST", "der2/enc_keys", '{"number": 1,', None, "not JSON"),
    ("der1", "POST", "der2/enc_keys", '[1, 2]', None, "must be a JSON object"),
    ("der1", "POST", "der2/enc_keys", '{"count": 1}', None, "unknown field 'count'"),
    ("der1", "GET", "der2/enc_keys", None, {"number": "two"}, "whole number"),
    ("der1", "GET", "der2/enc_keys", None, {"colour": "1"}, "unknown parameter 'colour'"),
    ("der1", "POST", "der2/enc_keys", '{"additional_slave_SAE_IDs": ["der3"]}', None, "not supported"),
    ("der1", "POST", "der2/enc_keys", '{"extension_mandatory": [{"route": 1}]}', None, "unknown mandatory extension"),
    ("der2", "POST", "der1/dec_keys", '{"key_IDs": [{"key_ID": "1b4e28ba-2fa1-41d2-883f-0016d3cca427"}]}', None,
     "unknown or already delivered"),
    ("der2", "POST", "der1/dec_keys", '{"key_IDs": []}', None, "at least one"),
    ("der2", "GET", "der1/dec_keys", None, None, "key_ID missing"),
])
def test_a_request_the_kme_cannot_serve_as_written_is_400_with_a_json_message(kme, certs, caplog, sae, method, path,
                                                                              body, params, words):
    with caplog.at_level(logging.WARNING, "qsdc_ros.kme.server"):
        status, answer, kind = run(raw(kme, certs, sae, method, path, body, params))
    assert (status, kind) == (400, "application/json") and words in answer["message"], answer
    lines = [r.getMessage() for r in caplog.records if r.name == "qsdc_ros.kme.server"]
    assert len(lines) == 1 and sae in lines[0] and words in lines[0] and "\n" not in lines[0]
    assert caplog.records[-1].levelno == logging.WARNING and caplog.records[-1].exc_info is None
    assert kme.store.refused == {400: 1}


def test_a_key_id_is_delivered_once(kme, certs):
    async def go():
        async with client(kme, certs, "der2") as master, client(kme, certs, "der3") as slave:
            (kid, key), = await master.enc_keys("der3", 1, 256)
            assert await slave.dec_keys("der2", [kid]) == [(kid, key)]
            with pytest.raises(KmeError) as again:
                await slave.dec_keys("der2", [kid])
            return kid, again.value

    kid, error = run(go())
    assert error.status == 400 and f"unknown or already delivered key_ID {kid}" in error.message


def test_an_sae_that_is_no_party_of_the_link_is_401(kme, certs):
    async def go():
        async with client(kme, certs, "der1") as master, client(kme, certs, "der9") as stranger, \
                client(kme, certs, "der3") as third:
            (kid, _), = await master.enc_keys("der2", 1, 256)
            errors = []
            for call in (stranger.enc_keys("der1", 1, 256), stranger.status("der2"), third.dec_keys("der1", [kid])):
                with pytest.raises(KmeError) as refused:
                    await call
                errors.append(refused.value)
            return errors

    errors = run(go())
    assert [e.status for e in errors] == [401, 401, 401]
    assert "der9 has no link with der1" in errors[0].message
    assert "issued on link der1>der2" in errors[2].message
    assert kme.store.held("der1", "der2") == 1  # der3's request delivered nothing


def test_more_than_the_link_holds_is_503_saying_how_many_bits(kme, certs):
    async def go():
        async with client(kme, certs, "der3") as master:
            with pytest.raises(KmeError) as refused:
                await master.enc_keys("der1", POOL_BITS // 256 + 1, 256)
            return refused.value, await master.enc_keys("der1", POOL_BITS // 256, 256)

    error, keys = run(go())
    asked = (POOL_BITS // 256 + 1) * 256
    assert error.status == 503 and f"ask {asked} bits, the link holds {POOL_BITS} now" in error.message
    assert b"".join(k for _, k in keys) == pool_rng(kme.scenario.settings.seed, 3, 1, 0).bytes(POOL_BITS // 8)


def test_a_certificate_of_another_ca_fails_the_tls_handshake(kme, certs):
    async def go():
        async with client(kme, certs, "der1", folder="foreign") as c:
            with pytest.raises(KmeError) as refused:
                await c.status("der2")
            return refused.value

    error = run(go())
    assert error.status is None and kme.url in error.message and "refused its certificate" in error.message
    assert "\n" not in error.message and "not signed by the CA" in error.message
    reason = check_certificate(kme.url, certs / "ok" / "ca.crt", certs / "foreign" / "der1.crt",
                               certs / "foreign" / "der1.key", "der2", timeout_s=5.0)
    assert reason is not None and reason.startswith(f"der1: the KME at {kme.url} refused its certificate: ")
    assert check_certificate(kme.url, certs / "ok" / "ca.crt", certs / "ok" / "der1.crt", certs / "ok" / "der1.key",
                             "der2", timeout_s=5.0) is None
    assert kme.store.counts[("status", "der1", "der2")] == 1  # the check's, not the foreign one's


def test_a_kme_whose_certificate_the_ca_does_not_sign_and_one_that_is_gone(kme, certs):
    foreign_ca = certs / "foreign" / "ca.crt"
    reason = check_certificate(kme.url, foreign_ca, certs / "ok" / "der1.crt", certs / "ok" / "der1.key", "der2")
    assert reason == (f"der1: the KME at {kme.url} presented a certificate {foreign_ca} does not accept: "
                      "self-signed certificate in certificate chain")
    url = kme.url
    kme.stop()
    reason = check_certificate(url, certs / "ok" / "ca.crt", certs / "ok" / "der1.crt", certs / "ok" / "der1.key",
                               "der2", timeout_s=2.0)
    assert reason == f"der1: the KME at {url} is unreachable: connection refused"


def test_without_tls_the_caller_is_the_x_sae_id_header(certs):
    store = KeyStore({("der1", "der2"): scenario_sources(load_scenario("three-node", SCENARIO))["der1", "der2"]})
    with KmeServer(store, insecure=True) as server:
        assert server.url.startswith("http://127.0.0.1:")

        async def go():
            async with SaeClient(server.url, None, None, None, sae_id="der1", insecure=True) as master, \
                    SaeClient(server.url, None, None, None, sae_id="der2", insecure=True) as slave:
                keys = await master.enc_keys("der2", 2, 64)
                return keys, await slave.dec_keys("der1", [k for k, _ in keys])

        keys, delivered = run(go())
    assert keys == delivered and len(keys) == 2


def test_a_path_or_method_the_api_has_not_is_a_json_error_too(kme, certs):
    async def go():
        return (await raw(kme, certs, "der1", "GET", "der2/keys"),
                await raw(kme, certs, "der1", "DELETE", "der2/enc_keys"))

    (missing, body, kind), (method, body2, kind2) = run(go())
    assert (missing, kind, method, kind2) == (404, "application/json", 405, "application/json")
    assert body["message"].startswith("Not Found: GET /api/v1/keys/der2/keys")
    assert body2["message"].startswith("Method Not Allowed: DELETE")
    assert kme.store.refused == {404: 1, 405: 1}
