"""The 72 scenarios of the paper and scenario files."""

import pytest

from socialmdp.rewards import SocialGoal
from socialmdp.scenarios import load_scenario_file, paper_scenario, paper_scenarios


def test_72_in_the_papers_order():
    scenarios = paper_scenarios()
    assert [s.number for s in scenarios] == list(range(1, 73))
    assert all(not s.same_goal for s in scenarios[:36]) and all(s.same_goal for s in scenarios[36:])
    socials = list(SocialGoal)
    order = [SocialGoal.NONE, SocialGoal.COOPERATION, SocialGoal.CONFLICT, SocialGoal.COMPETITION,
             SocialGoal.COERCION, SocialGoal.EXCHANGE]
    assert set(socials) == set(order)
    for half in (0, 36):
        for block in range(6):
            six = scenarios[half + 6 * block: half + 6 * block + 6]
            assert {s.yellow.social for s in six} == {order[block]}
            red = [s.red.social for s in six]
            assert red == [order[1], order[2], order[3], order[4], order[5], order[0]]
    s35 = paper_scenario(35)
    assert s35.yellow.social is s35.red.social is SocialGoal.EXCHANGE
    assert s35.levels == (2, 2)
    assert s35.yellow.goal.label == "tree" and s35.red.goal.label == "construction_site"
    assert s35.red.goal.objects == ("axe", "log")


def test_levels_are_selectable_and_checked():
    assert paper_scenario(1).with_levels(1, 3).levels == (1, 3)
    with pytest.raises(ValueError, match="yellow level must be an integer from 0 to 4, got -1"):
        paper_scenario(1).with_levels(-1)
    with pytest.raises(ValueError, match="red level must be an integer from 0 to 4, got 99"):
        paper_scenario(1).with_levels(red=99)
    with pytest.raises(ValueError, match="between 1 and 72, got 73"):
        paper_scenario(73)


GOOD = """
name = "help at the tree"
layout = "small5"
steps = 12
[yellow]
goal = "axe->tree"
social = "cooperation"
level = 2
[red]
goal = "axe->construction_site"
"""


def test_scenario_file(tmp_path):
    path = tmp_path / "help.toml"
    path.write_text(GOOD)
    s = load_scenario_file(path)
    assert s.name == "help at the tree" and s.steps == 12 and s.levels == (2, 2)
    assert s.layout.name == "small5" and s.red.social is SocialGoal.NONE


def test_scenario_file_with_its_own_map(tmp_path):
    (tmp_path / "room.txt").write_text("Y..T\n.A..\n....\nC..R\n")
    path = tmp_path / "room.toml"
    path.write_text(GOOD.replace('"small5"', '"room.txt"'))
    assert load_scenario_file(path).layout.name == "room"


@pytest.mark.parametrize("old, new, words", [
    ('social = "cooperation"', 'social = "friendship"', ["[yellow]", "'social'", "'friendship'"]),
    ('goal = "axe->tree"', 'goal = "axe->moon"', ["'goal'", "'axe->moon'", "moon"]),
    ('goal = "axe->tree"', 'goal = "axe tree"', ["'goal'", "'axe tree'"]),
    ("level = 2", "level = -2", ["'level'", "-2"]),
    ("level = 2", 'level = "two"', ["'level'", "'two'"]),
    ("steps = 12", "steps = 0", ["'steps'", "0"]),
    ('layout = "small5"', 'layout = "atlantis"', ["'layout'", "'atlantis'"]),
    ('name = "help at the tree"', 'colour = "blue"', ["unknown field 'colour'"]),
])
def test_bad_scenario_files_name_field_and_value(tmp_path, old, new, words):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(old, new))
    with pytest.raises(ValueError) as err:
        load_scenario_file(path)
    for w in words:
        assert w in str(err.value), str(err.value)


def test_missing_section(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.split("[red]")[0])
    with pytest.raises(ValueError, match="missing field 'red'"):
        load_scenario_file(path)


def test_a_scenario_path_that_is_not_a_file_says_which(tmp_path):
    with pytest.raises(ValueError, match="scenario file '.*nope.toml' does not exist"):
        load_scenario_file(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match=f"scenario file '{tmp_path}' is not a file"):
        load_scenario_file(tmp_path)
