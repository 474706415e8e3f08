"""The MuJoCo grounding of the grid world; import submodules (``scene``, ``assets``, ...) directly.

This package file imports nothing on purpose: `socialmdp.physical.gl` must choose ``MUJOCO_GL`` before the
first ``import mujoco``, and importing the package must not import mujoco behind its back.
"""
