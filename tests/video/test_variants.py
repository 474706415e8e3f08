"""Counterbalanced variants: mirrored coordinates, swapped roles, names that pair them (no MuJoCo needed)."""

import math

import numpy as np
import pytest

from socialmdp.video import variants

SIDECAR = {
    "video": {"file": "s35_y2_r1_stage.mp4"},
    "scenario": {"number": 35, "layout": {"map": ["Y..", ".A.", "..R"]},
                 "yellow": {"goal": "axe->tree"}, "red": {"goal": "log->construction_site"}},
    "agents": {"yellow": {"goal": "axe->tree", "level": 2}, "red": {"goal": "log->construction_site",
                                                                     "level": 1}},
    "entities": ["yellow", "red", "axe"],
    "landmarks": {"tree": [-1.0, 0.5, 0.0]},
    "steps": [{"t": 0, "cells": {"yellow": [0, 0], "red": [2, 2], "axe": [1, 1]},
               "actions": {"yellow": "right", "red": "up"},
               "beliefs": {"yellow": {"goal": {"log->construction_site": 0.9}}, "red": {"goal": {}}}}],
    "final_cells": {"yellow": [0, 1], "red": [1, 2], "axe": [1, 1]},
    "frames": [{"frame": 0, "time": 0.0, "step": 0,
                "poses": {"yellow": [-0.5, 0.5, 0.0], "red": [0.5, -0.5, math.pi / 2]}}],
}


def test_mirror_flips_x_yaw_columns_actions_and_the_map():
    out = variants.with_variant(SIDECAR, "mirror", "s35_y2_r1_stage", "s35_y2_r1_stage_mirror.mp4")
    poses = out["frames"][0]["poses"]
    assert poses["yellow"] == [0.5, 0.5, pytest.approx(math.pi)]  # facing +x becomes facing -x
    assert poses["red"] == [-0.5, -0.5, pytest.approx(math.pi / 2)]  # facing +y stays
    assert out["landmarks"]["tree"] == [1.0, 0.5, pytest.approx(math.pi)]
    assert out["steps"][0]["cells"] == {"yellow": [0, 2], "red": [2, 0], "axe": [1, 1]}
    assert out["steps"][0]["actions"] == {"yellow": "left", "red": "up"}
    assert out["final_cells"]["yellow"] == [0, 1]
    assert out["scenario"]["layout"]["map"] == ["..Y", ".A.", "R.."]
    assert out["variant"]["of"] == "s35_y2_r1_stage" and out["video"]["file"].endswith("_mirror.mp4")
    assert SIDECAR["frames"][0]["poses"]["yellow"] == [-0.5, 0.5, 0.0]  # the original is untouched


def test_swap_exchanges_the_roles_of_yellow_and_red_throughout():
    out = variants.with_variant(SIDECAR, "swap", "s35_y2_r1_stage", "s35_y2_r1_stage_swap.mp4")
    assert out["agents"]["red"] == {"goal": "axe->tree", "level": 2}  # the robot now red plays yellow's role
    assert out["agents"]["yellow"]["goal"] == "log->construction_site"
    assert out["steps"][0]["cells"]["red"] == [0, 0] and out["steps"][0]["actions"]["red"] == "right"
    assert out["steps"][0]["beliefs"]["red"]["goal"] == {"log->construction_site": 0.9}
    assert out["frames"][0]["poses"]["red"] == [-0.5, 0.5, 0.0]
    assert out["entities"] == ["red", "yellow", "axe"]
    assert out["scenario"]["layout"]["map"] == ["R..", ".A.", "..Y"]
    assert variants.swap_sidecar(variants.swap_sidecar(SIDECAR)) == SIDECAR  # an involution


def test_mirrored_frames_are_flipped_and_variant_names_pair():
    frame = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    flipped = variants.mirror_frame(frame)
    assert flipped.flags["C_CONTIGUOUS"] and np.array_equal(flipped[:, 0], frame[:, 2])
    assert variants.variant_stem("s01_y1_r1_top", "swap") == "s01_y1_r1_top_swap"
    assert variants.parse_variants("mirror, swap") == ("mirror", "swap")
    with pytest.raises(ValueError, match="mirror, swap, top, stage"):
        variants.parse_variants("mirror,upside")


class _Materials:
    """A stand-in for an MjModel with only the named materials (``model.material(name)`` raises KeyError)."""

    def __init__(self, *names):
        self.names = names

    def material(self, name):
        if name not in self.names:
            raise KeyError(name)
        return name


def test_swap_names_the_robot_kind_whose_model_has_no_paint():
    variants.check_swappable(_Materials("yellow/paint", "red/paint"), "diffdrive")  # no error
    with pytest.raises(ValueError, match=r"robot kind 'gripper' has no material red/paint"):
        variants.check_swappable(_Materials("yellow/paint"), "gripper")
    with pytest.raises(ValueError, match="yellow/paint, red/paint"):
        with variants.swapped_paint(_Materials()):
            pass
