"""Off-screen frames of a MuJoCo scene: render presets, a frame renderer by camera name, debug captions."""

from __future__ import annotations

from dataclasses import dataclass
from types import TracebackType

# ruff: noqa: I001  (gl must be imported before mujoco: it chooses MUJOCO_GL)
from socialmdp.video import gl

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


#: Largest share of pixels a composited frame may differ from a full render in (the check made on each
#: camera's first composited frame) before the renderer goes back to full renders.
COMPOSITE_TOLERANCE = 1e-4


def composite_obstacle(model: mujoco.MjModel, preset: RenderPreset) -> str | None:
    """Why frames of ``model`` cannot be composited over a cached static background, or None if they can.

    A frame is the static geoms (bodies welded to the world: floor, walls, landmarks) and the moving ones.
    When nothing moving changes how the static part looks, the static part is the same in every frame: it
    can be rendered once (colour and depth) and each frame needs only the moving geoms, laid over it where
    they are nearer. That holds without shadows (a moving body shades the floor) and reflections (the floor
    mirrors it), with opaque geoms only (a transparent one blends with what lies behind it), and with
    lights and cameras fixed to the world.

    Returns:
        One line naming the first obstacle, or None.
    """
    if preset.shadows and model.light_castshadow.any():
        return f"preset {preset.name!r} casts shadows"
    if preset.reflections and (model.mat_reflectance > 0).any():
        return f"preset {preset.name!r} shows reflections"
    materials = model.geom_matid[model.geom_matid >= 0]
    alpha = np.concatenate([model.geom_rgba[:, 3], model.mat_rgba[materials, 3]])
    if ((alpha > 0) & (alpha < 1)).any():
        return "the model has transparent geoms"
    if model.nmocap or model.nskin or model.nflex:
        return "the model has mocap bodies, skins or flexes"
    if (model.body_weldid[model.light_bodyid] != 0).any() or (model.light_mode != 0).any():
        return "a light moves"
    return None


#: Pixels added on every side of a moving body's screen rectangle (rounding, and MuJoCo's tessellated
#: spheres and cylinders, whose facets stay inside the bounding sphere anyway).
RECT_MARGIN = 2
#: Above this share of the frame the moving bodies' rectangles are not worth reading one by one.
RECT_SHARE = 0.5


def moving_rects(model: mujoco.MjModel, data: mujoco.MjData, camera: mujoco.MjvGLCamera, width: int,
                 height: int, margin: int = RECT_MARGIN) -> list[tuple[int, int, int, int]] | None:
    """Screen rectangles ``(left, bottom, width, height)``, OpenGL's pixel order, that hold every pixel a
    moving geom can cover: one per moving body tree, from its geoms' bounding spheres; None when that cannot
    be bounded (a moving geom without a bounding radius, or at or behind a perspective camera's near plane),
    and the whole frame must be read. `MovingBodies` does the same with the model's part worked out once.
    """
    return MovingBodies(model).rects(data, camera, width, height, margin)


class MovingBodies:
    """A model's moving geoms grouped by body tree, for `rects`.

    A geom of radius ``r`` (``geom_rbound``) at ``c`` lies inside the cube ``c +- r``; through the frustum of
    ``camera`` (``mjr_render``'s: half-width ``(top - bottom) / 2 * width / height`` unless the camera gives
    ``frustum_width``) the cube's image lies inside its eight corners' images, ``v = p - pos``:

        x_px = (s (v . right) - centre + halfwidth) / (2 halfwidth) * width
        y_px = (s (v . up) - bottom) / (top - bottom) * height

    with ``s = near / (v . forward)`` in perspective and 1 for an orthographic camera.
    """

    def __init__(self, model: mujoco.MjModel):
        moving = np.flatnonzero(model.body_weldid[model.geom_bodyid] != 0)
        tree = model.body_rootid[model.geom_bodyid[moving]]
        order = np.argsort(tree, kind="stable")
        self.geoms, tree = moving[order], tree[order]
        self.starts = np.flatnonzero(np.r_[True, tree[1:] != tree[:-1]]) if tree.size else tree
        self.radius = model.geom_rbound[self.geoms]
        self.bounded = bool((self.radius > 0).all())

    def rects(self, data: mujoco.MjData, camera: mujoco.MjvGLCamera, width: int, height: int,
              margin: int = RECT_MARGIN) -> list[tuple[int, int, int, int]] | None:
        """See `moving_rects`."""
        if self.geoms.size == 0:
            return []
        if not self.bounded:
            return None
        (f0, f1, f2), (u0, u1, u2) = camera.forward, camera.up
        axes = np.array([[f1 * u2 - f2 * u1, u0, f0], [f2 * u0 - f0 * u2, u1, f1],     # right = f x u, up,
                         [f0 * u1 - f1 * u0, u2, f2]])                                   # forward: [3, 3]
        corners = data.geom_xpos[self.geoms][:, None, :] + self.radius[:, None, None] * _CUBE[None]
        v = (corners - np.asarray(camera.pos, float)) @ axes                              # [G, 8, 3]
        near, bottom, top = camera.frustum_near, camera.frustum_bottom, camera.frustum_top
        if camera.orthographic:
            scale = 1.0
        elif (v[..., 2] <= near).any():
            return None
        else:
            scale = near / v[..., 2]
        half = camera.frustum_width or 0.5 * (top - bottom) * width / height
        x = (scale * v[..., 0] - camera.frustum_center + half) / (2 * half) * width         # [G, 8]
        y = (scale * v[..., 1] - bottom) / (top - bottom) * height
        left = self._edge(np.minimum, x.min(axis=1), np.floor, -margin, width)
        right = self._edge(np.maximum, x.max(axis=1), np.ceil, margin, width)
        low = self._edge(np.minimum, y.min(axis=1), np.floor, -margin, height)
        high = self._edge(np.maximum, y.max(axis=1), np.ceil, margin, height)
        return [(int(a), int(c), int(b - a), int(e - c)) for a, b, c, e in zip(left, right, low, high)
                if a < b and c < e]

    def _edge(self, extreme: np.ufunc, px: np.ndarray, rounding, margin: int, size: int) -> np.ndarray:
        """Per body tree the extreme of its geoms' pixel coordinates ``px [G]``, rounded outward, widened by
        ``margin`` and clipped to the frame."""
        return np.clip(rounding(extreme.reduceat(px, self.starts)) + margin, 0, size).astype(int)


#: The eight corners of the cube [-1, 1]^3.
_CUBE = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)


class FrameRenderer:
    """Renders RGB frames of a model from a named camera, with a preset; use it in a ``with`` block.

    Owns an OpenGL context, a ``mujoco.MjrContext`` and a ``mujoco.MjvScene`` (what ``mujoco.Renderer``
    holds). The preset's ``shadowsize`` and ``offsamples`` and an off-screen buffer of the frame's size are
    set on the model only while the context is made, then restored, so the caller's model is left as it
    was (MuJoCo's default buffer is the model's ``offwidth`` x ``offheight``, 1920x1080 in the arena, and
    clearing it cost ~1.4 ms a frame on llvmpipe).

    Static background: where `composite_obstacle` finds none (the fast preset on the project's scenes), each
    fixed camera's static geoms are rendered once, colour and depth, and each frame renders only the moving
    geoms (mjCAT_DYNAMIC), taking their pixels where they are nearer than the background. On llvmpipe that
    halves a frame's cost: the floor and the skybox fill every pixel, and the landmarks are half the geoms.
    The result is the full render's pixels (depth tests the same triangles), which the first composited
    frame of each camera checks: more than `COMPOSITE_TOLERANCE` of the pixels different and the renderer
    renders in full from then on (`composite_disabled` says why). The background is made again when a static
    geom's colour or the scene flags change.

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
        composite: bool = True,
    ) -> None:
        """Makes the OpenGL context.

        Args:
            model: the compiled scene.
            width: frame width in pixels, at most ``model.vis.global_.offwidth``.
            height: frame height in pixels, at most ``model.vis.global_.offheight``.
            camera: default camera name for :meth:`render`; None is MuJoCo's free camera.
            preset: a :class:`RenderPreset` or the name of one in :data:`PRESETS`.
            composite: lay moving geoms over a cached static background where that gives the full render's
                pixels (see the class docstring); False renders every frame in full.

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
        self._context = self._gl = None
        choice = gl.select_backend()
        if choice.problem:
            raise gl.RenderBackendError(choice.problem)
        self._make_context(choice.name)
        # The context is current: ask it what it is while that is cheap.
        self.backend: str = gl.describe(choice.name, gl.current_context_info())
        """The OpenGL backend in use, e.g. "egl (llvmpipe (LLVM 15.0.6, 256 bits), Mesa/X.org)"."""
        self._scene = mujoco.MjvScene(model, maxgeom=max(1000, 2 * model.ngeom))
        self._option = mujoco.MjvOption()
        self._perturb = mujoco.MjvPerturb()
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        flags = self._scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self.preset.shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self.preset.reflections
        flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = self.preset.skybox
        self._cameras: dict[int, mujoco.MjvCamera] = {}
        self._backgrounds: dict[int, tuple[bytes, np.ndarray, np.ndarray]] = {}
        self._static = model.body_weldid[model.geom_bodyid] == 0  # [ngeom] geoms that never move
        self._moving = MovingBodies(model)
        self.composite_disabled: str | None = None if composite else "composite=False"
        """Why frames are rendered in full (None while they are composited)."""
        if composite:
            self.composite_disabled = composite_obstacle(model, self.preset)
        self._far_depth = self._empty_depth() if self.composite_disabled is None else 0.0

    def _make_context(self, backend: str) -> None:
        module = gl.mujoco_gl_context()
        if module is None:
            raise gl.RenderBackendError(f"MUJOCO_GL={backend}: mujoco has no GLContext module to render with")
        quality, buffer = self.model.vis.quality, self.model.vis.global_
        saved = (quality.shadowsize, quality.offsamples, buffer.offwidth, buffer.offheight)
        quality.shadowsize, quality.offsamples = self.preset.shadowsize, self.preset.offsamples
        buffer.offwidth, buffer.offheight = self.width, self.height
        try:
            self._gl = module.GLContext(self.width, self.height)
            self._gl.make_current()
            self._context = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
            mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._context)
        except ValueError:
            self.close()
            raise
        except Exception as err:  # OpenGL fails in many ways (AttributeError, FatalError, ...): name the fix
            self.close()
            raise gl.RenderBackendError(
                f"MUJOCO_GL={backend}: " + gl.diagnose(backend, f"{type(err).__name__}: {err}")
            ) from err
        finally:
            quality.shadowsize, quality.offsamples, buffer.offwidth, buffer.offheight = saved

    def _camera(self, cam: int) -> mujoco.MjvCamera:
        if cam not in self._cameras:
            view = mujoco.MjvCamera()
            if cam < 0:
                view.type = mujoco.mjtCamera.mjCAMERA_FREE
                mujoco.mjv_defaultFreeCamera(self.model, view)
            else:
                view.type = mujoco.mjtCamera.mjCAMERA_FIXED
                view.fixedcamid = cam
            self._cameras[cam] = view
        return self._cameras[cam]

    _moving_categories = mujoco.mjtCatBit.mjCAT_DYNAMIC | mujoco.mjtCatBit.mjCAT_DECOR

    def _draw(self, data: mujoco.MjData, cam: int, categories: int, *, depth: bool = False,
              skybox: bool | None = None) -> tuple[np.ndarray, np.ndarray | None]:
        """Renders the geoms of ``categories`` (``mjtCatBit``) and reads the whole buffer back.

        Returns:
            ``(rgb, depth)``, shapes (height, width, 3) uint8 and (height, width) float32 (None unless asked),
            bottom row first as OpenGL reads them.
        """
        self._render(data, cam, categories, skybox=skybox)
        return self._read(self._rect, depth=depth)

    def _update(self, data: mujoco.MjData, cam: int, categories: int) -> None:
        mujoco.mjv_updateScene(self.model, data, self._option, self._perturb, self._camera(cam), categories,
                               self._scene)

    def _render(self, data: mujoco.MjData | None, cam: int, categories: int, *,
                skybox: bool | None = None) -> None:
        """Renders the geoms of ``categories`` into the buffer (``data`` None: the scene as last updated)."""
        if data is not None:
            self._update(data, cam, categories)
        flags = self._scene.flags
        sky = flags[mujoco.mjtRndFlag.mjRND_SKYBOX]
        if skybox is not None:
            flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = skybox
        try:
            mujoco.mjr_render(self._rect, self._scene, self._context)
        finally:
            flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = sky

    def _decorated(self) -> bool:
        """Whether the scene as last updated holds decorations (centres of mass, contact points, labels):
        `MovingBodies` does not bound them."""
        geoms, decor = self._scene.geoms, mujoco.mjtCatBit.mjCAT_DECOR
        return any(geoms[i].category & decor for i in range(self._scene.ngeom))

    def _read(self, rect: mujoco.MjrRect, *, depth: bool) -> tuple[np.ndarray, np.ndarray | None]:
        """The buffer's pixels in ``rect``: ``(rgb [h, w, 3] uint8, depth [h, w] float32 or None)``, bottom
        row first."""
        rgb = np.empty((rect.height, rect.width, 3), dtype=np.uint8)
        z = np.empty((rect.height, rect.width), dtype=np.float32) if depth else None
        mujoco.mjr_readPixels(rgb, z, rect, self._context)
        return rgb, z

    def _empty_depth(self) -> float:
        """The depth buffer's value where nothing is drawn (MuJoCo's reverse z reads it as 0 or 1)."""
        self._gl.make_current()
        empty = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, empty)
        _, z = self._draw(empty, self._camera_id, 0, depth=True, skybox=False)
        return float(z[0, 0])

    def _background(self, data: mujoco.MjData, cam: int) -> tuple[np.ndarray, np.ndarray] | None:
        """The static geoms' colour and depth from camera ``cam`` (bottom row first), made when first needed
        or when their colours or the scene flags changed; None when this camera cannot composite."""
        model = self.model
        if cam >= 0 and (model.body_weldid[model.cam_bodyid[cam]] != 0 or model.cam_mode[cam] != 0):
            return None  # a camera that moves sees the background move
        static = self._static
        matid = model.geom_matid[static]
        key = b"".join((model.geom_rgba[static].tobytes(), model.mat_rgba[matid[matid >= 0]].tobytes(),
                        self._scene.flags.tobytes()))
        cached = self._backgrounds.get(cam)
        if cached is not None and cached[0] == key:
            return cached[1], cached[2]
        rgb, z = self._draw(data, cam, mujoco.mjtCatBit.mjCAT_STATIC, depth=True)
        self._backgrounds[cam] = (key, rgb, z)
        if cached is None:  # first frame from this camera: check the composite against a full render
            full, _ = self._draw(data, cam, mujoco.mjtCatBit.mjCAT_ALL)
            different = max(np.any(self._composite(data, cam, rgb, z, rects=r) != full, axis=2).mean()
                            for r in (False, True))
            if different > COMPOSITE_TOLERANCE:
                self.composite_disabled = (f"a composited frame differed from the full render in "
                                           f"{100 * different:.3f} % of its pixels")
                return None
        return rgb, z

    def _composite(self, data: mujoco.MjData, cam: int, background: np.ndarray,
                   background_depth: np.ndarray, rects: bool = True) -> np.ndarray:
        """The moving geoms over the static background, bottom row first: a moving geom's pixel wins where its
        depth is nearer than the background's (reverse z: larger is nearer when the empty value is 0).

        With ``rects`` only the screen rectangles of the moving bodies (`moving_rects`) are read back, a few
        per cent of the pixels, where reading the whole buffer took a third of the frame; outside them no
        moving geom draws, so the frame is the same pixel for pixel."""
        self._update(data, cam, self._moving_categories)
        boxes = self._moving.rects(data, self._scene.camera[0], self.width, self.height) if rects else None
        if boxes is not None and self._decorated():
            boxes = None
        if boxes is None or sum(w * h for *_, w, h in boxes) > RECT_SHARE * self.width * self.height:
            boxes = [(0, 0, self.width, self.height)]
        self._render(None, cam, self._moving_categories, skybox=False)
        frame = background.copy()
        for left, bottom, w, h in boxes:
            rgb, z = self._read(mujoco.MjrRect(left, bottom, w, h), depth=True)
            under = background_depth[bottom:bottom + h, left:left + w]
            nearer = z > under if self._far_depth == 0.0 else z < under
            frame[bottom:bottom + h, left:left + w][nearer] = rgb[nearer]
        return frame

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
        if self._context is None:
            raise RuntimeError("render called after close")
        if not data.xmat[0].any():
            mujoco.mj_forward(self.model, data)
        cam = self._camera_id if camera is None else camera_id(self.model, camera)
        self._gl.make_current()
        background = None if self.composite_disabled else self._background(data, cam)
        if background is None:
            frame, _ = self._draw(data, cam, mujoco.mjtCatBit.mjCAT_ALL)
        else:
            frame = self._composite(data, cam, *background)
        frame = np.ascontiguousarray(frame[::-1])  # OpenGL reads the bottom row first
        if caption:
            burn_caption(frame, caption)
        return frame

    def close(self) -> None:
        """Frees the OpenGL context (also done by the ``with`` block)."""
        if getattr(self, "_context", None) is not None:
            self._gl.make_current()
            self._context.free()
            self._context = None
        if getattr(self, "_gl", None) is not None:
            self._gl.free()
            self._gl = None

    def __del__(self) -> None:
        self.close()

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
