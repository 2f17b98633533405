"""The KME file (--set kme=FILE) and the test certificates (qsdc_ros/kme/config.py, certs.py)."""

from __future__ import annotations

import stat
import time

import pytest
from cryptography import x509
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

from qsdc_ros.kme.certs import certificate_problem, write_certs
from qsdc_ros.kme.config import KmeFile, write_kme_file
from qsdc_ros.schema.errors import ScenarioError


def _cert(path):
    return x509.load_pem_x509_certificate(path.read_bytes())


def test_write_certs_makes_a_ca_the_kmes_certificate_and_one_client_certificate_per_sae(tmp_path):
    saes = [f"der{i}" for i in range(1, 25)]
    began = time.perf_counter()
    write_certs(tmp_path, saes, hosts=("127.0.0.1", "kme.lab"))
    assert time.perf_counter() - began < 1.0
    names = {p.name for p in tmp_path.iterdir()}
    assert names == {"ca.crt", "ca.key", "kme.crt", "kme.key"} | {f"{s}.{e}" for s in saes for e in ("crt", "key")}
    for key in tmp_path.glob("*.key"):
        assert stat.S_IMODE(key.stat().st_mode) == 0o600, key
    ca, kme, der7 = _cert(tmp_path / "ca.crt"), _cert(tmp_path / "kme.crt"), _cert(tmp_path / "der7.crt")
    assert ca.extensions.get_extension_for_class(x509.BasicConstraints).value.ca
    for cert in (kme, der7):
        cert.verify_directly_issued_by(ca)
        assert isinstance(cert.public_key(), ec.EllipticCurvePublicKey) and cert.public_key().curve.name == "secp256r1"
    sans = kme.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    assert [str(ip) for ip in sans.get_values_for_type(x509.IPAddress)] == ["127.0.0.1"]
    assert sans.get_values_for_type(x509.DNSName) == ["kme.lab"]
    assert der7.subject.get_attributes_for_oid(NameOID.COMMON_NAME)[0].value == "der7"
    usage = der7.extensions.get_extension_for_class(x509.ExtendedKeyUsage).value
    assert list(usage) == [ExtendedKeyUsageOID.CLIENT_AUTH]
    assert certificate_problem(tmp_path / "ca.crt", tmp_path / "der7.crt") is None


def test_write_certs_refuses_an_sae_id_that_is_no_file_name(tmp_path):
    for bad, words in (("der/1", "expected letters, digits"), ("", "expected letters"), ("kme", "would overwrite")):
        with pytest.raises(ValueError, match=words):
            write_certs(tmp_path, [bad])


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("kmefile")
    write_certs(root / "certs", ["der1", "der2"])
    return root


def test_a_written_kme_file_loads_with_its_paths_relative_to_it(folder):
    path = write_kme_file(folder / "kme.yaml", "https://127.0.0.1:8014", folder / "certs" / "ca.crt",
                          folder / "certs")
    assert "ca_cert: certs/ca.crt" in path.read_text()
    kme = KmeFile.load(path, ["der1", "der2"])
    assert kme.url_of("der2") == "https://127.0.0.1:8014"
    assert kme.ca_cert == folder / "certs" / "ca.crt"
    assert kme.cert_of("der1") == (folder / "certs" / "der1.crt", folder / "certs" / "der1.key")


def test_one_url_per_sae(folder):
    path = folder / "per-sae.yaml"
    path.write_text("kme_urls:\n  der1: https://10.0.0.1:8014\n  der2: https://kme-b.lab:9000/\n"
                    "ca_cert: certs/ca.crt\nsae_certs: certs\n")
    kme = KmeFile.load(path)
    assert (kme.url_of("der1"), kme.url_of("der2")) == ("https://10.0.0.1:8014", "https://kme-b.lab:9000")
    with pytest.raises(ScenarioError) as missing:
        kme.url_of("der3")
    assert str(missing.value) == f"{path}: key 'kme_urls': no URL for der3; the file names der1, der2"


GOOD = {"kme_url": "https://127.0.0.1:8014", "ca_cert": "certs/ca.crt", "sae_certs": "certs"}


def _yaml(items: dict) -> str:
    return "".join(f"{k}: {v}\n" for k, v in items.items())


@pytest.mark.parametrize("text, line", [
    (None, "{path}: file: cannot read the KME file: no such file"),
    ("kme_url: [unclosed\n", "{path}: file: not valid YAML: "),
    (_yaml({**GOOD, "colour": "red"}), "{path}: key 'colour': unknown key; expected one of ca_cert, kme_url, "
                                       "kme_urls, sae_certs"),
    (_yaml({k: v for k, v in GOOD.items() if k != "kme_url"}), "{path}: key 'kme_url': missing key: the KME's "
                                                               "https://host:port (or kme_urls: one per SAE)"),
    (_yaml({k: v for k, v in GOOD.items() if k != "ca_cert"}), "{path}: key 'ca_cert': missing key"),
    (_yaml({**GOOD, "kme_url": "http://127.0.0.1:8014"}), "{path}: key 'kme_url': expected a URL https://host:port "
                                                          "(the KME serves HTTPS only), got 'http://127.0.0.1:8014'"),
    (_yaml({**GOOD, "kme_url": "https://127.0.0.1"}), "{path}: key 'kme_url': expected a URL https://host:port"),
    (_yaml({**GOOD, "kme_url": "https://127.0.0.1:8014/api"}), "{path}: key 'kme_url': expected a URL"),
    (_yaml({**GOOD, "kme_url": "https://127.0.0.1:99999"}), "{path}: key 'kme_url': expected a URL"),
    (_yaml({**GOOD, "kme_urls": "{der1: https://a:1}"}), "{path}: key 'kme_urls': give kme_url (one KME for every "
                                                          "SAE) or kme_urls (one per SAE), not both"),
    (_yaml({**GOOD, "ca_cert": "certs/nope.crt"}), "{path}: key 'ca_cert': no such file {dir}/certs/nope.crt"),
    (_yaml({**GOOD, "sae_certs": "elsewhere"}), "{path}: key 'sae_certs': no such folder {dir}/elsewhere"),
    (_yaml({**GOOD, "sae_certs": "."}), "{path}: key 'sae_certs': der1: no such file {dir}/der1.crt (qsdc kme certs "
                                        "writes an SAE's certificate and key)"),
])
def test_a_broken_kme_file_is_one_line_naming_the_file_and_the_key(folder, tmp_path, text, line):
    path = tmp_path / "kme.yaml"
    if text is not None:
        (tmp_path / "certs").symlink_to(folder / "certs")
        path.write_text(text)
    with pytest.raises(ScenarioError) as refused:
        KmeFile.load(path, ["der1"])
    message = str(refused.value)
    assert "\n" not in message
    assert message.startswith(line.format(path=path, dir=tmp_path)), message


def test_a_missing_sae_key_names_the_sae_and_the_file(folder, tmp_path):
    certs = tmp_path / "certs"
    certs.mkdir()
    (certs / "ca.crt").write_bytes((folder / "certs" / "ca.crt").read_bytes())
    (certs / "der2.crt").write_bytes((folder / "certs" / "der2.crt").read_bytes())
    path = write_kme_file(tmp_path / "kme.yaml", "https://[::1]:8014", certs / "ca.crt", certs)
    with pytest.raises(ScenarioError) as refused:
        KmeFile.load(path, ["der2"])
    assert str(refused.value) == (f"{path}: key 'sae_certs': der2: no such file {certs}/der2.key (qsdc kme certs "
                                  "writes an SAE's certificate and key)")
