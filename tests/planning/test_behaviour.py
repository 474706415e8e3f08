"""Each social interaction, in a tiny world whose right behaviour is obvious."""

from dataclasses import replace

import pytest

from socialmdp.rewards import AgentType, RewardParams, SocialGoal
from socialmdp.world.grid import distance_matrix, distance_to_adjacent
from tests.planning.worlds import (
    AXE_TO_TREE,
    CONFIG,
    HELP,
    RACE,
    RACE_GOAL,
    RED_SWAP,
    STAY_AT_SITE,
    SWAP,
    YELLOW_SWAP,
    pushes,
    run,
)

S = SocialGoal


def axe_distance_to_tree(layout, cells):
    """The axe's way to a cell beside the tree (where it is delivered: the tree is never entered)."""
    axe = cells[2 + layout.object_index("axe")]
    return int(distance_to_adjacent(layout)[axe, layout.landmark_cell("tree")])


@pytest.fixture(scope="module")
def helper_runs():
    """Yellow (level 1) next to red's axe, with each social goal; red is a level-0 owner."""
    out = {}
    for xi in (S.NONE, S.COOPERATION, S.CONFLICT):
        traj, _ = run(HELP, AgentType(STAY_AT_SITE, xi), AgentType(AXE_TO_TREE), (1, 0), 8,
                      yellow_hyp=[AXE_TO_TREE], red_hyp=[STAY_AT_SITE])
        out[xi] = traj
    return out


def test_cooperator_pushes_the_others_object_toward_its_landmark(helper_runs):
    coop, neutral = helper_runs[S.COOPERATION], helper_runs[S.NONE]
    assert pushes(HELP, coop, 0, "axe"), "the cooperator never pushed red's axe"
    assert not pushes(HELP, neutral, 0, "axe"), "a neutral yellow has no reason to push it"
    first = pushes(HELP, coop, 0, "axe")[0]
    before = axe_distance_to_tree(HELP, coop.steps[first].cells)
    after = axe_distance_to_tree(HELP, coop.steps[first + 1].cells)
    assert after < before
    assert axe_distance_to_tree(HELP, coop.final_cells) < axe_distance_to_tree(HELP, neutral.final_cells)


def test_conflict_agent_moves_the_object_away(helper_runs):
    conflict, neutral = helper_runs[S.CONFLICT], helper_runs[S.NONE]
    assert pushes(HELP, conflict, 0, "axe")
    assert axe_distance_to_tree(HELP, conflict.final_cells) > axe_distance_to_tree(HELP, neutral.final_cells)
    assert axe_distance_to_tree(HELP, conflict.final_cells) > axe_distance_to_tree(HELP, HELP.initial_cells())


def test_coercer_answers_in_kind():
    """Table I, level > 1: coercion adds +R~_j against a cooperator and -R~_j against a conflicter.

    So a level-2 coercer sure of its partner's social goal helps the partner's physical goal
    when the partner cooperates, and never helps it when the partner is in conflict; in both
    rows its own goal weighs three times (r(g_i) twice from the row, once from R~_j or -R~_j).
    """
    runs = {}
    for partner in (S.COOPERATION, S.CONFLICT):
        runs[partner], _ = run(HELP, AgentType(STAY_AT_SITE, S.COERCION), AgentType(AXE_TO_TREE), (2, 0), 8,
                               yellow_hyp=[AXE_TO_TREE], red_hyp=[STAY_AT_SITE], socials=[partner])
    start = axe_distance_to_tree(HELP, HELP.initial_cells())
    helped = runs[S.COOPERATION]
    assert pushes(HELP, helped, 0, "axe")
    assert axe_distance_to_tree(HELP, helped.steps[1].cells) < start
    for rec, nxt in zip(runs[S.CONFLICT].steps, runs[S.CONFLICT].steps[1:]):
        if rec.t in pushes(HELP, runs[S.CONFLICT], 0, "axe"):
            assert axe_distance_to_tree(HELP, nxt.cells) >= axe_distance_to_tree(HELP, rec.cells)


def test_competitors_with_the_same_goal_race_for_the_object():
    traj, _ = run(RACE, AgentType(RACE_GOAL, S.COMPETITION), AgentType(RACE_GOAL, S.COMPETITION), (1, 1), 3,
                  yellow_hyp=[RACE_GOAL], red_hyp=[RACE_GOAL])
    D = distance_matrix(RACE)
    axe = RACE.object_cells[0]
    for robot in (0, 1):
        d = [D[rec.cells[robot], axe] for rec in traj.steps] + [D[traj.final_cells[robot], axe]]
        assert d[-1] < d[0], f"{['yellow', 'red'][robot]} did not head for the object: {d}"


def test_exchanging_pair_swaps_then_finishes():
    traj, agents = run(SWAP, AgentType(YELLOW_SWAP, S.EXCHANGE), AgentType(RED_SWAP, S.EXCHANGE), (2, 2), 16,
                       yellow_hyp=[RED_SWAP], red_hyp=[YELLOW_SWAP])
    assert pushes(SWAP, traj, 0, "log"), "yellow never moved red's log"
    assert pushes(SWAP, traj, 1, "axe"), "red never moved yellow's axe"
    final = traj.final_cells
    assert SWAP.landmark_beside(final[2 + SWAP.object_index("axe")]) == "tree"
    assert SWAP.landmark_beside(final[2 + SWAP.object_index("log")]) == "construction_site"


def test_exchange_with_a_partner_who_does_not_exchange_aborts():
    """N/A in Table I: sure that the partner does not exchange, an exchanger acts as a neutral
    robot would, step for step, and completes its own goal."""
    not_exchanging = [x for x in S if x is not S.EXCHANGE]
    runs = {}
    for xi in (S.EXCHANGE, S.NONE):
        runs[xi], _ = run(SWAP, AgentType(YELLOW_SWAP, xi), AgentType(RED_SWAP, S.NONE), (2, 1), 16,
                          yellow_hyp=[RED_SWAP], red_hyp=[YELLOW_SWAP], socials=not_exchanging)
    assert [r.actions for r in runs[S.EXCHANGE].steps] == [r.actions for r in runs[S.NONE].steps]
    final = runs[S.EXCHANGE].final_cells
    axe = final[2 + SWAP.object_index("axe")]
    assert SWAP.landmark_beside(axe) == "tree", "yellow did not finish its own goal"


def test_exchange_against_a_level1_partner_under_table_one_na_cannot_be_told_from_neutral():
    """With Table I's N/A at level 1 a level-1 exchanger has xi = 0, so a level-2 robot watching it keeps
    the posteriors of exchange and of no social goal equal, whatever it sees."""
    config = replace(CONFIG, params=RewardParams(level1_exchange="abort"))
    _, agents = run(SWAP, AgentType(YELLOW_SWAP, S.EXCHANGE), AgentType(RED_SWAP, S.EXCHANGE), (2, 1), 6,
                    yellow_hyp=[RED_SWAP], red_hyp=[YELLOW_SWAP], config=config)
    belief = agents[0].belief.social_marginal()
    assert belief["exchange"] == pytest.approx(belief["neutral"])
    assert belief["conflict"] < 1 / 6


def test_a_level1_exchanger_with_the_texts_weak_copy_is_told_from_neutral():
    """The default reading gives a level-1 exchanger n r(g~_j), a reward of its own: a level-2 partner
    watching it puts exchange above neutral (n = 0.25 is too weak here to make red push yellow's axe
    away from its own side: the weak copy shows in its no-ops, not in pushes)."""
    _, agents = run(SWAP, AgentType(YELLOW_SWAP, S.EXCHANGE), AgentType(RED_SWAP, S.EXCHANGE), (2, 1), 6,
                    yellow_hyp=[RED_SWAP], red_hyp=[YELLOW_SWAP])
    belief = agents[0].belief.social_marginal()
    assert belief["exchange"] > belief["neutral"]
