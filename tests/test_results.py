"""The campaign's result records: every committed summary reads back as its typed
record, unchanged, and a file that is not a summary stops with the file, the key and the fix."""

import json
from pathlib import Path

import pytest

from rom.records import (
    RESULT_VERSION,
    PlungeResult,
    ResultError,
    StaticResult,
    read_result,
)

REFERENCE = Path(__file__).resolve().parents[1] / "cfd_cases" / "reference"
SUMMARIES = sorted(
    p
    for p in REFERENCE.rglob("*.json")
    if p.name not in ("cases.json", "observations.json", "wall_resolution.json")
    and "provenance" not in p.name
    and "refused" not in p.parts  # a refused case's record: its reason, no summary
)


def test_every_committed_summary_is_a_record_that_gives_its_file_back():
    kinds = {"static": 0, "plunge": 0}
    for path in SUMMARIES:
        record = read_result(path)
        assert record.to_dict() == json.loads(path.read_text()), path
        kinds[record.KIND] += 1
        if isinstance(record, PlungeResult):
            assert record.CL_mean == record["CL_mean"] and record.alpha_star_deg >= 0
        else:
            assert record.CL == record["CL"]
    assert kinds["static"] >= 27 and kinds["plunge"] >= 8  # the coarse campaign at least


def test_a_record_round_trips_through_json(tmp_path):
    path = next(p for p in SUMMARIES if p.parent.name == "plunge")
    record = PlungeResult.from_json(path)
    again = PlungeResult.from_json(record.to_json(tmp_path / "copy.json"))
    assert again == record.__class__(record.to_dict(), str(tmp_path / "copy.json"))
    assert dict(again) == dict(record)


def _static(tmp_path, **changes) -> Path:
    data = json.loads((REFERENCE / "coarse" / "static" / "a4.json").read_text())
    for key, value in changes.items():
        if value is KeyError:
            del data[key]
        else:
            data[key] = value
    path = tmp_path / "a4.json"
    path.write_text(json.dumps(data).replace("Infinity", "NaN"))
    return path


@pytest.mark.parametrize(
    "changes,message",
    [
        ({"CL": KeyError}, r"a4\.json: no 'CL' in this static summary.*rerun the case"),
        ({"CD": float("inf")}, r"a4\.json: CD = .* expected a finite number.*diverged"),
        ({"samples": "many"}, r"a4\.json: samples = 'many'.*expected an integer"),
        ({"version": RESULT_VERSION + 1}, r"a4\.json: static summary version 2.*update"),
    ],
)
def test_a_file_that_is_not_a_summary_names_the_file_the_key_and_the_fix(
    tmp_path, changes, message
):
    with pytest.raises(ResultError, match=message):
        StaticResult.from_json(_static(tmp_path, **changes))


def test_a_static_summary_is_not_a_plunging_one(tmp_path):
    with pytest.raises(ResultError, match="no 'alpha_star_deg' in this plunge summary"):
        PlungeResult.from_json(_static(tmp_path))
    bad = tmp_path / "broken.json"
    bad.write_text('{"alpha_deg": 4.0,')
    with pytest.raises(ResultError, match="broken.json: cannot read"):
        read_result(bad)
