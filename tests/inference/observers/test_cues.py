"""The cue-based observer: disjoint training layouts, reproducible fits, causal and normalised outputs."""

from __future__ import annotations

import numpy as np
import pytest

from socialmdp.inference.observers.cue_training import TrainingSpec, random_layout, training_episodes
from socialmdp.inference.observers.cues import CUE_NAMES, CueModel, CueObserver, step_cues
from socialmdp.inference.observers.observer import Episode
from socialmdp.scenarios import paper_scenarios

TINY = TrainingSpec(n_episodes=8, steps=3, horizon=2, size=(6, 6), seed=3)


@pytest.fixture(scope="module")
def paper_layouts() -> tuple:
    """The paper's arrangements (building the 72 parses 29 maps: once per module)."""
    return tuple({s.layout for s in paper_scenarios()})


@pytest.fixture(scope="module")
def tiny_episodes(paper_layouts) -> list[Episode]:
    return training_episodes(TINY, exclude=paper_layouts)


def test_training_layouts_share_no_layout_with_the_test_scenarios(tiny_episodes, paper_layouts):
    test_maps = {layout.render() for layout in paper_layouts}
    train_maps = [ep.layout.render() for ep in tiny_episodes]
    assert len(set(train_maps)) == len(train_maps), "a training layout repeats"
    assert not test_maps & set(train_maps)


def test_training_redraws_a_layout_that_equals_an_excluded_one():
    rng = np.random.default_rng(TINY.seed)
    first = random_layout(rng, *TINY.size, n_walls=TINY.n_walls)
    eps = training_episodes(TrainingSpec(n_episodes=1, steps=1, horizon=1, size=TINY.size, seed=TINY.seed),
                            exclude=(first,))
    assert eps[0].layout.render() != first.render()


def test_same_seed_same_coefficients(tiny_episodes, paper_layouts):
    again = training_episodes(TINY, exclude=paper_layouts)
    a, b = CueModel(seed=0).fit(tiny_episodes), CueModel(seed=0).fit(again)
    for x, y in zip(a.coefficients(), b.coefficients(), strict=True):
        np.testing.assert_array_equal(x, y)
    other = CueModel(seed=0).fit(training_episodes(TrainingSpec(**{**TINY.__dict__, "seed": 4})))
    assert not np.array_equal(a.coefficients()[0], other.coefficients()[0])


def test_cue_posteriors_uniform_then_normalised_and_causal(tiny_episodes, help_episode):
    obs = CueObserver(CueModel().fit(tiny_episodes))
    p = obs.observe(help_episode)
    np.testing.assert_allclose(p.social[0], 1 / 6)
    np.testing.assert_allclose(p.goal[0], 1 / len(p.goals))
    np.testing.assert_allclose(p.social.sum(axis=2), 1.0, atol=1e-9)
    np.testing.assert_allclose(p.goal.sum(axis=2), 1.0, atol=1e-9)
    # a prefix of the episode (the same robots: the same goals considered) gets the same posteriors: no cue
    # looks ahead
    T = 6
    ep = help_episode
    short = Episode(ep.layout, ep.cells[:T + 1], ep.actions[:T], ep.truth)
    q = obs.observe(short)
    np.testing.assert_allclose(q.social, p.social[:T + 1])
    np.testing.assert_allclose(q.goal, p.goal[:T + 1])


def test_help_and_hinder_push_cues(help_episode):
    """Yellow's last push moves red's log beside red's landmark: a help push, no hinder push."""
    cues = step_cues(help_episode)
    help_, hinder = CUE_NAMES.index("k_helps_push"), CUE_NAMES.index("k_hinders_push")
    assert cues[-1, 0, help_] == 1 and cues[-1, 0, hinder] == 0
    assert cues[:, 1, help_].sum() == 0                 # red never pushed yellow's axe


def test_goal_cues_of_a_two_object_goal_count_pushes_of_either_object():
    """Yellow pushes the log toward the construction site (whose goal is the axe and the log), red the bucket
    toward the tree: each push counts for the goal it serves, and the construction site's distance falls."""
    from socialmdp.inference.observers.cues import GOAL_CUE_NAMES, goal_features
    from socialmdp.rewards import PhysicalGoal
    from socialmdp.world import parse_layout
    from socialmdp.world.transition import step

    layout = parse_layout("C.......T\n....A....\n.LY..RB..", name="landmarks")
    cells = np.array([layout.initial_cells(), step(layout, layout.initial_cells(), (3, 4))])   # left, right
    goals = (PhysicalGoal.of_landmark("construction_site"), PhysicalGoal.of_landmark("tree"))
    f = goal_features(Episode(layout, cells, np.array([[3, 4]])), goals)           # [T, robot, goal, cue]
    pushes = f[0, :, :, GOAL_CUE_NAMES.index("cum_pushes_toward")]
    assert pushes.tolist() == [[1, 0], [0, 1]]
    # yellow's distance from the site: the log's way 2 -> 1 plus the axe's 4, yellow beside the log throughout
    progress = f[0, 0, 0, GOAL_CUE_NAMES.index("cum_progress")] * (layout.height + layout.width)
    assert progress == pytest.approx(1.0)
