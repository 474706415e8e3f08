"""The paper's stimulus set rendered end to end: wall time of ``render --all --levels 1,2`` at the defaults.

Defaults: fast preset, 640x480, stage camera, step-locked at 1 s per step, each scenario run until the work is
over (at most 75 steps), the default planner, through ``run_batch`` with two worker processes and the posters
and contact sheet, exactly the jobs that ``socialmdp render --all --levels 1,2`` makes. ``make bench``
(section ``stimulus_set``) measures the whole 144 end to end; ``--videos 24`` measures a subset (twelve
scenarios, one from each block of six, each at both of yellow's levels) and says so. Time per stage comes from
each video's manifest entry (planning, simulating, rendering, encoding, previews); the load average and
``uptime`` are taken before and after."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl

from socialmdp.stimuli.batch import load_manifest, run_batch
from socialmdp.stimuli.render_cli import PAPER_SCENARIOS

#: The set's size and the target, minutes, for the whole 144 on this 2-core machine.
PAPER_VIDEOS, TARGET_MIN = 144, 15.0
#: A sidecar step's record of its physics (poses, offsets, simulated times), apart from what was decided.
PHYSICS_KEYS = frozenset({"physical", "sim_start", "sim_end"})
#: Stages a manifest entry's ``timings`` may hold, in report order.
STAGES = ("planning", "simulating", "rendering", "encoding")


def subset(videos: int) -> list[int]:
    """Scenario numbers for ``videos`` videos (two levels each): one from each block of six, moving along
    the block (1, 8, 15, ..., 36, 37, 44, ...), so that every yellow social goal and every red one appear."""
    if videos >= PAPER_VIDEOS:
        return list(PAPER_SCENARIOS)
    count = max(1, videos // 2)
    picks = [6 * block + (block % 6) + 1 for block in range(12)]
    return picks[:count] if count <= 12 else sorted(set(picks) | set(range(1, 73)[:count - 12]))


def paper_set_jobs(numbers: Sequence[int]) -> list:
    """The jobs ``socialmdp render --all --levels 1,2`` makes (its own parser and defaults), restricted to
    ``numbers``."""
    from socialmdp.cli import build_parser
    from socialmdp.settings import settings_from_args
    from socialmdp.stimuli.render_cli import render_choices
    from socialmdp.stimuli.stimulus import scenario_jobs

    args = build_parser().parse_args(["render", "--all", "--levels", "1,2"])
    chosen = [c for c in render_choices(args) if c.number in set(numbers)]
    return scenario_jobs(chosen, settings_from_args(args))


def _uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "load average {:.2f}, {:.2f}, {:.2f}".format(*os.getloadavg())


def _commit() -> str | None:
    try:
        done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              timeout=10, cwd=os.path.dirname(os.path.abspath(__file__)))
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() or None


def run(report: Callable[[dict[str, Any]], None] | None = None, *, videos: int = PAPER_VIDEOS,
        workers: int = 2, keep: str | None = None) -> list[dict[str, Any]]:
    """Renders ``videos`` of the set end to end and reports wall time and the share of each stage.

    Args:
        keep: a new or empty folder to keep the videos and their manifest in (default: a temporary one);
            `compare` reads two such manifests video by video.

    Returns:
        One row: videos, wall minutes, the target scaled to that many videos, per-video seconds by stage and
        CPU seconds (worker and encoder), the load before and after, the commit.
    """
    backend = gl.require_backend()
    uptime_before, load_before = _uptime(), os.getloadavg()[0]
    jobs = paper_set_jobs(subset(videos))
    with contextlib.ExitStack() as stack:
        out = keep if keep is not None else stack.enter_context(tempfile.TemporaryDirectory())
        if keep is not None and os.path.isdir(keep) and os.listdir(keep):
            raise ValueError(f"--keep {keep}: the folder is not empty (finished videos would be skipped)")
        summary = run_batch(jobs, out, workers=workers, progress=False, check_backend=False)
        entries = [e for e in load_manifest(out).values() if "variant_of" not in e]
    if not summary.ok:
        raise RuntimeError(f"{len(summary.failed)} videos failed: {dict(list(summary.failed.items())[:3])}")
    n = len(entries)
    per_video = {s: sum(e.get("timings", {}).get(s, 0.0) for e in entries) / n for s in STAGES}
    per_video["previews"] = sum(e.get("preview_seconds", 0.0) for e in entries) / n
    per_video["job_total"] = sum(e["seconds"] + e.get("preview_seconds", 0.0) for e in entries) / n
    per_video["cpu"] = sum(e.get("cpu_seconds", 0.0) for e in entries) / n
    staged = sum(per_video[s] for s in (*STAGES, "previews"))
    wall_min = summary.seconds / 60
    row = {
        "benchmark": "stimulus_set_end_to_end",
        "videos": n,
        "measured": ("the whole 144" if n >= PAPER_VIDEOS
                     else f"{n} of the 144, end to end (not extrapolated)"),
        "workers": workers,
        "wall_min": round(wall_min, 2),
        "target_min_for_these": round(TARGET_MIN * n / PAPER_VIDEOS, 2),
        "pro_rata_144_min": round(wall_min * PAPER_VIDEOS / n, 1),
        "frames_per_video": round(sum(e["frames"] for e in entries) / n),
        "s_per_video": {k: round(v, 2) for k, v in per_video.items()},
        "share": {s: round(per_video[s] / staged, 3) for s in (*STAGES, "previews")},
        "backend": backend,
        "load_avg_1min_before": round(load_before, 2),
        "load_avg_1min_after": round(os.getloadavg()[0], 2),
        "uptime_before": uptime_before,
        "uptime_after": _uptime(),
        "commit": _commit(),
    }
    if report is not None:
        report(row)
    return [row]


def compare(new_dir: str, old_dir: str) -> dict[str, Any]:
    """Two kept runs (`run` ``keep``) video by video: CPU seconds lower in the new run (wins) and higher
    (losses), a two-sided sign test, and which videos' sidecars differ in their steps (actions, cells,
    beliefs: what a change that should not touch behaviour must leave alone; the physics' own record of a
    step, `PHYSICS_KEYS`, is not compared)."""
    from scipy.stats import binomtest

    new, old = load_manifest(new_dir), load_manifest(old_dir)
    both = sorted(k for k in new if k in old and "variant_of" not in new[k])
    if not both:
        raise ValueError(f"{new_dir} and {old_dir} share no video")
    cpu = {k: (new[k]["cpu_seconds"], old[k]["cpu_seconds"]) for k in both}
    wins = sum(a < b for a, b in cpu.values())
    losses = sum(a > b for a, b in cpu.values())

    def steps(folder: str, manifest: dict, key: str) -> list:
        with open(os.path.join(folder, manifest[key]["sidecar"])) as f:
            steps = json.load(f)["steps"]
        return [{k: v for k, v in step.items() if k not in PHYSICS_KEYS} for step in steps]

    return {"videos": len(both), "cpu_new": round(sum(a for a, _ in cpu.values()), 1),
            "cpu_old": round(sum(b for _, b in cpu.values()), 1), "wins": wins, "losses": losses,
            "p": binomtest(wins, wins + losses).pvalue if wins + losses else 1.0,
            "steps_differ": [k for k in both if steps(new_dir, new, k) != steps(old_dir, old, k)],
            "video_differs": [k for k in both if new[k]["sha256"] != old[k]["sha256"]]}


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m benchmarks.stimulus_set_bench [--videos N]``: prints the row as JSON."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.stimulus_set_bench", description=__doc__)
    parser.add_argument("--videos", type=int, default=PAPER_VIDEOS,
                        help="videos to render (default 144, the whole set; 24: a subset)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", help="also write the rows to this file (for STIMULUS_ROWS)")
    parser.add_argument("--keep", metavar="DIR", help="keep the videos and manifest in DIR (new or empty)")
    parser.add_argument("--against", metavar="DIR", help="with --keep: compare video by video with the "
                        "videos kept in DIR by an earlier run (CPU seconds, sign test; changed steps)")
    args = parser.parse_args(argv)
    if args.against and not args.keep:
        parser.error("--against needs --keep")
    rows = run(lambda row: print(json.dumps(row), flush=True), videos=args.videos, workers=args.workers,
               keep=args.keep)
    if args.against:
        print(json.dumps(compare(args.keep, args.against)), flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


def markdown(row: dict[str, Any]) -> str:
    """The PERFORMANCE.md section for one row of :func:`run`: the measurement against the target, in words."""
    from benchmarks.run import table

    n, wall = row["videos"], row["wall_min"]
    verdict = "within" if wall <= row["target_min_for_these"] else "over"
    share = ", ".join(f"{k} {100 * v:.0f} %" for k, v in row["share"].items())
    return (
        "## The 144 stimuli end to end (render --all --levels 1,2, defaults)\n\n"
        f"Measured: {row['measured']}, through `run_batch` with {row['workers']} worker processes, at "
        "the defaults of `socialmdp render` (fast preset, 640x480, stage camera, 1 s of video per step, "
        "each scenario run until the work is over (at most 75 steps), default planner, posters and contact "
        "sheet). Command: "
        "`python -m benchmarks.run --only stimulus_set` (or `python -m benchmarks.stimulus_set_bench "
        "[--videos 24]`).\n\n"
        f"{n} videos took {wall} min against {row['target_min_for_these']} min (issue 28's 15-minute target"
        + ("" if n >= PAPER_VIDEOS else f" scaled to {n} videos") + f"): {verdict} it, on 2 cores, at commit "
        f"{row['commit']}. Load before: `{row['uptime_before']}`; after: `{row['uptime_after']}`. "
        + ("" if n >= PAPER_VIDEOS else f"Pro rata, the 144 would take {row['pro_rata_144_min']} min (a "
           "proportion, not a measurement). ")
        + f"Where a video's time goes (seconds per video from the manifest's per-stage timings): {share}.\n\n"
        + table([row]))


def section() -> str:
    """``benchmarks.run``'s section: :func:`run` with the defaults, as Markdown (or the row of a run made
    on its own, ``--json F``, named in ``STIMULUS_ROWS``)."""
    from benchmarks.run import measured_rows

    return markdown(measured_rows("STIMULUS_ROWS", run)[0])
