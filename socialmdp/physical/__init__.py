"""The MuJoCo bridge: scene assembly from models/, plan step -> controller tasks, discretisation, episodes.

Import submodules (``scene``, ``assets``, ...) directly. Rendering and video live in `socialmdp.stimuli`.
"""
