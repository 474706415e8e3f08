"""Tests of the ``render``, ``stills`` and ``demo`` commands: arguments, jobs, GL errors, real runs."""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

from socialmdp.scenarios import paper_scenario  # noqa: E402
from socialmdp.stimuli import render_cli  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="socialmdp")
    render_cli.add_render_parsers(top.add_subparsers(dest="command", required=True))
    return top


def cli_is_wired() -> bool:
    """Whether ``socialmdp.cli`` registers these commands (then tests go through the real entry point)."""
    from socialmdp.cli import build_parser

    try:
        with open(os.devnull, "w") as quiet:
            stderr, sys.stderr = sys.stderr, quiet
            try:
                build_parser().parse_args(["render", "--all"])
            finally:
                sys.stderr = stderr
    except SystemExit:
        return False
    return True


def command(*args: str) -> list[str]:
    """The command line of ``socialmdp ARGS`` in a fresh interpreter."""
    if cli_is_wired():
        return [sys.executable, "-m", "socialmdp.cli", *args]
    entry = ("import argparse, sys; from socialmdp.stimuli.render_cli import add_render_parsers; "
             "p = argparse.ArgumentParser(prog='socialmdp'); add_render_parsers(p.add_subparsers()); "
             "a = p.parse_args(sys.argv[1:]); sys.exit(a.func(a))")
    return [sys.executable, "-c", entry, *args]


def run(args: list[str], env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess:
    # PYTHONPATH: the repository first, as when run from its folder (`make demo`, `python -m socialmdp.cli`).
    env = {**env, "PYTHONPATH": os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])}
    return subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True, timeout=300)


def test_render_all_with_two_levels_makes_144_jobs_with_red_at_its_scenario_level(monkeypatch):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run", lambda jobs, out, workers, scheduler=None: seen.update(
        jobs=jobs, workers=workers, scheduler=scheduler) or 0)
    args = parser().parse_args(["render", "--all", "--levels", "1,2", "--camera", "top", "--size", "320x240",
                                "--preset", "fast", "--workers", "2", "--steps", "5", "--seed", "3"])
    assert args.func(args) == 0
    jobs = seen["jobs"]
    assert len(jobs) == 144 and len({j.stem for j in jobs}) == 144
    assert {j.params["choice"]["red_level"] for j in jobs} == {None}     # the scenario table's: 2
    assert {j.params["choice"]["yellow_level"] for j in jobs} == {1, 2}
    assert "s35_y2_r2_top" in {j.stem for j in jobs} and "s35_y1_r2_top" in {j.stem for j in jobs}
    looks = {(s["render"]["width"], s["render"]["height"], s["render"]["preset"], s["steps"], s["seed"])
             for s in (j.params["settings"] for j in jobs)}
    assert looks == {(320, 240, "fast", 5, 3)}
    assert seen["workers"] == 2


def test_render_some_scenarios_by_list(monkeypatch):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run",
                        lambda jobs, out, workers, scheduler=None: seen.update(jobs=jobs) or 0)
    args = parser().parse_args(["render", "--scenarios", "57,6-7", "--workers", "2"])
    assert args.func(args) == 0
    assert [j.stem for j in seen["jobs"]] == ["s06_y2_r2_stage", "s07_y2_r2_stage", "s57_y2_r2_stage"]
    with pytest.raises(ValueError, match="scenario 99 is not between 1 and 72"):
        render_cli.render_choices(parser().parse_args(["render", "--scenarios", "5,99"]))


def test_one_scenario_renders_in_this_process_by_default(monkeypatch):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run", lambda jobs, out, workers, scheduler=None: seen.update(
        jobs=jobs, workers=workers, scheduler=scheduler) or 0)
    args = parser().parse_args(["render", "--scenario", "7"])
    args.func(args)
    (job,) = seen["jobs"]
    assert job.stem == "s07_y2_r2_stage" and seen["workers"] == 0
    render = job.params["settings"]["render"]
    assert (render["preset"], render["width"], render["height"]) == ("fast", 640, 480)
    assert (render["step_seconds"], render["lead_seconds"], render["variants"]) == (1.0, 0.0, ())
    assert job.params["settings"]["physics"]["compare_discrete"] is False


def test_timing_and_variant_flags_reach_the_jobs(monkeypatch):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run", lambda jobs, out, workers, scheduler=None: seen.update(jobs=jobs)
                        or 0)
    args = parser().parse_args(["render", "--scenario", "7", "--step-seconds", "physical", "--lead-seconds",
                                "1", "--tail-seconds", "2", "--total-seconds", "60", "--variants",
                                "mirror,swap"])
    args.func(args)
    (job,) = seen["jobs"]
    render = job.params["settings"]["render"]
    assert (render["step_seconds"], render["lead_seconds"], render["tail_seconds"],
            render["total_seconds"]) == (None, 1.0, 2.0, 60.0)
    assert job.variants == ("mirror", "swap")
    with pytest.raises(SystemExit):
        parser().parse_args(["render", "--all", "--variants", "upside-down"])
    with pytest.raises(SystemExit):
        parser().parse_args(["render", "--all", "--step-seconds", "soon"])


@pytest.mark.parametrize("flags, scheduler", [([], None), (["--dask", "local"], "local"),
                                              (["--scheduler", "tcp://10.0.0.5:8786"], "tcp://10.0.0.5:8786")])
def test_dask_flags_choose_the_scheduler_and_web_the_encoding(monkeypatch, flags, scheduler):
    seen = {}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run", lambda jobs, out, workers, scheduler=None: seen.update(
        jobs=jobs, workers=workers, scheduler=scheduler) or 0)
    args = parser().parse_args(["render", "--scenario", "7", "--encoding", "web", *flags])
    args.func(args)
    assert seen["scheduler"] == scheduler
    assert seen["workers"] == (0 if scheduler is None else None)  # one video: in this process unless Dask
    assert seen["jobs"][0].params["settings"]["render"]["encoding"] == "web"


@pytest.mark.parametrize(
    "argv",
    [["render", "--all", "--dask", "local", "--scheduler", "tcp://h:8786"],
     ["render", "--all", "--encoding", "mpeg2"], ["render"], ["render", "--scenario", "1", "--all"],
     ["render", "--all", "--levels", "1,x"],
     ["render", "--all", "--levels", "1,1"], ["render", "--all", "--size", "640"],
     ["render", "--all", "--camera", "side"], ["render", "--all", "--steps", "x"],
     ["demo", "--workers", "-1"]],
)
def test_bad_arguments_are_refused(argv, capsys):
    with pytest.raises(SystemExit) as stop:
        parser().parse_args(argv)
    assert stop.value.code == 2


def test_demo_has_one_video_per_interaction_and_no_other_interaction_in_it():
    from socialmdp.scenarios import DEMO_KNOWN_TYPES
    from socialmdp.stimuli.stimulus import DEMO_HORIZON, DEMO_SCENARIOS, DEMO_STEPS, demo_jobs

    jobs = demo_jobs()
    assert len(jobs) == 6 == len(DEMO_SCENARIOS)
    interactions = set()
    for job, (interaction, number) in zip(jobs, DEMO_SCENARIOS.items(), strict=True):
        scenario = paper_scenario(number)
        socials = {scenario.yellow.social.value, scenario.red.social.value} - {"neutral"}
        assert socials == ({interaction} if interaction != "neutral" else set())
        interactions.add(interaction)
        known = interaction in DEMO_KNOWN_TYPES
        assert job.stem == f"demo_{interaction}_{'known_types_' if known else ''}s{number:02d}_y2_r2_stage"
        settings = job.params["settings"]
        assert settings["planner"]["known_types"] is known
        render = settings["render"]
        assert (render["preset"], render["width"], render["height"]) == ("fast", 640, 480)
        assert (settings["steps"], settings["planner"]["horizon"]) == (DEMO_STEPS, DEMO_HORIZON) == (10, 6)
    assert interactions == {"neutral", "cooperation", "conflict", "competition", "coercion", "exchange"}


@pytest.mark.parametrize("backend", ["glx", "no-such-backend"])
def test_render_without_a_working_backend_exits_2_with_the_reason(tmp_path, backend):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["MUJOCO_GL"] = backend
    out = tmp_path / "renders"
    done = run(command("render", "--scenario", "1", "--out", str(out)), env, tmp_path)
    assert done.returncode == 2, done.stderr
    assert "cannot render off-screen" in done.stderr and "MUJOCO_GL" in done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists()


@pytest.mark.render
def test_stills_are_one_picture_per_camera(tmp_path, capsys):
    import imageio.v2 as imageio

    args = parser().parse_args(["stills", "--out", str(tmp_path), "--size", "160x128", "--preset", "fast"])
    assert args.func(args) == 0
    paths = sorted(tmp_path.glob("*.png"))
    assert [p.name for p in paths] == ["still_S35_stage.png", "still_S35_top.png"]  # the paper's world
    images = [imageio.imread(p) for p in paths]
    for image in images:
        assert image.shape == (128, 160, 3)
        assert image.std() > 10  # a scene, not a blank frame
    assert np.abs(images[0].astype(int) - images[1].astype(int)).mean() > 5  # two different views
    assert str(paths[0]) in capsys.readouterr().out


@pytest.mark.render
def test_stills_show_the_layout_asked_for_and_refuse_an_unknown_one(tmp_path, capsys):
    import imageio.v2 as imageio

    args = parser().parse_args(["stills", "--out", str(tmp_path), "--size", "160x128", "--preset", "fast",
                                "--layout", "small5"])
    assert args.func(args) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["still_small5_stage.png", "still_small5_top.png"]
    args = parser().parse_args(["stills", "--out", str(tmp_path), "--size", "160x128", "--preset", "fast",
                                "--scenario", "63"])
    assert args.func(args) == 0
    s63, s35 = paper_scenario(63).layout, paper_scenario(35).layout
    assert s63.name != s35.name and (tmp_path / f"still_{s63.name}_top.png").is_file()
    assert imageio.imread(tmp_path / f"still_{s63.name}_top.png").shape == (128, 160, 3)
    for bad in (["--layout", "nowhere"], ["--scenario", "73"]):
        args = parser().parse_args(["stills", "--out", str(tmp_path / "bad"), *bad])
        assert args.func(args) == 2
        assert "stills:" in capsys.readouterr().err
    assert not list((tmp_path / "bad").glob("*.png"))


@pytest.mark.slow  # fast cover: CLI-to-jobs tests above, real renders (test_stimulus), batch resume
@pytest.mark.render
def test_render_one_scenario_end_to_end_then_resume(tmp_path):
    env = dict(os.environ)
    argv = command("render", "--scenario", "35", "--steps", "1", "--horizon", "2", "--size", "160x128",
                   "--preset", "fast", "--camera", "top", "--out", str(tmp_path / "r"))
    first = run(argv, env, tmp_path)
    assert first.returncode == 0, first.stderr
    video, sidecar = tmp_path / "r" / "s35_y2_r2_top.mp4", tmp_path / "r" / "s35_y2_r2_top.json"
    assert video.is_file() and sidecar.is_file()
    assert "1 rendered" in first.stdout
    payload = json.loads(sidecar.read_text())
    assert payload["scenario"]["number"] == 35 and payload["agents"]["yellow"]["level"] == 2
    assert payload["agents"]["red"]["level"] == 2 and len(payload["steps"]) == 1
    manifest = json.loads((tmp_path / "r" / "manifest.json").read_text())
    assert [e["id"] for e in manifest["jobs"]] == ["s35_y2_r2_top"]
    second = run(argv, env, tmp_path)
    assert second.returncode == 0, second.stderr
    assert "0 rendered, 1 already there" in second.stdout


def test_render_with_an_object_margin_names_its_videos_apart_and_keeps_other_fingerprints(monkeypatch):
    """The ring's videos get stems of their own (a set may hold both), and a choice without a margin
    fingerprints as it did before the flag existed (its record has no margin field)."""
    seen = {"jobs": []}
    monkeypatch.setattr(render_cli, "_check_backend", lambda: "test backend")
    monkeypatch.setattr(render_cli, "_run",
                        lambda jobs, out, workers, scheduler=None: seen["jobs"].extend(jobs) or 0)
    for extra in (["--object-margin", "1"], []):
        args = parser().parse_args(["render", "--scenario", "35", "--workers", "0", *extra])
        assert args.func(args) == 0
    ring, plain = seen["jobs"]
    assert ring.stem == "s35_y2_r2_stage_margin1" and plain.stem == "s35_y2_r2_stage"
    assert ring.params["choice"]["object_margin"] == 1 and "object_margin" not in plain.params["choice"]
