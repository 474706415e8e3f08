"""Named readings (`socialmdp.readings`): one registry entry each, reached by ``--reading``; the flags."""

import re
from pathlib import Path

import pytest

from socialmdp.cli import build_parser
from socialmdp.planning.nested import PlannerConfig
from socialmdp.readings import READINGS, Reading, markdown_table, reading, readings_of, register
from socialmdp.rewards import RewardParams
from socialmdp.settings import planner_from_args

REPO = Path(__file__).resolve().parents[1]


def planner(*flags: str) -> PlannerConfig:
    return planner_from_args(build_parser().parse_args(["run", "--scenario", "1", *flags]))


def test_no_flag_is_the_default_planner():
    assert planner() == PlannerConfig() == reading("default").config()
    assert readings_of(PlannerConfig()) == ["default"]


@pytest.mark.parametrize("name", list(READINGS))
def test_each_reading_is_a_documented_bundle_that_changes_something(name):
    entry = READINGS[name]
    config = planner("--reading", name)
    assert config == entry.config()
    assert (config == PlannerConfig()) == (name == "default")
    for field, value in entry.planner.items():
        assert getattr(config, field) == value
    for field, value in entry.params.items():
        assert getattr(config.params, field) == value
    page, _, anchor = entry.doc.partition("#")
    assert (REPO / page).is_file(), page
    assert entry.summary and entry.verdict and anchor in anchors((REPO / page).read_text()), entry.doc


def anchors(markdown: str) -> set[str]:
    """The anchors a page offers: ``<a id="...">`` and its headings' GitHub slugs."""
    ids = set(re.findall(r'<a id="([^"]+)"></a>', markdown))
    headings = re.findall(r"^#+ (.+)$", markdown, re.M)
    return ids | {re.sub(r"[^\w\- ]", "", h.lower()).replace(" ", "-") for h in headings}


def test_a_flag_beside_a_reading_changes_that_setting_on_top():
    config = planner("--reading", "qmdp", "--tau", "1")
    assert (config.mixture, config.tau) == ("qmdp", 1.0)
    config = planner("--reading", "paper", "--level1-exchange", "weak", "--delta", "layout")
    assert config.params.level1_exchange == "weak" and config.params.delta is None
    assert config.inert_hazard == 0.0


@pytest.mark.parametrize("old, name", [
    (["--mixture", "qmdp"], "qmdp"), (["--mixture", "lookahead_shared"], "lookahead-shared"),
    (["--leaf-rollout", "30", "--rollout-contested"], "rollout-contested"),
    (["--partner-belief", "tracked"], "tracked-partner"), (["--belief-tau", "0.5"], "belief-tau-0.5"),
    (["--leaf-robot-obstacle"], "robot-obstacle"), (["--closed-loops"], "closed-loops"),
    (["--sweeps", "30"], "sweeps-30"), (["--delivered", "anywhere"], "delivered-anywhere"),
    (["--object-distance", "pushed"], "object-distance-pushed"),
    (["--exchange-reading", "text"], "exchange-text"),
    (["--level1-exchange", "abort"], "level1-abort"), (["--known-types"], "known-types"),
    (["--social-weight", "2"], "social-weight-2"), (["--inert-hazard", "0"], "no-inert"),
])
def test_the_old_flags_still_work_and_equal_their_reading(old, name):
    assert planner(*old) == reading(name).config()
    assert readings_of(planner(*old)) == [name]


def test_run_help_lists_at_most_twelve_planner_flags_and_the_reading():
    run = next(a for a in build_parser()._actions if a.dest == "command").choices["run"]
    group = next(g for g in run._action_groups if g.title == "planner")
    shown = [a for a in group._group_actions if a.help != "==SUPPRESS=="]
    assert shown[0].option_strings == ["--reading"]
    assert 1 <= len(shown) - 1 <= 12
    text = run.format_help()
    assert "--reading NAME" in text and "--mixture" not in text and "--leaf-rollout" not in text


def test_every_planner_field_has_exactly_one_flag():
    run = next(a for a in build_parser()._actions if a.dest == "command").choices["run"]
    dests = [a.dest for a in run._actions]
    for name in PlannerConfig.__dataclass_fields__:
        assert dests.count(name) == (0 if name == "params" else 1), name
    assert planner("--noop-margin", "0", "--no-leaf-obstacles") == PlannerConfig(noop_margin=0.0,
                                                                                leaf_obstacles=False)


def test_an_unknown_reading_or_a_bad_value_exits_2(capsys):
    with pytest.raises(SystemExit) as exit_:
        build_parser().parse_args(["run", "--scenario", "1", "--reading", "bogus"])
    assert exit_.value.code == 2 and "bogus" in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown reading 'bogus'; known: default, paper"):
        reading("bogus")
    with pytest.raises(ValueError, match="horizon"):
        planner("--reading", "qmdp", "--horizon", "0")


def test_register_refuses_a_name_twice_and_a_field_that_does_not_exist():
    with pytest.raises(ValueError, match="registered twice"):
        register("qmdp", "x", "x", "docs/READINGS.md#x", mixture="qmdp")
    with pytest.raises(ValueError, match="no_such_field"):
        register("bad-field", "x", "x", "docs/READINGS.md#x", no_such_field=1)
    with pytest.raises(ValueError, match="bad-param"):
        register("bad-param", "x", "x", "docs/READINGS.md#x", params={"no_such": 1})
    assert "bad-field" not in READINGS and "bad-param" not in READINGS


def test_a_reading_of_the_rewards_keeps_the_other_reward_fields():
    entry = Reading("t", "x", "x", "d", params={"delivered": "anywhere"})
    assert entry.config().params == RewardParams(delivered="anywhere")
    assert entry.changes() == {"params.delivered": "anywhere"}


def test_readings_md_holds_the_registry_table_row_for_row():
    page = (REPO / "docs" / "READINGS.md").read_text()
    assert markdown_table() in page
    assert len(re.findall(r"^\| `--reading ", page, re.M)) == len(READINGS)
