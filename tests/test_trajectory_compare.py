"""The speed benchmark's identity check: runs of the same scenarios compared step by step."""

import copy
import json
import subprocess

import pytest

from benchmarks.planning_bench import (
    REPO,
    baseline_trajectory_runs,
    candidate,
    compare_trajectories,
    discrete,
    trajectory_runs,
)
from socialmdp.planning.nested import PlannerConfig


def fake_run(name: str, actions: list[str], belief: float = 0.5) -> dict:
    steps = [{"t": t, "cells": {"yellow": [0, t], "red": [1, 0]}, "actions": {"yellow": a, "red": "noop"},
              "beliefs": {"yellow": {"joint": [belief, 1 - belief]}, "red": None}}
             for t, a in enumerate(actions)]
    return {"name": name, "levels": [2, 2], "cpu_s": 2.0,
            "trajectory": {"steps": steps, "final_cells": {"yellow": [0, len(actions)], "red": [1, 0]}}}


def test_identical_runs_compare_identical_and_a_changed_action_is_named():
    base = [fake_run("a", ["right", "right"]), fake_run("b", ["up", "noop"])]
    same = compare_trajectories(base, copy.deepcopy(base))
    assert same["scenarios"] == 2 and same["discrete_identical"] == 2 and same["json_identical"] == 2
    assert same["differ"] == "-" and same["missing"] == 0
    assert same["cpu_ms_per_step_base"] == 1000.0                     # 4 CPU-s over 4 steps
    new = [fake_run("a", ["right", "noop"]), fake_run("b", ["up", "noop"], belief=0.25), fake_run("c", [])]
    out = compare_trajectories(base, new)
    assert out["discrete_identical"] == 1 and out["differ"] == "a"    # b differs in its belief only
    assert out["json_identical"] == 0 and out["missing"] == 1


def test_a_real_run_is_identical_to_itself():
    runs = trajectory_runs(PlannerConfig(), (2, 1), steps=2, workers=1, numbers=(35,))
    assert [r["name"] for r in runs] == ["scenario 35"] and len(runs[0]["trajectory"]["steps"]) == 2
    assert discrete(runs[0]["trajectory"])[0][0][1] == runs[0]["trajectory"]["steps"][0]["actions"]
    assert compare_trajectories(runs, copy.deepcopy(runs))["json_identical"] == 1
    saved = json.loads(json.dumps(runs))                              # tuples become lists in a file
    assert compare_trajectories(saved, runs)["json_identical"] == 1


def test_a_commits_code_runs_the_same_scenarios_in_a_subprocess():
    """`--baseline REF`: the committed code (HEAD) runs scenario 35 (levels 0/0) as the code here does."""
    if subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True).returncode:
        pytest.skip("not a git checkout")
    base = baseline_trajectory_runs("HEAD", (0, 0), numbers=(35,))
    here = trajectory_runs(PlannerConfig(), (0, 0), numbers=(35,))
    assert [r["name"] for r in base] == ["scenario 35"]
    assert compare_trajectories(base, here)["discrete_identical"] == 1


def test_a_benchmark_planner_is_an_option_or_a_reading():
    assert candidate("qmdp") == PlannerConfig(mixture="qmdp")
    assert candidate("tau-1") == PlannerConfig(tau=1.0)
    with pytest.raises(ValueError, match="unknown planner 'bogus'.*lookahead-shared"):
        candidate("bogus")


def test_the_papers_published_runs_counted_as_the_freeze_benchmark_counts_ours():
    from benchmarks.planning_bench import published_rows

    rows = {r["episodes"]: r for r in published_rows()}
    level1, level2 = (rows[f"the paper's published runs, yellow level {lv}"] for lv in (1, 2))
    assert level1["n"] == level2["n"] == 36
    # its conflicter pacing beside a partner with no hindering goal (S53 at both levels, S49 at level 1)
    assert level2["frozen_episodes"] == 1 and level2["examples"] == "scenario 53"
    assert level1["frozen_episodes"] == 2 and {w["episode"] for w in level1["worst"]} == {"scenario 49",
                                                                                           "scenario 53"}
    assert all(w["category"] == "freeze" and w["robot"] == "yellow" for w in level1["worst"])
    assert level1["standstill_episodes"] == level2["standstill_episodes"] == 0
    assert level1["longest_standstill"] == 1
