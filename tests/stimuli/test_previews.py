"""Posters and the contact sheet: the right frames (each step's first), in the right places."""

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from socialmdp.stimuli import batch, previews
from socialmdp.video import mp4 as video

#: One colour per step; a step's frames darken as it goes, so its first frame is told from the others.
STEP_COLOURS = np.array([[230, 159, 0], [86, 180, 233], [0, 158, 115], [213, 94, 0]], dtype=np.uint8)
FRAMES_PER_STEP = (3, 5, 2, 4)


def coloured_steps(video_path: Path, sidecar_path: Path, *, shift: int = 0) -> int:
    """A batch job: 64x48 frames, flat colour per step, steps of unequal length, sidecar with step spans."""
    steps, frame = [], 0
    with video.VideoWriter(video_path, encoder_preset="ultrafast") as writer:
        for k, count in enumerate(FRAMES_PER_STEP):
            steps.append({"first_frame": frame, "last_frame": frame + count - 1})
            for i in range(count):
                colour = STEP_COLOURS[(k + shift) % len(STEP_COLOURS)] * (1.0 - 0.25 * min(i, 1))
                writer.append(np.broadcast_to(colour.astype(np.uint8), (48, 64, 3)).copy(), {"step": k})
                frame += 1
    video.write_sidecar(sidecar_path, {"steps": steps, "frames": writer.records})
    return writer.frame_count


def close(a: np.ndarray, b: np.ndarray, tolerance: float = 12.0) -> bool:
    return bool(np.abs(a.reshape(-1, 3).mean(axis=0) - b.astype(float)).max() < tolerance)


def test_batch_writes_posters_strips_and_a_contact_sheet(tmp_path):
    jobs = [batch.Job("v0", coloured_steps), batch.Job("v1", coloured_steps, {"shift": 1})]
    summary = batch.run_batch(jobs, tmp_path, workers=0, progress=False, check_backend=False)
    assert summary.ok
    for shift, job in enumerate(jobs):
        entry = batch.load_manifest(tmp_path)[job.stem]
        poster = imageio.imread(tmp_path / entry["poster"])
        assert poster.shape == (48, 64, 3) and close(poster, STEP_COLOURS[shift])  # the first frame
    sheet = imageio.imread(tmp_path / previews.CONTACT_SHEET_NAME)
    thumb_w = previews.THUMB_WIDTH
    thumb_h = round(48 * thumb_w / 64 / 2) * 2
    row_h = previews.LABEL_HEIGHT + thumb_h
    assert sheet.shape == (2 * row_h, len(FRAMES_PER_STEP) * thumb_w, 3)
    for row in range(2):
        for k in range(len(FRAMES_PER_STEP)):
            top = row * row_h + previews.LABEL_HEIGHT
            thumb = sheet[top + 2:top + thumb_h - 2, k * thumb_w + 2:(k + 1) * thumb_w - 2]
            assert close(thumb, STEP_COLOURS[(k + row) % 4]), (row, k)  # the step's first, undarkened frame
        band = sheet[row * row_h:row * row_h + previews.LABEL_HEIGHT]
        assert (band == 255).any()  # the stem is written above its row


def test_without_step_spans_one_frame_a_second_is_shown():
    assert previews.step_frames({"frames": [{}] * 70, "video": {"fps": 30}}) == [0, 30, 60]
    assert previews.step_frames({"steps": [{"first_frame": 0}, {"first_frame": 9}]}) == [0, 9]


def textured_steps(video_path: Path, sidecar_path: Path, *, openings: bool) -> dict:
    """A batch job of 160x128 frames with detail (a gradient and the step's colour), handing the batch
    its frames at frame 0 and at each step's first frame when ``openings``."""
    steps, frame, kept = [], 0, {}
    ramp = np.linspace(0, 90, 160, dtype=np.uint8)[None, :, None]
    with video.VideoWriter(video_path, encoder_preset="ultrafast") as writer:
        for k, count in enumerate(FRAMES_PER_STEP):
            steps.append({"first_frame": frame, "last_frame": frame + count - 1})
            for i in range(count):
                base = np.broadcast_to(STEP_COLOURS[k] // 2, (128, 160, 3))
                image = (base + ramp // (1 + i)).astype(np.uint8)
                if i == 0:
                    kept[frame] = image
                writer.append(image, {"step": k})
                frame += 1
    video.write_sidecar(sidecar_path, {"steps": steps, "frames": writer.records})
    return {"frames": writer.frame_count, "openings": kept if openings else None}


def test_previews_come_from_the_frames_handed_over_without_decoding_and_match_the_decoded(tmp_path,
                                                                                          monkeypatch):
    decoded = tmp_path / "decoded"
    batch.run_batch([batch.Job("v", textured_steps, {"openings": False})], decoded, workers=0,
                    progress=False, check_backend=False)

    def no_decoding(*args, **kwargs):
        raise AssertionError("the video was decoded again")

    monkeypatch.setattr(previews, "decode_frames", no_decoding)
    kept = tmp_path / "kept"
    summary = batch.run_batch([batch.Job("v", textured_steps, {"openings": True})], kept, workers=0,
                              progress=False, check_backend=False)
    assert summary.ok
    for name in ("v.poster.png", "v.steps.png"):
        a, b = imageio.imread(kept / name).astype(int), imageio.imread(decoded / name).astype(int)
        assert a.shape == b.shape and np.abs(a - b).mean() < 2.0, name   # only the encoder's loss apart
    assert imageio.imread(kept / "v.steps.png").shape == (64, len(FRAMES_PER_STEP) * previews.THUMB_WIDTH, 3)


def test_area_thumbnails_average_whole_blocks_and_refuse_other_sizes():
    image = np.zeros((120, 160, 3), dtype=np.uint8)
    image[:, ::2] = 200                                           # columns alternate 0 and 200
    assert (previews.area_thumbnail(image, 80) == 100).all()
    assert previews.block_size(np.zeros((90, 160, 3)), 80) is None
