"""The one settings object: flags shared by run, render and evaluate; records; render --file and --layout."""

from dataclasses import replace
from importlib import resources

import pytest

from socialmdp.cli import build_parser, main
from socialmdp.planning.nested import PlannerConfig
from socialmdp.settings import PhysicsSettings, RenderSettings, RobotSpec, ScenarioChoice, Settings
from socialmdp.stimuli import render_cli

RUN_ONLY = {"--physical", "--no-timings", "--help", "-h"}
"""`run` flags about its own output (render is always physical; a sidecar has no timings)."""
EVALUATE_OWN = {"--scenario": "--scenarios", "--file": None}
"""`evaluate` scores paper scenarios (``--scenarios 1-72``); it takes no scenario file."""


def options(command: str) -> set[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return {o for action in sub.choices[command]._actions for o in action.option_strings}


def test_every_run_flag_works_for_render_and_evaluate():
    run = options("run") - RUN_ONLY
    assert {"--tau", "--solver", "--exchange-reading", "--file", "--layout", "--cell-size"} <= run
    assert run <= options("render")
    assert run - set(EVALUATE_OWN) <= options("evaluate")


def test_settings_record_round_trips():
    chosen = Settings(planner=PlannerConfig(horizon=3, tau=1.5, sweeps=4),
                      physics=PhysicsSettings(infeasible="attempt", robot=RobotSpec(controller="push")),
                      render=RenderSettings(camera="top", fps=25.0), seed=7, steps=5)
    assert Settings.from_record(chosen.record()) == chosen


@pytest.mark.parametrize("bad, field", [
    (lambda: PhysicsSettings(cell_size=-1), "cell_size"),
    (lambda: PhysicsSettings(infeasible="bump"), "bump"),
    (lambda: RenderSettings(crf=99), "crf"), (lambda: Settings(seed=-1), "seed"),
    (lambda: Settings(steps=0), "steps"), (lambda: ScenarioChoice(), "--scenario"),
    (lambda: ScenarioChoice(file="a.toml", layout="b.txt"), "--layout"),
])
def test_bad_settings_name_the_field(bad, field):
    with pytest.raises(ValueError, match=field):
        bad()


def captured_jobs(monkeypatch, argv):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run", lambda jobs, out, workers, scheduler=None: seen.update(jobs=jobs)
                        or 0)
    assert main(argv) == 0
    return seen["jobs"]


def test_render_file_and_layout_make_jobs_with_every_setting(tmp_path, monkeypatch):
    scenario = tmp_path / "room.toml"
    scenario.write_text('layout = "small5"\n[yellow]\ngoal = "axe->tree"\nlevel = 1\n'
                        '[red]\ngoal = "axe->construction_site"\nlevel = 0\n')
    (job,) = captured_jobs(monkeypatch, ["render", "--file", str(scenario), "--tau", "1.5", "--solver",
                                         "exact", "--exchange-reading", "text", "--social-weight", "2",
                                         "--out", str(tmp_path / "r")])
    assert job.stem == "room_y1_r0_stage" and job.params["choice"]["file"] == str(scenario)
    planner = job.params["settings"]["planner"]
    chosen = (planner["tau"], planner["solver"], planner["params"]["exchange_reading"],
              planner["params"]["social_weight"])
    assert chosen == (1.5, "exact", "text", 2.0)
    layout = tmp_path / "map.txt"
    layout.write_text((resources.files("socialmdp.world") / "layouts" / "default.txt").read_text())
    jobs = captured_jobs(monkeypatch, ["render", "--scenario", "35", "--layout", str(layout), "--levels",
                                       "1,2", "--out", str(tmp_path / "r")])
    assert [j.stem for j in jobs] == ["map_s35_y1_r2_stage", "map_s35_y2_r2_stage"]
    assert jobs[0].params["choice"]["layout"] == str(layout)
    assert ScenarioChoice(**jobs[0].params["choice"]).load().layout.name == "map"


def test_evaluate_generates_trajectories_with_the_run_flags(tmp_path, monkeypatch):
    from socialmdp.inference.experiments import evaluation

    seen = {}

    def capture(scenarios, robots, out, workers):
        seen.update(numbers=tuple(s.number for s in scenarios), robots=robots)
        raise ValueError("captured")

    monkeypatch.setattr(evaluation, "scenario_episodes", capture)
    assert main(["evaluate", "--scenarios", "3", "--tau", "1.5", "--steps", "4", "--seed", "2",
                 "--out", str(tmp_path / "e")]) == 2
    assert seen["numbers"] == (3,)
    assert seen["robots"] == replace(Settings(planner=PlannerConfig(tau=1.5)), seed=2, steps=4)


def test_a_scenario_choice_keeps_the_paper_objects_off_the_edge_and_refuses_a_map_of_its_own():
    assert ScenarioChoice(number=35, object_margin=1).load().layout.object_margin == 1
    assert ScenarioChoice(number=35).load().layout.object_margin == 0
    with pytest.raises(ValueError, match="--object-margin 1 .*--layout 'map.txt' brings its own map"):
        ScenarioChoice(number=35, layout="map.txt", object_margin=1)
    with pytest.raises(ValueError, match="--object-margin 1 .*--file 's.toml'"):
        ScenarioChoice(file="s.toml", object_margin=1)
