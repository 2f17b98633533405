"""The link profile file: units, a source for every value, clear errors; the profiles against their papers."""

import re

import pytest

from qsdc_ros.link.bench import bench
from qsdc_ros.link.keyrate import asymptotic_max_distance
from qsdc_ros.link.profiles import PROFILES_FILE, load_profile, load_profiles, parse_link_quantity
from qsdc_ros.scenario import ScenarioError
from qsdc_ros.schema.quantities import QuantityError

TEXT = PROFILES_FILE.read_text()


def test_every_profile_loads_with_its_units():
    profiles = load_profiles()
    assert list(profiles) == ["ideal", "gys", "ghz-ingaas", "snspd-ull"]
    assert profiles["ideal"].model.at(100.0).ideal
    gys = profiles["gys"].model
    assert (gys.attenuation_db_per_km, gys.receiver_efficiency, gys.dark_count, gys.misalignment, gys.clock_hz,
            gys.ec_efficiency) == (0.21, 0.045, 1.7e-6, 0.033, 2e6, 1.22)
    assert profiles["snspd-ull"].model.clock_hz == 2.5e9 and profiles["ghz-ingaas"].block_key_bits == 1e8


def test_every_value_has_a_source():
    values = [line for line in TEXT.splitlines()
              if re.match(r"^\s+[\w-]+: \S", line) and not line.lstrip().startswith("#")]
    assert len(values) > 60
    for line in values:
        assert re.search(r"#.*\[[^\]]+\]", line), f"no [source] on: {line.strip()}"


@pytest.mark.parametrize("old,new,key,words", [
    ("attenuation: 0.21 dB/km", "attenuation: 0.21 dB", "profiles.gys.attenuation", "wrong unit"),
    ("clock: 2 MHz", "clock: 2 parsec", "profiles.gys.clock", "unknown unit"),
    ("misalignment: 3.3 %", "misalignment: 130 %", "profiles.gys.misalignment", "probability"),
    ("      block_pulses: 1e10                 # N [ours: 1.4 h", "      # (", "profiles.gys.finite_key.block_pulses",
     "block size"),
    ("      decoy: 0.1                         # nu", "      decoy: 0.6                         # nu",
     "profiles.gys.intensities", "signal > decoy"),
])
def test_a_broken_file_names_the_key(tmp_path, old, new, key, words):
    assert old in TEXT
    path = tmp_path / "links.yaml"
    path.write_text(TEXT.replace(old, new, 1))
    with pytest.raises(ScenarioError) as info:
        load_profiles(path)
    assert info.value.key == key and words in str(info.value) and str(path) in str(info.value)


def test_link_quantities():
    assert parse_link_quantity("2.5 GHz", "frequency") == 2.5e9
    assert parse_link_quantity("500 m", "length") == 0.5
    assert parse_link_quantity("3.3 %", "fraction") == pytest.approx(0.033)
    with pytest.raises(QuantityError, match="dB/km"):
        parse_link_quantity(0.2, "attenuation")
    with pytest.raises(KeyError, match="gys"):
        load_profile("nowhere")


def test_ghz_ingaas_reproduces_its_papers_rate():
    # calibration check (the receiver efficiency was chosen for it): 13.72 Mb/s over 2 dB with 1e8-bit blocks [Y18]
    rate = load_profile("ghz-ingaas").finite_key(10.0, optimised=True)
    assert rate.per_second == pytest.approx(13.72e6, rel=0.02)
    assert rate.result.counts.key_bits == pytest.approx(1e8) and rate.block_time_s < 5.0


def test_snspd_reproduces_its_papers_rate_and_reach():
    # 6.5 bit/s at 405 km (calibrated: the dark counts), 421 km maximum [B18]; ours: 425 km finite, 429 asymptotic
    profile = load_profile("snspd-ull")
    assert profile.finite_key(405.0, optimised=True).per_second == pytest.approx(6.5, rel=0.05)
    assert profile.finite_key(420.0, optimised=True).result.length > 0
    assert profile.finite_key(432.0, optimised=True).result.length == 0
    assert asymptotic_max_distance(profile.model) == pytest.approx(421.0, rel=0.03)


def test_bench_reports_both_paths():
    b = bench(block_pulses=1e10, repeats=2, per_pulse_pulses=20_000)
    assert b.block_cpu_s > 0 and b.per_pulse_detections > 1000 and b.per_pulse_pulses_per_cpu_s > 0
    assert b.cost_s(links=40, clock_hz=1e9, seconds=30) == pytest.approx(120 * b.block_cpu_s)
