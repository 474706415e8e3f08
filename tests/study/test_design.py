"""Counterbalancing: one video per original per list, variants by a Latin square, seeded orders, and the
participant-to-list hash the page shares."""

from collections import Counter

from socialmdp.study.design import fnv1a, list_of, trial_lists
from socialmdp.study.stimulus_set import StudyVideo

VARIANTS = ("original", "mirror", "swap")


def video(n: int, variant: str) -> StudyVideo:
    base = f"s{n:02d}"
    return StudyVideo(id=base if variant == "original" else f"{base}_{variant}", file="x.mp4", poster=None,
                      original=base, variant=variant, scenario=n, levels=(2, 2),
                      roles=("red", "yellow") if variant == "swap" else ("yellow", "red"), fps=30.0,
                      pauses=(0.5,), goals=("axe->tree",), sha256="")


VIDEOS = [video(n, v) for n in range(1, 13) for v in VARIANTS]


def test_each_list_shows_every_original_once_with_the_variants_spread_evenly():
    lists = trial_lists(VIDEOS, lists=6, seed=0)
    by_id = {v.id: v for v in VIDEOS}
    for ids in lists:
        assert sorted(by_id[i].original for i in ids) == sorted({v.original for v in VIDEOS})
        assert Counter(by_id[i].variant for i in ids) == {"original": 4, "mirror": 4, "swap": 4}
    for start in (0, 3):  # any 3 consecutive lists show each original in each variant once
        for n in range(1, 13):
            shown = [by_id[i].variant for ids in lists[start:start + 3] for i in ids
                     if by_id[i].original == f"s{n:02d}"]
            assert sorted(shown) == sorted(VARIANTS)


def test_orders_are_seeded_shuffles():
    a, b = trial_lists(VIDEOS, 4, seed=0), trial_lists(VIDEOS, 4, seed=0)
    assert a == b
    assert trial_lists(VIDEOS, 4, seed=1) != a
    assert a[0] != a[3]  # lists 1 and 4 show the same videos, in other orders
    assert sorted(a[0]) == sorted(a[3])


def test_fnv1a_matches_the_published_test_vectors_and_lists_are_stable():
    assert fnv1a("") == 0x811C9DC5
    assert fnv1a("a") == 0xE40C292C
    assert fnv1a("foobar") == 0xBF9CF968
    assert list_of("P001", 6) == list_of("P001", 6) == fnv1a("P001") % 6 + 1
    assert {list_of(f"P{i:03d}", 6) for i in range(60)} == set(range(1, 7))
