"""The settings copy_attempts (a whole number or auto) and copy_miss_target: what they take, and the one-line errors."""

import pytest

from qsdc_ros.scenario.loader import SCENARIO_DIR, load_scenario
from qsdc_ros.schema.settings import AUTO, RunSettings


def test_copy_attempts_takes_a_whole_number_or_auto_and_says_so():
    s = RunSettings.setting("copy_attempts")
    assert s.parse("auto", True) == AUTO and s.parse(" auto ", True) == AUTO and s.parse("12", True) == 12
    assert s.parse(AUTO, False) == AUTO and s.parse(7, False) == 7
    assert s.takes() == "a whole number 1 to 10^9 or auto"
    assert RunSettings.setting("copy_miss_target").takes() == "a probability in (0, 1)"
    assert RunSettings.default("copy_attempts") == 1 and RunSettings.default("copy_miss_target") == 1e-6
    # other whole numbers do not take the word
    with pytest.raises(ValueError, match="expected a whole number, got 'auto'"):
        RunSettings.setting("shots").parse("auto", True)


@pytest.mark.parametrize("key, value, problem", [
    ("copy_attempts", "0", "must be >= 1 or auto, got 0"),
    ("copy_attempts", "-1", "must be >= 1 or auto, got -1"),
    ("copy_attempts", "abc", "expected a whole number or auto, got 'abc'"),
    ("copy_attempts", "1.5", "expected a whole number or auto, got '1.5'"),
    ("copy_attempts", "2000000000", "must be <= 1000000000 or auto, got 2000000000"),
    ("copy_miss_target", "0", "must lie in (0, 1), got '0'"),
    ("copy_miss_target", "1", "must lie in (0, 1), got '1'"),
])
def test_a_bad_value_is_one_line_exit_2_naming_what_it_takes(key, value, problem, capsys):
    from qsdc_ros.cli import main

    assert main(["run", "three-node", "--set", f"{key}={value}"]) == 2
    assert capsys.readouterr().err == f"qsdc: error: --set: key '{key}': {problem}\n"


def test_a_scenario_file_takes_auto_and_a_target_without_auto_is_noted(tmp_path):
    text = (SCENARIO_DIR / "three-node.yaml").read_text()
    path = tmp_path / "auto.yaml"
    path.write_text(text.replace("settings:\n", "settings:\n  copy_attempts: auto\n  link: gys\n", 1))
    assert load_scenario(str(path)).settings.copy_attempts == AUTO
    with pytest.warns(UserWarning, match="copy_miss_target"):
        sc = load_scenario("three-node", {"link": "gys", "fiber_km": "10", "copy_miss_target": "1e-9"})
    assert sc.notes == ["--set: key 'copy_miss_target': has no effect: it is a setting of copy_attempts=auto"]
