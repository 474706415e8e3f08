"""Off-screen frames of a MuJoCo scene: render presets, a frame renderer by camera name, debug captions."""

from __future__ import annotations

from dataclasses import dataclass
from types import TracebackType

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.stimuli import gl

import mujoco
import numpy as np


@dataclass(frozen=True)
class RenderPreset:
    """How much rendering quality to buy with time.

    ``shadowsize`` and ``offsamples`` are read by MuJoCo when a renderer's OpenGL context is made; the flags
    are scene flags (``mjtRndFlag``) set on every frame.

    Attributes:
        name: the preset's name ("fast", "stimulus", or your own).
        shadows: cast shadows from lights with ``castshadow`` (``mjRND_SHADOW``).
        reflections: reflective materials mirror the scene (``mjRND_REFLECTION``).
        skybox: draw the model's skybox texture, if it has one (``mjRND_SKYBOX``).
        shadowsize: side of the square shadow map in texels (``model.vis.quality.shadowsize``).
        offsamples: multisample anti-aliasing samples of the off-screen buffer; 0 turns it off
            (``model.vis.quality.offsamples``).
    """

    name: str
    shadows: bool
    reflections: bool
    skybox: bool
    shadowsize: int
    offsamples: int

    def __post_init__(self) -> None:
        if self.shadowsize < 0 or self.offsamples < 0:
            raise ValueError(
                f"preset {self.name!r}: shadowsize={self.shadowsize} and offsamples={self.offsamples} "
                "must be >= 0"
            )


#: Quick looks and tests: no shadows, no reflections, no anti-aliasing (about 10x the stimulus frame rate).
FAST = RenderPreset("fast", shadows=False, reflections=False, skybox=True, shadowsize=0, offsamples=0)
#: Videos shown to people: shadows, reflections, 4x MSAA. The shadow map is 2048, not MuJoCo's default 4096,
#: which on llvmpipe renders at 8.6 instead of 14.0 fps (640x480) and 6.1 instead of 7.8 fps (1280x720);
#: raise it in your own preset if shadow edges look coarse.
STIMULUS = RenderPreset(
    "stimulus", shadows=True, reflections=True, skybox=True, shadowsize=2048, offsamples=4
)
#: Presets by name, for command lines and configuration files.
PRESETS: dict[str, RenderPreset] = {p.name: p for p in (FAST, STIMULUS)}


def preset_by_name(name: str) -> RenderPreset:
    """Returns the preset called ``name``.

    Raises:
        ValueError: unknown name; the message lists the known ones.
    """
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(
            f"unknown render preset {name!r}; known presets: {', '.join(sorted(PRESETS))}"
        ) from None


def check_frame_size(model: mujoco.MjModel, width: int, height: int) -> None:
    """Checks that a frame of ``width`` x ``height`` fits the model's off-screen buffer.

    Raises:
        ValueError: the size is not positive or exceeds ``<visual><global offwidth offheight/>``; the message
            names both sizes.
    """
    limit_w, limit_h = int(model.vis.global_.offwidth), int(model.vis.global_.offheight)
    if width <= 0 or height <= 0:
        raise ValueError(f"frame size {width}x{height} must be positive")
    if width > limit_w or height > limit_h:
        raise ValueError(
            f"frame size {width}x{height} exceeds the model's off-screen buffer {limit_w}x{limit_h}; "
            f'raise it in the MJCF with <visual><global offwidth="{max(width, limit_w)}" '
            f'offheight="{max(height, limit_h)}"/></visual>'
        )


def camera_id(model: mujoco.MjModel, camera: str | None) -> int:
    """Returns the id of the camera named ``camera``, or -1 (MuJoCo's free camera) for None.

    Raises:
        ValueError: no camera has that name; the message lists the model's cameras.
    """
    if camera is None:
        return -1
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
    if cam < 0:
        names = [model.camera(i).name for i in range(model.ncam)]
        raise ValueError(f"no camera named {camera!r}; the model's cameras: {names}")
    return cam


class FrameRenderer:
    """Renders RGB frames of a model from a named camera, with a preset; use it in a ``with`` block.

    Wraps ``mujoco.Renderer``. The preset's ``shadowsize`` and ``offsamples`` are set on the model only while
    the OpenGL context is made, then restored, so the caller's model is left as it was.

    Example:
        >>> with FrameRenderer(model, width=1280, height=720, camera="top", preset="stimulus") as frames:
        ...     rgb = frames.render(data)  # (720, 1280, 3) uint8
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        width: int = 640,
        height: int = 480,
        camera: str | None = None,
        preset: RenderPreset | str = STIMULUS,
    ) -> None:
        """Makes the OpenGL context.

        Args:
            model: the compiled scene.
            width: frame width in pixels, at most ``model.vis.global_.offwidth``.
            height: frame height in pixels, at most ``model.vis.global_.offheight``.
            camera: default camera name for :meth:`render`; None is MuJoCo's free camera.
            preset: a :class:`RenderPreset` or the name of one in :data:`PRESETS`.

        Raises:
            ValueError: size too large for the model, unknown camera or unknown preset.
            gl.RenderBackendError: no off-screen OpenGL backend works; the message says what to install.
        """
        self.preset = preset_by_name(preset) if isinstance(preset, str) else preset
        check_frame_size(model, width, height)
        self.model = model
        self.width, self.height = int(width), int(height)
        self.camera = camera
        self._camera_id = camera_id(model, camera)
        choice = gl.select_backend()
        if choice.problem:
            raise gl.RenderBackendError(choice.problem)
        quality = model.vis.quality
        saved = (int(quality.shadowsize), int(quality.offsamples))
        quality.shadowsize, quality.offsamples = self.preset.shadowsize, self.preset.offsamples
        try:
            self._renderer = mujoco.Renderer(model, self.height, self.width)
        except ValueError:
            raise
        except Exception as err:  # OpenGL fails in many ways (AttributeError, FatalError, ...): name the fix
            raise gl.RenderBackendError(
                f"MUJOCO_GL={choice.name}: " + gl.diagnose(choice.name, f"{type(err).__name__}: {err}")
            ) from err
        finally:
            quality.shadowsize, quality.offsamples = saved
        # mujoco.Renderer leaves its context current: ask it what it is while that is cheap.
        self.backend: str = gl.describe(choice.name, gl.current_context_info())
        """The OpenGL backend in use, e.g. "egl (llvmpipe (LLVM 15.0.6, 256 bits), Mesa/X.org)"."""
        flags = self._renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self.preset.shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self.preset.reflections
        flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = self.preset.skybox

    def render(
        self, data: mujoco.MjData, *, camera: str | None = None, caption: str | None = None
    ) -> np.ndarray:
        """Renders the current state of ``data``.

        A ``data`` that was never forwarded (fresh or reset: its world rotation ``xmat[0]`` is all zero, and
        the frame would come out black) gets an ``mj_forward`` first; otherwise ``data`` is not touched.

        Args:
            data: the simulation state, made from this renderer's model.
            camera: camera name for this frame only; default the renderer's camera.
            caption: text burnt into the top-left corner (debugging aid; None, the default, draws nothing).

        Returns:
            The frame, shape (height, width, 3), dtype uint8, RGB, top row first.
        """
        if not data.xmat[0].any():
            mujoco.mj_forward(self.model, data)
        cam = self._camera_id if camera is None else camera_id(self.model, camera)
        self._renderer.update_scene(data, camera=cam)
        frame = self._renderer.render()
        if caption:
            burn_caption(frame, caption)
        return frame

    def close(self) -> None:
        """Frees the OpenGL context (also done by the ``with`` block)."""
        renderer = getattr(self, "_renderer", None)
        if renderer is not None:
            renderer.close()
            self._renderer = None

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


# A 3x5 bitmap font: each glyph is five rows of three pixels, "#" on. Lower case is drawn as upper case and
# any other character as "?". Enough to burn "scenario 12  step 3/10  t=1.25s" into a debug frame.
_FONT_ROWS: dict[str, str] = {
    "0": "### #.# #.# #.# ###",
    "1": ".#. ##. .#. .#. ###",
    "2": "### ..# ### #.. ###",
    "3": "### ..# .## ..# ###",
    "4": "#.# #.# ### ..# ..#",
    "5": "### #.. ### ..# ###",
    "6": "### #.. ### #.# ###",
    "7": "### ..# ..# .#. .#.",
    "8": "### #.# ### #.# ###",
    "9": "### #.# ### ..# ###",
    "A": ".#. #.# ### #.# #.#",
    "B": "##. #.# ##. #.# ##.",
    "C": ".## #.. #.. #.. .##",
    "D": "##. #.# #.# #.# ##.",
    "E": "### #.. ##. #.. ###",
    "F": "### #.. ##. #.. #..",
    "G": ".## #.. #.# #.# .##",
    "H": "#.# #.# ### #.# #.#",
    "I": "### .#. .#. .#. ###",
    "J": "..# ..# ..# #.# .#.",
    "K": "#.# #.# ##. #.# #.#",
    "L": "#.. #.. #.. #.. ###",
    "M": "#.# ### ### #.# #.#",
    "N": "##. #.# #.# #.# #.#",
    "O": ".#. #.# #.# #.# .#.",
    "P": "##. #.# ##. #.. #..",
    "Q": ".#. #.# #.# ##. .##",
    "R": "##. #.# ##. #.# #.#",
    "S": ".## #.. .#. ..# ##.",
    "T": "### .#. .#. .#. .#.",
    "U": "#.# #.# #.# #.# ###",
    "V": "#.# #.# #.# #.# .#.",
    "W": "#.# #.# ### ### #.#",
    "X": "#.# #.# .#. #.# #.#",
    "Y": "#.# #.# .#. .#. .#.",
    "Z": "### ..# .#. #.. ###",
    " ": "... ... ... ... ...",
    ".": "... ... ... ... .#.",
    ",": "... ... ... .#. #..",
    ":": "... .#. ... .#. ...",
    "-": "... ... ### ... ...",
    "+": "... .#. ### .#. ...",
    "=": "... ### ... ### ...",
    "_": "... ... ... ... ###",
    "/": "..# ..# .#. #.. #..",
    "(": ".#. #.. #.. #.. .#.",
    ")": ".#. ..# ..# ..# .#.",
    "[": "##. #.. #.. #.. ##.",
    "]": ".## ..# ..# ..# .##",
    "%": "#.# ..# .#. #.. #.#",
    "#": "#.# ### #.# ### #.#",
    "!": ".#. .#. .#. ... .#.",
    "?": "### ..# .#. ... .#.",
    "'": ".#. .#. ... ... ...",
    "<": "..# .#. #.. .#. ..#",
    ">": "#.. .#. ..# .#. #..",
    "*": "... #.# .#. #.# ...",
}
#: Glyph bitmaps, shape (5, 3) bool each.
_FONT: dict[str, np.ndarray] = {
    ch: np.array([[c == "#" for c in row] for row in rows.split()], dtype=bool)
    for ch, rows in _FONT_ROWS.items()
}


def caption_mask(text: str, scale: int) -> np.ndarray:
    """Rasterises ``text`` with the built-in 3x5 font, one pixel of space between glyphs.

    Args:
        text: one line; lower case is drawn as upper case, unknown characters as "?".
        scale: pixels per font pixel (>= 1).

    Returns:
        Mask of shape (5 * scale, (4 * len(text) - 1) * scale), dtype bool, True where ink is.
    """
    if not text:
        return np.zeros((5 * scale, 0), dtype=bool)
    glyphs = [_FONT.get(ch.upper(), _FONT["?"]) for ch in text]
    gap = np.zeros((5, 1), dtype=bool)
    line = np.concatenate([part for glyph in glyphs for part in (glyph, gap)][:-1], axis=1)
    return np.kron(line, np.ones((scale, scale), dtype=bool))


def burn_caption(frame: np.ndarray, text: str, *, scale: int | None = None) -> np.ndarray:
    """Draws ``text`` in white on a dark band in the frame's top-left corner, in place.

    Args:
        frame: RGB image, shape (H, W, 3), dtype uint8; modified in place.
        text: one line of text; what does not fit in the width is cut off.
        scale: pixels per font pixel; default about 1/120 of the frame height (6 at 720p), at least 1.

    Returns:
        ``frame``, for chaining.
    """
    height, width = frame.shape[:2]
    scale = scale or max(1, height // 120)
    mask = caption_mask(text, scale)
    pad = scale
    rows = min(mask.shape[0], height - 2 * pad)
    cols = min(mask.shape[1], width - 2 * pad)
    if rows <= 0 or cols <= 0:
        return frame
    band = frame[: rows + 2 * pad, : cols + 2 * pad]
    band //= 3  # darken behind the text so that it reads on any background
    ink = frame[pad : pad + rows, pad : pad + cols]
    ink[mask[:rows, :cols]] = 255
    return frame
