"""Test certificates of the KME's mutual TLS: a CA, the KME's server certificate, one client certificate per SAE.

Every key is EC P-256 (fast to make: 24 SAEs take a few tens of ms); a client certificate's subject common name
is its SAE ID, which the KME reads as the caller's identity. These are test certificates for a local or lab
network (a CA whose key sits beside them), not for production.
"""

from __future__ import annotations

import datetime
import ipaddress
import os
import re
from collections.abc import Iterable
from pathlib import Path

from cryptography import x509
from cryptography.exceptions import InvalidSignature
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

#: what an SAE ID may be (it names two files)
SAE_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")
#: the common name of the test CA and of the KME's certificate
CA_NAME, KME_NAME = "qsdc test CA", "qsdc KME"


def check_sae_id(sae: str) -> str:
    """``sae`` when it is a valid SAE ID (letters, digits, ``_.-``, 64 at most); ValueError saying so otherwise."""
    if not isinstance(sae, str) or not SAE_ID.fullmatch(sae):
        raise ValueError(f"SAE ID {sae!r}: expected letters, digits, '_', '.' or '-' (64 at most), e.g. der1")
    return sae


def _name(common_name: str) -> x509.Name:
    return x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, common_name)])


def _san(host: str) -> x509.GeneralName:
    """``host`` as a subject alternative name: an IP address, or a DNS name."""
    try:
        return x509.IPAddress(ipaddress.ip_address(host))
    except ValueError:
        return x509.DNSName(host)


def _write_key(path: Path, key: ec.EllipticCurvePrivateKey) -> None:
    """The private key as unencrypted PKCS#8 PEM, readable by its owner only (mode 0600)."""
    data = key.private_bytes(serialization.Encoding.PEM, serialization.PrivateFormat.PKCS8,
                             serialization.NoEncryption())
    path.unlink(missing_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)


def _certificate(subject: str, key: ec.EllipticCurvePrivateKey, issuer: str, issuer_key: ec.EllipticCurvePrivateKey,
                 days: int, extensions: list[tuple[x509.ExtensionType, bool]]) -> x509.Certificate:
    now = datetime.datetime.now(datetime.timezone.utc)
    builder = (x509.CertificateBuilder().subject_name(_name(subject)).issuer_name(_name(issuer))
               .public_key(key.public_key()).serial_number(x509.random_serial_number())
               .not_valid_before(now - datetime.timedelta(hours=1)).not_valid_after(now + datetime.timedelta(days=days))
               .add_extension(x509.SubjectKeyIdentifier.from_public_key(key.public_key()), critical=False))
    if issuer_key is not key:
        builder = builder.add_extension(
            x509.AuthorityKeyIdentifier.from_issuer_public_key(issuer_key.public_key()), critical=False)
    for extension, critical in extensions:
        builder = builder.add_extension(extension, critical=critical)
    return builder.sign(issuer_key, hashes.SHA256())


def _usage(signing: bool) -> x509.KeyUsage:
    """Key usage: an end entity's (digital signature, key agreement) or the CA's (certificate and CRL signing)."""
    return x509.KeyUsage(digital_signature=not signing, content_commitment=False, key_encipherment=False,
                         data_encipherment=False, key_agreement=not signing, key_cert_sign=signing, crl_sign=signing,
                         encipher_only=False, decipher_only=False)


def _write(folder: Path, stem: str, cert: x509.Certificate, key: ec.EllipticCurvePrivateKey) -> None:
    (folder / f"{stem}.crt").write_bytes(cert.public_bytes(serialization.Encoding.PEM))
    _write_key(folder / f"{stem}.key", key)


def write_certs(folder: Path, sae_ids: Iterable[str], hosts: Iterable[str] = ("127.0.0.1", "localhost"),
                days: int = 30) -> None:
    """Write a test CA (``ca.crt``, ``ca.key``), the KME's server certificate (``kme.crt``, ``kme.key``, valid for
    ``hosts``) and one client certificate per SAE (``<SAE_ID>.crt``, ``<SAE_ID>.key``, common name the SAE ID)
    into ``folder`` (made if missing), every one valid for ``days`` days; files there of the same names are
    replaced.

    Raises
    ------
    ValueError
        For an SAE ID that is not one (:func:`check_sae_id`), no host, or ``days`` < 1.
    """
    saes = [check_sae_id(s) for s in dict.fromkeys(sae_ids)]
    names = list(dict.fromkeys(str(h) for h in hosts))
    if not names:
        raise ValueError("the KME's certificate needs at least one host (an IP address or DNS name)")
    if days < 1:
        raise ValueError(f"days must be >= 1, got {days}")
    reserved = {"ca", "kme"} & set(saes)
    if reserved:
        raise ValueError(f"SAE ID {sorted(reserved)[0]!r} would overwrite the CA's or the KME's files")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    curve = ec.SECP256R1()
    ca_key = ec.generate_private_key(curve)
    ca = _certificate(CA_NAME, ca_key, CA_NAME, ca_key, days, [
        (x509.BasicConstraints(ca=True, path_length=0), True), (_usage(True), True)])
    _write(folder, "ca", ca, ca_key)
    kme_key = ec.generate_private_key(curve)
    _write(folder, "kme", _certificate(KME_NAME, kme_key, CA_NAME, ca_key, days, [
        (x509.BasicConstraints(ca=False, path_length=None), True), (_usage(False), True),
        (x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH]), False),
        (x509.SubjectAlternativeName([_san(h) for h in names]), False)]), kme_key)
    for sae in saes:
        key = ec.generate_private_key(curve)
        _write(folder, sae, _certificate(sae, key, CA_NAME, ca_key, days, [
            (x509.BasicConstraints(ca=False, path_length=None), True), (_usage(False), True),
            (x509.ExtendedKeyUsage([ExtendedKeyUsageOID.CLIENT_AUTH]), False)]), key)


def common_name(cert: Path) -> str:
    """The subject common name of the PEM certificate ``cert`` (an SAE's ID); ValueError when it has none."""
    subject = x509.load_pem_x509_certificate(Path(cert).read_bytes()).subject
    names = subject.get_attributes_for_oid(NameOID.COMMON_NAME)
    if not names:
        raise ValueError(f"{cert}: the certificate's subject has no common name")
    value = names[0].value
    return value if isinstance(value, str) else value.decode()


def certificate_problem(ca_cert: Path, cert: Path) -> str | None:
    """Why the CA ``ca_cert`` would refuse the certificate ``cert`` (not signed by it, not valid now), one line;
    None when it signs it and it is valid now, or when either file cannot be read (the TLS layer says why)."""
    try:
        ca = x509.load_pem_x509_certificate(Path(ca_cert).read_bytes())
        leaf = x509.load_pem_x509_certificate(Path(cert).read_bytes())
    except (OSError, ValueError):
        return None
    try:
        leaf.verify_directly_issued_by(ca)
    except (ValueError, TypeError, InvalidSignature):
        issuer = leaf.issuer.rfc4514_string() or "no issuer"
        return f"{cert} is not signed by the CA {ca_cert} (its issuer: {issuer})"
    now = datetime.datetime.now(datetime.timezone.utc)
    if now < leaf.not_valid_before_utc:
        return f"{cert} is not valid before {leaf.not_valid_before_utc:%Y-%m-%d %H:%M} UTC"
    if now > leaf.not_valid_after_utc:
        return f"{cert} expired on {leaf.not_valid_after_utc:%Y-%m-%d %H:%M} UTC"
    return None
