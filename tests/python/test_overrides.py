"""--set KEY=VALUE (surfctl.scenario.overrides): parsed like TOML, applied to the parsed document, and
refused with exactly the error the same value gives in the file."""
import pytest

import surfctl
from surfctl import ScenarioError
from surfctl.cli.main import main
from surfctl.scenario.loading import load_scenario, parse_scenario
from surfctl.scenario.overrides import apply_overrides, override_text, parse_assignment, parse_key

PAPER = str(surfctl.data_path("paper.toml"))


@pytest.mark.parametrize("text,expected", [
    ("task.desired_force=3", ("task.desired_force", 3)),
    ("surface.stiffness=2.5e2", ("surface.stiffness", 250.0)),
    ("task.target=[0.4, -0.1, 0.1]", ("task.target", [0.4, -0.1, 0.1])),
    ("plant.type=kinematic", ("plant.type", "kinematic")),       # a bare word is a string
    ('plant.type="ode"', ("plant.type", "ode")),
    ("controller.rate_guard=false", ("controller.rate_guard", False)),
    (" obstacles[1].center = [0, 0, 0] ", ("obstacles[1].center", [0, 0, 0])),
])
def test_assignments_are_parsed_as_toml_values(text, expected):
    assert parse_assignment(text) == expected


@pytest.mark.parametrize("text,words", [
    ("task.desired_force", "expected KEY=VALUE"),
    ("=3", "needs a key"),
    ("task..delta=1", "is not a key"),
    ("task.target=[1, 2", "not a TOML value"),
    ("task.delta=", "not a TOML value"),
])
def test_malformed_assignments_are_refused(text, words):
    with pytest.raises(ValueError, match=words):
        parse_assignment(text)


def test_keys_with_indices():
    assert parse_key("obstacles[0].center") == ["obstacles", 0, "center"]
    assert parse_key("task.path.radii_s1s2") == ["task", "path", "radii_s1s2"]


def test_apply_creates_tables_replaces_values_and_leaves_the_original(paper_dict):
    doc = apply_overrides(paper_dict, [("sensor.seed", 7), ("obstacles[1].center", [0.3, -0.3, -0.4]),
                                       ("faults.plant.mass_scale", 1.1)])
    assert doc["sensor"]["seed"] == 7 and doc["obstacles"][1]["center"] == [0.3, -0.3, -0.4]
    assert doc["faults"] == {"plant": {"mass_scale": 1.1}}       # tables the file does not have
    assert paper_dict["sensor"]["seed"] == 0 and paper_dict["obstacles"][1]["center"] == [0.35, -0.3, -0.5]


@pytest.mark.parametrize("key,value,field,words", [
    ("task.desired_force.x", 1, "task.desired_force", "expected a table to set task.desired_force.x"),
    ("obstacles[5].center", [0, 0, 0], "obstacles[5]", "the array has 2 element(s)"),
    ("task[0].delta", 1, "task", "expected an array of tables"),
])
def test_walking_through_a_value_that_is_no_table_names_the_field(paper_dict, key, value, field, words):
    with pytest.raises(ScenarioError) as err:
        apply_overrides(paper_dict, [(key, value)], PAPER)
    assert err.value.field == field and words in str(err.value)


@pytest.mark.parametrize("key,line_key,value", [
    ("task.desired_force", "desired_force", "-1"),
    ("surface.stiffness", "stiffness", "2e9"),
    ("plant.substeps", "substeps", "100000000"),
    ("controller.nav_form", "nav_form", '"fancy"'),
    ("task.delta", "delta", '"wide"'),
])
def test_a_bad_value_gives_the_files_error(paper_toml_with, key, line_key, value):
    text = paper_toml_with(line_key, value)
    with pytest.raises(ScenarioError) as from_file:
        parse_scenario(text, source=PAPER, name="paper")
    with pytest.raises(ScenarioError) as from_set:
        load_scenario("paper", overrides=[parse_assignment(f"{key}={value}")])
    assert str(from_set.value) == str(from_file.value)
    assert from_set.value.field == key


def test_an_unknown_key_is_refused_by_the_reader_with_the_allowed_keys():
    with pytest.raises(ScenarioError) as err:
        load_scenario("paper", overrides=[("task.desired_forc", 3)])
    assert err.value.field == "task.desired_forc" and "allowed keys in [task]" in str(err.value)


def test_an_override_changes_the_scenario_like_the_file_would(paper_toml_with):
    s = load_scenario("paper", overrides=[("task.desired_force", 3), ("controller.k1", 15.0)])
    from_file = parse_scenario(paper_toml_with("desired_force", "3"), source=PAPER, name="paper",
                               overrides=[("controller.k1", 15.0)])
    assert s == from_file
    assert s.task.desired_force == 3.0 and s.controller.k1 == 15.0 and s.eps_d == pytest.approx(0.03)
    assert s != load_scenario("paper")


@pytest.mark.parametrize("value", [3, 2.0000000000000004, 1e-12, True, "ode", [0.1, -2.5, 3], {"a": 1.5}])
def test_override_text_reads_back_to_the_same_value(value):
    key, back = parse_assignment(override_text(("task.x", value)))
    assert key == "task.x" and back == value and type(back) is type(value)


def test_cli_set_is_checked_like_the_file(capsys):
    assert main(["check", "paper", "--set", "task.desired_force=-1"]) == 2
    err = capsys.readouterr().err
    assert "task.desired_force: got -1, expected a number > 0" in err
    with pytest.raises(SystemExit) as usage:  # a malformed override is an argparse usage error
        main(["check", "paper", "--set", "task.desired_force"])
    assert usage.value.code == 2
    assert "expected KEY=VALUE" in capsys.readouterr().err
