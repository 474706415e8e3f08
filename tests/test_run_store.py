"""The run store: a stored run comes back as it was run, every field of its key names another run, and an
entry cut short or holding another run is run again."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

import socialmdp.run_store as run_store
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import AgentType, PhysicalGoal, RewardParams, SocialGoal
from socialmdp.run_store import RunStore, record_digest, run_record
from socialmdp.scenarios import Scenario
from socialmdp.settings import RenderSettings, Settings
from socialmdp.simulate import run_discrete
from socialmdp.world.layout import parse_layout

MAP = """
.........
.R.L....T
.........
C...A.Y..
"""
SCENARIO = Scenario(3, "tiny", parse_layout(MAP, "tiny"),
                    AgentType(PhysicalGoal("construction_site", "axe"), SocialGoal.COOPERATION),
                    AgentType(PhysicalGoal("tree", "log"), SocialGoal.NONE), levels=(1, 0), steps=3)
SETTINGS = Settings(planner=PlannerConfig(horizon=3, params=RewardParams(distance="agent")), seed=4)


@pytest.fixture
def counted(monkeypatch):
    """How many runs the store computes (the real runs, counted)."""
    calls = []

    def compute(scenario, settings):
        calls.append(scenario.name)
        return run_discrete(scenario, settings).to_dict(timings=False)

    monkeypatch.setattr(run_store, "_trajectory", compute)
    return calls


def test_a_stored_run_is_the_run_and_comes_back_identically(tmp_path, counted):
    first = RunStore(tmp_path).run(SCENARIO, SETTINGS)
    again = RunStore(tmp_path).run(SCENARIO, SETTINGS)
    assert counted == ["tiny"]
    assert again == first
    fresh = json.loads(json.dumps(run_discrete(SCENARIO, SETTINGS).to_dict(timings=False)))
    assert first == fresh
    assert first["scenario"]["number"] == 3 and len(first["steps"]) == 3


def _leaves(data, path=()):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaves(v, (*path, k))
    else:
        yield path


def _changed(value):
    if isinstance(value, bool):
        return not value
    if isinstance(value, int | float):
        return value + 1
    if isinstance(value, str):
        return value + "x"
    if isinstance(value, list):
        return [*value, "x"]
    return 1  # None


def test_every_field_of_the_key_names_another_run():
    record = run_record(SCENARIO, SETTINGS)
    assert record["settings"] == json.loads(json.dumps(SETTINGS.record()))
    digest = record_digest(record)
    leaves = list(_leaves(record))
    assert len(leaves) > 60  # the layout's fields, the robots, every setting
    for path in leaves:
        changed = json.loads(json.dumps(record))
        parent = changed
        for k in path[:-1]:
            parent = parent[k]
        parent[path[-1]] = _changed(parent[path[-1]])
        assert record_digest(changed) != digest, path


@pytest.mark.parametrize("other", [
    replace(SETTINGS, seed=5), replace(SETTINGS, steps=2),
    replace(SETTINGS, planner=replace(SETTINGS.planner, horizon=4)),
    replace(SETTINGS, planner=replace(SETTINGS.planner, params=replace(SETTINGS.planner.params, rho=1.5))),
    replace(SETTINGS, render=RenderSettings(fps=25.0)),
])
def test_a_changed_setting_is_another_entry(other):
    store = RunStore("unused")
    assert store.path(SCENARIO, other) != store.path(SCENARIO, SETTINGS)


@pytest.mark.parametrize("other", [
    replace(SCENARIO, number=4), replace(SCENARIO, name="other"), replace(SCENARIO, steps=4),
    replace(SCENARIO, until_done=True), SCENARIO.with_levels(yellow=2),
    replace(SCENARIO, red=AgentType(PhysicalGoal("tree", "log"), SocialGoal.CONFLICT)),
    replace(SCENARIO, layout=replace(SCENARIO.layout, name="renamed")),
])
def test_a_changed_scenario_is_another_entry(other):
    store = RunStore("unused")
    assert store.path(other, SETTINGS) != store.path(SCENARIO, SETTINGS)


def test_an_entry_cut_short_is_run_again_and_replaced(tmp_path, counted):
    store = RunStore(tmp_path)
    first = store.run(SCENARIO, SETTINGS)
    path = store.path(SCENARIO, SETTINGS)
    text = path.read_text()
    path.write_text(text[: len(text) // 2])
    assert store.load(SCENARIO, SETTINGS) is None
    assert store.run(SCENARIO, SETTINGS) == first
    assert counted == ["tiny", "tiny"]
    assert path.read_text() == text


def test_an_entry_of_another_run_under_the_name_is_not_trusted(tmp_path, counted):
    store = RunStore(tmp_path)
    first = store.run(SCENARIO, SETTINGS)
    path = store.path(SCENARIO, SETTINGS)
    entry = json.loads(path.read_text())
    entry["run"]["settings"]["seed"] = 99                  # stale: what the file says it holds differs
    entry["trajectory"]["steps"] = []
    path.write_text(json.dumps(entry))
    assert store.run(SCENARIO, SETTINGS) == first
    assert counted == ["tiny", "tiny"]


def test_runs_keep_the_order_asked_and_run_each_once(tmp_path, counted):
    other = replace(SCENARIO, name="second", levels=(0, 1))
    store = RunStore(tmp_path)
    docs = store.runs([(other, SETTINGS), (SCENARIO, SETTINGS), (other, SETTINGS)])
    assert sorted(counted) == ["second", "tiny"]
    assert [d["scenario"]["name"] for d in docs] == ["second", "tiny", "second"]
    assert store.runs([(SCENARIO, SETTINGS)]) == [docs[1]]
    assert len(counted) == 2


def test_runs_in_worker_processes_are_the_runs_in_one(tmp_path):
    requests = [(SCENARIO, SETTINGS), (replace(SCENARIO, levels=(0, 1)), SETTINGS)]
    pooled = RunStore(tmp_path / "pool").runs(requests, workers=2)
    assert pooled == RunStore(tmp_path / "one").runs(requests)
    assert sorted(p.name for p in (tmp_path / "pool").iterdir()) == \
        sorted(RunStore(tmp_path).path(*r).name for r in requests)
