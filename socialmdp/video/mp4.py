"""Atomic H.264 MP4 writing (imageio's ffmpeg plugin), JSON sidecars, and reading videos back."""

from __future__ import annotations

import json
import os
import re
import struct
import subprocess
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

import imageio.v2 as imageio
import imageio_ffmpeg
import numpy as np

from socialmdp.atomic import replace_durably
from socialmdp.atomic import write_json_atomic as _write_json
from socialmdp.physical.defaults import DEFAULT_FRAME_FPS as DEFAULT_FPS  # one frame a recorded state

#: Version of the sidecar layout written by :func:`write_sidecar`; bump it when a field changes meaning.
SIDECAR_SCHEMA_VERSION = 1
#: Marker in the names of files being written; a finished file never has it, a killed run leaves it behind.
PARTIAL_MARK = ".partial"


@dataclass(frozen=True)
class Encoding:
    """How frames become H.264: x264 settings and the limits a player or a browser may impose.

    Attributes:
        name: the encoding's name ("archive", "web", or your own).
        crf: x264 constant rate factor, 0 (lossless) to 51.
        encoder_preset: x264 speed preset ("ultrafast" ... "veryslow").
        profile: H.264 profile ("baseline", "main", "high"), or None for x264's choice.
        level: H.264 level, e.g. "4.0", or None for x264's choice.
        maxrate_kbps: cap on the bit rate in kbit/s (x264's VBV, with a one-second buffer), or None.
        max_size: largest (width, height), or None for any.
    """

    name: str
    crf: int
    encoder_preset: str
    profile: str | None = None
    level: str | None = None
    maxrate_kbps: int | None = None
    max_size: tuple[int, int] | None = None

    @property
    def megabytes_per_minute(self) -> float | None:
        """The bit-rate cap as file size: ``maxrate_kbps * 60 / 8 / 1000`` MB per minute of video."""
        return None if self.maxrate_kbps is None else self.maxrate_kbps * 60 / 8 / 1000

    def check_size(self, width: int, height: int) -> None:
        """Raises ValueError naming the size and the limit when a frame is too large for this encoding."""
        if self.max_size is not None and (width > self.max_size[0] or height > self.max_size[1]):
            raise ValueError(f"size {width}x{height} exceeds the {self.name} encoding's "
                             f"{self.max_size[0]}x{self.max_size[1]}")

    def ffmpeg_params(self) -> list[str]:
        """Arguments for ffmpeg's libx264 output, ``+faststart`` included (the index before the data, so
        that a browser starts playing before the whole file has arrived)."""
        params = ["-crf", str(self.crf), "-preset", self.encoder_preset]
        if self.profile is not None:
            params += ["-profile:v", self.profile]
        if self.level is not None:
            params += ["-level:v", self.level]
        if self.maxrate_kbps is not None:
            params += ["-maxrate", f"{self.maxrate_kbps}k", "-bufsize", f"{self.maxrate_kbps}k"]
        return params + ["-movflags", "+faststart"]


#: The default: visually lossless (crf 18) at x264's "ultrafast" speed, no cap; for analysis and archives
#: (larger files than slower presets at the same crf, and closer to the frames: PSNR 59.9 dB against a
#: lossless render of scenario 35, where "veryfast" gives 49.5; docs/research/
#: 2026-12-24-stimulus-set-speed-2.md).
ARCHIVE = Encoding("archive", crf=18, encoder_preset="ultrafast")
#: For jsPsych, PsychoPy and browsers: H.264 High profile, level 4.0 (every browser and phone since about
#: 2012 plays it), yuv420p, ``+faststart``, at most 1280x720, crf 23, and at most 2 Mbit/s (15 MB per
#: minute). The cap is a VBV rate with a one-second buffer: a clip of ``d`` seconds averages at most
#: ``2000 * (1 + 1 / d)`` kbit/s. The project's scenes are flat-shaded and mostly still, so the cap rarely
#: binds (a 640x480 stage video is about 0.1-0.3 Mbit/s).
WEB = Encoding("web", crf=23, encoder_preset="medium", profile="high", level="4.0", maxrate_kbps=2000,
               max_size=(1280, 720))
#: Encodings by name, for command lines.
ENCODINGS: dict[str, Encoding] = {e.name: e for e in (ARCHIVE, WEB)}


def encoding_by_name(name: str) -> Encoding:
    """Returns the encoding called ``name``.

    Raises:
        ValueError: unknown name; the message lists the known ones.
    """
    try:
        return ENCODINGS[name]
    except KeyError:
        known = ", ".join(sorted(ENCODINGS))
        raise ValueError(f"unknown encoding {name!r}; known encodings: {known}") from None


def partial_path(path: Path) -> Path:
    """Returns the temporary name under which ``path`` is written: ``clip.mp4`` -> ``clip.partial.mp4``.

    It sits in the same folder (so the final rename is atomic) and keeps the extension (ffmpeg picks the
    container from it).
    """
    return path.with_name(path.stem + PARTIAL_MARK + path.suffix)


def is_partial(path: Path) -> bool:
    """Tells whether ``path`` is a temporary file of an unfinished write (see :func:`partial_path`)."""
    return path.stem.endswith(PARTIAL_MARK)


class VideoWriter:
    """Streams RGB frames into an H.264 MP4 that appears under its final name only when complete.

    Frames go to ffmpeg as they come (nothing is kept in memory but small per-frame records). The file is
    written as ``name.partial.mp4`` and renamed on a clean exit from the ``with`` block; on any exception,
    KeyboardInterrupt included, ffmpeg is stopped and the partial file removed, and an existing file under
    the final name is left untouched.

    Sizes: libx264 with yuv420p needs even sides, and imageio would silently rescale frames whose sides are
    not multiples of ``macro_block_size``, distorting the picture. This writer rescales nothing: a frame size
    that is not a multiple of ``macro_block_size`` (16 by default: 640x480, 1280x720 are) is rejected. Pass
    ``macro_block_size=2`` for sizes such as 1920x1080, which x264 encodes exactly (it pads internally and
    crops on decoding).

    Example:
        >>> with VideoWriter(Path("renders/s01.mp4")) as video:
        ...     for step, frame in frames:
        ...         video.append(frame, {"step": step})
        >>> video.records  # one dict per frame, with its index, for the sidecar
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        fps: float = DEFAULT_FPS,
        crf: int = ARCHIVE.crf,
        encoder_preset: str = ARCHIVE.encoder_preset,
        macro_block_size: int = 16,
        encoding: Encoding | None = None,
    ) -> None:
        """Prepares the writer; ffmpeg starts with the first frame.

        Args:
            path: final file name, ending in ``.mp4``.
            fps: frames per second.
            crf: x264 constant rate factor, 0 (lossless) to 51; 18 is visually lossless.
            encoder_preset: x264 speed preset ("ultrafast" ... "veryslow").
            macro_block_size: frame sides must be multiples of it (>= 2, even).
            encoding: all x264 settings at once (e.g. :data:`WEB`); when given, ``crf`` and
                ``encoder_preset`` are not used, and frames larger than its ``max_size`` are refused.

        Raises:
            ValueError: bad suffix, fps, crf or macro_block_size.
        """
        if encoding is None:
            encoding = Encoding("custom", crf=crf, encoder_preset=encoder_preset)
        crf, encoder_preset = encoding.crf, encoding.encoder_preset
        self.encoding = encoding
        self.path = Path(path)
        if self.path.suffix.lower() != ".mp4":
            raise ValueError(f"video path {self.path} must end in .mp4")
        if fps <= 0:
            raise ValueError(f"fps={fps} must be positive")
        if not 0 <= crf <= 51:
            raise ValueError(f"crf={crf} must be in [0, 51]")
        if macro_block_size < 2 or macro_block_size % 2:
            raise ValueError(f"macro_block_size={macro_block_size} must be even and >= 2 (yuv420p)")
        self.fps = float(fps)
        self.crf = int(crf)
        self.encoder_preset = encoder_preset
        self.macro_block_size = int(macro_block_size)
        self.partial = partial_path(self.path)
        self.size: tuple[int, int] | None = None  # (width, height) of the first frame
        self.records: list[dict[str, Any]] = []
        self._writer: Any = None
        self._closed = False

    @property
    def frame_count(self) -> int:
        """Frames appended so far."""
        return len(self.records)

    def __enter__(self) -> VideoWriter:
        return self

    def append(self, frame: np.ndarray, record: Mapping[str, Any] | None = None) -> None:
        """Encodes one frame.

        Args:
            frame: RGB image, shape (H, W, 3), dtype uint8; every frame the size of the first.
            record: small per-frame facts for the sidecar (time, step, ...); stored with ``"frame": index``.

        Raises:
            ValueError: wrong shape, dtype, or size (the message names expected and actual).
            RuntimeError: the writer is closed.
        """
        if self._closed:
            raise RuntimeError(f"{self.path}: append after close")
        if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
            raise ValueError(f"frame must be (H, W, 3) uint8, got {frame.shape} {frame.dtype}")
        height, width = frame.shape[:2]
        if self.size is None:
            self._open(width, height)
        elif (width, height) != self.size:
            raise ValueError(
                f"frame {len(self.records)} is {width}x{height}, the video is {self.size[0]}x{self.size[1]}"
            )
        self._writer.append_data(frame)
        self.records.append({"frame": len(self.records), **(record or {})})

    def _open(self, width: int, height: int) -> None:
        block = self.macro_block_size
        if width % block or height % block:
            raise ValueError(
                f"frame size {width}x{height} is not a multiple of macro_block_size={block}; use e.g. "
                f"{width - width % block}x{height - height % block}, or macro_block_size=2 for any even size"
            )
        self.encoding.check_size(width, height)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.size = (width, height)
        self._writer = imageio.get_writer(
            self.partial,
            format="FFMPEG",
            mode="I",
            fps=self.fps,
            codec="libx264",
            pixelformat="yuv420p",
            macro_block_size=block,
            quality=None,  # rate control by crf below instead of imageio's 0-10 scale
            ffmpeg_params=self.encoding.ffmpeg_params(),
            ffmpeg_log_level="error",
        )

    def close(self) -> None:
        """Finishes encoding and renames the file to its final name.

        Raises:
            ValueError: no frame was appended (an empty MP4 is not written).
        """
        if self._closed:
            return
        self._closed = True
        if self._writer is None:
            raise ValueError(f"{self.path}: no frames were appended; nothing written")
        try:
            self._writer.close()
            replace_durably(self.partial, self.path)
        except BaseException:
            self.partial.unlink(missing_ok=True)
            raise

    def abort(self) -> None:
        """Stops ffmpeg and removes the partial file; the final name is not touched."""
        self._closed = True
        try:
            if self._writer is not None:
                self._writer.close()
        except Exception:  # ffmpeg may already be gone (killed, broken pipe): the file is removed regardless
            pass
        finally:
            self._writer = None
            self.partial.unlink(missing_ok=True)

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def write_json_atomic(path: str | os.PathLike[str], payload: Mapping[str, Any]) -> Path:
    """Writes ``payload`` as JSON to ``path`` through a partial file and a rename.

    numpy arrays and scalars are converted to lists and numbers; ``NaN`` is refused (not JSON).

    Args:
        path: final file name.
        payload: JSON-serialisable mapping.

    Returns:
        ``path`` as a Path.

    Raises:
        TypeError, ValueError: a value cannot be written as JSON (nothing is left on disk).
    """
    return _write_json(path, payload, tmp=partial_path(Path(path)), durable=True, allow_nan=False)


def write_sidecar(path: str | os.PathLike[str], payload: Mapping[str, Any]) -> Path:
    """Writes a video's JSON sidecar atomically, with ``schema_version`` first.

    Args:
        path: sidecar name, conventionally the video's with ``.json``.
        payload: the video's facts (scenario, seed, fps, ``frames``: one record per video frame, ...).

    Returns:
        ``path`` as a Path.

    Raises:
        ValueError: ``payload`` carries a different ``schema_version``, or a value is not JSON.
    """
    version = payload.get("schema_version", SIDECAR_SCHEMA_VERSION)
    if version != SIDECAR_SCHEMA_VERSION:
        raise ValueError(f"sidecar schema_version {version!r}; this writer writes {SIDECAR_SCHEMA_VERSION}")
    return write_json_atomic(path, {"schema_version": SIDECAR_SCHEMA_VERSION, **payload})


def read_sidecar(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Reads a sidecar and checks its schema version.

    Raises:
        ValueError: missing or unknown ``schema_version``.
    """
    payload = json.loads(Path(path).read_text(encoding="utf-8"))
    if payload.get("schema_version") != SIDECAR_SCHEMA_VERSION:
        raise ValueError(
            f"{path}: schema_version {payload.get('schema_version')!r}, expected {SIDECAR_SCHEMA_VERSION}"
        )
    return payload


@dataclass(frozen=True)
class VideoInfo:
    """What a video file holds, as ffmpeg reads it back.

    Attributes:
        frames: number of decoded frames.
        width: frame width in pixels.
        height: frame height in pixels.
        codec: ffmpeg's codec name, e.g. "h264".
        pix_fmt: pixel format, e.g. "yuv420p(progressive)".
        fps: frames per second in the container.
    """

    frames: int
    width: int
    height: int
    codec: str
    pix_fmt: str
    fps: float


def iter_frames(path: str | os.PathLike[str]) -> Iterator[np.ndarray]:
    """Decodes a video frame by frame.

    Yields:
        RGB frames, shape (H, W, 3), dtype uint8.
    """
    reader = imageio.get_reader(Path(path), format="FFMPEG")
    try:
        yield from reader  # iterate: the reader reports its length as inf
    finally:
        reader.close()


def read_video_info(path: str | os.PathLike[str]) -> VideoInfo:
    """Decodes a whole video to count its frames, and reports its size and codec.

    Args:
        path: an MP4 (or anything ffmpeg reads).
    """
    reader = imageio.get_reader(Path(path), format="FFMPEG")
    try:
        meta = reader.get_meta_data()
        frames = sum(1 for _ in reader)
    finally:
        reader.close()
    width, height = meta["size"]
    return VideoInfo(
        frames=frames,
        width=int(width),
        height=int(height),
        codec=str(meta.get("codec", "")),
        pix_fmt=str(meta.get("pix_fmt", "")),
        fps=float(meta.get("fps", 0.0)),
    )


@dataclass(frozen=True)
class StreamProbe:
    """A video file's container and stream facts, as ``ffmpeg -i`` reports them (no decoding).

    Attributes:
        codec: e.g. "h264".
        profile: e.g. "High" (empty when ffmpeg names none).
        pix_fmt: e.g. "yuv420p".
        width: frame width in pixels.
        height: frame height in pixels.
        fps: frames per second.
        duration: seconds.
        bitrate_kbps: the whole file's average bit rate, kbit/s.
        faststart: the MP4's index (``moov``) comes before its media data (``mdat``).
    """

    codec: str
    profile: str
    pix_fmt: str
    width: int
    height: int
    fps: float
    duration: float
    bitrate_kbps: float
    faststart: bool

    @property
    def megabytes_per_minute(self) -> float:
        """The average bit rate as file size per minute of video."""
        return self.bitrate_kbps * 60 / 8 / 1000


_STREAM_LINE = re.compile(
    r"Video: (?P<codec>\w+)(?: \((?P<profile>[^)]*)\))?.*?, (?P<pix>\w+)(?:\([^)]*\))?, "
    r"(?P<w>\d+)x(?P<h>\d+).*?(?P<fps>[\d.]+) fps")
_DURATION_LINE = re.compile(r"Duration: (?P<h>\d+):(?P<m>\d+):(?P<s>[\d.]+),.*bitrate: (?P<kbps>[\d.]+) kb/s")


def mp4_top_boxes(path: str | os.PathLike[str]) -> list[str]:
    """Types of an MP4's top-level boxes in file order, e.g. ``["ftyp", "moov", "free", "mdat"]``."""
    kinds = []
    with open(path, "rb") as handle:
        size_total = os.fstat(handle.fileno()).st_size
        offset = 0
        while offset + 8 <= size_total:
            handle.seek(offset)
            size, kind = struct.unpack(">I4s", handle.read(8))
            if size == 1:  # 64-bit size follows
                size = struct.unpack(">Q", handle.read(8))[0]
            elif size == 0:  # box runs to the end of the file
                size = size_total - offset
            kinds.append(kind.decode("latin-1"))
            if size < 8:
                break
            offset += size
    return kinds


def probe_video(path: str | os.PathLike[str]) -> StreamProbe:
    """Reads a video's stream facts with imageio's ffmpeg binary (``ffmpeg -i``, which prints what ffprobe
    would) and its MP4 box order.

    Raises:
        ValueError: ffmpeg reports no video stream in the file.
    """
    done = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path)],
                          capture_output=True, text=True, timeout=60)
    stream, header = _STREAM_LINE.search(done.stderr), _DURATION_LINE.search(done.stderr)
    if stream is None or header is None:
        raise ValueError(f"{path}: ffmpeg finds no video stream: {done.stderr.strip()[-300:]}")
    boxes = mp4_top_boxes(path)
    return StreamProbe(
        codec=stream["codec"],
        profile=stream["profile"] or "",
        pix_fmt=stream["pix"],
        width=int(stream["w"]),
        height=int(stream["h"]),
        fps=float(stream["fps"]),
        duration=int(header["h"]) * 3600 + int(header["m"]) * 60 + float(header["s"]),
        bitrate_kbps=float(header["kbps"]),
        faststart="moov" in boxes and "mdat" in boxes and boxes.index("moov") < boxes.index("mdat"),
    )
