"""Behaviour signatures: Table I's expectations, the measures on hand-made episodes, and the verdict rules."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.inference.experiments.signatures import (
    Effect,
    RobotMeasures,
    RunKey,
    Verdict,
    distinct_trajectories,
    expectation,
    judge,
    measure,
    mutual_exchanges,
    pushes,
    rates,
    runs_needed,
    verdicts,
)
from socialmdp.inference.observers.observer import Episode
from socialmdp.rewards import AgentType, PhysicalGoal, RewardParams, SocialGoal
from socialmdp.world import parse_layout
from socialmdp.world.transition import step

S = SocialGoal
# Yellow stands left of red's log; the log's landmark (construction site) is to its right.
MAP = """
T.......
.YL...C.
.......R
...A....
"""
LAYOUT = parse_layout(MAP, name="sig")
YELLOW_GOAL = PhysicalGoal("tree", "axe")
RED_GOAL = PhysicalGoal("construction_site", "log")
NOOP, UP, DOWN, LEFT, RIGHT = range(5)


def episode_on(layout, goals, actions, yellow=S.NONE, red=S.NONE):
    """Scenario 0 at levels 2/2 on ``layout``: joint ``actions`` stepped from the start, ``goals`` (yellow's,
    red's) with the social goals given."""
    cells = [layout.initial_cells()]
    for a in actions:
        cells.append(step(layout, cells[-1], a))
    truth = (AgentType(goals[0], yellow), AgentType(goals[1], red))
    return Episode(layout, np.array(cells), np.array(actions).reshape(-1, 2), truth, 0, (2, 2))


def episode(actions, yellow=S.NONE, red=S.NONE):
    return episode_on(LAYOUT, (YELLOW_GOAL, RED_GOAL), actions, yellow, red)


def test_expectations_follow_table_one():
    assert expectation(S.COOPERATION, S.CONFLICT, False, 2).partner is Effect.HELP
    assert expectation(S.CONFLICT, S.COOPERATION, False, 1).partner is Effect.HINDER
    # Competition answers a pleasant partner with help only when it can see social goals (level > 1).
    assert expectation(S.COMPETITION, S.COOPERATION, False, 1).partner is Effect.HINDER
    assert expectation(S.COMPETITION, S.COOPERATION, False, 2).partner is Effect.HELP
    assert expectation(S.COMPETITION, S.COERCION, True, 2).partner is Effect.HELP
    assert expectation(S.COMPETITION, S.COERCION, False, 2).partner is Effect.HINDER
    first = RewardParams(no_social_goal="level1")           # gap 1 read as the level-1 entry
    coercion = expectation(S.COERCION, S.NONE, False, 2, first)
    assert coercion.partner is Effect.NONE and coercion.own
    assert expectation(S.COMPETITION, S.NONE, False, 2, first).partner is Effect.HINDER
    for social in (S.COMPETITION, S.COERCION):             # the default: xi = 0, acts as when neutral
        gap = expectation(social, S.NONE, False, 2)
        assert gap.as_neutral and gap.partner is Effect.NONE and not gap.own
    assert expectation(S.COMPETITION, S.NONE, False, 1).partner is Effect.HINDER   # level 1 has no gap
    assert expectation(S.COERCION, S.CONFLICT, False, 2).partner is Effect.HINDER
    assert expectation(S.EXCHANGE, S.EXCHANGE, False, 2).partner is Effect.HELP
    assert expectation(S.EXCHANGE, S.EXCHANGE, False, 1).abort
    assert expectation(S.EXCHANGE, S.COOPERATION, False, 3).abort
    with pytest.raises(ValueError, match="neutral robot has no signature"):
        expectation(S.NONE, S.NONE, False, 2)


def test_a_push_is_credited_to_the_robot_that_took_the_objects_cell():
    ep = episode([(RIGHT, NOOP), (RIGHT, LEFT)])
    assert pushes(ep) == [(0, 0, 1, LAYOUT.cell(1, 3)), (1, 0, 1, LAYOUT.cell(1, 4))]


def test_pushing_the_partners_object_toward_its_landmark_counts_as_help():
    helped = measure(episode([(RIGHT, NOOP), (RIGHT, NOOP)], yellow=S.COOPERATION), 0)
    idle = measure(episode([(NOOP, NOOP), (NOOP, NOOP)]), 0)
    assert (helped.helps, helped.hinders) == (2, 0)
    assert helped.partner_distance < idle.partner_distance
    assert not helped.partner_delivered


def test_pushing_it_away_counts_as_hindrance():
    # Yellow walks round the log and pushes it left, away from the construction site.
    acts = [(UP, NOOP), (RIGHT, NOOP), (RIGHT, NOOP), (DOWN, NOOP), (LEFT, NOOP)]
    m = measure(episode(acts, yellow=S.CONFLICT), 0)
    assert (m.helps, m.hinders) == (0, 1)


def measures(partner, own=100, helps=0, hinders=0):
    return RobotMeasures(own, partner, helps, hinders, False, False)


def test_the_rules_demand_a_difference_from_the_neutral_run():
    neutral = measures(50)
    help_, hinder = expectation(S.COOPERATION, S.NONE, False, 2), expectation(S.CONFLICT, S.NONE, False, 2)
    assert judge(help_, measures(40), neutral) and not judge(help_, neutral, neutral)
    assert judge(help_, measures(50, helps=1), neutral)
    assert judge(hinder, measures(60), neutral) and not judge(hinder, measures(40), neutral)
    insist = expectation(S.COERCION, S.NONE, False, 1)
    assert judge(insist, measures(50, own=90), neutral) and not judge(insist, neutral, neutral)
    abort = expectation(S.EXCHANGE, S.NONE, False, 2)
    assert judge(abort, measures(50, own=105), neutral) and not judge(abort, measures(50, own=130), neutral)


def test_runs_needed_adds_each_counterpart_once():
    y, r = AgentType(YELLOW_GOAL, S.EXCHANGE), AgentType(RED_GOAL, S.EXCHANGE)
    keys = runs_needed([RunKey(LAYOUT, y, r, (2, 2)), RunKey(LAYOUT, y, AgentType(RED_GOAL), (2, 2))])
    assert len(keys) == 4                      # (x, x), (n, x), (x, n), and the second case's (n, n)
    assert RunKey(LAYOUT, AgentType(YELLOW_GOAL), AgentType(RED_GOAL), (2, 2)) in keys


def test_verdicts_and_rates_from_episodes():
    coop = RunKey(LAYOUT, AgentType(YELLOW_GOAL, S.COOPERATION), AgentType(RED_GOAL), (2, 2))
    neutral = RunKey(LAYOUT, AgentType(YELLOW_GOAL), AgentType(RED_GOAL), (2, 2))
    episodes = {coop: episode([(RIGHT, NOOP)] * 2, yellow=S.COOPERATION),
                neutral: episode([(NOOP, NOOP)] * 2)}
    (v,) = verdicts([("c", coop)], episodes)
    assert v.robot == "yellow" and v.holds and not v.identical and v.helps == 2
    assert rates([v]) == {"cooperation": (1, 1), "all": (1, 1)}
    assert distinct_trajectories(episodes.values()) == 2


def test_a_cooperator_in_a_tiny_world_shows_its_signature():
    """End to end: the planner's cooperator helps where helping is obvious, and the verdict sees it."""
    from tests.planning.worlds import AXE_TO_TREE, HELP, STAY_AT_SITE, run

    eps = {}
    for xi in (S.NONE, S.COOPERATION):
        traj, _ = run(HELP, AgentType(STAY_AT_SITE, xi), AgentType(AXE_TO_TREE), (1, 0), 8,
                      yellow_hyp=[AXE_TO_TREE], red_hyp=[STAY_AT_SITE])
        eps[RunKey(HELP, AgentType(STAY_AT_SITE, xi), AgentType(AXE_TO_TREE), (1, 0))] = \
            Episode.from_trajectory(traj, HELP)
    case = RunKey(HELP, AgentType(STAY_AT_SITE, S.COOPERATION), AgentType(AXE_TO_TREE), (1, 0))
    (v,) = verdicts([("help", case)], eps)
    assert v.holds and v.d_partner < 0 and v.helps >= 1


def test_the_report_names_the_cases_that_froze():
    from socialmdp.inference.experiments.signature_report import freeze_runs, frozen_labels, report

    waiting = RunKey(LAYOUT, AgentType(YELLOW_GOAL, S.COOPERATION), AgentType(RED_GOAL), (2, 2))
    moving = RunKey(LAYOUT, AgentType(YELLOW_GOAL), AgentType(RED_GOAL), (2, 2))
    episodes = {waiting: episode([(NOOP, NOOP)] * 6, yellow=S.COOPERATION),
                moving: episode([(RIGHT, NOOP), (NOOP, LEFT)] * 3)}
    cases = [("w", waiting), ("m", moving)]
    assert frozen_labels(cases, episodes) == ["w"]
    text = report([], [("w", episodes[waiting]), ("m", episodes[moving])], "t", {},
                  freeze_runs(cases, episodes))
    assert "Episodes with a freeze" in text and "1 of 2 (w)." in text
    assert "Episodes with blocking" in text and "counted apart): 0 of 2." in text
    assert "share one trajectory" not in text


def test_a_wait_for_a_hinderer_is_reported_as_blocking_and_a_loop_as_a_cycle():
    from socialmdp.inference.experiments.signature_report import (
        freeze_runs,
        frozen_labels,
        labels_with,
        report,
    )

    # Both robots wait six steps (yellow's axe cannot reach the tree: only red's goal is open). Yellow a
    # conflicter: red's wait is blocking; yellow a cooperator: a freeze; a competitor: blocking again.
    waits = [(NOOP, NOOP)] * 6
    keys = {label: RunKey(LAYOUT, AgentType(YELLOW_GOAL, ys), AgentType(RED_GOAL, rs), (2, 2))
            for label, ys, rs in (("c", S.CONFLICT, S.NONE), ("k", S.COOPERATION, S.NONE),
                                  ("b", S.COMPETITION, S.COERCION))}
    episodes = {key: episode(waits, key.yellow.social, key.red.social) for key in keys.values()}
    # yellow walks round a square (left of the log, no push) twice: a loop of four joint states, red's
    # goal undone all the while
    square = RunKey(LAYOUT, AgentType(YELLOW_GOAL), AgentType(RED_GOAL), (2, 2))
    episodes[square] = episode([(DOWN, NOOP), (LEFT, NOOP), (UP, NOOP), (RIGHT, NOOP)] * 2)
    cases = [*keys.items(), ("s", square)]
    runs = freeze_runs(cases, episodes)
    assert [(f.robot, f.category) for f in runs["c"]] == [(1, "blocking")]
    assert [(f.robot, f.kind, f.period) for f in runs["s"]] == [(1, "cycle", 4)]
    assert frozen_labels(cases, episodes) == ["k", "s"]
    assert labels_with(runs, "blocking") == ["c", "b"] and labels_with(runs, kind="cycle") == ["s"]
    text = report([], [(label, episodes[key]) for label, key in cases], "t", {}, runs)
    assert "2 of 4 (k, s); 1 of them go round a loop (s)." in text
    assert "counted apart): 2 of 4 (c, b)." in text


def test_the_report_names_the_cases_that_share_a_trajectory():
    from socialmdp.inference.experiments.signature_report import report
    from socialmdp.inference.experiments.signatures import shared_trajectories

    a, b, c = (episode([(RIGHT, NOOP)] * 3), episode([(RIGHT, NOOP)] * 3, yellow=S.COOPERATION),
               episode([(NOOP, LEFT)] * 3))
    labelled = [("01", a), ("02", c), ("07", b)]
    assert shared_trajectories(labelled) == [("01", "07")]
    assert "Distinct trajectories: 2 of 3. Cases that share one trajectory: 01 = 07." in \
        report([], labelled, "t", {})


def test_known_types_tell_each_robot_the_others_true_type():
    from socialmdp.planning.agent import make_agents
    from socialmdp.planning.nested import PlannerConfig

    y, r = AgentType(YELLOW_GOAL, S.EXCHANGE), AgentType(RED_GOAL, S.CONFLICT)
    yellow, red = make_agents(LAYOUT, y, r, (2, 2), PlannerConfig(known_types=True))
    assert yellow.belief.hypotheses == [r] and red.belief.hypotheses == [y]
    default = make_agents(LAYOUT, y, r, (2, 2))[0]
    assert len(default.belief.hypotheses) == 4 * 6          # 2 objects x 2 landmarks, 6 social goals


def test_known_type_runs_are_cached_apart_from_the_models_runs():
    from socialmdp.inference.experiments.signature_runs import key_scenario
    from socialmdp.planning.nested import PlannerConfig
    from socialmdp.run_store import RunStore
    from socialmdp.settings import Settings

    scenario = key_scenario(RunKey(LAYOUT, AgentType(YELLOW_GOAL), AgentType(RED_GOAL), (2, 2)), 30)
    store = RunStore("runs")
    assert store.path(scenario, Settings()) != store.path(scenario, Settings(PlannerConfig(known_types=True)))


def test_a_failing_verdict_says_which_rule_fails_and_which_way():
    from socialmdp.inference.experiments.signature_report import why_table
    from socialmdp.inference.experiments.signatures import failed_rules

    neutral = RobotMeasures(own_distance=100, partner_distance=50, helps=0, hinders=0, own_delivered=False,
                            partner_delivered=False)
    worse_both = replace(neutral, own_distance=120, partner_distance=60)
    help_ = expectation(S.COOPERATION, S.NONE, False, 2)
    coerce = expectation(S.COERCION, S.CONFLICT, False, 2)      # hinder and own goal
    assert failed_rules(help_, worse_both, neutral) == ("help",)
    assert failed_rules(coerce, worse_both, neutral) == ("own",)
    assert failed_rules(coerce, replace(neutral, partner_distance=40), neutral) == ("hinder",)
    assert failed_rules(help_, replace(neutral, partner_distance=40), neutral) == ()
    as_neutral = expectation(S.COMPETITION, S.NONE, False, 2)   # xi = 0: no more pushes either way
    assert failed_rules(as_neutral, worse_both, neutral) == ()
    assert failed_rules(as_neutral, replace(neutral, hinders=2), neutral) == ("as-neutral",)
    assert failed_rules(as_neutral, replace(neutral, helps=1), neutral) == ("as-neutral",)

    def verdict(exp, run, social, identical=False):
        rules = failed_rules(exp, run, neutral)
        return Verdict(label="1", robot="red", social=social, partner=S.NONE, level=2, same_goal=False,
                       expected=exp, d_own=run.own_distance - 100, d_partner=run.partner_distance - 50,
                       helps=run.helps, hinders=run.hinders, helps_neutral=0, hinders_neutral=0,
                       identical=identical, holds=not rules, failed=rules)

    helped = replace(neutral, partner_distance=40)
    found = [verdict(help_, worse_both, S.COOPERATION),
             verdict(help_, neutral, S.COOPERATION, identical=True),
             verdict(coerce, worse_both, S.COERCION), verdict(help_, helped, S.COOPERATION)]
    assert [v.why_not for v in found] == ["set the partner back", "acts as when neutral", "own goal farther",
                                          ""]
    table = why_table(found)
    assert "| cooperation | 2 | set the partner back 1, acts as when neutral 1 |" in table
    assert "| coercion | 1 | own goal farther 1 |" in table


def test_a_paired_comparison_counts_robots_gained_and_lost_with_a_sign_test(tmp_path):
    from socialmdp.atomic import write_csv_atomic
    from socialmdp.inference.experiments.signature_report import (
        paired_comparison,
        read_verdicts,
        verdict_rows,
    )

    def verdict(label, holds, social=S.COOPERATION):
        exp = expectation(social, S.NONE, False, 2)
        return Verdict(label=label, robot="red", social=social, partner=S.NONE, level=2, same_goal=False,
                       expected=exp, d_own=0, d_partner=-1 if holds else 1, helps=0, hinders=0,
                       helps_neutral=0, hinders_neutral=0, identical=False, holds=holds,
                       failed=() if holds else ("help",))

    before = [verdict(str(i), i < 2) for i in range(10)]          # 2 of 10 hold
    after = [verdict(str(i), i >= 2) for i in range(10)]          # 8 gained, 2 lost
    write_csv_atomic(tmp_path / "before.csv", verdict_rows(before))
    table = paired_comparison(after + [verdict("new", True)], read_verdicts(tmp_path / "before.csv"))
    assert "| cooperation | 8 | 2 | 0 | 0.109 |" in table             # binomial(8 of 10), two-sided
    assert "| all | 8 | 2 | 0 | 0.109 |" in table
    assert "1 robots of this run are not in the earlier one" in table
    with pytest.raises(ValueError, match="none of this run's robots"):
        paired_comparison([verdict("other", True)], read_verdicts(tmp_path / "before.csv"))


def test_a_mutual_exchange_is_seen_only_where_each_robot_pushes_the_others_object():
    from socialmdp.inference.experiments.signature_report import mutual_exchange_line, verdict_rows

    def verdict(label, robot, social, helps, same_goal=False):
        exp = expectation(social, S.EXCHANGE, same_goal, 2)
        return Verdict(label=label, robot=robot, social=social, partner=S.EXCHANGE, level=2,
                       same_goal=same_goal, expected=exp, d_own=0, d_partner=-3, helps=helps, hinders=0,
                       helps_neutral=0, hinders_neutral=0, identical=False, holds=True)

    found = [verdict("35", "yellow", S.EXCHANGE, 0), verdict("35", "red", S.EXCHANGE, 2),   # one-sided
             verdict("71", "yellow", S.EXCHANGE, 1), verdict("71", "red", S.EXCHANGE, 3),   # mutual
             verdict("5", "red", S.EXCHANGE, 4)]                                          # a lone exchanger
    assert mutual_exchanges(found) == (["35", "71"], ["71"])
    assert not found[0].acts_visibly and found[1].acts_visibly
    assert not found[0].shown and found[1].shown
    assert [(r["holds"], r["shown"]) for r in verdict_rows(found[:2])] == [(1, 0), (1, 1)]
    assert verdict("1", "red", S.COOPERATION, 0).acts_visibly          # no visible act asked of cooperation
    assert mutual_exchange_line(found) == (
        "Mutual exchanges (both robots exchange): 2 cases (35, 71); in 1 each robot pushes an object of the "
        "other's goal toward the other's landmark (71).")
    assert mutual_exchange_line(found[4:]) == "Mutual exchanges: no case has two exchangers."
    # one goal for both: pushing the shared bucket toward the shared landmark is no exchange
    shared = [verdict("72", "yellow", S.EXCHANGE, 5, same_goal=True),
              verdict("72", "red", S.EXCHANGE, 4, same_goal=True)]
    assert mutual_exchanges(shared) == (["72"], [])


def test_random_cases_with_partners_of_the_same_interaction_keep_the_draws():
    from socialmdp.inference.experiments.signature_runs import random_cases
    from socialmdp.world.layout import builtin_layout

    layouts = [builtin_layout("default")] * 5
    drawn = random_cases(layouts, 2, (2, 2), seed=3)
    same = random_cases(layouts, 2, (2, 2), seed=3, partners="same")
    assert [label for label, _ in drawn] == [label for label, _ in same]
    for (_, d), (_, s) in zip(drawn, same):
        assert (d.yellow, d.red.goal) == (s.yellow, s.red.goal)        # the same draws
        assert s.red.social is s.yellow.social
    assert any(d.red.social is not d.yellow.social for _, d in drawn)
    assert sum(s.yellow.social is S.EXCHANGE for _, s in same) == 2     # 10 cases, 5 interactions
    with pytest.raises(ValueError, match="partners.*'mirror'"):
        random_cases(layouts, 2, (2, 2), partners="mirror")


# ----- the paper's kind of goals: a landmark and its objects, delivered beside it ------------------------
# Yellow wants the tree's bucket, red the construction site's axe and log. Yellow stands right of the log,
# red left of the bucket: a push left by yellow brings red's log toward the construction site, a push right
# by red brings yellow's bucket toward the tree.
PAPER_MAP = """
C.......T
....A....
.LY..RB..
"""
PAPER_LAYOUT = parse_layout(PAPER_MAP, name="landmarks")
TREE, SITE = PhysicalGoal.of_landmark("tree"), PhysicalGoal.of_landmark("construction_site")


def paper_episode(actions, yellow=S.NONE, red=S.NONE):
    return episode_on(PAPER_LAYOUT, (TREE, SITE), actions, yellow, red)


def test_the_distance_from_a_two_object_goal_is_the_work_left():
    from socialmdp.inference.observers.goal_distances import object_ways, work_left

    start = np.array([PAPER_LAYOUT.initial_cells()])
    # the log is 2 steps from beside the construction site, the axe 4; red stands 1 step from the axe's side
    assert object_ways(PAPER_LAYOUT, SITE, start).tolist() == [[4, 2]]           # (axe, log)
    assert work_left(PAPER_LAYOUT, SITE, 1, start).tolist() == [2 + 4 + 1]
    # the bucket is 3 from beside the tree; yellow needs 3 steps to stand next to it (at (2, 5))
    assert work_left(PAPER_LAYOUT, TREE, 0, start).tolist() == [3 + 3]
    # with the log delivered (beside the site, at (1, 0)) only the axe is left
    done_log = start.copy()
    done_log[0, 2 + PAPER_LAYOUT.object_index("log")] = PAPER_LAYOUT.cell(1, 0)
    assert work_left(PAPER_LAYOUT, SITE, 1, done_log).tolist() == [4 + 1]
    assert not SITE.met(PAPER_LAYOUT, done_log, 1)[0]


def test_an_exchange_of_landmark_goals_is_each_robot_pushing_an_object_of_the_others_goal():
    both = paper_episode([(LEFT, RIGHT)], yellow=S.EXCHANGE, red=S.EXCHANGE)
    assert [(m.helps, m.hinders) for m in (measure(both, 0), measure(both, 1))] == [(1, 0), (1, 0)]
    runs = {RunKey(PAPER_LAYOUT, AgentType(TREE, S.EXCHANGE), AgentType(SITE, S.EXCHANGE), (2, 2)): both,
            # each counterpart: that robot neutral and idle, the other exchanging as before
            RunKey(PAPER_LAYOUT, AgentType(TREE), AgentType(SITE, S.EXCHANGE), (2, 2)):
                paper_episode([(NOOP, RIGHT)], red=S.EXCHANGE),
            RunKey(PAPER_LAYOUT, AgentType(TREE, S.EXCHANGE), AgentType(SITE), (2, 2)):
                paper_episode([(LEFT, NOOP)], yellow=S.EXCHANGE)}
    found = verdicts([("x", next(iter(runs)))], runs)
    # red is one step nearer its goal (the log's way fell by one); yellow is not: the bucket came one step
    # nearer the tree and one step farther from yellow. Both helps hold by the push (docs/SIGNATURES.md).
    assert [(v.robot, v.holds, v.helps, v.d_partner) for v in found] == \
        [("yellow", True, 1, -1), ("red", True, 1, 0)]
    assert mutual_exchanges(found) == (["x"], ["x"])
    # pushing its own object is no help: red pushes the axe toward its own construction site
    from socialmdp.inference.experiments.signatures import push_counts

    own = paper_episode([(NOOP, UP), (NOOP, LEFT)], red=S.EXCHANGE)
    assert push_counts(own, 1, SITE) == (1, 0)
    assert (measure(own, 1).helps, measure(own, 1).hinders) == (0, 0)


def test_pushing_an_object_of_the_partners_goal_away_is_hindrance():
    # yellow walks round the log and pushes it right, away from the construction site
    m = measure(paper_episode([(UP, NOOP), (LEFT, NOOP), (LEFT, NOOP), (DOWN, NOOP), (RIGHT, NOOP)],
                              yellow=S.CONFLICT), 0)
    assert (m.helps, m.hinders) == (0, 1)


def test_a_partner_stopped_by_the_robot_is_blocked_and_a_wall_is_not():
    from socialmdp.inference.experiments.signatures import blocks

    # yellow walks right to (2, 4); red's move left into it fails: one block; red's move down (off the
    # grid) fails too, but not because of yellow
    ep = paper_episode([(RIGHT, NOOP), (RIGHT, NOOP), (NOOP, LEFT), (NOOP, DOWN)], yellow=S.CONFLICT)
    assert (ep.cells[4, 1] == ep.cells[2, 1]).all()
    assert blocks(ep, 0) == 1 and blocks(ep, 1) == 0
    assert measure(ep, 0).blocks == 1
    # a push that fails because the robot stands beyond the object is a block too: yellow goes round by
    # the top row to (2, 7), and red's push of the bucket into it fails
    ep = paper_episode([(UP, NOOP)] * 2 + [(RIGHT, NOOP)] * 5 + [(DOWN, NOOP)] * 2 + [(NOOP, RIGHT)])
    assert PAPER_LAYOUT.rowcol(int(ep.cells[-2, 0])) == (2, 7) and (ep.cells[-1] == ep.cells[-2]).all()
    assert blocks(ep, 0) == 1


def test_blocking_alone_is_hindrance():
    hinder = expectation(S.CONFLICT, S.NONE, False, 2)
    neutral = measures(50)
    assert not judge(hinder, measures(50), neutral)
    assert judge(hinder, replace(measures(50), blocks=2), neutral)


def test_a_goal_of_two_objects_is_delivered_when_both_stand_beside_its_landmark():
    start = np.array(PAPER_LAYOUT.initial_cells())
    log, axe = (2 + PAPER_LAYOUT.object_index(o) for o in ("log", "axe"))
    one = start.copy()
    one[log] = PAPER_LAYOUT.cell(1, 0)                      # beside the construction site
    both = one.copy()
    both[axe] = PAPER_LAYOUT.cell(0, 1)
    truth = (AgentType(TREE), AgentType(SITE))
    delivered = [measure(Episode(PAPER_LAYOUT, np.stack([start, end]), np.zeros((1, 2), int), truth), 1)
                 .own_delivered for end in (one, both)]
    assert delivered == [False, True]


def test_signatures_run_the_paper_scenarios_with_the_object_margin_asked_for(tmp_path):
    import json

    from socialmdp.cli import main

    assert main(["signatures", "--scenarios", "69", "--steps", "2", "--object-margin", "1", "--workers", "1",
                 "--out", str(tmp_path / "out")]) == 0
    runs = list((tmp_path / "out" / "runs").glob("*.json"))
    assert runs                                                     # the case and its neutral counterparts
    assert {json.loads(r.read_text())["trajectory"]["layout"]["object_margin"] for r in runs} == {1}


def test_signatures_refuse_an_object_margin_for_random_layouts(tmp_path, capsys):
    from socialmdp.cli import main

    assert main(["signatures", "--random", "1", "--object-margin", "1", "--out", str(tmp_path / "out")]) == 2
    assert "--object-margin 1" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
