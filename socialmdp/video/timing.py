"""Step-locked video timing: each discrete step gets the same, chosen stretch of video.

Participants rate after each step, and a study script pauses the video at step boundaries, so step ``k``
must start at a frame known in advance::

    first_frame(k) = lead_frames + k * frames_per_step,   frames_per_step = step_seconds * fps

whatever the physics of each step took. A step whose simulation ran longer than ``step_seconds`` is
time-lapsed (states sampled evenly over the whole step, so nothing is cut); a shorter one is shown in real
time and its last state held. The first state can be held ``lead_seconds`` before step 0, the last state
``tail_seconds`` after the last step, and the video padded (last state held) to ``total_seconds``.
``step_seconds=None`` is the physical timing: every simulated frame once, the video in real time.

The timeline works on recorded states (whatever the caller stores per simulated frame, e.g. ``qpos``) and
says which state each video frame shows; it knows nothing of MuJoCo or rendering.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Phases of a video frame, as the sidecar's ``frames[i]["phase"]`` names them.
PHASES = ("lead", "step", "tail", "pad")
#: Longest video seconds per discrete step (a step is a move of one cell).
MAX_STEP_SECONDS = 60.0
#: Longest hold on the first or last frame (``lead_seconds``, ``tail_seconds``).
MAX_HOLD_SECONDS = 600.0
#: Longest video: ``total_seconds``, and lead + steps x step_seconds + tail.
MAX_VIDEO_SECONDS = 3600.0


@dataclass(frozen=True)
class StepTiming:
    """How long each part of a stimulus video lasts.

    Attributes:
        step_seconds: video seconds per discrete step, or None for the physical timing (real time, every
            simulated frame); ``step_seconds * fps`` must be a whole number of frames.
        lead_seconds: hold on the first frame before step 0.
        tail_seconds: hold on the last frame after the last step.
        total_seconds: pad the video (holding the last frame) to this length; None for no padding.
    """

    step_seconds: float | None = 1.0
    lead_seconds: float = 0.0
    tail_seconds: float = 0.0
    total_seconds: float | None = None

    def __post_init__(self) -> None:
        for name in ("step_seconds", "lead_seconds", "tail_seconds", "total_seconds"):
            value = getattr(self, name)
            if value is None and name in ("step_seconds", "total_seconds"):
                continue
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}={value!r} must be a finite number >= 0")
        if self.step_seconds is not None and self.step_seconds <= 0:
            raise ValueError(f"step_seconds={self.step_seconds!r} must be > 0 (or 'physical')")
        for name, limit in (("step_seconds", MAX_STEP_SECONDS), ("lead_seconds", MAX_HOLD_SECONDS),
                            ("tail_seconds", MAX_HOLD_SECONDS), ("total_seconds", MAX_VIDEO_SECONDS)):
            value = getattr(self, name)
            if value is not None and value > limit:
                raise ValueError(f"{name}={value!r} exceeds the limit of {limit:g} s (docs/RELIABILITY.md)")

    def video_seconds(self, steps: int) -> float | None:
        """Seconds of a video of ``steps`` steps before any padding: lead + steps x step_seconds + tail (None
        for the physical timing, whose length the physics decides)."""
        if self.physical:
            return None
        return self.lead_seconds + steps * self.step_seconds + self.tail_seconds

    def check_steps(self, steps: int) -> None:
        """Refuses an episode length whose video would be longer than `MAX_VIDEO_SECONDS`, or longer than
        ``total_seconds`` (padding cannot shorten a video).

        Raises:
            ValueError: naming the lengths.
        """
        seconds = self.video_seconds(steps)
        if seconds is None:
            return
        parts = f"{self.lead_seconds:g} + {steps} x {self.step_seconds:g} + {self.tail_seconds:g} s"
        if seconds > MAX_VIDEO_SECONDS:
            raise ValueError(f"a video of {steps} steps would last {seconds:g} s ({parts}), more than the "
                             f"limit of {MAX_VIDEO_SECONDS:g} s (docs/RELIABILITY.md)")
        if self.total_seconds is not None and self.total_seconds < seconds - 1e-9:
            raise ValueError(f"total_seconds={self.total_seconds:g} is shorter than the video of {steps} "
                             f"steps, {seconds:g} s ({parts}); padding cannot shorten it")

    @property
    def physical(self) -> bool:
        """True for the real-time timing (no step lock)."""
        return self.step_seconds is None

    def frames_per_step(self, fps: float) -> int:
        """``step_seconds * fps``.

        Raises:
            ValueError: it is not a whole number of frames (e.g. 0.25 s at 30 fps).
        """
        return _whole_frames("step_seconds", self.step_seconds, fps, minimum=1)

    def lead_frames(self, fps: float) -> int:
        """``lead_seconds * fps``, a whole number of frames."""
        return _whole_frames("lead_seconds", self.lead_seconds, fps)

    def tail_frames(self, fps: float) -> int:
        """``tail_seconds * fps``, a whole number of frames."""
        return _whole_frames("tail_seconds", self.tail_seconds, fps)

    def first_frame(self, step: int, fps: float) -> int:
        """Video frame at which step ``step`` starts: ``lead_frames + step * frames_per_step``."""
        return self.lead_frames(fps) + step * self.frames_per_step(fps)

    @classmethod
    def parse_step_seconds(cls, text: str) -> float | None:
        """``"physical"`` -> None, ``"1.5"`` -> 1.5 (for command lines)."""
        if text.strip().lower() == "physical":
            return None
        try:
            return float(text)
        except ValueError:
            raise ValueError(f"step_seconds={text!r} must be a number of seconds or 'physical'") from None


def _whole_frames(name: str, seconds: float, fps: float, minimum: int = 0) -> int:
    frames = seconds * fps
    whole = round(frames)
    if abs(frames - whole) > 1e-6 or whole < minimum:
        raise ValueError(f"{name}={seconds!r} at {fps:g} fps is {frames:g} frames; it must be a whole number"
                         f" (>= {minimum}), e.g. {max(whole, minimum) / fps:g}")
    return whole


def step_sample_times(times: np.ndarray, n_frames: int, fps: float) -> np.ndarray:
    """Indices of the recorded states that the ``n_frames`` video frames of one step show.

    In real time the frames would show ``times[0] + i / fps``, covering ``(n_frames - 1) / fps`` seconds. A
    step that lasted longer (``times[-1] - times[0]`` more than that) is time-lapsed: frame ``i`` shows the
    state nearest to ``times[0] + i * d / (n_frames - 1)`` with ``d = times[-1] - times[0]``, so the first
    frame shows the first state and the last the last (nothing is cut). A shorter step is shown in real time
    and its last state held.

    Args:
        times: simulated times of the step's recorded states, shape (M,), ascending, M >= 1.
        n_frames: video frames of the step.
        fps: frames per second of the video (and of the recording).

    Returns:
        Indices into ``times``, shape (n_frames,), non-decreasing.
    """
    times = np.asarray(times, dtype=float)
    duration = times[-1] - times[0]
    if n_frames > 1 and duration * fps > n_frames - 1 + 1e-9:
        targets = times[0] + np.linspace(0.0, duration, n_frames)
    else:
        targets = np.minimum(times[0] + np.arange(n_frames) / fps, times[-1])
    right = np.clip(np.searchsorted(times, targets), 0, len(times) - 1)
    left = np.maximum(right - 1, 0)
    return np.where(np.abs(targets - times[left]) <= np.abs(times[right] - targets), left, right)


@dataclass(frozen=True)
class Shot:
    """One video frame: which recorded state it shows, and its sidecar facts.

    Attributes:
        state: the caller's recorded state (e.g. a ``qpos`` copy).
        time: simulated time of that state.
        step: the discrete step under way, or None during lead, tail and padding.
        phase: one of :data:`PHASES`.
    """

    state: Any
    time: float
    step: int | None
    phase: str


class StepLockedTimeline:
    """Turns each step's recorded states into the video frames that show it (see the module docstring).

    Call :meth:`step` once per discrete step, in order, with that step's recorded ``(time, state)`` pairs,
    then :meth:`finish`; each returns the :class:`Shot` s to render, in video order. :attr:`spans` then holds
    each step's first and last frame and its onset.
    """

    def __init__(self, timing: StepTiming, fps: float) -> None:
        self.timing = timing
        self.fps = float(fps)
        self.per_step = None if timing.physical else timing.frames_per_step(fps)
        self.lead = timing.lead_frames(fps)
        self.tail = timing.tail_frames(fps)
        self.frames = 0
        self.spans: list[dict[str, Any]] = []
        self._last: tuple[float, Any] | None = None

    def _shots(self, pairs: Sequence[tuple[float, Any]], step: int | None, phase: str) -> list[Shot]:
        self.frames += len(pairs)
        return [Shot(state, float(t), step, phase) for t, state in pairs]

    def step(self, index: int, recorded: Sequence[tuple[float, Any]]) -> list[Shot]:
        """The frames of discrete step ``index`` (lead frames first for step 0).

        Args:
            index: the step, 0, 1, ... in order.
            recorded: ``(time, state)`` of the step's simulated frames, in time order; may be empty (a step in
                which nothing moved), and then the previous state is held.

        Raises:
            ValueError: steps out of order, or step 0 without any state to start from.
        """
        if index != len(self.spans):
            raise ValueError(f"step {index} after {len(self.spans)} steps: steps must come in order")
        if not recorded:
            if self._last is None:
                raise ValueError("step 0 has no recorded state: nothing to show")
            recorded = [self._last]
        shots: list[Shot] = []
        if index == 0 and self.lead:
            shots += self._shots([recorded[0]] * self.lead, None, "lead")
        if self.per_step is None:
            chosen = list(recorded)
        else:
            times = np.array([t for t, _ in recorded])
            chosen = [recorded[i] for i in step_sample_times(times, self.per_step, self.fps)]
        first = self.frames
        shots += self._shots(chosen, index, "step")
        self.spans.append({"first_frame": first, "last_frame": self.frames - 1,
                           "onset": round(first / self.fps, 6), "sim_start": float(recorded[0][0]),
                           "sim_end": float(recorded[-1][0])})
        self._last = recorded[-1]
        return shots

    def finish(self) -> list[Shot]:
        """The tail hold and the padding, after the last step."""
        if self._last is None:
            return []
        shots = self._shots([self._last] * self.tail, None, "tail")
        if self.timing.total_seconds is not None:
            total = _whole_frames("total_seconds", self.timing.total_seconds, self.fps)
            shots += self._shots([self._last] * max(0, total - self.frames), None, "pad")
        return shots

    def describe(self) -> dict[str, Any]:
        """The timing for a sidecar: settings, frames per step, and how to find step ``k``."""
        return {
            "step_seconds": "physical" if self.per_step is None else self.timing.step_seconds,
            "lead_seconds": self.timing.lead_seconds,
            "tail_seconds": self.timing.tail_seconds,
            "total_seconds": self.timing.total_seconds,
            "frames_per_step": self.per_step,
            "lead_frames": self.lead,
            "rule": ("step k starts at frame lead_frames + k * frames_per_step and lasts frames_per_step "
                     "frames; its physics is time-lapsed (evenly sampled, nothing cut) or shown in real time "
                     "and held to fit" if self.per_step is not None else
                     "physical: every simulated frame once, in real time; steps[k] gives the spans"),
        }
