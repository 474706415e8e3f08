"""Step-locked timing: step k starts at frame lead*fps + k*step_seconds*fps, whatever its physics took."""

import numpy as np
import pytest

from socialmdp.video.timing import StepLockedTimeline, StepTiming, step_sample_times

FPS = 30.0


def recorded(start: float, seconds: float) -> list[tuple[float, str]]:
    """States every 1/fps over ``seconds`` of simulation, named by their time."""
    times = start + np.arange(max(1, round(seconds * FPS))) / FPS
    return [(float(t), f"s{t:.4f}") for t in times]


@pytest.mark.parametrize("step_seconds, lead, tail", [(1.0, 0.0, 0.0), (1.0, 2.0, 1.0), (0.5, 1.5, 0.0),
                                                      (2.0, 0.0, 3.0)])
def test_step_k_starts_at_lead_plus_k_steps_whatever_the_physics_took(step_seconds, lead, tail):
    timing = StepTiming(step_seconds=step_seconds, lead_seconds=lead, tail_seconds=tail)
    timeline = StepLockedTimeline(timing, FPS)
    physics = [5.5, 0.2, 3.0, 1.0, 12.0, 0.0]  # simulated seconds of each step, a frozen step included
    shots, clock = [], 0.0
    for k, seconds in enumerate(physics):
        shots += timeline.step(k, recorded(clock, seconds) if seconds else [])
        clock += seconds
    shots += timeline.finish()
    per_step = round(step_seconds * FPS)
    for k, span in enumerate(timeline.spans):
        assert span["first_frame"] == lead * FPS + k * step_seconds * FPS
        assert span["last_frame"] == span["first_frame"] + per_step - 1
        assert span["onset"] == pytest.approx(lead + k * step_seconds)
        in_step = shots[span["first_frame"]:span["last_frame"] + 1]
        assert {s.step for s in in_step} == {k} and {s.phase for s in in_step} == {"step"}
    assert len(shots) == round((lead + len(physics) * step_seconds + tail) * FPS)
    assert [s.phase for s in shots[:round(lead * FPS)]] == ["lead"] * round(lead * FPS)
    tail_shots = shots[len(shots) - round(tail * FPS):]
    assert all(s.phase == "tail" and s.state == shots[-1].state for s in tail_shots)
    times = [s.time for s in shots]
    assert times == sorted(times)  # time never runs backwards


def test_a_long_step_is_time_lapsed_without_cutting_and_a_short_one_held():
    long = np.arange(165) / FPS  # 5.5 s of physics into 30 frames
    picked = step_sample_times(long, 30, FPS)
    assert picked[0] == 0 and picked[-1] == 164
    assert np.all(np.diff(picked) > 0) and np.ptp(np.diff(picked)) <= 1  # evenly spread
    short = np.arange(6) / FPS  # 0.2 s: real time, then the last state held
    assert step_sample_times(short, 30, FPS).tolist() == [0, 1, 2, 3, 4, 5] + [5] * 24


def test_padding_reaches_the_total_length():
    timeline = StepLockedTimeline(StepTiming(step_seconds=1.0, total_seconds=10.0), FPS)
    shots = timeline.step(0, recorded(0.0, 2.0)) + timeline.step(1, recorded(2.0, 1.0)) + timeline.finish()
    assert len(shots) == 300 and [s.phase for s in shots[60:]] == ["pad"] * 240


def test_physical_timing_shows_every_simulated_frame_once():
    timeline = StepLockedTimeline(StepTiming(step_seconds=None, lead_seconds=1.0), FPS)
    first, second = recorded(0.0, 2.0), recorded(2.0, 0.5)
    shots = timeline.step(0, first) + timeline.step(1, second) + timeline.finish()
    assert [s.state for s in shots[30:]] == [state for _, state in first + second]
    assert timeline.spans[1]["first_frame"] == 30 + 60


@pytest.mark.parametrize("kwargs, field", [({"step_seconds": 0.0}, "step_seconds"),
                                           ({"lead_seconds": -1.0}, "lead_seconds"),
                                           ({"tail_seconds": float("nan")}, "tail_seconds")])
def test_bad_timings_are_refused_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        StepTiming(**kwargs)


def test_a_step_that_is_not_a_whole_number_of_frames_is_refused():
    with pytest.raises(ValueError, match="step_seconds=0.33 at 30 fps is 9.9 frames"):
        StepTiming(step_seconds=0.33).frames_per_step(FPS)
    assert StepTiming.parse_step_seconds("physical") is None and StepTiming.parse_step_seconds("1.5") == 1.5
