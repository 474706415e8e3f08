"""Before/after check of a refactor: the 72 discrete trajectories and the demo sidecars of a source tree.

Writes, through the command line of the tree given (so that any past commit can be measured the same way):

- ``discrete/sNN.json``: ``socialmdp run --scenario NN --no-timings --out ...`` for the 72 paper scenarios;
- ``demo/``: ``socialmdp demo --workers 1`` (six videos, their sidecars and the manifest).

Then ``--compare A B`` reports every file that differs, ignoring what must differ between two trees: a
sidecar's ``software`` block (it names the git commit) and the manifest (it holds times and hashes of the
sidecars). ``--named`` also ignores the fields issue 11 added on purpose after its interface landed: the
``settings`` record, the planner fields ``state_budget``, ``prune_below`` and ``sweeps`` in ``config`` and a
sidecar's ``planner``, and ``robot`` in the physics block. Usage (from a checkout, ``MUJOCO_GL=egl``)::

    git worktree add --detach /tmp/ref c5d4669
    python -m tests.env.reference_outputs --tree /tmp/ref --out /tmp/ref_out
    python -m tests.env.reference_outputs --tree . --out /tmp/new_out
    python -m tests.env.reference_outputs --compare /tmp/ref_out /tmp/new_out
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

#: Sidecar fields that name the software, not the episode.
VOLATILE_SIDECAR_FIELDS = ("software",)
#: Planner fields added to ``config`` on purpose (issue 11: the trajectory records every setting).
ADDED_PLANNER_FIELDS = ("state_budget", "prune_below", "sweeps")


def _drop_named_changes(data: dict) -> None:
    data.pop("settings", None)
    for key in ("config", "planner"):
        for name in ADDED_PLANNER_FIELDS:
            data.get(key, {}).pop(name, None)
    for key in ("physical", "physics"):
        if isinstance(data.get(key), dict):
            data[key].pop("robot", None)


def _cli(tree: Path, args: list[str]) -> None:
    env = dict(os.environ, PYTHONPATH=str(tree), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    subprocess.run([sys.executable, "-m", "socialmdp.cli", *args], cwd=tree, env=env, check=True,
                   stdout=subprocess.DEVNULL)


def write_outputs(tree: Path, out: Path, scenarios: range = range(1, 73), demo: bool = True) -> None:
    """Writes the discrete trajectories and the demo of ``tree`` into ``out``."""
    (out / "discrete").mkdir(parents=True, exist_ok=True)
    for n in scenarios:
        path = (out / "discrete" / f"s{n:02d}.json").resolve()
        if not path.exists():
            _cli(tree, ["run", "--scenario", str(n), "--no-timings", "--out", str(path)])
    if demo:
        _cli(tree, ["demo", "--workers", "1", "--out", str((out / "demo").resolve())])


def _normalised(path: Path, named: bool) -> object:
    if path.suffix != ".json":
        return path.read_bytes()
    data = json.loads(path.read_text())
    if isinstance(data, dict) and data.get("kind") == "socialmdp.stimulus":
        for key in VOLATILE_SIDECAR_FIELDS:
            data.pop(key, None)
    if named and isinstance(data, dict):
        _drop_named_changes(data)
    return data


def compare(a: Path, b: Path, named: bool = False) -> list[str]:
    """Relative paths that differ between two output folders (or exist in one only)."""
    names = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    names |= {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    differ = []
    for name in sorted(names):
        if name.name == "manifest.json":
            continue
        pa, pb = a / name, b / name
        if not (pa.is_file() and pb.is_file()) or _normalised(pa, named) != _normalised(pb, named):
            differ.append(str(name))
    return differ


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tree", type=Path, help="source tree to run")
    parser.add_argument("--out", type=Path, help="folder for its outputs")
    parser.add_argument("--no-demo", action="store_true", help="only the 72 discrete trajectories")
    parser.add_argument("--demo-only", action="store_true", help="only the demo (the 72: planning_bench)")
    parser.add_argument("--compare", type=Path, nargs=2, metavar=("A", "B"))
    parser.add_argument("--named", action="store_true", help="ignore the named, intended changes")
    args = parser.parse_args(argv)
    if args.compare:
        differ = compare(*args.compare, named=args.named)
        for name in differ:
            print(f"differs: {name}")
        n = sum(1 for p in args.compare[0].rglob("*") if p.is_file())
        print(f"{n - len(differ)} of {n} files identical" if differ else f"all {n} files identical")
        return 1 if differ else 0
    if args.tree is None or args.out is None:
        parser.error("give --tree and --out, or --compare A B")
    scenarios = range(0) if args.demo_only else range(1, 73)
    write_outputs(args.tree.resolve(), args.out, scenarios=scenarios, demo=not args.no_demo)
    return 0


if __name__ == "__main__":
    sys.exit(main())
