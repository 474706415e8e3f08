"""Our runs against the paper's published trajectories: outcome, labour, identical pairs."""

import re

import pytest

from socialmdp.atomic import write_csv_atomic
from socialmdp.inference.experiments.paper_videos import (
    PAPER_GROUPS_LEVEL2,
    PaperComparison,
    actions_of,
    cells_of,
    compare_run,
    groups_over_all,
    identical_pairs,
    labour,
    labour_by_social,
    labour_table,
    outcome,
    pair_agreement,
    paired_table,
    pairs_of,
    paper_freezes,
    paper_trajectories,
    push_kinds,
    pushes,
    read_run_rows,
    states_of,
    step_kinds,
)
from socialmdp.scenarios import paper_scenario
from socialmdp.world.freezes import longest_standstill
from socialmdp.world.grid import ACTIONS


def test_every_published_run_starts_from_the_arrangement_its_scenario_runs_on():
    runs = paper_trajectories()
    assert len(runs) == 72                                # the odd half, both levels
    for key, states in runs.items():
        n, level = (int(x) for x in key[1:].split("level"))
        assert n % 2 == 1
        layout = paper_scenario(n).with_levels(yellow=level).layout
        assert states_of(layout, [layout.initial_cells()])[0] == states[0], key


def test_the_paper_held_against_itself_agrees_and_its_cooperator_pushes_the_others_bucket():
    layout = paper_scenario(1).layout
    paper = paper_trajectories()["S1level2"]
    same = compare_run("S1level2", layout, paper)
    assert same.same_outcome and same.same_labour and same.steps == same.paper_steps == 52
    # S1: red cooperates with a neutral yellow at the tree; every object ends beside its landmark
    delivered = {"axe": "construction_site", "log": "construction_site", "bucket": "tree"}
    assert outcome(layout, paper) == delivered
    assert "bucket" in labour(paper)["red"]


def test_labour_is_a_push_an_object_moved_by_the_robot_that_steps_into_its_cell():
    s0 = {"yellow": (5, 5), "red": (9, 9), "axe": (4, 5), "log": (7, 2), "bucket": (6, 4)}
    s1 = {**s0, "yellow": (4, 5), "axe": (3, 5)}                        # yellow pushes the axe up
    s2 = {**s1, "red": (8, 9)}                                          # red walks
    assert labour([s0, s1, s2]) == {"yellow": frozenset({"axe"}), "red": frozenset()}
    layout = paper_scenario(1).layout
    moved = compare_run("S1level2", layout, [paper_trajectories()["S1level2"][0]] * 3)
    assert not moved.same_outcome and not moved.same_labour and moved.steps == 2
    with pytest.raises(ValueError, match="starts from"):
        compare_run("S1level2", layout, [s0])


def test_pushes_are_counted_as_the_pushers_own_its_partners_or_idle():
    s0 = {"yellow": (5, 5), "red": (9, 9), "axe": (4, 5), "log": (7, 2), "bucket": (8, 9)}
    s1 = {**s0, "yellow": (4, 5), "axe": (3, 5), "red": (8, 9), "bucket": (7, 9)}   # both push, at once
    s2 = {**s1, "yellow": (3, 5), "axe": (2, 5)}                                     # yellow again
    goals = {"yellow": ("bucket",), "red": ("axe", "log")}
    assert push_kinds([s0, s1, s2], goals) == {"own": 0, "partner": 3, "idle": 0}
    assert push_kinds([s0, s1, s2], {"yellow": ("bucket",), "red": ("bucket",)}) == \
        {"own": 1, "partner": 0, "idle": 2}
    # S1 at level 2 in the paper: red, cooperating, pushes yellow's bucket 8 times; nothing idle is pushed
    run = compare_run("S1level2", paper_scenario(1).layout, paper_trajectories()["S1level2"])
    assert run.paper_pushes == run.pushes and run.pushes["partner"] >= 8 and run.pushes["idle"] == 0
    assert run.row()["pushes"].startswith("own:")


def test_robot_steps_are_pushes_walks_or_waits():
    s0 = {"yellow": (5, 5), "red": (9, 9), "axe": (4, 5), "log": (7, 2), "bucket": (8, 9)}
    s1 = {**s0, "yellow": (4, 5), "axe": (3, 5)}                      # yellow pushes, red waits
    s2 = {**s1, "red": (9, 8)}                                        # yellow waits, red walks
    assert step_kinds([s0, s1, s2]) == {"push": 1, "walk": 1, "wait": 2}
    paper = paper_trajectories()["S1level2"]
    kinds = step_kinds(paper)
    assert sum(kinds.values()) == 2 * (len(paper) - 1) and kinds["push"] == len(pushes(paper))
    # S1: red cooperates, nobody hinders; once both goals are met, every wait is a wait with its goal done
    split = step_kinds(paper + [paper[-1]] * 3, paper_scenario(1))
    assert split["wait"] == kinds["wait"] + 6 and split["wait_hindering"] == 0
    assert kinds["wait"] + 6 >= split["wait_done"] >= 6


def test_actions_are_read_off_each_robots_move_and_a_jump_is_refused():
    s0 = {"yellow": (5, 5), "red": (9, 9), "axe": (4, 5), "log": (7, 2), "bucket": (6, 4)}
    s1 = {**s0, "yellow": (4, 5), "axe": (3, 5)}                        # yellow up (a push), red stays
    s2 = {**s1, "red": (9, 8)}                                          # red left
    assert [[ACTIONS[a] for a in row] for row in actions_of([s0, s1, s2])] == [["up", "noop"],
                                                                               ["noop", "left"]]
    with pytest.raises(ValueError, match="step 0: red moves by \\[0, -2\\]"):
        actions_of([s0, {**s0, "red": (9, 7)}])


def test_standstill_counts_steps_with_nothing_moving_and_the_paper_never_stands_still_twice():
    layout = paper_scenario(1).layout
    paper = paper_trajectories()["S1level2"]
    still = compare_run("S1level2", layout, [paper[0], paper[1], paper[1], paper[1], paper[2]])
    assert still.standstill == 2 and still.row()["standstill"] == 2
    assert longest_standstill(cells_of(layout, paper)) == still.paper_standstill
    # the published runs: the whole state never stays the same two steps running
    runs = paper_trajectories()
    assert max(longest_standstill(cells_of(paper_scenario(int(k[1:].split("level")[0])).layout, v))
               for k, v in runs.items()) == 1


def test_the_papers_own_runs_measured_by_the_freeze_detector():
    # S53 (yellow in conflict at the tree with an exchanging red): the paper's yellow paces beside the
    # bucket, a freeze by issue 28's definition (its partner holds no hindering goal); red, facing a
    # conflicter, is blocking
    found = paper_freezes("S53level2")
    assert {(f.robot, f.kind, f.category) for f in found} >= {(0, "pace", "freeze"), (1, "pace", "blocking")}
    assert not [f for f in paper_freezes("S1level2") if not f.blocking]   # a cooperator and a neutral robot


def test_identical_pairs_and_their_recall_and_precision():
    a = [{"yellow": (0, 0)}, {"yellow": (0, 1)}]
    b = [{"yellow": (0, 0)}, {"yellow": (1, 0)}]
    ours = identical_pairs({1: a, 2: a, 3: b})
    assert ours == {(1, 2)}
    theirs = identical_pairs({1: a, 2: b, 3: b})
    assert theirs == {(2, 3)}
    assert pair_agreement(ours, theirs) == (0.0, 0.0)
    assert pair_agreement({(1, 2), (2, 3)}, {(2, 3)}) == (1.0, 0.5)
    assert pair_agreement(set(), set()) == (1.0, 1.0)


def test_paired_table_counts_wins_and_losses_run_by_run_against_an_earlier_comparison(tmp_path):
    layout = paper_scenario(1).layout
    paper = paper_trajectories()["S1level2"]
    same = compare_run("S1level2", layout, paper)
    still = compare_run("S3level2", paper_scenario(3).layout, [paper_trajectories()["S3level2"][0]] * 2)
    write_csv_atomic(tmp_path / "level2.csv", [{**same.row(), "same_outcome": 0}, still.row()])
    before = read_run_rows(tmp_path)
    assert set(before) == {"S1level2", "S3level2"}
    result = PaperComparison(2, (same, still), 1.0, 1.0, 2, 2)
    table = paired_table([result], before)
    # S1: outcome same here, not there (a win); labour same on both; S3 fails on both (no pair)
    assert "| outcome | 2 | 1 | 0 | 1 | 0 | 1.000 |" in table
    assert "| labour | 2 | 1 | 1 | 0 | 0 | 1.000 |" in table
    with pytest.raises(ValueError, match="holds no level"):
        read_run_rows(tmp_path / "nothing")


def test_groups_over_the_72_count_distinct_runs_and_score_pairs_against_the_papers_groups():
    assert len(pairs_of(PAPER_GROUPS_LEVEL2)) == 13            # as the paper's README counts them
    starts = {n: paper_scenario(n).with_levels(yellow=2).layout for n in range(1, 73)}
    ours = {f"S{n}level2": [lay.initial_cells()] for n, lay in starts.items()}   # nobody moves
    assert groups_over_all({k: v for k, v in ours.items() if k != "S72level2"}) is None
    found = groups_over_all(ours)
    arrangements = {tuple(lay.initial_cells()) for lay in starts.values()}
    assert found["distinct"] == len(arrangements) < 72
    # runs that never move are identical exactly where two scenarios share an arrangement
    shared = {(a, b) for a in starts for b in starts if a < b
              and tuple(starts[a].initial_cells()) == tuple(starts[b].initial_cells())}
    assert set(found["pairs"]) == shared
    assert found["recall"] == round(len(shared & pairs_of(PAPER_GROUPS_LEVEL2)) / 13, 3)


def test_labour_by_social_goal_counts_each_robot_against_the_papers_robot():
    paper = paper_trajectories()
    runs = tuple(compare_run(key, paper_scenario(int(key[1:].split("level")[0])).with_levels(
        yellow=int(key.split("level")[1])).layout, states) for key, states in paper.items())
    rows = {r["social"]: r for r in labour_by_social([PaperComparison(2, runs, 1.0, 1.0, 0, 0)])}
    assert sum(r["robots"] for r in rows.values()) == 2 * len(paper)
    for r in rows.values():                       # the paper against itself: every robot's labour the same
        assert r["labour_same"] == r["robots"] and r["idle"] == r["paper_idle"]
        assert r["served"] == r["paper_served"]
    # the published half's coercers (all yellow) push nothing in 8 of their 12 runs, their partners serving
    coercers = rows["coercion"]
    assert (coercers["robots"], coercers["paper_idle"], coercers["paper_served"]) == (12, 8, 12)
    still = tuple(compare_run(k, r_layout, [paper[k][0]] * 2) for k, r_layout in
                  (("S1level2", paper_scenario(1).layout), ("S25level2", paper_scenario(25).layout)))
    rows = {r["social"]: r for r in labour_by_social([PaperComparison(2, still, 0.0, 0.0, 0, 0)])}
    assert rows["coercion"]["idle"] == 1 and rows["coercion"]["paper_idle"] == 0   # S25 at level 2 pushes
    assert rows["cooperation"]["labour_same"] == 0 and rows["neutral"]["idle"] == 1
    assert "| coercion | 1 | 0 | 1 (0) | 0 (1) |" in labour_table([PaperComparison(2, still, 0.0, 0.0, 0, 0)])


def test_trajectories_of_another_file_are_read_and_held_against_our_runs(tmp_path):
    # the held-back even half arrives in the shipped file's format: a file of one run compares that run
    import json

    from socialmdp.inference.experiments.paper_videos import compare_level

    published = paper_trajectories()
    mine = {"S1level2": [{name: list(rc) for name, rc in state.items()} for state in published["S1level2"]]}
    path = tmp_path / "even.json"
    path.write_text(json.dumps({key: {"steps": steps} for key, steps in mine.items()}))
    theirs = paper_trajectories(path)
    assert list(theirs) == ["S1level2"] and theirs["S1level2"] == published["S1level2"]
    layout = paper_scenario(1).layout
    ours = {"S1level2": cells_of(layout, published["S1level2"]).tolist(),
            "S3level2": cells_of(paper_scenario(3).layout, published["S3level2"]).tolist()}
    result = compare_level(2, ours, theirs)
    assert [r.key for r in result.runs] == ["S1level2"]          # only the runs the file holds
    assert result.runs[0].same_outcome and result.runs[0].same_labour


@pytest.mark.parametrize("raw, says", [
    ([], "expected an object of runs"),
    ({"S1level3": {"steps": [{"yellow": [0, 0], "red": [0, 1]}]}}, "S1level3: scenario 1 at yellow level 3"),
    ({"S35": {"steps": []}}, "S35: a run's name must be"),
    ({"S1level2": {"steps": []}}, "field 'steps' must be a non-empty list"),
    ({"S1level2": {"steps": [{"yellow": [0, 0]}]}}, "steps[0] must name both robots"),
    ({"S1level2": {"steps": [{"yellow": [0, 0], "red": [1, 1]}, {"yellow": [0, 1], "red": [1, 1.5]}]}},
     "steps[1].red must be a cell [row, column] of whole numbers"),
])
def test_a_malformed_trajectory_file_is_refused_naming_the_run_and_field(tmp_path, raw, says):
    import json

    path = tmp_path / "bad.json"
    path.write_text(json.dumps(raw))
    with pytest.raises(ValueError, match=re.escape(says)):
        paper_trajectories(path)


def test_a_paper_run_off_the_lattice_is_refused_by_name():
    published = paper_trajectories()
    layout = paper_scenario(1).layout
    off = [dict(s) for s in published["S1level2"]]
    off[3] = {**off[3], "axe": (11, 4)}
    says = "S1level2: the paper's steps[3].axe is [11, 4], off the 11 x 11"
    with pytest.raises(ValueError, match=re.escape(says)):
        compare_run("S1level2", layout, published["S1level2"], off)


def test_compare_paper_compares_with_the_runs_a_trajectory_file_holds(tmp_path, capsys):
    # `--trajectories`: 'published' then means the file's runs (here one short one, S69 at level 2)
    import json

    from socialmdp.cli import main

    steps = [{name: list(rc) for name, rc in state.items()} for state in paper_trajectories()["S69level2"]]
    path = tmp_path / "held_back.json"
    path.write_text(json.dumps({"S69level2": {"steps": steps}}))
    assert main(["compare-paper", "--trajectories", str(path), "--workers", "1",
                 "--out", str(tmp_path / "out")]) == 0
    rows = read_run_rows(tmp_path / "out")
    assert list(rows) == ["S69level2"]
    assert int(rows["S69level2"]["paper_steps"]) == len(steps) - 1
    (tmp_path / "bad.json").write_text("{}")
    bad = ["compare-paper", "--trajectories", str(tmp_path / "bad.json"), "--out", str(tmp_path / "o")]
    assert main(bad) == 2
    assert "bad.json: expected an object of runs" in capsys.readouterr().err


@pytest.mark.parametrize("argv, says", [
    (["--levels", "3", "--scenarios", "1"], "--levels 3: the paper's trajectories hold runs of yellow at "
                                            "levels 1, 2"),
    (["--levels", "x"], "--levels must be yellow's levels separated by commas"),
    (["--scenarios", "2,4"], "none of the runs asked for (S2level2, S4level2) has a trajectory"),
])
def test_compare_paper_refuses_before_running_what_it_could_not_compare(tmp_path, capsys, argv, says):
    from socialmdp.cli import main

    assert main(["compare-paper", *argv, "--out", str(tmp_path / "out")]) == 2
    assert says in capsys.readouterr().err
    assert not (tmp_path / "out").exists()                             # nothing was run


def test_compare_paper_runs_the_scenarios_with_the_object_margin_asked_for(tmp_path):
    import json

    from socialmdp.cli import main

    assert main(["compare-paper", "--scenarios", "69", "--object-margin", "1", "--workers", "1",
                 "--out", str(tmp_path / "out")]) == 0
    (run,) = (tmp_path / "out" / "runs").glob("*.json")
    assert json.loads(run.read_text())["trajectory"]["layout"]["object_margin"] == 1
