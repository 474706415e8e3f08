"""Choosing, per interaction, a scenario that shows it (`socialmdp.stimuli.selection`)."""

import json
from dataclasses import replace
from types import SimpleNamespace

import pytest

from socialmdp.cli import main
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import SocialGoal
from socialmdp.scenarios import paper_scenarios
from socialmdp.stimuli.selection import LABELS, candidates, pick, select_showing
from socialmdp.world import parse_layout

PAPER = paper_scenarios()


def test_candidates_hold_only_their_interaction_both_robots_first():
    assert [s.number for s in candidates("coercion", PAPER)] == [28, 64, 4, 30, 40, 66]
    assert [s.number for s in candidates("neutral", PAPER)] == [6, 42]
    for label in LABELS:
        for s in candidates(label, PAPER):
            assert {s.yellow.social.value, s.red.social.value} <= {label, "neutral"}


def test_an_exchange_needs_both_robots():
    assert [s.number for s in candidates("exchange", PAPER)] == [35, 71]


def test_an_unknown_label_is_refused_by_name():
    with pytest.raises(ValueError, match="'bargaining'"):
        candidates("bargaining", PAPER)


def _fakes(shows: dict[int, list[bool]], trajectory: dict[int, str]):
    """Episodes with the given trajectories and verdicts with the given outcomes, for `pick`."""
    from socialmdp.stimuli.selection import _key

    episodes = {_key(s): SimpleNamespace(behaviour_key=trajectory.get(s.number, str(s.number)).encode())
                for s in PAPER}
    judged = {s.number: [SimpleNamespace(shown=h) for h in shows.get(s.number, [])]
              for s in PAPER}
    return episodes, judged


def test_pick_takes_the_first_candidate_that_shows():
    ranked = {"coercion": candidates("coercion", PAPER)}
    episodes, judged = _fakes({28: [True, False], 64: [False, False], 4: [True], 30: [True]}, {})
    (choice,) = pick(["coercion"], ranked, episodes, judged)
    assert (choice.scenario.number, choice.shows) == (4, True)
    assert choice.tried == ((28, False, True), (64, False, True), (4, True, True))


def test_pick_takes_up_to_k_per_label_each_with_what_was_judged_since_the_last():
    ranked = {"coercion": candidates("coercion", PAPER)}
    episodes, judged = _fakes({28: [True, True], 64: [False, True], 4: [True], 30: [True]}, {})
    first, second = pick(["coercion"], ranked, episodes, judged, per_label=2)
    assert (first.scenario.number, second.scenario.number) == (28, 4)
    assert first.tried == ((28, True, True),) and second.tried == ((64, False, True), (4, True, True))
    only_40 = {28: [False], 64: [False], 4: [False], 30: [False], 40: [True], 66: [False]}
    (only,) = pick(["coercion"], ranked, *_fakes(only_40, {}), per_label=3)
    assert (only.scenario.number, only.shows) == (40, True)
    with pytest.raises(ValueError, match="per_label"):
        pick(["coercion"], ranked, episodes, judged, per_label=0)


def test_pick_skips_a_trajectory_already_chosen():
    ranked = {"neutral": candidates("neutral", PAPER), "cooperation": candidates("cooperation", PAPER)}
    # scenario 7 (both cooperate) is the same video as 6 (both neutral): 43 is taken instead
    episodes, judged = _fakes({7: [True, True], 43: [True, True]}, {7: "six", 6: "six"})
    neutral, cooperation = pick(["neutral", "cooperation"], ranked, episodes, judged)
    assert neutral.scenario.number == 6 and neutral.shows
    assert (cooperation.scenario.number, cooperation.shows) == (43, True)
    assert cooperation.tried == ((7, True, False), (43, True, True))
    assert "07 (repeats a chosen video), 43" in cooperation.line()


def test_when_every_candidate_repeats_a_chosen_video_the_first_is_kept_and_says_so():
    ranked = {"neutral": candidates("neutral", PAPER), "exchange": candidates("exchange", PAPER)}
    episodes, judged = _fakes({35: [True, True], 71: [True, True]}, {6: "same", 35: "same", 71: "same"})
    _, exchange = pick(["neutral", "exchange"], ranked, episodes, judged)
    assert (exchange.scenario.number, exchange.shows, exchange.repeats) == (35, False, True)
    assert "repeats a video chosen before" in exchange.line()


def test_when_nothing_shows_the_first_own_trajectory_is_kept_and_says_so():
    ranked = {"exchange": candidates("exchange", PAPER)}
    episodes, judged = _fakes({35: [True, False], 71: [False, True]}, {})
    (choice,) = pick(["exchange"], ranked, episodes, judged)
    assert (choice.scenario.number, choice.shows) == (35, False)
    assert "does NOT show" in choice.line()


# A world small enough to run, in the paper's kind of goals: yellow's bucket (the tree's) and red's axe (the
# construction site's, whose log already stands beside it) each two pushes from beside its landmark for the
# robot behind it.
TINY_MAP = """
T..BY...
........
.LC..AR.
"""
TINY = parse_layout(TINY_MAP, name="tiny")


def test_select_showing_runs_and_judges_real_episodes(tmp_path):
    scenarios = [replace(s, layout=TINY, levels=(1, 1)) for s in PAPER if s.number in (6, 7, 12, 14)]
    choices = select_showing(scenarios, PlannerConfig(horizon=2), steps=3, labels=("neutral", "cooperation"),
                             out=tmp_path)
    assert [c.label for c in choices] == ["neutral", "cooperation"]
    assert choices[0].scenario.number == 6 and choices[0].shows and choices[0].verdicts == ()
    cooperation = choices[1]
    assert cooperation.scenario.number in (7, 12)
    assert all(v.social is SocialGoal.COOPERATION for v in cooperation.verdicts) and cooperation.verdicts
    assert cooperation.shows == (all(v.holds for v in cooperation.verdicts) and not cooperation.repeats)
    assert any((tmp_path / "runs").iterdir())  # runs are cached for a second selection


def test_the_command_writes_the_selection(tmp_path, capsys):
    layout = tmp_path / "tiny.txt"
    layout.write_text(TINY_MAP.strip() + "\n")
    out = tmp_path / "sel"
    assert main(["select", "--scenarios", "6,12", "--layout", str(layout), "--levels", "1,1", "--steps", "2",
                 "--horizon", "2", "--labels", "neutral,cooperation", "--out", str(out)]) == 0
    record = json.loads((out / "selection.json").read_text())
    assert record["layouts"]["tiny"]["neutral"][0]["scenario"] == 6
    assert record["layouts"]["tiny"]["cooperation"][0]["scenario"] == 12
    assert record["settings"]["levels"] == [1, 1]
    printed = capsys.readouterr().out
    assert "neutral: scenario 06 shows" in printed
    render = f"socialmdp render --scenarios 6,12 --layout {layout} --yellow-level 1 --red-level 1 --steps 2"
    assert render in printed


def test_the_command_refuses_an_unknown_label(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["select", "--labels", "neutral,bargaining"])
    assert exit_.value.code == 2
    assert "--labels 'neutral,bargaining'" in capsys.readouterr().err


def test_the_command_chooses_on_random_layouts_and_counts_them(tmp_path, capsys):
    out = tmp_path / "sel"
    assert main(["select", "--random", "2", "--scenarios", "6,42", "--labels", "neutral", "--levels", "0,0",
                 "--steps", "1", "--horizon", "1", "--out", str(out)]) == 0
    record = json.loads((out / "selection.json").read_text())
    assert list(record["layouts"]) == ["random-0-0", "random-0-1"]
    assert all(layout["neutral"][0]["scenario"] == 6 for layout in record["layouts"].values())
    assert "| neutral | 2 / 2 |" in capsys.readouterr().out


def test_the_command_refuses_a_layout_with_random(tmp_path, capsys):
    assert main(["select", "--random", "2", "--layout", str(tmp_path / "map.txt")]) == 2
    assert "--layout or --random" in capsys.readouterr().err


def test_the_command_asks_for_k_per_label(tmp_path, capsys):
    layout = tmp_path / "tiny.txt"
    layout.write_text(TINY_MAP.strip() + "\n")
    out = tmp_path / "sel"
    assert main(["select", "--scenarios", "6,42", "--layout", str(layout), "--levels", "0,0", "--steps", "1",
                 "--horizon", "1", "--labels", "neutral", "--per-label", "2", "--out", str(out)]) == 0
    record = json.loads((out / "selection.json").read_text())
    chosen = record["layouts"]["tiny"]["neutral"]
    printed = capsys.readouterr().out
    assert "of 2 stimuli asked for show their label" in printed
    assert 1 <= len(chosen) <= 2 and chosen[0]["scenario"] == 6


def test_an_exchange_stimulus_needs_each_robot_to_push_the_others_object():
    """35 on random-0-12 passed the exchange signature by the partner's distance alone, each robot pushing
    only its own object: no exchange to see. The selection asks for the push (`Verdict.shown`)."""
    ranked = {"exchange": candidates("exchange", PAPER)}
    episodes, judged = _fakes({35: [True, True], 71: [True, True]}, {})
    robot = lambda pushes: SimpleNamespace(shown=pushes)  # noqa: E731
    judged[35] = [robot(False), robot(True)]
    judged[71] = [robot(True), robot(True)]
    (choice,) = pick(["exchange"], ranked, episodes, judged)
    assert (choice.scenario.number, choice.shows) == (71, True)
    assert choice.tried == ((35, False, True), (71, True, True))
