"""The ETSI GS QKD 014 V1.1.1 key manager (KME) of the project, its SAE client and test certificates. No ROS.

The KME serves the key bits of every directed link of a scenario over the standard's REST API (HTTPS, mutual
TLS): for link i>j the master SAE ``der<i>`` (the sender) asks for keys, the slave SAE ``der<j>`` for the same
keys by their IDs; the bits are those of the project's own pool of that link, in the same order.

- :mod:`.store`: :class:`KeyStore`, the links' :class:`KeySource` (:func:`scenario_sources` over the
  :class:`~qsdc_ros.otp.pool.KeyPool` of every link), the keys held for the slaves, the counts;
  :class:`KmeRefusal`, a refusal with the standard's status code;
- :mod:`.server`: :func:`make_app`, the REST API in aiohttp, and :class:`KmeServer`, which runs it on a
  thread of its own;
- :mod:`.client`: :class:`SaeClient`, one SAE's calls, :class:`KmeError`, and :func:`check_certificate`, the
  pre-flight check of an SAE's certificate;
- :mod:`.certs`: :func:`write_certs`, a test CA, the KME's server certificate and the SAEs' client
  certificates;
- :mod:`.config`: :class:`KmeFile`, the KME file (``--set kme=FILE``), and :func:`write_kme_file`.

Import from the modules: the package imports none of them, since the server and the client load aiohttp
(about 0.3 s) and the certificates cryptography, which a run plan that reads a KME file should not pay.
"""
