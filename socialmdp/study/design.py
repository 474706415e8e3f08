"""Counterbalancing: the videos each participant sees, in which variant and order, and the list an id gets.

Every list holds each original video once, as one of its variants (the original, mirror, swap, ...), chosen by
a cyclic Latin square: original ``i`` of list ``s`` is shown as variant ``(i + s) mod V``. Over any ``V``
consecutive lists each original is shown in every variant once, and within a list the variants are spread
evenly over the videos. The order within a list is a seeded shuffle (one ``np.random.Generator`` per list,
seeded ``[seed, s]``), so two lists differ in order too, and a rebuilt study has the same lists.

A participant is given list ``?list=K`` when the link says so, else list ``fnv1a(id) mod N + 1``: the same id
always gets the same list, with no server needed (the page computes the same hash, `list_of`).
"""

from __future__ import annotations

import re

import numpy as np

from socialmdp.study.stimulus_set import ORIGINAL, StudyVideo

#: Participant ids: letters, digits, ``_`` and ``-``, 1-64 characters (safe as file names and in URLs).
PARTICIPANT_ID = re.compile(r"[A-Za-z0-9_-]{1,64}")


def check_participant_id(participant: str) -> str:
    """Returns ``participant`` if it is a valid id (`PARTICIPANT_ID`).

    Raises:
        ValueError: naming the id and the rule.
    """
    if not isinstance(participant, str) or not PARTICIPANT_ID.fullmatch(participant):
        raise ValueError(f"participant id {participant!r} is not valid: 1-64 letters, digits, '_' or '-'")
    return participant


def fnv1a(text: str) -> int:
    """32-bit FNV-1a of the UTF-8 bytes (the page's ``fnv1a`` in experiment.js gives the same number)."""
    h = 0x811C9DC5
    for byte in text.encode("utf-8"):
        h = ((h ^ byte) * 0x01000193) & 0xFFFFFFFF
    return h


def list_of(participant: str, lists: int) -> int:
    """The list (1-based) a participant id gets when the link names none."""
    return fnv1a(check_participant_id(participant)) % lists + 1


def variant_groups(videos: list[StudyVideo]) -> list[list[StudyVideo]]:
    """The videos grouped by original, in manifest order; in each group the original first, then its
    variants by name."""
    groups: dict[str, list[StudyVideo]] = {}
    for v in videos:
        groups.setdefault(v.original, []).append(v)
    return [sorted(g, key=lambda v: (v.variant != ORIGINAL, v.variant)) for g in groups.values()]


def trial_lists(videos: list[StudyVideo], lists: int, seed: int = 0) -> list[list[str]]:
    """The video ids of each list, in the order shown.

    Args:
        videos: The set (`read_stimulus_set`).
        lists: How many lists (at least 1; a multiple of the number of variants balances them exactly).
        seed: Seeds every list's shuffle.

    Returns:
        ``lists`` lists, each with one video per original.
    """
    if lists < 1:
        raise ValueError(f"--lists must be >= 1, got {lists}")
    groups = variant_groups(videos)
    out = []
    for s in range(lists):
        chosen = [g[(i + s) % len(g)].id for i, g in enumerate(groups)]
        order = np.random.default_rng([seed, s]).permutation(len(chosen))
        out.append([chosen[j] for j in order])
    return out
