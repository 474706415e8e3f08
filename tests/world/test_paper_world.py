"""The paper's world as its videos show it: landmarks never entered, objects delivered beside them, goals
named by landmark, the 72 on their own arrangements, episodes until the work is done."""

from dataclasses import replace

import numpy as np
import pytest

from socialmdp.env.grid_world import run_discrete
from socialmdp.planning.nested import PlannerConfig
from socialmdp.rewards import (
    AgentType,
    PhysicalGoal,
    RewardParams,
    SocialGoal,
    default_goals,
    physical_reward,
)
from socialmdp.scenarios import PAPER_STEP_CAP, Scenario, arrangement, paper_scenario, paper_scenarios
from socialmdp.world import parse_layout, step
from socialmdp.world.arrangements import FRAME, OBJECT_ROWS, ROBOT_ROWS, template_arrangement
from socialmdp.world.grid import action_index

ROW = parse_layout("""
.....
.YAT.
..R..
C....
""")


def test_a_robot_never_enters_a_landmark_and_an_object_is_never_pushed_into_one():
    y, r, axe = ROW.initial_cells()
    right = action_index("right")
    # yellow pushes the axe toward the tree: the cell beyond is the tree, so nothing moves
    assert step(ROW, ROW.initial_cells(), (right, 0)) == (y, r, axe)
    walk = parse_layout("......\n.YT...\n...R..\n....A.\nC.....")
    assert step(walk, walk.initial_cells(), (right, 0)) == walk.initial_cells()


def test_an_object_beside_its_landmark_is_delivered():
    goal = PhysicalGoal("tree", "axe")
    cells = np.array([ROW.initial_cells()])
    assert goal.met(ROW, cells, 0).tolist() == [True]          # the axe stands next to the tree
    assert ROW.landmark_beside(ROW.initial_cells()[2]) == "tree"
    assert not PhysicalGoal("construction_site", "axe").met(ROW, cells, 0)[0]


def test_goals_named_by_landmark_name_its_objects():
    tree, site = PhysicalGoal.parse("tree"), PhysicalGoal.parse("construction_site")
    assert tree.objects == ("bucket",) and site.objects == ("axe", "log")
    assert PhysicalGoal.parse("log+axe->construction_site") == site
    assert site.label == "construction_site" and PhysicalGoal("tree", "axe").label == "axe->tree"
    assert PhysicalGoal.parse(site.label) == site
    assert [p.objects for p in site.parts] == [("axe",), ("log",)]
    with pytest.raises(ValueError, match="several objects"):
        _ = site.obj
    with pytest.raises(ValueError, match="garden"):
        PhysicalGoal.parse("garden")
    assert default_goals(arrangement("S1")) == (site, tree)


def test_a_two_object_goal_is_one_r_of_its_objects_ways_or_under_parts_the_sum_of_their_rs():
    layout = parse_layout("""
.......
.C.A...
..L....
.......
....Y.R
.....T.
""")
    cells = np.array([layout.initial_cells()])
    site = PhysicalGoal.of_landmark("construction_site")
    # the axe is one cell from (1, 2) beside the site, the log one from (2, 1)
    joint = physical_reward(layout, site, 0, cells, RewardParams())
    assert joint[0] == pytest.approx(1.25 * (1 - (1 + 1) / 5))                 # one d, 2 pushes left
    params = RewardParams(goal_distance="parts")
    total = physical_reward(layout, site, 0, cells, params)
    parts = sum(physical_reward(layout, p, 0, cells, params) for p in site.parts)
    assert total[0] == pytest.approx(parts[0])
    assert total[0] == pytest.approx(2 * 1.25 * (1 - 1 / 5))


def test_the_object_centric_distance_ignores_the_robot_and_the_agent_centric_counts_its_walk():
    layout = parse_layout("""
.......
.C.A...
.......
.......
......Y
R....T.
""")
    cells = np.array([layout.initial_cells()])
    axe = PhysicalGoal("construction_site", "axe")
    near = physical_reward(layout, axe, 0, cells, RewardParams(distance="object"))[0]
    far = physical_reward(layout, axe, 0, cells, RewardParams(distance="agent"))[0]
    assert near == pytest.approx(1.25 * (1 - 1 / 5))
    assert far == 0.0                                            # yellow is 5 steps from the side of the axe


def test_the_72_start_from_their_own_arrangements_with_the_sites_landmarks():
    scenarios = paper_scenarios()
    assert len(scenarios) == 72
    assert len({s.layout.render() for s in scenarios}) == 29
    s35 = scenarios[34]
    assert s35.layout.name == "S35" and (s35.layout.height, s35.layout.width) == (11, 11)
    assert s35.yellow == AgentType(PhysicalGoal.of_landmark("tree"), SocialGoal.EXCHANGE)
    assert s35.red.goal == PhysicalGoal.of_landmark("construction_site")
    assert all(s.until_done and s.steps == PAPER_STEP_CAP for s in scenarios)
    assert sum(s.same_goal for s in scenarios) == 36
    s52 = paper_scenario(52)
    assert s52.with_levels(yellow=1).layout.name == "S52_level1"
    assert s52.with_levels(yellow=1).with_levels(yellow=2).layout.name == "S52"
    assert paper_scenario(51).with_levels(yellow=1).layout.name == paper_scenario(51).layout.name


def test_an_episode_that_runs_until_done_ends_when_both_goals_are_met():
    layout = parse_layout("""
.......
.C.....
..A....
..Y....
.......
.....TR
.......
""")
    goal = PhysicalGoal("construction_site", "axe")
    both = Scenario(0, "one push", layout, AgentType(goal), AgentType(goal), (0, 0), steps=20,
                    until_done=True)
    trajectory = run_discrete(both, PlannerConfig())
    assert trajectory.ended == "done"
    assert len(trajectory.steps) == 1                            # yellow pushes the axe up, beside the site
    assert both.goals_met(trajectory.final_cells)
    forever = run_discrete(Scenario(0, "no end", layout, AgentType(goal), AgentType(goal), (0, 0), steps=3),
                           PlannerConfig())
    assert forever.ended == "steps" and len(forever.steps) == 3


def test_template_arrangements_keep_the_papers_frame_and_rows():
    a = template_arrangement(0, 4)
    assert a.render() == template_arrangement(0, 4).render()
    assert a.render() != template_arrangement(0, 5).render()
    rows = a.render().splitlines()
    for (r, c), symbol in FRAME.items():
        assert rows[r][c] == symbol.lower() if symbol != "#" else rows[r][c] == "#"
    assert all(a.rowcol(c)[0] in ROBOT_ROWS for c in a.agent_cells)
    assert all(a.rowcol(c)[0] in OBJECT_ROWS for c in a.object_cells)


def test_a_template_draw_whose_object_falls_on_a_robot_is_drawn_again():
    # row 8 is a robot row and an object row: seed 0's draw 23 put an object on yellow, which vanished
    for i in range(40):
        a = template_arrangement(0, i)
        assert len(a.agent_cells) == 2 and len(a.object_cells) == 3
        assert len(set(a.agent_cells) | set(a.object_cells)) == 5


AXE_AT_THE_EDGE = """
......
C.....
..L..A
.Y....
R.....
....T.
"""
"""The axe against the right edge: no push brings it to the construction site's side; the log is free."""


def test_an_episode_ends_once_what_is_left_of_the_work_is_beyond_reach():
    # the axe stands against the right edge: no push brings it to the construction site's side
    layout = parse_layout(AXE_AT_THE_EDGE)
    goal = PhysicalGoal("construction_site", "axe")
    stuck = Scenario(0, "stuck", layout, AgentType(goal), AgentType(goal), (0, 0), steps=20, until_done=True)
    assert stuck.work_over(layout.initial_cells()) and not stuck.goals_met(layout.initial_cells())
    trajectory = run_discrete(stuck, PlannerConfig())
    assert trajectory.ended == "impossible" and len(trajectory.steps) == 1
    log = PhysicalGoal("construction_site", "log")
    assert not Scenario(0, "open", layout, AgentType(log), AgentType(goal)).work_over(layout.initial_cells())


def test_under_one_d_per_goal_a_goal_with_a_part_beyond_reach_is_no_more_work():
    # the construction site's axe against the right edge, its log free: part by part the log is still
    # work; under one d for both (the default) r(g) stays 0 whatever the log does, so the episode ends
    layout = parse_layout(AXE_AT_THE_EDGE)
    site = PhysicalGoal.of_landmark("construction_site")
    both = Scenario(0, "site", layout, AgentType(site), AgentType(site), (0, 0), steps=20, until_done=True)
    cells = layout.initial_cells()
    assert not both.work_over(cells) and both.work_over(cells, whole_goals=True)
    assert run_discrete(both, PlannerConfig()).ended == "impossible"
    parts = PlannerConfig(params=replace(PlannerConfig().params, goal_distance="parts"))
    assert len(run_discrete(both, parts, steps=3).steps) == 3        # part by part the log is still work


RING = """
.......
.C...T.
.......
...YA..
.......
..R.L..
.......
"""
"""A 7 x 7 lattice for the object margin: the axe two cells from the right edge, the log two from the bottom
row."""


def test_with_an_object_margin_a_push_never_sends_an_object_onto_the_outer_ring_but_robots_walk_there():
    layout = parse_layout(RING, object_margin=1)
    right, down = action_index("right"), action_index("down")
    cells = layout.initial_cells()
    once = step(layout, cells, (right, 0))                   # the axe from column 4 to 5: inside the ring
    assert layout.rowcol(once[2]) == (3, 5)
    assert step(layout, once, (right, 0)) == once            # onto column 6, the outer ring: nothing moves
    free = parse_layout(RING)                                # without the margin the same push goes through
    assert free.rowcol(step(free, once, (right, 0))[2]) == (3, 6)
    assert layout.rowcol(step(layout, cells, (0, down))[1]) == (6, 2)    # red walks onto the bottom row
    # delivered beside a landmark means beside it inside the ring: the tree at (1, 5) has (2, 5), (1, 4)
    tree = layout.landmark_cell("tree")
    assert {layout.rowcol(c) for c in layout.object_beside(tree)} == {(2, 5), (1, 4)}
    assert {layout.rowcol(c) for c in layout.beside(tree)} == {(0, 5), (2, 5), (1, 4), (1, 6)}


def test_the_papers_arrangements_and_templates_keep_objects_off_the_outer_ring_when_asked_as_its_videos_do():
    from socialmdp.inference.experiments.paper_videos import paper_trajectories
    from socialmdp.world.arrangements import PAPER_OBJECT_MARGIN

    assert PAPER_OBJECT_MARGIN == 1 and paper_scenario(35).layout.object_margin == 0       # not the default
    assert all(paper_scenario(n, object_margin=1).layout.object_margin == 1 for n in (1, 35, 52, 63))
    assert template_arrangement(0, 3, object_margin=1).object_margin == 1
    on_ring = [key for key, states in paper_trajectories().items() for s in states
               for o in ("axe", "log", "bucket") if min(s[o]) == 0 or max(s[o]) == 10]
    assert on_ring == []                                     # the published half: never
    # S15 at level 1 (a competitor): by default ours push the bucket onto the outer ring and strand it there
    for margin, strands in ((1, False), (0, True)):
        scenario = paper_scenario(15, object_margin=margin).with_levels(yellow=1)
        run = run_discrete(scenario, PlannerConfig())
        layout = scenario.layout
        ring = layout.with_object_margin(1).object_layout.blocked_mask & ~layout.blocked_mask
        assert bool(ring[np.array(run.final_cells[2:])].any()) is strands, margin


def test_an_object_margin_is_refused_where_an_object_starts_in_it_or_it_is_not_a_count():
    with pytest.raises(ValueError, match=r"the log starts at row 5, column 4, within object_margin=2"):
        parse_layout(RING, name="ring", object_margin=2)
    with pytest.raises(ValueError, match=r"object_margin=-1 must be a whole number >= 0"):
        parse_layout(RING, object_margin=-1)
    with pytest.raises(ValueError, match=r"object_margin=True must be a whole number >= 0"):
        parse_layout(RING).with_object_margin(True)


def test_a_trajectory_says_its_object_margin_and_an_observer_reads_it_back(tmp_path):
    from socialmdp.inference.observers.observer import Episode
    from socialmdp.scenarios import load_scenario_file

    doc = run_discrete(paper_scenario(69, object_margin=1), PlannerConfig(), steps=2).to_dict()
    assert doc["layout"]["object_margin"] == 1
    assert Episode.from_json(doc).layout.object_margin == 1
    file = tmp_path / "s.toml"
    file.write_text('layout = "S69"\nobject_margin = 1\n[yellow]\ngoal = "tree"\n[red]\ngoal = "tree"\n')
    assert load_scenario_file(file).layout.object_margin == 1                  # a file may close the ring
    file.write_text('layout = "S69"\nobject_margin = "one"\n[yellow]\ngoal = "tree"\n[red]\ngoal = "tree"\n')
    with pytest.raises(ValueError, match="field 'object_margin' must be int"):
        load_scenario_file(file)
