"""Every planner reading reproduces, to the last digit of the beliefs, what the reference commit wrote."""

import json

import pytest

from tests.planning.reference_trajectories import DATA, SAMPLE, SLOW, run

REFERENCE = {(r["label"], tuple(r["levels"]), r["scenario"]): r for r in json.loads(DATA.read_text())}


def test_the_reference_covers_the_sample():
    assert set(REFERENCE) == {(label, levels, n) for label, _, levels, n in SAMPLE}
    # the default, as the 72 run it, at both level settings of issue 29's check (2/2 and 1/2)
    assert {levels for label, levels, _ in REFERENCE if label == "default"} >= {(2, 2), (1, 2)}
    assert all(len(r["trajectory"]["steps"]) == r["steps"] for r in REFERENCE.values())


@pytest.mark.parametrize("label, options, levels, number", [
    pytest.param(*case, marks=pytest.mark.slow) if case[0] in SLOW else case for case in SAMPLE])
def test_a_reading_reproduces_its_reference_trajectory(label, options, levels, number):
    reference = REFERENCE[(label, levels, number)]
    assert reference["options"] == options
    new = run(options, levels, number, reference["steps"])
    assert [s["actions"] for s in new["steps"]] == [s["actions"] for s in reference["trajectory"]["steps"]]
    assert new == reference["trajectory"]
