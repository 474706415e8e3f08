"""How large things look on screen: each entity's visible geoms projected through a scene camera.

Used by tests and by anyone choosing a frame size: "is the bucket big enough to tell from the log at
640x480?" is a question about pixels, answered here from the model's geometry (no rendering).

Image coordinates: pixels, x to the right from the left edge, y down from the top edge (as in the frame
arrays), for a frame ``width`` x ``height`` from the named camera.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

#: Geom groups MuJoCo draws by default (``mjvOption.geomgroup``: 0, 1 and 2 on; collision geoms are 3).
VISIBLE_GROUPS = (0, 1, 2)
#: Corners of the unit cube, shape (8, 3): signs of an axis-aligned box's half sizes.
_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


@dataclass(frozen=True)
class ImageBox:
    """An axis-aligned rectangle in the image, pixels (x right, y down)."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        return self.y1 - self.y0

    @property
    def short_side(self) -> float:
        """The smaller of width and height: what decides whether a shape can be made out."""
        return min(self.width, self.height)

    @property
    def centre(self) -> tuple[float, float]:
        return (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2


def project(model: mujoco.MjModel, data: mujoco.MjData, camera: str, width: int, height: int,
            points: np.ndarray) -> np.ndarray:
    """Projects world points into a ``width`` x ``height`` frame of ``camera`` (perspective or orthographic).

    Args:
        points: world coordinates, shape (N, 3).

    Returns:
        Pixel coordinates (x right, y down), shape (N, 2).
    """
    cam = model.camera(camera)
    pos, rot = data.cam_xpos[cam.id], data.cam_xmat[cam.id].reshape(3, 3)  # columns: right, up, back
    local = (np.asarray(points, dtype=float) - pos) @ rot  # camera frame; the camera looks along -z
    if model.cam_projection[cam.id] == mujoco.mjtProjection.mjPROJ_ORTHOGRAPHIC:
        half_h = np.full(len(local), cam.fovy[0] / 2)  # fovy is the view's height in metres
    else:
        half_h = math.tan(math.radians(cam.fovy[0]) / 2) * -local[:, 2]  # fovy in degrees
    half_w = half_h * width / height
    x = (local[:, 0] / half_w + 1) * width / 2
    y = (1 - local[:, 1] / half_h) * height / 2
    return np.stack([x, y], axis=1)


def visible_geoms(model: mujoco.MjModel, root_body: str) -> np.ndarray:
    """Ids of the drawn geoms (groups 0-2, not fully transparent) of a body and all its descendants."""
    root = model.body(root_body).id
    in_tree = model.body_rootid[model.geom_bodyid] == model.body_rootid[root]
    if root != model.body_rootid[root]:  # not a top-level body: walk up each geom's body chain
        in_tree = np.array([_descends(model, b, root) for b in model.geom_bodyid])
    drawn = np.isin(model.geom_group, VISIBLE_GROUPS) & (model.geom_rgba[:, 3] > 0)
    matrgba = np.where(model.geom_matid[:, None] >= 0, model.mat_rgba[np.maximum(model.geom_matid, 0)],
                       model.geom_rgba)
    return np.flatnonzero(in_tree & drawn & (matrgba[:, 3] > 0))


def _descends(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body != ancestor and body != 0:
        body = model.body_parentid[body]
    return body == ancestor


def geom_corners(model: mujoco.MjModel, data: mujoco.MjData, geoms: Sequence[int]) -> np.ndarray:
    """World corners of each geom's bounding box in its own frame (``geom_aabb``), shape (len * 8, 3)."""
    geoms = np.asarray(geoms, dtype=int)
    aabb = model.geom_aabb[geoms]  # (G, 6): centre (3), half sizes (3), geom frame
    local = aabb[:, None, :3] + _CORNERS[None] * aabb[:, None, 3:]  # (G, 8, 3)
    rot = data.geom_xmat[geoms].reshape(-1, 3, 3)
    world = np.einsum("gij,gkj->gki", rot, local) + data.geom_xpos[geoms][:, None, :]  # x = R p + t
    return world.reshape(-1, 3)


def entity_box(model: mujoco.MjModel, data: mujoco.MjData, root_body: str, camera: str, width: int,
               height: int) -> ImageBox:
    """The image rectangle that holds every drawn geom of an entity (its bodies' geoms' projected boxes).

    An outer bound on the entity's silhouette: tight for boxes seen square, a little generous for round or
    slanted shapes.
    """
    corners = geom_corners(model, data, visible_geoms(model, root_body))
    xy = project(model, data, camera, width, height, corners)
    (x0, y0), (x1, y1) = xy.min(axis=0), xy.max(axis=0)
    return ImageBox(float(x0), float(y0), float(x1), float(y1))


#: Colour-vision-deficiency simulation matrices of Machado, Oliveira and Fernandes (2009), severity 1.0,
#: applied to linear RGB: protanopia, deuteranopia, tritanopia (with the identity for normal vision).
CVD_MATRICES: dict[str, np.ndarray] = {
    "normal": np.eye(3),
    "protan": np.array([[0.152286, 1.052583, -0.204868],
                        [0.114503, 0.786281, 0.099216],
                        [-0.003882, -0.048116, 1.051998]]),
    "deutan": np.array([[0.367322, 0.860646, -0.227968],
                        [0.280085, 0.672501, 0.047413],
                        [-0.011820, 0.042940, 0.968881]]),
    "tritan": np.array([[1.255528, -0.076749, -0.178779],
                        [-0.078411, 0.930809, 0.147602],
                        [0.004733, 0.691367, 0.303900]]),
}


def _to_linear(srgb: np.ndarray) -> np.ndarray:
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)


def _to_srgb(linear: np.ndarray) -> np.ndarray:
    linear = np.clip(linear, 0.0, 1.0)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


def simulate_cvd(rgb: np.ndarray, kind: str) -> np.ndarray:
    """How sRGB colours look to a dichromat: ``srgb(M @ linear(rgb))``.

    Args:
        rgb: sRGB colours in [0, 1], shape (..., 3).
        kind: a key of :data:`CVD_MATRICES`.

    Returns:
        Simulated sRGB colours, shape (..., 3).
    """
    return _to_srgb(_to_linear(np.asarray(rgb, dtype=float)) @ CVD_MATRICES[kind].T)


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """CIELAB (D65) of sRGB colours in [0, 1], shape (..., 3) -> (..., 3) as (L*, a*, b*)."""
    xyz = _to_linear(np.asarray(rgb, dtype=float)) @ np.array([[0.4124, 0.3576, 0.1805],
                                                               [0.2126, 0.7152, 0.0722],
                                                               [0.0193, 0.1192, 0.9505]]).T
    t = xyz / np.array([0.95047, 1.0, 1.08883])
    f = np.where(t > (6 / 29) ** 3, np.cbrt(t), t / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], -1)


def delta_e(rgb_a: np.ndarray, rgb_b: np.ndarray) -> np.ndarray:
    """CIE76 colour difference (Euclidean distance in CIELAB) of sRGB colours; about 2.3 is just noticeable,
    over 20 reads as a different colour at a glance."""
    return np.linalg.norm(srgb_to_lab(rgb_a) - srgb_to_lab(rgb_b), axis=-1)
