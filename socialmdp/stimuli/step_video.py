"""Step-locked frames: record each simulated frame's state, render each step's video frames when it ends.

The episode loop calls :meth:`StepVideo.record` on every simulated frame and :meth:`StepVideo.end_step`
after every discrete step; only then is the step's length known, so only then can its frames be chosen
(:class:`socialmdp.video.timing.StepLockedTimeline`). States are ``qpos`` copies (tens of numbers a frame);
each chosen one is put into a render-only ``MjData`` (``mj_forward``), rendered once, and written to the
video and to its variants (``mirror``: the same frame flipped; ``swap``: rendered again with the robots'
paint exchanged; ``top`` / ``stage``: rendered again from that camera), so variants cost no planning or
physics.

A state that differs from the last rendered one by at most `STILL_QPOS` in every ``qpos`` coordinate shows
that state's images again instead of rendering (its sidecar record keeps its own time and poses): in the
default videos about 60 % of the frames show a scene at rest (robots holding, objects lying), whose
coordinates move by less than 1e-9 from frame to frame, while a pixel of a 640x480 frame spans ~8 mm.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from typing import Any

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl  # noqa: F401

import mujoco
import numpy as np

from socialmdp.video.render import FrameRenderer, burn_caption
from socialmdp.video.timing import Shot, StepLockedTimeline
from socialmdp.video.variants import CAMERA_VARIANTS, mirror_frame, swapped_paint
from socialmdp.video.mp4 import VideoWriter

#: Largest change of any ``qpos`` coordinate (metres, radians, quaternion components) from the last rendered
#: state for which a state shows that state's images again (see the module docstring).
STILL_QPOS = 1e-6

#: ``poses(data) -> {entity: [x, y, yaw]}`` for a frame's sidecar record.
PoseReader = Callable[[mujoco.MjData], Mapping[str, list[float]]]
#: ``caption(step, time) -> text or None`` burnt into a frame.
Captioner = Callable[[int | None, float], str | None]


class StepVideo:
    """Frames of one episode for one video and its variants (see the module docstring).

    Args:
        model: the scene.
        renderer: a :class:`FrameRenderer` of ``model``.
        timeline: decides which recorded state each frame shows.
        writers: ``{"": main writer, "mirror": ..., "swap": ...}``; the main one is required.
        poses: reads the sidecar poses of a state.
        caption: debugging caption, or None.
        timings: object with ``rendering``, ``encoding`` and ``after_frame`` float attributes, added to.
        after_frame: ``after_frame(model, data, record)`` after each newly rendered frame is encoded (held
            frames and frames at rest, `STILL_QPOS`, repeat an image and are not reported), with the
            render-only data of that state.
    """

    def __init__(self, model: mujoco.MjModel, renderer: FrameRenderer, timeline: StepLockedTimeline,
                 writers: Mapping[str, VideoWriter], poses: PoseReader, caption: Captioner | None = None,
                 timings: Any = None, after_frame: Callable[..., None] | None = None) -> None:
        if "" not in writers:
            raise ValueError("writers needs the main video under the key ''")
        self.model = model
        self.renderer = renderer
        self.timeline = timeline
        self.writers = dict(writers)
        self.poses = poses
        self.caption = caption
        self.timings = timings
        self.after_frame = after_frame
        self._scratch = mujoco.MjData(model)
        self._pending: list[tuple[float, np.ndarray]] = []
        self._step = 0
        self._shown: np.ndarray | None = None  # qpos of the last rendered state
        self._plain: dict[str, np.ndarray] = {}  # its images, without caption
        self.openings: dict[int, np.ndarray] = {}
        """The video's image by frame index at frame 0 and wherever a step begins: the poster and the step
        strip are drawn from them (`socialmdp.stimuli.previews`) instead of decoding the video again."""

    def record(self, sim_time: float, data: mujoco.MjData) -> None:
        """Keeps the state of one simulated frame of the step under way."""
        self._pending.append((float(sim_time), data.qpos.copy()))

    def end_step(self) -> None:
        """Renders the frames of the step that just ended."""
        shots = self.timeline.step(self._step, self._pending)
        self._step += 1
        self._pending = []
        self._render(shots)

    def finish(self) -> None:
        """Renders what was recorded after the last step ended (if any) as one more step, then the tail."""
        if self._pending:
            self.end_step()
        self._render(self.timeline.finish())

    def _render(self, shots: list[Shot]) -> None:
        last_state, images, poses = None, None, None
        for shot in shots:
            t0 = time.perf_counter()
            fresh = shot.state is not last_state  # held frames reuse the images
            rendered = False
            if fresh:
                self._scratch.qpos[:] = shot.state
                self._scratch.time = shot.time
                mujoco.mj_forward(self.model, self._scratch)
                if self._shown is None or np.abs(shot.state - self._shown).max() > STILL_QPOS:
                    self._plain = self._views()
                    self._shown, rendered = shot.state, True
                images = self._captioned(self.caption(shot.step, shot.time) if self.caption else None)
                poses = self.poses(self._scratch)
                last_state = shot.state
            record = {"time": round(shot.time, 6), "step": shot.step, "phase": shot.phase, "poses": poses}
            main = self.writers[""]
            if not main.records or shot.step != main.records[-1]["step"]:
                self.openings[main.frame_count] = images[""]
            t1 = time.perf_counter()
            for name, writer in self.writers.items():
                writer.append(images[name], record)
            t2 = time.perf_counter()
            if self.after_frame is not None and rendered:
                self.after_frame(self.model, self._scratch, self.writers[""].records[-1])
            if self.timings is not None:
                self.timings.rendering += t1 - t0
                self.timings.encoding += t2 - t1
                self.timings.after_frame += time.perf_counter() - t2

    def _views(self) -> dict[str, np.ndarray]:
        """The scratch state's images without caption: the video's and each re-rendered variant's."""
        views = {"": self.renderer.render(self._scratch)}
        if "swap" in self.writers:
            with swapped_paint(self.model):
                views["swap"] = self.renderer.render(self._scratch)
        for camera in CAMERA_VARIANTS:
            if camera in self.writers:
                views[camera] = self.renderer.render(self._scratch, camera=camera)
        return views

    def _captioned(self, caption: str | None) -> dict[str, np.ndarray]:
        """Each writer's image: the views, ``caption`` burnt into copies, and the video's image mirrored."""
        images = {name: burn_caption(view.copy(), caption) if caption else view
                  for name, view in self._plain.items()}
        if "mirror" in self.writers:
            images["mirror"] = mirror_frame(images[""])
        return images
