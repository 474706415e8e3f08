"""Tests of atomic MP4 and sidecar writing, with synthetic frames (no OpenGL needed)."""

import json

import numpy as np
import pytest

from socialmdp.video import mp4


def moving_square(index: int, width: int = 64, height: int = 48) -> np.ndarray:
    """A white square on grey that moves 4 pixels right per frame; shape (height, width, 3) uint8."""
    frame = np.full((height, width, 3), 60, dtype=np.uint8)
    x = (4 * index) % (width - 16)
    frame[16:32, x : x + 16] = 255
    return frame


class Boom(Exception):
    pass


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir())


def test_video_reads_back_with_count_size_and_codec(tmp_path):
    path = tmp_path / "clip.mp4"
    with mp4.VideoWriter(path, fps=30) as writer:
        for i in range(9):
            writer.append(moving_square(i), {"step": i // 3})
    info = mp4.read_video_info(path)
    assert (info.frames, info.width, info.height, info.codec, info.fps) == (9, 64, 48, "h264", 30.0)
    assert info.pix_fmt.startswith("yuv420p")
    decoded = list(mp4.iter_frames(path))
    assert len(decoded) == 9
    assert all(not np.array_equal(a, b) for a, b in zip(decoded[:-1], decoded[1:], strict=True))
    assert writer.records[4] == {"frame": 4, "step": 1}
    assert leftovers(tmp_path) == ["clip.mp4"]


@pytest.mark.parametrize("error", [Boom, KeyboardInterrupt])
def test_interrupted_video_leaves_neither_final_nor_partial_file(tmp_path, error):
    path = tmp_path / "clip.mp4"
    with pytest.raises(error):
        with mp4.VideoWriter(path) as writer:
            for i in range(40):
                writer.append(moving_square(i))
                if i == 20:
                    # Mid-write the data go to the partial name; the final name does not exist yet.
                    assert mp4.partial_path(path).exists() and not path.exists()
                    raise error()
    assert leftovers(tmp_path) == []


def test_interrupted_rewrite_keeps_the_previous_video(tmp_path):
    path = tmp_path / "clip.mp4"
    with mp4.VideoWriter(path) as writer:
        for i in range(3):
            writer.append(moving_square(i))
    before = path.read_bytes()
    with pytest.raises(Boom):
        with mp4.VideoWriter(path) as writer:
            for i in range(30):
                writer.append(moving_square(i))
            raise Boom()
    assert path.read_bytes() == before
    assert leftovers(tmp_path) == ["clip.mp4"]


def test_size_not_a_multiple_of_the_macro_block_is_refused_not_rescaled(tmp_path):
    path = tmp_path / "clip.mp4"
    with pytest.raises(ValueError, match="100x50 is not a multiple of macro_block_size=16"):
        with mp4.VideoWriter(path) as writer:
            writer.append(np.zeros((50, 100, 3), np.uint8))
    assert leftovers(tmp_path) == []
    with mp4.VideoWriter(path, macro_block_size=2) as writer:
        writer.append(np.zeros((50, 100, 3), np.uint8))
    assert (mp4.read_video_info(path).width, mp4.read_video_info(path).height) == (100, 50)


def test_frames_must_keep_their_size_and_type(tmp_path):
    path = tmp_path / "clip.mp4"
    with pytest.raises(ValueError, match="frame 1 is 32x32, the video is 64x48"):
        with mp4.VideoWriter(path) as writer:
            writer.append(moving_square(0))
            writer.append(np.zeros((32, 32, 3), np.uint8))
    with pytest.raises(ValueError, match=r"\(H, W, 3\) uint8"):
        with mp4.VideoWriter(path) as writer:
            writer.append(np.zeros((48, 64, 3), np.float32))
    assert leftovers(tmp_path) == []


def test_no_frames_no_file(tmp_path):
    with pytest.raises(ValueError, match="no frames"):
        with mp4.VideoWriter(tmp_path / "clip.mp4"):
            pass
    assert leftovers(tmp_path) == []


def test_bad_settings_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"\.mp4"):
        mp4.VideoWriter(tmp_path / "clip.avi")
    with pytest.raises(ValueError, match="macro_block_size=3"):
        mp4.VideoWriter(tmp_path / "clip.mp4", macro_block_size=3)


def test_partial_names_keep_the_folder_and_extension(tmp_path):
    partial = mp4.partial_path(tmp_path / "s01.mp4")
    assert partial == tmp_path / "s01.partial.mp4"
    assert mp4.is_partial(partial) and not mp4.is_partial(tmp_path / "s01.mp4")


def test_sidecar_round_trip_with_numpy_values(tmp_path):
    path = tmp_path / "clip.json"
    mp4.write_sidecar(path, {"seed": np.int64(3), "poses": np.eye(2), "frames": [{"frame": 0}]})
    text = path.read_text()
    assert text.lstrip().startswith('{\n "schema_version": 1')
    assert mp4.read_sidecar(path) == {
        "schema_version": 1,
        "seed": 3,
        "poses": [[1.0, 0.0], [0.0, 1.0]],
        "frames": [{"frame": 0}],
    }
    assert leftovers(tmp_path) == ["clip.json"]


@pytest.mark.parametrize("bad", [float("nan"), object()])
def test_unserialisable_sidecar_leaves_no_file(tmp_path, bad):
    with pytest.raises((ValueError, TypeError)):
        mp4.write_sidecar(tmp_path / "clip.json", {"value": bad})
    assert leftovers(tmp_path) == []


def test_sidecar_schema_version_is_checked(tmp_path):
    with pytest.raises(ValueError, match="schema_version 7"):
        mp4.write_sidecar(tmp_path / "a.json", {"schema_version": 7})
    (tmp_path / "b.json").write_text(json.dumps({"schema_version": 99}))
    with pytest.raises(ValueError, match="schema_version 99"):
        mp4.read_sidecar(tmp_path / "b.json")


def noise(rng: np.random.Generator, height: int, width: int) -> np.ndarray:
    """Frames x264 cannot compress: the worst case for a bit-rate cap."""
    return rng.integers(0, 256, size=(height, width, 3), dtype=np.uint8)


def test_web_encoding_reads_back_as_high_profile_faststart_under_its_cap(tmp_path):
    rng = np.random.default_rng(0)
    seconds, fps = 3, 30
    capped, plain = tmp_path / "web.mp4", tmp_path / "plain.mp4"
    with mp4.VideoWriter(capped, fps=fps, encoding=mp4.WEB) as web, \
            mp4.VideoWriter(plain, fps=fps, crf=mp4.WEB.crf) as uncapped:
        for _ in range(seconds * fps):
            frame = noise(rng, 240, 320)
            web.append(frame)
            uncapped.append(frame)
    probe = mp4.probe_video(capped)
    assert (probe.codec, probe.profile, probe.pix_fmt) == ("h264", "High", "yuv420p")
    assert (probe.width, probe.height, probe.fps) == (320, 240, 30.0)
    assert probe.faststart and mp4.mp4_top_boxes(capped).index("moov") < mp4.mp4_top_boxes(capped).index(
        "mdat")
    # The cap binds on noise (without it the same frames need several times the rate), and holds within the
    # one-second VBV buffer a clip this short may spend on top of it.
    cap = mp4.WEB.maxrate_kbps
    assert mp4.probe_video(plain).bitrate_kbps > 2 * cap
    assert probe.bitrate_kbps <= cap * (1 + 1 / seconds)
    assert mp4.WEB.megabytes_per_minute == 15.0


def test_web_encoding_refuses_frames_above_720p(tmp_path):
    with pytest.raises(ValueError, match="1280x720"), mp4.VideoWriter(tmp_path / "big.mp4",
                                                                        encoding=mp4.WEB) as writer:
        writer.append(np.zeros((1088, 1920, 3), dtype=np.uint8))
    assert leftovers(tmp_path) == []
    with pytest.raises(ValueError, match="known encodings: archive, web"):
        mp4.encoding_by_name("dvd")


def test_the_default_encoding_is_the_archive_one_everywhere():
    """A stimulus's settings, a bare writer and the named encoding agree on x264's settings."""
    from socialmdp.settings import RenderSettings

    assert mp4.ARCHIVE.encoder_preset == "ultrafast" and mp4.ARCHIVE.crf == 18
    assert RenderSettings().video_encoding == mp4.ARCHIVE
    assert mp4.encoding_by_name("archive") == mp4.ARCHIVE
