"""``socialmdp study``: build a web experiment from a rendered set (``--stimuli DIR --out STUDY``), serve it
for a pilot (``serve STUDY``), and say who has finished (``status STUDY``)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_study_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``study`` sub-command and its ``serve`` and ``status`` actions."""
    from socialmdp.study.build import SAVE_METHODS, StudyOptions

    defaults = StudyOptions()
    p = subparsers.add_parser(
        "study", help="a jsPsych web experiment from a rendered stimulus set; `study serve STUDY` for pilots",
        description="Build a self-contained static web experiment (jsPsych, no CDN) from a set rendered with "
                    "--encoding web: every participant watches each video of their counterbalanced list, "
                    "paused after every step for the paper's question, and their answers are saved as one "
                    "CSV. `socialmdp study serve STUDY` serves it and stores submissions in STUDY/data; "
                    "`socialmdp evaluate --human-ratings STUDY/data` scores the models against them.")
    p.add_argument("--stimuli", type=Path, help="the rendered set (manifest.json, sidecars, web MP4s)")
    p.add_argument("--out", type=Path, help="the study folder to write (new or empty)")
    p.add_argument("--lists", type=int, default=defaults.lists,
                   help=f"counterbalanced trial lists (default {defaults.lists}; a multiple of the number of "
                        f"variants per video balances them)")
    p.add_argument("--seed", type=int, default=defaults.seed, help="seeds the lists' orders")
    p.add_argument("--save", choices=SAVE_METHODS, default=defaults.save,
                   help="how the page saves the answers: POST to `study serve` (default), a download link "
                        "(a static host), or JATOS")
    p.add_argument("--title", default=defaults.title, help="the page's title")
    p.add_argument("--consent", type=Path, help="your consent page (HTML) instead of the template")
    p.add_argument("--instructions", type=Path, help="your instructions (HTML) instead of the template")
    p.set_defaults(func=cmd_build)
    actions = p.add_subparsers(dest="action", metavar="{serve,status}")
    s = actions.add_parser("serve", help="serve a study locally and store each submission in STUDY/data")
    s.add_argument("folder", type=Path, metavar="STUDY")
    s.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=8000, help="port (default 8000; 0: any free one)")
    s.set_defaults(func=cmd_serve)
    s = actions.add_parser("status", help="who has finished a study (checks every stored submission)")
    s.add_argument("folder", type=Path, metavar="STUDY")
    s.set_defaults(func=cmd_status)
    return p


def cmd_build(args: argparse.Namespace) -> int:
    from socialmdp.study.build import StudyOptions, build_study
    from socialmdp.study.data import load_study

    if args.stimuli is None or args.out is None:
        raise ValueError("socialmdp study needs --stimuli DIR and --out STUDY (or: study serve STUDY)")
    options = StudyOptions(lists=args.lists, seed=args.seed, save=args.save, title=args.title,
                           consent=args.consent, instructions=args.instructions)
    out = build_study(args.stimuli, args.out, options)
    study = load_study(out)
    originals = len({v.original for v in study.videos.values()})
    steps = sum(study.videos[v].steps for v in study.lists[0])
    print(f"study written to {out}: {len(study.videos)} videos ({originals} originals), {len(study.lists)} "
          f"lists of {len(study.lists[0])} videos, {steps} questions per participant")
    print(f"try it: socialmdp study serve {out}, then open "
          f"http://127.0.0.1:8000/index.html?participant=P001")
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from socialmdp.study.server import serve

    return serve(args.folder, args.host, args.port)


def cmd_status(args: argparse.Namespace) -> int:
    from socialmdp.study.data import load_study
    from socialmdp.study.server import summary

    done = summary(load_study(args.folder))
    lists = ", ".join(f"list {k}: {n}" for k, n in done["per_list"].items())
    print(f"{done['count']} finished ({lists}): {', '.join(done['finished']) or 'nobody yet'}")
    return 0
