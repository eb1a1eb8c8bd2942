"""ragmop.Case and ragmop.ValidationError against the C++ loader and `ragmop validate`."""

import json

import pytest

import ragmop
from conftest import SAMPLE, SOURCE, cli

INVALID = SOURCE / "tests" / "data" / "cases" / "invalid-many.json"
NOT_JSON = SOURCE / "tests" / "data" / "cases" / "not-json.json"


def test_load_dict_to_dict_round_trip():
    case = ragmop.Case.load(SAMPLE)
    doc = json.loads(SAMPLE.read_text())
    assert case.to_dict() == doc
    assert ragmop.Case(doc).to_dict() == doc
    assert case.name == doc["name"]
    # to_dict is a copy: editing it leaves the case alone.
    d = case.to_dict()
    d["name"] = "changed"
    assert case.name == doc["name"]


def test_set_edits_one_value_by_pointer():
    case = ragmop.Case.load(SAMPLE)
    case.set("/launch/azimuth_deg", 91.5)
    assert case.get("/launch/azimuth_deg") == 91.5
    case.set("/thrust_events/0/duration_s", 10.0)
    assert case.to_dict()["thrust_events"][0]["duration_s"] == 10.0
    case.set("/launch/epoch_utc", "2031-07-16T13:32:00Z")  # a key the case did not have
    assert case.validate() == []
    with pytest.raises(ValueError):
        case.set("launch/azimuth_deg", 1.0)  # not a pointer


def test_validate_lists_every_problem_as_the_cli_does():
    case = ragmop.Case.load(INVALID)
    issues = case.validate()
    # `ragmop validate` prints one "POINTER: message" line per problem ("/" for the root).
    p = cli("validate", INVALID, check=False)
    assert p.returncode == 2
    lines = [l for l in p.stderr.splitlines() if not l.startswith("ragmop:")]
    assert [f"{ptr or '/'}: {msg}" for ptr, msg in issues] == lines
    assert len(issues) >= 8


def test_validation_error_carries_every_problem_on_use():
    case = ragmop.Case.load(INVALID)
    with pytest.raises(ragmop.ValidationError) as e:
        ragmop.simulate(case)
    assert e.value.issues == case.validate()
    with pytest.raises(ragmop.ValidationError) as e:
        ragmop.run(case, workers=1)
    assert e.value.issues == case.validate()
    with pytest.raises(ragmop.ValidationError) as e:
        case.check()
    assert len(e.value.issues) == len(case.validate())
    assert isinstance(e.value, ValueError)


def test_a_file_that_is_not_json_is_one_issue_at_the_root():
    with pytest.raises(ragmop.ValidationError) as e:
        ragmop.Case.load(NOT_JSON)
    assert len(e.value.issues) == 1 and e.value.issues[0][0] == ""
    assert str(NOT_JSON.name) in e.value.issues[0][1]


def test_a_bad_epoch_is_reported_at_its_pointer():
    case = ragmop.Case.load(SAMPLE).set("/launch/epoch_utc", "2023-02-30T00:00:00Z")
    assert [p for p, _ in case.validate()] == ["/launch/epoch_utc"]
