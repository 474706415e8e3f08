"""The best signature rate any measured reading gives, interaction by interaction (a ceiling of them all).

Reads every per-robot ``signatures*.csv`` that `socialmdp signatures` wrote into a folder (docs/figures
holds one per reading of docs/READINGS.md), groups the files by the set of cases they judge (the
paper's 72, 20 random layouts), and prints, per set and interaction, the largest share of robots whose
signature holds in any one file, and which files give it. No one model reaches every row at once.

``python -m benchmarks.signature_ceiling docs/figures``
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

from socialmdp.inference.experiments.signature_report import read_verdicts

SETS = {"signatures_72": "the 72", "signatures_random20": "20 random layouts"}
"""File-name prefixes of the case sets compared (other sets, e.g. ``--partners same``, are left out)."""
LEFT_OUT = ("partners_same",)


def rates(path: Path) -> dict[str, tuple[int, int]]:
    """``{interaction: (robots whose signature holds, robots)}`` of one signatures.csv
    (`signature_report.read_verdicts`)."""
    counts: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for social, holds in read_verdicts(path).values():
        counts[social][0] += holds
        counts[social][1] += 1
    return {k: (v[0], v[1]) for k, v in counts.items()}


def ceiling(folder: Path) -> dict[str, dict[str, tuple[int, int, list[str]]]]:
    """``{set: {interaction: (holds, robots, [readings giving it])}}`` over the CSVs in ``folder``."""
    best: dict[str, dict[str, tuple[int, int, list[str]]]] = {name: {} for name in SETS.values()}
    for path in sorted(folder.glob("signatures_*.csv")):
        prefix = next((p for p in SETS if path.stem == p or path.stem.startswith(p + "_")), None)
        if prefix is None or any(word in path.stem for word in LEFT_OUT):
            continue
        reading = path.stem[len(prefix):].lstrip("_") or "default"
        table = best[SETS[prefix]]
        for social, (holds, n) in rates(path).items():
            top = table.get(social)
            if top is None or holds / n > top[0] / top[1]:
                table[social] = (holds, n, [reading])
            elif holds / n == top[0] / top[1]:
                top[2].append(reading)
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", type=Path, help="where the signatures_*.csv files are")
    args = parser.parse_args(argv)
    if not args.folder.is_dir():
        parser.error(f"folder {str(args.folder)!r} does not exist")
    for name, table in ceiling(args.folder).items():
        print(f"{name}:")
        for social, (holds, n, readings) in sorted(table.items()):
            print(f"  {social:12s} {holds:3d} / {n:3d} ({holds / n:4.0%})  {', '.join(readings)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
