"""A benchmark section measures its rows, or takes rows measured part by part from JSON files."""

import json

import pytest

from benchmarks.run import measured_rows, table


def test_rows_come_from_the_named_files_when_the_variable_is_set(tmp_path, monkeypatch):
    parts = [tmp_path / "a.json", tmp_path / "b.json"]
    parts[0].write_text(json.dumps([{"world": "small5", "agreement": 0.5}]))
    parts[1].write_text(json.dumps([{"world": "corridor6", "agreement": 0.75}]))
    monkeypatch.setenv("SOME_ROWS", ",".join(map(str, parts)))
    rows = measured_rows("SOME_ROWS", lambda: [{"measured": True}])
    assert [r["world"] for r in rows] == ["small5", "corridor6"]
    assert "| corridor6 | 0.75 |" in table(rows)


def test_rows_are_measured_when_the_variable_is_unset(monkeypatch):
    monkeypatch.delenv("SOME_ROWS", raising=False)
    assert measured_rows("SOME_ROWS", lambda: [{"measured": True}]) == [{"measured": True}]


def test_rows_read_from_files_say_when_they_were_measured(tmp_path, monkeypatch):
    from benchmarks.run import rows_note

    part = tmp_path / "agree.json"
    part.write_text("[]")
    monkeypatch.setenv("SOME_ROWS", str(part))
    assert "agree.json" in rows_note("SOME_ROWS") and "UTC" in rows_note("SOME_ROWS")
    monkeypatch.delenv("SOME_ROWS")
    assert rows_note("SOME_ROWS") == ""


def test_the_identity_table_appears_only_with_its_rows(tmp_path, monkeypatch):
    from benchmarks.run import identity_part

    monkeypatch.delenv("IDENTITY_ROWS", raising=False)
    assert identity_part() == []
    part = tmp_path / "identity.json"
    part.write_text(json.dumps([{"levels": "2/2", "discrete_identical": 72, "cpu_ms_per_step_new": 54.4}]))
    monkeypatch.setenv("IDENTITY_ROWS", str(part))
    text = "\n".join(identity_part())
    assert "| 2/2 | 72 | 54.4 |" in text and "identity.json" in text


def test_each_pairing_of_two_goals_is_named():
    from benchmarks import planning_bench as pb
    from socialmdp.rewards import AgentType, PhysicalGoal
    from socialmdp.scenarios import Scenario
    from socialmdp.world.layout import default_layout

    def pair(yellow, red):
        return pb.pairing(Scenario(0, "s", default_layout(), AgentType(PhysicalGoal.parse(yellow)),
                                   AgentType(PhysicalGoal.parse(red)), (2, 1), 1))

    assert pair("axe->tree", "axe->tree") == "the same goal"
    assert pair("axe->tree", "log->construction_site") == "different objects and landmarks"
    assert pair("axe->tree", "log->tree") == "different objects, one landmark"
    assert pair("axe->tree", "axe->construction_site") == "one object, two landmarks"


@pytest.mark.slow
def test_random_scenarios_draw_every_pairing_of_goals():
    """Twenty random layouts: the test above names each pairing on hand-made goals."""
    from benchmarks import planning_bench as pb

    scenarios = pb.random_scenarios(20, steps=1)
    kinds = {pb.pairing(s) for s in scenarios}
    assert kinds == set(pb.PAIRINGS)                     # the draw holds all four on 20 layouts
    for s in scenarios:
        same_object = s.yellow.goal.obj == s.red.goal.obj
        assert (pb.pairing(s) == "the same goal") == (s.yellow.goal == s.red.goal)
        assert (pb.pairing(s) == "one object, two landmarks") == (same_object and s.yellow.goal != s.red.goal)
        assert (pb.pairing(s) == "different objects, one landmark") == (
            not same_object and s.yellow.goal.landmark == s.red.goal.landmark)


def _check_random_rows(rows, n_layouts):
    total, *parts = rows
    assert total["episodes"] == f"{n_layouts} random layouts x 6 social goals" and total["n"] == 6 * n_layouts
    assert sum(r["n"] for r in parts) == 6 * n_layouts
    assert all(r["episodes"].startswith(total["episodes"] + ": ") for r in parts)


def test_random_freeze_rows_split_by_how_the_two_goals_relate(monkeypatch):
    """The rows of `freeze_rows` from stand-in episodes: one set in all, then one row per pairing drawn."""
    from benchmarks import planning_bench as pb

    def episodes(scenarios, configs, workers, log=None, shared=False):
        return {label: [{"name": s.name, "freezes": i % 2, "frozen_steps": 5 * (i % 2), "cycles": 0,
                         "blocking": 0, "seconds": 1.0, "process_s": 1.0, "steps": 1, "max_decision_s": 0.1}
                        for i, s in enumerate(scenarios)] for label in configs}

    monkeypatch.setattr(pb, "run_episodes", episodes)
    rows = pb.freeze_rows({"default": pb.candidate("default")}, n_layouts=2, steps=1, workers=1,
                          level_settings=(), numbers=())
    _check_random_rows(rows, 2)
    drawn = {pb.pairing(s) for s in pb.random_scenarios(2, steps=1)}
    assert {r["episodes"].split(": ", 1)[1] for r in rows[1:]} == drawn
    assert rows[0]["frozen_episodes"] == 6 and rows[0]["frozen_steps"] == 30


@pytest.mark.slow
def test_random_freeze_rows_of_real_episodes():
    """Six planner episodes of two steps: the test above covers the same rows from stand-in episodes."""
    from benchmarks import planning_bench as pb

    rows = pb.freeze_rows({"default": pb.candidate("default")}, n_layouts=1, steps=2, workers=1,
                          level_settings=(), numbers=())
    _check_random_rows(rows, 1)


def test_an_unknown_candidate_planner_is_refused_by_name():
    import pytest

    import benchmarks.planning_bench as pb

    assert pb.candidate("no_inert").inert_hazard == 0.0
    with pytest.raises(ValueError, match="'fastest'"):
        pb.candidate("fastest")


def test_the_partner_predictions_diagnostic_scores_each_observed_move(capsys):
    import re

    from benchmarks.partner_predictions import main
    from socialmdp.rewards import SOCIAL_GOALS
    from socialmdp.world.grid import ACTIONS

    assert main(["--scenario", "35", "--steps", "1"]) == 0
    out = capsys.readouterr().out.splitlines()
    moves = re.fullmatch(r"step 0: yellow (\w+), red (\w+)", out[1])
    assert moves and set(moves.groups()) <= set(ACTIONS)
    red = next(line for line in out if line.startswith(f"  red saw {moves.group(1)}")).split("|")[0]
    p = {k: float(v) for k, v in (part.split() for part in red.split("p under ")[1].split(", "))}
    # one likelihood per social goal of the other, each a probability of the move it made
    assert set(p) == {g.value for g in SOCIAL_GOALS} and all(0.0 < x <= 1.0 for x in p.values())


def test_the_hypothesis_values_diagnostic_splits_a_decision_by_hypothesis():
    from benchmarks.hypothesis_values import hypothesis_rows
    from socialmdp.scenarios import paper_scenario

    _, q, rows = hypothesis_rows(paper_scenario(47), step=1, robot=1, top=12)
    assert q.shape == (5,) and len(rows) == 12
    # the belief over the 12 types (2 landmark goals x 6 socials), most likely first
    probs = [p for p, *_ in rows]
    assert sum(probs) == pytest.approx(1.0) and probs == sorted(probs, reverse=True)
    for _, _, qh, psi in rows:
        assert qh.shape == (5,) and psi.sum() == pytest.approx(1.0)


def test_the_signature_ceiling_takes_each_interactions_best_reading_per_case_set(tmp_path, capsys):
    from benchmarks.signature_ceiling import ceiling, main

    def write(name, rows):
        lines = ["case,robot,social,holds"] + [f"{i},yellow,{s},{h}" for i, (s, h) in enumerate(rows)]
        (tmp_path / f"{name}.csv").write_text("\n".join(lines) + "\n")

    write("signatures_72", [("cooperation", 1), ("cooperation", 0), ("conflict", 1)])
    write("signatures_72_tau1", [("cooperation", 1), ("cooperation", 1), ("conflict", 0)])
    write("signatures_random20", [("cooperation", 0)])
    write("signatures_random20_partners_same", [("cooperation", 1)])      # another set of cases: left out
    best = ceiling(tmp_path)
    assert best["the 72"] == {"cooperation": (2, 2, ["tau1"]), "conflict": (1, 1, ["default"])}
    assert best["20 random layouts"] == {"cooperation": (0, 1, ["default"])}
    assert main([str(tmp_path)]) == 0 and "cooperation" in capsys.readouterr().out


def test_freeze_rows_count_blocking_apart_and_cycles_among_the_freezes():
    from benchmarks import planning_bench as pb

    def ep(name, freezes=0, cycles=0, blocking=0):
        return {"name": name, "freezes": freezes, "frozen_steps": 6 * freezes, "cycles": cycles,
                "blocking": blocking, "seconds": 1.0, "process_s": 1.0, "steps": 30, "max_decision_s": 0.1}

    run = {"wall_s_all_planners": 1.0, "workers": 1, "load_at_start": 0.0, "load_at_end": 0.0}
    row = pb._freeze_row("set", "default", [ep("a", 1), ep("b", 2, cycles=1), ep("c", blocking=1),
                                            ep("d")], run)
    assert (row["frozen_episodes"], row["frozen_steps"], row["cycle_episodes"], row["blocking_episodes"]) \
        == (2, 18, 1, 1)
    assert row["examples"] == "a, b"


def test_the_regret_section_lists_the_rows_and_their_worst_decisions_apart(tmp_path, monkeypatch):
    from benchmarks.run import SECTIONS, regret_section

    assert "regret" in SECTIONS and "agreement" not in SECTIONS      # regret carries agreement beside it
    worst = {"pair": 3, "t": 2, "robot": "red", "social": "conflict", "state": "yellow 2,0  red 2,4  axe 2,2",
             "fast": "noop", "exact_best": "left", "regret_moves": 1.5, "exact_q": "noop 1.000 left 2.500"}
    rows = [{"world": "small5", "pairing": "same", "planner": "default", "decisions": 110, "agreement": 0.9,
             "mean_regret": 0.02, "below_1_move": 0.99, "costly": 1, "max_regret": 1.5, "seconds": 9.0,
             "worst": [worst]},
            {"world": "corridor6", "pairing": "same", "planner": "default", "decisions": 110,
             "agreement": 1.0, "mean_regret": 0.0, "below_1_move": 1.0, "costly": 0, "max_regret": 0.0,
             "seconds": 9.0, "worst": [], "episode_regret": [0.0] * 11},
            {"sign_test": {"base": "default", "candidate": "x", "episodes": 11, "wins": 1, "losses": 0,
                           "p": 1.0}}]
    part = tmp_path / "regret.json"
    part.write_text(json.dumps(rows))
    monkeypatch.setenv("REGRET_ROWS", str(part))
    text = regret_section()
    assert "| world | pairing | planner | decisions | agreement | mean_regret |" in text
    assert "| small5 | same | default | 110 | 0.9 | 0.02 | 0.99 | 1 | 1.5 | 9 |" in text
    worst_table = text[text.index("The costliest decisions"):]
    assert "| small5 | same | default | 3 | 2 | red | conflict | yellow 2,0  red 2,4  axe 2,2 | noop | " \
        "left | 1.5 |" in worst_table
    assert "corridor6" not in worst_table and "regret.json" in text


def test_the_regret_sign_test_pairs_episodes_of_the_same_row():
    from benchmarks.planning_bench import regret_sign_test

    def row(world, planner, regrets):
        return {"world": world, "pairing": "same", "planner": planner, "episode_regret": regrets}

    rows = [row("small5", "default", [0.5, 0.2, 0.0]), row("small5", "x", [0.1, 0.2, 0.3]),
            row("corridor6", "default", [1.0]), row("corridor6", "x", [0.5]),
            row("corridor6", "y", [9.0])]                      # a third planner is not in the pairing
    found = regret_sign_test(rows, "default", "x")
    assert (found["episodes"], found["wins"], found["losses"]) == (4, 2, 1)
    assert found["p"] == pytest.approx(1.0)
    assert regret_sign_test(rows, "default", "y")["losses"] == 1


def test_the_regret_plot_draws_every_row_of_every_planner(tmp_path):
    from benchmarks.planning_bench import plot_regret

    rows = [{"world": w, "pairing": g, "planner": p, "mean_regret": m, "below_1_move": b}
            for w, g, p, m, b in [("small5", "same", "default", 0.02, 0.99),
                                  ("small5", "same", "x", 0.0, 1.0),
                                  ("corridor6", "opposed", "default", 2.5, 0.89)]]
    rows.append({"sign_test": {"wins": 1}})                        # a sign test row is not a bar
    out = plot_regret(rows, str(tmp_path / "regret.png"))
    data = open(out, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


@pytest.mark.slow
def test_regret_rows_of_two_steps_on_the_small_world():
    """A minute of exact solves: tests/planning/test_regret.py covers the same on a tiny world."""
    from benchmarks import planning_bench as pb

    (row,) = pb.regret_rows({"default": pb.candidate("default")}, steps=2, worlds=("small5",),
                            pairings=("opposed",), worst=2)
    assert row["decisions"] == 44 and 0 <= row["mean_regret"] <= row["max_regret"]
    assert row["costly"] == round((1 - row["below_1_move"]) * 44)
    assert len(row["worst"]) <= 2 and all(w["regret_moves"] > 0 for w in row["worst"])
    json.dumps(row)                                            # rows go to --json files as they are


def test_the_shared_planning_benchmark_runs_the_same_trajectories_with_fewer_planners():
    from benchmarks.shared_planning import run, scenario_runs

    runs = scenario_runs([35], steps=1)
    # scenario 35 at yellow's levels 1 and 2, and the neutral counterpart of each social robot of each
    assert len(runs) == 6 and {s.levels for s in runs} == {(1, 2), (2, 2)}
    alone, shared = run([35], 1, shared=False), run([35], 1, shared=True)
    assert alone["trajectories"] == shared["trajectories"]
    assert (shared["built"], shared["hits"]) == (1, 5)           # one first state, one layout, one planner


def test_the_template_set_pairs_each_arrangement_with_one_pair_of_landmark_goals_and_six_social_goals():
    from benchmarks import planning_bench as pb
    from socialmdp.rewards import SOCIAL_GOALS, PhysicalGoal, SocialGoal

    scenarios = pb.template_scenarios(8)
    landmark_goals = {PhysicalGoal.of_landmark(name) for name in pb.TEMPLATE_GOALS}
    assert len(scenarios) == 48
    for i in range(8):
        group = scenarios[6 * i:6 * i + 6]
        assert [s.yellow.social for s in group] == list(SOCIAL_GOALS)
        assert len({(s.layout, s.yellow.goal, s.red.goal) for s in group}) == 1       # one pairing a layout
        assert all(s.red.social is SocialGoal.NONE and s.levels == (2, 2) and s.until_done for s in group)
        assert {group[0].yellow.goal, group[0].red.goal} <= landmark_goals
    assert pb.template_scenarios(2, first=3) == scenarios[18:30]                  # a part of the set
    same = sum(s.yellow.goal == s.red.goal for s in scenarios[::6])
    assert 0 < same < 8                                                           # both pairings drawn


@pytest.mark.slow
def test_exact_freeze_rows_run_each_episode_under_both_solvers():
    """Half a minute of exact solves; the freeze detector itself is tested in tests/world."""
    from benchmarks import planning_bench as pb

    rows = pb.exact_freeze_rows(("small5",), steps=2, pairings=("same",))
    assert [r["solver"] for r in rows[:2]] == ["fast", "exact"] and len(rows) == 22
    assert all(r["steps"] <= 2 and r["world"] == "small5" and r["pairing"] == "same" for r in rows)
    assert {r["socials"] for r in rows} >= {"neutral/neutral", "conflict/neutral", "neutral/conflict"}
