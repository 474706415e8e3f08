"""Atomic writes give files the user's umask, like a plain open() (mkstemp alone would make them 0600)."""

import os
import stat

import pytest

from socialmdp.atomic import atomic_write, current_umask, write_json_atomic


@pytest.fixture(params=[0o022, 0o077, 0o002])
def umask(request):
    old = os.umask(request.param)
    yield request.param
    os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_json_and_other_files_follow_the_umask(tmp_path, umask):
    assert current_umask() == umask
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    written = write_json_atomic(tmp_path / "trajectory.json", {"a": 1})
    other = atomic_write(tmp_path / "still.bin", lambda p: p.write_bytes(b"\0"))
    assert mode(written) == mode(other) == mode(plain) == 0o666 & ~umask


def test_a_failed_write_leaves_nothing(tmp_path):
    def fail(path):
        path.write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "x.json", fail)
    assert list(tmp_path.iterdir()) == []
