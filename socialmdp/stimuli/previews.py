"""Pictures for a person checking a set at a glance: a poster per video, a contact sheet per batch.

The poster is a video's first frame as a PNG beside it (``<stem>.poster.png``; HTML's ``<video poster=...>``
shows it before playback). The step strip (``<stem>.steps.png``) is one thumbnail per discrete step, taken at
the step's first frame (the sidecar's ``steps[k]["first_frame"]``; one a second for a sidecar without steps).
Strips are made by the batch worker right after its video, in parallel; the contact sheet stacks them, one
labelled row per video, when the batch ends.
"""

from __future__ import annotations

import json
import os
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path

import imageio.v2 as imageio
import imageio_ffmpeg
import numpy as np

from socialmdp.atomic import atomic_write
from socialmdp.video.mp4 import DEFAULT_FPS, partial_path
from socialmdp.video.render import burn_caption

#: Suffix of a video's poster (its first frame).
POSTER_SUFFIX = ".poster.png"
#: Suffix of a video's step strip.
STRIP_SUFFIX = ".steps.png"
#: Name of a batch's contact sheet.
CONTACT_SHEET_NAME = "contact_sheet.png"
#: Width of a thumbnail in pixels: 30 steps make a 2,400-pixel row, 144 videos a sheet of about 2400x10000.
THUMB_WIDTH = 80
#: Height of the label band above each row of the contact sheet, pixels (the 3x5 font at scale 1, padded).
LABEL_HEIGHT = 9


def write_png(path: Path, image: np.ndarray) -> Path:
    """Writes an RGB image (H, W, 3) uint8 as PNG, atomically."""
    return atomic_write(path, lambda p: imageio.imwrite(p, image, format="PNG"), tmp=partial_path(path))


def step_frames(sidecar: dict) -> list[int]:
    """Frame indices to show, one per step: ``steps[k]["first_frame"]``, or one a second without steps."""
    steps = sidecar.get("steps")
    if steps and all(isinstance(s, dict) and s.get("first_frame") is not None for s in steps):
        return [int(s["first_frame"]) for s in steps]
    count = len(sidecar.get("frames", ())) or 1
    fps = float(sidecar.get("video", {}).get("fps", DEFAULT_FPS))
    return list(range(0, count, max(1, round(fps))))


def decode_frames(video: Path, indices: Sequence[int], width: int) -> np.ndarray:
    """Decodes the frames ``indices`` of a video, scaled to ``width`` pixels wide, in one ffmpeg pass.

    ffmpeg's ``select`` filter picks the frames as it decodes (C speed, no Python per frame), and only the
    chosen ones are scaled and sent back.

    Returns:
        Array (len(unique indices), h, width, 3) uint8, in increasing frame order; fewer rows when an index
        is past the end.
    """
    wanted = sorted(set(int(i) for i in indices))
    expression = "+".join(f"eq(n\\,{i})" for i in wanted)
    probe = imageio.get_reader(video, format="FFMPEG")
    try:
        src_w, src_h = probe.get_meta_data()["size"]
    finally:
        probe.close()
    height = thumb_height(src_w, src_h, width)
    command = [imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(video),
               "-vf", f"select='{expression}',scale={width}:{height}:flags=area", "-fps_mode", "passthrough",
               "-f", "rawvideo", "-pix_fmt", "rgb24", "-"]
    raw = subprocess.run(command, capture_output=True, check=True, timeout=300).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(-1, height, width, 3)


def write_previews(video: Path, sidecar: Path, *, thumb_width: int = THUMB_WIDTH,
                   openings: Mapping[int, np.ndarray] | None = None) -> tuple[Path, Path]:
    """Writes a video's poster (first frame, full size) and its step strip.

    Args:
        video: the MP4.
        sidecar: its JSON sidecar.
        thumb_width: width of each thumbnail of the strip, pixels.
        openings: the video's images by frame index as they were encoded (``StepVideo.openings``); when
            they hold frame 0 and every step's first frame, and the frame's sides are whole multiples of the
            thumbnail's, the pictures come from them (the thumbnails averaged over blocks of pixels, as
            ffmpeg's ``area`` scaling does) and the video is not decoded again.

    Returns:
        The poster's and the strip's paths (``<stem>.poster.png``, ``<stem>.steps.png``).
    """
    stem = video.with_suffix("")
    indices = step_frames(json.loads(sidecar.read_text(encoding="utf-8")))
    if openings and all(i in openings for i in (0, *indices)) and block_size(openings[0], thumb_width):
        first, chosen = openings[0], np.stack([area_thumbnail(openings[i], thumb_width)
                                               for i in sorted(set(indices))])
    else:
        reader = imageio.get_reader(video, format="FFMPEG")
        try:
            first = next(iter(reader))
        finally:
            reader.close()
        chosen = decode_frames(video, indices, thumb_width)
    poster = write_png(stem.with_name(stem.name + POSTER_SUFFIX), first)
    by_index = dict(zip(sorted(set(indices)), chosen))
    thumbs = [by_index.get(i, np.zeros_like(chosen[0])) for i in indices]  # repeated or missing steps kept
    strip = write_png(stem.with_name(stem.name + STRIP_SUFFIX), np.concatenate(thumbs, axis=1))
    return poster, strip


def block_size(image: np.ndarray, width: int) -> int | None:
    """The side of the square pixel blocks that make ``image`` ``width`` pixels wide at an even height
    (`decode_frames`' size), or None when its sides are not whole multiples of such a thumbnail's."""
    h, w = image.shape[:2]
    if w % width:
        return None
    k = w // width
    return k if thumb_height(w, h, width) * k == h else None


def thumb_height(src_w: int, src_h: int, width: int) -> int:
    """The height of a ``width``-wide thumbnail of a ``src_w`` x ``src_h`` frame: the aspect kept, even."""
    return max(2, round(src_h * width / src_w / 2) * 2)


def area_thumbnail(image: np.ndarray, width: int) -> np.ndarray:
    """``image`` (H, W, 3) uint8 made ``width`` pixels wide by averaging square blocks (`block_size`)."""
    k = block_size(image, width)
    if k is None:
        raise ValueError(f"a {image.shape[1]}x{image.shape[0]} frame is no whole multiple of a {width}-wide "
                         "thumbnail")
    h, w = image.shape[0] // k, image.shape[1] // k
    blocks = image.reshape(h, k, w, k, 3).mean(axis=(1, 3))
    return np.rint(blocks).astype(np.uint8)


def contact_sheet(rows: Sequence[tuple[str, np.ndarray]]) -> np.ndarray:
    """Stacks step strips into one image, each under a band with its label.

    Args:
        rows: (label, strip) pairs; strips (h, w_i, 3) uint8 of one height, any widths.

    Returns:
        Image (len(rows) * (LABEL_HEIGHT + h), max w_i, 3) uint8; rows padded on the right with white.
    """
    height = max(strip.shape[0] for _, strip in rows)
    width = max(strip.shape[1] for _, strip in rows)
    sheet = np.full((len(rows) * (LABEL_HEIGHT + height), width, 3), 255, dtype=np.uint8)
    for k, (label, strip) in enumerate(rows):
        top = k * (LABEL_HEIGHT + height)
        band = sheet[top:top + LABEL_HEIGHT]
        band[:] = 96
        burn_caption(band, label, scale=1)
        sheet[top + LABEL_HEIGHT:top + LABEL_HEIGHT + strip.shape[0], :strip.shape[1]] = strip
    return sheet


def write_contact_sheet(out_dir: str | os.PathLike[str], stems: Sequence[str]) -> Path | None:
    """Writes ``contact_sheet.png`` in ``out_dir`` from the step strips of ``stems`` (in that order).

    Returns:
        The sheet's path, or None when no stem has a strip.
    """
    out = Path(out_dir)
    rows = [(stem, imageio.imread(out / f"{stem}{STRIP_SUFFIX}")[..., :3]) for stem in stems
            if (out / f"{stem}{STRIP_SUFFIX}").is_file()]
    if not rows:
        return None
    return write_png(out / CONTACT_SHEET_NAME, contact_sheet(rows))
