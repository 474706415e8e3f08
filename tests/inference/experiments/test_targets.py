"""The interactions issue's targets (`inference.experiments.targets`): each judged by its own rule, in the
report."""

from __future__ import annotations

from socialmdp.inference.experiments.targets import SignatureRates, signature_target, targets, targets_section

ROWS = {"social_mdp_replay": {"overall": 0.75, "physical": 1.0},
        "inverse_planning": {"overall": 0.33, "physical": 0.96},
        "cue_based": {"overall": 0.29, "physical": 0.89}}
CEILING = {"overall": 0.889, "distinct": 57.0}


def _by_name(found):
    return {t.name: t for t in found}


def test_each_target_is_judged_by_its_rule():
    found = _by_name(targets(ROWS, CEILING, 72))
    assert not found["distinct trajectories"].met and found["distinct trajectories"].measured == "57 of 72"
    assert found["Social MDP observer"].met
    assert found["ordering of the observers"].met
    moon = found["moonshot: Social MDP observer near the ceiling"]
    assert not moon.met and moon.measured == "0.139 below"


def test_the_observer_targets_fail_when_their_numbers_do():
    rows = {**ROWS, "social_mdp_replay": {"overall": 0.72, "physical": 1.0},
            "cue_based": {"overall": 0.40, "physical": 0.9}}
    found = _by_name(targets(rows, {"overall": 0.74, "distinct": 71.0}, 72))
    assert found["distinct trajectories"].met
    assert not found["Social MDP observer"].met                  # 0.72 < 0.726
    assert not found["ordering of the observers"].met            # the cue model above inverse planning
    assert found["moonshot: Social MDP observer near the ceiling"].met
    # a subset of the scenarios never meets a target stated on the 72
    assert not _by_name(targets(ROWS, {"overall": 0.9, "distinct": 70.0}, 71))["distinct trajectories"].met


def test_signature_targets_hold_per_interaction_not_overall():
    rates = {"cooperation": (23, 24), "conflict": (24, 24), "exchange": (21, 24), "all": (68, 72)}
    assert not signature_target(SignatureRates("the 72", rates), 0.9).met      # exchange 0.875
    assert signature_target(SignatureRates("random", rates), 0.8).met
    assert "exchange 21/24" in signature_target(SignatureRates("the 72", rates), 0.9).measured
    found = targets(ROWS, CEILING, 72, [SignatureRates("the 72", rates), SignatureRates("20 layouts", rates)])
    shown = targets_section(found, [SignatureRates("the 72", rates, 81.6)])
    assert "| signatures, the 72 | >= 90% per interaction |" in shown
    assert "| signatures, 20 layouts | >= 80% per interaction |" in shown
    assert shown.count("**no**") == 3                            # distinct, the 72's signatures, the moonshot
    assert "The signature runs of the 72 took 82 s (cached runs excluded)." in shown


def test_evaluate_measures_the_targets_only_on_the_set_they_are_stated_on():
    from types import SimpleNamespace

    from socialmdp.inference.cli import _paper_set

    paper = SimpleNamespace(layout=None, yellow_level=None, red_level=None, object_margin=0)
    run = SimpleNamespace(episodes=dict.fromkeys(range(1, 73)))
    assert _paper_set(run, "discrete", paper)
    assert not _paper_set(run, "physical", paper)                            # scored files, not run here
    assert not _paper_set(SimpleNamespace(episodes=dict.fromkeys(range(1, 4))), "discrete", paper)
    for other in ({"layout": "room.txt"}, {"yellow_level": 1}, {"red_level": 1}, {"object_margin": 1}):
        assert not _paper_set(run, "discrete", SimpleNamespace(**{**vars(paper), **other}))
