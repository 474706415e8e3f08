"""Evaluation: Table II scoring with ties, confusion, human ratings (read, rejected, correlated), files."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from socialmdp.inference.cli import add_evaluate_parser
from socialmdp.inference.experiments.evaluation import (
    EvaluationRun,
    EvaluationSettings,
    confusion_matrix,
    evaluate,
    human_correlations,
    human_posteriors,
    load_trajectories,
    parse_scenarios,
    read_human_ratings,
    table_ii,
    top_credit,
    write_results,
)
from socialmdp.inference.observers.observer import SOCIAL_NAMES, SOCIALS, Episode, Posterior
from socialmdp.rewards import AgentType, PhysicalGoal
from socialmdp.rewards import SocialGoal as S

GOALS = (PhysicalGoal("tree", "axe"), PhysicalGoal("tree", "log"))
HEADER = "scenario,step,robot," + ",".join(SOCIAL_NAMES)


def one_hot(label: S, T: int = 2) -> np.ndarray:
    p = np.full((T + 1, 6), 1 / 6)
    p[1:] = 0.0
    p[1:, SOCIALS.index(label)] = 1.0
    return p


def fake_run(help_episode) -> EvaluationRun:
    """Three scenarios, posteriors chosen so that the scores are known by hand."""
    ep = help_episode
    T = ep.n_steps
    truths = {1: (S.COOPERATION, S.NONE), 2: (S.CONFLICT, S.CONFLICT), 3: (S.COMPETITION, S.NONE)}
    said = {1: (S.COOPERATION, S.COOPERATION), 2: (S.CONFLICT, S.COMPETITION), 3: (None, S.NONE)}
    episodes, posts = {}, {}
    for n, (ty, tr) in truths.items():
        episodes[n] = Episode(ep.layout, ep.cells, ep.actions,
                              (AgentType(GOALS[0], ty), AgentType(GOALS[1], tr)), n)
        social = np.stack([one_hot(s, T) if s is not None else np.full((T + 1, 6), 1 / 6)
                           for s in said[n]], 1)
        if said[n][0] is None:            # yellow: competition tied with conflict at the top
            social[1:, 0] = 0.0
            social[1:, 0, [SOCIALS.index(S.COMPETITION), SOCIALS.index(S.CONFLICT)]] = 0.5
        goal = np.zeros((T + 1, 2, 2))
        goal[0] = 0.5
        goal[1:, :, 0] = 1.0               # always says axe: right for yellow, wrong for red
        posts[n] = {"social_mdp": Posterior("social_mdp", social, goal, GOALS)}
    return EvaluationRun("discrete", episodes, posts, EvaluationSettings(scenarios=(1, 2, 3),
                                                                       observers=("social_mdp",)))


def test_top_credit_splits_ties():
    assert top_credit(np.array([0.5, 0.5, 0.0]), 1) == 0.5
    assert top_credit(np.array([0.2, 0.7, 0.1]), 1) == 1.0
    assert top_credit(np.array([0.2, 0.7, 0.1]), 0) == 0.0


def test_table_ii_by_hand(help_episode):
    row = table_ii(fake_run(help_episode))["social_mdp"]
    assert row["cooperation"] == 1.0
    assert row["conflict"] == 0.5                       # yellow right, red read as competition
    assert row["competition"] == 0.5                    # a two-way tie that includes the truth
    assert np.isnan(row["coercion"]) and np.isnan(row["exchange"])
    assert row["overall"] == pytest.approx((1.0 + 0.5 + 0.5) / 3)
    assert row["neutral"] == 0.5                        # scenario 1 red wrong, scenario 3 red right
    assert row["physical"] == 0.5
    assert (row["n_cooperation"], row["n_conflict"], row["n_neutral"], row["n_physical"]) == (1, 2, 2, 6)


def test_confusion_matrix_counts_every_robot(help_episode):
    M = confusion_matrix(fake_run(help_episode), "social_mdp")
    assert M.sum() == 6
    assert M[SOCIALS.index(S.NONE), SOCIALS.index(S.COOPERATION)] == 1
    assert M[SOCIALS.index(S.COMPETITION), SOCIALS.index(S.CONFLICT)] == 0.5


def ratings_csv(rows: list[str], header: str = HEADER) -> str:
    return "\n".join([header] + rows) + "\n"


def test_ratings_missing_column_is_rejected_by_name():
    header = HEADER.replace(",coercion", "")
    with pytest.raises(ValueError, match="missing column 'coercion'"):
        read_human_ratings("r.csv", [1], ratings_csv([], header))


def test_ratings_unknown_scenario_is_rejected_by_number():
    with pytest.raises(ValueError, match="unknown scenario 9"):
        read_human_ratings("r.csv", [1, 2], ratings_csv(["9,0,yellow,1,0,0,0,0,0"]))
    with pytest.raises(ValueError, match="unknown scenario 'x'"):
        read_human_ratings("r.csv", [1], ratings_csv(["x,0,yellow,1,0,0,0,0,0"]))


def test_ratings_unknown_robot_is_rejected():
    with pytest.raises(ValueError, match="unknown robot 'blue'"):
        read_human_ratings("r.csv", [1], ratings_csv(["1,0,blue,1,0,0,0,0,0"]))


def test_negative_ratings_are_refused_with_their_line():
    with pytest.raises(ValueError, match="r.csv line 3: a rating is negative"):
        read_human_ratings("r.csv", [1], ratings_csv(["1,0,yellow,1,0,0,0,0,0", "1,1,red,0,-1,0,0,0,0"]))


@pytest.mark.parametrize("encoding", ["utf-8-sig", "utf-16"])
def test_ratings_with_a_byte_order_mark_are_read(tmp_path, encoding):
    """Excel's "CSV UTF-8" starts with a BOM; its "Unicode text" is UTF-16."""
    path = tmp_path / "ratings.csv"
    path.write_bytes(ratings_csv(["1,0,yellow,1,0,0,0,0,0"]).encode(encoding))
    ratings = read_human_ratings(path, [1])
    assert ratings.scenario.tolist() == [1] and ratings.social[0, 0] == 1


def test_ratings_in_latin_1_are_refused_naming_the_file(tmp_path):
    path = tmp_path / "évaluations.csv"
    path.write_bytes(ratings_csv(["1,0,yellow,1,0,0,0,0,0"], HEADER + ",remarque").encode("utf-8")
                     + "1,1,red,1,0,0,0,0,0,très bien\n".encode("latin-1"))
    with pytest.raises(ValueError, match=f"{path}: not UTF-8 text .*save it as CSV UTF-8"):
        read_human_ratings(path, [1])


def test_huge_ratings_correlate_without_overflow(help_episode):
    import warnings

    run = fake_run(help_episode)
    rows = []
    for t in range(run.episodes[1].n_steps + 1):
        for k, robot in enumerate(("yellow", "red")):
            p = run.posteriors[1]["social_mdp"].social[t, k]
            rows.append(f"1,{t},{robot}," + ",".join(f"{x * 1e308:.6g}" for x in p))
    ratings = read_human_ratings("r.csv", [1, 2, 3], ratings_csv(rows))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy overflow warning fails the test
        r = human_correlations(run, ratings)["social_mdp"]
        steps, shares = human_posteriors(ratings, 1, 0)
    assert r["overall"] == pytest.approx(1.0, abs=1e-6)
    assert np.isfinite(shares).all() and np.allclose(shares.sum(axis=1), 1)


def test_correlation_with_humans_who_agree_and_who_disagree(help_episode):
    run = fake_run(help_episode)
    rows = []
    for n in (1, 2, 3):
        for t in range(run.episodes[n].n_steps + 1):
            for k, robot in enumerate(("yellow", "red")):
                p = run.posteriors[n]["social_mdp"].social[t, k]
                rows.append(f"{n},{t},{robot}," + ",".join(f"{x:.6f}" for x in p))
    same = read_human_ratings("r.csv", [1, 2, 3], ratings_csv(rows))
    r = human_correlations(run, same)["social_mdp"]
    assert r["overall"] == pytest.approx(1.0)
    assert r["cooperation"] == pytest.approx(1.0)
    flipped = read_human_ratings("r.csv", [1, 2, 3], ratings_csv(
        [",".join(row.split(",")[:3] + [f"{1 - float(x):.6f}" for x in row.split(",")[3:]]) for row in rows]))
    assert human_correlations(run, flipped)["social_mdp"]["overall"] == pytest.approx(-1.0)


def test_write_results_writes_tables_confusion_and_curves(help_episode, tmp_path):
    run = fake_run(help_episode)
    paths = write_results(run, tmp_path, curves=(1, 3))
    assert set(paths) >= {"table_md", "table_csv", "confusion_csv", "confusion_png", "curves_png"}
    assert paths["curves_png"].read_bytes()[:4] == b"\x89PNG"
    table = paths["table_md"].read_text()
    assert "| Social MDP (point estimates) (ours) | **1.000** | **0.500** | **0.500** |" in table
    assert "| Social MDP (paper) | 0.845 |" in table
    assert not list(tmp_path.glob("*.tmp*")), "a temporary file was left behind"


def test_parse_scenarios():
    assert parse_scenarios("1-3,7") == (1, 2, 3, 7)
    with pytest.raises(ValueError, match="73"):
        parse_scenarios("70-73")
    with pytest.raises(ValueError, match="'a-b'"):
        parse_scenarios("a-b")


def test_cli_parses_and_rejects_physical_without_files(tmp_path):
    parser = argparse.ArgumentParser()
    add_evaluate_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["evaluate", "--observers", "inverse_planning", "--physical",
                              "--out", str(tmp_path), "--scenarios", "1-2", "--workers", "2"])
    assert args.observers == ["inverse_planning"] and args.workers == 2
    with pytest.raises(ValueError, match="--trajectories"):
        args.func(args)


def _trajectory_doc(ep) -> dict:
    """A trajectory JSON document of ``ep`` as scenario 5, in the format trajectory files have."""
    from socialmdp.world.grid import ACTIONS
    from socialmdp.world.layout import AGENTS

    lay = ep.layout
    names = lay.entity_names

    def cells(c):
        return {n: list(lay.rowcol(x)) for n, x in zip(names, c, strict=True)}

    return {"schema_version": 1, "layout": {"name": "hand", "map": lay.render().splitlines()},
            "entities": list(names), "final_cells": cells(ep.cells[-1]),
            "scenario": {"number": 5, "yellow": {"goal": "axe->construction_site", "social": "cooperation"},
                         "red": {"goal": "log->tree", "social": "neutral"}},
            "steps": [{"t": t, "cells": cells(ep.cells[t]),
                       "actions": {a: ACTIONS[int(ep.actions[t, k])] for k, a in enumerate(AGENTS)}}
                      for t in range(ep.n_steps)]}


@pytest.mark.parametrize("workers", [1, 2])
def test_evaluate_trajectory_files_and_resume(help_episode, tmp_path, workers):
    """Trajectory JSON in, posteriors cached; a second run reads them back instead of recomputing."""
    from socialmdp.inference.experiments.evaluation import _posterior_path

    ep = help_episode
    doc = _trajectory_doc(ep)
    (tmp_path / "traj").mkdir()
    (tmp_path / "traj" / "s5.json").write_text(json.dumps(doc))
    episodes = load_trajectories(tmp_path / "traj")
    np.testing.assert_array_equal(episodes[5].cells, ep.cells)
    settings = EvaluationSettings(scenarios=(5,), observers=("inverse_planning",), observer_horizon=2)
    run = evaluate(settings, tmp_path / "out", episodes, source="physical", workers=workers)
    path = _posterior_path(tmp_path / "out", "physical", "inverse_planning", 5)
    assert path.is_file()
    mtime = path.stat().st_mtime_ns
    again = evaluate(settings, tmp_path / "out", episodes, source="physical")
    assert path.stat().st_mtime_ns == mtime
    np.testing.assert_array_equal(again.posteriors[5]["inverse_planning"].social,
                                  run.posteriors[5]["inverse_planning"].social)


def test_report_names_its_command_and_both_tables(help_episode, tmp_path):
    from socialmdp.inference.experiments.evaluation_report import COMMAND, write_report

    run = fake_run(help_episode)
    paths = write_results(run, tmp_path, tmp_path / "figures", curves=(1,))
    text = write_report(run, tmp_path / "EVALUATION.md", paths).read_text()
    assert text.splitlines()[0].startswith("# Evaluation")
    assert COMMAND in text.split("## Table II")[0]
    assert "| Social MDP (paper) | 0.845 | 0.851 | 0.471 | 0.651 | 0.814 | 0.726 | 0.831 | |" in text
    assert "a subset of 3 scenarios (1-3)" in text
    assert "](figures/curves_discrete.png)" in text


def test_report_keeps_the_marked_sections_other_writers_put_in_the_page(help_episode, tmp_path):
    from socialmdp.doc_sections import marked, marked_sections
    from socialmdp.inference.experiments.evaluation_report import write_report

    run = fake_run(help_episode)
    paths = write_results(run, tmp_path, tmp_path / "figures", curves=(1,))
    page = tmp_path / "EVALUATION.md"
    kept = marked("paper_videos", "## Against the paper's videos\n\nkept text")
    page.write_text("# old page\n\nold text, not marked\n\n" + kept)
    text = write_report(run, page, paths).read_text()
    assert marked_sections(text) == [kept] and "old text, not marked" not in text
    assert text.index("kept text") < text.index("## Table II")
    assert marked_sections(write_report(run, page, paths).read_text()) == [kept]    # once, not twice


def test_trajectory_ceiling_when_every_scenario_looks_the_same(help_episode):
    """All three fake scenarios share one trajectory: one reading per robot for all of them."""
    from socialmdp.inference.experiments.evaluation import trajectory_ceiling

    c = trajectory_ceiling(fake_run(help_episode))
    assert c["distinct"] == 1
    assert c["cooperation"] == pytest.approx(1 / 3)       # yellow: three labels tied once each
    assert c["conflict"] == pytest.approx(1 / 6)          # yellow 1/3, red 0 (red's majority is neutral)
    assert c["neutral"] == 1.0


def test_reward_ceiling_follows_table_one(help_episode):
    """At level 1 competition and conflict share -r(g_j); with Table I's N/A, exchange and neutral share
    xi = 0, while the default weak copy tells them apart."""
    from socialmdp.inference.experiments.evaluation import reward_ceiling

    run = fake_run(help_episode)
    for n, ep in run.episodes.items():
        run.episodes[n] = Episode(ep.layout, ep.cells, ep.actions, ep.truth, n, (1, 1))
    c = reward_ceiling(run)
    assert c["competition"] == 0.5 and c["cooperation"] == 1.0
    assert c["conflict"] == 0.5                            # level-1 conflict = competition
    assert c["neutral"] == 1.0                             # a level-1 exchanger holds n r(g~_j)
    from socialmdp.rewards import RewardParams

    assert reward_ceiling(run, RewardParams(level1_exchange="abort"))["neutral"] == 0.5   # N/A: xi = 0
    from dataclasses import replace

    from socialmdp.readings import reading

    aborting = replace(run, settings=replace(run.settings, trajectory=reading("level1-abort").config()))
    assert reward_ceiling(aborting)["neutral"] == 0.5      # the robots' own reading, when none is given


def test_the_replay_observer_replays_the_generators_planner():
    """The replay observer is only the generator's inverse with the generator's settings: it gets the
    trajectories' whole planner config (a reading's fields too, not the horizon alone), and its cache key
    changes with any of it."""
    from dataclasses import replace

    from socialmdp.inference.experiments.evaluation import make_observers
    from socialmdp.inference.observers.replay import ReplayObserver
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.readings import reading

    settings = EvaluationSettings(observers=("social_mdp_replay",), trajectory=PlannerConfig(horizon=4))
    (obs,) = make_observers(settings, None)
    assert isinstance(obs, ReplayObserver) and obs.config == settings.trajectory == settings.robots().planner
    assert obs.config.horizon == 4
    other = replace(settings, trajectory=PlannerConfig(horizon=5))
    assert settings.observer_key("social_mdp_replay") != other.observer_key("social_mdp_replay")
    shared = replace(settings, trajectory=reading("competition-shared-goal").config())
    (obs,) = make_observers(shared, None)
    assert obs.config.params.competition == "shared-goal"
    assert shared.observer_key("social_mdp_replay") != EvaluationSettings().observer_key("social_mdp_replay")


def test_the_model_based_observers_model_the_robots_planner_at_their_own_horizon():
    """The point-estimate and inverse-planning observers model the robots with the generating planner (a
    reading's rewards too), at the observers' horizon and tau; on the defaults that is the default planner."""
    from socialmdp.inference.observers.hypotheses import OBSERVER_HORIZON
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.readings import reading

    assert EvaluationSettings().observer_config() == PlannerConfig(horizon=OBSERVER_HORIZON, tau=2.0)
    shared = EvaluationSettings(trajectory=reading("competition-shared-goal").config(), observer_horizon=3)
    config = shared.observer_config()
    assert config.params.competition == "shared-goal" and config.horizon == 3 and config.tau == 2.0
    default = EvaluationSettings(observer_horizon=3)
    assert shared.observer_key("social_mdp") != default.observer_key("social_mdp")


def test_the_evaluation_generates_the_arrangements_with_its_object_margin():
    """`EvaluationSettings.object_margin` reaches the scenarios the evaluation runs, and a negative one is
    refused naming the field."""
    settings = EvaluationSettings(object_margin=1)
    assert settings.scenario(35).layout.object_margin == 1
    assert EvaluationSettings().scenario(35).layout.object_margin == 0
    with pytest.raises(ValueError, match="object_margin must be >= 0, got -1"):
        EvaluationSettings(object_margin=-1)


def test_a_posterior_of_one_object_margin_is_not_reused_for_another(help_episode):
    """The same cells and actions under an object margin are another episode to the observers' cache."""
    from dataclasses import replace

    from socialmdp.inference.experiments.evaluation import _episode_digest

    ringed = replace(help_episode, layout=help_episode.layout.with_object_margin(1))
    assert _episode_digest(ringed) != _episode_digest(help_episode)
    assert _episode_digest(replace(help_episode)) == _episode_digest(help_episode)


def test_report_carries_the_targets_it_is_given(help_episode, tmp_path):
    from socialmdp.inference.experiments.evaluation_report import write_report
    from socialmdp.inference.experiments.targets import targets, targets_section

    run = fake_run(help_episode)
    paths = write_results(run, tmp_path, tmp_path / "figures", curves=(1,))
    assert "## Targets" not in write_report(run, tmp_path / "A.md", paths).read_text()
    found = targets(table_ii(run), {"overall": 0.5, "distinct": 1.0}, len(run.episodes))
    text = write_report(run, tmp_path / "B.md", paths, targets=targets_section(found)).read_text()
    assert "## Targets (the interactions issue)" in text
    assert "| distinct trajectories | >= 70 of 72 | 1 of 3 | **no** |" in text


def test_model_based_observers_posteriors_are_keyed_by_the_planner_they_model_with(monkeypatch):
    """A cached Social MDP or inverse-planning posterior is not reused after a planner default changes (the
    observers model the robots with `PlannerConfig`'s defaults at their own horizon and tau)."""
    from socialmdp.inference.experiments import evaluation
    from socialmdp.inference.experiments.evaluation import make_observers
    from socialmdp.planning.nested import PlannerConfig

    settings = EvaluationSettings(observers=("social_mdp", "inverse_planning"))
    social, inverse = make_observers(settings, None)
    assert social.cache is inverse.cache and social.cache.config == settings.observer_config()
    before = {name: settings.observer_key(name) for name in settings.observers}
    changed = PlannerConfig(horizon=settings.observer_horizon, tau=settings.tau, pair_obstacles=False)
    monkeypatch.setattr(EvaluationSettings, "observer_config", lambda self: changed)
    for name in settings.observers:
        assert settings.observer_key(name) != before[name]
    assert evaluation.make_observers(settings, None)[0].cache.config == changed


@pytest.mark.parametrize("extra, says", [
    (["--trajectories", "{tmp}/files"], "carry their own layouts"),
    (["--layout", "{tmp}/map.txt"], "brings its own map"),
])
def test_evaluate_refuses_an_object_margin_with_maps_of_its_own(tmp_path, capsys, extra, says):
    from socialmdp.cli import main

    (tmp_path / "files").mkdir()
    argv = ["evaluate", "--object-margin", "1", "--out", str(tmp_path / "out"), "--no-targets"]
    assert main(argv + [a.format(tmp=tmp_path) for a in extra]) == 2
    err = capsys.readouterr().err
    assert "--object-margin 1" in err and says in err
    assert not (tmp_path / "out" / "runs").exists()


def test_evaluate_refuses_the_replay_observer_for_robots_told_each_others_type(tmp_path, capsys):
    from socialmdp.cli import main

    assert main(["evaluate", "--known-types", "--scenarios", "1", "--out", str(tmp_path / "out")]) == 2
    assert "social_mdp_replay" in capsys.readouterr().err
    assert not (tmp_path / "out" / "runs").exists()


def test_evaluate_with_a_reading_generates_and_replays_that_reading(tmp_path, monkeypatch):
    """`evaluate --reading NAME` runs the scenarios under the reading through the evaluation's own generator,
    and hands the replay observer the same planner (the settings object, not its horizon)."""
    from socialmdp.inference.cli import main as evaluate_main
    from socialmdp.inference.experiments import evaluation

    seen = []

    class Stop(Exception):
        pass

    def stop_at_evaluate(settings, *args, **kwargs):
        seen.append(settings)
        raise Stop                     # the settings are what is checked: nothing need run

    monkeypatch.setattr(evaluation, "evaluate", stop_at_evaluate)
    with pytest.raises(Stop):
        evaluate_main(["evaluate", "--reading", "competition-shared-goal", "--object-margin", "1",
                       "--scenarios", "3", "--out", str(tmp_path / "out"), "--no-targets"])
    (settings,) = seen
    assert settings.trajectory.params.competition == "shared-goal" and settings.object_margin == 1
    assert settings.robots().planner == settings.trajectory
    assert not (tmp_path / "out" / "runs").exists()            # nothing generated before `evaluate`


def test_also_levels_adds_the_social_mdp_row_scored_at_those_levels(help_episode, tmp_path, monkeypatch):
    """`--also-levels 2 1` scores the point-estimate observer again with those levels on the same episodes
    and returns its Table II row by label; without the flag, or without that observer, no row."""
    from types import SimpleNamespace

    from socialmdp.inference.cli import _other_levels_rows
    from socialmdp.inference.experiments import evaluation

    run = fake_run(help_episode)
    asked = []
    monkeypatch.setattr(evaluation, "evaluate", lambda settings, out, episodes, source, workers:
                        asked.append((settings.observer_levels, out, episodes)) or run)
    args = SimpleNamespace(also_levels=[2, 1], out=tmp_path, workers=1)
    rows = _other_levels_rows(args, run, "discrete")
    assert list(rows) == ["Social MDP, levels (2, 1)"]
    assert json.dumps(rows["Social MDP, levels (2, 1)"]) == json.dumps(table_ii(run)["social_mdp"])  # NaN too
    assert asked == [((2, 1), tmp_path / "levels_2_1", run.episodes)]
    assert _other_levels_rows(SimpleNamespace(also_levels=None), run, "discrete") == {}
    from dataclasses import replace

    no_social = replace(run, settings=replace(run.settings, observers=("cue_based",)))
    assert _other_levels_rows(args, no_social, "discrete") == {}


def test_episodes_of_another_planner_are_named(help_episode):
    """`planner_mismatches` lists the scenarios whose trajectory file recorded another planner than the one
    given (a reading's files scored as the default's), and leaves out those that record the same or none."""
    from dataclasses import asdict

    from socialmdp.inference.experiments.evaluation import planner_mismatches
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.readings import reading

    shared = reading("competition-shared-goal").config()
    episodes = {}
    for n, planner in ((1, PlannerConfig()), (2, shared), (3, None)):
        doc = _trajectory_doc(help_episode)
        if planner is not None:
            doc["settings"] = {"planner": asdict(planner), "seed": 0}
        episodes[n] = Episode.from_json(json.loads(json.dumps(doc)))
    assert episodes[2].planner["params"]["competition"] == "shared-goal" and episodes[3].planner is None
    assert planner_mismatches(episodes, PlannerConfig()) == [2]
    assert planner_mismatches(episodes, shared) == [1]


def test_evaluate_warns_when_its_files_were_made_by_another_planner(help_episode, tmp_path, capsys,
                                                                   monkeypatch):
    from dataclasses import asdict

    from socialmdp.inference.cli import main as evaluate_main
    from socialmdp.inference.experiments import evaluation
    from socialmdp.readings import reading

    class Stop(Exception):
        pass

    def stop(*args, **kwargs):
        raise Stop

    doc = {**_trajectory_doc(help_episode),
           "settings": {"planner": asdict(reading("competition-shared-goal").config())}}
    (tmp_path / "traj").mkdir()
    (tmp_path / "traj" / "s5.json").write_text(json.dumps(doc))
    monkeypatch.setattr(evaluation, "evaluate", stop)
    argv = ["evaluate", "--trajectories", str(tmp_path / "traj"), "--scenarios", "5", "--out",
            str(tmp_path / "out"), "--no-targets"]
    with pytest.raises(Stop):
        evaluate_main(argv)
    err = capsys.readouterr().err
    assert "1 trajectory file(s)" in err and "first: scenario 5" in err
    with pytest.raises(Stop):
        evaluate_main(argv + ["--reading", "competition-shared-goal"])
    assert "trajectory file" not in capsys.readouterr().err
