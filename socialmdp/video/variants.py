"""Counterbalanced variants of one rendered episode, made without re-planning or re-simulating.

- ``mirror``: left and right exchanged. Frames are flipped horizontally, which in both cameras (``top`` and
  ``stage`` look along +y or down with image right = +x) is the world mirrored in x. The sidecar follows:
  poses ``[x, y, yaw] -> [-x, y, pi - yaw]``, cells ``[row, col] -> [row, W - 1 - col]``, actions "left"
  and "right" exchanged, the layout's map read right to left. Lights and shadows are mirrored too.
- ``swap``: the robots' colours exchanged: the robot that was yellow is painted red and plays, under that
  colour, the role it had. Frames are rendered again with the two ``paint`` materials exchanged (the same
  states); in the sidecar every key and name "yellow" becomes "red" and back (agents, cells, actions,
  beliefs, poses, the map's Y and R), so that it describes what is seen.

- ``top`` / ``stage``: the same episode seen from the other scene camera (rendered again from the same
  states); the sidecar's ``render.camera`` says which.

Each variant is a video of its own, ``<stem>_<variant>.mp4`` with its sidecar, whose ``variant`` section
names the original (``of``), so that a study script can pair them.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

#: Variants that show the episode from another scene camera (`socialmdp.settings.CAMERAS`).
CAMERA_VARIANTS: tuple[str, ...] = ("top", "stage")
#: The variants, in the order they are written.
VARIANTS: tuple[str, ...] = ("mirror", "swap", *CAMERA_VARIANTS)
_ACTION_MIRROR = {"left": "right", "right": "left"}
_AGENT_SWAP = {"yellow": "red", "red": "yellow"}
_MAP_SWAP = str.maketrans({"Y": "R", "R": "Y"})


def parse_variants(text: str) -> tuple[str, ...]:
    """``"mirror,swap"`` -> ``("mirror", "swap")``; "" -> ().

    Raises:
        ValueError: an unknown or repeated variant (the message lists the known ones).
    """
    chosen = tuple(part.strip() for part in text.split(",") if part.strip())
    unknown = [v for v in chosen if v not in VARIANTS]
    if unknown or len(set(chosen)) != len(chosen):
        raise ValueError(f"variants={text!r}: each must be one of {', '.join(VARIANTS)}, at most once")
    return chosen


def variant_stem(stem: str, variant: str) -> str:
    """The variant's file stem: ``variant_stem("s35_y2_r1_stage", "mirror") == "s35_y2_r1_stage_mirror"``."""
    return f"{stem}_{variant}"


def mirror_frame(frame: np.ndarray) -> np.ndarray:
    """A frame (H, W, 3) flipped left to right, as a contiguous array."""
    return np.ascontiguousarray(frame[:, ::-1])


def mirror_pose(pose: Sequence[float]) -> list[float]:
    """``[x, y, yaw] -> [-x, y, pi - yaw]`` (yaw wrapped to (-pi, pi])."""
    x, y, yaw = pose
    mirrored = math.pi - yaw
    mirrored = math.atan2(math.sin(mirrored), math.cos(mirrored))
    return [round(-x, 6) + 0.0, y, round(mirrored, 6)]


def mirror_sidecar(payload: Mapping[str, Any]) -> dict[str, Any]:
    """The sidecar of the mirrored video (see the module docstring)."""
    width = len(payload["scenario"]["layout"]["map"][0])
    out = _deep_copy(payload)
    for record in out.get("frames", ()):
        record["poses"] = {name: mirror_pose(p) for name, p in record.get("poses", {}).items()}
    out["landmarks"] = {name: mirror_pose(p) for name, p in out.get("landmarks", {}).items()}
    out["scenario"]["layout"]["map"] = [row[::-1] for row in out["scenario"]["layout"]["map"]]

    def cells(mapping: dict[str, Any]) -> dict[str, Any]:
        return {name: [rc[0], width - 1 - rc[1]] if isinstance(rc, list) and len(rc) == 2 else rc
                for name, rc in mapping.items()}

    for step in out.get("steps", ()):
        for key in ("cells", "intended", "observed"):
            if isinstance(step.get(key), dict):
                step[key] = cells(step[key])
        if isinstance(step.get("actions"), dict):
            step["actions"] = {name: _ACTION_MIRROR.get(a, a) for name, a in step["actions"].items()}
    for step in out.get("physical_report", {}).get("steps", ()):
        for key in ("intended", "observed"):
            if isinstance(step.get(key), dict):
                step[key] = cells(step[key])
    if isinstance(out.get("final_cells"), dict):
        out["final_cells"] = cells(out["final_cells"])
    return out


def _deep_copy(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_deep_copy(v) for v in value]
    return value


def _swap(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {_AGENT_SWAP.get(k, k): _swap(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_swap(v) for v in value]
    if isinstance(value, str):
        return _AGENT_SWAP.get(value, value)
    return value


def swap_sidecar(payload: Mapping[str, Any]) -> dict[str, Any]:
    """The sidecar of the colour-swapped video: "yellow" and "red" exchanged everywhere, keys and names."""
    out = _swap(payload)
    layout = out["scenario"]["layout"]
    layout["map"] = [row.translate(_MAP_SWAP) for row in layout["map"]]
    return out


def with_variant(payload: Mapping[str, Any], variant: str, original_stem: str, file: str) -> dict[str, Any]:
    """The variant's sidecar: transformed, its ``video.file`` renamed, and a ``variant`` section."""
    if variant in CAMERA_VARIANTS:
        out = _deep_copy(payload)
        out["render"] = {**out.get("render", {}), "camera": variant}
        meaning = f"the same episode seen from the '{variant}' camera (re-rendered from the same states)"
    else:
        out = {"mirror": mirror_sidecar, "swap": swap_sidecar}[variant](payload)
        meaning = {"mirror": "left and right exchanged (frames flipped; x, yaw, columns and left/right "
                             "actions mirrored)",
                   "swap": "robot colours exchanged (re-rendered; 'yellow' and 'red' exchanged throughout "
                           "this sidecar)"}[variant]
    out["video"] = {**out["video"], "file": file}
    out["variant"] = {"name": variant, "of": original_stem, "meaning": meaning}
    return out


#: The materials `swapped_paint` exchanges: each robot's ``paint``
#: (``socialmdp.physical.scene.PAINT_MATERIAL`` under the robot's prefix); both built-in robot kinds have it.
PAINT_MATERIALS: tuple[str, str] = ("yellow/paint", "red/paint")


def check_swappable(model: Any, robot_kind: str, materials: tuple[str, str] = PAINT_MATERIALS) -> None:
    """Checks that the ``swap`` variant can repaint ``model``'s robots.

    Raises:
        ValueError: naming the robot kind and the missing materials, when the model lacks either.
    """
    missing = [name for name in materials if not _has_material(model, name)]
    if missing:
        raise ValueError(f"variants=swap: robot kind {robot_kind!r} has no material {', '.join(missing)} to "
                         "exchange (the swap variant repaints each robot's 'paint' material)")


def _has_material(model: Any, name: str) -> bool:
    try:
        model.material(name)
    except KeyError:
        return False
    return True


@contextlib.contextmanager
def swapped_paint(model: Any, materials: tuple[str, str] = PAINT_MATERIALS) -> Iterator[None]:
    """Within the block the two robots' paint colours are exchanged in ``model`` (restored afterwards)."""
    check_swappable(model, "of this model", materials)
    a, b = (model.material(name).id for name in materials)
    saved = model.mat_rgba[[a, b]].copy()
    model.mat_rgba[a], model.mat_rgba[b] = saved[1], saved[0]
    try:
        yield
    finally:
        model.mat_rgba[[a, b]] = saved
