"""``qsdc kme certs`` and ``qsdc kme serve`` through the command line's main, in process."""

from __future__ import annotations

import pytest

from qsdc_ros.cli import main
from qsdc_ros.kme.config import KmeFile
from qsdc_ros.scenario import load_scenario


def test_certs_writes_the_certificates_of_every_der_and_a_kme_file(tmp_path, capsys):
    out = tmp_path / "kme"
    assert main(["kme", "certs", str(out), "--scenario", "ac-step-load", "--port", "9014"]) == 0
    printed = capsys.readouterr().out
    saes = [f"der{i}" for i in load_scenario("ac-step-load").der_ids]
    assert {p.name for p in out.glob("der*.crt")} == {f"{s}.crt" for s in saes}
    assert {p.name for p in out.glob("der*.key")} == {f"{s}.key" for s in saes}
    assert f"{len(saes)} SAE certificates" in printed and str(out / "kme.yaml") in printed
    kme = KmeFile.load(out / "kme.yaml", saes)
    assert kme.url_of(saes[0]) == "https://127.0.0.1:9014" and kme.ca_cert == out / "ca.crt"


def test_certs_for_named_saes_and_hosts(tmp_path, capsys):
    assert main(["kme", "certs", str(tmp_path), "--sae", "der1", "der5", "--host", "kme.lab", "10.1.2.3"]) == 0
    assert sorted(p.name for p in tmp_path.glob("der*.crt")) == ["der1.crt", "der5.crt"]
    assert KmeFile.load(tmp_path / "kme.yaml").url_of("der5") == "https://kme.lab:8014"
    assert "for kme.lab, 10.1.2.3" in capsys.readouterr().out


@pytest.mark.parametrize("argv, line", [
    (["kme", "certs", "{tmp}", "--scenario", "no-such-scenario"], "qsdc: error: no-such-scenario: file: unknown "
                                                                  "scenario; built-in scenarios are: "),
    (["kme", "certs", "{tmp}", "--sae", "der/1"], "qsdc kme: error: SAE ID 'der/1': expected letters, digits"),
    (["kme", "certs", "{tmp}", "--sae", "der1", "--scenario", "three-node"], "qsdc kme: error: give --scenario"),
    (["kme", "certs", "{tmp}", "--rate", "2"], "qsdc kme: error: --rate is an option of qsdc kme serve, not of "
                                                "qsdc kme certs"),
    (["kme", "certs", "{tmp}", "--port", "0"], "qsdc kme: error: --port: kme.yaml names the port"),
    (["kme", "serve", "three-node", "--certs", "{tmp}/none", "--port", "0"],
     "qsdc kme: error: --certs {tmp}/none: no ca.crt in the KME's certificate folder {tmp}/none"),
    (["kme", "serve", "three-node", "--sae", "der1"], "qsdc kme: error: --sae is an option of qsdc kme certs"),
    (["kme", "serve", "three-node", "--set", "key_pool_bits=lots"], "qsdc: error: --set: key 'key_pool_bits': "),
    (["kme", "mint", "x"], "qsdc kme: error: argument action: invalid choice: 'mint'"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, line):
    assert main([a.format(tmp=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith(line.format(tmp=tmp_path)) and err.count("\n") == 1, err


def test_serve_listens_and_stops_with_its_counts(tmp_path, capsys):
    assert main(["kme", "certs", str(tmp_path)]) == 0
    capsys.readouterr()
    assert main(["kme", "serve", "three-node", "--certs", str(tmp_path), "--port", "0", "--duration", "0.2",
                 "--rate", "5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("KME serving 6 links of three-node at https://127.0.0.1:")
    assert "5 x wall-clock" in lines[0]
    assert lines[-1].startswith("KME stopped at t = ") and "0 enc_keys (0 keys)" in lines[-1] and len(lines) == 2


def test_a_run_whose_der_certificate_the_kme_refuses_is_one_line_exit_2_before_it_starts(tmp_path, capsys):
    from qsdc_ros.kme.certs import write_certs
    from qsdc_ros.kme.config import write_kme_file
    from qsdc_ros.kme.server import KmeServer
    from qsdc_ros.kme.store import KeyStore, scenario_sources

    saes = ["der1", "der2", "der3"]
    write_certs(tmp_path / "kme", saes)
    write_certs(tmp_path / "other", saes)  # another CA: the KME refuses these in the TLS handshake
    scenario = load_scenario("three-node", {"key_mode": "otp"})
    with KmeServer(KeyStore(scenario_sources(scenario)), certs=tmp_path / "kme") as server:
        good = write_kme_file(tmp_path / "good.yaml", server.url, tmp_path / "kme" / "ca.crt", tmp_path / "kme")
        bad = write_kme_file(tmp_path / "bad.yaml", server.url, tmp_path / "kme" / "ca.crt", tmp_path / "other")
        args = ["run", "three-node", "--engine", "ros", "--controller", "qsdc-keyed", "--set", "key_mode=otp",
                "--set", "key_source=etsi014", "--out", str(tmp_path / "run"), "--set"]
        assert main([*args, f"kme={bad}"]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"qsdc: error: der1: the KME at {server.url} refused its certificate") and \
            err.count("\n") == 1, err
        assert not (tmp_path / "run").exists()  # refused before anything started
        # the same check passes with the certificates the KME's CA signed: then the launch would follow
        from qsdc_ros.cli.plans import check_kme_certificates
        from qsdc_ros.plan import build_plan

        check_kme_certificates(build_plan("three-node", "qsdc-keyed", {"key_mode": "otp", "key_source": "etsi014",
                                                                        "kme": str(good)}))


@pytest.mark.parametrize("settings, line", [
    (["key_source=etsi014"], "qsdc: error: key_source: etsi014 fills the one-time-pad pools of qsdc-keyed"),
    (["key_mode=otp", "key_source=etsi014", "kme_key_bits=12"],
     "qsdc: error: --set: key 'kme_key_bits': ETSI GS QKD 014 keys are whole bytes: 12 is not a multiple of 8"),
    (["key_mode=otp", "key_source=etsi014", "key_relay=on"], "qsdc: error: --set: key 'key_relay': key_relay=on"),
    (["key_mode=otp", "key_source=etsi014", "kme={tmp}/none.yaml"],
     "qsdc: error: {tmp}/none.yaml: file: cannot read the KME file: no such file"),
])
def test_a_plan_key_source_etsi014_cannot_run_is_one_line_exit_2(tmp_path, capsys, settings, line):
    controller = [] if settings == ["key_source=etsi014"] else ["--controller", "qsdc-keyed"]
    sets = [arg for s in settings for arg in ("--set", s.replace("{tmp}", str(tmp_path)))]
    assert main(["plan", "three-node", *controller, *sets]) == 2
    err = capsys.readouterr().err
    assert err.startswith(line.replace("{tmp}", str(tmp_path))) and err.count("\n") == 1, err


def test_the_in_process_engine_refuses_key_source_etsi014(capsys):
    assert main(["run", "three-node", "--controller", "qsdc-keyed", "--set", "key_mode=otp", "--set",
                 "key_source=etsi014", "-q"]) == 2
    assert "a ROS run has (--engine ros)" in capsys.readouterr().err
