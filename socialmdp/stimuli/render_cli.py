"""The ``socialmdp render``, ``stills`` and ``demo`` commands: stimulus videos from the command line."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from socialmdp.command import add_object_margin_flag, int_at_least
from socialmdp.scenarios import MAX_STEPS

# This module imports nothing heavy at the top: `socialmdp.cli` imports it to register the commands, and
# ``socialmdp scenarios`` must not pay for (or fail on) MuJoCo and OpenGL. The commands import gl first.

#: Scenario numbers of the paper.
PAPER_SCENARIOS = range(1, 73)
#: Where videos go by default.
DEFAULT_OUT = Path("renders")


def _levels(text: str) -> tuple[int, ...]:
    try:
        levels = tuple(int(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"levels {text!r} must be integers, e.g. 1,2") from None
    if not levels or any(level < 0 for level in levels):
        raise argparse.ArgumentTypeError(f"levels {text!r} must be integers >= 0, e.g. 1,2")
    if len(set(levels)) != len(levels):
        raise argparse.ArgumentTypeError(f"levels {text!r} repeat a level")
    return levels


_steps = int_at_least(1, maximum=MAX_STEPS)
_workers = int_at_least(0, " (0: render in this process)")


def _add_look(parser: argparse.ArgumentParser, *, preset: str, camera: bool = True) -> None:
    if camera:
        parser.add_argument("--camera", choices=("top", "stage"), default="stage",
                            help="scene camera (default: stage, perspective from the front)")
    from socialmdp.settings import parse_size

    parser.add_argument("--size", type=parse_size, default=(640, 480), metavar="WxH",
                        help="frame size, multiples of 16 (default: 640x480)")
    parser.add_argument("--preset", choices=("fast", "stimulus"), default=preset,
                        help=f"render preset (default: {preset})")


def add_render_parsers(subparsers: Any) -> None:
    """Registers ``render``, ``stills`` and ``demo`` on ``socialmdp``'s subcommand parsers.

    Each sets ``func(args) -> int`` (exit status) as its default, like the other commands.

    Args:
        subparsers: what ``ArgumentParser.add_subparsers()`` returned.
    """
    from socialmdp.scenarios import DEMO_SCENARIOS
    from socialmdp.settings import add_settings_flags

    p = subparsers.add_parser(
        "render", help="render stimulus videos (MP4 + JSON sidecar) of paper scenarios or scenario files",
        description="Run scenarios in MuJoCo and render each as an H.264 MP4 with a JSON sidecar "
                    "(per frame: sim time, discrete step, poses; per step: actions and beliefs). Through the "
                    "batch runner: finished videos are skipped (manifest.json, sha256), files appear only "
                    "when complete, Ctrl-C is safe. Stems like s35_y2_r2_top. Every flag of `run` works. "
                    "Defaults: fast preset, 640x480, stage camera, 1 s of video per discrete step.")
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--scenario", type=int, metavar="N", help="one paper scenario, 1-72")
    which.add_argument("--scenarios", metavar="LIST",
                       help="some paper scenarios, e.g. 6,7,14 or 1-36 (what `socialmdp select` chose)")
    which.add_argument("--all", action="store_true", help="all 72 paper scenarios")
    which.add_argument("--file", type=Path, help="a scenario TOML file")
    p.add_argument("--layout", type=Path, help="an ASCII map file to run the paper scenarios on")
    p.add_argument("--levels", type=_levels, default=None, metavar="L[,L...]",
                   help="yellow's levels, one video each (default: 2, or the file's; 1,2 gives the paper's "
                        "144 with --all)")
    p.add_argument("--yellow-level", type=int, default=None, help="yellow's level (same as --levels L)")
    p.add_argument("--red-level", type=int, default=None, help="red's level (default: 2, or the file's)")
    add_object_margin_flag(p)
    p.add_argument("--workers", type=_workers, default=None, metavar="K",
                   help="worker processes (default: one per core; 0 renders in this process)")
    cluster = p.add_mutually_exclusive_group()
    cluster.add_argument("--dask", choices=("local",), default=None,
                         help="run one Dask task per video on a LocalCluster of --workers processes")
    cluster.add_argument("--scheduler", metavar="tcp://HOST:8786", default=None,
                         help="run one Dask task per video on this scheduler's workers (they must see --out "
                              "under the same path); see the README")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default: renders/)")
    p.add_argument("--check-signatures", action="store_true",
                   help="after rendering, judge whether each video shows its robots' interactions "
                        "(docs/SIGNATURES.md, against neutral counterpart runs); report in OUT/signatures/")
    add_settings_flags(p, render_preset="fast", compare_discrete=False)
    p.set_defaults(func=cmd_render)

    p = subparsers.add_parser(
        "check", help="say whether each video of a rendered set shows its robots' interactions",
        description="Judge every video of a rendered set (its manifest.json) by the signature rules "
                    "of docs/SIGNATURES.md: each social robot on the video's own trajectory against a "
                    "discrete run of its neutral counterpart (same settings, seed and steps; cached). Writes "
                    "DIR/signatures/stimuli.md and stimuli.csv; exit status 1 when a video does not show its "
                    "interactions.")
    p.add_argument("folder", type=Path, metavar="DIR", help="a folder `render` or `demo` wrote")
    p.add_argument("--workers", type=_workers, default=None, metavar="K",
                   help="processes for the counterpart runs (default: one per core)")
    p.set_defaults(func=cmd_check)

    p = subparsers.add_parser("stills", help="a PNG of a scene's start from each camera (the paper's world)",
                              description="Render a scene at its start from the top and stage cameras, as "
                                          "still_<layout>_<camera>.png: by default the paper's world, "
                                          "scenario 35's arrangement (still_S35_<camera>.png).")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default: renders/)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scenario", type=int, default=None, metavar="N",
                       help="a paper scenario (1-72) whose arrangement to show (default: 35)")
    where.add_argument("--layout", default=None, metavar="NAME",
                       help="a built-in layout instead (default, corridor6, small5)")
    _add_look(p, preset="stimulus", camera=False)
    p.set_defaults(func=cmd_stills)

    p = subparsers.add_parser(
        "demo", help="one video per social interaction, quickly (fast preset, 640x480, stage camera)",
        description="Render six paper scenarios, one per social interaction, chosen so that each video "
                    "shows its interaction (`socialmdp select`, docs/SIGNATURES.md): "
                    f"{', '.join(f'{k} {v}' for k, v in DEMO_SCENARIOS.items())} (both robots at level 2; "
                    "in the exchange video each robot is told the other's type, since no scenario shows an "
                    "exchange when they infer it), "
                    "with the fast preset at 640x480 from the stage camera and the first 10 of 30 steps, so "
                    "that all six take minutes (socialmdp.scenarios.DEMO_STEPS). Then says which videos show "
                    "their interaction (the --check-signatures of render; report in OUT/signatures/).")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default: renders/)")
    p.add_argument("--workers", type=_workers, default=2, metavar="K", help="worker processes (default: 2)")
    p.add_argument("--steps", type=_steps, default=None, metavar="T",
                   help="discrete steps per episode (default: 10; the paper's episodes have 30)")
    p.set_defaults(func=cmd_demo)


def _check_backend() -> str:
    """The working GL backend's description; exits with status 2 and the reason when there is none."""
    from socialmdp.video import gl

    return gl.exit_unless_backend_works()


def _run(jobs: list, out: Path, workers: int | None, scheduler: str | None = None) -> int:
    """Runs jobs through the batch runner, prints the outcome; returns the exit status."""
    from socialmdp.stimuli.batch import run_batch

    summary = run_batch(jobs, out, workers=workers, progress=True, check_backend=False, scheduler=scheduler)
    for stem, error in summary.failed.items():
        print(f"socialmdp: {stem} failed: {error}", file=sys.stderr)
    print(f"{len(summary.done)} rendered, {len(summary.skipped)} already there, "
          f"{len(summary.failed)} failed, in {summary.seconds:.0f} s; videos, sidecars and "
          f"{summary.manifest.name} in {out}{os.sep}")
    return 0 if summary.ok else 1


def _check_signatures(out: Path, workers: int | None, jobs: list | None = None) -> bool:
    """Judges whether the rendered set's videos (those of ``jobs``, else all) show their interactions and
    prints it; True if all do."""
    from socialmdp.stimuli.labels import CHECK_DIR, check_stimuli, print_checks

    workers = (os.cpu_count() or 1) if workers is None else max(workers, 1)
    checks = check_stimuli(out, workers=workers, stems=None if jobs is None else [job.stem for job in jobs])
    print_checks(checks, out / CHECK_DIR)
    return all(c.shows for c in checks)


def cmd_check(args: argparse.Namespace) -> int:
    """``socialmdp check DIR``: does each video of a rendered set show its interactions?"""
    if not args.folder.is_dir():
        raise ValueError(f"DIR {str(args.folder)!r} is not a folder")
    return 0 if _check_signatures(args.folder, args.workers) else 1


def render_choices(args: argparse.Namespace) -> list:
    """The `socialmdp.settings.ScenarioChoice` of every video ``render``'s flags ask for."""
    from socialmdp.settings import ScenarioChoice

    if args.yellow_level is not None and args.levels is not None:
        raise ValueError("give --levels or --yellow-level, not both")
    levels = args.levels or ((args.yellow_level,) if args.yellow_level is not None else (None,))
    file = None if args.file is None else str(args.file)
    layout = None if args.layout is None else str(args.layout)
    if file is not None:
        return [ScenarioChoice(file=file, yellow_level=lv, red_level=args.red_level,
                               object_margin=args.object_margin) for lv in levels]
    if args.scenarios:
        from socialmdp.inference.experiments.evaluation import parse_scenarios

        numbers = list(parse_scenarios(args.scenarios))
    else:
        numbers = list(PAPER_SCENARIOS) if args.all else [args.scenario]
    return [ScenarioChoice(number=n, layout=layout, yellow_level=lv, red_level=args.red_level,
                           object_margin=args.object_margin) for lv in levels for n in numbers]


def cmd_render(args: argparse.Namespace) -> int:
    """``socialmdp render``: scenarios as stimulus videos."""
    from socialmdp.atomic import check_output_dir
    from socialmdp.command import warn_slow, warn_unreachable
    from socialmdp.env.robots import check_robot
    from socialmdp.settings import settings_from_args

    settings = settings_from_args(args)
    check_robot(settings.physics.robot)
    choices = render_choices(args)
    check_output_dir(args.out)
    scheduler = args.scheduler or args.dask
    if scheduler is not None and args.workers == 0:
        raise ValueError("--workers 0 (this process) cannot be combined with --dask or --scheduler")
    if args.scheduler is not None:
        from socialmdp.stimuli.dask_cluster import check_scheduler

        check_scheduler(args.scheduler)
    for choice in {(c.file, c.layout, c.number): c for c in choices if c.file or c.layout}.values():
        scenario = choice.load()
        warn_unreachable(scenario)  # the paper's scenarios on their own layout are all reachable
        warn_slow(scenario, settings.episode_steps(scenario.steps))
    backend = _check_backend()
    from socialmdp.stimuli.stimulus import scenario_jobs

    jobs = scenario_jobs(choices, settings)
    print(f"rendering {len(jobs)} video(s) with {backend}", flush=True)
    in_process = len(jobs) == 1 and args.workers is None and scheduler is None
    status = _run(jobs, args.out, 0 if in_process else args.workers, scheduler)
    if args.check_signatures:
        _check_signatures(args.out, args.workers, jobs)
    return status


def cmd_stills(args: argparse.Namespace) -> int:
    """``socialmdp stills``: the default scene from each camera."""
    from socialmdp.atomic import check_output_dir

    check_output_dir(args.out)
    _check_backend()
    from socialmdp.scenarios import paper_scenario
    from socialmdp.stimuli.stimulus import render_stills
    from socialmdp.world.layout import builtin_layout

    try:
        layout = (builtin_layout(args.layout) if args.layout is not None
                  else None if args.scenario is None else paper_scenario(args.scenario).layout)
    except ValueError as error:
        print(f"socialmdp stills: {error}", file=sys.stderr)
        return 2
    width, height = args.size
    for path in render_stills(args.out, layout=layout, width=width, height=height, preset=args.preset):
        print(path)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """``socialmdp demo``: one quick video per social interaction."""
    from socialmdp.atomic import check_output_dir

    check_output_dir(args.out)
    backend = _check_backend()
    from socialmdp.stimuli.stimulus import DEMO_SCENARIOS, demo_jobs, demo_settings

    jobs = demo_jobs() if args.steps is None else demo_jobs(demo_settings(steps=args.steps))
    print(f"demo: {len(jobs)} videos ({', '.join(f'{k} {v}' for k, v in DEMO_SCENARIOS.items())}) "
          f"with {backend}", flush=True)
    status = _run(jobs, args.out, args.workers)
    for job in jobs:
        path = args.out / f"{job.stem}.mp4"
        if path.is_file():
            print(f"  {path}")
    _check_signatures(args.out, args.workers, jobs)
    return status
